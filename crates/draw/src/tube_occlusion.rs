//! Ambient occlusion of the bones by the muscle tubes, once a frame: tendons slide over the
//! bones, so the baked occlusion (rigid within a body) cannot hold the groove of sky a tendon
//! hides where it lies along a phalanx or crosses the wrist.
//!
//! Each tube segment is a cylinder of its radius `r`; for a receiver at perpendicular distance
//! `D` from its line, the cosine-weighted share of the sky it hides is `(r / D) F cos`, with
//! `F` the share of an infinite line that the segment spans, in closed form,
//! `(atan(s/D) + s D / (D^2 + s^2)) / pi` between the segment's ends (`s` along the line from
//! the receiver's foot), which sums exactly over a straight line cut into segments; an
//! infinite cylinder overhead hides `r / D`. `cos` is the receiver's normal against the
//! direction to the foot, so a tube behind the surface (inside the bone) hides nothing.

use glam::Vec3;

/// Tubes farther than this from a receiver are ignored (mm), fading out smoothly towards it:
/// a tendon's groove, not a shade over the whole finger.
pub const TUBE_AO_REACH_MM: f32 = 5.0;
/// The most light the tubes take from a receiver (a fraction): a tendon lying on a bone
/// leaves the skylight under it this dim, before the baked occlusion.
pub const TUBE_AO_MAX: f32 = 0.6;

/// The grid's cell side (mm): smaller cells list fewer segments out of a receiver's reach.
const CELL_MM: f32 = 5.0;

/// One straight piece of a tube.
#[derive(Clone, Copy, Debug)]
struct Segment {
    /// Its first end (mm).
    start: Vec3,
    /// Unit direction towards its other end.
    direction: Vec3,
    /// Its length (mm).
    length: f32,
    /// Its radius (mm).
    radius: f32,
}

impl Segment {
    fn end(&self) -> Vec3 {
        self.start + self.direction * self.length
    }
}

/// This frame's segments, binned on a grid of [`CELL_MM`] cells: each cell lists every
/// segment within reach of any point in it, so a receiver reads one cell.
#[derive(Default)]
pub struct TubeOcclusion {
    segments: Vec<Segment>,
    /// The grid's lowest corner and its cells along each axis.
    origin: Vec3,
    dims: [usize; 3],
    /// Segment indices cell by cell; cell `c`'s are `listed[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    listed: Vec<u32>,
}

impl TubeOcclusion {
    /// Forgets the last frame's segments (keeping the allocations).
    pub fn clear(&mut self) {
        self.segments.clear();
        self.starts.clear();
        self.listed.clear();
        self.dims = [0; 3];
    }

    /// Adds the segments between consecutive `samples` of one tube (radii `radii`, the mean
    /// of each end's).
    pub fn add_tube(&mut self, samples: &[Vec3], radii: &[f32]) {
        self.segments.extend((1..samples.len()).filter_map(|k| {
            let axis = samples[k] - samples[k - 1];
            let length = axis.length();
            (length > 1e-6).then(|| Segment {
                start: samples[k - 1],
                direction: axis / length,
                length,
                radius: 0.5 * (radii[k - 1] + radii[k]),
            })
        }));
    }

    /// Bins the segments added since [`TubeOcclusion::clear`]; [`TubeOcclusion::ambient`]
    /// reads the bins.
    pub fn build(&mut self) {
        let Some((lo, hi)) = self
            .segments
            .iter()
            .fold(None, |b: Option<(Vec3, Vec3)>, s| {
                let (l, h) = (s.start.min(s.end()), s.start.max(s.end()));
                Some(b.map_or((l, h), |(lo, hi)| (lo.min(l), hi.max(h))))
            })
        else {
            return;
        };
        self.origin = lo - TUBE_AO_REACH_MM;
        let cells = ((hi + TUBE_AO_REACH_MM - self.origin) / CELL_MM).ceil();
        self.dims = cells.as_uvec3().to_array().map(|n| n.max(1) as usize);
        let [nx, ny, nz] = self.dims;
        // Each segment's cells: its box grown by the reach.
        let range = |s: &Segment| {
            let lo = s.start.min(s.end()) - TUBE_AO_REACH_MM - self.origin;
            let hi = s.start.max(s.end()) + TUBE_AO_REACH_MM - self.origin;
            let cell = |x: f32, n: usize| ((x / CELL_MM).floor().max(0.0) as usize).min(n - 1);
            (
                [cell(lo.x, nx), cell(lo.y, ny), cell(lo.z, nz)],
                [cell(hi.x, nx), cell(hi.y, ny), cell(hi.z, nz)],
            )
        };
        let mut counts = vec![0u32; nx * ny * nz + 1];
        let each_cell = |s: &Segment, f: &mut dyn FnMut(usize)| {
            let (a, b) = range(s);
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        f((z * ny + y) * nx + x);
                    }
                }
            }
        };
        for s in &self.segments {
            each_cell(s, &mut |c| counts[c + 1] += 1);
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut next = counts.clone();
        self.listed.resize(counts[nx * ny * nz] as usize, 0);
        for (i, s) in self.segments.iter().enumerate() {
            each_cell(s, &mut |c| {
                self.listed[next[c] as usize] = i as u32;
                next[c] += 1;
            });
        }
        self.starts = counts;
    }

    /// The ambient factor (1: nothing hidden, down to `1 - TUBE_AO_MAX`) that the tubes leave
    /// a receiver at `p` with unit normal `n`.
    pub fn ambient(&self, p: Vec3, n: Vec3) -> f32 {
        let [nx, ny, nz] = self.dims;
        let cell = ((p - self.origin) / CELL_MM).floor();
        if nx == 0 || cell.min_element() < 0.0 {
            return 1.0;
        }
        let [x, y, z] = cell.as_uvec3().to_array().map(|c| c as usize);
        if x >= nx || y >= ny || z >= nz {
            return 1.0;
        }
        let c = (z * ny + y) * nx + x;
        let listed = &self.listed[self.starts[c] as usize..self.starts[c + 1] as usize];
        let hidden: f32 = listed
            .iter()
            .map(|&s| segment_occlusion(&self.segments[s as usize], p, n))
            .sum();
        1.0 - hidden.min(TUBE_AO_MAX)
    }
}

/// The share of the sky above `p` (normal `n`) that `segment` hides.
fn segment_occlusion(segment: &Segment, p: Vec3, n: Vec3) -> f32 {
    let (a, t, length) = (segment.start, segment.direction, segment.length);
    let along = (p - a).dot(t);
    // Out of reach by its nearest point, or behind the receiver's surface.
    let nearest = a + t * along.clamp(0.0, length);
    if nearest.distance_squared(p) > TUBE_AO_REACH_MM * TUBE_AO_REACH_MM {
        return 0.0;
    }
    let foot = a + t * along;
    let to_foot = foot - p;
    if to_foot.dot(n) <= 0.0 {
        return 0.0;
    }
    let d = to_foot.length().max(segment.radius);
    // Fading with the distance to its line, which every piece of one straight tube shares.
    let fade = (1.0 - (d / TUBE_AO_REACH_MM).powi(2)).max(0.0);
    let facing = (to_foot / d).dot(n).max(0.0);
    let span = |s: f32| fast_atan(s / d) + s * d / (d * d + s * s);
    let share = (span(length - along) - span(-along)) / std::f32::consts::PI;
    (segment.radius / d) * share * facing * fade * fade
}

/// `atan(x)` within 0.004 radians (Rajan et al., "Efficient approximations for the
/// arctangent function", IEEE Signal Processing Magazine 2006), a few times cheaper than the
/// library's: the occlusion share it feeds moves by at most 0.13 %.
fn fast_atan(x: f32) -> f32 {
    let a = x.abs();
    let inner = |y: f32| y * (std::f32::consts::FRAC_PI_4 + 0.273 * (1.0 - y));
    let r = if a <= 1.0 {
        inner(a)
    } else {
        std::f32::consts::FRAC_PI_2 - inner(1.0 / a)
    };
    r.copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tube(from: Vec3, to: Vec3, pieces: usize, radius: f32) -> TubeOcclusion {
        let samples: Vec<Vec3> = (0..=pieces)
            .map(|k| from.lerp(to, k as f32 / pieces as f32))
            .collect();
        let mut occlusion = TubeOcclusion::default();
        occlusion.add_tube(&samples, &vec![radius; samples.len()]);
        occlusion.build();
        occlusion
    }

    #[test]
    fn a_long_tube_overhead_hides_r_over_d_however_it_is_cut() {
        // A tendon of radius 1 mm, 2 mm above a receiver facing it, 60 mm long: nearly an
        // infinite cylinder, which hides r / D = 1/2, less the fade at 2 mm; the pieces whose
        // nearest point is out of reach would hide 3 % of it.
        let fade = (1.0f32 - (2.0 / TUBE_AO_REACH_MM).powi(2)).powi(2);
        let expected = fade / 2.0;
        for pieces in [1, 20, 60] {
            let o = tube(
                Vec3::new(-30.0, 0.0, 2.0),
                Vec3::new(30.0, 0.0, 2.0),
                pieces,
                1.0,
            );
            let hidden = 1.0 - o.ambient(Vec3::ZERO, Vec3::Z);
            assert!(
                (hidden / expected - 1.0).abs() < 0.05,
                "{pieces}: {hidden} vs {expected}"
            );
        }
    }

    #[test]
    fn tubes_behind_beside_or_far_hide_nothing_and_near_ones_more() {
        let o = tube(
            Vec3::new(-30.0, 0.0, 3.0),
            Vec3::new(30.0, 0.0, 3.0),
            10,
            1.0,
        );
        // Behind the surface (the receiver faces away).
        assert_eq!(o.ambient(Vec3::ZERO, -Vec3::Z), 1.0);
        // Out of reach.
        assert_eq!(o.ambient(Vec3::new(0.0, 0.0, -20.0), Vec3::Z), 1.0);
        // Nearer hides more, and never more than the cap.
        let near = o.ambient(Vec3::new(0.0, 0.0, 1.5), Vec3::Z);
        let far = o.ambient(Vec3::new(0.0, 0.0, -1.0), Vec3::Z);
        assert!(near < far && far < 1.0, "{near} {far}");
        assert!(near >= 1.0 - TUBE_AO_MAX);
        // Off to one side it hides less than overhead.
        let side = o.ambient(Vec3::new(0.0, 3.0, 0.0), Vec3::Z);
        assert!(side > o.ambient(Vec3::ZERO, Vec3::Z));
    }
}
