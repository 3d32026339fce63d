//! The colours muscles are drawn in (linear RGB), from a value the caller chooses: a
//! sequential map for amounts in [0, 1] (activation, force as a fraction of peak) and a
//! diverging one for signed amounts in [-1, 1] (strain: shortening against lengthening).

use glam::Vec3;

/// A relaxed muscle, or none of its peak force: a calm slate blue.
pub const SEQUENTIAL_LOW: Vec3 = Vec3::new(0.20, 0.30, 0.50);
/// A fully active muscle, or all of its peak force: a saturated red.
pub const SEQUENTIAL_HIGH: Vec3 = Vec3::new(0.90, 0.02, 0.01);
/// Shortened as far as the map shows: a warm orange.
pub const DIVERGING_SHORT: Vec3 = Vec3::new(0.85, 0.25, 0.02);
/// At rest length: a pale neutral grey.
pub const DIVERGING_NEUTRAL: Vec3 = Vec3::new(0.55, 0.55, 0.55);
/// Lengthened as far as the map shows: a deep blue.
pub const DIVERGING_LONG: Vec3 = Vec3::new(0.02, 0.20, 0.75);

/// The anatomical colouring's muscle belly: a red-brown (sRGB about #8b3a2b).
pub const BELLY_RED_BROWN: [f32; 3] = [0.26, 0.042, 0.024];
/// The anatomical colouring's tendon: a pale ivory (sRGB about #e6dac6).
pub const TENDON_PALE: [f32; 3] = [0.79, 0.70, 0.56];

/// The colour of `t` in [0, 1] (clamped; NaN reads as 0).
pub fn sequential(t: f32) -> [f32; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    SEQUENTIAL_LOW.lerp(SEQUENTIAL_HIGH, t).to_array()
}

/// The colour of `s` in [-1, 1] (clamped; NaN reads as 0): negative towards
/// [`DIVERGING_SHORT`], positive towards [`DIVERGING_LONG`].
pub fn diverging(s: f32) -> [f32; 3] {
    let s = if s.is_nan() { 0.0 } else { s.clamp(-1.0, 1.0) };
    let end = if s < 0.0 {
        DIVERGING_SHORT
    } else {
        DIVERGING_LONG
    };
    DIVERGING_NEUTRAL.lerp(end, s.abs()).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_run_between_their_ends_and_clamp() {
        assert_eq!(sequential(0.0), SEQUENTIAL_LOW.to_array());
        assert_eq!(sequential(2.0), SEQUENTIAL_HIGH.to_array());
        assert_eq!(sequential(f32::NAN), SEQUENTIAL_LOW.to_array());
        assert_eq!(diverging(0.0), DIVERGING_NEUTRAL.to_array());
        assert_eq!(diverging(-5.0), DIVERGING_SHORT.to_array());
        assert_eq!(diverging(1.0), DIVERGING_LONG.to_array());
        // Shortening and lengthening are told apart: red dominates one side, blue the other.
        let (short, long) = (diverging(-0.5), diverging(0.5));
        assert!(short[0] > short[2] && long[2] > long[0]);
    }
}
