//! NARX radial-basis-function network: Gaussian centres chosen by k-means or
//! by forward orthogonal least squares (Chen, Cowan & Grant 1991, "Orthogonal
//! least squares learning algorithm for radial basis function networks";
//! Chen & Billings), output weights and bias by linear least squares.
//!
//! ```text
//! ŷ_n(x) = b + Σ_j w_j φ_j(x),   φ_j(x) = exp( -‖x - c_j‖² / (2 σ²) )
//! ```
//!
//! in normalised units (see `narx`): `x` is the z-scored regressor, `σ` the
//! common width. `σ = 0` in the config means "auto": three times the mean
//! distance from each centre to its nearest other centre (of k-means
//! centres, also for OLS, whose candidates are estimation rows), so
//! neighbouring Gaussians overlap strongly (see [`AUTO_WIDTH_FACTOR`]).
//! The output layer is solved by SVD, singular values below 1e-12 of the
//! largest dropped, which keeps wide (ill-conditioned) bases usable.
//!
//! OLS: every candidate column `p_i = φ_i(x_t)` is orthogonalised (modified
//! Gram–Schmidt) against the constant column and the columns chosen so far;
//! the next centre is the one of largest error-reduction ratio
//! `err_i = (w_iᵀy)² / (w_iᵀw_i · yᵀy)`. Candidates are at most 500
//! estimation rows (evenly spaced) so memory stays bounded.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::narx::{MAX_WIDTH, Normalisation, Regressors, build_regressors};
use crate::engine::ident::settings::{RBF_FIELDS, field};
use crate::engine::model::{Lags, Predictor};

mod centres;

use centres::{AUTO_WIDTH_FACTOR, auto_width, dist2, kmeans, ols_select};

/// Largest number of centres (the row "centres" of `RBF_FIELDS`).
pub use crate::engine::ident::settings::MAX_CENTRES;

choice! {
    /// How the centres are chosen.
    #[derive(Default)]
    pub enum CentreSelection: "centre selection" {
        /// Seeded k-means++ then Lloyd iterations on the estimation regressors.
        KMeans = "kmeans" => "k-means",
        /// Forward orthogonal least squares over estimation rows as candidates
        /// (the default).
        #[default]
        Ols = "ols" => "Orthogonal least squares",
    }
}

/// Settings of an RBF network. All fields default (`#[serde(default)]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RbfConfig {
    /// Regressor lags (default ny = 4, nu = 4, delay = 1).
    pub lags: Lags,
    /// Number of Gaussian centres, 1..=500 (default 30).
    pub centres: usize,
    /// OLS (default) or k-means.
    pub selection: CentreSelection,
    /// Gaussian width σ in normalised units, ≥ 0; 0 = chosen on validation
    /// (default).
    pub width: f64,
    /// Linear ARX terms alongside the Gaussian units (an RBF network with
    /// linear connections, default true): the network starts from what
    /// least squares explains and the centres model what it misses.
    pub linear: bool,
    /// Seed of k-means (default 1).
    pub seed: u64,
}

impl Default for RbfConfig {
    fn default() -> Self {
        RbfConfig {
            lags: Lags::new(4, 4, 1),
            centres: 30,
            selection: CentreSelection::Ols,
            width: 0.0,
            seed: 1,
            linear: true,
        }
    }
}

/// A fitted RBF network; predicts in raw units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RbfModel {
    /// Regressor lags.
    pub lags: Lags,
    /// Row-major `weights.len() × (ny + nu)` centres, normalised units.
    pub centres: Vec<f64>,
    /// Gaussian width σ (> 0), normalised units.
    pub width: f64,
    /// Output weight of each centre.
    pub weights: Vec<f64>,
    /// Output bias.
    pub bias: f64,
    /// Linear weights on the normalised regressor (`ny + nu` of them), or
    /// none for the pure Gaussian network (and in older files).
    #[serde(default)]
    pub linear: Vec<f64>,
    /// z-score normalisation of input and output (from the estimation part).
    pub normalisation: Normalisation,
    /// Where the model came from, free text.
    pub source: String,
}

impl RbfModel {
    /// Checks sizes against the lags and that every number is finite.
    pub fn validate(&self) -> Result<(), IdentError> {
        let bad = |what: String| Err(IdentError::Inconsistent { what });
        let w = self.lags.ny + self.lags.nu;
        let m = self.weights.len();
        if w == 0 || w > MAX_WIDTH {
            return bad(format!(
                "rbf regressor width ny + nu = {w} is outside 1..={MAX_WIDTH}"
            ));
        }
        // No centre at all is the least-squares floor: linear terms only.
        let least = if self.linear.is_empty() { 1 } else { 0 };
        if m < least || m > MAX_CENTRES {
            return bad(format!(
                "rbf has {m} centres, {least}..={MAX_CENTRES} are allowed"
            ));
        }
        if self.centres.len() != m * w {
            return bad(format!(
                "rbf has {} centre coordinates, {} expected ({m} centres × ny + nu = {w})",
                self.centres.len(),
                m * w
            ));
        }
        if !self.linear.is_empty() && self.linear.len() != w {
            return bad(format!(
                "rbf has {} linear weights, 0 or ny + nu = {w} expected",
                self.linear.len()
            ));
        }
        if self.linear.iter().any(|v| !v.is_finite()) {
            return bad("rbf has a non-finite linear weight".into());
        }
        if !(self.width.is_finite() && self.width > 0.0) {
            return bad("rbf width must be finite and > 0".into());
        }
        if !self.bias.is_finite()
            || self
                .centres
                .iter()
                .chain(&self.weights)
                .any(|v| !v.is_finite())
        {
            return bad("rbf has a non-finite centre, weight or bias".into());
        }
        if !self.normalisation.input.is_valid() || !self.normalisation.output.is_valid() {
            return bad("rbf normalisation must be finite with std > 0".into());
        }
        Ok(())
    }

    /// Normalised output for a normalised regressor `x`.
    pub fn forward_normalised(&self, x: &[f64]) -> f64 {
        let w = x.len();
        let k = -0.5 / (self.width * self.width);
        let mut s = self.bias;
        for (l, xi) in self.linear.iter().zip(x) {
            s += l * xi;
        }
        for (c, wj) in self.centres.chunks_exact(w).zip(&self.weights) {
            let d2: f64 = c.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum();
            s += wj * crate::engine::core::maths::exp(k * d2);
        }
        s
    }
}

impl Predictor for RbfModel {
    fn lags(&self) -> Lags {
        self.lags
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        self.normalisation
            .predict_raw(self.lags, y_past, u_past, |x| self.forward_normalised(x))
    }
}

/// Solves the output layer (centre weights, linear weights, bias) on the
/// regressor rows `0..rows` by SVD.
fn solve_output(
    reg: &Regressors,
    rows: usize,
    centres: Vec<f64>,
    width: f64,
    linear: bool,
    lags: Lags,
) -> Result<RbfModel, IdentError> {
    let w = reg.width;
    let m = centres.len() / w;
    let nl = if linear { w } else { 0 };
    let k = -0.5 / (width * width);
    let phi = DMatrix::from_fn(rows, m + nl + 1, |t, j| {
        if j < m {
            crate::engine::core::maths::exp(k * dist2(reg.row(t), &centres[j * w..(j + 1) * w]))
        } else if j < m + nl {
            reg.row(t)[j - m]
        } else {
            1.0
        }
    });
    let target = DVector::from_column_slice(&reg.target[..rows]);
    let svd = phi.svd(true, true);
    let theta = svd
        .solve(&target, 1e-10)
        .map_err(|e| IdentError::Inconsistent {
            what: format!("rbf least squares failed: {e}"),
        })?;
    Ok(RbfModel {
        lags,
        centres,
        width,
        weights: theta.iter().take(m).copied().collect(),
        bias: theta[m + nl],
        linear: theta.iter().skip(m).take(nl).copied().collect(),
        normalisation: reg.norm,
        source: String::new(),
    })
}

/// Free-run SSE of `model` over the regressor rows `0..rows`, scored on
/// `from..rows` (normalised units); `+∞` when it overflows.
fn free_run_sse(model: &RbfModel, reg: &Regressors, from: usize, rows: usize) -> f64 {
    let ny = model.lags.ny;
    let mut yhat = vec![0.0; rows];
    let mut x = vec![0.0; reg.width];
    let mut s = 0.0;
    for r in 0..rows {
        x.copy_from_slice(reg.row(r));
        for j in 0..ny.min(r) {
            x[j] = yhat[r - 1 - j];
        }
        let v = model.forward_normalised(&x);
        yhat[r] = v;
        if r >= from {
            s += (v - reg.target[r]).powi(2);
        }
    }
    if s.is_finite() { s } else { f64::INFINITY }
}

/// Fraction of the estimation rows (the last) that choose the width.
const WIDTH_VALIDATION: f64 = 0.3;
/// Auto-width candidates, × the mean nearest-centre distance of k-means centres.
const WIDTH_FACTORS: [f64; 5] = [0.5, 1.0, 2.0, 3.0, 5.0];

/// Fits an RBF network on the `estimation` samples of `u` → `y`.
///
/// Width `0` (auto): each of [`WIDTH_FACTORS`] × the mean nearest-centre
/// distance is fitted on the first 70 % of the estimation rows and scored
/// by the free run of the remaining 30 % (run from the first row); the
/// best is refitted on every estimation row. With linear terms, the linear
/// terms alone (least squares) are scored the same way, and kept, without
/// any centre, when the Gaussian layer does not beat them.
pub fn fit_rbf(
    u: &[f64],
    y: &[f64],
    cfg: &RbfConfig,
    estimation: Range<usize>,
) -> Result<RbfModel, IdentError> {
    for (key, v) in [("centres", cfg.centres as f64), ("width", cfg.width)] {
        field(RBF_FIELDS, key)
            .check(v)
            .map_err(IdentError::Setting)?;
    }
    let extra = if cfg.linear {
        cfg.lags.ny + cfg.lags.nu
    } else {
        0
    };
    let reg = build_regressors(u, y, cfg.lags, estimation, cfg.centres + extra + 2)?;
    let w = reg.width;
    let n = reg.rows();
    let km = kmeans(&reg, cfg.centres, cfg.seed);
    let centres_for = |rows: usize, width: f64| match cfg.selection {
        CentreSelection::KMeans => km.clone(),
        CentreSelection::Ols => ols_select(&reg, rows, cfg.centres, width, cfg.linear),
    };
    let n_fit = n - (n as f64 * WIDTH_VALIDATION).floor() as usize;
    let judged = n_fit < n && n_fit > cfg.centres + extra + 1;
    // Validation free-run SSE of each width tried, fitted on the first rows.
    let score_of = |s: f64| {
        solve_output(&reg, n_fit, centres_for(n_fit, s), s, cfg.linear, cfg.lags)
            .map_or(f64::INFINITY, |m| free_run_sse(&m, &reg, n_fit, n))
    };
    let (width, score) = if cfg.width > 0.0 {
        let score = if judged { score_of(cfg.width) } else { 0.0 };
        (cfg.width, score)
    } else if judged {
        let base = auto_width(&km, w) / AUTO_WIDTH_FACTOR;
        WIDTH_FACTORS
            .iter()
            .map(|f| (base * f, score_of(base * f)))
            .fold((base * AUTO_WIDTH_FACTOR, f64::INFINITY), |best, c| {
                if c.1 < best.1 { c } else { best }
            })
    } else {
        (auto_width(&km, w), 0.0)
    };
    // The least-squares floor: the linear terms alone (the ARX of the same
    // lags, with a constant) scored on the same validation rows. When no
    // Gaussian layer beats them there, they are the model, so the network
    // with linear terms is never worse than least squares on validation.
    let linear_wins = cfg.linear
        && judged
        && solve_output(&reg, n_fit, Vec::new(), width, true, cfg.lags)
            .is_ok_and(|m| free_run_sse(&m, &reg, n_fit, n) <= score);
    let centres = if linear_wins {
        Vec::new()
    } else {
        centres_for(n, width)
    };
    let mut model = solve_output(&reg, n, centres, width, cfg.linear, cfg.lags)?;
    model.source = if linear_wins {
        format!(
            "rbf: least squares kept (no {} Gaussian layer of {} centres beat the linear terms alone on the validation free run), seed {}",
            cfg.selection, cfg.centres, cfg.seed
        )
    } else {
        format!(
            "rbf {} centres ({}){}, width {width:.4}, seed {}",
            model.weights.len(),
            cfg.selection,
            if cfg.linear { " with linear terms" } else { "" },
            cfg.seed
        )
    };
    model.validate()?;
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::settings::SettingError;
    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// A target that is exactly an RBF network of the chosen centres is
    /// reproduced by the least-squares output layer.
    #[test]
    fn least_squares_layer_recovers_a_linear_static_map() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let n = 600;
        let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        // y(t) = u(t-1): a linear map, smooth, well inside the RBF's reach.
        let mut y = vec![0.0; n];
        y[1..n].copy_from_slice(&u[..n - 1]);
        for sel in [CentreSelection::KMeans, CentreSelection::Ols] {
            let cfg = RbfConfig {
                lags: Lags::new(0, 1, 1),
                centres: 12,
                selection: sel,
                ..RbfConfig::default()
            };
            let m = fit_rbf(&u, &y, &cfg, 0..n).unwrap();
            let mut worst: f64 = 0.0;
            for t in 1..n {
                let e = (m.predict(&[], &[u[t - 1]]) - y[t]).abs();
                if e > 0.05 {
                    eprintln!("t {t} u {} e {e}", u[t - 1]);
                }
                worst = worst.max(e);
            }
            eprintln!(
                "{sel}: worst error {worst} width {} c {:?} w {:?} b {}",
                m.width, m.centres, m.weights, m.bias
            );
            assert!(worst < 0.02, "{sel}: worst error {worst}");
        }
    }

    #[test]
    fn refuses_bad_settings() {
        let u = vec![0.0, 1.0, 0.0, 1.0];
        let y = vec![0.0, 1.0, 2.0, 1.0];
        let cfg = RbfConfig {
            centres: 0,
            ..RbfConfig::default()
        };
        assert!(matches!(
            fit_rbf(&u, &y, &cfg, 0..4),
            Err(IdentError::Setting(SettingError { key: "centres", .. }))
        ));
        let cfg = RbfConfig {
            width: -1.0,
            ..RbfConfig::default()
        };
        assert!(matches!(
            fit_rbf(&u, &y, &cfg, 0..4),
            Err(IdentError::Setting(SettingError { key: "width", .. }))
        ));
    }
}
