//! Target joint angles over time: keyframed poses joined by minimum-jerk moves, or sampled
//! tracks (captured motion) through a monotone cubic.

use hand_model::Model;
use hand_model::poses::NamedPose;

/// A joint's target at one instant (radians, rad/s, rad/s^2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Target {
    /// Angle.
    pub angle: f32,
    /// Angular velocity.
    pub velocity: f32,
    /// Angular acceleration.
    pub acceleration: f32,
}

/// How a track passes between its keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    /// The minimum-jerk profile of Flash and Hogan (1985), `10s^3 - 15s^4 + 6s^5`: velocity
    /// and acceleration are zero at every key, as in a deliberate reach.
    MinimumJerk,
    /// A piecewise cubic Hermite curve with Fritsch-Carlson slopes: through every sample,
    /// smooth, and never overshooting between two samples.
    MonotoneCubic,
}

/// One joint's target angle over time. Held before the first key and after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetTrack {
    /// `(time s, angle rad)`, times increasing.
    keys: Vec<(f64, f32)>,
    /// Slope at each key (rad/s), for the cubic shape.
    slopes: Vec<f32>,
    shape: Shape,
}

impl TargetTrack {
    /// Keyframes joined by minimum-jerk moves (callers validate that times increase).
    pub fn minimum_jerk(keys: Vec<(f64, f32)>) -> Self {
        Self {
            slopes: vec![0.0; keys.len()],
            keys,
            shape: Shape::MinimumJerk,
        }
    }

    /// Samples joined by a monotone cubic (callers validate that times increase).
    pub fn monotone_cubic(keys: Vec<(f64, f32)>) -> Self {
        let slopes = fritsch_carlson(&keys);
        Self {
            keys,
            slopes,
            shape: Shape::MonotoneCubic,
        }
    }

    /// The target at time `t` (s).
    pub fn at(&self, t: f64) -> Target {
        let hold = |angle| Target {
            angle,
            ..Target::default()
        };
        let (Some(&(t0, q0)), Some(&(tn, qn))) = (self.keys.first(), self.keys.last()) else {
            return Target::default();
        };
        if t <= t0 {
            return hold(q0);
        }
        if t >= tn {
            return hold(qn);
        }
        // The segment [k, k + 1] that holds t.
        let k = self.keys.partition_point(|&(tk, _)| tk <= t) - 1;
        let ((ta, qa), (tb, qb)) = (self.keys[k], self.keys[k + 1]);
        let h = tb - ta;
        if h <= 0.0 {
            return hold(qb);
        }
        let s = ((t - ta) / h) as f32;
        let h = h as f32;
        match self.shape {
            Shape::MinimumJerk => {
                let d = qb - qa;
                let (s2, s3) = (s * s, s * s * s);
                Target {
                    angle: qa + d * (10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2),
                    velocity: d * (30.0 * s2 - 60.0 * s3 + 30.0 * s3 * s) / h,
                    acceleration: d * (60.0 * s - 180.0 * s2 + 120.0 * s3) / (h * h),
                }
            }
            Shape::MonotoneCubic => {
                let (ma, mb) = (self.slopes[k] * h, self.slopes[k + 1] * h);
                let (s2, s3) = (s * s, s * s * s);
                // Hermite basis and its derivatives.
                let angle = (2.0 * s3 - 3.0 * s2 + 1.0) * qa
                    + (s3 - 2.0 * s2 + s) * ma
                    + (-2.0 * s3 + 3.0 * s2) * qb
                    + (s3 - s2) * mb;
                let velocity = ((6.0 * s2 - 6.0 * s) * qa
                    + (3.0 * s2 - 4.0 * s + 1.0) * ma
                    + (-6.0 * s2 + 6.0 * s) * qb
                    + (3.0 * s2 - 2.0 * s) * mb)
                    / h;
                let acceleration = ((12.0 * s - 6.0) * qa
                    + (6.0 * s - 4.0) * ma
                    + (-12.0 * s + 6.0) * qb
                    + (6.0 * s - 2.0) * mb)
                    / (h * h);
                Target {
                    angle,
                    velocity,
                    acceleration,
                }
            }
        }
    }
}

/// Fritsch-Carlson slopes: the harmonic-mean-limited tangents that keep a cubic Hermite
/// interpolant monotone wherever the data are.
fn fritsch_carlson(keys: &[(f64, f32)]) -> Vec<f32> {
    let n = keys.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let secant: Vec<f32> = keys
        .windows(2)
        .map(|w| {
            let h = (w[1].0 - w[0].0) as f32;
            if h > 0.0 { (w[1].1 - w[0].1) / h } else { 0.0 }
        })
        .collect();
    let mut slopes = vec![0.0; n];
    slopes[0] = secant[0];
    slopes[n - 1] = secant[n - 2];
    for i in 1..n - 1 {
        let (a, b) = (secant[i - 1], secant[i]);
        slopes[i] = if a * b <= 0.0 {
            0.0
        } else {
            let (ha, hb) = (
                (keys[i].0 - keys[i - 1].0) as f32,
                (keys[i + 1].0 - keys[i].0) as f32,
            );
            // Weighted harmonic mean (Fritsch and Butland 1984).
            let (w1, w2) = (2.0 * hb + ha, hb + 2.0 * ha);
            (w1 + w2) / (w1 / a + w2 / b)
        };
    }
    slopes
}

/// The targets of every joint (in `Model::joints` order); `None` leaves a joint untracked.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PoseTargets {
    /// One entry per joint.
    pub joints: Vec<Option<TargetTrack>>,
    /// Whether the controller keeps off the free joints without a target: it then also asks
    /// its muscles for no torque about each of them (a scene keyed by activations that holds
    /// a few joints, and leaves the others to the muscles it keys).
    pub undisturbed: bool,
}

impl PoseTargets {
    /// A move from rest at t = 0 to the named `pose` at `end` (s), minimum-jerk, then held:
    /// every joint `model` tracks for it (those it names, and those always tracked) gets a
    /// target, the joints it leaves free stay free.
    pub fn from_rest_to(model: &Model, pose: &NamedPose, end: f64) -> Self {
        let joints = pose
            .angles_deg
            .iter()
            .zip(&pose.named)
            .zip(model.joints())
            .map(|((q, &named), (_, joint))| {
                joint
                    .is_tracked(named)
                    .then(|| TargetTrack::minimum_jerk(vec![(0.0, 0.0), (end, q.to_radians())]))
            })
            .collect();
        Self {
            joints,
            ..Self::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_jerk_starts_and_ends_at_rest() {
        let track = TargetTrack::minimum_jerk(vec![(1.0, 0.0), (2.0, 1.0)]);
        for t in [1.0, 2.0] {
            let x = track.at(t);
            assert!(
                x.velocity.abs() < 1e-6 && x.acceleration.abs() < 1e-4,
                "{x:?}"
            );
        }
        let mid = track.at(1.5);
        assert!((mid.angle - 0.5).abs() < 1e-6);
        // Peak velocity of a minimum-jerk move: 1.875 times the mean.
        assert!((mid.velocity - 1.875).abs() < 1e-4, "{mid:?}");
        assert_eq!(track.at(0.0).angle, 0.0);
        assert_eq!(track.at(3.0).angle, 1.0);
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives() {
        for track in [
            TargetTrack::minimum_jerk(vec![(0.0, 0.2), (0.7, -0.4), (1.5, 0.9)]),
            TargetTrack::monotone_cubic(vec![(0.0, 0.2), (0.3, 0.25), (0.7, -0.4), (1.5, 0.9)]),
        ] {
            let dt = 1e-3;
            for i in 1..140 {
                let t = f64::from(i) * 0.0107;
                // The cubic's acceleration jumps at its knots: differences across one lie.
                if track.keys.iter().any(|k| (k.0 - t).abs() < 2.0 * dt) {
                    continue;
                }
                let (a, b) = (track.at(t - dt), track.at(t + dt));
                let v = (b.angle - a.angle) / (2.0 * dt as f32);
                let acc = (b.velocity - a.velocity) / (2.0 * dt as f32);
                let x = track.at(t);
                assert!((v - x.velocity).abs() < 2e-3, "{t}: {v} vs {x:?}");
                assert!(
                    (acc - x.acceleration).abs() < 0.05 * (1.0 + acc.abs()),
                    "{t}: {acc} vs {x:?}"
                );
            }
        }
    }

    #[test]
    fn the_cubic_passes_through_samples_without_overshooting() {
        let keys = vec![(0.0, 0.0), (1.0, 1.0), (2.0, 1.0), (3.0, 0.0), (4.0, 0.5)];
        let track = TargetTrack::monotone_cubic(keys.clone());
        for &(t, q) in &keys {
            assert!((track.at(t).angle - q).abs() < 1e-6);
        }
        for w in keys.windows(2) {
            let (lo, hi) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            for k in 0..50 {
                let t = w[0].0 + (w[1].0 - w[0].0) * f64::from(k) / 50.0;
                let q = track.at(t).angle;
                assert!(q >= lo - 1e-6 && q <= hi + 1e-6, "{t}: {q}");
            }
        }
    }
}
