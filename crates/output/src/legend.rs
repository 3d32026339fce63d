//! `--legend`: a small colour bar in the frame's lower right corner saying what the muscle
//! colours mean (the scene's `muscle_color`), on an opaque panel so it reads over any
//! background.

use anyhow::{Result, anyhow};
use hand_draw::colormap::{diverging, sequential};
use hand_draw::settings::linear_to_srgb;
use plotters::prelude::*;

use crate::font::FAMILY;
use hand_scene::muscle_color::{MuscleColor, STRAIN_AT_FULL_COLOUR};

/// The panel's width as a fraction of the frame's, and its bounds (pixels).
const WIDTH_FRACTION: f32 = 0.28;
const WIDTH_RANGE: (u32, u32) = (120, 420);
/// The panel's height per pixel of width.
const HEIGHT_PER_WIDTH: f32 = 0.22;
/// The panel's colour (sRGB): the default background, a shade lighter.
const PANEL: [u8; 3] = [0x2a, 0x2f, 0x37];

/// A colour map from [0, 1] along the bar.
type ColourMap = fn(f32) -> [f32; 3];

/// The colour bar of one colouring, drawn once and laid over every frame.
pub struct Legend {
    panel: Vec<u8>,
    size: (u32, u32),
}

/// Linear to sRGB, as the renderer's sRGB target encodes its colours.
fn to_srgb(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (linear_to_srgb(v.clamp(0.0, 1.0)) * 255.0).round() as u8)
}

impl Legend {
    /// The legend of `mode` for frames `width` pixels wide.
    pub fn new(mode: MuscleColor, width: u32) -> Result<Self> {
        crate::font::register()?;
        let w = ((width as f32 * WIDTH_FRACTION) as u32).clamp(WIDTH_RANGE.0, WIDTH_RANGE.1);
        let h = (w as f32 * HEIGHT_PER_WIDTH) as u32;
        let (title, low, high, map): (&str, String, String, ColourMap) = match mode {
            MuscleColor::Activation => ("activation", "0".into(), "1".into(), sequential),
            MuscleColor::Force => ("force / peak force", "0".into(), "1".into(), sequential),
            MuscleColor::Length => (
                "strain (shorter | longer)",
                format!("-{:.0} %", STRAIN_AT_FULL_COLOUR * 100.0),
                format!("+{:.0} %", STRAIN_AT_FULL_COLOUR * 100.0),
                |t| diverging(2.0 * t - 1.0),
            ),
            MuscleColor::Anatomy => anyhow::bail!(
                "--legend explains a colour map, and `muscle_color: anatomy` shows no quantity: \
                 use activation, force or length with it, or drop --legend"
            ),
        };
        let mut panel: Vec<u8> = PANEL
            .iter()
            .copied()
            .cycle()
            .take((w * h * 3) as usize)
            .collect();
        let margin = h / 8;
        let (bar_top, bar_bottom) = (h * 3 / 8, h * 5 / 8);
        for x in margin..w - margin {
            let rgb = to_srgb(map((x - margin) as f32 / (w - 2 * margin - 1) as f32));
            for y in bar_top..bar_bottom {
                let at = ((y * w + x) * 3) as usize;
                panel[at..at + 3].copy_from_slice(&rgb);
            }
        }
        {
            let root = BitMapBackend::with_buffer(&mut panel, (w, h)).into_drawing_area();
            let size = (h as f32 * 0.22).max(9.0) as u32;
            let style = TextStyle::from((FAMILY, size).into_font()).color(&WHITE);
            let text = |s: &str, x: u32, y: u32| {
                root.draw_text(s, &style, (x as i32, y as i32))
                    .map_err(|e| anyhow!("drawing the legend: {e}"))
            };
            text(title, margin, margin / 2)?;
            text(&low, margin, bar_bottom + margin / 2)?;
            let (tw, _) = root
                .estimate_text_size(&high, &style)
                .map_err(|e| anyhow!("drawing the legend: {e}"))?;
            text(
                &high,
                (w - margin).saturating_sub(tw),
                bar_bottom + margin / 2,
            )?;
            root.present()
                .map_err(|e| anyhow!("drawing the legend: {e}"))?;
        }
        Ok(Self {
            panel,
            size: (w, h),
        })
    }

    /// Lays the legend over `pixels` (RGBA8, `width` x `height`), opaque, in the lower right
    /// corner; a frame too small to hold it is left as it is.
    pub fn overlay(&self, pixels: &mut [u8], width: u32, height: u32) {
        let (w, h) = self.size;
        let margin = 8;
        if w + 2 * margin > width || h + 2 * margin > height {
            return;
        }
        let (x0, y0) = (width - w - margin, height - h - margin);
        for y in 0..h {
            for x in 0..w {
                let from = ((y * w + x) * 3) as usize;
                let to = (((y0 + y) * width + x0 + x) * 4) as usize;
                pixels[to..to + 3].copy_from_slice(&self.panel[from..from + 3]);
                pixels[to + 3] = 255;
            }
        }
    }
}
