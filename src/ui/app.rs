//! The page shell: header with session tools, the tab list, the active
//! panel, page-level messages, persistence and the offline service worker.

use std::cell::Cell;
use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::engine::signal::ExcitationKind;
use crate::page::session::Session;
use crate::page::simulation;

use super::browser;
use super::components::file_import::{FileImport, Imported};
use super::embed::{self, FrameView};
use super::panels;
use super::runs;
use super::state::{self, AppState, Tab};

/// How long the state must stay unchanged before it is written to storage, ms.
const PERSIST_SETTLE_MS: i32 = 300;

#[component]
pub fn App() -> impl IntoView {
    let state = AppState::new();
    provide_context(state);
    let restored = restore(state);
    let mut pairs = browser::query_pairs();
    // Test hooks, never in a link a user gets (`ui::jobs::arm_test_trap`).
    pairs.retain(|(k, v)| {
        if k != "test-trap" && k != "test-silence" {
            return true;
        }
        if let Err(e) = super::jobs::arm_test_trap(v, k == "test-silence") {
            state.error(e);
        }
        false
    });
    // The frame keys first (page::frame), the settings from the rest.
    let ids = Tab::ALL.map(Tab::id);
    let mut problems = Vec::new();
    let (frame, pairs) = crate::page::frame::take(pairs, &ids, embed::lockable, &mut problems);
    problems.extend(state.apply_query(&pairs));
    provide_context(embed::start(state, &frame, &pairs));
    if !problems.is_empty() {
        state.error(format!("Link ignored: {}", problems.join("; ")));
    }
    // What the open section does not need (the session tools, the running
    // jobs line, the dialogs, the service worker) is mounted after the first
    // result is drawn: on a cold visit every function the page calls first
    // is compiled then, on the page's thread (docs/performance.md, "First
    // visit"), so the less the first mount calls, the sooner the result.
    let rest = RwSignal::new(false);
    let mount_rest = move || {
        super::scheduler::booting(false);
        let key = super::scheduler::key();
        super::scheduler::push_last(key, "the session tools", move || rest.set(true));
    };
    if !restored && state.setup.get_untracked().is_ok() {
        // Until the result is drawn, what the mount queues waits behind it.
        super::scheduler::booting(true);
        // First visit: the preset (or the link's settings) is simulated at
        // once, a task after mounting so the page paints first.
        wasm_bindgen_futures::spawn_local(async move {
            browser::next_task().await;
            runs::run_simulation(state, true, true);
        });
        // Behind the result's charts (queued when it arrives) or its failure.
        Effect::new(move |done: Option<bool>| {
            if done == Some(true) {
                return true;
            }
            let over = state.simulation.with(|s| s.is_some())
                || state
                    .sim_status
                    .with(|s| s.starts_with("Simulation stopped"));
            if over {
                mount_rest();
            }
            over
        });
    } else {
        mount_rest();
    }
    if state.embed.get_untracked()
        && let Some(body) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.body())
    {
        let _ = body.class_list().add_1("embed");
    }
    // Keep the form, data and models across reloads: written once the
    // changes settle, not per change. In live mode a dragged slider changes
    // the form and the data tens of times a second, and each write
    // serialises the whole session (data set and models included). A write
    // still pending when the page is hidden or left is made then.
    let dirty = Rc::new(Cell::new(false));
    let write = {
        let dirty = dirty.clone();
        Closure::<dyn FnMut()>::new(move || {
            if dirty.replace(false) {
                super::store::write(state);
            }
        })
    };
    // Once settled, the write waits behind the page's queued work (the
    // draws a change queued) and goes in three pieces of it: the data set
    // serialised (on its own key, the larger part), then stored, then the
    // session.
    let settled = {
        let dirty = dirty.clone();
        let (data_key, session_key) = (super::scheduler::key(), super::scheduler::key());
        Closure::<dyn FnMut()>::new(move || {
            super::scheduler::push_last(data_key, "saving the data set", move || {
                // Serialised in this piece, stored in the next, which runs
                // before the session's (a later change replaces it, stale).
                // A refusal is reported by the session's write.
                if let Some(pending) = state.data_to_persist() {
                    super::scheduler::push(data_key, "saving the data set", move || {
                        let _ = state.write_data(pending);
                    });
                }
            });
            let dirty = dirty.clone();
            super::scheduler::push_last(session_key, "saving the session", move || {
                if dirty.replace(false) {
                    super::store::write(state);
                }
            });
        })
    };
    let timer = Cell::new(None::<i32>);
    let window = web_sys::window();
    if let Some(w) = &window {
        let listen = |target: &web_sys::EventTarget, event| {
            let _ = target.add_event_listener_with_callback(event, write.as_ref().unchecked_ref());
        };
        listen(w, "pagehide");
        if let Some(d) = w.document() {
            listen(&d, "visibilitychange");
        }
    }
    // The listeners live as long as the page (the app is never unmounted).
    write.forget();
    super::store::listen(state);
    Effect::new(move |first: Option<()>| {
        state.texts.track();
        state.excitation.track();
        state.data.track();
        state.models.track();
        state.settings.track();
        state.sweep_result.track();
        // The first run sees what was restored, no change: writing it would
        // tell another tab that this one changed the session.
        if first.is_none() {
            return;
        }
        dirty.set(true);
        if let Some(w) = &window {
            if let Some(t) = timer.take() {
                w.clear_timeout_with_handle(t);
            }
            timer.set(
                w.set_timeout_with_callback_and_timeout_and_arguments_0(
                    settled.as_ref().unchecked_ref(),
                    PERSIST_SETTLE_MS,
                )
                .ok(),
            );
        }
    });
    let update_ready = RwSignal::new(false);
    Effect::new(move |registered: Option<bool>| {
        if registered == Some(true) || !rest.get() {
            return registered.unwrap_or(false);
        }
        register_service_worker(update_ready);
        true
    });
    provide_context(super::embed_dialog::EmbedThis::new());

    // Landmarks: the header (title and session tools), one main holding
    // everything a section shows (notices, running jobs, the section tabs,
    // the open section as the tab panel) and the footer, so nothing on the
    // page is outside a landmark and the tab panel does not replace main.
    view! {
        <super::help::SkipLink/>
        <header class="app-header">
            <h1>"FlexArm Lab"</h1>
            <span class="tagline">"flexible manipulator simulation, identification and validation"</span>
            <span class="spacer"></span>
            <super::header_menu::ToolsMenu><Show when=move || rest.get()><SessionTools/></Show></super::header_menu::ToolsMenu>
        </header>
        <main>
        <Show when=move || update_ready.get()>
            <div class="update-banner" role="alert">
                "A new version of FlexArm Lab is available."
                <button on:click=move |_| activate_update()>"Update now"</button>
            </div>
        </Show>
        <Show when=move || rest.get()><RunningJobs/></Show>
        {move || state.overtaken.get().map(|other| view! {
            <div class="message-banner info" role="alert" aria-label="Another tab">
                <span>{format!("Another tab (tab {other}) saved a newer session. This tab's form and settings are no longer saved; its models still are, beside the other tab's.")}</span>
                <button on:click=move |_| super::store::load_newer(state, apply_session)>"Load the newer session"</button>
                <button on:click=move |_| super::store::keep_copy(state)>"Keep mine as a copy"</button>
            </div>
        })}
        {move || state.notice.get().map(|n| view! {
            <div class=if n.error { "message-banner" } else { "message-banner info" } role="alert">
                <span>{n.text}</span>
                {n.export.then(|| view! { <button on:click=move |_| export_session(state)>"Export session"</button> })}
                <button on:click=move |_| state.notice.set(None)>"Dismiss"</button>
            </div>
        })}
        <Tabs/>
        <super::scheduler::Status/>
        <div id="panel" tabindex="-1" role="tabpanel" aria-labelledby=move || format!("tab-{}", state.tab.get().id())>
            // The open section mounts a task after the shell: on a cold
            // visit each function the mount calls is compiled on its first
            // call, and the shell and the section in one task were the
            // longest task of the visit (docs/performance.md).
            <super::scheduler::Later what="the section">{move || match state.tab.get() {
                Tab::Simulation => view! { <panels::simulation::SimulationPanel/> }.into_any(),
                Tab::Results => view! { <panels::results::ResultsPanel/> }.into_any(),
                Tab::Nn => view! { <panels::nn::NnPanel/> }.into_any(),
                Tab::Ga => view! { <panels::ga::GaPanel/> }.into_any(),
                Tab::Validation => view! { <panels::validation::ValidationPanel/> }.into_any(),
                Tab::Control => view! { <panels::control::ControlPanel/> }.into_any(),
                Tab::Sweep => view! { <panels::sweep::SweepPanel/> }.into_any(),
            }}</super::scheduler::Later>
        </div>
        // The dialogs are in main (a landmark, as everything shown) and
        // mount with the rest, after the first result.
        <Show when=move || rest.get()>
            <super::help::KeyboardHelp/>
            <super::embed_dialog::EmbedDialog/>
        </Show>
        </main>
        <footer>"FlexArm Lab runs entirely in your browser; nothing is sent anywhere. Rebuilt from SCEFMAS (University of Sheffield)."</footer>
    }
}

/// The jobs running in the background, visible from every section so
/// nothing runs unseen: each one's section (a button that opens it), its
/// progress, and Cancel.
#[component]
fn RunningJobs() -> impl IntoView {
    use super::components::models::{Slot, cancel_job, progress_of};
    let state = expect_context::<AppState>();
    let any = move || {
        Slot::ALL
            .iter()
            .any(|&s| progress_of(state, s).with(|p| p.running))
            || state.sweep_job.with(|j| j.running)
    };
    let job = move |slot: Slot| {
        let progress = progress_of(state, slot);
        let tab = match slot {
            Slot::Nn => Tab::Nn,
            Slot::Ga => Tab::Ga,
        };
        let name = slot.job_name();
        view! {
            <Show when=move || progress.with(|p| p.running)>
                <li>
                    <button class="link" on:click=move |_| state.tab.set(tab)>{name}</button>
                    <span>{move || progress.with(|p| if p.waiting { "waiting for a free worker".to_string() } else { format!("{} / {}", p.done, p.total) })}</span>
                    <button aria-label=format!("Cancel {name}") on:click=move |_| cancel_job(state, slot)>"Cancel"</button>
                </li>
            </Show>
        }
    };
    view! {
        <Show when=any>
            <ul class="running-jobs" aria-label="Running jobs">
                {job(Slot::Nn)}
                {job(Slot::Ga)}
                <Show when=move || state.sweep_job.with(|j| j.running)>
                    <li>
                        <button class="link" on:click=move |_| state.tab.set(Tab::Sweep)>"Sweep"</button>
                        <span>{move || state.sweep_job.with(|j| format!("{} / {}", j.done, j.total))}</span>
                        <button aria-label="Cancel the sweep" on:click=move |_| panels::sweep::cancel_sweep(state)>"Cancel"</button>
                    </li>
                </Show>
            </ul>
        </Show>
    }
}

#[component]
fn Tabs() -> impl IntoView {
    let state = expect_context::<AppState>();
    // The link's sections (all by default), in its order.
    let shown = expect_context::<FrameView>().sections;
    let tabs = shown.clone();
    let on_key = move |ev: web_sys::KeyboardEvent| {
        let current = tabs.iter().position(|t| *t == state.tab.get()).unwrap_or(0);
        let n = tabs.len();
        let next = match ev.key().as_str() {
            "ArrowRight" => (current + 1) % n,
            "ArrowLeft" => (current + n - 1) % n,
            "Home" => 0,
            "End" => n - 1,
            _ => return,
        };
        ev.prevent_default();
        state.tab.set(tabs[next]);
        if let Some(el) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id(&format!("tab-{}", tabs[next].id())))
            .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
        {
            let _ = el.focus();
        }
    };
    view! {
        <div role="tablist" aria-label="Sections" on:keydown=on_key>
            {shown.into_iter().map(|tab| view! {
                <button role="tab" id=format!("tab-{}", tab.id()) aria-controls="panel"
                    aria-selected=move || (state.tab.get() == tab).to_string()
                    tabindex=move || if state.tab.get() == tab { "0" } else { "-1" }
                    on:click=move |_| state.tab.set(tab)>
                    {tab.label()}
                </button>
            }).collect_view()}
        </div>
    }
}

/// Export/import of the session, a shareable link and reset to the preset.
#[component]
fn SessionTools() -> impl IntoView {
    let state = expect_context::<AppState>();
    let export = move |_| export_session(state);
    let on_import = Callback::new(move |(_, text): Imported| {
        match text
            .and_then(|t| Session::from_json(&t, simulation::is_field).map_err(|e| e.to_string()))
        {
            Ok(session) => {
                apply_session(state, session);
                state.info("Session imported.");
            }
            Err(e) => state.error(format!("Session not imported: {e}")),
        }
    });
    let copy_link = move |_| {
        let q = browser::encode_query(&state.share_query());
        let url = if q.is_empty() {
            browser::base_url()
        } else {
            format!("{}?{}", browser::base_url(), q)
        };
        browser::copy_to_clipboard(&url);
        state.info(format!("Link copied: {url}"));
    };
    view! {
        <nav class="session-tools actions" aria-label="Session">
            <button on:click=copy_link>"Copy link"</button>
            <super::embed_dialog::EmbedButton/>
            <button on:click=export>"Export session"</button>
            <FileImport label="Import session" input_label="Session file" accept=".json,application/json"
                max_bytes=crate::page::session::MAX_BYTES as f64 on_import=on_import/>
            <button on:click=move |_| { state.reset_to_preset(); state.info("Form reset to the Sheffield preset."); }>"Reset to preset"</button>
            <span class="muted">{format!("This tab: {}", super::store::tab_id())}</span>
        </nav>
    }
}

/// Offers the whole state as a session file.
fn export_session(state: AppState) {
    let json = state.snapshot().to_json();
    if let Err(e) = browser::download("flexarm-session.json", "application/json", &json) {
        state.error(e);
    }
}

/// Replaces the state with a session's (already validated) contents.
pub fn apply_session(state: AppState, session: Session) {
    let mut texts = simulation::default_texts();
    texts.extend(session.fields);
    state.texts.set(texts);
    state.excitation.set(
        session
            .excitation
            .parse::<ExcitationKind>()
            .unwrap_or_default(),
    );
    state.data_imported.set(session.data_imported);
    state.settings.set(session.settings);
    state.sweep_result.set(session.sweep.map(Arc::new));
    let data = session.data.map(Arc::new);
    state.data.set(data.clone());
    // Each validated in a piece of its own, after the first result's charts.
    let models = super::components::validated::restore_models(
        state,
        session.models.iter().map(|m| m.text()),
        data.clone(),
    )
    .into_iter()
    .map(Arc::new)
    .collect::<Vec<_>>();
    state.models.set(models);
    if !session.data_imported {
        // Re-run the simulation the data came from so every plot is back
        // (the data set itself is the session's).
        runs::run_simulation(state, false, data.is_none());
    }
}

/// Loads the state saved by a previous visit (a damaged store is reported
/// and left alone); true when a saved state was applied.
fn restore(state: AppState) -> bool {
    let Some(json) = browser::load(state::STORAGE_KEY) else {
        return false;
    };
    match Session::from_json(&json, simulation::is_field) {
        Ok(mut session) => {
            if session.data.is_none() {
                session.data = saved_data(state);
            }
            super::store::loaded(&session);
            let mut note = session.stamp.as_ref().and_then(super::store::restored_note);
            if session.data.is_none() && session.data_imported {
                // Storage was full when it was written (`AppState::persist_data`).
                note = Some("The imported data set was not kept in browser storage (it did not fit); import it again, or import an exported session.".into());
            }
            apply_session(state, session);
            if let Some(note) = note {
                state.info(note);
            }
            true
        }
        Err(e) => {
            state.error(format!("Saved state not restored: {e}"));
            false
        }
    }
}

/// The data set stored apart from the session ([`state::DATA_KEY`]), if any
/// and readable; a damaged one is reported and not used.
fn saved_data(state: AppState) -> Option<crate::engine::data::DataSet> {
    let text = browser::load(state::DATA_KEY)?;
    let checked = serde_json::from_str::<crate::engine::data::DataSet>(&text)
        .map_err(|e| e.to_string())
        .and_then(|d| crate::page::session::check_data(&d).map(|()| d));
    match checked {
        Ok(d) => Some(d),
        Err(e) => {
            state.error(format!("Saved data set not restored: {e}"));
            None
        }
    }
}

fn register_service_worker(update_ready: RwSignal<bool>) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let container = window.navigator().service_worker();
    if container.is_undefined() {
        return;
    }
    let promise = container.register("sw.js");
    wasm_bindgen_futures::spawn_local(async move {
        let Ok(reg) = wasm_bindgen_futures::JsFuture::from(promise).await else {
            return;
        };
        let reg: web_sys::ServiceWorkerRegistration = reg.unchecked_into();
        let has_controller = || {
            web_sys::window()
                .map(|w| w.navigator().service_worker().controller().is_some())
                .unwrap_or(false)
        };
        if reg.waiting().is_some() && has_controller() {
            update_ready.set(true);
        }
        let reg2 = reg.clone();
        let on_found = Closure::<dyn FnMut()>::new(move || {
            if let Some(installing) = reg2.installing() {
                let w = installing.clone();
                let on_state = Closure::<dyn FnMut()>::new(move || {
                    if w.state() == web_sys::ServiceWorkerState::Installed && has_controller() {
                        update_ready.set(true);
                    }
                });
                installing.set_onstatechange(Some(on_state.as_ref().unchecked_ref()));
                on_state.forget();
            }
        });
        reg.set_onupdatefound(Some(on_found.as_ref().unchecked_ref()));
        on_found.forget();
        // A new worker taking control of a page that already had one means the
        // new build is active: reload once. (The first visit's claim is not an update.)
        let had_controller = has_controller();
        let on_change = Closure::<dyn FnMut()>::new(move || {
            if !had_controller {
                return;
            }
            if let Some(w) = web_sys::window() {
                let _ = w.location().reload();
            }
        });
        if let Some(w) = web_sys::window() {
            w.navigator()
                .service_worker()
                .set_oncontrollerchange(Some(on_change.as_ref().unchecked_ref()));
        }
        on_change.forget();
    });
}

fn activate_update() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let container = window.navigator().service_worker();
    let promise = container.get_registration();
    wasm_bindgen_futures::spawn_local(async move {
        if let Ok(reg) = wasm_bindgen_futures::JsFuture::from(promise).await
            && let Ok(reg) = reg.dyn_into::<web_sys::ServiceWorkerRegistration>()
            && let Some(waiting) = reg.waiting()
        {
            let _ = waiting.post_message(&JsValue::from_str("skip-waiting"));
        }
    });
}
