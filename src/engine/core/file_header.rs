//! The `format` and `version` every versioned JSON file of the product opens
//! with (sessions, model files), read on their own before the body so that a
//! future or foreign file is refused for what it is, not for whatever its
//! changed layout fails on.
//!
//! Why not `serde_json::Value`: reading the header (and the session's model
//! list) through a `Value` instantiated every model type's deserializer a
//! second time, for `Value`, in the page's wasm (about 40 KB of code). A
//! header needs to know only "a string", "a whole number" or "something else".

use std::fmt;

use serde::Deserialize;
use serde::de::{self, IgnoredAny, MapAccess, SeqAccess, Visitor};

/// A JSON value seen only as far as a header check needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Loose {
    Text(String),
    Whole(u64),
    /// Anything else: negative or fractional numbers, booleans, null inside
    /// arrays, arrays, objects.
    Other,
}

impl Loose {
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Loose::Text(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_u64(&self) -> Option<u64> {
        match self {
            Loose::Whole(n) => Some(*n),
            _ => None,
        }
    }
}

impl<'de> Deserialize<'de> for Loose {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Loose, D::Error> {
        deserializer.deserialize_any(LooseVisitor)
    }
}

struct LooseVisitor;

impl<'de> Visitor<'de> for LooseVisitor {
    type Value = Loose;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Loose, E> {
        Ok(Loose::Text(v.to_owned()))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Loose, E> {
        Ok(Loose::Whole(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Loose, E> {
        Ok(u64::try_from(v).map_or(Loose::Other, Loose::Whole))
    }

    fn visit_f64<E: de::Error>(self, _: f64) -> Result<Loose, E> {
        Ok(Loose::Other)
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<Loose, E> {
        Ok(Loose::Other)
    }

    fn visit_unit<E: de::Error>(self) -> Result<Loose, E> {
        Ok(Loose::Other)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Loose, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(Loose::Other)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Loose, A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(Loose::Other)
    }
}

/// The header of a versioned file; every other field is skipped unread.
/// `null` and an absent field both read as `None`.
#[derive(Debug, Deserialize)]
pub struct Header {
    #[serde(default)]
    pub format: Option<Loose>,
    #[serde(default)]
    pub version: Option<Loose>,
}

impl Header {
    /// The `format` tag, if it is a string.
    pub fn format(&self) -> Option<&str> {
        self.format.as_ref().and_then(Loose::as_str)
    }

    /// The `version`, if it is a whole number ≥ 0.
    pub fn version(&self) -> Option<u64> {
        self.version.as_ref().and_then(Loose::as_u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(text: &str) -> Header {
        serde_json::from_str(text).unwrap()
    }

    #[test]
    fn reads_format_and_version_and_skips_the_rest() {
        let h = header(
            r#"{"models": [{"a": [1, 2, {"b": null}]}], "format": "x", "version": 3, "data": null}"#,
        );
        assert_eq!(h.format(), Some("x"));
        assert_eq!(h.version(), Some(3));
    }

    #[test]
    fn wrong_types_read_as_absent_values() {
        for (text, format, version) in [
            (r#"{"format": 7, "version": "1"}"#, None, None),
            (r#"{"format": null, "version": -1}"#, None, None),
            (r#"{"format": ["x"], "version": 1.5}"#, None, None),
            (r#"{"format": {"x": 1}, "version": true}"#, None, None),
            (r#"{}"#, None, None),
        ] {
            let h = header(text);
            assert_eq!((h.format(), h.version()), (format, version), "{text}");
        }
    }

    #[test]
    fn malformed_json_is_an_error_with_its_line() {
        let e = serde_json::from_str::<Header>("{\n\"format\": \"x\",\n oops}").unwrap_err();
        assert_eq!(e.line(), 3);
    }
}
