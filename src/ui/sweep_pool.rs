//! The page side of parameter sweeps: a pool of job workers (each one an
//! instance of the page's own module, `www/job_worker.js`), one per core.
//! Each worker holds [`IN_FLIGHT`] values: the one it measures and the next,
//! queued in its own message queue, so it starts that one the moment it
//! posts an answer instead of idling until the page's thread (busy drawing
//! the last answer, or descheduled on a machine with as many workers as
//! cores) has read the answer and sent more. The workers stay after a
//! sweep (idle, for the next one: loading the module costs more than a
//! value at the default settings); Cancel terminates them all, and the
//! next sweep starts fresh ones.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

use crate::engine::jobs::JobEvent;
use crate::engine::sweep::{SweepPlan, SweepPoint, SweepTask};
use crate::page::sweep::MAX_WORKERS;

/// A sweep in progress (or the last one's outcome), kept in the state so it
/// survives switching sections.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepJob {
    pub running: bool,
    pub done: usize,
    pub total: usize,
    pub started_ms: f64,
    /// "Swept 6 payload values … in 812 ms on 2 workers", or why it stopped.
    pub message: String,
    pub failed: bool,
    /// The running sweep's plan and its points so far, by value.
    pub plan: Option<SweepPlan>,
    pub points: Vec<Option<SweepPoint>>,
    pub workers: usize,
    /// Counts the redraws of the chart and table asked for (at most one per `panels::sweep::REDRAW_MS`).
    pub redraws: u64,
}

/// Values sent to a worker ahead of its answers (see the module docs). Two
/// suffice: a value takes milliseconds, reading an answer far less. More
/// would unbalance the end of a sweep (a worker still holding queued values
/// while another has none).
const IN_FLIGHT: usize = 2;

/// Workers by default: one per logical core (`navigator.hardwareConcurrency`),
/// at most [`MAX_WORKERS`].
pub fn default_workers() -> usize {
    web_sys::window()
        .map(|w| w.navigator().hardware_concurrency())
        .filter(|n| n.is_finite() && *n >= 1.0)
        .map_or(1, |n| (n as usize).min(MAX_WORKERS))
}

/// What the page hears from a sweep: each value as it lands (its index and
/// the point, or why it failed).
pub type OnPoint = Rc<dyn Fn(usize, Result<SweepPoint, String>)>;

struct Member {
    worker: Worker,
    ready: bool,
    /// Values sent and not yet answered.
    in_flight: usize,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

#[derive(Default)]
struct Pool {
    members: Vec<Member>,
    queue: VecDeque<SweepTask>,
    on_point: Option<OnPoint>,
}

thread_local! {
    static POOL: Rc<RefCell<Pool>> = Rc::new(RefCell::new(Pool::default()));
}

/// Starts `plan` on `workers` workers (reusing idle ones); `on_point` hears
/// every value. A sweep already running is cancelled first.
pub fn start(plan: &SweepPlan, workers: usize, on_point: OnPoint) -> Result<(), String> {
    let pool = POOL.with(Rc::clone);
    let busy = pool.borrow().members.iter().any(|m| m.in_flight > 0);
    if busy || pool.borrow().members.len() != workers {
        cancel();
    }
    {
        let mut p = pool.borrow_mut();
        p.queue = (0..plan.values.len()).map(|i| plan.task(i)).collect();
        p.on_point = Some(on_point);
    }
    while pool.borrow().members.len() < workers {
        let member = spawn(&pool, pool.borrow().members.len())?;
        pool.borrow_mut().members.push(member);
    }
    let count = pool.borrow().members.len();
    for i in 0..count {
        feed(&pool, i);
    }
    Ok(())
}

/// Terminates every worker; queued values are dropped.
pub fn cancel() {
    let pool = POOL.with(Rc::clone);
    let members = {
        let mut p = pool.borrow_mut();
        p.queue.clear();
        p.on_point = None;
        std::mem::take(&mut p.members)
    };
    for m in &members {
        m.worker.terminate();
    }
    // The closures may be on the stack (Cancel from a callback): drop later.
    wasm_bindgen_futures::spawn_local(async move {
        drop(members);
    });
}

/// Gives member `i` values until it holds [`IN_FLIGHT`] (once it is ready).
fn feed(pool: &Rc<RefCell<Pool>>, i: usize) {
    loop {
        let mut p = pool.borrow_mut();
        let Some(m) = p.members.get(i) else { return };
        if !m.ready || m.in_flight >= IN_FLIGHT {
            return;
        }
        let Some(task) = p.queue.pop_front() else {
            return;
        };
        let message = js_sys::Float64Array::from(&task.to_numbers()[..]);
        let m = &mut p.members[i];
        if m.worker.post_message(&message).is_ok() {
            m.in_flight += 1;
            continue;
        }
        let on_point = p.on_point.clone();
        drop(p);
        if let Some(f) = on_point {
            f(
                task.sweep_index,
                Err("the sweep task could not be sent".into()),
            );
        }
        return;
    }
}

fn spawn(pool: &Rc<RefCell<Pool>>, index: usize) -> Result<Member, String> {
    let options = WorkerOptions::new();
    options.set_type(WorkerType::Module);
    let worker = Worker::new_with_options("./job_worker.js", &options)
        .map_err(|_| "a background worker could not start".to_string())?;
    let weak = Rc::downgrade(pool);
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        let Some(pool) = weak.upgrade() else { return };
        let data = ev.data();
        // A value's numbers, or a `JobEvent`: `Ready`, or `Failed` (the
        // value could not be measured, or the worker's module not loaded).
        let answer = match data.dyn_ref::<js_sys::Float64Array>() {
            Some(a) => SweepPoint::from_numbers(&a.to_vec()).map(|(i, p)| (i, Ok(p))),
            None => match crate::ui::jobs::decode(data) {
                JobEvent::Ready => {
                    if let Some(m) = pool.borrow_mut().members.get_mut(index) {
                        m.ready = true;
                    }
                    feed(&pool, index);
                    return;
                }
                JobEvent::Failed { message } => Some((usize::MAX, Err(message))),
                _ => None,
            },
        };
        let (i, point) =
            answer.unwrap_or_else(|| (usize::MAX, Err("unreadable sweep answer".into())));
        if let Some(m) = pool.borrow_mut().members.get_mut(index) {
            m.in_flight = m.in_flight.saturating_sub(1);
        }
        // More work first, then the page's share.
        feed(&pool, index);
        let on_point = pool.borrow().on_point.clone();
        if let Some(f) = on_point {
            f(i, point);
        }
    });
    let weak = Rc::downgrade(pool);
    let on_error =
        Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |ev: web_sys::ErrorEvent| {
            ev.prevent_default();
            let Some(pool) = weak.upgrade() else { return };
            let on_point = pool.borrow().on_point.clone();
            if let Some(f) = on_point {
                f(
                    usize::MAX,
                    Err(format!("a background worker failed: {}", ev.message())),
                );
            }
        });
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    Ok(Member {
        worker,
        ready: false,
        in_flight: 0,
        _on_message: on_message,
        _on_error: on_error,
    })
}
