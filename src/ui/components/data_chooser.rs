//! The data chooser of the NN and GA sections: the data set (the current
//! one, or "Generate data set": a composite-PRBS run of the form's arm),
//! the input and output columns and the estimation fraction
//! ([`DataChoice`], [`DataChooser`]), and the problem they make.

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::signal_label;
use crate::engine::ident::input::split_index;
use crate::engine::signal::ExcitationKind;
use crate::engine::sim::simulate::Simulation;
use crate::page::data::DataRows;
use crate::ui::components::charts::period_text;
use crate::ui::components::fields::{NumberSetting, field_of, kept_choice, kept_number};
use crate::ui::components::models::Problem;
use crate::ui::runs::run_sliced;
use crate::ui::state::AppState;

/// The three model outputs of the seed's GUIs.
pub const MODEL_OUTPUTS: [&str; 3] = ["hub_angle", "hub_velocity", "end_acceleration"];

/// Data-set choice shared by the NN and GA sections.
#[derive(Clone, Copy)]
pub struct DataChoice {
    pub input: RwSignal<String>,
    pub output: RwSignal<String>,
    /// Counts the user's picks of the output (not restores of a kept one).
    pub output_picked: RwSignal<u32>,
    pub fraction: NumberSetting,
    pub duration: NumberSetting,
}

impl DataChoice {
    /// The choice of a section, bound to its rows (kept under
    /// `section.data.*`).
    pub fn kept(state: AppState, rows: &'static DataRows) -> Self {
        DataChoice {
            input: kept_choice(state, &rows.input),
            output: kept_choice(state, &rows.output),
            output_picked: RwSignal::new(0),
            fraction: kept_number(state, &rows.fraction),
            duration: kept_number(state, &rows.duration),
        }
    }

    /// The problem to identify, or why there is none.
    pub fn problem(&self, state: AppState) -> Result<Problem, String> {
        let data = state
            .data
            .get()
            .ok_or("no data yet: simulate, generate a data set or import one")?;
        let fraction = self.fraction.value()?;
        let input = self.input.get();
        let output = self.output.get();
        if data.column(&input).is_none() {
            return Err(format!("the data have no column '{input}'"));
        }
        if data.column(&output).is_none() {
            return Err(format!("the data have no column '{output}'"));
        }
        if input == output {
            return Err("the input and output columns must differ".into());
        }
        let split = split_index(data.len(), fraction);
        Ok(Problem {
            data,
            input,
            output,
            split,
        })
    }
}

/// "Generate data set": an open-loop FD run of the form's arm with composite
/// PRBS torque over `duration` seconds, at the form's sample period, run in
/// slices like "Simulate" ([`run_sliced`]); `report` gets the outcome
/// (`true` for a failure).
pub fn generate_data_set(
    state: AppState,
    duration: f64,
    report: impl Fn(bool, String) + Copy + 'static,
) -> Result<(), String> {
    let mut setup = state
        .setup
        .get_untracked()
        .map_err(|_| "fix the Simulation fields first".to_string())?;
    setup.sim.duration = duration;
    setup.excitation.kind = ExcitationKind::Prbs;
    if setup.sim.sample_period == 0.0 {
        return Err("set a sample period (s) in the Simulation section: identification needs resampled data".into());
    }
    let done = move |sim: Simulation, ms: f64| {
        let msg = format!(
            "Generated {} samples ({} s of composite PRBS at {} s) in {:.0} ms.",
            sim.data.len(),
            duration,
            setup.sim.sample_period,
            ms
        );
        state.data.set(Some(Arc::new(sim.data.clone())));
        state.data_imported.set(false);
        state.simulation.set(Some(Arc::new(sim)));
        report(false, msg);
    };
    if run_sliced(state, &setup, done, move |e| report(true, e)) {
        report(
            false,
            "Generating… (Cancel simulation in the Simulation section stops it)".into(),
        );
    }
    Ok(())
}

/// Data source, input/output columns and the estimation split.
#[component]
pub fn DataChooser(choice: DataChoice) -> impl IntoView {
    let state = expect_context::<AppState>();
    let message = RwSignal::new(None::<(bool, String)>);
    let columns = Memo::new(move |_| {
        state
            .data
            .with(|d| d.as_ref().map(|d| d.names.clone()).unwrap_or_default())
    });
    let outputs = move || {
        let cols = columns.get();
        if state.data_imported.get() {
            cols.into_iter()
                .filter(|c| *c != choice.input.get())
                .collect::<Vec<_>>()
        } else {
            MODEL_OUTPUTS
                .iter()
                .map(|s| s.to_string())
                .filter(|s| cols.contains(s))
                .collect()
        }
    };
    // A choice the data set lacks (the default "torque" after importing a
    // headerless table, whose columns are column1, column2, …) follows the
    // data, so the job uses what the selects show: torque if present, else
    // the first column other than time; the output likewise.
    Effect::new(move |_| {
        let cols = columns.get();
        if cols.is_empty() {
            return;
        }
        if !cols.contains(&choice.input.get()) {
            let fallback = cols
                .iter()
                .find(|c| *c == "torque")
                .or_else(|| cols.iter().find(|c| *c != "t"));
            if let Some(c) = fallback {
                choice.input.set(c.clone());
            }
            return;
        }
        let outs = outputs();
        if let Some(first) = outs.first()
            && !outs.contains(&choice.output.get())
        {
            choice.output.set(first.clone());
        }
    });
    let report = move |failed: bool, text: String| message.set(Some((failed, text)));
    let generate = move |_| {
        if let Err(e) = choice
            .duration
            .value()
            .and_then(|d| generate_data_set(state, d, report))
        {
            report(true, e);
        }
    };
    view! {
        <fieldset>
            <legend>"Data set"</legend>
            <p class="muted">{move || state.data.with(|d| d.as_ref().map_or_else(
                || "No data yet.".to_string(),
                |d| format!("{} · {} samples at {} s", d.source, d.len(), period_text(d.sample_period))))}</p>
            {field_of(choice.duration, "data-duration")}
            <div class="actions">
                <button on:click=generate disabled=move || state.setup.with(|s| s.is_err())>"Generate data set"</button>
            </div>
            {move || message.get().map(|(err, m)| view! { <p role="alert" class:error-text=err>{m}</p> })}
            <div class="field">
                <label for="input-column">"Input column"</label>
                <select id="input-column" on:change=move |ev| choice.input.set(event_target_value(&ev))>
                    {move || columns.get().into_iter().map(|c| {
                        let sel = c == choice.input.get();
                        view! { <option value=c.clone() selected=sel>{signal_label(&c)}</option> }
                    }).collect_view()}
                </select>
            </div>
            <div class="field">
                <label for="model-output">"Model output"</label>
                <select id="model-output" on:change=move |ev| {
                    choice.output.set(event_target_value(&ev));
                    choice.output_picked.update(|n| *n += 1);
                }>
                    {move || outputs().into_iter().map(|c| {
                        let sel = c == choice.output.get();
                        view! { <option value=c.clone() selected=sel>{signal_label(&c)}</option> }
                    }).collect_view()}
                </select>
            </div>
            {field_of(choice.fraction, "estimation-fraction")}
        </fieldset>
    }
}
