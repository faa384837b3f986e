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
//! weights of the best validation SSE, and stops after `max_fail`
//! consecutive epochs without a new best.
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
    /// `max_fail` consecutive epochs without a better validation SSE.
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
        let params = initialise(&net, cfg.seed);
        let mut buf = net.buffers();
        let sse = sse_of(&net, &reg, 0..n_train, &params, &mut buf);
        let val_sse = sse_of(&net, &reg, n_train..rows, &params, &mut buf);
        let best_score = if n_val > 0 { val_sse } else { sse };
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
            best_score,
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
        })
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
        let score = if has_val { self.val_sse } else { self.sse };
        if score < self.best_score {
            self.best_score = score;
            self.best.copy_from_slice(&self.params);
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

    /// The model with the best weights so far (best validation SSE, or best
    /// training SSE without validation rows), in raw units.
    pub fn model(&self) -> MlpModel {
        let hidden: Vec<String> = self.cfg.hidden.iter().map(|h| h.to_string()).collect();
        let acts: Vec<&str> = self.cfg.activations.iter().map(|a| a.name()).collect();
        let source = format!(
            "mlp {} ({}), trainer {}, {} epochs, seed {}",
            hidden.join(","),
            acts.join(","),
            self.cfg.trainer,
            self.epoch,
            self.cfg.seed
        );
        MlpModel::from_flat(&self.net, &self.best, self.cfg.lags, self.reg.norm, source)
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
            let cfg = MlpConfig {
                lags: Lags {
                    ny: 1,
                    nu: 1,
                    delay: 1,
                },
                trainer: kind,
                epochs: 60,
                max_fail: 0,
                ..MlpConfig::default()
            };
            let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..400).unwrap();
            let first = tr.sse;
            let reps = tr.run();
            let last = reps.last().unwrap();
            assert!(last.sse < 0.1 * first, "{kind}: {first} -> {}", last.sse);
        }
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
