//! `hand-render SCENE`: simulate a scene, draw every frame to PNG, write telemetry.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use hand_model::frame::HandFrame;
use hand_model::pose::RigidTransform;
use hand_model::{Mesh, Model};
use hand_render_gpu::{BackendChoice, CameraTrack, Framing, Gpu, HandGeometry, Renderer};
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

/// Where a run's results go.
pub struct Outputs<'a> {
    /// The scene file (for error messages).
    pub scene_path: &'a Path,
    /// The directory for PNG frames, if rendering.
    pub frames_dir: Option<&'a Path>,
    /// The telemetry CSV, if any.
    pub telemetry: Option<&'a Path>,
    /// The graphics API.
    pub backend: BackendChoice,
    /// No progress output.
    pub quiet: bool,
}

/// Wall time spent in each stage of a run (s).
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Frames produced.
    pub frames: usize,
    /// The whole frame loop, setup excluded.
    pub total: f64,
    /// Stepping the dynamics.
    pub simulate: f64,
    /// Building geometry, drawing and reading back.
    pub draw: f64,
    /// Encoding and writing PNGs (on the writer thread, overlapping the rest).
    pub encode: f64,
}

/// Runs a scene as the arguments say.
pub fn run(args: &RunArgs) -> Result<()> {
    let Some(scene_path) = &args.scene else {
        bail!("no scene given: run `hand-render SCENE.yaml -o DIR`, or see `hand-render --help`");
    };
    let model = model_source::load(&args.model)?;
    let scene = Scene::load(scene_path, &model)?;
    let frames_dir = match (&args.output, args.no_render) {
        (_, true) => None,
        (Some(dir), false) => Some(dir.as_path()),
        (None, false) => bail!("say where the frames go with -o DIR, or pass --no-render"),
    };
    let outputs = Outputs {
        scene_path,
        frames_dir,
        telemetry: args.telemetry.as_deref(),
        backend: args.backend.into(),
        quiet: args.quiet,
    };
    execute(&scene, &model, &outputs).map(|_| ())
}

/// Simulates `scene` (and renders it, as `outputs` says), returning the time of each stage.
pub fn execute(scene: &Scene, model: &Model, outputs: &Outputs) -> Result<Timings> {
    let meshes = hand_model::load_meshes(model)?;
    let mut sim = HandSim::new(model, &meshes, &SimParams::default(), &scene.options)?;
    let mut sink = match outputs.frames_dir {
        Some(dir) => Some(FrameSink::new(dir, outputs, scene, model, meshes)?),
        None => None,
    };
    let mut telemetry = match outputs.telemetry {
        Some(path) => {
            let mut file = AtomicFile::create(path)?;
            telemetry::write_header(file.writer(), model)?;
            Some(file)
        }
        None => None,
    };
    let frames = scene.frame_count();
    let what = if sink.is_some() {
        "rendering"
    } else {
        "simulating"
    };
    let mut progress = Progress::new(frames, outputs.quiet, what);
    let mut timings = Timings {
        frames,
        ..Timings::default()
    };
    let started = Instant::now();
    for frame in 0..frames {
        let t0 = Instant::now();
        if frame > 0 {
            sim.step_frame(&scene.timeline);
        }
        let snapshot = sim.snapshot();
        timings.simulate += t0.elapsed().as_secs_f64();
        if let Some(file) = &mut telemetry {
            telemetry::write_row(file.writer(), frame, &snapshot)?;
        }
        if let Some(sink) = &mut sink {
            let t1 = Instant::now();
            let activations: Vec<f32> = snapshot.muscles.iter().map(|m| m.activation).collect();
            sink.draw(frame, snapshot.time, &snapshot.bodies, &activations)?;
            timings.draw += t1.elapsed().as_secs_f64();
        }
        progress.tick();
    }
    if let Some(sink) = &mut sink {
        timings.encode = sink.writer.finish()?;
        warn_of_stale_frames(&sink.dir, frames);
    }
    if let Some(file) = telemetry {
        file.commit()?;
    }
    timings.total = started.elapsed().as_secs_f64();
    progress.finish();
    Ok(timings)
}

/// A longer clip rendered into the same directory before leaves frames past this one's end,
/// which `frame_%04d.png` readers would append. They are not ours to delete: say so.
fn warn_of_stale_frames(dir: &Path, frames: usize) {
    let stale = (frames..)
        .take_while(|&i| dir.join(frame_name(i)).exists())
        .count();
    if stale > 0 {
        eprintln!(
            "hand-render: warning: {} holds {stale} older frames after this clip ({} on); remove them before encoding a video",
            dir.display(),
            frame_name(frames)
        );
    }
}

/// The renderer, the camera track and the PNG writer of one run.
struct FrameSink {
    renderer: Renderer,
    cameras: CameraTrack,
    writer: FrameWriter,
    dir: PathBuf,
}

impl FrameSink {
    fn new(
        dir: &Path,
        outputs: &Outputs,
        scene: &Scene,
        model: &Model,
        meshes: Vec<Mesh>,
    ) -> Result<Self> {
        let gpu = Gpu::open(outputs.backend)?;
        let max = gpu.max_texture_size();
        let s = scene.render.settings;
        if s.width > max || s.height > max {
            return Err(hand_model::InputError::new(
                outputs.scene_path,
                scene.render.resolution_at,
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
        bodies: &[RigidTransform],
        activations: &[f32],
    ) -> Result<()> {
        let camera = self.cameras.at(time);
        let pixels = self.renderer.render(bodies, activations, &camera)?;
        self.writer.write(self.dir.join(frame_name(frame)), pixels)
    }
}
