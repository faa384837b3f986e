//! ARX order selection (issue 15; MATLAB's `arxstruc` + `selstruc`, Ljung,
//! *System Identification*, §16.4): for every order k = ny = nu in
//! `1..=max_order` the least-squares ARX fit on the estimation part, its
//! one-step loss on the test part, and an information criterion on the
//! estimation part. The page's "Order selection" chart draws it.
//!
//! Criteria (m scored samples, p = 2k parameters, SSE of the one-step
//! errors on the estimation part, data units):
//!
//! ```text
//! AIC = m·ln(SSE/m) + 2p       Akaike; also the GA's "best of attempted orders"
//! MDL = m·ln(SSE/m) + p·ln m   Rissanen; consistent: AIC may pick a higher
//!                              order than the truth (P ≈ 0.14 per extra pair
//!                              of parameters, χ²₂ > 4), MDL not as m grows
//! ```
//!
//! Every order is fitted on the same rows (t from the highest order's first
//! usable sample to the split), so SSEs and criteria compare like with like;
//! the test loss likewise uses the same test rows for every order.
//!
//! One QR for all orders: with the regressor columns interleaved as
//! `[y(t-1), u(t-d), y(t-2), u(t-d-1), …]` order k's regressors are the
//! first 2k columns, so the Householder QR of the whole matrix, built two
//! columns per [`OrderScan::step`] (left-looking: the earlier reflectors
//! are applied to the new columns, then theirs are formed), gives each
//! order: `R[..2k, ..2k] θ = (Qᵀy)[..2k]`, and its SSE is
//! `Σ_{i ≥ 2k} (Qᵀy)_i²` because the later reflectors only rotate rows
//! ≥ 2k (they keep that sum). Cost O(m·K²) for all K orders, a small
//! slice per step. Columns are scaled to unit RMS first, so the rank test
//! of `core::lsq` compares like with like.

use serde::{Deserialize, Serialize};

use super::ArxModel;
use crate::engine::core::lsq;
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::{IdentError, IdentInput};
use crate::engine::model::Lags;

/// ny = nu = k with input delay `delay`.
fn lags(k: usize, delay: usize) -> Lags {
    Lags {
        ny: k,
        nu: k,
        delay,
    }
}

/// An information criterion for choosing the order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// Akaike: `m·ln(SSE/m) + 2p` (the default, as the GA's order scan).
    #[default]
    Aic,
    /// Rissanen's minimum description length: `m·ln(SSE/m) + p·ln m`.
    Mdl,
}

impl Criterion {
    /// The criterion of a fit with `params` parameters whose `residuals`
    /// errors sum to `sse` (a zero SSE counts as the smallest positive).
    pub fn score(self, residuals: usize, sse: f64, params: usize) -> f64 {
        let m = residuals.max(1) as f64;
        let fit = m * crate::engine::core::maths::log(sse.max(f64::MIN_POSITIVE) / m);
        let p = params as f64;
        match self {
            Criterion::Aic => fit + 2.0 * p,
            Criterion::Mdl => fit + p * crate::engine::core::maths::log(m),
        }
    }

    /// "AIC" or "MDL".
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Aic => "AIC",
            Criterion::Mdl => "MDL",
        }
    }
}

/// One order of the scan.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderPoint {
    /// k = ny = nu.
    pub order: usize,
    /// The least-squares model of this order (data units).
    pub model: ArxModel,
    /// One-step SSE on the estimation rows ([`OrderScan::rows`] of them).
    pub estimation_sse: f64,
    /// One-step SSE on the test rows ([`OrderScan::test_rows`] of them).
    pub test_sse: f64,
    /// Akaike's criterion on the estimation rows.
    pub aic: f64,
    /// The MDL criterion on the estimation rows.
    pub mdl: f64,
    /// A regressor was linearly dependent on the others (its coefficient
    /// is 0): the data do not determine this order.
    pub rank_deficient: bool,
}

impl OrderPoint {
    /// The value of `c` for this order.
    pub fn criterion(&self, c: Criterion) -> f64 {
        match c {
            Criterion::Aic => self.aic,
            Criterion::Mdl => self.mdl,
        }
    }
}

/// A stepped scan of ARX orders `1..=max_order` (see the module docs).
pub struct OrderScan {
    u: Vec<f64>,
    y: Vec<f64>,
    delay: usize,
    max_order: usize,
    /// First estimation row (every order's regressors exist from here).
    first: usize,
    split: usize,
    /// Column-major `rows × 2·max_order` regressors, reduced as the QR grows.
    a: Vec<f64>,
    tau: Vec<f64>,
    scale: Vec<f64>,
    target: Vec<f64>,
    qtb: Vec<f64>,
    theta: Vec<f64>,
    points: Vec<OrderPoint>,
}

impl OrderScan {
    /// Prepares the scan of orders `1..=max_order` with input delay `delay`,
    /// estimating on samples `..split` and testing on `split..`. The highest
    /// order is lowered, if need be, to the largest whose estimation part
    /// has at least twice as many rows as parameters ([`OrderScan::max_order`]
    /// says what is scanned).
    ///
    /// # Errors
    /// Mismatched lengths, an empty estimation or test part, a non-finite
    /// sample, or too few samples for order 1.
    pub fn new(
        u: &[f64],
        y: &[f64],
        split: usize,
        delay: usize,
        max_order: usize,
    ) -> Result<OrderScan, IdentError> {
        // Order 1 on the estimation part, then the test part's samples too
        // (the test loss reads them).
        let input = IdentInput::new(u, y, 0..split, lags(1, delay))?;
        if split >= y.len() {
            let last = y.len().saturating_sub(1) as f64;
            let unit = "samples: the test part must not be empty";
            return Err(OutOfRange::new("split", unit, split as f64, 1.0, last)
                .whole()
                .into());
        }
        input.check_finite(0..y.len())?;
        // Order 1 needs twice its 2 parameters in rows.
        input.require_rows(4)?;
        let start = |k: usize| lags(k, delay).start();
        let fits = |k: usize| split.saturating_sub(start(k)) >= 4 * k;
        let k_max = (1..=max_order)
            .rev()
            .find(|&k| fits(k))
            .ok_or(IdentError::NoOrders)?;
        let first = start(k_max);
        let rows = split - first;
        let target = y[first..split].to_vec();
        Ok(OrderScan {
            u: u.to_vec(),
            y: y.to_vec(),
            delay,
            max_order: k_max,
            first,
            split,
            a: vec![0.0; rows * 2 * k_max],
            tau: vec![0.0; 2 * k_max],
            scale: vec![1.0; 2 * k_max],
            qtb: target.clone(),
            target,
            theta: vec![0.0; 2 * k_max],
            points: Vec::with_capacity(k_max),
        })
    }

    /// The highest order scanned.
    pub fn max_order(&self) -> usize {
        self.max_order
    }

    /// Estimation rows scored by every order.
    pub fn rows(&self) -> usize {
        self.split - self.first
    }

    /// Test rows scored by every order.
    pub fn test_rows(&self) -> usize {
        self.y.len() - self.split.max(self.first)
    }

    /// The orders fitted so far, ascending.
    pub fn points(&self) -> &[OrderPoint] {
        &self.points
    }

    /// True once every order is fitted.
    pub fn done(&self) -> bool {
        self.points.len() == self.max_order
    }

    /// Fits the next order (two more QR columns); true when the scan is done.
    pub fn step(&mut self) -> bool {
        if self.done() {
            return true;
        }
        let k = self.points.len() + 1;
        let m = self.rows();
        for j in [2 * k - 2, 2 * k - 1] {
            // Column j: y(t-1-i) for j = 2i, u(t-d-i) for j = 2i+1.
            let i = j / 2;
            let (done, rest) = self.a.split_at_mut(j * m);
            let col = &mut rest[..m];
            for (r, c) in col.iter_mut().enumerate() {
                let t = self.first + r;
                *c = if j % 2 == 0 {
                    self.y[t - 1 - i]
                } else {
                    self.u[t - self.delay - i]
                };
            }
            let rms = (col.iter().map(|v| v * v).sum::<f64>() / m as f64).sqrt();
            let s = if rms > 0.0 { rms } else { 1.0 };
            col.iter_mut().for_each(|v| *v /= s);
            self.scale[j] = s;
            lsq::apply_qt(done, m, j, &self.tau[..j], col);
            lsq::qr_in_place(&mut col[j..], m - j, 1, &mut self.tau[j..=j]);
        }
        let n = 2 * k;
        self.qtb.copy_from_slice(&self.target);
        lsq::apply_qt(&self.a, m, n, &self.tau[..n], &mut self.qtb);
        lsq::solve_r(&self.a, m, n, &self.qtb, &mut self.theta[..n]);
        let (estimation_sse, rank_deficient) = lsq::residual(&self.a, m, n, &self.qtb);
        let coef = |j: usize| self.theta[j] / self.scale[j];
        let model = ArxModel {
            lags: lags(k, self.delay),
            a: (0..k).map(|i| coef(2 * i)).collect(),
            b: (0..k).map(|i| coef(2 * i + 1)).collect(),
        };
        let test_sse = (self.split.max(self.first)..self.y.len())
            .map(|t| {
                let yhat: f64 = (0..k)
                    .map(|i| {
                        model.a[i] * self.y[t - 1 - i] + model.b[i] * self.u[t - self.delay - i]
                    })
                    .sum();
                (self.y[t] - yhat).powi(2)
            })
            .sum();
        self.points.push(OrderPoint {
            order: k,
            estimation_sse,
            test_sse,
            aic: Criterion::Aic.score(m, estimation_sse, n),
            mdl: Criterion::Mdl.score(m, estimation_sse, n),
            rank_deficient,
            model,
        });
        self.done()
    }

    /// Fits every remaining order.
    pub fn run(&mut self) {
        while !self.step() {}
    }

    /// The order with the lowest criterion `c` among those fitted (ties go
    /// to the lower order), `None` before the first step.
    pub fn chosen(&self, c: Criterion) -> Option<usize> {
        self.points
            .iter()
            .fold(None::<&OrderPoint>, |best, p| match best {
                Some(b) if b.criterion(c) <= p.criterion(c) => Some(b),
                _ => Some(p),
            })
            .map(|p| p.order)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ident::arx::fit_least_squares;
    use rand::{RngExt, SeedableRng};

    /// A 4th-order ARX system (two lightly damped pole pairs, as an arm's
    /// two first modes), driven by white noise, with white equation noise
    /// of sd `noise` (so least squares is consistent).
    fn arx4(n: usize, noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut gauss = move || {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        // A(z) = (z² - 2r₁cos w₁ z + r₁²)(z² - 2r₂cos w₂ z + r₂²).
        let (r1, w1, r2, w2) = (0.95f64, 0.3f64, 0.9f64, 1.1f64);
        let p = [-2.0 * r1 * w1.cos(), r1 * r1];
        let q = [-2.0 * r2 * w2.cos(), r2 * r2];
        let c = [
            p[0] + q[0],
            p[1] + q[1] + p[0] * q[0],
            p[0] * q[1] + p[1] * q[0],
            p[1] * q[1],
        ];
        let a: Vec<f64> = c.iter().map(|v| -v).collect();
        let b = [1.0, 0.5, -0.3, 0.2];
        let u: Vec<f64> = (0..n).map(|_| gauss()).collect();
        let mut y = vec![0.0; n];
        for t in 4..n {
            y[t] = (0..4)
                .map(|i| a[i] * y[t - 1 - i] + b[i] * u[t - 1 - i])
                .sum::<f64>()
                + noise * gauss();
        }
        (u, y)
    }

    #[test]
    fn aic_is_the_ga_criterion_and_mdl_penalises_more() {
        let (m, sse, p) = (500, 2.5, 6);
        let fit = 500.0 * (2.5f64 / 500.0).ln();
        assert!((Criterion::Aic.score(m, sse, p) - (fit + 12.0)).abs() < 1e-9);
        assert!((Criterion::Mdl.score(m, sse, p) - (fit + 6.0 * 500f64.ln())).abs() < 1e-9);
        assert!(Criterion::Aic.score(m, 0.0, p).is_finite());
    }

    #[test]
    fn every_order_equals_its_own_least_squares_fit_on_the_same_rows() {
        let (u, y) = arx4(1200, 0.05, 3);
        let mut scan = OrderScan::new(&u, &y, 600, 1, 8).unwrap();
        scan.run();
        let first = 600 - scan.rows();
        assert_eq!(first, 8);
        for p in scan.points() {
            let ls = fit_least_squares(&u, &y, lags(p.order, 1), first..600).unwrap();
            for (x, want) in p
                .model
                .a
                .iter()
                .chain(&p.model.b)
                .zip(ls.a.iter().chain(&ls.b))
            {
                assert!(
                    (x - want).abs() < 1e-8 * want.abs().max(1.0),
                    "order {}: {x} vs {want}",
                    p.order
                );
            }
            let sse: f64 = (first..600)
                .map(|t| {
                    let yhat: f64 = (0..p.order)
                        .map(|i| ls.a[i] * y[t - 1 - i] + ls.b[i] * u[t - 1 - i])
                        .sum();
                    (y[t] - yhat).powi(2)
                })
                .sum();
            assert!(
                (p.estimation_sse - sse).abs() < 1e-9 * sse,
                "order {}: {} vs {sse}",
                p.order,
                p.estimation_sse
            );
            assert!(!p.rank_deficient);
        }
    }

    #[test]
    fn the_criteria_find_the_true_order_and_the_test_loss_flattens_there() {
        // Five noise realisations of a 4th-order system, 2000 samples, half
        // for estimation. MDL must find 4 every time; AIC never below 4 (it
        // may overfit, ~20 % of the time in theory) and 4 in most runs.
        let mut aic_exact = 0;
        for seed in 1..=5 {
            let (u, y) = arx4(2000, 0.1, seed);
            let mut scan = OrderScan::new(&u, &y, 1000, 1, 20).unwrap();
            scan.run();
            assert_eq!(scan.max_order(), 20);
            assert_eq!(scan.chosen(Criterion::Mdl), Some(4), "seed {seed}");
            let aic = scan.chosen(Criterion::Aic).unwrap();
            assert!(aic >= 4, "seed {seed}: AIC chose {aic}");
            aic_exact += usize::from(aic == 4);
            // Test MSE falls until 4, then flattens at the noise floor
            // (0.1² per sample): the extra parameters fit noise, which on
            // new data costs about σ²·p/m (Ljung §16.4), so order k stays
            // within 2 % below and (2·2k/m + 2 %) above order 4's.
            let mse: Vec<f64> = scan
                .points()
                .iter()
                .map(|p| p.test_sse / scan.test_rows() as f64)
                .collect();
            for k in 1..4 {
                assert!(
                    mse[k] < 0.9 * mse[k - 1],
                    "seed {seed}: order {} test MSE {} vs {}",
                    k + 1,
                    mse[k],
                    mse[k - 1]
                );
            }
            assert!(
                (mse[3] / 0.01 - 1.0).abs() < 0.15,
                "seed {seed}: order-4 test MSE {}",
                mse[3]
            );
            let m = scan.rows() as f64;
            for (k, v) in mse.iter().enumerate().skip(4) {
                let p = 2.0 * (k + 1) as f64;
                let r = v / mse[3];
                assert!(
                    r > 0.98 && r < 1.02 + 2.0 * p / m,
                    "seed {seed}: order {} test MSE {v} vs {}",
                    k + 1,
                    mse[3]
                );
            }
        }
        assert!(
            aic_exact >= 3,
            "AIC found the true order in {aic_exact} of 5 runs"
        );
    }

    #[test]
    fn short_data_lower_the_highest_order_and_bad_data_are_refused() {
        let (u, y) = arx4(120, 0.1, 1);
        let scan = OrderScan::new(&u, &y, 60, 1, 20).unwrap();
        // 60 - k ≥ 4k: k ≤ 12.
        assert_eq!(scan.max_order(), 12);
        assert!(matches!(
            OrderScan::new(&u, &y[..100], 60, 1, 20),
            Err(IdentError::LengthMismatch { .. })
        ));
        assert!(matches!(
            OrderScan::new(&u, &y, 121, 1, 20),
            Err(IdentError::BadRange { .. })
        ));
        // No test part.
        assert!(matches!(
            OrderScan::new(&u, &y, 120, 1, 20),
            Err(IdentError::OutOfRange(e)) if e.setting.key == "split"
        ));
        assert!(matches!(
            OrderScan::new(&u, &y, 4, 1, 20),
            Err(IdentError::TooFewSamples { .. })
        ));
        let mut bad = y.clone();
        bad[90] = f64::NAN;
        assert!(matches!(
            OrderScan::new(&u, &bad, 60, 1, 20),
            Err(IdentError::NonFinite {
                signal: "output",
                index: 90
            })
        ));
    }

    #[test]
    fn a_dependent_regressor_is_flagged() {
        // u = 0 after the first samples: the input columns vanish.
        let (mut u, _) = arx4(400, 0.1, 2);
        u.iter_mut().skip(2).for_each(|v| *v = 0.0);
        let y: Vec<f64> = (0..400).map(|t| (t as f64 * 0.37).sin()).collect();
        let mut scan = OrderScan::new(&u, &y, 200, 1, 3).unwrap();
        scan.run();
        assert!(scan.points().iter().all(|p| p.rank_deficient));
        assert!(scan.points().iter().all(|p| p.estimation_sse.is_finite()));
    }
}
