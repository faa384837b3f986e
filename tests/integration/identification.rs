//! Identification of the default FD data (Sheffield arm, composite PRBS,
//! 5 s, T = 21Δt = 5.1158 ms; first half estimates, second half tests):
//! least-squares ARX and the MLP must free-run (MPO) on the held-out half.
//!
//! The arm is linear and the data noise-free, so an ARX of enough order must
//! reproduce it: two poles per resonance in band (11.85, 32.24, 58.49 Hz),
//! two for the rigid body, and some for the anti-alias filter (6th order at
//! 68.4 Hz), which is part of the sampled torque-to-output relation because
//! the torque is a zero-order hold at T and only the outputs are filtered
//! (`engine::simulate`). Measured test-half MPO fits (release, this data):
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

use flexarm::engine::data::DataSet;
use flexarm::engine::ident::arx::{ArxModel, fit_least_squares};
use flexarm::engine::ident::narx::Activation;
use flexarm::engine::ident::train::{InitKind, MlpConfig, MlpTrainer, Selection};
use flexarm::engine::model::Lags;
use flexarm::engine::params::Setup;
use flexarm::engine::signal::resample;
use flexarm::engine::simulate::simulate;
use flexarm::engine::validation::{Evaluation, evaluate};

fn lags(n: usize) -> Lags {
    Lags {
        ny: n,
        nu: n,
        delay: 1,
    }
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

/// Largest pole modulus of `z^n - a_1 z^{n-1} - … - a_n` (companion matrix).
fn max_pole(a: &[f64]) -> f64 {
    let n = a.len();
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (j, &v) in a.iter().enumerate() {
        m[(0, j)] = v;
    }
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    m.complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max)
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
/// least-squares start and `ls` free-run the same linear map through
/// different arithmetic (z-scored, through a tanh neuron pair), measured
/// 2.4e-12 … 7.5e-12 apart on these data (end acceleration, hub velocity,
/// end deflection; tanh nets of 3 to 8 neurons, one or two layers).
const FIT_ROUNDING: f64 = 1e-10;

/// The target of issue #6: on this noise-free data with lags adequate to the
/// modes in band, the default MLP (tanh hidden layer, LM, least-squares
/// start, one-step validation selection) free-runs the test half at least
/// as well as `ls` with the same lags. Measured (end acceleration, 10/10):
///
/// | MLP                      | least-squares start | random start |
/// |--------------------------|---------------------|--------------|
/// | tanh [3]                 | = LS                | 95.40 %      |
/// | tanh [5] (the default)   | = LS                | 63.98 %      |
/// | tanh [8]                 | = LS                | 85.62 %      |
/// | tanh [5, 5]              | = LS                | 91.44 %      |
///
/// "= LS": 99.6115 %, within 3e-12 points of LS. Every epoch of training
/// raises the validation rows' SSE, so the trainer keeps its start (epoch
/// 0), which is the least-squares ARX carried by a tanh neuron pair: the
/// arm is linear, and a nonlinear net can at best match the linear model.
#[test]
fn mlp_free_runs_the_default_end_acceleration() {
    let d = default_data();
    let (u, y) = (
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
    );
    let split = u.len() / 2;
    let l = lags(10);
    let (_, reference) = ls(u, y, l);
    let train = |cfg: &MlpConfig| {
        let mut t = MlpTrainer::new(u, y, cfg, 0..split).expect("training starts");
        t.run();
        (evaluate(&t.model(), u, y, split, 20), t.best_epoch())
    };

    // A linear hidden layer on every estimation row, trained by LM to the
    // least-squares optimum (plus an output bias): the MLP reaches LS.
    let (linear, _) = train(&MlpConfig {
        lags: l,
        hidden: vec![1],
        activations: vec![Activation::Linear],
        val_fraction: 0.0,
        min_grad: 0.0,
        ..MlpConfig::default()
    });
    eprintln!(
        "LS {:.4} %, linear MLP {:.4} %",
        fit(&reference),
        fit(&linear)
    );
    assert!(fit(&linear) >= fit(&reference) - 0.01);

    // The default, nonlinear MLP and other tanh shapes: at least LS.
    for hidden in [vec![5], vec![3], vec![8], vec![5, 5]] {
        let cfg = MlpConfig {
            lags: l,
            activations: vec![Activation::Tanh; hidden.len()],
            hidden,
            ..MlpConfig::default()
        };
        let (ev, kept) = train(&cfg);
        eprintln!(
            "tanh {:?} MLP {:.4} % (MLP - LS {:+.2e} points, kept epoch {kept})",
            cfg.hidden,
            fit(&ev),
            fit(&ev) - fit(&reference)
        );
        assert!(!ev.mpo_diverged);
        assert!(
            fit(&ev) >= fit(&reference) - FIT_ROUNDING,
            "tanh {:?}: {} % < LS {} %",
            cfg.hidden,
            fit(&ev),
            fit(&reference)
        );
    }
    assert_eq!(MlpConfig::default().hidden, vec![5]);
    assert_eq!(MlpConfig::default().activations, vec![Activation::Tanh]);

    // Random weights (the former default) stay well below LS: 95.40 % for 3
    // neurons. A tanh network only approximates the linear map, and the free
    // run of the undamped arm amplifies the approximation error.
    let (random, _) = train(&MlpConfig {
        lags: l,
        hidden: vec![3],
        init: InitKind::Random,
        ..MlpConfig::default()
    });
    eprintln!("tanh [3] MLP, random start {:.3} %", fit(&random));
    assert!(!random.mpo_diverged);
    assert!(fit(&random) >= 90.0, "{} %", fit(&random));
}

/// Prints the table of the module docs (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn mlp_fit_table() {
    each_output(|name, n, u, y, split, l, reference| {
        eprintln!("{name} {n}/{n}: LS {:.4} %", fit(reference));
        for (hidden, act) in [
            (vec![3], Activation::Tanh),
            (vec![5], Activation::Tanh),
            (vec![8], Activation::Tanh),
            (vec![5, 5], Activation::Tanh),
            (vec![5], Activation::Logistic),
        ] {
            for init in [InitKind::LeastSquares, InitKind::Random] {
                for selection in [Selection::FreeRun, Selection::OneStep] {
                    let cfg = MlpConfig {
                        lags: l,
                        activations: vec![act; hidden.len()],
                        hidden: hidden.clone(),
                        init,
                        selection,
                        ..MlpConfig::default()
                    };
                    let mut t = MlpTrainer::new(u, y, &cfg, 0..split).expect("training starts");
                    let reps = t.run();
                    let ev = evaluate(&t.model(), u, y, split, 20);
                    eprintln!(
                        "  {hidden:?} {act} init {init} sel {selection}: {:.4} % (MLP - LS {:+.3e} %, epochs {}, kept {}, {:?})",
                        fit(&ev),
                        fit(&ev) - fit(reference),
                        reps.len(),
                        t.best_epoch(),
                        reps.last().unwrap().stop
                    );
                }
            }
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

#[test]
#[ignore]
fn mlp_seed_sweep() {
    each_output(|name, _, u, y, split, l, reference| {
        for selection in [Selection::FreeRun, Selection::OneStep] {
            let mut worst = f64::INFINITY;
            let mut moved = 0;
            for seed in 1..=8 {
                for hidden in [vec![3], vec![5], vec![8], vec![5, 5]] {
                    let cfg = MlpConfig {
                        lags: l,
                        activations: vec![Activation::Tanh; hidden.len()],
                        hidden,
                        init: InitKind::LeastSquares,
                        selection,
                        seed,
                        ..MlpConfig::default()
                    };
                    let mut t = MlpTrainer::new(u, y, &cfg, 0..split).unwrap();
                    t.run();
                    let ev = evaluate(&t.model(), u, y, split, 20);
                    worst = worst.min(fit(&ev) - fit(reference));
                    if t.best_epoch() > 0 {
                        moved += 1;
                        eprintln!(
                            "  {name} {selection} seed {seed} {:?}: kept {} diff {:+.3e}",
                            cfg.hidden,
                            t.best_epoch(),
                            fit(&ev) - fit(reference)
                        );
                    }
                }
            }
            eprintln!(
                "{name} {selection}: worst MLP - LS {worst:+.3e} %, {moved}/32 kept a trained epoch"
            );
        }
    });
}
