//! The page's URL query (docs/interfaces.md §4.2): the Simulation form's
//! fields by their keys (`length=0.8`), the excitation, the page's own
//! `tab` and `embed`, and every linked setting of the NN, GA, Control and
//! Sweep sections (the rows of their tables in `page`, kept under `nn.*`,
//! `ga.*`, `control.*`, `sweep.*`) by its link name: for NN and GA the
//! section and `flexarm identify`'s option name (`nn-epochs=50`,
//! `ga-coding=coefficients`), for Control `flexarm control`'s (`kp=1.5`),
//! for the Sweep `sweep-` and `flexarm sweep`'s (`sweep-steps=4`).
//! [`read`] sets the form and the kept settings from a link, [`write`]
//! ("Copy link") writes what differs from the defaults.
//!
//! A number is kept as the raw text given, as its field holds it, so an
//! invalid one shows its refusal beside the field (as the Simulation
//! form's do); a choice is checked here and kept as its JSON text (what
//! the page's selects keep), and a value that names none is refused with
//! the allowed ones.

use std::collections::BTreeMap;

use super::kept::{Kept, Kind, join, quote};
use super::session::MAX_FIELD_CHARS;
use super::{LINKED, ga, nn, simulation};
use crate::engine::ident::arx::Coding;
use crate::engine::ident::settings::recommended_lags;
use crate::engine::signal::ExcitationKind;

/// What a link sets besides the form's text and the kept settings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    /// `embed`: the page without its header (any value but `0`).
    pub embed: Option<bool>,
    /// `tab`: the section shown, by its id (the page knows the ids).
    pub tab: Option<String>,
    pub excitation: Option<ExcitationKind>,
}

/// Reads a link's pairs: a form field's raw text into `texts`, a kept
/// setting into `settings` (see [`apply`]); every refused value and every
/// key that names nothing goes to `refused`, in that order.
pub fn read(
    pairs: &[(String, String)],
    texts: &mut BTreeMap<String, String>,
    settings: &mut BTreeMap<String, String>,
    refused: &mut Vec<String>,
) -> Link {
    let mut link = Link::default();
    let mut sections = Vec::new();
    for (k, v) in pairs {
        if k == "embed" {
            link.embed = Some(v != "0");
        } else if k == simulation::EXCITATION {
            // The choice's own refusal, as the other sections' choices
            // and `--excitation` word it.
            match v.parse::<ExcitationKind>() {
                Ok(kind) => link.excitation = Some(kind),
                Err(e) => refused.push(e.to_string()),
            }
        } else if k == "tab" {
            link.tab = Some(v.clone());
        } else if simulation::is_field(k) {
            // Raw text as given: the form shows any error beside the field.
            texts.insert(k.clone(), cut(v));
        } else {
            sections.push((k.clone(), v.clone()));
        }
    }
    for k in apply(settings, &sections, refused) {
        refused.push(join("'", k, "' is not a parameter"));
    }
    link
}

/// The link of the form's `texts`, its `excitation` and the kept
/// `settings`: only what differs from the defaults.
pub fn write(
    texts: &BTreeMap<String, String>,
    excitation: ExcitationKind,
    settings: &BTreeMap<String, String>,
) -> Vec<(String, String)> {
    let defaults = simulation::default_texts();
    let mut out: Vec<(String, String)> = texts
        .iter()
        .filter(|(k, v)| defaults.get(*k) != Some(*v))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    if excitation != ExcitationKind::default() {
        out.push((simulation::EXCITATION.into(), excitation.key().into()));
    }
    out.extend(share(settings));
    out
}

/// The linked setting a link's key names (`nn-epochs`).
pub fn find(name: &str) -> Option<&'static Kept> {
    for table in LINKED {
        for kept in table.iter() {
            if let Some(own) = kept.name
                && name.strip_prefix(kept.section.prefix) == Some(own)
            {
                return Some(kept);
            }
        }
    }
    None
}

/// A value from outside (a link) as kept text: cut to the length a
/// session keeps.
pub fn cut(v: &str) -> String {
    v.chars().take(MAX_FIELD_CHARS).collect()
}

/// The string a kept JSON string holds.
fn unquote(json: &str) -> Option<String> {
    serde_json::from_str(json).ok()
}

/// Sets the kept settings the pairs name into `settings` (keyed
/// `section.key`); a refused value's message goes to `refused`. Returns
/// the pairs that name none, for the caller. `ga-coding` without
/// `ga-fitness` also sets the coding's fitness, as the page's select and
/// `--coding` do.
pub fn apply<'a>(
    settings: &mut BTreeMap<String, String>,
    pairs: &'a [(String, String)],
    refused: &mut Vec<String>,
) -> Vec<&'a String> {
    let mut rest = Vec::new();
    let fitness = ga::FITNESS.link_name();
    let fitness_given = pairs.iter().any(|(k, _)| Some(k) == fitness.as_ref());
    for pair in pairs {
        let Some(kept) = find(&pair.0) else {
            rest.push(&pair.0);
            continue;
        };
        let mut put = |key: String, text: String| {
            settings.insert(key, text);
        };
        let (value, v) = (pair.1.as_str(), pair.1.trim());
        let allowed = match kept.kind {
            Kind::Number(_) | Kind::Optional(_) | Kind::Lag(_) | Kind::Text(_) | Kind::Json(_) => {
                put(kept.kept_key(), cut(value));
                continue;
            }
            Kind::Column(_) => {
                let json = serde_json::to_string(&cut(v)).unwrap_or_default();
                put(kept.kept_key(), json);
                continue;
            }
            Kind::Pair(_) => {
                let (lo, hi) = value.split_once(',').unwrap_or((value, ""));
                put(kept.kept_key(), cut(lo));
                put(kept.second_key().unwrap_or_default(), cut(hi));
                continue;
            }
            Kind::Choice(set, _) => match set.parse(v) {
                Ok(i) => {
                    put(kept.kept_key(), quote(set.names[i].0));
                    if std::ptr::eq(kept, &ga::CODING) && !fitness_given {
                        let fitness = Coding::ALL[i].default_fitness().key();
                        put(ga::FITNESS.kept_key(), quote(fitness));
                    }
                    continue;
                }
                Err(e) => e.allowed.to_string(),
            },
            Kind::Fixed(options) => {
                if let Some(o) = options.iter().find(|o| o.0.eq_ignore_ascii_case(v)) {
                    put(kept.kept_key(), o.1.to_string());
                    continue;
                }
                let mut allowed = String::new();
                for o in options.iter() {
                    if !allowed.is_empty() {
                        allowed.push_str(", ");
                    }
                    allowed.push_str(o.0);
                }
                allowed
            }
        };
        let mut message = join(&pair.0, " must be one of ", &allowed);
        message.push_str(", got '");
        message.push_str(v);
        message.push('\'');
        refused.push(message);
    }
    rest
}

/// Whether a number's text stands for something other than `default`.
fn differs(text: &str, default: f64) -> bool {
    crate::engine::core::decimal::parse_f64(text.trim()) != Some(default)
}

/// The kept settings of `settings` that differ from their defaults, as a
/// link's pairs (a kept text that is not a number, e.g. one being typed,
/// goes as it is).
pub fn share(settings: &BTreeMap<String, String>) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for table in LINKED {
        for kept in table.iter() {
            let Some(name) = kept.link_name() else {
                continue;
            };
            let Some(text) = settings.get(&kept.kept_key()) else {
                continue;
            };
            let value = match kept.kind {
                // An empty field is not written (an optional one's is
                // its default).
                Kind::Number(row) | Kind::Optional(row) => {
                    (!text.is_empty() && differs(text, row.default)).then(|| text.clone())
                }
                Kind::Lag(row) => {
                    // Only the NN section has lags.
                    let output = settings
                        .get(&nn::DATA.output.kept_key())
                        .and_then(|o| unquote(o));
                    let output = output.as_deref().unwrap_or(super::data::DEFAULT_OUTPUT);
                    let lag = recommended_lags(output);
                    differs(text, lag.map_or(row.default, |k| k as f64)).then(|| text.clone())
                }
                Kind::Choice(set, default) => text
                    .strip_prefix('"')
                    .and_then(|t| t.strip_suffix('"'))
                    .and_then(|t| set.parse(t).ok())
                    .filter(|&i| i != default as usize)
                    .map(|i| set.names[i].0.to_string()),
                Kind::Fixed(options) => options[1..]
                    .iter()
                    .find(|o| o.1 == text)
                    .map(|o| o.0.to_string()),
                Kind::Column(default) => unquote(text).filter(|c| c != default),
                Kind::Text(first) | Kind::Json(first) => (text != first).then(|| text.clone()),
                Kind::Pair((rows, _)) => {
                    let hi = kept
                        .second_key()
                        .and_then(|k| settings.get(&k).cloned())
                        .unwrap_or_else(|| rows[1].default_text());
                    (differs(text, rows[0].default) || differs(&hi, rows[1].default))
                        .then(|| join(text, ",", &hi))
                }
            };
            if let Some(v) = value {
                out.push((name, v));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::control::forms::FORM_KEYS;
    use crate::engine::ga::{ArxGaConfig, GaConfig};
    use crate::engine::ident::{MlpConfig, RbfConfig};
    use crate::page::control;

    fn all() -> impl Iterator<Item = &'static Kept> {
        LINKED.iter().flat_map(|t| t.iter().copied())
    }

    fn pairs(q: &[(&str, &str)]) -> Vec<(String, String)> {
        q.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    /// What a section's fields keep when nothing was changed: the kept
    /// text of every first value.
    fn untouched() -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        for kept in all() {
            let text = match kept.kind {
                // The default output's recommended lag.
                Kind::Lag(_) => "10".into(),
                _ => kept.first_text(),
            };
            m.insert(kept.kept_key(), text);
            if let Kind::Pair((rows, _)) = kept.kind {
                m.insert(kept.second_key().unwrap(), rows[1].default_text());
            }
        }
        m
    }

    #[test]
    fn defaults_are_the_engines() {
        let (mlp, rbf, ga) = (
            MlpConfig::default(),
            RbfConfig::default(),
            ArxGaConfig::default(),
        );
        let kept = untouched();
        let json = |v: &dyn erased::Json| v.json();
        let want: Vec<(&str, String)> = vec![
            ("nn.trainer", json(&mlp.trainer)),
            ("nn.init", json(&mlp.init)),
            ("nn.selection", json(&mlp.selection)),
            ("nn.training", json(&mlp.training)),
            ("nn.activation1", json(&mlp.activations[0])),
            ("nn.activation3", json(&mlp.activations[0])),
            ("nn.centre_selection", json(&rbf.selection)),
            ("nn.rbf_linear", json(&rbf.linear)),
            ("ga.coding", json(&ga.coding)),
            ("ga.objective", json(&ga.fitness)),
            ("ga.refine", json(&ga.refine)),
            ("ga.ls_start", json(&ga.ls_start)),
            ("ga.gray", json(&GaConfig::default().gray)),
            ("ga.wlo", format!("{}", ga.bounds.0)),
            ("ga.whi", format!("{}", ga.bounds.1)),
            ("ga.order", ga.order.to_string()),
            ("nn.layers", (mlp.hidden.len() + 2).to_string()),
            ("nn.neurons1", mlp.hidden[0].to_string()),
            ("control.shaper-frequency", String::new()),
            ("sweep.modes", String::new()),
            ("sweep.workers", String::new()),
        ];
        for (key, v) in want {
            assert_eq!(kept[key], v, "{key}");
        }
        assert_eq!(share(&kept), vec![], "defaults are not written");
        assert_eq!(share(&BTreeMap::new()), vec![]);
        // Every name once, and every number named as its row.
        for kept in all() {
            let name = kept.link_name().expect("a linked row");
            assert!(std::ptr::eq(find(&name).unwrap(), kept), "{name}");
            if let Kind::Number(row) = kept.kind
                && !kept.name.unwrap().starts_with("hidden-")
            {
                assert_eq!(kept.name, Some(row.key));
            }
        }
        // Kept only: in no link.
        for kept in control::CHOICE_ROWS {
            assert_eq!(kept.link_name(), None);
        }
    }

    /// The page's kept text of a choice: its JSON (what `keep_choice` writes).
    mod erased {
        pub trait Json {
            fn json(&self) -> String;
        }
        impl<T: serde::Serialize> Json for T {
            fn json(&self) -> String {
                serde_json::to_string(self).unwrap()
            }
        }
    }

    #[test]
    fn a_link_sets_and_writes_the_sections() {
        let q = pairs(&[
            ("nn-epochs", "50"),
            ("nn-activation-2", "Sigmoid"),
            ("nn-layers", "4"),
            ("nn-hidden-2", "8"),
            ("nn-trainer", "adam"),
            ("nn-method", "rbf"),
            ("nn-pure-gaussian", "true"),
            ("nn-output", "hub_angle"),
            ("nn-split", "0.6"),
            ("ga-population", "abc"),
            ("ga-coding", "coefficients"),
            ("ga-bounds", "-2,3"),
            ("ga-gray", "false"),
            ("ga-scan-orders", "true"),
            ("ga-lowest-order", "2"),
            ("kp", "1.5"),
            ("sweep-param", "length"),
            ("sweep-to", "0.9"),
            ("sweep-steps", "4"),
            ("sweep-workers", "2"),
            ("length", "0.8"),
        ]);
        let mut m = BTreeMap::new();
        let mut refused = Vec::new();
        let rest = apply(&mut m, &q, &mut refused);
        assert_eq!(refused, Vec::<String>::new());
        assert_eq!(rest, vec![&q[20].0], "not a section's: left to the caller");
        for (key, v) in [
            ("nn.epochs", "50"),
            ("nn.activation2", "\"logistic\""),
            ("nn.layers", "4"),
            ("nn.neurons2", "8"),
            ("nn.trainer", "\"adam\""),
            ("nn.kind", "\"rbf\""),
            ("nn.rbf_linear", "false"),
            ("nn.data.output", "\"hub_angle\""),
            ("nn.data.fraction", "0.6"),
            ("ga.population", "abc"),
            ("ga.coding", "\"coefficients\""),
            ("ga.objective", "\"osa\""),
            ("ga.wlo", "-2"),
            ("ga.whi", "3"),
            ("ga.gray", "false"),
            ("ga.scan", "true"),
            ("ga.lowest", "2"),
            ("control.kp", "1.5"),
            ("sweep.param", "length"),
            ("sweep.to", "0.9"),
            ("sweep.steps", "4"),
            ("sweep.workers", "2"),
        ] {
            assert_eq!(m.get(key).map(String::as_str), Some(v), "{key}");
        }
        let written = share(&m);
        let mut want = q[..20].to_vec();
        want[1].1 = "logistic".into();
        want.push(("ga-fitness".into(), "osa".into()));
        let sorted = |mut v: Vec<(String, String)>| {
            v.sort();
            v
        };
        assert_eq!(sorted(written.clone()), sorted(want));
        // The link written reads back to the same settings.
        let mut again = BTreeMap::new();
        apply(&mut again, &written, &mut refused);
        assert_eq!(again, m);
        // A given fitness stands, before or after the coding.
        let mut m = BTreeMap::new();
        apply(
            &mut m,
            &pairs(&[("ga-fitness", "mpo"), ("ga-coding", "coefficients")]),
            &mut refused,
        );
        assert_eq!(m["ga.objective"], "\"mpo\"");
    }

    /// The whole link: the form's fields and excitation, the page's own
    /// keys, the sections'; the refusals in order; and back.
    #[test]
    fn a_link_reads_and_writes_the_form_too() {
        let q = pairs(&[
            ("length", "0.8"),
            ("payload", "abc"),
            ("excitation", "random"),
            ("excitation", "sine"),
            ("tab", "nn"),
            ("embed", "1"),
            ("nn-trainer", "sgd"),
            ("colour", "red"),
            ("kp", "2"),
        ]);
        let (mut texts, mut settings, mut refused) =
            (simulation::default_texts(), BTreeMap::new(), Vec::new());
        let link = read(&q, &mut texts, &mut settings, &mut refused);
        assert_eq!(
            link,
            Link {
                embed: Some(true),
                tab: Some("nn".into()),
                excitation: Some(ExcitationKind::Random),
            }
        );
        assert_eq!(
            refused,
            [
                "excitation must be one of prbs, random, bang-bang, chirp, log-chirp, multisine, got 'sine'",
                "nn-trainer must be one of lm, rprop, adam, got 'sgd'",
                "'colour' is not a parameter",
            ]
        );
        assert_eq!(
            (texts["length"].as_str(), texts["payload"].as_str()),
            ("0.8", "abc")
        );
        assert_eq!(settings["control.kp"], "2");
        let written = write(&texts, ExcitationKind::Random, &settings);
        assert_eq!(
            written,
            pairs(&[
                ("length", "0.8"),
                ("payload", "abc"),
                ("excitation", "random"),
                ("kp", "2"),
            ])
        );
        let defaults = simulation::default_texts();
        assert_eq!(
            write(&defaults, ExcitationKind::default(), &BTreeMap::new()),
            vec![]
        );
        assert_eq!(
            read(
                &pairs(&[("embed", "0")]),
                &mut texts,
                &mut settings,
                &mut refused
            )
            .embed,
            Some(false)
        );
    }

    /// The Control section's names are its fields' keys, none of them
    /// a name of the Simulation form (`flexarm control`'s
    /// `--sample-period` is the form's, and no Control field).
    #[test]
    fn control_names_are_the_sections_fields() {
        let names: Vec<_> = control::FIELD_ROWS
            .iter()
            .map(|k| k.name.unwrap())
            .collect();
        assert_eq!(names, FORM_KEYS);
        for name in names {
            assert!(!simulation::is_field(name), "{name}");
        }
    }

    #[test]
    fn lags_default_to_the_recommended_ones() {
        let mut m = BTreeMap::from([("nn.ny".to_string(), "10".to_string())]);
        assert_eq!(share(&m), vec![], "10 is end acceleration's");
        m.insert("nn.data.output".into(), "\"hub_angle\"".into());
        assert_eq!(
            share(&m),
            pairs(&[("nn-output", "hub_angle"), ("nn-ny", "10")])
        );
    }

    #[test]
    fn refusals_name_the_key_and_the_values() {
        let mut m = BTreeMap::new();
        let mut refused = Vec::new();
        let q = pairs(&[
            ("nn-trainer", "sgd"),
            ("nn-layers", "6"),
            ("ga-refine", "yes"),
            ("ga-coding", "genes"),
            ("nn-bogus", "1"),
        ]);
        let rest = apply(&mut m, &q, &mut refused);
        assert_eq!(
            refused,
            [
                "nn-trainer must be one of lm, rprop, adam, got 'sgd'",
                "nn-layers must be one of 3, 4, 5, got '6'",
                "ga-refine must be one of true, false, got 'yes'",
                "ga-coding must be one of poles (stable pole coding), coefficients (the classic ARX coefficients), got 'genes'",
            ]
        );
        assert!(m.is_empty(), "nothing kept of a refused value");
        assert_eq!(rest, vec![&q[4].0]);
        // A number's text is kept as given, cut to a session's length: the
        // field refuses it beside itself.
        apply(
            &mut m,
            &pairs(&[("nn-epochs", &"9".repeat(100))]),
            &mut refused,
        );
        assert_eq!(m["nn.epochs"].len(), MAX_FIELD_CHARS);
    }
}
