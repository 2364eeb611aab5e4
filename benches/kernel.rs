//! Kernel benchmarks: the counting agent (decision-cycle overhead) and, where
//! ../shared/soar-agents is present, Towers of Hanoi and 100,000 decisions of wait.soar
//! (the workloads of `kernel::bench::run`).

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
        }
        None => eprintln!("skipped Soar agents: ../shared/soar-agents is absent"),
    }
    g.finish();
}

criterion_group!(benches, counting);
criterion_main!(benches);
