//! The Validation section's "Model frequency response" (issue 27): every
//! model of the selected model's output and data set over the
//! nonparametric estimate `H = Pyu/Puu` of the data, magnitude and phase,
//! with the band where the coherence is below [`COHERENCE_BAND`] shaded
//! (there the estimate is not to be trusted, and neither is a model's
//! agreement with it). A linear model draws its transfer function
//! `B/A` (`ident::arx::frf`, with its ±1.96 SE band for the selected model
//! where its covariance is known); a network has none, so it draws the
//! response of its free run to the data, `H = Pŷu/Puu` (the same Welch
//! estimate with its free-run output in place of the measured one).
//!
//! The estimate and each model's curve are computed in pieces of the
//! page's queue of their own (`per_model`) and kept, so the chart fills in
//! a model at a time; the Welch estimates are kept per record too
//! (`ui::memo_cache`).

use std::f64::consts::PI;
use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;
use rustfft::num_complex::Complex;

use crate::engine::data::{in_sentence, signal_label};
use crate::engine::ident::arx::frf::{arx_magnitude_se, arx_response};
use crate::engine::ident::{AnyModel, ModelFile};
use crate::engine::signal::frf::{FrequencyResponse, low_coherence_bands};
use crate::engine::signal::spectrum::magnitude_db;
use crate::page::figures::{Block, COHERENCE_BAND, ResponseCard, bands_text, response_blocks};
use crate::ui::components::analysis::{estimate, estimate_of, input_of};
use crate::ui::components::per_model::{PerModel, key_of, model_key};
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::{AppState, TrainedModel};

/// One curve: a label and its complex response per frequency.
#[derive(Clone, Debug, PartialEq)]
struct Curve {
    label: String,
    h: Vec<Complex<f64>>,
}

/// What the two charts show.
#[derive(Clone, Debug, PartialEq)]
struct Responses {
    title: String,
    freqs: Vec<f64>,
    estimate: Vec<Complex<f64>>,
    /// The selected model first.
    models: Vec<Curve>,
    /// `±1.96 SE` of the selected linear model's magnitude (linear units).
    band: Option<Vec<f64>>,
    shaded: Vec<(f64, f64)>,
}

/// A model's curve over `freqs` (the estimate's, DC left out) and, for a
/// linear model whose coefficients' covariance is known, its `±1.96 SE`
/// band; `None` when it has none (a network not yet validated).
fn curve(m: &TrainedModel, freqs: &[f64], dt: f64) -> Option<(Curve, Option<Vec<f64>>)> {
    let file = ModelFile::from_json(&m.file_json).ok()?;
    match &file.model {
        AnyModel::Arx(a) => {
            let band = m
                .evaluation
                .as_ref()
                .and_then(|e| e.coefficients.as_ref())
                .map(|c| arx_magnitude_se(a, &c.covariance, freqs, dt));
            let h = arx_response(a, freqs, dt);
            Some((
                Curve {
                    label: m.name.clone(),
                    h,
                },
                band,
            ))
        }
        _ => {
            let e = m.evaluation.as_ref()?;
            let data = m.validation_data.as_ref()?;
            let u = data.column(&file.meta.input)?;
            let r = estimate_of(u, &e.mpo, dt)?;
            let diverged = if e.mpo_diverged { ", diverged" } else { "" };
            Some((
                Curve {
                    label: format!("{} (its free run{diverged})", m.name),
                    h: r.h[1..].to_vec(),
                },
                None,
            ))
        }
    }
}

/// What is computed a piece at a time: the estimate, each model's curve.
#[derive(Clone, Copy)]
pub struct Pieces {
    estimate: PerModel,
    curves: PerModel,
}

impl Pieces {
    pub fn new() -> Self {
        Pieces {
            estimate: PerModel::new("Frequency response estimate"),
            curves: PerModel::new("Model frequency response"),
        }
    }
}

/// The charts' figures, or how many pieces are still to compute.
fn responses(
    state: AppState,
    selected: Option<Arc<TrainedModel>>,
    pieces: Pieces,
) -> Option<Result<Responses, usize>> {
    let sel = selected?;
    let data = sel.validation_data.clone()?;
    if sel.evaluation.is_none() {
        // Being validated (a restored model): its curve waits for it.
        return Some(Err(1));
    }
    let input = input_of(&data, &sel.output)?.to_string();
    if input == sel.output {
        return None;
    }
    let key = key_of((&data.source, data.len(), &input, &sel.output));
    let (d, i, o) = (data.clone(), input.clone(), sel.output.clone());
    let est = pieces
        .estimate
        .gather(vec![key], move |_| estimate(&d, &i, &o));
    if est.pending > 0 {
        return Some(Err(est.pending));
    }
    let est: Rc<Rc<FrequencyResponse>> = est.figures.into_iter().next().flatten()?;
    let dt = data.sample_period;
    // Skip DC: the mean is removed per segment, so its bin is meaningless.
    let freqs = est.freqs[1..].to_vec();
    // Validated models only: a curve is kept once computed, and a
    // network's is its free run's.
    let same = |m: &TrainedModel| {
        m.output == sel.output
            && m.evaluation.is_some()
            && m.validation_data.as_ref().is_some_and(|d| {
                d.source == data.source && d.len() == data.len() && d.sample_period == dt
            })
    };
    let mut models: Vec<Arc<TrainedModel>> = state.models.with(|ms| {
        ms.iter()
            .filter(|m| m.id != sel.id && same(m))
            .cloned()
            .collect()
    });
    models.insert(0, sel.clone());
    let keys = models.iter().map(|m| model_key(m, &data)).collect();
    let f = freqs.clone();
    let got = pieces
        .curves
        .gather(keys, move |i| curve(&models[i], &f, dt));
    if got.pending > 0 {
        return Some(Err(got.pending));
    }
    let mut band = None;
    let mut curves = Vec::new();
    for (k, c) in got.figures.into_iter().enumerate() {
        let Some(c) = c else { continue };
        let (c, b): &(Curve, Option<Vec<f64>>) = &c;
        if k == 0 {
            band = b.clone();
        }
        curves.push(c.clone());
    }
    let against = if input == "torque" { "torque" } else { &input };
    Some(Ok(Responses {
        title: format!("{} / {against}", in_sentence(signal_label(&sel.output))),
        shaded: low_coherence_bands(&est.freqs, &est.coherence, COHERENCE_BAND, 1),
        estimate: est.h[1..].to_vec(),
        freqs,
        models: curves,
        band,
    }))
}

/// Phase in degrees, wrapped to `(-180, 180]`.
fn degrees(h: &Complex<f64>) -> f64 {
    h.im.atan2(h.re) * 180.0 / PI
}

/// One of the card's two charts: the magnitude in dB (with the selected
/// linear model's `±1.96 SE` band), or with `phase` the phase in degrees.
fn response_plot(r: &Responses, phase: bool) -> LinePlot {
    let value = |h: &Complex<f64>| {
        if phase {
            degrees(h)
        } else {
            magnitude_db(h.norm())
        }
    };
    let curve = |h: &[Complex<f64>]| -> Vec<(f64, f64)> {
        r.freqs.iter().zip(h).map(|(f, h)| (*f, value(h))).collect()
    };
    let first = if phase {
        "estimate"
    } else {
        "estimate H = Pyu/Puu"
    };
    let mut lines = vec![Line::new(first, curve(&r.estimate), PALETTE[0])];
    for (k, c) in r.models.iter().enumerate() {
        lines.push(Line::new(c.label.clone(), curve(&c.h), model_colour(k)));
    }
    if let (false, Some(se), Some(first)) = (phase, &r.band, r.models.first()) {
        for (sign, label) in [(1.0, "±1.96 SE"), (-1.0, "")] {
            lines.push(Line::new(
                label,
                r.freqs
                    .iter()
                    .zip(&first.h)
                    .zip(se)
                    .map(|((f, h), s)| (*f, h.norm() + sign * 1.96 * s))
                    .filter(|(_, v)| *v > 0.0)
                    .map(|(f, v)| (f, magnitude_db(v)))
                    .collect(),
                PALETTE[6],
            ));
        }
    }
    let (what, y_label) = if phase {
        ("phase", "Phase (degrees)")
    } else {
        ("magnitude", "|H| (dB)")
    };
    LinePlot {
        title: format!("Frequency response: {} ({what})", r.title),
        x_label: "Frequency (Hz)".into(),
        y_label: y_label.into(),
        lines,
        y_range: phase.then_some((-200.0, 200.0)),
        shaded: r.shaded.clone(),
        shaded_label: format!("coherence < {COHERENCE_BAND}"),
        notes: vec![bands_text(&r.shaded)],
        legend_lower_left: phase,
        ..Default::default()
    }
}

/// The models' colours, after the estimate's.
fn model_colour(k: usize) -> plotters::style::RGBColor {
    PALETTE[[1, 2, 3, 5, 4][k % 5]]
}

/// The card's notes and its two charts (magnitude, phase).
pub fn response_figures(
    state: AppState,
    selected: Option<Arc<TrainedModel>>,
    pieces: Pieces,
) -> (Vec<Block>, Option<LinePlot>, Option<LinePlot>) {
    let Some(m) = selected.clone() else {
        return (response_blocks(ResponseCard::NoModel), None, None);
    };
    match responses(state, selected, pieces) {
        Some(Ok(r)) => {
            let output = in_sentence(signal_label(&m.output));
            let lines: Vec<String> = r.models.iter().map(|c| c.label.clone()).collect();
            let blocks = response_blocks(ResponseCard::Drawn {
                output: &output,
                lines: &lines,
                shaded: &r.shaded,
            });
            (
                blocks,
                Some(response_plot(&r, false)),
                Some(response_plot(&r, true)),
            )
        }
        Some(Err(pending)) => (
            response_blocks(ResponseCard::Computing(pending)),
            None,
            None,
        ),
        None => {
            let why = if m.validation_data.is_none() {
                "no data to estimate it from"
            } else {
                "the output is the input, or the record is too short for a spectrum"
            };
            let name = &m.name;
            (
                response_blocks(ResponseCard::None { name, why }),
                None,
                None,
            )
        }
    }
}
