//! The analytic mode 1 of the arm with the hub held by the PD's stiffness:
//! the default tuning of the input shaper.
//!
//! Under hub PD control the hub is no longer free: at a frequency ω the
//! controller adds `-Kp θ` (and `-Kd θ̇`, left out here) to the hub moment
//! balance `I_h θ̈ - EI y_xx(0) = τ`. A torsional spring `Kp` enters the
//! frequency equation of docs/physics.md exactly as an inertia `-Kp/ω²` does, so
//! with `ω² = λ⁴ EI/(m L⁴)`
//!
//! ```text
//! η(λ) = (I_h - Kp/ω²)/(m L³) = I_h/(m L³) - Kp L/(EI λ⁴)
//! ```
//!
//! and the modes are the roots of `F(λ, η(λ), μ)`. The rigid-body root at 0
//! becomes the first root: the hub and beam swinging on the spring, which
//! is what a reference move excites most. `Kp = 0` gives the free arm's
//! mode 1; `Kp → ∞` the clamped-free beam (λ₁ = 1.8751 without payload).
//! Kd damps and shifts this mode; measure the closed loop's residual
//! ([`super::Figures::residual_frequency_hz`]) when that matters.

use crate::engine::sim::arm::{ArmParams, frequency_equation, natural_frequencies};

/// The first natural frequency (Hz) of the arm with a hub spring `kp`
/// (N·m/rad), or `None` for a non-physical arm.
pub fn held_hub_mode1(arm: &ArmParams, kp: f64) -> Option<f64> {
    if kp <= 0.0 {
        return natural_frequencies(arm, 1).first().copied();
    }
    let m = arm.mass_per_length();
    let ei = arm.flexural_rigidity();
    let l = arm.length;
    if !(m > 0.0 && ei > 0.0 && l > 0.0 && kp.is_finite()) {
        return None;
    }
    let eta0 = arm.hub_inertia / (m * l.powi(3));
    let mu = arm.payload / (m * l);
    let g = |lam: f64| frequency_equation(lam, eta0 - kp * l / (ei * lam.powi(4)), mu);
    // G → -∞ as λ → 0 (the spring term); the first sign change is mode 1,
    // below the pinned-free λ₁ of the free arm (≤ 3.93) for any Kp ≥ 0.
    let step = 1e-3;
    let mut lo = step;
    let mut g_lo = g(lo);
    while lo < 10.0 {
        let hi = lo + step;
        let g_hi = g(hi);
        if g_lo.signum() != g_hi.signum() {
            let (mut a, mut b, mut ga) = (lo, hi, g_lo);
            for _ in 0..100 {
                let mid = 0.5 * (a + b);
                let gm = g(mid);
                if gm.signum() == ga.signum() {
                    a = mid;
                    ga = gm;
                } else {
                    b = mid;
                }
            }
            let lam = 0.5 * (a + b);
            return Some(lam * lam * (ei / m).sqrt() / (2.0 * std::f64::consts::PI * l * l));
        }
        lo = hi;
        g_lo = g_hi;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_free_and_clamped() {
        let arm = ArmParams::sheffield();
        let free = natural_frequencies(&arm, 1)[0];
        assert_eq!(held_hub_mode1(&arm, 0.0), Some(free));
        // A tiny spring: a low swinging mode near sqrt(Kp/J)/(2π).
        let kp = 1e-4;
        let f = held_hub_mode1(&arm, kp).unwrap();
        let rigid = (kp / arm.rigid_inertia()).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((f / rigid - 1.0).abs() < 1e-3, "{f} vs {rigid}");
        // A very stiff spring: clamped-free, λ₁ = 1.8751.
        let scale = (arm.flexural_rigidity() / arm.mass_per_length()).sqrt()
            / (2.0 * std::f64::consts::PI * arm.length.powi(2));
        let f = held_hub_mode1(&arm, 1e9).unwrap();
        assert!(((f / scale).sqrt() - 1.8751).abs() < 1e-3, "{f}");
    }
}
