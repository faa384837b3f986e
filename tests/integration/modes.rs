//! Modes found and error against horizon (issue 27): identified modes
//! against known systems and the FD scheme's own modes, the folding of a
//! mode above the Nyquist frequency, the horizon curve's ends, and the
//! `flexarm identify` report and table.
//!
//! "Default data" = `flexarm simulate` defaults (Sheffield preset, 5 s,
//! n = 20, λ = 0.25, T = 21Δt = 5.1158 ms), first half estimates. The FD
//! scheme's modes there are 11.799, 31.977 and 57.344 Hz (analytic 11.854,
//! 32.238, 58.492); mode 4 (98.84 Hz) lies above the Nyquist frequency
//! 97.74 Hz and appears at 96.63 Hz.

use crate::common::flexarm;
use flexarm::engine::core::modes::{Mode, pole_of_mode};
use flexarm::engine::data::DataSet;
use flexarm::engine::ident::arx::fit_least_squares;
use flexarm::engine::model::Lags;
use flexarm::engine::sim::arm::ArmParams;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use flexarm::engine::validation::evaluate;
use flexarm::engine::validation::horizon::{DEFAULT_HORIZONS, Horizon, horizon_rrse};
use flexarm::engine::validation::modes::{arx_modes, modes_table, physics};

fn default_data() -> DataSet {
    simulate(&Setup::default())
        .expect("the preset simulates")
        .data
}

/// `a` of `A(q) = Π (1 - 2 Re p q⁻¹ + |p|² q⁻²)` in the `+` convention.
fn arx_of_pairs(poles: &[(f64, f64)]) -> Vec<f64> {
    let mut c = vec![1.0];
    for &(re, im) in poles {
        let s = [1.0, -2.0 * re, re * re + im * im];
        let mut next = vec![0.0; c.len() + 2];
        for (i, ci) in c.iter().enumerate() {
            for (j, sj) in s.iter().enumerate() {
                next[i + j] += ci * sj;
            }
        }
        c = next;
    }
    c[1..].iter().map(|v| -v).collect()
}

#[test]
fn ls_of_the_true_order_returns_two_known_lightly_damped_modes() {
    // 12 Hz ζ 0.01 and 37 Hz ζ 0.005 at T = 5 ms; input a seeded ±1
    // sequence held 2 samples, noise-free.
    let dt = 0.005;
    let want = [
        Mode {
            frequency_hz: 12.0,
            damping: 0.01,
        },
        Mode {
            frequency_hz: 37.0,
            damping: 0.005,
        },
    ];
    let a = arx_of_pairs(&want.map(|m| pole_of_mode(m, dt)));
    let b = [0.4, 0.1, -0.2, 0.05];
    let n = 4000;
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let u: Vec<f64> = (0..n)
        .map(|k| {
            if k % 2 == 0 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
            }
            if state & 1 == 0 { 1.0 } else { -1.0 }
        })
        .collect();
    let mut y = vec![0.0; n];
    for t in 4..n {
        let ar: f64 = a.iter().enumerate().map(|(j, v)| v * y[t - 1 - j]).sum();
        let br: f64 = b.iter().enumerate().map(|(j, v)| v * u[t - 1 - j]).sum();
        y[t] = ar + br;
    }
    let m = fit_least_squares(&u, &y, Lags::new(4, 4, 1), 0..n / 2).unwrap();
    let got = arx_modes(&m, dt, n);
    assert_eq!(got.pairs.len(), 2, "{got:?}");
    assert_eq!(got.rigid_poles, 0);
    for (g, w) in got.pairs.iter().zip(&want) {
        let df = (g.frequency_hz - w.frequency_hz).abs() / w.frequency_hz;
        let dz = (g.damping - w.damping).abs() / w.damping;
        assert!(df < 1e-3 && dz < 1e-2, "{g:?} against {w:?}");
    }
}

#[test]
fn ls_of_order_12_on_the_default_data_finds_the_fd_modes() {
    let d = default_data();
    let (u, y) = (
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
    );
    let dt = d.sample_period;
    let ls = fit_least_squares(u, y, Lags::new(12, 12, 1), 0..u.len() / 2).unwrap();
    let phys = physics(&ArmParams::sheffield(), 20, 0.25, dt).unwrap();
    let t = modes_table(Some(&phys), &[arx_modes(&ls, dt, u.len())], dt);
    for row in &t.rows[..3] {
        let m = row.models[0].expect("modes 1-3 are found");
        assert!(!row.aliased);
        assert!(m.error.abs() < 2e-3, "mode {}: {m:?}", row.number);
    }
    // Mode 4 lies above the Nyquist frequency: LS finds it at its alias.
    let row = &t.rows[3];
    assert!(row.aliased, "{row:?}");
    let fd = row.scheme.unwrap().frequency_hz;
    assert!((row.seen_hz - (1.0 / dt - fd)).abs() < 1e-9);
    assert!(row.seen_hz < 0.5 / dt && fd > 0.5 / dt);
    let m = row.models[0].expect("the folded mode 4 is found");
    assert!(m.error.abs() < 2e-3, "{m:?}");
    // The anti-alias filter's pair is not the arm's: unexplained, well damped.
    let un = &t.unexplained[0];
    assert!(
        un.pairs
            .iter()
            .any(|p| (60.0..80.0).contains(&p.frequency_hz) && p.damping > 0.2),
        "{un:?}"
    );
}

#[test]
fn the_horizon_curve_runs_from_one_step_to_the_free_run_and_is_monotone() {
    let d = default_data();
    let (u, y) = (
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
    );
    let split = u.len() / 2;
    let ls = fit_least_squares(u, y, Lags::new(12, 12, 1), 0..split).unwrap();
    let ev = evaluate(&ls, u, y, split, 20);
    let mut horizons = DEFAULT_HORIZONS.to_vec();
    horizons.insert(6, Horizon::Steps(u.len()));
    let h = horizon_rrse(&ls, u, y, split, &horizons);
    assert_eq!(h.get(Horizon::Steps(1)), Some(ev.test.osa.rrse));
    assert_eq!(h.get(Horizon::Free), Some(ev.test.mpo.rrse));
    assert_eq!(h.get(Horizon::Steps(u.len())), Some(ev.test.mpo.rrse));
    for w in h.0.windows(2) {
        // Monotone within rounding: a longer horizon never predicts better.
        assert!(w[1].1 >= w[0].1 * (1.0 - 1e-9), "{:?}", h.0);
    }
    assert!(ev.test.mpo.rrse > 5.0 * ev.test.osa.rrse, "{:?}", h.0);
}

#[test]
fn identify_reports_modes_and_horizons_and_prints_the_table() {
    let dir = std::env::temp_dir().join(format!("flexarm-modes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = dir.join("default.csv");
    let report = dir.join("report.json");
    let (ok, _, err) = flexarm(&["simulate", "--out", data.to_str().unwrap()]);
    assert!(ok, "{err}");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "identify",
            "--data",
            data.to_str().unwrap(),
            "--output",
            "end_acceleration",
            "--method",
            "ls",
            "--ny",
            "12",
            "--nu",
            "12",
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (ok, _, err) = flexarm(&args);
        assert!(ok, "{err}");
        let text = std::fs::read_to_string(&report).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        (v, err, horizon_keys(&text))
    };
    let (v, err, keys) = run(&["--physics"]);
    assert_eq!(keys, ["1", "2", "5", "10", "20", "50", "inf"]);
    assert_eq!(v["horizon_rrse"]["1"], v["test"]["osa"]["rrse"]);
    assert_eq!(v["horizon_rrse"]["inf"], v["test"]["mpo"]["rrse"]);
    let modes = v["modes"].as_array().unwrap();
    let f: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!(f.iter().any(|x| (x - 11.799).abs() < 0.01), "{f:?}");
    assert!(
        err.contains("(1 step)") && err.contains("(free run)"),
        "{err}"
    );
    assert!(
        err.contains("mode 1: analytic 11.854 Hz, FD 11.799 Hz; ls 11.799 Hz"),
        "{err}"
    );
    assert!(
        err.contains("(above Nyquist: appears at 96.632 Hz)"),
        "{err}"
    );
    // --horizons overrides the list; without --physics no analytic column.
    let (v, err, keys) = run(&["--horizons", "inf,5,1"]);
    assert_eq!(keys, ["1", "5", "inf"]);
    assert!(v["horizon_rrse"]["5"].is_number());
    assert!(err.contains("mode 1: ls 11.799 Hz"), "{err}");
    assert!(!err.contains("analytic"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The keys of the report's `horizon_rrse` in the order written.
fn horizon_keys(text: &str) -> Vec<String> {
    let start = text.find("\"horizon_rrse\"").expect("horizon_rrse") + 15;
    let body = &text[start..start + text[start..].find('}').unwrap()];
    body.split(',')
        .filter_map(|kv| kv.split('"').nth(1).map(str::to_string))
        .collect()
}
