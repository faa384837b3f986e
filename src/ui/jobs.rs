//! The page side of long jobs: a small pool of job workers, one job of
//! each section ([`Slot`]: the NN and GA sections) at a time, so a network
//! trains while the GA runs (and while a sweep runs on its own pool,
//! `ui::sweep_pool`). The pool holds at most [`capacity`] workers; a job
//! that finds none free waits in a queue (its section says so) and starts
//! when one is. Workers are started ahead of need ([`prewarm`], when an
//! identification section opens) and kept from one job to the next.
//!
//! A new job of a section replaces that section's job (the section asks
//! first); Cancel terminates that job's worker only. A worker that dies
//! (an uncaught wasm trap, out of memory, a module that does not load) is
//! reported to its job's `on_died` with the reason, and taken out of the
//! pool; the next job gets a new one.
//!
//! A worker the browser stops without a word (no `error` event: a
//! background worker frozen or killed) is found by its silence: a worker
//! posts after every step of its job (its progress is its heartbeat), so
//! one that has said nothing for [`SILENCE_MS`], and for ten times the
//! longest gap between two of its job's messages, while the page itself
//! kept running, is taken for dead: terminated and reported as "stopped
//! answering" to its job's `on_died`.
//!
//! Why ahead of need: a new worker compiles the page's wasm, a few hundred
//! ms of CPU; started with the job, on a 2-core machine it starved the
//! page's own thread (frame gaps of 50-150 ms just after "Run GA").

use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

use super::browser;
use crate::engine::jobs::{JobEvent, JobRequest};

/// The section a job belongs to: one job of each runs at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    Nn,
    Ga,
}

impl Slot {
    pub const ALL: [Slot; 2] = [Slot::Nn, Slot::Ga];

    fn index(self) -> usize {
        self as usize
    }

    /// What the section's job is called ("NN training", "GA run").
    pub fn job_name(self) -> &'static str {
        match self {
            Slot::Nn => "NN training",
            Slot::Ga => "GA run",
        }
    }

    /// The key a test hook names the section by (`?test-trap=nn:20`).
    pub fn key(self) -> &'static str {
        match self {
            Slot::Nn => "nn",
            Slot::Ga => "ga",
        }
    }
}

/// Workers the pool may hold: the cores less one (the page keeps one), at
/// least one; but on a machine of 2 or more cores at least one per section,
/// so two sections' jobs never wait for each other (docs/architecture.md:
/// a user who starts a training and then a GA run expects both to run; a
/// job's share of the page's thread is a redraw per frame). One core: one
/// worker, and the second section's job waits, saying so.
pub fn capacity() -> usize {
    let cores = web_sys::window()
        .map(|w| w.navigator().hardware_concurrency())
        .filter(|n| n.is_finite() && *n >= 1.0)
        .map_or(1, |n| n as usize);
    let sections = Slot::ALL.len();
    let by_cores = cores.saturating_sub(1).max(1);
    // More workers than sections would only idle.
    by_cores.max(cores.min(sections)).min(sections)
}

/// Silence after which a working worker is taken for dead, ms: generous,
/// so that a busy machine (a step of 1-2 s at 4× CPU slowdown under load)
/// never raises it.
const SILENCE_MS: f64 = 10_000.0;

/// How often the watch looks, ms; a look that comes more than
/// [`FROZEN_MS`] after the last one finds the page itself was stopped
/// (a hidden tab, a laptop asleep): its workers' silence is not counted.
const WATCH_MS: i32 = 1000;
const FROZEN_MS: f64 = 3000.0;

type Events = Rc<dyn Fn(JobEvent)>;
type Died = Rc<dyn Fn(String)>;

/// Who hears a job: its events, and the reason should its worker die.
#[derive(Clone)]
struct Listener {
    events: Events,
    died: Died,
}

struct Member {
    /// Names the member in its handlers (indices move as members leave).
    id: u64,
    worker: Worker,
    /// The worker has posted `JobEvent::Ready` (messages sent before are lost).
    ready: bool,
    /// The section whose job it runs; `None` while idle.
    slot: Option<Slot>,
    /// The job given before `Ready`, posted then.
    pending: Option<JsValue>,
    /// When the worker last posted, or its job was posted to it (ms).
    heard: f64,
    /// The longest gap between two messages of its current job (ms).
    longest_gap: f64,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

#[derive(Default)]
struct Pool {
    members: Vec<Member>,
    /// Jobs waiting for a worker, oldest first.
    queue: VecDeque<(Slot, JsValue)>,
    /// Each section's running or waiting job.
    listeners: [Option<Listener>; 2],
    next_id: u64,
    /// The silence watch's interval while a job runs, and its last look.
    watch: Option<(i32, Closure<dyn FnMut()>)>,
    looked: f64,
}

thread_local! {
    static POOL: Rc<RefCell<Pool>> = Rc::new(RefCell::new(Pool::default()));
    /// Test hook: the next job of this section traps (or, `true`, goes
    /// silent) after this many steps.
    static TRAP: Cell<Option<(Slot, u32, bool)>> = const { Cell::new(None) };
}

/// Whether `slot` has a job (running or waiting).
pub fn busy(slot: Slot) -> bool {
    POOL.with(|p| p.borrow().listeners[slot.index()].is_some())
}

/// Arms the test hook of `?test-trap=SECTION:STEPS` (read by `ui::app`
/// only when the page was opened with it): that section's next job makes
/// its worker trap (a wasm `unreachable`, as an out-of-memory abort does)
/// after `STEPS` steps, so tests can see a worker die mid-job.
///
/// `silent` (`?test-silence=SECTION:STEPS`): the worker stops posting
/// instead, with no error, as a worker the browser froze does.
pub fn arm_test_trap(text: &str, silent: bool) -> Result<(), String> {
    let (section, steps) = text.split_once(':').unwrap_or((text, "1"));
    let slot = Slot::ALL
        .into_iter()
        .find(|s| s.key() == section)
        .ok_or_else(|| format!("test-trap must name nn or ga, got '{section}'"))?;
    let steps = steps
        .parse::<u32>()
        .map_err(|_| format!("test-trap steps must be a whole number, got '{steps}'"))?;
    TRAP.with(|t| t.set(Some((slot, steps, silent))));
    Ok(())
}

/// Stops `slot`'s job, if any: its worker is terminated (the only way to
/// stop a busy one), or it leaves the queue. A waiting job may then start.
pub fn cancel(slot: Slot) {
    let pool = POOL.with(Rc::clone);
    let gone = {
        let mut p = pool.borrow_mut();
        p.listeners[slot.index()] = None;
        p.queue.retain(|(s, _)| *s != slot);
        let at = p.members.iter().position(|m| m.slot == Some(slot));
        at.map(|i| p.members.remove(i))
    };
    if let Some(member) = gone {
        member.worker.terminate();
        drop_later(member);
    }
    pump(&pool);
}

/// Dropping the closures while one of them runs is not allowed: hand
/// them to the event loop.
fn drop_later(member: Member) {
    wasm_bindgen_futures::spawn_local(async move {
        drop(member);
    });
}

/// Starts a worker now if none is idle and there is room, so that the next
/// job finds it loaded. Failures are left to [`start`] to report.
pub fn prewarm() {
    let pool = POOL.with(Rc::clone);
    let room = {
        let p = pool.borrow();
        !p.members.iter().any(|m| m.slot.is_none()) && p.members.len() < capacity()
    };
    if room && let Ok(member) = spawn(&pool) {
        pool.borrow_mut().members.push(member);
    }
}

/// Starts `request` as `slot`'s job, replacing the one it has (the caller
/// asked the user first). `on_event` sees every event, the last one being
/// `Finished` or `Failed`; `on_died` the reason, should the worker die
/// first. `Ok(true)` when the job waits for a free worker.
pub fn start(
    slot: Slot,
    request: &JobRequest,
    on_event: impl Fn(JobEvent) + 'static,
    on_died: impl Fn(String) + 'static,
) -> Result<bool, String> {
    if busy(slot) {
        cancel(slot);
    }
    // `{request: JSON text}`: an object, so a test hook can add its fields.
    let text = request
        .to_json()
        .map_err(|e| format!("the job could not be sent: {e}"))?;
    let message: JsValue = js_sys::Object::new().into();
    let _ = js_sys::Reflect::set(&message, &"request".into(), &text.into());
    if let Some((s, steps, silent)) = TRAP.with(Cell::get)
        && s == slot
    {
        TRAP.with(|t| t.set(None));
        let _ = js_sys::Reflect::set(&message, &"testTrapAfter".into(), &steps.into());
        let _ = js_sys::Reflect::set(&message, &"testTrapSilent".into(), &silent.into());
    }
    let pool = POOL.with(Rc::clone);
    pool.borrow_mut().listeners[slot.index()] = Some(Listener {
        events: Rc::new(on_event),
        died: Rc::new(on_died),
    });
    pool.borrow_mut().queue.push_back((slot, message));
    pump(&pool);
    let waiting = pool.borrow().queue.iter().any(|(s, _)| *s == slot);
    if waiting && pool.borrow().members.is_empty() {
        pool.borrow_mut().listeners[slot.index()] = None;
        pool.borrow_mut().queue.retain(|(s, _)| *s != slot);
        return Err("the background worker could not start".into());
    }
    Ok(waiting)
}

/// Gives waiting jobs to idle workers, starting workers while there is room.
fn pump(pool: &Rc<RefCell<Pool>>) {
    loop {
        let idle = {
            let p = pool.borrow();
            if p.queue.is_empty() {
                return;
            }
            p.members.iter().position(|m| m.slot.is_none())
        };
        let i = match idle {
            Some(i) => i,
            None if pool.borrow().members.len() < capacity() => match spawn(pool) {
                Ok(m) => {
                    let mut p = pool.borrow_mut();
                    p.members.push(m);
                    p.members.len() - 1
                }
                Err(_) => return,
            },
            None => return,
        };
        let mut p = pool.borrow_mut();
        let Some((slot, message)) = p.queue.pop_front() else {
            return;
        };
        let m = &mut p.members[i];
        m.slot = Some(slot);
        m.heard = browser::now_ms();
        m.longest_gap = 0.0;
        if m.ready {
            let _ = m.worker.post_message(&message);
        } else {
            m.pending = Some(message);
        }
        drop(p);
        watch(pool);
    }
}

/// Starts the silence watch, if it is not running.
fn watch(pool: &Rc<RefCell<Pool>>) {
    if pool.borrow().watch.is_some() {
        return;
    }
    let Some(window) = web_sys::window() else {
        return;
    };
    let weak = Rc::downgrade(pool);
    let look = Closure::<dyn FnMut()>::new(move || {
        if let Some(pool) = weak.upgrade() {
            look(&pool);
        }
    });
    if let Ok(id) = window.set_interval_with_callback_and_timeout_and_arguments_0(
        look.as_ref().unchecked_ref(),
        WATCH_MS,
    ) {
        let mut p = pool.borrow_mut();
        p.looked = browser::now_ms();
        p.watch = Some((id, look));
    }
}

/// One look of the watch: a working worker silent for too long is taken
/// for dead; with no job left, the watch stops.
fn look(pool: &Rc<RefCell<Pool>>) {
    let now = browser::now_ms();
    let (silent, idle) = {
        let mut p = pool.borrow_mut();
        let frozen = now - p.looked > FROZEN_MS;
        p.looked = now;
        let mut silent = Vec::new();
        for m in p.members.iter_mut().filter(|m| m.slot.is_some() && m.ready) {
            if frozen {
                // The page was stopped, not the worker: its messages wait.
                m.heard = now;
            } else if now - m.heard > SILENCE_MS.max(10.0 * m.longest_gap) {
                silent.push((m.id, now - m.heard));
            }
        }
        (silent, p.members.iter().all(|m| m.slot.is_none()))
    };
    for (id, ms) in silent {
        died(
            pool,
            id,
            format!(
                "the worker stopped answering (nothing from it for {:.0} s)",
                ms / 1000.0
            ),
        );
    }
    if idle {
        let watch = pool.borrow_mut().watch.take();
        if let Some((id, look)) = watch {
            if let Some(w) = web_sys::window() {
                w.clear_interval_with_handle(id);
            }
            // Not dropped while it runs (this look is its call).
            wasm_bindgen_futures::spawn_local(async move { drop(look) });
        }
    }
}

/// A message of the job worker (JSON text, `ui::worker`) as the event it
/// is (an unreadable one as `Failed`); the sweep's workers' too
/// (`ui::sweep_pool`).
#[inline(never)]
pub fn decode(data: JsValue) -> JobEvent {
    let Some(text) = data.as_string() else {
        return JobEvent::Failed {
            message: "unreadable message from the worker: not text".into(),
        };
    };
    JobEvent::from_json(&text).unwrap_or_else(|e| JobEvent::Failed {
        message: format!("unreadable message from the worker: {e}"),
    })
}

/// Takes member `id` out of the pool (terminated) and tells its job, if
/// it had one, that it died of `reason`.
fn died(pool: &Rc<RefCell<Pool>>, id: u64, reason: String) {
    let (member, listener) = {
        let mut p = pool.borrow_mut();
        let Some(i) = p.members.iter().position(|m| m.id == id) else {
            return;
        };
        let member = p.members.remove(i);
        let listener = member.slot.and_then(|s| p.listeners[s.index()].take());
        (member, listener)
    };
    member.worker.terminate();
    drop_later(member);
    pump(pool);
    if let Some(l) = listener {
        (l.died)(reason);
    }
}

fn spawn(pool: &Rc<RefCell<Pool>>) -> Result<Member, String> {
    let options = WorkerOptions::new();
    // A module worker that runs the page's own wasm (see `src/main.rs`).
    options.set_type(WorkerType::Module);
    let worker = Worker::new_with_options("./job_worker.js", &options)
        .map_err(|_| "the background worker could not start".to_string())?;
    let id = {
        let mut p = pool.borrow_mut();
        p.next_id += 1;
        p.next_id
    };
    let weak = Rc::downgrade(pool);
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
        let Some(pool) = weak.upgrade() else { return };
        let event = decode(ev.data());
        let listener = {
            let mut p = pool.borrow_mut();
            let Some(m) = p.members.iter_mut().find(|m| m.id == id) else {
                return;
            };
            let now = browser::now_ms();
            if m.slot.is_some() {
                m.longest_gap = m.longest_gap.max(now - m.heard);
            }
            m.heard = now;
            match &event {
                JobEvent::Ready => {
                    m.ready = true;
                    if let Some(job) = m.pending.take() {
                        let _ = m.worker.post_message(&job);
                    }
                    return;
                }
                // Failing before it listens: its module did not load
                // (www/job_worker.js).
                JobEvent::Failed { message } if !m.ready => {
                    let message = message.clone();
                    drop(p);
                    died(&pool, id, message);
                    return;
                }
                _ => {}
            }
            let Some(slot) = m.slot else { return };
            if matches!(event, JobEvent::Progress { .. }) {
                p.listeners[slot.index()].clone()
            } else {
                // The job is over; the worker stays, idle, for the next.
                m.slot = None;
                p.listeners[slot.index()].take()
            }
        };
        if !matches!(event, JobEvent::Progress { .. }) {
            pump(&pool);
        }
        if let Some(l) = listener {
            (l.events)(event);
        }
    });
    let weak = Rc::downgrade(pool);
    let on_error =
        Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |ev: web_sys::ErrorEvent| {
            // Reported in the job's section, not the console.
            ev.prevent_default();
            let Some(pool) = weak.upgrade() else { return };
            let reason = match ev.message() {
                m if m.is_empty() => "it stopped with no reason given".to_string(),
                m => m,
            };
            died(&pool, id, reason);
        });
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    Ok(Member {
        id,
        worker,
        ready: false,
        slot: None,
        pending: None,
        heard: browser::now_ms(),
        longest_gap: 0.0,
        _on_message: on_message,
        _on_error: on_error,
    })
}
