//! CSV with a header line (docs/interfaces.md §2.2): what `flexarm simulate`
//! and "Export CSV" write, and measured files in the same shape, `,` or `;`
//! separated (a decimal comma with `;`). The rules are in the module docs of
//! `engine::data`; this file reads them in four steps: the header, the rows,
//! the columns kept, the sample period.

use super::syntax::{Cell, Separator};
use super::time::{last_digit_unit, uniform_period};
use super::{CsvError, DataSet, ImportOptions, MIN_ROWS, at, quoted, whole};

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

/// The csv reader with line numbers counted from byte offsets (csv's own
/// skip blank lines and miscount CRLF).
struct Records<'a> {
    reader: csv::Reader<&'a [u8]>,
    lines: LineCounter<'a>,
    record: csv::StringRecord,
}

impl<'a> Records<'a> {
    fn new(text: &'a str, sep: Separator) -> Self {
        let delimiter = if sep == Separator::Semicolon {
            b';'
        } else {
            b','
        };
        Records {
            reader: csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .trim(csv::Trim::All)
                .delimiter(delimiter)
                .from_reader(text.as_bytes()),
            lines: LineCounter::new(text.as_bytes()),
            record: csv::StringRecord::new(),
        }
    }

    fn line_of(&mut self, p: Option<&csv::Position>) -> usize {
        p.map_or(0, |p| {
            self.lines
                .line_at(usize::try_from(p.byte()).unwrap_or(usize::MAX))
        })
    }

    /// The next non-blank record and its line, `None` at the end.
    fn next(&mut self) -> Result<Option<usize>, CsvError> {
        loop {
            match self.reader.read_record(&mut self.record) {
                Ok(true) if self.record.iter().all(str::is_empty) && self.record.len() <= 1 => {}
                Ok(true) => {
                    let pos = self.record.position().cloned();
                    return Ok(Some(self.line_of(pos.as_ref())));
                }
                Ok(false) => return Ok(None),
                Err(e) => {
                    let line = self.line_of(e.position());
                    return Err(at(line, format!("unreadable csv: {e}")));
                }
            }
        }
    }
}

/// The first bad value of a column: (line, reason).
type Bad = Option<(usize, String)>;

/// Every data row, by column, with what each column held.
struct Rows {
    cells: Vec<Vec<f64>>,
    has_number: Vec<bool>,
    first_bad: Vec<Bad>,
    lines: Vec<usize>,
    /// Finest last-digit unit printed in the `t` column.
    t_unit: f64,
}

/// Checks the header's names: none empty, none repeated.
fn check_names(names: &[String], line: usize) -> Result<(), CsvError> {
    for (j, name) in names.iter().enumerate() {
        if name.is_empty() {
            return Err(at(line, format!("column {} has no name", j + 1)));
        }
        if let Some(i) = names[..j].iter().position(|n| n == name) {
            return Err(at(
                line,
                format!(
                    "duplicate column name {} (columns {} and {})",
                    quoted(name),
                    i + 1,
                    j + 1
                ),
            ));
        }
    }
    Ok(())
}

/// Reads every row after the header; a row of another width is refused at
/// once, bad values are remembered per column (a column with no number at
/// all is ignored later, so its text is not an error yet).
fn read_rows(
    records: &mut Records,
    sep: Separator,
    width: usize,
    t_index: Option<usize>,
    opts: &ImportOptions,
) -> Result<Rows, CsvError> {
    let mut rows = Rows {
        cells: vec![Vec::new(); width],
        has_number: vec![false; width],
        first_bad: vec![None; width],
        lines: Vec::new(),
        t_unit: f64::INFINITY,
    };
    while let Some(line) = records.next()? {
        if rows.lines.len() == opts.max_rows {
            return Err(whole(format!(
                "more than {} data rows (the limit)",
                opts.max_rows
            )));
        }
        let found = records.record.len();
        if found != width {
            let hint = if found > width && sep == Separator::Comma {
                " (is ',' used as the decimal separator? use '.', or ';' between fields)"
            } else {
                ""
            };
            return Err(at(
                line,
                format!("expected {width} fields as in the header, found {found}{hint}"),
            ));
        }
        rows.lines.push(line);
        for (j, field) in records.record.iter().enumerate() {
            let cell = Cell::read(field, sep.decimal_comma());
            rows.has_number[j] |= cell.is_number();
            let (value, bad) = match cell {
                Cell::Finite(v, text) => {
                    if Some(j) == t_index {
                        rows.t_unit = rows.t_unit.min(last_digit_unit(&text));
                    }
                    (v, None)
                }
                Cell::NonFinite(v) => (
                    v,
                    Some(format!("is not a finite number: {}", quoted(field))),
                ),
                Cell::Empty => (f64::NAN, Some("is empty".to_owned())),
                Cell::NotANumber => (
                    f64::NAN,
                    Some(format!("is not a number: {}", quoted(field))),
                ),
            };
            rows.cells[j].push(value);
            if let (Some(reason), None) = (bad, &rows.first_bad[j]) {
                rows.first_bad[j] = Some((line, reason));
            }
        }
    }
    Ok(rows)
}

/// Reads a CSV file with a header line, fields separated by `sep`
/// ([`Separator::Comma`] or [`Separator::Semicolon`]).
pub(super) fn read(text: &str, sep: Separator, opts: &ImportOptions) -> Result<DataSet, CsvError> {
    let mut records = Records::new(text, sep);
    let Some(header_line) = records.next()? else {
        return Err(whole("file is empty"));
    };
    let names: Vec<String> = records.record.iter().map(str::to_owned).collect();
    check_names(&names, header_line)?;
    let width = names.len();
    let t_index = names.iter().position(|n| n == "t");
    let mut rows = read_rows(&mut records, sep, width, t_index, opts)?;
    let count = rows.lines.len();
    if count == 0 {
        return Err(whole("the file has a header but no data rows"));
    }

    // Columns: keep every one holding a number; refuse its first bad value.
    let kept: Vec<usize> = (0..width)
        .filter(|&j| rows.has_number[j] || Some(j) == t_index)
        .collect();
    let worst = kept
        .iter()
        .filter_map(|&j| rows.first_bad[j].as_ref().map(|(l, r)| (*l, j, r)))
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
    if count < MIN_ROWS {
        return Err(whole(format!(
            "only {count} data rows; at least {MIN_ROWS} are needed"
        )));
    }

    // Sample period: from `t`, else from the user.
    let mut source = String::from("CSV import");
    if sep == Separator::Semicolon {
        source.push_str(" (';' separated)");
    }
    let sample_period = match t_index {
        Some(ti) => {
            let t = &rows.cells[ti];
            let dt = uniform_period(t, rows.t_unit, &rows.lines)?;
            if t[0] != 0.0 {
                source.push_str(&format!("; t started at {} s, restarted at 0", t[0]));
            }
            dt
        }
        None => match opts.sample_period {
            Some(p) => super::checked_period(p)?,
            None => return Err(whole("no 't' column: give the sample period in seconds")),
        },
    };
    if !ignored.is_empty() {
        source.push_str(&format!(
            "; ignored columns without numbers: {}",
            ignored.join(", ")
        ));
    }
    let columns = data_cols
        .iter()
        .map(|&j| std::mem::take(&mut rows.cells[j]))
        .collect();
    Ok(DataSet {
        names: data_cols.iter().map(|&j| names[j].clone()).collect(),
        columns,
        sample_period,
        source,
        name: String::new(),
        prepared: String::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
