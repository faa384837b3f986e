//! One settings model: every setting of the engine's tables (arm,
//! simulation, excitation: `params::FIELDS`; controller:
//! `control::CONTROL_FIELDS`) is accepted and refused alike by the page's
//! parsing (`Setup::from_text`, `Setting::parse`, which the form's fields and
//! the URL query call) and by the `flexarm` command line, over each
//! table's edges, with the one wording
//! `<name> (<unit>) must be a number in <lo>..=<hi>, got '<text>'`; so is
//! every setting of identification (lags: `ident::settings::LAG_FIELDS`;
//! MLP and RBF: `MLP_FIELDS`, `NEURONS`, `RBF_FIELDS`; GA:
//! `ga::settings::GA_FIELDS`, `BOUNDS`; the data options: `DATA_FIELDS`), by
//! the engine's `*_from_text` (the one reader of that text) and by
//! `flexarm identify`; and the sweep's counts (`sweep::SWEEP_FIELDS`), by
//! `SweepPlan::new` and `flexarm sweep`.

use std::process::Command;

use flexarm::engine::control::forms::control_from_text;
use flexarm::engine::control::{CONTROL_FIELDS, ControlConfig};
use flexarm::engine::core::settings::{Setting, SettingError, num};
use flexarm::engine::ga::ArxGaConfig;
use flexarm::engine::ga::forms::ga_from_text;
use flexarm::engine::ga::settings::{BOUNDS, GA_FIELDS};
use flexarm::engine::ident::forms::{mlp_from_text, rbf_from_text};
use flexarm::engine::ident::settings::{
    DATA_FIELDS, LAG_FIELDS, MLP_FIELDS, NETWORK_SEED, NEURONS, RBF_FIELDS, lags_from_text,
};
use flexarm::engine::ident::{MlpConfig, RbfConfig};
use flexarm::engine::signal::ExcitationKind;
use flexarm::engine::sim::params::{FIELDS, Setup};
use flexarm::engine::sweep::{SWEEP_FIELDS, SweepPlan, SweepText};

/// Texts at and beyond the edges of `s`, with whether they are valid.
fn edges(s: &Setting) -> Vec<(String, bool)> {
    let step = |v: f64| (v.abs() * 1e-9).max(1e-12);
    let mut out = vec![
        (format!("{}", s.min), true),
        (format!(" {} ", s.min), true),
        (format!("{}", s.min - step(s.min)), false),
        ("abc".into(), false),
        ("NaN".into(), false),
        ("inf".into(), false),
        ("1e999".into(), false),
        (String::new(), false),
    ];
    if s.max.is_finite() {
        out.push((format!("{}", s.max), true));
        out.push((format!("{}", s.max + step(s.max)), false));
    }
    if s.integer {
        out.push((format!("{}", s.min + 0.5), false));
    }
    out
}

/// The one wording, written out here so that a drift in any parser shows.
fn wording(s: &Setting, text: &str) -> String {
    let name = if s.unit.is_empty() {
        s.label.to_lowercase()
    } else {
        format!("{} ({})", s.label.to_lowercase(), s.unit)
    };
    let kind = if s.integer {
        "a whole number"
    } else {
        "a number"
    };
    format!(
        "{name} must be {kind} in {}..={}, got '{}'",
        num(s.min),
        num(s.max),
        text.trim()
    )
}

fn flexarm(args: &[String]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// What the CLI prints for the page's refusals: one `--key: message` line
/// each, after the program's name.
fn cli_stderr(errors: &[SettingError]) -> String {
    let lines: Vec<String> = errors
        .iter()
        .map(|e| format!("--{}: {}", e.key, e.message))
        .collect();
    format!("flexarm: {}\n", lines.join("\n"))
}

/// The refusals of `key` among a form's.
fn own_errors<T>(page: &Result<T, Vec<SettingError>>, key: &str) -> Vec<SettingError> {
    match page {
        Ok(_) => Vec::new(),
        Err(es) => es.iter().filter(|e| e.key == key).cloned().collect(),
    }
}

#[test]
fn form_fields_parse_alike_on_the_page_and_the_command_line() {
    let mut cases = 0;
    for s in FIELDS {
        for (text, valid) in edges(s) {
            // Page side: the form's memo (and the URL query, which writes
            // the same raw text) calls Setup::from_text; the CLI gets the
            // same texts as options, on a short run.
            let mut texts = vec![(s.key, text.clone())];
            if s.key != "duration" {
                texts.push(("duration", "0.01".into()));
            }
            let page = Setup::from_text(
                |k| {
                    texts
                        .iter()
                        .find(|(key, _)| *key == k)
                        .map(|(_, t)| t.clone())
                },
                ExcitationKind::Prbs,
            );
            let own = own_errors(&page, s.key);
            if valid {
                // A cross-field limit may still apply (a sample period of
                // 1 s beyond a 0.01 s run), never the field's own range.
                let range = wording(s, &text);
                assert!(
                    own.iter().all(|e| e.message != range),
                    "{} = {text:?} refused: {own:?}",
                    s.key
                );
                assert_eq!(s.parse(&text).ok(), text.trim().parse().ok());
            } else {
                assert_eq!(own.len(), 1, "{} = {text:?}", s.key);
                assert_eq!(own[0].message, wording(s, &text), "{} = {text:?}", s.key);
                assert_eq!(s.parse(&text).unwrap_err().message, own[0].message);
            }
            let mut args = vec!["simulate".to_string(), "--out".into(), "/dev/null".into()];
            args.extend(texts.iter().map(|(k, t)| format!("--{k}={t}")));
            let (ok, stderr) = flexarm(&args);
            assert_eq!(ok, page.is_ok(), "{args:?}: {stderr}");
            if let Err(errors) = &page {
                assert_eq!(stderr, cli_stderr(errors), "{args:?}");
            }
            cases += 1;
        }
    }
    assert!(cases > 15 * 9, "{cases}");
}

#[test]
fn controller_settings_parse_alike_on_the_page_and_the_command_line() {
    for s in CONTROL_FIELDS {
        if s.key == "sample-period" {
            // The record period is the SIM option --sample-period on the
            // command line (checked above), with the same range.
            let sim = FIELDS.iter().find(|f| f.key == "sample-period").unwrap();
            assert_eq!((s.min, s.max, s.integer), (sim.min, sim.max, sim.integer));
            continue;
        }
        for (text, valid) in edges(s) {
            // Blank is the optional shaper frequency's analytic default on
            // both sides (the page's empty field, the CLI's empty option).
            let valid = valid || (s.key == "shaper-frequency" && text.trim().is_empty());
            // Page side: the Control section reads its fields (each
            // NumberSetting::of this row) through the engine's form.
            let given = |k: &str| (k == s.key).then(|| text.clone());
            let page = control_from_text(&given, &ControlConfig::default());
            assert_eq!(page.is_ok(), valid, "{} = {text:?}: {page:?}", s.key);
            if let Err(e) = &page {
                assert_eq!(e.len(), 1, "{} = {text:?}", s.key);
                assert_eq!(e[0].message, wording(s, &text));
                assert_eq!(s.parse(&text).unwrap_err().message, e[0].message);
            }
            let args = vec![
                "control".to_string(),
                "--duration=0.05".into(),
                "--out".into(),
                "/dev/null".into(),
                "--figures".into(),
                "/dev/null".into(),
                format!("--{}={text}", s.key),
            ];
            let (_, stderr) = flexarm(&args);
            let line = format!("--{}: {}", s.key, wording(s, &text));
            if valid {
                assert!(
                    !stderr.contains(&format!("--{}: ", s.key)),
                    "{args:?}: {stderr}"
                );
            } else {
                assert!(
                    stderr
                        .lines()
                        .any(|l| l.trim_start_matches("flexarm: ") == line),
                    "{args:?}: expected {line:?} in {stderr}"
                );
            }
        }
    }
}

/// One setting of the identification tables, as the page and the CLI set it.
struct IdentCase {
    table: &'static str,
    row: &'static Setting,
    /// `flexarm identify --method`.
    method: &'static str,
}

/// Every row of the lags, MLP, RBF and GA tables with the method it
/// configures (the lags and the seed of `ls` too).
fn ident_cases() -> Vec<IdentCase> {
    let mut cases = Vec::new();
    let mut add = |table, rows: &'static [Setting], method| {
        cases.extend(rows.iter().map(|row| IdentCase { table, row, method }));
    };
    add("lags", LAG_FIELDS, "ls");
    add("lags", LAG_FIELDS, "mlp");
    add("neurons", &NEURONS, "mlp");
    add("mlp", MLP_FIELDS, "mlp");
    add("rbf", RBF_FIELDS, "rbf");
    add("ga", GA_FIELDS, "ga");
    add("bounds", &BOUNDS, "ga");
    add("data", DATA_FIELDS, "ls");
    add("data", DATA_FIELDS, "mlp");
    cases
}

/// The option text of `c` for a field text: the neurons of layer i go into
/// `--hidden` beside 5-neuron layers, a bound into `--bounds` beside the
/// other end of the range.
fn option_text(c: &IdentCase, text: &str) -> String {
    match c.table {
        "neurons" => {
            let i = NEURONS.iter().position(|r| std::ptr::eq(r, c.row)).unwrap();
            let mut layers = vec!["5".to_string(); i];
            layers.push(text.to_string());
            layers.join(",")
        }
        "bounds" if c.row.label == "Lower bound" => format!("{text},{}", BOUNDS[1].max),
        "bounds" => format!("{},{text}", BOUNDS[0].min),
        _ => text.to_string(),
    }
}

/// The page's side: the NN and GA fields are `NumberSetting::of(row)`, whose
/// check is the row's `parse`; read here through the engine's `*_from_text`
/// (the rows' `parse` plus the cross-field limits), the only text given.
fn page_errors(c: &IdentCase, key: &'static str, text: &str) -> Vec<SettingError> {
    let t = |k: &str| (k == key).then(|| text.to_string());
    let errors = match c.method {
        // The page's "Estimation fraction" is NumberSetting::of its row and
        // "Import sample period (s)" its row's parse: both Setting::parse.
        _ if c.table == "data" => c.row.parse(text).err().map(|e| vec![e]),
        "mlp" => mlp_from_text(&t, &MlpConfig::default()).err(),
        "rbf" => rbf_from_text(&t, &RbfConfig::default()).err(),
        "ga" => ga_from_text(&t, &ArxGaConfig::default()).err(),
        _ => match key {
            "seed" => NETWORK_SEED.parse(text).err().map(|e| vec![e]),
            _ => lags_from_text(&t).err(),
        },
    };
    errors.unwrap_or_default()
}

#[test]
fn identification_settings_parse_alike_on_the_page_and_the_command_line() {
    let missing = std::env::temp_dir().join("flexarm-settings-no-such-file.csv");
    let mut cases = 0;
    for c in ident_cases() {
        let key = c.row.key;
        assert!(c.row.max.is_finite(), "{}: a bounded range", key);
        for (text, valid) in edges(c.row) {
            let option = option_text(&c, &text);
            let page = page_errors(&c, key, &option);
            let range = wording(c.row, &text);
            if valid {
                // A cross-field limit may still apply (ny = nu = 0, a lower
                // bound at the top of the range), never the row's own range.
                assert!(
                    page.iter().all(|e| e.message != range),
                    "{key} = {text:?} ({}) refused: {page:?}",
                    c.method
                );
            } else {
                assert_eq!(page.len(), 1, "{key} = {text:?} ({}): {page:?}", c.method);
                assert_eq!(
                    (page[0].key, page[0].message.as_str()),
                    (key, range.as_str())
                );
            }
            // The CLI checks the options before it reads the data file (here
            // one that does not exist): a valid value gets as far as that.
            let (ok, stderr) = flexarm(&[
                "identify".into(),
                "--data".into(),
                missing.to_string_lossy().into_owned(),
                "--output".into(),
                "y".into(),
                "--method".into(),
                c.method.into(),
                format!("--{key}={option}"),
            ]);
            assert!(!ok);
            if page.is_empty() {
                assert!(
                    stderr.starts_with("flexarm: option '--data': cannot read"),
                    "--{key}={option:?} ({}): {stderr}",
                    c.method
                );
            } else {
                assert_eq!(
                    stderr,
                    cli_stderr(&page),
                    "--{key}={option:?} ({})",
                    c.method
                );
            }
            cases += 1;
        }
    }
    assert!(cases > 30 * 9, "{cases}");
}

#[test]
fn sweep_settings_parse_alike_on_the_page_and_the_command_line() {
    let base = Setup::default();
    for s in SWEEP_FIELDS {
        for (text, valid) in edges(s) {
            // An empty count of modes is its default on both sides.
            let valid = valid || (s.key == "modes" && text.trim().is_empty());
            // Page side: the Sweep section's memo calls SweepPlan::new with
            // its fields' text; short runs keep a wide sweep cheap.
            let mut sweep = SweepText {
                param: "payload".into(),
                from: "0".into(),
                to: "0.1".into(),
                steps: "3".into(),
                modes: String::new(),
            };
            match s.key {
                "steps" => sweep.steps = text.clone(),
                "modes" => sweep.modes = text.clone(),
                key => panic!("a sweep row the test does not set: {key}"),
            }
            let mut short = base;
            short.sim.duration = 0.05;
            let page = SweepPlan::new(&short, &sweep);
            let own = own_errors(&page, s.key);
            if valid {
                assert!(own.is_empty(), "{} = {text:?} refused: {own:?}", s.key);
            } else {
                assert_eq!(own.len(), 1, "{} = {text:?}", s.key);
                assert_eq!(own[0].message, wording(s, &text), "{} = {text:?}", s.key);
            }
            let args = vec![
                "sweep".to_string(),
                "--duration=0.05".into(),
                "--out".into(),
                "/dev/null".into(),
                "--param=payload".into(),
                "--from=0".into(),
                "--to=0.1".into(),
                format!("--steps={}", sweep.steps),
                format!("--modes={}", sweep.modes),
            ];
            let (ok, stderr) = flexarm(&args);
            assert_eq!(ok, page.is_ok(), "{args:?}: {stderr}");
            if let Err(errors) = &page {
                assert_eq!(stderr, cli_stderr(errors), "{args:?}");
            }
        }
    }
}
