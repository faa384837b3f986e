//! The hub's friction and drive limits (docs/physics.md §7) against their
//! oracles: friction never adds energy to the scheme and stops the hub in
//! finite time; a rigid arm under Coulomb friction decelerates at
//! `F_c / (I_h + mL³/3 + M_p L²)`; the drive's dead zone and saturation
//! are exact input maps; off, the solver is the linear arm's bit for bit.

use flexarm::engine::sim::arm::{ArmParams, FdError, FdSolver, Hub};

fn solver(arm: &ArmParams, n: usize, hub: Hub) -> FdSolver {
    FdSolver::new(arm, n, 0.25).unwrap().with_hub(&hub).unwrap()
}

/// After a push, free: the scheme's energy per step, and the first step
/// from which the hub angle never changes again (if any).
fn push_then_free(
    s: &mut FdSolver,
    torque: f64,
    push_s: f64,
    free_s: f64,
) -> (Vec<f64>, Option<usize>) {
    let push = (push_s / s.dt()) as usize;
    let free = (free_s / s.dt()) as usize;
    s.step_n(&vec![torque; push]).unwrap();
    let mut energy = vec![s.energy()];
    let mut still_from = None;
    let mut last = s.hub_angle();
    for k in 0..free {
        s.step(0.0).unwrap();
        energy.push(s.energy());
        let theta = s.hub_angle();
        if theta == last {
            still_from.get_or_insert(k);
        } else {
            still_from = None;
        }
        last = theta;
    }
    (energy, still_from)
}

/// The largest rise of the energy from one step to the next, relative to
/// the energy at the start.
fn worst_rise(energy: &[f64]) -> f64 {
    energy
        .windows(2)
        .map(|w| (w[1] - w[0]) / energy[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn friction_never_adds_energy_and_stops_the_hub() {
    // Undamped beam: the only loss is the hub's friction.
    let arm = ArmParams::sheffield();
    for hub in [
        Hub {
            coulomb_friction: 0.01,
            ..Hub::default()
        },
        Hub {
            coulomb_friction: 0.004,
            viscous_friction: 0.002,
            ..Hub::default()
        },
    ] {
        let mut s = solver(&arm, 20, hub);
        let (energy, _) = push_then_free(&mut s, 0.05, 0.2, 6.0);
        let e0 = energy[0];
        assert!(e0 > 0.0);
        // Round-off of the energy is 2e-10 of it over 20 000 steps (the
        // lossless test in fd/tests.rs); friction's own rises would be of
        // the order of a step's work, 1e-5 of it here.
        let rise = worst_rise(&energy);
        assert!(rise < 1e-9, "{hub:?}: energy rose by {rise:e} of the start");
        let end = *energy.last().unwrap();
        assert!(end < 0.9 * e0, "{hub:?}: {end} of {e0}");
        // Stopped in finite time: still (to the bit) over the last 2 s. The
        // undamped beam goes on ringing against the held hub and slips it
        // now and then until friction has taken enough of its energy (about
        // 11 s here); a little structural damping (ζ = 0.5 %) ends that
        // sooner without changing the law.
        let damped = ArmParams {
            damping: 0.01 * (arm.mass_per_length() * arm.flexural_rigidity()).sqrt(),
            ..arm
        };
        let mut s = FdSolver::new(&damped, 20, 0.24)
            .unwrap()
            .with_hub(&hub)
            .unwrap();
        let (energy, still_from) = push_then_free(&mut s, 0.05, 0.2, 8.0);
        let still = still_from.expect("the hub stops");
        let steps = energy.len() - 1;
        assert!(
            (steps - still) as f64 * s.dt() > 2.0,
            "{hub:?}: still only from step {still} of {steps}"
        );
        assert_eq!(s.outputs().hub_velocity, 0.0);
    }
    // Without friction the same push keeps the hub turning.
    let mut s = solver(&arm, 20, Hub::default());
    let (_, still_from) = push_then_free(&mut s, 0.05, 0.2, 2.0);
    assert_eq!(still_from, None);
}

#[test]
fn viscous_friction_alone_dissipates_without_stopping() {
    let arm = ArmParams::sheffield();
    let hub = Hub {
        viscous_friction: 0.01,
        ..Hub::default()
    };
    let mut s = solver(&arm, 20, hub);
    let (energy, still_from) = push_then_free(&mut s, 0.05, 0.2, 4.0);
    assert!(worst_rise(&energy) < 1e-9);
    assert!(*energy.last().unwrap() < 0.5 * energy[0]);
    // A linear drag slows the hub exponentially: never exactly still.
    assert_eq!(still_from, None);
}

#[test]
fn a_rigid_arm_decelerates_at_the_closed_form_rate() {
    // A very stiff arm turns as one body of inertia I = I_h + mL³/3 + M_p L²:
    // pushed by τ against F_c for t₁, then free, it decelerates at F_c/I
    // and first comes to rest at t₁·τ/F_c. The torque's steps ring the light
    // hub against the beam (375 Hz, ±35 % of the velocity, undamped): the
    // rate is the least-squares slope over 0.8 s of sliding, where the
    // ringing averages out.
    let arm = ArmParams {
        youngs_modulus: 71e12,
        payload: 0.02,
        ..ArmParams::sheffield()
    };
    let (tau, fc, t1) = (0.1, 0.005, 0.05);
    let hub = Hub {
        coulomb_friction: fc,
        ..Hub::default()
    };
    let inertia = arm.rigid_inertia();
    // n = 20: the grid's own rigid inertia (trapezoidal cells) is within
    // 0.1 % of the closed form's (0.36 % at n = 10).
    let mut s = solver(&arm, 20, hub);
    let push = (t1 / s.dt()).round() as usize;
    let t1 = push as f64 * s.dt();
    s.step_n(&vec![tau; push]).unwrap();
    let stop = t1 * tau / fc;
    let (mut times, mut speeds) = (Vec::new(), Vec::new());
    let mut first_rest = None;
    while s.time() < 1.5 * stop {
        s.step(0.0).unwrap();
        let (t, v) = (s.time(), s.outputs().hub_velocity);
        // The sliding phase, away from its two kinks.
        if t > t1 + 0.05 && t < stop - 0.1 {
            times.push(t);
            speeds.push(v);
        }
        if v <= 0.0 {
            first_rest.get_or_insert(t);
        }
    }
    // Least-squares slope of the sliding phase's velocity.
    let k = times.len() as f64;
    let (mt, mv) = (
        times.iter().sum::<f64>() / k,
        speeds.iter().sum::<f64>() / k,
    );
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (t, v) in times.iter().zip(&speeds) {
        sxy += (t - mt) * (v - mv);
        sxx += (t - mt) * (t - mt);
    }
    let rate = -sxy / sxx;
    let expect = fc / inertia;
    assert!(
        (rate - expect).abs() < 0.005 * expect,
        "deceleration {rate} rad/s², closed form {expect}"
    );
    // Where it comes to rest: θ = ½·a₁·t₁² + ω₁²/(2·F_c/I), a₁ = (τ − F_c)/I
    // (0.7 % beyond it: the ringing hub sticks for moments while it starts
    // and ends sliding, where the rigid body would not).
    let a1 = (tau - fc) / inertia;
    let w1 = a1 * t1;
    let rest = 0.5 * a1 * t1 * t1 + w1 * w1 / (2.0 * expect);
    let theta = s.hub_angle();
    assert!(
        (theta - rest).abs() < 0.01 * rest,
        "at rest at {theta} rad, closed form {rest} rad"
    );
    assert!(first_rest.is_some_and(|t| t < stop));
}

#[test]
fn the_drive_is_applied_as_an_exact_map() {
    // Stepping the solver with a drive equals stepping the linear solver
    // with the drive's torque, bit for bit.
    let arm = ArmParams::sheffield();
    let hub = Hub {
        torque_limit: 0.03,
        dead_zone: 0.01,
        ..Hub::default()
    };
    let mut nonlinear = solver(&arm, 20, hub);
    let mut linear = solver(&arm, 20, Hub::default());
    for k in 0..3000 {
        let u = 0.05 * ((k as f64) * 0.013).sin();
        nonlinear.step(u).unwrap();
        linear.step(hub.drive(u)).unwrap();
        assert_eq!(nonlinear.outputs(), linear.outputs(), "step {k}");
    }
    // And the linear solver is the plain one (no hub given).
    let mut plain = FdSolver::new(&arm, 20, 0.25).unwrap();
    let mut off = solver(&arm, 20, Hub::default());
    for k in 0..3000 {
        let u = 0.05 * ((k as f64) * 0.013).sin();
        plain.step(u).unwrap();
        off.step(u).unwrap();
    }
    assert_eq!(plain.outputs(), off.outputs());
}

#[test]
fn friction_needs_a_hub_and_values_are_checked() {
    let pin = ArmParams {
        hub_inertia: 0.0,
        ..ArmParams::sheffield()
    };
    let e = FdSolver::new(&pin, 20, 0.25)
        .unwrap()
        .with_hub(&Hub {
            coulomb_friction: 0.01,
            ..Hub::default()
        })
        .unwrap_err();
    assert!(matches!(e, FdError::FrictionWithoutHub { .. }));
    assert_eq!(
        e.to_string(),
        "coulomb friction (N·m) must be 0 with hub inertia 0 (a bare pin has no hub for friction to act on), got 0.01"
    );
    // A pin may still have a drive.
    assert!(
        FdSolver::new(&pin, 20, 0.25)
            .unwrap()
            .with_hub(&Hub {
                torque_limit: 0.02,
                ..Hub::default()
            })
            .is_ok()
    );
    let e = FdSolver::new(&ArmParams::sheffield(), 20, 0.25)
        .unwrap()
        .with_hub(&Hub {
            dead_zone: f64::NAN,
            ..Hub::default()
        })
        .unwrap_err();
    assert!(e.to_string().starts_with("dead zone (N·m) must be"), "{e}");
}

#[test]
fn the_friction_preset_on_the_command_line() {
    use crate::common::flexarm_line;
    let run = |line: &str| {
        let (ok, out, err) = flexarm_line(line);
        assert!(ok, "{line}: {err}");
        out
    };
    let base = "simulate --duration 0.5";
    let linear = run(base);
    let preset = run(&format!("{base} --preset sheffield-friction"));
    let spelled = run(&format!(
        "{base} --coulomb-friction 0.01 --viscous-friction 0.002 --motor-torque-limit 0.04 --dead-zone 0.004"
    ));
    assert_eq!(preset, spelled);
    assert_ne!(preset, linear);
    assert_eq!(run(&format!("{base} --preset sheffield")), linear);
    // An option given wins over the preset's default.
    let off = run(&format!(
        "{base} --preset sheffield-friction --coulomb-friction 0 --viscous-friction 0 --motor-torque-limit 0 --dead-zone 0"
    ));
    assert_eq!(off, linear);
    // The torque column is the command: the same with and without the hub.
    let torque = |csv: &str| -> Vec<String> {
        csv.lines()
            .skip_while(|l| l.starts_with('#'))
            .map(|l| l.split(',').nth(1).unwrap_or_default().to_string())
            .collect()
    };
    assert_eq!(torque(&preset), torque(&linear));
    // Every command that takes the arm takes the preset and the fields.
    for line in [
        "modes --preset sheffield-friction --count 2",
        "control --preset sheffield-friction --duration 0.2",
        "sweep --preset sheffield-friction --param payload --from 0 --to 0.01 --steps 2 --duration 0.2",
    ] {
        run(line);
    }
    let (ok, _, err) = flexarm_line("simulate --preset friction");
    assert!(!ok);
    assert!(
        err.contains(
            "--preset: preset must be one of sheffield, sheffield-friction, got 'friction'"
        ),
        "{err}"
    );
    let (ok, _, err) = flexarm_line("simulate --hub-inertia 0 --coulomb-friction 0.01");
    assert!(!ok);
    assert!(
        err.contains("--coulomb-friction: coulomb friction (N·m) must be 0 with hub inertia 0"),
        "{err}"
    );
    let (ok, _, err) = flexarm_line("modes --dead-zone -1");
    assert!(!ok);
    assert!(
        err.contains("--dead-zone: dead zone (N·m) must be a number in 0..=10, got '-1'"),
        "{err}"
    );
}
