//! The ARX objective of the GA and the output-error fit: what a parameter
//! vector means ([`Coding`]) and the SSE it scores ([`Fitness`]), on
//! RMS-normalised estimation data.
//!
//! Model of order k (ny = nu = k, delay d):
//! `ŷ(t) = Σ_{j=1..k} a_j y(t-j) + Σ_{j=0..k-1} b_j u(t-d-j)`, scored over
//! `t ∈ [s, n)`, `s = lags.start()`, of the estimation range.
//!
//! **Pole coding** (default): the genes are the poles of `A(q)` (see
//! [`super::poles`]), so `a` is stable whatever the bits. The numerator is
//! not searched: for each `a` the optimal `b` is one linear least-squares
//! solve (separable least squares, Golub & Pereyra 1973):
//! - `osa`: `e(t) = [y(t) - Σ a_j y(t-j)] - Σ b_j u(t-d-j)`: the target
//!   depends on `a`, the regressors `u(t-d-j)` do not, so their QR is made
//!   once and each candidate costs one `Qᵀz`.
//! - `mpo` (free run from the measured first `s` outputs): by linearity
//!   `ŷ(t) = ŷ₀(t) + Σ_j b_j x_j(t)` with `ŷ₀` the free response of `A` from
//!   the measured initial outputs and `x_j` the response of `1/A` to the
//!   input `u(t-d-j)` switched on at `t = s` (zero before). So
//!   `min_b ‖y - ŷ₀ - X b‖²`: k+1 filters and one `n × k` QR per candidate.
//!
//! **Coefficient coding** (the Sheffield classic): the genes are all 2k ARX
//! coefficients, but in whitened coordinates: with the regressor matrix
//! `Φ = QR` (rows `φ(t) = [y(t-1)…y(t-k), u(t-d)…u(t-d-k+1)]`), the genes
//! are `z = Rθ`, `θ = R⁻¹ z`. Then the one-step SSE is
//! `‖(Qᵀy)[..2k] - z‖² + SSE_LS`: a round bowl whose bottom is the LS fit,
//! instead of the narrow, correlated valley of raw coefficients. Since
//! `|(Qᵀy)_i| ≤ ‖y‖`, bounds `±‖y‖` (the default `bounds` `(-1, 1)`, in
//! units of `‖y‖` of the normalised estimation output) contain the optimum.
//! A free run of a coefficient-coded candidate may diverge; it leaving
//! `±10³·(max y - min y)` stops it with a finite penalty, larger the
//! earlier it blew up (so ranking still orders such candidates).
//!
//! Normalisation: `u' = u/σ_u`, `y' = y/σ_y` (RMS over the estimation
//! range, 1 if zero); `a` is unchanged and `b = b'·σ_y/σ_u`. SSEs are
//! returned normalised; the GA's `ArxGa` reports them in data units.

use std::ops::Range;

use super::ArxModel;
use super::poles;
use crate::engine::core::choice::choice;
use crate::engine::core::lm::Residuals;
use crate::engine::core::lsq::{apply_qt, least_squares, qr_in_place, solve_r};
use crate::engine::core::poly;
use crate::engine::ident::{IdentError, IdentInput};
use crate::engine::model::Lags;

/// A free run beyond this many times the output's range counts as unstable.
pub const BLOW_UP_FACTOR: f64 = 1e3;

choice! {
    /// Which error the GA minimises.
    #[derive(Default)]
    pub enum Fitness: "ga fitness" {
        /// Model-predicted (free-run, output-error) SSE: the default.
        #[default]
        Mpo = "mpo" ("free-run") => "Free-run (model predicted) SSE (mpo)",
        /// One-step-ahead prediction SSE (seed eq. 13).
        Osa = "osa" ("one-step-ahead") => "One-step-ahead SSE (osa)",
    }
}

choice! {
    /// What the chromosome codes.
    #[derive(Default)]
    pub enum Coding: "ga coding" {
        /// Poles of A(q) (stable by construction), B by least squares: the default.
        #[default]
        Poles = "poles" ("stable pole coding") => "Poles (stable; B by least squares)",
        /// All ARX coefficients (the Sheffield classic), in whitened coordinates.
        Coefficients = "coefficients" ("the classic ARX coefficients")
            => "Coefficients (classic, whitened)",
    }
}

impl Coding {
    /// The fitness used when none is chosen: free run for poles, one-step
    /// for the classic coefficients (seed eq. 13).
    pub fn default_fitness(self) -> Fitness {
        match self {
            Self::Poles => Fitness::Mpo,
            Self::Coefficients => Fitness::Osa,
        }
    }
}

/// The fixed, normalised problem.
#[derive(Clone, Debug)]
struct Problem {
    u: Vec<f64>,
    y: Vec<f64>,
    lags: Lags,
    fitness: Fitness,
    coding: Coding,
    limit: f64,
    penalty: f64,
    scale_u: f64,
    scale_y: f64,
    /// ‖y'‖ over the scored rows.
    ynorm: f64,
    /// QR of a fixed regressor matrix (rows s..n): the input lags (poles,
    /// osa) or the whole ARX regressor (coefficients), and its τ.
    qr: Vec<f64>,
    tau: Vec<f64>,
}

/// Per-candidate scratch (allocated once).
#[derive(Clone, Debug)]
struct Scratch {
    a: Vec<f64>,
    b: Vec<f64>,
    work: Vec<f64>,
    /// n-long signal: free response / target / free run.
    sig: Vec<f64>,
    /// n × nu filtered inputs (poles, mpo).
    x: Vec<f64>,
    tau: Vec<f64>,
    theta: Vec<f64>,
    sc: Vec<f64>,
    sc_prev: Vec<f64>,
}

impl Scratch {
    fn new(p: &Problem) -> Self {
        let (ny, nu, n) = (p.lags.ny, p.lags.nu, p.y.len());
        let x_len = if p.coding == Coding::Poles && p.fitness == Fitness::Mpo {
            n * nu
        } else {
            0
        };
        Self {
            a: vec![0.0; ny],
            b: vec![0.0; nu],
            work: vec![0.0; ny + 1],
            sig: vec![0.0; n],
            x: vec![0.0; x_len],
            tau: vec![0.0; nu],
            theta: vec![0.0; ny + nu],
            sc: vec![0.0; ny + 1],
            sc_prev: vec![0.0; ny + 1],
        }
    }
}

/// The GA objective: SSE of a coded ARX candidate on the normalised data.
#[derive(Clone, Debug)]
pub struct ArxObjective {
    p: Problem,
    s: Scratch,
}

impl ArxObjective {
    /// Copies and normalises `u[estimation]`, `y[estimation]` and prepares
    /// the fixed factorisations of `coding`.
    pub fn new(
        u: &[f64],
        y: &[f64],
        estimation: Range<usize>,
        lags: Lags,
        fitness: Fitness,
        coding: Coding,
    ) -> Result<Self, IdentError> {
        // The GA sees the estimation part alone (its copy below): its lags
        // start inside it, so its rows are counted there.
        let (s, e) = (estimation.start, estimation.end);
        let part = IdentInput::new(u, y, estimation, lags)?.estimation_part();
        part.require_rows(lags.ny + lags.nu + 1)?;
        if coding == Coding::Poles && (lags.nu == 0 || lags.ny == 0) {
            return Err(IdentError::NoParameters);
        }
        let rms = |v: &[f64]| {
            let r = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
            if r > 0.0 && r.is_finite() { r } else { 1.0 }
        };
        let scale_u = rms(&u[s..e]);
        let scale_y = rms(&y[s..e]);
        let un: Vec<f64> = u[s..e].iter().map(|x| x / scale_u).collect();
        let yn: Vec<f64> = y[s..e].iter().map(|x| x / scale_y).collect();
        let (lo, hi) = yn
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let limit = BLOW_UP_FACTOR * span;
        let ymax = lo.abs().max(hi.abs());
        let first = lags.start();
        let count = (yn.len() - first) as f64;
        // Any run with |ŷ| ≤ limit has SSE ≤ count·(limit + max|y|)².
        let penalty = count * (limit + ymax) * (limit + ymax);
        let ynorm = yn[first..].iter().map(|v| v * v).sum::<f64>().sqrt();
        // The fixed regressor matrix, rows first..n.
        let m = yn.len() - first;
        let (ny, nu, d) = (lags.ny, lags.nu, lags.delay);
        let cols: Vec<usize> = match (coding, fitness) {
            (Coding::Poles, Fitness::Osa) => (ny..ny + nu).collect(),
            (Coding::Poles, Fitness::Mpo) => Vec::new(),
            (Coding::Coefficients, _) => (0..ny + nu).collect(),
        };
        let mut qr = vec![0.0; m * cols.len()];
        for (c, &col) in cols.iter().enumerate() {
            for (r, t) in (first..yn.len()).enumerate() {
                qr[c * m + r] = if col < ny {
                    yn[t - 1 - col]
                } else {
                    un[t - d - (col - ny)]
                };
            }
        }
        let mut tau = vec![0.0; cols.len()];
        if !cols.is_empty() {
            qr_in_place(&mut qr, m, cols.len(), &mut tau);
        }
        let p = Problem {
            u: un,
            y: yn,
            lags,
            fitness,
            coding,
            limit,
            penalty,
            scale_u,
            scale_y,
            ynorm,
            qr,
            tau,
        };
        let s = Scratch::new(&p);
        Ok(Self { p, s })
    }

    /// `(σ_u, σ_y)`: the RMS values the data were divided by.
    pub fn scales(&self) -> (f64, f64) {
        (self.p.scale_u, self.p.scale_y)
    }

    /// The coding of this objective.
    pub fn coding(&self) -> Coding {
        self.p.coding
    }

    /// Genes per chromosome.
    pub fn genes(&self) -> usize {
        match self.p.coding {
            Coding::Poles => poles::genes(self.p.lags.ny),
            Coding::Coefficients => self.p.lags.ny + self.p.lags.nu,
        }
    }

    /// The search bounds of every gene: the pole genes' fixed ranges, or
    /// `user` times ‖y'‖ for the whitened coefficients.
    pub fn bounds(&self, user: (f64, f64)) -> Vec<(f64, f64)> {
        match self.p.coding {
            Coding::Poles => poles::bounds(self.p.lags.ny),
            Coding::Coefficients => {
                let g = self.p.ynorm.max(f64::MIN_POSITIVE);
                vec![(user.0 * g, user.1 * g); self.genes()]
            }
        }
    }

    /// Pole coding: the genes of the least-squares ARX fit's poles (of the
    /// same order, on the estimation data, reflected into the unit circle
    /// if unstable), a starting individual. `None` for the coefficient
    /// coding or if the fit's poles cannot be coded.
    pub fn ls_start(&self) -> Option<Vec<f64>> {
        if self.p.coding != Coding::Poles {
            return None;
        }
        let (ny, nu, d) = (self.p.lags.ny, self.p.lags.nu, self.p.lags.delay);
        let first = self.p.lags.start();
        let n = self.p.y.len();
        let m = n - first;
        let q = ny + nu;
        let mut phi = vec![0.0; m * q];
        for c in 0..q {
            for (r, t) in (first..n).enumerate() {
                phi[c * m + r] = if c < ny {
                    self.p.y[t - 1 - c]
                } else {
                    self.p.u[t - d - (c - ny)]
                };
            }
        }
        let mut rhs = self.p.y[first..].to_vec();
        let (mut tau, mut theta) = (vec![0.0; q], vec![0.0; q]);
        least_squares(&mut phi, m, q, &mut tau, &mut rhs, &mut theta);
        let c: Vec<f64> = theta[..ny].iter().map(|a| -a).collect();
        poles::genes_of(&poly::roots(&c))
    }

    /// The model in data units of genes `params`.
    pub fn model(&self, params: &[f64]) -> ArxModel {
        let mut s = Scratch::new(&self.p);
        self.p.solve(params, &mut s);
        let g = self.p.scale_y / self.p.scale_u;
        ArxModel {
            lags: self.p.lags,
            a: s.a.clone(),
            b: s.b.iter().map(|b| b * g).collect(),
        }
    }

    /// The SSE (normalised units) of the candidate `params`; a penalty
    /// (finite, ordered) where its free run blows up.
    pub fn evaluate(&mut self, params: &[f64]) -> f64 {
        self.p.solve(params, &mut self.s)
    }

    /// This objective's SSE (data units) of any ARX model with the same
    /// lags, e.g. the least-squares fit. `None` if the lags differ.
    pub fn sse_of(&mut self, model: &ArxModel) -> Option<f64> {
        let l = self.p.lags;
        if model.lags != l || model.a.len() != l.ny || model.b.len() != l.nu {
            return None;
        }
        let g = self.p.scale_u / self.p.scale_y;
        self.s.a.copy_from_slice(&model.a);
        for (b, m) in self.s.b.iter_mut().zip(&model.b) {
            *b = m * g;
        }
        let sse = self.p.direct_sse(&mut self.s, None);
        Some(sse * self.p.scale_y * self.p.scale_y)
    }
}

impl Problem {
    /// Fills `s.a`, `s.b` from the genes; returns the normalised SSE.
    fn solve(&self, g: &[f64], s: &mut Scratch) -> f64 {
        match self.coding {
            Coding::Poles => {
                poles::to_arx(g, &mut s.a, &mut s.work);
                // Poles inside the circle can still give f64 coefficients
                // whose polynomial is not (clustered poles near 1 at high
                // order): refuse those, worse than any other candidate.
                if !poly::schur_cohn_inside(&s.a, 1.0, &mut s.sc, &mut s.sc_prev) {
                    return 2.0 * self.penalty;
                }
                match self.fitness {
                    Fitness::Osa => self.solve_b_osa(s),
                    Fitness::Mpo => self.solve_b_mpo(s),
                }
            }
            Coding::Coefficients => {
                let m = self.y.len() - self.lags.start();
                solve_r(&self.qr, m, g.len(), g, &mut s.theta);
                let ny = self.lags.ny;
                s.a.copy_from_slice(&s.theta[..ny]);
                s.b.copy_from_slice(&s.theta[ny..]);
                self.direct_sse(s, None)
            }
        }
    }

    // z(t) = y(t) - Σ a_j y(t-j) on rows s..n, then b = R⁻¹(Qᵀz)[..nu].
    fn solve_b_osa(&self, s: &mut Scratch) -> f64 {
        let first = self.lags.start();
        let n = self.y.len();
        let m = n - first;
        let nu = self.lags.nu;
        let z = &mut s.sig[..m];
        for (r, t) in (first..n).enumerate() {
            let mut v = self.y[t];
            for (j, aj) in s.a.iter().enumerate() {
                v -= aj * self.y[t - 1 - j];
            }
            z[r] = v;
        }
        apply_qt(&self.qr, m, nu, &self.tau, z);
        solve_r(&self.qr, m, nu, z, &mut s.b);
        z[nu..].iter().map(|v| v * v).sum()
    }

    // Free response ŷ₀ and filtered inputs x_j, then min ‖y - ŷ₀ - X b‖.
    fn solve_b_mpo(&self, s: &mut Scratch) -> f64 {
        let first = self.lags.start();
        let n = self.y.len();
        let (nu, d) = (self.lags.nu, self.lags.delay);
        let a = &s.a;
        let sig = &mut s.sig;
        sig[..first].copy_from_slice(&self.y[..first]);
        for t in first..n {
            let mut v = 0.0;
            for (i, ai) in a.iter().enumerate() {
                v += ai * sig[t - 1 - i];
            }
            sig[t] = v;
        }
        // The target y - ŷ₀ (zero on the unscored rows, which the zero
        // rows of X then leave out of the fit).
        sig[..first].fill(0.0);
        for (v, y) in sig[first..].iter_mut().zip(&self.y[first..]) {
            *v = y - *v;
        }
        let x = &mut s.x;
        for j in 0..nu {
            let col = &mut x[j * n..(j + 1) * n];
            col[..first].fill(0.0);
            for t in first..n {
                let mut v = self.u[t - d - j];
                for (i, ai) in a.iter().enumerate() {
                    v += ai * col[t - 1 - i];
                }
                col[t] = v;
            }
        }
        least_squares(x, n, nu, &mut s.tau, sig, &mut s.b)
    }

    /// SSE (normalised) of `s.a`, `s.b` by simulation, optionally writing
    /// the residuals of rows s..n into `res`; a blown-up free run returns
    /// the penalty (and `res` is then meaningless).
    fn direct_sse(&self, s: &mut Scratch, mut res: Option<&mut [f64]>) -> f64 {
        let first = self.lags.start();
        let n = self.y.len();
        let d = self.lags.delay;
        let (a, b) = (&s.a, &s.b);
        let mut sse = 0.0;
        let yhat = &mut s.sig;
        yhat[..first].copy_from_slice(&self.y[..first]);
        for t in first..n {
            let mut p = 0.0;
            for (j, bj) in b.iter().enumerate() {
                p += bj * self.u[t - d - j];
            }
            let past: &[f64] = match self.fitness {
                Fitness::Osa => &self.y,
                Fitness::Mpo => yhat,
            };
            for (j, aj) in a.iter().enumerate() {
                p += aj * past[t - 1 - j];
            }
            if self.fitness == Fitness::Mpo && (p.is_nan() || p.abs() > self.limit) {
                return self.penalty * (1.0 + (n - t) as f64 / (n - first) as f64);
            }
            yhat[t] = p;
            let e = self.y[t] - p;
            if let Some(r) = res.as_deref_mut() {
                r[t - first] = e;
            }
            sse += e * e;
        }
        sse
    }
}

impl Residuals for ArxObjective {
    fn residual_count(&self) -> usize {
        self.p.y.len() - self.p.lags.start()
    }

    fn residuals(&mut self, params: &[f64], out: &mut [f64]) -> Option<f64> {
        if self.p.solve(params, &mut self.s) >= 2.0 * self.p.penalty {
            return None;
        }
        let sse = self.p.direct_sse(&mut self.s, Some(out));
        let bounded = !(self.p.fitness == Fitness::Mpo && sse >= self.p.penalty);
        (bounded && sse.is_finite()).then_some(sse)
    }
}
