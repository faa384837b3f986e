//! Criterion benchmarks of the GA ARX fit.
//!
//! - `ga/arx/default`: the default run (40 individuals, 100 generations,
//!   GGAP 0.9, PRECI 20, order 4, one-step-ahead fitness) on 3000 samples
//!   (estimation on all of them): 40 + 100·36 = 3640 evaluations. Target < 1 s.
//! - `ga/arx/default_mpo`: the same with the free-run fitness.
//! - `ga/step/order=4`: one generation of the same problem.
//!
//! Data: a seeded ±1 random input through a lightly damped 4th-order system
//! with small equation noise; built outside the timed loop.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use flexarm::engine::ga::{ArxGa, ArxGaConfig, Fitness};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn data(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(1);
    let u: Vec<f64> = (0..n)
        .map(|_| if r.random::<bool>() { 1.0 } else { -1.0 })
        .collect();
    // Two resonant pole pairs (|p| = 0.95 and 0.9).
    let a = [2.2165, -2.6545, 1.7196, -0.7310];
    let mut y = vec![0.0; n];
    for t in 4..n {
        let mut v = 0.1 * u[t - 1] + 0.05 * u[t - 2];
        for (j, aj) in a.iter().enumerate() {
            v += aj * y[t - 1 - j];
        }
        y[t] = v + 0.001 * (r.random::<f64>() - 0.5);
    }
    (u, y)
}

fn bench(c: &mut Criterion) {
    let (u, y) = data(3000);
    let mut g = c.benchmark_group("ga/arx");
    g.sample_size(10);
    for (name, fitness) in [("default", Fitness::Osa), ("default_mpo", Fitness::Mpo)] {
        let cfg = ArxGaConfig {
            fitness,
            ..ArxGaConfig::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut ga = ArxGa::new(black_box(&u), black_box(&y), 0..3000, &cfg).unwrap();
                ga.run();
                black_box(ga.best_sse())
            })
        });
    }
    g.finish();
    let cfg = ArxGaConfig::default();
    let mut ga = ArxGa::new(&u, &y, 0..3000, &cfg).unwrap();
    c.bench_function("ga/step/order=4", |b| {
        b.iter(|| {
            // Past the budget a step is a no-op, so reset when it is spent.
            if ga.done() {
                ga = ArxGa::new(&u, &y, 0..3000, &cfg).unwrap();
            }
            black_box(ga.step())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
