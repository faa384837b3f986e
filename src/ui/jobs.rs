//! The page side of long jobs: one job worker, started ahead of need
//! ([`prewarm`], when an identification section opens) and kept from one
//! job to the next, fed one [`JobRequest`] at a time, its events delivered
//! to that job's callback. Cancel terminates it; a crash is reported as a
//! failed job, and the next job gets a new worker.
//!
//! Why ahead of need: a new worker compiles the page's wasm, a few hundred
//! ms of CPU; started with the job, on a 2-core machine it starved the
//! page's own thread (frame gaps of 50-150 ms just after "Run GA").

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

use crate::engine::jobs::{JobEvent, JobRequest};

type Events = Rc<dyn Fn(JobEvent)>;

/// The job worker and what its handlers share.
struct Slot {
    worker: Worker,
    /// The worker has posted `JobEvent::Ready` (messages sent before are lost).
    ready: Rc<Cell<bool>>,
    /// A job waiting for `Ready`.
    pending: Rc<RefCell<Option<JsValue>>>,
    /// The running job's callback; `None` while the worker is idle.
    events: Rc<RefCell<Option<Events>>>,
    // Kept alive as long as the worker is.
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

thread_local! {
    static SLOT: RefCell<Option<Slot>> = const { RefCell::new(None) };
}

/// Stops the running job, if any, with its worker.
pub fn cancel() {
    let taken = SLOT.with(|s| s.borrow_mut().take());
    if let Some(slot) = taken {
        slot.worker.terminate();
        // Dropping the closures while one of them runs is not allowed: hand
        // them to the event loop.
        wasm_bindgen_futures::spawn_local(async move {
            drop(slot);
        });
    }
}

/// Starts the job worker now if there is none, so that the next job finds
/// it loaded. Failures are left to [`start`] to report.
pub fn prewarm() {
    if SLOT.with(|s| s.borrow().is_none())
        && let Ok(slot) = spawn()
    {
        SLOT.with(|s| *s.borrow_mut() = Some(slot));
    }
}

/// Starts `request`; `on_event` sees every event, the last one being
/// `Finished` or `Failed`. A job already running is cancelled.
pub fn start(request: &JobRequest, on_event: impl Fn(JobEvent) + 'static) -> Result<(), String> {
    if SLOT.with(|s| {
        s.borrow()
            .as_ref()
            .is_some_and(|s| s.events.borrow().is_some())
    }) {
        cancel();
    }
    let message = serde_wasm_bindgen::to_value(request)
        .map_err(|e| format!("the job could not be sent: {e}"))?;
    prewarm();
    SLOT.with(|s| {
        let s = s.borrow();
        let slot = s
            .as_ref()
            .ok_or_else(|| "the background worker could not start".to_string())?;
        *slot.events.borrow_mut() = Some(Rc::new(on_event));
        if slot.ready.get() {
            let _ = slot.worker.post_message(&message);
        } else {
            *slot.pending.borrow_mut() = Some(message);
        }
        Ok(())
    })
}

/// The running job's callback, taken when the job is over (the worker
/// stays, idle).
fn take_events(events: &RefCell<Option<Events>>, last: bool) -> Option<Events> {
    if last {
        events.borrow_mut().take()
    } else {
        events.borrow().clone()
    }
}

/// A message of the job worker as the event it is (an unreadable one as
/// `Failed`); the sweep's workers' too (`ui::sweep_pool`).
#[inline(never)]
pub fn decode(data: JsValue) -> JobEvent {
    serde_wasm_bindgen::from_value(data).unwrap_or_else(|e| JobEvent::Failed {
        message: format!("unreadable message from the worker: {e}"),
    })
}

fn spawn() -> Result<Slot, String> {
    let options = WorkerOptions::new();
    // A module worker that runs the page's own wasm (see `src/main.rs`).
    options.set_type(WorkerType::Module);
    let worker = Worker::new_with_options("./job_worker.js", &options)
        .map_err(|_| "the background worker could not start".to_string())?;
    let ready = Rc::new(Cell::new(false));
    let pending: Rc<RefCell<Option<JsValue>>> = Rc::default();
    let events: Rc<RefCell<Option<Events>>> = Rc::default();
    let (sender, is_ready, waiting, current) = (
        worker.clone(),
        ready.clone(),
        pending.clone(),
        events.clone(),
    );
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        let event = decode(ev.data());
        match event {
            JobEvent::Ready => {
                is_ready.set(true);
                if let Some(m) = waiting.borrow_mut().take() {
                    let _ = sender.post_message(&m);
                }
                return;
            }
            // Failing before it listens: its module did not load
            // (www/job_worker.js); the next job gets a new worker.
            JobEvent::Failed { .. } if !is_ready.get() => cancel(),
            _ => {}
        }
        let last = !matches!(event, JobEvent::Progress { .. });
        if let Some(events) = take_events(&current, last) {
            events(event);
        }
    });
    let current = events.clone();
    let on_error =
        Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |ev: web_sys::ErrorEvent| {
            ev.prevent_default();
            let events = take_events(&current, true);
            cancel();
            if let Some(events) = events {
                events(JobEvent::Failed {
                    message: format!("the background worker failed: {}", ev.message()),
                });
            }
        });
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    Ok(Slot {
        worker,
        ready,
        pending,
        events,
        _on_message: on_message,
        _on_error: on_error,
    })
}
