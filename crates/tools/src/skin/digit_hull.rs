//! The soft tissue of a finger's segment as one convex-sectioned, smoothly tapering solid
//! round its phalanx: what makes a finger round.
//!
//! An offset of the bone and tubes round the tendons leave a finger knobby at every joint (a
//! phalanx's head and base are wider than its shaft) and ridged over every tendon (the
//! thesis's extensor runs 3.6 mm above the proximal phalanx's dorsal surface at its middle,
//! where the skin over the bone lies 2 mm out). Under a real finger's skin the flexor sheath,
//! the extensor apparatus, the neurovascular bundles and fat fill those hollows. So each
//! phalanx gets a solid that holds its bone offset by its soft tissue and its tendons' tubes
//! with their cover: cut across the phalanx's axis every voxel, each section is the convex
//! hull of what lies in it (no ridge over a tendon), and along the axis each direction's
//! radius is the least concave function over the sections' (a finger tapers from its base
//! to its head without a waist between). Its ends are rounded by [`END_ROUNDING_MM`]. The
//! solid keeps to the back and sides of the finger ([`PALMAR_FADE`]), where the round fill
//! under it (`add_finger_fill`) and the pulps shape the palmar side: filled out there too,
//! the palmar side of a flexed joint held more than the bend's inside can fold away (the
//! ring finger's PIP folded 6-9 triangles over in the fist-like poses), and a real finger's
//! palmar side has its creases.

use glam::{Vec2, Vec3};

use super::smoothstep;
use crate::voxels::{Grid, Region};

/// Directions round the axis that each section's radius is sampled in.
const DIRECTIONS: usize = 64;

/// The radius (mm) by which the solid's ends are rounded where they pass into the next
/// segment's (the joints) or end (the fingertip, which the pulp's own offset rounds on).
pub const END_ROUNDING_MM: f32 = 3.0;

/// Where the solid fades out round the palmar side: the cosine of a direction's angle from
/// the dorsal at which its radius starts to shrink (the sides) and at which it is gone, the
/// round fill, the bone's own tissue and the tendons' tubes alone shaping the finger there.
pub const PALMAR_FADE: [f32; 2] = [0.0, -0.5];

/// A segment's solid: its axis, and per section along it the radius in each direction.
pub struct DigitHull {
    /// Where the sections start, on the axis.
    start: Vec3,
    /// The unit axis.
    axis: Vec3,
    /// Two unit directions across the axis: radius direction `k` of [`DIRECTIONS`] is
    /// `cos a * across[0] + sin a * across[1]`, `a = k / DIRECTIONS` of a turn.
    across: [Vec3; 2],
    /// The sections' spacing along the axis (mm).
    step: f32,
    /// Per section, the radius in each direction (mm).
    radii: Vec<[f32; DIRECTIONS]>,
}

impl DigitHull {
    /// The solid round `points` (the bone's surface moved out by its tissue, points on the
    /// tendons' covered tubes) about the axis through `origin` along the unit `axis`, over
    /// the extent of `points` along it, in sections `step` mm apart, on the side of the unit
    /// `dorsal` (across the axis) and round to the sides. `None` where fewer than two
    /// sections hold a hull.
    pub fn new(origin: Vec3, axis: Vec3, dorsal: Vec3, points: &[Vec3], step: f32) -> Option<Self> {
        let across = [dorsal, axis.cross(dorsal)];
        let along = |p: Vec3| (p - origin).dot(axis);
        let (lo, hi) = points
            .iter()
            .map(|&p| along(p))
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            });
        if hi - lo < 2.0 * step {
            return None;
        }
        let count = ((hi - lo) / step).floor() as usize + 1;
        let start = origin + axis * lo;
        let mut slabs: Vec<Vec<Vec2>> = vec![Vec::new(); count];
        for &p in points {
            let d = p - start;
            let s = d.dot(axis) / step;
            let flat = Vec2::new(d.dot(across[0]), d.dot(across[1]));
            // Each point counts in the sections within a step of it, so that no section
            // between two of a sparse mesh's vertices is left empty.
            let nearest = s.round() as isize;
            for k in nearest - 1..=nearest + 1 {
                if (0..count as isize).contains(&k) && (s - k as f32).abs() <= 1.0 {
                    slabs[k as usize].push(flat);
                }
            }
        }
        let sections: Vec<Option<[f32; DIRECTIONS]>> = slabs
            .iter()
            .map(|slab| polar_radii(&convex_hull(slab)))
            .collect();
        let known: Vec<(usize, [f32; DIRECTIONS])> = sections
            .iter()
            .enumerate()
            .filter_map(|(k, s)| s.map(|s| (k, s)))
            .collect();
        if known.len() < 2 {
            return None;
        }
        let mut radii = vec![[0.0; DIRECTIONS]; count];
        for j in 0..DIRECTIONS {
            // across[0] is the dorsal: direction j lies cos(angle) from it.
            let [from, to] = PALMAR_FADE;
            let kept = smoothstep(to, from, direction_angle(j).cos());
            let profile: Vec<Vec2> = known
                .iter()
                .map(|(k, section)| Vec2::new(*k as f32, section[j]))
                .collect();
            for (section, r) in radii.iter_mut().zip(least_concave_above(&profile, count)) {
                section[j] = r * kept;
            }
        }
        Some(Self {
            start,
            axis,
            across,
            step,
            radii,
        })
    }

    /// The grid points the solid's field covers (its box with `margin` mm round it).
    pub fn region(&self, grid: &Grid, margin: f32) -> Region {
        let widest = self
            .radii
            .iter()
            .flat_map(|r| r.iter().copied())
            .fold(0.0, f32::max);
        let end = self.start + self.axis * (self.step * (self.radii.len() - 1) as f32);
        let reach = Vec3::splat(widest + margin);
        let (lo, hi) = (self.start.min(end) - reach, self.start.max(end) + reach);
        grid.region(lo, hi, 0.0)
    }

    /// The solid's signed distance at `p` (negative inside): a cylinder's whose radius is
    /// the sections' interpolated radius in `p`'s direction (held at the ends), cut at the
    /// first and last sections with its rims rounded by [`END_ROUNDING_MM`].
    pub fn distance(&self, p: Vec3) -> f32 {
        let d = p - self.start;
        let s = d.dot(self.axis) / self.step;
        let radial = d - self.axis * d.dot(self.axis);
        let angle = radial
            .dot(self.across[1])
            .atan2(radial.dot(self.across[0]))
            .rem_euclid(std::f32::consts::TAU);
        let last = (self.radii.len() - 1) as f32;
        let radius = self.radius_at(s.clamp(0.0, last), angle);
        let rim = END_ROUNDING_MM.min(radius);
        let past_ends = (-s).max(s - last) * self.step;
        let q = Vec2::new(radial.length() - radius + rim, past_ends + rim);
        q.max(Vec2::ZERO).length() + q.x.max(q.y).min(0.0) - rim
    }

    /// The radius at section `s` (fractional, within the sections) in direction `angle`
    /// (radians from `across[0]` towards `across[1]`), bilinear between the samples.
    fn radius_at(&self, s: f32, angle: f32) -> f32 {
        let k0 = (s.floor() as usize).min(self.radii.len() - 1);
        let k1 = (k0 + 1).min(self.radii.len() - 1);
        let ts = s - k0 as f32;
        let a = angle / std::f32::consts::TAU * DIRECTIONS as f32;
        let j0 = (a.floor() as usize) % DIRECTIONS;
        let j1 = (j0 + 1) % DIRECTIONS;
        let ta = a - a.floor();
        let at = |k: usize| self.radii[k][j0] * (1.0 - ta) + self.radii[k][j1] * ta;
        at(k0) * (1.0 - ts) + at(k1) * ts
    }
}

/// The angle (radians) of direction `j` of [`DIRECTIONS`] round the axis.
fn direction_angle(j: usize) -> f32 {
    j as f32 / DIRECTIONS as f32 * std::f32::consts::TAU
}

/// The convex hull of `points`, anticlockwise (Andrew's monotone chain); fewer than three
/// points give what there is.
fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    // One chain of left turns through `ordered` onto `hull`, its last point left off (the
    // next chain starts there).
    fn chain<'a>(ordered: impl Iterator<Item = &'a Vec2>, hull: &mut Vec<Vec2>) {
        let turn = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
        let floor = hull.len();
        for &p in ordered {
            while hull.len() >= floor + 2
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * sorted.len());
    chain(sorted.iter(), &mut hull);
    chain(sorted.iter().rev(), &mut hull);
    hull
}

/// How far from the origin the boundary of the convex polygon `hull` (anticlockwise) lies
/// in each of [`DIRECTIONS`] directions; `None` unless the origin lies inside it.
fn polar_radii(hull: &[Vec2]) -> Option<[f32; DIRECTIONS]> {
    if hull.len() < 3 {
        return None;
    }
    let edges = || (0..hull.len()).map(|i| (hull[i], hull[(i + 1) % hull.len()]));
    if edges().any(|(a, b)| a.perp_dot(b) <= 0.0) {
        return None;
    }
    let mut radii = [0.0; DIRECTIONS];
    for (j, r) in radii.iter_mut().enumerate() {
        let angle = direction_angle(j);
        let ray = Vec2::new(angle.cos(), angle.sin());
        // The edge the ray leaves through: the ray t*ray meets a + u (b - a) at
        // t = (a x (b - a)) / (ray x (b - a)), with 0 <= u <= 1.
        *r = edges()
            .filter_map(|(a, b)| {
                let e = b - a;
                let denominator = ray.perp_dot(e);
                if denominator <= 0.0 {
                    return None;
                }
                let t = a.perp_dot(e) / denominator;
                let u = a.perp_dot(ray) / denominator;
                (-1e-4..=1.0 + 1e-4).contains(&u).then_some(t)
            })
            .fold(0.0, f32::max);
    }
    Some(radii)
}

/// The least concave function of the section index over `0..count` that is at least each
/// of `profile`'s points `(k, r)` (increasing k), sampled at every index: their upper hull,
/// held level past the first and last.
fn least_concave_above(profile: &[Vec2], count: usize) -> Vec<f32> {
    let mut upper: Vec<Vec2> = Vec::with_capacity(profile.len());
    for &p in profile {
        while upper.len() >= 2 {
            let (a, b) = (upper[upper.len() - 2], upper[upper.len() - 1]);
            if (b - a).perp_dot(p - a) >= 0.0 {
                upper.pop();
            } else {
                break;
            }
        }
        upper.push(p);
    }
    (0..count)
        .map(|k| {
            let x = k as f32;
            match upper.iter().position(|p| p.x >= x) {
                None => upper.last().map_or(0.0, |p| p.y),
                Some(0) => upper[0].y,
                Some(i) => {
                    let (a, b) = (upper[i - 1], upper[i]);
                    a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_and_a_point_inside_hull_to_the_square() {
        let points = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(1.0, 1.0),
        ];
        let hull = convex_hull(&points);
        assert_eq!(hull.len(), 4);
        assert!(!hull.contains(&Vec2::new(1.0, 1.0)));
    }

    #[test]
    fn a_ridge_on_a_circle_is_filled_to_the_tangents() {
        // A circle of radius 5 with a point 8 out: the hull runs straight from the point to
        // the circle's tangents, and the far side keeps the circle's radius.
        let mut points: Vec<Vec2> = (0..72)
            .map(|k| {
                let a = k as f32 / 72.0 * std::f32::consts::TAU;
                Vec2::new(a.cos(), a.sin()) * 5.0
            })
            .collect();
        points.push(Vec2::new(8.0, 0.0));
        let radii = polar_radii(&convex_hull(&points)).unwrap();
        assert!((radii[0] - 8.0).abs() < 1e-3, "{}", radii[0]);
        assert!((radii[DIRECTIONS / 2] - 5.0).abs() < 0.02);
        // 30 degrees round, the tangent line from (8, 0) lies outside the circle.
        let j = DIRECTIONS / 12;
        assert!(radii[j] > 5.2, "{}", radii[j]);
        assert!(
            polar_radii(&convex_hull(&[
                Vec2::new(1.0, 1.0),
                Vec2::new(2.0, 1.0),
                Vec2::new(1.0, 2.0)
            ]))
            .is_none()
        );
    }

    #[test]
    fn a_waist_is_filled_and_a_taper_kept() {
        let profile = [
            Vec2::new(0.0, 10.0),
            Vec2::new(2.0, 7.0),
            Vec2::new(4.0, 8.0),
        ];
        let r = least_concave_above(&profile, 6);
        assert_eq!(r[0], 10.0);
        assert!((r[2] - 9.0).abs() < 1e-5, "{r:?}");
        assert_eq!(r[4], 8.0);
        assert_eq!(r[5], 8.0);
    }

    #[test]
    fn a_cylinders_points_give_its_solid() {
        // Points on a cylinder of radius 6 along z from 0 to 30.
        let mut points = Vec::new();
        for z in 0..=30 {
            for k in 0..24 {
                let a = k as f32 / 24.0 * std::f32::consts::TAU;
                points.push(Vec3::new(6.0 * a.cos(), 6.0 * a.sin(), z as f32));
            }
        }
        let hull = DigitHull::new(Vec3::ZERO, Vec3::Z, Vec3::X, &points, 1.5).unwrap();
        assert!(hull.distance(Vec3::new(0.0, 0.0, 15.0)) < -5.9);
        assert!((hull.distance(Vec3::new(8.0, 0.0, 15.0)) - 2.0).abs() < 0.05);
        // To the side, and gone on the palmar side (-x).
        assert!((hull.distance(Vec3::new(0.0, 8.0, 15.0)) - 2.0).abs() < 0.05);
        assert!((hull.distance(Vec3::new(-8.0, 0.0, 15.0)) - 8.0).abs() < 0.05);
        // Beyond the end, and past the rounded rim by its corner.
        assert!((hull.distance(Vec3::new(0.0, 0.0, 32.0)) - 2.0).abs() < 0.05);
        assert!((hull.distance(Vec3::new(0.0, 0.0, 29.0)) + 1.0).abs() < 0.05);
        assert!(hull.distance(Vec3::new(5.9, 0.0, 29.9)) > 0.0);
    }
}
