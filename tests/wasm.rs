//! The engine's tests compiled to wasm and run in headless Chromium
//! (wasm-bindgen-test), plus the same checks natively. The fingerprints are
//! hashes of the bits of seeded results: equal on both targets means the
//! page computes exactly what the CLI computes (no SmallRng, no
//! platform-dependent maths in the seeded paths).

use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ga::{ArxGa, ArxGaConfig, GaConfig};
use flexarm::engine::ident::{MlpConfig, MlpTrainer};
use flexarm::engine::signal::spectrum::{SpectrumAnalyzer, WelchConfig};
use flexarm::engine::signal::{Excitation, ExcitationKind};
use flexarm::engine::sim::arm::{ArmParams, FdSolver, natural_frequencies};
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::{wasm_bindgen_test as test, wasm_bindgen_test_configure};
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test_configure!(run_in_browser);

/// FNV-1a over the bits of a sequence of floats.
fn fingerprint(values: impl IntoIterator<Item = f64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// Golden fingerprints, one `name value` per line, computed natively.
const GOLDEN: &str = include_str!("data/fingerprints.txt");

fn golden(name: &str) -> u64 {
    GOLDEN
        .lines()
        .find_map(|l| l.strip_prefix(name)?.trim().parse().ok())
        .unwrap_or_else(|| panic!("no golden fingerprint '{name}' in tests/data/fingerprints.txt"))
}

fn fingerprints() -> Vec<(&'static str, u64)> {
    let mut out = Vec::new();
    for (name, kind) in [
        ("prbs", ExcitationKind::Prbs),
        ("random", ExcitationKind::Random),
        ("bang-bang", ExcitationKind::BangBang),
    ] {
        let e = Excitation {
            kind,
            seed: 7,
            ..Excitation::default()
        };
        out.push((name, fingerprint(e.generate(2.4e-4, 20_000))));
    }
    // The bare FD step at an odd and an even number of interior rows: the
    // wasm build's explicit SIMD loop handles the last row on its own.
    for (name, n) in [("fd-n23", 23), ("fd-n24", 24)] {
        let mut solver = FdSolver::new(&ArmParams::sheffield(), n, 0.25).expect("stable");
        let torques = Excitation::default().generate(solver.dt(), 5_000);
        let mut profile = vec![0.0; n + 1];
        let mut values = Vec::new();
        for chunk in torques.chunks(500) {
            solver.step_n(chunk).expect("no divergence");
            solver.profile(&mut profile);
            values.extend_from_slice(&profile);
            values.push(solver.outputs().end_acceleration);
        }
        out.push((name, fingerprint(values)));
    }
    let sim = simulate(&Setup::default()).expect("the preset simulates");
    out.push((
        "simulation",
        fingerprint(sim.data.columns.iter().flatten().copied()),
    ));

    let u = sim.data.column("torque").unwrap();
    let y = sim.data.column("end_acceleration").unwrap();
    let half = u.len() / 2;
    let cfg = ArxGaConfig {
        ga: GaConfig {
            generations: 10,
            ..GaConfig::default()
        },
        ..ArxGaConfig::default()
    };
    let mut ga = ArxGa::new(u, y, 0..half, &cfg).expect("GA starts");
    while !ga.done() {
        ga.step();
    }
    let model = ga.model();
    out.push(("ga", fingerprint(model.a.iter().chain(&model.b).copied())));

    let cfg = MlpConfig {
        epochs: 5,
        ..MlpConfig::default()
    };
    let mut trainer = MlpTrainer::new(u, y, &cfg, 0..half).expect("training starts");
    trainer.run();
    out.push(("mlp", fingerprint(trainer.params().iter().copied())));
    out
}

/// With `FLEXARM_PRINT_FINGERPRINTS` set the fingerprints are printed first
/// (how to regenerate the golden file: docs/architecture.md); the test
/// checks them all the same, so it cannot pass by printing.
#[test]
fn seeded_results_are_bit_identical_to_the_golden_native_ones() {
    let computed = fingerprints();
    if std::env::var("FLEXARM_PRINT_FINGERPRINTS").is_ok() {
        for (name, value) in &computed {
            println!("{name} {value}");
        }
    }
    // The golden file holds exactly these names: none missing, none stale.
    let mut golden_names: Vec<&str> = GOLDEN
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let mut names: Vec<&str> = computed.iter().map(|(n, _)| *n).collect();
    golden_names.sort_unstable();
    names.sort_unstable();
    assert_eq!(names, golden_names, "names in tests/data/fingerprints.txt");
    for (name, value) in computed {
        assert_eq!(value, golden(name), "fingerprint of '{name}'");
    }
}

#[test]
fn analytic_modes_of_the_sheffield_arm() {
    let f = natural_frequencies(&ArmParams::sheffield(), 3);
    for (got, want) in f.iter().zip([11.85, 32.24, 58.49]) {
        assert!((got - want).abs() < 0.006, "{got} vs {want}");
    }
}

#[test]
fn fd_spectrum_peaks_at_the_first_analytic_mode() {
    let mut setup = Setup::default();
    setup.sim.duration = 10.0;
    let sim = simulate(&setup).expect("simulates");
    let w = sim.data.column("end_deflection").unwrap();
    let mut analyzer = SpectrumAnalyzer::new();
    let s = analyzer.welch(
        w,
        sim.data.sample_period,
        &WelchConfig {
            segment_len: 1024,
            overlap: 0.5,
        },
    );
    let peaks = s.peaks(4, 3.0);
    let mode1 = sim.modes_hz[0];
    assert!(
        peaks.iter().any(|p| (p.freq - mode1).abs() < 0.05 * mode1),
        "peaks {peaks:?} miss mode 1 at {mode1} Hz"
    );
}

#[test]
fn csv_round_trip_is_exact() {
    let sim = simulate(&Setup::default()).expect("simulates");
    let back = DataSet::from_csv(&sim.data.to_csv(), &ImportOptions::default()).expect("parses");
    assert_eq!(back.names, sim.data.names);
    assert_eq!(back.len(), sim.data.len());
    assert!(back.len() > 100);
    assert_eq!(
        back.sample_period.to_bits(),
        sim.data.sample_period.to_bits()
    );
    for (a, b) in sim.data.columns.iter().zip(&back.columns) {
        assert_eq!(a.len(), b.len());
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}
