//! Signal integration tests: spectra against analytic results (sinusoid
//! peaks, Parseval, white-noise flatness within its chi-square band, a naive
//! DFT), and statistics (the CSV contract: `csv.rs`).

use flexarm::engine::signal::spectrum::{SpectrumAnalyzer, WelchConfig};
use flexarm::engine::signal::stats::{minmax_decimate, stats};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::PI;

/// Standard normal samples (Box–Muller), seeded.
fn gaussian(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
            let u2: f64 = rng.random::<f64>();
            sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
        })
        .collect()
}

fn variance(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64
}

// ---------------------------------------------------------------- spectra

#[test]
fn welch_finds_sum_of_sinusoids_within_a_small_fraction_of_a_bin() {
    let dt = 1e-3;
    let n = 16384;
    let tones = [(37.3, 1.0), (123.45, 0.5), (251.7, 0.25)];
    let noise = gaussian(n, 0.01, 7);
    let x: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            noise[k]
                + tones
                    .iter()
                    .map(|&(f, a)| a * (2.0 * PI * f * t + f).sin())
                    .sum::<f64>()
        })
        .collect();
    let cfg = WelchConfig {
        segment_len: 1024,
        overlap: 0.5,
    };
    let s = SpectrumAnalyzer::new().welch(&x, dt, &cfg);
    let df = s.bin_width();
    assert!((df - 1000.0 / 1024.0).abs() < 1e-12);
    assert_eq!(s.segments, 31);
    let peaks = s.peaks(3, 5.0);
    assert_eq!(peaks.len(), 3, "{peaks:?}");
    for (p, &(f, a)) in peaks.iter().zip(&tones) {
        let err_bins = (p.freq - f).abs() / df;
        assert!(
            err_bins < 0.1,
            "peak {} Hz for {f} Hz: {err_bins} bins",
            p.freq
        );
        // Power of the line: Σ PSD Δf over its main lobe ≈ A²/2.
        let k = (f / df).round() as usize;
        let line: f64 = s.psd[k - 4..=k + 4].iter().sum::<f64>() * df;
        assert!(
            (line / (a * a / 2.0) - 1.0).abs() < 0.02,
            "{f} Hz: line power {line} vs {}",
            a * a / 2.0
        );
    }
}

#[test]
fn hann_peak_interpolation_error_over_bin_offsets() {
    // A single tone swept across a bin: the parabola on log PSD stays within
    // a few hundredths of a bin for the Hann window.
    let dt = 1e-3;
    let n = 4096;
    let cfg = WelchConfig {
        segment_len: 512,
        overlap: 0.5,
    };
    let mut an = SpectrumAnalyzer::new();
    let df = 1.0 / (512.0 * dt);
    let mut worst: f64 = 0.0;
    for i in 0..=20 {
        let f = (60.0 + i as f64 / 20.0) * df;
        let x: Vec<f64> = (0..n)
            .map(|k| (2.0 * PI * f * k as f64 * dt).sin())
            .collect();
        let p = an.welch(&x, dt, &cfg).peaks(1, 0.0);
        worst = worst.max((p[0].freq - f).abs() / df);
    }
    assert!(worst < 0.03, "worst interpolation error {worst} bins");
}

#[test]
fn welch_parseval_and_flatness_for_white_noise() {
    let sigma: f64 = 2.0;
    let dt = 1e-3;
    let n = 1 << 17;
    let x = gaussian(n, sigma, 42);
    let l = 1024;
    let cfg = WelchConfig {
        segment_len: l,
        overlap: 0.5,
    };
    let s = SpectrumAnalyzer::new().welch(&x, dt, &cfg);
    assert_eq!(s.segments, (n - l) / (l / 2) + 1);
    let var = variance(&x);
    assert!(
        (s.power() / var - 1.0).abs() < 0.03,
        "∫PSD {} vs variance {var}",
        s.power()
    );

    // Interior bins (DC and its Hann neighbour are emptied by detrending,
    // Nyquist is not doubled): level σ²·2Δt.
    let level = 2.0 * sigma * sigma * dt;
    let interior = &s.psd[2..l / 2];
    let mean = interior.iter().sum::<f64>() / interior.len() as f64;
    assert!((mean / level - 1.0).abs() < 0.02, "mean {mean} vs {level}");

    // Degrees of freedom of the average of K overlapping Hann segments
    // (Welch 1967): Var/E² = (1/K)[1 + 2 Σ_j (1 - j/K) c_j²], c_j the
    // window's overlap correlation at a shift of j steps.
    let k = s.segments as f64;
    let step = l / 2;
    let w: Vec<f64> = (0..l)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / l as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let mut sum = 0.0;
    for j in 1..s.segments {
        let shift = j * step;
        if shift >= l {
            break;
        }
        let c: f64 = (0..l - shift).map(|i| w[i] * w[i + shift]).sum::<f64>() / w2;
        sum += (1.0 - j as f64 / k) * c * c;
    }
    let nu = 2.0 / ((1.0 + 2.0 * sum) / k);
    // Wilson–Hilferty chi-square quantiles (accurate for ν in the hundreds).
    let q = |z: f64| nu * (1.0 - 2.0 / (9.0 * nu) + z * (2.0 / (9.0 * nu)).sqrt()).powi(3) / nu;
    let (lo, hi) = (level * q(-1.959964), level * q(1.959964));
    let outside = interior.iter().filter(|&&p| p < lo || p > hi).count();
    let frac = outside as f64 / interior.len() as f64;
    assert!(
        (0.01..0.10).contains(&frac),
        "{frac} of bins outside the 95 % band [{lo}, {hi}] (ν = {nu})"
    );
}

#[test]
fn periodogram_parseval_exact_and_naive_dft_on_prime_length() {
    let dt = 0.01;
    let mut an = SpectrumAnalyzer::new();
    for (n, seed) in [(10_007, 1), (257, 2), (4096, 3)] {
        let x: Vec<f64> = gaussian(n, 1.5, seed).iter().map(|v| v + 4.0).collect();
        let s = an.periodogram(&x, dt);
        let var = variance(&x);
        assert!((s.power() - var).abs() <= 1e-11 * var, "n={n}");
        if n <= 257 {
            let m = x.iter().sum::<f64>() / n as f64;
            for (k, &p) in s.psd.iter().enumerate() {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, &v) in x.iter().enumerate() {
                    let a = -2.0 * PI * ((k * i) % n) as f64 / n as f64;
                    re += (v - m) * a.cos();
                    im += (v - m) * a.sin();
                }
                let twin = if k == 0 { 1.0 } else { 2.0 };
                let naive = twin * dt * (re * re + im * im) / n as f64;
                assert!(
                    (p - naive).abs() <= 1e-10 * (1.0 + naive),
                    "bin {k}: {p} vs {naive}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------- stats

#[test]
fn stats_identities_and_decimation_extremes_on_noise() {
    let x: Vec<f64> = gaussian(50_001, 0.7, 9).iter().map(|v| v - 1.25).collect();
    let s = stats(&x);
    assert!((s.rms * s.rms - (s.mean * s.mean + s.std * s.std)).abs() < 1e-12);
    assert!((s.std - 0.7).abs() < 0.01 && (s.mean + 1.25).abs() < 0.01);
    assert_eq!(s.peak_to_peak, s.max - s.min);
    for buckets in [1, 7, 640, 50_000, 60_000] {
        let d = minmax_decimate(0.0, 1e-3, &x, buckets);
        assert_eq!(d.len(), buckets.min(x.len()));
        assert_eq!(d.iter().map(|b| b.2).fold(f64::MIN, f64::max), s.max);
        assert_eq!(d.iter().map(|b| b.1).fold(f64::MAX, f64::min), s.min);
    }
}
