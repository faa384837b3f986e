//! Natural frequencies measured on a simulated response: the prominent
//! peaks of its power spectrum, refined between bins.
//!
//! The spectrum is Welch's (Hann, half-overlapping segments of the largest
//! power of two not above half the record, so two to four segments and a
//! bin of `2/T … 4/T` for a record of `T` seconds). A local maximum counts as a
//! resonance when its *prominence* reaches [`PROMINENCE`]: the ratio of its
//! level to the higher of the two lowest levels between it and the nearest
//! higher bin on either side (or the end of the spectrum). Between two
//! resonances of the tip deflection lies an antiresonance, so every
//! lightly damped mode stands out by tens of dB; ripple does not.
//!
//! Each peak's frequency is refined by the parabola through the log PSD of
//! its bin and the two neighbours ([`Spectrum::refined_peak`]). Only peaks
//! below `band_hz` count (the anti-alias cutoff: above it the filter and
//! aliasing shape the spectrum, not the arm). The k-th mode is the k-th
//! resonance in ascending frequency; `None` when there are fewer.

use crate::engine::signal::spectrum::{Spectrum, SpectrumAnalyzer, WelchConfig};

/// Smallest prominence of a resonance, as a power ratio (20 dB).
pub const PROMINENCE: f64 = 100.0;

/// The modes found on one response.
#[derive(Clone, Debug, PartialEq)]
pub struct FdModes {
    /// The first `count` resonances, Hz, ascending; `None` past the last found.
    pub modes_hz: Vec<Option<f64>>,
    /// Every resonance found below the band edge: (Hz, prominence in dB).
    pub resonances: Vec<(f64, f64)>,
}

/// The first `count` resonances of `x` (sampled every `sample_period` s)
/// below `band_hz`.
pub fn fd_modes(x: &[f64], sample_period: f64, band_hz: f64, count: usize) -> FdModes {
    let half = (x.len() / 2).max(2);
    let cfg = WelchConfig {
        segment_len: 1 << half.ilog2(),
        overlap: 0.5,
    };
    let spectrum = SpectrumAnalyzer::new().welch(x, sample_period, &cfg);
    let resonances = resonances(&spectrum, band_hz);
    let modes_hz = (0..count).map(|k| resonances.get(k).map(|r| r.0)).collect();
    FdModes {
        modes_hz,
        resonances,
    }
}

/// (refined frequency, prominence in dB) of every local maximum below
/// `band_hz` whose prominence reaches [`PROMINENCE`], ascending.
fn resonances(s: &Spectrum, band_hz: f64) -> Vec<(f64, f64)> {
    let p = &s.psd;
    let n = p.len();
    let mut out = Vec::new();
    if n < 3 {
        return out;
    }
    for k in 1..n - 1 {
        if s.freqs[k] >= band_hz {
            break;
        }
        if !(p[k] > p[k - 1] && p[k] >= p[k + 1]) {
            continue;
        }
        // The lowest level on each side before a higher bin (or the end).
        let side = |range: &mut dyn Iterator<Item = usize>| {
            let mut low = p[k];
            for j in range {
                if p[j] > p[k] {
                    break;
                }
                low = low.min(p[j]);
            }
            low
        };
        let left = side(&mut (0..k).rev());
        let right = side(&mut (k + 1..n));
        let base = left.max(right);
        let ratio = if base > 0.0 {
            p[k] / base
        } else {
            f64::INFINITY
        };
        if ratio >= PROMINENCE {
            out.push((s.refined_peak(k).freq, 10.0 * ratio.log10()));
        }
    }
    out
}
