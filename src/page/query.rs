//! The URL query of the page's NN, GA, Control and Sweep sections
//! (docs/interfaces.md §4.2): every setting those sections keep (the
//! page's section settings and a session's `settings`, under `nn.*`,
//! `ga.*`, `control.*`, `sweep.*`) with the name a link gives it: for NN
//! and GA the section and `flexarm identify`'s option name
//! (`nn-epochs=50`, `ga-coding=coefficients`), for Control `flexarm
//! control`'s (`kp=1.5`), for the Sweep `sweep-` and `flexarm sweep`'s
//! (`sweep-steps=4`). The names are read from the settings tables where
//! they have one: a number's is its row's [`Setting::key`], a choice's
//! values are its enum's keys ([`ChoiceSet`]); [`NN`], [`GA`], [`DATA`]
//! (the data chooser of both) and [`SWEEP`] say which kept setting each
//! is, [`CONTROL`] the Control section's rows of `CONTROL_FIELDS`.
//! [`apply`] sets kept settings from a query, [`share`] writes those that
//! differ from their defaults.
//!
//! A number is kept as the raw text given, as its field holds it, so an
//! invalid one shows its refusal beside the field (as the Simulation
//! form's do); a choice is checked here and kept as its JSON text (what
//! the page's selects keep), and a value that names none is refused with
//! the allowed ones.

use std::collections::BTreeMap;

use crate::engine::control::CONTROL_FIELDS;
use crate::engine::control::forms::FORM_KEYS;
use crate::engine::core::choice::ChoiceSet;
use crate::engine::core::settings::Setting;
use crate::engine::ga::settings::{BOUNDS, GA_FIELDS, LOWEST_ORDER};
use crate::engine::ident::arx::{Coding, Fitness};
use crate::engine::ident::settings::{
    DATA_DURATION, DATA_FIELDS, LAG_FIELDS, MLP_FIELDS, NEURONS, RBF_FIELDS, recommended_lags,
};
use crate::engine::ident::{
    Activation, CentreSelection, InitKind, Selection, TrainerKind, Training,
};
use crate::engine::sweep::{DEFAULT_FROM, DEFAULT_PARAM, DEFAULT_TO, SWEEP_FIELDS, WORKERS};
use crate::page::session::MAX_FIELD_CHARS;

/// The data chooser's input column before any is picked.
pub const DEFAULT_INPUT: &str = "torque";
/// The data chooser's output column before any is picked.
pub const DEFAULT_OUTPUT: &str = "end_acceleration";

/// What a kept setting holds and how a link's value becomes it. (Each
/// variant holds one thin reference: the tables are page wasm.)
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A number field's raw text.
    Number(&'static Setting),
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
}

/// One kept setting of a section.
#[derive(Clone, Copy, Debug)]
pub struct Kept {
    /// Its key in the section, e.g. `max_fail` (kept as `nn.max_fail`).
    pub key: &'static str,
    /// Its name in a link after the section, e.g. `max-fail` (`nn-max-fail`).
    pub name: &'static str,
    pub kind: Kind,
}

const fn same(a: &str, b: &str) -> bool {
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

/// The row `key` of `table`, found when the tables below are compiled (a
/// wrong key fails the build).
const fn row(table: &'static [Setting], key: &str) -> &'static Setting {
    let mut i = 0;
    while i < table.len() {
        if same(table[i].key, key) {
            return &table[i];
        }
        i += 1;
    }
    panic!("no such setting")
}

/// A number kept under `key`, named as its row.
const fn number(key: &'static str, row: &'static Setting) -> Kept {
    Kept {
        key,
        name: row.key,
        kind: Kind::Number(row),
    }
}

/// A choice kept under `key`, named `name`, `default` its default key.
const fn choice(
    key: &'static str,
    name: &'static str,
    set: &'static ChoiceSet,
    default: &'static str,
) -> Kept {
    let mut i = 0;
    while !same(set.names[i].0, default) {
        i += 1;
    }
    Kept {
        key,
        name,
        kind: Kind::Choice(set, i as u8),
    }
}

const fn fixed(
    key: &'static str,
    name: &'static str,
    options: &'static &'static [(&'static str, &'static str)],
) -> Kept {
    Kept {
        key,
        name,
        kind: Kind::Fixed(options),
    }
}

/// A switch that is on by default, and one that is off.
const ON: &[(&str, &str)] = &[("true", "true"), ("false", "false")];
const OFF: &[(&str, &str)] = &[("false", "false"), ("true", "true")];
/// The network type (the CLI's `--method mlp|rbf`), the layer count, and
/// whether the RBF network is pure Gaussian (the page keeps whether its
/// linear terms are there, the CLI names their absence).
const METHOD: &[(&str, &str)] = &[("mlp", "\"mlp\""), ("rbf", "\"rbf\"")];
const LAYERS: &[(&str, &str)] = &[("3", "3"), ("4", "4"), ("5", "5")];
const PURE_GAUSSIAN: &[(&str, &str)] = &[("false", "true"), ("true", "false")];

/// The data chooser's settings (kept as `nn.data.*`, `ga.data.*`).
pub static DATA: [Kept; 4] = [
    Kept {
        key: "data.input",
        name: "input",
        kind: Kind::Column(&DEFAULT_INPUT),
    },
    Kept {
        key: "data.output",
        name: "output",
        kind: Kind::Column(&DEFAULT_OUTPUT),
    },
    number("data.fraction", row(DATA_FIELDS, "split")),
    number("data.duration", &DATA_DURATION),
];

/// The NN section's settings (kept as `nn.*`). The hidden layers are a
/// count (`layers`, 3 to 5 with input and output) and one neuron count
/// and activation per hidden layer (`hidden-1`, `activation-1`, …), where
/// the CLI writes the lists `--hidden 8,8 --activation tanh,logistic`.
pub static NN: [Kept; 23] = [
    Kept {
        key: "ny",
        name: "ny",
        kind: Kind::Lag(row(LAG_FIELDS, "ny")),
    },
    Kept {
        key: "nu",
        name: "nu",
        kind: Kind::Lag(row(LAG_FIELDS, "nu")),
    },
    number("delay", row(LAG_FIELDS, "delay")),
    fixed("kind", "method", &METHOD),
    fixed("layers", "layers", &LAYERS),
    Kept {
        key: "neurons1",
        name: "hidden-1",
        kind: Kind::Number(&NEURONS[0]),
    },
    Kept {
        key: "neurons2",
        name: "hidden-2",
        kind: Kind::Number(&NEURONS[1]),
    },
    Kept {
        key: "neurons3",
        name: "hidden-3",
        kind: Kind::Number(&NEURONS[2]),
    },
    choice(
        "activation1",
        "activation-1",
        &Activation::CHOICES,
        Activation::Tanh.key(),
    ),
    choice(
        "activation2",
        "activation-2",
        &Activation::CHOICES,
        Activation::Tanh.key(),
    ),
    choice(
        "activation3",
        "activation-3",
        &Activation::CHOICES,
        Activation::Tanh.key(),
    ),
    choice(
        "trainer",
        "trainer",
        &TrainerKind::CHOICES,
        TrainerKind::LevenbergMarquardt.key(),
    ),
    choice(
        "init",
        "init",
        &InitKind::CHOICES,
        InitKind::LeastSquares.key(),
    ),
    choice(
        "selection",
        "selection",
        &Selection::CHOICES,
        Selection::FreeRun.key(),
    ),
    choice(
        "training",
        "training",
        &Training::CHOICES,
        Training::FreeRun.key(),
    ),
    number("starts", row(MLP_FIELDS, "starts")),
    number("epochs", row(MLP_FIELDS, "epochs")),
    number("max_fail", row(MLP_FIELDS, "max-fail")),
    // The network seed, the MLP's and the RBF network's alike.
    number("seed", row(MLP_FIELDS, "seed")),
    number("centres", row(RBF_FIELDS, "centres")),
    choice(
        "centre_selection",
        "centre-selection",
        &CentreSelection::CHOICES,
        CentreSelection::Ols.key(),
    ),
    fixed("rbf_linear", "pure-gaussian", &PURE_GAUSSIAN),
    number("width", row(RBF_FIELDS, "width")),
];

/// The GA section's settings (kept as `ga.*`).
pub static GA: [Kept; 14] = [
    number("population", row(GA_FIELDS, "population")),
    number("generations", row(GA_FIELDS, "generations")),
    number("gap", row(GA_FIELDS, "generation-gap")),
    number("precision", row(GA_FIELDS, "precision")),
    number("order", row(GA_FIELDS, "order")),
    number("seed", row(GA_FIELDS, "seed")),
    choice("coding", "coding", &Coding::CHOICES, Coding::Poles.key()),
    choice(
        "objective",
        "fitness",
        &Fitness::CHOICES,
        Fitness::Mpo.key(),
    ),
    Kept {
        key: "wlo",
        name: BOUNDS[0].key,
        kind: Kind::Pair(&(&BOUNDS, "whi")),
    },
    fixed("refine", "refine", &ON),
    fixed("ls_start", "ls-start", &ON),
    fixed("gray", "gray", &ON),
    fixed("scan", "scan-orders", &OFF),
    number("lowest", &LOWEST_ORDER),
];

/// The Control section's settings: the rows of `CONTROL_FIELDS` its
/// fields show (`control::forms::FORM_KEYS`), kept as `control.<key>`,
/// named in a link by the key alone (`kp=1.5`).
pub static CONTROL: [Kept; FORM_KEYS.len()] = rows(CONTROL_FIELDS, &FORM_KEYS);

/// A number for the row of `table` of each of `keys`, kept and named by
/// its key.
const fn rows<const N: usize>(
    table: &'static [Setting],
    keys: &'static [&'static str; N],
) -> [Kept; N] {
    let mut out = [number("", &table[0]); N];
    let mut i = 0;
    while i < N {
        out[i] = number(keys[i], row(table, keys[i]));
        i += 1;
    }
    out
}

/// The Sweep section's settings (kept as `sweep.*`, raw text, as the
/// Simulation form's): the parameter, the range, the counts and the
/// page's workers.
pub static SWEEP: [Kept; 6] = [
    text("param", &DEFAULT_PARAM),
    text("from", &DEFAULT_FROM),
    text("to", &DEFAULT_TO),
    number("steps", row(SWEEP_FIELDS, "steps")),
    number("modes", row(SWEEP_FIELDS, "modes")),
    number("workers", &WORKERS),
];

const fn text(key: &'static str, first: &'static &'static str) -> Kept {
    Kept {
        key,
        name: key,
        kind: Kind::Text(first),
    }
}

/// Each section's tables: the section (its settings are kept as
/// `section.key`), the prefix of its names in a link, the table; in the
/// order a link lists them.
pub static SECTIONS: [(&str, &str, &[Kept]); 6] = [
    ("nn", "nn-", &DATA),
    ("nn", "nn-", &NN),
    ("ga", "ga-", &DATA),
    ("ga", "ga-", &GA),
    ("control", "", &CONTROL),
    ("sweep", "sweep-", &SWEEP),
];

/// The kept setting a link's key names (`nn-epochs`), with its section.
pub fn find(name: &str) -> Option<(&'static str, &'static Kept)> {
    for (section, prefix, table) in &SECTIONS {
        if let Some(rest) = name.strip_prefix(prefix) {
            for kept in table.iter() {
                if kept.name == rest {
                    return Some((section, kept));
                }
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

/// `a`, `sep`, `b` in one string (not `format!`: page wasm).
fn join(a: &str, sep: &str, b: &str) -> String {
    let mut s = String::with_capacity(a.len() + sep.len() + b.len());
    s.push_str(a);
    s.push_str(sep);
    s.push_str(b);
    s
}

/// A choice's key as its JSON string (keys need no escapes).
fn quote(key: &str) -> String {
    join("\"", key, "\"")
}

/// The string a kept JSON string holds.
fn unquote(json: &str) -> Option<String> {
    serde_json::from_str(json).ok()
}

/// Keeps `text` as `section.key`.
fn put(settings: &mut BTreeMap<String, String>, section: &str, key: &str, text: String) {
    settings.insert(join(section, ".", key), text);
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
) -> Vec<&'a (String, String)> {
    let mut rest = Vec::new();
    let fitness_given = pairs.iter().any(|(k, _)| k == "ga-fitness");
    for pair in pairs {
        let Some((section, kept)) = find(&pair.0) else {
            rest.push(pair);
            continue;
        };
        let (value, v) = (pair.1.as_str(), pair.1.trim());
        let allowed = match kept.kind {
            Kind::Number(_) | Kind::Lag(_) | Kind::Text(_) => {
                put(settings, section, kept.key, cut(value));
                continue;
            }
            Kind::Column(_) => {
                let json = serde_json::to_string(&cut(v)).unwrap_or_default();
                put(settings, section, kept.key, json);
                continue;
            }
            Kind::Pair((_, second)) => {
                let (lo, hi) = value.split_once(',').unwrap_or((value, ""));
                put(settings, section, kept.key, cut(lo));
                put(settings, section, second, cut(hi));
                continue;
            }
            Kind::Choice(set, _) => match set.parse(v) {
                Ok(i) => {
                    put(settings, section, kept.key, quote(set.names[i].0));
                    if kept.key == "coding" && !fitness_given {
                        let fitness = Coding::ALL[i].default_fitness().key();
                        put(settings, section, "objective", quote(fitness));
                    }
                    continue;
                }
                Err(e) => e.allowed.to_string(),
            },
            Kind::Fixed(options) => {
                if let Some(o) = options.iter().find(|o| o.0.eq_ignore_ascii_case(v)) {
                    put(settings, section, kept.key, o.1.to_string());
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
    text.trim().parse::<f64>().ok() != Some(default)
}

/// The kept settings of `settings` that differ from their defaults, as a
/// link's pairs (a kept text that is not a number, e.g. one being typed,
/// goes as it is).
pub fn share(settings: &BTreeMap<String, String>) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (section, prefix, table) in &SECTIONS {
        let get = |key: &str| settings.get(&join(section, ".", key));
        for kept in table.iter() {
            let Some(text) = get(kept.key) else {
                continue;
            };
            let value = match kept.kind {
                // An empty field is not written (an optional one's is
                // its default).
                Kind::Number(row) => {
                    (!text.is_empty() && differs(text, row.default)).then(|| text.clone())
                }
                Kind::Lag(row) => {
                    let output = get("data.output").and_then(|o| unquote(o));
                    let lag = recommended_lags(output.as_deref().unwrap_or(DEFAULT_OUTPUT));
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
                Kind::Text(first) => (text != first).then(|| text.clone()),
                Kind::Pair((rows, second)) => {
                    let hi = get(second)
                        .cloned()
                        .unwrap_or_else(|| rows[1].default_text());
                    (differs(text, rows[0].default) || differs(&hi, rows[1].default))
                        .then(|| join(text, ",", &hi))
                }
            };
            if let Some(v) = value {
                out.push((join(prefix, "", kept.name), v));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ga::{ArxGaConfig, GaConfig};
    use crate::engine::ident::{MlpConfig, RbfConfig};

    fn all() -> impl Iterator<Item = (&'static str, &'static Kept)> {
        SECTIONS
            .iter()
            .flat_map(|(s, _, t)| t.iter().map(move |k| (*s, k)))
    }

    fn pairs(q: &[(&str, &str)]) -> Vec<(String, String)> {
        q.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    /// What a section's fields keep when nothing was changed: the kept
    /// text of every default.
    fn untouched() -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        for (section, kept) in all() {
            let mut put = |key: &str, v: String| {
                m.insert(format!("{section}.{key}"), v);
            };
            match kept.kind {
                // An optional field without a default is empty.
                Kind::Number(row) if row.default.is_nan() => put(kept.key, String::new()),
                Kind::Number(row) => put(kept.key, row.default_text()),
                Kind::Lag(_) => put(kept.key, "10".into()),
                Kind::Choice(set, default) => put(kept.key, quote(set.names[default as usize].0)),
                Kind::Fixed(options) => put(kept.key, options[0].1.into()),
                Kind::Column(c) => put(kept.key, quote(c)),
                Kind::Text(first) => put(kept.key, first.to_string()),
                Kind::Pair((rows, second)) => {
                    put(kept.key, rows[0].default_text());
                    put(second, rows[1].default_text());
                }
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
        ];
        for (key, v) in want {
            assert_eq!(kept[key], v, "{key}");
        }
        assert_eq!(share(&kept), vec![], "defaults are not written");
        assert_eq!(share(&BTreeMap::new()), vec![]);
        // Every name once per prefix, and every number named as its row.
        for (section, prefix, table) in &SECTIONS {
            for kept in table.iter() {
                let name = format!("{prefix}{}", kept.name);
                assert_eq!(
                    find(&name).map(|f| (f.0, f.1.key)),
                    Some((*section, kept.key)),
                    "{name}"
                );
                if let Kind::Number(row) = kept.kind
                    && !kept.name.starts_with("hidden-")
                {
                    assert_eq!(kept.name, row.key);
                }
            }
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
        assert_eq!(rest, vec![&q[20]], "not a section's: left to the caller");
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

    /// The Control section's names are its fields' keys, none of them
    /// a name of the Simulation form (`flexarm control`'s
    /// `--sample-period` is the form's, and no Control field).
    #[test]
    fn control_names_are_the_sections_fields() {
        let names: Vec<_> = CONTROL.iter().map(|k| k.name).collect();
        assert_eq!(names, FORM_KEYS);
        for name in names {
            assert!(crate::engine::sim::params::field(name).is_none(), "{name}");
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
        assert_eq!(rest, vec![&q[4]]);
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
