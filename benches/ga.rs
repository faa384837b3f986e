//! Criterion benchmarks of the GA ARX fit on the default data (`flexarm
//! simulate` defaults, end acceleration, 978 samples; the first half
//! estimates), built outside the timed loop.
//!
//! - `ga/arx/default_order6`: the page's default run at order 6: 40
//!   individuals × 100 generations, pole coding, free-run fitness, B by
//!   least squares per candidate, LM refinement every 10 generations.
//!   Target ≤ 1 s (issue 12).
//! - `ga/arx/default_order4`: the same at the default order 4.
//! - `ga/arx/classic_osa_order4`: the classic coefficient coding (whitened),
//!   one-step fitness, order 4.
//! - `ga/step/order=6`: one generation of the first problem.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use flexarm::engine::ga::{ArxGa, ArxGaConfig};
use flexarm::engine::ident::arx::{Coding, Fitness};
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;

fn bench(c: &mut Criterion) {
    let d = simulate(&Setup::default())
        .expect("the preset simulates")
        .data;
    let u = d.column("torque").unwrap().to_vec();
    let y = d.column("end_acceleration").unwrap().to_vec();
    let half = u.len() / 2;
    let mut g = c.benchmark_group("ga/arx");
    g.sample_size(10);
    let runs = [
        (
            "default_order6",
            ArxGaConfig {
                order: 6,
                ..ArxGaConfig::default()
            },
        ),
        ("default_order4", ArxGaConfig::default()),
        (
            "classic_osa_order4",
            ArxGaConfig {
                coding: Coding::Coefficients,
                fitness: Fitness::Osa,
                ..ArxGaConfig::default()
            },
        ),
    ];
    for (name, cfg) in runs {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut ga = ArxGa::new(black_box(&u), black_box(&y), 0..half, &cfg).unwrap();
                ga.run();
                black_box(ga.best_sse())
            })
        });
    }
    g.finish();
    let cfg = ArxGaConfig {
        order: 6,
        ..ArxGaConfig::default()
    };
    let mut ga = ArxGa::new(&u, &y, 0..half, &cfg).unwrap();
    c.bench_function("ga/step/order=6", |b| {
        b.iter(|| {
            // Past the budget a step is a no-op, so reset when it is spent.
            if ga.done() {
                ga = ArxGa::new(&u, &y, 0..half, &cfg).unwrap();
            }
            black_box(ga.step())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
