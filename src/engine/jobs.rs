//! Long identification jobs (network training, GA runs) as plain data and a
//! stepped runner. The page's Web Worker deserialises a [`JobRequest`], calls
//! [`Job::step`] until it returns [`JobEvent::Finished`] or
//! [`JobEvent::Failed`], and posts every event back; the CLI and the native
//! tests use the same runner, so the worker adds no logic of its own.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::engine::ga::{ArxGa, ArxGaConfig};
use crate::engine::ident::arx::fit_least_squares;
use crate::engine::ident::{
    AnyModel, MlpConfig, MlpTrainer, ModelFile, ModelMeta, RbfConfig, fit_rbf,
};
use crate::engine::model::Predictor;
use crate::engine::validation::one_step_ahead;

/// The model to identify.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum JobKind {
    Mlp(MlpConfig),
    Rbf(RbfConfig),
    Ga(ArxGaConfig),
}

/// A whole job: what to fit, on which data.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobRequest {
    pub kind: JobKind,
    /// Input samples.
    pub u: Vec<f64>,
    /// Output samples, same length as `u`.
    pub y: Vec<f64>,
    /// Estimation rows `start..end`.
    pub estimation: (usize, usize),
    /// Where the data came from and which columns (stored in the model file).
    pub meta: ModelMeta,
}

/// What a running job reports.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum JobEvent {
    /// One epoch or generation done. `best` is the SSE so far (training rows,
    /// normalised units for networks, data units for the GA); `mean` the GA
    /// population's mean SSE.
    Progress {
        done: usize,
        total: usize,
        best: f64,
        mean: Option<f64>,
    },
    /// The model file (JSON), its history, and the least-squares ARX SSE of
    /// the same lags on the estimation part (the bar a GA should reach).
    Finished {
        model_json: String,
        history: Vec<f64>,
        ls_sse: Option<f64>,
        note: String,
    },
    Failed {
        message: String,
    },
}

enum Runner {
    Mlp(Box<MlpTrainer>),
    Rbf(RbfConfig),
    Ga(Box<ArxGa>),
}

/// A job being run one step at a time.
pub struct Job {
    runner: Runner,
    request: JobRequest,
    total: usize,
    finished: bool,
}

impl Job {
    /// Validates the request and prepares the first step.
    pub fn new(request: JobRequest) -> Result<Job, String> {
        let (s, e) = request.estimation;
        if request.u.len() != request.y.len() {
            return Err(format!(
                "input has {} samples but output {}",
                request.u.len(),
                request.y.len()
            ));
        }
        if !(s < e && e <= request.y.len()) {
            return Err(format!(
                "estimation rows {s}..{e} are not inside the {} samples",
                request.y.len()
            ));
        }
        let range = s..e;
        let (runner, total) = match &request.kind {
            JobKind::Mlp(cfg) => {
                let t = MlpTrainer::new(&request.u, &request.y, cfg, range)
                    .map_err(|e| e.to_string())?;
                (Runner::Mlp(Box::new(t)), cfg.epochs)
            }
            JobKind::Rbf(cfg) => (Runner::Rbf(cfg.clone()), 1),
            JobKind::Ga(cfg) => {
                let g =
                    ArxGa::new(&request.u, &request.y, range, cfg).map_err(|e| e.to_string())?;
                (Runner::Ga(Box::new(g)), cfg.ga.generations)
            }
        };
        Ok(Job {
            runner,
            request,
            total,
            finished: false,
        })
    }

    /// Epochs or generations the job runs at most.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Runs one epoch / generation (the RBF fit is one step).
    pub fn step(&mut self) -> JobEvent {
        if self.finished {
            return JobEvent::Failed {
                message: "the job has already finished".into(),
            };
        }
        let range = self.request.estimation.0..self.request.estimation.1;
        // Either a progress/failure event, or a finished model to package.
        let outcome: Result<JobEvent, (AnyModel, Vec<f64>, String)> = match &mut self.runner {
            Runner::Mlp(t) => {
                let r = t.step();
                match r.stop {
                    None => Ok(JobEvent::Progress {
                        done: r.epoch,
                        total: self.total,
                        best: r.sse,
                        mean: None,
                    }),
                    Some(reason) => Err((
                        AnyModel::Mlp(t.model()),
                        t.history().to_vec(),
                        format!("stopped: {reason}"),
                    )),
                }
            }
            Runner::Rbf(cfg) => match fit_rbf(&self.request.u, &self.request.y, cfg, range.clone())
            {
                Ok(m) => {
                    let model = AnyModel::Rbf(m);
                    let sse = osa_sse(&model, &self.request, range.clone());
                    Err((model, vec![sse], String::new()))
                }
                Err(e) => Ok(JobEvent::Failed {
                    message: e.to_string(),
                }),
            },
            Runner::Ga(g) => {
                let s = g.step();
                if g.done() {
                    Err((AnyModel::Arx(g.model()), g.history(), String::new()))
                } else {
                    Ok(JobEvent::Progress {
                        done: s.generation,
                        total: self.total,
                        best: s.best_sse,
                        mean: Some(s.mean_sse),
                    })
                }
            }
        };
        let event = match outcome {
            Ok(event) => event,
            Err((model, history, note)) => self.finish(model, history, range, note),
        };
        if matches!(event, JobEvent::Failed { .. }) {
            self.finished = true;
        }
        event
    }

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
        meta.history = history.clone();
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

/// SSE of one-step-ahead predictions on `range` (data units).
fn osa_sse(model: &dyn Predictor, req: &JobRequest, range: Range<usize>) -> f64 {
    let yhat = one_step_ahead(model, &req.u, &req.y);
    let start = range.start.max(model.lags().start());
    (start..range.end)
        .map(|t| (req.y[t] - yhat[t]).powi(2))
        .sum()
}

/// The least-squares ARX of the same lags: its OSA SSE on the estimation part.
fn lags_ls(req: &JobRequest, lags: crate::engine::model::Lags, range: Range<usize>) -> Option<f64> {
    let ls = fit_least_squares(&req.u, &req.y, lags, range.clone()).ok()?;
    Some(osa_sse(&ls, req, range))
}
