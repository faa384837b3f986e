//! Nonparametric frequency response and coherence of an output `y` against
//! an input `u` (Welch cross-spectra). The frequency response of an ARX
//! model with its confidence band is the model's (`ident::arx::frf`).
//!
//! ```text
//! U_k, Y_k  per segment as spectrum.rs (mean removed, periodic Hann)
//! P_uu = ⟨|U_k|²⟩,  P_yy = ⟨|Y_k|²⟩,  P_yu = ⟨Y_k conj(U_k)⟩     (segment averages)
//! Ĥ(f_k) = P_yu / P_uu            γ²(f_k) = |P_yu|² / (P_uu P_yy)   ∈ [0, 1]
//! ```
//!
//! The common one-sided scaling of the PSDs cancels in both ratios. The
//! random error of `|Ĥ|` (Bendat & Piersol, *Random Data*, §9.2) is
//! `ε = sqrt(1 - γ²) / (|γ| sqrt(2 n_d))`, `n_d` the effective number of
//! independent averages: `K / (1 + 2 Σ_{j≥1} (1 - j/K) ρ(j)²)` for `K`
//! segments whose windows overlap with correlation `ρ(j) = Σ w_n w_{n+jS} /
//! Σ w²` (≈ K/1.06 for Hann at ½ overlap); the 95 % band is
//! `|Ĥ| (1 ± 1.96 ε)`. Valid where γ² is not tiny and the segment resolves
//! the dynamics (window bias is not included: a resonance narrower than a
//! few bins is flattened).

use rustfft::num_complex::Complex;

use super::spectrum::{SpectrumAnalyzer, WelchConfig};

/// A nonparametric frequency response estimate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrequencyResponse {
    /// Bin frequencies, Hz.
    pub freqs: Vec<f64>,
    /// `Ĥ = P_yu / P_uu` (output unit per input unit).
    pub h: Vec<Complex<f64>>,
    /// Magnitude-squared coherence γ² in [0, 1] (NaN where P_uu P_yy = 0).
    pub coherence: Vec<f64>,
    /// Relative random error ε of `|Ĥ|` (module notes).
    pub relative_error: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
    /// Effective number of independent averages `n_d`.
    pub effective_averages: f64,
}

impl FrequencyResponse {
    /// `|Ĥ|` at each bin.
    pub fn magnitude(&self) -> Vec<f64> {
        self.h.iter().map(|h| h.norm()).collect()
    }
}

/// Welch estimate of the response of `y` to `u` (their common length),
/// sampled every `sample_period` s; empty for fewer than 2 samples or a bad
/// sample period.
pub fn frequency_response(
    analyzer: &mut SpectrumAnalyzer,
    u: &[f64],
    y: &[f64],
    sample_period: f64,
    cfg: &WelchConfig,
) -> FrequencyResponse {
    let n = u.len().min(y.len());
    if n < 2 || !(sample_period.is_finite() && sample_period > 0.0) {
        return FrequencyResponse::default();
    }
    let l = cfg.effective_segment_len(n);
    let step = cfg.step(l);
    let segments = (n - l) / step + 1;
    let bins = l / 2 + 1;
    let (mut puu, mut pyy) = (vec![0.0; bins], vec![0.0; bins]);
    let mut pyu = vec![Complex::new(0.0, 0.0); bins];
    let mut uk = vec![Complex::new(0.0, 0.0); bins];
    for s in 0..segments {
        let range = s * step..s * step + l;
        uk.copy_from_slice(&analyzer.hann_fft(&u[range.clone()])[..bins]);
        let yk = analyzer.hann_fft(&y[range]);
        for k in 0..bins {
            puu[k] += uk[k].norm_sqr();
            pyy[k] += yk[k].norm_sqr();
            pyu[k] += yk[k] * uk[k].conj();
        }
    }
    let nd = effective_averages(analyzer.hann_window(), step, segments);
    let df = 1.0 / (l as f64 * sample_period);
    let mut out = FrequencyResponse {
        freqs: (0..bins).map(|k| k as f64 * df).collect(),
        segments,
        effective_averages: nd,
        ..Default::default()
    };
    for k in 0..bins {
        let h = if puu[k] > 0.0 {
            pyu[k] / puu[k]
        } else {
            Complex::new(f64::NAN, f64::NAN)
        };
        let denom = puu[k] * pyy[k];
        let g2 = if denom > 0.0 {
            (pyu[k].norm_sqr() / denom).min(1.0)
        } else {
            f64::NAN
        };
        out.h.push(h);
        out.coherence.push(g2);
        out.relative_error
            .push(((1.0 - g2).max(0.0) / (2.0 * nd * g2)).sqrt());
    }
    out
}

/// The frequency bands where the coherence `γ²` is below `threshold` (or
/// undefined), as `(from, to)` in Hz: each band runs half a bin either side
/// of its bins, so a shaded band covers the bins it stands for. Bins at and
/// after `skip` only (the DC bin, whose mean is removed per segment, is
/// meaningless).
pub fn low_coherence_bands(
    freqs: &[f64],
    coherence: &[f64],
    threshold: f64,
    skip: usize,
) -> Vec<(f64, f64)> {
    let n = freqs.len().min(coherence.len());
    if n < 2 {
        return Vec::new();
    }
    let half = 0.5 * (freqs[1] - freqs[0]);
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for k in skip.min(n)..n {
        // NaN (no power) counts as low: nothing there is coherent.
        let low = coherence[k].is_nan() || coherence[k] < threshold;
        match (low, open) {
            (true, None) => open = Some((freqs[k] - half).max(freqs[skip.min(n - 1)])),
            (false, Some(from)) => {
                out.push((from, freqs[k] - half));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(from) = open {
        out.push((from, freqs[n - 1]));
    }
    out
}

/// `n_d` of the module notes for `segments` windows `w` stepped by `step`.
fn effective_averages(w: &[f64], step: usize, segments: usize) -> f64 {
    let k = segments as f64;
    let power: f64 = w.iter().map(|v| v * v).sum();
    if power <= 0.0 || step == 0 {
        return k;
    }
    let mut sum = 0.0;
    for j in 1..segments {
        let shift = j * step;
        if shift >= w.len() {
            break;
        }
        let rho: f64 = w[..w.len() - shift]
            .iter()
            .zip(&w[shift..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / power;
        sum += (1.0 - j as f64 / k) * rho * rho;
    }
    k / (1.0 + 2.0 * sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_coherence_bands_cover_their_bins() {
        let f = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let g = [0.1, 0.9, 0.5, f64::NAN, 0.95, 0.99, 0.2];
        let b = low_coherence_bands(&f, &g, 0.8, 1);
        assert_eq!(b, vec![(1.5, 3.5), (5.5, 6.0)]);
        // A band opening at the first bin kept starts there, not before.
        let b = low_coherence_bands(&f, &[0.0, 0.1, 0.9, 0.9, 0.9, 0.9, 0.9], 0.8, 1);
        assert_eq!(b, vec![(1.0, 1.5)]);
        assert!(low_coherence_bands(&f, &[1.0; 7], 0.8, 1).is_empty());
        assert!(low_coherence_bands(&[0.0], &[0.0], 0.8, 0).is_empty());
    }

    #[test]
    fn degenerate_inputs_are_empty_not_panics() {
        let mut an = SpectrumAnalyzer::new();
        let cfg = WelchConfig::default();
        assert!(
            frequency_response(&mut an, &[1.0], &[1.0], 1.0, &cfg)
                .freqs
                .is_empty()
        );
        assert!(
            frequency_response(&mut an, &[1.0; 10], &[2.0; 10], 0.0, &cfg)
                .h
                .is_empty()
        );
        let flat = frequency_response(&mut an, &[1.0; 64], &[2.0; 64], 1.0, &cfg);
        assert!(flat.h.iter().all(|h| h.re.is_nan()) && flat.coherence.iter().all(|c| c.is_nan()));
    }
}
