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
mod tests;
