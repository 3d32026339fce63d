//! Regenerates `assets/hand/model.yaml` from `assets/hand/thesis-appendix-bc.txt`.
//!
//! Usage: `cargo run -p hand-tools --bin extract-model [APPENDIX.txt [OUT.yaml]]`.

use anyhow::{Context, Result, anyhow};
use hand_tools::{anatomy::Anatomy, appendix::Appendix, emit};

fn main() -> Result<()> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut args = std::env::args().skip(1);
    let input = args
        .next()
        .unwrap_or_else(|| format!("{root}/assets/hand/thesis-appendix-bc.txt"));
    let output = args
        .next()
        .unwrap_or_else(|| format!("{root}/assets/hand/model.yaml"));
    let text = std::fs::read_to_string(&input).with_context(|| format!("reading {input}"))?;
    let data = Appendix::parse(&text).map_err(|e| anyhow!("{input}: {e}"))?;
    let anatomy = Anatomy::derive(&data).map_err(|e| anyhow!("{input}: {e}"))?;
    let w = &anatomy.wrist;
    eprintln!(
        "{} bones, {} muscles, {} repairs; wrist centre {:?} (switch median {:?}), rms {:.3} mm",
        data.bones.len(),
        data.muscles.len(),
        data.repairs.len(),
        w.centre,
        w.switch_estimate,
        w.rms
    );
    std::fs::write(&output, emit::model_yaml(&data, &anatomy))
        .with_context(|| format!("writing {output}"))?;
    eprintln!("wrote {output}");
    Ok(())
}
