//! [`MlpTrainer`]: one start of the NARX MLP trained one epoch per
//! [`MlpTrainer::step`], first on the one-step-ahead error, then (after
//! [`MlpTrainer::begin_free_run`]) on the free-run error. The module docs of
//! `train` give the criteria and the Levenberg–Marquardt step.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};

use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::mlp::{MlpModel, Net, NetBuffers};
use crate::engine::ident::narx::{Regressors, build_regressors};
use crate::engine::ident::train::config::{
    EpochReport, InitKind, MlpConfig, Selection, StopReason, TrainerKind, Training,
};
use crate::engine::ident::train::gram::Gram;
use crate::engine::ident::train::init::{
    EXACT_DELTA, arx_map, initialise, initialise_least_squares, initialise_linear,
    least_squares_map, linear_path_mask, ls_start_delta,
};

/// How one start's first weights are made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct StartSpec {
    /// Least-squares start or seeded Nguyen–Widrow.
    pub init: InitKind,
    /// Seed of the random weights.
    pub seed: u64,
    /// Least-squares start only: carry it exactly ([`EXACT_DELTA`], no
    /// constant) instead of in the trainable region.
    pub exact: bool,
    /// Least-squares start only: fit it on every estimation row (the kept
    /// model when least squares wins) instead of the training rows.
    pub all_rows: bool,
    /// Least-squares start only: train the linear path alone
    /// ([`linear_path_mask`]), a linear output-error fine-tuning.
    pub linear_only: bool,
    /// Least-squares start only: the linear path carries the ARX given to
    /// [`MlpTrainer::with_start`] (an output-error fit) instead.
    pub output_error: bool,
}

impl StartSpec {
    /// A start from `init` with `seed`, every weight trained on the
    /// training rows.
    pub fn new(init: InitKind, seed: u64) -> StartSpec {
        StartSpec {
            init,
            seed,
            exact: false,
            all_rows: false,
            linear_only: false,
            output_error: false,
        }
    }

    /// The least-squares ARX of the training rows carried exactly.
    pub fn exact_ls(seed: u64) -> StartSpec {
        StartSpec {
            exact: true,
            ..StartSpec::new(InitKind::LeastSquares, seed)
        }
    }
}

/// An MLP being trained. Owns the normalised regressors and the network.
#[derive(Debug)]
pub struct MlpTrainer {
    pub(super) cfg: MlpConfig,
    pub(super) net: Net,
    pub(super) buf: NetBuffers,
    pub(super) reg: Regressors,
    pub(super) n_train: usize,
    pub(super) params: Vec<f64>,
    pub(super) trial: Vec<f64>,
    pub(super) best: Vec<f64>,
    pub(super) best_score: f64,
    /// Epoch of the kept weights (0: the initial ones).
    pub(super) best_epoch: usize,
    pub(super) free_run_sse: f64,
    /// Free-run predictions of every estimation row (normalised), reused.
    pub(super) free_run: Vec<f64>,
    /// One regressor row, reused by the free run.
    pub(super) x_row: Vec<f64>,
    pub(super) fails: usize,
    pub(super) row: Vec<f64>,
    /// Parameters kept at their start (empty: none).
    pub(super) frozen: Vec<bool>,
    /// `∂ŷ/∂x` of one row (free-run phase).
    pub(super) dx: Vec<f64>,
    /// Free-run phase: the last `ny` total derivatives `dŷ/dp`, a ring.
    pub(super) sens: Vec<f64>,
    /// LM: `1/√diag(JᵀJ)` of the epoch.
    pub(super) scale: Vec<f64>,
    /// The upper triangle of JᵀJ (p × p; LM only).
    pub(super) gram: Gram,
    /// Jᵀr.
    pub(super) grad: Vec<f64>,
    /// The damped system, reused (its storage comes back from `unpack`).
    pub(super) a: DMatrix<f64>,
    pub(super) rhs: DVector<f64>,
    pub(super) mu: f64,
    pub(super) epoch: usize,
    /// The epoch at which the current phase ends.
    pub(super) epoch_limit: usize,
    /// Epochs of the one-step phase (the free-run phase follows them).
    pub(super) one_step_epochs: usize,
    pub(super) phase: Training,
    pub(super) selection: Selection,
    pub(super) start: usize,
    pub(super) sse: f64,
    pub(super) val_sse: f64,
    pub(super) history: Vec<f64>,
    pub(super) stopped: Option<StopReason>,
    // Optimiser state of RPROP (step sizes, previous gradient) and Adam (moments).
    pub(super) s1: Vec<f64>,
    pub(super) s2: Vec<f64>,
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

/// Free run over the rows `0..end`: from the second row on, the past
/// outputs in the regressor are the network's own predictions (`yhat`, one
/// per row), the ones before the first row the measured values; with
/// `restart`, the run starts afresh at `split` (measured outputs before
/// it). Returns the SSE of the rows `0..split` and of `split..end`; a free
/// run that overflows scores `+∞`.
#[allow(clippy::too_many_arguments)]
fn free_run_sse_of(
    net: &Net,
    reg: &Regressors,
    ny: usize,
    (split, restart): (usize, bool),
    end: usize,
    p: &[f64],
    buf: &mut NetBuffers,
    x: &mut [f64],
    yhat: &mut [f64],
) -> (f64, f64) {
    let (mut before, mut after) = (0.0, 0.0);
    for k in 0..end {
        x.copy_from_slice(reg.row(k));
        let from = if restart && k >= split { split } else { 0 };
        // x[j] = y(t-1-j): row k-1-j's prediction once the run has one.
        for j in 0..ny.min(k - from) {
            x[j] = yhat[k - 1 - j];
        }
        let v = net.forward(p, x, buf);
        yhat[k] = v;
        let e = v - reg.target[k];
        if k < split {
            before += e * e;
        } else {
            after += e * e;
        }
    }
    let fin = |s: f64| if s.is_finite() { s } else { f64::INFINITY };
    (fin(before), fin(after))
}

/// One-step SSE of the linear map `θᵀx + c` on `rows`.
fn linear_sse(reg: &Regressors, theta: &[f64], c: f64, rows: Range<usize>) -> f64 {
    rows.map(|r| {
        let v: f64 = theta.iter().zip(reg.row(r)).map(|(t, x)| t * x).sum();
        (v + c - reg.target[r]).powi(2)
    })
    .sum()
}

impl MlpTrainer {
    /// Validates the settings and data, builds the normalised regressors of
    /// `estimation` (normalisation fitted there), and initialises the
    /// network as `cfg.init` says with `cfg.seed`; training is one-step
    /// until [`MlpTrainer::begin_free_run`].
    pub fn new(
        u: &[f64],
        y: &[f64],
        cfg: &MlpConfig,
        estimation: Range<usize>,
    ) -> Result<MlpTrainer, IdentError> {
        let spec = StartSpec::new(cfg.init, cfg.seed);
        Self::with_start(u, y, cfg, estimation, spec, 0, None)
    }

    /// As [`MlpTrainer::new`], with the first weights of `spec`; `start`
    /// numbers the start in the reports. With `spec.output_error`, `arx`
    /// (an output-error fit of the same lags) is what the linear path
    /// carries exactly, instead of least squares.
    pub(super) fn with_start(
        u: &[f64],
        y: &[f64],
        cfg: &MlpConfig,
        estimation: Range<usize>,
        spec: StartSpec,
        start: usize,
        arx: Option<&ArxModel>,
    ) -> Result<MlpTrainer, IdentError> {
        cfg.validate()?;
        let lags = cfg.lags;
        let net = Net::new(lags.ny + lags.nu, &cfg.hidden, &cfg.activations)?;
        let np = net.n_params();
        let first = estimation.start.max(lags.start());
        let reg = build_regressors(u, y, lags, estimation, 1)?;
        let rows = reg.rows();
        let n_val = (rows as f64 * cfg.val_fraction).floor() as usize;
        let n_train = rows - n_val;
        if n_train < np.max(2) || (cfg.val_fraction > 0.0 && n_val == 0) {
            return Err(IdentError::TooFewSamples {
                rows,
                needed: ((np.max(2) as f64) / (1.0 - cfg.val_fraction)).ceil() as usize + 1,
                first,
            });
        }
        let params = match spec.init {
            InitKind::Random => initialise(&net, spec.seed),
            InitKind::LeastSquares
                if let Some(m) = arx.filter(|m| spec.output_error && m.lags == lags) =>
            {
                let (theta, c) = arx_map(&reg, m);
                initialise_linear(&net, &reg, 0..n_train, theta, c, EXACT_DELTA, spec.seed)
            }
            InitKind::LeastSquares => {
                // Fitted on the training rows only: the validation rows that
                // judge the training must not have shaped its start.
                let fit_rows = if spec.all_rows { 0..rows } else { 0..n_train };
                let (delta, constant) = if spec.exact {
                    (EXACT_DELTA, false)
                } else {
                    // A constant term where the validation rows say the data
                    // need one (a raw-unit offset least squares cannot carry).
                    let val = if n_val > 0 { n_train..rows } else { 0..n_train };
                    let (t0, c0) = least_squares_map(&reg, lags.ny, fit_rows.clone(), false);
                    let (t1, c1) = least_squares_map(&reg, lags.ny, fit_rows.clone(), true);
                    let with = linear_sse(&reg, &t1, c1, val.clone());
                    let without = linear_sse(&reg, &t0, c0, val);
                    (ls_start_delta(cfg.trainer), with < without)
                };
                initialise_least_squares(&net, &reg, lags.ny, fit_rows, delta, constant, spec.seed)
            }
        };
        let mut buf = net.buffers();
        let sse = sse_of(&net, &reg, 0..n_train, &params, &mut buf);
        let val_sse = sse_of(&net, &reg, n_train..rows, &params, &mut buf);
        let lm = cfg.trainer == TrainerKind::LevenbergMarquardt;
        // LM's buffers are empty for the other trainers.
        let n_lm = if lm { np } else { 0 };
        let mut t = MlpTrainer {
            cfg: cfg.clone(),
            buf,
            n_train,
            trial: params.clone(),
            best: params.clone(),
            params,
            best_score: f64::INFINITY,
            best_epoch: 0,
            free_run_sse: 0.0,
            free_run: vec![0.0; rows],
            x_row: vec![0.0; lags.ny + lags.nu],
            fails: 0,
            row: vec![0.0; np],
            frozen: if spec.linear_only && spec.init == InitKind::LeastSquares {
                linear_path_mask(&net).iter().map(|on| !on).collect()
            } else {
                Vec::new()
            },
            gram: Gram::new(n_lm),
            dx: vec![0.0; lags.ny + lags.nu],
            sens: vec![0.0; lags.ny * np],
            scale: vec![1.0; np],
            grad: vec![0.0; np],
            a: DMatrix::zeros(n_lm, n_lm),
            rhs: DVector::zeros(n_lm),
            mu: cfg.mu,
            epoch: 0,
            epoch_limit: cfg.epochs,
            one_step_epochs: 0,
            phase: Training::OneStep,
            selection: cfg.selection,
            start,
            sse,
            val_sse,
            history: Vec::new(),
            stopped: None,
            s1: Vec::new(),
            s2: Vec::new(),
            reg,
            net,
        };
        t.reset_optimiser();
        t.best_score = t.score();
        Ok(t)
    }

    fn reset_optimiser(&mut self) {
        let np = self.net.n_params();
        (self.s1, self.s2) = match self.cfg.trainer {
            TrainerKind::LevenbergMarquardt => (Vec::new(), Vec::new()),
            TrainerKind::Rprop => (vec![7.0 * self.cfg.learning_rate; np], vec![0.0; np]),
            TrainerKind::Adam => (vec![0.0; np], vec![0.0; np]),
        };
        self.mu = self.cfg.mu;
    }

    /// Uses `selection` from now on to keep the best weights and to stop
    /// early; the current best weights are re-scored by it.
    pub(super) fn set_selection(&mut self, selection: Selection) {
        self.selection = selection;
        let keep = std::mem::take(&mut self.params);
        self.params = self.best.clone();
        self.best_score = self.score();
        self.params = keep;
    }

    /// Ends the one-step phase and starts the free-run phase from the best
    /// weights so far, for at most `epochs` more epochs, keeping the best
    /// by `selection` (the starting weights are its epoch 0). The stop of
    /// the one-step phase is cleared.
    pub fn begin_free_run(&mut self, selection: Selection, epochs: usize) {
        self.one_step_epochs = self.epoch;
        self.phase = Training::FreeRun;
        self.params.copy_from_slice(&self.best);
        self.selection = selection;
        self.stopped = if epochs == 0 {
            Some(StopReason::Epochs)
        } else {
            None
        };
        self.epoch_limit = self.epoch + epochs;
        self.fails = 0;
        self.reset_optimiser();
        self.sse = self.train_sse_of_params();
        self.val_sse = sse_of(
            &self.net,
            &self.reg,
            self.n_train..self.reg.rows(),
            &self.params,
            &mut self.buf,
        );
        self.best_score = self.score();
    }

    /// Updates the free-run SSE of the current weights and returns the
    /// selection score (lower is better; never NaN).
    fn score(&mut self) -> f64 {
        let rows = self.reg.rows();
        let has_val = self.n_train < rows;
        // The free-run phase and the choice between starts restart the
        // run at the first validation row (module docs of `train`, issue 29).
        let restart = self.phase == Training::FreeRun;
        let (train, val) = free_run_sse_of(
            &self.net,
            &self.reg,
            self.cfg.lags.ny,
            (self.n_train, restart),
            rows,
            &self.params,
            &mut self.buf,
            &mut self.x_row,
            &mut self.free_run,
        );
        self.free_run_sse = if has_val { val } else { train };
        let s = match self.selection {
            Selection::FreeRun => self.free_run_sse,
            Selection::OneStep if has_val => self.val_sse,
            Selection::OneStep => sse_of(
                &self.net,
                &self.reg,
                0..self.n_train,
                &self.params,
                &mut self.buf,
            ),
        };
        if s.is_nan() { f64::INFINITY } else { s }
    }

    /// The training criterion of the current phase for the parameters `p`.
    pub(super) fn train_sse(&mut self, trial: bool) -> f64 {
        let p = if trial { &self.trial } else { &self.params };
        match self.phase {
            Training::OneStep => sse_of(&self.net, &self.reg, 0..self.n_train, p, &mut self.buf),
            Training::FreeRun => {
                free_run_sse_of(
                    &self.net,
                    &self.reg,
                    self.cfg.lags.ny,
                    (self.n_train, false),
                    self.n_train,
                    p,
                    &mut self.buf,
                    &mut self.x_row,
                    &mut self.free_run,
                )
                .0
            }
        }
    }

    fn train_sse_of_params(&mut self) -> f64 {
        self.train_sse(false)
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
        if !grad_norm.is_finite() {
            // The free run of the current weights overflowed: nothing to descend.
            stop = Some(StopReason::MuMax);
        } else if grad_norm < self.cfg.min_grad {
            stop = Some(StopReason::MinGradient);
        } else {
            match self.cfg.trainer {
                TrainerKind::LevenbergMarquardt => stop = self.lm_epoch(),
                TrainerKind::Rprop => self.rprop_epoch(),
                TrainerKind::Adam => self.adam_epoch(),
            }
            if !lm {
                self.sse = self.train_sse_of_params();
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
            } else if has_val
                && self.phase == Training::OneStep
                && self.cfg.max_fail > 0
                && self.fails >= self.cfg.max_fail
            {
                // Only the one-step phase stops on patience. The free-run
                // validation error is not monotone along the descent (the
                // default end-acceleration fine-tuning had its best epoch
                // at 29, after more than 6 failures in a row), so the
                // free-run phase runs its budget and keeps its best epoch.
                stop = Some(StopReason::ValidationFailures);
            } else if self.epoch >= self.epoch_limit {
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
            phase: self.phase,
            start: self.start,
        }
    }

    /// Steps until a stopping rule fires; returns every epoch's report.
    pub fn run(&mut self) -> Vec<EpochReport> {
        EpochReport::until_stop(|| self.step())
    }

    /// The model with the best weights so far (the lowest selection score,
    /// the initial weights included), in raw units; `source` says where it
    /// came from.
    pub fn model_with_source(&self, source: String) -> MlpModel {
        MlpModel::from_flat(&self.net, &self.best, self.cfg.lags, self.reg.norm, source)
    }

    /// The model with the best weights so far, in raw units.
    pub fn model(&self) -> MlpModel {
        let source = format!(
            "mlp {}, trainer {}, init {}, {} epochs, kept epoch {} ({} selection), seed {}",
            self.cfg.layers_text(),
            self.cfg.trainer,
            self.cfg.init,
            self.epoch,
            self.best_epoch,
            self.selection,
            self.cfg.seed
        );
        self.model_with_source(source)
    }

    /// The epoch whose weights [`MlpTrainer::model`] returns (0: the initial ones).
    pub fn best_epoch(&self) -> usize {
        self.best_epoch
    }

    /// The selection score of the kept weights (lower is better).
    pub fn best_score(&self) -> f64 {
        self.best_score
    }

    /// The phase whose epoch produced the kept weights (the free-run
    /// phase's epoch 0 is the one-step phase's result).
    pub fn best_phase(&self) -> Training {
        if self.phase == Training::FreeRun && self.best_epoch > self.one_step_epochs {
            Training::FreeRun
        } else {
            Training::OneStep
        }
    }

    /// The phase being trained.
    pub fn phase(&self) -> Training {
        self.phase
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

    /// The training SSE of the current weights (normalised units; one-step
    /// or free-run as the phase is).
    pub fn sse(&self) -> f64 {
        self.sse
    }

    /// `(SSE, ∇SSE)` of the current phase at the current weights.
    #[cfg(test)]
    pub(super) fn free_run_gradient(&mut self) -> (f64, Vec<f64>) {
        let sse = self.accumulate(false);
        (sse, self.grad.iter().map(|g| 2.0 * g).collect())
    }

    /// The current phase's training SSE at the weights `p`.
    #[cfg(test)]
    pub(super) fn free_run_sse_at(&mut self, p: &[f64]) -> f64 {
        self.trial.copy_from_slice(p);
        self.train_sse(true)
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
