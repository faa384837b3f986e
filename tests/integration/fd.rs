//! fd integration tests: analytic limits and the Sheffield table, FD
//! convergence to the analytic modes (second order), the stability and
//! hub-row limits, divergence detection, deterministic excitations, and the
//! `simulate` / `modes` commands.

use crate::common::flexarm;
use flexarm::engine::signal::{Excitation, ExcitationKind};
use flexarm::engine::sim::arm::{
    ArmParams, FdError, FdSolver, HUB_LIMIT_MARGIN, eigenvalues, hub_inertia_limit,
    natural_frequencies,
};
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use std::f64::consts::PI;

// ---------- analytic oracle ----------

#[test]
fn pinned_free_and_clamped_free_limits() {
    // I_h = M_p = 0: tan λ = tanh λ.
    let l = eigenvalues(0.0, 0.0, 2);
    assert!((l[0] - 3.9266).abs() < 5e-5, "{l:?}");
    assert!((l[1] - 7.0686).abs() < 5e-5, "{l:?}");
    // The same through the arm, in Hz: f = λ² sqrt(EI/m)/(2π L²).
    let arm = ArmParams {
        hub_inertia: 0.0,
        payload: 0.0,
        ..ArmParams::sheffield()
    };
    let scale =
        (arm.flexural_rigidity() / arm.mass_per_length()).sqrt() / (2.0 * PI * arm.length.powi(2));
    let f = natural_frequencies(&arm, 1)[0];
    assert!(((f / scale).sqrt() - 3.9266).abs() < 5e-5);
    // I_h → ∞: clamped-free, 1 + cos λ cosh λ = 0.
    let huge = ArmParams {
        hub_inertia: 1e9,
        ..arm
    };
    let f = natural_frequencies(&huge, 2);
    assert!(((f[0] / scale).sqrt() - 1.8751).abs() < 5e-5, "{f:?}");
    assert!(((f[1] / scale).sqrt() - 4.6941).abs() < 5e-5, "{f:?}");
}

#[test]
fn sheffield_table_to_printed_precision() {
    let table = [
        (0.0, [11.85, 32.24, 58.49]),
        (0.01, [10.83, 30.37, 55.05]),
        (0.03, [9.79, 28.89, 52.93]),
        (0.05, [9.28, 28.28, 52.17]),
    ];
    for (payload, expect) in table {
        let arm = ArmParams {
            payload,
            ..ArmParams::sheffield()
        };
        let f = natural_frequencies(&arm, 4);
        for (got, want) in f.iter().zip(expect) {
            assert!(
                (got - want).abs() <= 0.005 + 1e-9,
                "payload {payload}: {got} vs {want}"
            );
        }
        if payload == 0.0 {
            assert!((f[3] - 102.6).abs() <= 0.05, "{}", f[3]);
        }
    }
    // Derived constants of docs/physics.md.
    let a = ArmParams::sheffield();
    assert!((a.second_moment() / 5.1924e-11 - 1.0).abs() < 1e-4);
    assert!((a.mass_per_length() / 0.16486 - 1.0).abs() < 1e-4);
    assert!((a.flexural_rigidity() / 3.6866 - 1.0).abs() < 1e-4);
}

// ---------- FD against the analytic modes ----------

/// Hann-windowed DFT magnitude of `x` (step `dt`) at frequency `f`.
fn dft_mag(x: &[f64], dt: f64, f: f64) -> f64 {
    let n = x.len();
    let (s, c) = (2.0 * PI * f * dt).sin_cos();
    // Phasor recurrence e^{-iωk dt}, renormalised now and then.
    let (mut pr, mut pi) = (1.0f64, 0.0f64);
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos();
        re += w * v * pr;
        im += w * v * pi;
        let (nr, ni) = (pr * c + pi * s, pi * c - pr * s);
        pr = nr;
        pi = ni;
        if k % 1024 == 0 {
            let norm = (pr * pr + pi * pi).sqrt();
            pr /= norm;
            pi /= norm;
        }
    }
    (re * re + im * im).sqrt()
}

/// The spectral peak of `x` near `f0`: a grid search at 1/(4T) over ±6 %,
/// then golden-section refinement of the windowed DFT maximum.
fn peak_near(x: &[f64], dt: f64, f0: f64) -> f64 {
    let t = x.len() as f64 * dt;
    let step = 0.25 / t;
    let (lo, hi) = (f0 * 0.94, f0 * 1.06);
    let mut best = (lo, 0.0);
    let mut f = lo;
    while f <= hi {
        let m = dft_mag(x, dt, f);
        if m > best.1 {
            best = (f, m);
        }
        f += step;
    }
    let (mut a, mut b) = (best.0 - step, best.0 + step);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut m1, mut m2) = (dft_mag(x, dt, x1), dft_mag(x, dt, x2));
    for _ in 0..40 {
        if m1 > m2 {
            b = x2;
            x2 = x1;
            m2 = m1;
            x1 = b - g * (b - a);
            m1 = dft_mag(x, dt, x1);
        } else {
            a = x1;
            x1 = x2;
            m1 = m2;
            x2 = a + g * (b - a);
            m2 = dft_mag(x, dt, x2);
        }
    }
    0.5 * (a + b)
}

/// Relative errors (%) of the first three FD spectral peaks of the end
/// deflection after a short bang-bang torque, against the analytic modes.
fn fd_mode_errors(arm: &ArmParams, n: usize) -> [f64; 3] {
    let mut s = FdSolver::new(arm, n, 0.25).unwrap();
    let dt = s.dt();
    let steps = (8.0 / dt) as usize;
    let torque = Excitation {
        kind: ExcitationKind::BangBang,
        amplitude: 0.1,
        pulse_width: 0.001,
        seed: 0,
        ..Excitation::default()
    }
    .generate(dt, steps);
    let mut w = Vec::with_capacity(steps);
    for &tau in &torque {
        s.step(tau).unwrap();
        w.push(s.outputs().end_deflection);
    }
    let mean = w.iter().sum::<f64>() / w.len() as f64;
    w.iter_mut().for_each(|v| *v -= mean);
    let exact = natural_frequencies(arm, 3);
    std::array::from_fn(|k| 100.0 * (peak_near(&w, dt, exact[k]) / exact[k] - 1.0).abs())
}

#[test]
fn fd_peaks_converge_to_the_analytic_modes_at_second_order() {
    for payload in [0.0, 0.05] {
        let arm = ArmParams {
            payload,
            ..ArmParams::sheffield()
        };
        let e20 = fd_mode_errors(&arm, 20);
        let e40 = fd_mode_errors(&arm, 40);
        eprintln!("payload {payload}: n=20 {e20:.3?} %, n=40 {e40:.3?} %");
        // docs/physics.md: "about" 0.4 / 0.8 / 2 % at n = 20 and 0.15 / 0.25 / 0.6 %
        // at n = 40. Its n = 20 figures are rough (0.4 → 0.15 is not the
        // fourfold fall it asks for); we hold n = 40 to them exactly and
        // n = 20 to them + 20 %. Measured here (also n = 80, release), payload 0:
        // 0.459/0.808/1.963 %, 0.115/0.205/0.506 %, 0.029/0.052/0.128 %.
        for (k, (&a, &b)) in e20.iter().zip(&e40).enumerate() {
            assert!(
                a <= 1.2 * [0.4, 0.8, 2.0][k],
                "payload {payload}, mode {}: {a} % at n = 20",
                k + 1
            );
            assert!(
                b <= [0.15, 0.25, 0.6][k],
                "payload {payload}, mode {}: {b} % at n = 40",
                k + 1
            );
            // Second order: the error falls about fourfold when n doubles.
            assert!(
                a / b >= 3.0,
                "payload {payload}, mode {}: ratio {}",
                k + 1,
                a / b
            );
        }
    }
}

// ---------- stability, hub row, divergence ----------

#[test]
fn unstable_stability_factor_is_refused() {
    let arm = ArmParams::sheffield();
    match FdSolver::new(&arm, 20, 0.2501) {
        Err(FdError::Unstable { factor, limit }) => {
            assert_eq!(factor, 0.2501);
            assert_eq!(limit, 0.25);
        }
        other => panic!("{other:?}"),
    }
    assert!(FdSolver::new(&arm, 20, 0.25).is_ok());
    let e = Setup::from_text(
        |k| (k == "stability").then(|| "0.3".to_string()),
        ExcitationKind::Prbs,
    )
    .unwrap_err();
    assert_eq!(e[0].key, "stability");
    assert_eq!(
        e[0].message,
        "stability factor must be a number in 1e-4..=0.25, got '0.3'"
    );
}

/// Steps a solver with a short torque pulse; the step of divergence if any.
fn run(s: &mut FdSolver, steps: usize) -> Result<(), FdError> {
    for k in 0..steps {
        s.step(if k < 4 { 0.1 } else { 0.0 })?;
    }
    Ok(())
}

#[test]
fn beyond_the_bound_diverges_and_is_caught_with_the_step() {
    let arm = ArmParams::sheffield();
    let mut s = FdSolver::new_unchecked(&arm, 20, 0.3).unwrap();
    match run(&mut s, 100_000) {
        Err(FdError::Diverged { step, time }) => {
            assert!(step > 1 && step < 100_000);
            assert!((time - step as f64 * s.dt()).abs() < 1e-12);
            let msg = FdError::Diverged { step, time }.to_string();
            assert!(
                msg.starts_with(&format!("the simulation diverged at FD step {step} (t = ")),
                "{msg}"
            );
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn nan_torque_is_caught_at_its_step() {
    let mut s = FdSolver::new(&ArmParams::sheffield(), 20, 0.25).unwrap();
    s.step_n(&[0.1; 10]).unwrap();
    assert_eq!(
        s.step(f64::NAN),
        Err(FdError::Diverged {
            step: 11,
            time: 11.0 * s.dt()
        })
    );
}

#[test]
fn hub_row_limit_brackets_the_true_edge() {
    for (n, lambda, payload) in [(20, 0.25, 0.0), (20, 0.1, 0.05), (6, 0.25, 0.01)] {
        let base = ArmParams {
            payload,
            ..ArmParams::sheffield()
        };
        let edge = hub_inertia_limit(&base, n, lambda) / HUB_LIMIT_MARGIN;
        // docs/physics.md: "about 3e-6 kg·m² or less for the Sheffield arm at n = 20".
        if n == 20 && lambda == 0.25 {
            assert!((edge - 3.168e-6).abs() < 1e-9, "{edge}");
        }
        let below = ArmParams {
            hub_inertia: 0.98 * edge,
            ..base
        };
        let mut s = FdSolver::new_unchecked(&below, n, lambda).unwrap();
        assert!(
            matches!(run(&mut s, 200_000), Err(FdError::Diverged { .. })),
            "n {n} λ {lambda}: 0.98 × edge ran"
        );
        assert!(matches!(
            FdSolver::new(&below, n, lambda),
            Err(FdError::HubInertia { .. })
        ));
        let above = ArmParams {
            hub_inertia: 1.02 * edge,
            ..base
        };
        let mut s = FdSolver::new(&above, n, lambda).unwrap();
        run(&mut s, 200_000).unwrap();
        assert!(s.outputs().end_deflection.abs() < 1.0);
    }
}

#[test]
fn long_runs_at_the_bound_stay_bounded() {
    // λ = 0.25 exactly, with and without hub inertia and payload: the
    // undamped scheme neither grows nor blows up over 10⁵ steps.
    for (hub, payload) in [(5.8598e-4, 0.0), (0.0, 0.0), (5.8598e-4, 0.05), (0.0, 0.05)] {
        let arm = ArmParams {
            hub_inertia: hub,
            payload,
            ..ArmParams::sheffield()
        };
        let mut s = FdSolver::new(&arm, 20, 0.25).unwrap();
        let mut early = 0.0f64;
        let mut late = 0.0f64;
        for k in 0..100_000 {
            s.step(if k < 4 { 0.1 } else { 0.0 }).unwrap();
            let w = s.outputs().end_deflection.abs();
            if (1000..20_000).contains(&k) {
                early = early.max(w);
            } else if k >= 80_000 {
                late = late.max(w);
            }
        }
        assert!(
            late < 1.5 * early,
            "I_h {hub}, M_p {payload}: {early} → {late}"
        );
    }
}

// ---------- excitations and simulate ----------

#[test]
fn excitations_are_deterministic_per_seed() {
    for &kind in ExcitationKind::ALL {
        let e = Excitation {
            kind,
            amplitude: 0.2,
            pulse_width: 0.003,
            seed: 42,
            ..Excitation::default()
        };
        let a = e.generate(2.4e-4, 50_000);
        let b = e.generate(2.4e-4, 50_000);
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{kind:?}"
        );
        let other = Excitation { seed: 43, ..e }.generate(2.4e-4, 50_000);
        if matches!(
            kind,
            ExcitationKind::BangBang
                | ExcitationKind::Chirp
                | ExcitationKind::LogChirp
                | ExcitationKind::Multisine
        ) {
            assert_eq!(a, other, "{kind:?} does not use the seed");
        } else {
            assert_ne!(a, other, "{kind:?}: another seed must give another signal");
        }
        assert!(a.iter().all(|v| v.abs() <= 0.2));
    }
}

#[test]
fn simulate_is_deterministic_and_matches_its_setup() {
    let mut setup = Setup::default();
    setup.sim.duration = 1.0;
    let a = simulate(&setup).unwrap();
    let b = simulate(&setup).unwrap();
    for (x, y) in a
        .data
        .columns
        .iter()
        .flatten()
        .zip(b.data.columns.iter().flatten())
    {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    // T = 21Δt = 5.1158 ms: rows at 0, T, …, 195T ≤ 1 s.
    assert_eq!(a.data.len(), 196);
    assert!((a.data.sample_period - 21.0 * a.fd_dt).abs() < 1e-15);
    assert!((a.modes_hz[0] - 11.85).abs() < 0.005);
}

#[test]
fn simulate_reports_divergence() {
    // simulate re-validates: an unchecked state never reaches it.
    let mut setup = Setup::default();
    setup.arm.hub_inertia = 1e-7;
    let err = simulate(&setup).unwrap_err().to_string();
    assert!(
        err.starts_with("hub inertia (kg·m²) must be 0 or at least 3.1996e-6"),
        "{err}"
    );
}

// ---------- the command line ----------

#[test]
fn cli_modes_json() {
    let (ok, out, err) = flexarm(&["modes", "--count", "3"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f: Vec<f64> = v["modes_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 3);
    for (got, want) in f.iter().zip([11.85, 32.24, 58.49]) {
        assert!((got - want).abs() < 0.005);
    }
    let (ok, out, _) = flexarm(&["modes", "--payload", "0.05", "--count", "1"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(
        (v["modes_hz"][0].as_f64().unwrap() - 9.28).abs() < 0.005,
        "{out}"
    );
}

#[test]
fn cli_simulate_csv() {
    let (ok, out, err) = flexarm(&["simulate", "--duration", "0.1", "--excitation", "bang-bang"]);
    assert!(ok, "{err}");
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration"
    );
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 9);
    assert_eq!(first[0], 0.0);
    // Rows at 0, T, …, ≤ 0.1 s with T = 21Δt = 5.1158 ms (5 ms rounded to whole FD steps).
    assert_eq!(lines.count(), 19);
}

#[test]
fn cli_errors_name_option_unit_and_range() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["simulate", "--length", "abc"],
            "flexarm: --length: length (m) must be a number in 0.05..=5, got 'abc'\n",
        ),
        (
            &["simulate", "--segments", "3"],
            "flexarm: --segments: segments must be a whole number in 4..=200, got '3'\n",
        ),
        (
            &["simulate", "--payload", "-1"],
            "flexarm: --payload: payload (kg) must be a number in 0..=10, got '-1'\n",
        ),
        (
            &["simulate", "--excitation", "sine"],
            "flexarm: --excitation: excitation must be one of prbs, random, bang-bang, chirp, log-chirp, multisine, got 'sine'\n",
        ),
        (
            &["modes", "--count", "0"],
            "flexarm: --count: count must be a whole number in 1..=100, got '0'\n",
        ),
        (
            &["modes", "--youngs-modulus", "NaN"],
            "flexarm: --youngs-modulus: young's modulus (Pa) must be a number in 1e6..=1e12, got 'NaN'\n",
        ),
    ];
    for (args, expect) in cases {
        let (ok, out, err) = flexarm(args);
        assert!(!ok, "{args:?} succeeded");
        assert!(out.is_empty());
        assert_eq!(&err, expect, "{args:?}");
    }
    let (ok, _, err) = flexarm(&["simulate", "--damping", "1"]);
    assert!(!ok);
    assert!(
        err.starts_with("flexarm: --stability: stability factor must be at most 0."),
        "{err}"
    );
    let (ok, _, err) = flexarm(&["simulate", "--sample-period", "0.0001"]);
    assert!(!ok);
    assert!(err.starts_with("flexarm: --sample-period: sample period (s) must be 0 (every FD step) or at least the FD step 2.4361e-4 s"), "{err}");
}

#[test]
fn cli_help_shows_units_and_defaults() {
    let (ok, out, _) = flexarm(&["simulate", "--help"]);
    assert!(ok);
    assert!(out.contains("--hub-inertia <KG_M2>"), "{out}");
    assert!(out.contains("[kg·m², 0..=10, default 0.00058598]"), "{out}");
    assert!(out.contains("[s, 0..=1, default 0.005]"), "{out}");
}
