//! Previews beside a clip's frames: `contact_sheet.png` (a labelled grid of every Nth
//! frame), `preview.gif` (the clip scaled down) and `clip.mp4` (H.264 through ffmpeg).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, anyhow, bail};
use image::imageops::FilterType;
use image::{Delay, Frame};
use plotters::prelude::*;

use crate::file::OutputFile;
use crate::font::FAMILY;

/// The contact sheet's file name beside the frames.
pub const CONTACT_SHEET_NAME: &str = "contact_sheet.png";
/// The animated preview's file name beside the frames.
pub const GIF_NAME: &str = "preview.gif";
/// The video's file name beside the frames.
pub const MP4_NAME: &str = "clip.mp4";
/// Every file name the previews write beside the frames.
pub const PREVIEW_NAMES: [&str; 3] = [CONTACT_SHEET_NAME, GIF_NAME, MP4_NAME];

/// At most this many frames on a contact sheet: every Nth frame is taken to stay within it.
pub const SHEET_MAX_FRAMES: usize = 24;
/// Thumbnails per row of a contact sheet.
const SHEET_COLUMNS: usize = 6;
/// A thumbnail's width (pixels); its height keeps the frame's aspect.
const THUMB_WIDTH: u32 = 256;
/// Room under each thumbnail for its label (pixels).
const LABEL_HEIGHT: u32 = 24;
/// The GIF's width at most (pixels).
const GIF_MAX_WIDTH: u32 = 480;

/// The frames on disk to preview: `(frame number, path)`, ascending.
pub type FrameFiles = Vec<(usize, PathBuf)>;

/// Writes `dir/contact_sheet.png`: every Nth of `frames` (N chosen to keep at most
/// [`SHEET_MAX_FRAMES`]), each labelled with its frame number and time at `fps`.
pub fn contact_sheet(dir: &Path, frames: &FrameFiles, fps: f64) -> Result<()> {
    crate::font::register()?;
    let step = frames.len().div_ceil(SHEET_MAX_FRAMES).max(1);
    let picked: Vec<&(usize, PathBuf)> = frames.iter().step_by(step).collect();
    let Some((_, first)) = picked.first() else {
        bail!("no frames to put on a contact sheet");
    };
    let probe = crate::png_file::read(first)?;
    let thumb_h =
        (THUMB_WIDTH as f32 * probe.height() as f32 / probe.width() as f32).round() as u32;
    let columns = SHEET_COLUMNS.min(picked.len()) as u32;
    let rows = picked.len().div_ceil(SHEET_COLUMNS) as u32;
    let (w, h) = (columns * THUMB_WIDTH, rows * (thumb_h + LABEL_HEIGHT));
    let mut rgb = vec![0x1eu8; (w * h * 3) as usize];
    for (k, (index, path)) in picked.iter().enumerate() {
        let thumb = image::imageops::resize(
            &crate::png_file::read(path)?,
            THUMB_WIDTH,
            thumb_h,
            FilterType::Triangle,
        );
        let (x0, y0) = (
            (k as u32 % columns) * THUMB_WIDTH,
            (k as u32 / columns) * (thumb_h + LABEL_HEIGHT),
        );
        for (x, y, p) in thumb.enumerate_pixels() {
            let at = (((y0 + y) * w + x0 + x) * 3) as usize;
            rgb[at..at + 3].copy_from_slice(&p.0[..3]);
        }
        let label = format!("frame {index}  t = {:.3} s", *index as f64 / fps);
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.draw_text(
            &label,
            &TextStyle::from((FAMILY, 16).into_font()).color(&WHITE),
            ((x0 + 6) as i32, (y0 + thumb_h + 4) as i32),
        )
        .map_err(|e| anyhow!("labelling the contact sheet: {e}"))?;
        root.present()
            .map_err(|e| anyhow!("labelling the contact sheet: {e}"))?;
    }
    crate::frame_writer::write_rgb_png(&dir.join(CONTACT_SHEET_NAME), &rgb, w, h)
}

/// Writes `dir/preview.gif`: every one of `frames`, scaled to at most [`GIF_MAX_WIDTH`]
/// wide, looping, each shown for about 1/fps ([`gif_delays_cs`]: GIF keeps hundredths of a
/// second, so the delays alternate to keep the clip's duration).
pub fn gif(dir: &Path, frames: &FrameFiles, fps: f64) -> Result<()> {
    let mut file = OutputFile::create_in_output_dir(&dir.join(GIF_NAME))?;
    let writing = file.writing().to_path_buf();
    {
        let mut encoder = image::codecs::gif::GifEncoder::new_with_speed(file.writer(), 10);
        encoder
            .set_repeat(image::codecs::gif::Repeat::Infinite)
            .with_context(|| format!("cannot write {}", writing.display()))?;
        let delays = gif_delays_cs(frames.len(), fps);
        for ((_, path), centiseconds) in frames.iter().zip(delays) {
            let delay = Delay::from_numer_denom_ms(centiseconds * 10, 1);
            let mut img = crate::png_file::read(path)?;
            if img.width() > GIF_MAX_WIDTH {
                let h = (GIF_MAX_WIDTH as f32 * img.height() as f32 / img.width() as f32).round()
                    as u32;
                img = image::imageops::resize(&img, GIF_MAX_WIDTH, h.max(1), FilterType::Triangle);
            }
            encoder
                .encode_frame(Frame::from_parts(img, 0, 0, delay))
                .with_context(|| format!("cannot write {}", writing.display()))?;
        }
    }
    file.commit()
}

/// Each of `count` frames' delay at `fps`, in the hundredths of a second GIF keeps: frame `k`
/// lasts from `k / fps` to `(k + 1) / fps`, both rounded to a centisecond, so the delays
/// alternate (4 and 5 at 24 fps) and add up to the clip's `count / fps` to a centisecond. A
/// frame shorter than a centisecond gets none (fps over 100: players show it at the next).
pub fn gif_delays_cs(count: usize, fps: f64) -> Vec<u32> {
    let at = |k: usize| (k as f64 * 100.0 / fps).round() as u32;
    (0..count).map(|k| at(k + 1) - at(k)).collect()
}

/// Fails, before any work, unless `ffmpeg` runs.
pub fn check_ffmpeg() -> Result<()> {
    match Command::new("ffmpeg").arg("-version").output() {
        Ok(out) if out.status.success() => Ok(()),
        _ => bail!(
            "--mp4 encodes with ffmpeg, which is not on the PATH: install it (apt-get install ffmpeg) or leave out --mp4"
        ),
    }
}

/// Encodes the frames named by `printf_pattern` in `dir` into `dir/clip.mp4`: H.264, yuv420p
/// (what players expect; odd sizes are padded to even), at `fps`. Every frame of the clip must
/// be there.
pub fn mp4(dir: &Path, printf_pattern: &str, fps: f64) -> Result<()> {
    let target = dir.join(MP4_NAME);
    let partial = crate::file::partial_name(&target);
    let out = Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate"])
        .arg(format!("{fps}"))
        .args(["-start_number", "0", "-i"])
        .arg(dir.join(printf_pattern))
        .args([
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-f",
            "mp4",
        ])
        .arg(&partial)
        .output()
        .context("cannot run ffmpeg")?;
    if !out.status.success() {
        let _ = std::fs::remove_file(&partial);
        bail!(
            "ffmpeg could not encode {}: {}",
            target.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    std::fs::rename(&partial, &target).with_context(|| format!("cannot write {}", target.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gif_delays_add_up_to_the_clip_duration() {
        // 73 frames at 24 fps last 3.04 s; 31 at 30 fps, 1.03 s; 49 at 24, 2.04 s.
        for (count, fps, total) in [(73, 24.0, 304), (31, 30.0, 103), (49, 24.0, 204)] {
            let delays = gif_delays_cs(count, fps);
            assert_eq!(delays.len(), count);
            assert_eq!(
                delays.iter().sum::<u32>(),
                total,
                "{count} frames at {fps} fps"
            );
            let (lo, hi) = ((100.0 / fps).floor() as u32, (100.0 / fps).ceil() as u32);
            assert!(delays.iter().all(|d| (lo..=hi).contains(d)), "{delays:?}");
        }
        assert_eq!(gif_delays_cs(4, 25.0), [4, 4, 4, 4]);
        assert_eq!(gif_delays_cs(6, 24.0), [4, 4, 5, 4, 4, 4]);
    }
}
