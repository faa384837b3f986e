//! Training of the NARX MLP: Levenberg–Marquardt (default), iRprop− and
//! Adam, one epoch per [`MlpTrainer::step`] so a worker can report progress.
//!
//! All three minimise the sum-squared one-step-ahead error in normalised
//! units over the training rows,
//!
//! ```text
//! SSE(p) = Σ_t r_t²,   r_t = ŷ_n(x_t; p) - y_n(t),   ∇SSE = 2 Jᵀ r,
//! ```
//!
//! with `J[t][k] = ∂ŷ_n(x_t)/∂p_k` from exact backpropagation
//! ([`Net::jacobian_row`]).
//!
//! Levenberg–Marquardt (as MATLAB's `trainlm`): per epoch, form `JᵀJ` and
//! `Jᵀr` in one pass over the rows (symmetric rank-one updates, no J stored),
//! then solve `(JᵀJ + μI) Δp = -Jᵀr` by Cholesky. The step is accepted only
//! if the SSE falls; then `μ ← μ·mu_dec`. Otherwise `μ ← μ·mu_inc` and the
//! solve is retried within the same epoch, until `μ > mu_max` (stop). So the
//! training SSE of LM never rises from epoch to epoch.
//!
//! Rows: the estimation part's regressors, of which the last `val_fraction`
//! (default 15 %) are held out for early stopping: the trainer keeps the
//! weights of the best validation score (the initial weights included, as
//! epoch 0), and stops after `max_fail` consecutive epochs without a new
//! best. The score ([`Selection`]) is the validation rows' one-step SSE
//! (default) or their free-run SSE; without validation rows, the training
//! rows'. Nothing outside the estimation part is ever used.
//!
//! Initial weights ([`InitKind`]): by default the *least-squares start*
//! ([`initialise_least_squares`]): the network begins as the least-squares
//! ARX of the same lags on every estimation row (exactly what `ls` fits),
//! carried by a tanh or logistic neuron pair per hidden layer in the
//! near-linear region, so it predicts what `ls` predicts to float rounding;
//! the other neurons start random and learn what the linear model misses.
//! Or seeded Nguyen–Widrow weights for every neuron (`Random`).
//!
//! Defaults, and why (measured in tests/integration/identification.rs on
//! the default FD data, noise-free, first half estimates, second half
//! tests; test-half free-run fit):
//!
//! | output, lags             | LS      | MLP default ([5] tanh, LM, ls start) | [3] / [8] / [5,5] tanh, [5] logistic | [3] / [5] tanh, random start |
//! |--------------------------|---------|--------------------------------------|--------------------------------------|------------------------------|
//! | end acceleration, 10/10  | 99.61 % | = LS                                 | = LS                                 | 95.4 % / 64.0 %              |
//! | hub velocity, 12/12      | 99.66 % | = LS                                 | = LS                                 | < 0 / < 0                    |
//! | end deflection, 10/10    | 99.74 % | = LS                                 | = LS                                 | 77.2 % / 74.2 %              |
//!
//! "= LS": within 8e-12 percentage points (tanh; logistic 6e-8). On these
//! linear data every epoch of training raises the validation SSE, so the
//! kept weights are the start: a nonlinear net matches the linear model, it
//! cannot beat it. With free-run selection 3 of 32 seeded runs (hub
//! velocity) kept a trained epoch that free-ran the test half worse (by up
//! to 0.5 points), so one-step selection is the default. On the nonlinear
//! NARX system of tests/integration/nn.rs the least-squares start recovers
//! the system as well as random weights do (98.8 % against 98.9 %).
//!
//! Stopping rules: `epochs` reached, training SSE ≤ `goal`, `‖∇SSE‖ <
//! min_grad`, `μ > mu_max` (LM only), `max_fail` validation failures.

use std::fmt;
use std::ops::Range;

use nalgebra::{Cholesky, DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::engine::ident::mlp::{MlpModel, Net, NetBuffers};
use crate::engine::ident::narx::{Activation, NnError, Regressors, build_regressors};
use crate::engine::model::Lags;

/// Which optimiser [`MlpTrainer`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TrainerKind {
    /// Levenberg–Marquardt with adaptive μ (the default; best for small nets).
    #[default]
    #[serde(rename = "lm")]
    LevenbergMarquardt,
    /// iRprop− (resilient backpropagation, full batch).
    #[serde(rename = "rprop")]
    Rprop,
    /// Adam (full batch) with step `learning_rate`.
    #[serde(rename = "adam")]
    Adam,
}

impl TrainerKind {
    /// Short name ("lm", "rprop", "adam").
    pub fn name(self) -> &'static str {
        match self {
            TrainerKind::LevenbergMarquardt => "lm",
            TrainerKind::Rprop => "rprop",
            TrainerKind::Adam => "adam",
        }
    }

    /// The name shown to people ("Levenberg–Marquardt", "iRprop−", "Adam").
    pub fn label(self) -> &'static str {
        match self {
            TrainerKind::LevenbergMarquardt => "Levenberg–Marquardt",
            TrainerKind::Rprop => "iRprop−",
            TrainerKind::Adam => "Adam",
        }
    }
}

impl fmt::Display for TrainerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TrainerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "lm" | "levenberg-marquardt" | "levenbergmarquardt" | "trainlm" => {
                Ok(TrainerKind::LevenbergMarquardt)
            }
            "rprop" | "irprop" | "trainrp" => Ok(TrainerKind::Rprop),
            "adam" => Ok(TrainerKind::Adam),
            other => Err(format!(
                "trainer '{other}' is unknown: use lm, rprop or adam"
            )),
        }
    }
}

/// How [`MlpTrainer`] sets the first weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum InitKind {
    /// "Least-squares start" (the default): the network begins as the
    /// least-squares ARX of the same lags, carried by hidden neuron 1 of each
    /// layer in the near-linear region of its activation; the other neurons
    /// start with seeded Nguyen–Widrow input weights and zero output weights,
    /// free to learn what the linear model misses.
    #[default]
    #[serde(rename = "ls")]
    LeastSquares,
    /// Seeded Nguyen–Widrow weights for every neuron (MATLAB's `initnw`).
    #[serde(rename = "random")]
    Random,
}

impl InitKind {
    /// Short name ("ls", "random").
    pub fn name(self) -> &'static str {
        match self {
            InitKind::LeastSquares => "ls",
            InitKind::Random => "random",
        }
    }
}

impl fmt::Display for InitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for InitKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "ls" | "least-squares" | "leastsquares" => Ok(InitKind::LeastSquares),
            "random" | "nguyen-widrow" | "initnw" => Ok(InitKind::Random),
            other => Err(format!(
                "initial weights '{other}' are unknown: use ls or random"
            )),
        }
    }
}

/// Which error [`MlpTrainer`] watches to keep the best weights and to stop
/// early. Both are taken on the validation rows (on the training rows when
/// there are none); the test part is never seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Selection {
    /// The one-step-ahead SSE (MATLAB's early stopping; the default).
    #[default]
    #[serde(rename = "one-step")]
    OneStep,
    /// The free-run (model predicted output) SSE: the network fed its own
    /// past outputs from the first validation row on. On the default arm
    /// data its ~70 validation rows are too short a free run to judge by:
    /// it sometimes keeps a trained epoch that free-runs the test half worse
    /// (see tests/integration/identification.rs).
    #[serde(rename = "free-run")]
    FreeRun,
}

impl Selection {
    /// Short name ("free-run", "one-step").
    pub fn name(self) -> &'static str {
        match self {
            Selection::FreeRun => "free-run",
            Selection::OneStep => "one-step",
        }
    }
}

impl fmt::Display for Selection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Selection {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "free-run" | "freerun" | "mpo" => Ok(Selection::FreeRun),
            "one-step" | "onestep" | "osa" => Ok(Selection::OneStep),
            other => Err(format!(
                "selection '{other}' is unknown: use free-run or one-step"
            )),
        }
    }
}

/// Why training stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The epoch budget is used up.
    Epochs,
    /// The training SSE reached `goal`.
    Goal,
    /// The gradient norm fell below `min_grad`.
    MinGradient,
    /// LM: μ exceeded `mu_max` without finding a descent step.
    MuMax,
    /// `max_fail` consecutive epochs without a better selection score.
    ValidationFailures,
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::Epochs => "maximum number of epochs reached",
            StopReason::Goal => "performance goal met",
            StopReason::MinGradient => "minimum gradient reached",
            StopReason::MuMax => "maximum mu reached",
            StopReason::ValidationFailures => "validation stop (too many validation failures)",
        })
    }
}

/// Settings of an MLP and its training. Every field has a default
/// (`#[serde(default)]`), so partial JSON works.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MlpConfig {
    /// Regressor lags (default ny = 4, nu = 4, delay = 1).
    pub lags: Lags,
    /// Neurons per hidden layer, 1 to 3 layers, each 1..=256 (default `[5]`).
    pub hidden: Vec<usize>,
    /// One activation per hidden layer (default tanh); the output is linear.
    pub activations: Vec<Activation>,
    /// Optimiser (default Levenberg–Marquardt).
    pub trainer: TrainerKind,
    /// Maximum number of epochs, 1..=1_000_000 (default 100).
    pub epochs: usize,
    /// Stop when the training SSE (normalised units) is ≤ this (default 0: never).
    pub goal: f64,
    /// Stop when `‖∇SSE‖` (normalised units) is below this (default 1e-7).
    pub min_grad: f64,
    /// LM: initial μ (default 1e-3).
    pub mu: f64,
    /// LM: μ factor after a rejected step, > 1 (default 10).
    pub mu_inc: f64,
    /// LM: μ factor after an accepted step, in (0, 1) (default 0.1).
    pub mu_dec: f64,
    /// LM: stop when μ exceeds this (default 1e10).
    pub mu_max: f64,
    /// Consecutive epochs without a better validation SSE before stopping;
    /// 0 disables early stopping (default 6).
    pub max_fail: usize,
    /// Fraction of the estimation rows (the last ones) held out for early
    /// stopping, 0..=0.5 (default 0.15; 0: no validation rows).
    pub val_fraction: f64,
    /// Adam: step size in normalised units (default 0.01). RPROP: initial
    /// update size Δ₀ (× 7, i.e. 0.07 by default, as MATLAB's `trainrp`).
    pub learning_rate: f64,
    /// Seed of the weight initialisation (default 1).
    pub seed: u64,
    /// Initial weights (default [`InitKind::LeastSquares`]).
    pub init: InitKind,
    /// The score that keeps the best weights and drives early stopping
    /// (default [`Selection::OneStep`]).
    pub selection: Selection,
}

impl Default for MlpConfig {
    fn default() -> Self {
        MlpConfig {
            lags: Lags {
                ny: 4,
                nu: 4,
                delay: 1,
            },
            hidden: vec![5],
            activations: vec![Activation::Tanh],
            trainer: TrainerKind::LevenbergMarquardt,
            epochs: 100,
            goal: 0.0,
            min_grad: 1e-7,
            mu: 1e-3,
            mu_inc: 10.0,
            mu_dec: 0.1,
            mu_max: 1e10,
            max_fail: 6,
            val_fraction: 0.15,
            learning_rate: 0.01,
            seed: 1,
            init: InitKind::LeastSquares,
            selection: Selection::OneStep,
        }
    }
}

impl MlpConfig {
    /// Checks every numeric setting against its range.
    pub fn validate(&self) -> Result<(), NnError> {
        fn range(field: &'static str, value: f64, min: f64, max: f64) -> Result<(), NnError> {
            if value.is_finite() && value >= min && value <= max {
                Ok(())
            } else {
                Err(NnError::OutOfRange {
                    field,
                    value,
                    min,
                    max,
                })
            }
        }
        range("epochs", self.epochs as f64, 1.0, 1e6)?;
        range("goal", self.goal, 0.0, f64::MAX)?;
        range("min_grad", self.min_grad, 0.0, f64::MAX)?;
        range("mu", self.mu, 1e-20, 1e20)?;
        range("mu_inc", self.mu_inc, 1.0 + 1e-9, 1e6)?;
        range("mu_dec", self.mu_dec, 1e-9, 1.0 - 1e-9)?;
        range("mu_max", self.mu_max, self.mu, 1e300)?;
        range("max_fail", self.max_fail as f64, 0.0, 1e6)?;
        range("val_fraction", self.val_fraction, 0.0, 0.5)?;
        range("learning_rate", self.learning_rate, 1e-12, 10.0)?;
        Ok(())
    }
}

/// What one epoch did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// 1-based epoch number.
    pub epoch: usize,
    /// Training-row SSE (normalised units) after the epoch.
    pub sse: f64,
    /// Validation-row SSE (normalised units) after the epoch (0 without validation rows).
    pub val_sse: f64,
    /// Free-run SSE (normalised units) after the epoch, over the validation
    /// rows (the training rows when there are none), started from the
    /// measured outputs before the first of them.
    #[serde(default)]
    pub free_run_sse: f64,
    /// LM: μ after the epoch (0 for the other trainers).
    pub mu: f64,
    /// `‖∇SSE‖` at the start of the epoch (normalised units).
    pub grad_norm: f64,
    /// Set on the last epoch.
    pub stop: Option<StopReason>,
}

/// An MLP being trained. Owns the normalised regressors and the network.
#[derive(Debug)]
pub struct MlpTrainer {
    cfg: MlpConfig,
    net: Net,
    buf: NetBuffers,
    reg: Regressors,
    n_train: usize,
    params: Vec<f64>,
    trial: Vec<f64>,
    best: Vec<f64>,
    best_score: f64,
    /// Epoch of the kept weights (0: the initial ones).
    best_epoch: usize,
    free_run_sse: f64,
    /// Free-run predictions of the selection rows (normalised), reused.
    free_run: Vec<f64>,
    /// One regressor row, reused by the free run.
    x_row: Vec<f64>,
    fails: usize,
    row: Vec<f64>,
    /// Row-major upper triangle of JᵀJ (p × p).
    jtj: Vec<f64>,
    /// Jᵀr.
    grad: Vec<f64>,
    /// The damped system, reused (its storage comes back from `unpack`).
    a: DMatrix<f64>,
    rhs: DVector<f64>,
    mu: f64,
    epoch: usize,
    sse: f64,
    val_sse: f64,
    history: Vec<f64>,
    stopped: Option<StopReason>,
    // Optimiser state of RPROP (step sizes, previous gradient) and Adam (moments).
    s1: Vec<f64>,
    s2: Vec<f64>,
}

/// SSE of `rows` for the parameters `p`.
fn sse_of(net: &Net, reg: &Regressors, rows: Range<usize>, p: &[f64], buf: &mut NetBuffers) -> f64 {
    let mut s = 0.0;
    for r in rows {
        let e = net.forward(p, reg.row(r), buf) - reg.target[r];
        s += e * e;
    }
    s
}

/// Free-run SSE of the consecutive `rows`: from the second row on, the
/// past outputs in the regressor are the network's own predictions
/// (`yhat`, one per row), the ones before the first row the measured values.
/// A free run that overflows scores `+∞`.
#[allow(clippy::too_many_arguments)]
fn free_run_sse_of(
    net: &Net,
    reg: &Regressors,
    ny: usize,
    rows: Range<usize>,
    p: &[f64],
    buf: &mut NetBuffers,
    x: &mut [f64],
    yhat: &mut [f64],
) -> f64 {
    let mut s = 0.0;
    for (k, r) in rows.enumerate() {
        x.copy_from_slice(reg.row(r));
        // x[j] = y(t-1-j): row k-1-j's prediction once the run has one.
        for j in 0..ny.min(k) {
            x[j] = yhat[k - 1 - j];
        }
        let v = net.forward(p, x, buf);
        yhat[k] = v;
        let e = v - reg.target[r];
        s += e * e;
    }
    if s.is_finite() { s } else { f64::INFINITY }
}

/// Seeded Nguyen–Widrow initialisation of the hidden layers (each neuron's
/// weight vector scaled to norm `β = 0.7 H^(1/n_in)`, biases uniform in
/// `[-β, β]`); output weights uniform in `±1/√H`, output bias 0.
fn initialise(net: &Net, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let sizes = net.sizes();
    let mut p = Vec::with_capacity(net.n_params());
    let n_layers = sizes.len() - 1;
    for l in 0..n_layers {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        if l + 1 < n_layers {
            let beta = 0.7 * libm::pow(n_out as f64, 1.0 / n_in as f64);
            let start = p.len();
            for _ in 0..n_in * n_out {
                p.push(rng.random_range(-0.5..0.5));
            }
            for i in 0..n_out {
                let w = &mut p[start + i * n_in..start + (i + 1) * n_in];
                let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
                for v in w {
                    *v *= beta / norm;
                }
            }
            for _ in 0..n_out {
                p.push(rng.random_range(-beta..beta));
            }
        } else {
            let s = 1.0 / (n_in as f64).sqrt();
            for _ in 0..n_in {
                p.push(rng.random_range(-s..s));
            }
            p.push(0.0);
        }
    }
    p
}

/// Largest net input `δ = ε max|v|` of the linear path's first neuron in
/// the least-squares start. Levenberg–Marquardt scales its steps to the
/// curvature, so a tiny δ costs it nothing: with the neuron pair of
/// [`initialise_least_squares`] the start is exact to float rounding
/// (tanh: a relative `0.53 δ⁴ ≈ 5e-17`; logistic: the rounding of its 1/2
/// offset times the output weight, `≈ 2⁻⁵³ · 7 max|v| / δ ≈ 1e-11`).
/// iRprop− and Adam take steps of a fixed size per weight, which would wipe
/// out input weights of size ε: for them δ = 0.5, a start that is linear to
/// a few per cent.
fn ls_start_delta(trainer: TrainerKind) -> f64 {
    match trainer {
        TrainerKind::LevenbergMarquardt => 1e-4,
        TrainerKind::Rprop | TrainerKind::Adam => 0.5,
    }
}

/// The least-squares ARX of the regressor rows `rows` in normalised units:
/// `ŷ_n = θᵀx + c`, with `c` tied to `θ` so that the raw-unit model has no
/// constant, exactly as [`crate::engine::ident::arx::fit_least_squares`]:
///
/// ```text
/// y = Σ a_k y_k + Σ b_k u_k,   y = s_y y_n + m_y,  u = s_u u_n + m_u
/// ⇒ y_n + o_y = Σ a_k (y_n,k + o_y) + Σ (b_k s_u/s_y)(u_n,k + o_u),
///   o_y = m_y/s_y, o_u = m_u/s_u,  θ = [a, b s_u/s_y],  c = Σ θ_j o_j − o_y.
/// ```
///
/// Solved by a Householder QR of the column-scaled matrix (never the
/// normal equations, which square the condition number). QR needs only
/// `+ − × ÷ √`, so the start is bit-identical in the browser (nalgebra's SVD
/// calls the platform's `hypot`). Dependent columns (rank below the width,
/// judged as `fit_least_squares` does) get a ridge of `1e-10` of the
/// columns' mean square, so the answer is always finite.
fn least_squares_map(reg: &Regressors, ny: usize, rows: Range<usize>) -> (Vec<f64>, f64) {
    let w = reg.width;
    let n = rows.len();
    let (o_y, o_u) = (
        reg.norm.output.mean / reg.norm.output.std,
        reg.norm.input.mean / reg.norm.input.std,
    );
    let offset = |j: usize| if j < ny { o_y } else { o_u };
    // n rows, then w ridge rows (zero unless needed).
    let mut phi = DMatrix::<f64>::zeros(n + w, w);
    let mut target = DVector::<f64>::zeros(n + w);
    for (i, r) in rows.enumerate() {
        for (j, &v) in reg.row(r).iter().enumerate() {
            phi[(i, j)] = v + offset(j);
        }
        target[i] = reg.target[r] + o_y;
    }
    let mut scale = vec![1.0; w];
    for (j, s) in scale.iter_mut().enumerate() {
        let rms = (phi.column(j).norm_squared() / n as f64).sqrt();
        if rms > 0.0 {
            *s = rms;
            phi.column_mut(j).scale_mut(1.0 / rms);
        }
    }
    let theta = qr_solve(
        &phi.rows(0, n).into_owned(),
        &target.rows(0, n).into_owned(),
    )
    .or_else(|| {
        let ridge = (1e-10 * n as f64).sqrt();
        for j in 0..w {
            phi[(n + j, j)] = ridge;
        }
        qr_solve(&phi, &target)
    })
    .unwrap_or_else(|| vec![0.0; w]);
    let theta: Vec<f64> = theta.iter().zip(&scale).map(|(t, s)| t / s).collect();
    let c = theta
        .iter()
        .enumerate()
        .map(|(j, t)| t * offset(j))
        .sum::<f64>()
        - o_y;
    (theta, c)
}

/// `min ‖A x − b‖` by Householder QR and back substitution, for `A` with at
/// least as many rows as columns; `None` when `A` is rank deficient
/// (`|R_ii| ≤ max|R_jj| · max(rows, cols) · ε`) or the answer is not finite.
fn qr_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<Vec<f64>> {
    let (m, w) = a.shape();
    if m < w || w == 0 {
        return None;
    }
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    let r_max = (0..w).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let tol = r_max * m.max(w) as f64 * f64::EPSILON;
    if !r_max.is_finite() || (0..w).any(|i| r[(i, i)].abs() <= tol) {
        return None;
    }
    let mut x = vec![0.0; w];
    for i in (0..w).rev() {
        let mut v = qtb[i];
        for (j, xj) in x.iter().enumerate().skip(i + 1) {
            v -= r[(i, j)] * xj;
        }
        x[i] = v / r[(i, i)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// `(f(0), f'(0))` of an activation: the offset and slope of its linear region.
fn linear_region(act: Activation) -> (f64, f64) {
    match act {
        Activation::Tanh => (0.0, 1.0),
        Activation::Logistic => (0.5, 0.25),
        Activation::Linear => (0.0, 1.0),
    }
}

/// The least-squares start: the seeded [`initialise`] weights, then the
/// first one or two hidden neurons of every layer (the "linear path")
/// rewired to carry the least-squares map `v = θᵀx + c` of the `rows`
/// ([`least_squares_map`]) in the near-linear region of their activation.
///
/// Both tanh and the logistic (`σ(z) − 1/2 = tanh(z/2)/2`) are odd about
/// their centre, so with `g(z) = (f(z) − f(0)) / f'(0)`
///
/// ```text
/// g(kεv) / (kε) = v (1 − κ k² ε² v² + O(ε⁴))            (κ = 1/3 tanh, 1/12 logistic)
/// r = (4/3) g(εv)/ε − (1/3) g(2εv)/(2ε) = v + O(ε⁴ v⁵)   (the cubic terms cancel)
/// ```
///
/// Layer 1: path neuron `j` (scale `k_j` = 1, 2) has `z = k_j ε (θᵀx + c)`.
/// Layer l > 1: `z = k_j ε r_{l−1}`, where `r_{l−1}` is the readout above of
/// the path neurons below. Output: `ŷ_n = r_{L−1}`. With one neuron in a
/// layer the path is that neuron alone, `r = g(εv)/ε = v (1 + O(ε²))`.
/// `ε = δ / max|v|` over the rows ([`ls_start_delta`]), or 1 when every
/// hidden layer is linear (then the start is exact).
///
/// Every other neuron keeps its random input weights but gets zero weight
/// into the next layer's path neurons and into the output, so the start
/// predicts what the least-squares ARX predicts; training adds what the
/// other neurons can, and Levenberg–Marquardt never raises the training SSE
/// doing so.
fn initialise_least_squares(
    net: &Net,
    reg: &Regressors,
    ny: usize,
    rows: Range<usize>,
    trainer: TrainerKind,
    seed: u64,
) -> Vec<f64> {
    let mut p = initialise(net, seed);
    let (theta, c) = least_squares_map(reg, ny, rows.clone());
    let acts = net.activations();
    let eps = if acts.iter().all(|&a| a == Activation::Linear) {
        1.0
    } else {
        let v_max = rows
            .map(|r| {
                let v: f64 = theta.iter().zip(reg.row(r)).map(|(t, x)| t * x).sum();
                (v + c).abs()
            })
            .fold(0.0_f64, f64::max);
        ls_start_delta(trainer) / v_max.max(1e-12)
    };
    let sizes = net.sizes();
    let n_layers = sizes.len() - 1;
    // Readout of the path below: r = Σ_j coef[j] a_j + offset (the output of
    // layer 0 is the input itself, read through θ and c).
    let mut coef: Vec<f64> = theta;
    let mut offset = c;
    let mut o = 0;
    for l in 0..n_layers {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        let (w, rest) = p[o..].split_at_mut(n_in * n_out);
        let b = &mut rest[..n_out];
        let readout = |row: &mut [f64], gain: f64| {
            row.fill(0.0);
            for (wj, cj) in row.iter_mut().zip(&coef) {
                *wj = gain * cj;
            }
            gain * offset
        };
        if l + 1 == n_layers {
            b[0] = readout(&mut w[..n_in], 1.0);
        } else {
            let path: &[(f64, f64)] = if n_out >= 2 {
                &[(1.0, 4.0 / 3.0), (2.0, -1.0 / 3.0)]
            } else {
                &[(1.0, 1.0)]
            };
            for (j, &(k, _)) in path.iter().enumerate() {
                b[j] = readout(&mut w[j * n_in..(j + 1) * n_in], k * eps);
            }
            // The next layer reads r = Σ_j m_j g(k_j ε r)/(k_j ε).
            let (f0, slope) = linear_region(acts[l]);
            coef = vec![0.0; n_out];
            offset = 0.0;
            for (j, &(k, m)) in path.iter().enumerate() {
                let cj = m / (slope * k * eps);
                coef[j] = cj;
                offset -= cj * f0;
            }
        }
        o += n_in * n_out + n_out;
    }
    p
}

impl MlpTrainer {
    /// Validates the settings and data, builds the normalised regressors of
    /// `estimation` (normalisation fitted there), and initialises the network.
    pub fn new(
        u: &[f64],
        y: &[f64],
        cfg: &MlpConfig,
        estimation: Range<usize>,
    ) -> Result<MlpTrainer, NnError> {
        cfg.validate()?;
        let lags = cfg.lags;
        let net = Net::new(lags.ny + lags.nu, &cfg.hidden, &cfg.activations)?;
        let np = net.n_params();
        let reg = build_regressors(u, y, lags, estimation, 1)?;
        let rows = reg.rows();
        let n_val = (rows as f64 * cfg.val_fraction).floor() as usize;
        let n_train = rows - n_val;
        if n_train < np.max(2) || (cfg.val_fraction > 0.0 && n_val == 0) {
            return Err(NnError::TooFewSamples {
                needed: ((np.max(2) as f64) / (1.0 - cfg.val_fraction)).ceil() as usize + 1,
                got: rows,
            });
        }
        let params = match cfg.init {
            InitKind::Random => initialise(&net, cfg.seed),
            // Every estimation row: the start is the `ls` model of the same data.
            InitKind::LeastSquares => {
                initialise_least_squares(&net, &reg, lags.ny, 0..rows, cfg.trainer, cfg.seed)
            }
        };
        let mut buf = net.buffers();
        let sse = sse_of(&net, &reg, 0..n_train, &params, &mut buf);
        let val_sse = sse_of(&net, &reg, n_train..rows, &params, &mut buf);
        let (s1, s2) = match cfg.trainer {
            TrainerKind::LevenbergMarquardt => (Vec::new(), Vec::new()),
            TrainerKind::Rprop => (vec![7.0 * cfg.learning_rate; np], vec![0.0; np]),
            TrainerKind::Adam => (vec![0.0; np], vec![0.0; np]),
        };
        let lm = cfg.trainer == TrainerKind::LevenbergMarquardt;
        Ok(MlpTrainer {
            cfg: cfg.clone(),
            buf,
            reg,
            n_train,
            trial: params.clone(),
            best: params.clone(),
            params,
            best_score: f64::INFINITY,
            best_epoch: 0,
            free_run_sse: 0.0,
            free_run: vec![0.0; n_train.max(n_val)],
            x_row: vec![0.0; lags.ny + lags.nu],
            fails: 0,
            row: vec![0.0; np],
            jtj: if lm { vec![0.0; np * np] } else { Vec::new() },
            grad: vec![0.0; np],
            a: if lm {
                DMatrix::zeros(np, np)
            } else {
                DMatrix::zeros(0, 0)
            },
            rhs: if lm {
                DVector::zeros(np)
            } else {
                DVector::zeros(0)
            },
            mu: cfg.mu,
            epoch: 0,
            sse,
            val_sse,
            history: Vec::new(),
            stopped: None,
            s1,
            s2,
            net,
        }
        .scored())
    }

    /// Scores the initial weights (epoch 0) as the first best.
    fn scored(mut self) -> MlpTrainer {
        self.best_score = self.score();
        self
    }

    /// The selection rows: the validation rows, or the training rows without them.
    fn selection_rows(&self) -> Range<usize> {
        let rows = self.reg.rows();
        if self.n_train < rows {
            self.n_train..rows
        } else {
            0..self.n_train
        }
    }

    /// Updates the free-run SSE of the current weights and returns the
    /// selection score (lower is better; never NaN).
    fn score(&mut self) -> f64 {
        let rows = self.selection_rows();
        self.free_run_sse = free_run_sse_of(
            &self.net,
            &self.reg,
            self.cfg.lags.ny,
            rows.clone(),
            &self.params,
            &mut self.buf,
            &mut self.x_row,
            &mut self.free_run,
        );
        let s = match self.cfg.selection {
            Selection::FreeRun => self.free_run_sse,
            Selection::OneStep if self.n_train < self.reg.rows() => self.val_sse,
            Selection::OneStep => self.sse,
        };
        if s.is_nan() { f64::INFINITY } else { s }
    }

    /// One pass over the training rows: SSE, `Jᵀr` into `grad`, and (if
    /// `with_jtj`) the upper triangle of `JᵀJ`. Allocation-free.
    fn accumulate(&mut self, with_jtj: bool) -> f64 {
        let np = self.net.n_params();
        self.grad.fill(0.0);
        if with_jtj {
            self.jtj.fill(0.0);
        }
        let mut sse = 0.0;
        for r in 0..self.n_train {
            let yhat =
                self.net
                    .jacobian_row(&self.params, self.reg.row(r), &mut self.buf, &mut self.row);
            let e = yhat - self.reg.target[r];
            sse += e * e;
            for (g, j) in self.grad.iter_mut().zip(&self.row) {
                *g += j * e;
            }
            if with_jtj {
                for i in 0..np {
                    let ri = self.row[i];
                    if ri == 0.0 {
                        continue;
                    }
                    let dst = &mut self.jtj[i * np + i..(i + 1) * np];
                    for (d, rj) in dst.iter_mut().zip(&self.row[i..]) {
                        *d += ri * rj;
                    }
                }
            }
        }
        sse
    }

    /// LM: tries `(JᵀJ + μI) Δp = -Jᵀr` with growing μ until the SSE falls.
    /// Returns the stop reason if μ ran past `mu_max`.
    fn lm_epoch(&mut self) -> Option<StopReason> {
        let np = self.net.n_params();
        loop {
            for i in 0..np {
                for j in i..np {
                    let v = self.jtj[i * np + j];
                    self.a[(i, j)] = v;
                    self.a[(j, i)] = v;
                }
                self.a[(i, i)] += self.mu;
                self.rhs[i] = -self.grad[i];
            }
            let m = std::mem::replace(&mut self.a, DMatrix::zeros(0, 0));
            let solved = match Cholesky::new(m) {
                Some(ch) => {
                    ch.solve_mut(&mut self.rhs);
                    self.a = ch.unpack();
                    true
                }
                None => {
                    // Rare (μ tiny against a rank-deficient JᵀJ): rebuild the buffer.
                    self.a = DMatrix::zeros(np, np);
                    false
                }
            };
            if solved {
                for ((t, p), d) in self.trial.iter_mut().zip(&self.params).zip(self.rhs.iter()) {
                    *t = p + d;
                }
                let trial_sse = sse_of(
                    &self.net,
                    &self.reg,
                    0..self.n_train,
                    &self.trial,
                    &mut self.buf,
                );
                if trial_sse < self.sse {
                    std::mem::swap(&mut self.params, &mut self.trial);
                    self.sse = trial_sse;
                    self.mu = (self.mu * self.cfg.mu_dec).max(1e-20);
                    return None;
                }
            }
            self.mu *= self.cfg.mu_inc;
            if self.mu > self.cfg.mu_max {
                return Some(StopReason::MuMax);
            }
        }
    }

    /// iRprop−: sign-based per-weight steps; a sign change shrinks the step
    /// and skips that weight's update for this epoch.
    fn rprop_epoch(&mut self) {
        const INC: f64 = 1.2;
        const DEC: f64 = 0.5;
        const D_MAX: f64 = 50.0;
        const D_MIN: f64 = 1e-9;
        for k in 0..self.params.len() {
            let g = self.grad[k];
            let prod = g * self.s2[k];
            let mut gk = g;
            if prod > 0.0 {
                self.s1[k] = (self.s1[k] * INC).min(D_MAX);
            } else if prod < 0.0 {
                self.s1[k] = (self.s1[k] * DEC).max(D_MIN);
                gk = 0.0;
            }
            if gk != 0.0 {
                self.params[k] -= gk.signum() * self.s1[k];
            }
            self.s2[k] = gk;
        }
    }

    /// Adam, full batch, bias-corrected moments (β₁ = 0.9, β₂ = 0.999).
    fn adam_epoch(&mut self) {
        const B1: f64 = 0.9;
        const B2: f64 = 0.999;
        const EPS: f64 = 1e-8;
        let t = self.epoch as i32;
        let c1 = 1.0 - B1.powi(t);
        let c2 = 1.0 - B2.powi(t);
        let lr = self.cfg.learning_rate;
        for k in 0..self.params.len() {
            let g = 2.0 * self.grad[k];
            self.s1[k] = B1 * self.s1[k] + (1.0 - B1) * g;
            self.s2[k] = B2 * self.s2[k] + (1.0 - B2) * g * g;
            let mh = self.s1[k] / c1;
            let vh = self.s2[k] / c2;
            self.params[k] -= lr * mh / (vh.sqrt() + EPS);
        }
    }

    /// Runs ONE epoch and reports it. After a stop, further calls do no work
    /// and repeat the last state with the same stop reason.
    pub fn step(&mut self) -> EpochReport {
        if let Some(stop) = self.stopped {
            return self.report(0.0, Some(stop));
        }
        self.epoch += 1;
        let lm = self.cfg.trainer == TrainerKind::LevenbergMarquardt;
        self.sse = self.accumulate(lm);
        let grad_norm = 2.0 * self.grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        let mut stop = None;
        if grad_norm < self.cfg.min_grad {
            stop = Some(StopReason::MinGradient);
        } else {
            match self.cfg.trainer {
                TrainerKind::LevenbergMarquardt => stop = self.lm_epoch(),
                TrainerKind::Rprop => self.rprop_epoch(),
                TrainerKind::Adam => self.adam_epoch(),
            }
            if !lm {
                self.sse = sse_of(
                    &self.net,
                    &self.reg,
                    0..self.n_train,
                    &self.params,
                    &mut self.buf,
                );
            }
        }
        let rows = self.reg.rows();
        let has_val = self.n_train < rows;
        self.val_sse = sse_of(
            &self.net,
            &self.reg,
            self.n_train..rows,
            &self.params,
            &mut self.buf,
        );
        let score = self.score();
        if score < self.best_score {
            self.best_score = score;
            self.best.copy_from_slice(&self.params);
            self.best_epoch = self.epoch;
            self.fails = 0;
        } else {
            self.fails += 1;
        }
        self.history.push(self.sse);
        if stop.is_none() {
            if self.sse <= self.cfg.goal {
                stop = Some(StopReason::Goal);
            } else if has_val && self.cfg.max_fail > 0 && self.fails >= self.cfg.max_fail {
                stop = Some(StopReason::ValidationFailures);
            } else if self.epoch >= self.cfg.epochs {
                stop = Some(StopReason::Epochs);
            }
        }
        self.stopped = stop;
        self.report(grad_norm, stop)
    }

    fn report(&self, grad_norm: f64, stop: Option<StopReason>) -> EpochReport {
        EpochReport {
            epoch: self.epoch,
            sse: self.sse,
            val_sse: self.val_sse,
            free_run_sse: self.free_run_sse,
            mu: if self.cfg.trainer == TrainerKind::LevenbergMarquardt {
                self.mu
            } else {
                0.0
            },
            grad_norm,
            stop,
        }
    }

    /// Steps until a stopping rule fires; returns every epoch's report.
    pub fn run(&mut self) -> Vec<EpochReport> {
        let mut out = Vec::new();
        loop {
            let r = self.step();
            out.push(r);
            if r.stop.is_some() {
                return out;
            }
        }
    }

    /// The model with the best weights so far (the lowest selection score
    /// of [`MlpConfig::selection`], the initial weights included), in raw units.
    pub fn model(&self) -> MlpModel {
        let hidden: Vec<String> = self.cfg.hidden.iter().map(|h| h.to_string()).collect();
        let acts: Vec<&str> = self.cfg.activations.iter().map(|a| a.name()).collect();
        let source = format!(
            "mlp {} ({}), trainer {}, init {}, {} epochs, kept epoch {} ({} selection), seed {}",
            hidden.join(","),
            acts.join(","),
            self.cfg.trainer,
            self.cfg.init,
            self.epoch,
            self.best_epoch,
            self.cfg.selection,
            self.cfg.seed
        );
        MlpModel::from_flat(&self.net, &self.best, self.cfg.lags, self.reg.norm, source)
    }

    /// The epoch whose weights [`MlpTrainer::model`] returns (0: the initial ones).
    pub fn best_epoch(&self) -> usize {
        self.best_epoch
    }

    /// Training SSE (normalised units) after each epoch so far.
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Epochs run so far.
    pub fn epoch(&self) -> usize {
        self.epoch
    }

    /// The stop reason, once training has stopped.
    pub fn stopped(&self) -> Option<StopReason> {
        self.stopped
    }

    /// Current (not necessarily best) flat parameters.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The configuration.
    pub fn config(&self) -> &MlpConfig {
        &self.cfg
    }

    /// Training and validation row counts.
    pub fn rows(&self) -> (usize, usize) {
        (self.n_train, self.reg.rows() - self.n_train)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut y = vec![0.0; n];
        for t in 1..n {
            y[t] = 0.5 * y[t - 1] + u[t - 1] - 0.3 * u[t - 1] * u[t - 1];
        }
        (u, y)
    }

    #[test]
    fn every_trainer_lowers_the_sse() {
        let (u, y) = data(400, 3);
        for kind in [
            TrainerKind::LevenbergMarquardt,
            TrainerKind::Rprop,
            TrainerKind::Adam,
        ] {
            for init in [InitKind::Random, InitKind::LeastSquares] {
                let cfg = MlpConfig {
                    lags: Lags {
                        ny: 1,
                        nu: 1,
                        delay: 1,
                    },
                    trainer: kind,
                    epochs: 60,
                    max_fail: 0,
                    init,
                    ..MlpConfig::default()
                };
                let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..400).unwrap();
                let first = tr.sse;
                let reps = tr.run();
                let last = reps.last().unwrap();
                // The least-squares start already holds the linear part.
                let factor = if init == InitKind::Random { 0.1 } else { 1.0 };
                assert!(
                    last.sse < factor * first,
                    "{kind}, init {init}: {first} -> {}",
                    last.sse
                );
            }
        }
    }

    /// Before any training, the least-squares start predicts what the
    /// least-squares ARX of the estimation rows predicts, for every shape.
    #[test]
    fn least_squares_start_reproduces_least_squares() {
        use crate::engine::ident::arx::fit_least_squares;
        use crate::engine::model::Predictor;
        use crate::engine::validation::one_step_ahead;
        let (u, y) = data(500, 4);
        let lags = Lags {
            ny: 2,
            nu: 3,
            delay: 1,
        };
        let ls = fit_least_squares(&u, &y, lags, 0..400).unwrap();
        let want = one_step_ahead(&ls, &u, &y);
        let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // (hidden, activations, relative tolerance).
        let tanh = Activation::Tanh;
        let logistic = Activation::Logistic;
        let cases: [(&[usize], &[Activation], f64); 6] = [
            (&[5], &[tanh], 1e-12),
            (&[4, 3], &[tanh, tanh], 1e-12),
            (&[3, 3, 2], &[tanh, logistic, tanh], 1e-9),
            (&[5], &[logistic], 1e-9),
            // One neuron: no pair, so the cubic term stays: δ²/3 ≈ 3e-9.
            (&[1], &[tanh], 1e-8),
            (&[2], &[Activation::Linear], 1e-12),
        ];
        for (hidden, acts, tol) in cases {
            let cfg = MlpConfig {
                lags,
                hidden: hidden.to_vec(),
                activations: acts.to_vec(),
                ..MlpConfig::default()
            };
            assert_eq!(cfg.init, InitKind::LeastSquares);
            let tr = MlpTrainer::new(&u, &y, &cfg, 0..400).unwrap();
            let m = tr.model();
            let got = one_step_ahead(&m, &u, &y);
            // Every row, the test part included (the map is the same).
            let worst = (lags.start()..y.len())
                .map(|t| (got[t] - want[t]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= tol * scale,
                "{hidden:?} {acts:?}: |mlp - ls| {worst:e} > {:e}",
                tol * scale
            );
            assert_eq!(m.lags(), lags);
        }
    }

    #[test]
    fn init_and_selection_parse() {
        for k in [InitKind::LeastSquares, InitKind::Random] {
            assert_eq!(k.name().parse::<InitKind>().unwrap(), k);
        }
        for s in [Selection::OneStep, Selection::FreeRun] {
            assert_eq!(s.name().parse::<Selection>().unwrap(), s);
        }
        assert_eq!(
            "zero".parse::<InitKind>().unwrap_err(),
            "initial weights 'zero' are unknown: use ls or random"
        );
        // Settings without the new fields (older JSON) get the defaults.
        let cfg: MlpConfig = serde_json::from_str(r#"{"epochs": 5}"#).unwrap();
        assert_eq!(cfg.init, InitKind::LeastSquares);
        assert_eq!(cfg.selection, Selection::OneStep);
    }

    #[test]
    fn refuses_bad_settings() {
        let (u, y) = data(100, 1);
        let cfg = MlpConfig {
            mu_dec: 1.5,
            ..MlpConfig::default()
        };
        assert!(matches!(
            MlpTrainer::new(&u, &y, &cfg, 0..100),
            Err(NnError::OutOfRange {
                field: "mu_dec",
                ..
            })
        ));
        let cfg = MlpConfig {
            hidden: vec![50],
            ..MlpConfig::default()
        };
        assert!(matches!(
            MlpTrainer::new(&u, &y, &cfg, 0..100),
            Err(NnError::TooFewSamples { .. })
        ));
    }
}
