//! The header's tools folded into one menu button at phone width (issue 26,
//! "the header folds its tools into one menu").
//!
//! A disclosure (the WAI-ARIA Authoring Practices' "disclosure" pattern,
//! not an application menu: the tools stay ordinary buttons and Tab moves
//! through them): a real `<button aria-expanded aria-controls>` that shows
//! and hides the tools, operable with Enter and Space as any button;
//! Escape inside the open menu closes it and puts the focus back on the
//! button. On a wider screen the stylesheet hides the button and always
//! shows the tools (`www/style.css`, `.tools-menu`), so nothing changes
//! there; in an embed both are hidden with the header.

use leptos::html;
use leptos::prelude::*;

/// The id of the folded tools, which the button controls.
const MENU_ID: &str = "header-tools";

#[component]
pub fn ToolsMenu(children: Children) -> impl IntoView {
    let open = RwSignal::new(false);
    let button = NodeRef::<html::Button>::new();
    let on_key = move |ev: web_sys::KeyboardEvent| {
        if ev.key() == "Escape" && open.get_untracked() {
            // Handled here: the keyboard-help dialog and a course page
            // listening for Escape are not concerned.
            ev.stop_propagation();
            ev.prevent_default();
            open.set(false);
            if let Some(b) = button.get_untracked() {
                let _ = b.focus();
            }
        }
    };
    view! {
        <div class="tools-menu" class:open=move || open.get() on:keydown=on_key>
            <button class="menu-button" node_ref=button aria-controls=MENU_ID
                aria-expanded=move || open.get().to_string()
                on:click=move |_| open.update(|o| *o = !*o)>
                "Tools"
            </button>
            <div id=MENU_ID class="tools-menu-items">{children()}</div>
        </div>
    }
}
