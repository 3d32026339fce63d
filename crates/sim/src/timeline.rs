//! Activation timelines: piecewise-linear keyframe tracks per muscle.

use hand_model::MuscleId;

/// One keyframe track: `(time s, value)` pairs in increasing time, linearly interpolated and
/// held constant before the first and after the last key.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    keys: Vec<(f32, f32)>,
}

impl Track {
    /// A track from keys sorted by time (callers validate order and values).
    pub fn new(keys: Vec<(f32, f32)>) -> Self {
        debug_assert!(keys.windows(2).all(|w| w[0].0 <= w[1].0));
        Self { keys }
    }

    /// The value at time `t`.
    pub fn value_at(&self, t: f32) -> f32 {
        let Some(&(t0, v0)) = self.keys.first() else {
            return 0.0;
        };
        if t <= t0 {
            return v0;
        }
        for w in self.keys.windows(2) {
            let ((ta, va), (tb, vb)) = (w[0], w[1]);
            if t <= tb {
                if tb <= ta {
                    return vb;
                }
                // The weighted form hits both ends exactly (s = 0 gives va, s = 1 gives vb),
                // and the clamp keeps rounding from stepping outside the two keys.
                let s = (t - ta) / (tb - ta);
                return ((1.0 - s) * va + s * vb).clamp(va.min(vb), va.max(vb));
            }
        }
        self.keys[self.keys.len() - 1].1
    }
}

/// Where one muscle's excitation comes from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Drive {
    /// Not mentioned: zero.
    #[default]
    Off,
    /// Named directly (overrides any group).
    Direct(Track),
    /// Through one or more groups; a muscle in several follows the largest at each moment.
    Groups(Vec<Track>),
}

/// The excitation of every muscle over time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timeline {
    drives: Vec<Drive>,
}

impl Timeline {
    /// A timeline for `muscle_count` muscles, all off.
    pub fn new(muscle_count: usize) -> Self {
        Self {
            drives: vec![Drive::Off; muscle_count],
        }
    }

    /// The number of muscles it drives.
    pub fn len(&self) -> usize {
        self.drives.len()
    }

    /// Whether the timeline sets `muscle`'s excitation (directly or through a group).
    pub fn drives(&self, muscle: MuscleId) -> bool {
        !matches!(self.drives[muscle.index()], Drive::Off)
    }

    /// Whether it drives no muscle at all.
    pub fn is_empty(&self) -> bool {
        self.drives.is_empty()
    }

    /// Drives `muscle` directly with `track`, replacing anything set through groups.
    pub fn set_direct(&mut self, muscle: MuscleId, track: Track) {
        self.drives[muscle.index()] = Drive::Direct(track);
    }

    /// Adds a group's `track` to `muscle`, unless the muscle is driven directly.
    pub fn add_group(&mut self, muscle: MuscleId, track: Track) {
        match &mut self.drives[muscle.index()] {
            Drive::Direct(_) => {}
            Drive::Groups(tracks) => tracks.push(track),
            off @ Drive::Off => *off = Drive::Groups(vec![track]),
        }
    }

    /// Writes every muscle's excitation at time `t` into `out`, each in [0, 1].
    pub fn excitations_at(&self, t: f32, out: &mut [f32]) {
        for (o, d) in out.iter_mut().zip(&self.drives) {
            *o = match d {
                Drive::Off => 0.0,
                Drive::Direct(track) => track.value_at(t),
                Drive::Groups(tracks) => tracks.iter().map(|tr| tr.value_at(t)).fold(0.0, f32::max),
            }
            .clamp(0.0, 1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let t = Track::new(vec![(0.5, 0.0), (1.0, 1.0), (2.0, 0.5)]);
        assert_eq!(t.value_at(0.0), 0.0);
        assert!((t.value_at(0.75) - 0.5).abs() < 1e-6);
        assert!((t.value_at(1.5) - 0.75).abs() < 1e-6);
        assert_eq!(t.value_at(9.0), 0.5);
    }

    #[test]
    fn direct_overrides_groups_and_groups_combine_by_max() {
        let mut tl = Timeline::new(2);
        tl.add_group(MuscleId::new(0), Track::new(vec![(0.0, 0.3)]));
        tl.set_direct(MuscleId::new(0), Track::new(vec![(0.0, 0.9)]));
        tl.add_group(MuscleId::new(0), Track::new(vec![(0.0, 0.1)]));
        tl.add_group(MuscleId::new(1), Track::new(vec![(0.0, 0.2)]));
        tl.add_group(MuscleId::new(1), Track::new(vec![(0.0, 0.6)]));
        let mut out = [0.0; 2];
        tl.excitations_at(0.0, &mut out);
        assert_eq!(out, [0.9, 0.6]);
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed};

    /// `ci` cases, times `HAND_RENDER_PROPERTY_SCALE` when it is set (as the parser properties).
    fn scaled_cases(ci: u32) -> u32 {
        let scale = std::env::var("HAND_RENDER_PROPERTY_SCALE").ok();
        let scale: f64 = scale.and_then(|s| s.parse().ok()).unwrap_or(1.0);
        (f64::from(ci) * scale).clamp(1.0, f64::from(u32::MAX)) as u32
    }

    /// Keys at strictly increasing times in [0, 10] s with values in [0, 1].
    fn keys() -> impl Strategy<Value = Vec<(f32, f32)>> {
        proptest::collection::vec((0.001f32..1.0, 0.0f32..=1.0), 1..12).prop_map(|steps| {
            let mut t = 0.0;
            steps
                .into_iter()
                .map(|(dt, v)| {
                    let key = (t, v);
                    t += dt;
                    key
                })
                .collect()
        })
    }

    proptest! {
        #![proptest_config(Config {
            cases: scaled_cases(2000),
            rng_seed: RngSeed::Fixed(0x68616e64),
            failure_persistence: None,
            ..Config::default()
        })]

        #[test]
        fn values_stay_within_the_keyframes_range(keys in keys(), t in -1.0f32..12.0) {
            let lo = keys.iter().map(|k| k.1).fold(f32::INFINITY, f32::min);
            let hi = keys.iter().map(|k| k.1).fold(f32::NEG_INFINITY, f32::max);
            let v = Track::new(keys).value_at(t);
            prop_assert!(v >= lo && v <= hi, "{v} outside [{lo}, {hi}]");
        }

        #[test]
        fn keyframe_times_are_hit_exactly(keys in keys()) {
            let track = Track::new(keys.clone());
            for (t, v) in keys {
                prop_assert_eq!(track.value_at(t), v);
            }
        }

        #[test]
        fn values_between_two_keys_lie_between_them(keys in keys(), s in 0.0f32..=1.0) {
            let track = Track::new(keys.clone());
            for w in keys.windows(2) {
                let ((ta, va), (tb, vb)) = (w[0], w[1]);
                let v = track.value_at(ta + s * (tb - ta));
                prop_assert!(v >= va.min(vb) && v <= va.max(vb));
            }
        }
    }
}
