//! Hub-torque excitations (N·m), sampled at the FD step: composite PRBS,
//! held uniform random, and a bang-bang doublet. Deterministic for a seed
//! (bit-identical on native and wasm: integer LFSRs and Xoshiro256++).
//!
//! - **Composite PRBS**: the weighted sum of three maximum-length sequences
//!   (Fibonacci LFSRs, output bit ↦ ±1):
//!
//!   | register | polynomial       | period | clock period | weight |
//!   |----------|------------------|--------|--------------|--------|
//!   | 9 bits   | x⁹ + x⁵ + 1      | 511    | T            | 1/2    |
//!   | 7 bits   | x⁷ + x⁶ + 1      | 127    | 3T           | 1/3    |
//!   | 5 bits   | x⁵ + x³ + 1      | 31     | 7T           | 1/6    |
//!
//!   `T` is the pulse width; the weights sum to 1, so the torque lies in
//!   ±amplitude (levels ±A, ±2A/3, ±A/3, 0). Each sequence has mean 1/period
//!   (one more 1 than 0), so the sum is zero-mean to within 0.2 % of A. The
//!   slower registers put energy at low frequency, the fast one up to about
//!   0.44/T (its −3 dB point). The seed sets the three initial register
//!   states (never all-zero).
//! - **Random**: uniform in [-A, A] from `Xoshiro256PlusPlus::seed_from_u64(seed)`,
//!   held for one pulse width.
//! - **Bang-bang** (docs/interfaces.md): +A on [0, w), −A on [w, 2w), then 0, with
//!   `w` rounded to whole FD steps so the net impulse is exactly zero.
//! - **Chirp** (linear or logarithmic) and **multisine** (Schroeder
//!   phases): peak A in the [`Band`] of the excitation, designed by
//!   `signal::design`.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::signal::design::{self, Band};

choice! {
    /// Which excitation drives the hub.
    #[derive(Default)]
    pub enum ExcitationKind: "excitation" {
        /// Composite pseudo-random binary sequence (the seed's default).
        #[default]
        Prbs = "prbs" => "Composite PRBS",
        /// Uniform random torque held over a pulse width.
        Random = "random" => "Random",
        /// One positive then one negative pulse, then zero.
        BangBang = "bang-bang" => "Bang-bang",
        /// A sine sweeping the band linearly over the run (`signal::design`).
        Chirp = "chirp" => "Chirp (linear)",
        /// A sine sweeping the band with equal time per octave.
        LogChirp = "log-chirp" => "Chirp (logarithmic)",
        /// Schroeder-phased lines at multiples of 1/period in the band.
        Multisine = "multisine" => "Multisine",
    }
}

/// Default torque amplitude, N·m. On the undamped Sheffield arm the default
/// composite PRBS then turns the hub by at most about 0.2–0.6 rad over 5 s
/// (seeds 1–8; the rigid mode drifts as a double integrator) and bends the
/// tip by at most about 4–6 cm (resonances build up without damping), which
/// keeps the small-deflection beam model plausible.
pub const DEFAULT_AMPLITUDE: f64 = 0.05;
/// Default pulse width / PRBS clock period, s.
pub const DEFAULT_PULSE_WIDTH: f64 = 0.01;
/// Default seed.
pub const DEFAULT_SEED: u64 = 1;

/// A hub-torque excitation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Excitation {
    /// Which signal.
    pub kind: ExcitationKind,
    /// Peak torque A, N·m (default 0.05).
    pub amplitude: f64,
    /// Pulse width, s (default 0.01): the PRBS base clock period, the hold
    /// time of the random signal, the half-width `w` of the bang-bang doublet.
    pub pulse_width: f64,
    /// Seed of the PRBS register states and of the random signal.
    pub seed: u64,
    /// The chirp's and multisine's band, the multisine's lines and periods
    /// (`signal::design`); unused by the others.
    #[serde(default)]
    pub band: Band,
}

impl Default for Excitation {
    fn default() -> Excitation {
        Excitation {
            kind: ExcitationKind::Prbs,
            amplitude: DEFAULT_AMPLITUDE,
            pulse_width: DEFAULT_PULSE_WIDTH,
            seed: DEFAULT_SEED,
            band: Band::default(),
        }
    }
}

/// A Fibonacci LFSR of `bits` bits with feedback taps `bits` and `tap`.
#[derive(Clone, Copy, Debug)]
struct Lfsr {
    state: u32,
    bits: u32,
    tap: u32,
}

impl Lfsr {
    fn new(bits: u32, tap: u32, seed_word: u32) -> Lfsr {
        let mask = (1u32 << bits) - 1;
        let state = seed_word & mask;
        Lfsr {
            state: if state == 0 { 1 } else { state },
            bits,
            tap,
        }
    }

    fn advance(&mut self) {
        let s = self.state;
        let fb = ((s >> (self.bits - 1)) ^ (s >> (self.tap - 1))) & 1;
        self.state = ((s << 1) | fb) & ((1u32 << self.bits) - 1);
    }

    /// The current output bit as ±1.
    fn level(&self) -> f64 {
        if self.state & 1 == 1 { 1.0 } else { -1.0 }
    }
}

/// (bits, tap, clock multiple, weight) of the composite PRBS.
const PRBS_REGISTERS: [(u32, u32, f64, f64); 3] = [
    (9, 5, 1.0, 0.5),
    (7, 6, 3.0, 1.0 / 3.0),
    (5, 3, 7.0, 1.0 / 6.0),
];

impl Excitation {
    /// The torque at `t_k = k·dt`, k = 0..steps, N·m. Returns zeros for a
    /// non-positive or non-finite `dt`; a pulse width below `dt` acts as `dt`.
    pub fn generate(&self, dt: f64, steps: usize) -> Vec<f64> {
        let mut out = vec![0.0; steps];
        if !(dt > 0.0 && dt.is_finite()) {
            return out;
        }
        let a = self.amplitude;
        let width = if self.pulse_width.is_finite() {
            self.pulse_width.max(dt)
        } else {
            dt
        };
        // The clock index of sample k for a clock of period p; computed from
        // k afresh (no accumulated drift), identical on every platform. The
        // 1e-9 keeps t = exact multiples of p (0.012/0.004 = 2.999…) on the
        // new clock period.
        let tick = |k: usize, p: f64| ((k as f64 * dt) / p + 1e-9).floor() as u64;
        match self.kind {
            ExcitationKind::Prbs => {
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
                let mut regs = PRBS_REGISTERS
                    .map(|(bits, tap, _, _)| Lfsr::new(bits, tap, rng.random::<u32>()));
                let mut ticks = [0u64; 3];
                for (k, u) in out.iter_mut().enumerate() {
                    let mut sum = 0.0;
                    for (r, &(_, _, mult, weight)) in PRBS_REGISTERS.iter().enumerate() {
                        let now = tick(k, mult * width);
                        while ticks[r] < now {
                            regs[r].advance();
                            ticks[r] += 1;
                        }
                        sum += weight * regs[r].level();
                    }
                    *u = a * sum;
                }
            }
            ExcitationKind::Random => {
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
                let mut current = rng.random_range(-1.0..1.0);
                let mut held = 0u64;
                for (k, u) in out.iter_mut().enumerate() {
                    let now = tick(k, width);
                    while held < now {
                        current = rng.random_range(-1.0..1.0);
                        held += 1;
                    }
                    *u = a * current;
                }
            }
            ExcitationKind::BangBang => {
                let w = ((width / dt).round() as usize).max(1);
                for (k, u) in out.iter_mut().enumerate().take(2 * w) {
                    *u = if k < w { a } else { -a };
                }
            }
            ExcitationKind::Chirp | ExcitationKind::LogChirp => {
                // A band the record cannot carry plays nothing (the form
                // refuses it first, `sim::params`).
                if self.band.check_chirp(dt, steps).is_ok() {
                    let log = self.kind == ExcitationKind::LogChirp;
                    out = design::chirp(&self.band, log, a, dt, steps);
                }
            }
            ExcitationKind::Multisine => {
                if let Ok(lines) = self.band.lines(dt, steps) {
                    out = design::multisine(&lines, a, steps);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registers_are_maximum_length() {
        for (bits, tap, _, _) in PRBS_REGISTERS {
            let mut r = Lfsr::new(bits, tap, 1);
            let start = r.state;
            let mut period = 0u32;
            loop {
                r.advance();
                period += 1;
                if r.state == start {
                    break;
                }
            }
            assert_eq!(period, (1 << bits) - 1, "{bits}-bit register");
        }
    }

    #[test]
    fn prbs_levels_and_mean() {
        let e = Excitation {
            amplitude: 0.3,
            pulse_width: 0.001,
            ..Excitation::default()
        };
        // A whole common period of the three registers is long; over 20000
        // clocks the mean is well under 2 % of A and the peak equals A.
        let u = e.generate(0.001, 20_000);
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        assert!(mean.abs() < 0.02 * 0.3, "{mean}");
        let peak = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak - 0.3).abs() < 1e-12);
        assert!(u.iter().all(|v| v.abs() <= 0.3 + 1e-12));
    }

    #[test]
    fn bang_bang_shape() {
        let e = Excitation {
            kind: ExcitationKind::BangBang,
            amplitude: 2.0,
            pulse_width: 0.003,
            seed: 0,
            band: Band::default(),
        };
        let u = e.generate(0.001, 10);
        assert_eq!(u, vec![2.0, 2.0, 2.0, -2.0, -2.0, -2.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn random_is_held_and_bounded() {
        let e = Excitation {
            kind: ExcitationKind::Random,
            amplitude: 1.0,
            pulse_width: 0.004,
            seed: 9,
            band: Band::default(),
        };
        let u = e.generate(0.001, 400);
        for chunk in u.chunks(4) {
            assert!(chunk.iter().all(|&v| v == chunk[0]));
        }
        assert!(u.iter().all(|v| v.abs() <= 1.0));
    }

    #[test]
    fn kinds_parse_from_key_and_label() {
        for &k in ExcitationKind::ALL {
            assert_eq!(k.key().parse::<ExcitationKind>().unwrap(), k);
            assert_eq!(k.label().parse::<ExcitationKind>().unwrap(), k);
            assert_eq!(
                serde_json::to_string(&k).unwrap(),
                format!("\"{}\"", k.key())
            );
        }
        let err = "sine".parse::<ExcitationKind>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "excitation must be one of prbs, random, bang-bang, chirp, log-chirp, multisine, got 'sine'"
        );
    }
}
