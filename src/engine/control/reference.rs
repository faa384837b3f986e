//! Reference trajectories θ_ref(t) for the hub angle and the feedforward
//! input shapers (ZV, ZVD) applied to them.
//!
//! Trajectories of a rest-to-rest move of `target` rad over the move time `T` s
//! (all start at t = 0 and hold `target` after T):
//!
//! ```text
//! step:       θ_ref = target                                  t ≥ 0
//! smooth:     θ_ref = target (t/T - sin(2π t/T)/(2π))         cycloidal: velocity and
//!                                                             acceleration start and end at 0
//! bang-bang:  θ̈_ref = +a on [0, T/2), -a on [T/2, T),  a = 4 target/T²
//!             θ_ref = a t²/2 (first half),  target - a (T - t)²/2 (second half)
//! ```
//!
//! Input shaping (Singer & Seering 1990): the reference is convolved with a
//! train of impulses whose amplitudes sum to 1, so the final value is kept,
//! and whose response at the tuned mode (natural frequency `f` Hz, damping
//! ratio ζ) cancels. With `K = exp(-ζπ/sqrt(1-ζ²))` and the damped
//! half-period `Δ = 1/(2 f sqrt(1-ζ²))`:
//!
//! ```text
//! ZV:   A = [1, K]/(1+K),           t = [0, Δ]
//! ZVD:  A = [1, 2K, K²]/(1+K)²,     t = [0, Δ, 2Δ]
//! ```
//!
//! ZV is exact at the tuned mode; ZVD also has a zero slope of the residual
//! against the frequency there (robust to ±≈ 20 % mistuning) at the price
//! of a move longer by Δ.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

pub use crate::engine::core::choice::ParseChoiceError;
use crate::engine::core::choice::choice;

choice! {
    /// The shape of the reference move.
    #[derive(Default)]
    pub enum ReferenceKind: "reference" {
        /// A jump to the target at t = 0 (the move time is not used).
        Step = "step" => "Step",
        /// Cycloidal move over the move time (zero velocity and acceleration at both ends).
        #[default]
        Smooth = "smooth" => "Smooth (cycloidal)",
        /// Rest-to-rest move with constant ±a acceleration, switching at half the move time.
        BangBang = "bang-bang" => "Bang-bang acceleration",
    }
}

choice! {
    /// Feedforward input shaper applied to the reference.
    #[derive(Default)]
    pub enum ShaperKind: "shaper" {
        /// The reference as it is.
        #[default]
        None = "none" => "None",
        /// Zero vibration: two impulses.
        Zv = "zv" => "ZV",
        /// Zero vibration and derivative: three impulses.
        Zvd = "zvd" => "ZVD",
    }
}

/// The unshaped reference of a move, rad, at time `t` s.
pub fn trajectory(kind: ReferenceKind, target: f64, move_time: f64, t: f64) -> f64 {
    if t < 0.0 {
        return 0.0;
    }
    if kind == ReferenceKind::Step || t >= move_time {
        return target;
    }
    let s = t / move_time;
    match kind {
        ReferenceKind::Step => target,
        ReferenceKind::Smooth => {
            target * (s - crate::engine::core::maths::sin(2.0 * PI * s) / (2.0 * PI))
        }
        ReferenceKind::BangBang => {
            // In units of the move: θ/target = 2 s² for s < 1/2, 1 - 2(1-s)².
            if s < 0.5 {
                target * 2.0 * s * s
            } else {
                target * (1.0 - 2.0 * (1.0 - s) * (1.0 - s))
            }
        }
    }
}

/// An impulse train: amplitudes (summing to 1) and times (s), at most three.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Impulses {
    /// Number of impulses in use (1 for no shaping).
    pub count: usize,
    /// Amplitudes, the first `count` in use.
    pub amplitudes: [f64; 3],
    /// Times, s, the first `count` in use, ascending from 0.
    pub times: [f64; 3],
}

impl Impulses {
    /// The impulses of `kind` tuned to `frequency` Hz (undamped natural
    /// frequency) and damping ratio `damping` (0 ≤ ζ < 1; checked by the caller).
    pub fn new(kind: ShaperKind, frequency: f64, damping: f64) -> Impulses {
        let root = (1.0 - damping * damping).sqrt();
        let k = crate::engine::core::maths::exp(-damping * PI / root);
        let half = 1.0 / (2.0 * frequency * root);
        match kind {
            ShaperKind::None => Impulses {
                count: 1,
                amplitudes: [1.0, 0.0, 0.0],
                times: [0.0; 3],
            },
            ShaperKind::Zv => Impulses {
                count: 2,
                amplitudes: [1.0 / (1.0 + k), k / (1.0 + k), 0.0],
                times: [0.0, half, 0.0],
            },
            ShaperKind::Zvd => {
                let d = (1.0 + k) * (1.0 + k);
                Impulses {
                    count: 3,
                    amplitudes: [1.0 / d, 2.0 * k / d, k * k / d],
                    times: [0.0, half, 2.0 * half],
                }
            }
        }
    }

    /// The time of the last impulse, s: how much longer the shaped move is.
    pub fn span(&self) -> f64 {
        self.times[self.count - 1]
    }

    /// `Σ A_i f(t - t_i)`: the shaped value of the signal `f` at `t`.
    pub fn apply(&self, t: f64, f: impl Fn(f64) -> f64) -> f64 {
        self.amplitudes[..self.count]
            .iter()
            .zip(&self.times[..self.count])
            .map(|(a, ti)| a * f(t - ti))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectories_are_rest_to_rest() {
        for kind in [ReferenceKind::Smooth, ReferenceKind::BangBang] {
            let (tgt, tm) = (0.5, 1.0);
            assert_eq!(trajectory(kind, tgt, tm, -0.1), 0.0);
            assert!(trajectory(kind, tgt, tm, 0.0).abs() < 1e-15);
            assert!((trajectory(kind, tgt, tm, 0.5) - 0.25).abs() < 1e-12);
            assert_eq!(trajectory(kind, tgt, tm, 1.0), tgt);
            // Zero velocity at both ends (one-sided differences).
            let h = 1e-6;
            assert!(trajectory(kind, tgt, tm, h).abs() / h < 1e-5);
            assert!((tgt - trajectory(kind, tgt, tm, tm - h)).abs() / h < 1e-5);
        }
        // Bang-bang acceleration is ±4 target / T².
        let f = |t| trajectory(ReferenceKind::BangBang, 0.5, 1.0, t);
        let h = 1e-4;
        let acc = |t: f64| (f(t + h) - 2.0 * f(t) + f(t - h)) / (h * h);
        assert!((acc(0.2) - 2.0).abs() < 1e-6);
        assert!((acc(0.8) + 2.0).abs() < 1e-6);
        assert_eq!(trajectory(ReferenceKind::Step, 0.5, 1.0, 0.0), 0.5);
    }

    #[test]
    fn shaper_impulses_cancel_the_tuned_mode() {
        // The residual of an impulse train on a mode (ω, ζ):
        // |Σ A_i e^{ζω t_i} e^{iω_d t_i}| must vanish.
        for (f, z) in [(11.85, 0.0), (3.0, 0.05), (5.0, 0.3)] {
            for kind in [ShaperKind::Zv, ShaperKind::Zvd] {
                let imp = Impulses::new(kind, f, z);
                let w = 2.0 * PI * f;
                let wd = w * (1.0 - z * z).sqrt();
                let (mut re, mut im) = (0.0, 0.0);
                for i in 0..imp.count {
                    let e = (z * w * imp.times[i]).exp() * imp.amplitudes[i];
                    re += e * (wd * imp.times[i]).cos();
                    im += e * (wd * imp.times[i]).sin();
                }
                assert!(re.hypot(im) < 1e-12, "{kind:?} {f} {z}: {re} {im}");
                let sum: f64 = imp.amplitudes[..imp.count].iter().sum();
                assert!((sum - 1.0).abs() < 1e-15);
            }
        }
        let zv = Impulses::new(ShaperKind::Zv, 10.0, 0.0);
        assert_eq!(zv.amplitudes[..2], [0.5, 0.5]);
        assert!((zv.span() - 0.05).abs() < 1e-15);
        assert_eq!(Impulses::new(ShaperKind::None, 10.0, 0.0).span(), 0.0);
    }

    #[test]
    fn choices_parse_keys_and_labels() {
        assert_eq!("bang-bang".parse(), Ok(ReferenceKind::BangBang));
        assert_eq!(" ZVD ".parse(), Ok(ShaperKind::Zvd));
        let e = "ramp".parse::<ReferenceKind>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "reference must be one of step, smooth, bang-bang, got 'ramp'"
        );
    }
}
