//! The one convention for choice enums (a select on the page, a `--kind`
//! option on the command line): [`choice!`] gives an enum its `ALL` list,
//! `key()` (CLI, JSON, URL), `label()` (the page's option text), `Display`
//! (the key) and `FromStr` (key or label, case-insensitive, or a
//! [`ParseChoiceError`] naming the option and the allowed keys).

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

macro_rules! choice {
    ($ty:ident, $option:literal, $allowed:literal, [$(($v:ident, $key:literal, $label:literal)),*]) => {
        impl $ty {
            /// Every choice, in the order the page lists them.
            pub const ALL: &'static [$ty] = &[$($ty::$v),*];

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
                let t = s.trim();
                $ty::ALL
                    .iter()
                    .copied()
                    .find(|k| t.eq_ignore_ascii_case(k.key()) || t.eq_ignore_ascii_case(k.label()))
                    .ok_or_else(|| $crate::engine::choice::ParseChoiceError {
                        option: $option,
                        allowed: $allowed,
                        got: t.to_string(),
                    })
            }
        }
    };
}

pub(crate) use choice;
