//! The calibrated verdict of the correlation tests: one portmanteau
//! statistic per test against its χ² distribution, the tests combined by
//! Holm's step-down procedure at [`LEVEL`].
//!
//! ## The statistic
//! For a test of the pair `(a, b)` at judged lags `τ_1 … τ_m` (shift `s_i`
//! between `a` and `b`), `z_i = √N φ̂(τ_i) · √(N/(N-s_i))` (Ljung–Box's
//! `√((N+2)/(N-k))` for φee), and
//!
//! ```text
//! Q = zᵀ V⁻¹ z  ~  χ²(m)   when the model is adequate,   V = R_a + K
//! ```
//!
//! - **`R_a`, the input's own correlation.** With white residuals `b = ε`,
//!   Bartlett's formula gives `cov(z_i, z_j) = ρ_a(s_i - s_j)`: for a
//!   coloured input (a PRBS clock held over several samples, the composite
//!   PRBS, u² of any input) neighbouring lags are strongly correlated and
//!   `Σ z²` is over-dispersed. `R_a` is the Toeplitz matrix of the sample
//!   autocorrelation of `a`; with `R_a = LLᵀ`, `L⁻¹z` is the cross-correlation
//!   of the *prewhitened* input with the residuals (the finite-lag form of
//!   Box & Jenkins's prewhitening, with the exact whitening filter of the
//!   lags tested instead of a fitted AR approximation), and `Q = |L⁻¹z|²`.
//!   For φee and φe(eu) `a` is white under the null (ε, resp. ε·u with ε
//!   white), so `R_a = I` and Q is Ljung–Box's, resp. its cross form.
//! - **`K`, the estimation error.** The residuals are those of a model
//!   estimated on the other part of the record: `ε(t) = v(t) - φ(t)ᵀδ`, with
//!   `φ(t)` the model's lagged regressors and `δ = θ̂ - θ` of covariance
//!   `σ²(Φ_eᵀΦ_e)⁻¹` (Φ_e: the estimation part's regressors). That moves
//!   `z` by `-√N Cδ`, `C_i = Σ_t a(t) φ(t+s_i)ᵀ / N`, so
//!   `K = S (Φ_eᵀΦ_e)⁻¹ Sᵀ / Σa²` with `S_i = Σ_t a(t) φ(t+s_i)ᵀ`. It is
//!   of the order of (test samples / estimation samples) × parameters and
//!   matters for φee and φue (without it a correct ARX at N = 1000, split
//!   0.5, is rejected about twice as often as stated). φu²e gets it too;
//!   φu²e² and φe(eu) have none to first order (ε² and ε·u are not moved
//!   linearly by δ in the directions tested). Exact to first order for a
//!   model linear in its regressors (ARX, least squares or GA); for a
//!   neural network the same lag regressors stand in for its gradient, which
//!   understates its estimation error (the test is then somewhat liberal).
//!
//! ## The combination
//! The five tests (three when the u² tests are void, see
//! [`super::correlation`]) are one family: Holm's procedure sorts their
//! p-values `p_(1) ≤ … ≤ p_(k)` and rejects `H_(i)` while
//! `p_(i) ≤ α / (k - i + 1)`. The model passes when no test is rejected
//! (`min p > α / k`, Bonferroni's rule, so the family-wise false rejection
//! is at most α = 5 %; the tests are nearly independent under the null, so
//! it is close to 1 - (1 - α/k)^k ≈ 4.9 %).

use nalgebra::{DMatrix, DVector};

use super::chi2::chi2_sf;

/// Family-wise level of the combined verdict.
pub const LEVEL: f64 = 0.05;

/// The rule, in one line (the page and the report state it).
pub const RULE: &str = "portmanteau χ² per test (input correlation and estimation error accounted for), Holm over the applicable tests";

/// The estimation error of a model's parameters, as the verdict needs it
/// (see the module notes): the test part's regressor rows and the inverse
/// Gram matrix of the estimation part's.
#[derive(Clone, Debug, PartialEq)]
pub struct EstimationError {
    /// `φ(t)` for each residual sample, `p` per row.
    phi: Vec<f64>,
    /// Parameters per row.
    p: usize,
    /// `(Φ_eᵀΦ_e)⁻¹`, p × p.
    gram_inv: DMatrix<f64>,
}

impl EstimationError {
    /// From the estimation part's regressor rows `train` and the test part's
    /// `test` (both row-major, `p` per row; `test` aligned with the
    /// residuals). `None` when `p = 0`, there are fewer estimation rows than
    /// `p`, or a row is not finite.
    pub fn new(train: &[f64], test: Vec<f64>, p: usize) -> Option<EstimationError> {
        if p == 0 || train.len() / p < p || !train.iter().chain(&test).all(|v| v.is_finite()) {
            return None;
        }
        // Gram matrix G = Φ_eᵀΦ_e by rows, then column scaling and a
        // truncated pseudo-inverse: the arm's lags are nearly collinear, and
        // a direction the data do not determine should not blow the
        // correction up.
        let mut gram = vec![0.0; p * p];
        for row in train.chunks_exact(p) {
            for (i, x) in row.iter().enumerate() {
                for (g, z) in gram[i * p..(i + 1) * p].iter_mut().zip(row) {
                    *g += x * z;
                }
            }
        }
        let scale: Vec<f64> = (0..p)
            .map(|i| {
                let d = gram[i * p + i].sqrt();
                if d > 0.0 { d } else { 1.0 }
            })
            .collect();
        let scaled = DMatrix::from_fn(p, p, |i, j| gram[i * p + j] / (scale[i] * scale[j]));
        let svd = scaled.svd(true, true);
        let tol = svd.singular_values.max() * 1e-12;
        let pinv = svd.pseudo_inverse(tol).ok()?;
        let gram_inv = DMatrix::from_fn(p, p, |i, j| pinv[(i, j)] / (scale[i] * scale[j]));
        Some(EstimationError {
            phi: test,
            p,
            gram_inv,
        })
    }
}

/// One test's judged correlations, to be turned into a statistic.
pub(super) struct Judged<'a> {
    /// The leading sequence `a` (zero-mean), length N.
    pub a: &'a [f64],
    /// Shift `s ≥ 0` of each judged lag (b(t + s) against a(t)).
    pub shifts: Vec<usize>,
    /// `φ̂` at each judged lag.
    pub values: Vec<f64>,
    /// φee: Ljung–Box weights.
    pub ljung_box: bool,
    /// `a` is white under the null (`R_a = I`).
    pub white: bool,
    /// Add the estimation-error term `K`.
    pub corrected: bool,
}

/// `Q` of the module notes (NaN when it cannot be formed).
pub(super) fn statistic(j: &Judged<'_>, est: Option<&EstimationError>) -> f64 {
    let n = j.a.len();
    let m = j.shifts.len();
    if m == 0 || n == 0 {
        return f64::NAN;
    }
    let nf = n as f64;
    let z = DVector::from_iterator(
        m,
        j.shifts.iter().zip(&j.values).map(|(&s, &r)| {
            let rest = (n.saturating_sub(s)).max(1) as f64;
            let w = if j.ljung_box {
                (nf + 2.0) / rest
            } else {
                nf / rest
            };
            nf.sqrt() * r * w.sqrt()
        }),
    );
    let ea: f64 = j.a.iter().map(|v| v * v).sum();
    let mut v = DMatrix::<f64>::identity(m, m);
    if !j.white && ea > 0.0 {
        let rho: Vec<f64> = (0..=max_gap(&j.shifts))
            .map(|d| {
                j.a[..n.saturating_sub(d)]
                    .iter()
                    .zip(&j.a[d.min(n)..])
                    .map(|(x, y)| x * y)
                    .sum::<f64>()
                    / ea
            })
            .collect();
        for (r, &si) in j.shifts.iter().enumerate() {
            for (c, &sj) in j.shifts.iter().enumerate() {
                v[(r, c)] = rho[si.abs_diff(sj)];
            }
        }
    }
    if let Some(est) = est.filter(|_| j.corrected && ea > 0.0) {
        // S_i = Σ_t a(t) φ(t + s_i), then K = S G⁻¹ Sᵀ / Σa² (plain loops:
        // this runs for every model validated).
        let (p, rows) = (est.p, est.phi.len() / est.p);
        let mut s = vec![0.0; m * p];
        for (i, &shift) in j.shifts.iter().enumerate() {
            let si = &mut s[i * p..(i + 1) * p];
            let end = n.min(rows).saturating_sub(shift);
            for (t, at) in j.a[..end].iter().enumerate() {
                let row = &est.phi[(t + shift) * p..(t + shift + 1) * p];
                for (acc, x) in si.iter_mut().zip(row) {
                    *acc += at * x;
                }
            }
        }
        let g = est.gram_inv.as_slice(); // column-major, symmetric
        let mut sg = vec![0.0; m * p];
        for i in 0..m {
            for c in 0..p {
                sg[i * p + c] = (0..p).map(|k| s[i * p + k] * g[k * p + c]).sum();
            }
        }
        for r in 0..m {
            for c in 0..m {
                let k: f64 = (0..p).map(|q| sg[r * p + q] * s[c * p + q]).sum();
                v[(r, c)] += k / ea;
            }
        }
    }
    match v.cholesky() {
        Some(ch) => {
            let w = ch
                .l()
                .solve_lower_triangular(&z)
                .unwrap_or_else(|| z.clone());
            w.norm_squared()
        }
        None => f64::NAN,
    }
}

fn max_gap(shifts: &[usize]) -> usize {
    let lo = shifts.iter().min().copied().unwrap_or(0);
    let hi = shifts.iter().max().copied().unwrap_or(0);
    hi - lo
}

/// The p-value of `q` on `dof` degrees of freedom (NaN stays NaN).
pub(super) fn p_value(q: f64, dof: usize) -> f64 {
    chi2_sf(q, dof)
}

/// Holm's step-down verdicts at `level`: `passed[i]` is false when test `i`
/// is rejected. `None` entries (void tests) take no part and pass; a NaN
/// p-value counts as 0 (rejected first).
pub fn holm(p_values: &[Option<f64>], level: f64) -> Vec<bool> {
    let tested: Vec<(usize, f64)> = p_values
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.map(|p| (i, if p.is_nan() { 0.0 } else { p })))
        .collect();
    let order = crate::engine::core::stable_sort::sorted_by(&tested, |x, y| x.1.total_cmp(&y.1));
    let k = order.len();
    let mut passed = vec![true; p_values.len()];
    for (rank, (i, p)) in order.into_iter().enumerate() {
        if p <= level / (k - rank) as f64 {
            passed[i] = false;
        } else {
            break;
        }
    }
    passed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_by_hand() {
        // k = 4 at 5 %: thresholds .0125, .0167, .025, .05.
        let p = [Some(0.01), Some(0.04), Some(0.015), None, Some(0.3)];
        assert_eq!(holm(&p, 0.05), vec![false, true, false, true, true]);
        // .013 > .0125: nothing rejected, although .013 < .05.
        let p = [Some(0.013), Some(0.02), Some(0.9), Some(0.9)];
        assert_eq!(holm(&p, 0.05), vec![true; 4]);
        assert_eq!(holm(&[Some(f64::NAN), None], 0.05), vec![false, true]);
        assert!(holm(&[], 0.05).is_empty());
    }

    #[test]
    fn white_reference_is_ljung_box() {
        // Q = N(N+2) Σ r_k² / (N - k) with R = I and no correction.
        let a = vec![1.0; 100];
        let j = Judged {
            a: &a,
            shifts: vec![1, 2, 3],
            values: vec![0.1, -0.2, 0.05],
            ljung_box: true,
            white: true,
            corrected: false,
        };
        let n = 100.0;
        let lb = n * (n + 2.0) * (0.01 / 99.0 + 0.04 / 98.0 + 0.0025 / 97.0);
        assert!((statistic(&j, None) - lb).abs() < 1e-12 * lb);
    }

    #[test]
    fn a_coloured_reference_discounts_correlated_lags() {
        // a held over 2 samples: ρ(1) ≈ 1/2. Equal correlations at two
        // neighbouring lags carry less evidence than at two independent ones.
        let a: Vec<f64> = (0..1000)
            .map(|k| if (k / 2) % 3 == 0 { 1.0 } else { -0.5 })
            .collect();
        let mean = a.iter().sum::<f64>() / 1000.0;
        let a: Vec<f64> = a.iter().map(|x| x - mean).collect();
        let mk = |white| Judged {
            a: &a,
            shifts: vec![0, 1],
            values: vec![0.05, 0.05],
            ljung_box: false,
            white,
            corrected: false,
        };
        assert!(statistic(&mk(false), None) < 0.8 * statistic(&mk(true), None));
    }
}
