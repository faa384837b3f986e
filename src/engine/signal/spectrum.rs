//! Power spectral density estimates: Welch's averaged, Hann-windowed
//! periodogram and the plain (boxcar) periodogram, plus peak picking with
//! sub-bin interpolation. Used for the "Spectrum" plot and to compare the
//! arm's resonances against the analytic modes.
//!
//! # Definitions
//! For a segment `x_n`, `n = 0 … L-1`, sampled every `Δt` seconds, with its
//! mean removed (constant detrend) and a window `w_n`:
//!
//! ```text
//! X_k   = Σ_n (x_n - x̄) w_n e^{-2πi kn/L}              k = 0 … L/2
//! P_k   = c_k · Δt · |X_k|² / Σ_n w_n²                    [units²/Hz]
//! c_k   = 1 for k = 0 and (L even) k = L/2, else 2      (one-sided)
//! f_k   = k / (L Δt)                                    [Hz]
//! ```
//!
//! Welch averages `P_k` over segments of length `L` that overlap by a
//! fraction `overlap` (default ½, periodic Hann window). By Parseval,
//! `Σ_k P_k Δf = Σ_n ((x_n - x̄) w_n)² / Σ_n w_n²`, the window-weighted
//! variance, so `∫ PSD df` estimates the signal variance; for the boxcar
//! periodogram it equals the population variance `Σ (x_n - x̄)² / N` exactly
//! (up to rounding).
//!
//! # Limits
//! - `N < 2` samples, or a sample period that is not a positive finite number
//!   of seconds, gives an empty spectrum (no panic).
//! - `N < L`: one segment of length `N` (no zero padding, so the scaling above
//!   holds unchanged; rustfft handles any length).
//! - Samples after the last whole segment are not used (as in SciPy's `welch`).
//! - Non-finite samples propagate to NaN bins; nothing is checked here.
//!
//! The [`SpectrumAnalyzer`] caches the FFT plan, the window, the transform
//! buffer and scratch: reuse one across calls (each call allocates only its
//! output vectors, never per segment).

use std::fmt;
use std::sync::Arc;

use rustfft::algorithm::butterflies::{Butterfly1, Butterfly2, Butterfly4, Butterfly8};
use rustfft::algorithm::{BluesteinsAlgorithm, Radix4};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftDirection};
use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::core::settings::OutOfRange;
use crate::engine::core::stable_sort;

choice! {
    /// How a spectrum is shown: linear density or decibels (`10 log10 P`).
    /// The keys are the names the page's sessions have always kept.
    #[derive(Default)]
    pub enum Scale: "spectrum scale" {
        /// Power spectral density in units²/Hz.
        Linear = "Linear" => "Linear",
        /// `10·log10(PSD)`, in dB relative to 1 unit²/Hz.
        #[default]
        Decibel = "Decibel" => "dB",
    }
}

/// Smallest power (or magnitude) a decibel value is taken of: zero bins
/// become a finite -3000 dB (-6000 dB for a magnitude) instead of -inf.
pub const DB_FLOOR: f64 = 1e-300;

/// A power (PSD, level) in decibels, `10·log10(max(p, DB_FLOOR))`.
pub fn power_db(p: f64) -> f64 {
    10.0 * p.max(DB_FLOOR).log10()
}

/// A magnitude (gain) in decibels, `20·log10(max(a, DB_FLOOR))`.
pub fn magnitude_db(a: f64) -> f64 {
    20.0 * a.max(DB_FLOOR).log10()
}

/// Settings of Welch's method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WelchConfig {
    /// Segment length `L` in samples; `0` (the default) chooses it from the
    /// signal length with [`WelchConfig::auto_segment_len`]. Values above the
    /// signal length are reduced to it (one segment); values below 2 other
    /// than 0 are raised to 2.
    pub segment_len: usize,
    /// Fraction of a segment shared with the next one, in `[0, 1)`
    /// (default 0.5, which with the periodic Hann window weights every
    /// sample equally). Out-of-range values are clamped to `[0, 0.95]`.
    pub overlap: f64,
}

impl Default for WelchConfig {
    fn default() -> Self {
        WelchConfig {
            segment_len: 0,
            overlap: 0.5,
        }
    }
}

/// Invalid spectrum settings (for a form to show beside the field).
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumError {
    /// A setting outside its allowed range.
    OutOfRange(OutOfRange),
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpectrumError::OutOfRange(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SpectrumError {}

/// Largest overlap fraction used; above it the segment step would collapse.
const MAX_OVERLAP: f64 = 0.95;

impl WelchConfig {
    /// The default segment length for `n` samples: the largest power of two
    /// not above `n / 8` (about 15 half-overlapping segments), kept within
    /// 256 … 1024, and never above `n` (then one segment of all `n` samples).
    pub fn auto_segment_len(n: usize) -> usize {
        let target = (n / 8).max(1);
        let pow2 = 1usize << (usize::BITS - 1 - target.leading_zeros());
        pow2.clamp(256, 1024).min(n)
    }

    /// Checks the settings as a form would (the analyser itself clamps).
    pub fn validate(&self) -> Result<(), SpectrumError> {
        let overlap = OutOfRange::new("overlap", "", self.overlap, 0.0, MAX_OVERLAP);
        overlap.check().map_err(SpectrumError::OutOfRange)?;
        if self.segment_len == 1 {
            let len = OutOfRange::new("segment length", "samples", 1.0, 2.0, f64::INFINITY);
            return Err(SpectrumError::OutOfRange(len.whole()));
        }
        Ok(())
    }

    /// The segment length actually used for `n ≥ 2` samples.
    pub(super) fn effective_segment_len(&self, n: usize) -> usize {
        let l = if self.segment_len == 0 {
            Self::auto_segment_len(n)
        } else {
            self.segment_len
        };
        l.clamp(2, n.max(2)).min(n)
    }

    /// Samples between segment starts (≥ 1).
    pub(super) fn step(&self, l: usize) -> usize {
        let ov = if self.overlap.is_finite() {
            self.overlap.clamp(0.0, MAX_OVERLAP)
        } else {
            0.0
        };
        let shared = (ov * l as f64).floor() as usize;
        (l - shared.min(l - 1)).max(1)
    }
}

/// A one-sided power spectral density.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Bin frequencies in Hz, `k / (L Δt)`, from 0 to (at most) Nyquist.
    pub freqs: Vec<f64>,
    /// One-sided PSD in units²/Hz, index-aligned with `freqs`.
    pub psd: Vec<f64>,
    /// Number of segments averaged (0 for an empty spectrum).
    pub segments: usize,
}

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
    fn empty() -> Self {
        Spectrum::default()
    }

    /// True when there are no bins (signal shorter than 2 samples or an
    /// invalid sample period).
    pub fn is_empty(&self) -> bool {
        self.psd.is_empty()
    }

    /// Bin spacing Δf in Hz (0 for fewer than two bins).
    pub fn bin_width(&self) -> f64 {
        if self.freqs.len() >= 2 {
            self.freqs[1] - self.freqs[0]
        } else {
            0.0
        }
    }

    /// `Σ PSD_k Δf`: the variance the spectrum accounts for (Parseval).
    pub fn power(&self) -> f64 {
        self.psd.iter().sum::<f64>() * self.bin_width()
    }

    /// `10·log10(PSD)` per bin. Bins are floored at 300 dB below the largest
    /// one (and at the smallest positive f64 when all are zero), so every
    /// value is finite and plottable.
    pub fn in_db(&self) -> Vec<f64> {
        let max = self.psd.iter().copied().fold(0.0_f64, f64::max);
        let floor = (max * 1e-30).max(f64::MIN_POSITIVE);
        self.psd.iter().map(|&p| power_db(p.max(floor))).collect()
    }

    /// The PSD in the requested scale.
    pub fn scaled(&self, scale: Scale) -> Vec<f64> {
        match scale {
            Scale::Linear => self.psd.clone(),
            Scale::Decibel => self.in_db(),
        }
    }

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

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Window {
    /// Periodic Hann, `w_n = ½ (1 - cos 2πn/L)`.
    Hann,
    /// All ones.
    Boxcar,
}

/// A forward FFT of any length `l ≥ 1` from two of rustfft's algorithms:
/// radix-4 for powers of two (every Welch segment, see
/// [`WelchConfig::auto_segment_len`]), Bluestein's (over a radix-4 FFT of
/// at least `2l - 1` points) for the rest. Not rustfft's general planner:
/// its many prime-size kernels would add about a tenth to the page's wasm, for
/// a speed-up that the few periodograms of odd lengths do not need.
fn plan_forward(l: usize) -> Arc<dyn Fft<f64>> {
    if l.is_power_of_two() {
        Arc::new(radix4(l))
    } else {
        let inner = radix4((2 * l - 1).next_power_of_two());
        Arc::new(BluesteinsAlgorithm::new(l, Arc::new(inner)))
    }
}

/// A forward radix-4 FFT of `len` (a power of two) over a base of 1, 2, 4
/// or 8 points. `Radix4::new` would pick 16 or 32 points for long lengths,
/// one radix-4 layer less, but links both of those butterflies: 15 KB of
/// the page's wasm, for FFTs of a few thousand points at most.
fn radix4(len: usize) -> Radix4<f64> {
    let e = len.trailing_zeros();
    let d = FftDirection::Forward;
    let (base, base_e): (Arc<dyn Fft<f64>>, u32) = match e {
        0 => (Arc::new(Butterfly1::new(d)), 0),
        1 => (Arc::new(Butterfly2::new(d)), 1),
        _ if e.is_multiple_of(2) => (Arc::new(Butterfly4::new(d)), 2),
        _ => (Arc::new(Butterfly8::new(d)), 3),
    };
    Radix4::new_with_base((e - base_e) / 2, base)
}

/// Reusable spectrum estimator: caches the FFT plan, window and buffers.
pub struct SpectrumAnalyzer {
    fft: Option<Arc<dyn Fft<f64>>>,
    window_kind: Window,
    window: Vec<f64>,
    /// `Σ w_n²` of the cached window.
    window_power: f64,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl fmt::Debug for SpectrumAnalyzer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SpectrumAnalyzer")
            .field("len", &self.window.len())
            .field("window", &self.window_kind)
            .finish_non_exhaustive()
    }
}

impl Default for SpectrumAnalyzer {
    fn default() -> Self {
        Self::new()
    }
}

impl SpectrumAnalyzer {
    /// An analyser with nothing planned yet.
    pub fn new() -> Self {
        SpectrumAnalyzer {
            fft: None,
            window_kind: Window::Hann,
            window: Vec::new(),
            window_power: 0.0,
            buffer: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// Welch PSD of `x` sampled every `sample_period` seconds (module docs).
    pub fn welch(&mut self, x: &[f64], sample_period: f64, cfg: &WelchConfig) -> Spectrum {
        let n = x.len();
        if n < 2 || !(sample_period.is_finite() && sample_period > 0.0) {
            return Spectrum::empty();
        }
        let l = cfg.effective_segment_len(n);
        let step = cfg.step(l);
        let segments = (n - l) / step + 1;
        self.estimate(x, sample_period, l, step, segments, Window::Hann)
    }

    /// Boxcar periodogram of all of `x` (mean removed), one segment: its
    /// integral is exactly the population variance.
    pub fn periodogram(&mut self, x: &[f64], sample_period: f64) -> Spectrum {
        let n = x.len();
        if n < 2 || !(sample_period.is_finite() && sample_period > 0.0) {
            return Spectrum::empty();
        }
        self.estimate(x, sample_period, n, n, 1, Window::Boxcar)
    }

    /// The FFT of one mean-removed, Hann-windowed segment (its length
    /// planned if need be), for the cross-spectra of [`super::frf`].
    pub(super) fn hann_fft(&mut self, seg: &[f64]) -> &[Complex<f64>] {
        let l = seg.len();
        self.prepare(l, Window::Hann);
        let Some(fft) = self.fft.clone() else {
            return &[];
        };
        let mean = seg.iter().sum::<f64>() / l as f64;
        for ((b, &v), &w) in self.buffer.iter_mut().zip(seg).zip(&self.window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        &self.buffer
    }

    /// The cached window (after [`Self::hann_fft`]: the Hann window).
    pub(super) fn hann_window(&self) -> &[f64] {
        &self.window
    }

    /// Plans length `l` and builds the window, unless already cached.
    fn prepare(&mut self, l: usize, kind: Window) {
        if self.window.len() == l && self.window_kind == kind && self.fft.is_some() {
            return;
        }
        let fft = plan_forward(l);
        self.window.clear();
        match kind {
            Window::Hann => self.window.extend((0..l).map(|i| {
                0.5 - 0.5
                    * crate::engine::core::maths::cos(
                        2.0 * std::f64::consts::PI * i as f64 / l as f64,
                    )
            })),
            Window::Boxcar => self.window.resize(l, 1.0),
        }
        self.window_power = self.window.iter().map(|w| w * w).sum();
        self.window_kind = kind;
        self.buffer.resize(l, Complex::new(0.0, 0.0));
        self.scratch
            .resize(fft.get_inplace_scratch_len(), Complex::new(0.0, 0.0));
        self.fft = Some(fft);
    }

    fn estimate(
        &mut self,
        x: &[f64],
        dt: f64,
        l: usize,
        step: usize,
        segments: usize,
        kind: Window,
    ) -> Spectrum {
        self.prepare(l, kind);
        let Some(fft) = self.fft.clone() else {
            return Spectrum::empty();
        };
        let bins = l / 2 + 1;
        let mut psd = vec![0.0; bins];
        for s in 0..segments {
            let seg = &x[s * step..s * step + l];
            let mean = seg.iter().sum::<f64>() / l as f64;
            for ((b, &v), &w) in self.buffer.iter_mut().zip(seg).zip(&self.window) {
                *b = Complex::new((v - mean) * w, 0.0);
            }
            fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
            for (p, b) in psd.iter_mut().zip(&self.buffer) {
                *p += b.norm_sqr();
            }
        }
        // One-sided density: Δt / Σw², averaged over segments; every bin but
        // DC and (for even L) Nyquist stands for its negative-frequency twin.
        let scale = dt / (self.window_power * segments as f64);
        let nyquist_bin = if l.is_multiple_of(2) {
            Some(l / 2)
        } else {
            None
        };
        for (k, p) in psd.iter_mut().enumerate() {
            let twin = if k == 0 || Some(k) == nyquist_bin {
                1.0
            } else {
                2.0
            };
            *p *= scale * twin;
        }
        let df = 1.0 / (l as f64 * dt);
        Spectrum {
            freqs: (0..bins).map(|k| k as f64 * df).collect(),
            psd,
            segments,
        }
    }
}

#[cfg(test)]
mod tests {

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

    use super::*;

    /// Naive O(L²) DFT periodogram of one segment with the given window.
    fn naive_segment_psd(seg: &[f64], w: &[f64], dt: f64) -> Vec<f64> {
        let l = seg.len();
        let mean = seg.iter().sum::<f64>() / l as f64;
        let wp: f64 = w.iter().map(|v| v * v).sum();
        (0..l / 2 + 1)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, (&v, &wi)) in seg.iter().zip(w).enumerate() {
                    let ang = -2.0 * std::f64::consts::PI * (k * i) as f64 / l as f64;
                    re += (v - mean) * wi * ang.cos();
                    im += (v - mean) * wi * ang.sin();
                }
                let twin = if k == 0 || (l.is_multiple_of(2) && k == l / 2) {
                    1.0
                } else {
                    2.0
                };
                twin * dt * (re * re + im * im) / wp
            })
            .collect()
    }

    fn test_signal(n: usize) -> Vec<f64> {
        // Deterministic, broadband, with an offset (exercises detrending).
        (0..n)
            .map(|i| {
                let t = i as f64;
                3.0 + (0.37 * t).sin()
                    + 0.5 * (1.91 * t + 0.3).cos()
                    + ((i * 7919) % 13) as f64 * 0.1
            })
            .collect()
    }

    fn assert_close(a: &[f64], b: &[f64], rel: f64) {
        assert_eq!(a.len(), b.len());
        let scale = b.iter().copied().fold(0.0_f64, f64::max);
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= rel * scale, "bin {k}: {x} vs {y}");
        }
    }

    #[test]
    fn periodogram_matches_naive_dft_even_and_odd() {
        let mut an = SpectrumAnalyzer::new();
        for n in [2, 3, 17, 200, 256] {
            let x = test_signal(n);
            let s = an.periodogram(&x, 0.01);
            let naive = naive_segment_psd(&x, &vec![1.0; n], 0.01);
            assert_close(&s.psd, &naive, 1e-12);
            assert_eq!(s.segments, 1);
            assert!((s.bin_width() - 1.0 / (n as f64 * 0.01)).abs() < 1e-12);
        }
    }

    #[test]
    fn welch_matches_naive_average_of_segments() {
        let x = test_signal(300);
        let cfg = WelchConfig {
            segment_len: 64,
            overlap: 0.5,
        };
        let s = SpectrumAnalyzer::new().welch(&x, 0.002, &cfg);
        // step 32: segments start at 0, 32, …, 224 → 8 segments.
        assert_eq!(s.segments, 8);
        let w: Vec<f64> = (0..64)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / 64.0).cos())
            .collect();
        let mut avg = vec![0.0; 33];
        for seg in 0..8 {
            let p = naive_segment_psd(&x[seg * 32..seg * 32 + 64], &w, 0.002);
            for (a, v) in avg.iter_mut().zip(p) {
                *a += v / 8.0;
            }
        }
        assert_close(&s.psd, &avg, 1e-12);
    }

    #[test]
    fn periodogram_parseval_is_exact() {
        let mut an = SpectrumAnalyzer::new();
        for n in [2, 5, 64, 999, 1000] {
            let x = test_signal(n);
            let mean = x.iter().sum::<f64>() / n as f64;
            let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            let s = an.periodogram(&x, 0.5);
            assert!(
                (s.power() - var).abs() <= 1e-12 * var,
                "n={n}: {} vs {var}",
                s.power()
            );
        }
    }

    #[test]
    fn short_and_invalid_inputs_do_not_panic() {
        let mut an = SpectrumAnalyzer::new();
        let cfg = WelchConfig::default();
        assert!(an.welch(&[], 0.1, &cfg).is_empty());
        assert!(an.welch(&[1.0], 0.1, &cfg).is_empty());
        assert!(an.periodogram(&[1.0], 0.1).is_empty());
        assert!(an.welch(&[1.0, 2.0, 3.0], 0.0, &cfg).is_empty());
        assert!(an.welch(&[1.0, 2.0, 3.0], f64::NAN, &cfg).is_empty());
        assert!(an.periodogram(&[1.0, 2.0, 3.0], -1.0).is_empty());
        let s = an.welch(&[1.0, 2.0], 0.1, &cfg);
        assert_eq!((s.psd.len(), s.segments), (2, 1));
        // Shorter than the segment: one segment of all samples.
        let x = test_signal(100);
        let big = WelchConfig {
            segment_len: 4096,
            overlap: 0.5,
        };
        let s = an.welch(&x, 0.1, &big);
        assert_eq!((s.psd.len(), s.segments), (51, 1));
        // Silly settings are clamped, not fatal.
        for cfg in [
            WelchConfig {
                segment_len: 1,
                overlap: 2.0,
            },
            WelchConfig {
                segment_len: 7,
                overlap: f64::NAN,
            },
            WelchConfig {
                segment_len: 7,
                overlap: -1.0,
            },
        ] {
            let s = an.welch(&x, 0.1, &cfg);
            assert!(!s.is_empty() && s.psd.iter().all(|p| p.is_finite()));
            assert!(cfg.validate().is_err());
        }
        assert!(WelchConfig::default().validate().is_ok());
        let message = |segment_len, overlap| {
            let cfg = WelchConfig {
                segment_len,
                overlap,
            };
            cfg.validate().unwrap_err().to_string()
        };
        assert_eq!(
            message(1, 0.5),
            "segment length (samples) must be a whole number in 2.., got '1'"
        );
        assert_eq!(
            message(7, 2.0),
            "overlap must be a number in 0..=0.95, got '2'"
        );
        assert!(Spectrum::default().peaks(3, 1.0).is_empty());
        assert!(Spectrum::default().in_db().is_empty());
    }

    #[test]
    fn auto_segment_len_rule() {
        assert_eq!(WelchConfig::auto_segment_len(2), 2);
        assert_eq!(WelchConfig::auto_segment_len(100), 100);
        assert_eq!(WelchConfig::auto_segment_len(300), 256);
        assert_eq!(WelchConfig::auto_segment_len(4096), 512);
        assert_eq!(WelchConfig::auto_segment_len(5000), 512);
        assert_eq!(WelchConfig::auto_segment_len(1 << 20), 1024);
    }

    #[test]
    fn analyzer_reuse_is_bit_identical_to_fresh() {
        let mut reused = SpectrumAnalyzer::new();
        let cfg = WelchConfig::default();
        for n in [5000, 300, 5000, 17] {
            let x = test_signal(n);
            let a = reused.welch(&x, 0.001, &cfg);
            let b = SpectrumAnalyzer::new().welch(&x, 0.001, &cfg);
            assert!(
                a.psd
                    .iter()
                    .zip(&b.psd)
                    .all(|(p, q)| p.to_bits() == q.to_bits())
            );
            let c = reused.periodogram(&x, 0.001);
            let d = SpectrumAnalyzer::new().periodogram(&x, 0.001);
            assert_eq!(c, d);
        }
    }

    #[test]
    fn db_is_finite_and_floored() {
        let s = Spectrum {
            freqs: vec![0.0, 1.0, 2.0],
            psd: vec![0.0, 1.0, 100.0],
            segments: 1,
        };
        let db = s.in_db();
        assert_eq!(db[1], 0.0);
        assert!((db[2] - 20.0).abs() < 1e-12);
        assert!((db[0] - (20.0 - 300.0)).abs() < 1e-9);
        let zero = Spectrum {
            freqs: vec![0.0, 1.0],
            psd: vec![0.0, 0.0],
            segments: 1,
        };
        assert!(zero.in_db().iter().all(|v| v.is_finite()));
        assert_eq!(s.scaled(Scale::Linear), s.psd);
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
