//! `hand-render adapters`: what wgpu finds.

use std::io::Write;

use anyhow::Result;

/// Prints one line per adapter, or what to install when there is none.
pub fn run(out: &mut impl Write) -> Result<()> {
    let adapters = hand_render_gpu::list_adapters();
    if adapters.is_empty() {
        writeln!(
            out,
            "no adapters found; {}",
            hand_render_gpu::RenderError::NoAdapter(hand_render_gpu::BackendChoice::Auto)
        )?;
    }
    for a in adapters {
        writeln!(out, "{}\t{}\t{}", a.name, a.backend, a.device_type)?;
    }
    Ok(())
}
