//! The Validation section (the seed's NN and GA validation GUIs): actual
//! against predicted (OSA or MPO), the error, spectra compared, the SSE
//! history, the five correlation tests with their 95 % bands and the
//! calibrated verdict (its rule and level stated in one line), and a table
//! comparing every model trained so far (with an ARX model's coefficients
//! and their standard errors); every model's frequency response and error
//! against horizon (`components::validation_figures`).

use leptos::prelude::*;

use crate::engine::data::signal_label;
use crate::engine::ident::{AnyModel, Method, ModelFile};
use crate::engine::model::predict::k_step_ahead;
use crate::engine::signal::spectrum::power_db;
use crate::engine::signal::stats::stats;
use crate::engine::validation::metrics::metrics;
use crate::engine::validation::{Correlation, LEVEL, RULE};
use crate::page::chart_figures::number;
use crate::page::view::{self as rows, Prediction};
use crate::ui::chart::Chart;
use crate::ui::components::charts::psd;
use crate::ui::components::data_chooser::MODEL_OUTPUTS;
use crate::ui::components::fields::{field_of, kept_choice, kept_number};
use crate::ui::components::validation_figures::ValidationFigures;
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::scheduler::Later;
use crate::ui::state::{AppState, TrainedModel};

/// What the plots of one model show: actual and predicted output, the
/// sample period and where the test part starts.
struct Shown {
    y: Vec<f64>,
    yhat: Vec<f64>,
    dt: f64,
    split: usize,
}

/// The model of a trained model's file (for k-step predictions and the
/// frequency response), with its input column.
fn model_of(m: &TrainedModel) -> Option<(AnyModel, String)> {
    let file = ModelFile::from_json(&m.file_json).ok()?;
    Some((file.model, file.meta.input))
}

#[component]
pub fn ValidationPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let prediction = kept_choice::<Prediction>(state, &rows::PREDICTION);
    let horizon = kept_number(state, &rows::HORIZON);
    let selected = Memo::new(move |_| {
        let id = state.selected_model.get();
        state.models.with(|ms| {
            id.and_then(|id| ms.iter().find(|m| m.id == id).cloned())
                .or_else(|| ms.last().cloned())
        })
    });
    // k steps ahead, computed when chosen: O(N·k) model evaluations.
    let k_step = Memo::new(move |_| {
        if prediction.get() != Prediction::KStep {
            return None;
        }
        let k = horizon.value().ok()? as usize;
        let m = selected.get()?;
        let data = m.validation_data.clone()?;
        let (model, input) = model_of(&m)?;
        let (u, y) = (data.column(&input)?, data.column(&m.output)?);
        Some(k_step_ahead(&model, u, y, k))
    });
    let series = move |m: &TrainedModel| -> Option<Shown> {
        // The data the evaluation was computed on, never whatever is
        // loaded now (another import would not match the predictions).
        let e = m.evaluation.clone()?;
        let data = m.validation_data.clone()?;
        let y = data.column(&m.output)?.to_vec();
        let yhat = match prediction.get() {
            Prediction::Osa => e.osa.clone(),
            Prediction::Mpo => e.mpo.clone(),
            Prediction::KStep => k_step.get()?,
        };
        Some(Shown {
            y,
            yhat,
            dt: data.sample_period,
            split: e.split,
        })
    };
    let which = move || match prediction.get() {
        Prediction::Osa => "one-step-ahead".to_string(),
        Prediction::Mpo => "model predicted".to_string(),
        Prediction::KStep => format!("{}-step-ahead", horizon.text.get().trim()),
    };
    let actual_plot = Signal::derive(move || {
        let m = selected.get()?;
        let Shown { y, yhat, dt, split } = series(&m)?;
        // Normalised by the actual output's spread, as the seed's plots are.
        let s = stats(&y);
        let (mean, sd) = (s.mean, s.std.max(f64::MIN_POSITIVE));
        let norm = |v: &[f64]| {
            v.iter()
                .enumerate()
                .map(|(k, x)| (k as f64 * dt, (x - mean) / sd))
                .collect::<Vec<_>>()
        };
        Some(LinePlot {
            title: format!("{}: actual and {} output (normalised)", m.name, which()),
            x_label: "Time (s)".into(),
            y_label: format!("{} (normalised)", signal_label(&m.output)),
            lines: vec![
                Line::new("actual", norm(&y), PALETTE[0]),
                Line::new(which(), norm(&yhat), PALETTE[1]),
            ],
            markers: vec![(split as f64 * dt, " test part →".into())],
            notes: vec![format!(
                "Fit of the {} output on the test part: {} %",
                which(),
                number(
                    metrics(&y[split.min(y.len())..], &yhat[split.min(yhat.len())..]).fit_percent
                )
            )],
            ..Default::default()
        })
    });
    let error_plot = Signal::derive(move || {
        let m = selected.get()?;
        let Shown { y, yhat, dt, split } = series(&m)?;
        let pts = y
            .iter()
            .zip(&yhat)
            .enumerate()
            .map(|(k, (a, b))| (k as f64 * dt, a - b))
            .collect();
        Some(LinePlot {
            title: format!("Error of the {} output", which()),
            x_label: "Time (s)".into(),
            y_label: signal_label(&m.output),
            lines: vec![Line::new("", pts, PALETTE[2])],
            markers: vec![(split as f64 * dt, " test part →".into())],
            ..Default::default()
        })
    });
    let spectra_plot = Signal::derive(move || {
        let m = selected.get()?;
        let Shown { y, yhat, dt, .. } = series(&m)?;
        let db = |s: std::rc::Rc<crate::ui::components::charts::Psd>| {
            s.0.iter()
                .map(|&(f, p)| (f, power_db(p)))
                .collect::<Vec<_>>()
        };
        Some(LinePlot {
            title: format!("Spectra: actual and {} output", which()),
            x_label: "Frequency (Hz)".into(),
            y_label: "PSD (dB)".into(),
            lines: vec![
                Line::new("actual", db(psd(&y, dt)), PALETTE[0]),
                Line::new(which(), db(psd(&yhat, dt)), PALETTE[1]),
            ],
            ..Default::default()
        })
    });
    let history_plot = Signal::derive(move || {
        let m = selected.get()?;
        if m.history.is_empty() {
            return None;
        }
        Some(LinePlot {
            title: "Sum-squared error history".into(),
            x_label: if m.method == Method::Ga {
                "Generation".into()
            } else {
                "Epoch".into()
            },
            y_label: "SSE (log)".into(),
            lines: vec![Line::new(
                "",
                m.history
                    .iter()
                    .enumerate()
                    .map(|(i, v)| ((i + 1) as f64, *v))
                    .collect(),
                PALETTE[0],
            )],
            log_y: true,
            ..Default::default()
        })
    });
    let select_output = move |output: &'static str| {
        let id = state
            .models
            .with(|ms| ms.iter().rev().find(|m| m.output == output).map(|m| m.id));
        if id.is_some() {
            state.selected_model.set(id);
        }
    };
    view! {
        <section class="panel wide" aria-label="Validation">
            <div class="card">
                <div class="actions">
                    <label for="validation-model">"Model"</label>
                    <select id="validation-model" on:change=move |ev| state.selected_model.set(event_target_value(&ev).parse().ok())>
                        {move || {
                            let sel = selected.get().map(|m| m.id);
                            state.models.get().into_iter().map(|m| view! {
                                <option value=m.id.to_string() selected=sel == Some(m.id)>{format!("{} · {}", m.name, m.data_set)}</option>
                            }).collect_view()
                        }}
                    </select>
                    {MODEL_OUTPUTS.into_iter().map(|o| view! {
                        <button on:click=move |_| select_output(o)
                            aria-pressed=move || selected.get().is_some_and(|m| m.output == o).to_string()
                            disabled=move || state.models.with(|ms| !ms.iter().any(|m| m.output == o))>
                            {match o { "hub_angle" => "Hub angle", "hub_velocity" => "Hub velocity", _ => "End-point acceleration" }}
                        </button>
                    }).collect_view()}
                    <label for="prediction-kind">"Prediction"</label>
                    <select id="prediction-kind" on:change=move |ev| if let Ok(p) = event_target_value(&ev).parse() { prediction.set(p) }>
                        <option value=Prediction::Mpo.key() selected=move || prediction.get() == Prediction::Mpo>{Prediction::Mpo.label()}</option>
                        <option value=Prediction::Osa.key() selected=move || prediction.get() == Prediction::Osa>{Prediction::Osa.label()}</option>
                        <option value=Prediction::KStep.key() selected=move || prediction.get() == Prediction::KStep>{Prediction::KStep.label()}</option>
                    </select>
                    {move || (prediction.get() == Prediction::KStep).then(|| view! { {field_of(horizon, "validation-horizon")} })}
                </div>
                {move || if state.models.with(|m| m.is_empty()) {
                    Some(view! { <p class="muted">"No model yet: train a network (NN model) or run the GA (GA model)."</p> })
                } else { None }}
                {move || selected.get().map(|m| match &m.validation_data {
                    None => view! { <p class="error-text">{format!("{} was identified on {}, which is not loaded (no loaded data set has its input and output columns): load or generate matching data to validate it.", m.name, m.data_set)}</p> }.into_any(),
                    Some(d) if d.display_name() == m.data_set => view! { <p class="muted">{format!("Validated on its own data set: {}.", m.data_set)}</p> }.into_any(),
                    Some(d) => view! { <p class="error-text">{format!("Identified on {}; validated on the loaded data set {}, which is another one.", m.data_set, d.display_name())}</p> }.into_any(),
                })}
            </div>
            // Each chart mounted in a task of its own (then drawn in another):
            // the section's first open was one task of half a second at 4×
            // CPU slowdown (docs/performance.md).
            <div class="grid2">
                <div class="card"><Later what="Actual and predicted"><Chart label="Actual and predicted" plot=actual_plot file="actual-predicted"/></Later></div>
                <div class="card"><Later what="Prediction error"><Chart label="Prediction error" plot=error_plot file="prediction-error"/></Later></div>
                <div class="card"><Later what="Spectra compared"><Chart label="Spectra compared" plot=spectra_plot file="spectra-compared" zoom=true/></Later></div>
                <div class="card"><Later what="SSE history"><Chart label="SSE history" plot=history_plot file="sse-history"/></Later></div>
            </div>
            <ValidationFigures selected=selected/>
            <div class="card">
                <h2>"Correlation tests (test part, one-step-ahead residuals, 95 % bands)"</h2>
                <p aria-label="Correlation verdict">{move || {
                    let verdict = selected.get().and_then(|m| m.evaluation.clone()).map(|e| {
                        let ok = e.correlations.iter().all(|c| c.passed);
                        format!(": this model {}", if ok { "passes" } else { "is rejected" })
                    }).unwrap_or_default();
                    format!("Verdict: {RULE}, family-wise level {:.0} %{verdict}. The plots show the raw correlations; a lag outside its band is not by itself a failure.", 100.0 * LEVEL)
                }}</p>
                <div class="grid3">
                    {(0..5).map(|i| {
                        let plot = Signal::derive(move || {
                            let e = selected.get()?.evaluation.clone()?;
                            let c = e.correlations.get(i)?;
                            Some(LinePlot {
                                title: format!("{} {}", c.test.label(), verdict(c)),
                                x_label: "Lag".into(),
                                y_label: "Normalised correlation".into(),
                                lines: vec![Line { label: String::new(), points: c.lags.iter().zip(&c.values).map(|(l, v)| (*l as f64, *v)).collect(), color: PALETTE[0], stems: true }],
                                band: Some(c.band),
                                y_range: Some((-1.0, 1.0)),
                                ..Default::default()
                            })
                        });
                        let label = ["φee correlation", "φue correlation", "φu²e correlation", "φu²e² correlation", "φe(eu) correlation"][i];
                        view! { <div><Later what=label><Chart label=label plot=plot file=format!("correlation-{}", i + 1) width=460 height=320 zoom=false/></Later></div> }
                    }).collect_view()}
                </div>
            </div>
            <div class="card">
                <h2>"All models"</h2>
                <ModelTable/>
            </div>
        </section>
    }
}

/// A correlation plot's verdict: "✓ p = 0.42", "✗ p = 1.2e-5", "n/a …".
fn verdict(c: &Correlation) -> String {
    if !c.applicable {
        "n/a: u² ∝ u for a two-level input".into()
    } else {
        format!(
            "{} p = {}",
            if c.passed { "✓" } else { "✗" },
            p_text(c.p_value)
        )
    }
}

/// A p-value in three figures (small ones in exponent form).
fn p_text(p: f64) -> String {
    if p >= 0.001 {
        format!("{p:.3}")
    } else {
        format!("{p:.1e}")
    }
}

#[component]
fn ModelTable() -> impl IntoView {
    let state = expect_context::<AppState>();
    let pct = |v: f64| format!("{v:.1}");
    view! {
        <table class="data" aria-label="Model comparison">
            <thead><tr>
                <th>"Model"</th><th>"Data set"</th><th>"Output"</th><th>"Train fit % (1 step)"</th><th>"Train fit % (free run)"</th>
                <th>"Test fit % (1 step)"</th><th>"Test fit % (free run)"</th><th>"Test RRSE (free run)"</th><th>"Test MSE (free run)"</th>
                <th>"φee"</th><th>"φue"</th><th>"φu²e"</th><th>"φu²e²"</th><th>"φe(eu)"</th><th>"ARX coefficients ± SE"</th><th>"Time (ms)"</th><th>"max |pole|"</th>
            </tr></thead>
            <tbody>
                // A row per model, each built in a task of its own, the newest
                // model's first; a model joining adds its row only (keyed by
                // the model's value too: one re-validated on other data is
                // another row).
                <For each=move || state.models.get() key=|m| (m.id, std::sync::Arc::as_ptr(m) as usize) let:m>
                    <Later what="the model table" first=true>{
                    let m = m.clone();
                    let cells = m.evaluation.as_ref().map(|e| {
                        let verdicts = e.correlations.iter().map(|c| view! {
                            <td class=if !c.applicable { "" } else if c.passed { "pass" } else { "fail" }>{if c.applicable { format!("{} p={}", if c.passed { "pass" } else { "fail" }, p_text(c.p_value)) } else { "n/a".to_string() }}</td>
                        }).collect_view();
                        let coefficients = e.coefficients.as_ref().map(|ce| {
                            let names = (1..=ce.a.len()).map(|k| format!("a{k}")).chain((1..=ce.b.len()).map(|k| format!("b{k}")));
                            let lines = names.zip(ce.a.iter().chain(&ce.b).zip(ce.a_se.iter().chain(&ce.b_se)))
                                .map(|(n, (v, se))| format!("{n} {v:.4e} ± {se:.1e}"))
                                .collect::<Vec<_>>().join("\n");
                            view! { <details><summary>{format!("{} ± SE", ce.a.len() + ce.b.len())}</summary><pre>{lines}</pre></details> }
                        });
                        view! {
                            <td>{pct(e.train.osa.fit_percent)}</td><td>{pct(e.train.mpo.fit_percent)}</td>
                            <td>{pct(e.test.osa.fit_percent)}</td><td>{pct(e.test.mpo.fit_percent)}{e.mpo_diverged.then_some(" (diverged)")}</td>
                            <td>{format!("{:.4}", e.test.mpo.rrse)}</td><td>{format!("{:.3e}", e.test.mpo.mse)}</td>
                            {verdicts}
                            <td>{coefficients}</td>
                        }
                    });
                    view! { <tr>
                        <td>{m.name.clone()}</td><td>{m.data_set.clone()}</td><td>{signal_label(&m.output)}</td>
                        {cells}
                        {(m.evaluation.is_none() && m.validation_data.is_some()).then(|| view! { <td colspan="12" class="muted">"being validated…"</td> })}
                        <td>{if m.train_ms > 0.0 { format!("{:.0}", m.train_ms) } else { "–".into() }}</td>
                        <td>{crate::ui::components::models::max_pole_text(&m)}</td>
                    </tr> }
                    }</Later>
                </For>
            </tbody>
        </table>
    }
}
