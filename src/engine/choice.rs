//! The one convention for choice enums (a select on the page, a `--kind`
//! option on the command line): [`choice!`] gives an enum its `ALL` list,
//! `key()` (CLI, JSON, URL), `label()` (the page's option text), `Display`
//! (the key) and `FromStr` (key or label, case-insensitive, or a
//! [`ParseChoiceError`] naming the option and the allowed keys). A trailing
//! `aliases [("sigmoid", Logistic), …]` accepts further names (older or
//! MATLAB spellings) without listing them.

use std::fmt;

/// A name that is none of the choices of an option.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseChoiceError {
    /// The option, e.g. "reference".
    pub option: &'static str,
    /// The allowed keys, e.g. "step, smooth, bang-bang".
    pub allowed: &'static str,
    /// What was given.
    pub got: String,
}

impl fmt::Display for ParseChoiceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} must be one of {}, got '{}'",
            self.option, self.allowed, self.got
        )
    }
}

impl std::error::Error for ParseChoiceError {}

/// The index of the choice `text` names among `names` (each choice's key
/// and label, in `ALL`'s order), case-insensitively; an alias names a key.
/// One function for every choice enum: the macro's `FromStr` only calls it.
pub fn parse_choice(
    text: &str,
    option: &'static str,
    allowed: &'static str,
    names: &[(&'static str, &'static str)],
    aliases: &[(&'static str, &'static str)],
) -> Result<usize, ParseChoiceError> {
    let t = text.trim();
    let key = aliases
        .iter()
        .find(|(a, _)| t.eq_ignore_ascii_case(a))
        .map_or(t, |(_, k)| *k);
    names
        .iter()
        .position(|(k, l)| key.eq_ignore_ascii_case(k) || key.eq_ignore_ascii_case(l))
        .ok_or_else(|| ParseChoiceError {
            option,
            allowed,
            got: t.to_string(),
        })
}

macro_rules! choice {
    ($ty:ident, $option:literal, $allowed:literal, [$(($v:ident, $key:literal, $label:literal)),*]
     $(, aliases [$(($alias:literal, $av:ident)),*])?) => {
        impl $ty {
            /// Every choice, in the order the page lists them.
            pub const ALL: &'static [$ty] = &[$($ty::$v),*];

            /// `(key, label)` of each choice, in `ALL`'s order.
            pub const NAMES: &'static [(&'static str, &'static str)] = &[$(($key, $label)),*];

            /// CLI / JSON key.
            pub fn key(self) -> &'static str {
                match self { $($ty::$v => $key),* }
            }

            /// Label on the page.
            pub fn label(self) -> &'static str {
                match self { $($ty::$v => $label),* }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.key())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::engine::choice::ParseChoiceError;

            /// Accepts the key or the label, case-insensitively.
            fn from_str(s: &str) -> Result<$ty, $crate::engine::choice::ParseChoiceError> {
                $crate::engine::choice::parse_choice(
                    s,
                    $option,
                    $allowed,
                    $ty::NAMES,
                    &[$($(($alias, $ty::$av.key())),*)?],
                )
                .map(|i| $ty::ALL[i])
            }
        }
    };
}

pub(crate) use choice;
