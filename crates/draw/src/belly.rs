//! How thick a muscle's tube is along its path: a belly from the origin to the
//! musculotendinous junction, as thick as the muscle's physiological cross-section, a thin
//! tendon from there to the insertion, smooth tapers between; and the belly swelling as its
//! fibres shorten, keeping their volume.

use glam::Vec3;
use hand_model::{Model, Muscle};

/// Tendon radius (mm): finger flexor and extensor tendons are 2-3 mm across.
pub const TENDON_RADIUS: f32 = 1.3;
/// Belly radius of a muscle whose model file gives no `pcsa` (mm).
pub const DEFAULT_BELLY_RADIUS: f32 = 2.6;
/// By default the fibres end this far along the path from the origin to where it leaves the
/// forearm: the extrinsic hand muscles' musculotendinous junctions lie in the distal forearm,
/// their tendons crossing the wrist.
pub const DEFAULT_JUNCTION_OF_FOREARM: f32 = 0.75;
/// The fibres' share of a path with no control point on the forearm.
pub const DEFAULT_JUNCTION: f32 = 0.5;
/// Length of path over which a belly narrows, into its tendon (centred on the junction) and to
/// its origin's attachment, per mm of radius it loses: a smoothstep over 6 mm per mm of radius
/// is at most 0.25 mm of radius per mm of path, a taper of 14 degrees...
pub const TAPER_MM_PER_MM: f32 = 6.0;
/// ... and never shorter than this (mm).
pub const MIN_TAPER_MM: f32 = 20.0;
/// The range a belly's radius may swell or thin to as its fibres shorten or lengthen
/// (fraction of its resting radius): volume conservation gives `sqrt(rest fibre length /
/// fibre length)`; past these bounds a fibre would have to shorten below 44 % or lengthen
/// past 156 % of its rest length, beyond what the joints' ranges ask of these muscles.
pub const BELLY_SWELL: (f32, f32) = (0.8, 1.5);

/// Belly radius (mm) of a round belly of `pcsa` cm^2.
pub fn belly_radius(pcsa: Option<f32>) -> f32 {
    pcsa.map_or(DEFAULT_BELLY_RADIUS, |a| {
        (a * 100.0 / std::f32::consts::PI).sqrt()
    })
}

/// A muscle's radius profile, fixed at rest.
#[derive(Clone, Debug)]
pub struct BellyProfile {
    /// Per path sample (insertion first), how much of the belly's radius it has: 0 on the
    /// tendon, 1 in the belly.
    weights: Vec<f32>,
    /// Resting belly radius (mm).
    radius: f32,
    /// The sampled path's rest length (mm).
    rest_length: f32,
    /// The fibres' rest length, origin to junction (mm).
    fibre_length: f32,
}

impl BellyProfile {
    /// The profile of `muscle` of `model` over its rest-pose path `samples` (insertion first).
    pub fn new(model: &Model, muscle: &Muscle, samples: &[Vec3]) -> Self {
        // Arc length from the origin (the last sample) at every sample.
        let mut from_origin = vec![0.0f32; samples.len()];
        for k in (0..samples.len().saturating_sub(1)).rev() {
            from_origin[k] = from_origin[k + 1] + samples[k].distance(samples[k + 1]);
        }
        let rest_length = from_origin.first().copied().unwrap_or(0.0);
        let junction = muscle
            .junction
            .unwrap_or_else(|| default_junction(model, muscle, samples, &from_origin));
        let fibre_length = junction * rest_length;
        let radius = belly_radius(muscle.pcsa);
        let taper = (TAPER_MM_PER_MM * (radius - TENDON_RADIUS).abs()).max(MIN_TAPER_MM);
        let smooth = |x: f32| {
            let x = x.clamp(0.0, 1.0);
            x * x * (3.0 - 2.0 * x)
        };
        let weights = from_origin
            .iter()
            .map(|&s| {
                let into_tendon = (s - fibre_length) / taper + 0.5;
                (1.0 - smooth(into_tendon)) * smooth(s / taper)
            })
            .collect();
        Self {
            weights,
            radius,
            rest_length,
            fibre_length,
        }
    }

    /// Per path sample (insertion first), how much of it is belly: 0 on the tendon, 1 in the
    /// belly, in between along the tapers.
    pub fn belly_share(&self) -> &[f32] {
        &self.weights
    }

    /// The resting belly radius (mm).
    pub fn belly_radius(&self) -> f32 {
        self.radius
    }

    /// The fibres' rest length (mm).
    pub fn fibre_length(&self) -> f32 {
        self.fibre_length
    }

    /// The musculotendinous junction as a model file's `junction` gives it: the fibres'
    /// share of the rest path.
    pub fn junction(&self) -> f32 {
        if self.rest_length > 0.0 {
            self.fibre_length / self.rest_length
        } else {
            DEFAULT_JUNCTION
        }
    }

    /// How much a belly swells when its path is `length` mm long: the tendon does not stretch,
    /// so the fibres take the whole change, and keep their volume.
    pub fn swell(&self, length: f32) -> f32 {
        if self.fibre_length <= 0.0 {
            return 1.0;
        }
        let fibres = (self.fibre_length + length - self.rest_length).max(1e-3);
        (self.fibre_length / fibres)
            .sqrt()
            .clamp(BELLY_SWELL.0, BELLY_SWELL.1)
    }

    /// Writes the radius at every sample for a path `length` mm long.
    pub fn radii(&self, length: f32, out: &mut Vec<f32>) {
        let belly = self.radius * self.swell(length);
        out.clear();
        out.extend(
            self.weights
                .iter()
                .map(|w| TENDON_RADIUS + (belly - TENDON_RADIUS) * w),
        );
    }
}

/// [`DEFAULT_JUNCTION_OF_FOREARM`] of the way from the origin to where the path leaves the
/// forearm (the sample nearest its most distal control point on a forearm body), as a
/// fraction of the path.
fn default_junction(model: &Model, muscle: &Muscle, samples: &[Vec3], from_origin: &[f32]) -> f32 {
    let total = from_origin.first().copied().unwrap_or(0.0);
    let leaves = muscle
        .points
        .iter()
        .find(|p| model.is_forearm(p.body))
        .and_then(|p| {
            samples
                .iter()
                .zip(from_origin)
                .min_by(|a, b| a.0.distance(p.rest).total_cmp(&b.0.distance(p.rest)))
                .map(|(_, s)| *s)
        });
    match leaves {
        Some(s) if total > 0.0 => DEFAULT_JUNCTION_OF_FOREARM * s / total,
        _ => DEFAULT_JUNCTION,
    }
}
