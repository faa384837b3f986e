//! "Embed this" (a session tool): the dialog in which an instructor writes
//! the link and the `<iframe>` of a course page's frame (docs/interfaces.md
//! 4.4) without typing a key: the sections shown and their order, the one
//! it opens on, the Simulation fields locked, the theme and the course
//! page's origin; the link holds the page's settings as "Copy link" writes
//! them. What the link says is built by `page::frame` (`embed_pairs`,
//! `iframe_snippet`), which reads back exactly what it wrote.
//!
//! The form is static markup (embed_form.html) put in the dialog when it
//! opens, its lists (sections, lockable fields) written from the choices
//! kept in a [`Draft`], and one handler per kind of event on the form reads
//! the control that changed. Drawn as a Leptos view it cost about 25 KB of
//! wasm (each element and attribute is code there); as markup it is text.

use leptos::html;
use leptos::prelude::*;
use wasm_bindgen::{JsCast, JsValue};

use crate::engine::sim::params;
use crate::page::frame::{self, Frame, Theme, html_escaped};
use crate::page::simulation;

use super::browser;
use super::state::{AppState, Tab};

/// The dialog's form; the elements its code fills and reads go by id.
const FORM: &str = include_str!("embed_form.html");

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
    /// Holds the form while the dialog is open, nothing while it is closed:
    /// a closed dialog adds no "Length" or "Results" for a search by label.
    form: NodeRef<html::Div>,
    draft: StoredValue<Draft>,
}

impl EmbedThis {
    /// Made once by the page's shell, as a context for both halves.
    pub fn new() -> Self {
        EmbedThis {
            dialog: NodeRef::new(),
            opener: NodeRef::new(),
            form: NodeRef::new(),
            draft: StoredValue::new(Draft::new()),
        }
    }

    /// Puts the form, filled from the draft, in the dialog and opens it.
    fn open(self, state: AppState) {
        let (Some(dialog), Some(form)) = (self.dialog.get_untracked(), self.form.get_untracked())
        else {
            return;
        };
        form.set_inner_html(FORM);
        self.draft.with_value(|d| {
            set_html("embed-sections", &section_rows(&d.order));
            set_html("embed-locks", &lock_boxes(&d.locked));
            set_prop("embed-theme", "value", d.theme.map_or("", Theme::key));
            set_prop("embed-host", "value", d.host.as_str());
            set_prop("embed-title-field", "value", d.title.as_str());
            set_prop("embed-height", "value", d.height.as_str());
        });
        self.redraw(state, true);
        let _ = dialog.show_modal();
    }

    /// Writes what follows from the draft: the "Opens on" list (when
    /// `sections` changed), the refusals beside their fields, the link,
    /// the snippet and whether they can be copied.
    fn redraw(self, state: AppState, sections: bool) {
        let settings = untrack(|| state.share_query());
        self.draft.with_value(|d| {
            if sections {
                let shown = d.shown();
                set_html("embed-tab", &opening_options(&shown, d.opening(&shown)));
                set_text(
                    "embed-no-section",
                    if shown.is_empty() { NO_SECTION } else { "" },
                );
            }
            let host = d.host_origin();
            set_class("embed-host-field", "invalid", matches!(host, Some(Err(_))));
            let (class, note) = match host {
                None => (
                    "hint",
                    "optional: the frame then sizes itself and reports results to that page"
                        .to_string(),
                ),
                Some(Ok(_)) => ("error", String::new()),
                Some(Err(e)) => ("error", e),
            };
            if let Some(el) = by_id("embed-host-note") {
                el.set_class_name(class);
                el.set_text_content(Some(&note));
            }
            let height = d.height_px().err();
            set_class("embed-height-field", "invalid", height.is_some());
            set_text("embed-height-error", height.as_deref().unwrap_or(""));
            let written = d.write(settings);
            let (link, snippet) = written
                .as_ref()
                .map_or(("", ""), |(l, h)| (l.as_str(), h.as_str()));
            set_prop("embed-link", "value", link);
            set_prop("embed-html", "value", snippet);
            for id in ["embed-copy-link", "embed-copy-html"] {
                set_prop(id, "disabled", written.is_err());
            }
        });
    }
}

/// The "Embed this" session tool.
#[component]
pub fn EmbedButton() -> impl IntoView {
    let this = expect_context::<EmbedThis>();
    let state = expect_context::<AppState>();
    view! { <button node_ref=this.opener on:click=move |_| this.open(state)>"Embed this"</button> }
}

/// What the instructor has chosen so far, kept between openings of the
/// dialog: the form is filled from it when the dialog opens, and each
/// change of a control is written to it before the outputs are redrawn.
struct Draft {
    /// Every section, in the order chosen, with whether it is shown.
    order: Vec<(Tab, bool)>,
    /// The section chosen to open on (the first shown when it is hidden).
    opens: Tab,
    /// The keys of the fields ticked to lock, in the order ticked.
    locked: Vec<&'static str>,
    theme: Option<Theme>,
    /// The three text fields as typed.
    host: String,
    title: String,
    height: String,
}

impl Draft {
    fn new() -> Self {
        Draft {
            order: Tab::ALL.map(|t| (t, true)).to_vec(),
            opens: Tab::Simulation,
            locked: Vec::new(),
            theme: None,
            host: String::new(),
            title: FIRST_TITLE.into(),
            height: FIRST_HEIGHT.into(),
        }
    }

    /// The sections shown, in order.
    fn shown(&self) -> Vec<Tab> {
        self.order
            .iter()
            .filter(|(_, on)| *on)
            .map(|(t, _)| *t)
            .collect()
    }

    /// The section the link opens on: the one chosen if shown, else the first shown.
    fn opening(&self, shown: &[Tab]) -> Option<Tab> {
        shown
            .contains(&self.opens)
            .then_some(self.opens)
            .or_else(|| shown.first().copied())
    }

    /// The course page's origin (`None`: none typed), or why it is refused.
    fn host_origin(&self) -> Option<Result<String, String>> {
        (!self.host.trim().is_empty()).then(|| frame::host_origin(&self.host))
    }

    /// The frame's starting height, or why it is refused.
    fn height_px(&self) -> Result<u32, String> {
        self.height
            .trim()
            .parse::<u32>()
            .ok()
            .filter(|h| (frame::MIN_HEIGHT..=frame::MAX_HEIGHT).contains(h))
            .ok_or_else(|| {
                format!(
                    "frame height (px) must be a whole number in {}..={}, got '{}'",
                    frame::MIN_HEIGHT,
                    frame::MAX_HEIGHT,
                    self.height.chars().take(20).collect::<String>()
                )
            })
    }

    /// The link and the `<iframe>` snippet, with the page's `settings` (as
    /// "Copy link" writes them), or why there are none.
    fn write(&self, settings: Vec<(String, String)>) -> Result<(String, String), String> {
        let shown = self.shown();
        let (Some(&first), Some(tab)) = (shown.first(), self.opening(&shown)) else {
            return Err(NO_SECTION.to_string());
        };
        let host_origin = self.host_origin().transpose()?;
        let height = self.height_px()?;
        let frame = Frame {
            sections: (shown != Tab::ALL).then(|| shown.iter().map(|t| t.id().into()).collect()),
            lock: self.locked.iter().map(|k| k.to_string()).collect(),
            host_origin: host_origin.clone(),
            theme: self.theme,
        };
        let pairs = frame::embed_pairs(&frame, tab.id(), first.id(), settings);
        // Commas are fine in a query: kept readable ("sections=nn,results").
        let url = format!(
            "{}?{}",
            browser::base_url(),
            browser::encode_query(&pairs).replace("%2C", ",")
        );
        // The resize script checks the messages come from this app.
        let app_origin =
            host_origin.and_then(|_| web_sys::window().and_then(|w| w.location().origin().ok()));
        let html = frame::iframe_snippet(&url, &self.title, height, app_origin.as_deref());
        Ok((url, html))
    }

    /// Moves `tab` one place up (`step` -1) or down (+1); returns whether it
    /// reached the first or last place.
    fn shift(&mut self, tab: Tab, step: isize) -> bool {
        let len = self.order.len() as isize;
        let Some(i) = self.order.iter().position(|(t, _)| *t == tab) else {
            return false;
        };
        let j = i as isize + step;
        if !(0..len).contains(&j) {
            return true;
        }
        self.order.swap(i, j as usize);
        j == 0 || j == len - 1
    }
}

/// The dialog "Embed this" opens.
#[component]
pub fn EmbedDialog() -> impl IntoView {
    let state = expect_context::<AppState>();
    let this = expect_context::<EmbedThis>();
    let draft = this.draft;
    // A box ticked or a list chosen.
    let on_change = move |ev: leptos::ev::Event| {
        let Some((id, el)) = target(&ev) else { return };
        let checked = || get_prop(&el, "checked").as_bool() == Some(true);
        let value = || value_of(&el);
        let mut sections = false;
        draft.update_value(|d| {
            if let Some(tab) = id.strip_prefix("embed-section-").and_then(tab_by_id) {
                if let Some(row) = d.order.iter_mut().find(|(t, _)| *t == tab) {
                    row.1 = checked();
                }
                sections = true;
            } else if let Some(key) = id.strip_prefix("embed-lock-") {
                let field = lockable_fields().into_iter().find(|(k, _)| *k == key);
                if let Some((key, _)) = field {
                    d.locked.retain(|k| *k != key);
                    if checked() {
                        d.locked.push(key);
                    }
                }
            } else if id == "embed-tab" {
                if let Some(tab) = tab_by_id(&value()) {
                    d.opens = tab;
                }
            } else if id == "embed-theme" {
                let v = value();
                d.theme = Theme::ALL.into_iter().find(|t| t.key() == v);
            }
        });
        this.redraw(state, sections);
    };
    // A text field typed in.
    let on_input = move |ev: leptos::ev::Event| {
        let Some((id, el)) = target(&ev) else { return };
        let value = value_of(&el);
        draft.update_value(|d| match id.as_str() {
            "embed-host" => d.host = value,
            "embed-title-field" => d.title = value,
            "embed-height" => d.height = value,
            _ => {}
        });
        this.redraw(state, false);
    };
    // A button pressed: a section moved, a copy, Close.
    let on_click = move |ev: leptos::ev::MouseEvent| {
        let Some((id, _)) = target(&ev) else { return };
        let moved = [("embed-up-", -1), ("embed-down-", 1)]
            .into_iter()
            .find_map(|(prefix, step)| {
                id.strip_prefix(prefix)
                    .and_then(tab_by_id)
                    .map(|tab| (tab, step))
            });
        if let Some((tab, step)) = moved {
            move_section(this, state, tab, step);
        } else if id == "embed-copy-link" || id == "embed-copy-html" {
            let what = if id == "embed-copy-link" {
                "embed-link"
            } else {
                "embed-html"
            };
            let text = by_id(what).map(|el| value_of(&el)).unwrap_or_default();
            browser::copy_to_clipboard(&text);
            set_text(
                "embed-copied",
                if what == "embed-link" {
                    "Link copied."
                } else {
                    "HTML copied."
                },
            );
        } else if id == "embed-close"
            && let Some(d) = this.dialog.get_untracked()
        {
            d.close();
        }
    };
    view! {
        // Closed by Escape or Close: the form leaves, the focus goes back to the button.
        <dialog node_ref=this.dialog class="help-dialog embed-dialog" aria-labelledby="embed-title"
            on:close=move |_| {
                if let Some(form) = this.form.get_untracked() { form.set_inner_html(""); }
                if let Some(b) = this.opener.get_untracked() { let _ = b.focus(); }
            }>
            <h2 id="embed-title">"Embed this in a course page"</h2>
            <div node_ref=this.form on:change=on_change on:input=on_input on:click=on_click></div>
        </dialog>
    }
}

/// Moves a section one place and writes the list again; the focus goes
/// back to the moved section's button (the other one when it reached an
/// end), so a keyboard user keeps their place.
fn move_section(this: EmbedThis, state: AppState, tab: Tab, step: isize) {
    let mut at_end = false;
    this.draft.update_value(|d| at_end = d.shift(tab, step));
    this.draft
        .with_value(|d| set_html("embed-sections", &section_rows(&d.order)));
    this.redraw(state, true);
    let (same, other) = if step < 0 {
        ("up", "down")
    } else {
        ("down", "up")
    };
    let id = format!("embed-{}-{}", if at_end { other } else { same }, tab.id());
    if let Some(b) = by_id(&id).and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok()) {
        let _ = b.focus();
    }
}

/// The sections' rows: a box (shown or not), the name, Up and Down.
fn section_rows(order: &[(Tab, bool)]) -> String {
    let last = order.len().saturating_sub(1);
    let flag = |on: bool, attribute: &'static str| if on { attribute } else { "" };
    order
        .iter()
        .enumerate()
        .map(|(i, &(tab, on))| {
            let (id, label) = (tab.id(), html_escaped(tab.label()));
            format!(
                "<li><input type=\"checkbox\" id=\"embed-section-{id}\"{}><label for=\"embed-section-{id}\">{label}</label>\
                 <button type=\"button\" id=\"embed-up-{id}\" aria-label=\"Move {label} up\"{}>Up</button>\
                 <button type=\"button\" id=\"embed-down-{id}\" aria-label=\"Move {label} down\"{}>Down</button></li>",
                flag(on, " checked"),
                flag(i == 0, " disabled"),
                flag(i == last, " disabled"),
            )
        })
        .collect()
}

/// The lockable fields' boxes, ticked where `locked`.
fn lock_boxes(locked: &[&str]) -> String {
    lockable_fields()
        .into_iter()
        .map(|(key, label)| {
            let ticked = if locked.contains(&key) { " checked" } else { "" };
            format!(
                "<label class=\"switch\"><input type=\"checkbox\" id=\"embed-lock-{key}\"{ticked}>{}</label>",
                html_escaped(label)
            )
        })
        .collect()
}

/// The "Opens on" list: the sections shown, `opening` chosen.
fn opening_options(shown: &[Tab], opening: Option<Tab>) -> String {
    shown
        .iter()
        .map(|&t| {
            let chosen = if Some(t) == opening { " selected" } else { "" };
            format!(
                "<option value=\"{}\"{chosen}>{}</option>",
                t.id(),
                html_escaped(t.label())
            )
        })
        .collect()
}

fn tab_by_id(id: &str) -> Option<Tab> {
    Tab::ALL.into_iter().find(|t| t.id() == id)
}

/// The event's target element and its id.
fn target(ev: &web_sys::Event) -> Option<(String, web_sys::Element)> {
    let el = ev.target()?.dyn_into::<web_sys::Element>().ok()?;
    Some((el.id(), el))
}

fn by_id(id: &str) -> Option<web_sys::Element> {
    web_sys::window()?.document()?.get_element_by_id(id)
}

fn set_html(id: &str, html: &str) {
    if let Some(el) = by_id(id) {
        el.set_inner_html(html);
    }
}

fn set_text(id: &str, text: &str) {
    if let Some(el) = by_id(id) {
        el.set_text_content(Some(text));
    }
}

fn set_class(id: &str, class: &str, on: bool) {
    if let Some(el) = by_id(id) {
        let _ = el.class_list().toggle_with_force(class, on);
    }
}

/// A property of an element (`undefined` when it has none).
fn get_prop(el: &web_sys::Element, name: &str) -> JsValue {
    js_sys::Reflect::get(el, &name.into()).unwrap_or(JsValue::UNDEFINED)
}

/// The `value` of an input, a list or a text area: the text as it stands
/// (every one of them has a string value; the draft keeps it as typed).
fn value_of(el: &web_sys::Element) -> String {
    get_prop(el, "value").as_string().unwrap_or_default()
}

/// Sets a property of an element (an input's or a list's `value`, a
/// button's `disabled`), whatever its kind.
fn set_prop(id: &str, name: &str, value: impl Into<JsValue>) {
    if let Some(el) = by_id(id) {
        let _ = js_sys::Reflect::set(&el, &name.into(), &value.into());
    }
}
