//! The Simulation section (the seed's Initial GUI): the arm, material and
//! simulation parameters (sliders beside length, hub inertia, payload and
//! damping), the excitation, "Simulate" and the "Live" switch
//! ([`super::live`]), the status line, a time plot and the spectrum of a
//! chosen output and the analytic natural frequencies. Before a run, the
//! excitation's spectrum against the analytic modes and the excitation
//! check (the modes it excites, its crest factor); after it, whether the
//! chosen output has a trend.

use leptos::prelude::*;

use crate::engine::data::{DataSet, SIGNAL_LABELS, SIGNALS};
use crate::engine::signal::ExcitationKind;
use crate::engine::signal::advice::{TREND_FRACTION, check_input, describe, trend_share};
use crate::engine::signal::spectrum::Scale;
use crate::engine::sim::arm::{FdSolver, natural_frequencies};
use crate::engine::sim::preset::Preset;
use crate::ui::browser;
use crate::ui::chart::Chart;
use crate::ui::components::charts::{spectrum_plot, time_plot};
use crate::ui::components::fields::{ParamField, kept_choice};
use crate::ui::panels::live::LiveSwitch;
use crate::ui::runs::{cancel_simulation, run_simulation};
use crate::ui::scheduler::Later;
use crate::ui::state::AppState;

/// Times the bare FD step at n = 200 for the form's arm (the page's figure
/// beside the native criterion benchmark `arm/step/n=200`). As criterion does,
/// it warms up first (the browser recompiles hot wasm, optimised, after the
/// first calls), then reports the median of several timed blocks.
fn measure_fd_speed(state: AppState) -> Result<String, String> {
    const BLOCKS: usize = 7;
    const WARM_UP_MS: f64 = 150.0;
    let setup = state
        .setup
        .get_untracked()
        .map_err(|_| "fix the highlighted fields first".to_string())?;
    let n = 200;
    let mut solver =
        FdSolver::new(&setup.arm, n, setup.sim.stability).map_err(|e| e.to_string())?;
    // A short bang-bang doublet, then free vibration: the usual workload.
    let torque: Vec<f64> = (0..50_000)
        .map(|k| {
            if k < 100 {
                0.05
            } else if k < 200 {
                -0.05
            } else {
                0.0
            }
        })
        .collect();
    let block_ms = |solver: &mut FdSolver| -> Result<f64, String> {
        let started = browser::now_ms();
        solver.step_n(&torque).map_err(|e| e.to_string())?;
        Ok((browser::now_ms() - started).max(0.01))
    };
    let warm_up = browser::now_ms();
    while browser::now_ms() - warm_up < WARM_UP_MS {
        block_ms(&mut solver)?;
    }
    let times = (0..BLOCKS)
        .map(|_| block_ms(&mut solver))
        .collect::<Result<Vec<f64>, String>>()?;
    let times = crate::engine::core::stable_sort::sorted_by(&times, f64::total_cmp);
    let ms = times[BLOCKS / 2];
    let rate = (n * torque.len()) as f64 / (ms / 1e3) / 1e6;
    Ok(format!(
        "FD step at n = {n}: {rate:.0} M point-updates/s (median of {BLOCKS} blocks of {} steps, {ms:.1} ms each)",
        torque.len()
    ))
}

#[component]
pub fn SimulationPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let output = kept_choice::<usize>(state, &crate::page::view::OUTPUT);
    let invalid = move || state.setup.with(|s| s.is_err());
    let excitation_locked =
        use_context::<crate::ui::embed::FrameView>().is_some_and(|f| f.is_locked("excitation"));
    let speed = RwSignal::new(String::new());
    let modes = Memo::new(move |_| {
        state
            .setup
            .with(|s| s.as_ref().ok().map(|s| natural_frequencies(&s.arm, 5)))
    });
    // The designed inputs: a band instead of a pulse width.
    let designed = move || {
        matches!(
            state.excitation.get(),
            ExcitationKind::Chirp | ExcitationKind::LogChirp | ExcitationKind::Multisine
        )
    };
    // Before simulating: the excitation as the run will play it (the
    // sample-period grid), its spectrum against the analytic modes, and
    // which modes it excites (`signal::advice`).
    let excitation_preview = Memo::new(move |_| {
        let setup = state.setup.get().ok()?;
        let (dt, n) = setup.excitation_grid();
        let u = setup.excitation.generate(dt, n);
        let modes = natural_frequencies(&setup.arm, 5);
        let check = check_input(&u, dt, &modes);
        let text = format!(
            "{} ({}, {} Hz sampling)",
            describe(&check, &modes),
            setup.excitation.kind.label(),
            crate::engine::core::settings::num((1.0 / dt * 10.0).round() / 10.0)
        );
        let data = DataSet {
            names: vec!["torque".into()],
            columns: vec![u],
            sample_period: dt,
            source: String::new(),
            name: String::new(),
            prepared: String::new(),
        };
        let plot = spectrum_plot(&data, "torque", None, Scale::Decibel, &modes).0;
        Some((plot, text))
    });
    let preview = Signal::derive(move || excitation_preview.get().map(|p| p.0));
    let preview_check = Signal::derive(move || {
        excitation_preview.with(|p| match p {
            Some((_, text)) => format!("Excitation check: {text}"),
            None => "Excitation check: fix the highlighted fields first.".into(),
        })
    });
    // After the run: whether the chosen output drifts (detrend it first).
    let output_check = Signal::derive(move || {
        let sim = state.simulation.get()?;
        let k = output.get();
        let y = sim.data.column(SIGNALS[k])?;
        let share = trend_share(y);
        Some(if share > TREND_FRACTION {
            format!(
                "{} has a trend: its least-squares line explains {:.0} % of its variance. Detrend it (Data preparation) before identifying.",
                SIGNAL_LABELS[k],
                100.0 * share
            )
        } else {
            format!(
                "{} has no trend to remove (its line explains {:.0} % of its variance).",
                SIGNAL_LABELS[k],
                100.0 * share
            )
        })
    });
    let plot = Signal::derive(move || {
        let sim = state.simulation.get()?;
        let k = output.get();
        Some(time_plot(&sim.data, SIGNALS[k], None, &sim.modes_hz))
    });
    // The output's spectrum (dB), the analytic modes marked: what live mode
    // shows moving as a value changes.
    let spectrum = Signal::derive(move || {
        let sim = state.simulation.get()?;
        let k = output.get();
        Some(spectrum_plot(&sim.data, SIGNALS[k], None, Scale::Decibel, &sim.modes_hz).0)
    });
    // The form's fieldsets and what stands below the charts mount in
    // pieces of the page's queue (`Later`), a part a task, so the section's
    // mount is no long task; on a first visit they mount while the preset
    // is simulated, and the result's charts are drawn ahead of them.
    view! {
        <section class="panel" aria-label="Simulation">
            <div class="card">
                <h2>"Flexible manipulator"</h2>
                <form on:submit=move |ev| { ev.prevent_default(); run_simulation(state, true, true); }>
                    <Later what="the arm fields"><fieldset>
                        <legend>"Manipulator"</legend>
                        <ParamField key="length" slider=(0.3, 2.0, 0.01)/>
                        <ParamField key="width"/>
                        <ParamField key="thickness"/>
                        <ParamField key="hub-inertia" slider=(0.0, 0.01, 1e-4)/>
                        <ParamField key="payload" slider=(0.0, 0.2, 0.002)/>
                    </fieldset></Later>
                    <Later what="the material fields"><fieldset>
                        <legend>"Material"</legend>
                        <ParamField key="damping" slider=(0.0, 0.05, 0.001)/>
                        <ParamField key="youngs-modulus"/>
                        <ParamField key="density"/>
                    </fieldset></Later>
                    <Later what="the drive fields"><fieldset>
                        <legend>"Hub and drive"</legend>
                        <ParamField key="coulomb-friction"/>
                        <ParamField key="viscous-friction"/>
                        <ParamField key="motor-torque-limit"/>
                        <ParamField key="dead-zone"/>
                    </fieldset></Later>
                    <Later what="the simulation fields"><fieldset>
                        <legend>"Simulation"</legend>
                        <ParamField key="duration"/>
                        <ParamField key="segments"/>
                        <ParamField key="stability"/>
                        <ParamField key="sample-period"/>
                    </fieldset></Later>
                    <Later what="the input fields"><fieldset>
                        <legend>"Input"</legend>
                        <div class="field">
                            <label for="excitation">"Excitation"</label>
                            <select id="excitation" disabled=excitation_locked
                                aria-describedby=excitation_locked.then_some("lock-excitation") on:change=move |ev| {
                                if let Ok(k) = event_target_value(&ev).parse::<ExcitationKind>() { state.excitation.set(k); }
                            }>
                                {ExcitationKind::ALL.iter().map(|&k| view! {
                                    <option value=k.key() selected=move || state.excitation.get() == k>{k.label()}</option>
                                }).collect_view()}
                            </select>
                            {excitation_locked.then(|| view! { <span class="locked-note" id="lock-excitation">"Set by your instructor"</span> })}
                        </div>
                        <ParamField key="amplitude"/>
                        <Show when=move || !designed()>
                            <ParamField key="pulse-width"/>
                        </Show>
                        <Show when=designed>
                            <ParamField key="freq-low"/>
                            <ParamField key="freq-high"/>
                        </Show>
                        <Show when=move || state.excitation.get() == ExcitationKind::Multisine>
                            <ParamField key="lines"/>
                            <ParamField key="periods"/>
                        </Show>
                        <ParamField key="seed"/>
                    </fieldset></Later>
                    // Last of the form's pieces: once "Simulate" shows, every field does.
                    <Later what="the form's buttons">
                    <div class="actions">
                        <button type="submit" class="primary" disabled=invalid>"Simulate"</button>
                        <button type="button" on:click=move |_| cancel_simulation(state)
                            disabled=move || state.sim_progress.with(|p| p.is_none())>"Cancel simulation"</button>
                        <button type="button" on:click=move |_| state.reset_to_preset()>"Reset to preset"</button>
                        <button type="button" title="The Sheffield arm with hub friction, a dead zone and a torque limit (illustrative values)"
                            on:click=move |_| state.load_preset(Preset::SheffieldFriction)>"Friction preset"</button>
                        <LiveSwitch/>
                    </div>
                    </Later>
                    <Show when=move || state.sim_progress.with(|p| p.is_some())>
                        <div class="progress-row">
                            <div role="progressbar" aria-label="Simulation progress" aria-valuemin="0"
                                aria-valuenow=move || state.sim_progress.get().map_or(0, |p| p.0).to_string()
                                aria-valuemax=move || state.sim_progress.get().map_or(1, |p| p.1.max(1)).to_string()
                                class="grow">
                                <progress aria-hidden="true"
                                    max=move || state.sim_progress.get().map_or(1, |p| p.1.max(1))
                                    value=move || state.sim_progress.get().map_or(0, |p| p.0)></progress>
                            </div>
                            <span class="muted">{move || state.sim_progress.get().map_or(String::new(), |(d, t)| format!("{:.0} %", 100.0 * d as f64 / t.max(1) as f64))}</span>
                        </div>
                    </Show>
                    <p role="status" aria-live="polite" class:error=move || state.sim_status.get().starts_with("Simulation stopped")>
                        {move || state.sim_status.get()}
                    </p>
                </form>
            </div>
            <div class="card">
                <h2>"Response"</h2>
                // A piece of its own, ahead of the form's fieldsets (the
                // result is drawn in its charts): the section's mount was
                // the longest task of a first visit.
                <Later what="the response" first=true>
                <div class="field">
                    <label for="sim-output">"Output"</label>
                    <select id="sim-output" on:change=move |ev| {
                        if let Ok(k) = event_target_value(&ev).parse::<usize>() { output.set(k); }
                    }>
                        {(0..SIGNALS.len()).map(|k| view! {
                            <option value=k.to_string() selected=move || output.get() == k>{SIGNAL_LABELS[k]}</option>
                        }).collect_view()}
                    </select>
                </div>
                <Chart label="Time response" plot=plot file="time-response"/>
                <Chart label="Spectrum" plot=spectrum file="spectrum" height=240/>
                <p class="muted" aria-label="Trend check">{move || output_check.get()}</p>
                // Below the fold, and not what a first visit waits for: a
                // piece of its own, behind the result's charts.
                <Later what="the excitation preview">
                <h3>"Excitation preview"</h3>
                <Chart label="Torque spectrum (preview)" plot=preview file="torque-spectrum-preview" height=200 zoom=false/>
                <p class="muted" aria-label="Experiment check">{move || preview_check.get()}</p>
                <h3>"Analytic natural frequencies"</h3>
                {move || match modes.get() {
                    Some(m) => view! {
                        <table class="data" aria-label="Analytic natural frequencies">
                            <thead><tr><th>"Mode"</th><th>"Frequency (Hz)"</th></tr></thead>
                            <tbody>
                                {m.iter().enumerate().map(|(i, f)| view! {
                                    <tr><td>{i + 1}</td><td>{format!("{f:.2}")}</td></tr>
                                }).collect_view()}
                            </tbody>
                        </table>
                    }.into_any(),
                    None => view! { <p class="muted">"Fix the highlighted fields to see the modes."</p> }.into_any(),
                }}
                <p class="muted">"From the characteristic equation of the pinned-free beam with hub inertia and payload (rigid-body mode excluded)."</p>
                <div class="actions">
                    <button on:click=move |_| speed.set(measure_fd_speed(state).unwrap_or_else(|e| e))
                        disabled=invalid>"Measure FD speed"</button>
                    <span class="muted" aria-live="polite">{move || speed.get()}</span>
                </div>
                </Later>
                </Later>
            </div>
        </section>
    }
}
