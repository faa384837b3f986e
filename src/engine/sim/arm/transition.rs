//! The FD scheme's own modes: the eigenvalues of its one-step transition
//! matrix, mapped to Hz. They are what a perfect identification of data
//! simulated at these segments and stability factor would return (the
//! analytic modes are what the continuous beam has; the scheme is a little
//! off them, at second order in Δx).
//!
//! The scheme is linear and, unforced, advances the state
//!
//! ```text
//! x^j = (s^{j-1}, y_1^{j-1} … y_n^{j-1},  s^j, y_1^j … y_n^j)     (s, the hub slope,
//! x^{j+1} = Φ x^j                                                  absent for a bare pin)
//! ```
//!
//! (the ghost points are functions of these: `y_{-1} = y_1 - 2Δx·s`, or
//! `-y_1` for a pinned hub; `y_{n+1} = 2y_n - y_{n-1}`). Column `k` of `Φ`
//! is one step of the real solver ([`FdSolver::step`], zero torque) from
//! the `k`-th unit state, so `Φ` is the code's scheme, damping and payload
//! included, not a re-derivation of it. Each eigenvalue `z` gives
//! `s = ln(z)/Δt` (`core::modes`); the rigid body is the double eigenvalue
//! at `z = 1` (a Jordan block, which the eigensolver splits by about
//! `sqrt(ε)`, far below [`RIGID_BELOW_HZ`]).
//!
//! Cost: `2(n+1)` steps and one dense eigenvalue problem of that size,
//! O(n³): a millisecond at n = 20, a fraction of a second at n = 200.

use super::ArmParams;
use super::fd::{FdError, FdSolver};
use crate::engine::core::modes::{Mode, PoleModes, pole_modes};

/// Eigenvalues of Φ whose continuous equivalent is below this (Hz) are the
/// rigid body's pair.
pub const RIGID_BELOW_HZ: f64 = 1e-3;

/// The modes of the FD scheme for `arm` at `segments` and `stability`: the
/// rigid body's poles and one mode per complex pair, ascending (all `n`
/// elastic modes of the grid; the top ones are the grid's, not the beam's).
pub fn scheme_modes(
    arm: &ArmParams,
    segments: usize,
    stability: f64,
) -> Result<PoleModes, FdError> {
    let proto = FdSolver::new(arm, segments, stability)?;
    let n = proto.n;
    let hub = usize::from(!proto.pinned);
    let half = n + hub;
    let size = 2 * half;
    let mut phi = nalgebra::DMatrix::<f64>::zeros(size, size);
    let mut state = vec![0.0; size];
    for k in 0..size {
        state.fill(0.0);
        state[k] = 1.0;
        let mut solver = proto.clone();
        load(&mut solver, &state[..half], &state[half..]);
        solver.step(0.0)?;
        for (r, v) in read(&solver).into_iter().enumerate() {
            phi[(r, k)] = v;
        }
    }
    let poles: Vec<(f64, f64)> = phi
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    Ok(pole_modes(&poles, proto.dt, RIGID_BELOW_HZ))
}

/// The elastic modes of [`scheme_modes`] (the rigid body left out).
pub fn scheme_frequencies(
    arm: &ArmParams,
    segments: usize,
    stability: f64,
) -> Result<Vec<Mode>, FdError> {
    scheme_modes(arm, segments, stability).map(|m| m.pairs)
}

/// Writes one level's state `(s?, y_1 … y_n)` into a level buffer and its
/// ghost points; returns the hub slope.
fn level(solver: &FdSolver, x: &[f64], buf: &mut [f64]) -> f64 {
    let n = solver.n;
    let (s, y) = if solver.pinned {
        (0.0, x)
    } else {
        (x[0], &x[1..])
    };
    buf.fill(0.0);
    buf[2..n + 2].copy_from_slice(y);
    // y_{-1}: from the hub slope, or the unforced pin.
    buf[0] = if solver.pinned {
        -y[0]
    } else {
        y[0] - 2.0 * solver.dx * s
    };
    buf[n + 2] = 2.0 * y[n - 1] - y[n - 2];
    if solver.pinned {
        (buf[2] - buf[0]) / (2.0 * solver.dx)
    } else {
        s
    }
}

/// Sets the solver's levels `j-1` (`prev`) and `j` (`cur`).
fn load(solver: &mut FdSolver, prev: &[f64], cur: &[f64]) {
    let mut p = std::mem::take(&mut solver.y1);
    let mut c = std::mem::take(&mut solver.y2);
    let sp = level(solver, prev, &mut p);
    let sc = level(solver, cur, &mut c);
    solver.y1 = p;
    solver.y2 = c;
    solver.s = [0.0, sp, sc];
}

/// The state after a step: levels `j` and `j+1`.
fn read(solver: &FdSolver) -> Vec<f64> {
    let n = solver.n;
    let mut out = Vec::with_capacity(2 * (n + 1));
    for (buf, s) in [(&solver.y1, solver.s[1]), (&solver.y2, solver.s[2])] {
        if !solver.pinned {
            out.push(s);
        }
        out.extend_from_slice(&buf[2..n + 2]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::sim::arm::natural_frequencies;

    #[test]
    fn the_scheme_has_one_rigid_body_and_undamped_modes() {
        let arm = ArmParams::sheffield();
        let m = scheme_modes(&arm, 20, 0.25).unwrap();
        assert_eq!(m.rigid_poles, 2, "{m:?}");
        assert!(
            m.real.is_empty() || m.real.iter().all(|p| *p < 0.0),
            "{m:?}"
        );
        // Leapfrog without damping keeps |z| = 1.
        for mode in &m.pairs[..5] {
            assert!(mode.damping.abs() < 1e-6, "{mode:?}");
        }
    }

    #[test]
    fn the_scheme_modes_converge_to_the_analytic_at_second_order() {
        let arm = ArmParams::sheffield();
        let exact = natural_frequencies(&arm, 3);
        let err = |n| {
            let m = scheme_frequencies(&arm, n, 0.25).unwrap();
            (0..3)
                .map(|k| (m[k].frequency_hz - exact[k]) / exact[k])
                .collect::<Vec<f64>>()
        };
        let (e20, e40, e80) = (err(20), err(40), err(80));
        for k in 0..3 {
            let r1 = e20[k] / e40[k];
            let r2 = e40[k] / e80[k];
            // Halving Δx divides the error by about 4.
            assert!((3.5..4.5).contains(&r1), "mode {}: {e20:?} {e40:?}", k + 1);
            assert!((3.5..4.5).contains(&r2), "mode {}: {e40:?} {e80:?}", k + 1);
        }
    }

    #[test]
    fn a_pinned_hub_and_damping_are_the_solver_s() {
        let arm = ArmParams {
            hub_inertia: 0.0,
            damping: 1e-3,
            ..ArmParams::sheffield()
        };
        let m = scheme_modes(&arm, 20, 0.2).unwrap();
        assert_eq!(m.rigid_poles, 2, "{m:?}");
        assert!(m.pairs[0].damping > 0.0, "{:?}", m.pairs[0]);
    }
}
