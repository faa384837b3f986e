//! Signal integration tests: spectra against analytic results (sinusoid
//! peaks, Parseval, white-noise flatness within its chi-square band, a naive
//! DFT), statistics, and the CSV contract (exact round trip, every class of
//! malformed file refused at the right line, no panic on arbitrary input).

use flexarm::engine::data::{CsvError, DataSet, ImportOptions, MIN_ROWS, SIGNALS};
use flexarm::engine::signal::spectrum::{SpectrumAnalyzer, WelchConfig};
use flexarm::engine::signal::stats::{minmax_decimate, stats};
use proptest::prelude::*;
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

// ---------------------------------------------------------------- CSV

fn sample_set(rows: usize, seed: u64) -> DataSet {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let columns = SIGNALS
        .iter()
        .enumerate()
        .map(|(j, _)| {
            (0..rows)
                .map(|_| match j % 3 {
                    // Any finite f64 from random bits: subnormals, huge, -0 …
                    0 => loop {
                        let v = f64::from_bits(rng.random::<u64>());
                        if v.is_finite() {
                            break v;
                        }
                    },
                    1 => rng.random_range(-1.0..1.0) * 1e-3,
                    _ => rng.random::<f64>(),
                })
                .collect()
        })
        .collect();
    DataSet {
        names: SIGNALS.iter().map(|s| s.to_string()).collect(),
        columns,
        sample_period: [1e-3, 0.00037, 1.0 / 3.0, 2.5e-4][seed as usize % 4],
        source: "test".into(),
        name: "test".into(),
    }
}

#[test]
fn csv_round_trip_is_bit_exact() {
    for seed in 0..8 {
        let d = sample_set(200 + seed as usize, seed);
        let text = d.to_csv();
        assert!(text.starts_with(
            "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration\n0,"
        ));
        assert!(!text.contains('\r'));
        let back = DataSet::from_csv(&text, &ImportOptions::default()).unwrap();
        assert_eq!(back.names, d.names);
        assert_eq!(
            back.sample_period.to_bits(),
            d.sample_period.to_bits(),
            "seed {seed}"
        );
        for (a, b) in back.columns.iter().zip(&d.columns) {
            assert_eq!(a.len(), b.len());
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        // Re-export is byte-identical.
        assert_eq!(back.to_csv(), text);
    }
}

#[test]
fn csv_names_needing_quotes_round_trip() {
    let mut d = sample_set(12, 1);
    d.names = vec!["a,b", "say \"hi\"", "x", "y", "z", "u", "v", "w"]
        .into_iter()
        .map(String::from)
        .collect();
    let back = DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap();
    assert_eq!(back.names, d.names);
}

/// A valid file: header `t,u,y`, `rows` rows at Δt = 0.01 s.
fn valid_file(rows: usize) -> String {
    let mut s = String::from("t,u,y\n");
    for k in 0..rows {
        s.push_str(&format!(
            "{},{},{}\n",
            k as f64 / 100.0,
            (k as f64).sin(),
            k as f64 * 0.5
        ));
    }
    s
}

fn refuse(text: &str, opts: &ImportOptions) -> CsvError {
    match DataSet::from_csv(text, opts) {
        Ok(d) => panic!("accepted: {d:?}\n{text}"),
        Err(e) => e,
    }
}

fn refuse_default(text: &str) -> CsvError {
    refuse(text, &ImportOptions::default())
}

/// Replaces line `line` (1-based) of `text`.
fn with_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn csv_refuses_each_malformed_class_at_the_right_line() {
    let good = valid_file(20);
    assert!(DataSet::from_csv(&good, &ImportOptions::default()).is_ok());

    // Whole-file problems: line 0.
    for (text, needle) in [
        ("", "file is empty"),
        (" \n\r\n  \n", "file is empty"),
        ("\u{feff}", "file is empty"),
        ("t,u,y\n", "no data rows"),
        ("t,u,y\n\n", "no data rows"),
    ] {
        let e = refuse_default(text);
        assert_eq!(e.line, 0, "{text:?}: {e}");
        assert!(e.reason.contains(needle), "{text:?}: {e}");
    }
    let e = refuse_default(&valid_file(MIN_ROWS - 1));
    assert_eq!(
        (e.line, e.to_string()),
        (0, "only 9 data rows; at least 10 are needed".into())
    );
    assert!(DataSet::from_csv(&valid_file(MIN_ROWS), &ImportOptions::default()).is_ok());

    let small = ImportOptions {
        max_bytes: 100,
        ..ImportOptions::default()
    };
    let e = refuse(&good, &small);
    assert_eq!(e.line, 0);
    assert!(e.reason.contains("more than the limit of 100 bytes"), "{e}");
    let few = ImportOptions {
        max_rows: 15,
        ..ImportOptions::default()
    };
    let e = refuse(&good, &few);
    assert_eq!(
        (e.line, e.reason.as_str()),
        (0, "more than 15 data rows (the limit)")
    );

    // Missing columns.
    let no_t = good.replace("t,u,y", "time,u,y");
    // ("time" is then just another numeric column: three data columns.)
    let e = refuse_default(&no_t);
    assert_eq!(
        (e.line, e.reason.as_str()),
        (0, "no 't' column: give the sample period in seconds")
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = ImportOptions {
            sample_period: Some(bad),
            ..ImportOptions::default()
        };
        let e = refuse(&no_t, &opts);
        assert_eq!(e.line, 0);
        assert!(
            e.reason
                .starts_with("sample period must be a positive finite number of seconds")
        );
    }
    let opts = ImportOptions {
        sample_period: Some(0.02),
        ..ImportOptions::default()
    };
    let d = DataSet::from_csv(&no_t, &opts).unwrap();
    assert_eq!((d.names.len(), d.sample_period), (3, 0.02));
    let one_output: String = good
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let e = refuse_default(&one_output);
    assert_eq!(e.line, 1, "{e}");
    assert!(
        e.reason
            .starts_with("needs at least two numeric columns besides 't'"),
        "{e}"
    );

    // Header problems: line 1 (line 3 after two blank lines).
    let e = refuse_default(&good.replace("t,u,y", "t,u,u"));
    assert_eq!(
        e.to_string(),
        "line 1: duplicate column name 'u' (columns 2 and 3)"
    );
    let e = refuse_default(&good.replace("t,u,y", "t,,y"));
    assert_eq!(e.to_string(), "line 1: column 2 has no name");
    let e = refuse_default(
        &good
            .lines()
            .skip(1)
            .map(|l| format!("{l}\n"))
            .collect::<String>(),
    );
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("header"), "{e}");
    let e = refuse_default(&format!("\n\n{}", good.replace("t,u,y", "t,y,y")));
    assert_eq!(e.line, 3, "{e}");

    // Bad values: the line of the row (header is line 1, row k is line k+2).
    let e = refuse_default(&with_line(&good, 7, "0.05,abc,2.5"));
    assert_eq!(e.to_string(), "line 7: column 'u' is not a number: 'abc'");
    let e = refuse_default(&with_line(&good, 9, "0.07,0.1,NaN"));
    assert_eq!(
        e.to_string(),
        "line 9: column 'y' is not a finite number: 'NaN'"
    );
    let e = refuse_default(&with_line(&good, 4, "0.02,-inf,1"));
    assert_eq!(
        e.to_string(),
        "line 4: column 'u' is not a finite number: '-inf'"
    );
    let e = refuse_default(&with_line(&good, 12, "0.1,,5"));
    assert_eq!(e.to_string(), "line 12: column 'u' is empty");
    let e = refuse_default(&with_line(&good, 12, "x,0.1,5"));
    assert_eq!(e.to_string(), "line 12: column 't' is not a number: 'x'");
    // The earliest bad line wins across columns.
    let two = with_line(&with_line(&good, 10, "0.08,oops,4"), 6, "0.04,0.2,bad");
    assert_eq!(refuse_default(&two).line, 6);
    // Long junk is cut in the message.
    let junk = "z".repeat(500);
    let e = refuse_default(&with_line(&good, 5, &format!("0.03,{junk},1")));
    assert!(e.reason.len() < 100, "{e}");

    // Ragged rows.
    let e = refuse_default(&with_line(&good, 8, "0.06,1"));
    assert_eq!(
        e.to_string(),
        "line 8: expected 3 fields as in the header, found 2"
    );
    let e = refuse_default(&with_line(&good, 5, "0.03,1,5,2"));
    assert!(
        e.to_string()
            .starts_with("line 5: expected 3 fields as in the header, found 4")
    );
    assert!(e.reason.contains("decimal separator"), "{e}");

    // Time column.
    let e = refuse_default(&with_line(&good, 6, "0.02,1,1"));
    assert_eq!(e.line, 6);
    assert!(e.reason.starts_with("t is not strictly increasing"), "{e}");
    let e = refuse_default(&with_line(&good, 10, "0.07,1,1"));
    assert_eq!(e.line, 10, "{e}"); // repeated time: not increasing
    // A missing sample (0.13 jumps to 0.15).
    let gap: String = good
        .lines()
        .filter(|l| !l.starts_with("0.14,"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = refuse_default(&gap);
    assert_eq!(e.line, 16, "{e}");
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");
    // At full printed precision the tolerance is 1e-6 of a step: a shift of
    // one sample by 1e-4·Δt is refused at its line, by 1e-7·Δt accepted.
    let dt = 0.00037;
    let jittered = |rel: f64| -> String {
        std::iter::once("t,u,y\n".to_string())
            .chain((0..30).map(|k| {
                let t = k as f64 * dt + if k == 11 { rel * dt } else { 0.0 };
                format!("{t},{k},1\n")
            }))
            .collect()
    };
    let e = refuse_default(&jittered(1e-4));
    assert_eq!(e.line, 13, "{e}");
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");
    assert!(DataSet::from_csv(&jittered(1e-7), &ImportOptions::default()).is_ok());
}

#[test]
fn csv_accepts_crlf_bom_spaces_blank_lines_and_offset_time() {
    let good = valid_file(15);
    let reference = DataSet::from_csv(&good, &ImportOptions::default()).unwrap();
    let crlf = good.replace('\n', "\r\n");
    let spaced: String = good
        .lines()
        .map(|l| format!("  {}  \n", l.replace(',', " , ")))
        .collect();
    let variants = [
        crlf.clone(),
        format!("\u{feff}{good}"),
        spaced,
        good.trim_end().to_string(), // no trailing newline
        good.replace("t,u,y\n", "t,u,y\n\n") + "\n\n   \n",
    ];
    for v in &variants {
        let d = DataSet::from_csv(v, &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{e}\n{v:?}"));
        assert_eq!(d.names, reference.names);
        assert_eq!(d.columns, reference.columns);
        assert_eq!(d.sample_period, reference.sample_period);
    }
    // Line numbers stay right with CRLF.
    let e = refuse_default(&with_line(&good, 7, "0.05,abc,2.5").replace('\n', "\r\n"));
    assert_eq!(e.line, 7, "{e}");

    // t may start anywhere; the period is derived.
    let shifted: String = std::iter::once("t,u,y\n".to_string())
        .chain((0..20).map(|k| format!("{},{k},1\n", 5.0 + k as f64 * 0.25)))
        .collect();
    let d = DataSet::from_csv(&shifted, &ImportOptions::default()).unwrap();
    assert_eq!(d.sample_period, 0.25);
    assert!(d.source.contains("t started at 5 s"), "{}", d.source);

    // A column without any number is ignored and named in the source.
    let labelled: String = good
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("{l},note\n")
            } else {
                format!("{l},ok\n")
            }
        })
        .collect();
    let d = DataSet::from_csv(&labelled, &ImportOptions::default()).unwrap();
    assert_eq!(d.names, ["u", "y"]);
    assert!(d.source.contains("note"), "{}", d.source);

    // A period of 1/3 ms printed to 6 decimals (1 µs) is uniform within its
    // printed precision; printed to 4 decimals (0.1 ms = 0.3 Δt) it is not.
    let printed = |decimals: usize| -> String {
        std::iter::once("t,u,y\n".to_string())
            .chain((0..50).map(|k| format!("{:.*},{k},2\n", decimals, k as f64 / 3000.0)))
            .collect()
    };
    let d = DataSet::from_csv(&printed(6), &ImportOptions::default()).unwrap();
    // Mean step: the last t is off by at most 0.5 µs, spread over 49 steps.
    let bound = 0.5e-6 / 49.0 * 3000.0;
    assert!(
        (d.sample_period * 3000.0 - 1.0).abs() <= bound,
        "{}",
        d.sample_period
    );
    let e = refuse_default(&printed(4));
    assert!(e.reason.starts_with("t is not uniformly spaced"), "{e}");

    // A user sample period does not override a t column.
    let opts = ImportOptions {
        sample_period: Some(1.0),
        ..ImportOptions::default()
    };
    assert_eq!(DataSet::from_csv(&good, &opts).unwrap().sample_period, 0.01);
}

/// Invariants of anything the importer accepts.
fn check_accepted(d: &DataSet) {
    assert!(d.columns.len() >= 2 && d.columns.len() == d.names.len());
    assert!(d.len() >= MIN_ROWS);
    assert!(
        d.columns
            .iter()
            .all(|c| c.len() == d.len() && c.iter().all(|v| v.is_finite()))
    );
    assert!(d.sample_period.is_finite() && d.sample_period > 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn from_csv_never_panics_on_arbitrary_text(s in "\\PC{0,300}") {
        if let Ok(d) = DataSet::from_csv(&s, &ImportOptions::default()) {
            check_accepted(&d);
        }
    }

    #[test]
    fn from_csv_never_panics_on_csv_like_text(s in "[t0-9,.e\\-+\" \r\nnaifNI\u{feff}]{0,400}") {
        if let Ok(d) = DataSet::from_csv(&s, &ImportOptions::default()) {
            check_accepted(&d);
        }
    }

    #[test]
    fn from_csv_never_panics_on_mutated_valid_files(
        edits in proptest::collection::vec((0usize..10_000, 0u8..3, "[0-9,.e\\-\" \r\nat]"), 1..6),
        rows in 8usize..16,
    ) {
        let mut chars: Vec<char> = valid_file(rows).chars().collect();
        for (pos, kind, c) in edits {
            let c = c.chars().next().unwrap_or(',');
            let at = pos % (chars.len() + 1);
            match kind {
                0 => chars.insert(at, c),
                1 if at < chars.len() => { chars.remove(at); }
                _ if at < chars.len() => chars[at] = c,
                _ => chars.push(c),
            }
        }
        let text: String = chars.into_iter().collect();
        for opts in [ImportOptions::default(), ImportOptions { sample_period: Some(0.01), max_rows: 12, ..ImportOptions::default() }] {
            match DataSet::from_csv(&text, &opts) {
                Ok(d) => check_accepted(&d),
                Err(e) => prop_assert!(!e.reason.is_empty()),
            }
        }
    }

    #[test]
    fn csv_round_trip_random_values(
        values in proptest::collection::vec(proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO, 20..60),
        period in 1e-6f64..10.0,
    ) {
        let half = values.len() / 2;
        let d = DataSet {
            names: vec!["torque".into(), "end_acceleration".into()],
            columns: vec![values[..half].to_vec(), values[half..2 * half].to_vec()],
            sample_period: period,
            source: String::new(),
            name: String::new(),
        };
        let back = DataSet::from_csv(&d.to_csv(), &ImportOptions::default()).unwrap();
        prop_assert_eq!(back.sample_period.to_bits(), period.to_bits());
        for (a, b) in back.columns.iter().zip(&d.columns) {
            prop_assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
    }
}
