//! Unit tests of the FD solver: its step, limits and rest state.

use super::*;

#[test]
fn dt_matches_physics_md() {
    // docs/physics.md: 0.24 ms at n = 20, λ = 0.25; 15 µs at n = 80.
    let arm = ArmParams::sheffield();
    let s = FdSolver::new(&arm, 20, 0.25).unwrap();
    assert!((s.dt() - 2.436e-4).abs() < 2e-7, "{}", s.dt());
    let s = FdSolver::new(&arm, 80, 0.25).unwrap();
    assert!((s.dt() - 1.52e-5).abs() < 1e-7, "{}", s.dt());
}

#[test]
fn rest_stays_at_rest() {
    let mut s = FdSolver::new(&ArmParams::sheffield(), 20, 0.25).unwrap();
    s.step_n(&[0.0; 1000]).unwrap();
    assert_eq!(s.outputs(), Outputs::default());
}

#[test]
fn first_step_acceleration_is_torque_over_hub_inertia() {
    // At t = 0 only the hub row sees the torque: θ̈ = τ/I_h exactly.
    let arm = ArmParams::sheffield();
    let mut s = FdSolver::new(&arm, 20, 0.25).unwrap();
    s.step(0.3).unwrap();
    let o = s.outputs();
    assert_eq!(s.time(), 0.0);
    let expect = 0.3 / arm.hub_inertia;
    assert!((o.hub_acceleration - expect).abs() < 1e-9 * expect);
}

#[test]
fn rigid_body_limit_for_a_stiff_arm() {
    // A very stiff arm turns as one body: θ̈ = τ / (I_h + mL³/3 + M_p L²).
    let arm = ArmParams {
        youngs_modulus: 71e12,
        payload: 0.02,
        ..ArmParams::sheffield()
    };
    let mut s = FdSolver::new(&arm, 10, 0.25).unwrap();
    let steps = (0.2 / s.dt()) as usize;
    s.step_n(&vec![0.1; steps]).unwrap();
    let t = s.time();
    let expect = 0.5 * 0.1 / arm.rigid_inertia() * t * t;
    let got = s.hub_angle();
    assert!((got - expect).abs() < 0.01 * expect, "{got} vs {expect}");
}

#[test]
fn stability_limit_without_and_with_damping() {
    let arm = ArmParams::sheffield();
    assert_eq!(stability_limit(&arm), 0.25);
    let damped = ArmParams {
        damping: 0.5,
        ..arm
    };
    let lim = stability_limit(&damped);
    let s = FdSolver::new(&damped, 20, lim).unwrap();
    let (c, d) = s.constants();
    assert!((c + d / 2.0 - 0.25).abs() < 1e-12, "{c} {d}");
    assert!(matches!(
        FdSolver::new(&damped, 20, lim * 1.001),
        Err(FdError::Unstable { .. })
    ));
}

#[test]
fn the_schemes_energy_is_conserved_without_losses() {
    // Undamped, unforced after a push, no friction: the leapfrog invariant
    // holds to round-off (a check of fd/energy.rs's weights), with a payload
    // so the tip row's weight is tested too.
    let arm = ArmParams {
        payload: 0.02,
        ..ArmParams::sheffield()
    };
    let mut s = FdSolver::new(&arm, 20, 0.25).unwrap();
    s.step_n(&[0.05; 400]).unwrap();
    let e0 = s.energy();
    assert!(e0 > 0.0);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        s.step(0.0).unwrap();
        worst = worst.max((s.energy() - e0).abs() / e0);
    }
    // Round-off only: 2e-10 measured over these 20 000 steps (the levels'
    // differences lose digits to the rigid drift); a wrong weight in the
    // energy moves it by the share of that term, 1e-4 or more.
    assert!(worst < 1e-9, "{worst}");
}
