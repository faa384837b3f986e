//! "Embed this" (a session tool): the dialog in which an instructor writes
//! the link and the `<iframe>` of a course page's frame (docs/interfaces.md
//! 4.4) without typing a key: the sections shown and their order, the one
//! it opens on, the Simulation fields locked, the theme and the course
//! page's origin; the link holds the page's settings as "Copy link" writes
//! them. What the link says is built by `page::frame` (`embed_pairs`,
//! `iframe_snippet`), which reads back exactly what it wrote.

use leptos::html;
use leptos::prelude::*;
use wasm_bindgen::JsCast;

use crate::engine::sim::params;
use crate::page::frame::{self, Frame, Theme};
use crate::page::simulation;

use super::browser;
use super::state::{AppState, Tab};

/// The frame's height first written into the snippet, CSS px (the frame
/// then sizes itself when the course page listens).
const FIRST_HEIGHT: &str = "800";
/// The frame's title first written (its accessible name in the course page).
const FIRST_TITLE: &str = "FlexArm Lab exercise";

/// Why there is no link without a section.
const NO_SECTION: &str = "Choose at least one section.";

/// A field the link can lock: its key and label.
fn lockable_fields() -> Vec<(&'static str, &'static str)> {
    params::FIELDS
        .iter()
        .map(|f| (f.key, f.label))
        .chain([(simulation::EXCITATION, "Excitation")])
        .collect()
}

/// The button and the dialog it opens, shared by the two halves (the
/// button among the header's tools, the dialog in the main landmark, where
/// its colours are the page's and a checker finds its ground).
#[derive(Clone, Copy)]
pub struct EmbedThis {
    dialog: NodeRef<html::Dialog>,
    opener: NodeRef<html::Button>,
    /// The controls are in the page only while the dialog is open (the
    /// choices are kept between openings): a closed dialog adds no
    /// "Length" or "Results" for a search by label to find.
    is_open: RwSignal<bool>,
}

impl EmbedThis {
    /// Made once by the page's shell, as a context for both halves.
    pub fn new() -> Self {
        EmbedThis {
            dialog: NodeRef::new(),
            opener: NodeRef::new(),
            is_open: RwSignal::new(false),
        }
    }
}

/// The "Embed this" session tool.
#[component]
pub fn EmbedButton() -> impl IntoView {
    let this = expect_context::<EmbedThis>();
    let open = move |_| {
        this.is_open.set(true);
        if let Some(d) = this.dialog.get_untracked() {
            let _ = d.show_modal();
        }
    };
    view! { <button node_ref=this.opener on:click=open>"Embed this"</button> }
}

/// The dialog "Embed this" opens.
#[component]
pub fn EmbedDialog() -> impl IntoView {
    let state = expect_context::<AppState>();
    let EmbedThis {
        dialog,
        opener,
        is_open,
    } = expect_context::<EmbedThis>();
    // Every section, in the order chosen, with whether it is shown.
    let order = RwSignal::new(Tab::ALL.map(|t| (t, true)).to_vec());
    let opens = RwSignal::new(Tab::Simulation);
    let locked = RwSignal::new(Vec::<&'static str>::new());
    let theme = RwSignal::new(None::<Theme>);
    let host = RwSignal::new(String::new());
    let title = RwSignal::new(FIRST_TITLE.to_string());
    let height = RwSignal::new(FIRST_HEIGHT.to_string());
    let copied = RwSignal::new(String::new());

    let shown = move || {
        order.with(|o| {
            o.iter()
                .filter(|(_, on)| *on)
                .map(|(t, _)| *t)
                .collect::<Vec<_>>()
        })
    };
    let host_result = move || {
        let text = host.get();
        (!text.trim().is_empty()).then(|| frame::host_origin(&text))
    };
    let height_result = move || {
        let text = height.get();
        text.trim()
            .parse::<u32>()
            .ok()
            .filter(|h| (frame::MIN_HEIGHT..=frame::MAX_HEIGHT).contains(h))
            .ok_or_else(|| {
                format!(
                    "frame height (px) must be a whole number in {}..={}, got '{}'",
                    frame::MIN_HEIGHT,
                    frame::MAX_HEIGHT,
                    text.chars().take(20).collect::<String>()
                )
            })
    };
    // The link and the snippet, or why there are none.
    let written = Memo::new(move |_| {
        let shown = shown();
        let Some(&first) = shown.first() else {
            return Err(NO_SECTION.to_string());
        };
        let host_origin = match host_result() {
            Some(Err(e)) => return Err(e),
            Some(Ok(o)) => Some(o),
            None => None,
        };
        let height = height_result()?;
        let every = shown == Tab::ALL;
        let frame = Frame {
            sections: (!every).then(|| shown.iter().map(|t| t.id().to_string()).collect()),
            lock: locked.get().iter().map(|k| k.to_string()).collect(),
            host_origin: host_origin.clone(),
            theme: theme.get(),
        };
        let tab = if shown.contains(&opens.get()) {
            opens.get()
        } else {
            first
        };
        let pairs = frame::embed_pairs(&frame, tab.id(), first.id(), state.share_query());
        // Commas are fine in a query: kept readable ("sections=nn,results").
        let url = format!(
            "{}?{}",
            browser::base_url(),
            browser::encode_query(&pairs).replace("%2C", ",")
        );
        let app_origin =
            host_origin.and_then(|_| web_sys::window().and_then(|w| w.location().origin().ok()));
        let html = frame::iframe_snippet(&url, &title.get(), height, app_origin.as_deref());
        Ok((url, html))
    });

    let close = move |_| {
        if let Some(d) = dialog.get_untracked() {
            d.close();
        }
    };
    let copy = move |what: &'static str, text: String| {
        browser::copy_to_clipboard(&text);
        copied.set(format!("{what} copied."));
    };
    // A move redraws the list: the focus goes back to the moved section's
    // button (the other one when it reached an end), so a keyboard user
    // keeps their place.
    let move_by = move |tab: Tab, step: isize| {
        let mut at_end = false;
        order.update(|o| {
            if let Some(i) = o.iter().position(|(t, _)| *t == tab) {
                let j = i as isize + step;
                if (0..o.len() as isize).contains(&j) {
                    o.swap(i, j as usize);
                    at_end = j == 0 || j as usize + 1 == o.len();
                }
            }
        });
        let (same, other) = if step < 0 {
            ("up", "down")
        } else {
            ("down", "up")
        };
        let id = format!("embed-{}-{}", if at_end { other } else { same }, tab.id());
        wasm_bindgen_futures::spawn_local(async move {
            browser::next_task().await;
            if let Some(b) = web_sys::window()
                .and_then(|w| w.document())
                .and_then(|d| d.get_element_by_id(&id))
                .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
            {
                let _ = b.focus();
            }
        });
    };
    let section_rows = move || {
        let len = order.with(Vec::len);
        order
            .get()
            .into_iter()
            .enumerate()
            .map(|(i, (tab, on))| {
                let id = format!("embed-section-{}", tab.id());
                view! {
                    <li>
                        <input type="checkbox" id=id.clone() prop:checked=on
                            on:change=move |ev| {
                                let on = event_target_checked(&ev);
                                order.update(|o| if let Some(row) = o.iter_mut().find(|(t, _)| *t == tab) { row.1 = on });
                            }/>
                        <label for=id>{tab.label()}</label>
                        <button type="button" id=format!("embed-up-{}", tab.id()) aria-label=format!("Move {} up", tab.label())
                            disabled={i == 0} on:click=move |_| move_by(tab, -1)>"Up"</button>
                        <button type="button" id=format!("embed-down-{}", tab.id()) aria-label=format!("Move {} down", tab.label())
                            disabled={i + 1 == len} on:click=move |_| move_by(tab, 1)>"Down"</button>
                    </li>
                }
            })
            .collect_view()
    };
    let lock_boxes = move || {
        lockable_fields()
        .into_iter()
        .map(|(key, label)| {
            view! {
                <label class="switch">
                    <input type="checkbox" prop:checked=move || locked.with(|l| l.contains(&key))
                        on:change=move |ev| {
                            let on = event_target_checked(&ev);
                            locked.update(|l| {
                                l.retain(|k| *k != key);
                                if on {
                                    l.push(key);
                                }
                            });
                        }/>
                    {label}
                </label>
            }
        })
        .collect_view()
    };
    let theme_choice = move |ev: leptos::ev::Event| {
        let v = event_target_value(&ev);
        theme.set(Theme::ALL.into_iter().find(|t| t.key() == v));
    };
    let link = move || written.get().map(|(url, _)| url).unwrap_or_default();
    let snippet = move || written.get().map(|(_, html)| html).unwrap_or_default();
    view! {
        // Closed by Escape or Close: the focus goes back to the button.
        <dialog node_ref=dialog class="help-dialog embed-dialog" aria-labelledby="embed-title"
            on:close=move |_| {
                is_open.set(false);
                copied.set(String::new());
                if let Some(b) = opener.get_untracked() { let _ = b.focus(); }
            }>
            <h2 id="embed-title">"Embed this in a course page"</h2>
            {move || is_open.get().then(|| view! {
            <p class="muted">"The link keeps this page's settings (as Copy link does) and opens the frame you choose here."</p>
            <div class="embed-grid">
                <fieldset>
                    <legend>"Sections shown, in order"</legend>
                    <ul class="embed-sections">{section_rows}</ul>
                    <div class="field">
                        <label for="embed-tab">"Opens on"</label>
                        <select id="embed-tab" on:change=move |ev| {
                            let v = event_target_value(&ev);
                            if let Some(t) = Tab::ALL.into_iter().find(|t| t.id() == v) { opens.set(t) }
                        }>
                            {move || shown().into_iter().map(|t| view! {
                                <option value=t.id() selected=move || opens.get() == t>{t.label()}</option>
                            }).collect_view()}
                        </select>
                    </div>
                </fieldset>
                <fieldset>
                    <legend>"Fields the students cannot change"</legend>
                    <div class="embed-locks">{lock_boxes}</div>
                </fieldset>
            </div>
            <div class="field">
                <label for="embed-theme">"Theme"</label>
                <select id="embed-theme" on:change=theme_choice>
                    <option value="" selected=move || theme.get().is_none()>"The browser's (light or dark)"</option>
                    <option value="projector" selected=move || theme.get() == Some(Theme::Projector)>"Projector (large, high contrast)"</option>
                    <option value="dark" selected=move || theme.get() == Some(Theme::Dark)>"Dark"</option>
                    <option value="light" selected=move || theme.get() == Some(Theme::Light)>"Light"</option>
                </select>
            </div>
            <div class="field" class:invalid=move || matches!(host_result(), Some(Err(_)))>
                <label for="embed-host">"Course page origin"</label>
                <input type="text" id="embed-host" placeholder="https://course.example.org" autocomplete="off" spellcheck="false"
                    prop:value=move || host.get() on:input=move |ev| host.set(event_target_value(&ev))
                    aria-describedby="embed-host-note"/>
                <span class=move || if host.with(|h| h.trim().is_empty()) { "hint" } else { "error" }
                    id="embed-host-note" aria-live="polite">{move || match host_result() {
                    Some(Err(e)) => e,
                    Some(Ok(_)) => String::new(),
                    None => "optional: the frame then sizes itself and reports results to that page".into(),
                }}</span>
            </div>
            <div class="field">
                <label for="embed-title-field">"Frame title"</label>
                <input type="text" id="embed-title-field" autocomplete="off" prop:value=move || title.get()
                    on:input=move |ev| title.set(event_target_value(&ev))/>
            </div>
            <div class="field" class:invalid=move || height_result().is_err()>
                <label for="embed-height">"Frame height (px)"</label>
                <input type="text" id="embed-height" inputmode="numeric" autocomplete="off" prop:value=move || height.get()
                    on:input=move |ev| height.set(event_target_value(&ev)) aria-describedby="embed-height-error"/>
                <span class="error" id="embed-height-error" aria-live="polite">{move || height_result().err()}</span>
            </div>
            // The fields' refusals stand beside them; this one has no field.
            {move || shown().is_empty().then(|| view! { <p class="error-text" role="alert">{NO_SECTION}</p> })}
            <label for="embed-link" class="embed-out">"Link"</label>
            <textarea id="embed-link" readonly rows="3" prop:value=link></textarea>
            <label for="embed-html" class="embed-out">"HTML to paste into the course page"</label>
            <textarea id="embed-html" readonly rows="7" prop:value=snippet></textarea>
            <div class="actions">
                <button disabled=move || written.get().is_err() on:click=move |_| copy("Link", link())>"Copy the link"</button>
                <button disabled=move || written.get().is_err() on:click=move |_| copy("HTML", snippet())>"Copy the HTML"</button>
                <span role="status">{move || copied.get()}</span>
                <span class="spacer"></span>
                <button on:click=close>"Close"</button>
            </div>
            })}
        </dialog>
    }
}
