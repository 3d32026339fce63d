//! One scene of a run or a batch: read and check it, make sure its outputs spare its inputs,
//! execute it, then write the previews it asks for.

use std::path::Path;

use anyhow::{Result, bail};
use hand_model::diagnostic::read_text;

use crate::cli::RunArgs;
use crate::model_source::{self, LoadedModel};
use crate::pipeline::execute::{Outcome, execute};
use crate::pipeline::outputs::Outputs;
use crate::pipeline::overwrite_guard::FramesDir;
use crate::pipeline::signals::StopRequest;
use hand_output::manifest::{Manifest, sha256_hex};
use hand_scene::Scene;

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

/// Loads and runs one scene with the run's settings and `given` model (`--model`'s, or the
/// built-in one), or the model the scene's `model` key names where `--model` is not given;
/// returns how it ended and the clip's frame count.
pub fn run_scene(
    args: &RunArgs,
    given: &LoadedModel,
    job: &SceneJob,
    stop: &StopRequest,
) -> Result<(Outcome, usize)> {
    // Read once: parsed, and hashed for the manifest.
    let scene_text = read_text(job.scene, "scene file")?;
    let own = model_source::of_scene(&args.model, job.scene, &scene_text)?;
    let loaded = own.as_ref().unwrap_or(given);
    let model = &loaded.model;
    let hand = model_source::side_of_scene(&args.model, job.scene, &scene_text)?;
    let mut scene = Scene::parse(job.scene, &scene_text, model)?;
    check_outputs_spare_inputs(args, loaded, job, &scene)?;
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
        digests: [sha256_hex(scene_text.as_bytes()), loaded.sha256.clone()],
        label: job.label,
        exports: job.exports,
        plots: job.plots,
        legend: args.legend,
        bars: job.bars,
        resolution_flag: args.resolution.is_some(),
        hand,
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
    model: &LoadedModel,
    job: &SceneJob,
    scene: &Scene,
) -> Result<()> {
    let mut inputs = vec![("the scene file".to_string(), job.scene.to_path_buf())];
    if let Some(path) = &model.file {
        inputs.push(("the model file".to_string(), path.clone()));
    }
    inputs.extend(hand_model::mesh_files(&model.model));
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
    crate::pipeline::overwrite_guard::check(&outputs, &inputs, frames.as_ref())
}

/// The previews `args` ask for, from the frames the manifest in `dir` lists.
fn previews(args: &RunArgs, dir: &Path, fps: f64, clip_frames: usize) -> Result<()> {
    if !(args.contact_sheet || args.preview.is_some() || args.mp4) {
        return Ok(());
    }
    let manifest = Manifest::read(dir)?
        .ok_or_else(|| anyhow::anyhow!("{} has no manifest.json", dir.display()))?;
    let frames: hand_output::previews::FrameFiles = manifest
        .frames
        .iter()
        .map(|(i, e)| (*i, dir.join(&e.file)))
        .collect();
    if args.contact_sheet {
        hand_output::previews::contact_sheet(dir, &frames, fps)?;
    }
    if args.preview.is_some() {
        hand_output::previews::gif(dir, &frames, fps)?;
    }
    if args.mp4 {
        if frames.len() != clip_frames {
            bail!(
                "clip.mp4 needs every frame of the clip, and {} holds {} of {clip_frames}: render the rest (--skip-existing) first",
                dir.display(),
                frames.len()
            );
        }
        hand_output::previews::mp4(dir, &args.pattern.printf(), fps)?;
    }
    Ok(())
}
