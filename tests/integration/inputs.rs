//! No panic is reachable from any input: property tests of the parsers that
//! take text from users, URLs and files (the CSV parser has its own in
//! `signal`). Each must return a value or an error with a message.

use flexarm::engine::ident::ModelFile;
use flexarm::engine::signal::ExcitationKind;
use flexarm::engine::sim::params::{self, Setup};
use flexarm::page::session::Session;
use proptest::prelude::*;

fn known(key: &str) -> bool {
    params::field(key).is_some()
}

/// Text that looks like JSON often enough to reach the deeper checks.
fn jsonish() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        "[\\{\\}\\[\\]\":,0-9a-z_ .eE+-]{0,200}",
        Just(r#"{"format":"flexarm-session","version":1,"fields":{},"excitation":"prbs","data":null,"models":[]}"#.to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn session_files_never_panic(text in jsonish()) {
        if let Err(e) = Session::from_json(&text, known) {
            prop_assert!(!e.to_string().is_empty());
        }
    }

    #[test]
    fn mutated_sessions_never_panic(cut in 0usize..200, insert in "[\\{\\}\\[\\]\":,0-9a-z-]{0,8}") {
        let base = r#"{"format":"flexarm-session","version":1,"fields":{"length":"0.8"},"excitation":"prbs","data":{"names":["torque","hub_angle"],"columns":[[0,1],[0,2]],"sample_period":0.01,"source":"x"},"models":[]}"#;
        let at = cut.min(base.len());
        let text = format!("{}{}{}", &base[..at], insert, &base[at..]);
        let _ = Session::from_json(&text, known);
    }

    #[test]
    fn model_files_never_panic(text in jsonish()) {
        let _ = ModelFile::from_json(&text);
        let mutated = text.replace("1", r#"{"kind":"mlp"}"#);
        let _ = ModelFile::from_json(&mutated);
    }

    #[test]
    fn field_text_never_panics_and_errors_name_the_field(key_index in 0usize..params::FIELDS.len(), text in any::<String>()) {
        let spec = &params::FIELDS[key_index];
        if let Err(e) = params::parse_field(spec, &text) {
            prop_assert_eq!(e.key, spec.key);
            prop_assert!(e.message.to_lowercase().contains(&spec.label.to_lowercase()), "{}", e.message);
        }
    }

    /// What a URL query can set: any field to any text, together.
    #[test]
    fn any_combination_of_field_texts_gives_a_setup_or_messages(texts in proptest::collection::vec((0usize..params::FIELDS.len(), prop_oneof![any::<String>(), "-?[0-9]{0,4}\\.?[0-9]{0,4}(e-?[0-9]{1,3})?"]), 0..8)) {
        let lookup = |k: &str| texts.iter().find(|(i, _)| params::FIELDS[*i].key == k).map(|(_, v)| v.clone());
        match Setup::from_text(lookup, ExcitationKind::Prbs) {
            Ok(setup) => prop_assert!(setup.sim.segments >= 1),
            Err(errors) => prop_assert!(errors.iter().all(|e| !e.message.is_empty())),
        }
    }
}
