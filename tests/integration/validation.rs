//! Validation integration tests: the correlation tests against their
//! statistics (white residuals inside the band about 95 % of the time, their
//! p-values uniform, a
//! too-low model order caught by φee, a u² term in the residuals caught by
//! φu²e), metrics against hand-computed values, OSA = MPO without output lags
//! (seed eq. 16), least squares recovering a known ARX system, and the
//! `flexarm identify` command end to end.

use flexarm::engine::ident::IdentError;
use flexarm::engine::ident::arx::{ArxModel, fit_least_squares};
use flexarm::engine::model::predict::{model_predicted, one_step_ahead};
use flexarm::engine::model::{Lags, Predictor};
use flexarm::engine::validation::{CorrelationTest, Report, correlation_tests, evaluate, metrics};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Standard normal samples (Box–Muller) from `rng`.
fn gaussian(rng: &mut Xoshiro256PlusPlus, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
        })
        .collect()
}

fn lags(ny: usize, nu: usize, delay: usize) -> Lags {
    Lags { ny, nu, delay }
}

/// Runs `model` as a system driven by `u` with equation noise `v`:
/// `y(t) = f(y past, u past) + v(t)`.
fn simulate(model: &ArxModel, u: &[f64], v: &[f64]) -> Vec<f64> {
    let l = model.lags;
    let mut y = vec![0.0; u.len()];
    let mut yp = vec![0.0; l.ny];
    let mut up = vec![0.0; l.nu];
    for t in l.start()..u.len() {
        l.gather(&y, u, t, &mut yp, &mut up);
        y[t] = model.predict(&yp, &up) + v[t];
    }
    y
}

/// Two lightly damped resonances: poles 0.97·e^{±0.3i}, 0.93·e^{±1.1i}.
fn fourth_order() -> ArxModel {
    // (1 - 2r cos θ q⁻¹ + r² q⁻²) for each pair, multiplied out; ARX `a`
    // in the `+` convention is minus the tail of A(q).
    let p1 = [1.0, -2.0 * 0.97 * 0.3_f64.cos(), 0.97 * 0.97];
    let p2 = [1.0, -2.0 * 0.93 * 1.1_f64.cos(), 0.93 * 0.93];
    let mut a_poly = [0.0; 5];
    for (i, x) in p1.iter().enumerate() {
        for (j, z) in p2.iter().enumerate() {
            a_poly[i + j] += x * z;
        }
    }
    ArxModel {
        lags: lags(4, 4, 1),
        a: a_poly[1..].iter().map(|c| -c).collect(),
        b: vec![0.5, -0.2, 0.3, 0.1],
    }
}

fn test_of(
    c: &[flexarm::engine::validation::Correlation],
    t: CorrelationTest,
) -> &flexarm::engine::validation::Correlation {
    c.iter()
        .find(|c| c.test == t)
        .expect("all five tests present")
}

#[test]
fn white_residuals_stay_inside_the_band_about_95_percent_of_lags() {
    let seeds = 200;
    let n = 1000;
    let mut within = [0.0; 5];
    let mut passes = [0usize; 5];
    let (mut below_05, mut below_50, mut overall) = (0usize, 0usize, 0usize);
    for seed in 0..seeds {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1000 + seed);
        let u = gaussian(&mut rng, n);
        let e = gaussian(&mut rng, n);
        let c = correlation_tests(&u, &e, 20);
        for (k, t) in CorrelationTest::ALL.iter().enumerate() {
            let r = test_of(&c, *t);
            assert!((r.band - 1.96 / (n as f64).sqrt()).abs() < 1e-15);
            within[k] += r.within_band / seeds as f64;
            passes[k] += r.passed as usize;
            below_05 += (r.p_value < 0.05) as usize;
            below_50 += (r.p_value < 0.5) as usize;
        }
        overall += !c.iter().all(|r| r.passed) as usize;
    }
    eprintln!("mean within_band {within:?}, passes of {seeds}: {passes:?}");
    for (k, t) in CorrelationTest::ALL.iter().enumerate() {
        assert!(
            (0.90..=0.99).contains(&within[k]),
            "{}: mean within_band {}",
            t.key(),
            within[k]
        );
        // Holm over five tests rejects each true one about 1 % of the time.
        let rate = passes[k] as f64 / seeds as f64;
        assert!(rate >= 0.97, "{}: pass rate {rate}", t.key());
    }
    // The p-values are uniform: 1000 of them, 5 % ± 1.5 below 0.05, 50 % ± 4
    // below 0.5 (about two standard errors each).
    let (p05, p50) = (below_05 as f64 / 1000.0, below_50 as f64 / 1000.0);
    eprintln!("p < 0.05: {p05}, p < 0.5: {p50}, rejected overall {overall}/{seeds}");
    assert!((0.035..=0.065).contains(&p05), "P(p < 0.05) = {p05}");
    assert!((0.46..=0.54).contains(&p50), "P(p < 0.5) = {p50}");
    assert!(overall <= 20, "white residuals rejected {overall}/{seeds}");
    // 200 seeds × 5 tests × ~21 lags: the grand mean is 0.95 ± 0.002.
    let grand = within.iter().sum::<f64>() / 5.0;
    assert!((0.94..=0.96).contains(&grand), "grand mean {grand}");
}

#[test]
fn too_low_order_fails_phi_ee_and_the_right_order_passes() {
    let truth = ArxModel {
        lags: lags(2, 2, 1),
        a: vec![1.5, -0.7],
        b: vec![1.0, 0.5],
    };
    let seeds = 20;
    let mut right_all_pass = 0;
    for seed in 0..seeds {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let n = 2000;
        let u = gaussian(&mut rng, n);
        let v: Vec<f64> = gaussian(&mut rng, n).iter().map(|x| 0.1 * x).collect();
        let y = simulate(&truth, &u, &v);

        let low = fit_least_squares(&u, &y, lags(1, 1, 1), 0..n / 2).unwrap();
        let ev = evaluate(&low, &u, &y, n / 2, 20);
        let ee = test_of(&ev.correlations, CorrelationTest::Ee);
        assert!(!ee.passed, "seed {seed}: φee passed for ny = nu = 1");
        assert!(
            ee.values[1].abs() > 2.0 * ee.band,
            "seed {seed}: φee(1) = {}",
            ee.values[1]
        );

        let right = fit_least_squares(&u, &y, lags(2, 2, 1), 0..n / 2).unwrap();
        let ev = evaluate(&right, &u, &y, n / 2, 20);
        right_all_pass += ev.correlations.iter().all(|c| c.passed) as usize;
        // The test part's OSA residual is the equation noise: RRSE is
        // σ_v / σ_y, tiny.
        assert!(ev.test.osa.rrse < 0.1, "seed {seed}: {}", ev.test.osa.rrse);
    }
    eprintln!("right order passed all five for {right_all_pass}/{seeds} seeds");
    // Rejected at the rule's 5 % level: about 19 of 20 seeds pass all.
    assert!(
        right_all_pass >= 17,
        "right order passed all five for {right_all_pass}/{seeds} seeds"
    );
}

#[test]
fn a_u_squared_term_in_the_residuals_fails_phi_u2e() {
    let n = 1000;
    let mut ue_pass = 0;
    for seed in 0..20 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(500 + seed);
        let u = gaussian(&mut rng, n);
        let w = gaussian(&mut rng, n);
        let mean_u2 = u.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let e: Vec<f64> = w
            .iter()
            .zip(&u)
            .map(|(w, u)| w + 0.5 * (u * u - mean_u2))
            .collect();
        let c = correlation_tests(&u, &e, 20);
        let u2e = test_of(&c, CorrelationTest::U2e);
        assert!(!u2e.passed, "seed {seed}");
        // φu²e(0) ≈ 0.5·Var(u²)/sqrt(Var(u²)·Var(e)) = 1/√3 for Gaussian u.
        let zero = u2e.lags.iter().position(|&l| l == 0).unwrap();
        assert!(
            (u2e.values[zero] - 1.0 / 3f64.sqrt()).abs() < 0.1,
            "{}",
            u2e.values[zero]
        );
        // E[u³] = 0: the linear test does not see a u² term.
        ue_pass += test_of(&c, CorrelationTest::Ue).passed as usize;
    }
    assert!(ue_pass >= 17, "φue passed {ue_pass}/20");
}

#[test]
fn metrics_match_hand_computed_values() {
    // y = [2, 0, 1, 3], ȳ = 1.5, Σ(y-ȳ)² = 0.25+2.25+0.25+2.25 = 5
    // ŷ = [1, 0, 1, 2]: errors 1, 0, 0, 1 → SSE 2, MSE 0.5, RRSE √0.4
    let m = metrics(&[2.0, 0.0, 1.0, 3.0], &[1.0, 0.0, 1.0, 2.0]);
    assert_eq!(m.sse, 2.0);
    assert_eq!(m.mse, 0.5);
    assert!((m.rrse - 0.4_f64.sqrt()).abs() < 1e-15);
    assert!((m.fit_percent - 100.0 * (1.0 - 0.4_f64.sqrt())).abs() < 1e-12);
    assert_eq!(m.n, 4);
}

#[test]
fn osa_and_mpo_coincide_without_output_lags() {
    let fir = ArxModel {
        lags: lags(0, 3, 2),
        a: vec![],
        b: vec![0.4, -0.3, 0.2],
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let u = gaussian(&mut rng, 300);
    let y = gaussian(&mut rng, 300);
    let osa = one_step_ahead(&fir, &u, &y);
    let mpo = model_predicted(&fir, &u, &y, 0);
    assert!(
        osa.iter()
            .zip(&mpo)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let ev = evaluate(&fir, &u, &y, 150, 10);
    assert_eq!(ev.train.osa, ev.train.mpo);
    assert_eq!(ev.test.osa, ev.test.mpo);
}

#[test]
fn mpo_differs_from_osa_with_output_lags_and_matches_a_free_simulation() {
    let m = fourth_order();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let u = gaussian(&mut rng, 500);
    let zero = vec![0.0; 500];
    let y = simulate(&m, &u, &zero);
    // Noise-free data of the model itself: the free run reproduces it.
    let mpo = model_predicted(&m, &u, &y, 0);
    assert!(mpo.iter().zip(&y).all(|(a, b)| (a - b).abs() < 1e-9));
    // With noisy data the free run is not the OSA prediction.
    let v = gaussian(&mut rng, 500);
    let yn = simulate(&m, &u, &v);
    let ev = evaluate(&m, &u, &yn, 250, 20);
    assert!(ev.test.mpo.sse > 1.5 * ev.test.osa.sse);
}

#[test]
fn unstable_model_is_reported_diverged_with_finite_metrics() {
    let m = ArxModel {
        lags: lags(1, 1, 1),
        a: vec![1.2],
        b: vec![1.0],
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    let u = gaussian(&mut rng, 400);
    let y = gaussian(&mut rng, 400);
    let ev = evaluate(&m, &u, &y, 200, 20);
    assert!(ev.mpo_diverged);
    assert!(ev.mpo.iter().all(|v| v.is_finite()));
    assert!(ev.test.mpo.rrse.is_finite() && ev.test.mpo.rrse > 10.0);
    let r = Report::new(
        flexarm::engine::ident::Method::Ls,
        "y",
        "u",
        m.lags,
        &ev,
        vec![],
    );
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["mpo_diverged"], true);
}

#[test]
fn least_squares_recovers_a_known_arx_system() {
    for delay in [1, 2] {
        let mut truth = fourth_order();
        truth.lags.delay = delay;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        // Binary (PRBS-like) excitation with random switching.
        let u: Vec<f64> = (0..3000)
            .map(|_| if rng.random::<f64>() < 0.5 { 1.0 } else { -1.0 })
            .collect();
        let zero = vec![0.0; 3000];
        let y = simulate(&truth, &u, &zero);
        let fit = fit_least_squares(&u, &y, truth.lags, 0..1500).unwrap();
        for (k, (e, t)) in fit.a.iter().zip(&truth.a).enumerate() {
            assert!(
                (e - t).abs() < 1e-6,
                "delay {delay}: a[{k}] = {e}, truth {t}"
            );
        }
        for (k, (e, t)) in fit.b.iter().zip(&truth.b).enumerate() {
            assert!(
                (e - t).abs() < 1e-6,
                "delay {delay}: b[{k}] = {e}, truth {t}"
            );
        }
        assert_eq!(fit.lags, truth.lags);
    }
}

#[test]
fn least_squares_is_unbiased_with_equation_noise() {
    // Equation-error noise is the ARX noise model: LS is consistent.
    let truth = fourth_order();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    let n = 20000;
    let u = gaussian(&mut rng, n);
    let v: Vec<f64> = gaussian(&mut rng, n).iter().map(|x| 0.05 * x).collect();
    let y = simulate(&truth, &u, &v);
    let fit = fit_least_squares(&u, &y, truth.lags, 0..n).unwrap();
    for (e, t) in fit
        .a
        .iter()
        .chain(&fit.b)
        .zip(truth.a.iter().chain(&truth.b))
    {
        assert!((e - t).abs() < 0.01, "{e} vs {t}");
    }
}

#[test]
fn least_squares_refusals_are_clear() {
    let err = fit_least_squares(&[1.0; 5], &[1.0; 5], lags(4, 4, 1), 0..5).unwrap_err();
    assert!(matches!(err, IdentError::TooFewSamples { .. }));
    assert!(
        err.to_string().contains("too few estimation samples"),
        "{err}"
    );
    let err = fit_least_squares(&[0.0; 100], &[1.0; 100], lags(1, 1, 1), 0..100).unwrap_err();
    assert!(err.to_string().contains("singular"), "{err}");
}

// ---- flexarm identify, end to end -------------------------------------------

const HEADER: &str = "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration";

fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("flexarm-validation-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A CSV in the simulate format whose hub_angle is a known 2nd-order ARX
/// response (with small equation noise) to a binary torque.
fn write_csv(dir: &std::path::Path, n: usize) -> (PathBuf, ArxModel) {
    let truth = ArxModel {
        lags: lags(2, 2, 1),
        a: vec![1.6, -0.8],
        b: vec![0.2, 0.1],
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let u: Vec<f64> = (0..n)
        .map(|_| if rng.random::<f64>() < 0.5 { 0.3 } else { -0.3 })
        .collect();
    let v: Vec<f64> = gaussian(&mut rng, n).iter().map(|x| 1e-3 * x).collect();
    let y = simulate(&truth, &u, &v);
    let mut text = String::from(HEADER);
    text.push('\n');
    for k in 0..n {
        let t = k as f64 * 0.002;
        let other = (k as f64 * 0.01).sin();
        text.push_str(&format!(
            "{t},{},{},{other},{other},{other},{other},{other},{other}\n",
            u[k], y[k]
        ));
    }
    let path = dir.join("data.csv");
    std::fs::write(&path, text).unwrap();
    (path, truth)
}

/// `flexarm identify --data CSV`, then the options of `line` (split at
/// whitespace), then each `(option, path)`.
fn identify(csv: &Path, line: &str, paths: &[(&str, &Path)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flexarm"));
    c.args(["identify", "--data"]).arg(csv);
    c.args(line.split_whitespace());
    for (option, path) in paths {
        c.arg(option).arg(path);
    }
    c.output().unwrap()
}

#[test]
fn identify_ls_writes_the_interfaces_report_and_model() {
    let dir = temp_dir("ls");
    let (csv, truth) = write_csv(&dir, 1000);
    let report = dir.join("report.json");
    let model = dir.join("model.json");
    let out = identify(
        &csv,
        "--output hub_angle --method ls --ny 2 --nu 2",
        &[("--report", &report), ("--model-out", &model)],
    );
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(v["method"], "ls");
    assert_eq!(v["output"], "hub_angle");
    assert_eq!(v["input"], "torque");
    assert_eq!(v["ny"], 2);
    assert_eq!(v["nu"], 2);
    for part in ["train", "test"] {
        for kind in ["osa", "mpo"] {
            let rrse = v[part][kind]["rrse"]
                .as_f64()
                .unwrap_or_else(|| panic!("{part}.{kind}.rrse"));
            assert!(rrse < 0.05, "{part}.{kind}.rrse = {rrse}");
        }
    }
    assert!(v["train"]["sse_osa"].as_f64().unwrap() > 0.0);
    assert_eq!(v["correlation"]["max_lag"], 20);
    let band = v["correlation"]["band"].as_f64().unwrap();
    assert!((band - 1.96 / 500f64.sqrt()).abs() < 1e-12, "band {band}");
    for key in ["ee", "ue", "u2e", "u2e2", "e_eu"] {
        let w = v["correlation"]["tests"][key]["within_band"]
            .as_f64()
            .unwrap();
        assert!((0.0..=1.0).contains(&w), "{key}");
    }
    assert!(v["history"].as_array().unwrap().is_empty());
    assert_eq!(v["correlation"]["level"], 0.05);
    assert!(v["correlation"]["rule"].as_str().unwrap().contains("Holm"));
    for key in ["ee", "ue", "e_eu"] {
        let t = &v["correlation"]["tests"][key];
        assert!(
            (0.0..=1.0).contains(&t["p_value"].as_f64().unwrap()),
            "{key}"
        );
        assert!(t["statistic"].as_f64().unwrap() >= 0.0 && t["passed"].is_boolean());
    }
    // Two-level input: the u² tests are void, their p-values null.
    assert!(v["correlation"]["tests"]["u2e"]["p_value"].is_null());
    // Least squares reports its coefficients' standard errors.
    let ce = &v["coefficients"];
    for (key, n) in [("a_se", 2), ("b_se", 2)] {
        let se: Vec<f64> = serde_json::from_value(ce[key].clone()).unwrap();
        assert_eq!(se.len(), n, "{key}");
        assert!(se.iter().all(|s| *s > 0.0 && *s < 0.01), "{key}: {se:?}");
    }
    assert_eq!(ce["dof"], 498 - 4);
    // The report parses back into the engine's type.
    let _: Report = serde_json::from_value(v).unwrap();

    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(m["format"], "flexarm-model");
    assert_eq!(m["model"]["kind"], "arx");
    let a: Vec<f64> = serde_json::from_value(m["model"]["a"].clone()).unwrap();
    let b: Vec<f64> = serde_json::from_value(m["model"]["b"].clone()).unwrap();
    for (e, t) in a.iter().chain(&b).zip(truth.a.iter().chain(&truth.b)) {
        assert!((e - t).abs() < 0.01, "{e} vs {t}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn identify_prints_the_report_to_stdout_without_report_option() {
    let dir = temp_dir("stdout");
    let (csv, _) = write_csv(&dir, 200);
    let out = identify(
        &csv,
        "--output hub_angle --method ls --split 0.6 --max-lag 5",
        &[],
    );
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["split"], 120);
    assert_eq!(v["ny"], 4);
    assert_eq!(v["correlation"]["max_lag"], 5);
    std::fs::remove_dir_all(&dir).ok();
}

/// [`identify`] with the options of `line`: (success, stderr).
fn identify_with(csv: &Path, line: &str) -> (bool, String) {
    let out = identify(csv, line, &[]);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn identify_refuses_bad_options_naming_them() {
    let dir = temp_dir("bad");
    let (csv, _) = write_csv(&dir, 200);
    // The options given (`ls`: least squares on hub_angle) and what
    // stderr names.
    let ls = "--output hub_angle --method ls";
    let cases = [
        (format!("{ls} --split 1.5"), "--split"),
        (format!("{ls} --split 0"), "--split"),
        (format!("{ls} --ny 1000"), "--ny"),
        (format!("{ls} --delay -1"), "--delay"),
        (format!("{ls} --max-lag 0"), "--max-lag"),
        (format!("{ls} --max-lag -3"), "--max-lag"),
        ("--output nonexistent --method ls".into(), "--output"),
        (
            "--output hub_angle --input nope --method ls".into(),
            "--input",
        ),
        ("--output hub_angle --method nn".into(), "--method"),
        // A cross-field limit, reported on the second of the two.
        (
            format!("{ls} --ny 0 --nu 0"),
            "--nu: output lags ny and input lags nu are both 0",
        ),
        ("--method ls".into(), "--output"),
    ];
    for (extra, option) in &cases {
        let (ok, err) = identify_with(&csv, extra);
        assert!(!ok, "{extra} accepted");
        assert!(
            err.contains(option),
            "{extra}: stderr does not name {option}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn identify_refuses_malformed_files_naming_the_line() {
    let dir = temp_dir("malformed");
    let (csv, _) = write_csv(&dir, 50);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Replace the torque field of data row 7 (file line 8) with text.
    let mut fields: Vec<&str> = lines[7].split(',').collect();
    fields[1] = "abc";
    lines[7] = fields.join(",");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let (ok, err) = identify_with(&bad, "--output hub_angle --method ls");
    assert!(!ok);
    assert!(err.contains("line 8"), "{err}");
    assert!(err.contains("--data"), "{err}");

    let (ok, err) = identify_with(&dir.join("missing.csv"), "--output hub_angle --method ls");
    assert!(!ok);
    assert!(
        err.contains("--data") && err.contains("cannot read"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
