//! Zero-phase Butterworth filtering of sampled records, for the data
//! preparation steps (`engine::data::prepare`): a band-pass (a high-pass and
//! a low-pass edge in cascade), and the anti-alias low-pass of decimation.
//!
//! # Design
//! Each edge is an order-`N` Butterworth (N even), designed by the bilinear
//! transform with the edge pre-warped, so the digital magnitude is the
//! analog Butterworth's at the warped frequency `Ω(f) = tan(π f / f_s)`:
//!
//! ```text
//! low-pass  at f_c: |H(f)|² = 1 / (1 + (Ω(f)/Ω(f_c))^(2N))
//! high-pass at f_c: |H(f)|² = 1 / (1 + (Ω(f_c)/Ω(f))^(2N))
//! ```
//!
//! ([`Filter::designed_gain`] evaluates these; the tests check the
//! sections against them). The `N/2` second-order sections have the
//! Butterworth pole pairs at angles `θ_i = (2i+1)π/(2N)` from the negative
//! real axis, quality `Q_i = 1/(2 cos θ_i)`; a band-pass is the high-pass of
//! its low edge followed by the low-pass of its high edge, whose magnitude
//! is the product of the two (edges well apart: `f_high/f_low` large).
//!
//! # Zero phase
//! [`Filter::filtfilt`] runs the sections forward, then backward over the
//! reversed result, so the phase cancels exactly and the magnitude is
//! squared: a sine in the pass band comes back unshifted, `|H(f)|²` times
//! as large. The record is extended at both ends by odd reflection
//! (`2x₀ − x_k`) and each pass starts from the sections' steady state for
//! its first value, so the ends carry only a small transient (as MATLAB's
//! and SciPy's `filtfilt`).
//!
//! Units: frequencies in Hz, the sample rate `f_s = 1/T` in Hz; valid for
//! `0 < f_c < f_s/2`.

use std::f64::consts::PI;

use crate::engine::core::maths::{cos, tan};

/// Order of each band edge (two sections); forward–backward doubles it.
pub const EDGE_ORDER: usize = 4;
/// Order of decimation's anti-alias low-pass (four sections).
pub const ANTI_ALIAS_ORDER: usize = 8;
/// Decimation's anti-alias cutoff as a fraction of the new Nyquist
/// frequency (as MATLAB's `decimate`).
pub const ANTI_ALIAS_RATIO: f64 = 0.8;

/// One second-order section `(b0, b1, b2, a1, a2)`, `a0 = 1`, run in direct
/// form II transposed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Section {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl Section {
    /// Bilinear low-pass (`high = false`) or high-pass section of quality
    /// `q`, with the pre-warped `k = tan(π f_c/f_s)`.
    fn new(k: f64, q: f64, high: bool) -> Section {
        let k2 = k * k;
        let norm = 1.0 / (1.0 + k / q + k2);
        let (b0, b1) = if high {
            (norm, -2.0 * norm)
        } else {
            (k2 * norm, 2.0 * k2 * norm)
        };
        Section {
            b0,
            b1,
            b2: b0,
            a1: 2.0 * (k2 - 1.0) * norm,
            a2: (1.0 - k / q + k2) * norm,
        }
    }

    /// The DC gain `H(1)`.
    fn dc_gain(&self) -> f64 {
        (self.b0 + self.b1 + self.b2) / (1.0 + self.a1 + self.a2)
    }
}

/// One Butterworth edge: its kind, cutoff and order.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Edge {
    high: bool,
    cutoff: f64,
    order: usize,
}

/// A cascade of Butterworth edges at a sample rate (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    sample_rate: f64,
    edges: Vec<Edge>,
    sections: Vec<Section>,
}

impl Filter {
    /// A cascade with no edge yet at `sample_rate` Hz (passes everything).
    fn empty(sample_rate: f64) -> Filter {
        Filter {
            sample_rate,
            edges: Vec::new(),
            sections: Vec::new(),
        }
    }

    fn with_edge(mut self, high: bool, cutoff: f64, order: usize) -> Filter {
        let k = tan(PI * cutoff / self.sample_rate);
        for i in 0..order / 2 {
            let theta = (2 * i + 1) as f64 * PI / (2 * order) as f64;
            self.sections
                .push(Section::new(k, 1.0 / (2.0 * cos(theta)), high));
        }
        self.edges.push(Edge {
            high,
            cutoff,
            order,
        });
        self
    }

    /// An order-`order` (even) Butterworth low-pass at `cutoff` Hz.
    ///
    /// # Panics
    /// If `cutoff` is not in `0 < cutoff < sample_rate/2` (callers check
    /// the user's value first and refuse it in words).
    pub fn lowpass(sample_rate: f64, cutoff: f64, order: usize) -> Filter {
        assert!(
            cutoff > 0.0 && cutoff < sample_rate / 2.0,
            "cutoff below Nyquist"
        );
        Filter::empty(sample_rate).with_edge(false, cutoff, order)
    }

    /// An order-`order` (even) Butterworth high-pass at `cutoff` Hz.
    ///
    /// # Panics
    /// As [`Filter::lowpass`].
    pub fn highpass(sample_rate: f64, cutoff: f64, order: usize) -> Filter {
        assert!(
            cutoff > 0.0 && cutoff < sample_rate / 2.0,
            "cutoff below Nyquist"
        );
        Filter::empty(sample_rate).with_edge(true, cutoff, order)
    }

    /// The band-pass `low..high` Hz: the high-pass at `low`, then the
    /// low-pass at `high`, each of [`EDGE_ORDER`].
    ///
    /// # Panics
    /// Unless `0 < low < high < sample_rate/2`.
    pub fn bandpass(sample_rate: f64, low: f64, high: f64) -> Filter {
        assert!(
            low > 0.0 && low < high && high < sample_rate / 2.0,
            "band inside 0..Nyquist"
        );
        Filter::empty(sample_rate)
            .with_edge(true, low, EDGE_ORDER)
            .with_edge(false, high, EDGE_ORDER)
    }

    /// The anti-alias low-pass of decimation by `factor` (≥ 2): order
    /// [`ANTI_ALIAS_ORDER`] at [`ANTI_ALIAS_RATIO`] of the new Nyquist
    /// frequency `f_s/(2·factor)`.
    pub fn anti_alias(sample_rate: f64, factor: usize) -> Filter {
        let cutoff = ANTI_ALIAS_RATIO * sample_rate / (2.0 * factor.max(2) as f64);
        Filter::lowpass(sample_rate, cutoff, ANTI_ALIAS_ORDER)
    }

    /// The designed magnitude of one pass, `|H(f)|` (module docs); the
    /// forward–backward filter's gain is its square.
    pub fn designed_gain(&self, f: f64) -> f64 {
        let w = tan(PI * f / self.sample_rate).abs();
        self.edges
            .iter()
            .map(|e| {
                let wc = tan(PI * e.cutoff / self.sample_rate);
                let ratio = if e.high { wc / w } else { w / wc };
                1.0 / (1.0 + ratio.powi(2 * e.order as i32)).sqrt()
            })
            .product()
    }

    /// Runs the sections once over `x` in place, from the steady state of
    /// a constant input `x[0]`.
    fn pass(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        // Steady state of each section for a constant input: y = H(1)·x,
        // s₂ = b₂x − a₂y, s₁ = b₁x − a₁y + s₂ (direct form II transposed).
        let mut level = x0;
        let mut state: Vec<[f64; 2]> = self
            .sections
            .iter()
            .map(|s| {
                let y = s.dc_gain() * level;
                let s2 = s.b2 * level - s.a2 * y;
                let s1 = s.b1 * level - s.a1 * y + s2;
                level = y;
                [s1, s2]
            })
            .collect();
        for v in x.iter_mut() {
            let mut u = *v;
            for (s, st) in self.sections.iter().zip(state.iter_mut()) {
                let w = s.b0 * u + st[0];
                st[0] = s.b1 * u - s.a1 * w + st[1];
                st[1] = s.b2 * u - s.a2 * w;
                u = w;
            }
            *v = u;
        }
    }

    /// Samples of odd reflection at each end: three periods of the lowest
    /// edge (its transient's length), at least three per section, and
    /// never more than the record gives.
    fn pad_length(&self, n: usize) -> usize {
        let lowest = self
            .edges
            .iter()
            .map(|e| e.cutoff)
            .fold(f64::INFINITY, f64::min);
        let periods = (3.0 * self.sample_rate / lowest).ceil();
        let wanted = (periods.min(1e7) as usize).max(3 * (2 * self.sections.len() + 1));
        wanted.min(n.saturating_sub(1))
    }

    /// The zero-phase (forward–backward) filtering of `x` (module docs).
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 || self.sections.is_empty() {
            return x.to_vec();
        }
        let pad = self.pad_length(n);
        let (first, last) = (x[0], x[n - 1]);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|k| 2.0 * first - x[k]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|k| 2.0 * last - x[n - 1 - k]));
        self.pass(&mut ext);
        ext.reverse();
        self.pass(&mut ext);
        ext.reverse();
        ext[pad..pad + n].to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The in-phase and quadrature amplitudes of `x` against a sine of
    /// `f` Hz over whole periods in the middle of the record.
    fn components(x: &[f64], fs: f64, f: f64) -> (f64, f64) {
        let period = fs / f;
        let periods = ((x.len() as f64 * 0.5) / period).floor();
        let len = (periods * period).round() as usize;
        let start = (x.len() - len) / 2;
        let (mut s, mut c) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate().skip(start).take(len) {
            let p = 2.0 * PI * f * k as f64 / fs;
            s += v * p.sin();
            c += v * p.cos();
        }
        (2.0 * s / len as f64, 2.0 * c / len as f64)
    }

    fn sine(n: usize, fs: f64, f: f64) -> Vec<f64> {
        (0..n)
            .map(|k| (2.0 * PI * f * k as f64 / fs).sin())
            .collect()
    }

    #[test]
    fn sections_match_the_designed_magnitude() {
        // One forward pass, steady state: the sections' gain is the
        // Butterworth formula at the pre-warped frequency.
        let fs = 200.0;
        let bp = Filter::bandpass(fs, 1.0, 60.0);
        for f in [0.3, 1.0, 5.0, 20.0, 60.0, 80.0] {
            let mut x = sine(40_000, fs, f);
            bp.pass(&mut x);
            let (s, c) = components(&x[20_000..], fs, f);
            let gain = s.hypot(c);
            let want = bp.designed_gain(f);
            assert!(
                (gain - want).abs() < 1e-6 + 1e-4 * want,
                "{f} Hz: {gain} vs {want}"
            );
        }
        // The edges: 1/√2 at each cutoff of one edge.
        let lp = Filter::lowpass(fs, 30.0, 4);
        assert!((lp.designed_gain(30.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    }

    #[test]
    fn forward_backward_has_zero_phase_and_squared_gain() {
        let fs = 200.0;
        let bp = Filter::bandpass(fs, 1.0, 60.0);
        for f in [3.0, 10.0, 45.0] {
            let x = sine(20_000, fs, f);
            let y = bp.filtfilt(&x);
            let g2 = bp.designed_gain(f).powi(2);
            let (s, c) = components(&y, fs, f);
            assert!((s - g2).abs() < 1e-6, "{f} Hz in phase {s} vs {g2}");
            assert!(c.abs() < 1e-6, "{f} Hz quadrature {c}");
            // Sample by sample in the middle: the sine unshifted.
            for k in 5_000..15_000 {
                assert!((y[k] - g2 * x[k]).abs() < 1e-6, "{f} Hz at {k}");
            }
        }
        // Out of band: attenuated by the designed gain squared.
        for f in [0.2, 90.0] {
            let y = bp.filtfilt(&sine(20_000, fs, f));
            let (s, c) = components(&y, fs, f);
            let g2 = bp.designed_gain(f).powi(2);
            assert!(g2 < 0.01, "{f} Hz is out of band");
            assert!(
                (s.hypot(c) - g2).abs() < 1e-6 + 1e-3 * g2,
                "{f} Hz: {s} vs {g2}"
            );
        }
    }

    #[test]
    fn a_constant_passes_a_low_pass_and_not_a_high_pass() {
        let x = vec![2.5; 500];
        let lp = Filter::lowpass(100.0, 10.0, 4).filtfilt(&x);
        assert!(lp.iter().all(|v| (v - 2.5).abs() < 1e-9));
        let hp = Filter::highpass(100.0, 1.0, 4).filtfilt(&x);
        assert!(hp.iter().all(|v| v.abs() < 1e-9));
        assert_eq!(Filter::anti_alias(100.0, 2).filtfilt(&[1.0]), vec![1.0]);
    }
}
