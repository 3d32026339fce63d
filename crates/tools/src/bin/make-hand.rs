//! Regenerates `assets/hand/hand25.yaml`, the 25-degree hand (`--model hand25`), from the
//! thesis model `assets/hand/model.yaml` and MyoHand.
//!
//! Usage: `cargo run --release -p hand-tools --bin make-hand -- --myo-sim DIR [THESIS.yaml
//! [OUT.yaml]]`, with DIR the unpacked `myo_sim` folder of the `myo-sim` 0.2.3 wheel
//! (`pip download --no-deps myo-sim==0.2.3`).

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use hand_tools::hand25::{Sources, generate};

fn main() -> Result<()> {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let i = args
        .iter()
        .position(|a| a == "--myo-sim")
        .ok_or(anyhow!("give --myo-sim DIR (the unpacked myo_sim folder)"))?;
    let dir = PathBuf::from(args.get(i + 1).ok_or(anyhow!("--myo-sim needs a folder"))?);
    args.drain(i..i + 2);
    let mut args = args.into_iter();
    let thesis = args
        .next()
        .map_or(root.join("assets/hand/model.yaml"), PathBuf::from);
    let out = args
        .next()
        .map_or(root.join("assets/hand/hand25.yaml"), PathBuf::from);
    let sources = Sources::load(&thesis, &dir).with_context(|| thesis.display().to_string())?;
    let text = generate(&sources)?;
    hand_model::Model::from_yaml(&out, &text).context("the generated model does not load")?;
    std::fs::write(&out, text).with_context(|| format!("writing {}", out.display()))?;
    eprintln!("wrote {}", out.display());
    Ok(())
}
