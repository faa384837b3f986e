//! Parameter uncertainty of a least-squares ARX model (the linear models of
//! [`crate::engine::ident::arx`]):
//!
//! ```text
//! σ̂² = Σ (y - Φθ̂)² / (rows - p),      Cov(θ̂) = σ̂² (ΦᵀΦ)⁻¹,      SE_i = √Cov_ii
//! ```
//!
//! over the estimation rows the fit used (white equation noise, the ARX
//! noise model; asymptotic for the lagged outputs in Φ). `(ΦᵀΦ)⁻¹` comes
//! from the SVD of the column-scaled `Φ = U S Vᵀ D`:
//! `(ΦᵀΦ)⁻¹ = D⁻¹ V S⁻² Vᵀ D⁻¹`, never from inverting `ΦᵀΦ`, whose condition
//! is the square of Φ's. A 95 % interval is `θ̂ ± 1.96 SE`.

use serde::{Deserialize, Serialize};

use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::{IdentError, IdentInput};

/// Standard errors of an ARX model's coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoefficientErrors {
    /// Output coefficients (as the model's `a`).
    pub a: Vec<f64>,
    /// Their standard errors.
    pub a_se: Vec<f64>,
    /// Input coefficients (as the model's `b`).
    pub b: Vec<f64>,
    /// Their standard errors.
    pub b_se: Vec<f64>,
    /// Residual standard deviation σ̂, output unit.
    pub sigma: f64,
    /// Residual degrees of freedom, rows - p.
    pub dof: usize,
    /// `Cov(θ̂)`, p × p row-major, θ = [a, b].
    pub covariance: Vec<f64>,
}

/// Standard errors of `model`'s coefficients from its residuals on the
/// estimation samples `range` (as given to
/// [`crate::engine::ident::arx::fit_least_squares`]).
///
/// # Errors
/// [`IdentError`] when the range is outside the data, a sample is not
/// finite, there are no more rows than parameters, or Φ is rank deficient.
pub fn arx_coefficient_errors(
    model: &ArxModel,
    u: &[f64],
    y: &[f64],
    range: std::ops::Range<usize>,
) -> Result<CoefficientErrors, IdentError> {
    let lags = model.lags;
    let p = lags.ny + lags.nu;
    if model.a.len() != lags.ny || model.b.len() != lags.nu {
        return Err(IdentError::Inconsistent {
            what: "the model's coefficients do not match its lags ny, nu".into(),
        });
    }
    // More rows than parameters: the residual variance needs a degree of freedom.
    let input = IdentInput::new(u, y, range.clone(), lags)?;
    let rows = input.require_rows(p + 1)?;
    let first = input.first();
    let theta: Vec<f64> = model.a.iter().chain(&model.b).copied().collect();
    let mut phi = nalgebra::DMatrix::<f64>::zeros(rows, p);
    let (mut yp, mut up) = (vec![0.0; lags.ny], vec![0.0; lags.nu]);
    let mut rss = 0.0;
    for (r, t) in (first..range.end).enumerate() {
        lags.gather(y, u, t, &mut yp, &mut up);
        let mut pred = 0.0;
        for (c, (v, th)) in yp.iter().chain(&up).zip(&theta).enumerate() {
            phi[(r, c)] = *v;
            pred += v * th;
        }
        let e = y[t] - pred;
        if !e.is_finite() {
            return Err(IdentError::NonFinite {
                signal: "output",
                index: t,
            });
        }
        rss += e * e;
    }
    let dof = rows - p;
    let sigma2 = rss / dof as f64;

    let mut scale = vec![1.0; p];
    for (c, s) in scale.iter_mut().enumerate() {
        let rms = (phi.column(c).norm_squared() / rows as f64).sqrt();
        if rms.is_nan() || rms <= 0.0 {
            return Err(IdentError::Singular {
                regressor: None,
                reciprocal_condition: 0.0,
            });
        }
        *s = rms;
        phi.column_mut(c).scale_mut(1.0 / rms);
    }
    let svd = phi.svd(false, true);
    let v_t = svd.v_t.as_ref().ok_or(IdentError::Singular {
        regressor: None,
        reciprocal_condition: 0.0,
    })?;
    let s = &svd.singular_values;
    let (s_max, s_min) = (s.max(), s.min());
    if s_min.is_nan() || s_min <= s_max * rows.max(p) as f64 * f64::EPSILON {
        return Err(IdentError::Singular {
            regressor: None,
            reciprocal_condition: if s_max > 0.0 { s_min / s_max } else { 0.0 },
        });
    }
    // Cov_ij = σ² Σ_k V_ik V_jk / s_k² / (d_i d_j)
    let mut cov = vec![0.0; p * p];
    for i in 0..p {
        for j in 0..p {
            let sum: f64 = (0..p)
                .map(|k| v_t[(k, i)] * v_t[(k, j)] / (s[k] * s[k]))
                .sum();
            cov[i * p + j] = sigma2 * sum / (scale[i] * scale[j]);
        }
    }
    let se: Vec<f64> = (0..p).map(|i| cov[i * p + i].sqrt()).collect();
    Ok(CoefficientErrors {
        a: model.a.clone(),
        a_se: se[..lags.ny].to_vec(),
        b: model.b.clone(),
        b_se: se[lags.ny..].to_vec(),
        sigma: sigma2.sqrt(),
        dof,
        covariance: cov,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::model::Lags;

    #[test]
    fn one_regressor_matches_the_textbook_formula() {
        // FIR y(t) = b u(t-1) + e: SE(b) = σ̂ / sqrt(Σ u²).
        let u: Vec<f64> = (0..50).map(|k| ((k * 7 % 11) as f64) - 5.0).collect();
        let e: Vec<f64> = (0..50).map(|k| ((k * 3 % 5) as f64) - 2.0).collect();
        let mut y = vec![0.0; 50];
        for t in 1..50 {
            y[t] = 0.5 * u[t - 1] + 0.1 * e[t];
        }
        let lags = Lags::new(0, 1, 1);
        let fit = crate::engine::ident::arx::fit_least_squares(&u, &y, lags, 0..50).unwrap();
        let ce = arx_coefficient_errors(&fit, &u, &y, 0..50).unwrap();
        let rss: f64 = (1..50).map(|t| (y[t] - fit.b[0] * u[t - 1]).powi(2)).sum();
        let suu: f64 = u[..49].iter().map(|v| v * v).sum();
        let se = (rss / 48.0 / suu).sqrt();
        assert!(
            (ce.b_se[0] - se).abs() < 1e-12 * se,
            "{} vs {se}",
            ce.b_se[0]
        );
        assert_eq!(ce.dof, 48);
    }

    #[test]
    fn refusals() {
        let m = ArxModel {
            lags: Lags::new(1, 1, 1),
            a: vec![0.5],
            b: vec![1.0],
        };
        assert!(arx_coefficient_errors(&m, &[1.0; 3], &[1.0; 3], 0..3).is_err());
        assert!(arx_coefficient_errors(&m, &[1.0; 3], &[1.0; 3], 0..9).is_err());
        assert!(arx_coefficient_errors(&m, &[0.0; 30], &[1.0; 30], 0..30).is_err());
    }
}
