//! `hand-render SCENE`: simulate a scene, write telemetry (and, with issue 4, frames).

use anyhow::{Result, bail};
use hand_sim::{HandSim, SimParams};

use crate::cli::RunArgs;
use crate::model_source;
use crate::output::AtomicFile;
use crate::progress::Progress;
use crate::scene::Scene;
use crate::telemetry;

/// Runs a scene as the arguments say.
pub fn run(args: &RunArgs) -> Result<()> {
    let Some(scene_path) = &args.scene else {
        bail!("no scene given: run `hand-render SCENE.yaml -o DIR`, or see `hand-render --help`");
    };
    let model = model_source::load(&args.model)?;
    let scene = Scene::load(scene_path, &model)?;
    if !args.no_render {
        bail!(
            "rendering frames is not built yet: pass --no-render (with --telemetry FILE to record the motion)"
        );
    }
    let meshes = hand_model::load_meshes(&model)?;
    let mut sim = HandSim::new(&model, &meshes, &SimParams::default(), &scene.options)?;
    let mut telemetry = match &args.telemetry {
        Some(path) => {
            let mut file = AtomicFile::create(path)?;
            telemetry::write_header(file.writer(), &model)?;
            Some(file)
        }
        None => None,
    };
    let frames = scene.frame_count();
    let mut progress = Progress::new(frames, args.quiet, "simulating");
    for frame in 0..frames {
        if frame > 0 {
            sim.step_frame(&scene.timeline);
        }
        if let Some(file) = &mut telemetry {
            telemetry::write_row(file.writer(), frame, &sim.snapshot())?;
        }
        progress.tick();
    }
    if let Some(file) = telemetry {
        file.commit()?;
    }
    progress.finish();
    Ok(())
}
