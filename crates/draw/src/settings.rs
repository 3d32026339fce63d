//! What a frame looks like: image size, samples, background, shadows, skin and floor.

/// What fills the image behind the hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Background {
    /// An sRGB colour.
    Color([u8; 3]),
    /// Alpha 0 (PNG with real alpha, for compositing).
    Transparent,
}

impl Background {
    /// The background as one pixel of the frame: RGBA8, sRGB colour, premultiplied by alpha
    /// (what the main pass's clear leaves in the colour target).
    pub fn pixel(self) -> [u8; 4] {
        match self {
            Self::Color([r, g, b]) => [r, g, b, 255],
            Self::Transparent => [0; 4],
        }
    }
}

/// How the skin is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkinMode {
    /// No skin: the anatomy alone.
    Off,
    /// An opaque skin hides the anatomy.
    Opaque,
    /// The anatomy shows through a skin of [`SKIN_OPACITY`].
    Translucent,
}

/// A translucent skin's opacity where it faces the camera; towards its outline it thickens
/// to 0.85, so the hand's shape reads while bones and muscles show through its faces (the
/// far side and the near together pass 42 % of the anatomy's light).
pub const SKIN_OPACITY: f32 = 0.35;

/// The default skin colour (sRGB): a neutral light skin tone.
pub const DEFAULT_SKIN_COLOR: [u8; 3] = [0xd9, 0xb0, 0x98];

/// Image settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel: 1 or 4.
    pub msaa: u32,
    /// The background.
    pub background: Background,
    /// Whether the key light casts shadows (a depth pass from the light each frame).
    pub shadows: bool,
    /// The skin, if any.
    pub skin: SkinMode,
    /// The skin's colour (sRGB).
    pub skin_color: [u8; 3],
    /// Whether a floor behind the hand catches its shadow (it needs `shadows`).
    pub floor: bool,
}

impl RenderSettings {
    /// Settings of `width` x `height` with `msaa` samples on `background`, the rest off.
    pub fn plain(width: u32, height: u32, msaa: u32, background: Background) -> Self {
        Self {
            width,
            height,
            msaa,
            background,
            shadows: false,
            skin: SkinMode::Off,
            skin_color: DEFAULT_SKIN_COLOR,
            floor: false,
        }
    }

    /// Whether a floor catches the key light's shadow.
    pub fn floor_shadow(&self) -> bool {
        self.floor && self.shadows
    }

    /// Whether a translucent skin casts into a shadow map of its own (so that it does not
    /// darken the bones it shows).
    pub fn skin_shadow_map(&self) -> bool {
        self.shadows && self.skin == SkinMode::Translucent
    }
}

/// An sRGB byte as a linear value.
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear value as sRGB in [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Turns premultiplied RGBA8 pixels (sRGB colour) into straight alpha, as PNG stores them:
/// each partly covered pixel's colour is divided by its coverage in linear space.
pub fn unpremultiply(pixels: &mut [u8]) {
    for px in pixels.chunks_exact_mut(4) {
        let a = px[3];
        if a == 0 || a == 255 {
            continue;
        }
        let alpha = f32::from(a) / 255.0;
        for c in &mut px[..3] {
            let straight = (srgb_to_linear(*c) / alpha).min(1.0);
            *c = (linear_to_srgb(straight) * 255.0).round() as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_unpremultiplies() {
        for c in [0u8, 1, 10, 100, 200, 255] {
            let back = (linear_to_srgb(srgb_to_linear(c)) * 255.0).round() as u8;
            assert_eq!(back, c);
        }
        // Half coverage of a linear 0.4 grey reads as 0.2 premultiplied; straight, 0.4 again.
        let premultiplied = (linear_to_srgb(0.2) * 255.0).round() as u8;
        let mut px = [premultiplied, premultiplied, premultiplied, 128];
        unpremultiply(&mut px);
        let straight = srgb_to_linear(px[0]);
        assert!((straight - 0.4).abs() < 0.01, "{straight}");
        assert_eq!(px[3], 128);
        let mut opaque = [10, 20, 30, 255];
        unpremultiply(&mut opaque);
        assert_eq!(opaque, [10, 20, 30, 255]);
    }
}
