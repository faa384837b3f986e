//! What the importers share: which separator a file uses, whether its first
//! line is a header or already data, and how one field reads as a number.
//!
//! The separator is decided from the first non-blank line, outside double
//! quotes: a `;` means semicolon-separated (and a decimal comma is allowed in
//! the numbers: spreadsheet exports where `,` is the decimal point); else a
//! `,` means comma-separated; else runs of spaces and tabs separate the
//! fields (MATLAB `save -ascii`, the DaISy archive).

use crate::engine::core::decimal::parse_f64;

/// How the fields of a line are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Separator {
    Comma,
    /// `;`, with `,` allowed as the decimal point.
    Semicolon,
    /// Runs of spaces and tabs.
    Whitespace,
}

impl Separator {
    /// The separator of `line`, judged outside double-quoted text.
    pub(super) fn of(line: &str) -> Separator {
        let mut quoted = false;
        let mut comma = false;
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ';' if !quoted => return Separator::Semicolon,
                ',' if !quoted => comma = true,
                _ => {}
            }
        }
        if comma {
            Separator::Comma
        } else {
            Separator::Whitespace
        }
    }

    /// The fields of an unquoted data line, trimmed.
    pub(super) fn split(self, line: &str) -> Vec<&str> {
        match self {
            Separator::Comma => line.split(',').map(str::trim).collect(),
            Separator::Semicolon => line.split(';').map(str::trim).collect(),
            Separator::Whitespace => line.split_whitespace().collect(),
        }
    }

    /// Whether `,` may stand for the decimal point.
    pub(super) fn decimal_comma(self) -> bool {
        self == Separator::Semicolon
    }
}

/// Lines of `text` with their 1-based numbers; `\n`, `\r\n` and a lone `\r`
/// end a line.
pub(super) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let bytes = text.as_bytes();
    let mut start = 0;
    let mut number = 0;
    std::iter::from_fn(move || {
        if start >= bytes.len() {
            return None;
        }
        let mut end = start;
        while end < bytes.len() && bytes[end] != b'\n' && bytes[end] != b'\r' {
            end += 1;
        }
        let line = &text[start..end];
        start = match bytes.get(end) {
            Some(b'\r') if bytes.get(end + 1) == Some(&b'\n') => end + 2,
            Some(_) => end + 1,
            None => end,
        };
        number += 1;
        Some((number, line))
    })
}

/// The first line that is not blank, with its number.
pub(super) fn first_content_line(text: &str) -> Option<(usize, &str)> {
    numbered_lines(text).find(|(_, l)| !l.trim().is_empty())
}

/// One field read as a number.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Cell {
    /// A finite number, and the text it was read from (with `.` as the
    /// decimal point).
    Finite(f64, String),
    /// Reads as a number but is not finite (NaN, inf).
    NonFinite(f64),
    Empty,
    NotANumber,
}

impl Cell {
    /// Reads `field` (trimmed); `decimal_comma` lets a single `,` stand for
    /// the decimal point when the field has no `.`.
    pub(super) fn read(field: &str, decimal_comma: bool) -> Cell {
        let field = field.trim();
        if field.is_empty() {
            return Cell::Empty;
        }
        let text = if decimal_comma && field.matches(',').count() == 1 && !field.contains('.') {
            field.replace(',', ".")
        } else {
            field.to_owned()
        };
        match parse_f64(&text) {
            Some(v) if v.is_finite() => Cell::Finite(v, text),
            Some(v) => Cell::NonFinite(v),
            None => Cell::NotANumber,
        }
    }

    /// Whether the text reads as a number at all (finite or not).
    pub(super) fn is_number(&self) -> bool {
        matches!(self, Cell::Finite(..) | Cell::NonFinite(_))
    }
}

/// Whether every field of the first line reads as a number: the file then
/// has no header and is a plain numeric table.
pub(super) fn is_headerless(line: &str, sep: Separator) -> bool {
    let fields = sep.split(line);
    !fields.is_empty()
        && fields
            .iter()
            .all(|f| Cell::read(f, sep.decimal_comma()).is_number())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators_are_judged_outside_quotes() {
        assert_eq!(Separator::of("1;2,5"), Separator::Semicolon);
        assert_eq!(Separator::of("t,u,y"), Separator::Comma);
        assert_eq!(Separator::of("\"a;b\",c"), Separator::Comma);
        assert_eq!(Separator::of("  1.5e-1\t -2\t"), Separator::Whitespace);
        assert_eq!(
            Separator::Whitespace.split("  1.5e-1\t -2\t"),
            vec!["1.5e-1", "-2"]
        );
        assert_eq!(Separator::Semicolon.split(" 1,5 ; 2 "), vec!["1,5", "2"]);
    }

    #[test]
    fn cells_with_and_without_decimal_comma() {
        assert_eq!(Cell::read("1,5", true), Cell::Finite(1.5, "1.5".into()));
        assert_eq!(
            Cell::read("-2,5e-3", true),
            Cell::Finite(-2.5e-3, "-2.5e-3".into())
        );
        assert_eq!(Cell::read("1.5", true), Cell::Finite(1.5, "1.5".into()));
        assert_eq!(Cell::read("1,5", false), Cell::NotANumber);
        assert_eq!(Cell::read("1,000.5", true), Cell::NotANumber);
        assert_eq!(Cell::read("1,2,3", true), Cell::NotANumber);
        assert_eq!(Cell::read(" ", true), Cell::Empty);
        assert!(matches!(Cell::read("NaN", false), Cell::NonFinite(_)));
        assert!(Cell::read("-inf", false).is_number());
    }

    #[test]
    fn lines_end_at_lf_crlf_and_cr() {
        let lines: Vec<(usize, &str)> = numbered_lines("a\nb\r\nc\rd\n\ne").collect();
        assert_eq!(
            lines,
            vec![(1, "a"), (2, "b"), (3, "c"), (4, "d"), (5, ""), (6, "e")]
        );
        assert_eq!(first_content_line("\n \r\n x"), Some((3, " x")));
        assert_eq!(first_content_line(" \n"), None);
    }

    #[test]
    fn headerless_first_lines() {
        assert!(is_headerless(
            "   2.2e-01\t  -1.7e-01\t",
            Separator::Whitespace
        ));
        assert!(is_headerless("0,1;2,5", Separator::Semicolon));
        assert!(is_headerless("0,1,2", Separator::Comma));
        assert!(!is_headerless("t,u,y", Separator::Comma));
        assert!(!is_headerless("1,,2", Separator::Comma));
    }
}
