//! How the skin of a limb twists where one bone turns about its length beside another (the
//! radius about the ulna in pronation). Each cross-section turns about the joint's axis by the
//! child's share: a mean share that moves the two bones least against the skin, leaning round
//! the section towards the child's bone and away from the parent's, so that the skin over
//! each bone follows it as soft tissue does. A point that turns about the axis keeps its
//! distance `r` from it and its place along it, so a turn of `θ` times a share `w` that varies
//! round a section changes the section's area `1/2 ∮ r² dφ` by `θ/2 ∮ r² dw`, exactly; each
//! section's offsets from the axis are scaled by `1/sqrt(1 + θ s)` to give it back, `s` that
//! change per radian over the area ([`SkinTwist`]: the renderer's vertex shader does the same).
//!
//! A rigid turn per section (w constant) keeps the area but cannot hold both bones in full
//! supination: 80 mm down the forearm the ulna, 30 mm off the axis under 5.5 mm of skin,
//! leaves it past a 10 degree turn against the skin, the radius, 25 mm off under 16 mm, past
//! 37, and the range's end asks 70 (99.39 % of the bone vertices inside). The lean holds
//! 99.91 %; uncorrected, it grew the hand's skin by 10.8 % there and shrank it by 14.2 % in
//! full pronation (the thick side of each section stretched or compressed), and corrected by
//! 0.41 and 0.48 % (the blend turns a vertex by nearly, not exactly, its share of the angle).

use glam::Vec3;

use crate::Mesh;
use crate::pose::RigidTransform;

/// A twist joint's share of the child over its skin, sampled every [`TwistProfile::STEP_MM`]
/// along the axis.
#[derive(Clone, Debug)]
pub(super) struct TwistProfile {
    /// A point on the axis.
    origin: Vec3,
    /// The unit axis.
    axis: Vec3,
    /// Where along the axis (mm from `origin`) the first sample lies: the samples are centred
    /// on the two bones' extent, so that a mirrored hand (its axis the other way along the
    /// bones) samples the same sections.
    start: f32,
    /// One per sample.
    sections: Vec<Section>,
}

/// One cross-section of a [`TwistProfile`].
#[derive(Clone, Copy, Debug)]
struct Section {
    /// The child's mean share: `sum r^2` of the child's bone vertices over that of both, r
    /// their distance from the axis, each bone's vertices averaged (the least-squares turn of
    /// the two bones' surfaces).
    share: f32,
    /// The lean round the section: across the axis, towards the child's bone; a point whose
    /// offset from the axis has the unit direction `u` adds `lean . u` to `share`.
    lean: Vec3,
    /// The change of the section's area per radian of the joint, over its area.
    swell: f32,
}

impl TwistProfile {
    /// Sample spacing (mm) along the axis.
    const STEP_MM: f32 = 10.0;
    /// Passes of `[1, 2, 1] / 4` smoothing over the samples, so that the share has no step
    /// where one bone ends and the lean turns gently from one section to the next. With 4,
    /// the skin regenerated round the fingers' hulls turned one triangle over in full
    /// pronation, 70 mm from the elbow, where the lean's turn between two sections made the
    /// share change round the section faster than its cap (6 passes: still one); with 8, none
    /// on either skin, and full supination holds 99.90 % of the bone vertices inside (99.93
    /// on the skin before the hulls, where 4 passes held 99.91).
    const SMOOTHING_PASSES: usize = 8;
    /// The most any arc of a section may shorten at the end of the joint's range (the lean's
    /// steepest slope round the section times the range's larger end), as a fraction of its
    /// length. Measured on the 25-degree hand in full supination and pronation: 0.5 held
    /// 99.72 % of the bone vertices inside, 0.7 99.87, 0.75 99.91 with no triangle turned
    /// over; 0.78 turned one over in full pronation and 0.8 two.
    const MAX_COMPRESSION: f32 = 0.75;

    /// The profile of a joint about `axis` through `origin`, turning up to `reach` radians
    /// either way, between the bone vertices of the `child` and of the `parent` (rest
    /// positions), over `skin` (the closed skin at rest, whose sections it measures).
    pub(super) fn new(
        origin: Vec3,
        axis: Vec3,
        reach: f32,
        child: &[Vec3],
        parent: &[Vec3],
        skin: &Mesh,
    ) -> Option<Self> {
        let along = |v: Vec3| (v - origin).dot(axis);
        let (lo, hi) = child
            .iter()
            .chain(parent)
            .map(|&v| along(v))
            .fold((f32::MAX, f32::MIN), |(lo, hi), s| (lo.min(s), hi.max(s)));
        if lo > hi {
            return None;
        }
        let count = ((hi - lo) / Self::STEP_MM).ceil() as usize + 1;
        let start = 0.5 * (lo + hi) - 0.5 * (count - 1) as f32 * Self::STEP_MM;
        let mut profile = Self {
            origin,
            axis,
            start,
            sections: Vec::new(),
        };
        let (of_child, of_parent) = (profile.spread(child, count), profile.spread(parent, count));
        let mut shares: Vec<f32> = Vec::with_capacity(count);
        for (c, p) in of_child.iter().zip(&of_parent) {
            let share = match (c, p) {
                (Some(c), Some(p)) if c.0 + p.0 > 0.0 => c.0 / (c.0 + p.0),
                (Some(_), None) => 1.0,
                (None, Some(_)) => 0.0,
                _ => shares.last().copied().unwrap_or(0.0),
            };
            shares.push(share);
        }
        // The ends keep their values, so that past both bones the skin follows the one body
        // that reaches there (the hand's side of the wrist turns with the radius alone).
        smooth_inside(&mut shares);
        // The lean: towards the child's bone from the parent's, by as much as takes the share
        // to 0 over the parent's bone (the nearer bone's share), as steep as it may be.
        let steepest = Self::MAX_COMPRESSION / reach.max(1e-3);
        let mut leans: Vec<Vec3> = shares
            .iter()
            .zip(of_child.iter().zip(&of_parent))
            .map(|(&share, sides)| match sides {
                (Some((_, c)), Some((_, p))) => {
                    (*c - *p).normalize_or_zero() * share.max(1.0 - share).min(steepest)
                }
                _ => Vec3::ZERO,
            })
            .collect();
        smooth_inside(&mut leans);
        profile.sections = shares
            .into_iter()
            .zip(leans)
            .map(|(share, lean)| Section {
                share,
                lean,
                swell: 0.0,
            })
            .collect();
        for k in 0..count {
            let (change, area) = profile.area_change(start + k as f32 * Self::STEP_MM, skin);
            profile.sections[k].swell = if area > 0.0 { change / area } else { 0.0 };
        }
        Some(profile)
    }

    /// Per sample, the mean `r^2` of the vertices within half a step of it and their mean
    /// offset from the axis, or `None` where none lie.
    fn spread(&self, vertices: &[Vec3], count: usize) -> Vec<Option<(f32, Vec3)>> {
        let mut sums = vec![(0.0f32, Vec3::ZERO, 0usize); count];
        for &v in vertices {
            let (height, offset) = self.split(v);
            let k =
                (((height - self.start) / Self::STEP_MM).round().max(0.0) as usize).min(count - 1);
            sums[k].0 += offset.length_squared();
            sums[k].1 += offset;
            sums[k].2 += 1;
        }
        sums.into_iter()
            .map(|(r2, offset, n)| (n > 0).then(|| (r2 / n as f32, offset / n as f32)))
            .collect()
    }

    /// Over the outline of the skin's section at `height` (where the plane across the axis
    /// cuts its triangles, each cut run anticlockwise about the axis): `1/2 ∮ r² dw`, the
    /// change of its area per radian of the joint, and its area `1/2 ∮ r² dφ`.
    fn area_change(&self, height: f32, skin: &Mesh) -> (f32, f32) {
        let (mut change, mut area) = (0.0f32, 0.0f32);
        for t in skin.indices.chunks_exact(3) {
            let p = [t[0], t[1], t[2]].map(|i| skin.positions[i as usize]);
            let s = p.map(|v| self.split(v).0 - height);
            // Where the plane cuts the triangle's edges: two of them, or none.
            let mut cuts = [Vec3::ZERO; 3];
            let mut count = 0;
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                if (s[i] < 0.0) != (s[j] < 0.0) {
                    cuts[count] = p[i] + (p[j] - p[i]) * (s[i] / (s[i] - s[j]));
                    count += 1;
                }
            }
            if count != 2 {
                continue;
            }
            let [mut from, mut to, _] = cuts;
            let outward = (p[1] - p[0]).cross(p[2] - p[0]);
            if (to - from).dot(self.axis.cross(outward)) < 0.0 {
                std::mem::swap(&mut from, &mut to);
            }
            let (wf, wt) = (self.share(from), self.share(to));
            let (from, to) = (self.split(from).1, self.split(to).1);
            let r2 = 0.5 * (from.length_squared() + to.length_squared());
            change += 0.5 * r2 * (wt - wf);
            area += 0.5 * self.axis.dot(from.cross(to));
        }
        (change, area)
    }

    /// A point's height along the axis (mm from `origin`) and its offset across it.
    fn split(&self, p: Vec3) -> (f32, Vec3) {
        let d = p - self.origin;
        let height = d.dot(self.axis);
        (height, d - self.axis * height)
    }

    /// The sections either side of `p` along the axis and how far it lies from the first to
    /// the second, held at the ends.
    fn around(&self, p: Vec3) -> (Section, Section, f32) {
        let x = (self.split(p).0 - self.start) / Self::STEP_MM;
        let last = self.sections.len() - 1;
        let k = (x.max(0.0).floor() as usize).min(last);
        let t = (x - k as f32).clamp(0.0, 1.0);
        (self.sections[k], self.sections[(k + 1).min(last)], t)
    }

    /// The child's share at `p`: the mean and the lean at `p`'s angle round the axis,
    /// interpolated along it, within 0 and 1.
    pub(super) fn share(&self, p: Vec3) -> f32 {
        let direction = self.split(p).1.normalize_or_zero();
        let at = |s: Section| s.share + s.lean.dot(direction);
        let (a, b, t) = self.around(p);
        (at(a) + (at(b) - at(a)) * t).clamp(0.0, 1.0)
    }

    /// The swell of the section through `p` (its area's change per radian over its area).
    pub(super) fn swell(&self, p: Vec3) -> f32 {
        let (a, b, t) = self.around(p);
        a.swell + (b.swell - a.swell) * t
    }

    /// The skin's correction for this joint: each vertex's swell.
    pub(super) fn correction(&self, parent: usize, child: usize, skin: &Mesh) -> SkinTwist {
        SkinTwist {
            parent: parent as u32,
            child: child as u32,
            origin: self.origin,
            axis: self.axis,
            swell: skin.positions.iter().map(|&p| self.swell(p)).collect(),
        }
    }
}

/// What keeps the area of the skin's sections over a twist joint (the forearm's): each
/// vertex's offset from the joint's axis, at rest, scaled by `1/sqrt(1 + θ s)` before the
/// skin is blended, θ the joint's angle and `s` the vertex's swell. The renderer's vertex
/// shader does the same with the swell as a vertex attribute.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinTwist {
    /// The body the joint turns (the radius).
    pub child: u32,
    /// The body it turns on (the ulna).
    pub parent: u32,
    /// A point on the joint's axis, at rest.
    pub origin: Vec3,
    /// The unit axis, at rest.
    pub axis: Vec3,
    /// Per skin vertex, its section's change of area per radian of the joint, over the area
    /// (0 off the joint's sections).
    pub swell: Vec<f32>,
}

impl SkinTwist {
    /// The least `1 + θ s` the scale is taken of, so that no section is blown up more than
    /// twice (on the 25-degree hand it falls to 0.69 in full pronation).
    pub const LEAST_AREA: f32 = 0.25;

    /// The joint's angle (radians about `axis`) in `bodies`: the child's turn against the
    /// parent.
    pub fn angle(&self, bodies: &[RigidTransform]) -> f32 {
        let (parent, child) = (bodies[self.parent as usize], bodies[self.child as usize]);
        let q = parent.rotation.inverse() * child.rotation;
        2.0 * Vec3::new(q.x, q.y, q.z).dot(self.axis).atan2(q.w)
    }

    /// Rest position `p` of vertex `v` with its section's area kept at `angle`.
    pub fn rest_position(&self, v: usize, p: Vec3, angle: f32) -> Vec3 {
        let growth = 1.0 + angle * self.swell[v];
        if growth == 1.0 {
            return p;
        }
        let d = p - self.origin;
        let along = self.axis * d.dot(self.axis);
        self.origin + along + (d - along) / growth.max(Self::LEAST_AREA).sqrt()
    }
}

/// Smooths a sequence by `[1, 2, 1] / 4` [`TwistProfile::SMOOTHING_PASSES`] times, its two
/// ends held.
fn smooth_inside<T>(values: &mut [T])
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>,
{
    for _ in 0..TwistProfile::SMOOTHING_PASSES {
        let previous = values.to_vec();
        for k in 1..values.len().saturating_sub(1) {
            values[k] = previous[k - 1] * 0.25 + previous[k] * 0.5 + previous[k + 1] * 0.25;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::TAU;

    use super::*;
    use crate::mesh::ring_strip_indices;

    /// Along x: the parent's bone 10 mm off the axis over 0-100 mm; the child's on the axis at
    /// 0, 10 mm off it on the other side at 100 and alone to 120 (the ulna and the radius).
    fn bones() -> (Vec<Vec3>, Vec<Vec3>) {
        let ring = |s: f32, offset: f32| {
            (0..8).map(move |k| {
                let a = k as f32 * std::f32::consts::FRAC_PI_4;
                Vec3::new(s, offset + a.cos(), a.sin())
            })
        };
        let child = (0..=24)
            .flat_map(|k| {
                let s = k as f32 * 5.0;
                ring(s, -10.0 * (s / 100.0).min(1.0))
            })
            .collect();
        let parent = (0..=20).flat_map(|k| ring(k as f32 * 5.0, 10.0)).collect();
        (child, parent)
    }

    /// An elliptic tube round the bones, its centre off the axis, in rings every 2 mm from -10
    /// to 130 mm of `SIDES` vertices, anticlockwise about x.
    const SIDES: usize = 64;
    fn tube_ring(s: f32) -> Vec<Vec3> {
        (0..SIDES)
            .map(|k| {
                let a = k as f32 * TAU / SIDES as f32;
                Vec3::new(s, 6.0 + 30.0 * a.cos(), 4.0 + 20.0 * a.sin())
            })
            .collect()
    }
    fn tube() -> Mesh {
        let rings = 71;
        let positions = (0..rings)
            .flat_map(|r| tube_ring(-10.0 + 2.0 * r as f32))
            .collect();
        let mut indices = Vec::new();
        ring_strip_indices(0, rings, SIDES, &mut indices);
        Mesh::from_triangles(positions, indices)
    }

    fn profile() -> TwistProfile {
        let (child, parent) = bones();
        TwistProfile::new(Vec3::ZERO, Vec3::X, 1.5, &child, &parent, &tube()).unwrap()
    }

    /// The mean share at `s` along the axis: the share where the lean adds nothing, across the
    /// line from the parent's bone (+y) to the child's (-y).
    fn mean_share(profile: &TwistProfile, s: f32) -> f32 {
        let side = |z: f32| profile.share(Vec3::new(s, 0.0, z));
        0.5 * (side(25.0) + side(-25.0))
    }

    #[test]
    fn a_twist_turns_the_skin_from_the_parent_to_the_child_along_the_axis() {
        let profile = profile();
        let at = |s: f32| mean_share(&profile, s);
        assert!(at(-10.0) < 0.05 && at(0.0) < 0.05, "{}", at(0.0));
        // Half way the child's bone is 5 mm off the axis, the parent's 10: the share that
        // moves them least against the skin is 5^2 / (5^2 + 10^2) (each ring 1 mm round).
        assert!((at(50.0) - 26.0 / 127.0).abs() < 0.02, "{}", at(50.0));
        assert!((at(120.0) - 1.0).abs() < 1e-6 && (at(150.0) - 1.0).abs() < 1e-6);
        let samples: Vec<f32> = (0..=24).map(|k| at(k as f32 * 5.0)).collect();
        assert!(
            samples.windows(2).all(|w| w[1] >= w[0] - 1e-6),
            "{samples:?}"
        );
    }

    #[test]
    fn the_skin_over_each_bone_turns_further_with_it_and_its_sections_keep_their_area() {
        let profile = profile();
        // Half way, the skin on the child's side (-y) follows it more than the parent's (+y).
        let child_side = profile.share(Vec3::new(50.0, -24.0, 4.0));
        let parent_side = profile.share(Vec3::new(50.0, 36.0, 4.0));
        assert!(
            child_side > parent_side + 0.2,
            "{child_side} against {parent_side}"
        );
        let area = |ring: &[Vec3]| {
            0.5 * (0..ring.len())
                .map(|k| {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    a.y * b.z - b.y * a.z
                })
                .sum::<f32>()
        };
        // Each section turned by its points' shares of 1.2 radians either way: the lean alone
        // changes its area, the swell's scale gives it back.
        let tube = tube();
        let twist = profile.correction(0, 1, &tube);
        for angle in [-1.2f32, 1.2] {
            for s in [20.0, 50.0, 80.0] {
                let first = ((s + 10.0) / 2.0) as usize * SIDES;
                let rest = tube_ring(s);
                let turned = |kept: bool| -> Vec<Vec3> {
                    (0..SIDES)
                        .map(|k| {
                            let p = tube.positions[first + k];
                            let p = if kept {
                                twist.rest_position(first + k, p, angle)
                            } else {
                                p
                            };
                            glam::Quat::from_rotation_x(angle * profile.share(p)) * p
                        })
                        .collect()
                };
                let leaned = area(&turned(false)) / area(&rest) - 1.0;
                assert!(
                    leaned.abs() > 0.01,
                    "at {s} mm the lean changed the area by {leaned}"
                );
                let kept = area(&turned(true)) / area(&rest) - 1.0;
                assert!(
                    kept.abs() < 2e-3,
                    "at {s} mm, {angle} rad: the area changed by {kept}"
                );
            }
        }
    }

    #[test]
    fn the_joints_angle_is_the_childs_turn_against_the_parent() {
        let twist = profile().correction(0, 1, &tube());
        let parent = RigidTransform::about_axis(Vec3::ZERO, Vec3::Y, 0.3);
        let child = RigidTransform {
            rotation: parent.rotation * glam::Quat::from_rotation_x(-0.8),
            translation: Vec3::ZERO,
        };
        assert!((twist.angle(&[parent, child]) + 0.8).abs() < 1e-5);
    }
}
