//! Settings of the NARX MLP and its training ([`MlpConfig`]), the choice
//! enums it is made of, and what an epoch reports ([`EpochReport`]).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::narx::Activation;
use crate::engine::ident::settings::{MLP_FIELDS, field};
use crate::engine::model::Lags;

choice! {
    /// Which optimiser [`MlpTrainer`] uses.
    #[derive(Default)]
    pub enum TrainerKind: "trainer" {
        /// Levenberg–Marquardt with adaptive μ (the default; best for small nets).
        #[default]
        LevenbergMarquardt = "lm" | "levenberg-marquardt" | "levenbergmarquardt" | "trainlm"
            => "Levenberg–Marquardt",
        /// iRprop− (resilient backpropagation, full batch).
        Rprop = "rprop" | "irprop" | "trainrp" => "iRprop−",
        /// Adam (full batch) with step `learning_rate`.
        Adam = "adam" => "Adam",
    }
}

choice! {
    /// How [`MlpTrainer`] sets the first weights.
    #[derive(Default)]
    pub enum InitKind: "initial weights" {
        /// "Least-squares start" (the default): the network begins as the
        /// least-squares ARX of the same lags, carried by hidden neuron 1 of each
        /// layer in the near-linear region of its activation; the other neurons
        /// start with seeded Nguyen–Widrow input weights and zero output weights,
        /// free to learn what the linear model misses.
        #[default]
        LeastSquares = "ls" | "least-squares" | "leastsquares" => "Least-squares start",
        /// Seeded Nguyen–Widrow weights for every neuron (MATLAB's `initnw`).
        Random = "random" | "nguyen-widrow" | "initnw" => "Random (Nguyen–Widrow)",
    }
}

choice! {
    /// Which validation error chooses the kept weights: within the free-run
    /// phase (best epoch, early stopping) and between the starts (the winner,
    /// the least-squares ARX of the training rows among them). The validation
    /// rows are the last `val_fraction` of the estimation part (the training
    /// rows when there are none); the test part is never seen.
    #[derive(Default)]
    pub enum Selection: "selection" {
        /// The free-run (model predicted output) SSE of the validation rows
        /// (the default): in the free-run phase and between the starts, a
        /// run started afresh at the first validation row from the measured
        /// outputs before it (a state the training run did not shape);
        /// in the one-step phase, the network fed its own past outputs from
        /// the first estimation row on.
        #[default]
        FreeRun = "free-run" | "freerun" | "mpo" => "Free-run validation error",
        /// The one-step-ahead SSE of the validation rows.
        OneStep = "one-step" | "onestep" | "osa" => "One-step validation error",
    }
}

choice! {
    /// What the training minimises.
    #[derive(Default)]
    pub enum Training: "training" {
        /// One-step training, then fine-tuning on the free-run (output-error,
        /// parallel) SSE of the training rows, with the recurrent Jacobian
        /// (NNSYSID's `nnoe`; MATLAB's closed-loop `narxnet` retrained). The
        /// default.
        #[default]
        FreeRun = "free-run" | "freerun" | "output-error" | "oe" | "parallel"
            => "One-step, then free-run",
        /// One-step-ahead (series-parallel) training only: the regressor holds
        /// the measured past outputs (MATLAB's open-loop `narxnet`).
        OneStep = "one-step" | "onestep" | "series-parallel" => "One-step only",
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
    /// stopping and for choosing the winning start, 0..=0.5 (default 0.3,
    /// ~145 rows of the default data; 0: no validation rows).
    pub val_fraction: f64,
    /// Adam: step size in normalised units (default 0.01). RPROP: initial
    /// update size Δ₀ (× 7, i.e. 0.07 by default, as MATLAB's `trainrp`).
    pub learning_rate: f64,
    /// Seed of the weight initialisation (default 1).
    pub seed: u64,
    /// Initial weights of the first start (default
    /// [`InitKind::LeastSquares`]); the other starts are random.
    pub init: InitKind,
    /// The validation score that keeps the best weights of the free-run
    /// phase and picks the winning start (default [`Selection::FreeRun`]).
    pub selection: Selection,
    /// What training minimises (default [`Training::FreeRun`]: one-step,
    /// then free-run fine-tuning).
    pub training: Training,
    /// Number of starts, 1..=10 (default 3): the first as `init` says, the
    /// others seeded Nguyen–Widrow (seeds `seed + 1`, `seed + 2`, …). With
    /// `init` ls and free-run training, [`crate::engine::ident::MlpFit`]
    /// adds one: the least-squares ARX fine-tuned as a linear model.
    pub starts: usize,
    /// Maximum epochs of the free-run phase of each start, 0..=1_000_000
    /// (default 30).
    pub free_run_epochs: usize,
}

impl Default for MlpConfig {
    fn default() -> Self {
        MlpConfig {
            lags: Lags::new(4, 4, 1),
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
            val_fraction: 0.3,
            learning_rate: 0.01,
            seed: 1,
            init: InitKind::LeastSquares,
            selection: Selection::FreeRun,
            training: Training::FreeRun,
            starts: 3,
            free_run_epochs: 30,
        }
    }
}

impl MlpConfig {
    /// `"5,5 (tanh,tanh)"`: the hidden layers and their activations, as
    /// the models' `source` text names them.
    pub fn layers_text(&self) -> String {
        let hidden: Vec<String> = self.hidden.iter().map(|h| h.to_string()).collect();
        let acts: Vec<&str> = self.activations.iter().map(|a| a.key()).collect();
        format!("{} ({})", hidden.join(","), acts.join(","))
    }

    /// Epochs [`crate::engine::ident::MlpFit`] runs at most: per start the
    /// one-step budget `epochs` (not for the linear fine-tunings of least
    /// squares and of the output-error ARX) and the free-run budget
    /// `free_run_epochs`.
    pub fn epoch_budget(&self) -> usize {
        let free_run = self.training == Training::FreeRun;
        let free = if free_run { self.free_run_epochs } else { 0 };
        let linear = self.init == InitKind::LeastSquares && free_run;
        // The linear-path starts: least squares, and the output-error ARX
        // where there are output lags (`MlpFit::new`), free-run phase only.
        let linear_starts = if linear {
            1 + usize::from(self.lags.ny > 0)
        } else {
            0
        };
        self.starts * (self.epochs + free) + linear_starts * free
    }

    /// Checks every numeric setting against its range: the user's settings
    /// against their rows of [`MLP_FIELDS`] (the page's and the CLI's
    /// ranges), the internal ones (μ, goal, gradient) here.
    pub fn validate(&self) -> Result<(), IdentError> {
        for (key, v) in [
            ("epochs", self.epochs as f64),
            ("max-fail", self.max_fail as f64),
            ("learning-rate", self.learning_rate),
            ("starts", self.starts as f64),
            ("free-run-epochs", self.free_run_epochs as f64),
        ] {
            field(MLP_FIELDS, key)
                .check(v)
                .map_err(IdentError::Setting)?;
        }
        let range = |field, value, min, max| OutOfRange::new(field, "", value, min, max).check();
        range("goal", self.goal, 0.0, f64::MAX)?;
        range("min_grad", self.min_grad, 0.0, f64::MAX)?;
        range("mu", self.mu, 1e-20, 1e20)?;
        range("mu_inc", self.mu_inc, 1.0 + 1e-9, 1e6)?;
        range("mu_dec", self.mu_dec, 1e-9, 1.0 - 1e-9)?;
        range("mu_max", self.mu_max, self.mu, 1e300)?;
        range("val_fraction", self.val_fraction, 0.0, 0.5)?;
        Ok(())
    }
}

/// What one epoch did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// 1-based epoch number.
    pub epoch: usize,
    /// Training-row SSE (normalised units) after the epoch: one-step in the
    /// one-step phase, free-run in the free-run phase.
    pub sse: f64,
    /// Validation-row SSE (normalised units) after the epoch (0 without validation rows).
    pub val_sse: f64,
    /// Free-run SSE (normalised units) after the epoch over the validation
    /// rows (the training rows when there are none), of a free run started
    /// from the measured outputs before its first row: the first validation
    /// row in the free-run phase, the first estimation row in the one-step
    /// phase ([`Selection::FreeRun`]).
    #[serde(default)]
    pub free_run_sse: f64,
    /// LM: μ after the epoch (0 for the other trainers).
    pub mu: f64,
    /// `‖∇SSE‖` at the start of the epoch (normalised units).
    pub grad_norm: f64,
    /// Set on the last epoch.
    pub stop: Option<StopReason>,
    /// The criterion this epoch minimised (one-step or free-run phase).
    #[serde(default)]
    pub phase: Training,
    /// Which start (0-based; 0 is the `init` start) this epoch trained.
    #[serde(default)]
    pub start: usize,
}

impl EpochReport {
    /// The reports of `step` called until one says training stopped (that
    /// one the last).
    pub fn until_stop(mut step: impl FnMut() -> EpochReport) -> Vec<EpochReport> {
        let mut out = Vec::new();
        loop {
            let r = step();
            out.push(r);
            if r.stop.is_some() {
                return out;
            }
        }
    }
}

/// Which candidate [`crate::engine::ident::MlpFit`] kept, and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Winner {
    /// The winning start (0-based; 0 is the `init` start), or `None` when
    /// no trained start beat the least-squares ARX of the same lags and
    /// that is the kept model.
    pub start: Option<usize>,
    /// Initial weights of the winning start (`ls` for the kept least squares).
    pub init: InitKind,
    /// Seed of the winning start's random weights.
    pub seed: u64,
    /// The least-squares start fine-tuned on its linear path alone.
    #[serde(default)]
    pub linear_path: bool,
    /// The linear path started from the output-error ARX of the training
    /// rows ([`crate::engine::ga::output_error_fit`]) instead of least squares.
    #[serde(default)]
    pub output_error: bool,
    /// A linear-path winner replaced by the output-error ARX of the whole
    /// estimation part (the model class the validation chose, refitted).
    #[serde(default)]
    pub refit: bool,
    /// The phase whose epoch gave the kept weights; `None` for the kept
    /// least squares.
    pub training: Option<Training>,
    /// The selection the score is of.
    pub selection: Selection,
    /// Validation score of the kept model (normalised units).
    pub score: f64,
    /// Validation score of the least-squares ARX of the training rows.
    pub ls_score: f64,
}

impl Winner {
    /// One line for people, e.g. "start 2 (random, seed 3) after free-run
    /// training: validation free-run SSE 0.012 against 0.031 for least squares".
    pub fn describe(&self) -> String {
        match (self.start, self.training) {
            (Some(s), Some(t)) => {
                format!(
                    "start {} ({}) after {t} training: validation {} SSE {:.3e} against {:.3e} for least squares",
                    s + 1,
                    if self.output_error {
                        "output-error ARX, linear path".to_string()
                    } else if self.linear_path {
                        "least squares, linear path".to_string()
                    } else {
                        format!("{}, seed {}", self.init, self.seed)
                    },
                    self.selection,
                    self.score,
                    self.ls_score
                ) + if self.refit {
                    "; kept as the output-error ARX of the whole estimation part"
                } else {
                    ""
                }
            }
            _ => format!(
                "least-squares ARX kept: no trained start beat it (validation {} SSE {:.3e})",
                self.selection, self.ls_score
            ),
        }
    }
}
