//! Data preparation through the command line: `flexarm prepare` writes the
//! engine's recipe applied to the file (with the `# prepared:` line, which
//! reads back), `flexarm identify --prepare` identifies on the same data as
//! a prepared file gives and records the recipe in the model file, and a
//! bad recipe is refused with its step before the data are read.

use crate::common::flexarm;
use flexarm::engine::data::prepare::Recipe;
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ident::ModelFile;
use std::path::{Path, PathBuf};

const RECIPE: &str = "remove mean; detrend; bandpass 0.5 60; decimate 2; delay 1";

fn simulated(dir: &Path) -> PathBuf {
    let path = dir.join("raw.csv");
    let p = path.to_str().expect("utf-8 path");
    let (ok, _, err) = flexarm(&["simulate", "--duration", "2", "--seed", "3", "--out", p]);
    assert!(ok, "simulate failed: {err}");
    path
}

/// A folder of its own for one test.
fn temp(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("flexarm-prepare-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn read(path: &Path) -> DataSet {
    let text = std::fs::read_to_string(path).expect("readable");
    DataSet::from_csv(&text, &ImportOptions::default()).expect("valid data")
}

#[test]
fn prepare_writes_the_recipe_applied_and_identify_prepares_alike() {
    let dir = temp("identify");
    let raw = simulated(&dir);
    let out = dir.join("prepared.csv");
    let (ok, _, err) = flexarm(&[
        "prepare",
        "--data",
        raw.to_str().unwrap(),
        "--prepare",
        RECIPE,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let want = Recipe::parse(RECIPE)
        .unwrap()
        .apply(&read(&raw), "torque")
        .unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text,
        want.to_csv(),
        "the file is the engine's recipe applied"
    );
    assert!(text.starts_with(&format!("# prepared: {RECIPE}\nt,torque,")));
    let back = read(&out);
    assert_eq!((back.prepared.as_str(), back.len()), (RECIPE, want.len()));
    assert_eq!(back.columns, want.columns);

    // identify --prepare on the raw file = identify on the prepared file.
    let run = |data: &Path, extra: &[&str], tag: &str| {
        let (model, report) = (
            dir.join(format!("{tag}.json")),
            dir.join(format!("{tag}-r.json")),
        );
        let mut args = vec![
            "identify",
            "--data",
            data.to_str().unwrap(),
            "--output",
            "end_deflection",
            "--method",
            "ls",
            "--model-out",
            model.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (ok, _, err) = flexarm(&args);
        assert!(ok, "{err}");
        let file = ModelFile::from_json(&std::fs::read_to_string(model).unwrap()).unwrap();
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap();
        (file, report)
    };
    let (direct, r1) = run(&raw, &["--prepare", RECIPE], "direct");
    let (from_file, r2) = run(&out, &[], "file");
    assert_eq!(direct.model, from_file.model);
    assert_eq!(r1["test"], r2["test"]);
    assert_eq!(direct.meta.prepared.as_deref(), Some(RECIPE));
    assert_eq!(from_file.meta.prepared.as_deref(), Some(RECIPE));
    assert_eq!(
        direct.meta.data_set.as_deref(),
        Some("raw.csv · mean removed · detrended · band-pass 0.5–60 Hz · ÷2 · delayed 1")
    );
    // A recipe on top of a prepared file is recorded after the file's.
    let (more, _) = run(&out, &["--prepare", "lowpass 20"], "more");
    assert_eq!(more.meta.prepared, Some(format!("{RECIPE}; lowpass 20")));
    // Unprepared data: no recipe in the model file.
    let (plain, _) = run(&raw, &[], "plain");
    assert_eq!(plain.meta.prepared, None);
}

#[test]
fn bad_recipes_are_refused_with_their_step() {
    let dir = temp("refusals");
    let raw = simulated(&dir);
    let raw = raw.to_str().unwrap();
    let cases = [
        (
            "detrend; decimate 1",
            "flexarm: option '--prepare': step 2 'decimate 1': decimation factor must be a whole number in 2..=100, got '1'\n",
        ),
        (
            "bandpass 1 150",
            // The simulated period is 0.005 s rounded to whole FD steps.
            "flexarm: option '--prepare': step 1 'bandpass 1 150': the high edge (Hz) must be below the Nyquist frequency of the data at this step, 97.7364 Hz, got 150\n",
        ),
        (
            "decimate 2; smooth",
            "flexarm: option '--prepare': step 2 'smooth': unknown step: use remove mean, detrend, bandpass F1 F2, lowpass F, highpass F, decimate Q or delay N\n",
        ),
    ];
    for (recipe, want) in cases {
        let (ok, _, err) = flexarm(&["prepare", "--data", raw, "--prepare", recipe]);
        assert!(!ok);
        assert_eq!(err, want);
    }
    // identify checks the recipe with its other options, before the data.
    let (ok, _, err) = flexarm(&[
        "identify",
        "--data",
        "/nonexistent.csv",
        "--output",
        "end_deflection",
        "--method",
        "ls",
        "--prepare",
        "delay 0",
    ]);
    assert!(!ok);
    assert_eq!(
        err,
        "flexarm: option '--prepare': step 1 'delay 0': output delay (samples) must be a whole number in 1..=10000, got '0'\n"
    );
}

/// A seeded record of `y(t) = 1.2 y(t-1) − 0.5 y(t-2) + 0.8 u(t-1) + 0.3 u(t-2) + e(t)`
/// from its own initial state (`y0`), `e` uniform noise.
fn record(n: usize, seed: u64, y0: f64) -> (Vec<f64>, Vec<f64>) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut y = vec![y0, 0.5 * y0];
    for t in 2..n {
        let e: f64 = rng.random_range(-0.05..0.05);
        y.push(1.2 * y[t - 1] - 0.5 * y[t - 2] + 0.8 * u[t - 1] + 0.3 * u[t - 2] + e);
    }
    (u, y)
}

#[test]
fn two_records_estimate_as_least_squares_on_their_stacked_regressors() {
    use flexarm::engine::ident::arx::{fit_least_squares, fit_least_squares_segments};
    use flexarm::engine::model::Lags;
    let lags = Lags::new(2, 2, 1);
    let (a, b) = (record(300, 1, 5.0), record(200, 2, -40.0));
    // The oracle: Φ built per record by hand (its first row at t = 2, where
    // every regressor exists in that record), stacked, solved by the normal
    // equations (nalgebra's Cholesky; the data are well conditioned).
    let mut rows: Vec<[f64; 4]> = Vec::new();
    let mut targets = Vec::new();
    for (u, y) in [&a, &b] {
        for t in 2..y.len() {
            rows.push([y[t - 1], y[t - 2], u[t - 1], u[t - 2]]);
            targets.push(y[t]);
        }
    }
    let phi = nalgebra::DMatrix::from_fn(rows.len(), 4, |r, c| rows[r][c]);
    let target = nalgebra::DVector::from_vec(targets);
    let theta = (phi.transpose() * &phi)
        .cholesky()
        .expect("positive definite")
        .solve(&(phi.transpose() * target));

    // The engine: the records joined end to end, one segment each.
    let u: Vec<f64> = a.0.iter().chain(&b.0).copied().collect();
    let y: Vec<f64> = a.1.iter().chain(&b.1).copied().collect();
    let fit = fit_least_squares_segments(&u, &y, lags, &[0..300, 300..500]).unwrap();
    let got: Vec<f64> = fit.a.iter().chain(&fit.b).copied().collect();
    for (g, w) in got.iter().zip(theta.iter()) {
        assert!(
            (g - w).abs() < 1e-10 * w.abs().max(1.0),
            "{got:?} vs {theta}"
        );
    }
    // One range over the joined record lets regressors cross the join (the
    // jump from y = …, to −40): a different estimate, so the oracle tells them apart.
    let joined = fit_least_squares(&u, &y, lags, 0..500).unwrap();
    let off = joined.a[0] - theta[0];
    assert!(off.abs() > 1e-6, "crossing the join changed nothing: {off}");
    // One segment from 0 is fit_least_squares itself, bit for bit.
    let one = fit_least_squares_segments(&u, &y, lags, std::slice::from_ref(&(0..500))).unwrap();
    assert_eq!(one, joined);
    // Each segment is checked as a range is, and short ones give no rows.
    assert!(fit_least_squares_segments(&u, &y, lags, &[0..2, 450..501]).is_err());
    let e = fit_least_squares_segments(&u, &y, lags, &[0..3, 10..13]).unwrap_err();
    assert!(e.to_string().contains("too few estimation samples"), "{e}");
}

#[test]
fn validate_applies_the_model_file_to_a_fresh_record_prepared_alike() {
    use flexarm::engine::model::Predictor;
    use flexarm::engine::validation::evaluate;
    let dir = temp("validate");
    let train = simulated(&dir);
    let fresh = dir.join("fresh.csv");
    let (ok, _, err) = flexarm(&[
        "simulate",
        "--duration",
        "2",
        "--seed",
        "4",
        "--out",
        fresh.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (model, report) = (dir.join("m.json"), dir.join("r.json"));
    let (ok, _, err) = flexarm(&[
        "identify",
        "--data",
        train.to_str().unwrap(),
        "--output",
        "end_deflection",
        "--method",
        "ls",
        "--prepare",
        "detrend; decimate 2",
        "--model-out",
        model.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let validate = |data: &Path, extra: &[&str]| {
        let mut args = vec![
            "validate",
            "--model",
            model.to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (ok, _, err) = flexarm(&args);
        (ok, err)
    };
    let (ok, err) = validate(&fresh, &[]);
    assert!(ok, "{err}");
    let got: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();

    // By hand: the model's recipe on the fresh record, then the seed's
    // evaluation with the whole record as the test part.
    let file = ModelFile::from_json(&std::fs::read_to_string(&model).unwrap()).unwrap();
    let data = Recipe::parse("detrend; decimate 2")
        .unwrap()
        .apply(&read(&fresh), "torque")
        .unwrap();
    let (u, y) = (
        data.column("torque").unwrap(),
        data.column("end_deflection").unwrap(),
    );
    let ev = evaluate(&file.model, u, y, 0, 20);
    let close = |key: &str, want: f64| {
        let v = got["test"][key.split('.').next().unwrap()][key.split('.').nth(1).unwrap()]
            .as_f64()
            .unwrap();
        assert!(
            (v - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{key}: {v} vs {want}"
        );
    };
    close("mpo.rrse", ev.test.mpo.rrse);
    close("osa.rrse", ev.test.osa.rrse);
    close("mpo.fit_percent", ev.test.mpo.fit_percent);
    assert_eq!(got["samples"], data.len());
    assert_eq!(got["split"], 0);
    assert_eq!(got["method"], "ls");
    assert!(got["max_pole_modulus"].as_f64().unwrap() > 0.0);
    assert_eq!(
        got["test"]["osa"]["n"],
        data.len() - file.model.lags().start()
    );
    // A model judged on fresh data does worse than a perfect 0 and better
    // than nothing: the figure is a real one.
    assert!(
        ev.test.mpo.rrse > 0.0 && ev.test.mpo.rrse < 1.0,
        "{}",
        ev.test.mpo.rrse
    );

    // The fresh file prepared beforehand by `flexarm prepare` gets no step
    // twice: the same report.
    let prepared = dir.join("fresh-prepared.csv");
    let (ok, _, err) = flexarm(&[
        "prepare",
        "--data",
        fresh.to_str().unwrap(),
        "--prepare",
        "detrend",
        "--out",
        prepared.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, err) = validate(&prepared, &[]);
    assert!(ok, "{err}");
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(again["test"], got["test"]);

    // Refusals: data prepared otherwise, a bad --prepare, a missing column.
    let (ok, err) = validate(&prepared, &["--prepare", "decimate 2"]);
    assert!(!ok);
    assert!(
        err.ends_with("the data were prepared by 'detrend', which is not how the model's data began: 'decimate 2'\n"),
        "{err}"
    );
    let (ok, err) = validate(&fresh, &["--prepare", "decimate 0"]);
    assert!(!ok);
    assert!(
        err.contains("option '--prepare': step 1 'decimate 0'"),
        "{err}"
    );
    let narrow = dir.join("narrow.csv");
    let rows: String = (0..12)
        .map(|k| format!("{},{k},1\n", k as f64 * 0.01))
        .collect();
    std::fs::write(&narrow, format!("t,torque,hub_angle\n{rows}")).unwrap();
    let (ok, err) = validate(&narrow, &["--prepare", ""]);
    assert!(!ok);
    assert!(
        err.contains("no column 'end_deflection' (the model's output; columns: torque, hub_angle)"),
        "{err}"
    );
}
