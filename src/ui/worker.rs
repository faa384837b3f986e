//! The Web Worker side of long jobs. The worker posts [`JobEvent::Ready`]
//! once its wasm is running (messages sent before that would be lost),
//! then for each [`JobRequest`] it receives, steps an
//! [`engine::jobs::Job`](crate::engine::jobs::Job) and posts every
//! [`JobEvent`]; for each sweep task (a `Float64Array`,
//! [`SweepTask::to_numbers`]) it measures that value and posts its numbers,
//! or `JobEvent::Failed` with the reason. Every answer but a sweep value's
//! numbers is a `JobEvent`. Cancelling terminates the worker; the page
//! starts a fresh one for the next job.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

use crate::engine::jobs::{Job, JobEvent, JobRequest};
use crate::engine::sweep::SweepTask;

/// Posts `event` as JSON text (or, should it not serialise, a `Failed`
/// saying so).
fn post(scope: &DedicatedWorkerGlobalScope, event: &JobEvent) {
    let text = event.to_json().or_else(|_| {
        JobEvent::Failed {
            message: "the worker could not send its answer".into(),
        }
        .to_json()
    });
    if let Ok(t) = text {
        let _ = scope.post_message(&JsValue::from_str(&t));
    }
}

/// Entry point in the job worker (`www/job_worker.js`), called by `main` when there is no `window`.
pub fn start() {
    let scope: DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let reply = scope.clone();
    let reply_scope = scope.clone();
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        // One value of a parameter sweep (src/ui/sweep_pool.rs), as numbers:
        // measure it, answer with numbers (or the reason as text), stay.
        if let Some(numbers) = ev.data().dyn_ref::<js_sys::Float64Array>() {
            let answer = match SweepTask::from_numbers(&numbers.to_vec()) {
                Some(task) => task.run(),
                None => Err("the sweep task could not be read".into()),
            };
            match answer {
                Ok(v) => {
                    let _ = reply_scope.post_message(&js_sys::Float64Array::from(&v[..]));
                }
                Err(message) => post(&reply_scope, &JobEvent::Failed { message }),
            }
            return;
        }
        // Test hook (`ui::jobs::arm_test_trap`): trap after this many steps.
        let trap_after = js_sys::Reflect::get(&ev.data(), &"testTrapAfter".into())
            .ok()
            .and_then(|v| v.as_f64());
        let silent = js_sys::Reflect::get(&ev.data(), &"testTrapSilent".into())
            .ok()
            .and_then(|v| v.as_bool())
            .unwrap_or(false);
        // The request is JSON text (`ui::jobs::start`).
        let text = js_sys::Reflect::get(&ev.data(), &"request".into())
            .ok()
            .and_then(|v| v.as_string())
            .unwrap_or_default();
        let request = match JobRequest::from_json(&text) {
            Ok(r) => r,
            Err(e) => {
                post(
                    &reply,
                    &JobEvent::Failed {
                        message: format!("the job could not be read: {e}"),
                    },
                );
                return;
            }
        };
        let mut job = match Job::new(request) {
            Ok(j) => j,
            Err(e) => {
                let message = e.to_string();
                post(&reply, &JobEvent::Failed { message });
                return;
            }
        };
        // V8 optimises a wasm function for its next call only (there is no
        // on-stack replacement), and this closure runs once per job: with
        // the step inlined into this loop (LLVM and wasm-opt both inline a
        // function that has one caller) the whole training ran in V8's
        // baseline code, 5.5× native for the default NN. Called through a
        // pointer, each step is a call of its own, optimised after a few.
        let step: fn(&mut Job) -> JobEvent = std::hint::black_box(Job::step);
        let mut steps = 0.0;
        loop {
            if trap_after.is_some_and(|n| steps >= n) {
                if silent {
                    // What a worker the browser froze does: nothing more,
                    // and no error (the job is dropped; the worker idles).
                    return;
                }
                // What an out-of-memory abort does: a wasm `unreachable`,
                // uncaught, an `error` event at the page's end.
                std::process::abort();
            }
            steps += 1.0;
            let event = step(&mut job);
            let last = !matches!(event, JobEvent::Progress { .. });
            post(&reply, &event);
            if last {
                break;
            }
        }
    });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    post(&scope, &JobEvent::Ready);
}
