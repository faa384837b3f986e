//! The designed excitations through `flexarm simulate`: the torque column
//! of a multisine run holds its lines exactly at the multiples of 1/period
//! the engine chose (and nothing else), a chirp stays within its peak, and
//! a band the run cannot carry is refused on its option.

use crate::common::flexarm;
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::signal::design::{Band, crest_factor};

fn run(args: &[&str]) -> DataSet {
    let mut all = vec!["simulate", "--duration", "2"];
    all.extend_from_slice(args);
    let (ok, out, err) = flexarm(&all);
    assert!(ok, "{err}");
    DataSet::from_csv(&out, &ImportOptions::default()).expect("valid CSV")
}

#[test]
fn a_simulated_multisine_has_its_lines_and_nothing_else() {
    let d = run(&[
        "--excitation",
        "multisine",
        "--freq-low",
        "1",
        "--freq-high",
        "30",
        "--lines",
        "12",
        "--periods",
        "2",
        "--amplitude",
        "0.04",
    ]);
    let u = d.column("torque").unwrap();
    let lines = Band {
        low: 1.0,
        high: 30.0,
        lines: 12,
        periods: 2,
    }
    .lines(d.sample_period, u.len())
    .unwrap();
    let p = lines.period;
    assert_eq!(p, u.len() / 2);
    // One period's DFT, by hand: equal lines at the chosen harmonics.
    let one = &u[..p];
    let mag = |m: usize| {
        let (mut re, mut im) = (0.0f64, 0.0f64);
        for (j, v) in one.iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * ((m * j) % p) as f64 / p as f64;
            re += v * w.cos();
            im -= v * w.sin();
        }
        re.hypot(im)
    };
    let line = mag(lines.harmonics[0]);
    for m in 0..p / 2 {
        if lines.harmonics.contains(&m) {
            assert!((mag(m) - line).abs() < 1e-9 * line, "line {m}");
        } else {
            assert!(mag(m) < 1e-9 * line, "bin {m}");
        }
    }
    let f = lines.frequencies();
    assert!(f[0] >= 1.0 && *f.last().unwrap() <= 30.0, "{f:?}");
    let peak = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((peak - 0.04).abs() < 1e-15);
}

#[test]
fn a_chirp_keeps_its_peak_and_bad_bands_are_refused_on_their_option() {
    for kind in ["chirp", "log-chirp"] {
        let d = run(&["--excitation", kind, "--freq-low", "1", "--freq-high", "50"]);
        let u = d.column("torque").unwrap();
        assert!(u.iter().all(|v| v.abs() <= 0.05 + 1e-15));
        assert!((crest_factor(u) - 2f64.sqrt()).abs() < 0.02, "{kind}");
    }
    let refuse = |args: &[&str], want: &str| {
        let mut all = vec!["simulate", "--duration", "2"];
        all.extend_from_slice(args);
        let (ok, _, err) = flexarm(&all);
        assert!(!ok);
        assert_eq!(err, format!("flexarm: {want}\n"));
    };
    refuse(
        &["--excitation", "chirp", "--freq-high", "150"],
        "--freq-high: high frequency (Hz) must be below the Nyquist frequency 97.7364 Hz of the sample period, got 150",
    );
    refuse(
        &["--excitation", "multisine", "--lines", "200"],
        "--lines: lines must be at most 39: the band 0.5–40 Hz holds 39 multiples of 1.0024 Hz (1 / period), got 200",
    );
    refuse(
        &["--excitation", "multisine", "--lines", "0"],
        "--lines: lines must be a whole number in 1..=1000, got '0'",
    );
}
