//! One-step-ahead (OSA) and model predicted output (MPO, free run)
//! predictions of any [`Predictor`].
//!
//! ```text
//! OSA:  ŷ(t) = f( y(t-1) … y(t-ny),  u(t-d) … u(t-d-nu+1) )      measured past outputs
//! MPO:  ŷ(t) = f( ŷ(t-1) … ŷ(t-ny),  u(t-d) … u(t-d-nu+1) )      seed eq. 14: own past outputs
//! ```
//!
//! Regressors exist only from `t = lags.start()` on; before that both
//! predictions copy the measured `y(t)` (they are seeds, not predictions, and
//! the metrics of `validation::evaluate` skip them). With `ny = 0` the two are
//! identical (seed eq. 16).
//!
//! A free run of an unstable or badly trained model grows without bound.
//! [`model_predicted_run`] caps `|ŷ|` at [`DIVERGENCE_FACTOR`] times the
//! largest `|y|` of the record (non-finite values become the cap), keeps
//! going with the capped value, and reports the first capped sample, so that
//! metrics stay finite and the caller can say "diverged".
//!
//! The loops gather regressors into two buffers allocated once per call;
//! the `_into` variants write into a caller's buffer and allocate nothing
//! but those two small lag buffers.

use crate::engine::model::Predictor;

/// A free-run prediction is "diverged" once `|ŷ|` exceeds this many times the
/// largest `|y|` of the measured record (or of 1.0 when `y` is all zero).
pub const DIVERGENCE_FACTOR: f64 = 1e3;

/// A model predicted output with its divergence flag.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeRun {
    /// `ŷ(t)` for every sample (measured `y` where seeded).
    pub y_hat: Vec<f64>,
    /// First sample whose prediction was non-finite or beyond the cap
    /// (then capped), if any.
    pub diverged_at: Option<usize>,
}

/// One-step-ahead prediction for every sample `t < min(u.len(), y.len())`.
/// For `t < lags.start()` the measured `y[t]` is returned (no regressors).
pub fn one_step_ahead(model: &dyn Predictor, u: &[f64], y: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; u.len().min(y.len())];
    one_step_ahead_into(model, u, y, &mut out);
    out
}

/// [`one_step_ahead`] into `out` (`out.len()` samples; it must not exceed
/// `min(u.len(), y.len())`, else only that many are written).
pub fn one_step_ahead_into(model: &dyn Predictor, u: &[f64], y: &[f64], out: &mut [f64]) {
    let lags = model.lags();
    let n = out.len().min(u.len()).min(y.len());
    let start = lags.start().min(n);
    out[..start].copy_from_slice(&y[..start]);
    let mut y_past = vec![0.0; lags.ny];
    let mut u_past = vec![0.0; lags.nu];
    for (t, o) in out[..n].iter_mut().enumerate().skip(start) {
        lags.gather(y, u, t, &mut y_past, &mut u_past);
        *o = model.predict(&y_past, &u_past);
    }
}

/// Model predicted output (free run, seed eq. 14) from sample `from`: the
/// measured `y` is copied for every `t < from + lags.start()`, after which
/// the model's own outputs are fed back. Runaway values are capped (see the
/// module notes); use [`model_predicted_run`] to learn whether that happened.
pub fn model_predicted(model: &dyn Predictor, u: &[f64], y: &[f64], from: usize) -> Vec<f64> {
    model_predicted_run(model, u, y, from).y_hat
}

/// [`model_predicted`] with the divergence flag.
pub fn model_predicted_run(model: &dyn Predictor, u: &[f64], y: &[f64], from: usize) -> FreeRun {
    let mut y_hat = vec![0.0; u.len().min(y.len())];
    let diverged_at = model_predicted_into(model, u, y, from, &mut y_hat);
    FreeRun { y_hat, diverged_at }
}

/// [`model_predicted_run`] into `out` (`out.len()` samples, at most
/// `min(u.len(), y.len())`); returns the first capped sample, if any.
pub fn model_predicted_into(
    model: &dyn Predictor,
    u: &[f64],
    y: &[f64],
    from: usize,
    out: &mut [f64],
) -> Option<usize> {
    let lags = model.lags();
    let n = out.len().min(u.len()).min(y.len());
    let seeded = from.saturating_add(lags.start()).min(n);
    out[..seeded].copy_from_slice(&y[..seeded]);

    let max_abs = y[..n]
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let cap = DIVERGENCE_FACTOR * if max_abs > 0.0 { max_abs } else { 1.0 };

    let mut y_past = vec![0.0; lags.ny];
    let mut u_past = vec![0.0; lags.nu];
    let mut diverged_at = None;
    for t in seeded..n {
        // `out[..t]` holds the seeds and the model's own earlier outputs.
        lags.gather(out, u, t, &mut y_past, &mut u_past);
        let mut v = model.predict(&y_past, &u_past);
        if !v.is_finite() || v.abs() > cap {
            // NaN has no sign: put it at +cap so the record stays finite.
            v = if v.is_nan() { cap } else { v.clamp(-cap, cap) };
            diverged_at.get_or_insert(t);
        }
        out[t] = v;
    }
    diverged_at
}

/// k-steps-ahead prediction: `ŷ(t)` from the measured outputs up to
/// `o = max(t - k, lags.start() - 1)` and the model's own outputs after
/// that (a free run of `t - o` steps from origin `o`). `k = 1` is
/// [`one_step_ahead`]; `k ≥ N` (every origin clamped to the seeds) is the
/// free run [`model_predicted`] from sample 0; `k = 0` is treated as 1. For
/// `t < lags.start()` the measured `y[t]` is returned. Values are capped as
/// the free run's; cost `O(N·k)` model evaluations.
pub fn k_step_ahead(model: &dyn Predictor, u: &[f64], y: &[f64], k: usize) -> Vec<f64> {
    let n = u.len().min(y.len());
    if k.max(1) >= n {
        return model_predicted(model, u, y, 0);
    }
    let start = model.lags().start().min(n);
    let mut out = y[..start].to_vec();
    out.extend(k_step_ahead_range(model, u, y, k, start..n));
    out
}

/// [`k_step_ahead`]'s predictions at the instants of `range` only (each the
/// one [`k_step_ahead`] makes; the measured `y[t]` for `t < lags.start()`),
/// for `k < N`: a figure of the test part costs its own predictions, and a
/// long record can be predicted a part at a time. Cost `O(len·k)`.
pub fn k_step_ahead_range(
    model: &dyn Predictor,
    u: &[f64],
    y: &[f64],
    k: usize,
    range: std::ops::Range<usize>,
) -> Vec<f64> {
    let lags = model.lags();
    let n = u.len().min(y.len());
    let start = lags.start().min(n);
    let (from, to) = (range.start.min(n), range.end.min(n));
    let k = k.max(1);
    let mut out = Vec::with_capacity(to.saturating_sub(from));
    let max_abs = y[..n]
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let cap = DIVERGENCE_FACTOR * if max_abs > 0.0 { max_abs } else { 1.0 };
    // `run[j]` holds the output at sample `o + 1 - ny + j`: the ny measured
    // values up to the origin, then the predictions.
    let mut run = Vec::with_capacity(lags.ny + k);
    let mut y_past = vec![0.0; lags.ny];
    let mut u_past = vec![0.0; lags.nu];
    for t in from..to {
        if t < start {
            out.push(y[t]);
            continue;
        }
        let origin = (t.saturating_sub(k)).max(start.saturating_sub(1));
        let first = origin + 1; // first predicted sample
        let base = first - lags.ny; // sample of run[0]
        run.clear();
        run.extend_from_slice(&y[base..first]);
        for s in first..=t {
            // Output lags from `run`, input lags from `u`.
            for (j, v) in y_past.iter_mut().enumerate() {
                *v = run[s - 1 - j - base];
            }
            for (j, v) in u_past.iter_mut().enumerate() {
                *v = u[s - lags.delay - j];
            }
            let mut v = model.predict(&y_past, &u_past);
            if !v.is_finite() || v.abs() > cap {
                v = if v.is_nan() { cap } else { v.clamp(-cap, cap) };
            }
            run.push(v);
        }
        out.push(run[t - base]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::model::Lags;

    /// A linear predictor `ŷ(t) = Σ a_k y(t-k) + Σ b_k u(t-d-k)`: the ARX
    /// form, written here so the model layer's tests need no model above it.
    struct Linear {
        lags: Lags,
        a: Vec<f64>,
        b: Vec<f64>,
    }

    impl Predictor for Linear {
        fn lags(&self) -> Lags {
            self.lags
        }

        fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
            let ya: f64 = self.a.iter().zip(y_past).map(|(a, y)| a * y).sum();
            let ub: f64 = self.b.iter().zip(u_past).map(|(b, u)| b * u).sum();
            ya + ub
        }
    }

    fn arx(a: &[f64], b: &[f64], delay: usize) -> Linear {
        Linear {
            lags: Lags {
                ny: a.len(),
                nu: b.len(),
                delay,
            },
            a: a.to_vec(),
            b: b.to_vec(),
        }
    }

    #[test]
    fn osa_by_hand() {
        // ŷ(t) = 0.5 y(t-1) + 2 u(t-1)
        let m = arx(&[0.5], &[2.0], 1);
        let u = [1.0, 0.0, -1.0, 0.5];
        let y = [3.0, 1.0, 4.0, 1.0];
        let p = one_step_ahead(&m, &u, &y);
        assert_eq!(p, vec![3.0, 0.5 * 3.0 + 2.0, 0.5, 2.0 - 2.0]);
    }

    #[test]
    fn mpo_by_hand_feeds_back_own_output() {
        let m = arx(&[0.5], &[2.0], 1);
        let u = [1.0, 0.0, -1.0, 0.5];
        let y = [3.0, 1.0, 4.0, 1.0];
        let p = model_predicted(&m, &u, &y, 0);
        // ŷ1 = 1.5 + 2 = 3.5; ŷ2 = 1.75 + 0 = 1.75; ŷ3 = 0.875 - 2 = -1.125
        assert_eq!(p, vec![3.0, 3.5, 1.75, -1.125]);
        // From sample 2: y[0..3] are seeds, then ŷ3 = 0.5·4 - 2 = 0.
        let q = model_predicted(&m, &u, &y, 2);
        assert_eq!(q, vec![3.0, 1.0, 4.0, 0.0]);
    }

    #[test]
    fn osa_equals_mpo_without_output_lags() {
        let m = arx(&[], &[0.3, -0.1, 0.7], 2);
        let u: Vec<f64> = (0..50).map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0).collect();
        let y: Vec<f64> = (0..50).map(|k| (k as f64).cos()).collect();
        let osa = one_step_ahead(&m, &u, &y);
        let mpo = model_predicted(&m, &u, &y, 0);
        assert_eq!(osa, mpo);
    }

    #[test]
    fn unstable_model_is_capped_and_flagged() {
        let m = arx(&[2.0], &[1.0], 1);
        let u = vec![1.0; 2000];
        let y = vec![0.5; 2000];
        let run = model_predicted_run(&m, &u, &y, 0);
        assert!(run.y_hat.iter().all(|v| v.is_finite() && v.abs() <= 500.0));
        let t = run.diverged_at.expect("must diverge");
        // 0.5 → 2 → 5 → 11 → 23 → 47 → 95 → 191 → 383 → 767 (> 500 at t = 9)
        assert_eq!(t, 9);
    }

    #[test]
    fn k_step_is_osa_at_one_and_mpo_beyond_the_record() {
        let m = arx(&[1.2, -0.5], &[0.4, 0.3], 2);
        let n = 60;
        let u: Vec<f64> = (0..n).map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0).collect();
        let y: Vec<f64> = (0..n).map(|k| (k as f64 * 0.7).sin()).collect();
        assert_eq!(k_step_ahead(&m, &u, &y, 1), one_step_ahead(&m, &u, &y));
        assert_eq!(k_step_ahead(&m, &u, &y, 0), one_step_ahead(&m, &u, &y));
        let mpo = model_predicted(&m, &u, &y, 0);
        // start = 3: from k = n - 3 + 1 every origin is the seeds' end.
        for k in [n - 2, n, n + 7] {
            assert_eq!(k_step_ahead(&m, &u, &y, k), mpo, "k = {k}");
        }
        // Between the two: differs from both.
        let k5 = k_step_ahead(&m, &u, &y, 5);
        assert!(k5 != mpo && k5 != one_step_ahead(&m, &u, &y));
    }

    #[test]
    fn k_step_over_a_range_is_k_step_there() {
        let m = arx(&[1.2, -0.5], &[0.4, 0.3], 2);
        let n = 60;
        let u: Vec<f64> = (0..n).map(|k| ((k * 5 % 13) as f64 - 6.0) / 4.0).collect();
        let y: Vec<f64> = (0..n).map(|k| (k as f64 * 0.3).cos()).collect();
        for (k, range) in [
            (1, 30..60),
            (5, 30..45),
            (5, 0..60),
            (20, 45..60),
            (5, 1..4),
            (7, 58..70),
        ] {
            let all = k_step_ahead(&m, &u, &y, k);
            let part = k_step_ahead_range(&m, &u, &y, k, range.clone());
            let want = &all[range.start..range.end.min(n)];
            assert_eq!(part, want, "k = {k}, {range:?}");
        }
        // Before the lags' start (3), the measured outputs.
        assert_eq!(k_step_ahead_range(&m, &u, &y, 5, 0..3), y[..3]);
    }

    #[test]
    fn two_steps_by_hand() {
        // ŷ(t|t-2) = a (a y(t-2) + b u(t-2)) + b u(t-1)
        let (a, b) = (0.5, 2.0);
        let m = arx(&[a], &[b], 1);
        let u = [1.0, 0.0, -1.0, 0.5, 2.0];
        let y = [3.0, 1.0, 4.0, 1.0, 5.0];
        let p = k_step_ahead(&m, &u, &y, 2);
        assert_eq!(p[0], 3.0);
        assert_eq!(p[1], a * 3.0 + b * 1.0); // origin clamped to the seed
        for t in 2..5 {
            assert_eq!(
                p[t],
                a * (a * y[t - 2] + b * u[t - 2]) + b * u[t - 1],
                "t = {t}"
            );
        }
    }

    #[test]
    fn short_records_do_not_panic() {
        let m = arx(&[0.5, 0.1], &[1.0], 3);
        let u = [1.0, 2.0];
        let y = [0.0, 1.0, 2.0];
        assert_eq!(one_step_ahead(&m, &u, &y), vec![0.0, 1.0]);
        assert_eq!(model_predicted(&m, &u, &y, 10), vec![0.0, 1.0]);
        assert_eq!(k_step_ahead(&m, &u, &y, 3), vec![0.0, 1.0]);
        assert!(k_step_ahead(&m, &[], &[], 3).is_empty());
    }
}
