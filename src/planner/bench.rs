//! The planner's benchmark workloads, for `cognicell bench planner` (medians of repeated
//! runs; the criterion benches in `benches/planner.rs` run the same workloads).

use super::api::{Availability, Planner, PlannerOptions, PrepMode, Query};
use super::bits::ComponentSet;
use super::criteria::Criteria;
use super::enumerate::{EnumerateOptions, Method, enumerate};
use crate::cell::{ComponentId, ModelSpec, Product};
use std::time::Instant;

fn model(name: &str) -> Product {
    name.parse::<ModelSpec>()
        .expect("benchmark model names are valid")
        .generate()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed().as_secs_f64());
    }
    (median(times), last.expect("at least one run"))
}

/// The query used by the benchmarks: K = 5 from the empty state; `specific` makes the first
/// five components the only available ones (a reliable phase of five steps).
pub fn bench_query(specific: bool) -> Query {
    let mut q = Query::new(ComponentSet::new(), 5);
    if specific {
        q.available = Availability::Components((0..5).map(ComponentId).collect());
    }
    q
}

/// Run every workload; each entry is (name, median seconds, note).
pub fn run() -> Vec<(String, f64, String)> {
    let mut out = Vec::new();
    let basic = Criteria::default();
    let plane24 = model("plane-24");
    for method in [Method::Closure, Method::Bitmap] {
        let options = EnumerateOptions {
            method,
            ..EnumerateOptions::default()
        };
        let (secs, stats) = time(3, || enumerate(&plane24, &basic, &options));
        if let Ok(s) = stats {
            out.push((
                format!("enumerate plane-24 ({})", s.method),
                secs,
                format!(
                    "{} states, {} edges, {} bytes peak",
                    s.states, s.edges, s.peak_bytes
                ),
            ));
        }
    }
    let scenario2 = Criteria::builtin("scenario-2").expect("built-in criteria parse");
    let human = Criteria::builtin("human-robot").expect("built-in criteria parse");
    for (level, criteria) in [("scenario-2", &scenario2), ("human-robot", &human)] {
        let (secs, planner) = time(1, || Planner::new(&plane24, criteria));
        let Ok(planner) = planner else { continue };
        let p = planner.preparation();
        out.push((
            format!("prepare plane-24 {level}"),
            secs,
            format!("{} tables, {} rows, {} bytes", p.mode, p.rows, p.bytes),
        ));
        for specific in [false, true] {
            let q = bench_query(specific);
            let (secs, plan) = time(101, || planner.suggest(&q));
            let note = plan.map_or_else(
                |e| e.to_string(),
                |p| format!("{} expansions", p.expansions),
            );
            let what = if specific {
                "5 components available"
            } else {
                "all available"
            };
            out.push((format!("query plane-24 {level} K=5, {what}"), secs, note));
        }
    }
    let heuristic = PlannerOptions {
        mode: PrepMode::Heuristic,
        ..PlannerOptions::default()
    };
    for name in ["plane-48", "slab-48", "plane-64", "slab-64"] {
        let product = model(name);
        let (prep, planner) = time(1, || Planner::with_options(&product, &scenario2, heuristic));
        let Ok(planner) = planner else { continue };
        let q = bench_query(false);
        let (secs, plan) = time(5, || planner.suggest(&q));
        let note = match plan {
            Ok(p) => format!(
                "{}; prep {:.3} s, {} bytes; {} expansions, exact: {}; best cost {} (lower bound {})",
                planner.preparation().heuristic,
                prep,
                planner.preparation().bytes,
                p.expansions,
                p.exact,
                p.suggestions.first().map_or(f64::NAN, |s| s.cost),
                p.suggestions
                    .first()
                    .and_then(|s| s.lower_bound)
                    .map_or("unknown".to_string(), |b| b.to_string()),
            ),
            Err(e) => e.to_string(),
        };
        out.push((
            format!("query {name} scenario-2 K=5 (heuristic)"),
            secs,
            note,
        ));
    }
    out
}
