//! Small dense least squares without allocation: Householder QR of a
//! column-major `m × n` matrix in place, `Qᵀv`, back substitution, and a
//! Cholesky solve of a small symmetric positive definite system (the
//! Levenberg–Marquardt step). Everything works on caller-owned buffers so
//! the GA's objective can solve one problem per candidate without touching
//! the allocator.
//!
//! Householder QR (Golub & Van Loan, *Matrix Computations*, §5.2): column
//! `j` of `A` is reduced by `H_j = I - τ_j v_j v_jᵀ` with `v_j(j) = 1`;
//! `v_j` is stored below the diagonal, `R` on and above it. Then for any `b`
//! `Qᵀb` gives the least-squares coefficients `x = R⁻¹ (Qᵀb)[..n]` and the
//! residual sum of squares `Σ_{i ≥ n} (Qᵀb)_i²`, without forming `AᵀA`
//! (which would square the condition number of lightly damped data).
//!
//! A column whose reduced norm is below `1e-13 ×` the largest column norm
//! is treated as dependent: its coefficient is set to 0 (a minimum-norm
//! style fallback that keeps the result finite).

/// Relative size below which a diagonal of `R` counts as zero.
const RANK_TOL: f64 = 1e-13;

/// Householder QR of the column-major `m × n` matrix `a` (`a[j*m + i]`,
/// `m ≥ n`), in place; `tau` receives the `n` reflector factors.
///
/// # Panics
/// If `a.len() != m*n`, `tau.len() != n` or `m < n`.
pub fn qr_in_place(a: &mut [f64], m: usize, n: usize, tau: &mut [f64]) {
    assert!(a.len() == m * n && tau.len() == n && m >= n, "qr shapes");
    for j in 0..n {
        let (done, rest) = a.split_at_mut((j + 1) * m);
        let col = &mut done[j * m..];
        let norm = col[j..].iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            tau[j] = 0.0;
            continue;
        }
        let alpha = if col[j] > 0.0 { -norm } else { norm };
        let v0 = col[j] - alpha;
        for x in &mut col[j + 1..] {
            *x /= v0;
        }
        tau[j] = -v0 / alpha;
        col[j] = alpha;
        // Apply H_j to the remaining columns.
        for c in rest.chunks_exact_mut(m) {
            reflect(col, j, tau[j], c);
        }
    }
}

/// `c ← H_j c` for the reflector `H_j = I - τ v vᵀ` with `v = [1, col[j+1..]]`
/// on rows `j..col.len()` (the same operations, in the same order, for the columns
/// of the factorisation and for a right-hand side).
#[inline]
fn reflect(col: &[f64], j: usize, tau: f64, c: &mut [f64]) {
    let m = col.len();
    let mut s = c[j];
    for i in j + 1..m {
        s += col[i] * c[i];
    }
    s *= tau;
    c[j] -= s;
    for i in j + 1..m {
        c[i] -= s * col[i];
    }
}

/// `v ← Qᵀ v` with the reflectors of [`qr_in_place`].
pub fn apply_qt(a: &[f64], m: usize, n: usize, tau: &[f64], v: &mut [f64]) {
    for j in 0..n {
        if tau[j] == 0.0 {
            continue;
        }
        reflect(&a[j * m..(j + 1) * m], j, tau[j], v);
    }
}

/// Solves `R x = qtb[..n]` by back substitution (dependent columns get 0).
pub fn solve_r(a: &[f64], m: usize, n: usize, qtb: &[f64], x: &mut [f64]) {
    let big = (0..n).map(|j| a[j * m + j].abs()).fold(0.0, f64::max);
    for j in (0..n).rev() {
        let d = a[j * m + j];
        if d.abs() <= RANK_TOL * big || big == 0.0 {
            x[j] = 0.0;
            continue;
        }
        let mut s = qtb[j];
        for c in j + 1..n {
            s -= a[c * m + j] * x[c];
        }
        x[j] = s / d;
    }
}

/// Least squares `min ‖A x - b‖`: QR in place (`a`, `tau` destroyed), `b`
/// overwritten by `Qᵀb`; returns the residual sum of squares and writes `x`.
pub fn least_squares(
    a: &mut [f64],
    m: usize,
    n: usize,
    tau: &mut [f64],
    b: &mut [f64],
    x: &mut [f64],
) -> f64 {
    qr_in_place(a, m, n, tau);
    apply_qt(a, m, n, tau, b);
    solve_r(a, m, n, b, x);
    residual(a, m, n, b).0
}

/// The residual sum of squares of the fit on the first `n` columns of a QR
/// from [`qr_in_place`] (more columns may have been reduced after them),
/// given `qtb = Qᵀb`, and whether one of those columns was dependent.
/// Dependent columns contributed nothing to x ([`solve_r`]): their share of
/// `Qᵀb` stays in the residual. Reflectors after column n only rotate rows
/// ≥ n, so `Σ_{i ≥ n} qtb_i²` is the n-column residual.
pub fn residual(a: &[f64], m: usize, n: usize, qtb: &[f64]) -> (f64, bool) {
    let big = (0..n).map(|j| a[j * m + j].abs()).fold(0.0, f64::max);
    let mut rss: f64 = qtb[n..m].iter().map(|v| v * v).sum();
    let mut dependent = false;
    for j in 0..n {
        if a[j * m + j].abs() <= RANK_TOL * big || big == 0.0 {
            rss += qtb[j] * qtb[j];
            dependent = true;
        }
    }
    (rss, dependent)
}

/// Solves the symmetric positive definite `p × p` system `h x = g` (row-major
/// `h`, destroyed: it receives the Cholesky factor). Returns false if `h` is
/// not positive definite.
pub fn cholesky_solve(h: &mut [f64], p: usize, g: &[f64], x: &mut [f64]) -> bool {
    for j in 0..p {
        let mut d = h[j * p + j];
        for k in 0..j {
            d -= h[j * p + k] * h[j * p + k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        h[j * p + j] = d;
        for i in j + 1..p {
            let mut s = h[i * p + j];
            for k in 0..j {
                s -= h[i * p + k] * h[j * p + k];
            }
            h[i * p + j] = s / d;
        }
    }
    for i in 0..p {
        let mut s = g[i];
        for k in 0..i {
            s -= h[i * p + k] * x[k];
        }
        x[i] = s / h[i * p + i];
    }
    for i in (0..p).rev() {
        let mut s = x[i];
        for k in i + 1..p {
            s -= h[k * p + i] * x[k];
        }
        x[i] = s / h[i * p + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn qr_least_squares_matches_the_normal_equations() {
        // Fit y = 2 + 3 t - t² exactly, then with a residual.
        let m = 7;
        let ts: Vec<f64> = (0..m).map(|k| k as f64 * 0.5).collect();
        let mut a: Vec<f64> = ts
            .iter()
            .map(|_| 1.0)
            .chain(ts.iter().copied())
            .chain(ts.iter().map(|t| t * t))
            .collect();
        let mut b: Vec<f64> = ts.iter().map(|t| 2.0 + 3.0 * t - t * t).collect();
        b[3] += 0.5;
        let a0 = a.clone();
        let b0 = b.clone();
        let (mut tau, mut x) = ([0.0; 3], [0.0; 3]);
        let rss = least_squares(&mut a, m, 3, &mut tau, &mut b, &mut x);
        // The residual is orthogonal to every column.
        let r: Vec<f64> = (0..m)
            .map(|i| b0[i] - (0..3).map(|j| a0[j * m + i] * x[j]).sum::<f64>())
            .collect();
        for j in 0..3 {
            let dot: f64 = (0..m).map(|i| a0[j * m + i] * r[i]).sum();
            assert!(dot.abs() < 1e-12, "column {j}: {dot}");
        }
        let direct: f64 = r.iter().map(|v| v * v).sum();
        assert!((rss - direct).abs() < 1e-12, "{rss} vs {direct}");
        assert!(rss > 0.1);
    }

    #[test]
    fn dependent_columns_get_zero_and_stay_finite() {
        let m = 5;
        let mut a = vec![1.0, 2.0, 3.0, 4.0, 5.0, 2.0, 4.0, 6.0, 8.0, 10.0];
        let mut b = vec![1.0, 2.0, 3.0, 4.0, 5.0];
        let (mut tau, mut x) = ([0.0; 2], [0.0; 2]);
        let rss = least_squares(&mut a, m, 2, &mut tau, &mut b, &mut x);
        assert!(x.iter().all(|v| v.is_finite()));
        assert!(rss < 1e-20, "{rss}");
    }

    #[test]
    fn cholesky_solves_a_small_system() {
        let mut h = [4.0, 2.0, 2.0, 3.0];
        let mut x = [0.0; 2];
        assert!(cholesky_solve(&mut h, 2, &[2.0, 1.0], &mut x));
        // [4 2; 2 3] x = [2; 1] → x = [0.5, 0].
        assert!((x[0] - 0.5).abs() < 1e-15 && x[1].abs() < 1e-15, "{x:?}");
        let mut bad = [1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_solve(&mut bad, 2, &[1.0, 1.0], &mut x));
    }
}
