//! Session files: everything a user would lose on closing the tab — the form's
//! raw text, the excitation, the other sections' settings, the current data
//! set and the trained models — as one versioned JSON document. The page also keeps its state in browser
//! storage in this same format.
//!
//! ```json
//! {"format": "flexarm-session", "version": 1, "fields": {"length": "0.96"},
//!  "excitation": "prbs", "data": null, "models": []}
//! ```
//!
//! Files are data only: they are parsed, size-limited and checked field by
//! field; nothing in them is executed or fetched.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::engine::core::file_header::Header;
use crate::engine::data::DataSet;

/// One trained model of a session: its model file's JSON text, kept as it
/// is (the page reads it with `ident::ModelFile::from_json` when the session
/// is restored; a model this build cannot read is left out, not fatal).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ModelText(Box<serde_json::value::RawValue>);

impl ModelText {
    /// `json` must be one JSON value (a model file's text).
    pub fn new(json: String) -> Result<ModelText, String> {
        serde_json::value::RawValue::from_string(json)
            .map(ModelText)
            .map_err(|e| format!("not a JSON value: {e}"))
    }

    pub fn text(&self) -> &str {
        self.0.get()
    }
}

impl PartialEq for ModelText {
    fn eq(&self, other: &ModelText) -> bool {
        self.text() == other.text()
    }
}

/// The `format` tag of a session file.
pub const FORMAT: &str = "flexarm-session";
/// The newest session version this build reads and writes.
pub const VERSION: u32 = 1;
/// Largest session file accepted, in bytes.
pub const MAX_BYTES: usize = 64 * 1024 * 1024;
/// Largest number of rows of the embedded data set.
pub const MAX_ROWS: usize = 2_000_000;
/// Longest raw text accepted for one form field or setting.
pub const MAX_FIELD_CHARS: usize = 64;
/// Most section settings a session may hold.
pub const MAX_SETTINGS: usize = 512;

/// A whole session.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Session {
    pub format: String,
    pub version: u32,
    /// Raw text of the form fields by CLI option name (`"length"` → `"0.96"`).
    pub fields: BTreeMap<String, String>,
    /// Excitation key: `prbs`, `random` or `bang-bang`.
    pub excitation: String,
    /// The data set the models use (simulated or imported), if any.
    pub data: Option<DataSet>,
    /// True when `data` came from an import rather than the form's simulation.
    #[serde(default)]
    pub data_imported: bool,
    /// Trained models as model files (see `ident::ModelFile`).
    #[serde(default)]
    pub models: Vec<ModelText>,
    /// The settings of the other sections (NN, GA, Control…) as raw text,
    /// by `section.name` (`"nn.epochs"` → `"100"`). Unknown keys are kept
    /// and ignored, so a newer build's settings survive an older one.
    #[serde(default)]
    pub settings: BTreeMap<String, String>,
    /// The last parameter sweep's result (the Sweep section), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<crate::engine::sweep::SweepResult>,
    /// Browser storage only: which write of the stored session this is,
    /// and by which tab (docs/interfaces.md 3.5). None in exported files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stamp: Option<Stamp>,
}

/// The stored session's revision: two tabs of one browser share one
/// stored session, and each write says which it is and who made it, so a
/// tab can tell that another tab changed it (docs/interfaces.md 3.5).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stamp {
    /// Counts the writes of the stored session, from 1.
    pub revision: u64,
    /// The tab whose form, settings and data set it holds.
    pub tab: String,
    /// Every tab that has written it (its form or only its models), oldest first.
    #[serde(default)]
    pub tabs: Vec<String>,
}

impl Stamp {
    /// The stamp of the write after `self` by `tab`, which keeps the form
    /// of `owner`.
    pub fn next(&self, tab: &str, owner: &str) -> Stamp {
        let mut tabs = self.tabs.clone();
        for t in [owner, tab] {
            if !tabs.iter().any(|x| x == t) {
                tabs.push(t.to_string());
            }
        }
        Stamp {
            revision: self.revision + 1,
            tab: owner.to_string(),
            tabs,
        }
    }
}

/// A model's identity across tabs: FNV-1a (64 bits) of its model file's
/// text. Two trainings give two files (their histories and weights
/// differ); one file imported twice is one model.
pub fn model_id(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The models a write keeps, merged by [`model_id`]: this tab's (`mine`,
/// in their order), less those it had seen stored (`seen`) that another
/// tab has since removed, then the stored ones it has not seen (another
/// tab's new models); a stored model it has seen and no longer has, it
/// removed. So a model trained in one tab is never lost by a write from
/// the other, and a removal holds.
pub fn merge_models(mine: &[String], stored: &[String], seen: &[u64]) -> Vec<String> {
    let stored_ids: Vec<u64> = stored.iter().map(|t| model_id(t)).collect();
    let mut out: Vec<String> = mine
        .iter()
        .filter(|m| {
            let id = model_id(m);
            stored_ids.contains(&id) || !seen.contains(&id)
        })
        .cloned()
        .collect();
    let mut ids: Vec<u64> = out.iter().map(|t| model_id(t)).collect();
    for (text, id) in stored.iter().zip(stored_ids) {
        if !seen.contains(&id) && !ids.contains(&id) {
            ids.push(id);
            out.push(text.clone());
        }
    }
    out
}

/// Why a session file was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum SessionError {
    TooLarge {
        bytes: usize,
        max: usize,
    },
    Json {
        line: usize,
        column: usize,
        reason: String,
    },
    WrongFormat {
        found: String,
    },
    FutureVersion {
        found: u32,
    },
    Invalid {
        what: String,
    },
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SessionError::TooLarge { bytes, max } => write!(
                f,
                "the session file is {:.1} MB; the limit is {:.0} MB",
                *bytes as f64 / 1e6,
                *max as f64 / 1e6
            ),
            SessionError::Json {
                line,
                column,
                reason,
            } => {
                write!(
                    f,
                    "line {line}, column {column}: not a valid session file: {reason}"
                )
            }
            SessionError::WrongFormat { found } => write!(
                f,
                "not a FlexArm Lab session (format is '{found}', expected '{FORMAT}')"
            ),
            SessionError::FutureVersion { found } => write!(
                f,
                "the session was saved by a newer FlexArm Lab (version {found}); this one reads version {VERSION} or older"
            ),
            SessionError::Invalid { what } => write!(f, "the session is damaged: {what}"),
        }
    }
}

impl std::error::Error for SessionError {}

impl Session {
    /// A new session at the current version.
    pub fn new(
        fields: BTreeMap<String, String>,
        excitation: &str,
        data: Option<DataSet>,
        data_imported: bool,
        models: Vec<ModelText>,
        settings: BTreeMap<String, String>,
    ) -> Session {
        Session {
            format: FORMAT.into(),
            version: VERSION,
            fields,
            excitation: excitation.into(),
            data,
            data_imported,
            models,
            settings,
            sweep: None,
            stamp: None,
        }
    }

    /// Serialises the session (compact JSON).
    pub fn to_json(&self) -> String {
        // Serialising plain data with finite floats cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses and checks a session file; `known_field` says whether a form key exists.
    pub fn from_json(
        text: &str,
        known_field: impl Fn(&str) -> bool,
    ) -> Result<Session, SessionError> {
        if text.len() > MAX_BYTES {
            return Err(SessionError::TooLarge {
                bytes: text.len(),
                max: MAX_BYTES,
            });
        }
        // Look at the header first so a future version is reported as such,
        // not as whatever its changed layout fails on.
        let json_error = |e: serde_json::Error| SessionError::Json {
            line: e.line(),
            column: e.column(),
            reason: e.to_string(),
        };
        let header: Header = serde_json::from_str(text).map_err(json_error)?;
        match header.format() {
            Some(FORMAT) => {}
            Some(other) => {
                return Err(SessionError::WrongFormat {
                    found: other.into(),
                });
            }
            None => {
                return Err(SessionError::WrongFormat {
                    found: "missing".into(),
                });
            }
        }
        let version = header.version().ok_or_else(|| SessionError::Invalid {
            what: "'version' is missing or not a whole number".into(),
        })?;
        if version > VERSION as u64 {
            return Err(SessionError::FutureVersion {
                found: version.min(u32::MAX as u64) as u32,
            });
        }
        if version == 0 {
            return Err(SessionError::Invalid {
                what: "'version' must be 1 or more".into(),
            });
        }
        let session: Session = serde_json::from_str(text).map_err(json_error)?;
        session.check(known_field)?;
        Ok(session)
    }

    fn check(&self, known_field: impl Fn(&str) -> bool) -> Result<(), SessionError> {
        let invalid = |what: String| Err(SessionError::Invalid { what });
        for (key, value) in &self.fields {
            if !known_field(key) {
                return invalid(format!("unknown field '{key}'"));
            }
            if value.chars().count() > MAX_FIELD_CHARS {
                return invalid(format!(
                    "field '{key}' is longer than {MAX_FIELD_CHARS} characters"
                ));
            }
        }
        if self.settings.len() > MAX_SETTINGS {
            return invalid(format!(
                "{} settings, more than the {MAX_SETTINGS} a session may hold",
                self.settings.len()
            ));
        }
        for (key, value) in &self.settings {
            if key.chars().count() > MAX_FIELD_CHARS || value.chars().count() > MAX_FIELD_CHARS {
                return invalid(format!(
                    "setting '{}' or its value is longer than {MAX_FIELD_CHARS} characters",
                    key.chars().take(MAX_FIELD_CHARS).collect::<String>()
                ));
            }
        }
        if self
            .excitation
            .parse::<crate::engine::signal::ExcitationKind>()
            .is_err()
        {
            let keys: Vec<&str> = crate::engine::signal::ExcitationKind::ALL
                .iter()
                .map(|k| k.key())
                .collect();
            return invalid(format!(
                "excitation '{}' is not one of {}",
                self.excitation,
                keys.join(", ")
            ));
        }
        if let Some(data) = &self.data {
            check_data(data).map_err(|what| SessionError::Invalid { what })?;
        }
        if let Some(sweep) = &self.sweep {
            sweep
                .check()
                .map_err(|what| SessionError::Invalid { what })?;
        }
        Ok(())
    }
}

/// Checks a data set's shape and values (used for sessions and stored state).
pub fn check_data(data: &DataSet) -> Result<(), String> {
    if data.names.len() != data.columns.len() {
        return Err(format!(
            "the data has {} column names but {} columns",
            data.names.len(),
            data.columns.len()
        ));
    }
    if data.columns.is_empty() {
        return Err("the data has no columns".into());
    }
    if !(data.sample_period.is_finite() && data.sample_period > 0.0) {
        return Err(format!(
            "the data's sample period must be a positive number of seconds, got {}",
            data.sample_period
        ));
    }
    let rows = data.columns[0].len();
    if rows > MAX_ROWS {
        return Err(format!("the data has {rows} rows; the limit is {MAX_ROWS}"));
    }
    for (name, column) in data.names.iter().zip(&data.columns) {
        if column.len() != rows {
            return Err(format!(
                "column '{name}' has {} rows, the first column {rows}",
                column.len()
            ));
        }
        if let Some(k) = column.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "column '{name}' row {} is not a finite number",
                k + 1
            ));
        }
    }
    let names: Vec<&String> = data.names.iter().collect();
    let names = crate::engine::core::stable_sort::sorted_by(&names, |a, b| a.cmp(b));
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("column '{}' appears twice", w[0]));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::sim::params::Setup;
    use crate::engine::sweep::{SweepPlan, SweepPoint, SweepResult, SweepText};

    fn known(k: &str) -> bool {
        matches!(k, "length" | "payload")
    }

    fn sample() -> Session {
        let mut fields = BTreeMap::new();
        fields.insert("length".to_string(), "0.8".to_string());
        let data = DataSet {
            names: vec!["torque".into(), "hub_angle".into()],
            columns: vec![vec![0.0, 1.0, -1.0], vec![0.0, 0.5, 0.25]],
            sample_period: 0.005,
            source: "test".into(),
            name: "test.csv".into(),
            prepared: String::new(),
        };
        let settings = BTreeMap::from([("nn.epochs".to_string(), "30".to_string())]);
        Session::new(fields, "random", Some(data), true, vec![], settings)
    }

    #[test]
    fn files_without_settings_still_load() {
        let mut v: serde_json::Value = serde_json::from_str(&sample().to_json()).unwrap();
        v.as_object_mut().unwrap().remove("settings");
        let s = Session::from_json(&v.to_string(), known).unwrap();
        assert!(s.settings.is_empty());
    }

    #[test]
    fn round_trip_is_exact() {
        let s = sample();
        let back = Session::from_json(&s.to_json(), known).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn refuses_future_versions_wrong_formats_and_damage() {
        let mut s = sample();
        s.version = 2;
        let e = Session::from_json(&s.to_json(), known).unwrap_err();
        assert!(matches!(e, SessionError::FutureVersion { found: 2 }), "{e}");

        let e = Session::from_json(r#"{"format":"other","version":1}"#, known).unwrap_err();
        assert!(e.to_string().contains("not a FlexArm Lab session"), "{e}");

        let e = Session::from_json("{\"format\": \"flexarm-session\",\n \"version\": 1,", known)
            .unwrap_err();
        assert!(matches!(e, SessionError::Json { line: 2, .. }), "{e}");

        let mut s = sample();
        s.fields.insert("colour".into(), "red".into());
        let e = Session::from_json(&s.to_json(), known).unwrap_err();
        assert!(e.to_string().contains("unknown field 'colour'"), "{e}");

        let mut s = sample();
        s.data.as_mut().unwrap().columns[1].pop();
        let e = Session::from_json(&s.to_json(), known).unwrap_err();
        assert!(
            e.to_string().contains("column 'hub_angle' has 2 rows"),
            "{e}"
        );

        let mut s = sample();
        s.excitation = "sine".into();
        assert!(Session::from_json(&s.to_json(), known).is_err());

        let mut s = sample();
        s.settings
            .insert("nn.seed".into(), "9".repeat(MAX_FIELD_CHARS + 1));
        let e = Session::from_json(&s.to_json(), known).unwrap_err();
        assert!(e.to_string().contains("setting 'nn.seed'"), "{e}");

        let mut s = sample();
        s.settings = (0..=MAX_SETTINGS)
            .map(|i| (format!("k{i}"), "1".into()))
            .collect();
        let e = Session::from_json(&s.to_json(), known).unwrap_err();
        assert!(e.to_string().contains("settings, more than"), "{e}");

        let text = sample().to_json().replace("0.005", "-1");
        let e = Session::from_json(&text, known).unwrap_err();
        assert!(e.to_string().contains("sample period"), "{e}");
    }

    #[test]
    fn a_session_keeps_the_sweep_and_refuses_a_damaged_one() {
        let plan = SweepPlan::new(
            &Setup::default(),
            &SweepText {
                param: "length".into(),
                from: "0.8".into(),
                to: "1".into(),
                steps: "2".into(),
                modes: String::new(),
            },
        )
        .unwrap();
        let point = SweepPoint {
            analytic_hz: vec![15.0],
            fd_hz: vec![None],
        };
        let mut session = Session::new(
            Default::default(),
            "prbs",
            None,
            false,
            vec![],
            Default::default(),
        );
        session.sweep = Some(SweepResult::from_points(&plan, vec![point.clone(), point]));
        let json = session.to_json();
        let back = Session::from_json(&json, |_| true).unwrap();
        assert_eq!(back.sweep, session.sweep);
        // Without a sweep the file has no "sweep" key (older builds read it).
        session.sweep = None;
        assert!(!session.to_json().contains("sweep"));
        let damaged = json.replace(r#""values":[0.8,1.0]"#, r#""values":[0.8]"#);
        assert_ne!(damaged, json);
        let e = Session::from_json(&damaged, |_| true).unwrap_err();
        assert!(e.to_string().contains("the sweep's rows"), "{e}");
    }

    #[test]
    fn merged_models_keep_both_tabs_and_removals() {
        let (a, b, c) = (
            "{\"a\":1}".to_string(),
            "{\"b\":2}".to_string(),
            "{\"c\":3}".to_string(),
        );
        // Tab B never saw A's model: a write from B keeps it.
        let merged = merge_models(std::slice::from_ref(&b), std::slice::from_ref(&a), &[]);
        assert_eq!(merged, vec![b.clone(), a.clone()]);
        // A removed its model after B's write, which it had seen: gone.
        let seen = [model_id(&a), model_id(&b)];
        assert_eq!(
            merge_models(std::slice::from_ref(&b), &[b.clone(), a.clone()], &seen),
            vec![b.clone()]
        );
        // B hears of it: a model it had seen stored and is no longer there.
        assert_eq!(
            merge_models(&[b.clone(), a.clone()], std::slice::from_ref(&b), &seen),
            vec![b.clone()]
        );
        // A new model of this tab, not yet stored, stays.
        assert_eq!(
            merge_models(&[b.clone(), c.clone()], std::slice::from_ref(&b), &seen),
            vec![b.clone(), c]
        );
        // One file twice is one model.
        assert_eq!(
            merge_models(std::slice::from_ref(&a), std::slice::from_ref(&a), &[]),
            vec![a]
        );
    }

    #[test]
    fn stamps_count_writes_and_name_the_tabs() {
        let first = Stamp::default().next("a", "a");
        assert_eq!((first.revision, first.tab.as_str()), (1, "a"));
        // B, overtaken, writes only its models: A's form stays, B is named.
        let second = first.next("b", "a");
        assert_eq!(second.revision, 2);
        assert_eq!(second.tab, "a");
        assert_eq!(second.tabs, vec!["a".to_string(), "b".to_string()]);
        let mut s = sample();
        s.stamp = Some(second.clone());
        let back = Session::from_json(&s.to_json(), known).unwrap();
        assert_eq!(back.stamp, Some(second));
    }

    #[test]
    fn refuses_oversized_files_before_parsing() {
        let big = " ".repeat(MAX_BYTES + 1);
        assert!(matches!(
            Session::from_json(&big, known),
            Err(SessionError::TooLarge { .. })
        ));
    }
}
