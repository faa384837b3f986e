//! The rows every section table of the page is made of: a kept setting
//! ([`Kept`]) is one value the page keeps for a section (in its section
//! settings and a session's `settings`, under `section.key`, e.g.
//! `nn.max_fail`), with the name a link gives it, if any (`nn-max-fail`),
//! what it holds and its first value ([`Kind`]). Each is declared once, in
//! its section's file (`nn`, `ga`, `control`, `sweep`, `data`, `view`);
//! the panels bind to the row and the link (`query`) reads the same rows,
//! so a key, a link name or a default is never written twice.
//!
//! A row's number is the engine's settings row ([`Setting`]: label, unit,
//! range, default), its choices the engine's choice enums ([`ChoiceSet`]);
//! what only the page has (a switch, a view's angle) is a row of its own
//! here.

use crate::engine::core::choice::ChoiceSet;
use crate::engine::core::settings::Setting;

/// A section of the page as it keeps its settings: `key` before each kept
/// key (`nn` → `nn.max_fail`) and `prefix` before each link name (`nn-`
/// → `nn-max-fail`; none for the Control section's, `kp=1.5`).
#[derive(Debug)]
pub struct Section {
    pub key: &'static str,
    pub prefix: &'static str,
}

/// What a kept setting holds and how a link's value becomes it. (Each
/// variant holds one thin reference: the tables are page wasm.)
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A number field's raw text; at first the row's default, or empty
    /// for a row without one (NaN: the caller's default).
    Number(&'static Setting),
    /// A number field's raw text that is empty at first, empty meaning the
    /// row's default (the field's label says which).
    Optional(&'static Setting),
    /// A lag of the NN section: a number whose default is the lag
    /// recommended for the section's output (`recommended_lags`), the
    /// first value its field shows.
    Lag(&'static Setting),
    /// A choice enum, kept as the JSON string of its key; the index of its
    /// default in `names`.
    Choice(&'static ChoiceSet, u8),
    /// One of the page's own switches and selects: `(value in a link,
    /// kept JSON text)` of each option, the first the default.
    Fixed(&'static &'static [(&'static str, &'static str)]),
    /// A column name, kept as a JSON string; its default. Not checked
    /// here: the data chooser follows the data (a column they lack
    /// becomes one they have).
    Column(&'static &'static str),
    /// Two number fields in one value `LO,HI` (as `--bounds`), and the
    /// second field's kept key.
    Pair(&'static (&'static [Setting; 2], &'static str)),
    /// A field's raw text without a row of its own (the sweep's parameter
    /// and range, whose rows follow the parameter); its first text.
    Text(&'static &'static str),
    /// A view's own value (an angle, a switch, a column of a chart), kept
    /// as the JSON text of its first value; in no link.
    Json(&'static &'static str),
}

/// One kept setting of a section.
#[derive(Clone, Copy, Debug)]
pub struct Kept {
    pub section: &'static Section,
    /// Its key in the section, e.g. `max_fail` (kept as `nn.max_fail`).
    pub key: &'static str,
    /// Its name in a link after the section's prefix, e.g. `max-fail`
    /// (`nn-max-fail`); `None`: kept, in no link.
    pub name: Option<&'static str>,
    pub kind: Kind,
}

/// `a`, `sep`, `b` in one string (not `format!`: page wasm).
pub(crate) fn join(a: &str, sep: &str, b: &str) -> String {
    let mut s = String::with_capacity(a.len() + sep.len() + b.len());
    s.push_str(a);
    s.push_str(sep);
    s.push_str(b);
    s
}

/// A choice's key as its JSON string (keys need no escapes).
pub(crate) fn quote(key: &str) -> String {
    join("\"", key, "\"")
}

impl Kept {
    /// Its key in the page's section settings and a session's `settings`
    /// (`nn.max_fail`).
    pub fn kept_key(&self) -> String {
        join(self.section.key, ".", self.key)
    }

    /// The kept key of a [`Kind::Pair`]'s second field (`ga.whi`).
    pub fn second_key(&self) -> Option<String> {
        match self.kind {
            Kind::Pair((_, second)) => Some(join(self.section.key, ".", second)),
            _ => None,
        }
    }

    /// Its name in a link (`nn-max-fail`), if it has one.
    pub fn link_name(&self) -> Option<String> {
        self.name.map(|n| join(self.section.prefix, "", n))
    }

    /// The number row it is the text of (a pair's first).
    pub fn setting(&self) -> Option<&'static Setting> {
        match self.kind {
            Kind::Number(s) | Kind::Optional(s) | Kind::Lag(s) => Some(s),
            Kind::Pair((rows, _)) => Some(&rows[0]),
            _ => None,
        }
    }

    /// Whether its field may be empty (empty: the row's default, or the
    /// caller's for a row without one).
    pub fn optional(&self) -> bool {
        match self.kind {
            Kind::Optional(_) => true,
            Kind::Number(s) => s.default.is_nan(),
            _ => false,
        }
    }

    /// The text it is kept as before anything is changed: what its field
    /// or select holds at first (a pair's first field; the second is its
    /// row's default).
    pub fn first_text(&self) -> String {
        match self.kind {
            Kind::Number(s) | Kind::Lag(s) if !s.default.is_nan() => s.default_text(),
            Kind::Number(_) | Kind::Lag(_) | Kind::Optional(_) => String::new(),
            Kind::Choice(set, default) => quote(set.names[default as usize].0),
            Kind::Fixed(options) => options[0].1.to_string(),
            Kind::Column(c) => quote(c),
            Kind::Pair((rows, _)) => rows[0].default_text(),
            Kind::Text(t) | Kind::Json(t) => t.to_string(),
        }
    }
}

/// Whether two strings are equal, in a const fn.
pub const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The row `key` of `table`, found when the tables are compiled (a wrong
/// key fails the build).
pub const fn row(table: &'static [Setting], key: &str) -> &'static Setting {
    let mut i = 0;
    while i < table.len() {
        if same(table[i].key, key) {
            return &table[i];
        }
        i += 1;
    }
    panic!("no such setting")
}

/// A row of `section` under `key`, named `name` in a link.
pub const fn kept(
    section: &'static Section,
    key: &'static str,
    name: &'static str,
    kind: Kind,
) -> Kept {
    Kept {
        section,
        key,
        name: Some(name),
        kind,
    }
}

/// A number kept under `key`, named as its row.
pub const fn number(section: &'static Section, key: &'static str, row: &'static Setting) -> Kept {
    kept(section, key, row.key, Kind::Number(row))
}

/// A choice kept under `key`, named `name`, `default` its default key.
pub const fn choice(
    section: &'static Section,
    key: &'static str,
    name: &'static str,
    set: &'static ChoiceSet,
    default: &'static str,
) -> Kept {
    let mut i = 0;
    while !same(set.names[i].0, default) {
        i += 1;
    }
    kept(section, key, name, Kind::Choice(set, i as u8))
}

/// One of the page's own selects or switches.
pub const fn fixed(
    section: &'static Section,
    key: &'static str,
    name: &'static str,
    options: &'static &'static [(&'static str, &'static str)],
) -> Kept {
    kept(section, key, name, Kind::Fixed(options))
}

/// A raw text named by its key, `first` at first.
pub const fn text(
    section: &'static Section,
    key: &'static str,
    first: &'static &'static str,
) -> Kept {
    kept(section, key, key, Kind::Text(first))
}

/// A view's own value, `first` its first JSON text; in no link.
pub const fn json(
    section: &'static Section,
    key: &'static str,
    first: &'static &'static str,
) -> Kept {
    Kept {
        section,
        key,
        name: None,
        kind: Kind::Json(first),
    }
}

/// This row, kept but in no link.
pub const fn unlinked(row: Kept) -> Kept {
    Kept { name: None, ..row }
}

/// The references to the rows of `rows`, in order (a table of a section).
pub const fn refs<const N: usize>(rows: &'static [Kept; N]) -> [&'static Kept; N] {
    let mut out = [&rows[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = &rows[i];
        i += 1;
    }
    out
}

/// A switch that is on by default, and one that is off.
pub const ON: &[(&str, &str)] = &[("true", "true"), ("false", "false")];
pub const OFF: &[(&str, &str)] = &[("false", "false"), ("true", "true")];
