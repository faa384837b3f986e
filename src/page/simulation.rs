//! The Simulation form as the page keeps and links it: the raw text of
//! every row of `params::FIELDS` by its key (`length=0.8` in a link,
//! `"length": "0.8"` in a session's `fields`), at first the row's default,
//! and the excitation by its key (`excitation=random`). Nothing is parsed
//! here: `Setup::from_text` reads the text, and the form shows each
//! refusal beside its field.

use std::collections::BTreeMap;

use crate::engine::sim::params;

/// The link's name of the excitation.
pub const EXCITATION: &str = "excitation";

/// The preset's raw text for every field (the Sheffield arm).
pub fn default_texts() -> BTreeMap<String, String> {
    // Inserted one by one: `collect` into a map compiles a sort of its own.
    let mut texts = BTreeMap::new();
    for f in params::FIELDS {
        texts.insert(f.key.to_string(), f.default_text());
    }
    texts
}

/// Whether `key` is a field of the form (a link's or a session's).
pub fn is_field(key: &str) -> bool {
    params::field(key).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_has_its_rows_default() {
        let texts = default_texts();
        assert_eq!(texts.len(), params::FIELDS.len());
        for f in params::FIELDS {
            assert!(is_field(f.key));
            assert_eq!(f.parse(&texts[f.key]).ok(), Some(f.default), "{}", f.key);
        }
        assert!(!is_field("colour"));
    }
}
