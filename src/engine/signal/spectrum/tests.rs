//! The spectrum analyser's tests: the FFT path against a naive DFT,
//! Parseval, segmenting, reuse, dB flooring and refusals.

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
            3.0 + (0.37 * t).sin() + 0.5 * (1.91 * t + 0.3).cos() + ((i * 7919) % 13) as f64 * 0.1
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
