//! `hand-render SCENE`: simulate a scene, draw every frame to PNG, write telemetry.

use std::path::Path;

use anyhow::{Context, Result, bail};
use hand_model::Model;
use hand_model::frame::HandFrame;
use hand_render_gpu::{Framing, Gpu, HandGeometry, Renderer};
use hand_sim::{HandSim, SimParams};

use crate::cli::RunArgs;
use crate::frame_writer::{FrameWriter, frame_name};
use crate::model_source;
use crate::output::AtomicFile;
use crate::progress::Progress;
use crate::scene::Scene;
use crate::telemetry;

/// Room around the rest-pose bounding box for the fingers and wrist to move (mm each side).
const FRAMING_MARGIN: f32 = 40.0;

/// Runs a scene as the arguments say.
pub fn run(args: &RunArgs) -> Result<()> {
    let Some(scene_path) = &args.scene else {
        bail!("no scene given: run `hand-render SCENE.yaml -o DIR`, or see `hand-render --help`");
    };
    let model = model_source::load(&args.model)?;
    let scene = Scene::load(scene_path, &model)?;
    let meshes = hand_model::load_meshes(&model)?;
    let mut sim = HandSim::new(&model, &meshes, &SimParams::default(), &scene.options)?;
    let mut renderer = match (&args.output, args.no_render) {
        (_, true) => None,
        (Some(dir), false) => Some(FrameSink::new(
            dir, scene_path, &scene, &model, meshes, args,
        )?),
        (None, false) => bail!("say where the frames go with -o DIR, or pass --no-render"),
    };
    let mut telemetry = match &args.telemetry {
        Some(path) => {
            let mut file = AtomicFile::create(path)?;
            telemetry::write_header(file.writer(), &model)?;
            Some(file)
        }
        None => None,
    };
    let frames = scene.frame_count();
    let what = if renderer.is_some() {
        "rendering"
    } else {
        "simulating"
    };
    let mut progress = Progress::new(frames, args.quiet, what);
    for frame in 0..frames {
        if frame > 0 {
            sim.step_frame(&scene.timeline);
        }
        let snapshot = sim.snapshot();
        if let Some(file) = &mut telemetry {
            telemetry::write_row(file.writer(), frame, &snapshot)?;
        }
        if let Some(sink) = &mut renderer {
            let activations: Vec<f32> = snapshot.muscles.iter().map(|m| m.activation).collect();
            sink.draw(frame, snapshot.time, &snapshot.bodies, &activations)?;
        }
        progress.tick();
    }
    if let Some(sink) = &mut renderer {
        sink.writer.finish()?;
    }
    if let Some(file) = telemetry {
        file.commit()?;
    }
    progress.finish();
    Ok(())
}

/// The renderer, the camera track and the PNG writer of one run.
struct FrameSink {
    renderer: Renderer,
    cameras: hand_render_gpu::CameraTrack,
    writer: FrameWriter,
    dir: std::path::PathBuf,
}

impl FrameSink {
    fn new(
        dir: &Path,
        scene_path: &Path,
        scene: &Scene,
        model: &Model,
        meshes: Vec<hand_model::Mesh>,
        args: &RunArgs,
    ) -> Result<Self> {
        let gpu = Gpu::open(args.backend.into())?;
        let max = gpu.max_texture_size();
        let s = scene.render.settings;
        if s.width > max || s.height > max {
            let at = scene.render.resolution_at;
            return Err(hand_model::InputError::new(
                scene_path,
                at,
                "resolution",
                format!("[{}, {}] is beyond this adapter's texture limit: each side at most {max} pixels", s.width, s.height),
            )
            .into());
        }
        let geometry = HandGeometry::new(model, meshes);
        let (min, max) = geometry.rest_bounds();
        let framing = Framing {
            min: min - glam::Vec3::splat(FRAMING_MARGIN),
            max: max + glam::Vec3::splat(FRAMING_MARGIN),
            hand: HandFrame::of(model).map_err(anyhow::Error::msg)?,
        };
        let renderer = Renderer::new(gpu, geometry, s)?;
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
        Ok(Self {
            renderer,
            cameras: scene.render.camera_track(&framing),
            writer: FrameWriter::new(s.width, s.height),
            dir: dir.to_path_buf(),
        })
    }

    fn draw(
        &mut self,
        frame: usize,
        time: f32,
        bodies: &[hand_model::pose::RigidTransform],
        activations: &[f32],
    ) -> Result<()> {
        let camera = self.cameras.at(time);
        let pixels = self.renderer.render(bodies, activations, &camera)?;
        self.writer.write(self.dir.join(frame_name(frame)), pixels)
    }
}
