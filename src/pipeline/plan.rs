//! One validated run: everything the simulator and the renderer need, checked against the
//! scene and the model before any output is touched or the GPU is opened.

use anyhow::{Context, Result};
use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::mesh::bounds;
use hand_model::pose::RigidTransform;
use hand_model::{BodyId, Mesh, Model, Skin};
use hand_render_gpu::camera::HAND_FOV_DEG;
use hand_render_gpu::follow::{ViewBox, follow};
use hand_render_gpu::{Camera, CameraTrack, Framing, HandBox, HandGeometry, SkinMode};
use hand_sim::{ControlParams, HandSim, PoseSnapshot, SimOptions, SimParams};

use crate::pipeline::signals::StopRequest;
use hand_scene::Scene;
use hand_scene::scene_render::FramingChoice;

/// Room around the rest-pose bounding box for the fingers and wrist to move (mm each side),
/// for `framing: arm`.
const FRAMING_MARGIN: f32 = 40.0;

/// Room around the clip's hand box, as a fraction of its size along each axis, each side,
/// for `framing: hand`: enough that no fingertip touches the frame's edge.
const HAND_MARGIN: f32 = 0.015;

/// Room around each frame's hand, as a fraction of its size in the picture, each side, for
/// `framing: follow`: a tenth, so a hand centred in the frame fills about 83 % of its width
/// or height, and a finger moving out of step with the smoothed camera stays in.
const FOLLOW_MARGIN: f32 = 0.1;

/// A run that has passed every check that needs no adapter.
pub struct RunPlan<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The model drawn (a right hand is the written model's mirror image).
    pub model: &'a Model,
    /// The model as written, which the simulator runs: a right hand moves as the mirror
    /// image of its left, exactly (its joint angles are the left's, bit for bit).
    written: &'a Model,
    /// Frames to produce.
    pub frames: usize,
    /// The simulator of the written model, at rest, driven by the scene's timeline.
    pub sim: HandSim,
    /// The drawn model's bone meshes, in bone order.
    pub meshes: Vec<Mesh>,
    /// The written model's bone meshes, where they differ from the drawn ones (a right hand):
    /// the simulator's masses and hulls come from them.
    written_meshes: Option<Vec<Mesh>>,
    /// The skin bound to the bodies, when the scene draws one.
    pub skin: Option<Skin>,
    /// The simulator's options: the scene's, with the fingertips' pulps in their collision
    /// hulls where the scene collides.
    sim_options: SimOptions,
    /// The hand's anatomical frame (cameras are placed by it).
    pub hand: HandFrame,
}

impl<'a> RunPlan<'a> {
    /// Checks `scene` against `written` (the model as written, which is simulated) and
    /// `model` (the one drawn: `written` itself, or its mirror image): meshes readable, the
    /// simulator buildable (every muscle's peak force and every joint's stiffness known), the
    /// hand's frame present.
    pub fn new(scene: &'a Scene, written: &'a Model, model: &'a Model) -> Result<Self> {
        let loaded = hand_model::load_meshes(written)?;
        let (meshes, written_meshes) = match &model.mirror {
            Some(mirror) => (
                loaded.iter().map(|m| mirror.mesh(m)).collect(),
                Some(loaded),
            ),
            None => (loaded, None),
        };
        let skin = match scene.render.settings.skin {
            SkinMode::Off => None,
            _ => hand_model::load_skin(model, &meshes)?,
        };
        let sim_meshes = written_meshes.as_ref().unwrap_or(&meshes);
        // A left hand simulates the skin it draws; a right hand's is the mirror image.
        let drawn_skin = skin.as_ref().filter(|_| model.mirror.is_none());
        let sim_options = sim_options(scene, written, sim_meshes, drawn_skin)?;
        let sim = build_sim(scene, &sim_options, written, sim_meshes)?;
        let hand = HandFrame::of(model).with_context(|| format!("{}", model.source.display()))?;
        Ok(Self {
            scene,
            model,
            written,
            frames: scene.frame_count(),
            sim,
            meshes,
            written_meshes,
            skin,
            sim_options,
            hand,
        })
    }

    /// What is drawn of the hand: its bones and muscle tubes, the tubes kept under the skin
    /// where the scene draws one.
    pub fn geometry(&self) -> HandGeometry {
        let geometry = HandGeometry::new(self.model, self.meshes.clone());
        match &self.skin {
            Some(skin) => geometry.with_skin(skin),
            None => geometry,
        }
    }

    /// The simulator's state, its bodies' motions as the drawn hand makes them.
    pub fn snapshot(&self) -> PoseSnapshot {
        let mut snapshot = self.sim.snapshot();
        self.drawn_motions(&mut snapshot.bodies);
        snapshot
    }

    /// The written model's body motions as the drawn model's (mirrored for a right hand).
    fn drawn_motions(&self, bodies: &mut [RigidTransform]) {
        if let Some(mirror) = &self.model.mirror {
            for body in bodies {
                *body = mirror.motion(body);
            }
        }
    }

    /// Where the camera stands in each frame. `arm`: the preset cameras frame the rest
    /// pose's bounds of the whole model plus room to move (`rest_bounds`). `hand`: a box
    /// along the hand's axes around every pose the clip takes (the scene simulated once
    /// ahead, so the camera does not pump), the forearm left to the frame's edge. `follow`:
    /// in such a pass, the hand's extent in each frame as the preset camera of its time
    /// sees it, which the camera follows (`hand_draw::follow`).
    pub fn shot(
        &self,
        choice: FramingChoice,
        rest_bounds: (Vec3, Vec3),
        stop: Option<&StopRequest>,
    ) -> Result<Shot> {
        let render = &self.scene.render;
        let (min, max) = rest_bounds;
        let arm = Framing::model_box(min, max, FRAMING_MARGIN, self.hand);
        if choice == FramingChoice::Arm {
            return Ok(Shot::Track(render.camera_track(&arm)));
        }
        let centre = self.hand.centre;
        if choice == FramingChoice::Hand {
            let corners = self.hand_points(box_corners);
            let mut clip = HandBox::around([centre], &self.hand);
            self.simulate_ahead(stop, |_, bodies| {
                let frame = HandBox::around(moved(bodies, &corners).chain([centre]), &self.hand);
                clip = clip.union(&frame);
            })?;
            let framing = Framing::from_hand_box(clip, HAND_MARGIN, self.hand);
            return Ok(Shot::Track(render.camera_track(&framing)));
        }
        // `follow`: the preset cameras' directions, which do not depend on what they frame,
        // at the hand's field of view.
        let aim = render.camera_track(&Framing {
            fov_deg: HAND_FOV_DEG,
            ..arm
        });
        let outlines = self.hand_points(outline_points);
        let fps = self.scene.options.fps as f32;
        let mut views = Vec::with_capacity(self.frames);
        self.simulate_ahead(stop, |frame, bodies| {
            let camera = aim.at(frame as f32 / fps);
            let view = ViewBox::around(moved(bodies, &outlines).chain([centre]), &camera);
            views.push(view.expect("the wrist centre at least"));
        })?;
        let s = &render.settings;
        let aspect = s.width as f32 / s.height as f32;
        Ok(Shot::Follow(follow(
            &aim,
            &views,
            FOLLOW_MARGIN,
            fps,
            aspect,
        )))
    }

    /// `points` of every bone of the hand (not on the forearm), with its body.
    fn hand_points(&self, points: fn(&Mesh) -> Vec<Vec3>) -> Vec<(BodyId, Vec<Vec3>)> {
        let model = self.model;
        model
            .bones
            .iter()
            .zip(&self.meshes)
            .filter(|(bone, _)| !model.is_forearm(bone.body))
            .map(|(bone, mesh)| (bone.body, points(mesh)))
            .collect()
    }

    /// Simulates the clip once ahead, handing `each` every frame's index and body motions. A
    /// fault ends the pass early (the run itself reports it), as a signal does.
    fn simulate_ahead(
        &self,
        stop: Option<&StopRequest>,
        mut each: impl FnMut(usize, &[RigidTransform]),
    ) -> Result<()> {
        let meshes = self.written_meshes.as_ref().unwrap_or(&self.meshes);
        let mut sim = build_sim(self.scene, &self.sim_options, self.written, meshes)?;
        let _watching = stop.map(StopRequest::watching);
        for frame in 0..self.frames {
            if stop.is_some_and(|s| s.received().is_some()) {
                break;
            }
            if frame > 0 && sim.step_frame().is_err() {
                break;
            }
            let mut bodies = sim.snapshot().bodies;
            self.drawn_motions(&mut bodies);
            each(frame, &bodies);
        }
        Ok(())
    }
}

/// `points` (each with the body it rides on) moved with the bodies at `bodies`.
fn moved<'a>(
    bodies: &'a [RigidTransform],
    points: &'a [(BodyId, Vec<Vec3>)],
) -> impl Iterator<Item = Vec3> + 'a {
    points.iter().flat_map(move |(body, points)| {
        let motion = bodies[body.index()];
        points.iter().map(move |p| motion.apply(*p))
    })
}

/// The eight corners of a mesh's bounding box (model axes).
fn box_corners(mesh: &Mesh) -> Vec<Vec3> {
    let (lo, hi) = bounds(mesh.positions.iter().copied());
    (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect()
}

/// Where the camera stands in each frame.
pub enum Shot {
    /// A track of keyframes (presets framing a fixed box, or explicit cameras).
    Track(CameraTrack),
    /// `framing: follow`: one camera per frame simulated ahead.
    Follow(Vec<Camera>),
}

impl Shot {
    /// The camera of `frame`, at `time`.
    pub fn camera(&self, frame: usize, time: f32) -> Camera {
        match self {
            Shot::Track(track) => track.at(time),
            // A fault in the pass ahead may have ended it before this frame.
            Shot::Follow(cameras) => cameras[frame.min(cameras.len().saturating_sub(1))],
        }
    }
}

/// A bone mesh's outline, for fitting a camera to it: its vertices farthest along the three
/// axes and the four diagonals each way (14 points; its convex hull's extremes along those
/// directions).
fn outline_points(mesh: &Mesh) -> Vec<Vec3> {
    let directions = [
        Vec3::X,
        Vec3::Y,
        Vec3::Z,
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(1.0, 1.0, -1.0),
        Vec3::new(1.0, -1.0, 1.0),
        Vec3::new(-1.0, 1.0, 1.0),
    ];
    directions
        .iter()
        .flat_map(|&d| [d, -d])
        .filter_map(|d| {
            mesh.positions
                .iter()
                .copied()
                .max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)))
        })
        .collect()
}

/// The scene's simulator options, with each fingertip's pulp (the written model's skin round
/// its distal phalanx) given its own collision hull when the scene collides: two pads then
/// meet skin to skin. A model without a skin collides with its bones alone.
/// `skin` is the written model's, where the caller has it already.
fn sim_options(
    scene: &Scene,
    written: &Model,
    meshes: &[Mesh],
    skin: Option<&Skin>,
) -> Result<SimOptions> {
    let mut options = scene.options.clone();
    if !options.collisions {
        return Ok(options);
    }
    let loaded = match skin {
        Some(_) => None,
        None => hand_model::load_skin(written, meshes)?,
    };
    if let Some(skin) = skin.or(loaded.as_ref()) {
        options.soft_tissue = skin.pulps(written);
    }
    Ok(options)
}

/// The simulator of `scene` with `options`: at rest, driven by its timeline, tracking its
/// poses if any.
fn build_sim(
    scene: &Scene,
    options: &SimOptions,
    model: &Model,
    meshes: &[Mesh],
) -> Result<HandSim> {
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        options,
        scene.timeline.clone(),
    )
    .with_context(|| format!("{}", model.source.display()))?;
    if let Some(targets) = &scene.targets {
        sim.track(targets.clone(), ControlParams::default())?;
    }
    Ok(sim)
}
