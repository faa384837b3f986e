//! An accessible confirm dialog: role `alertdialog`, modal, named by its
//! question and described by its detail, the safe choice focused first and
//! Escape for it too. Asked before an action throws work away (a new job
//! replacing a running one), instead of `window.confirm`, which blocks the
//! page's thread and cannot be styled or found by role.

use leptos::prelude::*;

#[component]
pub fn Confirm(
    /// Shown while true; either choice sets it false.
    open: RwSignal<bool>,
    /// Unique in the page: the ids of the question and the detail.
    id: &'static str,
    question: &'static str,
    detail: &'static str,
    yes: &'static str,
    no: &'static str,
    on_yes: Callback<()>,
) -> impl IntoView {
    let safe = NodeRef::<leptos::html::Button>::new();
    // The node ref is reactive: this runs once the dialog's buttons mount.
    Effect::new(move |_| {
        if let Some(b) = safe.get() {
            let _ = b.focus();
        }
    });
    let title = format!("{id}-question");
    let text = format!("{id}-detail");
    view! {
        <Show when=move || open.get()>
            <div class="dialog-backdrop">
                <div class="dialog" role="alertdialog" aria-modal="true"
                    aria-labelledby=title.clone() aria-describedby=text.clone()
                    on:keydown=move |ev: web_sys::KeyboardEvent| if ev.key() == "Escape" { open.set(false) }>
                    <h2 id=title.clone()>{question}</h2>
                    <p id=text.clone()>{detail}</p>
                    <div class="actions">
                        <button class="primary" on:click=move |_| { open.set(false); on_yes.run(()); }>{yes}</button>
                        <button node_ref=safe on:click=move |_| open.set(false)>{no}</button>
                    </div>
                </div>
            </div>
        </Show>
    }
}
