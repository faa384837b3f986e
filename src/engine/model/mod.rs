//! The one interface every identified model offers to validation: a NARX
//! one-step predictor (seed eq. 12)
//!
//! ```text
//! ŷ(t) = f( y(t-1), …, y(t-ny),  u(t-d), …, u(t-d-nu+1) )
//! ```
//!
//! with `d` the input delay (default 1, the seed's form). Models work in the
//! data's own units: any normalisation is internal to the model.
//!
//! [`predict`]: one-step-ahead, k-step-ahead and free-run (model predicted
//! output) predictions of any [`Predictor`], which validation, the trainers
//! and the GA's objective all use.

pub mod predict;

pub use predict::{
    DIVERGENCE_FACTOR, FreeRun, k_step_ahead, model_predicted, model_predicted_into,
    model_predicted_run, one_step_ahead, one_step_ahead_into,
};

use serde::{Deserialize, Serialize};

/// Lag structure of a NARX/ARX model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Lags {
    /// Number of past outputs `y(t-1) … y(t-ny)`.
    pub ny: usize,
    /// Number of past inputs `u(t-d) … u(t-d-nu+1)`.
    pub nu: usize,
    /// Input delay `d` in samples (≥ 0; 1 is the seed's form).
    pub delay: usize,
}

impl Lags {
    /// `ny` past outputs, `nu` past inputs from delay `delay`.
    pub const fn new(ny: usize, nu: usize, delay: usize) -> Lags {
        Lags { ny, nu, delay }
    }

    /// The first sample index `t` at which every regressor exists.
    pub fn start(&self) -> usize {
        let u_reach = if self.nu == 0 {
            0
        } else {
            self.delay + self.nu - 1
        };
        self.ny.max(u_reach)
    }

    /// Fills `y_past[k] = y[t-1-k]` and `u_past[k] = u[t-d-k]`.
    ///
    /// # Panics
    /// If `t < self.start()` or the slices are shorter than the lags.
    pub fn gather(&self, y: &[f64], u: &[f64], t: usize, y_past: &mut [f64], u_past: &mut [f64]) {
        for k in 0..self.ny {
            y_past[k] = y[t - 1 - k];
        }
        for k in 0..self.nu {
            u_past[k] = u[t - self.delay - k];
        }
    }
}

/// A one-step-ahead NARX predictor. Validation (OSA, MPO, residuals,
/// correlation tests) needs nothing else of a model.
pub trait Predictor {
    /// The model's lag structure.
    fn lags(&self) -> Lags;
    /// `ŷ(t)` from `y_past[k] = y(t-1-k)` (k < ny) and `u_past[k] = u(t-d-k)`
    /// (k < nu), in the data's units.
    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64;
}
