//! The page in a course page's frame (docs/interfaces.md 4.4, version 1):
//! the sections shown and the fields locked by the link (`page::frame`),
//! and the messages posted to the host page: `flexarm:ready` once,
//! `flexarm:resize` (and the LMS string `lti.frameResize`) whenever the
//! content height changes, `flexarm:result` after each finished run.
//!
//! Messages go to `window.parent` with the link's `host-origin` as the
//! target origin, never `*`: the browser drops them when the parent is
//! another origin, so a page that frames the app uninvited learns nothing.
//! Without `host-origin` nothing is posted. The page listens to no message:
//! it takes no command from its parent.

use std::cell::{Cell, RefCell};
use std::collections::BTreeSet;
use std::rc::Rc;

use leptos::prelude::*;
use serde::Serialize;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::engine::control::Figures;
use crate::engine::signal::ExcitationKind;
use crate::engine::validation::Evaluation;
use crate::page::frame::Frame;
use crate::page::simulation;
use crate::ui::components::charts::psd;
use crate::ui::state::{AppState, Tab};

/// The contract's version, in every object message.
pub const VERSION: u32 = 1;

/// The column whose spectral peaks a simulation's result lists.
const PEAK_SIGNAL: &str = "end_deflection";

thread_local! {
    /// The link's `host-origin`, set once by [`start`].
    static HOST: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// What the frame keys chose, for the view (provided as context).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameView {
    /// The sections shown, in order.
    pub sections: Vec<Tab>,
    /// The Simulation form keys locked (`excitation` included).
    pub locked: Vec<String>,
}

impl FrameView {
    pub fn is_locked(&self, key: &str) -> bool {
        self.locked.iter().any(|k| k == key)
    }
}

/// Whether `key` can be locked: a Simulation form field or the excitation.
pub fn lockable(key: &str) -> bool {
    key == simulation::EXCITATION || simulation::is_field(key)
}

/// Applies the frame keys: the sections and the open tab among them, the
/// locks (at the link's value, `given` its other keys, else the preset's),
/// the theme (`ui::theme`); starts the messages. Call after the link's settings are
/// applied.
pub fn start(state: AppState, frame: &Frame, given: &[(String, String)]) -> FrameView {
    let sections: Vec<Tab> = match &frame.sections {
        Some(ids) => ids
            .iter()
            .filter_map(|id| Tab::ALL.iter().copied().find(|t| t.id() == id))
            .collect(),
        None => Tab::ALL.to_vec(),
    };
    if !sections.contains(&state.tab.get_untracked()) {
        state.tab.set(sections[0]);
    }
    let view = FrameView {
        sections,
        locked: frame.lock.clone(),
    };
    hold_locks(state, &frame.lock, given);
    super::theme::start(frame.theme);
    HOST.with(|h| *h.borrow_mut() = frame.host_origin.clone());
    if frame.host_origin.is_some() {
        announce(state, view.clone());
    }
    view
}

/// Keeps every locked field at its locked value: whatever changes it (a
/// session import, "Reset to preset", a script) is undone at once. The
/// fields are also read-only in the view; this is what makes it hold.
fn hold_locks(state: AppState, lock: &[String], given: &[(String, String)]) {
    if lock.is_empty() {
        return;
    }
    let defaults = simulation::default_texts();
    let in_link = |k: &str| given.iter().any(|(g, _)| g == k);
    let mut texts = Vec::new();
    let mut kind = None;
    for key in lock {
        if key == "excitation" {
            kind = Some(if in_link(key) {
                state.excitation.get_untracked()
            } else {
                ExcitationKind::default()
            });
        } else {
            let value = if in_link(key) {
                state.text(key)
            } else {
                defaults.get(key).cloned().unwrap_or_default()
            };
            texts.push((key.clone(), value));
        }
    }
    Effect::new(move |_| {
        let changed: Vec<_> = state.texts.with(|t| {
            texts
                .iter()
                .filter(|(k, v)| t.get(k) != Some(v))
                .cloned()
                .collect()
        });
        for (k, v) in changed {
            state.set_text(&k, v);
        }
        if let Some(kind) = kind
            && state.excitation.get() != kind
        {
            state.excitation.set(kind);
        }
    });
}

fn body() -> Option<web_sys::HtmlElement> {
    web_sys::window()?.document()?.body()
}

/// Posts `message` to the parent at the host origin, if there is both.
fn post(message: &JsValue) {
    let Some(origin) = HOST.with(|h| h.borrow().clone()) else {
        return;
    };
    let Some(window) = web_sys::window() else {
        return;
    };
    let Ok(Some(parent)) = window.parent() else {
        return;
    };
    // Not framed: the parent is the page itself, which listens to nothing.
    if js_sys::Object::is(&parent, &window) {
        return;
    }
    let _ = parent.post_message(message, &origin);
}

/// An object message: `type` and `version`, then the message's own fields.
/// Typed, and written by serde_json's writer as the page's files are: a
/// `serde_json::Value` built with `json!` linked a second serializer and
/// its map (docs/performance.md, "Room for issues 27-28").
#[derive(Serialize)]
struct Message<'a, F> {
    #[serde(rename = "type")]
    kind: &'a str,
    version: u32,
    #[serde(flatten)]
    fields: F,
}

/// `flexarm:ready`'s fields.
#[derive(Serialize)]
struct Ready<'a> {
    sections: Vec<&'a str>,
    tab: &'a str,
}

/// `flexarm:resize`'s field.
#[derive(Serialize)]
struct Resize {
    height: i32,
}

/// `flexarm:result`'s fields after a simulation.
#[derive(Serialize)]
struct SimulationResult<'a> {
    run: &'a str,
    modes_hz: &'a [f64],
    signal: &'a str,
    peaks: Vec<PeakMessage>,
}

/// One spectral peak of [`SimulationResult`].
#[derive(Serialize)]
struct PeakMessage {
    freq_hz: f64,
    level: f64,
}

/// `flexarm:result`'s fields after a training (`null` where not known).
#[derive(Serialize)]
struct ModelResult<'a> {
    run: &'a str,
    method: &'a str,
    structure: &'a str,
    output: &'a str,
    free_run_fit_percent: Option<f64>,
    verdict: Option<&'a str>,
}

/// `flexarm:result`'s fields after a closed-loop run.
#[derive(Serialize)]
struct ControlResult<'a> {
    run: &'a str,
    figures: &'a Figures,
    saturated: bool,
}

/// Posts an object message of `type` with `fields`.
fn post_object<F: Serialize>(kind: &str, fields: F) {
    if HOST.with(|h| h.borrow().is_none()) {
        return;
    }
    let message = Message {
        kind,
        version: VERSION,
        fields,
    };
    if let Ok(text) = serde_json::to_string(&message)
        && let Ok(v) = js_sys::JSON::parse(&text)
    {
        post(&v);
    }
}

/// `flexarm:ready` after the first paint, the first height, then a
/// `flexarm:resize` per change of the content height and a
/// `flexarm:result` per finished run.
fn announce(state: AppState, view: FrameView) {
    wasm_bindgen_futures::spawn_local(async move {
        super::browser::next_task().await;
        let ids: Vec<&str> = view.sections.iter().map(|t| t.id()).collect();
        let tab = state.tab.get_untracked().id();
        post_object("flexarm:ready", Ready { sections: ids, tab });
        watch_height();
    });
    watch_results(state);
}

/// Posts the content height now and whenever it changes. The height is the
/// root element's box (its content, margins included), not the viewport:
/// the frame can shrink as well as grow.
fn watch_height() {
    let Some(root) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.document_element())
    else {
        return;
    };
    let last = Rc::new(Cell::new(-1));
    let measure = {
        let root = root.clone();
        move || {
            let h = root.get_bounding_client_rect().height().ceil() as i32;
            if h != last.replace(h) {
                post(&JsValue::from_str(&format!(
                    "{{\"subject\":\"lti.frameResize\",\"height\":{h}}}"
                )));
                post_object("flexarm:resize", Resize { height: h });
            }
        }
    };
    measure();
    let callback = Closure::<dyn FnMut()>::new(measure);
    if let Ok(observer) = web_sys::ResizeObserver::new(callback.as_ref().unchecked_ref()) {
        observer.observe(&root);
        if let Some(b) = body() {
            observer.observe(&b);
        }
    }
    // The observer lives as long as the page.
    callback.forget();
}

/// A `flexarm:result` per finished simulation and per model trained here
/// (restored and imported models are no run: their training time is 0).
fn watch_results(state: AppState) {
    Effect::new(move |_| {
        let Some(sim) = state.simulation.get() else {
            return;
        };
        let peaks = sim
            .data
            .column(PEAK_SIGNAL)
            .map(|col| psd(col, sim.data.sample_period).1.clone())
            .unwrap_or_default()
            .iter()
            .map(|p| PeakMessage {
                freq_hz: p.freq,
                level: p.level,
            })
            .collect();
        post_object(
            "flexarm:result",
            SimulationResult {
                run: "simulation",
                modes_hz: &sim.modes_hz,
                signal: PEAK_SIGNAL,
                peaks,
            },
        );
    });
    let seen = StoredValue::new(None::<BTreeSet<u32>>);
    Effect::new(move |_| {
        let models = state.models.get();
        let first = seen.with_value(|s| s.is_none());
        let mut known = seen.get_value().unwrap_or_default();
        for m in &models {
            if !known.insert(m.id) || first || m.train_ms <= 0.0 {
                continue;
            }
            let run = match m.method {
                crate::engine::ident::Method::Ga => "ga",
                _ => "nn",
            };
            let eval = m.evaluation.as_ref();
            let passes = |e: &Evaluation| e.correlations.iter().all(|c| c.passed);
            post_object(
                "flexarm:result",
                ModelResult {
                    run,
                    method: m.method.key(),
                    structure: &m.name,
                    output: &m.output,
                    free_run_fit_percent: eval.map(|e| e.test.mpo.fit_percent),
                    verdict: eval.map(|e| if passes(e) { "passes" } else { "rejected" }),
                },
            );
        }
        seen.set_value(Some(known));
    });
}

/// A `flexarm:result` for a finished closed-loop run (called by the
/// Control section).
pub fn post_control(figures: &Figures, saturated: bool) {
    post_object(
        "flexarm:result",
        ControlResult {
            run: "control",
            figures,
            saturated,
        },
    );
}
