//! Model validation: one-step-ahead (OSA) and model predicted output (MPO,
//! seed eq. 14) predictions, fit metrics, the five correlation tests of seed
//! eq. 17–18, and the `identify` report (docs/interfaces.md).
//!
//! - (the OSA, k-step and MPO predictions themselves are `model::predict`'s)
//! - [`metrics`]: SSE, MSE, RRSE, fit %
//! - [`correlation`]: the Billings–Voon tests
//! - [`portmanteau`], [`chi2`]: their calibrated verdict (χ² per test, Holm)
//! - [`report`]: the JSON report of `flexarm identify` and the page
//! - [`fresh`]: a model file validated on new data (`flexarm validate`,
//!   the page's "Validate on"), prepared by the model's recipe
//! - [`modes`]: a linear model's modes against the FD scheme's and the
//!   analytic ones ("Modes found"); [`horizon`]: RRSE against horizon
//!
//! [`evaluate`] is the whole procedure of the seed: the record is split at
//! `split` (samples `0..split` estimate, `split..` test);
//! - OSA is computed over the whole record from the measured outputs;
//! - MPO is one free run over the whole record from sample 0 (seeded with
//!   the first `lags.start()` measured samples), so the test part continues
//!   the free run across the split instead of being re-seeded there;
//! - metrics per part skip the seeded samples `t < lags.start()`, where the
//!   "prediction" is the measurement itself: train is
//!   `lags.start()..split`, test is `max(split, lags.start())..N`;
//! - the correlation tests use the OSA residuals `ε = y - ŷ` and the input of
//!   the test part only (held-out data); the verdict accounts for the
//!   estimation error of a model fitted on the estimation part through the
//!   model's lagged regressors on both parts ([`portmanteau`]).
//!
//! The spectrum comparison of the page uses `engine::signal` on `y` and
//! [`Evaluation::mpo`].

pub mod chi2;
pub mod correlation;
pub mod fresh;
pub mod horizon;
pub mod metrics;
pub mod modes;
pub mod portmanteau;
pub mod report;

pub use correlation::{Correlation, CorrelationTest, correlation_tests, correlation_tests_with};
pub use metrics::{Metrics, metrics};
pub use portmanteau::{EstimationError, LEVEL, RULE};
pub use report::Report;

use serde::{Deserialize, Serialize};

use crate::engine::model::Predictor;
use crate::engine::model::predict::{model_predicted_run, one_step_ahead};

/// OSA and MPO metrics on one part of the record.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartMetrics {
    /// One-step-ahead.
    pub osa: Metrics,
    /// Model predicted output (free run).
    pub mpo: Metrics,
}

/// Everything validation knows about a model on one record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// OSA prediction for every sample (measured `y` for `t < lags.start()`).
    pub osa: Vec<f64>,
    /// MPO (free run from 0) for every sample, capped if it diverged.
    pub mpo: Vec<f64>,
    /// Metrics on `lags.start()..split`.
    pub train: PartMetrics,
    /// Metrics on `max(split, lags.start())..N`.
    pub test: PartMetrics,
    /// The five tests on the test part's OSA residuals.
    pub correlations: Vec<Correlation>,
    /// First test sample (clamped to the record length).
    pub split: usize,
    /// Whether the free run was capped somewhere (see `model::predict`).
    pub mpo_diverged: bool,
    /// First capped free-run sample, if any.
    pub mpo_diverged_at: Option<usize>,
    /// Largest correlation lag.
    pub max_lag: usize,
    /// Standard errors of a linear (ARX) model's coefficients on the
    /// estimation part, when the caller adds them (`ident::arx::uncertainty`).
    #[serde(default)]
    pub coefficients: Option<crate::engine::ident::arx::uncertainty::CoefficientErrors>,
}

/// Validates `model` on the record `(u, y)` split at `split` (see the module
/// notes). Records of unequal length are cut to the shorter; `split` beyond
/// the end is clamped. Never panics.
pub fn evaluate(
    model: &dyn Predictor,
    u: &[f64],
    y: &[f64],
    split: usize,
    max_lag: usize,
) -> Evaluation {
    let n = u.len().min(y.len());
    let (u, y) = (&u[..n], &y[..n]);
    let split = split.min(n);
    let start = model.lags().start().min(n);

    let osa = one_step_ahead(model, u, y);
    let run = model_predicted_run(model, u, y, 0);
    let mpo = run.y_hat;

    let train = start.min(split)..split;
    let test = split.max(start)..n;
    let part = |r: std::ops::Range<usize>| PartMetrics {
        osa: metrics(&y[r.clone()], &osa[r.clone()]),
        mpo: metrics(&y[r.clone()], &mpo[r]),
    };

    let residuals: Vec<f64> = y[test.clone()]
        .iter()
        .zip(&osa[test.clone()])
        .map(|(a, b)| a - b)
        .collect();
    let est = estimation_error(model.lags(), u, y, train.clone(), test.clone());
    let correlations = correlation_tests_with(&u[test.clone()], &residuals, max_lag, est.as_ref());

    Evaluation {
        train: part(train),
        test: part(test),
        osa,
        mpo,
        correlations,
        split,
        mpo_diverged: run.diverged_at.is_some(),
        mpo_diverged_at: run.diverged_at,
        max_lag,
        coefficients: None,
    }
}

/// The regressor rows of the estimation part `train` and the test part
/// `test`, for the verdict's estimation-error term.
fn estimation_error(
    lags: crate::engine::model::Lags,
    u: &[f64],
    y: &[f64],
    train: std::ops::Range<usize>,
    test: std::ops::Range<usize>,
) -> Option<EstimationError> {
    let p = lags.ny + lags.nu;
    let rows = |r: std::ops::Range<usize>| {
        let mut out = Vec::with_capacity(r.len() * p);
        let (mut yp, mut up) = (vec![0.0; lags.ny], vec![0.0; lags.nu]);
        for t in r {
            lags.gather(y, u, t, &mut yp, &mut up);
            out.extend_from_slice(&yp);
            out.extend_from_slice(&up);
        }
        out
    };
    EstimationError::new(&rows(train), rows(test), p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ident::arx::ArxModel;
    use crate::engine::model::Lags;

    #[test]
    fn exact_model_has_zero_error_on_both_parts() {
        let m = ArxModel {
            lags: Lags::new(1, 1, 1),
            a: vec![0.9],
            b: vec![0.5],
        };
        let u: Vec<f64> = (0..200).map(|k| ((k * 13 % 7) as f64) - 3.0).collect();
        let mut y = vec![0.0; 200];
        for t in 1..200 {
            y[t] = 0.9 * y[t - 1] + 0.5 * u[t - 1];
        }
        let ev = evaluate(&m, &u, &y, 100, 10);
        assert_eq!(ev.train.osa.n, 99);
        assert_eq!(ev.test.osa.n, 100);
        assert!(ev.train.osa.sse < 1e-20 && ev.test.mpo.sse < 1e-20);
        assert!(!ev.mpo_diverged);
        assert_eq!(ev.correlations.len(), 5);
    }

    #[test]
    fn degenerate_splits_do_not_panic() {
        let m = ArxModel {
            lags: Lags::new(3, 1, 1),
            a: vec![0.1, 0.0, 0.0],
            b: vec![1.0],
        };
        let u = vec![1.0; 10];
        let y = vec![0.5; 12];
        for split in [0, 2, 10, 50] {
            let ev = evaluate(&m, &u, &y, split, 20);
            assert_eq!(ev.osa.len(), 10);
            assert!(ev.split <= 10);
        }
        let ev = evaluate(&m, &[], &[], 0, 20);
        assert_eq!(ev.test.osa.n, 0);
    }
}
