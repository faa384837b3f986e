//! control integration tests: PD on a rigid-equivalent arm against the
//! second-order theory, ZV/ZVD input shaping against the unshaped move on
//! the Sheffield arm, torque saturation, divergence reported as an error,
//! determinism, and the `flexarm control` command.

use flexarm::engine::control::{
    ControlConfig, ControlError, EndFeedback, ReferenceKind, ShaperKind, held_hub_mode1,
    run_closed_loop,
};
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::sim::params::Setup;
use std::f64::consts::PI;
use std::process::Command;

/// The Sheffield arm made effectively rigid: E × 100 puts the first
/// flexible mode above 100 Hz, 50 times the closed loop's 2 Hz.
fn rigid_setup() -> Setup {
    let mut s = Setup::default();
    s.arm.youngs_modulus *= 100.0;
    s.sim.segments = 10;
    s.sim.duration = 3.0;
    s
}

#[test]
fn pd_on_a_rigid_arm_is_the_second_order_system() {
    // J θ̈ = Kp (r - θ) - Kd θ̇ for a step r: ω_n = sqrt(Kp/J),
    // ζ = Kd/(2 sqrt(Kp J)), overshoot exp(-ζπ/sqrt(1-ζ²)), peak time π/ω_d.
    let s = rigid_setup();
    let j = s.arm.rigid_inertia();
    let kp = 2.0;
    for zeta in [0.2, 0.3, 0.5] {
        let kd = 2.0 * zeta * (kp * j).sqrt();
        let cfg = ControlConfig {
            kp,
            kd,
            reference: ReferenceKind::Step,
            control_period: 0.0, // every FD step: the continuous PD
            torque_limit: 100.0,
            ..ControlConfig::default()
        };
        let run = run_closed_loop(&s, &cfg).unwrap();
        let wn = (kp / j).sqrt();
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let os = 100.0 * (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
        let tp = PI / wd;
        let f = &run.figures;
        let got_os = f.overshoot_percent.unwrap();
        let got_tp = f.peak_time.unwrap();
        // Measured: 0.25-0.85 % (one FD step of measurement delay, finite E).
        assert!(
            (got_os / os - 1.0).abs() < 0.02,
            "ζ {zeta}: overshoot {got_os} vs {os}"
        );
        assert!(
            (got_tp / tp - 1.0).abs() < 0.02,
            "ζ {zeta}: peak time {got_tp} vs {tp}"
        );
        assert!(!run.saturated);
        // The mean over the last 10 % of the run is inside the decay envelope.
        let envelope =
            cfg.target * (-zeta * wn * 0.9 * s.sim.duration).exp() / (1.0 - zeta * zeta).sqrt();
        assert!(f.steady_state_error.abs() < envelope, "{f:?}");
    }
}

/// A fast, stiff move on the Sheffield arm: Kp = 50 N·m/rad, Kd = 1
/// N·m·s/rad, bang-bang 0.2 rad in 0.3 s, 1 kHz control, residual measured
/// from 1 s after the move (and the shaper) end.
fn stiff_move(shaper: ShaperKind) -> ControlConfig {
    ControlConfig {
        kp: 50.0,
        kd: 1.0,
        reference: ReferenceKind::BangBang,
        target: 0.2,
        move_time: 0.3,
        control_period: 1e-3,
        torque_limit: 10.0,
        shaper,
        settle_window: 1.0,
        ..ControlConfig::default()
    }
}

#[test]
fn zv_and_zvd_shapers_cut_the_residual_vibration() {
    let setup = Setup::default();
    let plain = run_closed_loop(&setup, &stiff_move(ShaperKind::None)).unwrap();
    let r0 = plain.figures.residual_vibration.unwrap();
    // Significant: about 5 cm of tip deflection left after the move.
    assert!(r0 > 0.02, "unshaped residual {r0}");
    // The residual rings at the analytic mode 1 of the arm with the hub
    // held by Kp (the shaper's default tuning), within 2 %.
    let f_held = held_hub_mode1(&setup.arm, 50.0).unwrap();
    let f_meas = plain.figures.residual_frequency_hz.unwrap();
    assert!((f_meas / f_held - 1.0).abs() < 0.02, "{f_meas} vs {f_held}");

    // ZV at the default (analytic, ζ = 0) tuning: at least 90 % less.
    let zv = run_closed_loop(&setup, &stiff_move(ShaperKind::Zv)).unwrap();
    assert_eq!(zv.shaper_frequency_hz, Some(f_held));
    let r_zv = zv.figures.residual_vibration.unwrap();
    let cut = 1.0 - r_zv / r0;
    assert!(cut >= 0.9, "ZV cut {:.1} %: {r_zv} vs {r0}", 100.0 * cut);
    // ZVD is more robust to the untuned damping: cuts at least as much.
    let zvd = run_closed_loop(&setup, &stiff_move(ShaperKind::Zvd)).unwrap();
    let r_zvd = zvd.figures.residual_vibration.unwrap();
    assert!(r_zvd <= r_zv, "{r_zvd} vs {r_zv}");
    // Tuned to the measured residual (frequency and damping): at least 99 %.
    let zeta = plain.figures.residual_damping.unwrap();
    let tuned = ControlConfig {
        shaper_frequency: Some(f_meas / (1.0 - zeta * zeta).sqrt()),
        shaper_damping: zeta,
        ..stiff_move(ShaperKind::Zv)
    };
    let r_t = run_closed_loop(&setup, &tuned)
        .unwrap()
        .figures
        .residual_vibration
        .unwrap();
    assert!(r_t < 0.01 * r0, "tuned ZV {r_t} vs {r0}");
    println!(
        "residual: none {r0:.4e} m, ZV {r_zv:.4e} m ({:.2} % less), ZVD {r_zvd:.4e} m ({:.2} % less), ZV tuned {r_t:.4e} m ({:.3} % less)",
        100.0 * cut,
        100.0 * (1.0 - r_zvd / r0),
        100.0 * (1.0 - r_t / r0)
    );
}

#[test]
fn torque_stays_within_the_limit_and_saturation_is_flagged() {
    let setup = Setup::default();
    let cfg = ControlConfig {
        reference: ReferenceKind::Step,
        torque_limit: 0.3, // a 0.5 rad step asks Kp·0.5 = 10 N·m
        control_period: 0.0,
        sample_period: Some(0.0),
        ..ControlConfig::default()
    };
    let run = run_closed_loop(&setup, &cfg).unwrap();
    assert!(run.saturated);
    assert!(run.figures.saturated_fraction > 0.0);
    let tau = run.data.column("torque").unwrap();
    assert!(tau.iter().all(|t| t.abs() <= 0.3), "torque above the limit");
    assert!(tau.iter().any(|t| t.abs() == 0.3));
    assert!(run.figures.peak_torque <= 0.3);
    // The default design does not saturate at all.
    let run = run_closed_loop(&setup, &ControlConfig::default()).unwrap();
    assert!(!run.saturated, "{:?}", run.figures);
    assert!(run.figures.peak_torque < 0.5 * ControlConfig::default().torque_limit);
}

#[test]
fn unstable_gains_are_an_error_naming_them() {
    let setup = Setup::default();
    // Negative derivative gain: the hub is pumped, not damped.
    let neg = ControlConfig {
        kd: -0.5,
        torque_limit: 100.0,
        ..ControlConfig::default()
    };
    // Huge gains at a slow control period.
    let slow = ControlConfig {
        kp: 1000.0,
        kd: 10.0,
        control_period: 0.05,
        torque_limit: 1e4,
        ..ControlConfig::default()
    };
    // End-acceleration feedback of the wrong sign and size.
    let end = ControlConfig {
        end_feedback: EndFeedback::Acceleration,
        end_gain: -5.0,
        torque_limit: 100.0,
        ..ControlConfig::default()
    };
    for (cfg, kp) in [(neg, "kp = 20"), (slow, "kp = 1000"), (end, "kp = 20")] {
        match run_closed_loop(&setup, &cfg) {
            Err(e @ ControlError::Diverged { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains(kp) && msg.contains("kd = "), "{msg}");
                assert!(msg.contains("control period"), "{msg}");
            }
            other => panic!("{cfg:?}: expected divergence, got {other:?}"),
        }
    }
    // Out-of-range settings are refused before anything runs.
    let bad = ControlConfig {
        torque_limit: 0.0,
        ..ControlConfig::default()
    };
    let e = run_closed_loop(&setup, &bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        "torque limit (N·m) must be a number in 1e-6..=10000, got '0'"
    );
}

#[test]
fn runs_are_deterministic() {
    let setup = Setup::default();
    let cfg = ControlConfig {
        shaper: ShaperKind::Zvd,
        end_feedback: EndFeedback::Deflection,
        end_gain: 1.0,
        ..ControlConfig::default()
    };
    let a = run_closed_loop(&setup, &cfg).unwrap();
    let b = run_closed_loop(&setup, &cfg).unwrap();
    for (x, y) in a.data.columns.iter().zip(&b.data.columns) {
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    assert_eq!(a.figures, b.figures);
    assert!(a.data.columns.iter().flatten().all(|v| v.is_finite()));
}

fn flexarm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexarm"))
}

#[test]
fn control_command_writes_csv_and_figures() {
    let dir = std::env::temp_dir().join(format!("flexarm-control-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let out = flexarm()
        .args(["control", "--duration", "2", "--shaper", "zv", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Figures JSON on stdout when only --out is given.
    let fig: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(fig["figures"]["settling_time"].as_f64().is_some(), "{fig}");
    assert_eq!(fig["saturated"], false);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with(
        "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration,reference\n"
    ));
    let data = DataSet::from_csv(&text, &ImportOptions::default()).unwrap();
    assert!((data.column("reference").unwrap().last().unwrap() - 0.5).abs() < 1e-12);

    let out = flexarm().args(["control", "--kd", "abc"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--kd") && err.contains("N·m·s/rad") && err.contains("-1000..=1000"),
        "{err}"
    );
    let out = flexarm()
        .args(["control", "--reference", "ramp"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--reference"));
    std::fs::remove_dir_all(&dir).ok();
}
