//! The poses of a clip, recorded frame by frame while it is simulated, for the exports and
//! the plots.

use hand_model::pose::RigidTransform;
use hand_sim::PoseSnapshot;

/// One simulated frame as recorded.
#[derive(Clone, Debug, Default)]
pub struct RecordedFrame {
    /// Time (s).
    pub time: f32,
    /// Every body's motion from rest.
    pub bodies: Vec<RigidTransform>,
    /// Every joint's angle (radians), model order.
    pub joint_angles: Vec<f32>,
    /// Every muscle's path length (mm).
    pub lengths: Vec<f32>,
    /// Every muscle's activation.
    pub activations: Vec<f32>,
    /// The pose targets' joint angles (radians), when the scene keys poses.
    pub targets: Option<Vec<f32>>,
}

/// The poses of a clip, frame by frame.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// Frames per second.
    pub fps: f64,
    /// Each simulated frame.
    pub frames: Vec<RecordedFrame>,
}

impl Recording {
    /// An empty recording at `fps`.
    pub fn new(fps: f64) -> Self {
        Self {
            fps,
            frames: Vec::new(),
        }
    }

    /// Adds a frame, with the pose targets' angles if the scene has any.
    pub fn push(&mut self, snapshot: &PoseSnapshot, targets: Option<&[f32]>) {
        self.frames.push(RecordedFrame {
            time: snapshot.time,
            bodies: snapshot.bodies.clone(),
            joint_angles: snapshot.joint_angles.clone(),
            lengths: snapshot.muscles.iter().map(|m| m.length).collect(),
            activations: snapshot.muscles.iter().map(|m| m.activation).collect(),
            targets: targets.map(<[f32]>::to_vec),
        });
    }
}
