//! The page's queue of short main-thread tasks: what a result's arrival
//! costs (a model's validation, spectra, every chart redraw) is queued as
//! pieces of work, each run in a browser task of its own, so no task is long
//! and the page keeps painting and answering input between them.
//!
//! - A piece has a key; pushing a key that is still queued replaces the
//!   older piece (a stale redraw is dropped, never run).
//! - The newest piece runs first: what the user just asked for (the signal
//!   switched to, the section opened) is drawn before older work.
//! - A task runs one piece: at most a chart draw or a model's validation
//!   (~10 ms at 1× CPU).
//! - Tasks are posted on a `MessageChannel`, not `setTimeout(0)`, which
//!   browsers clamp to 4 ms once nested: the queue drains at the page's speed
//!   and the browser still paints between two tasks.
//!
//! [`deferred`] is the reactive side: an effect whose runs are queued pieces
//! (the reactive values it reads, memos included, are computed in its piece,
//! not in the reactive flush that follows a change). [`Status`] shows what is
//! still queued and exposes the count of tasks run (`data-slices`), of those
//! of the last burst of work (`data-burst`, `data-busy` while it lasts) and
//! of pieces queued (`data-queued`) for the tests.

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::{Arc, RwLock, Weak};

use leptos::prelude::*;
use leptos::reactive::graph::{
    AnySource, AnySubscriber, ReactiveNode, Source, Subscriber, ToAnySubscriber, WithObserver,
};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use super::browser;

/// A queued piece of work.
struct Piece {
    key: u64,
    what: &'static str,
    run: Box<dyn FnOnce()>,
}

/// What the status line is told in every task.
#[derive(Clone, Default, PartialEq)]
struct Told {
    /// What is queued, newest first, each name once.
    what: Vec<&'static str>,
    pieces: usize,
    /// A burst is under way (it ends with a task that finds nothing queued).
    busy: bool,
    /// Tasks run since the page started, and in the current or last burst.
    slices: u64,
    burst: u64,
}

type Listener = Rc<dyn Fn(Told)>;

#[derive(Default)]
struct Queue {
    /// Oldest first; the last runs next.
    pieces: Vec<Piece>,
    /// A task is posted and not yet run.
    posted: bool,
    /// Tasks that ran at least one piece, since the page started.
    slices: u64,
    /// Tasks of the current (or the last) burst: from a push onto an empty
    /// queue to the queue empty again, e.g. everything a result's arrival
    /// queued.
    burst: u64,
    /// A burst is under way: the last task ran a piece.
    busy: bool,
    next_key: u64,
    /// The channel the tasks are posted on (created on first use).
    port: Option<web_sys::MessagePort>,
    /// Told in every task.
    listener: Option<Listener>,
}

thread_local! {
    static QUEUE: RefCell<Queue> = RefCell::default();
}

/// A fresh key for a piece of work that replaces its own stale copies.
pub fn key() -> u64 {
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        q.next_key += 1;
        q.next_key
    })
}

/// Queues `run` under `key` (replacing a queued piece with that key); `what`
/// names it in the status line ("Spectrum").
pub fn push(key: u64, what: &'static str, run: impl FnOnce() + 'static) {
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        q.pieces.retain(|p| p.key != key);
        q.pieces.push(Piece {
            key,
            what,
            run: Box::new(run),
        });
    });
    // The status is told in the task that runs it, never here: a push can
    // come from inside a signal's change (a deferred effect woken).
    post();
}

/// Queues `run` behind everything queued now: it runs once the pieces
/// queued before it, and those queued while they run, are done (the page's
/// second-priority work, e.g. what the first visit mounts after its first
/// result is drawn).
pub fn push_last(key: u64, what: &'static str, run: impl FnOnce() + 'static) {
    QUEUE.with(|q| {
        q.borrow_mut().pieces.retain(|p| p.key != key);
        q.borrow_mut().pieces.insert(
            0,
            Piece {
                key,
                what,
                run: Box::new(run),
            },
        )
    });
    post();
}

/// Drops the queued piece of `key`, if any.
pub fn cancel(key: u64) {
    QUEUE.with(|q| q.borrow_mut().pieces.retain(|p| p.key != key));
}

fn post() {
    QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        if q.posted {
            return;
        }
        if q.port.is_none() {
            q.port = channel();
        }
        if let Some(port) = &q.port {
            q.posted = port.post_message(&JsValue::NULL).is_ok();
        }
        if !q.posted {
            // No channel (an old browser): a timeout does the same, slower.
            q.posted = true;
            wasm_bindgen_futures::spawn_local(async {
                browser::next_task().await;
                run_slice();
            });
        }
    });
}

/// The channel whose messages run [`run_slice`]; the sending port is kept.
fn channel() -> Option<web_sys::MessagePort> {
    let ch = web_sys::MessageChannel::new().ok()?;
    let on = Closure::<dyn FnMut()>::new(run_slice);
    ch.port1().set_onmessage(Some(on.as_ref().unchecked_ref()));
    // The page's one queue lives as long as the page.
    on.forget();
    Some(ch.port2())
}

/// One task: the newest piece. One piece a task, however short: the
/// browser may paint or take input after each, and the count of tasks a
/// result used is the count of its pieces, whatever the machine's speed.
fn run_slice() {
    QUEUE.with(|q| q.borrow_mut().posted = false);
    notify();
    let piece = QUEUE.with(|q| q.borrow_mut().pieces.pop());
    let ran = piece.is_some();
    if let Some(piece) = piece {
        (piece.run)();
    }
    // A task that found the queue empty ends the burst. One is posted after
    // the last piece: what that piece's changes queue in the microtasks
    // after it (effects of the signals it set) still belongs to the burst.
    let post_again = QUEUE.with(|q| {
        let mut q = q.borrow_mut();
        if ran {
            if !q.busy {
                q.busy = true;
                q.burst = 0;
            }
            q.slices += 1;
            q.burst += 1;
        } else {
            q.busy = false;
        }
        ran || !q.pieces.is_empty()
    });
    if post_again {
        post();
    }
    notify();
}

fn notify() {
    let (listener, what, pieces, busy, slices, burst) = QUEUE.with(|q| {
        let q = q.borrow();
        let mut what: Vec<&'static str> = Vec::new();
        for p in q.pieces.iter().rev() {
            if !what.contains(&p.what) {
                what.push(p.what);
            }
        }
        (
            q.listener.clone(),
            what,
            q.pieces.len(),
            q.busy,
            q.slices,
            q.burst,
        )
    });
    if let Some(l) = listener {
        l(Told {
            what,
            pieces,
            busy,
            slices,
            burst,
        });
    }
}

/// The reactive node of a [`deferred`] effect: a change of what it read
/// queues its piece instead of running it in the reactive flush.
struct Node(RwLock<NodeState>);

struct NodeState {
    key: u64,
    dirty: bool,
    sources: Vec<AnySource>,
}

impl Node {
    fn state(&self) -> std::sync::RwLockWriteGuard<'_, NodeState> {
        // Single-threaded: a poisoned lock only means a piece panicked.
        self.0.write().unwrap_or_else(|e| e.into_inner())
    }
}

impl ReactiveNode for Node {
    fn mark_dirty(&self) {
        let key = {
            let mut n = self.state();
            n.dirty = true;
            n.key
        };
        wake(key);
    }

    fn mark_check(&self) {
        let key = self.state().key;
        wake(key);
    }

    fn mark_subscribers_check(&self) {}

    fn update_if_necessary(&self) -> bool {
        let sources = {
            let mut n = self.state();
            if n.dirty {
                n.dirty = false;
                return true;
            }
            n.sources.clone()
        };
        sources.into_iter().any(|s| s.update_if_necessary())
    }
}

impl Subscriber for Node {
    fn add_source(&self, source: AnySource) {
        let mut n = self.state();
        if !n.sources.contains(&source) {
            n.sources.push(source);
        }
    }

    fn clear_sources(&self, subscriber: &AnySubscriber) {
        let sources = std::mem::take(&mut self.state().sources);
        for s in sources {
            s.remove_subscriber(subscriber);
        }
    }
}

struct NodeRc(Arc<Node>);

impl ToAnySubscriber for NodeRc {
    fn to_any_subscriber(&self) -> AnySubscriber {
        AnySubscriber(
            Arc::as_ptr(&self.0) as usize,
            Arc::downgrade(&self.0) as Weak<dyn Subscriber + Send + Sync>,
        )
    }
}

/// A deferred effect: its node and what it does.
struct Deferred {
    node: Arc<Node>,
    what: &'static str,
    run: Rc<RefCell<dyn FnMut()>>,
    first: Cell<bool>,
}

thread_local! {
    static DEFERRED: RefCell<HashMap<u64, Rc<Deferred>>> = RefCell::default();
    /// The first visit's result is not drawn yet ([`booting`]).
    static BOOTING: Cell<bool> = const { Cell::new(false) };
}

/// While `on` (a first visit, until its simulated result is drawn), a
/// deferred effect's first run waits behind what is queued, as
/// [`push_last`]: the empty frames and previews the first mount queues are
/// drawn after the result's charts, which the result's arrival queues
/// ahead of them (a change of what a deferred read is queued as usual).
pub fn booting(on: bool) {
    BOOTING.with(|b| b.set(on));
}

fn wake(key: u64) {
    wake_as(key, false);
}

fn wake_as(key: u64, last: bool) {
    let Some(d) = DEFERRED.with(|m| m.borrow().get(&key).cloned()) else {
        return;
    };
    let what = d.what;
    let run = move || run_deferred(&d);
    if last {
        push_last(key, what, run);
    } else {
        push(key, what, run);
    }
}

fn run_deferred(d: &Deferred) {
    let sub = NodeRc(d.node.clone()).to_any_subscriber();
    let changed = sub.with_observer(|| sub.update_if_necessary());
    if !(changed || d.first.replace(false)) {
        return;
    }
    sub.clear_sources(&sub);
    let run = d.run.clone();
    sub.with_observer(|| (run.borrow_mut())());
}

/// An effect run as a queued piece named `what`: first soon after it is
/// made, then whenever what it read has changed, never in the reactive
/// flush of the change itself. It ends with the component that made it.
pub fn deferred(what: &'static str, run: impl FnMut() + 'static) {
    let key = key();
    let d = Rc::new(Deferred {
        node: Arc::new(Node(RwLock::new(NodeState {
            key,
            dirty: true,
            sources: Vec::new(),
        }))),
        what,
        run: Rc::new(RefCell::new(run)),
        first: Cell::new(true),
    });
    DEFERRED.with(|m| m.borrow_mut().insert(key, d));
    wake_as(key, BOOTING.with(Cell::get));
    on_cleanup(move || {
        cancel(key);
        if let Some(d) = DEFERRED.with(|m| m.borrow_mut().remove(&key)) {
            let sub = NodeRc(d.node.clone()).to_any_subscriber();
            sub.clear_sources(&sub);
        }
    });
}

/// Its children, mounted in a piece of the queue named `what` instead of
/// with the component around it: a section of many parts (Validation:
/// nine charts and a row per model) mounts a part a task, so no task is
/// long however many parts it has. In document order, behind what is
/// queued (the first part first, each part's own draws before the next
/// part), or, with `first`, ahead of it (a row of the newest model before
/// the older ones'). The state the children show is in signals, so a part
/// mounted later shows what it would have shown at once.
#[component]
pub fn Later(
    what: &'static str,
    #[prop(optional)] first: bool,
    children: ChildrenFn,
) -> impl IntoView {
    let shown = RwSignal::new(false);
    let key = key();
    // try_: the part may be gone (its section closed) when the piece runs.
    let show = move || {
        let _ = shown.try_set(true);
    };
    if first {
        push(key, what, show);
    } else {
        push_last(key, what, show);
    }
    on_cleanup(move || cancel(key));
    view! { <Show when=move || shown.get()>{children()}</Show> }
}

/// The status line of the queue: what is still being drawn, with the count
/// of tasks the queue has run (`data-slices`), of those of its current or
/// last burst (`data-burst`: a result's arrival, say), whether a burst is
/// under way (`data-busy`) and how many pieces it holds (`data-queued`),
/// which the tests read.
#[component]
pub fn Status() -> impl IntoView {
    let told = RwSignal::new(Told::default());
    QUEUE.with(|q| {
        q.borrow_mut().listener = Some(Rc::new(move |t| {
            // try_: a torn-down page's signals are gone.
            if told.try_get_untracked().as_ref() != Some(&t) {
                let _ = told.try_set(t);
            }
        }))
    });
    let text = move || {
        told.with(|t| match t.what.as_slice() {
            [] => String::new(),
            [one] => format!("Drawing {one}…"),
            [one, rest @ ..] => format!("Drawing {one} and {} more…", rest.len()),
        })
    };
    view! {
        <p class="work-status muted" class:idle=move || told.with(|t| t.what.is_empty()) aria-live="off"
            data-slices=move || told.with(|t| t.slices.to_string())
            data-queued=move || told.with(|t| t.pieces.to_string())
            data-busy=move || told.with(|t| t.busy.to_string())
            data-burst=move || told.with(|t| t.burst.to_string())>{text}</p>
    }
}
