//! Spectral peaks: the strongest local maxima of a [`Spectrum`], each
//! refined by a parabola through the log PSD of three bins, and the
//! analytic mode a peak shows ([`matching_mode`]): the Results section's
//! peak table and the sweep's FD modes.

use serde::{Deserialize, Serialize};

use super::spectrum::Spectrum;
use crate::engine::core::stable_sort;

/// A spectral peak, interpolated between bins.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Peak frequency in Hz (parabola through the log PSD of three bins).
    pub freq: f64,
    /// Interpolated PSD at the peak, units²/Hz.
    pub level: f64,
}

/// Relative tolerance of [`matching_mode`]: a peak within 5 % of an analytic
/// mode is that mode.
pub const MODE_MATCH_REL: f64 = 0.05;

/// The analytic mode (Hz) a spectral peak at `freq` shows, or `None` ("no
/// mode near"): the nearest of `modes` if it lies within
/// `max(MODE_MATCH_REL · mode, 2 · bin_width)`.
///
/// Why this tolerance: FD peaks land within about 2 % of the analytic modes
/// at n = 20 and closer on finer grids (docs/physics.md §5), and an
/// interpolated Welch peak is within a bin of the true one; 5 % leaves room
/// for coarse grids while the modes of the arm stay far apart (11.85 and
/// 32.24 Hz for the preset), so a bump of the excitation's spectrum between
/// them (a PRBS's 2.55, 7.03 or 15.7 Hz) is not called a mode. Two bins
/// cover a mode below the spectral resolution's reach.
pub fn matching_mode(freq: f64, modes: &[f64], bin_width: f64) -> Option<f64> {
    let nearest = modes
        .iter()
        .copied()
        .filter(|m| m.is_finite())
        .min_by(|a, b| (a - freq).abs().total_cmp(&(b - freq).abs()))?;
    let tol = (MODE_MATCH_REL * nearest.abs()).max(2.0 * bin_width.max(0.0));
    ((nearest - freq).abs() <= tol).then_some(nearest)
}

impl Spectrum {
    /// The peak at bin `k` (`1 ≤ k < len - 1`), refined by the parabola
    /// through the log PSD of bins `k - 1, k, k + 1` (see [`Spectrum::peaks`]).
    pub fn refined_peak(&self, k: usize) -> Peak {
        let ln = |p: f64| p.max(f64::MIN_POSITIVE).ln();
        let (a, b, c) = (ln(self.psd[k - 1]), ln(self.psd[k]), ln(self.psd[k + 1]));
        let denom = a - 2.0 * b + c;
        let p = if denom < 0.0 {
            (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        Peak {
            freq: self.freqs[k] + p * self.bin_width(),
            level: (b - 0.25 * (a - c) * p).exp(),
        }
    }

    /// The `count` strongest local maxima (excluding the end bins), at least
    /// `min_separation_hz` apart (a weaker peak closer than that to a stronger
    /// one is skipped), returned in ascending frequency.
    ///
    /// Each frequency is refined by a parabola through the natural log of
    /// the PSD at the peak bin and its two neighbours:
    /// `p = ½ (a - c) / (a - 2b + c)`, `f = (k + p) Δf`,
    /// `level = exp(b - ¼ (a - c) p)`, with `|p| ≤ ½`. For a Hann window the
    /// error is a few hundredths of a bin.
    pub fn peaks(&self, count: usize, min_separation_hz: f64) -> Vec<Peak> {
        let n = self.psd.len();
        if count == 0 || n < 3 {
            return Vec::new();
        }
        let candidates: Vec<Peak> = (1..n - 1)
            .filter(|&k| self.psd[k] > self.psd[k - 1] && self.psd[k] >= self.psd[k + 1])
            .map(|k| self.refined_peak(k))
            .collect();
        let candidates = stable_sort::sorted_by(&candidates, |x, y| y.level.total_cmp(&x.level));
        let sep = if min_separation_hz.is_finite() {
            min_separation_hz.max(0.0)
        } else {
            0.0
        };
        let mut chosen: Vec<Peak> = Vec::with_capacity(count.min(candidates.len()));
        for c in candidates {
            if chosen.len() == count {
                break;
            }
            if chosen.iter().all(|s| (s.freq - c.freq).abs() >= sep) {
                chosen.push(c);
            }
        }
        stable_sort::sorted_by(&chosen, |x, y| x.freq.total_cmp(&y.freq))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peaks_match_a_mode_only_when_near() {
        let modes = [11.85, 32.24, 58.49];
        assert_eq!(matching_mode(11.9, &modes, 0.2), Some(11.85));
        assert_eq!(matching_mode(31.0, &modes, 0.2), Some(32.24)); // 3.8 %
        for bump in [2.55, 7.03, 15.7, 45.0] {
            assert_eq!(matching_mode(bump, &modes, 0.2), None, "{bump}");
        }
        // Two bins when the resolution is coarse: 1.5 Hz bins around 11.85.
        assert_eq!(matching_mode(14.5, &modes, 1.5), Some(11.85));
        assert_eq!(matching_mode(5.0, &[], 0.2), None);
    }

    #[test]
    fn peaks_interpolate_exact_parabola_and_respect_separation() {
        // ln P an exact parabola peaking at 10.3 Hz: interpolation is exact.
        let freqs: Vec<f64> = (0..40).map(|k| k as f64 * 0.5).collect();
        let psd: Vec<f64> = freqs
            .iter()
            .map(|&f| 3.0 * (-(f - 10.3_f64).powi(2) * 0.2).exp())
            .collect();
        let s = Spectrum {
            freqs: freqs.clone(),
            psd,
            segments: 1,
        };
        let one = s.peaks(5, 0.0);
        assert_eq!(one.len(), 1);
        assert!((one[0].freq - 10.3).abs() < 1e-9, "{one:?}");
        assert!((one[0].level - 3.0).abs() < 1e-9, "{one:?}");
        // Three local maxima: 2 Hz (weak), 3 Hz (strong), 10 Hz (medium).
        let mut psd = vec![0.1; 40];
        psd[4] = 1.0;
        psd[6] = 5.0;
        psd[20] = 2.0;
        let s = Spectrum {
            freqs,
            psd,
            segments: 1,
        };
        let f = |p: Vec<Peak>| p.iter().map(|p| p.freq.round() as i64).collect::<Vec<_>>();
        assert_eq!(f(s.peaks(2, 0.0)), vec![3, 10]);
        assert_eq!(f(s.peaks(3, 0.0)), vec![2, 3, 10]);
        assert_eq!(
            f(s.peaks(3, 1.5)),
            vec![3, 10],
            "2 Hz is within 1.5 Hz of 3 Hz"
        );
        assert_eq!(f(s.peaks(1, 0.0)), vec![3]);
        assert!(s.peaks(0, 0.0).is_empty());
    }
}
