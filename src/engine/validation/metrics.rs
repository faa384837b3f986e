//! Goodness-of-fit figures of a prediction `ŷ` against the measured `y`:
//!
//! ```text
//! SSE  = Σ (y - ŷ)²              (seed eq. 13, the GA fitness)
//! MSE  = SSE / n
//! RRSE = sqrt( SSE / Σ (y - ȳ)² ) (root relative squared error)
//! fit% = 100 (1 - RRSE)           (MATLAB `compare`'s "fit")
//! ```
//!
//! Units: SSE in (output unit)², MSE likewise, RRSE and fit % dimensionless.
//! Degenerate cases: with `n = 0` every figure but `sse` is NaN; with a
//! constant `y` RRSE is 0 when `ŷ = y` exactly and +∞ otherwise. JSON has no
//! NaN or ∞: serde_json writes them as `null`, and reading `null` back gives
//! NaN.

use serde::{Deserialize, Deserializer, Serialize};

/// Fit figures on `n` samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Root relative squared error `sqrt(Σ(y-ŷ)² / Σ(y-ȳ)²)`.
    #[serde(deserialize_with = "f64_or_nan")]
    pub rrse: f64,
    /// `100 (1 - rrse)`, percent.
    #[serde(deserialize_with = "f64_or_nan")]
    pub fit_percent: f64,
    /// Mean squared error, (output unit)².
    #[serde(deserialize_with = "f64_or_nan")]
    pub mse: f64,
    /// Sum of squared errors, (output unit)².
    #[serde(deserialize_with = "f64_or_nan")]
    pub sse: f64,
    /// Number of samples compared.
    pub n: usize,
}

/// Reads a number, or `null` (what serde_json writes for NaN/∞) as NaN.
pub(crate) fn f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The RRSE of predictions whose squared errors against `y` sum to `sse`
/// (a sum over parts, added up: `validation::horizon`): `sqrt(sse/SST)`,
/// 0 for a constant `y` predicted exactly, ∞ for a constant `y` missed,
/// NaN for no samples.
pub fn rrse_of_sse(y: &[f64], sse: f64) -> f64 {
    if y.is_empty() {
        return f64::NAN;
    }
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let sst: f64 = y.iter().map(|a| (a - mean) * (a - mean)).sum();
    if sst > 0.0 {
        (sse / sst).sqrt()
    } else if sse == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// Metrics of `y_hat` against `y` over their common length.
pub fn metrics(y: &[f64], y_hat: &[f64]) -> Metrics {
    let n = y.len().min(y_hat.len());
    let (y, y_hat) = (&y[..n], &y_hat[..n]);
    let sse: f64 = y.iter().zip(y_hat).map(|(a, b)| (a - b) * (a - b)).sum();
    if n == 0 {
        return Metrics {
            rrse: f64::NAN,
            fit_percent: f64::NAN,
            mse: f64::NAN,
            sse,
            n,
        };
    }
    let rrse = rrse_of_sse(y, sse);
    Metrics {
        rrse,
        fit_percent: 100.0 * (1.0 - rrse),
        mse: sse / n as f64,
        sse,
        n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_example() {
        // y = [1, 2, 3, 4], ȳ = 2.5, Σ(y-ȳ)² = 2.25+0.25+0.25+2.25 = 5
        // ŷ = [1, 2, 4, 2]: errors 0, 0, -1, 2 → SSE = 5, MSE = 1.25, RRSE = 1
        let m = metrics(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 4.0, 2.0]);
        assert_eq!(m.sse, 5.0);
        assert_eq!(m.mse, 1.25);
        assert_eq!(m.rrse, 1.0);
        assert_eq!(m.fit_percent, 0.0);
        assert_eq!(m.n, 4);
        // ŷ = [1, 2, 3, 5]: SSE = 1, RRSE = sqrt(1/5)
        let m = metrics(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 3.0, 5.0]);
        assert!((m.rrse - 0.2_f64.sqrt()).abs() < 1e-15);
        assert!((m.fit_percent - 100.0 * (1.0 - 0.2_f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn degenerate_cases() {
        let m = metrics(&[], &[]);
        assert!(m.rrse.is_nan() && m.mse.is_nan() && m.n == 0 && m.sse == 0.0);
        assert_eq!(metrics(&[2.0, 2.0], &[2.0, 2.0]).rrse, 0.0);
        assert_eq!(metrics(&[2.0, 2.0], &[2.0, 3.0]).rrse, f64::INFINITY);
    }

    #[test]
    fn json_round_trip_with_nan() {
        let m = metrics(&[], &[]);
        let text = serde_json::to_string(&m).unwrap();
        assert!(text.contains("\"rrse\":null"), "{text}");
        let back: Metrics = serde_json::from_str(&text).unwrap();
        assert!(back.rrse.is_nan());
    }
}
