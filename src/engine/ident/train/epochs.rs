//! One epoch of each optimiser of [`MlpTrainer`] (Levenberg–Marquardt,
//! iRprop−, Adam) and the pass over the training rows they share: the SSE,
//! `Jᵀr` and (LM) the upper triangle of `JᵀJ`, with the free-run phase's
//! real-time recurrent derivatives. The criteria and the LM step are in the
//! module docs of `train`; the trainer's state and phases in `trainer`.

use nalgebra::{Cholesky, DMatrix};

use crate::engine::ident::train::config::{StopReason, Training};
use crate::engine::ident::train::trainer::MlpTrainer;

impl MlpTrainer {
    /// Adds the current `row` (a Jacobian row) with residual `e` to `grad`
    /// and, if `with_jtj`, to `JᵀJ` ([`Gram`]).
    pub(super) fn add_row(&mut self, e: f64, with_jtj: bool) {
        for (g, j) in self.grad.iter_mut().zip(&self.row) {
            *g += j * e;
        }
        if with_jtj {
            self.gram.add(&self.row);
        }
    }

    /// One pass over the training rows: SSE, `Jᵀr` into `grad`, and (if
    /// `with_jtj`) the upper triangle of `JᵀJ`. Allocation-free.
    ///
    /// Free-run phase: the regressor's output lags are the run's own past
    /// predictions, so the total derivative chains through them
    /// (real-time recurrent learning, exact for the whole run):
    ///
    /// ```text
    /// dŷ_k/dp = ∂f/∂p |_k + Σ_{j < min(ny, k)} ∂f/∂x_j |_k · dŷ_{k−1−j}/dp
    /// ```
    pub(super) fn accumulate(&mut self, with_jtj: bool) -> f64 {
        let np = self.net.n_params();
        let ny = self.cfg.lags.ny;
        self.grad.fill(0.0);
        if with_jtj {
            self.gram.clear();
        }
        let free = self.phase == Training::FreeRun;
        let mut sse = 0.0;
        for r in 0..self.n_train {
            self.x_row.copy_from_slice(self.reg.row(r));
            let fed = if free { ny.min(r) } else { 0 };
            for j in 0..fed {
                self.x_row[j] = self.free_run[r - 1 - j];
            }
            let yhat =
                self.net
                    .jacobian_row(&self.params, &self.x_row, &mut self.buf, &mut self.row);
            for (d, &f) in self.row.iter_mut().zip(&self.frozen) {
                if f {
                    *d = 0.0;
                }
            }
            if free && ny > 0 {
                self.net
                    .input_gradient(&self.params, &self.buf, &mut self.dx);
                for j in 0..fed {
                    let g = self.dx[j];
                    let slot = (r - 1 - j) % ny;
                    for (d, s) in self
                        .row
                        .iter_mut()
                        .zip(&self.sens[slot * np..(slot + 1) * np])
                    {
                        *d += g * s;
                    }
                }
                let slot = r % ny;
                self.sens[slot * np..(slot + 1) * np].copy_from_slice(&self.row);
                self.free_run[r] = yhat;
            }
            let e = yhat - self.reg.target[r];
            sse += e * e;
            self.add_row(e, with_jtj);
        }
        if with_jtj {
            self.gram.finish();
        }
        if sse.is_finite() { sse } else { f64::INFINITY }
    }

    /// LM with Marquardt's scaling: tries `(JᵀJ + μ·diag(JᵀJ)) Δp = −Jᵀr`
    /// with growing μ until the SSE falls. Scaling the damping by the
    /// curvature of each parameter makes the step invariant to the scale of
    /// its Jacobian column (a floor of 1e-12 of the largest diagonal keeps
    /// the system definite for parameters the data do not reach yet).
    /// Returns the stop reason if μ ran past `mu_max`.
    pub(super) fn lm_epoch(&mut self) -> Option<StopReason> {
        let np = self.net.n_params();
        let d_max = (0..np).map(|i| self.gram.at(i, i)).fold(0.0, f64::max);
        let floor = (1e-12 * d_max).max(1e-300);
        // Solved in the scaled variables z = D^½ Δp (D = diag(JᵀJ), floored):
        // (D^-½ JᵀJ D^-½ + μI) z = −D^-½ Jᵀr, the same step with a unit
        // diagonal, so Cholesky sees no spread of column scales.
        for i in 0..np {
            self.scale[i] = 1.0 / self.gram.at(i, i).max(floor).sqrt();
        }
        loop {
            // Column-major; Cholesky reads the lower triangle only.
            let a = self.a.as_mut_slice();
            for i in 0..np {
                let si = self.scale[i];
                for j in i..np {
                    a[i * np + j] = self.gram.at(i, j) * si * self.scale[j];
                }
                a[i * np + i] += self.mu;
                self.rhs[i] = -self.grad[i] * si;
            }
            let m = std::mem::replace(&mut self.a, DMatrix::zeros(0, 0));
            let solved = match Cholesky::new(m) {
                Some(ch) => {
                    ch.solve_mut(&mut self.rhs);
                    self.a = ch.unpack();
                    true
                }
                None => {
                    // Rare (μ tiny against a rank-deficient JᵀJ): rebuild the buffer.
                    self.a = DMatrix::zeros(np, np);
                    false
                }
            };
            if solved {
                for (((t, p), d), s) in self
                    .trial
                    .iter_mut()
                    .zip(&self.params)
                    .zip(self.rhs.iter())
                    .zip(&self.scale)
                {
                    *t = p + d * s;
                }
                let trial_sse = self.train_sse(true);
                if trial_sse < self.sse {
                    std::mem::swap(&mut self.params, &mut self.trial);
                    self.sse = trial_sse;
                    self.mu = (self.mu * self.cfg.mu_dec).max(1e-20);
                    return None;
                }
            }
            self.mu *= self.cfg.mu_inc;
            if self.mu > self.cfg.mu_max {
                return Some(StopReason::MuMax);
            }
        }
    }
    /// iRprop−: sign-based per-weight steps; a sign change shrinks the step
    /// and skips that weight's update for this epoch.
    pub(super) fn rprop_epoch(&mut self) {
        const INC: f64 = 1.2;
        const DEC: f64 = 0.5;
        const D_MAX: f64 = 50.0;
        const D_MIN: f64 = 1e-9;
        for k in 0..self.params.len() {
            let g = self.grad[k];
            let prod = g * self.s2[k];
            let mut gk = g;
            if prod > 0.0 {
                self.s1[k] = (self.s1[k] * INC).min(D_MAX);
            } else if prod < 0.0 {
                self.s1[k] = (self.s1[k] * DEC).max(D_MIN);
                gk = 0.0;
            }
            if gk != 0.0 {
                self.params[k] -= gk.signum() * self.s1[k];
            }
            self.s2[k] = gk;
        }
    }

    /// Adam, full batch, bias-corrected moments (β₁ = 0.9, β₂ = 0.999).
    pub(super) fn adam_epoch(&mut self) {
        const B1: f64 = 0.9;
        const B2: f64 = 0.999;
        const EPS: f64 = 1e-8;
        let t = (self.epoch - self.one_step_epochs) as i32;
        let c1 = 1.0 - B1.powi(t);
        let c2 = 1.0 - B2.powi(t);
        let lr = self.cfg.learning_rate;
        for k in 0..self.params.len() {
            let g = 2.0 * self.grad[k];
            self.s1[k] = B1 * self.s1[k] + (1.0 - B1) * g;
            self.s2[k] = B2 * self.s2[k] + (1.0 - B2) * g * g;
            let mh = self.s1[k] / c1;
            let vh = self.s2[k] / c2;
            self.params[k] -= lr * mh / (vh.sqrt() + EPS);
        }
    }
}
