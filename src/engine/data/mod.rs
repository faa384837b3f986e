//! Input-output data sets: named columns sampled at a fixed period, as
//! simulated by the FD arm or imported from a measured CSV.
//!
//! Files in both directions (docs/interfaces.md §2):
//! - [`export`]: CSV out ([`DataSet::to_csv`]), exact round trip;
//! - [`header`]: CSV with a header line, `,` or `;` separated;
//! - [`table`]: headerless numeric tables (archive format), columns
//!   `column1`, `column2`, …, sample period from the user;
//! - [`syntax`]: separators, header sniffing, numbers (decimal comma with `;`);
//! - [`time`]: the sample period of a `t` column.
//!
//! # CSV with a header ([`DataSet::from_csv`])
//! - A header line naming the columns, no empty or duplicate names.
//! - A `t` column (seconds), or else a user-given sample period. `t` may
//!   start anywhere (the data set restarts it at 0), must be strictly
//!   increasing and uniformly spaced: every step within `1e-6` of the median
//!   step (relative), widened by the printed resolution of `t` (a file
//!   printing t to 6 decimals cannot be more uniform than about 1 µs), the
//!   widening capped at `0.01·Δt`. `Δt` is then `(t_last - t_first)/(N-1)`,
//!   or exactly `t_1` when every `t_k == k·t_1` (our own export).
//! - Every column holding at least one number is kept and must be numeric
//!   and finite in every row; a column with no number at all (a label or
//!   comment column) is ignored and named in `source`.
//! - At least two kept columns besides `t` (an input and an output) and
//!   at least [`MIN_ROWS`] data rows.
//! - Every row has the header's field count.
//! - Accepted: CRLF or LF line ends, a UTF-8 BOM, spaces around fields,
//!   blank lines, a trailing newline, quoted fields; `;` between fields with
//!   `,` or `.` as the decimal point.
//!
//! # Headerless tables
//! When every field of the first non-blank line is a number the file is a
//! table without header ([`table`]): whitespace, tab, `,` or `;` separated.
//!
//! # Limits
//! At most [`ImportOptions::max_bytes`] bytes and [`ImportOptions::max_rows`]
//! data rows. Every refusal is a [`CsvError`] with the 1-based line (0 for
//! whole-file problems); nothing here panics on any input.

mod export;
mod header;
pub mod prepare;
mod syntax;
pub mod table;
mod time;

pub use table::column_name;

use std::fmt;

use serde::{Deserialize, Serialize};

/// The input column and the seven outputs, in the contract's order (after `t`).
pub const SIGNALS: [&str; 8] = [
    "torque",
    "hub_angle",
    "hub_velocity",
    "hub_acceleration",
    "end_displacement",
    "end_deflection",
    "end_velocity",
    "end_acceleration",
];

/// Human labels with units, index-aligned with [`SIGNALS`].
pub const SIGNAL_LABELS: [&str; 8] = [
    "Torque (N·m)",
    "Hub angle (rad)",
    "Hub velocity (rad/s)",
    "Hub acceleration (rad/s²)",
    "End displacement (m)",
    "End deflection (m)",
    "End velocity (m/s)",
    "End acceleration (m/s²)",
];

/// SI units, index-aligned with [`SIGNALS`] (the unit in each label).
pub const SIGNAL_UNITS: [&str; 8] = ["N·m", "rad", "rad/s", "rad/s²", "m", "m", "m/s", "m/s²"];

/// The label with unit of a column ("Hub angle (rad)"), or the raw name
/// of a column that is not a simulated signal (`column1`).
pub fn signal_label(name: &str) -> String {
    SIGNALS
        .iter()
        .position(|s| *s == name)
        .map_or_else(|| name.to_string(), |i| SIGNAL_LABELS[i].to_string())
}

/// A label (taken) as it reads inside a sentence or a title ("Power spectral
/// density of torque (N·m)"): only its first letter lowered, so the unit
/// keeps its case (N·m is a newton metre; n·m would be a nano-metre).
pub fn in_sentence(mut text: String) -> String {
    if let Some(first) = text.get_mut(0..1) {
        first.make_ascii_lowercase();
    }
    text
}

/// The SI unit of a simulated signal; `None` for other columns (an
/// imported file's units are not known).
pub fn signal_unit(name: &str) -> Option<&'static str> {
    SIGNALS
        .iter()
        .position(|s| *s == name)
        .map(|i| SIGNAL_UNITS[i])
}

/// A data set: equally long named columns at `sample_period` seconds.
/// The time column `t` is not stored; it is `k * sample_period`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataSet {
    /// Column names, e.g. [`SIGNALS`].
    pub names: Vec<String>,
    /// Column values, index-aligned with `names`, all of length [`DataSet::len`].
    pub columns: Vec<Vec<f64>>,
    /// Sample period in seconds (> 0).
    pub sample_period: f64,
    /// Where the data came from and how it was read (e.g. the simulation's
    /// settings, or what an import ignored).
    pub source: String,
    /// The data set's short name, as model tables show it: the imported
    /// file's name, or "simulation (…)"; empty in files written before it
    /// existed (see [`DataSet::display_name`]).
    #[serde(default)]
    pub name: String,
    /// The preparation recipe applied to these data
    /// ([`prepare::Recipe`]'s canonical text, e.g. "detrend; decimate 2"),
    /// written in the CSV's `# prepared:` line; empty for data as measured
    /// or simulated (and in files written before it existed).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub prepared: String,
}

impl DataSet {
    /// Number of samples (rows).
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The name to show: [`DataSet::name`], or the source when it has none.
    pub fn display_name(&self) -> &str {
        if self.name.is_empty() {
            &self.source
        } else {
            &self.name
        }
    }

    /// The time of row `k` in seconds.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.sample_period
    }
}

/// Fewest data rows an import accepts (fewer cannot identify anything).
pub const MIN_ROWS: usize = 10;

/// Settings and limits of [`DataSet::from_csv`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImportOptions {
    /// Sample period in seconds, used only when the file has no `t` column
    /// (then required); a `t` column takes precedence. Default `None`.
    pub sample_period: Option<f64>,
    /// Largest accepted file size in bytes (default 20 MB = 20 000 000).
    pub max_bytes: usize,
    /// Largest accepted number of data rows (default 1 000 000).
    pub max_rows: usize,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            sample_period: None,
            max_bytes: 20_000_000,
            max_rows: 1_000_000,
        }
    }
}

/// Why a CSV file was refused.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CsvError {
    /// 1-based line of the problem; 0 for whole-file problems.
    pub line: usize,
    /// Lowercase explanation naming the column and the offending text.
    pub reason: String,
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            f.write_str(&self.reason)
        } else {
            write!(f, "line {}: {}", self.line, self.reason)
        }
    }
}

impl std::error::Error for CsvError {}

fn whole(reason: impl Into<String>) -> CsvError {
    CsvError {
        line: 0,
        reason: reason.into(),
    }
}

fn at(line: usize, reason: impl Into<String>) -> CsvError {
    CsvError {
        line,
        reason: reason.into(),
    }
}

/// Quotes offending text for a message, cut to 40 characters.
fn quoted(s: &str) -> String {
    const MAX: usize = 40;
    if s.chars().count() <= MAX {
        format!("'{s}'")
    } else {
        let cut: String = s.chars().take(MAX).collect();
        format!("'{cut}…'")
    }
}

/// A user-given sample period: positive and finite.
fn checked_period(p: f64) -> Result<f64, CsvError> {
    if p.is_finite() && p > 0.0 {
        Ok(p)
    } else {
        Err(whole(format!(
            "sample period must be a positive finite number of seconds, got {p}"
        )))
    }
}

impl DataSet {
    /// Parses a data file: CSV with a header, or a headerless numeric table
    /// (module docs for the rules). The `source` of the result says how it
    /// was read and what was ignored or shifted; callers may replace it with
    /// the file name.
    pub fn from_csv(text: &str, opts: &ImportOptions) -> Result<DataSet, CsvError> {
        if text.len() > opts.max_bytes {
            return Err(whole(format!(
                "file is {} bytes, more than the limit of {} bytes",
                text.len(),
                opts.max_bytes
            )));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let (text, prepared) = leading_comments(text)?;
        let text = text.as_ref();
        let mut data = DataSet::read_body(text, opts)?;
        data.prepared = prepared;
        Ok(data)
    }

    /// The header (or first row) and the rows, after the leading comments.
    fn read_body(text: &str, opts: &ImportOptions) -> Result<DataSet, CsvError> {
        let Some((first, line)) = syntax::first_content_line(text) else {
            return Err(whole("file is empty"));
        };
        let sep = syntax::Separator::of(line);
        if syntax::is_headerless(line, sep) {
            table::read(text, sep, first, opts)
        } else if sep == syntax::Separator::Whitespace && line.split_whitespace().nth(1).is_some() {
            Err(at(
                first,
                "the header's names are separated by spaces: use ',' or ';' between them (or drop the header line and give the sample period)",
            ))
        } else {
            header::read(text, sep, opts)
        }
    }
}

/// The comment line that records a preparation recipe (docs/interfaces.md §2.1).
pub const PREPARED_COMMENT: &str = "# prepared: ";

/// Leading `#` lines (before the header or the first row) are comments;
/// they are blanked in place, so every later line keeps its number. A
/// `# prepared: RECIPE` line gives the recipe the data were prepared with
/// (its canonical text; a recipe that does not read is refused at its line).
fn leading_comments(text: &str) -> Result<(std::borrow::Cow<'_, str>, String), CsvError> {
    let mut prepared = String::new();
    let mut end = None;
    for (number, line) in syntax::numbered_lines(text) {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        let Some(comment) = trimmed.strip_prefix('#') else {
            break;
        };
        if let Some(recipe) = comment.trim_start().strip_prefix("prepared:") {
            let recipe = prepare::Recipe::parse(recipe)
                .map_err(|e| at(number, format!("the '# prepared:' recipe: {e}")))?;
            prepared = recipe.to_string();
        }
        end = Some(line.as_ptr() as usize + line.len() - text.as_ptr() as usize);
    }
    let Some(end) = end else {
        return Ok((std::borrow::Cow::Borrowed(text), prepared));
    };
    // Each comment's text becomes nothing; its line end stays.
    let mut blanked: String = text[..end]
        .chars()
        .filter(|c| matches!(c, '\n' | '\r'))
        .collect();
    blanked.push_str(&text[end..]);
    Ok((std::borrow::Cow::Owned(blanked), prepared))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_label_in_a_sentence_keeps_its_unit_s_case() {
        assert_eq!(in_sentence(signal_label("torque")), "torque (N·m)");
        assert_eq!(in_sentence("Young's modulus".into()), "young's modulus");
        assert_eq!(in_sentence("column1".into()), "column1");
        assert_eq!(in_sentence("".into()), "");
        // A first letter outside ASCII is left as it is, not cut.
        assert_eq!(in_sentence("Ärm (m)".into()), "Ärm (m)");
    }

    #[test]
    fn every_label_carries_its_unit() {
        for (i, name) in SIGNALS.iter().enumerate() {
            let label = signal_label(name);
            assert!(
                label.ends_with(&format!(" ({})", SIGNAL_UNITS[i])),
                "{label}"
            );
            assert_eq!(signal_unit(name), Some(SIGNAL_UNITS[i]));
        }
        assert_eq!(
            (signal_label("column1"), signal_unit("column1")),
            ("column1".into(), None)
        );
    }

    #[test]
    fn error_display_and_defaults() {
        assert_eq!(
            at(7, "column 'torque' is not a number: 'abc'").to_string(),
            "line 7: column 'torque' is not a number: 'abc'"
        );
        assert_eq!(whole("file is empty").to_string(), "file is empty");
        let o = ImportOptions::default();
        assert_eq!(
            (o.sample_period, o.max_bytes, o.max_rows),
            (None, 20_000_000, 1_000_000)
        );
        assert_eq!(quoted(&"x".repeat(50)).chars().count(), 43);
    }

    #[test]
    fn the_prepared_line_round_trips_and_keeps_line_numbers() {
        let rows: String = (0..12).map(|k| format!("{k},1,{k}\n")).collect();
        let text = format!("# a note\r\n{PREPARED_COMMENT}Detrend;  decimate 2\nt,u,y\n{rows}");
        let d = DataSet::from_csv(&text, &ImportOptions::default()).unwrap();
        assert_eq!((d.prepared.as_str(), d.len()), ("detrend; decimate 2", 12));
        assert!(
            d.to_csv()
                .starts_with("# prepared: detrend; decimate 2\nt,u,y\n")
        );
        assert_eq!(
            DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap(),
            d
        );
        // A bad row is still reported at its own line.
        let bad = text.replace("5,1,5", "5,x,5");
        let e = DataSet::from_csv(&bad, &ImportOptions::default()).unwrap_err();
        assert_eq!(e.to_string(), "line 9: column 'u' is not a number: 'x'");
        let e = DataSet::from_csv("# prepared: decimate 1\nt,u,y\n", &ImportOptions::default());
        assert_eq!(
            e.unwrap_err().to_string(),
            "line 1: the '# prepared:' recipe: step 1 'decimate 1': decimation factor must be a whole number in 2..=100, got '1'"
        );
        // Without the line, nothing changes.
        let plain =
            DataSet::from_csv(&format!("t,u,y\n{rows}"), &ImportOptions::default()).unwrap();
        assert_eq!(plain.prepared, "");
        assert!(plain.to_csv().starts_with("t,u,y\n"));
    }
}
