//! Form fields bound to the state's raw text, validated as they are edited:
//! the message stands beside the field and names its unit and range. A
//! section's field is bound to its row of `page`'s tables ([`kept_number`],
//! [`kept_choice`], [`kept_text`], [`kept_pair`]): the row gives its key
//! and its first value, so the view writes neither.

use leptos::prelude::*;

use serde::Serialize;

use crate::engine::core::choice::Choice;
use crate::engine::core::decimal::parse_f64;
use crate::engine::core::settings::Setting;
use crate::engine::signal::ExcitationKind;
use crate::engine::sim::params;
use crate::page::kept::Kept;
use crate::ui::state::AppState;

/// The visible label of a parameter, with its unit (e.g. "Length (m)").
pub fn label_with_unit(key: &str) -> String {
    let Some(spec) = params::field(key) else {
        return key.to_string();
    };
    // "Pulse width" would also match a search for the "Width" field: the
    // bang-bang pulse gets a label of its own.
    if key == "pulse-width" {
        "Bang-bang pulse (s)".to_string()
    } else {
        spec.label_with_unit()
    }
}

/// The pulse-width field's label for an excitation: what the value means
/// for it (see the field's help).
fn pulse_label(kind: ExcitationKind) -> &'static str {
    match kind {
        ExcitationKind::Prbs => "PRBS clock period (s)",
        ExcitationKind::Random => "Random hold time (s)",
        ExcitationKind::BangBang => "Bang-bang pulse (s)",
        // Hidden for the designed inputs, which have no pulse.
        _ => "Pulse width (s)",
    }
}

/// A text field for one parameter of [`params::FIELDS`]; `slider` =
/// `(min, max, step)` adds a range input beside it over that span (the
/// Simulation section's live mode drags it).
#[component]
pub fn ParamField(
    key: &'static str,
    #[prop(optional)] slider: Option<(f64, f64, f64)>,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    let id = format!("field-{key}");
    let err_id = format!("error-{key}");
    // The help and the valid range (unit in the label), as a tooltip.
    let help = params::field(key)
        .map(|s| {
            let valid = format!("{}; valid {} {}", s.help, s.range(), s.unit);
            valid.trim_end().to_string()
        })
        .unwrap_or_default();
    let error = move || state.field_error(key);
    // Locked by the link (`lock=`): read-only, and held by `embed`.
    let locked = use_context::<crate::ui::embed::FrameView>().is_some_and(|f| f.is_locked(key));
    let described = if locked {
        format!("{err_id} lock-{key}")
    } else {
        err_id.clone()
    };
    view! {
        <div class="field" class:with-slider=slider.is_some() class:invalid=move || error().is_some()>
            <label for=id.clone() title=help>{move || if key == "pulse-width" {
                pulse_label(state.excitation.get()).to_string()
            } else {
                label_with_unit(key)
            }}</label>
            {slider.map(|(min, max, step)| view! {
                <input type="range" id=format!("slider-{key}") min=min max=max step=step tabindex="-1" aria-hidden="true" disabled=locked
                    prop:value=move || state.text(key)
                    on:input=move |ev| state.set_text(key, event_target_value(&ev))/>
            })}
            <input type="text" id=id inputmode="decimal" autocomplete="off" spellcheck="false"
                readonly=locked
                prop:value=move || state.text(key)
                on:input=move |ev| state.set_text(key, event_target_value(&ev))
                aria-invalid=move || error().is_some().to_string()
                aria-describedby=described/>
            {locked.then(|| view! { <span class="locked-note" id=format!("lock-{key}")>"Set by your instructor"</span> })}
            <span class="error" id=err_id aria-live="polite">{error}</span>
        </div>
    }
}

/// A local numeric setting (not part of the arm's form) with its own check.
#[derive(Clone, Copy)]
pub struct NumberSetting {
    pub text: RwSignal<String>,
    pub label: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub max: f64,
    pub integer: bool,
    /// An empty text is valid and means "not set" (the caller's default).
    pub optional: bool,
}

/// Binds `text` to the app's section settings under `key`: it takes the kept
/// value now (when the section is shown again, after a reload or a session
/// import) and keeps each edit. Two effects keep the pair equal; each writes
/// only a changed value, so they do not chase each other.
// Not generic, so that its effects are compiled once, not once per caller's
// key type (page wasm size).
fn keep_text_at(state: AppState, key: String, text: RwSignal<String>) {
    if let Some(v) = state.settings.with_untracked(|m| m.get(&key).cloned()) {
        text.set(v);
    }
    let k = key.clone();
    Effect::new(move |_| {
        let v = text.get();
        if state.settings.with_untracked(|m| m.get(&k) != Some(&v)) {
            state.settings.update(|m| {
                m.insert(k.clone(), v);
            });
        }
    });
    Effect::new(move |_| {
        if let Some(v) = state.settings.with(|m| m.get(&key).cloned())
            && text.with_untracked(|t| *t != v)
        {
            text.set(v);
        }
    });
}

/// A value a choice keeps as its JSON text (what `serde_json` writes for it:
/// `"lm"`, `true`, `3`), read back without a JSON deserializer per type:
/// each one cost about 1.5 KB of the page's wasm, for ~20 selects.
pub trait KeptValue: Serialize + PartialEq + Send + Sync + Sized + 'static {
    /// The value `json` is the JSON text of, if any.
    fn from_kept(json: &str) -> Option<Self>;
}

/// The JSON text of a kept value.
fn json_of<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_default()
}

/// The string a JSON string literal holds.
fn unquote(json: &str) -> Option<String> {
    serde_json::from_str::<String>(json).ok()
}

impl KeptValue for String {
    fn from_kept(json: &str) -> Option<String> {
        unquote(json)
    }
}

macro_rules! kept_by_parse {
    ($($t:ty),*) => {$(
        impl KeptValue for $t {
            fn from_kept(json: &str) -> Option<$t> {
                json.parse().ok()
            }
        }
    )*};
}
kept_by_parse!(bool, usize);

impl KeptValue for f64 {
    fn from_kept(json: &str) -> Option<f64> {
        parse_f64(json)
    }
}

/// Every choice enum is kept by its key (its JSON text).
impl<T: Choice> KeptValue for T {
    fn from_kept(json: &str) -> Option<T> {
        unquote(json)?.parse().ok()
    }
}

/// A choice bound to its row: at first the row's first value, then the
/// kept one (its JSON text: `"lm"`, `true`, `3`); a kept value this build
/// cannot read leaves the choice as it is.
///
/// # Panics
/// When the row's first value is not a `T` (a table that does not fit its
/// field; `page`'s tests read every first value as its kind's JSON).
pub fn kept_choice<T: KeptValue>(state: AppState, row: &'static Kept) -> RwSignal<T> {
    let first = T::from_kept(&row.first_text()).expect("a row's first value is its field's");
    let choice = RwSignal::new(first);
    let text = RwSignal::new(choice.with_untracked(json_of));
    keep_text_at(state, row.kept_key(), text);
    if let Some(v) = T::from_kept(&text.get_untracked()) {
        choice.set(v);
    }
    link_text(
        text,
        Box::new(move || choice.with(json_of)),
        Box::new(move |t| {
            if let Some(v) = T::from_kept(t)
                && choice.with_untracked(|c| *c != v)
            {
                choice.set(v);
            }
        }),
    );
    choice
}

/// A raw text bound to its row (the sweep's range, the 3D view's times):
/// at first the row's first text, then the kept one.
pub fn kept_text(state: AppState, row: &'static Kept) -> RwSignal<String> {
    let text = RwSignal::new(row.first_text());
    keep_text_at(state, row.kept_key(), text);
    text
}

/// A number field bound to its row: the row's setting (optional when the
/// row is), at first its default, then the kept text.
pub fn kept_number(state: AppState, row: &'static Kept) -> NumberSetting {
    kept_number_from(state, row, None)
}

/// [`kept_number`] showing `first` before anything is kept (the NN lags:
/// those recommended for the section's output).
///
/// # Panics
/// When the row is no number's (a table that does not fit its field).
pub fn kept_number_from(
    state: AppState,
    row: &'static Kept,
    first: Option<String>,
) -> NumberSetting {
    let spec = row.setting().expect("a number's row");
    let setting = if row.optional() {
        NumberSetting::optional(spec)
    } else {
        NumberSetting::of(spec)
    };
    if let Some(t) = first {
        setting.text.set(t);
    }
    keep_text_at(state, row.kept_key(), setting.text);
    setting
}

/// The two fields of a pair's row (the GA's bounds), each kept under its
/// own key.
///
/// # Panics
/// When the row is no pair's.
pub fn kept_pair(state: AppState, row: &'static Kept) -> [NumberSetting; 2] {
    let (crate::page::kept::Kind::Pair((rows, _)), Some(second)) = (row.kind, row.second_key())
    else {
        panic!("a pair's row")
    };
    let [lo, hi] = [NumberSetting::of(&rows[0]), NumberSetting::of(&rows[1])];
    keep_text_at(state, row.kept_key(), lo.text);
    keep_text_at(state, second, hi.text);
    [lo, hi]
}

/// Keeps `text` equal to `read()` and hands every new `text` to `write`;
/// not generic, so its effects are compiled once for every choice type.
fn link_text(
    text: RwSignal<String>,
    read: Box<dyn Fn() -> String + Send + Sync>,
    write: Box<dyn Fn(&str) + Send + Sync>,
) {
    Effect::new(move |_| {
        let t = read();
        if text.with_untracked(|old| *old != t) {
            text.set(t);
        }
    });
    Effect::new(move |_| text.with(|t| write(t)));
}

impl NumberSetting {
    pub fn new(
        label: &'static str,
        unit: &'static str,
        value: f64,
        min: f64,
        max: f64,
        integer: bool,
    ) -> Self {
        NumberSetting {
            text: RwSignal::new(format!("{value}")),
            label,
            unit,
            min,
            max,
            integer,
            optional: false,
        }
    }

    pub fn full_label(&self) -> String {
        if self.unit.is_empty() {
            self.label.to_string()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }

    /// The message to show beside the field, if its text is not valid.
    pub fn error(&self) -> Option<String> {
        if self.optional && self.text.with(|t| t.trim().is_empty()) {
            return None;
        }
        self.value().err()
    }

    /// A setting of an engine table ([`Setting`]), at its default.
    pub fn of(spec: &Setting) -> Self {
        Self::new(
            spec.label,
            spec.unit,
            spec.default,
            spec.min,
            spec.max,
            spec.integer,
        )
    }

    /// An optional setting of an engine table: empty at first, and empty
    /// means the caller's default.
    pub fn optional(spec: &Setting) -> Self {
        let s = Self {
            optional: true,
            ..Self::of(spec)
        };
        s.text.set(String::new());
        s
    }

    /// This setting as an engine [`Setting`]: its text is parsed by the
    /// same code, with the same wording, as every CLI option.
    pub fn spec(&self) -> Setting {
        Setting {
            key: "",
            label: self.label,
            unit: self.unit,
            min: self.min,
            max: self.max,
            integer: self.integer,
            default: f64::NAN,
            help: "",
        }
    }

    /// The value, or a message naming the setting, its unit and range.
    pub fn value(&self) -> Result<f64, String> {
        self.text
            .with(|t| self.spec().parse(t))
            .map_err(|e| e.message)
    }
}

/// A labelled number field for a [`NumberSetting`]; `slider` adds a range
/// input over the setting's range, or over `span` when given (a range of
/// validity too wide to drag through, e.g. 2..=100000 individuals).
#[component]
pub fn SettingField(
    setting: NumberSetting,
    #[prop(default = false)] slider: bool,
    #[prop(optional)] span: Option<(f64, f64)>,
    #[prop(optional)] id: &'static str,
) -> impl IntoView {
    let (lo, hi) = span.unwrap_or((setting.min, setting.max));
    let id = if id.is_empty() {
        format!(
            "setting-{}",
            setting.label.to_ascii_lowercase().replace(' ', "-")
        )
    } else {
        id.to_string()
    };
    let err_id = format!("{id}-error");
    let error = move || setting.error();
    let step = if setting.integer {
        "1".to_string()
    } else {
        "any".to_string()
    };
    view! {
        <div class=if slider { "slider-field" } else { "field" } class:invalid=move || error().is_some()>
            <label for=id.clone()>{setting.full_label()}</label>
            {slider.then(|| view! {
                <input type="range" min=lo max=hi step=step.clone() tabindex="-1" aria-hidden="true"
                    prop:value=move || setting.text.get()
                    on:input=move |ev| setting.text.set(event_target_value(&ev))/>
            })}
            <input type="text" id=id inputmode="decimal" autocomplete="off"
                prop:value=move || setting.text.get()
                on:input=move |ev| setting.text.set(event_target_value(&ev))
                aria-invalid=move || error().is_some().to_string()
                aria-describedby=err_id.clone()/>
            <span class="error" id=err_id aria-live="polite">{error}</span>
        </div>
    }
}

/// A [`SettingField`] without slider: a plain call, so that each of the
/// page's ~25 plain fields costs a call, not a component's props builder
/// in its section's view (page wasm size).
pub fn field_of(setting: NumberSetting, id: &'static str) -> AnyView {
    view! { <SettingField setting=setting id=id/> }.into_any()
}
