//! Input-output data sets: named columns sampled at a fixed period, as
//! simulated by the FD arm or imported from a measured CSV.
//!
//! The CSV contract (docs/interfaces.md): header
//! `t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration`,
//! SI units, first row at t = 0.
//!
//! # CSV out ([`DataSet::to_csv`])
//! `t,<names…>` then one row per sample, `t = k·sample_period`, `,` separated,
//! `.` decimal point, `\n` line ends. Numbers are printed in the shortest
//! form that parses back to the same bits (plain `{}` notation, or `{:e}`
//! for magnitudes below 1e-5 or from 1e16 on), so export → import is exact.
//!
//! # CSV in ([`DataSet::from_csv`])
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
//!   blank lines, a trailing newline, quoted fields.
//! - Bounded: at most [`ImportOptions::max_bytes`] bytes and
//!   [`ImportOptions::max_rows`] data rows.
//!
//! Every refusal is a [`CsvError`] with the 1-based line (0 for whole-file
//! problems); nothing here panics on any input.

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
    /// Where the data came from (e.g. "FD simulation, PRBS seed 1" or a file name).
    pub source: String,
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

/// Writes `v` so that `str::parse::<f64>` gives back the same bits.
fn push_f64(out: &mut String, v: f64) {
    use fmt::Write;
    let a = v.abs();
    // Both forms are Rust's shortest round-trip digits; `{}` alone would
    // spell 1e-300 with 300 zeros.
    let _ = if v != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
        write!(out, "{v:e}")
    } else {
        write!(out, "{v}")
    };
}

/// Writes a header field, quoted (RFC 4180) when the CSV syntax needs it.
fn push_name(out: &mut String, name: &str) {
    if name.contains([',', '"', '\n', '\r']) || name.trim() != name {
        out.push('"');
        out.push_str(&name.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(name);
    }
}

/// Unit of the last printed digit of a number, e.g. "0.125" → 1e-3,
/// "1.5e-3" → 1e-4, "12" → 1. Zero when the form is unusual.
fn last_digit_unit(s: &str) -> f64 {
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (s, 0),
    };
    let decimals = match mantissa.find('.') {
        Some(i) => mantissa[i + 1..].bytes().filter(u8::is_ascii_digit).count(),
        None => 0,
    };
    let decimals = i32::try_from(decimals).unwrap_or(i32::MAX);
    let unit = 10f64.powi(exp.saturating_sub(decimals));
    if unit.is_finite() { unit } else { 0.0 }
}

/// Turns increasing byte offsets into 1-based line numbers in one pass.
struct LineCounter<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        LineCounter {
            bytes,
            pos: 0,
            line: 1,
        }
    }

    /// The line of the first non-terminator byte at or after `offset`
    /// (csv reports a record as starting on the line ends it skipped);
    /// offsets must not decrease (an earlier one gets the current line).
    fn line_at(&mut self, offset: usize) -> usize {
        let mut end = offset.min(self.bytes.len());
        while matches!(self.bytes.get(end), Some(b'\n' | b'\r')) {
            end += 1;
        }
        while self.pos < end {
            match self.bytes[self.pos] {
                b'\n' => self.line += 1,
                b'\r' if self.bytes.get(self.pos + 1) != Some(&b'\n') => self.line += 1,
                _ => {}
            }
            self.pos += 1;
        }
        self.line
    }
}

/// The first bad value of a column: (line, reason).
type Bad = Option<(usize, String)>;

impl DataSet {
    /// The data set as CSV text (module docs for the format). Columns beyond
    /// the shorter of `names`/`columns`, and rows beyond the shortest
    /// column, are not written. Non-finite values are written as `NaN`/`inf`
    /// (which the importer refuses).
    pub fn to_csv(&self) -> String {
        let cols = self.names.len().min(self.columns.len());
        let rows = self.columns[..cols].iter().map(Vec::len).min().unwrap_or(0);
        let mut out = String::with_capacity((rows + 1) * (cols + 1) * 22);
        out.push('t');
        for name in &self.names[..cols] {
            out.push(',');
            push_name(&mut out, name);
        }
        out.push('\n');
        for k in 0..rows {
            push_f64(&mut out, self.time(k));
            for c in &self.columns[..cols] {
                out.push(',');
                push_f64(&mut out, c[k]);
            }
            out.push('\n');
        }
        out
    }

    /// Parses measured or exported CSV text (module docs for the rules).
    /// The `source` of the result says what was ignored or shifted; callers
    /// may replace it with the file name.
    pub fn from_csv(text: &str, opts: &ImportOptions) -> Result<DataSet, CsvError> {
        if text.len() > opts.max_bytes {
            return Err(whole(format!(
                "file is {} bytes, more than the limit of {} bytes",
                text.len(),
                opts.max_bytes
            )));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim().is_empty() {
            return Err(whole("file is empty"));
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut record = csv::StringRecord::new();
        // csv's own line numbers skip blank lines and miscount CRLF, so lines
        // are counted here from the record's byte offset (LF, CRLF or CR).
        let mut lines = LineCounter::new(text.as_bytes());
        let mut line_of = |p: Option<&csv::Position>| {
            p.map_or(0, |p| {
                lines.line_at(usize::try_from(p.byte()).unwrap_or(usize::MAX))
            })
        };
        let csv_err = |line: usize, e: &csv::Error| at(line, format!("unreadable csv: {e}"));
        let is_blank = |r: &csv::StringRecord| r.iter().all(str::is_empty) && r.len() <= 1;

        // Header.
        let header_line = loop {
            match reader.read_record(&mut record) {
                Ok(true) if is_blank(&record) => continue,
                Ok(true) => break line_of(record.position()),
                Ok(false) => return Err(whole("file is empty")),
                Err(e) => return Err(csv_err(line_of(e.position()), &e)),
            }
        };
        let names: Vec<String> = record.iter().map(str::to_owned).collect();
        if names.iter().all(|n| n.parse::<f64>().is_ok()) {
            return Err(at(
                header_line,
                "the first line must be a header naming the columns (e.g. 't,torque,hub_angle'), found numbers",
            ));
        }
        for (j, name) in names.iter().enumerate() {
            if name.is_empty() {
                return Err(at(header_line, format!("column {} has no name", j + 1)));
            }
            if let Some(i) = names[..j].iter().position(|n| n == name) {
                return Err(at(
                    header_line,
                    format!(
                        "duplicate column name {} (columns {} and {})",
                        quoted(name),
                        i + 1,
                        j + 1
                    ),
                ));
            }
        }
        let width = names.len();
        let t_index = names.iter().position(|n| n == "t");

        // Data rows.
        let mut cells: Vec<Vec<f64>> = vec![Vec::new(); width];
        let mut has_number = vec![false; width];
        let mut first_bad: Vec<Bad> = vec![None; width];
        let mut row_lines: Vec<usize> = Vec::new();
        let mut t_unit = f64::INFINITY;
        loop {
            match reader.read_record(&mut record) {
                Ok(true) if is_blank(&record) => continue,
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => return Err(csv_err(line_of(e.position()), &e)),
            }
            let line = line_of(record.position());
            if row_lines.len() == opts.max_rows {
                return Err(whole(format!(
                    "more than {} data rows (the limit)",
                    opts.max_rows
                )));
            }
            if record.len() != width {
                let hint = if record.len() > width {
                    " (is ',' used as the decimal separator? use '.')"
                } else {
                    ""
                };
                return Err(at(
                    line,
                    format!(
                        "expected {width} fields as in the header, found {}{hint}",
                        record.len()
                    ),
                ));
            }
            row_lines.push(line);
            for (j, field) in record.iter().enumerate() {
                let (value, bad) = if field.is_empty() {
                    (f64::NAN, Some("is empty".to_owned()))
                } else {
                    match field.parse::<f64>() {
                        Ok(v) => {
                            has_number[j] = true;
                            if v.is_finite() {
                                if Some(j) == t_index {
                                    t_unit = t_unit.min(last_digit_unit(field));
                                }
                                (v, None)
                            } else {
                                (
                                    v,
                                    Some(format!("is not a finite number: {}", quoted(field))),
                                )
                            }
                        }
                        Err(_) => (
                            f64::NAN,
                            Some(format!("is not a number: {}", quoted(field))),
                        ),
                    }
                };
                cells[j].push(value);
                if let (Some(reason), None) = (bad, &first_bad[j]) {
                    first_bad[j] = Some((line, reason));
                }
            }
        }
        let rows = row_lines.len();
        if rows == 0 {
            return Err(whole("the file has a header but no data rows"));
        }

        // Columns: keep every one holding a number; refuse its first bad value.
        let kept: Vec<usize> = (0..width)
            .filter(|&j| has_number[j] || Some(j) == t_index)
            .collect();
        let worst = kept
            .iter()
            .filter_map(|&j| first_bad[j].as_ref().map(|(l, r)| (*l, j, r)))
            .min_by_key(|(l, j, _)| (*l, *j));
        if let Some((line, j, reason)) = worst {
            return Err(at(line, format!("column {} {reason}", quoted(&names[j]))));
        }
        let ignored: Vec<&str> = (0..width)
            .filter(|j| !kept.contains(j))
            .map(|j| names[j].as_str())
            .collect();
        let data_cols: Vec<usize> = kept
            .iter()
            .copied()
            .filter(|&j| Some(j) != t_index)
            .collect();
        if data_cols.len() < 2 {
            let also = if ignored.is_empty() {
                String::new()
            } else {
                format!("; columns without numbers: {}", ignored.join(", "))
            };
            return Err(at(
                header_line,
                format!(
                    "needs at least two numeric columns besides 't' (an input and an output), found {}{also}",
                    data_cols.len()
                ),
            ));
        }
        if rows < MIN_ROWS {
            return Err(whole(format!(
                "only {rows} data rows; at least {MIN_ROWS} are needed"
            )));
        }

        // Sample period.
        let mut source = String::from("CSV import");
        let sample_period = match t_index {
            Some(ti) => {
                let t = &cells[ti];
                let dt = uniform_period(t, t_unit, &row_lines)?;
                if t[0] != 0.0 {
                    source.push_str(&format!("; t started at {} s, restarted at 0", t[0]));
                }
                dt
            }
            None => match opts.sample_period {
                Some(p) if p.is_finite() && p > 0.0 => p,
                Some(p) => {
                    return Err(whole(format!(
                        "sample period must be a positive finite number of seconds, got {p}"
                    )));
                }
                None => {
                    return Err(whole("no 't' column: give the sample period in seconds"));
                }
            },
        };
        if !ignored.is_empty() {
            source.push_str(&format!(
                "; ignored columns without numbers: {}",
                ignored.join(", ")
            ));
        }

        let mut columns = Vec::with_capacity(data_cols.len());
        let mut out_names = Vec::with_capacity(data_cols.len());
        for &j in &data_cols {
            out_names.push(names[j].clone());
            columns.push(std::mem::take(&mut cells[j]));
        }
        Ok(DataSet {
            names: out_names,
            columns,
            sample_period,
            source,
        })
    }
}

/// Relative uniformity tolerance of `t` steps (module docs).
const T_REL_TOLERANCE: f64 = 1e-6;

/// The sample period of a strictly increasing, uniformly spaced time
/// column (`t.len() ≥ 2`, all finite), or the line where it is not.
/// `unit` is the finest last-digit unit printed in the column.
fn uniform_period(t: &[f64], unit: f64, lines: &[usize]) -> Result<f64, CsvError> {
    let n = t.len();
    if n < 2 {
        return Err(whole("a 't' column needs at least two rows"));
    }
    for k in 1..n {
        if t[k] <= t[k - 1] {
            return Err(at(
                lines[k],
                format!(
                    "t is not strictly increasing: {} s after {} s",
                    t[k],
                    t[k - 1]
                ),
            ));
        }
    }
    // Steps are checked against the median step, so one gap or glitch is
    // reported at its own line rather than shifting a mean onto every step.
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    // Rounding of two printed values moves a step by up to one last-digit
    // unit, and the median step by as much again; f64 differences of large
    // t lose a few ulps.
    let printed = if unit.is_finite() {
        (2.0 * unit).min(0.01 * median)
    } else {
        0.0
    };
    let tol =
        T_REL_TOLERANCE * median + printed + 4.0 * f64::EPSILON * t[0].abs().max(t[n - 1].abs());
    for k in 1..n {
        let step = t[k] - t[k - 1];
        if (step - median).abs() > tol {
            return Err(at(
                lines[k],
                format!(
                    "t is not uniformly spaced: step {step} s, expected {median} s (within {tol:.3e} s)"
                ),
            ));
        }
    }
    // A file written as t_k = k·Δt (our own export) gives Δt back bit for
    // bit; otherwise the mean step, which rounding in t affects least.
    let exact = t[0] == 0.0 && (2..n).all(|k| k as f64 * t[1] == t[k]);
    let dt = if exact {
        t[1]
    } else {
        (t[n - 1] - t[0]) / (n - 1) as f64
    };
    Ok(dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_in_round_trip_form() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-5,
            9.99e-6,
            1e16,
            123456789.125,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
        ] {
            let mut s = String::new();
            push_f64(&mut s, v);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v} as {s}"
            );
            assert!(s.len() <= 24, "{v} printed as {s}");
        }
        let mut s = String::new();
        push_f64(&mut s, 0.001);
        assert_eq!(s, "0.001");
    }

    #[test]
    fn last_digit_units() {
        assert_eq!(last_digit_unit("0.125"), 1e-3);
        assert_eq!(last_digit_unit("12"), 1.0);
        assert_eq!(last_digit_unit("-1.5e-3"), 1e-4);
        assert_eq!(last_digit_unit("2E5"), 1e5);
        assert_eq!(last_digit_unit("1e99999"), 0.0);
    }

    #[test]
    fn line_counter_handles_lf_crlf_cr() {
        let text = b"a\nb\r\nc\rd\n\ne";
        let mut c = LineCounter::new(text);
        assert_eq!(c.line_at(0), 1);
        assert_eq!(c.line_at(2), 2);
        assert_eq!(c.line_at(3), 3); // points at "\r\n": the next line
        assert_eq!(c.line_at(7), 4);
        assert_eq!(c.line_at(9), 6); // skips the blank line
        assert_eq!(c.line_at(99), 6);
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
    fn export_writes_contract_header_and_times() {
        let d = DataSet {
            names: vec!["torque".into(), "hub_angle".into()],
            columns: vec![vec![1.0, -2.0, 0.5], vec![0.0, 1e-7, 3.0]],
            sample_period: 0.25,
            source: String::new(),
        };
        assert_eq!(
            d.to_csv(),
            "t,torque,hub_angle\n0,1,0\n0.25,-2,1e-7\n0.5,0.5,3\n"
        );
        // Ragged columns write only the common rows.
        let mut r = d.clone();
        r.columns[1].pop();
        assert_eq!(r.to_csv().lines().count(), 3);
        let empty = DataSet {
            names: vec![],
            columns: vec![],
            sample_period: 1.0,
            source: String::new(),
        };
        assert_eq!(empty.to_csv(), "t\n");
    }
}
