//! Training of the NARX MLP: Levenberg–Marquardt (default), iRprop− and
//! Adam, one epoch per step so a worker can report progress.
//!
//! - [`config`]: [`MlpConfig`] and its choices, [`EpochReport`], [`Winner`]
//! - [`init`]: seeded Nguyen–Widrow weights and the least-squares start
//! - [`trainer`]: [`MlpTrainer`], one start through its two phases
//! - [`fit`]: [`MlpFit`], the default identification: several starts, the
//!   winner chosen on the validation rows, least squares as the floor
//! - `gram`: the blocked accumulation of `JᵀJ` for Levenberg–Marquardt
//!
//! Criteria, in normalised units over the training rows `k`:
//!
//! ```text
//! one-step (series-parallel):  r_k = f(x_k; p) − y_n(k),     x_k from measured past outputs
//! free run (parallel, output error):  r_k = ŷ_k − y_n(k),   ŷ_k = f(x̂_k; p),
//!     x̂_k = x_k with y(k−1−j) replaced by ŷ_{k−1−j} (j < ny) once the run has them
//! SSE(p) = Σ_k r_k²,   ∇SSE = 2 Jᵀ r,   J[k][i] = dŷ_k/dp_i
//! ```
//!
//! One-step: `J` is the backpropagated gradient of each row
//! ([`crate::engine::ident::Net::jacobian_row`]). Free run: the total
//! derivative through the fed-back outputs (real-time recurrent learning,
//! as NNSYSID's `nnoe`), `dŷ_k/dp = ∂f/∂p + Σ_j ∂f/∂x_j · dŷ_{k−1−j}/dp`.
//!
//! Levenberg–Marquardt: per epoch, `JᵀJ` and `Jᵀr` in one pass over the
//! rows (J kept only in blocks of 16 rows), then `(JᵀJ + μ·diag(JᵀJ)) Δp = −Jᵀr` by Cholesky
//! (Marquardt's scaling: the damping follows each parameter's curvature).
//! A step is accepted only if the SSE falls (`μ ← μ·mu_dec`), otherwise
//! `μ ← μ·mu_inc` and the solve is retried within the epoch until
//! `μ > mu_max` (stop). So the training SSE never rises within a phase.
//!
//! Rows: the estimation part's regressors, of which the last `val_fraction`
//! (default 30 %) are validation rows, never trained on, that keep the best
//! weights: the one-step phase by their one-step SSE, stopped early after
//! `max_fail` epochs without a new best (MATLAB's early stopping); the
//! free-run phase, which runs its whole `free_run_epochs` budget because
//! its validation error is not monotone, and the choice between starts by
//! [`Selection`] (default their free-run SSE over the validation rows, the
//! run started afresh at the first validation row from the measured outputs
//! before it). The least-squares start is fitted on the training rows
//! only. Nothing outside the estimation part is ever used.
//!
//! Why afresh (issue 29): so the validation rows judge the model from a
//! state it did not shape. From the first estimation row, the state the run
//! enters the validation rows with is the end of the training run the
//! free-run phase fitted, and on an arm with undamped modes a model can
//! continue its own run well and a run from measured outputs badly. (The
//! test figure, a run from the first sample, is judged by neither.) On arm 2 of
//! `tests/integration/random_arms.rs` the linear fine-tunings scored 860×
//! better than least squares that way and free-ran the validation rows from
//! the measured outputs 5× worse; the network kept free-ran the test half at
//! 1.07× least squares, and at 0.03× once judged afresh. (The one-step
//! phase's early stopping, under `Selection::FreeRun`, keeps the long run.)
//!
//! Why free-run training: least squares minimises the one-step error, and on
//! noise-free linear arm data a one-step-trained network matches it, no
//! better (each epoch raised the validation error, the start was kept). The
//! figure users judge is the free run; training on it lowers the test free
//! run below least squares (tests/integration/identification.rs, README).
//!
//! Stopping rules: `epochs` (one-step phase) or `free_run_epochs` reached,
//! training SSE ≤ `goal`, `‖∇SSE‖ < min_grad`, `μ > mu_max` (LM only),
//! `max_fail` validation failures (one-step phase only).

pub mod config;
mod epochs;
pub mod fit;
mod gram;
pub mod init;
pub mod trainer;

#[cfg(test)]
mod tests;

pub use config::{
    EpochReport, InitKind, MlpConfig, Selection, StopReason, TrainerKind, Training, Winner,
};
pub use fit::MlpFit;
pub use trainer::MlpTrainer;
