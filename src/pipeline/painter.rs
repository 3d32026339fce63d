//! Each frame's muscle colours, as the scene's `muscle_color` says: activation, tension as a
//! fraction of peak force, strain from rest length, or the anatomical plate's materials.

use anyhow::Result;
use hand_model::Model;
use hand_render_gpu::colormap::{BELLY_RED_BROWN, diverging, sequential};
use hand_scene::muscle_color::{MuscleColor, STRAIN_AT_FULL_COLOUR};
use hand_sim::PoseSnapshot;

/// Turns pose snapshots into per-muscle colours for one colouring.
pub struct MusclePainter {
    mode: MuscleColor,
    /// Per muscle: peak force (N) and rest length (mm).
    scales: Vec<(f32, f32)>,
}

impl MusclePainter {
    /// A painter of `model`'s muscles; fails only if a muscle has no peak force to scale by.
    pub fn new(model: &Model, mode: MuscleColor) -> Result<Self> {
        let scales = model
            .muscles
            .iter()
            .map(|m| Ok((hand_sim::hill_params(m)?.peak_force(), m.rest_length)))
            .collect::<Result<_>>()?;
        Ok(Self { mode, scales })
    }

    /// The colour of every muscle (model order, linear RGB) in `snapshot`.
    pub fn colors(&self, snapshot: &PoseSnapshot) -> Vec<[f32; 3]> {
        snapshot
            .muscles
            .iter()
            .zip(&self.scales)
            .map(|(m, &(peak, rest))| match self.mode {
                MuscleColor::Activation => sequential(m.activation),
                MuscleColor::Force => sequential(m.tension / peak),
                MuscleColor::Length => diverging((m.length - rest) / rest / STRAIN_AT_FULL_COLOUR),
                MuscleColor::Anatomy => BELLY_RED_BROWN,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_sim::MuscleState;

    fn snapshot(
        model: &Model,
        f: impl Fn(usize, &hand_model::Muscle) -> MuscleState,
    ) -> PoseSnapshot {
        PoseSnapshot {
            muscles: model
                .muscles
                .iter()
                .enumerate()
                .map(|(i, m)| f(i, m))
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn each_colouring_reads_its_own_quantity() {
        let model = hand_model::thesis_model().unwrap();
        let fdp_id = model.muscle("mla011d").unwrap();
        let fdp = fdp_id.index();
        let peak = hand_sim::hill_params(&model.muscles[fdp_id])
            .unwrap()
            .peak_force();
        // Every muscle half active, pulling half its peak, the first shortened and the rest
        // lengthened by the saturating strain.
        let state = snapshot(&model, |i, m| MuscleState {
            activation: 0.5,
            tension: 0.5 * hand_sim::hill_params(m).unwrap().peak_force(),
            length: m.rest_length * if i == 0 { 0.9 } else { 1.1 },
        });
        let by = |mode| MusclePainter::new(&model, mode).unwrap().colors(&state);
        assert_eq!(by(MuscleColor::Activation)[fdp], sequential(0.5));
        assert_eq!(by(MuscleColor::Force)[fdp], sequential(0.5));
        let lengths = by(MuscleColor::Length);
        let near = |a: [f32; 3], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-4);
        assert!(near(lengths[0], diverging(-1.0)), "{:?}", lengths[0]);
        assert!(near(lengths[fdp], diverging(1.0)), "{:?}", lengths[fdp]);
        // Full tension is the top of the map whatever the activation.
        let pulling = snapshot(&model, |_, _| MuscleState {
            activation: 0.0,
            tension: peak,
            length: 0.0,
        });
        let force = MusclePainter::new(&model, MuscleColor::Force)
            .unwrap()
            .colors(&pulling);
        assert_eq!(force[fdp], sequential(1.0));
        // The anatomical colouring shows no quantity: every belly is red-brown.
        let plain = MusclePainter::new(&model, MuscleColor::Anatomy)
            .unwrap()
            .colors(&pulling);
        assert!(plain.iter().all(|c| *c == BELLY_RED_BROWN));
    }
}
