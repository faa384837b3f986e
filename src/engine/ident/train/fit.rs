//! [`MlpFit`]: the default NARX MLP identification, one epoch per
//! [`MlpFit::step`]. With the least-squares start and free-run training,
//! the first candidate is the least-squares ARX of the training rows
//! fine-tuned on the free-run error as a linear model (its linear path
//! alone; on linear data the nonlinear neurons only overfit the training
//! run), then the same from the output-error ARX of the training rows
//! (`ident::arx::output_error_fit`: LM in the pole coding). Then every start (the `init` start, then seeded random ones) is
//! trained on the one-step error with early stopping on the
//! validation rows' one-step SSE, then fine-tuned on the free-run error
//! ([`Training::FreeRun`]); the winner is the start whose kept weights have
//! the lowest validation score ([`Selection`], free-run by default), set
//! against the least-squares ARX of the training rows: when no start beats
//! it, the model kept is the least-squares ARX of the whole estimation part
//! (what `ls` fits), carried exactly by the network, so the MLP is never
//! worse than least squares on the validation rows by construction. A
//! linear-path winner is kept as the output-error ARX of the whole
//! estimation part when that free-runs the estimation part better
//! ([`MlpFit::refit_linear`]), as the least-squares floor is refitted.

use std::ops::Range;

use crate::engine::core::poly::roots_within;
use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::arx::output_error_fit;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::mlp::MlpModel;
use crate::engine::ident::train::config::{
    EpochReport, InitKind, MlpConfig, Selection, Training, Winner,
};
use crate::engine::ident::train::trainer::{MlpTrainer, StartSpec};
use crate::engine::model::Predictor;
use crate::engine::model::predict::model_predicted;

/// Free-run SSE (raw units) of `model` over the samples `first..end`, the
/// run seeded with the measured samples before `first`.
fn fresh_sse(
    model: &MlpModel,
    u: &[f64],
    y: &[f64],
    first: usize,
    end: usize,
    reach: usize,
) -> f64 {
    let end = end.min(u.len()).min(y.len());
    if first >= end {
        return 0.0;
    }
    let from = first.saturating_sub(reach);
    let y_hat = model_predicted(model, &u[..end], &y[..end], from);
    let s: f64 = (first..end).map(|t| (y[t] - y_hat[t]).powi(2)).sum();
    if s.is_finite() { s } else { f64::INFINITY }
}

/// Poles a candidate's linearisation may have at most (modulus): the
/// undamped modes and the rigid-body integrator of the arm sit on the unit
/// circle, and least squares puts them a hair outside
/// (tests/integration/identification.rs); beyond that a free run drifts off.
const POLE_LIMIT: f64 = 1.002;

/// The output-lag coefficients of `model` linearised about the estimation
/// means (central differences in raw units), and whether its poles are
/// within [`POLE_LIMIT`].
fn stable_linearisation(model: &MlpModel) -> bool {
    let lags = model.lags;
    let (ny, nu) = (lags.ny, lags.nu);
    let n = model.normalisation;
    let mut yp = vec![n.output.mean; ny];
    let up = vec![n.input.mean; nu];
    let h = 1e-4 * n.output.std;
    let mut a = vec![0.0; ny];
    for k in 0..ny {
        yp[k] = n.output.mean + h;
        let fp = model.predict(&yp, &up);
        yp[k] = n.output.mean - h;
        let fm = model.predict(&yp, &up);
        yp[k] = n.output.mean;
        a[k] = (fp - fm) / (2.0 * h);
    }
    a.iter().all(|v| v.is_finite()) && roots_within(&a, POLE_LIMIT)
}

/// The best trained start so far.
struct Candidate {
    score: f64,
    model: MlpModel,
    start: usize,
    init: InitKind,
    seed: u64,
    linear_path: bool,
    output_error: bool,
    training: Training,
}

/// A multi-start, two-phase MLP identification being run.
pub struct MlpFit {
    cfg: MlpConfig,
    u: Vec<f64>,
    y: Vec<f64>,
    estimation: Range<usize>,
    trainer: MlpTrainer,
    /// The starts to train, in order; `true`: skip the one-step phase.
    plan: Vec<(StartSpec, bool)>,
    spec: StartSpec,
    ls_score: f64,
    best: Option<Candidate>,
    done: usize,
    history: Vec<f64>,
    phases: Vec<(usize, Training)>,
    winner: Option<Winner>,
    model: Option<MlpModel>,
    /// The output-error ARX of the training rows, the linear path's second
    /// start ([`output_error_fit`]).
    oe: Option<ArxModel>,
}

impl MlpFit {
    /// Validates the settings and data and prepares the first start.
    pub fn new(
        u: &[f64],
        y: &[f64],
        cfg: &MlpConfig,
        estimation: Range<usize>,
    ) -> Result<MlpFit, IdentError> {
        let exact_ls = StartSpec::exact_ls(cfg.seed);
        // The least-squares ARX of the training rows, scored as every start is.
        // (In the free-run phase: its score is the run started afresh at
        // the first validation row, as every start's is at its end.)
        let mut ls = MlpTrainer::with_start(u, y, cfg, estimation.clone(), exact_ls, 0, None)?;
        ls.begin_free_run(cfg.selection, 0);
        let ls_score = ls.best_score();
        let (n_train, _) = ls.rows();
        let val_first = estimation.start.max(cfg.lags.start()) + n_train;
        let end = estimation.end.min(u.len()).min(y.len());
        let mut plan = Vec::new();
        let mut oe = None;
        if cfg.init == InitKind::LeastSquares && cfg.training == Training::FreeRun {
            // The least-squares ARX itself, fine-tuned on the free run as a
            // linear model: the one-step phase has nothing to add to it.
            plan.push((
                StartSpec {
                    linear_only: true,
                    ..exact_ls
                },
                true,
            ));
            // The same from the output-error ARX of the training rows (LM in
            // the GA's pole coding): a better basin of the free-run error
            // than the one LM in coefficient space finds from least squares.
            oe = output_error_fit(u, y, estimation.start..val_first, cfg.lags);
            if oe.is_some() {
                plan.push((
                    StartSpec {
                        linear_only: true,
                        output_error: true,
                        ..exact_ls
                    },
                    true,
                ));
            }
        }
        plan.push((StartSpec::new(cfg.init, cfg.seed), false));
        for k in 1..cfg.starts {
            plan.push((
                StartSpec::new(InitKind::Random, cfg.seed.wrapping_add(k as u64)),
                false,
            ));
        }
        let (spec, skip) = plan[0];
        let first = MlpTrainer::with_start(u, y, cfg, estimation.clone(), spec, 0, oe.as_ref())?;
        let trainer = Self::begin(first, cfg, skip);
        Ok(MlpFit {
            cfg: cfg.clone(),
            u: u[..end].to_vec(),
            y: y[..end].to_vec(),
            estimation,
            trainer,
            plan,
            spec,
            ls_score,
            best: None,
            done: 0,
            history: Vec::new(),
            phases: Vec::new(),
            winner: None,
            model: None,
            oe,
        })
    }

    /// `t` ready for its start: straight in the free-run phase with
    /// `skip_one_step` (the linear fine-tunings), else in the one-step
    /// phase, which stops early on the one-step validation error.
    fn begin(mut t: MlpTrainer, cfg: &MlpConfig, skip_one_step: bool) -> MlpTrainer {
        if skip_one_step {
            t.begin_free_run(cfg.selection, cfg.free_run_epochs);
        } else {
            t.set_selection(Selection::OneStep);
        }
        t
    }

    /// Epochs the fit runs at most: every start's one-step and free-run budget.
    pub fn total(&self) -> usize {
        self.cfg.epoch_budget()
    }

    /// Number of starts trained (the linear fine-tuning of least squares included).
    pub fn starts(&self) -> usize {
        self.plan.len()
    }

    /// Epochs run so far, over every start and phase.
    pub fn done(&self) -> usize {
        self.done
    }

    /// Runs ONE epoch. The report's `stop` is set only on the last epoch of
    /// the whole fit (with the stop of the last phase); after that, calls
    /// repeat it and do no work.
    pub fn step(&mut self) -> EpochReport {
        if self.winner.is_some() {
            let mut r = self.trainer.step();
            r.epoch = self.done;
            return r;
        }
        // The trainer of a running start has not stopped: this is one epoch.
        let mut r = self.trainer.step();
        self.history.push(r.sse);
        self.phases.push((r.start, r.phase));
        self.done += 1;
        r.epoch = self.done;
        let Some(stop) = r.stop else {
            return r;
        };
        if self.trainer.phase() == Training::OneStep && self.cfg.training == Training::FreeRun {
            self.trainer
                .begin_free_run(self.cfg.selection, self.cfg.free_run_epochs);
            if self.trainer.stopped().is_none() {
                r.stop = None;
                return r;
            }
        }
        if self.trainer.phase() == Training::OneStep {
            // One-step training: scored as the free-run phases end, on the
            // run started afresh at the first validation row.
            self.trainer.begin_free_run(self.cfg.selection, 0);
        }
        let score = self.trainer.best_score();
        let model = self.trainer.model();
        // Its linearisation must not have a pole beyond POLE_LIMIT (the
        // free-run fine-tuning of hub velocity moved the integrator's pole
        // to 1.00997 once: better on the validation rows, five times worse
        // than least squares over the longer test half).
        if score < self.ls_score
            && stable_linearisation(&model)
            && self.best.as_ref().is_none_or(|b| score < b.score)
        {
            self.best = Some(Candidate {
                score,
                model,
                start: r.start,
                init: self.spec.init,
                seed: self.spec.seed,
                linear_path: self.spec.linear_only,
                output_error: self.spec.output_error,
                training: self.trainer.best_phase(),
            });
        }
        let next = r.start + 1;
        if next < self.plan.len() {
            let (spec, skip) = self.plan[next];
            self.spec = spec;
            // The data and settings were accepted by the first start.
            let (u, y, oe) = (&self.u, &self.y, self.oe.as_ref());
            if let Ok(t) =
                MlpTrainer::with_start(u, y, &self.cfg, self.estimation.clone(), spec, next, oe)
            {
                self.trainer = Self::begin(t, &self.cfg, skip);
                r.stop = None;
                return r;
            }
        }
        self.finish();
        r.stop = Some(stop);
        r
    }

    /// Picks the winner: the best start, unless least squares scores lower.
    fn finish(&mut self) {
        let best = self.best.take();
        let trained_wins = best.as_ref().is_some_and(|b| b.score < self.ls_score);
        let (winner, model) = match best {
            Some(b) if trained_wins => {
                let (model, refit) = self.refit_linear(&b);
                (
                    Winner {
                        start: Some(b.start),
                        init: b.init,
                        seed: b.seed,
                        linear_path: b.linear_path,
                        output_error: b.output_error,
                        refit,
                        training: Some(b.training),
                        selection: self.cfg.selection,
                        score: b.score,
                        ls_score: self.ls_score,
                    },
                    model,
                )
            }
            _ => {
                let Ok(t) = self.all_rows_linear(None) else {
                    // (not `expect`: no `NnError` Debug in the wasm for it)
                    unreachable!("accepted by the first start")
                };
                (
                    Winner {
                        start: None,
                        init: InitKind::LeastSquares,
                        seed: self.cfg.seed,
                        linear_path: false,
                        output_error: false,
                        refit: false,
                        training: None,
                        selection: self.cfg.selection,
                        score: self.ls_score,
                        ls_score: self.ls_score,
                    },
                    t.model(),
                )
            }
        };
        let source = format!(
            "mlp {}, trainer {}, {} training, {} starts, {} epochs; {}",
            self.cfg.layers_text(),
            self.cfg.trainer,
            self.cfg.training,
            self.plan.len(),
            self.done,
            winner.describe()
        );
        self.model = Some(MlpModel { source, ..model });
        self.winner = Some(winner);
    }

    /// The trainer of the linear model fitted on every estimation row: the
    /// least-squares ARX carried exactly, or with `oe` the output-error
    /// ARX on the linear path alone.
    fn all_rows_linear(&self, oe: Option<&ArxModel>) -> Result<MlpTrainer, IdentError> {
        let spec = StartSpec {
            all_rows: true,
            linear_only: oe.is_some(),
            output_error: oe.is_some(),
            ..StartSpec::exact_ls(self.cfg.seed)
        };
        let (u, y) = (&self.u, &self.y);
        MlpTrainer::with_start(u, y, &self.cfg, self.estimation.clone(), spec, 0, oe)
    }

    /// A linear-path winner is a linear output-error model of these lags,
    /// chosen on the validation rows; like the least-squares floor, the
    /// model kept is then that class fitted on the whole estimation part:
    /// the output-error ARX of every estimation row ([`output_error_fit`]),
    /// if its free run over the estimation part is better than the
    /// winner's and its linearisation passes the pole check (`true`), else
    /// the winner as trained. The output-error fit is sensitive to the rows
    /// it sees (default end acceleration, 10/10: 0.69× LS on the test half
    /// from the training rows, 0.42× from every estimation row).
    fn refit_linear(&self, b: &Candidate) -> (MlpModel, bool) {
        let keep = (b.model.clone(), false);
        if !b.linear_path {
            return keep;
        }
        let Some(arx) = output_error_fit(&self.u, &self.y, self.estimation.clone(), self.cfg.lags)
        else {
            return keep;
        };
        let Ok(t) = self.all_rows_linear(Some(&arx)) else {
            return keep;
        };
        let refit = t.model();
        let first = self.estimation.start.max(self.cfg.lags.start());
        let (end, reach) = (self.estimation.end, self.cfg.lags.start());
        let sse = |m: &MlpModel| fresh_sse(m, &self.u, &self.y, first, end, reach);
        if sse(&refit) < sse(&b.model) && stable_linearisation(&refit) {
            (refit, true)
        } else {
            keep
        }
    }

    /// Steps until the fit ends; returns every epoch's report.
    pub fn run(&mut self) -> Vec<EpochReport> {
        EpochReport::until_stop(|| self.step())
    }

    /// True once the winner is chosen.
    pub fn finished(&self) -> bool {
        self.winner.is_some()
    }

    /// The kept model, once finished.
    pub fn model(&self) -> Option<&MlpModel> {
        self.model.as_ref()
    }

    /// Which candidate won, once finished.
    pub fn winner(&self) -> Option<&Winner> {
        self.winner.as_ref()
    }

    /// Training SSE of every epoch run (normalised units; one-step in the
    /// one-step phases, free-run in the free-run phases).
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Start and phase of every entry of [`MlpFit::history`].
    pub fn phases(&self) -> &[(usize, Training)] {
        &self.phases
    }

    /// The configuration.
    pub fn config(&self) -> &MlpConfig {
        &self.cfg
    }
}
