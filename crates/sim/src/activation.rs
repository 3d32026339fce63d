//! Excitation to activation: equal (the thesis), or first-order dynamics.

use hand_model::MuscleId;

/// Every muscle's activation, and how it follows excitation.
#[derive(Clone, Debug)]
pub struct ActivationState {
    activation: Vec<f32>,
    dynamics: bool,
    rise: f32,
    fall: f32,
}

impl ActivationState {
    /// All muscles at rest; with `dynamics`, activation follows excitation with time constant
    /// `rise` (s) while rising and `fall` (s) while falling.
    pub fn new(count: usize, dynamics: bool, rise: f32, fall: f32) -> Self {
        Self {
            activation: vec![0.0; count],
            dynamics,
            rise,
            fall,
        }
    }

    /// Moves every activation towards its excitation over `dt` seconds (exactly, for constant
    /// excitation over the step), or sets it equal when dynamics are off.
    pub fn advance(&mut self, excitation: &[f32], dt: f32) {
        for (a, &u) in self.activation.iter_mut().zip(excitation) {
            let u = u.clamp(0.0, 1.0);
            if self.dynamics {
                let tau = if u > *a { self.rise } else { self.fall };
                *a = u + (*a - u) * (-dt / tau).exp();
            } else {
                *a = u;
            }
        }
    }

    /// Sets every activation to its excitation: the steady state of a muscle whose
    /// excitation has held for a long time.
    pub fn settle(&mut self, excitation: &[f32]) {
        for (a, &u) in self.activation.iter_mut().zip(excitation) {
            *a = u.clamp(0.0, 1.0);
        }
    }

    /// Sets muscle `i`'s activation.
    pub fn set(&mut self, i: MuscleId, a: f32) {
        self.activation[i.index()] = a.clamp(0.0, 1.0);
    }

    /// Whether activation follows excitation with a lag.
    pub fn has_dynamics(&self) -> bool {
        self.dynamics
    }

    /// The excitation in [0, 1] that brings muscle `i`'s activation as close to `target` as
    /// one step of `dt` can: the first-order response inverted, clamped (the target itself
    /// without dynamics).
    pub fn excitation_towards(&self, i: MuscleId, target: f32, dt: f32) -> f32 {
        if !self.dynamics {
            return target.clamp(0.0, 1.0);
        }
        let a = self.activation[i.index()];
        let tau = if target > a { self.rise } else { self.fall };
        let decay = (-dt / tau).exp();
        ((target - a * decay) / (1.0 - decay)).clamp(0.0, 1.0)
    }

    /// The activation of muscle `i`.
    pub fn activation(&self, i: MuscleId) -> f32 {
        self.activation[i.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rises_fast_and_falls_slowly() {
        let mut s = ActivationState::new(1, true, 0.01, 0.04);
        s.advance(&[1.0], 0.01);
        assert!((s.activation(MuscleId::new(0)) - (1.0 - (-1.0f32).exp())).abs() < 1e-5);
        s.advance(&[1.0], 0.1);
        s.advance(&[0.0], 0.04);
        assert!((s.activation(MuscleId::new(0)) - (-1.0f32).exp()).abs() < 1e-3);
        let mut off = ActivationState::new(1, false, 0.01, 0.04);
        off.advance(&[0.7], 0.001);
        assert_eq!(off.activation(MuscleId::new(0)), 0.7);
    }
}
