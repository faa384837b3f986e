//! The stored session, shared by every tab of the browser (one origin, one
//! `localStorage`). Each write carries a [`Stamp`]: its revision, the tab
//! whose form it holds, the tabs that wrote it (docs/interfaces.md 3.5).
//!
//! A tab remembers the revision it is in step with (read at restore, or
//! its own last write). When another tab writes (the `storage` event, or a
//! newer revision found at the next write) this tab takes the other's new
//! models (merged by id, `session::merge_models`); when the other wrote its
//! own form, this tab is overtaken: it says so, offering to load the newer
//! session or to keep its own as a copy (a session file), and until it
//! loads the newer one its writes carry its models only, never its form,
//! settings or data set over the other tab's newer ones. A write that
//! would change nothing but the stamp is not made, so two tabs do not
//! wake each other for ever.

use std::cell::{Cell, RefCell};
use std::sync::Arc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::page::session::{ModelText, Session, Stamp, merge_models, model_id};
use crate::ui::browser;
use crate::ui::components::validated::restore_models;
use crate::ui::state::{self, AppState, Notice};

thread_local! {
    /// This tab's name in stamps and messages: four hex digits.
    static TAB: String = format!("{:04x}", (js_sys::Math::random() * 65536.0) as u32);
    /// The stored revision this tab is in step with.
    static BASE: Cell<u64> = const { Cell::new(0) };
    /// Ids of the models this tab has seen stored (`merge_models`).
    static SEEN: RefCell<Vec<u64>> = const { RefCell::new(Vec::new()) };
}

/// This tab's name ("3f2a").
pub fn tab_id() -> String {
    TAB.with(Clone::clone)
}

/// The stored session, if there is one this build reads.
fn stored() -> Option<Session> {
    Session::from_json(
        &browser::load(state::STORAGE_KEY)?,
        crate::page::simulation::is_field,
    )
    .ok()
}

fn texts(models: &[ModelText]) -> Vec<String> {
    models.iter().map(|m| m.text().to_string()).collect()
}

/// This tab is in step with `session`, just read from storage (restore,
/// "Load the newer session").
pub fn loaded(session: &Session) {
    BASE.with(|b| b.set(session.stamp.as_ref().map_or(0, |s| s.revision)));
    SEEN.with(|s| *s.borrow_mut() = session.models.iter().map(|m| model_id(m.text())).collect());
}

/// Makes this tab's models `merged` (model files' texts): adds the ones
/// it lacks (validated on its data set), drops the ones not there.
/// Nothing changes (no signal) when they are the same.
fn adopt(state: AppState, merged: &[String]) {
    let ids: Vec<u64> = merged.iter().map(|t| model_id(t)).collect();
    let mine: Vec<u64> = state
        .models
        .with_untracked(|ms| ms.iter().map(|m| model_id(&m.file_json)).collect());
    if mine == ids {
        return;
    }
    let data = state.data.get_untracked();
    let mut kept = state.models.get_untracked();
    kept.retain(|m| ids.contains(&model_id(&m.file_json)));
    // Each new one validated in a piece of its own (ui::components::validated).
    let new = merged
        .iter()
        .filter(|t| !mine.contains(&model_id(t)))
        .map(|t| t.as_str());
    kept.extend(restore_models(state, new, data).into_iter().map(Arc::new));
    state.models.set(kept);
}

/// Another tab (`other`) wrote its form: this tab says so, once.
fn overtake(state: AppState, other: &str) {
    if state.overtaken.get_untracked().as_deref() != Some(other) {
        state.overtaken.set(Some(other.to_string()));
    }
}

/// Writes the state (see the module docs); a refused write is reported,
/// with "Export session" beside it.
pub fn write(state: AppState) {
    let me = tab_id();
    let stored = stored();
    let stamp = stored
        .as_ref()
        .and_then(|s| s.stamp.clone())
        .unwrap_or_default();
    if stamp.revision > BASE.with(Cell::get) && !stamp.tab.is_empty() && stamp.tab != me {
        overtake(state, &stamp.tab);
    }
    let mine: Vec<String> = state
        .models
        .with_untracked(|ms| ms.iter().map(|m| m.file_json.clone()).collect());
    let theirs = stored
        .as_ref()
        .map(|s| texts(&s.models))
        .unwrap_or_default();
    let merged = SEEN.with(|s| merge_models(&mine, &theirs, &s.borrow()));
    adopt(state, &merged);
    let models: Vec<ModelText> = merged
        .iter()
        .filter_map(|t| ModelText::new(t.clone()).ok())
        .collect();
    let mut refused = None;
    let (mut doc, owner) = match (state.overtaken.get_untracked(), stored.clone()) {
        // Only the models: the other tab's form, settings and data stay.
        (Some(_), Some(s)) => (s, stamp.tab.clone()),
        _ => {
            refused = state.persist_data().err();
            (state.session_with(None), me.clone())
        }
    };
    doc.models = models;
    let unchanged = stored.as_ref().is_some_and(|s| {
        let mut s = s.clone();
        s.stamp = None;
        let mut d = doc.clone();
        d.stamp = None;
        s == d
    });
    if !unchanged {
        let next = stamp.next(&me, &owner);
        let revision = next.revision;
        doc.stamp = Some(next);
        match browser::save(state::STORAGE_KEY, &doc.to_json()) {
            Ok(()) => BASE.with(|b| b.set(revision)),
            Err(e) => {
                refused = Some(match refused {
                    Some(data) => format!("{data} The rest was not kept either: {e}."),
                    None => format!("The session was not kept: {e}."),
                })
            }
        }
    }
    SEEN.with(|s| *s.borrow_mut() = merged.iter().map(|t| model_id(t)).collect());
    if let Some(text) = refused {
        state.notice.set(Some(Notice {
            text,
            error: true,
            export: true,
        }));
    }
}

/// Another tab wrote the stored session: take its new models, and if it
/// wrote its own form, say this tab is overtaken.
fn heard(state: AppState) {
    let Some(stored) = stored() else { return };
    let Some(stamp) = stored.stamp.clone() else {
        return;
    };
    if stamp.revision <= BASE.with(Cell::get) {
        return;
    }
    let mine: Vec<String> = state
        .models
        .with_untracked(|ms| ms.iter().map(|m| m.file_json.clone()).collect());
    let theirs = texts(&stored.models);
    let merged = SEEN.with(|s| merge_models(&mine, &theirs, &s.borrow()));
    SEEN.with(|s| *s.borrow_mut() = theirs.iter().map(|t| model_id(t)).collect());
    BASE.with(|b| b.set(stamp.revision));
    if stamp.tab != tab_id() {
        overtake(state, &stamp.tab);
    }
    adopt(state, &merged);
}

/// Listens for other tabs' writes (the `storage` event fires in every tab
/// of the origin but the writer).
pub fn listen(state: AppState) {
    let Some(w) = web_sys::window() else { return };
    let on_storage = Closure::<dyn FnMut(web_sys::Event)>::new(move |ev: web_sys::Event| {
        let key = js_sys::Reflect::get(&ev, &"key".into())
            .ok()
            .and_then(|k| k.as_string());
        if key.as_deref() == Some(state::STORAGE_KEY) {
            heard(state);
        }
    });
    let _ = w.add_event_listener_with_callback("storage", on_storage.as_ref().unchecked_ref());
    on_storage.forget();
}

/// The overtaken tab's two ways on: the stored (newer) session, read now,
/// replaces this tab's state (this tab's models are in it already).
pub fn load_newer(state: AppState, apply: impl Fn(AppState, Session)) {
    write(state);
    let Some(mut session) = stored() else { return };
    if session.data.is_none() {
        session.data = browser::load(state::DATA_KEY)
            .and_then(|t| serde_json::from_str(&t).ok())
            .filter(|d| crate::page::session::check_data(d).is_ok());
    }
    let other = session
        .stamp
        .as_ref()
        .map(|s| s.tab.clone())
        .unwrap_or_default();
    loaded(&session);
    state.overtaken.set(None);
    apply(state, session);
    state.info(format!("Loaded the session saved by tab {other}."));
}

/// ... or this tab's whole state goes to a session file, nothing replaced.
pub fn keep_copy(state: AppState) {
    let name = format!("flexarm-session-tab-{}.json", tab_id());
    match browser::download(&name, "application/json", &state.snapshot().to_json()) {
        Ok(()) => state.info(format!(
            "This tab's session was saved as {name} (Import session restores it); the stored session keeps the newer form."
        )),
        Err(e) => state.error(e),
    }
}

/// What a restored session says when more than one tab wrote it.
pub fn restored_note(stamp: &Stamp) -> Option<String> {
    (stamp.tabs.len() > 1).then(|| {
        format!(
            "Restored the saved session: the form and settings of tab {}, and the models of tabs {}.",
            stamp.tab,
            stamp.tabs.join(", ")
        )
    })
}
