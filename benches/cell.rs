//! Criterion benchmark: plane-24 assembled under rule control for k = 1 .. 24 parts in reach.

use cognicell::cell::bench::{FEEDS, plane_24};
use criterion::{Criterion, criterion_group, criterion_main};

fn feeds(c: &mut Criterion) {
    let mut g = c.benchmark_group("cell-plane-24");
    g.sample_size(10);
    for k in FEEDS {
        g.bench_function(format!("k={k}"), |b| b.iter(|| plane_24(k, 1)));
    }
    g.finish();
}

criterion_group!(benches, feeds);
criterion_main!(benches);
