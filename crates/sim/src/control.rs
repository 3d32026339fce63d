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
//!    every joint) times the model file's `tracking_weight` where it sets one, plus a small
//!    penalty on the sum of squared activations so antagonists do not fight for nothing: a
//!    box-constrained least-squares problem, solved by projected Newton steps (see
//!    [`BoxQp`]).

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
    /// Newton iterations per step at most, warm-started from the last step's answer
    /// (three or four usually suffice).
    pub iterations: u32,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            frequency: 20.0,
            activation_weight: 1e-4,
            iterations: 12,
        }
    }
}

/// A box-constrained least-squares solver with its scratch space: minimises
/// `|A x - b|^2 + lambda |x|^2` over `0 <= x <= 1`.
///
/// Projected Newton (Bertsekas 1982): variables at a bound whose gradient pushes outward are
/// held there, a Newton step is taken on the others (Cholesky of their block of the
/// Hessian), projected back into the box and shortened until the objective falls. It
/// converges in a few iterations even along the nearly flat directions in which agonist and
/// antagonist co-contract, where first-order methods crawl. Why a hand-written solver rather
/// than clarabel or osqp: the problem is tiny (25 activations, box bounds only), the
/// previous step's answer is an excellent start, and this allocates nothing once its
/// scratch is sized and is deterministic to the bit; an interior-point solve would cost more
/// than the whole physics step.
#[derive(Clone, Debug, Default)]
pub struct BoxQp {
    hessian: Vec<f32>,
    gradient: Vec<f32>,
    /// Scratch: the Cholesky factor of the free block, the step, the trial point.
    factor: Vec<f64>,
    step: Vec<f64>,
    trial: Vec<f32>,
    free: Vec<usize>,
    /// Scratch: the gradient at the current point, and one row's nonzero entries.
    current: Vec<f64>,
    nonzero: Vec<(usize, f32)>,
}

impl BoxQp {
    /// Solves for `x` (its length is the number of unknowns; `a` holds `b.len()` rows of
    /// that many entries), starting from `x` as given, in at most `iterations` Newton steps.
    pub fn solve(&mut self, a: &[f32], b: &[f32], lambda: f32, iterations: u32, x: &mut [f32]) {
        let n = x.len();
        // H = A^T A + lambda I, c = A^T b; the objective is x^T H x / 2 - c^T x.
        self.hessian.clear();
        self.hessian.resize(n * n, 0.0);
        self.gradient.clear();
        self.gradient.resize(n, 0.0);
        // Rows are sparse (a hinge is crossed by a few muscles); a zero entry adds nothing.
        for (row, &target) in a.chunks_exact(n).zip(b) {
            self.nonzero.clear();
            self.nonzero
                .extend(row.iter().copied().enumerate().filter(|&(_, v)| v != 0.0));
            for &(i, ai) in &self.nonzero {
                self.gradient[i] += ai * target;
                let h = &mut self.hessian[i * n..(i + 1) * n];
                for &(j, aj) in &self.nonzero {
                    h[j] += ai * aj;
                }
            }
        }
        for i in 0..n {
            self.hessian[i * n + i] += lambda;
        }
        for xi in x.iter_mut() {
            *xi = xi.clamp(0.0, 1.0);
        }
        for _ in 0..iterations {
            let mut grad = std::mem::take(&mut self.current);
            grad.clear();
            grad.extend((0..n).map(|i| self.grad(x, i)));
            self.free.clear();
            self.free.extend(
                (0..n).filter(|&i| {
                    !((x[i] <= 0.0 && grad[i] > 0.0) || (x[i] >= 1.0 && grad[i] < 0.0))
                }),
            );
            let stepped = !self.free.is_empty() && self.newton_step(&grad);
            self.current = grad;
            if !stepped {
                break;
            }
            // Backtrack along the projected step until the objective falls.
            let before = self.objective(x);
            let mut t = 1.0f64;
            let mut improved = false;
            for _ in 0..20 {
                self.trial.clear();
                self.trial.extend_from_slice(x);
                for (k, &i) in self.free.iter().enumerate() {
                    self.trial[i] = (f64::from(x[i]) + t * self.step[k]).clamp(0.0, 1.0) as f32;
                }
                let trial = std::mem::take(&mut self.trial);
                let after = self.objective(&trial);
                self.trial = trial;
                if after < before {
                    x.copy_from_slice(&self.trial);
                    improved = true;
                    break;
                }
                t *= 0.5;
            }
            if !improved {
                break;
            }
        }
    }

    /// `(H x - c)_i`.
    fn grad(&self, x: &[f32], i: usize) -> f64 {
        let n = x.len();
        let hx: f64 = self.hessian[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(h, x)| f64::from(*h) * f64::from(*x))
            .sum();
        hx - f64::from(self.gradient[i])
    }

    /// `x^T H x / 2 - c^T x`.
    fn objective(&self, x: &[f32]) -> f64 {
        (0..x.len())
            .map(|i| {
                f64::from(x[i])
                    * (0.5 * (self.grad(x, i) + f64::from(self.gradient[i]))
                        - f64::from(self.gradient[i]))
            })
            .sum()
    }

    /// The Newton step `-H_FF^-1 g_F` on the free set into `self.step`; false when it is
    /// too small to matter or the block is not positive definite.
    fn newton_step(&mut self, grad: &[f64]) -> bool {
        let n = grad.len();
        let m = self.free.len();
        self.factor.clear();
        self.factor.resize(m * m, 0.0);
        // Cholesky: H_FF = L L^T, L stored row-major in the lower triangle.
        for r in 0..m {
            for c in 0..=r {
                let mut sum = f64::from(self.hessian[self.free[r] * n + self.free[c]]);
                for k in 0..c {
                    sum -= self.factor[r * m + k] * self.factor[c * m + k];
                }
                if r == c {
                    if sum <= 0.0 {
                        return false;
                    }
                    self.factor[r * m + r] = sum.sqrt();
                } else {
                    self.factor[r * m + c] = sum / self.factor[c * m + c];
                }
            }
        }
        // Solve L y = -g, then L^T d = y.
        self.step.clear();
        self.step.resize(m, 0.0);
        for r in 0..m {
            let mut sum = -grad[self.free[r]];
            for k in 0..r {
                sum -= self.factor[r * m + k] * self.step[k];
            }
            self.step[r] = sum / self.factor[r * m + r];
        }
        for r in (0..m).rev() {
            let mut sum = self.step[r];
            for k in r + 1..m {
                sum -= self.factor[k * m + r] * self.step[k];
            }
            self.step[r] = sum / self.factor[r * m + r];
        }
        self.step.iter().map(|d| d * d).sum::<f64>() > 1e-16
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
