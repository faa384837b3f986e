//! Long identification jobs (network training, GA runs) as plain data and a
//! stepped runner. The page's Web Worker posts [`JobEvent::Ready`] once it
//! listens, deserialises a [`JobRequest`], calls [`Job::step`] until it
//! returns [`JobEvent::Finished`] or [`JobEvent::Failed`], and posts every
//! event back; the CLI and the native tests use the same runner, so the
//! worker adds no logic of its own. The worker's other answers are events
//! too: a sweep value it could not measure is `Failed`.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::engine::ga::{ArxGa, ArxGaConfig};
use crate::engine::ident::arx::ArxObjective;
use crate::engine::ident::arx::fit_least_squares;
use crate::engine::ident::{
    AnyModel, IdentInput, Method, MlpConfig, MlpFit, ModelFile, ModelMeta, RbfConfig, Training,
    fit_rbf,
};
use crate::engine::model::Predictor;
use crate::engine::model::predict::one_step_ahead;

/// The model to identify.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum JobKind {
    Mlp(MlpConfig),
    Rbf(RbfConfig),
    Ga(ArxGaConfig),
    /// "Best of attempted orders": a GA fit of every order `lowest..=cfg.order`,
    /// keeping the one with the lowest Akaike criterion (`ArxGa::aic`).
    GaOrders {
        cfg: ArxGaConfig,
        lowest: usize,
    },
}

impl JobKind {
    /// The identification method of this job.
    pub fn method(&self) -> Method {
        match self {
            JobKind::Mlp(_) => Method::Mlp,
            JobKind::Rbf(_) => Method::Rbf,
            JobKind::Ga(_) | JobKind::GaOrders { .. } => Method::Ga,
        }
    }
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

/// What a running job (or the worker running it) reports.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum JobEvent {
    /// The worker listens: posted once, first, by a worker whose module
    /// has loaded (a message sent to it before is lost). Never from
    /// [`Job::step`].
    Ready,
    /// One epoch or generation done. `best` is the SSE so far (training rows,
    /// normalised units for networks, data units for the GA); `mean` the GA
    /// population's mean SSE.
    Progress {
        done: usize,
        total: usize,
        best: f64,
        mean: Option<f64>,
        /// MLP: which start and phase the epoch trained, e.g.
        /// "start 2 of 4, free-run phase".
        #[serde(default)]
        stage: Option<String>,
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
    Mlp(Box<MlpFit>),
    Rbf(RbfConfig),
    Ga(Box<ArxGa>),
    GaOrders(Box<OrderScan>),
}

/// The state of a "best of attempted orders" scan.
struct OrderScan {
    ga: ArxGa,
    cfg: ArxGaConfig,
    order: usize,
    lowest: usize,
    /// Generations run by the orders already finished.
    done_before: usize,
    /// Best so far: (AIC, model, history, order).
    best: Option<(f64, crate::engine::ident::arx::ArxModel, Vec<f64>, usize)>,
}

fn scan_config(cfg: &ArxGaConfig, order: usize) -> ArxGaConfig {
    ArxGaConfig {
        order,
        ..cfg.clone()
    }
}

/// A job being run one step at a time.
pub struct Job {
    runner: Runner,
    request: JobRequest,
    total: usize,
    finished: bool,
}

impl Job {
    /// Validates the request (the one identification input check,
    /// [`IdentInput::new`], with the lags of the kind: the highest order of
    /// an order scan) and prepares the first step.
    pub fn new(request: JobRequest) -> Result<Job, String> {
        let (s, e) = request.estimation;
        let lags = match &request.kind {
            JobKind::Mlp(cfg) => cfg.lags,
            JobKind::Rbf(cfg) => cfg.lags,
            JobKind::Ga(cfg) | JobKind::GaOrders { cfg, .. } => cfg.lags(),
        };
        IdentInput::new(&request.u, &request.y, s..e, lags).map_err(|e| e.to_string())?;
        let range = s..e;
        let (runner, total) = match &request.kind {
            JobKind::Mlp(cfg) => {
                let t =
                    MlpFit::new(&request.u, &request.y, cfg, range).map_err(|e| e.to_string())?;
                let total = t.total();
                (Runner::Mlp(Box::new(t)), total)
            }
            JobKind::Rbf(cfg) => (Runner::Rbf(cfg.clone()), 1),
            JobKind::Ga(cfg) => {
                let g =
                    ArxGa::new(&request.u, &request.y, range, cfg).map_err(|e| e.to_string())?;
                (Runner::Ga(Box::new(g)), cfg.ga.generations)
            }
            JobKind::GaOrders { cfg, lowest } => {
                if *lowest < 1 || *lowest > cfg.order {
                    return Err(format!(
                        "the lowest attempted order must be in 1..={}, got {lowest}",
                        cfg.order
                    ));
                }
                let first = scan_config(cfg, *lowest);
                let ga =
                    ArxGa::new(&request.u, &request.y, range, &first).map_err(|e| e.to_string())?;
                let scan = OrderScan {
                    ga,
                    cfg: cfg.clone(),
                    order: *lowest,
                    lowest: *lowest,
                    done_before: 0,
                    best: None,
                };
                let orders = cfg.order - lowest + 1;
                (
                    Runner::GaOrders(Box::new(scan)),
                    orders * cfg.ga.generations,
                )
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
                match (r.stop, t.model()) {
                    (Some(reason), Some(model)) => {
                        let won = t.winner().map(|w| w.describe()).unwrap_or_default();
                        Err((
                            AnyModel::Mlp(model.clone()),
                            t.history().to_vec(),
                            format!("{} epochs ({reason}); {won}", t.done()),
                        ))
                    }
                    _ => Ok(JobEvent::Progress {
                        done: r.epoch,
                        total: self.total,
                        best: r.sse,
                        mean: None,
                        stage: Some(format!(
                            "start {} of {}, {} phase",
                            r.start + 1,
                            t.starts(),
                            match r.phase {
                                Training::OneStep => "one-step",
                                Training::FreeRun => "free-run",
                            }
                        )),
                    }),
                }
            }
            Runner::Rbf(cfg) => match fit_rbf(&self.request.u, &self.request.y, cfg, range.clone())
            {
                Ok(m) => {
                    // Where the linear terms alone won, the page says so.
                    let note = if m.weights.is_empty() {
                        m.source.clone()
                    } else {
                        String::new()
                    };
                    let model = AnyModel::Rbf(m);
                    let sse = osa_sse(&model, &self.request, range.clone());
                    Err((model, vec![sse], note))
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
                        stage: None,
                    })
                }
            }
            Runner::GaOrders(scan) => {
                let s = scan.ga.step();
                if !scan.ga.done() {
                    Ok(JobEvent::Progress {
                        done: scan.done_before + s.generation,
                        total: self.total,
                        best: s.best_sse,
                        mean: Some(s.mean_sse),
                        stage: None,
                    })
                } else {
                    let sse = scan.ga.best_sse();
                    let aic = scan.ga.aic();
                    if scan.best.as_ref().is_none_or(|b| aic < b.0) {
                        scan.best = Some((aic, scan.ga.model(), scan.ga.history(), scan.order));
                    }
                    scan.done_before += scan.cfg.ga.generations;
                    if scan.order < scan.cfg.order {
                        scan.order += 1;
                        let next = scan_config(&scan.cfg, scan.order);
                        match ArxGa::new(&self.request.u, &self.request.y, range.clone(), &next) {
                            Ok(g) => {
                                scan.ga = g;
                                Ok(JobEvent::Progress {
                                    done: scan.done_before,
                                    total: self.total,
                                    best: sse,
                                    mean: Some(s.mean_sse),
                                    stage: None,
                                })
                            }
                            Err(e) => Ok(JobEvent::Failed {
                                message: e.to_string(),
                            }),
                        }
                    } else {
                        let (_, model, history, order) = scan.best.take().expect("set above");
                        Err((
                            AnyModel::Arx(model),
                            history,
                            format!(
                                "best of orders {}..={} by AIC: order {order}",
                                scan.lowest, scan.cfg.order
                            ),
                        ))
                    }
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
        if let JobKind::Mlp(cfg) = &self.request.kind {
            meta.trainer = Some(cfg.trainer);
            meta.init = Some(cfg.init);
            meta.selection = Some(cfg.selection);
            meta.training = Some(cfg.training);
            if let Runner::Mlp(t) = &self.runner {
                meta.winner = t.winner().cloned();
            }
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

/// SSE of one-step-ahead predictions on `range` (data units).
fn osa_sse(model: &dyn Predictor, req: &JobRequest, range: Range<usize>) -> f64 {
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
fn lags_ls(req: &JobRequest, lags: crate::engine::model::Lags, range: Range<usize>) -> Option<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ga::GaConfig;

    /// y(t) = 1.2 y(t-1) - 0.5 y(t-2) + u(t-1): a second-order system.
    fn second_order(n: usize) -> (Vec<f64>, Vec<f64>) {
        let u: Vec<f64> = (0..n)
            .map(|k| if (k * 7919 + 13) % 11 < 5 { 1.0 } else { -1.0 })
            .collect();
        let mut y = vec![0.0; n];
        for t in 2..n {
            y[t] = 1.2 * y[t - 1] - 0.5 * y[t - 2] + u[t - 1];
        }
        (u, y)
    }

    #[test]
    fn order_scan_runs_every_order_and_keeps_the_best() {
        let (u, y) = second_order(400);
        let cfg = ArxGaConfig {
            ga: GaConfig {
                population: 60,
                generations: 60,
                ..GaConfig::default()
            },
            order: 3,
            ..ArxGaConfig::default()
        };
        let request = JobRequest {
            kind: JobKind::GaOrders { cfg, lowest: 1 },
            u,
            y,
            estimation: (0, 200),
            meta: ModelMeta::default(),
        };
        let mut job = Job::new(request).expect("starts");
        assert_eq!(job.total(), 180);
        let mut last_done = 0;
        let finished = loop {
            match job.step() {
                JobEvent::Progress { done, .. } => {
                    assert!(done >= last_done, "progress never goes back");
                    last_done = done;
                }
                other => break other,
            }
        };
        let JobEvent::Finished {
            model_json,
            note,
            history,
            ..
        } = finished
        else {
            panic!("job failed: {finished:?}");
        };
        assert_eq!(history.len(), 60, "the kept order's own history");
        let file = ModelFile::from_json(&model_json).expect("a valid model file");
        let order = file.model.lags().ny;
        // Order 1 cannot represent a second-order system; 2 or 3 can.
        assert!(order >= 2, "kept order {order} ({note})");
        assert!(note.contains("best of orders 1..=3"), "{note}");
    }

    #[test]
    fn least_squares_is_scored_by_the_ga_s_own_criterion() {
        // A GA job's LS row must use the GA's fitness: the free-run SSE of
        // the LS model for `mpo`, its one-step SSE for `osa`.
        let (u, mut y) = second_order(300);
        // Coloured "noise" so the one-step and free-run SSEs differ.
        for (t, v) in y.iter_mut().enumerate() {
            *v += 0.3 * ((t as f64) * 0.7).sin();
        }
        let lags = crate::engine::model::Lags::new(2, 2, 1);
        let ls = fit_least_squares(&u, &y, lags, 0..150).unwrap();
        let request = |fitness| JobRequest {
            kind: JobKind::Ga(ArxGaConfig {
                order: 2,
                fitness,
                ..ArxGaConfig::default()
            }),
            u: u.clone(),
            y: y.clone(),
            estimation: (0, 150),
            meta: ModelMeta::default(),
        };
        let mpo = lags_ls(
            &request(crate::engine::ident::arx::Fitness::Mpo),
            lags,
            0..150,
        )
        .unwrap();
        let osa = lags_ls(
            &request(crate::engine::ident::arx::Fitness::Osa),
            lags,
            0..150,
        )
        .unwrap();
        let free_run = crate::engine::model::predict::model_predicted(&ls, &u[..150], &y[..150], 0);
        let want_mpo: f64 = (2..150).map(|t| (y[t] - free_run[t]).powi(2)).sum();
        assert!(
            (mpo - want_mpo).abs() <= 1e-9 * want_mpo,
            "{mpo} vs {want_mpo}"
        );
        let want_osa = osa_sse(
            &ls,
            &request(crate::engine::ident::arx::Fitness::Osa),
            0..150,
        );
        assert!(
            (osa - want_osa).abs() <= 1e-9 * want_osa,
            "{osa} vs {want_osa}"
        );
        assert!(mpo > 1.5 * osa, "the criteria differ here: {mpo} vs {osa}");
    }

    #[test]
    fn order_scan_refuses_a_lowest_order_above_the_highest() {
        let (u, y) = second_order(100);
        let request = JobRequest {
            kind: JobKind::GaOrders {
                cfg: ArxGaConfig::default(),
                lowest: 9,
            },
            u,
            y,
            estimation: (0, 50),
            meta: ModelMeta::default(),
        };
        let err = Job::new(request).err().expect("refused");
        assert!(err.contains("lowest attempted order"), "{err}");
    }

    /// An MLP job runs the default fit (several starts, both phases) and
    /// its model file says which start and which training won; progress
    /// counts the epochs actually run, which end before the budget when a
    /// phase stops early.
    #[test]
    fn mlp_job_reports_the_winner_and_the_epochs_run() {
        let (u, y) = second_order(400);
        let cfg = MlpConfig {
            lags: crate::engine::model::Lags::new(2, 2, 1),
            ..MlpConfig::default()
        };
        let request = JobRequest {
            kind: JobKind::Mlp(cfg),
            u,
            y,
            estimation: (0, 200),
            meta: ModelMeta::default(),
        };
        let mut job = Job::new(request).expect("starts");
        let total = job.total();
        let mut last = 0;
        let mut stages = Vec::new();
        let finished = loop {
            match job.step() {
                JobEvent::Progress {
                    done,
                    total: t,
                    stage,
                    ..
                } => {
                    assert_eq!(t, total);
                    assert_eq!(done, last + 1, "one epoch per step");
                    last = done;
                    stages.extend(stage);
                }
                other => break other,
            }
        };
        let JobEvent::Finished {
            model_json,
            history,
            note,
            ..
        } = finished
        else {
            panic!("job failed: {finished:?}");
        };
        assert_eq!(history.len(), last + 1, "the last epoch finishes the job");
        assert!(
            history.len() < total,
            "{} of {total}: some phase stopped early",
            history.len()
        );
        assert!(
            stages.iter().any(|s| s.contains("free-run phase")),
            "{stages:?}"
        );
        assert!(
            stages.iter().any(|s| s.contains("one-step phase")),
            "{stages:?}"
        );
        let file = ModelFile::from_json(&model_json).expect("a valid model file");
        let winner = file.meta.winner.expect("the winner is recorded");
        assert!(note.contains(&winner.describe()), "{note}");
        assert_eq!(
            file.meta.training,
            Some(crate::engine::ident::Training::FreeRun)
        );
    }

    /// Where the RBF's linear terms alone win (linear data, where the
    /// Gaussian units only overfit), the finished event says so and the
    /// model file carries no centre.
    #[test]
    fn an_rbf_that_keeps_least_squares_says_so() {
        let mut y = vec![0.0; 400];
        use rand::{RngExt, SeedableRng};
        use rand_xoshiro::Xoshiro256PlusPlus;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
        let u: Vec<f64> = (0..400).map(|_| rng.random_range(-1.0..1.0)).collect();
        // Equation noise the Gaussian units can only overfit.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for t in 2..400 {
            y[t] = 1.2 * y[t - 1] - 0.5 * y[t - 2] + u[t - 1] + 0.2 * rng.random_range(-1.0..1.0);
        }
        let request = JobRequest {
            kind: JobKind::Rbf(RbfConfig {
                lags: crate::engine::model::Lags::new(2, 1, 1),
                ..RbfConfig::default()
            }),
            u,
            y,
            estimation: (0, 200),
            meta: ModelMeta::default(),
        };
        let finished = Job::new(request).expect("starts").run();
        let JobEvent::Finished {
            model_json, note, ..
        } = finished
        else {
            panic!("job failed: {finished:?}");
        };
        assert!(note.contains("least squares kept"), "{note}");
        let file = ModelFile::from_json(&model_json).expect("a valid model file");
        let AnyModel::Rbf(m) = file.model else {
            panic!("not an RBF model");
        };
        assert!(m.weights.is_empty() && m.linear.len() == 3);
    }
}
