//! The one convention for choice enums (a select on the page, a `--kind`
//! option on the command line): one [`choice!`] invocation declares the
//! enum (its attributes, doc comments, `#[default]`) together with each
//! variant's key, label and aliases, and gives it `ALL`, `NAMES`, `key()`
//! (CLI, JSON, URL), `label()` (the page's option text), `Display` (the
//! key), `FromStr` (key, label or alias, case-insensitive, or a
//! [`ParseChoiceError`] naming the option and the allowed keys, a text the
//! macro writes from the keys) and serde as the key (written as the key,
//! read through `FromStr`: one string parser for every choice, smaller in
//! wasm than a derived enum visitor each), and `CHOICES`, what `FromStr`
//! reads as data ([`ChoiceSet`]), for code that reads every choice enum
//! alike (the page's URL query, `page::query`).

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

/// A choice enum as data: what its `FromStr` reads (`T::CHOICES`), for
/// code that reads every choice enum alike. (`FromStr` passes the same
/// data to [`parse_choice`] itself: a `ChoiceSet` per enum, used or not,
/// cost page wasm.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChoiceSet {
    /// The option, e.g. "trainer".
    pub option: &'static str,
    /// The allowed keys, e.g. "lm, rprop, adam".
    pub allowed: &'static str,
    /// `(key, label)` of each choice, in `ALL`'s order.
    pub names: &'static [(&'static str, &'static str)],
    /// Further names, each with the key it stands for.
    pub aliases: &'static [(&'static str, &'static str)],
}

impl ChoiceSet {
    /// The index of the choice `text` names (see [`parse_choice`]).
    pub fn parse(&self, text: &str) -> Result<usize, ParseChoiceError> {
        parse_choice(text, self.option, self.allowed, self.names, self.aliases)
    }
}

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

/// What every [`choice!`] enum is: the page keeps any of them by its key
/// (`ui::components::fields::Kept`) through this trait alone.
pub trait Choice:
    Copy
    + PartialEq
    + Send
    + Sync
    + serde::Serialize
    + std::str::FromStr<Err = ParseChoiceError>
    + 'static
{
    /// Every choice, in the order the page lists them.
    const ALL: &'static [Self];
    /// CLI / JSON key.
    fn key(self) -> &'static str;
}

/// A choice read from its serde string (key, label or alias), refused in
/// the choice's own words.
pub fn deserialize<'de, D, T>(deserializer: D) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: std::str::FromStr<Err = ParseChoiceError>,
{
    let text = <String as serde::Deserialize>::deserialize(deserializer)?;
    text.parse().map_err(serde::de::Error::custom)
}

/// Declares a choice enum, one line a variant:
///
/// ```ignore
/// choice! {
///     /// Which error the GA minimises.
///     #[derive(Default)]
///     pub enum Fitness: "ga fitness" {
///         /// Model-predicted SSE: the default.
///         #[default]
///         Mpo = "mpo" ("free-run") => "Free-run (model predicted) SSE (mpo)",
///         /// One-step-ahead prediction SSE.
///         Osa = "osa" | "one-step" => "One-step-ahead SSE (osa)",
///     }
/// }
/// ```
///
/// `Variant = "key" | "alias"… ("note") => "Label"`: the aliases and the
/// note (shown after the key in the allowed list of a refusal) are
/// optional. The enum derives `Clone, Copy, Debug, PartialEq, Eq, Hash`;
/// further attributes (`#[derive(Default)]`) pass through.
macro_rules! choice {
    (@allowed $k:literal $(($n:literal))? $(, $ks:literal $(($ns:literal))?)*) => {
        concat!($k $(, " (", $n, ")")? $(, ", ", $ks $(, " (", $ns, ")")?)*)
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident: $option:literal {
            $(
                $(#[$vmeta:meta])*
                $v:ident = $key:literal $(| $alias:literal)* $(($note:literal))? => $label:literal
            ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $ty {
            $($(#[$vmeta])* $v,)+
        }

        impl $ty {
            /// Every choice, in the order the page lists them.
            pub const ALL: &'static [$ty] = &[$($ty::$v),+];

            /// `(key, label)` of each choice, in `ALL`'s order.
            pub const NAMES: &'static [(&'static str, &'static str)] = &[$(($key, $label)),+];

            /// The keys a refusal lists as allowed.
            pub const ALLOWED: &'static str =
                $crate::engine::core::choice::choice!(@allowed $($key $(($note))?),+);

            /// What `FromStr` reads, as data (see [`ChoiceSet`]).
            #[allow(dead_code)] // page-only choices read no `CHOICES`
            pub const CHOICES: $crate::engine::core::choice::ChoiceSet = $crate::engine::core::choice::ChoiceSet {
                option: $option,
                allowed: $ty::ALLOWED,
                names: $ty::NAMES,
                aliases: &[$($(($alias, $key),)*)+],
            };

            /// CLI / JSON key.
            pub const fn key(self) -> &'static str {
                match self { $($ty::$v => $key),+ }
            }

            /// Label on the page.
            pub const fn label(self) -> &'static str {
                match self { $($ty::$v => $label),+ }
            }
        }

        impl $crate::engine::core::choice::Choice for $ty {
            const ALL: &'static [$ty] = $ty::ALL;
            fn key(self) -> &'static str {
                $ty::key(self)
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.key())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::engine::core::choice::ParseChoiceError;

            /// Accepts the key, the label or an alias, case-insensitively.
            fn from_str(s: &str) -> Result<$ty, $crate::engine::core::choice::ParseChoiceError> {
                $crate::engine::core::choice::parse_choice(
                    s,
                    $option,
                    $ty::ALLOWED,
                    $ty::NAMES,
                    &[$($(($alias, $key),)*)+],
                )
                .map(|i| $ty::ALL[i])
            }
        }

        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.key())
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<$ty, D::Error> {
                $crate::engine::core::choice::deserialize(d)
            }
        }
    };
}

pub(crate) use choice;
