//! FD benchmarks: `arm/step/n=20|40|200` (throughput in point updates =
//! segments × steps, so criterion's elements/s is point-updates/s) and
//! `simulate/default` (the default 5 s run: FD, anti-alias filter,
//! surface recording). Setup is outside the timed loop; torques are seeded.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use flexarm::engine::signal::Excitation;
use flexarm::engine::sim::arm::{ArmParams, FdSolver};
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use std::hint::black_box;

const BLOCK: usize = 1000;

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("arm/step");
    for n in [20usize, 40, 200] {
        let arm = ArmParams::sheffield();
        let mut solver = FdSolver::new(&arm, n, 0.25).unwrap();
        let torques = Excitation::default().generate(solver.dt(), BLOCK);
        group.throughput(Throughput::Elements((n * BLOCK) as u64));
        group.bench_function(format!("n={n}"), |b| {
            b.iter(|| {
                solver.step_n(black_box(&torques)).unwrap();
                black_box(solver.outputs())
            })
        });
    }
    group.finish();
}

fn default_simulation(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    let setup = Setup::default();
    group.bench_function("default", |b| {
        b.iter(|| simulate(black_box(&setup)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, step, default_simulation);
criterion_main!(benches);
