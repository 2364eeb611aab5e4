//! Criterion benchmarks of the human-robot simulation: one 60 s cycle of the six-task
//! workplace with worker and robot (the optimizer's fitness call), the validated worker-alone
//! workplace, a path query around the car, the exhaustive search over the six-task
//! workplace's 5,040 scenarios and GA runs on the six- and twelve-task workplaces.

use cognicell::hrta::examples::example;
use cognicell::hrta::geom::v2;
use cognicell::hrta::nav::NavScratch;
use cognicell::hrta::{SimState, Simulator};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn simulate(c: &mut Criterion) {
    for file in ["golf7-6tasks.toml", "golf7.toml"] {
        let wp = example(file).expect("embedded example loads");
        let alloc = wp
            .default_allocation
            .clone()
            .expect("example has an allocation");
        let sim = Simulator::new(&wp);
        let mut st = SimState::new(&wp);
        c.bench_function(&format!("hrta simulate {file}"), |b| {
            b.iter(|| black_box(sim.run(&alloc, &mut st)))
        });
    }
}

fn plan(c: &mut Criterion) {
    let wp = example("golf7.toml").expect("embedded example loads");
    let sim = Simulator::new(&wp);
    let shifts = [wp.cars[0].origin];
    let mut sc = NavScratch::default();
    let mut path = Vec::new();
    c.bench_function("hrta path around the car", |b| {
        b.iter(|| {
            black_box(
                sim.nav(0)
                    .plan(v2(-2.8, -1.3), v2(2.8, 1.3), &shifts, &mut sc, &mut path),
            )
        })
    });
}

fn search(c: &mut Criterion) {
    use cognicell::hrta::optimize::{Method, ga::GaParams, optimize};
    let wp = example("golf7-6tasks.toml").expect("embedded example loads");
    let mut g = c.benchmark_group("hrta search");
    g.sample_size(10);
    g.bench_function("exhaustive golf7-6tasks (5040 scenarios)", |b| {
        b.iter(|| black_box(optimize(&wp, &wp.weights, Method::Exhaustive, false).unwrap()))
    });
    g.bench_function("GA golf7-6tasks (seed 0)", |b| {
        let p = GaParams {
            seed: 0,
            ..GaParams::default()
        };
        b.iter(|| black_box(optimize(&wp, &wp.weights, Method::Ga(p), false).unwrap()))
    });
    let wp12 = example("golf7-12tasks.toml").expect("embedded example loads");
    g.bench_function("GA golf7-12tasks (4 agents, seed 1)", |b| {
        let p = GaParams {
            seed: 1,
            ..GaParams::default()
        };
        b.iter(|| black_box(optimize(&wp12, &wp12.weights, Method::Ga(p), false).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, simulate, plan, search);
criterion_main!(benches);
