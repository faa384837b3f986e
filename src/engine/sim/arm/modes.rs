//! Analytic natural frequencies of the pinned-free beam with hub inertia and
//! tip payload: the oracle the FD solver is checked against (docs/physics.md).
//!
//! With `β⁴ = m ω²/EI`, `λ = βL`, `η = I_h/(m L³)`, `μ = M_p/(m L)` the
//! frequency equation is
//!
//! ```text
//! F(λ) = (sin λ cosh λ - cos λ sinh λ) + 2μλ sin λ sinh λ
//!        + ηλ³(1 + cos λ cosh λ) - ημλ⁴(sin λ cosh λ - cos λ sinh λ) = 0
//! ```
//!
//! and `f = λ² sqrt(EI/m) / (2π L²)` Hz. `F` grows like `e^λ`; we search the
//! roots of `F(λ)/cosh λ`, which is bounded by a polynomial, so `λ` up to a
//! few hundred (about 100 modes) is safe. `λ = 0` (a triple root, the
//! rigid-body mode) is excluded: near 0, `F ≈ λ³(2/3 + 2μ + 2η) > 0`.
//! Limits: `η = μ = 0` gives `tan λ = tanh λ` (λ₁ = 3.9266, pinned-free);
//! `η → ∞` gives the clamped-free beam (λ₁ = 1.8751 with `μ = 0`).

use super::ArmParams;

/// Largest number of modes returned (keeps `λ` where `cosh` is finite).
pub const MAX_MODES: usize = 100;

/// Scan step in λ for sign changes. Roots are about π apart for large λ and
/// never closer than ≈ 1 for any η, μ ≥ 0 (they interlace with the
/// pinned-free and clamped-free roots), so 0.01 cannot step over a pair.
const SCAN_STEP: f64 = 0.01;

/// `F(λ)/cosh λ` for the dimensionless hub inertia `eta` and payload `mu`.
pub fn frequency_equation(lambda: f64, eta: f64, mu: f64) -> f64 {
    let (s, c) = lambda.sin_cos();
    // tanh and sech without overflowing cosh for large λ.
    let e = (-2.0 * lambda).exp();
    let th = (1.0 - e) / (1.0 + e);
    let sech = 2.0 * (-lambda).exp() / (1.0 + e);
    let a = s - c * th; // (sin cosh - cos sinh)/cosh
    a + 2.0 * mu * lambda * s * th + eta * lambda.powi(3) * (sech + c)
        - eta * mu * lambda.powi(4) * a
}

/// Roots `λ_k = β_k L` of the frequency equation, ascending, rigid mode excluded.
pub fn eigenvalues(eta: f64, mu: f64, count: usize) -> Vec<f64> {
    let count = count.min(MAX_MODES);
    let mut roots = Vec::with_capacity(count);
    let f = |l: f64| frequency_equation(l, eta, mu);
    let mut lo = SCAN_STEP;
    let mut f_lo = f(lo);
    while roots.len() < count {
        let hi = lo + SCAN_STEP;
        let f_hi = f(hi);
        if f_lo == 0.0 {
            roots.push(lo);
        } else if f_lo.signum() != f_hi.signum() && f_hi != 0.0 {
            roots.push(bisect(&f, lo, hi, f_lo));
        }
        lo = hi;
        f_lo = f_hi;
        if lo > 1000.0 {
            break; // unreachable for count ≤ MAX_MODES; guards a NaN arm
        }
    }
    roots
}

fn bisect(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, mut f_lo: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let f_mid = f(mid);
        if f_mid == 0.0 {
            return mid;
        }
        if f_mid.signum() == f_lo.signum() {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The first `count` (≤ 100) natural frequencies of the arm in Hz,
/// ascending, the rigid-body mode excluded. Empty for a non-physical arm.
pub fn natural_frequencies(arm: &ArmParams, count: usize) -> Vec<f64> {
    let m = arm.mass_per_length();
    let ei = arm.flexural_rigidity();
    let l = arm.length;
    if !(m > 0.0 && ei > 0.0 && l > 0.0 && m.is_finite() && ei.is_finite() && l.is_finite()) {
        return Vec::new();
    }
    let eta = arm.hub_inertia / (m * l.powi(3));
    let mu = arm.payload / (m * l);
    if !(eta >= 0.0 && mu >= 0.0 && eta.is_finite() && mu.is_finite()) {
        return Vec::new();
    }
    let scale = (ei / m).sqrt() / (2.0 * std::f64::consts::PI * l * l);
    eigenvalues(eta, mu, count)
        .into_iter()
        .map(|lam| lam * lam * scale)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 3×3 determinant of docs/physics.md in (A, C, D), independent of the
    /// closed form.
    fn det3(beta: f64, arm: &ArmParams) -> f64 {
        let m = arm.mass_per_length();
        let l = arm.length;
        let k = arm.hub_inertia * beta.powi(3) / m;
        let r = arm.payload * beta / m;
        let bl = beta * l;
        let (s, c) = bl.sin_cos();
        let (sh, ch) = (bl.sinh(), bl.cosh());
        let a = [
            [k, k, 2.0],
            [-s, sh, c + ch],
            [-c + r * s, ch + r * sh, -s + sh + r * (ch - c)],
        ];
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    }

    #[test]
    fn closed_form_roots_zero_the_3x3_determinant() {
        for payload in [0.0, 0.01, 0.05] {
            let arm = ArmParams {
                payload,
                ..ArmParams::sheffield()
            };
            let m = arm.mass_per_length();
            let ei = arm.flexural_rigidity();
            for f in natural_frequencies(&arm, 4) {
                let beta = (2.0 * std::f64::consts::PI * f * (m / ei).sqrt()).sqrt();
                let at = det3(beta, &arm).abs();
                // Compare with the determinant's size a little off the root.
                let off = det3(beta * 1.01, &arm).abs();
                assert!(at < 1e-6 * off, "payload {payload}, f {f}: {at} vs {off}");
            }
        }
    }

    #[test]
    fn pinned_free_roots_solve_tan_equals_tanh() {
        let roots = eigenvalues(0.0, 0.0, 3);
        for (r, expect) in roots.iter().zip([3.9266, 7.0686, 10.2102]) {
            assert!((r - expect).abs() < 1e-4, "{r}");
            assert!((r.tan() - r.tanh()).abs() < 1e-9);
        }
    }
}
