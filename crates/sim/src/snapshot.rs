//! What the simulation hands to the renderer and to telemetry for one frame.

use hand_model::pose::RigidTransform;
use hand_model::{BodyId, JointId, MuscleId};

/// One muscle's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MuscleState {
    /// Path length (mm).
    pub length: f32,
    /// Activation in [0, 1].
    pub activation: f32,
    /// Tension (N).
    pub tension: f32,
}

/// The pose of the hand at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PoseSnapshot {
    /// Simulated time (s).
    pub time: f32,
    /// Each body's motion from the rest pose, in model coordinates, in body order.
    pub bodies: Vec<RigidTransform>,
    /// Each joint's angle (radians, positive = flexion or radial deviation), in the order of
    /// `Model::joints`.
    pub joint_angles: Vec<f32>,
    /// Each muscle's state, in model order.
    pub muscles: Vec<MuscleState>,
}

impl PoseSnapshot {
    /// A body's motion from the rest pose.
    pub fn body(&self, body: BodyId) -> RigidTransform {
        self.bodies[body.index()]
    }

    /// A joint's angle (radians).
    pub fn angle(&self, joint: JointId) -> f32 {
        self.joint_angles[joint.index()]
    }

    /// A muscle's state.
    pub fn muscle(&self, muscle: MuscleId) -> &MuscleState {
        &self.muscles[muscle.index()]
    }
}
