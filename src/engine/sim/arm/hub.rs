//! The hub's nonlinearities (docs/physics.md §7): Coulomb and viscous hub
//! friction, and the motor drive's dead zone and torque saturation. All are
//! off by default ([`Hub::default`]), which leaves the arm linear and every
//! step of the FD scheme bit for bit what it was without them.
//!
//! **The drive** is an exact map of the commanded torque `u` (N·m): a dead
//! zone of half-width `δ` (no torque until `|u| > δ`, then `u − δ·sgn u`),
//! then a saturation at `±τ_max` (`τ_max = 0`: no limit):
//!
//! ```text
//! τ = clamp(dz_δ(u), −τ_max, τ_max),   dz_δ(u) = 0 for |u| ≤ δ, u − δ·sgn(u) otherwise
//! ```
//!
//! **The friction** is a stick–slip (set-valued) Coulomb law plus a viscous
//! term, `F ∈ F_c·Sign(θ̇) + b·θ̇` with `Sign(0) = [−1, 1]`: while the hub
//! is still, friction holds it against any moment up to `F_c`; once it
//! slides, friction is `F_c` against the motion. (Karnopp 1985 gives the
//! same law in continuous time with a small velocity band; Olsson et al.
//! 1998 survey the alternatives.) It is discretised by the Moreau–Jean rule
//! (Acary & Brogliato 2008, ch. 10): friction acts on the new half-step
//! velocity, which is a one-line shrink of the frictionless ("free")
//! increment, so the hub stops exactly, with no step limit of its own. A
//! smooth `F_c·tanh(θ̇/ω_s)` law was not chosen: it never stops the hub
//! (it is a steep viscous law near rest), and with the small `ω_s` that
//! makes it look like Coulomb friction it would limit the explicit step to
//! `Δt < 2·I_h·ω_s/F_c`.
//!
//! In slope increments per step, `d⁻ = s^j − s^{j−1}`, the free increment
//! `d* = d⁻ + (Δt²/I_h)·(τ + EI·y_xx(0))`, `a = (Δt²/I_h)·F_c` and
//! `β = Δt·b/I_h`:
//!
//! ```text
//! d⁺ = 0                                  if |d*| ≤ a        (stick)
//! d⁺ = (d* − a·sgn d*)/(1 + β)            otherwise          (slide)
//! ```
//!
//! The scheme's energy changes over a step by the friction's impulse
//! `g = d* − d⁺` times `−(d⁺ + d⁻)` (docs/physics.md §7), so friction
//! dissipates when `g·(d⁺ + d⁻) ≥ 0`. That fails only when the free motion
//! reverses within the step (`d*` against `d⁻`); for that step friction acts
//! on the centred velocity instead, `S = d⁺ + d⁻`, which always dissipates:
//!
//! ```text
//! S = 0                                   if |d* + d⁻| ≤ a
//! S = (d* + d⁻ − a·sgn(d* + d⁻))/(1 + β/2) otherwise,        d⁺ = S − d⁻
//! ```
//!
//! References: D. Karnopp, "Computer simulation of stick-slip friction in
//! mechanical dynamic systems", J. Dyn. Sys. Meas. Control 107 (1985)
//! 100–103; H. Olsson, K. J. Åström, C. Canudas de Wit, M. Gäfvert,
//! P. Lischinsky, "Friction models and friction compensation", Eur. J.
//! Control 4 (1998) 176–195; V. Acary, B. Brogliato, "Numerical Methods for
//! Nonsmooth Dynamical Systems", Springer 2008.

use serde::{Deserialize, Serialize};

/// The hub's friction and its drive's limits, SI units. `Default` is none
/// of them: the linear arm.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Hub {
    /// Coulomb (dry) hub friction `F_c`, N·m: the largest moment the still
    /// hub resists, and the friction of the sliding hub. 0 = none.
    pub coulomb_friction: f64,
    /// Viscous hub friction `b`, N·m·s (per rad/s). 0 = none.
    pub viscous_friction: f64,
    /// Motor torque limit `τ_max`, N·m: the drive saturates at `±τ_max`.
    /// 0 = no limit.
    pub torque_limit: f64,
    /// Half-width `δ` of the drive's dead zone, N·m. 0 = none.
    pub dead_zone: f64,
}

impl Hub {
    /// Whether the hub has friction (Coulomb or viscous).
    pub fn has_friction(&self) -> bool {
        self.coulomb_friction > 0.0 || self.viscous_friction > 0.0
    }

    /// Whether every nonlinearity is off: the linear arm.
    pub fn is_linear(&self) -> bool {
        *self == Hub::default()
    }

    /// The torque the motor applies for the commanded torque `u`, N·m: the
    /// dead zone, then the saturation (module docs). Exact: `u` itself
    /// when both are off.
    pub fn drive(&self, u: f64) -> f64 {
        let dz = self.dead_zone;
        let t = if dz > 0.0 {
            if u.abs() <= dz {
                0.0
            } else {
                u - dz.copysign(u)
            }
        } else {
            u
        };
        let lim = self.torque_limit;
        if lim > 0.0 { t.clamp(-lim, lim) } else { t }
    }
}

/// The new slope increment `d⁺` of a hub with friction (module docs):
/// `d_minus` the last increment `s^j − s^{j−1}`, `d_free` the frictionless
/// one, `a` the Coulomb friction's and `beta` the viscous friction's weight
/// (`(Δt²/I_h)·F_c` and `Δt·b/I_h`).
pub fn friction_increment(d_minus: f64, d_free: f64, a: f64, beta: f64) -> f64 {
    // Moreau–Jean: friction on the new half-step velocity.
    let d_plus = if d_free.abs() <= a {
        0.0
    } else {
        (d_free - a.copysign(d_free)) / (1.0 + beta)
    };
    if (d_free - d_plus) * (d_plus + d_minus) >= 0.0 {
        return d_plus;
    }
    // The free motion reverses within the step: friction on the centred
    // velocity, which never does positive work.
    let free_sum = d_free + d_minus;
    let sum = if free_sum.abs() <= a {
        0.0
    } else {
        (free_sum - a.copysign(free_sum)) / (1.0 + beta / 2.0)
    };
    sum - d_minus
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drive_is_the_dead_zone_then_the_saturation_exactly() {
        let hub = Hub {
            dead_zone: 0.25,
            torque_limit: 0.5,
            ..Hub::default()
        };
        // Inside the dead zone, at its edge: nothing.
        for u in [0.0, 0.1, -0.1, 0.25, -0.25] {
            assert_eq!(hub.drive(u), 0.0, "{u}");
        }
        // Beyond it, shifted by the half-width (exact binary fractions).
        assert_eq!(hub.drive(0.375), 0.125);
        assert_eq!(hub.drive(-0.5), -0.25);
        // Saturated at the limit: u − δ ≥ τ_max.
        assert_eq!(hub.drive(0.75), 0.5);
        assert_eq!(hub.drive(-3.0), -0.5);
        assert_eq!(hub.drive(1.0), 0.5);
        // Each alone.
        let sat = Hub {
            torque_limit: 0.5,
            ..Hub::default()
        };
        assert_eq!(sat.drive(0.3), 0.3);
        assert_eq!(sat.drive(-0.7), -0.5);
        let dz = Hub {
            dead_zone: 0.25,
            ..Hub::default()
        };
        assert_eq!(dz.drive(10.0), 9.75);
        // Off: the identity, bit for bit.
        for u in [0.0, -0.0, 1e-300, 0.1, -7.3, 1e30] {
            assert_eq!(Hub::default().drive(u).to_bits(), u.to_bits());
        }
        assert!(Hub::default().is_linear() && !hub.is_linear() && !hub.has_friction());
    }

    #[test]
    fn friction_sticks_slides_and_never_pushes() {
        // A still hub stays still while the free increment is within a.
        assert_eq!(friction_increment(0.0, 0.9, 1.0, 0.0), 0.0);
        assert_eq!(friction_increment(0.0, -1.0, 1.0, 0.0), 0.0);
        // Sliding: the free increment less a, then the viscous factor.
        assert_eq!(friction_increment(2.0, 3.0, 1.0, 0.0), 2.0);
        assert_eq!(friction_increment(2.0, 3.0, 1.0, 1.0), 1.0);
        assert_eq!(friction_increment(-2.0, -3.0, 0.0, 1.0), -1.5);
        // Reversal within the step (d* against d⁻): the centred rule.
        let d = friction_increment(0.5, -0.8, 1.0, 0.0);
        assert_eq!(d, -0.5); // |d* + d⁻| = 0.3 ≤ a: S = 0
        // Whatever the numbers, the impulse never adds energy:
        // (d* − d⁺)(d⁺ + d⁻) ≥ 0, and the slope never speeds up past free.
        let vals = [-3.0, -1.0, -0.4, -0.01, 0.0, 0.02, 0.3, 1.1, 2.5];
        for &dm in &vals {
            for &df in &vals {
                for &a in &[0.0, 0.05, 0.5, 2.0] {
                    for &beta in &[0.0, 0.1, 3.0] {
                        let dp = friction_increment(dm, df, a, beta);
                        assert!((df - dp) * (dp + dm) >= 0.0, "{dm} {df} {a} {beta}: {dp}");
                    }
                }
            }
        }
    }
}
