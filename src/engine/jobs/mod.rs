//! Long identification jobs as plain data and one stepped runner, for the
//! page's Web Worker and the CLI alike. The worker posts [`JobEvent::Ready`]
//! once it listens, deserialises a [`JobRequest`], calls [`Job::step`] until
//! it returns [`JobEvent::Finished`] or [`JobEvent::Failed`], and posts every
//! event back; `flexarm identify` builds the same request and calls
//! [`Job::run`], so a model file from the CLI is a model file of the page
//! (tests/integration/identification.rs compares them byte for byte). The
//! worker's other answers are events too: a sweep value it could not
//! measure is `Failed`.
//!
//! Requests and events cross to and from the worker as JSON text
//! ([`JobRequest::to_json`], [`JobEvent::from_json`]): the page reads and
//! writes JSON already (model and session files), so the messages reuse
//! those parsers instead of a second serde backend (docs/performance.md,
//! "Room for issues 26-28"). JSON has no infinity: an SSE that
//! is not finite (the trainers report it as +inf) is written `null` and
//! read back as +inf.
//!
//! - this file: the request ([`JobKind`], [`JobRequest`]), the events
//!   ([`JobEvent`], with the MLP's typed [`Stage`]) and [`JobError`]
//! - [`runner`]: [`Job`], one epoch or generation per step, and the model
//!   file it finishes with

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize};

use crate::engine::ga::ArxGaConfig;
use crate::engine::ident::{
    FrolsConfig, IdentError, Method, MlpConfig, ModelMeta, RbfConfig, Training,
};
use crate::engine::model::Lags;

pub mod runner;

pub use runner::Job;

/// The model to identify.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum JobKind {
    /// Least-squares ARX of these lags (the reference; one step).
    Ls(Lags),
    Mlp(MlpConfig),
    Rbf(RbfConfig),
    Ga(ArxGaConfig),
    /// "Best of attempted orders": a GA fit of every order `lowest..=cfg.order`,
    /// keeping the one with the lowest Akaike criterion (`ga::OrderSearch`).
    GaOrders {
        cfg: ArxGaConfig,
        lowest: usize,
    },
    /// Polynomial NARX by FROLS (one step).
    Frols(FrolsConfig),
}

impl JobKind {
    /// The identification method of this job.
    pub fn method(&self) -> Method {
        match self {
            JobKind::Ls(_) => Method::Ls,
            JobKind::Mlp(_) => Method::Mlp,
            JobKind::Rbf(_) => Method::Rbf,
            JobKind::Ga(_) | JobKind::GaOrders { .. } => Method::Ga,
            JobKind::Frols(_) => Method::Frols,
        }
    }

    /// The lags the data must support: the highest order of an order scan.
    pub fn lags(&self) -> Lags {
        match self {
            JobKind::Ls(lags) => *lags,
            JobKind::Mlp(cfg) => cfg.lags,
            JobKind::Rbf(cfg) => cfg.lags,
            JobKind::Ga(cfg) | JobKind::GaOrders { cfg, .. } => cfg.lags(),
            JobKind::Frols(cfg) => cfg.lags,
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
    /// Where the data came from and which columns (stored in the model
    /// file): `ModelMeta::identified`.
    pub meta: ModelMeta,
}

impl JobRequest {
    /// The request as the page posts it to the worker.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// A request the page posted.
    pub fn from_json(text: &str) -> Result<JobRequest, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// Which start and phase of an MLP fit an epoch trained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stage {
    /// Start index, from 0.
    pub start: usize,
    /// Number of starts.
    pub starts: usize,
    /// The phase: one-step or free-run training.
    pub phase: Training,
}

/// "start 2 of 4, free-run phase": what the page shows beside the bar.
impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let phase = match self.phase {
            Training::OneStep => "one-step",
            Training::FreeRun => "free-run",
        };
        write!(
            f,
            "start {} of {}, {phase} phase",
            self.start + 1,
            self.starts
        )
    }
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
        #[serde(deserialize_with = "sse")]
        best: f64,
        #[serde(
            default,
            skip_serializing_if = "Option::is_none",
            deserialize_with = "optional_sse"
        )]
        mean: Option<f64>,
        /// MLP: which start and phase the epoch trained.
        #[serde(default)]
        stage: Option<Stage>,
        /// GA: the best model so far as a model file (JSON: the request's
        /// metadata, the history so far), sent when it improved on the one
        /// sent before (an order scan: the kept order's, when an order
        /// ends), so a page whose worker dies keeps it; `None` otherwise.
        #[serde(default)]
        best_model: Option<String>,
    },
    /// The model file (JSON), its history, and the least-squares ARX SSE of
    /// the same lags on the estimation part (the bar a GA should reach).
    Finished {
        model_json: String,
        #[serde(deserialize_with = "sse_history")]
        history: Vec<f64>,
        #[serde(
            default,
            skip_serializing_if = "Option::is_none",
            deserialize_with = "optional_sse"
        )]
        ls_sse: Option<f64>,
        note: String,
    },
    Failed {
        message: String,
    },
}

impl JobEvent {
    /// The event as the worker posts it to the page.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// An event the worker posted.
    pub fn from_json(text: &str) -> Result<JobEvent, serde_json::Error> {
        serde_json::from_str(text)
    }
}

/// An SSE, `null` (JSON's writing of a non-finite number) read as +inf.
fn sse<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// An optional SSE: absent is `None` (`None` is not written), `null` +inf
/// (the SSE was not finite).
fn optional_sse<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    sse(d).map(Some)
}

/// SSEs per epoch or generation, each `null` read as +inf.
fn sse_history<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let history = Vec::<Option<f64>>::deserialize(d)?;
    Ok(history
        .into_iter()
        .map(|s| s.unwrap_or(f64::INFINITY))
        .collect())
}

/// Why a job could not start or go on.
#[derive(Clone, Debug, PartialEq)]
pub enum JobError {
    /// The data, the lags or the method's settings were refused.
    Ident(IdentError),
    /// An order scan's lowest order outside `1..=highest`.
    LowestOrder { lowest: usize, highest: usize },
    /// [`Job::step`] after the job finished or failed.
    Finished,
}

impl fmt::Display for JobError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JobError::Ident(e) => e.fmt(f),
            JobError::LowestOrder { lowest, highest } => write!(
                f,
                "the lowest attempted order must be in 1..={highest}, got {lowest}"
            ),
            JobError::Finished => write!(f, "the job has already finished"),
        }
    }
}

impl std::error::Error for JobError {}

impl From<IdentError> for JobError {
    fn from(e: IdentError) -> Self {
        JobError::Ident(e)
    }
}

#[cfg(test)]
mod tests;
