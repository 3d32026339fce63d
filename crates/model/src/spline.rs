//! The muscle path: a uniform cubic B-spline with the thesis's endpoint interpolation.
//!
//! Equation 3.1 of the thesis blends four consecutive control points per knot interval. To make
//! the curve start and end exactly at the first and last control point (Section 3.2.1), two
//! extra intervals are added at each end, with control points `[P0 P0 P0 P1]`, `[P0 P0 P1 P2]`
//! before the regular intervals and `[Pm-3 Pm-2 Pm-1 Pm-1]`, `[Pm-2 Pm-1 Pm-1 Pm-1]` after
//! them. A path of `m` points therefore has `m + 1` intervals. The muscle length is the sum of
//! chord lengths between samples at `t = 0, 0.1, ..., 1` in every interval, as in the thesis.
//!
//! The curve is linear in the control points, so every sample and every chord is a fixed
//! weighted sum of at most four of them. [`SplinePath`] precomputes those weights once per
//! muscle; evaluating the length and its gradient is then a single pass over the chords.

use glam::Vec3;

/// Samples per knot interval used for the length (t = 0, 0.1, ..., 1 gives 10 chords).
pub const LENGTH_CHORDS_PER_INTERVAL: usize = 10;

/// The fewest control points a cubic B-spline needs.
pub const MIN_CONTROL_POINTS: usize = 4;

/// The cubic B-spline basis weights at parameter `t` (equation 3.1).
pub fn basis(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    let t2 = t * t;
    let t3 = t2 * t;
    [
        s * s * s / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

/// The weights of points 1-3 of an interval in each of its chords, relative to point 0: a
/// chord's weights sum to zero, so chord `k` is `sum_j w[k][j] (P_j+1 - P_0)`. The same for
/// every interval of every muscle.
fn chord_weights() -> [[f32; 3]; LENGTH_CHORDS_PER_INTERVAL] {
    let step = 1.0 / LENGTH_CHORDS_PER_INTERVAL as f32;
    std::array::from_fn(|k| {
        let a = basis(k as f32 * step);
        let b = basis((k + 1) as f32 * step);
        [b[1] - a[1], b[2] - a[2], b[3] - a[3]]
    })
}

/// The control-point index layout of an endpoint-interpolating cubic B-spline over `m` points.
#[derive(Clone, Debug)]
pub struct SplinePath {
    point_count: usize,
    intervals: Vec<[u32; 4]>,
    weights: [[f32; 3]; LENGTH_CHORDS_PER_INTERVAL],
}

impl SplinePath {
    /// The path over `point_count` control points, or `None` when there are fewer than four.
    pub fn new(point_count: usize) -> Option<Self> {
        if point_count < MIN_CONTROL_POINTS {
            return None;
        }
        let last = (point_count - 1) as u32;
        let mut intervals = vec![[0, 0, 0, 1], [0, 0, 1, 2]];
        intervals.extend((0..=last - 3).map(|i| [i, i + 1, i + 2, i + 3]));
        intervals.push([last - 2, last - 1, last, last]);
        intervals.push([last - 1, last, last, last]);
        Some(Self {
            point_count,
            intervals,
            weights: chord_weights(),
        })
    }

    /// How many control points the path runs through.
    pub fn point_count(&self) -> usize {
        self.point_count
    }

    /// How many knot intervals the curve has (`point_count + 1`).
    pub fn interval_count(&self) -> usize {
        self.intervals.len()
    }

    /// An interval's points 1-3 relative to its point 0. Working with differences keeps f32
    /// precise at world coordinates in the thousands of millimetres.
    fn offsets(points: &[Vec3], idx: &[u32; 4]) -> [Vec3; 3] {
        let origin = points[idx[0] as usize];
        [1, 2, 3].map(|j| points[idx[j] as usize] - origin)
    }

    fn chord(w: &[f32; 3], d: &[Vec3; 3]) -> Vec3 {
        d[0] * w[0] + d[1] * w[1] + d[2] * w[2]
    }

    /// The muscle length: the summed chord lengths of the sampled curve.
    pub fn length(&self, points: &[Vec3]) -> f32 {
        debug_assert_eq!(points.len(), self.point_count);
        self.intervals
            .iter()
            .map(|idx| {
                let d = Self::offsets(points, idx);
                self.weights
                    .iter()
                    .map(|w| Self::chord(w, &d).length())
                    .sum::<f32>()
            })
            .sum()
    }

    /// The length and its gradient with respect to every control point, written to `grad`.
    ///
    /// `grad[j]` is `dL/dP_j`: a tension `T` in the muscle pulls control point `j` with force
    /// `-T * grad[j]`, which by virtual work is exactly the pull of a tendon over pulleys.
    pub fn length_and_gradient(&self, points: &[Vec3], grad: &mut [Vec3]) -> f32 {
        debug_assert_eq!(points.len(), self.point_count);
        debug_assert_eq!(grad.len(), self.point_count);
        grad.fill(Vec3::ZERO);
        let mut length = 0.0;
        for idx in &self.intervals {
            let d = Self::offsets(points, idx);
            let mut g = [Vec3::ZERO; 3];
            for w in &self.weights {
                let c = Self::chord(w, &d);
                let l = c.length();
                length += l;
                if l > 0.0 {
                    let u = c / l;
                    g[0] += u * w[0];
                    g[1] += u * w[1];
                    g[2] += u * w[2];
                }
            }
            grad[idx[0] as usize] -= g[0] + g[1] + g[2];
            for (j, gj) in g.iter().enumerate() {
                grad[idx[j + 1] as usize] += *gj;
            }
        }
        length
    }

    /// The unit direction of the curve leaving its first point and arriving at its last point,
    /// taken from the first and last length chords (the exact end derivative vanishes at the
    /// interpolated ends, so the chord is the meaningful direction there).
    pub fn end_tangents(&self, points: &[Vec3]) -> (Vec3, Vec3) {
        let first = &self.intervals[0];
        let last = &self.intervals[self.intervals.len() - 1];
        let start = Self::chord(&self.weights[0], &Self::offsets(points, first));
        let end = Self::chord(
            &self.weights[LENGTH_CHORDS_PER_INTERVAL - 1],
            &Self::offsets(points, last),
        );
        (start.normalize_or_zero(), end.normalize_or_zero())
    }

    /// What [`SplinePath::sample`] blends for each of its points: four control point indices
    /// and their weights (summing to one), in the same order as its points.
    pub fn sample_weights(&self, steps: usize) -> Vec<[(u32, f32); 4]> {
        let steps = steps.max(1);
        let mut out = Vec::with_capacity(self.intervals.len() * steps + 1);
        for (i, idx) in self.intervals.iter().enumerate() {
            let first = if i == 0 { 0 } else { 1 };
            for k in first..=steps {
                let w = basis(k as f32 / steps as f32);
                out.push(std::array::from_fn(|j| (idx[j], w[j])));
            }
        }
        out
    }

    /// Points along the whole curve, `steps` per knot interval, from the first control point to
    /// the last (`interval_count * steps + 1` points), for drawing.
    pub fn sample(&self, points: &[Vec3], steps: usize, out: &mut Vec<Vec3>) {
        out.clear();
        let steps = steps.max(1);
        for (i, idx) in self.intervals.iter().enumerate() {
            let d = Self::offsets(points, idx);
            let origin = points[idx[0] as usize];
            let first = if i == 0 { 0 } else { 1 };
            for k in first..=steps {
                let w = basis(k as f32 / steps as f32);
                // The basis sums to one, so the point is P0 + sum_j w_j (P_j - P0).
                out.push(origin + Self::chord(&[w[1], w[2], w[3]], &d));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_weights_blend_to_the_samples() {
        let path = SplinePath::new(6).unwrap();
        let points: Vec<Vec3> = (0..6)
            .map(|i| Vec3::new(i as f32 * 10.0, (i * i) as f32, -(i as f32)))
            .collect();
        let mut samples = Vec::new();
        path.sample(&points, 3, &mut samples);
        let weights = path.sample_weights(3);
        assert_eq!(weights.len(), samples.len());
        for (w, s) in weights.iter().zip(&samples) {
            let blended: Vec3 = w.iter().map(|&(i, w)| points[i as usize] * w).sum();
            assert!(blended.distance(*s) < 1e-3, "{blended} {s}");
            assert!((w.iter().map(|(_, w)| w).sum::<f32>() - 1.0).abs() < 1e-5);
        }
    }

    fn line(n: usize) -> Vec<Vec3> {
        (0..n)
            .map(|i| Vec3::new(i as f32 * 10.0, 0.0, 0.0))
            .collect()
    }

    #[test]
    fn needs_four_points() {
        assert!(SplinePath::new(3).is_none());
        assert_eq!(SplinePath::new(4).unwrap().interval_count(), 5);
    }

    #[test]
    fn interpolates_the_end_points() {
        let pts = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(5.0, 9.0, 1.0),
            Vec3::new(11.0, -3.0, 2.0),
            Vec3::new(20.0, 4.0, -6.0),
            Vec3::new(31.0, 0.0, 0.0),
        ];
        let path = SplinePath::new(pts.len()).unwrap();
        let mut s = Vec::new();
        path.sample(&pts, 8, &mut s);
        assert_eq!(s.len(), path.interval_count() * 8 + 1);
        assert!((s[0] - pts[0]).length() < 1e-5);
        assert!((*s.last().unwrap() - pts[4]).length() < 1e-5);
    }

    #[test]
    fn straight_line_length_is_its_span() {
        let pts = line(6);
        let path = SplinePath::new(6).unwrap();
        assert!((path.length(&pts) - 50.0).abs() < 1e-3);
        let (start, end) = path.end_tangents(&pts);
        assert!((start - Vec3::X).length() < 1e-5 && (end - Vec3::X).length() < 1e-5);
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let mut pts = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(5.0, 9.0, 1.0),
            Vec3::new(11.0, -3.0, 2.0),
            Vec3::new(20.0, 4.0, -6.0),
            Vec3::new(31.0, 0.0, 3.0),
        ];
        let path = SplinePath::new(pts.len()).unwrap();
        let mut grad = vec![Vec3::ZERO; pts.len()];
        path.length_and_gradient(&pts, &mut grad);
        let h = 1e-2;
        for j in 0..pts.len() {
            for axis in 0..3 {
                let mut e = Vec3::ZERO;
                e[axis] = h;
                pts[j] += e;
                let plus = path.length(&pts);
                pts[j] -= 2.0 * e;
                let minus = path.length(&pts);
                pts[j] += e;
                let fd = (plus - minus) / (2.0 * h);
                assert!((fd - grad[j][axis]).abs() < 2e-3, "point {j} axis {axis}");
            }
        }
    }
}
