//! Criterion benchmarks of the RETE: WME churn, the assembly cross product and scaling
//! with productions the stream never reaches (the workloads of `cognicell::rete::bench`).

use cognicell::rete::bench::{Churn, CrossProduct};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn churn(c: &mut Criterion) {
    let mut g = c.benchmark_group("rete/churn");
    let mut w = Churn::new(1000, 10, 0, 1);
    g.throughput(Throughput::Elements(2000));
    g.bench_function("1000 productions, 1000 add/remove pairs", |b| {
        b.iter(|| w.pairs(1000))
    });
    g.finish();
}

fn cross_product(c: &mut Criterion) {
    let mut g = c.benchmark_group("rete/cross-product");
    let mut x = CrossProduct::new(24, 2);
    g.throughput(Throughput::Elements(1));
    g.bench_function("24x24 update", |b| b.iter(|| x.update()));
    g.finish();
}

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("rete/scaling");
    g.sample_size(20);
    for n in [100, 1_000, 10_000, 100_000] {
        let mut w = Churn::new(100, 1, n, 3);
        g.throughput(Throughput::Elements(2000));
        g.bench_function(format!("{n} unreached productions, 1000 pairs"), |b| {
            b.iter(|| w.pairs(1000))
        });
    }
    g.finish();
}

criterion_group!(benches, churn, cross_product, scaling);
criterion_main!(benches);
