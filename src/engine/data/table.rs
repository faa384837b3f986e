//! Headerless numeric tables (archive format, docs/interfaces.md §2.3): the
//! DaISy archive's `.dat` files, MATLAB `save -ascii`, a spreadsheet's
//! numbers without their header row.
//!
//! - The first non-blank line is all numbers; its separator (see
//!   [`Separator`]) and field count hold for every line.
//! - Columns are named `column1`, `column2`, … in file order; there is no
//!   `t`: the sample period must come from the user (nothing is guessed).
//! - Every field a finite number (a decimal comma only with `;`), at least
//!   two columns and [`MIN_ROWS`] rows; blank lines are skipped.

use super::syntax::{Cell, Separator, numbered_lines};
use super::{CsvError, DataSet, ImportOptions, MIN_ROWS, at, quoted, whole};

/// The name of the `j`-th column (0-based) of a headerless table.
pub fn column_name(j: usize) -> String {
    format!("column{}", j + 1)
}

/// Reads a headerless table whose first non-blank line is `first_line`
/// (1-based) with separator `sep`.
pub(super) fn read(
    text: &str,
    sep: Separator,
    first_line: usize,
    opts: &ImportOptions,
) -> Result<DataSet, CsvError> {
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut width = 0;
    for (line, raw) in numbered_lines(text) {
        if raw.trim().is_empty() {
            continue;
        }
        let fields = sep.split(raw);
        if columns.is_empty() {
            width = fields.len();
            columns = vec![Vec::new(); width];
        } else if fields.len() != width {
            return Err(at(
                line,
                format!(
                    "expected {width} fields as on line {first_line}, found {}",
                    fields.len()
                ),
            ));
        }
        if columns[0].len() == opts.max_rows {
            return Err(whole(format!(
                "more than {} data rows (the limit)",
                opts.max_rows
            )));
        }
        for (j, field) in fields.iter().enumerate() {
            let name = column_name(j);
            let v = match Cell::read(field, sep.decimal_comma()) {
                Cell::Finite(v, _) => v,
                Cell::NonFinite(_) => {
                    return Err(at(
                        line,
                        format!("column '{name}' is not a finite number: {}", quoted(field)),
                    ));
                }
                Cell::Empty => return Err(at(line, format!("column '{name}' is empty"))),
                Cell::NotANumber => {
                    let hint = if sep == Separator::Whitespace && field.contains(',') {
                        " (a decimal comma is read only in ';'-separated files)"
                    } else {
                        ""
                    };
                    return Err(at(
                        line,
                        format!("column '{name}' is not a number: {}{hint}", quoted(field)),
                    ));
                }
            };
            columns[j].push(v);
        }
    }
    let rows = columns.first().map_or(0, Vec::len);
    if width < 2 {
        return Err(at(
            first_line,
            format!(
                "a table without a header needs at least two columns (an input and an output), found {width}"
            ),
        ));
    }
    if rows < MIN_ROWS {
        return Err(whole(format!(
            "only {rows} data rows; at least {MIN_ROWS} are needed"
        )));
    }
    let names: Vec<String> = (0..width).map(column_name).collect();
    let sample_period = match opts.sample_period {
        Some(p) => super::checked_period(p)?,
        None => {
            return Err(at(
                first_line,
                format!(
                    "the first line is numbers, not a header: read as a table of {width} columns ({}…{}) without 't', it needs the sample period in seconds",
                    names[0],
                    names[width - 1]
                ),
            ));
        }
    };
    let separated = match sep {
        Separator::Comma => "comma",
        Separator::Semicolon => "semicolon",
        Separator::Whitespace => "whitespace",
    };
    Ok(DataSet {
        source: format!(
            "table without header ({separated} separated), columns column1…column{width}, sample period {sample_period} s as given"
        ),
        names,
        columns,
        sample_period,
        name: String::new(),
        prepared: String::new(),
    })
}
