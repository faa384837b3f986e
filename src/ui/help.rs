//! Keyboard use of the page: the "Skip to the section" link (the first
//! stop of Tab, to the open section past the header and the tab list) and
//! the keyboard-help dialog `?` opens (a modal `<dialog>`: Escape or Close
//! shuts it and the focus goes back where it was). Nothing here holds the
//! focus: Tab leaves the page (and a course page's frame) after its last
//! control, as browsers do.

use leptos::html;
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The link past the header to the open section (`#panel`, the tab panel in main).
#[component]
pub fn SkipLink() -> impl IntoView {
    view! { <a class="skip-link" href="#panel">"Skip to the section"</a> }
}

/// The keys of the page, as the dialog lists them.
const KEYS: [(&str, &str); 6] = [
    (
        "Tab, Shift+Tab",
        "next, previous control; after the last one the focus leaves the page",
    ),
    (
        "← →, Home, End",
        "in the section tabs: the previous, next, first, last section",
    ),
    (
        "Enter, Space",
        "press the focused button, tick the focused box",
    ),
    (
        "Skip to the section",
        "the first Tab stop: straight to the open section",
    ),
    ("?", "this help (not while typing in a field)"),
    ("Escape", "close this help"),
];

/// The keyboard-help dialog, opened by `?` anywhere but in a field.
#[component]
pub fn KeyboardHelp() -> impl IntoView {
    let dialog = NodeRef::<html::Dialog>::new();
    // The element focused before the dialog opened, focused again on close.
    let before = StoredValue::new_local(None::<web_sys::HtmlElement>);
    let on_key =
        Closure::<dyn FnMut(web_sys::KeyboardEvent)>::new(move |ev: web_sys::KeyboardEvent| {
            if ev.key() != "?" || ev.ctrl_key() || ev.meta_key() || ev.alt_key() || typing(&ev) {
                return;
            }
            let Some(d) = dialog.get_untracked() else {
                return;
            };
            if d.open() {
                return;
            }
            ev.prevent_default();
            let active = web_sys::window()
                .and_then(|w| w.document())
                .and_then(|d| d.active_element())
                .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok());
            before.set_value(active);
            let _ = d.show_modal();
        });
    if let Some(w) = web_sys::window() {
        let _ = w.add_event_listener_with_callback("keydown", on_key.as_ref().unchecked_ref());
    }
    // The listener lives as long as the page.
    on_key.forget();
    let on_close = move |_| {
        if let Some(e) = before.get_value() {
            let _ = e.focus();
        }
    };
    view! {
        <dialog node_ref=dialog class="help-dialog" aria-labelledby="help-title" on:close=on_close>
            <h2 id="help-title">"Keyboard"</h2>
            <table class="data">
                <thead><tr><th scope="col">"Key"</th><th scope="col">"What it does"</th></tr></thead>
                <tbody>
                    {KEYS.iter().map(|(k, what)| view! { <tr><td><kbd>{*k}</kbd></td><td>{*what}</td></tr> }).collect_view()}
                </tbody>
            </table>
            <button on:click=move |_| { if let Some(d) = dialog.get_untracked() { d.close(); } }>"Close"</button>
        </dialog>
    }
}

/// Whether the key goes to a field being typed in (where `?` is text): a
/// text or number input, a text area or editable content. A focused button,
/// box, slider or list still opens the help.
fn typing(ev: &web_sys::KeyboardEvent) -> bool {
    let Some(el) = ev
        .target()
        .and_then(|t| t.dyn_into::<web_sys::HtmlElement>().ok())
    else {
        return false;
    };
    if el.is_content_editable() {
        return true;
    }
    match el.tag_name().to_ascii_lowercase().as_str() {
        "textarea" => true,
        "input" => {
            let kind = el.get_attribute("type").unwrap_or_default();
            !matches!(
                kind.to_ascii_lowercase().as_str(),
                "checkbox" | "radio" | "range" | "button" | "submit" | "reset" | "file" | "color"
            )
        }
        _ => false,
    }
}
