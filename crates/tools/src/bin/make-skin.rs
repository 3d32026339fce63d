//! Regenerates the shipped skins: `assets/skin/skin.obj` for `assets/hand/model.yaml` (the
//! thesis hand) and `assets/skin/hand25.obj` for `assets/hand/hand25.yaml`, grown over the
//! thesis hand's (its 25 shared muscles as the thesis draws them, its own 23 added).
//!
//! Usage: `cargo run --release -p hand-tools --bin make-skin [MODEL.yaml OUT.obj [BASE.yaml]]`:
//! with no arguments both shipped skins; else `MODEL`'s skin, over `BASE`'s where given.
//! Prints the triangle counts and the enclosed volume.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use hand_model::Model;
use hand_tools::skin::generate_over;

fn main() -> Result<()> {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let args: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    match args.as_slice() {
        [] => {
            let thesis = root.join("assets/hand/model.yaml");
            make(&thesis, &root.join("assets/skin/skin.obj"), None)?;
            make(
                &root.join("assets/hand/hand25.yaml"),
                &root.join("assets/skin/hand25.obj"),
                Some(&thesis),
            )
        }
        [model, out] => make(model, out, None),
        [model, out, base] => make(model, out, Some(base)),
        _ => bail!("usage: make-skin [MODEL.yaml OUT.obj [BASE.yaml]]"),
    }
}

/// Writes the skin of the model at `model_path` to `out`, grown over the skin of the model
/// at `base` where one is given.
fn make(model_path: &Path, out: &Path, base: Option<&Path>) -> Result<()> {
    let model = Model::load(model_path)?;
    let meshes = hand_model::load_meshes(&model)?;
    let base = base.map(Model::load).transpose()?;
    let started = std::time::Instant::now();
    let skin = generate_over(&model, &meshes, base.as_ref())
        .with_context(|| model_path.display().to_string())?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(out, skin.obj(&model)).with_context(|| format!("writing {}", out.display()))?;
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
