//! The page's state: raw form text, the validated setup derived from it, the
//! current simulation and data set, trained models, the active tab and the
//! page-level messages. Panels read and change state only through here.

use std::collections::BTreeMap;
use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::DataSet;
use crate::engine::signal::ExcitationKind;
use crate::engine::sim::params::{FieldError, Setup};
use crate::engine::sim::preset::Preset;
use crate::engine::sim::simulate::Simulation;
use crate::engine::validation::Evaluation;
use crate::page::query;
use crate::page::session::{ModelText, Session};
use crate::page::simulation::default_texts;

use super::browser;

/// Storage key of the saved state (a session document).
pub const STORAGE_KEY: &str = "flexarm.session";
/// Storage key of the saved state's data set, kept apart from the session:
/// the session is written on every change of a field, setting or model, and
/// re-serialising and re-storing the unchanged data set (~0.5 MB of JSON for
/// the default data) each time took 10-60 ms of the main thread, a dropped
/// frame when a job's result arrived. A session stored with its data inline
/// (by an older build) still loads.
pub const DATA_KEY: &str = "flexarm.session.data";

thread_local! {
    /// The data set last written under [`DATA_KEY`] (`Some(None)`: none, the
    /// key removed). Held, so that its address is not reused by another.
    static STORED_DATA: std::cell::RefCell<Option<Option<Arc<DataSet>>>> =
        const { std::cell::RefCell::new(None) };
}

/// A data set to store and its JSON (`None` for none: the key removed).
pub type PendingData = (Option<Arc<DataSet>>, Option<String>);

/// The sections of the page, in tab order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    Simulation,
    Results,
    Nn,
    Ga,
    Validation,
    Control,
    Sweep,
}

impl Tab {
    pub const ALL: [Tab; 7] = [
        Tab::Simulation,
        Tab::Results,
        Tab::Nn,
        Tab::Ga,
        Tab::Validation,
        Tab::Control,
        Tab::Sweep,
    ];

    /// The tab's accessible name (docs/interfaces.md).
    pub fn label(self) -> &'static str {
        match self {
            Tab::Simulation => "Simulation",
            Tab::Results => "Results",
            Tab::Nn => "NN model",
            Tab::Ga => "GA model",
            Tab::Validation => "Validation",
            Tab::Control => "Control",
            Tab::Sweep => "Sweep",
        }
    }

    pub fn id(self) -> &'static str {
        match self {
            Tab::Simulation => "simulation",
            Tab::Results => "results",
            Tab::Nn => "nn",
            Tab::Ga => "ga",
            Tab::Validation => "validation",
            Tab::Control => "control",
            Tab::Sweep => "sweep",
        }
    }
}

/// A page-level message (an import refused, storage full, a job failed).
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    pub text: String,
    pub error: bool,
    /// Offer "Export session" beside it (storage full: work not kept).
    pub export: bool,
}

/// A model trained (or imported) in this session, with its validation.
#[derive(Clone, Debug)]
pub struct TrainedModel {
    pub id: u32,
    /// e.g. "MLP 4-5-1 · end_acceleration".
    pub name: String,
    /// The model file (ident::ModelFile) as JSON.
    pub file_json: String,
    pub method: crate::engine::ident::Method,
    pub output: String,
    pub history: Vec<f64>,
    /// The data set it was identified on (file name or "simulation (…)").
    pub data_set: String,
    /// Validation on `validation_data` (None when no loaded data set has
    /// its input and output columns).
    pub evaluation: Option<Arc<Evaluation>>,
    /// The data set `evaluation` was computed on: the model's own for a
    /// model trained here; the loaded one for a restored or imported model.
    pub validation_data: Option<Arc<DataSet>>,
    /// Sum-squared error of the least-squares ARX of the same structure (GA's bar).
    pub ls_sse: Option<f64>,
    /// Wall time of the training job in ms.
    pub train_ms: f64,
}

/// Progress of a background job, kept in the state so it survives tab changes.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct JobProgress {
    /// A job of the section is running or waiting.
    pub running: bool,
    /// It waits for a free worker of the pool (`ui::jobs::capacity`).
    pub waiting: bool,
    /// Its worker died (`failed` too): the section offers Retry.
    pub died: bool,
    pub done: usize,
    pub total: usize,
    /// Best SSE per epoch / generation so far.
    pub best: Vec<f64>,
    /// Population mean SSE per generation (GA only).
    pub mean: Vec<f64>,
    /// MLP: per entry of `best`, true when the epoch trained on the free-run error.
    pub free_run: Vec<bool>,
    /// MLP: the start and phase being trained ("start 2 of 4, free-run phase").
    pub stage: String,
    pub started_ms: f64,
    /// GA: the best model so far (a model file's JSON, from the job's
    /// progress) and the generation it is of; kept among the models should
    /// the worker die.
    pub best_model: Option<(usize, String)>,
    /// The last outcome ("Trained in 840 ms", "Cancelled", an error).
    pub message: String,
    pub failed: bool,
}

/// Models are identified by their id (two trainings never share one).
impl PartialEq for TrainedModel {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

/// Shared state, provided as context to every panel.
#[derive(Clone, Copy)]
pub struct AppState {
    pub texts: RwSignal<BTreeMap<String, String>>,
    pub excitation: RwSignal<ExcitationKind>,
    pub setup: Memo<Result<Setup, Vec<FieldError>>>,
    pub simulation: RwSignal<Option<Arc<Simulation>>>,
    /// A previous run kept for overlay ("reference").
    pub reference: RwSignal<Option<Arc<Simulation>>>,
    /// The data set the models use.
    pub data: RwSignal<Option<Arc<DataSet>>>,
    pub data_imported: RwSignal<bool>,
    pub models: RwSignal<Vec<Arc<TrainedModel>>>,
    pub selected_model: RwSignal<Option<u32>>,
    pub tab: RwSignal<Tab>,
    pub sim_status: RwSignal<String>,
    /// The other sections' settings by `section.name`, raw text: they outlive
    /// the section's view (tab switches), reloads and session files
    /// (see `components::fields::keep_text`).
    pub settings: RwSignal<BTreeMap<String, String>>,
    /// FD steps done and in all while a simulation runs in slices.
    pub sim_progress: RwSignal<Option<(usize, usize)>>,
    /// Bumped by every new run and by Cancel: a sliced run that sees another
    /// number stops.
    pub sim_generation: StoredValue<u64>,
    pub notice: RwSignal<Option<Notice>>,
    /// Another tab's form is the stored one now (its id): this tab's form
    /// is not written until the user chooses (`ui::store`).
    pub overtaken: RwSignal<Option<String>>,
    pub next_model_id: StoredValue<u32>,
    pub embed: RwSignal<bool>,
    pub nn_job: RwSignal<JobProgress>,
    pub ga_job: RwSignal<JobProgress>,
    /// The Sweep section's running sweep and its last result.
    pub sweep_job: RwSignal<super::sweep_pool::SweepJob>,
    pub sweep_result: RwSignal<Option<Arc<crate::engine::sweep::SweepResult>>>,
}

impl AppState {
    pub fn new() -> AppState {
        let texts = RwSignal::new(default_texts());
        let excitation = RwSignal::new(ExcitationKind::default());
        let setup = Memo::new(move |_| {
            let t = texts.get();
            Setup::from_text(|k| t.get(k).cloned(), excitation.get())
        });
        AppState {
            texts,
            excitation,
            setup,
            simulation: RwSignal::new(None),
            reference: RwSignal::new(None),
            data: RwSignal::new(None),
            data_imported: RwSignal::new(false),
            models: RwSignal::new(Vec::new()),
            selected_model: RwSignal::new(None),
            tab: RwSignal::new(Tab::Simulation),
            sim_status: RwSignal::new(String::new()),
            settings: RwSignal::new(BTreeMap::new()),
            sim_progress: RwSignal::new(None),
            sim_generation: StoredValue::new(0),
            notice: RwSignal::new(None),
            overtaken: RwSignal::new(None),
            next_model_id: StoredValue::new(1),
            embed: RwSignal::new(false),
            nn_job: RwSignal::new(JobProgress::default()),
            ga_job: RwSignal::new(JobProgress::default()),
            sweep_job: RwSignal::new(Default::default()),
            sweep_result: RwSignal::new(None),
        }
    }

    /// The raw text of a field.
    pub fn text(&self, key: &str) -> String {
        self.texts.with(|t| t.get(key).cloned().unwrap_or_default())
    }

    pub fn set_text(&self, key: &str, value: String) {
        self.texts.update(|t| {
            t.insert(key.to_string(), value);
        });
    }

    /// The message for a field, if its text (or a cross-field rule) is invalid.
    pub fn field_error(&self, key: &str) -> Option<String> {
        self.setup.with(|s| match s {
            Ok(_) => None,
            Err(errors) => errors
                .iter()
                .find(|e| e.key == key)
                .map(|e| e.message.clone()),
        })
    }

    pub fn error(&self, text: impl Into<String>) {
        self.notice.set(Some(Notice {
            text: text.into(),
            error: true,
            export: false,
        }));
    }

    pub fn info(&self, text: impl Into<String>) {
        self.notice.set(Some(Notice {
            text: text.into(),
            error: false,
            export: false,
        }));
    }

    pub fn take_model_id(&self) -> u32 {
        let id = self.next_model_id.get_value();
        self.next_model_id.set_value(id + 1);
        id
    }

    /// Resets the form to the Sheffield preset.
    pub fn reset_to_preset(&self) {
        self.load_preset(Preset::Sheffield);
    }

    /// Sets the form to `preset`: every field's default, then the preset's
    /// own values (`flexarm --preset` gives the same arm).
    pub fn load_preset(&self, preset: Preset) {
        let mut texts = default_texts();
        for (key, text) in preset.fields() {
            texts.insert(key.to_string(), text.to_string());
        }
        self.texts.set(texts);
        self.excitation.set(ExcitationKind::default());
    }

    /// Sets the form, the excitation, the tab and the kept settings from
    /// a link's `?key=value` pairs (read by `page::query`: the form's
    /// fields by `flexarm simulate`'s names, the sections' settings by
    /// their rows' link names); returns the refused values and the keys
    /// that are not parameters, for the caller to report.
    pub fn apply_query(&self, pairs: &[(String, String)]) -> Vec<String> {
        let mut refused = Vec::new();
        let mut texts = self.texts.get_untracked();
        let mut settings = self.settings.get_untracked();
        let link = query::read(pairs, &mut texts, &mut settings, &mut refused);
        if let Some(embed) = link.embed {
            self.embed.set(embed);
        }
        if let Some(kind) = link.excitation {
            self.excitation.set(kind);
        }
        if let Some(tab) = link
            .tab
            .and_then(|v| Tab::ALL.into_iter().find(|t| t.id() == v))
        {
            self.tab.set(tab);
        }
        if self.texts.with_untracked(|t| *t != texts) {
            self.texts.set(texts);
        }
        if self.settings.with_untracked(|m| *m != settings) {
            self.settings.set(settings);
        }
        refused
    }

    /// The current settings as a shareable query (only what differs from
    /// the preset and the sections' defaults).
    pub fn share_query(&self) -> Vec<(String, String)> {
        self.texts.with(|t| {
            self.settings
                .with(|m| query::write(t, self.excitation.get(), m))
        })
    }

    /// The whole state as a session document.
    pub fn snapshot(&self) -> Session {
        self.session_with(self.data.get().map(|d| (*d).clone()))
    }

    /// The state as a session document with `data` as its data set.
    pub fn session_with(&self, data: Option<DataSet>) -> Session {
        let models = self.models.with(|ms| {
            ms.iter()
                .filter_map(|m| ModelText::new(m.file_json.clone()).ok())
                .collect()
        });
        let mut session = Session::new(
            self.texts.get(),
            self.excitation.get().key(),
            data,
            self.data_imported.get(),
            models,
            self.settings.get(),
        );
        session.sweep = self.sweep_result.get().map(|r| (*r).clone());
        session
    }

    /// Writes the data set under [`DATA_KEY`] when it changed since the
    /// last write: [`Self::data_to_persist`], then [`Self::write_data`].
    pub fn persist_data(&self) -> Result<(), String> {
        self.data_to_persist()
            .map_or(Ok(()), |pending| self.write_data(pending))
    }

    /// The data set and its JSON (`None` for no data set) when it changed
    /// since the last write; `None` when there is nothing to write. Apart
    /// from [`Self::write_data`] so the page can do the two in two tasks:
    /// for a 60 s record (2 MB of JSON) serialising and `setItem` together
    /// were one task of over 50 ms at 4x CPU slowdown.
    pub fn data_to_persist(&self) -> Option<PendingData> {
        let data = self.data.get();
        let stored = STORED_DATA.with(|s| match &*s.borrow() {
            Some(Some(d)) => data.as_ref().is_some_and(|n| Arc::ptr_eq(d, n)),
            Some(None) => data.is_none(),
            None => false,
        });
        if stored {
            return None;
        }
        let text = data
            .as_ref()
            .map(|d| serde_json::to_string(&**d).unwrap_or_default());
        Some((data, text))
    }

    /// Writes what [`Self::data_to_persist`] gave under [`DATA_KEY`]. A
    /// full quota removes the stored data set (an older one must not stand
    /// for the models trained on this one) and says which part was not
    /// kept; the rest is written by `ui::store::write`.
    pub fn write_data(&self, (data, text): PendingData) -> Result<(), String> {
        let written = match &text {
            Some(text) => browser::save(DATA_KEY, text),
            None => browser::remove(DATA_KEY),
        };
        if let Err(e) = written {
            let _ = browser::remove(DATA_KEY);
            STORED_DATA.with(|s| *s.borrow_mut() = Some(None));
            let name = data.as_ref().map_or("", |d| d.display_name()).to_string();
            return Err(format!(
                "The data set '{name}' was not kept ({e}); the form, settings and models were. Export the session to keep the data set too."
            ));
        }
        STORED_DATA.with(|s| *s.borrow_mut() = Some(data));
        Ok(())
    }
}

impl Default for AppState {
    fn default() -> Self {
        Self::new()
    }
}
