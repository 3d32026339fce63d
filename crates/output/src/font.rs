//! The one typeface labels are drawn in (DejaVu Sans, shipped in `assets/fonts/` with its
//! licence), registered with plotters once, so no run depends on the machine's fonts.

use std::sync::OnceLock;

use anyhow::{Result, anyhow};

/// The family name plots and labels ask for.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the typeface (once; later calls return the first outcome).
pub fn register() -> Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, DEJAVU_SANS)
            .is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| anyhow!("the built-in DejaVu Sans font does not load"))
}
