//! One validated run: everything the simulator and the renderer need, checked against the
//! scene and the model before any output is touched or the GPU is opened.

use anyhow::{Context, Result};
use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::{Mesh, Model};
use hand_render_gpu::Framing;
use hand_sim::{ControlParams, HandSim, SimParams};

use crate::scene::Scene;

/// Room around the rest-pose bounding box for the fingers and wrist to move (mm each side).
const FRAMING_MARGIN: f32 = 40.0;

/// A run that has passed every check that needs no adapter.
pub struct RunPlan<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The model.
    pub model: &'a Model,
    /// Frames to produce.
    pub frames: usize,
    /// The simulator, at rest, driven by the scene's timeline.
    pub sim: HandSim,
    /// The bone meshes, in bone order.
    pub meshes: Vec<Mesh>,
    /// The hand's anatomical frame (cameras are placed by it).
    pub hand: HandFrame,
}

impl<'a> RunPlan<'a> {
    /// Checks `scene` against `model`: meshes readable, the simulator buildable (every
    /// muscle's peak force and every joint's stiffness known), the hand's frame present.
    pub fn new(scene: &'a Scene, model: &'a Model) -> Result<Self> {
        let meshes = hand_model::load_meshes(model)?;
        let mut sim = HandSim::new(
            model,
            &meshes,
            &SimParams::default(),
            &scene.options,
            scene.timeline.clone(),
        )
        .with_context(|| format!("{}", model.source.display()))?;
        if let Some(targets) = &scene.targets {
            sim.track(targets.clone(), ControlParams::default())?;
        }
        let hand = HandFrame::of(model).with_context(|| format!("{}", model.source.display()))?;
        Ok(Self {
            scene,
            model,
            frames: scene.frame_count(),
            sim,
            meshes,
            hand,
        })
    }

    /// The box the preset cameras frame: the rest pose's bounds plus room to move.
    pub fn framing(&self, rest_bounds: (Vec3, Vec3)) -> Framing {
        let (min, max) = rest_bounds;
        Framing {
            min: min - Vec3::splat(FRAMING_MARGIN),
            max: max + Vec3::splat(FRAMING_MARGIN),
            hand: self.hand,
        }
    }
}
