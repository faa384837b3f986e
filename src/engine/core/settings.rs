//! One definition of every numeric setting: [`Setting`] (key, label, unit,
//! range, default, integer flag, help) and the one way user text becomes a
//! value ([`Setting::parse`]), with the one out-of-range wording
//!
//! ```text
//! length (m) must be a number in 0.05..=5, got 'abc'
//! segments must be a whole number in 4..=200, got '3.5'
//! ```
//!
//! (`lo..` when there is no upper bound). The tables are owned by the areas
//! they configure: `engine::sim::params::FIELDS` (arm, simulation, excitation)
//! and `engine::control::CONTROL_FIELDS`. The CLI's value parsers, the
//! page's fields, the URL query and session import all read them; the CLI
//! prefixes a message with `--key: `. A value refused in code (a config
//! built in code, a solver's guard, a cross-field or internal limit) is an
//! [`OutOfRange`], in the same wording: the out-of-range variant of every
//! engine error holds one.

use std::fmt;

/// One user-settable numeric parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// CLI option name and URL query key, e.g. "hub-inertia".
    pub key: &'static str,
    /// Label on the page, e.g. "Hub inertia".
    pub label: &'static str,
    /// SI unit, "" for dimensionless.
    pub unit: &'static str,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value (`f64::INFINITY` for none).
    pub max: f64,
    /// Whole numbers only.
    pub integer: bool,
    /// Default value.
    pub default: f64,
    /// One-line help.
    pub help: &'static str,
}

/// A table row, positionally: `row(key, label, unit, min, max, integer,
/// default, help)` (tables import it under a short name).
#[allow(clippy::too_many_arguments)] // a table row: positional keeps the tables readable
pub const fn row(
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    integer: bool,
    default: f64,
    help: &'static str,
) -> Setting {
    Setting {
        key,
        label,
        unit,
        min,
        max,
        integer,
        default,
        help,
    }
}

/// A setting's text or value is invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingError {
    /// The setting's key.
    pub key: &'static str,
    /// Lowercase message naming the parameter, unit and valid range.
    pub message: String,
}

impl fmt::Display for SettingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SettingError {}

/// The refusals of a form in one line, as the page shows them under its
/// Run button (each also stands beside its field).
pub fn refusal(errors: &[SettingError]) -> String {
    errors
        .iter()
        .map(|e| e.message.as_str())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A number as people read it in a range: plain for integers and moderate
/// magnitudes, exponent form for very large or small ones (1e12, 1e-4).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == v.trunc() && a < 1e15 && (a < 1e6 || a % 1e6 != 0.0) {
        format!("{v}")
    } else if a >= 1e6 || (a != 0.0 && a < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A value outside the range of a setting, shown in the one wording
/// (`hub inertia (kg·m²) must be a number in 0..=1.7976931348623157e308, got '-1'`).
/// From a table row by [`Setting::out_of_range`]; for a limit that is no
/// row (a solver's guard, a cross-field or internal limit) by
/// [`OutOfRange::new`], whose row names only the field, unit and range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfRange {
    /// The setting refused by; its `key` names the field ("sample-period",
    /// "ny + nu"). Its range may be narrower than the table's (a limit of
    /// this run).
    pub setting: Setting,
    /// The value refused.
    pub value: f64,
}

impl OutOfRange {
    /// `value` against `min..=max`: `field` is the name shown and the key.
    // One copy for its callers (wasm size): a row is nine stores.
    #[inline(never)]
    pub const fn new(
        field: &'static str,
        unit: &'static str,
        value: f64,
        min: f64,
        max: f64,
    ) -> Self {
        let setting = row(field, field, unit, min, max, false, min, "");
        OutOfRange { setting, value }
    }

    /// The same limit for a count: whole numbers only.
    pub const fn whole(mut self) -> Self {
        self.setting.integer = true;
        self
    }

    /// `Ok(value)` when the setting accepts it, else this refusal (`?`
    /// turns it into the area's error).
    #[inline(never)]
    pub fn check(self) -> Result<f64, OutOfRange> {
        if self.setting.accepts(self.value) {
            Ok(self.value)
        } else {
            Err(self)
        }
    }
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.setting.range_error(&num(self.value)).message)
    }
}

impl std::error::Error for OutOfRange {}

impl Setting {
    /// "length (m)" or "segments": the lowercase name with its unit.
    pub fn name(&self) -> String {
        let label = self.label.to_ascii_lowercase();
        if self.unit.is_empty() {
            label
        } else {
            format!("{label} ({})", self.unit)
        }
    }

    /// "Length (m)": the label with its unit, as the page shows it.
    pub fn label_with_unit(&self) -> String {
        if self.unit.is_empty() {
            self.label.to_string()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }

    /// "0.05..=5", or "2.." without an upper bound.
    pub fn range(&self) -> String {
        if self.max == f64::INFINITY {
            format!("{}..", num(self.min))
        } else {
            format!("{}..={}", num(self.min), num(self.max))
        }
    }

    /// The default as the form shows it ("20", "0.96").
    pub fn default_text(&self) -> String {
        if self.integer && self.default.abs() < 9e15 {
            format!("{}", self.default as i64)
        } else {
            format!("{}", self.default)
        }
    }

    /// An error of this setting with its own message.
    pub fn error(&self, message: String) -> SettingError {
        SettingError {
            key: self.key,
            message,
        }
    }

    /// `v` refused by this row: its label, unit and range.
    pub const fn out_of_range(&self, v: f64) -> OutOfRange {
        OutOfRange {
            setting: *self,
            value: v,
        }
    }

    fn range_error(&self, text: &str) -> SettingError {
        let kind = if self.integer {
            "a whole number"
        } else {
            "a number"
        };
        self.error(format!(
            "{} must be {kind} in {}, got '{}'",
            self.name(),
            self.range(),
            text
        ))
    }

    /// Whether `v` is a valid value: finite, in range, whole if integer.
    pub fn accepts(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max && (!self.integer || v == v.trunc())
    }

    /// Parses text (trimmed): a valid value, or the one wording.
    pub fn parse(&self, text: &str) -> Result<f64, SettingError> {
        let t = text.trim();
        match super::decimal::parse_f64(t) {
            Some(v) if self.accepts(v) => Ok(v),
            _ => Err(self.range_error(t)),
        }
    }

    /// Checks a value that did not come as text (a config built in code, a
    /// file's number), in the same wording.
    pub fn check(&self, v: f64) -> Result<f64, SettingError> {
        if self.accepts(v) {
            Ok(v)
        } else {
            Err(self.range_error(&num(v)))
        }
    }
}

/// The setting called `key` in `table`.
pub fn find(table: &'static [Setting], key: &str) -> Option<&'static Setting> {
    table.iter().find(|s| s.key == key)
}

/// The row `key` of `table`, for code that names a known key.
///
/// # Panics
/// If `key` is not in `table` (a typo in the engine, not user input).
pub fn field(table: &'static [Setting], key: &str) -> &'static Setting {
    find(table, key).unwrap_or_else(|| panic!("no setting '{key}'"))
}

/// The text of `key` parsed by its row of `table`, or the row's default
/// when `text(key)` is `None`; an error is pushed onto `errors`.
pub fn value(
    table: &'static [Setting],
    key: &str,
    text: &dyn Fn(&str) -> Option<String>,
    errors: &mut Vec<SettingError>,
) -> f64 {
    let s = field(table, key);
    match text(key) {
        None => s.default,
        Some(t) => s.parse(&t).unwrap_or_else(|e| {
            errors.push(e);
            s.default
        }),
    }
}

/// `errors` empty: `Ok(v)`; else every refusal.
pub fn collect<T>(v: T, errors: Vec<SettingError>) -> Result<T, Vec<SettingError>> {
    if errors.is_empty() {
        Ok(v)
    } else {
        Err(errors)
    }
}

/// The text function of a form's tests: the text of each given key.
#[cfg(test)]
pub(crate) fn given(
    pairs: &'static [(&'static str, &'static str)],
) -> impl Fn(&str) -> Option<String> {
    move |k| {
        pairs
            .iter()
            .find(|(key, _)| *key == k)
            .map(|(_, t)| t.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Setting = Setting {
        key: "epochs",
        label: "Epochs",
        unit: "",
        min: 1.0,
        max: f64::INFINITY,
        integer: true,
        default: 100.0,
        help: "",
    };

    #[test]
    fn one_wording() {
        assert_eq!(S.parse(" 7 "), Ok(7.0));
        assert_eq!(
            S.parse("2.5").unwrap_err().message,
            "epochs must be a whole number in 1.., got '2.5'"
        );
        let t = Setting {
            unit: "s",
            label: "Move time",
            integer: false,
            max: 60.0,
            min: 1e-3,
            ..S
        };
        assert_eq!(
            t.parse("61").unwrap_err().to_string(),
            "move time (s) must be a number in 0.001..=60, got '61'"
        );
        assert_eq!(
            t.check(f64::NAN).unwrap_err().to_string(),
            "move time (s) must be a number in 0.001..=60, got 'NaN'"
        );
        // A refusal in code: the same wording, from the row or field by field.
        assert_eq!(
            t.out_of_range(61.0).to_string(),
            t.check(61.0).unwrap_err().message
        );
        let mut narrower = t.out_of_range(1.5);
        narrower.setting.min = 2.0;
        assert_eq!(narrower.setting.key, "epochs");
        assert_eq!(narrower.check(), Err(narrower));
        assert_eq!(
            narrower.to_string(),
            "move time (s) must be a number in 2..=60, got '1.5'"
        );
        let width = OutOfRange::new("ny + nu", "lags", 0.0, 1.0, f64::INFINITY).whole();
        assert_eq!(
            width.to_string(),
            "ny + nu (lags) must be a whole number in 1.., got '0'"
        );
        assert_eq!(
            OutOfRange {
                value: 3.0,
                ..width
            }
            .check(),
            Ok(3.0)
        );
        assert!(
            OutOfRange {
                value: 2.5,
                ..width
            }
            .check()
            .is_err()
        );
        assert_eq!(
            OutOfRange::new("goal", "", -1.0, 0.0, f64::MAX).to_string(),
            "goal must be a number in 0..=1.7976931348623157e308, got '-1'"
        );
        assert_eq!(t.label_with_unit(), "Move time (s)");
        assert_eq!(S.default_text(), "100");
        assert_eq!(num(1e12), "1e12");
        assert_eq!(num(1e-4), "1e-4");
        assert_eq!(num(-1000.0), "-1000");
    }
}
