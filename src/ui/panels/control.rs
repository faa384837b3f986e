//! The Control section: the closed-loop hub-angle controller test-bed
//! (engine::control). Controller settings validated beside each field,
//! "Run controller" (in 25 ms slices between browser tasks, so a long or
//! fine run leaves the page responsive; "Cancel run" stops it), plots of hub angle against reference, end
//! deflection and torque, the figures table, and a kept "reference design"
//! drawn as a second line (e.g. PD alone against PD + ZV). The arm and the
//! simulation settings (duration, segments, λ) come from the Simulation form.

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::control::forms::{FORM_KEYS, control_from_text};
use crate::engine::control::{
    ClosedLoop, ControlConfig, ControlError, ControlRun, EndFeedback, Figures, ReferenceKind,
    ShaperKind,
};
use crate::engine::core::settings::refusal;
use crate::engine::data::DataSet;
use crate::page::control as rows;
use crate::ui::browser;
use crate::ui::chart::Chart;
use crate::ui::components::charts::decimated;
use crate::ui::components::fields::{field_of, kept_choice, kept_number};
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::slices::run_in_slices;
use crate::ui::state::AppState;

/// One run with the label it is shown under.
#[derive(Clone, Debug)]
struct Design {
    label: String,
    run: ControlRun,
}

fn design_label(cfg: &ControlConfig) -> String {
    let mut s = format!("PD {}/{}", cfg.kp, cfg.kd);
    if cfg.shaper != ShaperKind::None {
        s.push_str(" + ");
        s.push_str(cfg.shaper.label());
    }
    if cfg.end_feedback != EndFeedback::None {
        s.push_str(&format!(" + {} {}", cfg.end_feedback.key(), cfg.end_gain));
    }
    s
}

fn points(data: &DataSet, name: &str) -> Vec<(f64, f64)> {
    data.column(name)
        .map(|c| decimated(data, c))
        .unwrap_or_default()
}

/// A time plot of `name` for the current design and the kept one.
fn plot(
    current: Option<&Design>,
    kept: Option<&Design>,
    name: &str,
    y_label: &str,
    with_reference: bool,
) -> Option<LinePlot> {
    let cur = current?;
    let mut lines = vec![Line::new(
        cur.label.clone(),
        points(&cur.run.data, name),
        PALETTE[0],
    )];
    if with_reference {
        lines.push(Line::new(
            "reference θ_s",
            points(&cur.run.data, "reference"),
            PALETTE[6],
        ));
    }
    if let Some(k) = kept {
        lines.push(Line::new(
            format!("{} (kept)", k.label),
            points(&k.run.data, name),
            PALETTE[1],
        ));
    }
    Some(LinePlot {
        title: format!("{y_label} against time"),
        x_label: "Time (s)".into(),
        y_label: y_label.into(),
        lines,
        ..Default::default()
    })
}

fn opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map_or_else(|| "–".into(), |x| format!("{:.*}", digits, x * scale))
}

/// Formats one figure of a run (figures, saturated flag).
type FigureCell = fn(&Figures, bool) -> String;

/// Rows of the figures table: (name with unit, cell of one run).
fn figure_rows() -> Vec<(&'static str, FigureCell)> {
    vec![
        ("Rise time 10–90 % (s)", |f, _| opt(f.rise_time, 1.0, 3)),
        ("Settling time 2 % (s)", |f, _| opt(f.settling_time, 1.0, 3)),
        ("Overshoot (%)", |f, _| opt(f.overshoot_percent, 1.0, 2)),
        ("Peak time (s)", |f, _| opt(f.peak_time, 1.0, 3)),
        ("Residual end deflection (mm)", |f, _| {
            opt(f.residual_vibration, 1e3, 4)
        }),
        ("Residual frequency (Hz)", |f, _| {
            opt(f.residual_frequency_hz, 1.0, 3)
        }),
        ("Residual damping ratio", |f, _| {
            opt(f.residual_damping, 1.0, 4)
        }),
        ("Peak end deflection (mm)", |f, _| {
            format!("{:.3}", f.peak_deflection * 1e3)
        }),
        ("Peak |torque| (N·m)", |f, _| {
            format!("{:.4}", f.peak_torque)
        }),
        ("Saturated", |f, s| {
            if s {
                format!("yes ({:.1} % of updates)", 100.0 * f.saturated_fraction)
            } else {
                "no".into()
            }
        }),
        ("Steady-state error (rad)", |f, _| {
            format!("{:.3e}", f.steady_state_error)
        }),
    ]
}

#[component]
pub fn ControlPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    // The form's numbers, in the engine form's order (FORM_KEYS); the
    // shaper frequency is optional: empty = the analytic default.
    let fields = rows::FIELDS.each_ref().map(|row| kept_number(state, row));
    let [
        kp,
        kd,
        target,
        move_time,
        period,
        limit,
        shaper_freq,
        shaper_damping,
        end_gain,
        settle,
    ] = fields;
    let reference = kept_choice::<ReferenceKind>(state, &rows::REFERENCE);
    let shaper = kept_choice::<ShaperKind>(state, &rows::SHAPER);
    let end_feedback = kept_choice::<EndFeedback>(state, &rows::END_FEEDBACK);

    let current = RwSignal::new(None::<Arc<Design>>);
    let kept = RwSignal::new(None::<Arc<Design>>);
    let status = RwSignal::new(String::new());
    let failed = RwSignal::new(false);
    // A run in slices, and the number a newer run or Cancel bumps to stop it.
    let running = RwSignal::new(false);
    let run_generation = StoredValue::new(0u64);

    // The configuration as `flexarm control` reads its options: one form.
    let config = move || -> Result<ControlConfig, String> {
        let base = ControlConfig {
            reference: reference.get(),
            shaper: shaper.get(),
            end_feedback: end_feedback.get(),
            ..ControlConfig::default()
        };
        let text = |key: &str| {
            let i = FORM_KEYS.iter().position(|k| *k == key)?;
            Some(fields[i].text.get())
        };
        control_from_text(&text, &base).map_err(|e| refusal(&e))
    };
    let setup_ok = move || state.setup.with(|s| s.is_ok());
    let ready = move || config().is_ok() && setup_ok();

    let run = move |_| {
        let Ok(setup) = state.setup.get_untracked() else {
            failed.set(true);
            status.set("Fix the highlighted Simulation fields first.".into());
            return;
        };
        let cfg = match config() {
            Ok(c) => c,
            Err(e) => {
                failed.set(true);
                status.set(e);
                return;
            }
        };
        let run = match ClosedLoop::new(&setup, &cfg) {
            Ok(run) => run,
            Err(e) => {
                failed.set(true);
                status.set(format!("Controller run stopped: {e}"));
                return;
            }
        };
        let generation = run_generation.get_value() + 1;
        run_generation.set_value(generation);
        running.set(true);
        let started = browser::now_ms();
        let done = move |r: ControlRun| {
            running.set(false);
            let ms = browser::now_ms() - started;
            failed.set(false);
            status.set(format!(
                "Ran {} s of closed loop ({} FD steps, control every {:.3} ms{}) in {:.0} ms",
                setup.sim.duration,
                r.fd_steps,
                r.control_period * 1e3,
                r.shaper_frequency_hz
                    .map(|f| format!(", shaper at {f:.3} Hz"))
                    .unwrap_or_default(),
                ms.max(1.0)
            ));
            crate::ui::embed::post_control(&r.figures, r.saturated);
            current.set(Some(Arc::new(Design {
                label: design_label(&cfg),
                run: r,
            })));
        };
        let stopped = move |e: ControlError| {
            running.set(false);
            failed.set(true);
            status.set(format!("Controller run stopped: {e}"));
        };
        let progress = move |run: &ClosedLoop| {
            let (steps, total) = run.progress();
            failed.set(false);
            status.set(format!(
                "Running the controller… {:.0} %",
                100.0 * steps as f64 / total.max(1) as f64
            ));
        };
        // As "Simulate": slices of about 25 ms, the rest in later tasks.
        run_in_slices(
            run,
            |run| run.step_n(4096),
            move || run_generation.get_value() == generation,
            progress,
            move |run| done(run.finish()),
            stopped,
        );
    };
    let cancel = move |_| {
        run_generation.set_value(run_generation.get_value() + 1);
        running.set(false);
        failed.set(false);
        status.set("Controller run cancelled.".into());
    };
    let keep = move |_| kept.set(current.get_untracked());
    let tune = move |_| {
        if let Some(d) = current.get_untracked() {
            let f = &d.run.figures;
            if let (Some(fd), Some(z)) = (f.residual_frequency_hz, f.residual_damping) {
                let z = z.clamp(0.0, 0.99);
                shaper_freq
                    .text
                    .set(format!("{:.4}", fd / (1.0 - z * z).sqrt()));
                shaper_damping.text.set(format!("{z:.4}"));
            }
        }
    };
    let can_tune = move || {
        current.with(|c| {
            c.as_ref().is_some_and(|d| {
                d.run.figures.residual_frequency_hz.is_some()
                    && d.run.figures.residual_damping.is_some()
            })
        })
    };

    let angle_plot = Signal::derive(move || {
        plot(
            current.get().as_deref(),
            kept.get().as_deref(),
            "hub_angle",
            "Hub angle (rad)",
            true,
        )
    });
    let deflection_plot = Signal::derive(move || {
        plot(
            current.get().as_deref(),
            kept.get().as_deref(),
            "end_deflection",
            "End deflection (m)",
            false,
        )
    });
    let torque_plot = Signal::derive(move || {
        plot(
            current.get().as_deref(),
            kept.get().as_deref(),
            "torque",
            "Torque (N·m)",
            false,
        )
    });
    let figures_table = move || {
        let cur = current.get()?;
        let k = kept.get();
        let rows = figure_rows()
            .into_iter()
            .map(|(name, value)| {
                let a = value(&cur.run.figures, cur.run.saturated);
                let b = k.as_ref().map(|k| value(&k.run.figures, k.run.saturated));
                view! { <tr><td>{name}</td><td>{a}</td>{b.map(|b| view! { <td>{b}</td> })}</tr> }
            })
            .collect_view();
        Some(view! {
            <table class="data" aria-label="Controller figures">
                <thead><tr><th>"Figure"</th><th>{cur.label.clone()}</th>
                    {k.as_ref().map(|k| view! { <th>{format!("{} (kept)", k.label)}</th> })}</tr></thead>
                <tbody>{rows}</tbody>
            </table>
        })
    };

    // The run's record, as `flexarm control` writes it (the simulation columns
    // plus the shaped reference); Results' "Import data" reads it back.
    let export_csv = move |_| {
        let Some(design) = current.get() else {
            return;
        };
        if let Err(e) =
            browser::download("flexarm-control.csv", "text/csv", &design.run.data.to_csv())
        {
            failed.set(true);
            status.set(e);
        }
    };
    view! {
        <section class="panel wide" aria-label="Control">
            <div class="card">
                <h2>"Controller test-bed"</h2>
                <p class="muted">"Collocated PD on hub angle and velocity, u = Kp (θ_s − θ) − Kd θ̇ − G_e·e, clamped to ±τ_max and held between updates; θ_s is the reference passed through the input shaper. The arm, duration, segments and stability factor are those of the Simulation section."</p>
                <form on:submit=move |ev| { ev.prevent_default(); }>
                    <fieldset>
                        <legend>"PD controller"</legend>
                        {field_of(kp, "control-kp")}
                        {field_of(kd, "control-kd")}
                        {field_of(period, "control-period")}
                        {field_of(limit, "control-torque-limit")}
                    </fieldset>
                    <fieldset>
                        <legend>"Reference move"</legend>
                        <div class="field">
                            <label for="control-reference">"Reference"</label>
                            <select id="control-reference" on:change=move |ev| {
                                if let Ok(k) = event_target_value(&ev).parse() { reference.set(k) }
                            }>
                                {ReferenceKind::ALL.iter().map(|k| view! {
                                    <option value=k.key() selected=move || reference.get() == *k>{k.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        {field_of(target, "control-target")}
                        {field_of(move_time, "control-move-time")}
                    </fieldset>
                    <fieldset>
                        <legend>"Input shaping"</legend>
                        <div class="field">
                            <label for="control-shaper">"Shaper"</label>
                            <select id="control-shaper" on:change=move |ev| {
                                if let Ok(k) = event_target_value(&ev).parse() { shaper.set(k) }
                            }>
                                {ShaperKind::ALL.iter().map(|k| view! {
                                    <option value=k.key() selected=move || shaper.get() == *k>{k.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        {field_of(shaper_freq, "control-shaper-frequency")}
                        {field_of(shaper_damping, "control-shaper-damping")}
                        <p class="muted">"Empty frequency: the analytic mode 1 of the arm with the hub held by the spring Kp. \"Tune to residual\" takes the frequency and damping of the last run's residual vibration."</p>
                    </fieldset>
                    <fieldset>
                        <legend>"End-point feedback"</legend>
                        <div class="field">
                            <label for="control-end-feedback">"End feedback"</label>
                            <select id="control-end-feedback" on:change=move |ev| {
                                if let Ok(k) = event_target_value(&ev).parse() { end_feedback.set(k) }
                            }>
                                {EndFeedback::ALL.iter().map(|k| view! {
                                    <option value=k.key() selected=move || end_feedback.get() == *k>{k.label()}</option>
                                }).collect_view()}
                            </select>
                        </div>
                        {field_of(end_gain, "control-end-gain")}
                        {field_of(settle, "control-settle-window")}
                    </fieldset>
                    <div class="actions">
                        <button type="button" class="primary" on:click=run disabled=move || !ready()>"Run controller"</button>
                        <button type="button" on:click=cancel disabled=move || !running.get()>"Cancel run"</button>
                        <button type="button" on:click=keep disabled=move || current.with(|c| c.is_none())>"Keep as reference design"</button>
                        <button type="button" on:click=move |_| kept.set(None) disabled=move || kept.with(|k| k.is_none())>"Clear reference design"</button>
                        <button type="button" on:click=tune disabled=move || !can_tune()>"Tune shaper to residual"</button>
                        <button type="button" on:click=export_csv disabled=move || current.with(|c| c.is_none())>"Export CSV"</button>
                    </div>
                </form>
                {move || (!setup_ok()).then(|| view! { <p class="error-text" role="alert">"Fix the highlighted Simulation fields first."</p> })}
                <p role="status" aria-live="polite" class:error=move || failed.get()>{move || status.get()}</p>
            </div>
            <div class="card">
                <h2>"Closed-loop response"</h2>
                <Chart label="Hub angle and reference" plot=angle_plot file="flexarm-control-hub-angle"/>
                <Chart label="End deflection" plot=deflection_plot file="flexarm-control-end-deflection"/>
                <Chart label="Control torque" plot=torque_plot file="flexarm-control-torque"/>
                {figures_table}
                <p class="muted">"Residual: peak |end deflection| from the end of the move (plus the shaper's span) and the settle window to the end of the run. Steady-state error: target minus the mean hub angle over the last 10 % of the run."</p>
            </div>
        </section>
    }
}
