//! The χ² distribution: CDF, upper tail and quantile, for the portmanteau
//! statistics of [`super::correlation`].
//!
//! ```text
//! F(x; k) = P(k/2, x/2),    P(a, x) = γ(a, x) / Γ(a)   (regularized lower incomplete gamma)
//! ```
//!
//! `P` by its power series `x^a e^-x / Γ(a+1) · Σ x^n / ((a+1)…(a+n))` for
//! `x < a + 1`, else `Q = 1 - P` by the Legendre continued fraction
//! `e^-x x^a / Γ(a) · 1/(x+1-a- 1·(1-a)/(x+3-a- 2·(2-a)/(x+5-a- …)))`
//! evaluated by the modified Lentz method (Numerical Recipes §6.2 explains
//! both; written here from the formulas). Relative accuracy ≈ 1e-13. The
//! quantile inverts the CDF by bisection on a bracket (60 halvings of a
//! bracket of width ≤ 4k + 200, then the result is within 1e-12 of the root).
//! `ln Γ` is `libm::lgamma`, and every exp/log is libm's code (through
//! `engine::core::maths`), so the figures are the same bits natively and in wasm.

/// `P(a, x)`, the regularized lower incomplete gamma function, for `a > 0`,
/// `x ≥ 0`; NaN outside that domain.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if a.is_nan() || a <= 0.0 || x.is_nan() || x < 0.0 || a.is_infinite() {
        return f64::NAN;
    }
    if x == 0.0 {
        return 0.0;
    }
    if x.is_infinite() {
        return 1.0;
    }
    if x < a + 1.0 {
        series(a, x)
    } else {
        1.0 - continued_fraction(a, x)
    }
}

/// `Q(a, x) = 1 - P(a, x)`, computed without cancellation in the upper tail.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if a.is_nan() || a <= 0.0 || x.is_nan() || x < 0.0 || a.is_infinite() {
        return f64::NAN;
    }
    if x == 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    if x < a + 1.0 {
        1.0 - series(a, x)
    } else {
        continued_fraction(a, x)
    }
}

/// `e^{-x} x^a / Γ(a)`, the common prefactor, in logs.
fn log_prefactor(a: f64, x: f64) -> f64 {
    -x + a * crate::engine::core::maths::log(x) - crate::engine::core::maths::lgamma(a)
}

/// `P(a, x)` by the series (good for `x < a + 1`).
fn series(a: f64, x: f64) -> f64 {
    // P = e^-x x^a / Γ(a) · Σ_{n≥0} x^n / (a (a+1) … (a+n))
    let mut term = 1.0 / a;
    let mut sum = term;
    let mut ap = a;
    for _ in 0..1000 {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * 1e-16 {
            break;
        }
    }
    (sum * crate::engine::core::maths::exp(log_prefactor(a, x))).clamp(0.0, 1.0)
}

/// `Q(a, x)` by the continued fraction (good for `x ≥ a + 1`).
fn continued_fraction(a: f64, x: f64) -> f64 {
    // Q = e^-x x^a / Γ(a) · 1/(b0 - a1/(b1 - a2/(b2 - …))),
    // b_n = x + 2n + 1 - a, a_n = n (n - a); modified Lentz.
    let tiny = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / tiny;
    let mut d = 1.0 / b;
    let mut h = d;
    for n in 1..1000 {
        let an = -(n as f64) * (n as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < tiny {
            d = tiny;
        }
        c = b + an / c;
        if c.abs() < tiny {
            c = tiny;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (crate::engine::core::maths::exp(log_prefactor(a, x)) * h).clamp(0.0, 1.0)
}

/// `P(X ≤ x)` for `X ~ χ²(k)`; NaN for `k = 0` or a NaN `x`; 0 for `x ≤ 0`.
pub fn chi2_cdf(x: f64, k: usize) -> f64 {
    if k == 0 || x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    gamma_p(k as f64 / 2.0, x / 2.0)
}

/// `P(X > x)` for `X ~ χ²(k)` (the p-value of a statistic `x`), accurate
/// in the far tail; NaN for `k = 0` or a NaN `x`; 1 for `x ≤ 0`.
pub fn chi2_sf(x: f64, k: usize) -> f64 {
    if k == 0 || x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    gamma_q(k as f64 / 2.0, x / 2.0)
}

/// The `p`-quantile of `χ²(k)`: the `x` with `P(X ≤ x) = p`, for
/// `0 < p < 1`, `k ≥ 1` (NaN otherwise; 0 at `p = 0`, +∞ at `p = 1`).
pub fn chi2_quantile(p: f64, k: usize) -> f64 {
    if k == 0 || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return 0.0;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    // Bracket: the mean is k and the sd √(2k); grow the top until it holds.
    let (mut lo, mut hi) = (0.0, k as f64 + 10.0 * (2.0 * k as f64).sqrt() + 10.0);
    while chi2_cdf(hi, k) < p {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chi2_cdf(mid, k) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    #[test]
    fn quantiles_match_the_printed_tables() {
        // Standard χ² table values (7 significant figures).
        let table = [
            (0.95, 1, 3.841459),
            (0.99, 1, 6.634897),
            (0.95, 2, 5.991465),
            (0.95, 10, 18.30704),
            (0.05, 10, 3.940299),
            (0.95, 20, 31.41043),
            (0.99, 20, 37.56623),
            (0.99, 21, 38.93217),
            (0.999, 5, 20.51501),
            (0.5, 3, 2.365974),
            (0.01, 30, 14.95346),
            (0.99, 100, 135.8067),
        ];
        for (p, k, x) in table {
            let q = chi2_quantile(p, k);
            // Half a unit in the 7th figure.
            assert!(close(q, x, 1e-6), "χ²({k}) {p}-quantile {q}, table {x}");
            assert!(close(chi2_cdf(x, k), p, 1e-5), "cdf at {x}, k = {k}");
        }
    }

    #[test]
    fn closed_forms() {
        // k = 2: F = 1 - e^{-x/2}; k = 1: F(1) = erf(1/√2) = 0.682689492137086.
        for x in [0.01, 0.5, 2.0, 7.0, 30.0, 80.0] {
            assert!(
                close(chi2_cdf(x, 2), 1.0 - (-x / 2.0f64).exp(), 1e-13),
                "{x}"
            );
            assert!(close(chi2_sf(x, 2), (-x / 2.0f64).exp(), 1e-12), "{x}");
        }
        assert!(close(chi2_cdf(1.0, 1), 0.682_689_492_137_086, 1e-13));
        // P(a, x) for a = 1: 1 - e^-x; the far upper tail keeps its digits.
        assert!(close(gamma_q(1.0, 700.0), (-700.0f64).exp(), 1e-10));
        // χ²(4): Q = e^{-x/2} (1 + x/2).
        let x = 9.0;
        assert!(close(
            chi2_sf(x, 4),
            (-x / 2.0f64).exp() * (1.0 + x / 2.0),
            1e-13
        ));
    }

    #[test]
    fn edges_are_defined() {
        assert!(chi2_cdf(1.0, 0).is_nan() && chi2_sf(f64::NAN, 3).is_nan());
        assert_eq!(chi2_cdf(-1.0, 3), 0.0);
        assert_eq!(chi2_sf(0.0, 3), 1.0);
        assert_eq!(chi2_cdf(f64::INFINITY, 3), 1.0);
        assert_eq!(chi2_quantile(0.0, 4), 0.0);
        assert_eq!(chi2_quantile(1.0, 4), f64::INFINITY);
        assert!(chi2_quantile(1.5, 4).is_nan() && gamma_p(-1.0, 1.0).is_nan());
        // Monotone, and P + Q = 1 across the series/fraction switch.
        for k in [1, 5, 21, 41] {
            let a = k as f64 / 2.0;
            for x in [a + 0.999, a + 1.0, a + 1.001] {
                assert!(close(gamma_p(a, x) + gamma_q(a, x), 1.0, 1e-14));
            }
        }
    }
}
