//! `hand-render SCENE`: simulate a scene, draw every frame to PNG, write telemetry.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use hand_model::InputError;
use hand_model::diagnostic::InputErrorKind;
use hand_model::diagnostic::read_text;
use hand_render_gpu::colormap::TENDON_PALE;
use hand_render_gpu::{BackendChoice, CameraTrack, Gpu, HandGeometry, RenderError, Renderer};
use hand_sim::{PoseSnapshot, SimFault};

use crate::cli::RunArgs;
use crate::export::Recording;
use crate::frame_list::FrameList;
use crate::frame_pattern::FramePattern;
use crate::frame_writer::FrameWriter;
use crate::manifest::{ClipIdentity, FrameEntry, Manifest, sha256_hex};
use crate::model_source;
use crate::muscle_color::{MuscleColor, MusclePainter};
use crate::output::remove_stale_partials;
use crate::overwrite_guard::FramesDir;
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
    /// How frame files are named.
    pub pattern: FramePattern,
    /// `--frames`: the frames to render, as given; every frame when `None`.
    pub frames: Option<&'a str>,
    /// Leave frames of the same clip already on disk.
    pub skip_existing: bool,
    /// SHA-256 of the scene file and of the model file, for the manifest.
    pub digests: [String; 2],
    /// The scene's name in a batch's progress lines.
    pub label: Option<&'a str>,
    /// Where to export the clip as glTF and as BVH.
    pub exports: [Option<&'a Path>; 2],
    /// The directory to write `plots/` into, if plotting.
    pub plots: Option<&'a Path>,
    /// Draw the colour legend into every frame.
    pub legend: bool,
    /// The batch's progress bars, when it draws them on a terminal.
    pub bars: Option<&'a indicatif::MultiProgress>,
    /// Whether `--resolution` set the frame size (errors about it then name the flag, not the
    /// scene's `resolution`).
    pub resolution_flag: bool,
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

/// Runs the scene, or the batch of scenes, the arguments name; returns the exit code.
pub fn run(args: &RunArgs) -> Result<std::process::ExitCode> {
    if args.scenes.is_empty() {
        bail!("no scene given: run `hand-render SCENE.yaml -o DIR`, or see `hand-render --help`");
    }
    if args.mp4 {
        crate::previews::check_ffmpeg()?;
    }
    if (args.plots || args.contact_sheet || args.preview.is_some() || args.mp4)
        && (args.output.is_none() || args.no_render && !args.plots)
    {
        bail!(
            "--plots, --contact-sheet, --preview and --mp4 write beside the frames: give -o DIR (and render)"
        );
    }
    let (model, model_text) = model_source::load_with_text(&args.model)?;
    let model_sha256 = sha256_hex(model_text.as_bytes());
    let stop = StopRequest::listen()?;
    if args.scenes.len() > 1 || args.scenes[0].is_dir() {
        return crate::commands::batch::run(args, &model, &model_sha256, &stop);
    }
    for (flag, path) in args.file_outputs() {
        if let Some(path) = path {
            crate::output::check_destination(flag, path)?;
        }
    }
    let scene_path = &args.scenes[0];
    let frames_dir = match (&args.output, args.no_render) {
        (_, true) => None,
        (Some(dir), false) => Some(dir.as_path()),
        (None, false) => bail!("say where the frames go with -o DIR, or pass --no-render"),
    };
    if let Some(dir) = frames_dir {
        crate::output::check_frames_dir(dir)?;
    }
    let job = SceneJob {
        scene: scene_path,
        frames_dir,
        telemetry: args.telemetry.as_deref(),
        label: None,
        exports: [args.gltf.as_deref(), args.bvh.as_deref()],
        plots: args.output.as_deref().filter(|_| args.plots),
        bars: None,
    };
    let (outcome, clip_frames) = run_scene(args, &model, &model_sha256, &job, &stop)?;
    match outcome {
        Outcome::Complete(_) => Ok(std::process::ExitCode::SUCCESS),
        Outcome::Interrupted { signal, frames } => {
            let written = match frames_dir {
                Some(dir) if frames > 0 => format!(
                    "the frames up to {} are complete in {} (--skip-existing resumes)",
                    args.pattern.name(frames - 1),
                    dir.display()
                ),
                Some(_) => "no frame was complete".to_string(),
                None => format!("{frames} frames were simulated"),
            };
            let telemetry = match job.telemetry {
                Some(path) => format!("; {} was left as it was", path.display()),
                None => String::new(),
            };
            eprintln!(
                "hand-render: stopped by {} after {frames} of {clip_frames} frames: {written}{telemetry}",
                signal.name(),
            );
            Ok(std::process::ExitCode::from(signal.exit_code()))
        }
    }
}

/// One scene to run and where its results go.
pub struct SceneJob<'a> {
    /// The scene file.
    pub scene: &'a Path,
    /// The directory for its frames, if rendering.
    pub frames_dir: Option<&'a Path>,
    /// Its telemetry CSV, if any.
    pub telemetry: Option<&'a Path>,
    /// Its name in a batch's progress lines.
    pub label: Option<&'a str>,
    /// Where to export it as glTF and as BVH.
    pub exports: [Option<&'a Path>; 2],
    /// The directory to write its `plots/` into, if plotting.
    pub plots: Option<&'a Path>,
    /// The batch's progress bars, when it draws them on a terminal.
    pub bars: Option<&'a indicatif::MultiProgress>,
}

/// Loads and runs one scene with the run's settings; returns how it ended and the clip's
/// frame count.
pub fn run_scene(
    args: &RunArgs,
    model: &hand_model::Model,
    model_sha256: &str,
    job: &SceneJob,
    stop: &StopRequest,
) -> Result<(Outcome, usize)> {
    // Read once: parsed, and hashed for the manifest.
    let scene_text = read_text(job.scene, "scene file")?;
    let mut scene = Scene::parse(job.scene, &scene_text, model)?;
    check_outputs_spare_inputs(args, model, job, &scene)?;
    if let Some([width, height]) = args.resolution {
        scene.render.settings.width = width;
        scene.render.settings.height = height;
    }
    let outputs = Outputs {
        scene_path: job.scene,
        frames_dir: job.frames_dir,
        telemetry: job.telemetry,
        backend: args.backend.into(),
        adapter: args.adapter.as_deref(),
        quiet: args.quiet,
        pattern: args.pattern.clone(),
        frames: args.frames.as_deref(),
        skip_existing: args.skip_existing,
        digests: [sha256_hex(scene_text.as_bytes()), model_sha256.to_owned()],
        label: job.label,
        exports: job.exports,
        plots: job.plots,
        legend: args.legend,
        bars: job.bars,
        resolution_flag: args.resolution.is_some(),
    };
    let outcome = execute(&scene, model, &outputs, Some(stop))?;
    if let (Outcome::Complete(_), Some(dir)) = (&outcome, job.frames_dir) {
        previews(args, dir, scene.options.fps, scene.frame_count())?;
    }
    Ok((outcome, scene.frame_count()))
}

/// Fails before any work when one of `job`'s outputs would write over a file the run reads
/// (the scene, the model, a mesh, the captured track), over another output, or over a file
/// the render writes into its frames directory.
fn check_outputs_spare_inputs(
    args: &RunArgs,
    model: &hand_model::Model,
    job: &SceneJob,
    scene: &Scene,
) -> Result<()> {
    let mut inputs = vec![("the scene file".to_string(), job.scene.to_path_buf())];
    if let Some(path) = &args.model.model {
        inputs.push(("the model file".to_string(), path.clone()));
    }
    inputs.extend(hand_model::mesh_files(model));
    if let Some(path) = &scene.poses_from {
        inputs.push(("the scene's `poses_from` track".to_string(), path.clone()));
    }
    let outputs: Vec<(&str, &Path)> = [
        ("--telemetry", job.telemetry),
        ("--gltf", job.exports[0]),
        ("--bvh", job.exports[1]),
    ]
    .into_iter()
    .filter_map(|(flag, path)| path.map(|p| (flag, p)))
    .collect();
    let frames = job.frames_dir.map(|dir| FramesDir {
        dir,
        pattern: &args.pattern,
    });
    crate::overwrite_guard::check(&outputs, &inputs, frames.as_ref())
}

/// The previews `args` ask for, from the frames the manifest in `dir` lists.
fn previews(args: &RunArgs, dir: &Path, fps: f64, clip_frames: usize) -> Result<()> {
    if !(args.contact_sheet || args.preview.is_some() || args.mp4) {
        return Ok(());
    }
    let manifest = Manifest::read(dir)?
        .ok_or_else(|| anyhow::anyhow!("{} has no manifest.json", dir.display()))?;
    let frames: crate::previews::FrameFiles = manifest
        .frames
        .iter()
        .map(|(i, e)| (*i, dir.join(&e.file)))
        .collect();
    if args.contact_sheet {
        crate::previews::contact_sheet(dir, &frames, fps)?;
    }
    if args.preview.is_some() {
        crate::previews::gif(dir, &frames, fps)?;
    }
    if args.mp4 {
        if frames.len() != clip_frames {
            bail!(
                "clip.mp4 needs every frame of the clip, and {} holds {} of {clip_frames}: render the rest (--skip-existing) first",
                dir.display(),
                frames.len()
            );
        }
        crate::previews::mp4(dir, &args.pattern.printf(), fps)?;
    }
    Ok(())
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
    // The simulation runs from t = 0 to the last listed frame.
    let frames = list.last().map_or(0, |last| last + 1);
    let what = if sink.is_some() {
        "rendering"
    } else {
        "simulating"
    };
    let mut progress = Progress::new(frames, outputs.quiet, what, outputs.label, outputs.bars);
    let mut timings = Timings {
        frames,
        ..Timings::default()
    };
    let mut shortfall = scene.targets.as_ref().map(|_| Shortfall::new(model.dof()));
    let mut recording = (outputs.exports.iter().any(Option::is_some) || outputs.plots.is_some())
        .then(|| Recording::new(scene.options.fps));
    let started = Instant::now();
    let _watching = stop.map(StopRequest::watching);
    for frame in 0..frames {
        if let Some(signal) = stop.and_then(StopRequest::received) {
            if let Some(sink) = &mut sink {
                sink.close()?;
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
                sink.close()?;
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
        if let Some(r) = &mut recording {
            r.push(&snapshot, targets.as_deref());
        }
        if let Some(sink) = &mut sink
            && list.contains(frame)
        {
            let t1 = Instant::now();
            sink.draw(frame, &snapshot)?;
            timings.draw += t1.elapsed().as_secs_f64();
        }
        progress.tick();
    }
    if let Some(sink) = &mut sink {
        timings.encode = sink.close()?;
        if outputs.frames.is_none() {
            warn_of_stale_frames(&sink.dir, &outputs.pattern, frames);
        }
        if sink.skipped > 0 {
            progress.note(&format!(
                "{} frames already on disk were left as they were",
                sink.skipped
            ));
        }
        if sink.damaged > 0 {
            progress.note(&format!(
                "{} frames on disk did not match manifest.json (damaged or changed since) and were drawn again",
                sink.damaged
            ));
        }
    }
    if let Some(file) = telemetry {
        file.commit()?;
    }
    if let Some(r) = &recording {
        if let Some(path) = outputs.exports[0] {
            crate::export::gltf::write(path, model, &plan.meshes, r)?;
        }
        if let Some(path) = outputs.exports[1] {
            crate::export::bvh::write(path, model, r)?;
        }
        if let Some(dir) = outputs.plots {
            crate::plots::write(dir, model, r)?;
        }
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

/// The renderer, the camera track and the PNG writer of one run, and its manifest.
struct FrameSink {
    renderer: Renderer,
    painter: MusclePainter,
    legend: Option<crate::legend::Legend>,
    size: (u32, u32),
    cameras: CameraTrack,
    writer: FrameWriter,
    /// The frame the renderer is drawing: its index and file.
    drawing: Option<(usize, PathBuf)>,
    dir: PathBuf,
    pattern: FramePattern,
    /// What draws this clip.
    identity: ClipIdentity,
    /// The scene file as named, its frame count and this run's `--frames`, for the manifest.
    scene: String,
    clip_frames: usize,
    frame_list: String,
    /// The frames the manifest lists: those of the same clip already on disk, then ours.
    entries: std::collections::BTreeMap<usize, FrameEntry>,
    /// Leave listed frames that are already on disk.
    skip_existing: bool,
    /// How many were left.
    skipped: usize,
    /// How many were on disk but damaged or changed, and so drawn again.
    damaged: usize,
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
        let identity = ClipIdentity {
            program: format!("hand-render {}", env!("CARGO_PKG_VERSION")),
            scene_sha256: outputs.digests[0].clone(),
            model_sha256: outputs.digests[1].clone(),
            adapter: info.name.clone(),
            backend: info.backend.to_string(),
            resolution: [s.width, s.height],
            msaa: s.msaa,
            fps: scene.options.fps,
            pattern: outputs.pattern.printf(),
        };
        // Frames already there belong to this clip, or a partial render must not mix them in.
        let partial = outputs.frames.is_some() || outputs.skip_existing;
        // A full render replaces the clip, so an unreadable manifest is only in the way of a
        // partial one, which must know what is there.
        let existing = match Manifest::read(dir) {
            Ok(m) => m,
            Err(_) if !partial => None,
            Err(e) => return Err(e),
        };
        if outputs.skip_existing && existing.is_none() && has_frames(dir, &outputs.pattern) {
            bail!(
                "{} holds frames but no {} to show they are this clip's: render without \
                 --skip-existing to replace them",
                dir.display(),
                crate::manifest::MANIFEST_NAME
            );
        }
        let entries = match existing {
            Some(m) if partial => {
                identity.check_same_clip(&m.identity, dir)?;
                m.frames
            }
            Some(m) if m.identity == identity => m.frames,
            _ => Default::default(),
        };
        let mut geometry = HandGeometry::new(plan.model, plan.meshes.clone());
        if scene.render.muscle_color == MuscleColor::Anatomy {
            geometry = geometry.with_tendon_color(TENDON_PALE);
        }
        // Explicit cameras need no framing, and so no pass ahead over the clip.
        let choice = if scene.render.uses_presets() {
            scene.render.framing
        } else {
            FramingChoice::Arm
        };
        // The first line names what draws the clip.
        say(
            outputs,
            &format!("adapter: {} ({})", identity.adapter, identity.backend),
        );
        if choice == FramingChoice::Hand {
            say(
                outputs,
                &format!(
                    "framing: simulating the {} frames ahead to fit the camera to the hand",
                    plan.frames
                ),
            );
        }
        let framing = plan.framing(choice, geometry.rest_bounds(), stop)?;
        // Only the adapter knows its limits: a frame too large for it is the scene's
        // `resolution` error.
        let renderer =
            Renderer::new(gpu, geometry, plan.skin.as_ref(), s).map_err(|e| match e {
                too_large @ RenderError::FrameTooLarge { .. } if outputs.resolution_flag => {
                    anyhow::anyhow!("--resolution {}x{}: {too_large}", s.width, s.height)
                }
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
        let pattern = outputs.pattern.clone();
        remove_stale_partials(dir, |name| pattern.matches(name));
        let sink = Self {
            renderer,
            painter: MusclePainter::new(plan.model, scene.render.muscle_color)?,
            legend: outputs
                .legend
                .then(|| crate::legend::Legend::new(scene.render.muscle_color, s.width))
                .transpose()?,
            size: (s.width, s.height),
            cameras: scene.render.camera_track(&framing),
            writer: FrameWriter::new(s.width, s.height),
            drawing: None,
            dir: dir.to_path_buf(),
            pattern,
            identity,
            scene: outputs.scene_path.display().to_string(),
            clip_frames: plan.frames,
            frame_list: outputs.frames.unwrap_or("all").to_owned(),
            entries,
            skip_existing: outputs.skip_existing,
            skipped: 0,
            damaged: 0,
        };
        // Written before the first frame, so frames of a run killed outright can be resumed.
        sink.write_manifest()?;
        Ok(sink)
    }

    fn draw(&mut self, frame: usize, snapshot: &PoseSnapshot) -> Result<()> {
        let name = self.pattern.name(frame);
        let path = self.dir.join(&name);
        if self.skip_existing && path.is_file() {
            if self.intact_on_disk(frame, &name, &path)? {
                self.skipped += 1;
                return Ok(());
            }
            self.damaged += 1;
        }
        let camera = self.cameras.at(snapshot.time);
        let colors = self.painter.colors(snapshot);
        let drawn = self
            .renderer
            .submit(&snapshot.bodies, &colors, &camera)
            .with_context(|| format!("drawing frame {frame}"))?;
        let earlier = self.drawing.replace((frame, path));
        self.write(earlier, drawn)
    }

    /// Whether the file of `frame` at `path` (named `name`) is that frame whole: the bytes the
    /// manifest lists (by SHA-256), or, for a frame a killed run wrote after the manifest's
    /// last update, a PNG of the clip's size that decodes to the end (then listed now). A
    /// file damaged or changed on disk since is drawn again.
    fn intact_on_disk(&mut self, frame: usize, name: &str, path: &Path) -> Result<bool> {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        let sha256 = sha256_hex(&bytes);
        if let Some(listed) = self.entries.get(&frame) {
            return Ok(listed.sha256 == sha256);
        }
        let whole = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .is_ok_and(|png| (png.width(), png.height()) == self.size);
        if whole {
            let file = name.to_owned();
            self.entries.insert(frame, FrameEntry { file, sha256 });
        }
        Ok(whole)
    }

    /// Queues the frame `drawn` of `drawing` (index and file) for writing, with the legend.
    fn write(&mut self, drawing: Option<(usize, PathBuf)>, drawn: Option<Vec<u8>>) -> Result<()> {
        let (Some((frame, path)), Some(mut pixels)) = (drawing, drawn) else {
            return Ok(());
        };
        if let Some(legend) = &self.legend {
            legend.overlay(&mut pixels, self.size.0, self.size.1);
        }
        self.writer.write(frame, path, pixels)
    }

    /// Waits for the frames in flight, then writes the manifest of every frame on disk;
    /// returns the seconds spent encoding.
    fn close(&mut self) -> Result<f64> {
        let drawing = self.drawing.take();
        let last = drawing.as_ref().map_or(0, |d| d.0);
        // The frames already queued are written even when the last one failed.
        let queued = self
            .renderer
            .finish()
            .with_context(|| format!("drawing frame {last}"))
            .and_then(|drawn| self.write(drawing, drawn));
        let written = self.writer.finish()?;
        queued?;
        for (frame, sha256) in written.hashes {
            let file = self.pattern.name(frame);
            self.entries.insert(frame, FrameEntry { file, sha256 });
        }
        self.write_manifest()?;
        Ok(written.busy)
    }

    fn write_manifest(&self) -> Result<()> {
        Manifest {
            identity: self.identity.clone(),
            scene: self.scene.clone(),
            clip_frames: self.clip_frames,
            frame_list: self.frame_list.clone(),
            frames: self.entries.clone(),
        }
        .write(&self.dir)
    }
}

/// A progress line of its own (with the batch's scene label), unless quiet.
fn say(outputs: &Outputs, line: &str) {
    if outputs.quiet {
        return;
    }
    let line = match outputs.label {
        Some(l) => format!("[{l}] {line}"),
        None => line.to_owned(),
    };
    match outputs.bars {
        Some(bars) => {
            let _ = bars.println(line);
        }
        None => eprintln!("{line}"),
    }
}

/// Whether `dir` holds any file named by `pattern`.
fn has_frames(dir: &Path, pattern: &FramePattern) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .filter_map(|e| e.ok())
            .any(|e| pattern.matches(&e.file_name().to_string_lossy()))
    })
}
