//! The Sweep section: how the resonances move with one parameter. The
//! fields ("Parameter", "From", "To", "Steps", "Modes", "Workers") are
//! checked by the engine's [`SweepPlan::new`] against the Simulation
//! section's settings (the message stands beside the field; "Run sweep"
//! waits until all are valid); the values run on a pool of Web Workers
//! ([`sweep_pool`]) with a progress bar and Cancel; the chart "Modes against
//! parameter" (analytic lines, FD points) and a table fill in as values
//! land; Export CSV. The settings are kept with the other sections' (and
//! settable from the URL as `sweep-param`, `sweep-from`, …), the last
//! result in the session.

use std::cell::Cell;
use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::in_sentence;
use crate::engine::sim::params::FieldError;
use crate::engine::sweep::{
    DEFAULT_SWEEP_MODES, SweepParam, SweepPlan, SweepPoint, SweepResult, SweepText, sweep_field,
};
use crate::page::sweep::{self as rows, MAX_WORKERS};
use crate::ui::browser;
use crate::ui::chart::Chart;
use crate::ui::components::fields::{field_of, kept_number, kept_text};
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::AppState;
use crate::ui::sweep_pool::{self, OnPoint, SweepJob};

/// Least time between two redraws of a running sweep's chart and table, ms.
/// Values land every few milliseconds on a multi-core machine; drawing the
/// chart for each one on the page's thread took a share of a core from the
/// workers and from the page's frames.
const REDRAW_MS: i32 = 100;

fn start_sweep(state: AppState, plan: SweepPlan, workers: usize) {
    let total = plan.values.len();
    state.sweep_job.set(SweepJob {
        running: true,
        total,
        started_ms: browser::now_ms(),
        plan: Some(plan.clone()),
        points: vec![None; total],
        workers,
        ..Default::default()
    });
    let redraw_pending = Rc::new(Cell::new(false));
    let on_point: OnPoint = Rc::new(move |i, point| {
        let mut finished = None;
        state.sweep_job.update(|job| {
            if !job.running {
                return;
            }
            match point {
                Ok(p) if i < job.points.len() && job.points[i].is_none() => {
                    job.points[i] = Some(p);
                    job.done += 1;
                }
                Ok(_) => {}
                Err(e) => {
                    job.running = false;
                    job.failed = true;
                    job.message = format!("Sweep stopped: {e}");
                    sweep_pool::cancel();
                    return;
                }
            }
            if job.done == job.total
                && let Some(plan) = &job.plan
            {
                job.running = false;
                let ms = browser::now_ms() - job.started_ms;
                let s = &plan.base.sim;
                job.message = format!(
                    "Swept {} {} values (n = {}, {} s each) in {ms:.0} ms on {} worker{}",
                    job.total,
                    in_sentence(plan.param.spec().label.into()),
                    s.segments,
                    s.duration,
                    job.workers,
                    if job.workers == 1 { "" } else { "s" }
                );
                let points = job.points.iter().flatten().cloned().collect();
                finished = Some(SweepResult::from_points(plan, points));
            }
        });
        // The progress bar follows every value; the chart and table redraw
        // at most every REDRAW_MS while values land, and when the sweep ends.
        if !redraw_pending.replace(true) {
            let pending = redraw_pending.clone();
            wasm_bindgen_futures::spawn_local(async move {
                browser::sleep_ms(REDRAW_MS).await;
                pending.set(false);
                state.sweep_job.update(|j| j.redraws += 1);
            });
        }
        if let Some(r) = finished {
            state.sweep_result.set(Some(Arc::new(r)));
        }
    });
    if let Err(e) = sweep_pool::start(&plan, workers, on_point) {
        state.sweep_job.update(|job| {
            job.running = false;
            job.failed = true;
            job.message = format!("Sweep not started: {e}");
        });
    }
}

/// Stops the running sweep (also the header's running-jobs line, `ui::app`).
pub fn cancel_sweep(state: AppState) {
    sweep_pool::cancel();
    state.sweep_job.update(|job| {
        if job.running {
            job.running = false;
            job.message = format!(
                "Sweep cancelled after {} of {} values.",
                job.done, job.total
            );
        }
    });
}

/// The chart of `rows` (value, point): one line per analytic mode, the FD
/// modes as points in the same colour.
fn modes_plot(param: SweepParam, rows: &[(f64, &SweepPoint)]) -> LinePlot {
    let modes = rows
        .iter()
        .map(|r| r.1.analytic_hz.len())
        .max()
        .unwrap_or(0);
    let spec = param.spec();
    let mut plot = LinePlot {
        title: format!(
            "Natural frequencies against {}",
            in_sentence(spec.label.into())
        ),
        x_label: format!("{} ({})", spec.label, spec.unit),
        y_label: "Frequency (Hz)".into(),
        ..Default::default()
    };
    for k in 0..modes {
        let colour = PALETTE[k % PALETTE.len()];
        let analytic = rows
            .iter()
            .filter_map(|(v, p)| p.analytic_hz.get(k).map(|f| (*v, *f)))
            .collect();
        let fd = rows
            .iter()
            .filter_map(|(v, p)| p.fd_hz.get(k).copied().flatten().map(|f| (*v, f)))
            .collect();
        let (a, f) = if k == 0 {
            ("analytic (lines)", "FD (points)")
        } else {
            ("", "")
        };
        plot.lines.push(Line::new(a, analytic, colour));
        plot.dots.push(Line::new(f, fd, colour));
    }
    plot
}

// The "Modes" label states the default.
const _: () = assert!(DEFAULT_SWEEP_MODES == 3);

/// The plan of the form's settings, or every reason it is refused.
type Checked = Memo<Result<SweepPlan, Vec<FieldError>>>;

/// The message for setting `key`, if the plan is refused on it.
fn problem(plan: Checked, key: &str) -> Option<String> {
    plan.with(|p| match p {
        Ok(_) => None,
        Err(errors) => errors
            .iter()
            .find(|e| e.key == key)
            .map(|e| e.message.clone()),
    })
}

/// A text field of the sweep with its message beside it; `unit` adds the
/// swept parameter's unit to the label ("From (kg)").
#[component]
fn SweepField(
    key: &'static str,
    name: String,
    #[prop(optional)] unit: bool,
    text: RwSignal<String>,
    plan: Checked,
    param: RwSignal<String>,
) -> impl IntoView {
    let id = format!("sweep-{key}");
    let err_id = format!("sweep-{key}-error");
    view! {
        <div class="field" class:invalid=move || problem(plan, key).is_some()>
            <label for=id.clone()>{move || if unit {
                format!("{name} ({})", SweepParam::parse(&param.get()).unwrap_or_default().spec().unit)
            } else {
                name.clone()
            }}</label>
            <input type="text" id=id inputmode="decimal" autocomplete="off" spellcheck="false"
                prop:value=move || text.get()
                on:input=move |ev| text.set(event_target_value(&ev))
                aria-invalid=move || problem(plan, key).is_some().to_string()
                aria-describedby=err_id.clone()/>
            <span class="error" id=err_id aria-live="polite">{move || problem(plan, key)}</span>
        </div>
    }
}

/// The table of a sweep as HTML (numbers and the parameter's label only).
fn table_html(param: SweepParam, rows: &[(f64, &SweepPoint)]) -> String {
    let spec = param.spec();
    let n = rows
        .iter()
        .map(|r| r.1.analytic_hz.len())
        .max()
        .unwrap_or(0);
    let mut h = format!("<thead><tr><th>{} ({})</th>", spec.label, spec.unit);
    for k in 1..=n {
        h.push_str(&format!(
            "<th>Mode {k} analytic (Hz)</th><th>Mode {k} FD (Hz)</th>"
        ));
    }
    h.push_str("</tr></thead><tbody>");
    for (v, p) in rows {
        h.push_str(&format!("<tr><td>{}</td>", crate::ui::plot::tick(*v)));
        for k in 0..n {
            let a = p
                .analytic_hz
                .get(k)
                .map_or("–".into(), |f| format!("{f:.2}"));
            let f = p.fd_hz.get(k).copied().flatten();
            let f = f.map_or("not found".into(), |f| format!("{f:.2}"));
            h.push_str(&format!("<td>{a}</td><td>{f}</td>"));
        }
        h.push_str("</tr>");
    }
    h + "</tbody>"
}

/// The rows to show: the running sweep's points so far, else the last result.
fn with_rows<R>(
    state: AppState,
    f: impl FnOnce(SweepParam, &[(f64, &SweepPoint)]) -> R,
) -> Option<R> {
    let job = state.sweep_job.read();
    if job.running
        && let Some(plan) = &job.plan
    {
        let rows: Vec<(f64, &SweepPoint)> = plan
            .values
            .iter()
            .zip(&job.points)
            .filter_map(|(v, p)| p.as_ref().map(|p| (*v, p)))
            .collect();
        return Some(f(plan.param, &rows));
    }
    drop(job);
    let r = state.sweep_result.get()?;
    let param = SweepParam::parse(&r.param).ok()?;
    let points: Vec<SweepPoint> = r
        .analytic_hz
        .iter()
        .zip(&r.fd_hz)
        .map(|(a, f)| SweepPoint {
            analytic_hz: a.clone(),
            fd_hz: f.clone(),
        })
        .collect();
    let rows: Vec<(f64, &SweepPoint)> = r.values.iter().copied().zip(&points).collect();
    Some(f(param, &rows))
}

/// [`with_rows`], tracking only `redraw` (a running sweep's redraws, its
/// start and end) and the kept result, not every value that lands.
fn redrawn_rows<R>(
    state: AppState,
    redraw: Memo<(bool, u64, u64)>,
    f: impl FnOnce(SweepParam, &[(f64, &SweepPoint)]) -> R,
) -> Option<R> {
    redraw.track();
    state.sweep_result.track();
    untrack(|| with_rows(state, f))
}

#[component]
pub fn SweepPanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    // Raw text, as the rows of page::sweep keep and link it.
    let param_text = kept_text(state, &rows::PARAM);
    let from = kept_text(state, &rows::FROM);
    let to = kept_text(state, &rows::TO);
    let steps = kept_text(state, &rows::STEPS);
    let modes = kept_text(state, &rows::MODES);
    let modes_row = sweep_field("modes");
    let modes_label = format!("{} (empty: {})", modes_row.label, modes_row.default_text());
    let auto = sweep_pool::default_workers();
    let workers = kept_number(state, &rows::WORKERS);
    let plan: Checked = Memo::new(move |_| {
        let Ok(setup) = state.setup.get() else {
            return Err(vec![FieldError {
                key: "form",
                message: "fix the highlighted fields of the Simulation section first".into(),
            }]);
        };
        SweepPlan::new(
            &setup,
            &SweepText {
                param: param_text.get(),
                from: from.get(),
                to: to.get(),
                steps: steps.get(),
                modes: modes.get(),
            },
        )
    });
    let job = state.sweep_job;
    let running = move || job.with(|j| j.running);
    let invalid = move || plan.with(|p| p.is_err()) || workers.error().is_some();
    let run = move || {
        let Ok(plan) = plan.get_untracked() else {
            return;
        };
        let w = if workers.text.with_untracked(|t| t.trim().is_empty()) {
            auto
        } else {
            match workers.value() {
                Ok(v) => v as usize,
                Err(_) => return,
            }
        };
        start_sweep(state, plan, w);
    };
    // The chart and table follow the redraws asked for (and the sweep's
    // start and end), not every value.
    let redraw = Memo::new(move |_| job.with(|j| (j.running, j.redraws, j.started_ms.to_bits())));
    let chart = Signal::derive(move || redrawn_rows(state, redraw, modes_plot));
    let export = move |_| {
        if let Some(r) = state.sweep_result.get_untracked()
            && let Err(e) = browser::download("flexarm-sweep.csv", "text/csv", &r.to_csv())
        {
            state.error(e);
        }
    };
    view! {
        <section class="panel" aria-label="Sweep">
            <div class="card">
                <h2>"Parameter sweep"</h2>
                <p class="muted">"The arm and simulation settings are the Simulation section's; one parameter runs over a range. Per value: the analytic modes, and the modes measured on an FD run (peaks of the end deflection's spectrum after a short torque kick)."</p>
                <form on:submit=move |ev| { ev.prevent_default(); if !invalid() && !running() { run(); } }>
                    <div class="field">
                        <label for="sweep-param">"Parameter"</label>
                        <select id="sweep-param" on:change=move |ev| param_text.set(event_target_value(&ev))>
                            {SweepParam::ALL.iter().map(|p| view! {
                                <option value=p.key() selected=move || param_text.get() == p.key()>{p.label()}</option>
                            }).collect_view()}
                        </select>
                    </div>
                    <SweepField key="from" name="From".to_string() unit=true text=from plan=plan param=param_text/>
                    <SweepField key="to" name="To".to_string() unit=true text=to plan=plan param=param_text/>
                    <SweepField key="steps" name=sweep_field("steps").label.to_string() text=steps plan=plan param=param_text/>
                    <SweepField key="modes" name=modes_label text=modes plan=plan param=param_text/>
                    {field_of(workers, "sweep-workers")}
                    <p class="muted">{format!("Workers empty: {auto} (one per core, at most {MAX_WORKERS}).")}</p>
                    <p class="error">{move || problem(plan, "form")}</p>
                    <div class="actions">
                        <button type="submit" class="primary" disabled=move || invalid() || running()>"Run sweep"</button>
                        <button type="button" on:click=move |_| cancel_sweep(state) disabled=move || !running()>"Cancel sweep"</button>
                        <button type="button" on:click=export disabled=move || state.sweep_result.with(|r| r.is_none())>"Export sweep CSV"</button>
                    </div>
                    <Show when=running>
                        <div class="progress-row">
                            <div role="progressbar" aria-label="Sweep progress" aria-valuemin="0"
                                aria-valuenow=move || job.with(|j| j.done).to_string()
                                aria-valuemax=move || job.with(|j| j.total.max(1)).to_string() class="grow">
                                <progress aria-hidden="true" max=move || job.with(|j| j.total.max(1)) value=move || job.with(|j| j.done)></progress>
                            </div>
                        </div>
                    </Show>
                    <p role="status" aria-live="polite" data-started=move || job.with(|j| j.started_ms.to_string()) class:error=move || job.with(|j| j.failed)>{move || job.with(|j| j.message.clone())}</p>
                </form>
            </div>
            <div class="card">
                <h2>"Modes against parameter"</h2>
                <Chart label="Modes against parameter" plot=chart file="sweep-modes" zoom=false/>
                <table class="data" aria-label="Sweep modes" inner_html=move || redrawn_rows(state, redraw, table_html).unwrap_or_default()></table>
            </div>
        </section>
    }
}
