//! The NN model section (the seed's NN Modeling GUI): data set, NARX lags,
//! MLP (3, 4 or 5 layers, neurons and activation per layer, trainer) or RBF
//! network, or a polynomial NARX model chosen by FROLS (degree, terms or
//! criterion; its terms table, equation and criterion curve in
//! [`crate::ui::components::poly`]), "Train network" in the worker with a
//! live SSE curve, Cancel, model export/import and the way on to validation.

use leptos::prelude::*;

use crate::engine::core::settings::refusal;
use crate::engine::ident::forms::{mlp_from_text, rbf_from_text};
use crate::engine::ident::frols::{FrolsConfig, frols_from_text};
use crate::engine::ident::settings::{NEURONS, lags_from_text, recommended_lags};
use crate::engine::ident::{
    Activation, CentreSelection, Criterion, InitKind, Method, MlpConfig, RbfConfig, Selection,
    TrainerKind, Training,
};
use crate::engine::jobs::JobKind;
use crate::engine::model::Lags;
use crate::page::nn::{self as rows, NetKind};
use crate::ui::components::confirm::Confirm;
use crate::ui::components::data_chooser::{DataChoice, DataChooser};
use crate::ui::components::fields::{
    SettingField, field_of, kept_choice, kept_number, kept_number_from,
};
use crate::ui::components::models::{self, JobView, Slot};
use crate::ui::components::poly::PolyView;
use crate::ui::state::{AppState, Tab};

#[component]
pub fn NnPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    // Load the job worker while the user sets up the training (see ui::jobs).
    crate::ui::jobs::prewarm();
    let choice = DataChoice::kept(state, &rows::DATA);
    // Lags adequate to the modes in band for each simulated output (two poles
    // per in-band mode, two for the rigid body, some for the anti-alias
    // filter; measured in tests/integration/identification.rs): the first
    // values, and the new ones whenever the user picks another output (not
    // when a kept or imported choice is restored, which brings its own lags).
    let start = choice
        .output
        .with_untracked(|o| recommended_lags(o))
        .map(|k| k.to_string());
    let ny = kept_number_from(state, &rows::NY, start.clone());
    let nu = kept_number_from(state, &rows::NU, start);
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
    let delay = kept_number(state, &rows::DELAY);
    // The MLP defaults are `MlpConfig::default()`, run by `MlpFit`: 5 tanh
    // neurons, LM, one-step then free-run training of the least-squares
    // start (also fine-tuned as a linear model, as is the output-error ARX)
    // and 2 random starts, the winner on the validation rows' free run,
    // least squares as the floor (the rows' defaults are its,
    // page::query's tests check them).
    // With the recommended lags they free-run the default arm data better
    // than least squares (tests/integration/identification.rs).
    let kind = kept_choice::<NetKind>(state, &rows::KIND);
    let layers = kept_choice::<usize>(state, &rows::LAYERS);
    let neurons = rows::NEURONS.each_ref().map(|row| kept_number(state, row));
    let activations = rows::ACTIVATIONS
        .each_ref()
        .map(|row| kept_choice::<Activation>(state, row));
    let trainer = kept_choice::<TrainerKind>(state, &rows::TRAINER);
    let init = kept_choice::<InitKind>(state, &rows::INIT);
    let selection_score = kept_choice::<Selection>(state, &rows::SELECTION);
    let training = kept_choice::<Training>(state, &rows::TRAINING);
    let starts = kept_number(state, &rows::STARTS);
    let epochs = kept_number(state, &rows::EPOCHS);
    let max_fail = kept_number(state, &rows::MAX_FAIL);
    let seed = kept_number(state, &rows::SEED);
    let centres = kept_number(state, &rows::CENTRES);
    let selection = kept_choice::<CentreSelection>(state, &rows::CENTRE_SELECTION);
    let rbf_linear = kept_choice::<bool>(state, &rows::RBF_LINEAR);
    let width = kept_number(state, &rows::WIDTH);
    let degree = kept_number(state, &rows::DEGREE);
    let terms = kept_number(state, &rows::TERMS);
    let max_terms = kept_number(state, &rows::MAX_TERMS);
    let criterion = kept_choice::<Criterion>(state, &rows::CRITERION);
    let problem_error = RwSignal::new(None::<String>);

    // The fields' text goes through the engine's forms, as `flexarm
    // identify`'s options do: one parser, one wording, one set of limits.
    let config = move || -> Result<JobKind, String> {
        // A kept layer count this build does not offer (a hand-edited
        // session) is clamped to the layers there are fields for.
        let hidden_layers = layers.get().saturating_sub(2).clamp(1, NEURONS.len());
        let text = |key: &str| -> Option<String> {
            let setting = match key {
                "ny" => ny,
                "nu" => nu,
                "delay" => delay,
                "starts" => starts,
                "epochs" => epochs,
                "max-fail" => max_fail,
                "seed" => seed,
                "centres" => centres,
                "width" => width,
                "degree" => degree,
                "terms" => terms,
                "max-terms" => max_terms,
                "hidden" => {
                    let sizes: Vec<String> = neurons[..hidden_layers]
                        .iter()
                        .map(|n| n.text.get())
                        .collect();
                    return Some(sizes.join(","));
                }
                _ => return None,
            };
            Some(setting.text.get())
        };
        match kind.get() {
            NetKind::Mlp => {
                let base = MlpConfig {
                    activations: activations[..hidden_layers]
                        .iter()
                        .map(|a| a.get())
                        .collect(),
                    trainer: trainer.get(),
                    init: init.get(),
                    selection: selection_score.get(),
                    training: training.get(),
                    ..MlpConfig::default()
                };
                let cfg = mlp_from_text(&text, &base).map_err(|e| refusal(&e))?;
                cfg.validate().map_err(|e| e.to_string())?;
                Ok(JobKind::Mlp(cfg))
            }
            NetKind::Rbf => {
                let base = RbfConfig {
                    selection: selection.get(),
                    linear: rbf_linear.get(),
                    ..RbfConfig::default()
                };
                Ok(JobKind::Rbf(
                    rbf_from_text(&text, &base).map_err(|e| refusal(&e))?,
                ))
            }
            NetKind::Poly => {
                // Both checked, so every refused field is reported at once.
                let lags = lags_from_text(&text);
                let any_lags = lags.clone().unwrap_or(Lags::new(1, 1, 1));
                let cfg = frols_from_text(&text, any_lags, criterion.get());
                match (lags, cfg) {
                    (Ok(lags), Ok(cfg)) => Ok(JobKind::Frols(FrolsConfig { lags, ..cfg })),
                    (Err(mut a), Err(b)) => {
                        a.extend(b);
                        Err(refusal(&a))
                    }
                    (Err(e), _) | (_, Err(e)) => Err(refusal(&e)),
                }
            }
        }
    };
    let running = move || state.nn_job.with(|p| p.running);
    let replace = RwSignal::new(false);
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
                // A running training is replaced only when the user says so.
                if running() {
                    replace.set(true);
                } else {
                    models::start_job(state, Slot::Nn, k, problem);
                }
            }
            Err(e) => problem_error.set(Some(e)),
        }
    };
    let replace_now = Callback::new(move |()| {
        if let (Ok(problem), Ok(k)) = (choice.problem(state), config()) {
            models::start_job(state, Slot::Nn, k, problem);
        }
    });
    let has_nn_model = move || {
        state.models.with(|m| {
            m.iter()
                .any(|m| m.method.is_network() || m.method == Method::Frols)
        })
    };
    let activation_select = move |i: usize| {
        let id = format!("activation-{}", i + 1);
        view! {
            <div class="field">
                <label for=id.clone()>{format!("Activation of hidden layer {}", i + 1)}</label>
                <select id=id on:change=move |ev| { if let Ok(a) = event_target_value(&ev).parse::<Activation>() { activations[i].set(a) } }>
                    {Activation::ALL.iter().map(|&a| view! {
                        <option value=a.key() selected=move || activations[i].get() == a>{a.label()}</option>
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
                    {field_of(ny, "nn-ny")}
                    {field_of(nu, "nn-nu")}
                    {field_of(delay, "nn-delay")}
                </fieldset>
                <p class="muted">"Defaults: 5 tanh neurons trained by Levenberg–Marquardt on the one-step, then the free-run error, from the least-squares start (also fine-tuned as a linear model, as is the output-error ARX) and 2 random starts; the best free run on the last 30 % of the estimation part wins (a linear winner refitted on all of it), and least squares is kept when none beats it."</p>
                <fieldset>
                    <legend>"Network"</legend>
                    <div class="field">
                        <label for="net-kind">"Network type"</label>
                        <select id="net-kind" on:change=move |ev| if let Ok(k) = event_target_value(&ev).parse() { kind.set(k) }>
                            <option value=NetKind::Mlp.key() selected=move || kind.get() == NetKind::Mlp>{NetKind::Mlp.label()}</option>
                            <option value=NetKind::Rbf.key() selected=move || kind.get() == NetKind::Rbf>{NetKind::Rbf.label()}</option>
                            <option value=NetKind::Poly.key() selected=move || kind.get() == NetKind::Poly>{NetKind::Poly.label()}</option>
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
                                {TrainerKind::ALL.iter().map(|&t| view! {
                                    <option value=t.key() selected=move || trainer.get() == t>{t.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        <div class="field stacked">
                            <label for="init">"Initial weights"</label>
                            <select id="init" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<InitKind>() { init.set(k) } }>
                                <option value=InitKind::LeastSquares.key() selected=move || init.get() == InitKind::LeastSquares>{InitKind::LeastSquares.label()}</option>
                                <option value=InitKind::Random.key() selected=move || init.get() == InitKind::Random>{InitKind::Random.label()}</option>
                            </select>
                        </div>
                        <div class="field">
                            <label for="training">"Training"</label>
                            <select id="training" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<Training>() { training.set(k) } }>
                                <option value=Training::FreeRun.key() selected=move || training.get() == Training::FreeRun>{Training::FreeRun.label()}</option>
                                <option value=Training::OneStep.key() selected=move || training.get() == Training::OneStep>{Training::OneStep.label()}</option>
                            </select>
                        </div>
                        {field_of(starts, "nn-starts")}
                        {field_of(epochs, "epochs")}
                        {field_of(max_fail, "max-fail")}
                        <div class="field">
                            <label for="selection">"Keep the weights of the best"</label>
                            <select id="selection" on:change=move |ev| { if let Ok(k) = event_target_value(&ev).parse::<Selection>() { selection_score.set(k) } }>
                                <option value=Selection::OneStep.key() selected=move || selection_score.get() == Selection::OneStep>{Selection::OneStep.label()}</option>
                                <option value=Selection::FreeRun.key() selected=move || selection_score.get() == Selection::FreeRun>{Selection::FreeRun.label()}</option>
                            </select>
                        </div>
                    </Show>
                    <Show when=move || kind.get() == NetKind::Rbf>
                        {field_of(centres, "centres")}
                        <div class="field">
                            <label for="centre-selection">"Centre selection"</label>
                            <select id="centre-selection" on:change=move |ev| { if let Ok(s) = event_target_value(&ev).parse::<CentreSelection>() { selection.set(s) } }>
                                <option value=CentreSelection::KMeans.key() selected=move || selection.get() == CentreSelection::KMeans>{CentreSelection::KMeans.label()}</option>
                                <option value=CentreSelection::Ols.key() selected=move || selection.get() == CentreSelection::Ols>{CentreSelection::Ols.label()}</option>
                            </select>
                        </div>
                        <div class="field">
                            <label for="rbf-terms">"RBF terms"</label>
                            <select id="rbf-terms" on:change=move |ev| rbf_linear.set(event_target_value(&ev) == "linear")>
                                <option value="linear" selected=move || rbf_linear.get()>"Gaussian and linear"</option>
                                <option value="gaussian" selected=move || !rbf_linear.get()>"Gaussian only"</option>
                            </select>
                        </div>
                        {field_of(width, "rbf-width")}
                    </Show>
                    <Show when=move || kind.get() == NetKind::Poly>
                        <p class="muted">"Every monomial up to the degree in the lagged values is a candidate; forward regression takes the one of largest error reduction ratio (ERR) at a time. The number of terms is the criterion's minimum unless you give it."</p>
                        {field_of(degree, "frols-degree")}
                        {field_of(terms, "frols-terms")}
                        {field_of(max_terms, "frols-max-terms")}
                        <div class="field">
                            <label for="criterion">"Information criterion"</label>
                            <select id="criterion" on:change=move |ev| { if let Ok(c) = event_target_value(&ev).parse::<Criterion>() { criterion.set(c) } }>
                                {Criterion::ALL.iter().map(|&c| view! {
                                    <option value=c.key() selected=move || criterion.get() == c>{c.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                    </Show>
                    <Show when=move || kind.get() != NetKind::Poly>
                        {field_of(seed, "nn-seed")}
                    </Show>
                </fieldset>
                <div class="actions">
                    <button class="primary" on:click=train disabled=move || !ready()>"Train network"</button>
                    <button on:click=move |_| models::cancel_job(state, Slot::Nn) disabled=move || !running()>"Cancel"</button>
                    <button on:click=move |_| state.tab.set(Tab::Validation) disabled=move || !has_nn_model()>"Model validation"</button>
                </div>
                {move || problem_error.get().or_else(|| config().err()).or_else(|| choice.problem(state).err()).map(|e| view! { <p class="error-text" role="alert">{e}</p> })}
                <Confirm open=replace id="replace-nn" question="Replace the running training?"
                    detail="A network is training. Replacing it stops that training and throws its progress away; the models already trained are kept."
                    yes="Replace" no="Keep training" on_yes=replace_now/>
            </div>
            <div class="card">
                <h2>"Training"</h2>
                <JobView which=Slot::Nn label="Training progress" curve_label="Training error"/>
                <PolyView/>
                <models::ModelFiles/>
            </div>
        </section>
    }
}
