//! Identification of the default FD data (Sheffield arm, composite PRBS,
//! 5 s, T = 21Δt = 5.1158 ms; first half estimates, second half tests):
//! least-squares ARX and the MLP must free-run (MPO) on the held-out half,
//! the default MLP better than least squares.
//!
//! The arm is linear and the data noise-free, so an ARX of enough order must
//! reproduce it: two poles per resonance in band (11.85, 32.24, 58.49 Hz),
//! two for the rigid body, and some for the anti-alias filter (6th order at
//! 68.4 Hz), which is part of the sampled torque-to-output relation because
//! the torque is a zero-order hold at T and only the outputs are filtered
//! (`engine::sim::simulate`). Measured test-half MPO fits (release, this data):
//!
//! | output           | LS 8/8 | LS 10/10 | LS 12/12 | LS 16/16 |
//! |------------------|--------|----------|----------|----------|
//! | end acceleration | 77.1 % | 99.61 %  | 98.92 %  | 99.98 %  |
//! | end deflection   | 89.5 % | 99.74 %  | 99.99 %  | 100.0 %  |
//! | hub velocity     | 59.0 % | 83.4 %   | 99.66 %  | 100.0 %  |
//! | hub angle        | < 0    | < 0      | < 0      | 99.17 %  |
//!
//! With the old pipeline (FD-rate torque, the same filter on torque and
//! outputs) every LS fit of order 8 or more diverged, through real poles at
//! z ≈ −1.4 … −25: the inverse of the filter's sampling zeros.

use crate::common::max_pole;
use flexarm::engine::data::DataSet;
use flexarm::engine::ident::arx::{ArxModel, fit_least_squares};
use flexarm::engine::ident::narx::Activation;
use flexarm::engine::ident::train::{MlpConfig, MlpFit, MlpTrainer, Training};
use flexarm::engine::ident::{RbfConfig, fit_rbf};
use flexarm::engine::model::Lags;
use flexarm::engine::signal::resample;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use flexarm::engine::validation::{Evaluation, evaluate};

fn lags(n: usize) -> Lags {
    Lags::new(n, n, 1)
}

fn default_data() -> DataSet {
    simulate(&Setup::default())
        .expect("the preset simulates")
        .data
}

/// LS ARX of `lags` on the first half of `(u, y)`, evaluated on the whole.
fn ls(u: &[f64], y: &[f64], lags: Lags) -> (ArxModel, Evaluation) {
    let split = u.len() / 2;
    let m = fit_least_squares(u, y, lags, 0..split).expect("LS fits");
    let ev = evaluate(&m, u, y, split, 20);
    (m, ev)
}

fn fit(ev: &Evaluation) -> f64 {
    100.0 * (1.0 - ev.test.mpo.rrse)
}

#[test]
fn ls_arx_free_runs_the_default_data() {
    let d = default_data();
    let u = d.column("torque").unwrap();
    // (output, order, least test MPO fit %, measured).
    for (name, order, least) in [
        ("end_acceleration", 10, 99.0), // 99.61
        ("end_deflection", 10, 99.0),   // 99.74
        ("hub_velocity", 12, 99.0),     // 99.66
        ("end_acceleration", 16, 99.9), // 99.98
    ] {
        let (m, ev) = ls(u, d.column(name).unwrap(), lags(order));
        let pole = max_pole(&m.a);
        eprintln!(
            "{name} {order}/{order}: test MPO {:.3} %, max |pole| {pole:.6}",
            fit(&ev)
        );
        assert!(!ev.mpo_diverged, "{name} {order}/{order} diverged");
        assert!(fit(&ev) >= least, "{name} {order}/{order}: {} %", fit(&ev));
        // Undamped modes and the integrator sit on the unit circle; the
        // estimates may lie a hair outside, never far (old data: 1.4 … 25).
        assert!(pole < 1.002, "{name} {order}/{order}: |pole| {pole}");
    }
}

#[test]
fn the_same_filter_on_torque_and_outputs_makes_free_runs_diverge() {
    // The old pipeline: FD-rate torque (PRBS clock 10 ms, not held at T),
    // torque and outputs through the same causal anti-alias filter, every
    // k-th sample kept. One-step fits look excellent; free runs diverge.
    let mut setup = Setup::default();
    setup.sim.sample_period = 0.0;
    let fd = simulate(&setup).unwrap();
    let cols: Vec<Vec<f64>> = ["torque", "end_acceleration"]
        .iter()
        .map(|c| fd.data.column(c).unwrap().to_vec())
        .collect();
    let r = resample(&cols, fd.fd_dt, 21);
    let (m, ev) = ls(&r[0], &r[1], lags(10));
    assert!(
        ev.test.osa.rrse < 0.01,
        "OSA fit {} %",
        100.0 * (1.0 - ev.test.osa.rrse)
    );
    assert!(ev.mpo_diverged);
    assert!(max_pole(&m.a) > 1.05);
    // The held torque of `simulate` on the same arm: no divergence.
    let d = default_data();
    let (_, ev) = ls(
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
        lags(10),
    );
    assert!(!ev.mpo_diverged && fit(&ev) > 99.0);
}

/// Float rounding of a test-half MPO fit, in percentage points: the MLP's
/// kept least-squares network and `ls` free-run the same linear map through
/// different arithmetic (z-scored, through a tanh neuron pair), measured
/// 2.4e-12 … 7.5e-12 apart on these data.
const FIT_ROUNDING: f64 = 1e-10;

/// Default MLP identification (`MlpFit`, `MlpConfig::default()`) of `y`.
fn default_mlp(u: &[f64], y: &[f64], cfg: &MlpConfig) -> (Evaluation, String) {
    let split = u.len() / 2;
    let mut f = MlpFit::new(u, y, cfg, 0..split).expect("training starts");
    f.run();
    let m = f.model().expect("finished");
    (evaluate(m, u, y, split, 20), f.winner().unwrap().describe())
}

/// Issue #13: on this noise-free linear data the default MLP (least-squares
/// start fine-tuned on the free-run error, random starts, the winner chosen
/// on the validation rows' free run, least squares as the floor) free-runs
/// the test half better than `ls` with the same lags, for every seed.
/// Measured test MPO RRSE, MLP / LS (5 seeds alike: the winner is the
/// least-squares start's linear fine-tuning, which has no random part):
///
/// | output, lags          | LS RRSE  | MLP RRSE | MLP / LS |
/// |-----------------------|----------|----------|----------|
/// | end acceleration, 10  | 0.00388  | 0.00163  | 0.420    |
/// | end deflection, 10    | 0.00258  | 0.00025  | 0.096    |
/// | hub velocity, 12      | 0.00338  | 0.00039  | 0.114    |
///
/// End acceleration: a linear-path start wins the validation free run and
/// is kept as the output-error ARX of the whole estimation part (0.614
/// as trained on the training rows; 0.760 while the free-run phase still
/// stopped on patience; LS-start LM in coefficient space reaches 0.67).
///
/// Hub velocity: the output-error ARX's linear path wins since the
/// validation free run starts afresh at the first validation row (issue
/// 29). Before, with the run from the first estimation row, the winner's
/// pole check refused a fine-tuning that had moved the integrator's pole to
/// 1.00997, and least squares was kept.
#[test]
fn default_mlp_free_runs_better_than_least_squares() {
    // (output, lags, largest MLP/LS test RRSE ratio allowed).
    let d = default_data();
    let u = d.column("torque").unwrap();
    for (name, n, most) in [
        ("end_acceleration", 10, 0.6),
        ("end_deflection", 10, 0.15),
        ("hub_velocity", 12, 0.15),
    ] {
        let y = d.column(name).unwrap();
        let (_, reference) = ls(u, y, lags(n));
        let seeds: &[u64] = if name == "end_acceleration" {
            &[1, 2, 3, 4, 5]
        } else {
            &[1]
        };
        for &seed in seeds {
            let cfg = MlpConfig {
                lags: lags(n),
                seed,
                ..MlpConfig::default()
            };
            let (ev, won) = default_mlp(u, y, &cfg);
            let ratio = ev.test.mpo.rrse / reference.test.mpo.rrse;
            eprintln!(
                "{name} {n}/{n} seed {seed}: LS {:.5}, MLP {:.5}, ratio {ratio:.3}; {won}",
                reference.test.mpo.rrse, ev.test.mpo.rrse
            );
            assert!(!ev.mpo_diverged);
            assert!(ratio <= most, "{name} seed {seed}: ratio {ratio}");
        }
    }
}

/// The LS floor for other shapes, and a linear hidden layer trained by LM
/// one-step on every estimation row reaches the least-squares optimum.
#[test]
fn mlp_shapes_are_never_worse_than_least_squares() {
    let d = default_data();
    let (u, y) = (
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
    );
    let split = u.len() / 2;
    let l = lags(10);
    let (_, reference) = ls(u, y, l);
    let mut t = MlpTrainer::new(
        u,
        y,
        &MlpConfig {
            lags: l,
            hidden: vec![1],
            activations: vec![Activation::Linear],
            val_fraction: 0.0,
            min_grad: 0.0,
            ..MlpConfig::default()
        },
        0..split,
    )
    .expect("training starts");
    t.run();
    let linear = evaluate(&t.model(), u, y, split, 20);
    eprintln!(
        "LS {:.4} %, linear MLP {:.4} %",
        fit(&reference),
        fit(&linear)
    );
    assert!(fit(&linear) >= fit(&reference) - 0.01);
    for hidden in [vec![3], vec![8], vec![5, 5]] {
        let cfg = MlpConfig {
            lags: l,
            activations: vec![Activation::Tanh; hidden.len()],
            hidden,
            ..MlpConfig::default()
        };
        let (ev, won) = default_mlp(u, y, &cfg);
        eprintln!(
            "tanh {:?}: MLP {:.4} % against LS {:.4} %; {won}",
            cfg.hidden,
            fit(&ev),
            fit(&reference)
        );
        assert!(!ev.mpo_diverged);
        assert!(
            fit(&ev) >= fit(&reference) - FIT_ROUNDING,
            "{:?}",
            cfg.hidden
        );
    }
    // One-step training alone (the former default) keeps least squares here.
    let cfg = MlpConfig {
        lags: l,
        training: Training::OneStep,
        ..MlpConfig::default()
    };
    let (ev, won) = default_mlp(u, y, &cfg);
    eprintln!("one-step training: {:.4} %; {won}", fit(&ev));
    assert!(fit(&ev) >= fit(&reference) - FIT_ROUNDING);
}

/// Issue #13: the default RBF network (OLS centres with the linear ARX
/// terms) is never worse than least squares of the same lags: where no
/// Gaussian layer beats the linear terms alone on the validation free run,
/// the linear terms are the model and its source says so. Its linear
/// terms carry a constant that `ls` has not, hence a relative allowance of
/// 1e-3 (measured: 0.99995, 0.9994 and 0.90 × LS, all three floors).
#[test]
fn default_rbf_is_never_worse_than_least_squares() {
    each_output(|name, n, u, y, split, _, reference| {
        let cfg = RbfConfig {
            lags: lags(n),
            ..RbfConfig::default()
        };
        let m = fit_rbf(u, y, &cfg, 0..split).expect("RBF fits");
        let ev = evaluate(&m, u, y, split, 20);
        let ratio = ev.test.mpo.rrse / reference.test.mpo.rrse;
        eprintln!("{name} {n}/{n}: RBF / LS {ratio:.4}; {}", m.source);
        assert!(!ev.mpo_diverged);
        assert!(ratio <= 1.001, "{name}: RBF / LS = {ratio}");
        if m.weights.is_empty() {
            assert!(m.source.contains("least squares kept"), "{}", m.source);
        }
    });
}

/// Runs `f` on each simulated output of the default data with its
/// recommended lags: name, lag count, torque, output, split, lags and the
/// LS ARX evaluation of those lags.
fn each_output(mut f: impl FnMut(&str, usize, &[f64], &[f64], usize, Lags, &Evaluation)) {
    let d = default_data();
    let u = d.column("torque").unwrap();
    let split = u.len() / 2;
    for (name, n) in [
        ("end_acceleration", 10),
        ("hub_velocity", 12),
        ("end_deflection", 10),
    ] {
        let y = d.column(name).unwrap();
        let l = lags(n);
        let (_, reference) = ls(u, y, l);
        f(name, n, u, y, split, l, &reference);
    }
}

/// Issue #13 on the measured DaISy robot arm (1024 samples, first half
/// estimates, lags 8; the data are not in the repository, see README):
/// the default MLP at most 0.85× and the default RBF at most 1× the LS
/// test free-run RRSE. Measured: MLP 0.775, 0.836, 0.739 (seeds 1–3),
/// RBF 0.726.
#[test]
#[ignore = "needs the DaISy robot arm data (FLEXARM_DAISY)"]
fn measured_arm_networks_beat_least_squares() {
    let (u, y) = crate::ga_models::daisy();
    let split = u.len() / 2;
    let (_, reference) = ls(&u, &y, lags(8));
    for seed in [1, 2, 3] {
        let cfg = MlpConfig {
            lags: lags(8),
            seed,
            ..MlpConfig::default()
        };
        let (ev, won) = default_mlp(&u, &y, &cfg);
        let ratio = ev.test.mpo.rrse / reference.test.mpo.rrse;
        eprintln!("DaISy MLP seed {seed}: MLP / LS {ratio:.3}; {won}");
        assert!(ratio <= 0.85, "seed {seed}: {ratio}");
    }
    let cfg = RbfConfig {
        lags: lags(8),
        ..RbfConfig::default()
    };
    let m = fit_rbf(&u, &y, &cfg, 0..split).expect("RBF fits");
    let ratio = evaluate(&m, &u, &y, split, 20).test.mpo.rrse / reference.test.mpo.rrse;
    eprintln!("DaISy RBF: RBF / LS {ratio:.3}; {}", m.source);
    assert!(ratio <= 1.0, "{ratio}");
}
