//! The page side of long jobs: one worker at a time, started on demand, fed
//! one [`JobRequest`], its events delivered to a callback. Cancel terminates
//! it; a crash is reported as a failed job and the next job gets a new worker.

use std::cell::RefCell;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

use crate::engine::jobs::{JobEvent, JobRequest};

struct Running {
    worker: Worker,
    // Kept alive as long as the worker is.
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

thread_local! {
    static RUNNING: RefCell<Option<Running>> = const { RefCell::new(None) };
}

/// Stops the running job, if any.
pub fn cancel() {
    RUNNING.with(|r| {
        if let Some(running) = r.borrow_mut().take() {
            running.worker.terminate();
        }
    });
}

/// Starts `request` in a new worker; `on_event` sees every event, the last
/// one being `Finished` or `Failed`. A job already running is cancelled.
pub fn start(request: &JobRequest, on_event: impl Fn(JobEvent) + 'static) -> Result<(), String> {
    cancel();
    let message = serde_wasm_bindgen::to_value(request)
        .map_err(|e| format!("the job could not be sent: {e}"))?;
    let options = WorkerOptions::new();
    // A module worker that runs the page's own wasm (see `src/main.rs`).
    options.set_type(WorkerType::Module);
    let worker = Worker::new_with_options("./job_worker.js", &options)
        .map_err(|_| "the background worker could not start".to_string())?;
    let on_event = std::rc::Rc::new(on_event);
    let sender = worker.clone();
    let pending = RefCell::new(Some(message));
    let events = on_event.clone();
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        let data = ev.data();
        if let Some(text) = data.as_string() {
            if text == "ready" {
                if let Some(m) = pending.borrow_mut().take() {
                    let _ = sender.post_message(&m);
                }
            } else {
                finish();
                events(JobEvent::Failed { message: text });
            }
            return;
        }
        match serde_wasm_bindgen::from_value::<JobEvent>(data) {
            Ok(event) => {
                if !matches!(event, JobEvent::Progress { .. }) {
                    finish();
                }
                events(event);
            }
            Err(e) => {
                finish();
                events(JobEvent::Failed {
                    message: format!("unreadable message from the worker: {e}"),
                });
            }
        }
    });
    let events = on_event.clone();
    let on_error =
        Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |ev: web_sys::ErrorEvent| {
            ev.prevent_default();
            finish();
            events(JobEvent::Failed {
                message: format!("the background worker failed: {}", ev.message()),
            });
        });
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    RUNNING.with(|r| {
        *r.borrow_mut() = Some(Running {
            worker,
            _on_message: on_message,
            _on_error: on_error,
        });
    });
    Ok(())
}

/// Drops the finished worker (deferred: we may be inside its callback).
fn finish() {
    let taken = RUNNING.with(|r| r.borrow_mut().take());
    if let Some(running) = taken {
        running.worker.terminate();
        // Dropping the closures while one of them runs is not allowed: hand
        // them to the event loop.
        wasm_bindgen_futures::spawn_local(async move {
            drop(running);
        });
    }
}
