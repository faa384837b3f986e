//! A bounded Levenberg–Marquardt over any [`Residuals`]: a few iterations
//! on a parameter vector inside its bounds. The GA's memetic refinement
//! (Renders & Flasse, 1996: a GA whose elite is polished by a local
//! optimiser) and the output-error ARX fit both run it.
//!
//! With residuals `r(x)` (length m) and the forward-difference Jacobian
//! `J_ij = (r_i(x + h_j e_j) - r_i(x)) / h_j`, `h_j = 10⁻⁷ (hi_j - lo_j)`
//! (stepping backwards at the upper bound), one iteration solves
//!
//! ```text
//! (JᵀJ + λ diag(JᵀJ) + 10⁻¹² tr(JᵀJ)/p · I) δ = -Jᵀ r
//! ```
//!
//! and accepts `x + δ` (clamped into the bounds) only if the SSE falls,
//! then `λ /= 10`; otherwise `λ *= 10` and it retries (at most 6 times).
//! Marquardt's diagonal scaling makes the step independent of each gene's
//! units. A candidate whose residuals do not exist (a free run that blew
//! up) is rejected like a worse one. All buffers live in [`Lm`].

use super::lsq::cholesky_solve;

/// Something with a residual vector: SSE = Σ r². `None` when the
/// residuals are not defined at `params` (e.g. a diverged free run).
pub trait Residuals {
    /// Length m of the residual vector.
    fn residual_count(&self) -> usize;
    /// Writes `r(params)` into `out` (length m) and returns Σ r².
    fn residuals(&mut self, params: &[f64], out: &mut [f64]) -> Option<f64>;
}

/// Levenberg–Marquardt scratch for `p` genes and `m` residuals.
#[derive(Clone, Debug)]
pub struct Lm {
    m: usize,
    p: usize,
    jac: Vec<f64>,
    r: Vec<f64>,
    r_try: Vec<f64>,
    h: Vec<f64>,
    hd: Vec<f64>,
    g: Vec<f64>,
    delta: Vec<f64>,
    x_try: Vec<f64>,
}

impl Lm {
    /// Buffers for `p` genes and `m` residuals.
    pub fn new(p: usize, m: usize) -> Self {
        Self {
            m,
            p,
            jac: vec![0.0; m * p],
            r: vec![0.0; m],
            r_try: vec![0.0; m],
            h: vec![0.0; p * p],
            hd: vec![0.0; p * p],
            g: vec![0.0; p],
            delta: vec![0.0; p],
            x_try: vec![0.0; p],
        }
    }

    /// Runs `iterations` LM iterations from `x` (updated in place, never to
    /// a worse SSE); returns the final SSE, or `None` if `x` itself has no
    /// residuals (then `x` is unchanged).
    ///
    /// # Panics
    /// If `x`, `bounds` or `f` do not match the sizes given to [`Lm::new`].
    pub fn refine<F: Residuals>(
        &mut self,
        f: &mut F,
        x: &mut [f64],
        bounds: &[(f64, f64)],
        iterations: usize,
    ) -> Option<f64> {
        let (m, p) = (self.m, self.p);
        assert!(x.len() == p && bounds.len() == p && f.residual_count() == m);
        let mut sse = f.residuals(x, &mut self.r)?;
        let mut lambda = 1e-3;
        for _ in 0..iterations {
            // Jacobian by forward differences.
            for j in 0..p {
                let (lo, hi) = bounds[j];
                let mut h = 1e-7 * (hi - lo);
                if x[j] + h > hi {
                    h = -h;
                }
                self.x_try.copy_from_slice(x);
                self.x_try[j] += h;
                let col = &mut self.jac[j * m..(j + 1) * m];
                if f.residuals(&self.x_try, col).is_none() {
                    return Some(sse);
                }
                for (c, r) in col.iter_mut().zip(&self.r) {
                    *c = (*c - r) / h;
                }
            }
            // Gauss–Newton system JᵀJ, Jᵀr.
            for a in 0..p {
                let ca = &self.jac[a * m..(a + 1) * m];
                self.g[a] = -ca.iter().zip(&self.r).map(|(j, r)| j * r).sum::<f64>();
                for b in 0..=a {
                    let cb = &self.jac[b * m..(b + 1) * m];
                    let v: f64 = ca.iter().zip(cb).map(|(x, y)| x * y).sum();
                    self.h[a * p + b] = v;
                    self.h[b * p + a] = v;
                }
            }
            let trace: f64 = (0..p).map(|k| self.h[k * p + k]).sum();
            if !(trace.is_finite() && trace > 0.0) {
                return Some(sse);
            }
            let mut improved = false;
            for _ in 0..6 {
                // The damped system, rebuilt from JᵀJ each try.
                self.hd.copy_from_slice(&self.h);
                for k in 0..p {
                    self.hd[k * p + k] += lambda * self.h[k * p + k] + 1e-12 * trace / p as f64;
                }
                let ok = cholesky_solve(&mut self.hd, p, &self.g, &mut self.delta);
                if ok {
                    for k in 0..p {
                        let (lo, hi) = bounds[k];
                        self.x_try[k] = (x[k] + self.delta[k]).clamp(lo, hi);
                    }
                    if let Some(s) = f.residuals(&self.x_try, &mut self.r_try)
                        && s < sse
                    {
                        sse = s;
                        x.copy_from_slice(&self.x_try);
                        std::mem::swap(&mut self.r, &mut self.r_try);
                        lambda = (lambda / 10.0).max(1e-12);
                        improved = true;
                        break;
                    }
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        Some(sse)
    }
}
