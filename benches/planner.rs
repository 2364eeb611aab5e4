//! Planner benchmarks: plane-24 enumeration, preparation and K = 5 queries, and heuristic
//! queries on 48- and 64-component planes and slabs (the workloads of `planner::bench::run`),
//! and whole plane-24 assemblies with the planner off and on (`cell::bench::planner_rows`).

use cognicell::cell::{ModelSpec, Product};
use cognicell::planner::bench::bench_query;
use cognicell::planner::{
    Criteria, EnumerateOptions, Method, Planner, PlannerOptions, PrepMode, enumerate,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn model(name: &str) -> Product {
    name.parse::<ModelSpec>().unwrap().generate()
}

fn enumeration(c: &mut Criterion) {
    let plane = model("plane-24");
    let basic = Criteria::default();
    let mut g = c.benchmark_group("enumerate");
    g.sample_size(10);
    for method in [Method::Closure, Method::Bitmap] {
        let options = EnumerateOptions {
            method,
            ..EnumerateOptions::default()
        };
        g.bench_function(format!("plane-24 {method:?}"), |b| {
            b.iter(|| black_box(enumerate(&plane, &basic, &options).unwrap().edges))
        });
    }
    g.finish();
}

fn preparation(c: &mut Criterion) {
    let plane = model("plane-24");
    let criteria = Criteria::builtin("scenario-2").unwrap();
    let mut g = c.benchmark_group("prepare");
    g.sample_size(10);
    g.bench_function("plane-24 scenario-2", |b| {
        b.iter(|| black_box(Planner::new(&plane, &criteria).unwrap().preparation().bytes))
    });
    g.finish();
}

fn queries(c: &mut Criterion) {
    let plane = model("plane-24");
    let mut g = c.benchmark_group("query");
    for level in ["scenario-2", "human-robot"] {
        let planner = Planner::new(&plane, &Criteria::builtin(level).unwrap()).unwrap();
        for specific in [false, true] {
            let q = bench_query(specific);
            let what = if specific {
                "5 available"
            } else {
                "all available"
            };
            g.bench_function(format!("plane-24 {level} K=5 {what}"), |b| {
                b.iter(|| black_box(planner.suggest(&q).unwrap().suggestions.len()))
            });
        }
    }
    let heuristic = PlannerOptions {
        mode: PrepMode::Heuristic,
        ..PlannerOptions::default()
    };
    let criteria = Criteria::builtin("scenario-2").unwrap();
    g.sample_size(10);
    for name in ["plane-48", "slab-48", "plane-64", "slab-64"] {
        let planner = Planner::with_options(&model(name), &criteria, heuristic).unwrap();
        let q = bench_query(false);
        g.bench_function(format!("{name} scenario-2 K=5 heuristic"), |b| {
            b.iter(|| black_box(planner.suggest(&q).unwrap().suggestions.len()))
        });
    }
    g.finish();
}

/// Whole plane-24 assemblies (scenario 2) with the planner off and on (prepared once).
fn assembly(c: &mut Criterion) {
    use cognicell::cell::bench::assembly_with_planner;
    let plane = model("plane-24");
    let planner = std::sync::Arc::new(
        Planner::new(&plane, &Criteria::builtin("scenario-2").unwrap()).unwrap(),
    );
    let mut g = c.benchmark_group("assemble");
    g.sample_size(20);
    g.bench_function("plane-24 planner off", |b| {
        b.iter(|| black_box(assembly_with_planner(&plane, None, 1)))
    });
    g.bench_function("plane-24 planner on", |b| {
        b.iter(|| black_box(assembly_with_planner(&plane, Some(&planner), 1)))
    });
    g.finish();
}

criterion_group!(benches, enumeration, preparation, queries, assembly);
criterion_main!(benches);
