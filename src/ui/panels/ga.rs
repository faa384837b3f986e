//! The GA model section (the seed's GA Modeling GUI): the five settings as
//! sliders with number fields, model type (output), fitness kind, bounds,
//! "Run GA" in the worker with best and mean SSE drawn live, Cancel, the
//! least-squares optimum beside the result, and the way on to validation.

use leptos::prelude::*;

use crate::engine::core::settings::refusal;
use crate::engine::ga::forms::ga_from_text;
use crate::engine::ga::{ArxGaConfig, GaConfig};
use crate::engine::ident::Method;
use crate::engine::ident::arx::{Coding, Fitness};
use crate::engine::jobs::JobKind;
use crate::page::ga as rows;
use crate::ui::chart::Chart;
use crate::ui::components::confirm::Confirm;
use crate::ui::components::data_chooser::{DataChoice, DataChooser};
use crate::ui::components::fields::{SettingField, field_of, kept_choice, kept_number, kept_pair};
use crate::ui::components::models::{self, JobView, Slot};
use crate::ui::components::orders::OrderSelection;
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::{AppState, Tab};

#[component]
pub fn GaPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    // Load the job worker while the user sets up the run (see ui::jobs).
    crate::ui::jobs::prewarm();
    let choice = DataChoice::kept(state, &rows::DATA);
    let population = kept_number(state, &rows::POPULATION);
    let generations = kept_number(state, &rows::GENERATIONS);
    let gap = kept_number(state, &rows::GAP);
    let precision = kept_number(state, &rows::PRECISION);
    let order = kept_number(state, &rows::ORDER);
    // Coefficient coding only: whitened coordinates in units of ‖y‖.
    let [lo, hi] = kept_pair(state, &rows::BOUNDS);
    let seed = kept_number(state, &rows::SEED);
    let coding = kept_choice::<Coding>(state, &rows::CODING);
    let fitness = kept_choice::<Fitness>(state, &rows::FITNESS);
    let refine = kept_choice::<bool>(state, &rows::REFINE);
    let ls_start = kept_choice::<bool>(state, &rows::LS_START);
    let gray = kept_choice::<bool>(state, &rows::GRAY);
    let scan = kept_choice::<bool>(state, &rows::SCAN);
    let lowest = kept_number(state, &rows::LOWEST);
    let problem_error = RwSignal::new(None::<String>);

    // The fields' text goes through the engine's form, as `flexarm identify
    // --method ga`'s options do: one parser, one wording, one set of limits.
    let config = move || -> Result<ArxGaConfig, String> {
        // Each bound's own refusal first (it stands beside its field); then
        // the pair, as the CLI's `--bounds LO,HI`.
        lo.value()?;
        hi.value()?;
        let text = |key: &str| -> Option<String> {
            let setting = match key {
                "population" => population,
                "generations" => generations,
                "generation-gap" => gap,
                "precision" => precision,
                "order" => order,
                "seed" => seed,
                "bounds" => return Some(format!("{},{}", lo.text.get(), hi.text.get())),
                _ => return None,
            };
            Some(setting.text.get())
        };
        let base = ArxGaConfig {
            ga: GaConfig {
                gray: gray.get(),
                ..GaConfig::default()
            },
            coding: coding.get(),
            fitness: fitness.get(),
            refine: refine.get(),
            ls_start: ls_start.get(),
            ..ArxGaConfig::default()
        };
        let cfg = ga_from_text(&text, &base).map_err(|e| refusal(&e))?;
        cfg.validate().map_err(|e| e.to_string())?;
        Ok(cfg)
    };
    let running = move || state.ga_job.with(|p| p.running);
    let ready = move || config().is_ok() && choice.problem(state).is_ok();
    let replace = RwSignal::new(false);
    let start = move || match (choice.problem(state), config()) {
        (Ok(problem), Ok(cfg)) => {
            problem_error.set(None);
            let kind = if scan.get_untracked() {
                match lowest.value() {
                    Ok(k) => JobKind::GaOrders {
                        cfg,
                        lowest: k as usize,
                    },
                    Err(e) => {
                        problem_error.set(Some(e));
                        return;
                    }
                }
            } else {
                JobKind::Ga(cfg)
            };
            models::start_job(state, Slot::Ga, kind, problem);
        }
        (Err(e), _) | (_, Err(e)) => problem_error.set(Some(e)),
    };
    // A running GA is replaced only when the user says so.
    let run = move |_| {
        if running() {
            replace.set(true);
        } else {
            start();
        }
    };
    let replace_now = Callback::new(move |()| start());
    let last_ga = move || {
        state
            .models
            .with(|m| m.iter().rev().find(|m| m.method == Method::Ga).cloned())
    };
    // The last GA model's poles in the z-plane, the unit circle, and on
    // simulated data the analytic modes' angles ω·T.
    let z_plane = Signal::derive(move || {
        let m = last_ga()?;
        let arx = models::arx_of(&m)?;
        let modes_t = if state.data_imported.get() {
            Vec::new()
        } else {
            let t = state.data.with(|d| d.as_ref().map(|d| d.sample_period));
            let hz = state
                .simulation
                .with(|s| s.as_ref().map(|s| s.modes_hz.clone()).unwrap_or_default());
            t.map(|t| hz.iter().map(|f| std::f64::consts::TAU * f * t).collect())
                .unwrap_or_default()
        };
        Some(z_plane_plot(&arx.poles(), &modes_t))
    });
    view! {
        <section class="panel" aria-label="GA model">
            <div class="card">
                <h2>"Genetic algorithm ARX model"</h2>
                <DataChooser choice=choice/>
                <fieldset>
                    <legend>"GA settings"</legend>
                    <SettingField setting=population slider=true span=(4.0, 1000.0) id="ga-population"/>
                    <SettingField setting=generations slider=true span=(1.0, 5000.0) id="ga-generations"/>
                    <SettingField setting=gap slider=true span=(0.05, 1.0) id="ga-gap"/>
                    <SettingField setting=precision slider=true span=(4.0, 52.0) id="ga-precision"/>
                    <SettingField setting=order slider=true span=(1.0, 20.0) id="ga-order"/>
                </fieldset>
                <fieldset>
                    <legend>"Fitness and search space"</legend>
                    <div class="field stacked">
                        <label for="ga-coding">"Coding"</label>
                        <select id="ga-coding" prop:value=move || coding.get().to_string() on:change=move |ev| {
                            if let Ok(c) = event_target_value(&ev).parse::<Coding>() {
                                coding.set(c);
                                fitness.set(c.default_fitness());
                            }
                        }>
                            <option value=Coding::Poles.key()>{Coding::Poles.label()}</option>
                            <option value=Coding::Coefficients.key()>{Coding::Coefficients.label()}</option>
                        </select>
                    </div>
                    <div class="field stacked">
                        <label for="ga-fitness">"Fitness"</label>
                        <select id="ga-fitness" prop:value=move || fitness.get().to_string() on:change=move |ev| { if let Ok(f) = event_target_value(&ev).parse::<Fitness>() { fitness.set(f) } }>
                            <option value=Fitness::Mpo.key()>{Fitness::Mpo.label()}</option>
                            <option value=Fitness::Osa.key()>{Fitness::Osa.label()}</option>
                        </select>
                    </div>
                    <div class="field">
                        <label for="ga-refine">"Memetic refinement"</label>
                        <input type="checkbox" id="ga-refine" prop:checked=move || refine.get() on:change=move |ev| refine.set(event_target_checked(&ev))/>
                    </div>
                    <Show when=move || coding.get() == Coding::Poles>
                        <div class="field">
                            <label for="ga-ls-start">"Start from the LS poles"</label>
                            <input type="checkbox" id="ga-ls-start" prop:checked=move || ls_start.get() on:change=move |ev| ls_start.set(event_target_checked(&ev))/>
                        </div>
                    </Show>
                    <Show when=move || coding.get() == Coding::Coefficients>
                        {field_of(lo, "ga-lo")}
                        {field_of(hi, "ga-hi")}
                    </Show>
                    <div class="field">
                        <label for="ga-gray">"Gray code"</label>
                        <input type="checkbox" id="ga-gray" prop:checked=move || gray.get() on:change=move |ev| gray.set(event_target_checked(&ev))/>
                    </div>
                    {field_of(seed, "ga-seed")}
                    <div class="field">
                        <label for="ga-scan">"Best of attempted orders"</label>
                        <input type="checkbox" id="ga-scan" prop:checked=move || scan.get() on:change=move |ev| scan.set(event_target_checked(&ev))/>
                    </div>
                    <Show when=move || scan.get()>
                        {field_of(lowest, "ga-lowest")}
                        <p class="muted">"Fits every order from the lowest to the Order of GA model and keeps the lowest Akaike criterion (AIC = m ln(SSE/m) + 2·2k), not the lowest SSE."</p>
                    </Show>
                    <p class="muted">"Poles: the GA searches the poles of A(q) (radius on a log scale towards 1, angle), always stable; B is solved by least squares for each candidate. Coefficients: the Sheffield classic, all ARX coefficients in whitened coordinates. Refinement: Levenberg–Marquardt on the best individual every 10 generations."</p>
                </fieldset>
                <div class="actions">
                    <button class="primary" on:click=run disabled=move || !ready()>"Run GA"</button>
                    <button on:click=move |_| models::cancel_job(state, Slot::Ga) disabled=move || !running()>"Cancel"</button>
                    <button on:click=move |_| state.tab.set(Tab::Validation) disabled=move || last_ga().is_none()>"Validation plots"</button>
                </div>
                {move || problem_error.get().or_else(|| config().err()).or_else(|| choice.problem(state).err()).map(|e| view! { <p class="error-text" role="alert">{e}</p> })}
                <Confirm open=replace id="replace-ga" question="Replace the running GA run?"
                    detail="The GA is running. Replacing it stops that run and throws its progress away; the models already trained are kept."
                    yes="Replace" no="Keep running" on_yes=replace_now/>
            </div>
            <div class="card">
                <h2>"Fitness per generation"</h2>
                <JobView which=Slot::Ga label="GA progress" curve_label="GA fitness"/>
                <OrderSelection choice=choice order=order/>
                {move || last_ga().map(|m| {
                    let ga_sse = m.history.last().copied();
                    view! {
                        <table class="data" aria-label="GA against least squares">
                            <thead><tr><th>{m.name.clone()}</th><th>"Estimation SSE"</th></tr></thead>
                            <tbody>
                                <tr><td>"GA best"</td><td>{ga_sse.map(|v| format!("{v:.5e}")).unwrap_or_default()}</td></tr>
                                <tr><td>"Least-squares ARX, same criterion"</td><td>{m.ls_sse.map(|v| format!("{v:.5e}")).unwrap_or_else(|| "–".into())}</td></tr>
                                <tr><td>"GA / LS"</td><td>{match (ga_sse, m.ls_sse) { (Some(g), Some(l)) if l > 0.0 => format!("{:.4}", g / l), _ => "–".into() }}</td></tr>
                                <tr><td>"max |pole| (GA model)"</td><td>{models::max_pole_text(&m)}</td></tr>
                            </tbody>
                        </table>
                    }
                })}
                <div class="z-plane"><Chart label="GA model poles" plot=z_plane file="ga-poles" width=360 height=340/></div>
                <models::ModelFiles/>
            </div>
        </section>
    }
}

/// The z-plane: unit circle, poles as crosses, rays at the analytic modes'
/// angles `±ω·T` (when known).
fn z_plane_plot(poles: &[(f64, f64)], mode_angles: &[f64]) -> LinePlot {
    let circle: Vec<(f64, f64)> = (0..=180)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 180.0;
            (t.cos(), t.sin())
        })
        .collect();
    let mut lines = vec![Line::new("unit circle", circle, PALETTE[2])];
    for (i, &w) in mode_angles.iter().enumerate() {
        for sign in [1.0, -1.0] {
            let label = if i == 0 && sign > 0.0 {
                "analytic modes (±ωT)"
            } else {
                ""
            };
            let ray = vec![(0.0, 0.0), (w.cos(), sign * w.sin())];
            lines.push(Line::new(label, ray, PALETTE[1]));
        }
    }
    let d = 0.04;
    for (i, &(re, im)) in poles.iter().enumerate() {
        let cross = vec![
            (re - d, im - d),
            (re + d, im + d),
            (re, im),
            (re - d, im + d),
            (re + d, im - d),
        ];
        lines.push(Line::new(
            if i == 0 { "poles" } else { "" },
            cross,
            PALETTE[0],
        ));
    }
    LinePlot {
        title: "Poles of the GA model (z-plane)".into(),
        x_label: "Re z".into(),
        y_label: "Im z".into(),
        lines,
        // Square ranges (the circle stays round on the square canvas), with
        // room above the circle for the legend, which would otherwise hide
        // poles in the upper right quadrant.
        x_range: Some((-1.45, 1.45)),
        y_range: Some((-1.15, 1.75)),
        ..Default::default()
    }
}
