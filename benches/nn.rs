//! Criterion benchmarks of the neural identification.
//!
//! - `nn/mlp/lm/h=5,ny=nu=4,n=3000,epochs=100`: the brief's reference job —
//!   Levenberg–Marquardt, 5 tanh hidden neurons (51 weights), 3000 samples
//!   (all estimation, 15 % of them validation rows), exactly 100 epochs
//!   (early stopping off, so every run does the same work). Target < 1 s.
//! - `nn/mlp/lm/epoch`: one such epoch (JᵀJ over 2547 rows + solves).
//! - `nn/mlp/rprop/...` and `nn/mlp/adam/...`: 100 epochs of the others.
//! - `nn/rbf/{kmeans,ols}/centres=30,n=3000`: one RBF fit.
//! - `nn/mlp/mpo/n=3000`: a 3000-sample free run of a trained model.
//! - `nn/fit/{mlp,rbf}/default,...`: the defaults a user gets (`MlpFit`:
//!   every start, one-step then free-run training, the winner; `fit_rbf`
//!   with OLS centres, linear terms and the width search) on the default
//!   simulated data (978 samples, first half estimates), end acceleration,
//!   ny = nu = 10, the page's default. Target (issue 13) ≤ 1 s. The page
//!   runs the same code in its job worker at 1.7–2.1× native on the
//!   generated 15 s data set (README, NN section).
//!
//! Data: a seeded uniform input in [-1, 1] through the nonlinear NARX system
//! y(t) = 0.5 y(t-1) + u(t-1) - 0.3 u(t-1)² + small noise; built outside the
//! timed loops.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use flexarm::engine::ident::{
    CentreSelection, MlpConfig, MlpFit, MlpTrainer, RbfConfig, TrainerKind, fit_rbf,
};
use flexarm::engine::model::Lags;
use flexarm::engine::model::predict::model_predicted;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn data(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(1);
    let u: Vec<f64> = (0..n).map(|_| r.random_range(-1.0..1.0)).collect();
    let mut y = vec![0.0; n];
    for t in 1..n {
        y[t] = 0.5 * y[t - 1] + u[t - 1] - 0.3 * u[t - 1] * u[t - 1]
            + 0.01 * r.random_range(-1.0..1.0);
    }
    (u, y)
}

const LAGS: Lags = Lags::new(4, 4, 1);

fn cfg(trainer: TrainerKind) -> MlpConfig {
    MlpConfig {
        lags: LAGS,
        hidden: vec![5],
        trainer,
        epochs: 100,
        max_fail: 0,
        // Never stop on the gradient: the same 100 epochs every run.
        min_grad: 0.0,
        ..MlpConfig::default()
    }
}

fn bench(c: &mut Criterion) {
    let n = 3000;
    let (u, y) = data(n);
    let mut g = c.benchmark_group("nn/mlp");
    g.sample_size(10);
    for (name, trainer) in [
        ("lm", TrainerKind::LevenbergMarquardt),
        ("rprop", TrainerKind::Rprop),
        ("adam", TrainerKind::Adam),
    ] {
        let cfg = cfg(trainer);
        g.bench_function(format!("{name}/h=5,ny=nu=4,n=3000,epochs=100"), |b| {
            b.iter_batched(
                || MlpTrainer::new(&u, &y, &cfg, 0..n).unwrap(),
                |mut tr| {
                    let reps = tr.run();
                    black_box(reps.len())
                },
                BatchSize::LargeInput,
            )
        });
    }
    let lm = cfg(TrainerKind::LevenbergMarquardt);
    g.bench_function("lm/epoch", |b| {
        b.iter_batched(
            || MlpTrainer::new(&u, &y, &lm, 0..n).unwrap(),
            |mut tr| black_box(tr.step()),
            BatchSize::LargeInput,
        )
    });
    let mut tr = MlpTrainer::new(&u, &y, &lm, 0..n).unwrap();
    let reps = tr.run();
    assert_eq!(reps.len(), 100, "the reference job must run 100 epochs");
    let model = tr.model();
    g.bench_function("mpo/n=3000", |b| {
        b.iter(|| black_box(model_predicted(&model, black_box(&u), &y, 0)))
    });
    g.finish();

    let mut g = c.benchmark_group("nn/rbf");
    g.sample_size(10);
    for selection in [CentreSelection::KMeans, CentreSelection::Ols] {
        let cfg = RbfConfig {
            lags: LAGS,
            centres: 30,
            selection,
            ..RbfConfig::default()
        };
        g.bench_function(format!("{selection}/centres=30,n=3000"), |b| {
            b.iter(|| black_box(fit_rbf(black_box(&u), &y, &cfg, 0..n).unwrap()))
        });
    }
    g.finish();

    let d = simulate(&Setup::default())
        .expect("the preset simulates")
        .data;
    let (u, y) = (
        d.column("torque").unwrap(),
        d.column("end_acceleration").unwrap(),
    );
    let split = u.len() / 2;
    let lags = Lags::new(10, 10, 1);
    let mut g = c.benchmark_group("nn/fit");
    g.sample_size(10);
    let mlp = MlpConfig {
        lags,
        ..MlpConfig::default()
    };
    g.bench_function("mlp/default,end_acceleration,ny=nu=10,n=978", |b| {
        b.iter(|| {
            let mut f = MlpFit::new(u, y, &mlp, 0..split).unwrap();
            black_box(f.run().len())
        })
    });
    let rbf = RbfConfig {
        lags,
        ..RbfConfig::default()
    };
    g.bench_function("rbf/default,end_acceleration,ny=nu=10,n=978", |b| {
        b.iter(|| black_box(fit_rbf(u, y, &rbf, 0..split).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
