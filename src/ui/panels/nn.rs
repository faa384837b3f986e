//! The NN model section (the seed's NN Modeling GUI): data set, NARX lags,
//! MLP (3, 4 or 5 layers, neurons and activation per layer, trainer) or RBF
//! network, "Train network" in the worker with a live SSE curve, Cancel,
//! model export/import and the way on to validation.

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::signal_label;
use crate::engine::ident::settings::{LAG_FIELDS, MLP_FIELDS, NEURONS, RBF_FIELDS, field};
use crate::engine::ident::{
    Activation, CentreSelection, InitKind, MlpConfig, RbfConfig, Selection, TrainerKind, Training,
};
use crate::engine::jobs::JobKind;
use crate::engine::model::Lags;
use crate::engine::signal::ExcitationKind;
use crate::engine::simulate::Simulation;
use crate::ui::components::charts::period_text;
use crate::ui::components::fields::{NumberSetting, SettingField, keep_choice, keep_text};
use crate::ui::panels::models::{self, JobView, Problem, Slot};
use crate::ui::panels::simulation::run_sliced;
use crate::ui::state::{AppState, Tab};

/// The three model outputs of the seed's GUIs.
pub const MODEL_OUTPUTS: [&str; 3] = ["hub_angle", "hub_velocity", "end_acceleration"];

/// ny = nu adequate to the modes in band of each simulated output at the
/// default 5 ms sample period (least squares reaches 99 % free-run fit).
pub fn recommended_lags(output: &str) -> Option<usize> {
    match output {
        "end_acceleration" | "end_deflection" | "end_displacement" => Some(10),
        "hub_velocity" | "hub_acceleration" | "end_velocity" => Some(12),
        "hub_angle" => Some(16),
        _ => None,
    }
}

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
    pub fn new() -> Self {
        DataChoice {
            input: RwSignal::new("torque".into()),
            output: RwSignal::new("end_acceleration".into()),
            output_picked: RwSignal::new(0),
            fraction: NumberSetting::new("Estimation fraction", "", 0.5, 0.1, 0.9, false),
            duration: NumberSetting::new("Data duration", "s", 15.0, 0.5, 120.0, false),
        }
    }

    /// This choice, kept under `section.data.*` (see [`keep_text`]).
    pub fn kept(self, state: AppState, section: &str) -> Self {
        keep_choice(state, format!("{section}.data.input"), self.input);
        keep_choice(state, format!("{section}.data.output"), self.output);
        keep_text(
            state,
            format!("{section}.data.fraction"),
            self.fraction.text,
        );
        keep_text(
            state,
            format!("{section}.data.duration"),
            self.duration.text,
        );
        self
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
        let split = (data.len() as f64 * fraction).round() as usize;
        Ok(Problem {
            data,
            input,
            output,
            split,
        })
    }
}

impl Default for DataChoice {
    fn default() -> Self {
        Self::new()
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
            <SettingField setting=choice.duration id="data-duration"/>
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
            <SettingField setting=choice.fraction id="estimation-fraction"/>
        </fieldset>
    }
}

#[derive(Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
enum NetKind {
    Mlp,
    Rbf,
}

#[component]
pub fn NnPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let choice = DataChoice::new().kept(state, "nn");
    let defaults = MlpConfig::default();
    // Lags adequate to the modes in band for each simulated output (two poles
    // per in-band mode, two for the rigid body, some for the anti-alias
    // filter; measured in tests/integration/identification.rs): the first
    // values, and the new ones whenever the user picks another output (not
    // when a kept or imported choice is restored, which brings its own lags).
    let start = choice.output.with_untracked(|o| recommended_lags(o));
    let lag = |key: &str| NumberSetting::of(field(LAG_FIELDS, key));
    let recommended = |s: NumberSetting| {
        if let Some(k) = start {
            s.text.set(k.to_string());
        }
        s
    };
    let ny = recommended(lag("ny")).kept(state, "nn.ny");
    let nu = recommended(lag("nu")).kept(state, "nn.nu");
    Effect::new(move |previous: Option<u32>| {
        let picks = choice.output_picked.get();
        if previous.is_some_and(|p| p != picks)
            && let Some(k) = choice.output.with_untracked(|o| recommended_lags(o))
        {
            ny.text.set(k.to_string());
            nu.text.set(k.to_string());
        }
        picks
    });
    let delay = lag("delay").kept(state, "nn.delay");
    // The MLP defaults are `MlpConfig::default()`, run by `MlpFit`: 5 tanh
    // neurons, LM, one-step then free-run training of the least-squares
    // start (also fine-tuned as a linear model) and 2 random starts, the
    // winner on the validation rows' free run, least squares as the floor.
    // With the recommended lags they free-run the default arm data better
    // than least squares (tests/integration/identification.rs).
    let kind = RwSignal::new(NetKind::Mlp);
    keep_choice(state, "nn.kind", kind);
    let layers = RwSignal::new(3usize);
    keep_choice(state, "nn.layers", layers);
    let neurons =
        [1, 2, 3].map(|i| NumberSetting::of(&NEURONS[i - 1]).kept(state, format!("nn.neurons{i}")));
    let activations = [
        RwSignal::new(Activation::Tanh),
        RwSignal::new(Activation::Tanh),
        RwSignal::new(Activation::Tanh),
    ];
    for (i, a) in activations.into_iter().enumerate() {
        keep_choice(state, format!("nn.activation{}", i + 1), a);
    }
    let trainer = RwSignal::new(defaults.trainer);
    keep_choice(state, "nn.trainer", trainer);
    let init = RwSignal::new(defaults.init);
    keep_choice(state, "nn.init", init);
    let selection_score = RwSignal::new(defaults.selection);
    keep_choice(state, "nn.selection", selection_score);
    let training = RwSignal::new(defaults.training);
    keep_choice(state, "nn.training", training);
    let mlp = |key: &str| NumberSetting::of(field(MLP_FIELDS, key));
    let starts = mlp("starts").kept(state, "nn.starts");
    let epochs = mlp("epochs").kept(state, "nn.epochs");
    let max_fail = mlp("max-fail").kept(state, "nn.max_fail");
    let seed = mlp("seed").kept(state, "nn.seed");
    let rbf_defaults = RbfConfig::default();
    let centres = NumberSetting::of(field(RBF_FIELDS, "centres")).kept(state, "nn.centres");
    let selection = RwSignal::new(rbf_defaults.selection);
    keep_choice(state, "nn.centre_selection", selection);
    let rbf_linear = RwSignal::new(rbf_defaults.linear);
    keep_choice(state, "nn.rbf_linear", rbf_linear);
    let width = NumberSetting::of(field(RBF_FIELDS, "width")).kept(state, "nn.width");
    let problem_error = RwSignal::new(None::<String>);

    let config = move || -> Result<JobKind, String> {
        let lags = Lags {
            ny: ny.value()? as usize,
            nu: nu.value()? as usize,
            delay: delay.value()? as usize,
        };
        match kind.get() {
            NetKind::Mlp => {
                // A kept layer count this build does not offer (a hand-edited
                // session) is clamped to the layers there are fields for.
                let hidden_layers = layers.get().saturating_sub(2).clamp(1, NEURONS.len());
                let mut hidden = Vec::new();
                let mut acts = Vec::new();
                for i in 0..hidden_layers {
                    hidden.push(neurons[i].value()? as usize);
                    acts.push(activations[i].get());
                }
                let cfg = MlpConfig {
                    lags,
                    hidden,
                    activations: acts,
                    trainer: trainer.get(),
                    init: init.get(),
                    selection: selection_score.get(),
                    training: training.get(),
                    starts: starts.value()? as usize,
                    epochs: epochs.value()? as usize,
                    max_fail: max_fail.value()? as usize,
                    seed: seed.value()? as u64,
                    ..MlpConfig::default()
                };
                cfg.validate().map_err(|e| e.to_string())?;
                Ok(JobKind::Mlp(cfg))
            }
            NetKind::Rbf => Ok(JobKind::Rbf(RbfConfig {
                lags,
                centres: centres.value()? as usize,
                selection: selection.get(),
                width: width.value()?,
                seed: seed.value()? as u64,
                linear: rbf_linear.get(),
            })),
        }
    };
    let running = move || state.nn_job.with(|p| p.running);
    let ready = move || config().is_ok() && choice.problem(state).is_ok();
    let train = move |_| {
        let problem = match choice.problem(state) {
            Ok(p) => p,
            Err(e) => {
                problem_error.set(Some(e));
                return;
            }
        };
        match config() {
            Ok(k) => {
                problem_error.set(None);
                models::start_job(state, Slot::Nn, k, problem);
            }
            Err(e) => problem_error.set(Some(e)),
        }
    };
    let has_nn_model = move || {
        state
            .models
            .with(|m| m.iter().any(|m| m.method.is_network()))
    };
    let activation_select = move |i: usize| {
        let id = format!("activation-{}", i + 1);
        view! {
            <div class="field">
                <label for=id.clone()>{format!("Activation of hidden layer {}", i + 1)}</label>
                <select id=id on:change=move |ev| { if let Ok(a) = event_target_value(&ev).parse::<Activation>() { activations[i].set(a) } }>
                    {[Activation::Tanh, Activation::Logistic, Activation::Linear].into_iter().map(|a| view! {
                        <option value=a.name() selected=move || activations[i].get() == a>{a.name()}</option>
                    }).collect_view()}
                </select>
            </div>
        }
    };
    view! {
        <section class="panel" aria-label="NN model">
            <div class="card">
                <h2>"NARX neural network"</h2>
                <DataChooser choice=choice/>
                <fieldset>
                    <legend>"NARX structure"</legend>
                    <SettingField setting=ny id="nn-ny"/>
                    <SettingField setting=nu id="nn-nu"/>
                    <SettingField setting=delay id="nn-delay"/>
                </fieldset>
                <p class="muted">"Defaults: 5 tanh neurons trained by Levenberg–Marquardt on the one-step, then the free-run error, from the least-squares start (also fine-tuned as a linear model) and 2 random starts; the best free run on the last 30 % of the estimation part wins, and least squares is kept when none beats it."</p>
                <fieldset>
                    <legend>"Network"</legend>
                    <div class="field">
                        <label for="net-kind">"Network type"</label>
                        <select id="net-kind" on:change=move |ev| kind.set(if event_target_value(&ev) == "rbf" { NetKind::Rbf } else { NetKind::Mlp })>
                            <option value="mlp" selected=move || kind.get() == NetKind::Mlp>"Multilayer perceptron"</option>
                            <option value="rbf" selected=move || kind.get() == NetKind::Rbf>"Radial basis functions"</option>
                        </select>
                    </div>
                    <Show when=move || kind.get() == NetKind::Mlp>
                        <div class="field">
                            <label for="layers">"Layers"</label>
                            <select id="layers" on:change=move |ev| { if let Ok(v) = event_target_value(&ev).parse::<usize>() { layers.set(v) } }>
                                {[3usize, 4, 5].into_iter().map(|n| view! {
                                    <option value=n.to_string() selected=move || layers.get() == n>{format!("{n} ({} hidden)", n - 2)}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        {(0..3).map(|i| view! {
                            <Show when=move || { layers.get() - 2 > i }>
                                <SettingField setting=neurons[i] id=["neurons-1", "neurons-2", "neurons-3"][i]/>
                                {activation_select(i)}
                            </Show>
                        }).collect_view()}
                        <div class="field">
                            <label for="trainer">"Training algorithm"</label>
                            <select id="trainer" on:change=move |ev| { if let Ok(t) = event_target_value(&ev).parse::<TrainerKind>() { trainer.set(t) } }>
                                {[TrainerKind::LevenbergMarquardt, TrainerKind::Rprop, TrainerKind::Adam].into_iter().map(|t| view! {
                                    <option value=t.name() selected=move || trainer.get() == t>{t.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        <div class="field">
                            <label for="init">"Initial weights"</label>
                            <select id="init" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<InitKind>() { init.set(k) } }>
                                <option value=InitKind::LeastSquares.name() selected=move || init.get() == InitKind::LeastSquares>"Least-squares start"</option>
                                <option value=InitKind::Random.name() selected=move || init.get() == InitKind::Random>"Random (Nguyen–Widrow)"</option>
                            </select>
                        </div>
                        <div class="field">
                            <label for="training">"Training"</label>
                            <select id="training" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<Training>() { training.set(k) } }>
                                <option value=Training::FreeRun.name() selected=move || training.get() == Training::FreeRun>"One-step, then free-run"</option>
                                <option value=Training::OneStep.name() selected=move || training.get() == Training::OneStep>"One-step only"</option>
                            </select>
                        </div>
                        <SettingField setting=starts id="nn-starts"/>
                        <SettingField setting=epochs id="epochs"/>
                        <SettingField setting=max_fail id="max-fail"/>
                        <div class="field">
                            <label for="selection">"Keep the weights of the best"</label>
                            <select id="selection" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<Selection>() { selection_score.set(k) } }>
                                <option value=Selection::OneStep.name() selected=move || selection_score.get() == Selection::OneStep>"One-step validation error"</option>
                                <option value=Selection::FreeRun.name() selected=move || selection_score.get() == Selection::FreeRun>"Free-run validation error"</option>
                            </select>
                        </div>
                    </Show>
                    <Show when=move || kind.get() == NetKind::Rbf>
                        <SettingField setting=centres id="centres"/>
                        <div class="field">
                            <label for="centre-selection">"Centre selection"</label>
                            <select id="centre-selection" on:change=move |ev| { if let Ok(s) = event_target_value(&ev).parse::<CentreSelection>() { selection.set(s) } }>
                                <option value="kmeans" selected=move || selection.get() == CentreSelection::KMeans>"k-means"</option>
                                <option value="ols" selected=move || selection.get() == CentreSelection::Ols>"Orthogonal least squares"</option>
                            </select>
                        </div>
                        <div class="field">
                            <label for="rbf-terms">"RBF terms"</label>
                            <select id="rbf-terms" on:change=move |ev| rbf_linear.set(event_target_value(&ev) == "linear")>
                                <option value="linear" selected=move || rbf_linear.get()>"Gaussian and linear"</option>
                                <option value="gaussian" selected=move || !rbf_linear.get()>"Gaussian only"</option>
                            </select>
                        </div>
                        <SettingField setting=width id="rbf-width"/>
                    </Show>
                    <SettingField setting=seed id="nn-seed"/>
                </fieldset>
                <div class="actions">
                    <button class="primary" on:click=train disabled=move || !ready() || running()>"Train network"</button>
                    <button on:click=move |_| models::cancel_job(state, Slot::Nn) disabled=move || !running()>"Cancel"</button>
                    <button on:click=move |_| state.tab.set(Tab::Validation) disabled=move || !has_nn_model()>"Model validation"</button>
                </div>
                {move || problem_error.get().or_else(|| config().err()).or_else(|| choice.problem(state).err()).map(|e| view! { <p class="error-text" role="alert">{e}</p> })}
            </div>
            <div class="card">
                <h2>"Training"</h2>
                <JobView which=Slot::Nn label="Training progress" curve_label="Training error"/>
                <models::ModelFiles/>
            </div>
        </section>
    }
}
