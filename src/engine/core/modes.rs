//! Modes of a discrete-time linear system: the continuous-time equivalent
//! of its poles (natural frequency in Hz, damping ratio), the rigid body,
//! and where a continuous mode above the Nyquist frequency shows up once
//! sampled. Shared by the FD scheme's own modes (`sim::arm`, poles of its
//! one-step transition matrix at the FD step) and the identified models'
//! (`validation::modes`, poles of A(q) at the sample period).
//!
//! A pole `z` of a system sampled every `T` seconds is `z = e^{sT}`, so its
//! continuous equivalent is the principal logarithm
//!
//! ```text
//! s = ln(z)/T = (ln|z| + i·arg z)/T,   ω_n = |s|,   f = ω_n/(2π) Hz,   ζ = -Re(s)/|s|
//! ```
//!
//! (for `s = -ζω_n ± iω_n·sqrt(1-ζ²)`, the second-order mode). `arg z ∈
//! (-π, π]`, so a sampled mode's damped frequency lies in `[0, 1/(2T)]`:
//! a continuous mode at `f` above the Nyquist frequency appears at its
//! alias `|f - m/T|` (the nearest multiple `m/T`), [`alias_hz`]. A real
//! pole near `z = 1` (|s| below the caller's resolution) is the rigid
//! body: a double integrator (hub angle) has two, a single one (hub
//! velocity) one. Other real poles (`z > 0`: a decaying exponential;
//! `z < 0`: no continuous equivalent, an artefact at the Nyquist
//! frequency) are kept apart, unexplained by any mode.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// One mode: natural frequency (Hz) and damping ratio (dimensionless;
/// 0 undamped, negative for a growing mode).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Natural frequency `ω_n/(2π)`, Hz.
    pub frequency_hz: f64,
    /// Damping ratio `ζ = -Re(s)/|s|`.
    pub damping: f64,
}

/// The poles of a sampled system sorted by what they mean.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PoleModes {
    /// Poles at (or within the resolution of) `z = 1`: the rigid body.
    pub rigid_poles: usize,
    /// One mode per complex-conjugate pair, ascending in frequency.
    pub pairs: Vec<Mode>,
    /// The remaining real poles, ascending.
    pub real: Vec<f64>,
}

/// `s = ln(z)/dt` of the pole `z = re + i·im` as `(Re s, Im s)`.
pub fn continuous(re: f64, im: f64, dt: f64) -> (f64, f64) {
    let r = (re * re + im * im).sqrt();
    (r.ln() / dt, im.atan2(re) / dt)
}

/// The mode of `s = (sr, si)` (rad/s).
pub fn mode_of_s(sr: f64, si: f64) -> Mode {
    let wn = (sr * sr + si * si).sqrt();
    Mode {
        frequency_hz: wn / (2.0 * PI),
        damping: if wn > 0.0 { -sr / wn } else { 0.0 },
    }
}

/// The pole `z = e^{sT}` with `Im z ≥ 0` of `mode` sampled every `dt` s
/// (the inverse of [`continuous`] below the Nyquist frequency).
pub fn pole_of_mode(mode: Mode, dt: f64) -> (f64, f64) {
    let wn = 2.0 * PI * mode.frequency_hz;
    let z = mode.damping;
    let sr = -z * wn;
    let si = wn * (1.0 - z * z).max(0.0).sqrt();
    let r = (sr * dt).exp();
    (r * (si * dt).cos(), r * (si * dt).sin())
}

/// Where a continuous mode at `f` Hz appears when sampled every `dt` s:
/// `|f - m/dt|` for the nearest whole `m`, in `[0, 1/(2dt)]`.
pub fn alias_hz(f: f64, dt: f64) -> f64 {
    let fs = 1.0 / dt;
    (f - (f / fs).round() * fs).abs()
}

/// The poles `p` (as `(re, im)`, conjugates both present) of a system
/// sampled every `dt` s, sorted: poles whose `|s|/(2π)` is below
/// `rigid_below_hz` count as the rigid body, complex pairs (`im > 0`; the
/// conjugate is not counted twice) become modes, other real poles stay
/// real. Non-finite poles are skipped.
pub fn pole_modes(p: &[(f64, f64)], dt: f64, rigid_below_hz: f64) -> PoleModes {
    let mut out = PoleModes::default();
    for &(re, im) in p {
        if !(re.is_finite() && im.is_finite()) {
            continue;
        }
        let (sr, si) = continuous(re, im, dt);
        let near_one = re > 0.0 && (sr * sr + si * si).sqrt() / (2.0 * PI) < rigid_below_hz;
        if near_one {
            out.rigid_poles += 1;
        } else if im > 0.0 {
            out.pairs.push(mode_of_s(sr, si));
        } else if im == 0.0 {
            out.real.push(re);
        }
    }
    out.pairs
        .sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out.real.sort_by(f64::total_cmp);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pole_built_from_a_mode_gives_it_back() {
        let dt = 0.005;
        for (f, zeta) in [(12.0, 0.0), (33.3, 0.02), (70.0, 0.3), (99.0, 0.7)] {
            let m = Mode {
                frequency_hz: f,
                damping: zeta,
            };
            let (re, im) = pole_of_mode(m, dt);
            let got = pole_modes(&[(re, im), (re, -im)], dt, 0.05);
            assert_eq!(got.pairs.len(), 1, "{f}");
            let g = got.pairs[0];
            assert!((g.frequency_hz - f).abs() < 1e-9 * f, "{g:?}");
            assert!((g.damping - zeta).abs() < 1e-9, "{g:?}");
        }
    }

    #[test]
    fn rigid_body_and_real_poles_are_told_apart() {
        let p = [(1.0, 0.0), (0.999_999_9, 0.0), (0.5, 0.0), (-0.4, 0.0)];
        let got = pole_modes(&p, 0.005, 0.05);
        assert_eq!(got.rigid_poles, 2);
        assert!(got.pairs.is_empty());
        assert_eq!(got.real, vec![-0.4, 0.5]);
    }

    #[test]
    fn modes_above_nyquist_fold() {
        // 200 Hz sampling: 121.3 Hz appears at 78.7 Hz, 80 Hz stays.
        assert!((alias_hz(121.3, 0.005) - 78.7).abs() < 1e-9);
        assert!((alias_hz(80.0, 0.005) - 80.0).abs() < 1e-9);
        assert!((alias_hz(210.0, 0.005) - 10.0).abs() < 1e-9);
        // A sampled pole of the folded mode reads as the alias.
        let (re, im) = pole_of_mode(
            Mode {
                frequency_hz: 121.3,
                damping: 0.0,
            },
            0.005,
        );
        let got = pole_modes(&[(re, im.abs()), (re, -im.abs())], 0.005, 0.05);
        assert!((got.pairs[0].frequency_hz - 78.7).abs() < 1e-9, "{got:?}");
    }
}
