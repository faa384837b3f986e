//! The Validation section's "Error against horizon" (issue 27): every
//! model's test RRSE at horizons 1 … 50 and the free run
//! (`engine::validation::horizon`), a line per model, with its values as a
//! table beside the chart (the canvas is an image to a screen reader).
//!
//! The ends of each curve are the model's evaluation (its one-step and
//! free-run test RRSE, computed once per model by `validated`); each
//! horizon between them is computed a part of the test part at a time
//! (`horizon::parts`, about [`BUDGET`] model evaluations each: `k` per
//! instant), a piece of the page's queue per part (`per_model`), the
//! squared errors added up and the RRSE taken once all are in.

use std::ops::Range;
use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::ident::ModelFile;
use crate::engine::validation::horizon::{DEFAULT_HORIZONS, Horizon, HorizonRrse, parts, sse_part};
use crate::engine::validation::metrics::rrse_of_sse;
use crate::page::figures::{Block, horizon_blocks};
use crate::ui::components::per_model::{PerModel, key_of, model_key};
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::{AppState, TrainedModel};

/// Model evaluations a piece computes at most (about): a few ms at 1×.
const BUDGET: usize = 20_000;

/// `Σ (y - ŷ)²` of `m`'s predictions at `h` over the instants `part` of
/// its validation data's test part.
fn sse_of(m: &TrainedModel, h: Horizon, part: Range<usize>) -> Option<f64> {
    let data = m.validation_data.clone()?;
    let file = ModelFile::from_json(&m.file_json).ok()?;
    let (u, y) = (data.column(&file.meta.input)?, data.column(&m.output)?);
    Some(sse_part(&file.model, u, y, h, part))
}

/// The test part of a validated model's record (where its evaluation's
/// test figures are measured).
fn test_of(m: &TrainedModel) -> Option<Range<usize>> {
    let n = m.validation_data.as_ref()?.len();
    let tested = m.evaluation.as_ref()?.test.osa.n;
    Some(n.saturating_sub(tested)..n)
}

/// What the chart and the table show: the curves of the models whose every
/// horizon is in, and how many parts are still to compute.
struct Curves {
    curves: Vec<(String, HorizonRrse)>,
    pending: usize,
}

/// The horizons strictly between one step and the free run (their ends
/// are the model's evaluation).
fn between() -> impl Iterator<Item = Horizon> {
    DEFAULT_HORIZONS
        .into_iter()
        .filter(|h| !matches!(h, Horizon::Steps(1) | Horizon::Free))
}

fn curves(state: AppState, kept: PerModel) -> Curves {
    let models: Vec<(Arc<TrainedModel>, Range<usize>)> = state.models.with(|ms| {
        ms.iter()
            .filter_map(|m| Some((m.clone(), test_of(m)?)))
            .collect()
    });
    let (mut keys, mut items) = (Vec::new(), Vec::new());
    for (m, test) in &models {
        let Some(key) = m.validation_data.as_deref().map(|d| model_key(m, d)) else {
            continue;
        };
        for h in between() {
            for (i, part) in parts(test.clone(), h, BUDGET).into_iter().enumerate() {
                // A model on its record, at one horizon, one part of its test part.
                keys.push(key_of((key, h, i)));
                items.push((m.clone(), h, part));
            }
        }
    }
    let g = kept.gather(keys, move |i| {
        let (m, h, part) = &items[i];
        sse_of(m, *h, part.clone())
    });
    let mut sse = g.figures.into_iter();
    let mut out = Vec::new();
    for (m, test) in &models {
        let (Some(e), Some(data)) = (m.evaluation.as_ref(), m.validation_data.as_ref()) else {
            continue;
        };
        let Some(y) = data.column(&m.output) else {
            continue;
        };
        let y = &y[test.start.min(y.len())..test.end.min(y.len())];
        let mut row = Vec::with_capacity(DEFAULT_HORIZONS.len());
        let mut complete = true;
        for h in DEFAULT_HORIZONS {
            let v = match h {
                Horizon::Steps(1) => Some(e.test.osa.rrse),
                Horizon::Free => Some(e.test.mpo.rrse),
                _ => {
                    // Every part taken from the iterator, complete or not.
                    let ps: Vec<Option<f64>> = (0..parts(test.clone(), h, BUDGET).len())
                        .map(|_| sse.next().flatten().map(|s| *s))
                        .collect();
                    ps.into_iter()
                        .sum::<Option<f64>>()
                        .map(|s| rrse_of_sse(y, s))
                }
            };
            match v {
                Some(v) => row.push((h, v)),
                None => complete = false,
            }
        }
        if complete {
            out.push((m.name.clone(), HorizonRrse(row)));
        }
    }
    Curves {
        curves: out,
        pending: g.pending,
    }
}

/// x of a horizon on the chart: `log10 k`, the free run one decade past 50.
fn x_of(h: Horizon) -> f64 {
    match h {
        Horizon::Steps(k) => (k as f64).log10(),
        Horizon::Free => 50f64.log10() + 1.0,
    }
}

/// "Error against horizon"'s values (beside the chart) and its chart.
pub fn horizon_figures(state: AppState, kept: PerModel) -> (Vec<Block>, Option<LinePlot>) {
    let c = curves(state, kept);
    (
        horizon_blocks(&c.curves, c.pending),
        horizon_plot(&c.curves),
    )
}

/// The chart: a line per model over the horizons (`None` without models).
fn horizon_plot(cs: &[(String, HorizonRrse)]) -> Option<LinePlot> {
    (!cs.is_empty()).then(|| LinePlot {
        title: "Test RRSE against prediction horizon".into(),
        x_label: "Horizon (steps, log scale; last: free run)".into(),
        y_label: "Test RRSE (log)".into(),
        lines: cs
            .iter()
            .enumerate()
            .map(|(k, (n, c))| {
                Line::new(
                    n.clone(),
                    c.0.iter().map(|(h, v)| (x_of(*h), *v)).collect(),
                    PALETTE[k % PALETTE.len()],
                )
            })
            .collect(),
        log_y: true,
        // Every horizon marked and named at the top; the axis's own numbers
        // (log10 of the steps) would read as horizons, so none are drawn.
        x_numbers_hidden: true,
        markers: DEFAULT_HORIZONS
            .iter()
            .map(|h| {
                let name = match h {
                    Horizon::Steps(k) => format!(" {k}"),
                    Horizon::Free => "free run".to_string(),
                };
                (x_of(*h), name)
            })
            .collect(),
        x_range: Some((-0.1, x_of(Horizon::Free) + 0.1)),
        legend_lower_left: false,
        ..Default::default()
    })
}
