//! One scene's run: simulate every frame, hand each listed one to the frame sink, write the
//! telemetry, the exports and the plots, and say how it ended.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use hand_sim::SimFault;

use crate::pipeline::outputs::Outputs;
use crate::pipeline::plan::RunPlan;
use crate::pipeline::progress::Progress;
use crate::pipeline::shortfall::Shortfall;
use crate::pipeline::signals::{Signal, StopRequest};
use crate::pipeline::sink::FrameSink;
use hand_output::export::Recording;
use hand_output::export::gltf::SkinExport;
use hand_output::frame_list::FrameList;
use hand_output::frame_pattern::FramePattern;
use hand_output::telemetry::Telemetry;
use hand_scene::Scene;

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

/// Simulates `scene` (and renders it, as `outputs` says). Every check that can fail
/// before the first frame runs before any output is touched; a simulation fault stops the
/// run with an error after the last good frame, with the telemetry up to that frame kept.
pub fn execute(
    scene: &Scene,
    model: &hand_model::Model,
    outputs: &Outputs,
    stop: Option<&StopRequest>,
) -> Result<Outcome> {
    let list = match outputs.frames {
        Some(text) => FrameList::parse(text, scene.frame_count())
            .map_err(|e| anyhow::anyhow!("{}: {e}", outputs.scene_path.display()))?,
        None => FrameList::all(scene.frame_count()),
    };
    let written = model;
    let drawn = written
        .as_side(outputs.hand)
        .with_context(|| format!("mirroring {}", written.source.display()))?;
    let model = drawn.as_ref();
    let mut plan = RunPlan::new(scene, written, model)?;
    if !scene.resting_joints.is_empty() {
        let joints: Vec<String> = scene
            .resting_joints
            .iter()
            .map(|j| format!("`{j}`"))
            .collect();
        eprintln!(
            "hand-render: warning: {}: the `poses_from` track has no column for {} of `{}`: they stay at rest",
            outputs.scene_path.display(),
            joints.join(", "),
            written.name
        );
    }
    let mut run = FrameLoop::open(scene, model, outputs, &mut plan, &list, stop)?;
    let _watching = stop.map(StopRequest::watching);
    match run.run(&mut plan, &list, stop)? {
        LoopEnd::AllFrames => run.complete(&plan, model, outputs),
        LoopEnd::Stopped { signal, frames } => {
            // The telemetry is dropped unwritten: the file is left as it was.
            run.end_early()?;
            Ok(Outcome::Interrupted { signal, frames })
        }
        LoopEnd::Unstable { frame, fault } => {
            if let Some(file) = run.telemetry.take() {
                file.commit()?;
            }
            run.end_early()?;
            Err(unstable(outputs, model, frame, &fault))
        }
    }
}

/// Why the frame loop ended.
enum LoopEnd {
    /// Every frame up to the last listed one is done.
    AllFrames,
    /// A signal asked to stop, after `frames` complete frames.
    Stopped { signal: Signal, frames: usize },
    /// The simulation went unstable stepping to `frame`.
    Unstable { frame: usize, fault: SimFault },
}

/// What the frame loop feeds: the frame sink, the telemetry, the recording for exports and
/// plots, the shortfall watch, and the progress and timings it reports.
struct FrameLoop {
    /// Frames simulated: from t = 0 to the last listed frame.
    frames: usize,
    sink: Option<FrameSink>,
    telemetry: Option<Telemetry>,
    recording: Option<Recording>,
    shortfall: Option<Shortfall>,
    progress: Progress,
    timings: Timings,
    started: Instant,
}

impl FrameLoop {
    /// Opens the run's outputs: the frame sink (adapter, renderer, output directory) and
    /// the telemetry (a `.partial` left by a killed run is truncated and removed with it).
    fn open(
        scene: &Scene,
        model: &hand_model::Model,
        outputs: &Outputs,
        plan: &mut RunPlan,
        list: &FrameList,
        stop: Option<&StopRequest>,
    ) -> Result<Self> {
        let sink = match outputs.frames_dir {
            Some(dir) => Some(FrameSink::new(dir, outputs, plan, stop)?),
            None => None,
        };
        let telemetry = match outputs.telemetry {
            Some(path) => Some(Telemetry::create(path, model, scene.targets.is_some())?),
            None => None,
        };
        let frames = list.last().map_or(0, |last| last + 1);
        let what = if sink.is_some() {
            "rendering"
        } else {
            "simulating"
        };
        let exports = outputs.exports.iter().any(Option::is_some) || outputs.plots.is_some();
        Ok(Self {
            frames,
            sink,
            telemetry,
            recording: exports.then(|| Recording::new(scene.options.fps)),
            shortfall: scene.targets.as_ref().map(|_| Shortfall::new(model.dof())),
            progress: Progress::new(frames, outputs.quiet, what, outputs.label, outputs.bars),
            timings: Timings {
                frames,
                ..Timings::default()
            },
            started: Instant::now(),
        })
    }

    /// Steps, records and draws every frame, until the last, a signal or a fault.
    fn run(
        &mut self,
        plan: &mut RunPlan,
        list: &FrameList,
        stop: Option<&StopRequest>,
    ) -> Result<LoopEnd> {
        for frame in 0..self.frames {
            if let Some(signal) = stop.and_then(StopRequest::received) {
                return Ok(LoopEnd::Stopped {
                    signal,
                    frames: frame,
                });
            }
            let t0 = Instant::now();
            if frame > 0
                && let Err(fault) = plan.sim.step_frame()
            {
                return Ok(LoopEnd::Unstable { frame, fault });
            }
            let snapshot = plan.snapshot();
            let targets = plan.sim.target_angles();
            self.timings.simulate += t0.elapsed().as_secs_f64();
            if let (Some(targets), Some(watch)) = (&targets, &mut self.shortfall) {
                let in_contact = plan.sim.joints_in_contact();
                watch.observe(snapshot.time, &snapshot.joint_angles, targets, &in_contact);
            }
            if let Some(file) = &mut self.telemetry {
                file.row(frame, &snapshot, targets.as_deref())?;
            }
            if let Some(r) = &mut self.recording {
                r.push(&snapshot, targets.as_deref());
            }
            if let Some(sink) = &mut self.sink
                && list.contains(frame)
            {
                let t1 = Instant::now();
                sink.draw(frame, &snapshot)?;
                self.timings.draw += t1.elapsed().as_secs_f64();
            }
            self.progress.tick();
        }
        Ok(LoopEnd::AllFrames)
    }

    /// Ends a run cut short: the frames in flight are written, with the manifest.
    fn end_early(mut self) -> Result<()> {
        if let Some(sink) = &mut self.sink {
            sink.close()?;
        }
        self.progress.abandon();
        Ok(())
    }

    /// Ends a complete run: the frames, the telemetry, the exports and the plots written,
    /// and what the run noticed said.
    fn complete(
        mut self,
        plan: &RunPlan,
        model: &hand_model::Model,
        outputs: &Outputs,
    ) -> Result<Outcome> {
        if let Some(sink) = &mut self.sink {
            self.timings.encode = sink.close()?;
            if outputs.frames.is_none() {
                warn_of_stale_frames(sink.dir(), &outputs.pattern, self.frames);
            }
            for note in sink.resume_notes() {
                self.progress.note(&note);
            }
        }
        if let Some(file) = self.telemetry {
            file.commit()?;
        }
        if let Some(r) = &self.recording {
            if let Some(path) = outputs.exports[0] {
                let skin = plan.skin.as_ref().map(|skin| SkinExport {
                    skin,
                    settings: &plan.scene.render.settings,
                });
                let tubes = plan.geometry().rest_tubes();
                hand_output::export::gltf::write(path, model, &plan.meshes, &tubes, skin, r)?;
            }
            if let Some(path) = outputs.exports[1] {
                hand_output::export::bvh::write(path, model, r)?;
            }
            if let Some(dir) = outputs.plots {
                hand_output::plots::write(dir, model, r)?;
            }
        }
        self.timings.total = self.started.elapsed().as_secs_f64();
        self.progress.finish();
        if let Some(watch) = self.shortfall {
            for warning in watch.warnings(model) {
                eprintln!(
                    "hand-render: warning: {}: {warning}",
                    outputs.scene_path.display()
                );
            }
        }
        Ok(Outcome::Complete(self.timings))
    }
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
            dir.join(outputs.pattern.name(last)).display()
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
fn warn_of_stale_frames(dir: &Path, pattern: &FramePattern, frames: usize) {
    let stale = (frames..)
        .take_while(|&i| dir.join(pattern.name(i)).exists())
        .count();
    if stale > 0 {
        eprintln!(
            "hand-render: warning: {} holds {stale} older frames after this clip ({} on); remove them before encoding a video",
            dir.display(),
            pattern.name(frames)
        );
    }
}
