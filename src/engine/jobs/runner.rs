//! [`Job`]: a [`JobRequest`] run one epoch or generation per
//! [`Job::step`], finishing with the model file (the request's metadata
//! plus the method's history and, for an MLP, its trainer and winner: the
//! one place a model file is completed), the history, and the
//! least-squares bar of the same lags scored by the job's own criterion.

use std::ops::Range;

use super::{JobError, JobEvent, JobKind, JobRequest, Stage};
use crate::engine::ga::{ArxGa, OrderSearch};
use crate::engine::ident::arx::{ArxModel, ArxObjective, fit_least_squares};
use crate::engine::ident::{AnyModel, IdentInput, MlpFit, ModelFile, fit_frols, fit_rbf};
use crate::engine::model::predict::one_step_ahead;
use crate::engine::model::{Lags, Predictor};

enum Runner {
    Ls(Lags),
    Mlp(Box<MlpFit>),
    Rbf,
    Ga(Box<ArxGa>),
    GaOrders(Box<OrderSearch>),
    Frols,
}

/// A job being run one step at a time.
pub struct Job {
    runner: Runner,
    request: JobRequest,
    total: usize,
    finished: bool,
    /// The SSE of the last best model sent with a progress event (GA).
    best_sent: f64,
}

/// A step's outcome: an event to pass on, or a model to package.
enum Outcome {
    Event(JobEvent),
    Model {
        model: AnyModel,
        history: Vec<f64>,
        note: String,
    },
}

impl Job {
    /// Validates the request (the one identification input check,
    /// [`IdentInput::new`], with the lags of the kind: the highest order of
    /// an order scan) and prepares the first step.
    pub fn new(request: JobRequest) -> Result<Job, JobError> {
        let (s, e) = request.estimation;
        IdentInput::new(&request.u, &request.y, s..e, request.kind.lags())?;
        let (u, y, range) = (&request.u, &request.y, s..e);
        let (runner, total) = match &request.kind {
            JobKind::Ls(lags) => (Runner::Ls(*lags), 1),
            JobKind::Mlp(cfg) => {
                let t = MlpFit::new(u, y, cfg, range)?;
                let total = t.total();
                (Runner::Mlp(Box::new(t)), total)
            }
            JobKind::Rbf(_) => (Runner::Rbf, 1),
            JobKind::Frols(_) => (Runner::Frols, 1),
            JobKind::Ga(cfg) => {
                let g = ArxGa::new(u, y, range, cfg)?;
                (Runner::Ga(Box::new(g)), cfg.ga.generations)
            }
            JobKind::GaOrders { cfg, lowest } => {
                if *lowest < 1 || *lowest > cfg.order {
                    return Err(JobError::LowestOrder {
                        lowest: *lowest,
                        highest: cfg.order,
                    });
                }
                let search = OrderSearch::new(u, y, range, cfg, *lowest..=cfg.order)?;
                let orders = cfg.order - lowest + 1;
                (
                    Runner::GaOrders(Box::new(search)),
                    orders * cfg.ga.generations,
                )
            }
        };
        Ok(Job {
            runner,
            request,
            total,
            finished: false,
            best_sent: f64::INFINITY,
        })
    }

    /// Epochs or generations the job runs at most.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Runs one epoch / generation (the LS and RBF fits are one step).
    pub fn step(&mut self) -> JobEvent {
        if self.finished {
            return JobEvent::Failed {
                message: JobError::Finished.to_string(),
            };
        }
        let range = self.request.estimation.0..self.request.estimation.1;
        let outcome = match self.advance(range.clone()) {
            Ok(outcome) => outcome,
            Err(e) => Outcome::Event(JobEvent::Failed {
                message: e.to_string(),
            }),
        };
        let event = match outcome {
            Outcome::Event(event) => event,
            Outcome::Model {
                model,
                history,
                note,
            } => self.finish(model, history, range, note),
        };
        if matches!(event, JobEvent::Failed { .. }) {
            self.finished = true;
        }
        event
    }

    /// One step of the runner.
    fn advance(&mut self, range: Range<usize>) -> Result<Outcome, JobError> {
        let total = self.total;
        let req = &self.request;
        let progress = |done, best, mean, stage| {
            Outcome::Event(JobEvent::Progress {
                done,
                total,
                best,
                mean,
                stage,
                best_model: None,
            })
        };
        let best_sent = &mut self.best_sent;
        Ok(match &mut self.runner {
            Runner::Ls(lags) => Outcome::Model {
                model: AnyModel::Arx(fit_least_squares(&req.u, &req.y, *lags, range)?),
                history: Vec::new(),
                note: String::new(),
            },
            Runner::Mlp(t) => {
                let r = t.step();
                match (r.stop, t.model()) {
                    (Some(reason), Some(model)) => {
                        let won = t.winner().map(|w| w.describe()).unwrap_or_default();
                        Outcome::Model {
                            model: AnyModel::Mlp(model.clone()),
                            history: t.history().to_vec(),
                            note: format!("{} epochs ({reason}); {won}", t.done()),
                        }
                    }
                    _ => {
                        let stage = Stage {
                            start: r.start,
                            starts: t.starts(),
                            phase: r.phase,
                        };
                        progress(r.epoch, r.sse, None, Some(stage))
                    }
                }
            }
            Runner::Rbf => {
                let JobKind::Rbf(cfg) = &req.kind else {
                    unreachable!("an RBF runner runs an RBF request")
                };
                let m = fit_rbf(&req.u, &req.y, cfg, range.clone())?;
                // Where the linear terms alone won, the page says so.
                let note = if m.weights.is_empty() {
                    m.source.clone()
                } else {
                    String::new()
                };
                let model = AnyModel::Rbf(m);
                let sse = osa_sse(&model, req, range);
                Outcome::Model {
                    model,
                    history: vec![sse],
                    note,
                }
            }
            Runner::Frols => {
                let JobKind::Frols(cfg) = &req.kind else {
                    unreachable!("a FROLS runner runs a FROLS request")
                };
                let m = fit_frols(&req.u, &req.y, cfg, range.clone())?;
                // The equation is long: the page shows it beside the terms table.
                let note = match m.criterion {
                    Some(c) => format!(
                        "{} terms by {}",
                        m.terms.len(),
                        c.key().to_ascii_uppercase()
                    ),
                    None => format!("{} terms as given", m.terms.len()),
                };
                let model = AnyModel::Poly(m);
                let sse = osa_sse(&model, req, range);
                Outcome::Model {
                    model,
                    history: vec![sse],
                    note,
                }
            }
            Runner::Ga(g) => {
                let s = g.step();
                if g.done() {
                    Outcome::Model {
                        model: AnyModel::Arx(g.model()),
                        history: g.history(),
                        note: String::new(),
                    }
                } else {
                    let best_model = (s.best_sse < *best_sent).then(|| {
                        *best_sent = s.best_sse;
                        model_file(req, &g.model(), g.history())
                    });
                    Outcome::Event(JobEvent::Progress {
                        done: s.generation,
                        total,
                        best: s.best_sse,
                        mean: Some(s.mean_sse),
                        stage: None,
                        best_model,
                    })
                }
            }
            Runner::GaOrders(search) => {
                let s = search.step()?;
                match (s.finished, search.best()) {
                    (true, Some((order, model, history))) => {
                        let JobKind::GaOrders { cfg, lowest } = &req.kind else {
                            unreachable!("an order search runs an order-scan request")
                        };
                        Outcome::Model {
                            model: AnyModel::Arx(model.clone()),
                            history: history.to_vec(),
                            note: format!(
                                "best of orders {lowest}..={} by AIC: order {order}",
                                cfg.order
                            ),
                        }
                    }
                    // An order just ended: the kept order's model (kept by
                    // AIC, so its SSE need not fall from one to the next).
                    (_, best) => Outcome::Event(JobEvent::Progress {
                        done: s.done,
                        total,
                        best: s.best_sse,
                        mean: Some(s.mean_sse),
                        stage: None,
                        best_model: best
                            .filter(|_| s.done % orders_step(req) == 0)
                            .map(|(_, model, history)| model_file(req, model, history.to_vec())),
                    }),
                }
            }
        })
    }

    /// The model file of `model`: the request's metadata, the method's
    /// history (an epoch or generation history; none for LS and RBF, whose
    /// one "history" value is the event's), and the MLP's choices.
    fn finish(
        &mut self,
        model: AnyModel,
        history: Vec<f64>,
        range: Range<usize>,
        note: String,
    ) -> JobEvent {
        self.finished = true;
        let ls_sse = lags_ls(&self.request, model.lags(), range);
        let mut meta = self.request.meta.clone();
        if !matches!(self.runner, Runner::Rbf | Runner::Frols) {
            meta.history = history.clone();
        }
        if let (JobKind::Mlp(cfg), Runner::Mlp(t)) = (&self.request.kind, &self.runner) {
            meta.trainer = Some(cfg.trainer);
            meta.init = Some(cfg.init);
            meta.selection = Some(cfg.selection);
            meta.training = Some(cfg.training);
            meta.winner = t.winner().cloned();
        }
        JobEvent::Finished {
            model_json: ModelFile::new(model, meta).to_json(),
            history,
            ls_sse,
            note,
        }
    }

    /// Steps until the end; returns the final event.
    pub fn run(&mut self) -> JobEvent {
        loop {
            let e = self.step();
            if !matches!(e, JobEvent::Progress { .. }) {
                return e;
            }
        }
    }
}

/// `model` (the GA's best so far) as a model file: the request's metadata
/// with the history so far.
fn model_file(req: &JobRequest, model: &ArxModel, history: Vec<f64>) -> String {
    let mut meta = req.meta.clone();
    meta.history = history;
    ModelFile::new(AnyModel::Arx(model.clone()), meta).to_json()
}

/// Generations of one order of an order scan.
fn orders_step(req: &JobRequest) -> usize {
    match &req.kind {
        JobKind::GaOrders { cfg, .. } => cfg.ga.generations.max(1),
        _ => usize::MAX,
    }
}

/// SSE of one-step-ahead predictions on `range` (data units).
pub(super) fn osa_sse(model: &dyn Predictor, req: &JobRequest, range: Range<usize>) -> f64 {
    let yhat = one_step_ahead(model, &req.u, &req.y);
    let start = range.start.max(model.lags().start());
    (start..range.end)
        .map(|t| (req.y[t] - yhat[t]).powi(2))
        .sum()
}

/// The least-squares ARX of the same lags, scored on the estimation part by
/// the job's own yardstick: a GA job's fitness (free-run or one-step, the
/// GA's objective), else the one-step SSE. Comparing a GA's free-run SSE
/// with the LS one-step SSE would compare two different criteria.
pub(super) fn lags_ls(req: &JobRequest, lags: Lags, range: Range<usize>) -> Option<f64> {
    let ls = fit_least_squares(&req.u, &req.y, lags, range.clone()).ok()?;
    match &req.kind {
        JobKind::Ga(cfg) | JobKind::GaOrders { cfg, .. } => {
            ArxObjective::new(&req.u, &req.y, range, lags, cfg.fitness, cfg.coding)
                .ok()?
                .sse_of(&ls)
        }
        _ => Some(osa_sse(&ls, req, range)),
    }
}
