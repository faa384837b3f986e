//! CSV integration tests: the exact round trip, names that need quotes,
//! every class of malformed file refused at the right line, the tolerated
//! variants (CRLF, BOM, spaces, blank lines, an offset time), and no panic
//! on arbitrary input.

use flexarm::engine::data::{CsvError, DataSet, ImportOptions, MIN_ROWS, SIGNALS};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

// ---------------------------------------------------------------- CSV

fn sample_set(rows: usize, seed: u64) -> DataSet {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let columns = SIGNALS
        .iter()
        .enumerate()
        .map(|(j, _)| {
            (0..rows)
                .map(|_| match j % 3 {
                    // Any finite f64 from random bits: subnormals, huge, -0 …
                    0 => loop {
                        let v = f64::from_bits(rng.random::<u64>());
                        if v.is_finite() {
                            break v;
                        }
                    },
                    1 => rng.random_range(-1.0..1.0) * 1e-3,
                    _ => rng.random::<f64>(),
                })
                .collect()
        })
        .collect();
    DataSet {
        names: SIGNALS.iter().map(|s| s.to_string()).collect(),
        columns,
        sample_period: [1e-3, 0.00037, 1.0 / 3.0, 2.5e-4][seed as usize % 4],
        source: "test".into(),
        name: "test".into(),
        prepared: String::new(),
    }
}

#[test]
fn csv_round_trip_is_bit_exact() {
    for seed in 0..8 {
        let d = sample_set(200 + seed as usize, seed);
        let text = d.to_csv();
        assert!(text.starts_with(
            "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration\n0,"
        ));
        assert!(!text.contains('\r'));
        let back = DataSet::from_csv(&text, &ImportOptions::default()).unwrap();
        assert_eq!(back.names, d.names);
        assert_eq!(
            back.sample_period.to_bits(),
            d.sample_period.to_bits(),
            "seed {seed}"
        );
        for (a, b) in back.columns.iter().zip(&d.columns) {
            assert_eq!(a.len(), b.len());
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        // Re-export is byte-identical.
        assert_eq!(back.to_csv(), text);
    }
}

#[test]
fn csv_names_needing_quotes_round_trip() {
    let mut d = sample_set(12, 1);
    d.names = vec!["a,b", "say \"hi\"", "x", "y", "z", "u", "v", "w"]
        .into_iter()
        .map(String::from)
        .collect();
    let back = DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap();
    assert_eq!(back.names, d.names);
}

/// A valid file: header `t,u,y`, `rows` rows at Δt = 0.01 s.
fn valid_file(rows: usize) -> String {
    let mut s = String::from("t,u,y\n");
    for k in 0..rows {
        s.push_str(&format!(
            "{},{},{}\n",
            k as f64 / 100.0,
            (k as f64).sin(),
            k as f64 * 0.5
        ));
    }
    s
}

fn refuse(text: &str, opts: &ImportOptions) -> CsvError {
    match DataSet::from_csv(text, opts) {
        Ok(d) => panic!("accepted: {d:?}\n{text}"),
        Err(e) => e,
    }
}

fn refuse_default(text: &str) -> CsvError {
    refuse(text, &ImportOptions::default())
}

/// Replaces line `line` (1-based) of `text`.
fn with_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn csv_refuses_each_malformed_class_at_the_right_line() {
    let good = valid_file(20);
    assert!(DataSet::from_csv(&good, &ImportOptions::default()).is_ok());

    // Whole-file problems: line 0.
    for (text, needle) in [
        ("", "file is empty"),
        (" \n\r\n  \n", "file is empty"),
        ("\u{feff}", "file is empty"),
        ("t,u,y\n", "no data rows"),
        ("t,u,y\n\n", "no data rows"),
    ] {
        let e = refuse_default(text);
        assert_eq!(e.line, 0, "{text:?}: {e}");
        assert!(e.reason.contains(needle), "{text:?}: {e}");
    }
    let e = refuse_default(&valid_file(MIN_ROWS - 1));
    assert_eq!(
        (e.line, e.to_string()),
        (0, "only 9 data rows; at least 10 are needed".into())
    );
    assert!(DataSet::from_csv(&valid_file(MIN_ROWS), &ImportOptions::default()).is_ok());

    let small = ImportOptions {
        max_bytes: 100,
        ..ImportOptions::default()
    };
    let e = refuse(&good, &small);
    assert_eq!(e.line, 0);
    assert!(e.reason.contains("more than the limit of 100 bytes"), "{e}");
    let few = ImportOptions {
        max_rows: 15,
        ..ImportOptions::default()
    };
    let e = refuse(&good, &few);
    assert_eq!(
        (e.line, e.reason.as_str()),
        (0, "more than 15 data rows (the limit)")
    );

    // Missing columns.
    let no_t = good.replace("t,u,y", "time,u,y");
    // ("time" is then just another numeric column: three data columns.)
    let e = refuse_default(&no_t);
    assert_eq!(
        (e.line, e.reason.as_str()),
        (0, "no 't' column: give the sample period in seconds")
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = ImportOptions {
            sample_period: Some(bad),
            ..ImportOptions::default()
        };
        let e = refuse(&no_t, &opts);
        assert_eq!(e.line, 0);
        assert!(
            e.reason
                .starts_with("sample period must be a positive finite number of seconds")
        );
    }
    let opts = ImportOptions {
        sample_period: Some(0.02),
        ..ImportOptions::default()
    };
    let d = DataSet::from_csv(&no_t, &opts).unwrap();
    assert_eq!((d.names.len(), d.sample_period), (3, 0.02));
    let one_output: String = good
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let e = refuse_default(&one_output);
    assert_eq!(e.line, 1, "{e}");
    assert!(
        e.reason
            .starts_with("needs at least two numeric columns besides 't'"),
        "{e}"
    );

    // Header problems: line 1 (line 3 after two blank lines).
    let e = refuse_default(&good.replace("t,u,y", "t,u,u"));
    assert_eq!(
        e.to_string(),
        "line 1: duplicate column name 'u' (columns 2 and 3)"
    );
    let e = refuse_default(&good.replace("t,u,y", "t,,y"));
    assert_eq!(e.to_string(), "line 1: column 2 has no name");
    let e = refuse_default(
        &good
            .lines()
            .skip(1)
            .map(|l| format!("{l}\n"))
            .collect::<String>(),
    );
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("header"), "{e}");
    let e = refuse_default(&format!("\n\n{}", good.replace("t,u,y", "t,y,y")));
    assert_eq!(e.line, 3, "{e}");

    // Bad values: the line of the row (header is line 1, row k is line k+2).
    let e = refuse_default(&with_line(&good, 7, "0.05,abc,2.5"));
    assert_eq!(e.to_string(), "line 7: column 'u' is not a number: 'abc'");
    let e = refuse_default(&with_line(&good, 9, "0.07,0.1,NaN"));
    assert_eq!(
        e.to_string(),
        "line 9: column 'y' is not a finite number: 'NaN'"
    );
    let e = refuse_default(&with_line(&good, 4, "0.02,-inf,1"));
    assert_eq!(
        e.to_string(),
        "line 4: column 'u' is not a finite number: '-inf'"
    );
    let e = refuse_default(&with_line(&good, 12, "0.1,,5"));
    assert_eq!(e.to_string(), "line 12: column 'u' is empty");
    let e = refuse_default(&with_line(&good, 12, "x,0.1,5"));
    assert_eq!(e.to_string(), "line 12: column 't' is not a number: 'x'");
    // The earliest bad line wins across columns.
    let two = with_line(&with_line(&good, 10, "0.08,oops,4"), 6, "0.04,0.2,bad");
    assert_eq!(refuse_default(&two).line, 6);
    // Long junk is cut in the message.
    let junk = "z".repeat(500);
    let e = refuse_default(&with_line(&good, 5, &format!("0.03,{junk},1")));
    assert!(e.reason.len() < 100, "{e}");

    // Ragged rows.
    let e = refuse_default(&with_line(&good, 8, "0.06,1"));
    assert_eq!(
        e.to_string(),
        "line 8: expected 3 fields as in the header, found 2"
    );
    let e = refuse_default(&with_line(&good, 5, "0.03,1,5,2"));
    assert!(
        e.to_string()
            .starts_with("line 5: expected 3 fields as in the header, found 4")
    );
    assert!(e.reason.contains("decimal separator"), "{e}");

    // Time column.
    let e = refuse_default(&with_line(&good, 6, "0.02,1,1"));
    assert_eq!(e.line, 6);
    assert!(e.reason.starts_with("t is not strictly increasing"), "{e}");
    let e = refuse_default(&with_line(&good, 10, "0.07,1,1"));
    assert_eq!(e.line, 10, "{e}"); // repeated time: not increasing
    // A missing sample (0.13 jumps to 0.15).
    let gap: String = good
        .lines()
        .filter(|l| !l.starts_with("0.14,"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = refuse_default(&gap);
    assert_eq!(e.line, 16, "{e}");
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");
    // At full printed precision the tolerance is 1e-6 of a step: a shift of
    // one sample by 1e-4·Δt is refused at its line, by 1e-7·Δt accepted.
    let dt = 0.00037;
    let jittered = |rel: f64| -> String {
        std::iter::once("t,u,y\n".to_string())
            .chain((0..30).map(|k| {
                let t = k as f64 * dt + if k == 11 { rel * dt } else { 0.0 };
                format!("{t},{k},1\n")
            }))
            .collect()
    };
    let e = refuse_default(&jittered(1e-4));
    assert_eq!(e.line, 13, "{e}");
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");
    assert!(DataSet::from_csv(&jittered(1e-7), &ImportOptions::default()).is_ok());
}

#[test]
fn csv_accepts_crlf_bom_spaces_blank_lines_and_offset_time() {
    let good = valid_file(15);
    let reference = DataSet::from_csv(&good, &ImportOptions::default()).unwrap();
    let crlf = good.replace('\n', "\r\n");
    let spaced: String = good
        .lines()
        .map(|l| format!("  {}  \n", l.replace(',', " , ")))
        .collect();
    let variants = [
        crlf.clone(),
        format!("\u{feff}{good}"),
        spaced,
        good.trim_end().to_string(), // no trailing newline
        good.replace("t,u,y\n", "t,u,y\n\n") + "\n\n   \n",
    ];
    for v in &variants {
        let d = DataSet::from_csv(v, &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{e}\n{v:?}"));
        assert_eq!(d.names, reference.names);
        assert_eq!(d.columns, reference.columns);
        assert_eq!(d.sample_period, reference.sample_period);
    }
    // Line numbers stay right with CRLF.
    let e = refuse_default(&with_line(&good, 7, "0.05,abc,2.5").replace('\n', "\r\n"));
    assert_eq!(e.line, 7, "{e}");

    // t may start anywhere; the period is derived.
    let shifted: String = std::iter::once("t,u,y\n".to_string())
        .chain((0..20).map(|k| format!("{},{k},1\n", 5.0 + k as f64 * 0.25)))
        .collect();
    let d = DataSet::from_csv(&shifted, &ImportOptions::default()).unwrap();
    assert_eq!(d.sample_period, 0.25);
    assert!(d.source.contains("t started at 5 s"), "{}", d.source);

    // A column without any number is ignored and named in the source.
    let labelled: String = good
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("{l},note\n")
            } else {
                format!("{l},ok\n")
            }
        })
        .collect();
    let d = DataSet::from_csv(&labelled, &ImportOptions::default()).unwrap();
    assert_eq!(d.names, ["u", "y"]);
    assert!(d.source.contains("note"), "{}", d.source);

    // A period of 1/3 ms printed to 6 decimals (1 µs) is uniform within its
    // printed precision; printed to 4 decimals (0.1 ms = 0.3 Δt) it is not.
    let printed = |decimals: usize| -> String {
        std::iter::once("t,u,y\n".to_string())
            .chain((0..50).map(|k| format!("{:.*},{k},2\n", decimals, k as f64 / 3000.0)))
            .collect()
    };
    let d = DataSet::from_csv(&printed(6), &ImportOptions::default()).unwrap();
    // Mean step: the last t is off by at most 0.5 µs, spread over 49 steps.
    let bound = 0.5e-6 / 49.0 * 3000.0;
    assert!(
        (d.sample_period * 3000.0 - 1.0).abs() <= bound,
        "{}",
        d.sample_period
    );
    let e = refuse_default(&printed(4));
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");

    // A user sample period does not override a t column.
    let opts = ImportOptions {
        sample_period: Some(1.0),
        ..ImportOptions::default()
    };
    assert_eq!(DataSet::from_csv(&good, &opts).unwrap().sample_period, 0.01);
}

/// Invariants of anything the importer accepts.
fn check_accepted(d: &DataSet) {
    assert!(d.columns.len() >= 2 && d.columns.len() == d.names.len());
    assert!(d.len() >= MIN_ROWS);
    assert!(
        d.columns
            .iter()
            .all(|c| c.len() == d.len() && c.iter().all(|v| v.is_finite()))
    );
    assert!(d.sample_period.is_finite() && d.sample_period > 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn from_csv_never_panics_on_arbitrary_text(s in "\\PC{0,300}") {
        if let Ok(d) = DataSet::from_csv(&s, &ImportOptions::default()) {
            check_accepted(&d);
        }
    }

    #[test]
    fn from_csv_never_panics_on_csv_like_text(s in "[t0-9,.e\\-+\" \r\nnaifNI\u{feff}]{0,400}") {
        if let Ok(d) = DataSet::from_csv(&s, &ImportOptions::default()) {
            check_accepted(&d);
        }
    }

    #[test]
    fn from_csv_never_panics_on_mutated_valid_files(
        edits in proptest::collection::vec((0usize..10_000, 0u8..3, "[0-9,.e\\-\" \r\nat]"), 1..6),
        rows in 8usize..16,
    ) {
        let mut chars: Vec<char> = valid_file(rows).chars().collect();
        for (pos, kind, c) in edits {
            let c = c.chars().next().unwrap_or(',');
            let at = pos % (chars.len() + 1);
            match kind {
                0 => chars.insert(at, c),
                1 if at < chars.len() => { chars.remove(at); }
                _ if at < chars.len() => chars[at] = c,
                _ => chars.push(c),
            }
        }
        let text: String = chars.into_iter().collect();
        for opts in [ImportOptions::default(), ImportOptions { sample_period: Some(0.01), max_rows: 12, ..ImportOptions::default() }] {
            match DataSet::from_csv(&text, &opts) {
                Ok(d) => check_accepted(&d),
                Err(e) => prop_assert!(!e.reason.is_empty()),
            }
        }
    }

    #[test]
    fn csv_round_trip_random_values(
        values in proptest::collection::vec(proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO, 20..60),
        period in 1e-6f64..10.0,
    ) {
        let half = values.len() / 2;
        let d = DataSet {
            names: vec!["torque".into(), "end_acceleration".into()],
            columns: vec![values[..half].to_vec(), values[half..2 * half].to_vec()],
            sample_period: period,
            source: String::new(),
            name: String::new(),
            prepared: String::new(),
        };
        let back = DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap();
        prop_assert_eq!(back.sample_period.to_bits(), period.to_bits());
        for (a, b) in back.columns.iter().zip(&d.columns) {
            prop_assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
    }
}
