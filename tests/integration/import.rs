//! Importing measured data in the archive format (docs/interfaces.md §2.3):
//! headerless numeric tables, whitespace/tab/comma/semicolon separated, a
//! decimal comma with `;`, columns `column1`, `column2`, …, the sample
//! period from the user; and `;`-separated CSV with a header.
//!
//! The DaISy robot-arm file itself is not in the repository: the tests here
//! write files in its exact layout (two columns, leading spaces, a tab after
//! each number, scientific notation, CRLF, no header). The `#[ignore]` test
//! at the end reads the real file from env `FLEXARM_DAISY` (default
//! `~/.cache/flexarm-data/robot_arm.dat`): `cargo test --test integration
//! import:: -- --ignored`.

use std::path::PathBuf;
use std::process::Command;

use flexarm::engine::data::{CsvError, DataSet, ImportOptions, MIN_ROWS};

/// A known ARX system `y(t) = 1.5 y(t-1) - 0.7 y(t-2) + 0.4 u(t-1) + 0.2 u(t-2)`
/// under a deterministic binary input, `n` samples: (u, y).
fn arx_record(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut state: u32 = 12345;
    let u: Vec<f64> = (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            if state & 1 == 0 { 0.3 } else { -0.3 }
        })
        .collect();
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] = 1.5 * y[t - 1] - 0.7 * y[t - 2] + 0.4 * u[t - 1] + 0.2 * u[t - 2];
    }
    (u, y)
}

/// Formats like the DaISy archive: `   2.2183165e-01\t  -1.7703630e-01\t\r\n`.
fn daisy_number(v: f64) -> String {
    let s = format!("{v:.7e}");
    // Rust writes e-1 where the archive writes e-01.
    let (m, e) = s.split_once('e').unwrap();
    let (sign, digits) = match e.strip_prefix('-') {
        Some(d) => ('-', d),
        None => ('+', e),
    };
    format!("{m:>15}e{sign}{digits:0>2}")
}

fn daisy_text(u: &[f64], y: &[f64]) -> String {
    u.iter()
        .zip(y)
        .map(|(a, b)| format!("{}\t{}\t\r\n", daisy_number(*a), daisy_number(*b)))
        .collect()
}

fn with_period(p: f64) -> ImportOptions {
    ImportOptions {
        sample_period: Some(p),
        ..ImportOptions::default()
    }
}

fn refuse(text: &str, opts: &ImportOptions) -> CsvError {
    match DataSet::from_csv(text, opts) {
        Ok(d) => panic!("accepted {} rows × {:?}\n{text}", d.len(), d.names),
        Err(e) => e,
    }
}

#[test]
fn daisy_layout_imports_as_is_with_the_given_period() {
    let (u, y) = arx_record(1024);
    let text = daisy_text(&u, &y);
    assert!(text.starts_with("   "), "{}", &text[..40]);
    let d = DataSet::from_csv(&text, &with_period(0.1)).unwrap();
    assert_eq!(d.names, ["column1", "column2"]);
    assert_eq!(d.len(), 1024);
    assert_eq!(d.sample_period, 0.1);
    // Every value is the number printed on its line, bit for bit.
    for (k, line) in text.lines().enumerate() {
        let mut f = line.split_whitespace();
        let a: f64 = f.next().unwrap().parse().unwrap();
        let b: f64 = f.next().unwrap().parse().unwrap();
        assert_eq!(d.columns[0][k].to_bits(), a.to_bits(), "row {k}");
        assert_eq!(d.columns[1][k].to_bits(), b.to_bits(), "row {k}");
    }
    assert!(d.source.contains("without header"), "{}", d.source);
}

#[test]
fn every_separator_reads_the_same_numbers() {
    let (u, y) = arx_record(40);
    let reference = vec![u.clone(), y.clone()];
    let join = |sep: &str, comma: bool| -> String {
        u.iter()
            .zip(&y)
            .map(|(a, b)| {
                let (a, b) = (format!("{a:e}"), format!("{b:e}"));
                let (a, b) = if comma {
                    (a.replace('.', ","), b.replace('.', ","))
                } else {
                    (a, b)
                };
                format!("{a}{sep}{b}\n")
            })
            .collect()
    };
    for (name, text) in [
        ("spaces", join("   ", false)),
        ("tab", join("\t", false)),
        ("comma", join(",", false)),
        ("comma and space", join(", ", false)),
        ("semicolon", join(";", false)),
        ("semicolon, decimal comma", join(" ; ", true)),
    ] {
        let d =
            DataSet::from_csv(&text, &with_period(0.5)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(d.names, ["column1", "column2"], "{name}");
        assert_eq!(d.columns, reference, "{name}");
    }
    // A BOM, blank lines and LF or CR line ends change nothing.
    let text = format!("\u{feff}\n{}\n\n", join("\t", false).replace('\n', "\r"));
    let d = DataSet::from_csv(&text, &with_period(0.5)).unwrap();
    assert_eq!(d.columns, reference);
}

#[test]
fn semicolon_csv_with_header_and_decimal_comma() {
    let mut text = String::from("t;torque;hub_angle\r\n");
    for k in 0..20 {
        text.push_str(&format!("{};{};-{},5\r\n", k as f64 * 0.25, k, k).replace('.', ","));
    }
    let d = DataSet::from_csv(&text, &ImportOptions::default()).unwrap();
    assert_eq!(d.names, ["torque", "hub_angle"]);
    assert_eq!(d.sample_period, 0.25);
    assert_eq!(d.columns[1][3], -3.5);
    // Our own export (',' and '.') still reads as before.
    let back = DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap();
    assert_eq!(back.columns, d.columns);
}

#[test]
fn malformed_tables_are_refused_with_line_and_reason() {
    let (u, y) = arx_record(30);
    let good = daisy_text(&u, &y);
    let opts = with_period(0.01);
    let replace_line = |n: usize, new: &str| -> String {
        good.lines()
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == n {
                    format!("{new}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect()
    };

    // No period: nothing is guessed.
    let e = refuse(&good, &ImportOptions::default());
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("not a header"), "{e}");
    assert!(e.reason.contains("sample period in seconds"), "{e}");
    assert!(e.reason.contains("column1…column2"), "{e}");
    for bad in [0.0, -1.0, f64::NAN] {
        let e = refuse(&good, &with_period(bad));
        assert!(
            e.reason.starts_with("sample period must be a positive"),
            "{e}"
        );
    }

    let cases = [
        (
            7,
            "   1.0e-01\t  2.0e-01\t 3.0e-01",
            "line 7: expected 2 fields as on line 1, found 3",
        ),
        (
            9,
            "   1.0e-01",
            "line 9: expected 2 fields as on line 1, found 1",
        ),
        (
            4,
            "   1.0e-01\t  abc",
            "line 4: column 'column2' is not a number: 'abc'",
        ),
        (
            12,
            "   NaN\t  1",
            "line 12: column 'column1' is not a finite number: 'NaN'",
        ),
        (
            5,
            "   1.2.3\t  1",
            "line 5: column 'column1' is not a number: '1.2.3'",
        ),
    ];
    for (line, text, message) in cases {
        let e = refuse(&replace_line(line, text), &opts);
        assert_eq!(e.to_string(), message);
    }
    // A decimal comma outside ';' files is refused with the hint.
    let e = refuse(&replace_line(6, "1,5\t2"), &opts);
    assert_eq!(e.line, 6);
    assert!(
        e.reason.contains("decimal comma is read only in ';'"),
        "{e}"
    );
    // Comma separated: an empty field.
    let csv: String = (0..20).map(|k| format!("{k},{k}\n")).collect::<String>() + "3,\n";
    assert_eq!(
        refuse(&csv, &opts).to_string(),
        "line 21: column 'column2' is empty"
    );
    // One column, too few rows, too many rows.
    let one: String = (0..20).map(|k| format!("{k}\n")).collect();
    let e = refuse(&one, &opts);
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("at least two columns"), "{e}");
    let few: String = good
        .lines()
        .take(MIN_ROWS - 1)
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        refuse(&few, &opts).to_string(),
        format!(
            "only {} data rows; at least {MIN_ROWS} are needed",
            MIN_ROWS - 1
        )
    );
    let small = ImportOptions {
        max_rows: 20,
        ..opts.clone()
    };
    assert_eq!(
        refuse(&good, &small).reason,
        "more than 20 data rows (the limit)"
    );
    // Blank lines count: the bad line keeps its number.
    let spaced = format!("\n\n{}", replace_line(3, "x\t1"));
    assert_eq!(refuse(&spaced, &opts).line, 5);
    // A header separated by spaces is refused, not read as one name.
    let e = refuse(&format!("u y\n{good}"), &opts);
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("separated by spaces"), "{e}");
}

fn flexarm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexarm"))
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("flexarm-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The CLI reads the archive layout by column names and the given period,
/// and least squares recovers the known system from it.
#[test]
fn identify_reads_a_daisy_layout_table() {
    let (u, y) = arx_record(1024);
    let data = temp_file("arx.dat", &daisy_text(&u, &y));
    let model = data.with_extension("model.json");
    let run = |extra: &[&str]| {
        flexarm()
            .args(["identify", "--data"])
            .arg(&data)
            .args([
                "--input", "column1", "--output", "column2", "--method", "ls",
            ])
            .args(["--ny", "2", "--nu", "2"])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 1") && err.contains("sample period"),
        "{err}"
    );

    let model_arg = model.to_string_lossy().to_string();
    let out = run(&["--sample-period", "0.1", "--model-out", &model_arg]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["input"], "column1");
    assert_eq!(report["output"], "column2");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    // The model remembers the data set it was identified on.
    assert_eq!(m["meta"]["data_set"], "arx.dat");
    let coef = |key: &str| -> Vec<f64> {
        m["model"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    // Printed to 8 significant digits: the fit is exact to about that.
    for (got, want) in coef("a")
        .iter()
        .chain(&coef("b"))
        .zip([1.5, -0.7, 0.4, 0.2])
    {
        assert!((got - want).abs() < 1e-5, "{got} vs {want}");
    }
}

/// The real DaISy robot-arm file, as the archive ships it (not in the
/// repository). Run with `-- --ignored`; the path comes from `FLEXARM_DAISY`.
#[test]
#[ignore]
fn the_real_daisy_file_imports_as_is() {
    let path = std::env::var("FLEXARM_DAISY").unwrap_or_else(|_| {
        format!(
            "{}/.cache/flexarm-data/robot_arm.dat",
            std::env::var("HOME").unwrap_or_default()
        )
    });
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    // The .dat as shipped, or the converted .csv (header t,column1,column2).
    let d = DataSet::from_csv(&text, &with_period(1.0)).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(d.names, ["column1", "column2"], "{path}");
    assert_eq!(d.len(), 1024);
    assert_eq!(d.columns[0][0], 2.2183165e-01);
    assert_eq!(d.columns[1][0], -1.7703630e-01);
    assert!(d.columns.iter().flatten().all(|v| v.is_finite()));
}
