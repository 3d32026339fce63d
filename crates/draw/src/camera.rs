//! Cameras: named presets that frame the hand (or the whole arm), explicit placements, and
//! keyframed tracks between them.

use glam::{Mat4, Quat, Vec3};
use hand_model::frame::HandFrame;
use hand_model::mesh::bounds;

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Where the camera is (mm, model coordinates).
    pub eye: Vec3,
    /// The point it looks at.
    pub target: Vec3,
    /// Which way is up in the image.
    pub up: Vec3,
    /// Vertical field of view (degrees).
    pub fov_deg: f32,
}

/// The named views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// From the back of the hand.
    Dorsal,
    /// From the palm side.
    Palmar,
    /// From the thumb side.
    Radial,
    /// From the little-finger side.
    Ulnar,
    /// From above the back of the hand, towards the thumb side, slightly from the fingers.
    ThreeQuarter,
}

impl Preset {
    /// Every preset with its name.
    pub const ALL: [(&'static str, Preset); 5] = [
        ("dorsal", Preset::Dorsal),
        ("palmar", Preset::Palmar),
        ("radial", Preset::Radial),
        ("ulnar", Preset::Ulnar),
        ("three-quarter", Preset::ThreeQuarter),
    ];

    /// The preset called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, p)| *p)
    }
}

/// The default vertical field of view of the presets (degrees).
pub const PRESET_FOV_DEG: f32 = 30.0;

/// The presets' field of view when they frame the hand (degrees): a longer lens, as a
/// product shot uses, so the near side of a close subject does not loom over the far side.
pub const HAND_FOV_DEG: f32 = 20.0;

/// What a preset camera must keep in view: the eight corners of a box, and the hand's
/// directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The box's corners (mm, model coordinates).
    pub corners: [Vec3; 8],
    /// The hand's anatomical directions.
    pub hand: HandFrame,
    /// The presets' vertical field of view (degrees).
    pub fov_deg: f32,
}

/// The eight corners of the box `centre + sum of (+-half[k]) axes[k]`.
fn box_corners(centre: Vec3, axes: [Vec3; 3], half: Vec3) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        centre
            + axes[0] * half.x * sign(1)
            + axes[1] * half.y * sign(2)
            + axes[2] * half.z * sign(4)
    })
}

/// A box along the hand's axes: `lo` and `hi` are coordinates along (long, dorsal, radial).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandBox {
    /// The low corner, along (long, dorsal, radial) (mm).
    pub lo: Vec3,
    /// The high corner.
    pub hi: Vec3,
    /// The hand's (long, dorsal, radial) directions.
    axes: [Vec3; 3],
}

impl HandBox {
    /// The box around `points` (a unit box at the origin when there are none).
    pub fn around(points: impl IntoIterator<Item = Vec3>, hand: &HandFrame) -> Self {
        let axes = [hand.long, hand.dorsal, hand.radial];
        let (lo, hi) = bounds(
            points
                .into_iter()
                .map(|p| Vec3::new(axes[0].dot(p), axes[1].dot(p), axes[2].dot(p))),
        );
        let (lo, hi) = if lo.x > hi.x {
            (Vec3::ZERO, Vec3::ONE)
        } else {
            (lo, hi)
        };
        Self { lo, hi, axes }
    }

    /// The box around both.
    pub fn union(&self, other: &Self) -> Self {
        Self {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
            axes: self.axes,
        }
    }

    /// The eight corners (model coordinates) of the box grown on every side by `margin`
    /// times its size along that axis.
    pub fn corners(&self, margin: f32) -> [Vec3; 8] {
        let (lo, hi, axes) = (self.lo, self.hi, self.axes);
        let half = (hi - lo) / 2.0 * (1.0 + 2.0 * margin);
        let mid = (lo + hi) / 2.0;
        box_corners(
            axes[0] * mid.x + axes[1] * mid.y + axes[2] * mid.z,
            axes,
            half,
        )
    }
}

impl Framing {
    /// The model-axes box from `min` to `max`, grown by `margin` (mm) on every side: the
    /// whole arm, for `framing: arm`.
    pub fn model_box(min: Vec3, max: Vec3, margin: f32, hand: HandFrame) -> Self {
        let (min, max) = (min - Vec3::splat(margin), max + Vec3::splat(margin));
        Self {
            corners: box_corners(
                (min + max) / 2.0,
                [Vec3::X, Vec3::Y, Vec3::Z],
                (max - min) / 2.0,
            ),
            hand,
            fov_deg: PRESET_FOV_DEG,
        }
    }

    /// The box along the hand's own axes (long, dorsal, radial) around `points`, grown on
    /// every side by `margin` times its size along that axis: for `framing: hand`, a box
    /// that follows the hand rather than the model's axes, so the hand fills the frame.
    pub fn hand_box(points: impl IntoIterator<Item = Vec3>, margin: f32, hand: HandFrame) -> Self {
        Self::from_hand_box(HandBox::around(points, &hand), margin, hand)
    }

    /// The framing of `hand_box` grown on every side by `margin` times its size.
    pub fn from_hand_box(hand_box: HandBox, margin: f32, hand: HandFrame) -> Self {
        Self {
            corners: hand_box.corners(margin),
            hand,
            fov_deg: HAND_FOV_DEG,
        }
    }

    /// The camera of `preset` for an image of aspect `width / height`, aimed at the box's
    /// centre and just far enough that all eight corners of the box are in the picture.
    pub fn camera(&self, preset: Preset, aspect: f32) -> Camera {
        let h = &self.hand;
        let towards = match preset {
            Preset::Dorsal => h.dorsal,
            Preset::Palmar => -h.dorsal,
            Preset::Radial => h.radial,
            Preset::Ulnar => -h.radial,
            Preset::ThreeQuarter => (h.dorsal * 0.75 + h.radial * 0.55 + h.long * 0.35).normalize(),
        };
        // The long axis runs across the image in every preset, so `up` is square to it and to
        // the line of sight, on the dorsal-radial side: tracks between presets keep the hand
        // level.
        let mut up = h.long.cross(towards).normalize();
        if up.dot(h.dorsal + h.radial) < 0.0 {
            up = -up;
        }
        let tan_v = (self.fov_deg.to_radians() / 2.0).tan();
        let tan_h = tan_v * aspect;
        let centre = self.corners.iter().copied().sum::<Vec3>() / 8.0;
        let right = towards.cross(up);
        let mut distance: f32 = 0.0;
        for corner in self.corners {
            let corner = corner - centre;
            // The corner's depth towards the camera plus what its offsets need at this fov.
            let depth = corner.dot(towards);
            distance = distance
                .max(depth + corner.dot(right).abs() / tan_h)
                .max(depth + corner.dot(up).abs() / tan_v);
        }
        Camera {
            eye: centre + towards * distance,
            target: centre,
            up,
            fov_deg: self.fov_deg,
        }
    }
}

impl Camera {
    /// The view-projection matrix (right-handed, depth 0..1) for an image of `aspect`.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        let distance = (self.eye - self.target).length().max(1.0);
        // Near and far around the subject, so depth precision goes where the hand is.
        let near = (distance * 0.2).max(1.0);
        let far = distance * 3.0;
        // Depth 0..1 (wgpu's clip space, as DirectX's).
        glam::camera::rh::proj::directx::perspective(self.fov_deg.to_radians(), aspect, near, far)
            * glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// The camera a fraction `s` (0..1) of the way from `self` to `other`: the eye swings
    /// around the target along the sphere (so a track between presets orbits), distance,
    /// target and field of view move linearly.
    pub fn towards(&self, other: &Camera, s: f32) -> Camera {
        let (a, b) = (self.eye - self.target, other.eye - other.target);
        let turn = Quat::from_rotation_arc(a.normalize(), b.normalize());
        let swing = Quat::IDENTITY.slerp(turn, s);
        let distance = a.length() + (b.length() - a.length()) * s;
        let target = self.target.lerp(other.target, s);
        Camera {
            eye: target + swing * a.normalize() * distance,
            target,
            up: (swing * self.up).lerp(other.up, s).normalize(),
            fov_deg: self.fov_deg + (other.fov_deg - self.fov_deg) * s,
        }
    }
}

/// Cameras at times, interpolated between and held outside.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraTrack {
    keys: Vec<(f32, Camera)>,
}

impl CameraTrack {
    /// A track through `keys` (time s, camera), sorted by time; at least one key.
    pub fn new(keys: Vec<(f32, Camera)>) -> Self {
        debug_assert!(!keys.is_empty());
        Self { keys }
    }

    /// The camera at time `t`.
    pub fn at(&self, t: f32) -> Camera {
        let first = self.keys[0];
        if t <= first.0 {
            return first.1;
        }
        for w in self.keys.windows(2) {
            let ((ta, a), (tb, b)) = (w[0], w[1]);
            if t <= tb {
                let s = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
                return a.towards(&b, s);
            }
        }
        self.keys[self.keys.len() - 1].1
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A hand along the model axes: long X, dorsal Z, radial Y.
    pub(crate) fn hand() -> HandFrame {
        HandFrame {
            centre: Vec3::ZERO,
            long: Vec3::X,
            dorsal: Vec3::Z,
            radial: Vec3::Y,
        }
    }

    fn framing() -> Framing {
        Framing::model_box(
            Vec3::new(-200.0, -50.0, -30.0),
            Vec3::new(200.0, 50.0, 30.0),
            0.0,
            hand(),
        )
    }

    #[test]
    fn a_hand_box_follows_the_hand_axes() {
        // Points along a tilted hand: the box is long along `long`, thin across.
        let tilted = HandFrame {
            centre: Vec3::ZERO,
            long: Vec3::new(1.0, 1.0, 0.0).normalize(),
            dorsal: Vec3::Z,
            radial: Vec3::new(-1.0, 1.0, 0.0).normalize(),
        };
        let points = (0..=10).map(|i| tilted.long * (i as f32 * 10.0));
        let f = Framing::hand_box(points, 0.0, tilted);
        let along: Vec<f32> = f.corners.iter().map(|c| c.dot(tilted.long)).collect();
        let across: Vec<f32> = f.corners.iter().map(|c| c.dot(tilted.radial)).collect();
        assert!(
            along
                .iter()
                .all(|a| (a - 0.0).abs() < 1e-3 || (a - 100.0).abs() < 1e-3)
        );
        assert!(across.iter().all(|a| a.abs() < 1e-3));
    }

    #[test]
    fn presets_look_at_the_centre_from_the_named_side() {
        let f = framing();
        let dorsal = f.camera(Preset::Dorsal, 16.0 / 9.0);
        assert!(dorsal.eye.z > 0.0 && dorsal.eye.x.abs() < 1e-3);
        let palmar = f.camera(Preset::Palmar, 1.0);
        assert!(palmar.eye.z < 0.0);
        // Seen from +z, the 400 mm long axis runs across: the near face (z = 30) just fits the
        // horizontal field of view.
        let tan_h = (PRESET_FOV_DEG / 2.0).to_radians().tan() * 16.0 / 9.0;
        assert!(
            (dorsal.eye.z - (30.0 + 200.0 / tan_h)).abs() < 1e-2,
            "{}",
            dorsal.eye.z
        );
        assert!(
            dorsal.up.dot(Vec3::X).abs() < 1e-6,
            "the long axis is level"
        );
    }

    #[test]
    fn a_track_orbits_between_keys() {
        let f = framing();
        let (a, b) = (f.camera(Preset::Radial, 1.0), f.camera(Preset::Ulnar, 1.0));
        let dorsal = f.camera(Preset::Dorsal, 1.0);
        let track = CameraTrack::new(vec![(0.0, a), (1.0, dorsal), (2.0, b)]);
        let mid = track.at(0.5);
        let (ra, rd, rm) = (
            a.eye - a.target,
            dorsal.eye - dorsal.target,
            mid.eye - mid.target,
        );
        assert!(
            (rm.length() - (ra.length() + rd.length()) / 2.0).abs() < 1e-2,
            "distance moves linearly"
        );
        assert!(
            (rm.angle_between(ra) - rd.angle_between(ra) / 2.0).abs() < 1e-3,
            "the eye swings around the target"
        );
        assert_eq!(track.at(-1.0), a);
        assert_eq!(track.at(5.0), b);
    }
}
