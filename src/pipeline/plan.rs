//! One validated run: everything the simulator and the renderer need, checked against the
//! scene and the model before any output is touched or the GPU is opened.

use anyhow::{Context, Result};
use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::mesh::bounds;
use hand_model::{BodyId, Mesh, Model, Skin};
use hand_render_gpu::{Framing, HandBox, SkinMode};
use hand_sim::{ControlParams, HandSim, SimParams};

use crate::pipeline::signals::StopRequest;
use hand_scene::Scene;
use hand_scene::scene_render::FramingChoice;

/// Room around the rest-pose bounding box for the fingers and wrist to move (mm each side),
/// for `framing: arm`.
const FRAMING_MARGIN: f32 = 40.0;

/// Room around the clip's hand box, as a fraction of its size along each axis, each side,
/// for `framing: hand`: enough that no fingertip touches the frame's edge.
pub const HAND_MARGIN: f32 = 0.015;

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
    /// The skin bound to the bodies, when the scene draws one.
    pub skin: Option<Skin>,
    /// The hand's anatomical frame (cameras are placed by it).
    pub hand: HandFrame,
}

impl<'a> RunPlan<'a> {
    /// Checks `scene` against `model`: meshes readable, the simulator buildable (every
    /// muscle's peak force and every joint's stiffness known), the hand's frame present.
    pub fn new(scene: &'a Scene, model: &'a Model) -> Result<Self> {
        let meshes = hand_model::load_meshes(model)?;
        let skin = match scene.render.settings.skin {
            SkinMode::Off => None,
            _ => hand_model::load_skin(model, &meshes)?,
        };
        let sim = build_sim(scene, model, &meshes)?;
        let hand = HandFrame::of(model).with_context(|| format!("{}", model.source.display()))?;
        Ok(Self {
            scene,
            model,
            frames: scene.frame_count(),
            sim,
            meshes,
            skin,
            hand,
        })
    }

    /// The box the preset cameras frame. `arm`: the rest pose's bounds of the whole model
    /// plus room to move (`rest_bounds`). `hand`: a box along the hand's axes around every
    /// pose the clip takes (the scene simulated once ahead, so the camera does not pump),
    /// the forearm left to the frame's edge. `follow`: the same box, and with it the hand's
    /// box in each frame, which the camera follows.
    pub fn framing(
        &self,
        choice: FramingChoice,
        rest_bounds: (Vec3, Vec3),
        stop: Option<&StopRequest>,
    ) -> Result<ClipFraming> {
        let (min, max) = rest_bounds;
        if choice == FramingChoice::Arm {
            return Ok(ClipFraming {
                framing: Framing::model_box(min, max, FRAMING_MARGIN, self.hand),
                per_frame: None,
            });
        }
        let boxes = self.clip_hand_boxes(stop)?;
        let wrist = HandBox::around([self.hand.centre], &self.hand);
        let clip = boxes.iter().fold(wrist, |all, b| all.union(b));
        Ok(ClipFraming {
            framing: Framing::from_hand_box(clip, HAND_MARGIN, self.hand),
            per_frame: (choice == FramingChoice::Follow).then_some(boxes),
        })
    }

    /// The box around every hand bone's rest box, moved with its body, and the wrist centre,
    /// in every frame of the clip: the hand's envelope frame by frame. A fault ends the pass
    /// early (the run itself reports it).
    fn clip_hand_boxes(&self, stop: Option<&StopRequest>) -> Result<Vec<HandBox>> {
        let model = self.model;
        let boxes: Vec<(BodyId, [Vec3; 8])> = model
            .bones
            .iter()
            .zip(&self.meshes)
            .filter(|(bone, _)| model.bodies[bone.body].parent.is_some())
            .map(|(bone, mesh)| {
                let (lo, hi) = bounds(mesh.positions.iter().copied());
                let corners = std::array::from_fn(|i| {
                    Vec3::new(
                        if i & 1 == 0 { lo.x } else { hi.x },
                        if i & 2 == 0 { lo.y } else { hi.y },
                        if i & 4 == 0 { lo.z } else { hi.z },
                    )
                });
                (bone.body, corners)
            })
            .collect();
        let mut sim = build_sim(self.scene, model, &self.meshes)?;
        let mut frames = Vec::with_capacity(self.frames);
        let _watching = stop.map(StopRequest::watching);
        for frame in 0..self.frames {
            if stop.is_some_and(|s| s.received().is_some()) {
                break;
            }
            if frame > 0 && sim.step_frame().is_err() {
                break;
            }
            let bodies = sim.snapshot().bodies;
            let points = boxes
                .iter()
                .flat_map(|(body, corners)| corners.iter().map(|c| bodies[body.index()].apply(*c)));
            frames.push(HandBox::around(
                points.chain([self.hand.centre]),
                &self.hand,
            ));
        }
        Ok(frames)
    }
}

/// What a clip's preset cameras frame, and for `framing: follow` the hand's box in each frame
/// simulated ahead.
pub struct ClipFraming {
    /// The box the preset cameras frame.
    pub framing: Framing,
    /// The hand's box in each frame (for `follow`; a fault may end it early).
    pub per_frame: Option<Vec<HandBox>>,
}

/// The simulator of `scene`: at rest, driven by its timeline, tracking its poses if any.
fn build_sim(scene: &Scene, model: &Model, meshes: &[Mesh]) -> Result<HandSim> {
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &scene.options,
        scene.timeline.clone(),
    )
    .with_context(|| format!("{}", model.source.display()))?;
    if let Some(targets) = &scene.targets {
        sim.track(targets.clone(), ControlParams::default())?;
    }
    Ok(sim)
}
