//! Where drawn frames go: the renderer, the camera track, the PNG writer and the clip's
//! manifest.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glam::Vec3;
use hand_model::InputError;
use hand_model::diagnostic::InputErrorKind;
use hand_render_gpu::colormap::TENDON_PALE;
use hand_render_gpu::{Gpu, HandGeometry, RenderError, Renderer};
use hand_sim::PoseSnapshot;

use crate::pipeline::outputs::Outputs;
use crate::pipeline::painter::MusclePainter;
use crate::pipeline::plan::{RunPlan, Shot};
use crate::pipeline::printer::say;
use crate::pipeline::signals::StopRequest;
use hand_output::file::remove_stale_partials;
use hand_output::frame_pattern::FramePattern;
use hand_output::frame_writer::FrameWriter;
use hand_output::manifest::{ClipIdentity, FrameEntry, Manifest, sha256_hex};
use hand_scene::muscle_color::MuscleColor;
use hand_scene::scene_render::FramingChoice;

/// The renderer, the camera track and the PNG writer of one run, and its manifest.
pub struct FrameSink {
    renderer: Renderer,
    painter: MusclePainter,
    legend: Option<hand_output::legend::Legend>,
    size: (u32, u32),
    cameras: Shot,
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
    pub fn new(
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
            hand: plan.model.side().to_string(),
            adapter: info.name.clone(),
            backend: info.backend.to_string(),
            resolution: [s.width, s.height],
            msaa: s.msaa,
            fps: scene.options.fps,
            pattern: outputs.pattern.as_written().to_owned(),
        };
        let entries = frames_already_there(dir, outputs, &identity)?;
        let mut geometry = plan.geometry();
        if scene.render.muscle_color == MuscleColor::Anatomy {
            geometry = geometry.with_tendon_color(TENDON_PALE);
        }
        // The first line names what draws the clip.
        say(
            outputs,
            &format!("adapter: {} ({})", identity.adapter, identity.backend),
        );
        let cameras = shot(plan, outputs, geometry.rest_bounds(), stop)?;
        let renderer = open_renderer(gpu, geometry, plan, outputs)?;
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
        let pattern = outputs.pattern.clone();
        remove_stale_partials(dir, |name| pattern.matches(name));
        let sink = Self {
            renderer,
            painter: MusclePainter::new(plan.model, scene.render.muscle_color)?,
            legend: outputs
                .legend
                .then(|| hand_output::legend::Legend::new(scene.render.muscle_color, s.width))
                .transpose()?,
            size: (s.width, s.height),
            cameras,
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

    pub fn draw(&mut self, frame: usize, snapshot: &PoseSnapshot) -> Result<()> {
        let name = self.pattern.name(frame);
        let path = self.dir.join(&name);
        if self.skip_existing && path.is_file() {
            if self.intact_on_disk(frame, &name, &path)? {
                self.skipped += 1;
                return Ok(());
            }
            self.damaged += 1;
        }
        let camera = self.cameras.camera(frame, snapshot.time);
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
    pub fn close(&mut self) -> Result<f64> {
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

    /// The directory the frames go into.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// What `--skip-existing` did with the frames already on disk, a line each: how many were
    /// left, and how many were drawn again because they no longer matched the manifest.
    pub fn resume_notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        if self.skipped > 0 {
            notes.push(format!(
                "{} frames already on disk were left as they were",
                self.skipped
            ));
        }
        if self.damaged > 0 {
            notes.push(format!(
                "{} frames on disk did not match manifest.json (damaged or changed since) and were drawn again",
                self.damaged
            ));
        }
        notes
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

/// The frames of this clip a manifest in `dir` lists. Frames already there belong to this
/// clip, or a partial render (`--frames`, `--skip-existing`) must not mix them in; a full
/// render replaces the clip, so an unreadable manifest is only in the way of a partial one,
/// which must know what is there.
fn frames_already_there(
    dir: &Path,
    outputs: &Outputs,
    identity: &ClipIdentity,
) -> Result<BTreeMap<usize, FrameEntry>> {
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
            hand_output::manifest::MANIFEST_NAME
        );
    }
    Ok(match existing {
        Some(m) if partial => {
            identity.check_same_clip(&m.identity, dir)?;
            m.frames
        }
        Some(m) if m.identity == *identity => m.frames,
        _ => Default::default(),
    })
}

/// Where the camera stands in each frame, saying so when the clip is simulated ahead for it.
fn shot(
    plan: &RunPlan,
    outputs: &Outputs,
    rest_bounds: (Vec3, Vec3),
    stop: Option<&StopRequest>,
) -> Result<Shot> {
    let scene = plan.scene;
    // Explicit cameras need no framing, and so no pass ahead over the clip.
    let choice = if scene.render.uses_presets() {
        scene.render.framing
    } else {
        FramingChoice::Arm
    };
    if choice != FramingChoice::Arm {
        say(
            outputs,
            &format!(
                "framing: simulating the {} frames ahead to fit the camera to the hand",
                plan.frames
            ),
        );
    }
    plan.shot(choice, rest_bounds, stop)
}

/// The renderer of the clip: only the adapter knows its limits, so a frame too large for it is
/// the `--resolution` flag's error or the scene's `resolution` error.
fn open_renderer(
    gpu: Gpu,
    geometry: HandGeometry,
    plan: &RunPlan,
    outputs: &Outputs,
) -> Result<Renderer> {
    let s = plan.scene.render.settings;
    Renderer::new(gpu, geometry, plan.skin.as_ref(), s).map_err(|e| match e {
        too_large @ RenderError::FrameTooLarge { .. } if outputs.resolution_flag => {
            anyhow::anyhow!("--resolution {}x{}: {too_large}", s.width, s.height)
        }
        too_large @ RenderError::FrameTooLarge { .. } => InputError::new(
            outputs.scene_path,
            plan.scene.render.resolution_at,
            "resolution",
            too_large.to_string(),
        )
        .kind(InputErrorKind::Limit)
        .into(),
        other => anyhow::Error::from(other),
    })
}

/// Whether `dir` holds any file named by `pattern`.
fn has_frames(dir: &Path, pattern: &FramePattern) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .filter_map(|e| e.ok())
            .any(|e| pattern.matches(&e.file_name().to_string_lossy()))
    })
}
