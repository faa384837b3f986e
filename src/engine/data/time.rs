//! The sample period of an imported `t` column: strictly increasing and
//! uniformly spaced, within a tolerance widened by the printed resolution of
//! `t` (see the module docs of `engine::data`).

use super::{CsvError, at, whole};
use crate::engine::core::stable_sort::sorted_by;

/// Relative uniformity tolerance of `t` steps.
const T_REL_TOLERANCE: f64 = 1e-6;

/// Unit of the last printed digit of a number, e.g. "0.125" → 1e-3,
/// "1.5e-3" → 1e-4, "12" → 1. Zero when the form is unusual.
pub(super) fn last_digit_unit(s: &str) -> f64 {
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (s, 0),
    };
    let decimals = match mantissa.find('.') {
        Some(i) => mantissa[i + 1..].bytes().filter(u8::is_ascii_digit).count(),
        None => 0,
    };
    let decimals = i32::try_from(decimals).unwrap_or(i32::MAX);
    let unit = 10f64.powi(exp.saturating_sub(decimals));
    if unit.is_finite() { unit } else { 0.0 }
}

/// The sample period of a strictly increasing, uniformly spaced time
/// column (`t.len() ≥ 2`, all finite), or the line where it is not.
/// `unit` is the finest last-digit unit printed in the column; `lines[k]`
/// is the file line of `t[k]`.
pub(super) fn uniform_period(t: &[f64], unit: f64, lines: &[usize]) -> Result<f64, CsvError> {
    let n = t.len();
    if n < 2 || lines.len() < n {
        return Err(whole("a 't' column needs at least two rows"));
    }
    for k in 1..n {
        if t[k] <= t[k - 1] {
            return Err(at(
                lines[k],
                format!(
                    "t is not strictly increasing: {} s after {} s",
                    t[k],
                    t[k - 1]
                ),
            ));
        }
    }
    // Steps are checked against the median step, so one gap or glitch is
    // reported at its own line rather than shifting a mean onto every step.
    // Sorted by the engine's one sort: `select_nth_unstable` would link a
    // selection algorithm (~4 KB of wasm) for this one median.
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let median = sorted_by(&steps, f64::total_cmp)[steps.len() / 2];
    // Rounding of two printed values moves a step by up to one last-digit
    // unit, and the median step by as much again; f64 differences of large
    // t lose a few ulps.
    let printed = if unit.is_finite() {
        (2.0 * unit).min(0.01 * median)
    } else {
        0.0
    };
    let tol =
        T_REL_TOLERANCE * median + printed + 4.0 * f64::EPSILON * t[0].abs().max(t[n - 1].abs());
    for k in 1..n {
        let step = t[k] - t[k - 1];
        if (step - median).abs() > tol {
            return Err(at(
                lines[k],
                format!(
                    "t is not uniformly spaced: step {step} s, expected {median} s (within {tol:.3e} s)"
                ),
            ));
        }
    }
    // A file written as t_k = k·Δt (our own export) gives Δt back bit for
    // bit; otherwise the mean step, which rounding in t affects least.
    let exact = t[0] == 0.0 && (2..n).all(|k| k as f64 * t[1] == t[k]);
    let dt = if exact {
        t[1]
    } else {
        (t[n - 1] - t[0]) / (n - 1) as f64
    };
    Ok(dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_digit_units() {
        assert_eq!(last_digit_unit("0.125"), 1e-3);
        assert_eq!(last_digit_unit("12"), 1.0);
        assert_eq!(last_digit_unit("-1.5e-3"), 1e-4);
        assert_eq!(last_digit_unit("2E5"), 1e5);
        assert_eq!(last_digit_unit("1e99999"), 0.0);
    }

    #[test]
    fn exact_and_mean_periods() {
        let t: Vec<f64> = (0..5).map(|k| k as f64 * 0.1).collect();
        let lines: Vec<usize> = (2..7).collect();
        assert_eq!(uniform_period(&t, 0.1, &lines).unwrap(), 0.1);
        let shifted: Vec<f64> = t.iter().map(|v| v + 3.0).collect();
        let dt = uniform_period(&shifted, 0.1, &lines).unwrap();
        assert!((dt - 0.1).abs() < 1e-12, "{dt}");
        let e = uniform_period(&[0.0, 0.1, 0.1], 0.1, &lines).unwrap_err();
        assert_eq!(e.line, 4);
    }
}
