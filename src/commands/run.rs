//! `hand-render SCENE`: simulate a scene, draw every frame to PNG, write telemetry; several
//! scenes, or a directory, make a batch.

use anyhow::{Result, bail};

use crate::cli::RunArgs;
use crate::model_source;
use crate::pipeline::execute::Outcome;
use crate::pipeline::scene_job::{SceneJob, run_scene};
use crate::pipeline::signals::StopRequest;

/// Runs the scene, or the batch of scenes, the arguments name; returns the exit code.
pub fn run(args: &RunArgs) -> Result<std::process::ExitCode> {
    if args.scenes.is_empty() {
        bail!("no scene given: run `hand-render SCENE.yaml -o DIR`, or see `hand-render --help`");
    }
    if args.mp4 {
        hand_output::previews::check_ffmpeg()?;
    }
    if (args.plots || args.contact_sheet || args.preview.is_some() || args.mp4)
        && (args.output.is_none() || args.no_render && !args.plots)
    {
        bail!(
            "--plots, --contact-sheet, --preview and --mp4 write beside the frames: give -o DIR (and render)"
        );
    }
    // Loaded (and so checked) before any work; a scene's own `model` key replaces it for
    // that scene, unless `--model` was given.
    let model = model_source::load_for_run(&args.model)?;
    let stop = StopRequest::listen()?;
    if args.scenes.len() > 1 || args.scenes[0].is_dir() {
        return crate::commands::batch::run(args, &model, &stop);
    }
    for (flag, path) in args.file_outputs() {
        if let Some(path) = path {
            hand_output::file::check_destination(flag, path)?;
        }
    }
    let scene_path = &args.scenes[0];
    let frames_dir = match (&args.output, args.no_render) {
        (_, true) => None,
        (Some(dir), false) => Some(dir.as_path()),
        (None, false) => bail!("say where the frames go with -o DIR, or pass --no-render"),
    };
    if let Some(dir) = frames_dir {
        hand_output::file::check_frames_dir(dir)?;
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
    let (outcome, clip_frames) = run_scene(args, &model, &job, &stop)?;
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
