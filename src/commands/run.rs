//! `hand-render SCENE`: simulate a scene, draw every frame to PNG, write telemetry.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use hand_model::InputError;
use hand_model::diagnostic::InputErrorKind;
use hand_render_gpu::{BackendChoice, CameraTrack, Gpu, HandGeometry, RenderError, Renderer};
use hand_sim::{PoseSnapshot, SimFault};

use crate::cli::RunArgs;
use crate::frame_writer::{FrameWriter, frame_name, is_frame_name};
use crate::model_source;
use crate::output::remove_stale_partials;
use crate::plan::RunPlan;
use crate::progress::Progress;
use crate::scene::Scene;
use crate::scene_render::FramingChoice;
use crate::shortfall::Shortfall;
use crate::signals::{Signal, StopRequest};
use crate::telemetry::Telemetry;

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
    /// Part of the adapter's name, to pick one.
    pub adapter: Option<&'a str>,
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

/// How a run ended, short of an error.
pub enum Outcome {
    /// Every frame was produced.
    Complete(Timings),
    /// A signal stopped it after `frames` complete frames.
    Interrupted {
        /// The signal.
        signal: Signal,
        /// Frames written (or simulated) before it.
        frames: usize,
    },
}

/// Runs a scene as the arguments say; returns the exit code.
pub fn run(args: &RunArgs) -> Result<std::process::ExitCode> {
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
        adapter: args.adapter.as_deref(),
        quiet: args.quiet,
    };
    let stop = StopRequest::listen()?;
    match execute(&scene, &model, &outputs, Some(&stop))? {
        Outcome::Complete(_) => Ok(std::process::ExitCode::SUCCESS),
        Outcome::Interrupted { signal, frames } => {
            let written = match frames_dir {
                Some(dir) if frames > 0 => format!(
                    "frames {} to {} are complete in {}",
                    frame_name(0),
                    frame_name(frames - 1),
                    dir.display()
                ),
                Some(_) => "no frame was complete".to_string(),
                None => format!("{frames} frames were simulated"),
            };
            let telemetry = match outputs.telemetry {
                Some(path) => format!("; {} was left as it was", path.display()),
                None => String::new(),
            };
            eprintln!(
                "hand-render: stopped by {} after {frames} of {} frames: {written}{telemetry}",
                signal.name(),
                scene.frame_count()
            );
            Ok(std::process::ExitCode::from(signal.exit_code()))
        }
    }
}

/// Simulates `scene` (and renders it, as `outputs` says). Every check that can fail
/// before the first frame runs before any output is touched; a simulation fault stops the
/// run with an error after the last good frame, with the telemetry up to that frame kept.
pub fn execute(
    scene: &Scene,
    model: &hand_model::Model,
    outputs: &Outputs,
    stop: Option<&StopRequest>,
) -> Result<Outcome> {
    let mut plan = RunPlan::new(scene, model)?;
    let mut sink = match outputs.frames_dir {
        Some(dir) => Some(FrameSink::new(dir, outputs, &mut plan, stop)?),
        None => None,
    };
    // A telemetry `.partial` left by a killed run is truncated by the new one and removed
    // with it.
    let mut telemetry = match outputs.telemetry {
        Some(path) => Some(Telemetry::create(path, model, scene.targets.is_some())?),
        None => None,
    };
    let frames = plan.frames;
    let what = if sink.is_some() {
        "rendering"
    } else {
        "simulating"
    };
    let mut progress = Progress::new(frames, outputs.quiet, what);
    if let Some(sink) = &sink {
        progress.note(&format!("adapter: {}", sink.adapter));
    }
    let mut timings = Timings {
        frames,
        ..Timings::default()
    };
    let mut shortfall = scene.targets.as_ref().map(|_| Shortfall::new(model.dof()));
    let started = Instant::now();
    for frame in 0..frames {
        if let Some(signal) = stop.and_then(StopRequest::received) {
            if let Some(sink) = &mut sink {
                sink.writer.finish()?;
            }
            progress.abandon();
            return Ok(Outcome::Interrupted {
                signal,
                frames: frame,
            });
        }
        let t0 = Instant::now();
        if frame > 0
            && let Err(fault) = plan.sim.step_frame()
        {
            if let Some(sink) = &mut sink {
                sink.writer.finish()?;
            }
            if let Some(file) = telemetry {
                file.commit()?;
            }
            progress.abandon();
            return Err(unstable(outputs, model, frame, &fault));
        }
        let snapshot = plan.sim.snapshot();
        let targets = plan.sim.target_angles();
        timings.simulate += t0.elapsed().as_secs_f64();
        if let (Some(targets), Some(watch)) = (&targets, &mut shortfall) {
            watch.observe(snapshot.time, &snapshot.joint_angles, targets);
        }
        if let Some(file) = &mut telemetry {
            file.row(frame, &snapshot, targets.as_deref())?;
        }
        if let Some(sink) = &mut sink {
            let t1 = Instant::now();
            sink.draw(frame, &snapshot)?;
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
    if let Some(watch) = shortfall {
        for warning in watch.warnings(model) {
            eprintln!(
                "hand-render: warning: {}: {warning}",
                outputs.scene_path.display()
            );
        }
    }
    Ok(Outcome::Complete(timings))
}

/// The error for a simulation that went unstable while stepping to `frame`.
fn unstable(
    outputs: &Outputs,
    model: &hand_model::Model,
    frame: usize,
    fault: &SimFault,
) -> anyhow::Error {
    let last = frame - 1;
    let kept = match outputs.frames_dir {
        Some(dir) => format!(
            "the last good frame written is {}",
            dir.join(frame_name(last)).display()
        ),
        None => format!("the last good frame is {last}"),
    };
    let telemetry = if outputs.telemetry.is_some() {
        format!("; the telemetry ends at frame {last}")
    } else {
        String::new()
    };
    anyhow::anyhow!(
        "{}: the simulation went unstable in frame {frame} (t = {:.4} s): {}; {kept}{telemetry}. \
         Lower the activations, gravity or Hill parameters that drive it",
        outputs.scene_path.display(),
        fault.time,
        fault.what.describe(model),
    )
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
    /// The adapter's name and backend.
    adapter: String,
}

impl FrameSink {
    /// Opens the adapter, checks the frame size against it, builds the renderer, and only
    /// then creates the output directory (clearing debris a killed run left there).
    fn new(
        dir: &Path,
        outputs: &Outputs,
        plan: &mut RunPlan,
        stop: Option<&StopRequest>,
    ) -> Result<Self> {
        let scene = plan.scene;
        let gpu = Gpu::open(outputs.backend, outputs.adapter)?;
        let s = scene.render.settings;
        let info = gpu.summary();
        let adapter = format!("{} ({})", info.name, info.backend);
        let geometry = HandGeometry::new(plan.model, plan.meshes.clone());
        // Explicit cameras need no framing, and so no pass ahead over the clip.
        let choice = if scene.render.uses_presets() {
            scene.render.framing
        } else {
            FramingChoice::Arm
        };
        if choice == FramingChoice::Hand && !outputs.quiet {
            eprintln!(
                "framing: simulating the {} frames ahead to fit the camera to the hand",
                plan.frames
            );
        }
        let framing = plan.framing(choice, geometry.rest_bounds(), stop)?;
        // Only the adapter knows its limits: a frame too large for it is the scene's
        // `resolution` error.
        let renderer = Renderer::new(gpu, geometry, s).map_err(|e| match e {
            too_large @ RenderError::FrameTooLarge { .. } => InputError::new(
                outputs.scene_path,
                scene.render.resolution_at,
                "resolution",
                too_large.to_string(),
            )
            .kind(InputErrorKind::Limit)
            .into(),
            other => anyhow::Error::from(other),
        })?;
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
        remove_stale_partials(dir, is_frame_name);
        Ok(Self {
            renderer,
            cameras: scene.render.camera_track(&framing),
            writer: FrameWriter::new(s.width, s.height),
            dir: dir.to_path_buf(),
            adapter,
        })
    }

    fn draw(&mut self, frame: usize, snapshot: &PoseSnapshot) -> Result<()> {
        let camera = self.cameras.at(snapshot.time);
        let activations: Vec<f32> = snapshot.muscles.iter().map(|m| m.activation).collect();
        let pixels = self
            .renderer
            .render(&snapshot.bodies, &activations, &camera)
            .with_context(|| format!("drawing frame {frame}"))?;
        self.writer.write(self.dir.join(frame_name(frame)), pixels)
    }
}
