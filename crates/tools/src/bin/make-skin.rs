//! Regenerates `assets/skin/skin.obj` for `assets/hand/model.yaml` and its bone meshes.
//!
//! Usage: `cargo run --release -p hand-tools --bin make-skin [MODEL.yaml [OUT.obj]]`.
//! Prints the triangle counts and the enclosed volume.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hand_model::Model;
use hand_tools::skin::generate;

fn main() -> Result<()> {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut args = std::env::args().skip(1);
    let model_path = args
        .next()
        .map_or(root.join("assets/hand/model.yaml"), PathBuf::from);
    let out = args
        .next()
        .map_or(root.join("assets/skin/skin.obj"), PathBuf::from);
    let model = Model::load(&model_path)?;
    let meshes = hand_model::load_meshes(&model)?;
    let started = std::time::Instant::now();
    let skin = generate(&model, &meshes).with_context(|| model_path.display().to_string())?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, skin.obj(&model)).with_context(|| format!("writing {}", out.display()))?;
    eprintln!(
        "wrote {} ({} triangles from {} out of surface nets; {:.0} cm^3 enclosed) in {:.1} s",
        out.display(),
        skin.mesh.indices.len() / 3,
        skin.raw_triangles,
        skin.volume / 1000.0,
        started.elapsed().as_secs_f32()
    );
    Ok(())
}
