//! The part of a frame that anything is drawn in: a pixel rectangle around the projected
//! geometry. The main pass renders that rectangle alone, into targets of its size, and the
//! rest of the frame is filled with the background on the CPU. A hand fills a fifth to a
//! third of a framed shot, and on a software rasteriser the clear, the multisample resolve
//! and the readback cost by the pixel whether anything is drawn there or not (about a third
//! of a 1280x720 frame at 4x MSAA on lavapipe).
//!
//! The rectangle is a function of the frame alone (never of the frames before it), so a clip
//! rendered in chunks gives the same bytes as one rendered whole.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// Crop sides are whole multiples of this many pixels (or the frame's side), so the frames
/// of a clip share a few target sizes.
pub const CROP_STEP: u32 = 64;

/// Pixels kept beyond the projected geometry on each side: a multisampled edge's coverage
/// reaches into the next pixel, and rounding.
const MARGIN_PX: f32 = 2.0;

/// Clip-space `w` at or below which a point counts as at or behind the eye: its projection
/// bounds nothing, so the frame is not cropped.
const MIN_W: f32 = 1e-3;

/// A rectangle of a frame, in pixels from its top-left corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Crop {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Crop {
    /// The whole `width` x `height` frame.
    pub fn full(width: u32, height: u32) -> Self {
        Self {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// The rectangle of a `width` x `height` frame that holds every point of `points` as
    /// `view_proj` projects them, with a margin, its sides rounded up to [`CROP_STEP`]; the
    /// whole frame when a point lies at or behind the eye (or is not finite).
    pub fn around(
        points: impl IntoIterator<Item = Vec3>,
        view_proj: Mat4,
        width: u32,
        height: u32,
    ) -> Self {
        let size = Vec2::new(width as f32, height as f32);
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in points {
            let clip = view_proj * p.extend(1.0);
            if !(clip.w > MIN_W && clip.is_finite()) {
                return Self::full(width, height);
            }
            let ndc = clip.truncate().truncate() / clip.w;
            let pixel = Vec2::new(ndc.x + 1.0, 1.0 - ndc.y) * 0.5 * size;
            lo = lo.min(pixel);
            hi = hi.max(pixel);
        }
        let lo = (lo - MARGIN_PX).floor().clamp(Vec2::ZERO, size);
        let hi = (hi + MARGIN_PX).ceil().clamp(Vec2::ZERO, size);
        let (x, width) = span(lo.x, hi.x, width);
        let (y, height) = span(lo.y, hi.y, height);
        Self {
            x,
            y,
            width,
            height,
        }
    }

    /// The matrix that takes the clip space of the `width` x `height` frame to this
    /// rectangle's, so that `crop * view_proj` draws the rectangle's pixels as the frame has
    /// them.
    pub fn clip_from_frame(&self, width: u32, height: u32) -> Mat4 {
        let (w, h) = (width as f32, height as f32);
        let (cw, ch) = (self.width as f32, self.height as f32);
        let (x, y) = (self.x as f32, self.y as f32);
        // x_ndc' = x_ndc W / cw + (W - 2 x0 - cw) / cw; y_ndc' = y_ndc H / ch + (ch - H + 2 y0) / ch.
        Mat4::from_cols(
            Vec4::new(w / cw, 0.0, 0.0, 0.0),
            Vec4::new(0.0, h / ch, 0.0, 0.0),
            Vec4::Z,
            Vec4::new((w - 2.0 * x - cw) / cw, (ch - h + 2.0 * y) / ch, 0.0, 1.0),
        )
    }

    /// Whether this is the whole `width` x `height` frame.
    pub fn is_full(&self, width: u32, height: u32) -> bool {
        *self == Self::full(width, height)
    }

    /// The `width` x `height` frame (tightly packed RGBA8 rows, top row first): `background`
    /// everywhere but this rectangle, which holds `pixels` (its own rows, packed alike).
    pub fn place(&self, pixels: &[u8], background: [u8; 4], width: u32, height: u32) -> Vec<u8> {
        let row = width as usize * 4;
        let mut frame = background.repeat(width as usize * height as usize);
        let crop_row = self.width as usize * 4;
        for (r, source) in pixels.chunks_exact(crop_row).enumerate() {
            let start = (self.y as usize + r) * row + self.x as usize * 4;
            frame[start..start + crop_row].copy_from_slice(source);
        }
        frame
    }
}

/// The start and length along a side of `full` pixels of a span covering `lo..hi`, its length
/// a multiple of [`CROP_STEP`] (at least one step; at most `full`), centred on the covered
/// span where the side leaves room.
fn span(lo: f32, hi: f32, full: u32) -> (u32, u32) {
    let (lo, hi) = (lo as u32, (hi as u32).max(lo as u32));
    let length = (hi - lo).max(1).div_ceil(CROP_STEP) * CROP_STEP;
    let length = length.min(full);
    let slack = length - (hi - lo).min(length);
    let start = lo.saturating_sub(slack / 2).min(full - length);
    (start, length)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view_proj() -> Mat4 {
        glam::camera::rh::proj::directx::perspective(0.5, 16.0 / 9.0, 10.0, 2000.0)
            * glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 0.0, 500.0), Vec3::ZERO, Vec3::Y)
    }

    fn pixel(m: Mat4, p: Vec3, w: u32, h: u32) -> Vec2 {
        let c = m * p.extend(1.0);
        Vec2::new(c.x / c.w + 1.0, 1.0 - c.y / c.w) * 0.5 * Vec2::new(w as f32, h as f32)
    }

    #[test]
    fn a_crop_holds_its_points_where_the_frame_has_them() {
        let (w, h) = (1280, 720);
        let points = [
            Vec3::new(-40.0, -10.0, 0.0),
            Vec3::new(30.0, 25.0, 20.0),
            Vec3::new(10.0, -30.0, -40.0),
        ];
        let crop = Crop::around(points, view_proj(), w, h);
        assert!(crop.width.is_multiple_of(CROP_STEP) && crop.height.is_multiple_of(CROP_STEP));
        assert!(crop.width < w / 2 && crop.height < h / 2, "{crop:?}");
        let moved = crop.clip_from_frame(w, h) * view_proj();
        for p in points {
            let in_frame = pixel(view_proj(), p, w, h);
            let in_crop = pixel(moved, p, crop.width, crop.height);
            let offset = Vec2::new(crop.x as f32, crop.y as f32);
            assert!((in_crop + offset - in_frame).abs().max_element() < 1e-3);
            assert!(in_crop.min_element() >= MARGIN_PX, "{in_crop}");
            assert!(in_crop.x <= crop.width as f32 - MARGIN_PX);
            assert!(in_crop.y <= crop.height as f32 - MARGIN_PX);
        }
    }

    #[test]
    fn points_behind_the_eye_or_off_the_frame_are_bounded_by_the_frame() {
        let (w, h) = (640, 480);
        let behind = [Vec3::ZERO, Vec3::new(0.0, 0.0, 900.0)];
        assert!(Crop::around(behind, view_proj(), w, h).is_full(w, h));
        let wide = [Vec3::new(-5000.0, 0.0, 0.0), Vec3::new(5000.0, 1.0, 0.0)];
        let crop = Crop::around(wide, view_proj(), w, h);
        assert_eq!((crop.x, crop.width), (0, w), "{crop:?}");
        assert!(crop.height < h);
        let nothing = Crop::around([], view_proj(), w, h);
        assert_eq!((nothing.width, nothing.height), (CROP_STEP, CROP_STEP));
    }

    #[test]
    fn a_crop_is_placed_on_the_background() {
        let crop = Crop {
            x: 1,
            y: 2,
            width: 2,
            height: 1,
        };
        let frame = crop.place(&[1, 1, 1, 1, 2, 2, 2, 2], [9, 8, 7, 6], 4, 3);
        assert_eq!(frame.len(), 4 * 3 * 4);
        assert_eq!(&frame[..4], &[9, 8, 7, 6]);
        let row = 2 * 16;
        assert_eq!(
            &frame[row..row + 16],
            &[9, 8, 7, 6, 1, 1, 1, 1, 2, 2, 2, 2, 9, 8, 7, 6]
        );
    }
}
