//! The frequency response of an ARX model and its confidence band, set
//! against the nonparametric estimate of `signal::frf` on the Validation
//! section's chart.
//!
//! The ARX model `A(q) y = q^{-d} B(q) u` (the `+` convention of
//! `ident::arx`: `A = 1 - Σ a_k q^{-k}`) has
//! `H(e^{iω}) = e^{-iωd} Σ b_k e^{-iωk} / (1 - Σ a_k e^{-iωk})`, `ω = 2π f Δt`;
//! its standard error by the delta method, `var|H| ≈ gᵀ Cov(θ) g`,
//! `g = ∂|H|/∂θ = Re(conj(H) ∂H/∂θ) / |H|` with `∂H/∂a_k = H e^{-iωk} / A`
//! and `∂H/∂b_k = e^{-iω(d+k)} / A`.

use rustfft::num_complex::Complex;

use super::ArxModel;

/// The frequency response of `model` at `freqs` (Hz) for sample period `dt`.
pub fn arx_response(model: &ArxModel, freqs: &[f64], dt: f64) -> Vec<Complex<f64>> {
    freqs
        .iter()
        .map(|&f| {
            let (a, b) = polynomials(model, 2.0 * std::f64::consts::PI * f * dt);
            b / a
        })
        .collect()
}

/// `(A(e^{iω}), e^{-iωd} B(e^{iω}))`.
fn polynomials(model: &ArxModel, w: f64) -> (Complex<f64>, Complex<f64>) {
    let z = |k: usize| Complex::from_polar(1.0, -w * k as f64);
    let a = Complex::new(1.0, 0.0)
        - model
            .a
            .iter()
            .enumerate()
            .map(|(k, c)| z(k + 1) * *c)
            .sum::<Complex<f64>>();
    let d = model.lags.delay;
    let b = model
        .b
        .iter()
        .enumerate()
        .map(|(k, c)| z(d + k) * *c)
        .sum::<Complex<f64>>();
    (a, b)
}

/// Standard error of `|H|` at `freqs` by the delta method, from the
/// coefficients' covariance `cov` (p × p row-major, θ = [a, b], as
/// [`super::uncertainty`]); NaN when `cov` has the wrong size.
pub fn arx_magnitude_se(model: &ArxModel, cov: &[f64], freqs: &[f64], dt: f64) -> Vec<f64> {
    let (ny, nu) = (model.a.len(), model.b.len());
    let p = ny + nu;
    if cov.len() != p * p {
        return vec![f64::NAN; freqs.len()];
    }
    freqs
        .iter()
        .map(|&f| {
            let w = 2.0 * std::f64::consts::PI * f * dt;
            let (a, b) = polynomials(model, w);
            let h = b / a;
            let mag = h.norm();
            if mag.is_nan() || mag <= 0.0 {
                return 0.0;
            }
            let z = |k: usize| Complex::from_polar(1.0, -w * k as f64);
            let d = model.lags.delay;
            let g: Vec<f64> = (0..p)
                .map(|i| {
                    let dh = if i < ny {
                        h * z(i + 1) / a
                    } else {
                        z(d + i - ny) / a
                    };
                    (h.conj() * dh).re / mag
                })
                .collect();
            let var: f64 = (0..p)
                .map(|i| (0..p).map(|j| g[i] * cov[i * p + j] * g[j]).sum::<f64>())
                .sum();
            var.max(0.0).sqrt()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::model::{Lags, Predictor};
    use crate::engine::signal::frf::frequency_response;
    use crate::engine::signal::spectrum::{SpectrumAnalyzer, WelchConfig};
    use rand::{RngExt, SeedableRng};

    /// Poles 0.9·e^{±0.5i}, zero at -0.5: a resonance a few bins wide.
    fn system() -> ArxModel {
        ArxModel {
            lags: Lags::new(2, 2, 1),
            a: vec![2.0 * 0.9 * 0.5f64.cos(), -0.81],
            b: vec![1.0, 0.5],
        }
    }

    /// White Gaussian u through the system, plus white output noise of sd `noise`.
    fn record(n: usize, noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut gauss = move || {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let m = system();
        let u: Vec<f64> = (0..n).map(|_| gauss()).collect();
        let mut x = vec![0.0; n];
        let (mut yp, mut up) = (vec![0.0; 2], vec![0.0; 2]);
        for t in 2..n {
            m.lags.gather(&x, &u, t, &mut yp, &mut up);
            x[t] = m.predict(&yp, &up);
        }
        let y = x.iter().map(|v| v + noise * gauss()).collect();
        (u, y)
    }

    #[test]
    fn arx_response_by_hand() {
        // H(1) = (1 + 0.5) / (1 - a1 - a2) at f = 0; at Nyquist z = -1.
        let m = system();
        let h = arx_response(&m, &[0.0, 0.5], 1.0);
        let dc = 1.5 / (1.0 - m.a[0] - m.a[1]);
        assert!((h[0].re - dc).abs() < 1e-12 && h[0].im.abs() < 1e-12);
        // z⁻¹ = -1: B = -(1 - 0.5), A = 1 + a1 - a2.
        let ny = -0.5 / (1.0 + m.a[0] - m.a[1]);
        assert!((h[1].re - ny).abs() < 1e-12, "{}", h[1]);
    }

    #[test]
    fn the_estimate_lies_in_its_band_around_the_true_response() {
        let (u, y) = record(16384, 1.0, 3);
        let mut an = SpectrumAnalyzer::new();
        let est = frequency_response(&mut an, &u, &y, 1.0, &WelchConfig::default());
        let truth = arx_response(&system(), &est.freqs, 1.0);
        assert!(est.segments > 30 && est.effective_averages < est.segments as f64);
        let (mut inside, mut inside_1sd, mut total) = (0, 0, 0);
        let last = est.freqs.len() - 1;
        for ((h, tr), e) in est.h[1..last]
            .iter()
            .zip(&truth[1..last])
            .zip(&est.relative_error[1..last])
        {
            let (m, t) = (h.norm(), tr.norm());
            inside += ((m - t).abs() <= 1.96 * e * m) as usize;
            inside_1sd += ((m - t).abs() <= e * m) as usize;
            total += 1;
        }
        let frac = inside as f64 / total as f64;
        let frac_1sd = inside_1sd as f64 / total as f64;
        eprintln!("inside the 95 % band {frac}, inside 1 SE {frac_1sd} ({total} bins)");
        // 95 % bands: about 95 % of the 511 bins inside, and 68 % inside
        // one standard error (the band is neither too wide nor too narrow).
        assert!((0.92..=0.98).contains(&frac), "inside {frac}");
        assert!((0.6..=0.76).contains(&frac_1sd), "inside 1 SE {frac_1sd}");
    }

    #[test]
    fn coherence_is_one_without_noise_and_falls_with_it() {
        let mut an = SpectrumAnalyzer::new();
        let mut means = Vec::new();
        for noise in [0.0, 1.0, 4.0] {
            let (u, y) = record(32768, noise, 5);
            let est = frequency_response(&mut an, &u, &y, 1.0, &WelchConfig::default());
            let inner = &est.coherence[1..est.coherence.len() - 1];
            let mean = inner.iter().sum::<f64>() / inner.len() as f64;
            if noise == 0.0 {
                let min = inner.iter().copied().fold(1.0, f64::min);
                assert!(min > 0.99, "noise-free coherence down to {min}");
            } else {
                // Against the theory for white u (var 1) and white v:
                // γ² = |H|² / (|H|² + σ²), to the estimate's bias and spread.
                let truth = arx_response(&system(), &est.freqs, 1.0);
                let dev: Vec<f64> = inner
                    .iter()
                    .zip(&truth[1..])
                    .map(|(g, h)| g - h.norm_sqr() / (h.norm_sqr() + noise * noise))
                    .collect();
                let bias = dev.iter().sum::<f64>() / dev.len() as f64;
                let spread = dev.iter().map(|d| d.abs()).sum::<f64>() / dev.len() as f64;
                // ~250 averages: random error ≲ 0.06 per bin, bias ≲ 0.01.
                eprintln!("noise {noise}: mean |γ² - theory| {spread}, mean γ² - theory {bias}");
                assert!(spread < 0.05, "noise {noise}: mean |γ² - theory| {spread}");
                assert!(bias.abs() < 0.02, "noise {noise}: mean γ² - theory {bias}");
            }
            means.push(mean);
        }
        assert!(means[0] > means[1] && means[1] > means[2], "{means:?}");
    }

    #[test]
    fn model_band_is_the_delta_method() {
        // One coefficient: H = b e^{-iω}, |H| = |b|, SE(|H|) = SE(b).
        let m = ArxModel {
            lags: Lags::new(0, 1, 1),
            a: vec![],
            b: vec![2.0],
        };
        let se = arx_magnitude_se(&m, &[0.09], &[0.0, 0.2, 0.4], 1.0);
        assert!(se.iter().all(|s| (s - 0.3).abs() < 1e-12), "{se:?}");
        // Against finite differences on the resonant system.
        let m = system();
        let cov: Vec<f64> = (0..16)
            .map(|i| if i % 5 == 0 { 1e-4 } else { 0.0 })
            .collect();
        let f = [0.08];
        let se = arx_magnitude_se(&m, &cov, &f, 1.0)[0];
        let mut var = 0.0;
        for i in 0..4 {
            let mut p = m.clone();
            let h = 1e-7;
            if i < 2 {
                p.a[i] += h
            } else {
                p.b[i - 2] += h
            }
            let d = (arx_response(&p, &f, 1.0)[0].norm() - arx_response(&m, &f, 1.0)[0].norm()) / h;
            var += d * d * 1e-4;
        }
        assert!(
            (se - var.sqrt()).abs() < 1e-5 * se,
            "{se} vs {}",
            var.sqrt()
        );
        assert!(arx_magnitude_se(&m, &[1.0], &f, 1.0)[0].is_nan());
    }
}
