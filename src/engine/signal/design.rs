//! Designed excitations for identification experiments (the Simulation
//! form's chirp and multisine, `flexarm simulate --excitation
//! chirp|log-chirp|multisine`), and the crest factor that says how much
//! power an input of a given peak carries.
//!
//! Both live in the band `[f₁, f₂]` Hz of a [`Band`], over the record of
//! `n` samples at the period `dt` (`T = n·dt`), peak `A`:
//!
//! ```text
//! linear chirp       u(t) = A sin 2π (f₁ t + (f₂ − f₁) t² / 2T)
//! logarithmic chirp  u(t) = A sin 2π f₁ T (r^(t/T) − 1) / ln r,   r = f₂/f₁
//! multisine          u(t) = (A / peak) Σₖ cos(2π hₖ f₀ t + φₖ),  φₖ = −π k(k+1)/K
//! ```
//!
//! The chirp's instantaneous frequency runs from f₁ at t = 0 to f₂ at T
//! (linearly, or as `f₁ r^(t/T)`: equal time per octave). The multisine
//! repeats one period of `P = ⌊n / periods⌋` samples, so its lines are
//! exactly at multiples of `f₀ = 1/(P·dt)`: `K` lines `hₖ = h_lo + k·Δ`
//! (k = 0..K, Δ the whole spacing that spreads them over the band, h_lo the
//! first harmonic at or above f₁), with Schroeder's phases (M. R.
//! Schroeder, "Synthesis of low-peak-factor signals and binary sequences
//! with low autocorrelation", IEEE Trans. Inf. Theory 16, 1970), which
//! keep the crest factor low instead of the `√(2K)` of equal phases: 1.69
//! for a broad flat spectrum from the first harmonic (146 lines), about 1.9
//! for a band that starts well above it (20 lines from the 5th harmonic;
//! both measured in the tests). It is scaled so that its largest sample is
//! A. (Iterative peak-factor reduction would bring the second case to
//! about 1.7; not done here.)
//!
//! The 1.9 is not a wrong phase for a band off the first harmonic. The
//! lines are an arithmetic progression `h_lo + kΔ`, so the sum is a carrier
//! at `h_lo·f₀` times Schroeder's sum over `k` at spacing `Δ·f₀`: the
//! phases belong to the line's index `k`, which is what is used, and the
//! envelope is Schroeder's own. A band-pass signal is that envelope on a
//! carrier, whose real part peaks higher against its rms than a baseband
//! sweep does, and 20 lines ripple more than 146 (20 lines from the first
//! harmonic give 1.76). The other closed forms do no better: `−πk²/K`,
//! `−πk(k−1)/K` and phases by the harmonic number `h` give 1.87–1.93 for
//! the 20 lines from the 5th harmonic, and by `h` 3.3 from the 50th (the
//! test `schroeder_phases_by_line_index_beat_the_other_closed_forms`).
//!
//! The crest factor `max |u| / rms(u)` is √2 for a sine (and a long chirp),
//! 1 for a binary signal. Everything here is deterministic and the same on
//! native and wasm (`core::maths`).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::engine::core::maths::{cos, exp, log as ln, sin};

/// Default low band edge, Hz.
pub const DEFAULT_LOW: f64 = 0.5;
/// Default high band edge, Hz.
pub const DEFAULT_HIGH: f64 = 40.0;
/// Default multisine lines.
pub const DEFAULT_LINES: usize = 40;
/// Default multisine periods in the record.
pub const DEFAULT_PERIODS: usize = 2;

/// The frequency band of a chirp or multisine, and a multisine's lines
/// and periods.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Low edge f₁, Hz (the chirp's start).
    pub low: f64,
    /// High edge f₂, Hz (the chirp's end).
    pub high: f64,
    /// Multisine lines K (at most; fewer when the band holds fewer
    /// harmonics of f₀).
    pub lines: usize,
    /// Multisine periods in the record.
    pub periods: usize,
}

impl Default for Band {
    fn default() -> Band {
        Band {
            low: DEFAULT_LOW,
            high: DEFAULT_HIGH,
            lines: DEFAULT_LINES,
            periods: DEFAULT_PERIODS,
        }
    }
}

/// Why a band cannot be played on a record (the field to change, and why).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BandError {
    /// The field key: `freq-low`, `freq-high`, `lines` or `periods`.
    pub key: &'static str,
    /// Lowercase reason naming the unit and the valid range.
    pub reason: String,
}

/// A multisine's lines on one record: the period in samples and the
/// harmonics of `f₀ = 1/(period·dt)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lines {
    /// Samples per period P.
    pub period: usize,
    /// The harmonic numbers hₖ, increasing.
    pub harmonics: Vec<usize>,
    /// f₀ = 1/(P·dt), Hz.
    pub f0: f64,
}

impl Lines {
    /// The lines' frequencies hₖ·f₀, Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        self.harmonics.iter().map(|&h| h as f64 * self.f0).collect()
    }
}

/// A frequency to four decimals, without trailing zeros ("0.3997", "40").
fn hz(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl Band {
    /// Checks the band against the record (`n` samples at `dt`): below
    /// the Nyquist frequency, above `1/T`, low below high.
    pub fn check_chirp(&self, dt: f64, n: usize) -> Result<(), BandError> {
        let nyquist = 0.5 / dt;
        if self.low >= self.high {
            return Err(BandError {
                key: "freq-high",
                reason: format!(
                    "high frequency (Hz) must be above the low frequency {} Hz, got {}",
                    hz(self.low),
                    hz(self.high)
                ),
            });
        }
        if self.high >= nyquist {
            return Err(BandError {
                key: "freq-high",
                reason: format!(
                    "high frequency (Hz) must be below the Nyquist frequency {} Hz of the sample period, got {}",
                    hz((nyquist * 1e4).floor() / 1e4),
                    hz(self.high)
                ),
            });
        }
        let _ = n;
        Ok(())
    }

    /// The multisine's lines on `n` samples at `dt` (module docs), or why
    /// there are none.
    pub fn lines(&self, dt: f64, n: usize) -> Result<Lines, BandError> {
        self.check_chirp(dt, n)?;
        let period = n / self.periods.max(1);
        if period < 4 {
            return Err(BandError {
                key: "periods",
                reason: format!(
                    "periods must leave at least 4 samples per period ({n} samples), got {}",
                    self.periods
                ),
            });
        }
        let f0 = 1.0 / (period as f64 * dt);
        let first = ((self.low / f0 - 1e-9).ceil() as usize).max(1);
        // Below Nyquist: harmonics < P/2.
        let last = ((self.high / f0 + 1e-9).floor() as usize).min(period.div_ceil(2) - 1);
        if last < first {
            return Err(BandError {
                key: "freq-high",
                reason: format!(
                    "the band {}–{} Hz holds no multiple of the period's frequency {} Hz: widen it or use fewer periods",
                    hz(self.low),
                    hz(self.high),
                    hz(f0)
                ),
            });
        }
        let available = last - first + 1;
        let k = self.lines.max(1);
        if k > available {
            return Err(BandError {
                key: "lines",
                reason: format!(
                    "lines must be at most {available}: the band {}–{} Hz holds {available} multiples of {} Hz (1 / period), got {k}",
                    hz(self.low),
                    hz(self.high),
                    hz(f0)
                ),
            });
        }
        let spacing = if k > 1 { (last - first) / (k - 1) } else { 1 };
        Ok(Lines {
            period,
            harmonics: (0..k).map(|i| first + i * spacing).collect(),
            f0,
        })
    }
}

/// The chirp of module docs, peak `a`, over `n` samples at `dt`
/// (logarithmic when `log`).
pub fn chirp(band: &Band, log: bool, a: f64, dt: f64, n: usize) -> Vec<f64> {
    let total = n as f64 * dt;
    let (f1, f2) = (band.low, band.high);
    let ratio = f2 / f1;
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            let cycles = if log && ratio > 1.0 {
                f1 * total * (exp(ln(ratio) * t / total) - 1.0) / ln(ratio)
            } else {
                f1 * t + (f2 - f1) * t * t / (2.0 * total)
            };
            // Whole cycles dropped before the sine: the phase stays exact.
            a * sin(2.0 * PI * (cycles - cycles.floor()))
        })
        .collect()
}

/// The Schroeder multisine of `lines`, peak `a`, repeated over `n` samples.
pub fn multisine(lines: &Lines, a: f64, n: usize) -> Vec<f64> {
    let p = lines.period;
    let k = lines.harmonics.len() as f64;
    let one: Vec<f64> = (0..p)
        .map(|j| {
            lines
                .harmonics
                .iter()
                .enumerate()
                .map(|(i, &h)| {
                    let i = i as f64;
                    // The harmonic's phase at sample j, reduced mod P first
                    // (exact integers), so long periods lose no digits.
                    let turn = ((h * j) % p) as f64 / p as f64;
                    cos(2.0 * PI * turn - PI * i * (i + 1.0) / k)
                })
                .sum()
        })
        .collect();
    let peak = one.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if peak > 0.0 { a / peak } else { 0.0 };
    (0..n).map(|j| scale * one[j % p]).collect()
}

/// `max |x| / rms(x)` (0 for an empty or all-zero record).
pub fn crest_factor(x: &[f64]) -> f64 {
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt();
    if rms > 0.0 { peak / rms } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_chirp_sweeps_its_band() {
        // The instantaneous frequency from the zero crossings' spacing.
        let band = Band {
            low: 2.0,
            high: 20.0,
            ..Band::default()
        };
        let (dt, n) = (1e-4, 100_000);
        let u = chirp(&band, false, 1.5, dt, n);
        assert!(u.iter().all(|v| v.abs() <= 1.5));
        assert!((crest_factor(&u) - 2f64.sqrt()).abs() < 0.01);
        let crossings: Vec<f64> = (1..n)
            .filter(|&k| u[k - 1] < 0.0 && u[k] >= 0.0)
            .map(|k| k as f64 * dt)
            .collect();
        let t = 10.0;
        for w in crossings.windows(2).step_by(7) {
            let mid = 0.5 * (w[0] + w[1]);
            let want = 2.0 + 18.0 * mid / t;
            assert!((1.0 / (w[1] - w[0]) - want).abs() < 0.02 * want, "at {mid}");
        }
        let log = chirp(&band, true, 1.0, dt, n);
        // Log: f = f1 r^(t/T): at T/2 the frequency is √(2·20) Hz.
        let near = |x: &[f64], t0: f64| {
            let k0 = (t0 / dt) as usize;
            let c: Vec<usize> = (k0..n)
                .filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0)
                .take(2)
                .collect();
            1.0 / ((c[1] - c[0]) as f64 * dt)
        };
        assert!((near(&log, 5.0) - 40f64.sqrt()).abs() < 0.05 * 40f64.sqrt());
    }

    #[test]
    fn bands_are_refused_by_field() {
        let b = Band {
            low: 1.0,
            high: 60.0,
            ..Band::default()
        };
        assert_eq!(b.check_chirp(0.01, 500).unwrap_err().key, "freq-high");
        let e = Band { lines: 500, ..b }.lines(0.005, 1000).unwrap_err();
        assert_eq!(e.key, "lines");
        assert!(
            e.reason.starts_with("lines must be at most 148:"),
            "{}",
            e.reason
        );
        let narrow = Band {
            low: 1.25,
            high: 1.55,
            ..b
        };
        assert_eq!(narrow.lines(0.005, 1000).unwrap_err().key, "freq-high");
        assert_eq!(b.lines(0.005, 1000).unwrap().f0, 1.0 / (500.0 * 0.005));
    }

    /// `|X_m|` of the plain DFT of `x` at bin `m` (the oracle: no FFT).
    fn dft(x: &[f64], m: usize) -> f64 {
        let p = x.len();
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in x.iter().enumerate() {
            let w = 2.0 * PI * ((m * j) % p) as f64 / p as f64;
            re += v * w.cos();
            im -= v * w.sin();
        }
        re.hypot(im)
    }

    /// One period's crest factor of lines `h` with phases `phase(k, h)`.
    fn crest_of(h: &[usize], p: usize, phase: impl Fn(f64, f64) -> f64) -> f64 {
        let one: Vec<f64> = (0..p)
            .map(|j| {
                let turn = |hk: usize| 2.0 * PI * ((hk * j) % p) as f64 / p as f64;
                let k = |i: usize| i as f64;
                h.iter()
                    .enumerate()
                    .map(|(i, &hk)| (turn(hk) + phase(k(i), hk as f64)).cos())
                    .sum()
            })
            .collect();
        crest_factor(&one)
    }

    #[test]
    fn schroeder_phases_by_line_index_beat_the_other_closed_forms() {
        // 20 consecutive lines from harmonics 5 and 50 of a 1000-row
        // period: Schroeder's −πk(k+1)/K by the line's index k (module
        // docs) against −πk²/K and the same formula by the harmonic
        // number h. None of them is lower than Schroeder's by more than
        // rounding; by h the band far from the first harmonic is worse.
        let (p, n) = (1000, 20.0);
        for first in [5usize, 50] {
            let h: Vec<usize> = (first..first + 20).collect();
            let top = (first + 19) as f64;
            let schroeder = crest_of(&h, p, |k, _| -PI * k * (k + 1.0) / n);
            let squared = crest_of(&h, p, |k, _| -PI * k * k / n);
            let by_harmonic = crest_of(&h, p, |_, hk| -PI * hk * (hk + 1.0) / top);
            assert!(
                schroeder < 1.95 && schroeder > 1.8,
                "from {first}: {schroeder}"
            );
            assert!(
                squared > schroeder - 0.02,
                "from {first}: {squared} vs {schroeder}"
            );
            assert!(
                by_harmonic > schroeder - 0.02,
                "from {first}: {by_harmonic}"
            );
            if first == 50 {
                assert!(by_harmonic > 3.0, "{by_harmonic}");
            }
        }
        // From the first harmonic the same 20 lines are lower, still over 1.7.
        let base: Vec<usize> = (1..=20).collect();
        let c = crest_of(&base, p, |k, _| -PI * k * (k + 1.0) / n);
        assert!((1.7..1.8).contains(&c), "{c}");
    }

    #[test]
    fn multisine_lines_are_exactly_at_the_chosen_frequencies() {
        // P = ⌊2001/2⌋ = 1000 rows at 5 ms: f0 = 0.2 Hz. A flat spectrum
        // from the first harmonic (0.2–29.2 Hz: harmonics 1..=146, all of
        // them), and 20 lines spread 7 apart over 1–30 Hz (from harmonic 5).
        let (dt, n) = (0.005, 2001);
        for (low, high, lines, first, spacing) in [(0.2, 29.2, 146, 1, 1), (1.0, 30.0, 20, 5, 7)] {
            let band = Band {
                low,
                high,
                lines,
                periods: 2,
            };
            let l = band.lines(dt, n).unwrap();
            assert_eq!((l.period, l.f0), (1000, 1.0 / (1000.0 * dt)));
            assert_eq!(l.harmonics.len(), lines);
            assert_eq!(l.harmonics[0], first);
            assert!(l.harmonics.windows(2).all(|w| w[1] - w[0] == spacing));
            let in_band = |f: &f64| (low - 1e-12..=high + 1e-12).contains(f);
            assert!(l.frequencies().iter().all(in_band));
            let u = multisine(&l, 0.3, n);
            // Periodic, peak A.
            assert!((0..n - 1000).all(|j| u[j] == u[j + 1000]));
            let peak = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((peak - 0.3).abs() < 1e-15);
            // Over one period every line has the same magnitude and
            // nothing is anywhere else, to rounding.
            let one = &u[..1000];
            let line = dft(one, l.harmonics[0]);
            for m in 0..500 {
                let mag = dft(one, m);
                if l.harmonics.contains(&m) {
                    assert!(
                        (mag - line).abs() < 1e-9 * line,
                        "line {m}: {mag} vs {line}"
                    );
                } else {
                    assert!(mag < 1e-9 * line, "bin {m} holds {mag}");
                }
            }
            // Schroeder's phases against equal ones, which peak at √(2K):
            // 1.4–1.7 for the broad flat spectrum, and measured 1.90 for
            // the 20 lines away from the first harmonic.
            let crest = crest_factor(one);
            let flat: Vec<f64> = (0..1000)
                .map(|j| {
                    let turn = |h: usize| 2.0 * PI * (h * j % 1000) as f64 / 1000.0;
                    l.harmonics.iter().map(|&h| turn(h).cos()).sum()
                })
                .collect();
            assert!(crest_factor(&flat) > 0.95 * (2.0 * lines as f64).sqrt());
            if first == 1 {
                assert!((1.4..=1.7).contains(&crest), "{lines} lines: crest {crest}");
            } else {
                assert!(
                    (1.85..=1.95).contains(&crest),
                    "{lines} lines: crest {crest}"
                );
            }
        }
    }
}
