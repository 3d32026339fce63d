//! The muscle controller: from target joint motion to muscle activations, every physics
//! step, so that pose-keyed clips still move by their muscles (static optimisation, after
//! OpenSim's computed muscle control: Thelen, Anderson and Delp 2003).
//!
//! 1. Desired joint accelerations: a critically damped tracking law about the target's own
//!    velocity and acceleration, `a = q''* + 2 w (q'* - q') + w^2 (q* - q)`.
//! 2. Generalized torques that give them over the next step: the joint's own implicit
//!    spring and damper integrate backward (rapier's multibody), so the torque is
//!    `(I + D dt + K dt^2) a + K (q + dt q') + D q' - gravity`, with `I` the inertia of
//!    the joint's subtree about its axis.
//! 3. Activations in [0, 1] whose muscle torques `R (a F_active + F_passive)` best produce
//!    them, each joint's error weighed by its own stiffness (so a degree counts alike at
//!    every joint), plus a small penalty on the sum of squared activations so antagonists do
//!    not fight for nothing: a box-constrained least-squares problem, solved by projected
//!    Gauss-Seidel (see [`BoxQp`]).

/// Tunables of the controller, with their reasons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlParams {
    /// Natural frequency of the tracking law (rad/s). 20 rad/s settles an error to 2 % in
    /// about 0.2 s (4 / w): brisk enough to meet a keyframe within the 0.5 s an animator
    /// expects, slow enough that the explicit muscle forces stay smooth at a 1/144 s step.
    pub frequency: f32,
    /// Weight of the activation penalty against the tracking error, per muscle, in units
    /// of squared radians of error: 1e-4 trades an activation of 0.1 for 0.057 degrees of
    /// error, so tracking wins wherever it can be had and co-contraction is avoided.
    pub activation_weight: f32,
    /// Projected Gauss-Seidel sweeps per step, warm-started from the last step's answer.
    pub sweeps: u32,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            frequency: 20.0,
            activation_weight: 1e-4,
            sweeps: 40,
        }
    }
}

/// A box-constrained least-squares solver with its scratch space: minimises
/// `|A x - b|^2 + lambda |x|^2` over `0 <= x <= 1`.
///
/// Why a hand-written solver rather than clarabel or osqp: the problem is tiny (25
/// activations, box bounds only), the previous step's answer is an excellent start, and
/// projected Gauss-Seidel on the normal equations converges for any positive-definite
/// Hessian, allocates nothing once its scratch is sized, and is deterministic to the bit; an
/// interior-point solve would cost more than the whole physics step.
#[derive(Clone, Debug, Default)]
pub struct BoxQp {
    hessian: Vec<f32>,
    gradient: Vec<f32>,
}

impl BoxQp {
    /// Solves for `x` (its length is the number of unknowns; `a` holds `b.len()` rows of
    /// that many entries), starting from `x` as given.
    pub fn solve(&mut self, a: &[f32], b: &[f32], lambda: f32, sweeps: u32, x: &mut [f32]) {
        let n = x.len();
        let (hessian, gradient) = (&mut self.hessian, &mut self.gradient);
        // H = A^T A + lambda I, g = A^T b.
        hessian.clear();
        hessian.resize(n * n, 0.0);
        gradient.clear();
        gradient.resize(n, 0.0);
        for (row, &target) in a.chunks_exact(n).zip(b) {
            for (i, &ai) in row.iter().enumerate() {
                if ai == 0.0 {
                    continue;
                }
                gradient[i] += ai * target;
                for (h, &aj) in hessian[i * n..(i + 1) * n].iter_mut().zip(row) {
                    *h += ai * aj;
                }
            }
        }
        for i in 0..n {
            hessian[i * n + i] += lambda;
        }
        for _ in 0..sweeps {
            for i in 0..n {
                let h = &hessian[i * n..(i + 1) * n];
                let hx: f32 = h.iter().zip(x.iter()).map(|(h, x)| h * x).sum();
                x[i] = (x[i] - (hx - gradient[i]) / h[i]).clamp(0.0, 1.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_solver_meets_the_box_and_the_unconstrained_optimum() {
        // Two muscles on one joint, pulling opposite ways: the target needs only the first.
        let a = [2.0, -1.0];
        let b = [1.0];
        let mut qp = BoxQp::default();
        let mut x = [0.5, 0.5];
        qp.solve(&a, &b, 1e-6, 200, &mut x);
        assert!((x[0] - 0.5).abs() < 1e-3 && x[1] < 1e-3, "{x:?}");
        // Out of reach: the first saturates at 1.
        let b = [5.0];
        qp.solve(&a, &b, 1e-6, 200, &mut x);
        assert!((x[0] - 1.0).abs() < 1e-6 && x[1] == 0.0, "{x:?}");
    }
}
