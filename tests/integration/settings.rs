//! One settings model: every setting of the engine's tables (arm,
//! simulation, excitation: `params::FIELDS`; controller:
//! `control::CONTROL_FIELDS`) is accepted and refused alike by the page's
//! parsing (`Setup::from_text`, `Setting::parse`, which the form's fields and
//! the URL query call) and by the `flexarm` command line, over each
//! table's edges, with the one wording
//! `<name> (<unit>) must be a number in <lo>..=<hi>, got '<text>'`.

use std::process::Command;

use flexarm::engine::control::CONTROL_FIELDS;
use flexarm::engine::params::{FIELDS, Setup};
use flexarm::engine::settings::{Setting, num};
use flexarm::engine::signal::ExcitationKind;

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
            let own: Vec<_> = page
                .as_ref()
                .err()
                .map(|es| es.iter().filter(|e| e.key == s.key).cloned().collect())
                .unwrap_or_default();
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
                let lines: Vec<String> = errors
                    .iter()
                    .map(|e| format!("--{}: {}", e.key, e.message))
                    .collect();
                assert_eq!(
                    stderr,
                    format!("flexarm: {}\n", lines.join("\n")),
                    "{args:?}"
                );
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
            // Page side: the Control section's fields are NumberSetting::of
            // this row, whose check is Setting::parse.
            let page = s.parse(&text);
            assert_eq!(page.is_ok(), valid, "{} = {text:?}: {page:?}", s.key);
            if let Err(e) = &page {
                assert_eq!(e.message, wording(s, &text));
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
