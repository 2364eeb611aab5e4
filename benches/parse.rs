//! Criterion benchmarks of the rule language: parse, and parse + load + check, of a generated
//! file of 10,000 productions (about 8 conditions and 4 actions each; `lang::bench::generate`).
//! Target: parse + check under 0.3 s in release.

use cognicell::lang::{bench, check, load, parse_str};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn rule_language(c: &mut Criterion) {
    let text = bench::generate(10_000);
    let mut g = c.benchmark_group("lang");
    g.sample_size(10);
    g.bench_function("parse_10k", |b| {
        b.iter_batched(
            || (),
            |_| parse_str(black_box(&text)),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("parse_check_10k", |b| {
        b.iter_batched(
            || (),
            |_| {
                let loaded = load::load_str(
                    "bench.soar",
                    black_box(&text),
                    &load::LoadOptions::default(),
                );
                let diags = check::check(&loaded);
                (loaded, diags)
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

criterion_group!(benches, rule_language);
criterion_main!(benches);
