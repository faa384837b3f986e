//! Polynomial NARX models chosen term by term by FROLS, Billings' forward
//! regression orthogonal least squares with the error reduction ratio
//! (S. A. Billings, *Nonlinear System Identification: NARMAX Methods in the
//! Time, Frequency, and Spatio-Temporal Domains*, Wiley 2013, ch. 3; S.
//! Chen, S. A. Billings, W. Luo, "Orthogonal least squares methods and their
//! application to non-linear system identification", Int. J. Control 50
//! (1989) 1873–1896):
//!
//! ```text
//! ŷ(k) = Σ_i θ_i · p_i(k),   p_i a monomial of degree 0..=ℓ in
//!        y(k-1) … y(k-ny), u(k-d) … u(k-d-nu+1)
//! ```
//!
//! Every monomial of degree `0..=ℓ` (ℓ = 1..=3) of the `ny + nu` lagged
//! values is a candidate ([`candidates`]): `C(ny + nu + ℓ, ℓ)` of them, the
//! constant among them. FROLS ([`select`]) picks them one at a time: each
//! remaining candidate is orthogonalised against the terms already chosen
//! (modified Gram–Schmidt over the estimation rows), and the one with the
//! largest error reduction ratio
//!
//! ```text
//! ERR = (wᵀy)² / ((wᵀw)(yᵀy))      w the candidate's orthogonalised column
//! ```
//!
//! — the fraction of the output's energy `yᵀy` it explains beyond the terms
//! before it — is taken. The ERRs of the chosen terms add up to the
//! explained fraction `1 − SSE/yᵀy` of the least-squares fit on them. The
//! number of terms is given, or the one that minimises an information
//! criterion of the residual variance `σ²(n) = (1 − Σ_{i≤n} ERR_i)·yᵀy/N`
//! over `n = 1..=max_terms` (SysIdentPy's definitions, N the estimation
//! rows):
//!
//! ```text
//! AIC = N ln σ² + 2n     BIC = N ln σ² + n ln N     FPE = N ln σ² + N ln((N + n)/(N − n))
//! ```
//!
//! The parameters are then the least-squares fit on the chosen terms
//! (Householder QR, `core::lsq`), so degree 1 with every lagged term is
//! least-squares ARX itself. No normalisation: the data's own units.

mod select;
pub mod settings;

pub use select::{FrolsConfig, TermCount, candidates, fit_frols, select};
pub use settings::{FROLS_FIELDS, frols_from_text};

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::ident::input::IdentError;
use crate::engine::model::{Lags, Predictor};

/// Highest polynomial degree.
pub const MAX_DEGREE: usize = 3;
/// Most candidate terms a fit may have (memory and time guard: the
/// candidates are columns over the estimation rows).
pub const MAX_CANDIDATES: usize = 5000;
/// Most terms a model may have.
pub const MAX_TERMS: usize = 100;

choice! {
    /// The information criterion that chooses the number of terms.
    #[derive(Default)]
    pub enum Criterion: "criterion" {
        /// Akaike's information criterion, `N ln σ² + 2n`.
        #[default]
        Aic = "aic" => "Akaike (AIC)",
        /// The Bayesian (Schwarz) criterion, `N ln σ² + n ln N`.
        Bic = "bic" => "Bayesian (BIC)",
        /// Akaike's final prediction error, `N ln σ² + N ln((N+n)/(N−n))`.
        Fpe = "fpe" => "Final prediction error (FPE)",
    }
}

impl Criterion {
    /// The criterion of `n` terms with residual variance `var` over `rows`
    /// estimation rows (module docs).
    pub fn value(self, var: f64, n: usize, rows: usize) -> f64 {
        let (n, big_n) = (n as f64, rows as f64);
        let fit = big_n * var.ln();
        match self {
            Criterion::Aic => fit + 2.0 * n,
            Criterion::Bic => fit + n * big_n.ln(),
            Criterion::Fpe => fit + big_n * ((big_n + n) / (big_n - n)).ln(),
        }
    }
}

/// A polynomial NARX model: `ŷ = Σ θ_i Π_{f ∈ terms[i]} x_f`, `x` the lagged
/// values `[y(k-1) … y(k-ny), u(k-d) … u(k-d-nu+1)]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolyModel {
    /// Lag structure.
    pub lags: Lags,
    /// The candidates' degree ℓ (1..=3).
    pub degree: usize,
    /// Each term's factors, indices into `x` in ascending order (empty: the
    /// constant), in the order FROLS chose them.
    pub terms: Vec<Vec<usize>>,
    /// The parameters, one per term, data units.
    pub theta: Vec<f64>,
    /// The error reduction ratio of each term when it was chosen.
    pub err: Vec<f64>,
    /// The criterion that chose the number of terms (`None`: it was given).
    #[serde(default)]
    pub criterion: Option<Criterion>,
    /// The criterion for `n = 1, 2, …` terms (empty when none chose).
    #[serde(default)]
    pub curve: Vec<f64>,
}

impl PolyModel {
    /// The name of lagged value `f`: "y(k-1)", "u(k-1)", "u(k)" for delay 0.
    pub fn factor_name(&self, f: usize) -> String {
        let ny = self.lags.ny;
        if f < ny {
            format!("y(k-{})", f + 1)
        } else {
            let lag = self.lags.delay + (f - ny);
            if lag == 0 {
                "u(k)".into()
            } else {
                format!("u(k-{lag})")
            }
        }
    }

    /// The name of term `i`: its factors with powers, "y(k-1)u(k-1)^2",
    /// "1" for the constant.
    pub fn term_name(&self, i: usize) -> String {
        let term = &self.terms[i];
        if term.is_empty() {
            return "1".into();
        }
        let mut out = String::new();
        let mut k = 0;
        while k < term.len() {
            let f = term[k];
            let power = term[k..].iter().take_while(|&&g| g == f).count();
            out.push_str(&self.factor_name(f));
            if power > 1 {
                out.push_str(&format!("^{power}"));
            }
            k += power;
        }
        out
    }

    /// The model as an equation, "y(k) = 0.5 y(k-1) + 1 u(k-1) - 0.3 u(k-1)^2",
    /// parameters to 6 significant digits.
    pub fn equation(&self) -> String {
        let mut out = String::from("y(k) =");
        for (i, &t) in self.theta.iter().enumerate() {
            let sign = if t < 0.0 { '-' } else { '+' };
            let value = format!("{:.6e}", t.abs());
            let value = shorten(&value);
            if i == 0 {
                out.push_str(&format!(" {}{value}", if t < 0.0 { "-" } else { "" }));
            } else {
                out.push_str(&format!(" {sign} {value}"));
            }
            if !self.terms[i].is_empty() {
                out.push(' ');
                out.push_str(&self.term_name(i));
            }
        }
        if self.theta.is_empty() {
            out.push_str(" 0");
        }
        out
    }

    /// Checks the sizes, the factors and that every number is finite.
    pub fn validate(&self) -> Result<(), IdentError> {
        let bad = |what: String| Err(IdentError::Inconsistent { what });
        let w = self.lags.ny + self.lags.nu;
        if w == 0 || w > crate::engine::ident::narx::MAX_WIDTH {
            return bad(format!(
                "poly regressor width ny + nu = {w} is outside 1..={}",
                crate::engine::ident::narx::MAX_WIDTH
            ));
        }
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            return bad(format!(
                "poly degree {} is outside 1..={MAX_DEGREE}",
                self.degree
            ));
        }
        if self.terms.len() != self.theta.len() || self.terms.len() != self.err.len() {
            return bad(format!(
                "poly has {} terms, {} parameters and {} ERR values",
                self.terms.len(),
                self.theta.len(),
                self.err.len()
            ));
        }
        if self.terms.len() > MAX_TERMS {
            return bad(format!(
                "poly has {} terms, at most {MAX_TERMS}",
                self.terms.len()
            ));
        }
        for t in &self.terms {
            if t.len() > self.degree
                || t.iter().any(|&f| f >= w)
                || t.windows(2).any(|p| p[0] > p[1])
            {
                return bad(format!(
                    "poly term {t:?} is not a monomial of degree ≤ {} in {w} lagged values",
                    self.degree
                ));
            }
        }
        if self
            .theta
            .iter()
            .chain(&self.err)
            .chain(&self.curve)
            .any(|v| !v.is_finite())
        {
            return bad("poly has a non-finite number".into());
        }
        Ok(())
    }
}

/// "5.000000e-1" → "0.5"; "1.234560e2" → "123.456": the shortest decimal
/// text of the 6 significant digits.
fn shorten(sci: &str) -> String {
    let v = crate::engine::core::decimal::parse_f64(sci).unwrap_or(0.0);
    let text = format!("{v}");
    if text.len() <= 12 {
        text
    } else {
        sci.to_string()
    }
}

impl Predictor for PolyModel {
    fn lags(&self) -> Lags {
        self.lags
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        let ny = self.lags.ny;
        let x = |f: usize| if f < ny { y_past[f] } else { u_past[f - ny] };
        self.terms
            .iter()
            .zip(&self.theta)
            .map(|(t, th)| th * t.iter().map(|&f| x(f)).product::<f64>())
            .sum()
    }
}

#[cfg(test)]
mod tests;
