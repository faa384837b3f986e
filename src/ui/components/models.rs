//! Trained models in the page: running an identification job in the worker,
//! turning its result into a validated [`TrainedModel`], restoring models from
//! sessions and model files, and the job progress view shared by the NN and
//! GA sections.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::DataSet;
use crate::engine::ident::{AnyModel, ModelFile, ModelMeta, Training};
use crate::engine::jobs::{JobEvent, JobKind, JobRequest, Stage};
use crate::ui::browser;
use crate::ui::chart::Chart;
use crate::ui::components::file_import::{FileImport, Imported};
use crate::ui::components::validated::{data_set_of, evaluate_on, restore_model};
use crate::ui::jobs;
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::scheduler;
use crate::ui::state::{AppState, JobProgress, TrainedModel};

pub use crate::ui::components::validated::model_name;

pub use crate::ui::jobs::Slot;

/// The progress view of `slot`'s job.
pub fn progress_of(state: AppState, slot: Slot) -> RwSignal<JobProgress> {
    match slot {
        Slot::Nn => state.nn_job,
        Slot::Ga => state.ga_job,
    }
}

thread_local! {
    /// Each section's last job, what "Retry" runs again.
    static LAST: RefCell<[Option<(JobKind, Problem)>; 2]> = const { RefCell::new([None, None]) };
}

/// Runs `slot`'s last job again, in a new worker (after its worker died).
pub fn retry_job(state: AppState, slot: Slot) {
    let last = LAST.with(|l| l.borrow()[slot as usize].clone());
    if let Some((kind, problem)) = last {
        start_job(state, slot, kind, problem);
    }
}

/// The identification data chosen in a section: input, output, split.
#[derive(Clone)]
pub struct Problem {
    pub data: Arc<DataSet>,
    pub input: String,
    pub output: String,
    pub split: usize,
}

/// Starts `kind` on `problem` in a worker of the pool, replacing `slot`'s
/// job if it has one (the section asked first); progress goes to `slot`.
pub fn start_job(state: AppState, slot: Slot, kind: JobKind, problem: Problem) {
    let progress = progress_of(state, slot);
    LAST.with(|l| l.borrow_mut()[slot as usize] = Some((kind.clone(), problem.clone())));
    let (Some(u), Some(y)) = (
        problem.data.column(&problem.input),
        problem.data.column(&problem.output),
    ) else {
        progress.set(JobProgress {
            message: "The data set has no such columns.".into(),
            failed: true,
            ..Default::default()
        });
        return;
    };
    let method = kind.method();
    let request = JobRequest {
        kind,
        u: u.to_vec(),
        y: y.to_vec(),
        estimation: (0, problem.split),
        meta: ModelMeta::identified(
            method,
            &problem.data,
            &problem.input,
            &problem.output,
            problem.split,
        ),
    };
    let total = match &request.kind {
        JobKind::Mlp(c) => c.epoch_budget(),
        JobKind::Ls(_) | JobKind::Rbf(_) | JobKind::Frols(_) => 1,
        JobKind::Ga(c) => c.ga.generations,
        JobKind::GaOrders { cfg, lowest } => {
            (cfg.order + 1).saturating_sub(*lowest) * cfg.ga.generations
        }
    };
    let started = browser::now_ms();
    progress.set(JobProgress {
        running: true,
        total,
        started_ms: started,
        ..Default::default()
    });
    // Progress is coalesced: the worker posts one message per generation or
    // epoch, often several per frame; they are queued and applied in one
    // update (one redraw of the bar and the curve) per animation frame.
    type Queued = (
        usize,
        usize,
        f64,
        Option<f64>,
        Option<Stage>,
        Option<String>,
    );
    let queued: Rc<RefCell<Vec<Queued>>> = Rc::default();
    let flush = {
        let queued = queued.clone();
        Rc::new(move || {
            let items = std::mem::take(&mut *queued.borrow_mut());
            // A frame scheduled by an earlier job of this slot changes nothing.
            if items.is_empty() || progress.with_untracked(|p| p.started_ms != started) {
                return;
            }
            progress.update(|p| {
                p.waiting = false;
                for (done, total, best, mean, stage, best_model) in items {
                    if let Some(json) = best_model {
                        p.best_model = Some((done, json));
                    }
                    p.done = done;
                    p.total = total;
                    p.best.push(best);
                    if let Some(stage) = stage {
                        p.free_run.push(stage.phase == Training::FreeRun);
                        p.stage = stage.to_string();
                    }
                    if let Some(m) = mean {
                        p.mean.push(m);
                    }
                }
            });
        })
    };
    let flushed = flush.clone();
    let kept_problem = problem.clone();
    let died = move |reason: String| {
        // What was received before the worker died goes on screen first.
        flushed();
        // The GA's best model so far joins the models, marked (validated
        // in a piece of the page's queue, as a finished job's model).
        if let Some((generation, json)) = progress.with_untracked(|p| p.best_model.clone()) {
            let data = kept_problem.data.clone();
            scheduler::push(scheduler::key(), "the model's validation", move || {
                if let Ok(mut m) = restore_model(state, &json, Some(data)) {
                    m.name = format!("{} (best so far, run stopped)", m.name);
                    m.train_ms = browser::now_ms() - started;
                    let (id, name) = (m.id, m.name.clone());
                    state.models.update(|ms| ms.push(Arc::new(m)));
                    state.selected_model.set(Some(id));
                    progress.update(|p| {
                        p.message.push_str(&format!(
                            " The best model so far (generation {generation}) is kept: {name}."
                        ))
                    });
                }
            });
        }
        progress.update(|p| {
            p.running = false;
            p.waiting = false;
            p.failed = true;
            p.died = true;
            // The curve so far stays; settings and models are untouched.
            p.message = format!(
                "The background worker stopped after {} of {}: {reason}. Your settings and models are kept; Retry runs the same {} in a new worker.",
                p.done,
                p.total,
                slot.job_name().to_ascii_lowercase()
            );
        });
    };
    let result = jobs::start(
        slot,
        &request,
        move |event| match event {
            JobEvent::Progress {
                done,
                total,
                best,
                mean,
                stage,
                best_model,
            } => {
                let first = {
                    let mut q = queued.borrow_mut();
                    q.push((done, total, best, mean, stage, best_model));
                    q.len() == 1
                };
                if first {
                    let flush = flush.clone();
                    request_animation_frame(move || flush());
                }
            }
            JobEvent::Finished {
                model_json,
                history,
                ls_sse,
                note,
            } => {
                flush();
                let ms = browser::now_ms() - started;
                // The result is used in pieces of the page's work queue
                // (ui::scheduler), so that no task is long: here the model
                // file is read; in a piece the model is validated (OSA, MPO,
                // correlation tests); in the next it joins the models, and
                // each chart it changes redraws in a piece of its own.
                let file = ModelFile::from_json(&model_json);
                let problem = problem.clone();
                scheduler::push(scheduler::key(), "the model's validation", move || {
                    let prepared =
                        file.map(|f| prepare_model(state, f, &model_json, &problem, ls_sse, ms));
                    scheduler::push(scheduler::key(), "the model tables", move || {
                        let outcome = prepared.map(|model| {
                            let name = model.name.clone();
                            let id = model.id;
                            state.models.update(|m| m.push(Arc::new(model)));
                            state.selected_model.set(Some(id));
                            name
                        });
                        // A job started in between owns the progress view now.
                        if progress.with_untracked(|p| p.started_ms != started) {
                            return;
                        }
                        match outcome {
                            Ok(name) => progress.update(|p| {
                                p.running = false;
                                // The epochs actually run (training stops early), not the budget.
                                p.done = match slot {
                                    Slot::Nn if history.len() > 1 => history.len().min(p.total),
                                    _ => p.total,
                                };
                                if p.best.len() < history.len() {
                                    p.best = history.clone();
                                }
                                let steps = match slot {
                                    Slot::Nn if history.len() > 1 => format!(", {} epochs", history.len()),
                                    Slot::Ga => format!(", {} generations", history.len()),
                                    _ => String::new(),
                                };
                                let note = if note.is_empty() { String::new() } else { format!("; {note}") };
                                p.message = format!("Trained {name} in {ms:.0} ms (in the worker, including its start{steps}{note})");
                            }),
                            Err(e) => progress.update(|p| {
                                p.running = false;
                                p.failed = true;
                                p.message = format!("The result could not be used: {e}");
                            }),
                        }
                    });
                });
            }
            // Taken by ui::jobs; never a job's.
            JobEvent::Ready => {}
            JobEvent::Failed { message } => {
                flush();
                progress.update(|p| {
                    p.running = false;
                    p.failed = true;
                    p.message = format!("Stopped: {message}");
                })
            }
        },
        died,
    );
    match result {
        Ok(waiting) => progress.update(|p| p.waiting = waiting),
        Err(e) => progress.set(JobProgress {
            message: e,
            failed: true,
            ..Default::default()
        }),
    }
}

/// Cancels the job of `slot`.
pub fn cancel_job(state: AppState, slot: Slot) {
    jobs::cancel(slot);
    progress_of(state, slot).update(|p| {
        p.running = false;
        p.waiting = false;
        p.message = format!("Cancelled after {} of {}.", p.done, p.total);
    });
}

/// A finished job's model file (`file`, read from `json`) as a validated
/// [`TrainedModel`] on the job's data (not yet in the models).
fn prepare_model(
    state: AppState,
    file: ModelFile,
    json: &str,
    problem: &Problem,
    ls_sse: Option<f64>,
    ms: f64,
) -> TrainedModel {
    TrainedModel {
        id: state.take_model_id(),
        name: model_name(&file),
        method: file.meta.method,
        output: file.meta.output.clone(),
        history: file.meta.history.clone(),
        evaluation: evaluate_on(&file, json, &problem.data, problem.split),
        validation_data: Some(problem.data.clone()),
        data_set: data_set_of(&file),
        file_json: json.to_string(),
        ls_sse,
        train_ms: ms,
    }
}

/// The ARX model of a trained model, if it is linear.
pub fn arx_of(m: &TrainedModel) -> Option<crate::engine::ident::arx::ArxModel> {
    match ModelFile::from_json(&m.file_json).ok()?.model {
        AnyModel::Arx(a) => Some(a),
        _ => None,
    }
}

/// `max |pole|` of a linear model (below 1: stable), "–" for networks.
pub fn max_pole_text(m: &TrainedModel) -> String {
    arx_of(m).map_or_else(
        || "–".into(),
        |a| {
            let p = a.max_pole_modulus();
            // Enough digits to tell a pole next to the circle from one on
            // it (the GA's radii reach 1 − 1e-8: "1.00000" read as marginal).
            let gap = (1.0 - p).abs();
            let digits = if gap > 0.0 {
                ((-gap.log10()).ceil() as usize + 1).clamp(5, 12)
            } else {
                5
            };
            format!("{p:.digits$}{}", if p < 1.0 { "" } else { " (unstable)" })
        },
    )
}

/// Shortest interval between redraws of a running job's live curve, ms.
const CURVE_MS: f64 = 100.0;

/// Progress bar, live error curve, and the last outcome of a job slot.
#[component]
pub fn JobView(which: Slot, label: &'static str, curve_label: &'static str) -> impl IntoView {
    let state = expect_context::<AppState>();
    let progress = progress_of(state, which);
    // While the job runs the live curve is redrawn at most every CURVE_MS (a
    // chart draw is 3-10 ms of the main thread; the bar and the status
    // follow every frame); the last draw comes when the job ends.
    let curve_tick = RwSignal::new(0u32);
    let drawn_at = StoredValue::new(f64::NEG_INFINITY);
    Effect::new(move |_| {
        // At once when the job ends or a new one clears the curve.
        let at_once = progress.with(|p| !p.running || p.best.is_empty());
        let now = browser::now_ms();
        if at_once || now - drawn_at.get_value() >= CURVE_MS {
            drawn_at.set_value(now);
            curve_tick.update(|n| *n += 1);
        }
    });
    let curve = Signal::derive(move || {
        curve_tick.track();
        progress.with_untracked(|p| {
            if p.best.is_empty() {
                return None;
            }
            // MLP: the one-step and the free-run phases as two lines.
            let phase = |free: bool| -> Vec<(f64, f64)> {
                p.best
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| p.free_run.get(*i).copied().unwrap_or(false) == free)
                    .map(|(i, v)| ((i + 1) as f64, *v))
                    .collect()
            };
            let mut lines = if p.free_run.iter().any(|&f| f) {
                vec![
                    Line::new("one-step SSE", phase(false), PALETTE[0]),
                    Line::new("free-run SSE", phase(true), PALETTE[2]),
                ]
            } else {
                vec![Line::new("best SSE", phase(false), PALETTE[0])]
            };
            if !p.mean.is_empty() {
                lines.push(Line::new(
                    "mean SSE",
                    p.mean
                        .iter()
                        .enumerate()
                        .map(|(i, v)| ((i + 1) as f64, *v))
                        .collect(),
                    PALETTE[1],
                ));
            }
            Some(LinePlot {
                title: curve_label.to_string(),
                x_label: if which == Slot::Ga {
                    "Generation".into()
                } else {
                    "Epoch".into()
                },
                y_label: "Sum-squared error (log)".into(),
                lines,
                log_y: true,
                ..Default::default()
            })
        })
    });
    view! {
        <div class="progress-row">
            <div role="progressbar" aria-label=label
                aria-valuemin="0"
                aria-valuenow=move || progress.with(|p| p.done).to_string()
                aria-valuemax=move || progress.with(|p| p.total.max(1)).to_string()
                class="grow">
                <progress max=move || progress.with(|p| p.total.max(1)) value=move || progress.with(|p| p.done) aria-hidden="true"></progress>
            </div>
            <span class="muted">{move || progress.with(|p| format!("{} / {}", p.done, p.total))}</span>
        </div>
        <p role="status" class:error=move || progress.with(|p| p.failed)>
            {move || progress.with(|p| if p.waiting {
                "Waiting for a free worker: the other section's job is running; this one starts when it ends.".to_string()
            } else if p.running {
                format!("Running… {}{} SSE {}", p.stage, if p.stage.is_empty() { "best" } else { ":" }, p.best.last().map(|v| format!("{v:.4e}")).unwrap_or_default())
            } else {
                p.message.clone()
            })}
        </p>
        {move || progress.with(|p| p.best_model.as_ref().map(|(g, json)| (*g, json.clone()))).and_then(|(generation, json)| {
            // The GA's best so far, while it runs and after its worker died.
            let file = ModelFile::from_json(&json).ok()?;
            let (running, died) = progress.with(|p| (p.running, p.died));
            (running || died).then(|| view! {
                <p class="muted">{format!("Best model so far: {} at generation {generation}", model_name(&file))}</p>
            })
        })}
        <Show when=move || progress.with(|p| p.died && !p.running)>
            <div class="actions">
                <button on:click=move |_| retry_job(state, which)>"Retry"</button>
            </div>
        </Show>
        <Chart label=curve_label plot=curve file=curve_label.to_ascii_lowercase().replace(' ', "-") height=260/>
    }
}

/// The models of this session: export one as JSON, import a model file, remove.
#[component]
pub fn ModelFiles() -> impl IntoView {
    let state = expect_context::<AppState>();
    let message = RwSignal::new(None::<(bool, String)>);
    let on_import = Callback::new(move |(name, text): Imported| {
        let data = state.data.get_untracked();
        match text.and_then(|t| restore_model(state, &t, data)) {
            Ok(m) => {
                let id = m.id;
                message.set(Some((false, format!("Imported {} from {name}.", m.name))));
                state.models.update(|ms| ms.push(Arc::new(m)));
                state.selected_model.set(Some(id));
            }
            Err(e) => message.set(Some((true, format!("Model not imported: {name}: {e}")))),
        }
    });
    let export = move |json: String, name: String| {
        let file = format!(
            "{}.json",
            name.replace([' ', '·', '='], "_").replace("__", "_")
        );
        if let Err(e) = browser::download(&file, "application/json", &json) {
            state.error(e);
        }
    };
    view! {
        <h3>"Models"</h3>
        <table class="data" aria-label="Models">
            <thead><tr><th>"Model"</th><th>"Data set"</th><th>"Test fit % (free run)"</th><th>"max |pole|"</th><th><span class="sr-only">"Actions"</span></th></tr></thead>
            <tbody>
                {move || state.models.get().into_iter().map(|m| {
                    let json = m.file_json.clone();
                    let name = m.name.clone();
                    let id = m.id;
                    let fit = m.evaluation.as_ref().map(|e| format!("{:.1}", e.test.mpo.fit_percent)).unwrap_or_else(|| "–".into());
                    view! { <tr>
                        <td>{m.name.clone()}</td><td>{m.data_set.clone()}</td><td>{fit}</td><td>{max_pole_text(&m)}</td>
                        <td>
                            <button on:click=move |_| export(json.clone(), name.clone())>"Export model"</button>
                            " "
                            <button on:click=move |_| state.models.update(|ms| ms.retain(|x| x.id != id))>"Remove"</button>
                        </td>
                    </tr> }
                }).collect_view()}
            </tbody>
        </table>
        <div class="actions">
            <FileImport label="Import model" input_label="Model file" accept=".json,application/json" max_bytes=16e6 on_import=on_import/>
        </div>
        {move || message.get().map(|(err, m)| view! { <p role="alert" class:error-text=err>{m}</p> })}
    }
}
