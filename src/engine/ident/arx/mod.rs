//! Linear ARX models in the NARX predictor form, and their least-squares fit
//! (the reference every other identification method is compared against):
//!
//! ```text
//! ŷ(t) = Σ_{k=1..ny} a_k y(t-k) + Σ_{k=0..nu-1} b_k u(t-d-k)
//! ```
//!
//! (note the `+` convention on `a`, unlike MATLAB's `A(q)` polynomial).
//!
//! The least-squares fit stacks one regressor row per estimation sample,
//! `φ(t) = [y(t-1) … y(t-ny), u(t-d) … u(t-d-nu+1)]`, and solves
//! `min ‖Φ θ - y‖²` by a singular value decomposition of the column-scaled
//! `Φ` — never by the normal equations `ΦᵀΦ θ = Φᵀy`, which square the
//! condition number (lightly damped arm data are already ill conditioned).
//! No constant term is fitted: the model is `ArxModel` exactly as the GA and
//! the page use it. Units are the data's own.
//!
//! Linear identification beyond least squares lives beside it, for the NN
//! trainer, the GA, the Validation section and the order chart alike:
//! - [`poles`]: the stable-by-construction pole coding of `A(q)`
//! - [`objective`]: the ARX objective (pole or whitened-coefficient coding;
//!   one-step or free-run SSE, the numerator by least squares)
//! - [`output_error`]: the output-error fit (LM on the free-run SSE in the
//!   pole coding)
//! - [`orders`]: the least-squares order scan (test loss, AIC / MDL per order)
//! - [`frf`]: the model's frequency response and its confidence band
//! - [`uncertainty`]: standard errors of the least-squares coefficients

pub mod frf;
pub mod objective;
pub mod orders;
pub mod output_error;
pub mod poles;
pub mod uncertainty;

pub use objective::{ArxObjective, Coding, Fitness};
pub use output_error::{OUTPUT_ERROR_ITERATIONS, output_error_fit};

use serde::{Deserialize, Serialize};

use crate::engine::ident::input::{IdentError, IdentInput};
use crate::engine::model::{Lags, Predictor};

/// An ARX model: `a[k]` multiplies `y(t-1-k)`, `b[k]` multiplies `u(t-d-k)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArxModel {
    /// Lag structure (`a.len() == ny`, `b.len() == nu`).
    pub lags: Lags,
    /// Output coefficients.
    pub a: Vec<f64>,
    /// Input coefficients.
    pub b: Vec<f64>,
}

impl ArxModel {
    /// The poles: roots of `zⁿʸ - a_1 zⁿʸ⁻¹ - … - a_ny` (Durand–Kerner,
    /// platform-independent bits), as `(re, im)`. Empty when `ny = 0`.
    pub fn poles(&self) -> Vec<(f64, f64)> {
        let k = self.a.len();
        if k == 0 {
            return Vec::new();
        }
        if self.a.iter().any(|a| !a.is_finite()) {
            return vec![(f64::NAN, f64::NAN); k];
        }
        // zᵏ + c_1 zᵏ⁻¹ + … with c_j = -a_j.
        let c: Vec<f64> = self.a.iter().map(|a| -a).collect();
        crate::engine::core::poly::roots(&c)
    }

    /// The largest pole modulus `max |p|` (0 when `ny = 0`): below 1 the
    /// model is stable, its free run cannot diverge. Computed by bisection
    /// on the Schur–Cohn test (see `core::poly::max_pole_modulus`), robust
    /// where root finders lose accuracy on clustered poles near 1.
    pub fn max_pole_modulus(&self) -> f64 {
        crate::engine::core::poly::max_pole_modulus(&self.a)
    }
}

impl Predictor for ArxModel {
    fn lags(&self) -> Lags {
        self.lags
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        let ay: f64 = self.a.iter().zip(y_past).map(|(a, y)| a * y).sum();
        let bu: f64 = self.b.iter().zip(u_past).map(|(b, u)| b * u).sum();
        ay + bu
    }
}

/// Least-squares ARX fit of structure `lags` on the estimation samples
/// `range` (indices of `ŷ(t)`; rows with `t < lags.start()` are skipped
/// because their regressors do not exist).
///
/// Each column of the regressor matrix is divided by its RMS before the SVD
/// so that the rank test is independent of the signals' units; rank is
/// judged numpy-style: `σ_min < σ_max · max(rows, params) · ε` is singular.
///
/// # Errors
/// [`IdentError`]: the checks of [`IdentInput::new`], fewer rows than
/// `ny + nu`, or rank-deficient regressors.
pub fn fit_least_squares(
    u: &[f64],
    y: &[f64],
    lags: Lags,
    range: std::ops::Range<usize>,
) -> Result<ArxModel, IdentError> {
    let input = IdentInput::new(u, y, range.clone(), lags)?;
    input.require_rows(lags.ny + lags.nu)?;
    solve(
        u,
        y,
        lags,
        std::slice::from_ref(&(input.first()..range.end)),
    )
}

/// Least-squares ARX fit on several segments of one record at once, each
/// its own experiment: segment `s` gives the rows `t` in
/// `s.start + lags.start() .. s.end`, so no regressor reaches across a
/// segment's start (records joined end to end, or disjoint estimation
/// ranges of one record, each with its own initial conditions). The rows
/// of every segment are stacked into one `Φ` and solved as
/// [`fit_least_squares`] solves one range (which is this with the one
/// segment `0..end` when `range.start = 0`).
///
/// # Errors
/// As [`fit_least_squares`]: each segment is checked as its range is, and
/// the stacked rows must number at least `ny + nu`.
pub fn fit_least_squares_segments(
    u: &[f64],
    y: &[f64],
    lags: Lags,
    segments: &[std::ops::Range<usize>],
) -> Result<ArxModel, IdentError> {
    let mut rows = Vec::with_capacity(segments.len());
    for s in segments {
        IdentInput::new(u, y, s.clone(), lags)?;
        rows.push((s.start + lags.start()).min(s.end)..s.end);
    }
    let (count, needed) = (rows.iter().map(|r| r.len()).sum(), lags.ny + lags.nu);
    if count < needed {
        return Err(IdentError::TooFewSamples {
            rows: count,
            needed,
            first: rows.first().map_or(0, |r| r.start),
        });
    }
    solve(u, y, lags, &rows)
}

/// The SVD least-squares solution over the target samples `rows` (each
/// `t` with every regressor inside the data, at least `ny + nu` of them).
fn solve(
    u: &[f64],
    y: &[f64],
    lags: Lags,
    rows: &[std::ops::Range<usize>],
) -> Result<ArxModel, IdentError> {
    let params = lags.ny + lags.nu;
    let count: usize = rows.iter().map(|r| r.len()).sum();
    let rows_iter = rows.iter().flat_map(|r| r.clone());
    let mut phi = nalgebra::DMatrix::<f64>::zeros(count, params);
    let mut target = nalgebra::DVector::<f64>::zeros(count);
    let mut y_past = vec![0.0; lags.ny];
    let mut u_past = vec![0.0; lags.nu];
    for (r, t) in rows_iter.enumerate() {
        lags.gather(y, u, t, &mut y_past, &mut u_past);
        for (c, v) in y_past.iter().chain(u_past.iter()).enumerate() {
            phi[(r, c)] = *v;
        }
        target[r] = y[t];
    }
    let rows = count;

    // Column scaling: the SVD's rank test then compares like with like.
    let mut scale = vec![0.0; params];
    for (c, s) in scale.iter_mut().enumerate() {
        let rms = (phi.column(c).norm_squared() / rows as f64).sqrt();
        if rms == 0.0 {
            return Err(IdentError::Singular {
                regressor: Some(regressor_name(lags, c)),
                reciprocal_condition: 0.0,
            });
        }
        *s = rms;
        phi.column_mut(c).scale_mut(1.0 / rms);
    }

    let svd = phi.svd(true, true);
    let s_max = svd.singular_values.max();
    let s_min = svd.singular_values.min();
    let tol = s_max * rows.max(params) as f64 * f64::EPSILON;
    if s_min.is_nan() || s_min <= tol {
        return Err(IdentError::Singular {
            regressor: None,
            reciprocal_condition: if s_max > 0.0 { s_min / s_max } else { 0.0 },
        });
    }
    let theta = svd.solve(&target, tol).map_err(|_| IdentError::Singular {
        regressor: None,
        reciprocal_condition: s_min / s_max,
    })?;

    let coef: Vec<f64> = theta.iter().zip(&scale).map(|(t, s)| t / s).collect();
    Ok(ArxModel {
        lags,
        a: coef[..lags.ny].to_vec(),
        b: coef[lags.ny..].to_vec(),
    })
}

/// `"y(t-1)"`, `"u(t-2)"`: the name of regressor column `c`.
fn regressor_name(lags: Lags, c: usize) -> String {
    if c < lags.ny {
        format!("y(t-{})", c + 1)
    } else {
        let lag = lags.delay + (c - lags.ny);
        if lag == 0 {
            "u(t)".into()
        } else {
            format!("u(t-{lag})")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn lags(ny: usize, nu: usize, delay: usize) -> Lags {
        Lags { ny, nu, delay }
    }

    /// Simulates a known ARX system from a seeded uniform input.
    fn simulate(model: &ArxModel, n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let l = model.lags;
        let mut y = vec![0.0; n];
        let mut yp = vec![0.0; l.ny];
        let mut up = vec![0.0; l.nu];
        for t in l.start()..n {
            l.gather(&y, &u, t, &mut yp, &mut up);
            y[t] = model.predict(&yp, &up);
        }
        (u, y)
    }

    #[test]
    fn recovers_second_order_system_exactly() {
        let truth = ArxModel {
            lags: lags(2, 2, 1),
            a: vec![1.5, -0.7],
            b: vec![1.0, 0.5],
        };
        let (u, y) = simulate(&truth, 400, 3);
        let fit = fit_least_squares(&u, &y, truth.lags, 0..400).unwrap();
        for (e, t) in fit
            .a
            .iter()
            .chain(&fit.b)
            .zip(truth.a.iter().chain(&truth.b))
        {
            assert!((e - t).abs() < 1e-9, "{e} vs {t}");
        }
    }

    #[test]
    fn poles_are_the_roots_of_the_output_polynomial() {
        // (z - 0.5)(z² - 1.2 z + 0.72): poles 0.5 and 0.6 ± 0.6i (|p| = 0.8485).
        // z³ - 1.7 z² + 1.32 z - 0.36 → a = [1.7, -1.32, 0.36].
        let m = ArxModel {
            lags: lags(3, 1, 1),
            a: vec![1.7, -1.32, 0.36],
            b: vec![1.0],
        };
        let mut p = m.poles();
        p.sort_by(|x, y| x.1.total_cmp(&y.1));
        assert!(
            (p[0].0 - 0.6).abs() < 1e-12 && (p[0].1 + 0.6).abs() < 1e-12,
            "{p:?}"
        );
        assert!(
            (p[1].0 - 0.5).abs() < 1e-12 && p[1].1.abs() < 1e-12,
            "{p:?}"
        );
        assert!((m.max_pole_modulus() - 0.72f64.sqrt()).abs() < 1e-12);
        let unstable = ArxModel {
            a: vec![1.1],
            lags: lags(1, 1, 1),
            b: vec![1.0],
        };
        assert!((unstable.max_pole_modulus() - 1.1).abs() < 1e-12);
        let none = ArxModel {
            a: vec![],
            lags: lags(0, 1, 1),
            b: vec![1.0],
        };
        assert_eq!(none.max_pole_modulus(), 0.0);
    }

    #[test]
    fn delay_zero_is_supported() {
        let truth = ArxModel {
            lags: lags(1, 2, 0),
            a: vec![0.8],
            b: vec![0.3, -0.2],
        };
        let (u, y) = simulate(&truth, 200, 9);
        let fit = fit_least_squares(&u, &y, truth.lags, 10..150).unwrap();
        assert!((fit.a[0] - 0.8).abs() < 1e-10);
        assert!((fit.b[0] - 0.3).abs() < 1e-10);
        assert!((fit.b[1] + 0.2).abs() < 1e-10);
    }

    #[test]
    fn too_few_samples_is_refused() {
        let u = vec![0.1, 0.2, 0.3, 0.4];
        let y = vec![0.0, 0.1, 0.2, 0.3];
        let err = fit_least_squares(&u, &y, lags(2, 2, 1), 0..4).unwrap_err();
        assert_eq!(
            err,
            IdentError::TooFewSamples {
                rows: 2,
                needed: 4,
                first: 2
            }
        );
        assert!(err.to_string().contains("too few estimation samples"));
    }

    #[test]
    fn zero_input_is_singular_and_named() {
        let u = vec![0.0; 50];
        let y: Vec<f64> = (0..50).map(|k| (k as f64 * 0.3).sin()).collect();
        let err = fit_least_squares(&u, &y, lags(1, 1, 1), 0..50).unwrap_err();
        assert!(err.to_string().contains("u(t-1)"), "{err}");
    }

    #[test]
    fn overparameterised_noise_free_data_is_singular() {
        // y = 0.5 y(t-1) + u(t-1) exactly: with ny = 2, nu = 2 the columns
        // y(t-1) and [y(t-2), u(t-2)] are linearly dependent.
        let truth = ArxModel {
            lags: lags(1, 1, 1),
            a: vec![0.5],
            b: vec![1.0],
        };
        let (u, y) = simulate(&truth, 300, 5);
        let err = fit_least_squares(&u, &y, lags(2, 2, 1), 0..300).unwrap_err();
        assert!(
            matches!(
                err,
                IdentError::Singular {
                    regressor: None,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn bad_inputs_are_refused() {
        let u = vec![0.0; 10];
        let y = vec![0.0; 9];
        assert!(matches!(
            fit_least_squares(&u, &y, lags(1, 1, 1), 0..9),
            Err(IdentError::LengthMismatch { .. })
        ));
        let y = vec![0.0; 10];
        assert!(matches!(
            fit_least_squares(&u, &y, lags(1, 1, 1), 0..11),
            Err(IdentError::BadRange { .. })
        ));
        let mut y2 = vec![1.0; 10];
        y2[4] = f64::NAN;
        assert_eq!(
            fit_least_squares(&u, &y2, lags(1, 1, 1), 0..10),
            Err(IdentError::NonFinite {
                signal: "output",
                index: 4
            })
        );
    }
}
