//! Kernel benchmarks: the counting agent (decision-cycle overhead) and, where ../shared is
//! present, Towers of Hanoi, 100,000 decisions of wait.soar, Arithmetic (`srand 3`) and Miss
//! Manners 32 (the workloads of `kernel::bench::run`).

use cognicell::kernel::bench::{load_agent, run_agent, run_counting, shared_dir};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn counting(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel");
    g.sample_size(10);
    g.bench_function("counting agent 100k decisions", |b| {
        b.iter(|| black_box(run_counting(100_000)))
    });
    match shared_dir() {
        Some(shared) => {
            let agents = shared.join("soar-agents");
            let hanoi = agents.join("soar-unit/FunctionalTests_testTowersOfHanoi.soar");
            g.bench_function("towers of hanoi", |b| {
                b.iter(|| black_box(run_agent(load_agent(&hanoi, &[]).unwrap(), 3000)))
            });
            let wait = agents.join("soar-perf/wait.soar");
            g.bench_function("wait 100k decisions", |b| {
                b.iter(|| black_box(run_agent(load_agent(&wait, &[]).unwrap(), 100_000)))
            });
            let arith = agents.join("soar-perf/arithmetic.soar");
            g.bench_function("arithmetic srand 3", |b| {
                b.iter(|| black_box(run_agent(load_agent(&arith, &["srand 3"]).unwrap(), 60_000)))
            });
            let manners = shared.join("bench/manners/manners32-idiomatic.soar");
            let pre = [
                "srand 3",
                "decide indifferent-selection --epsilon-greedy",
                "decide indifferent-selection --epsilon 0",
            ];
            g.bench_function("manners 32", |b| {
                b.iter(|| black_box(run_agent(load_agent(&manners, &pre).unwrap(), 100_000)))
            });
        }
        None => eprintln!("skipped Soar agents: ../shared/soar-agents is absent"),
    }
    g.finish();
}

criterion_group!(benches, counting);
criterion_main!(benches);
