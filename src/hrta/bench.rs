//! Workloads for `cognicell bench hrta` (the same ones `benches/hrta.rs` measures with
//! criterion): median wall-clock seconds of simulating a cycle and of path queries.

use super::examples::example;
use super::geom::v2;
use super::nav::NavScratch;
use super::optimize::{Method, ga::GaParams, optimize};
use super::sim::{SimState, Simulator};
use super::workplace::Workplace;
use std::time::Instant;

/// Median of `runs` timings of `f`, each timing covering `batch` calls (seconds per call).
pub fn median_secs(runs: usize, batch: usize, mut f: impl FnMut()) -> f64 {
    let batch = batch.max(1);
    let mut times: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..batch {
                f();
            }
            t0.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// One simulated cycle of a workplace with its file's allocation.
fn cycle(name: &str, wp: &Workplace) -> (String, f64, String) {
    let Some(alloc) = wp.default_allocation.clone() else {
        return (
            name.into(),
            f64::NAN,
            "no [allocation] in the example".into(),
        );
    };
    let sim = Simulator::new(wp);
    let mut st = SimState::new(wp);
    let steps = sim.run(&alloc, &mut st).steps;
    let secs = median_secs(101, 1, || {
        std::hint::black_box(sim.run(&alloc, &mut st));
    });
    (
        name.into(),
        secs,
        format!("s per cycle ({steps} steps of {} s)", wp.settings.dt_s),
    )
}

/// Run every workload and return `(name, median seconds, note)`.
pub fn run() -> Vec<(String, f64, String)> {
    let mut out = Vec::new();
    for (file, label) in [
        (
            "golf7-6tasks.toml",
            "hrta simulate golf7-6tasks (worker + robot)",
        ),
        ("golf7.toml", "hrta simulate golf7 (worker alone)"),
    ] {
        match example(file) {
            Ok(wp) => out.push(cycle(label, &wp)),
            Err(e) => out.push((label.into(), f64::NAN, format!("cannot load: {e}"))),
        }
    }
    if let Ok(wp) = example("golf7.toml") {
        let sim = Simulator::new(&wp);
        let nav = sim.nav(0);
        let shifts = [wp.cars[0].origin];
        let mut sc = NavScratch::default();
        let mut path = Vec::new();
        let (from, to) = (v2(-2.8, -1.3), v2(2.8, 1.3));
        let secs = median_secs(51, 200, || {
            std::hint::black_box(nav.plan(from, to, &shifts, &mut sc, &mut path));
        });
        out.push((
            "hrta path around the car".into(),
            secs,
            "s per query (visibility graph, A*)".into(),
        ));
    }
    if let Ok(wp) = example("golf7-6tasks.toml") {
        let mut sims = 0;
        let secs = median_secs(3, 1, || {
            if let Ok(r) = optimize(&wp, &wp.weights, Method::Exhaustive, false) {
                sims = r.simulations;
            }
        });
        out.push((
            "hrta exhaustive golf7-6tasks (5040 scenarios)".into(),
            secs,
            format!(
                "s per search ({sims} simulated, {} rayon threads)",
                rayon::current_num_threads()
            ),
        ));
        let mut calls = 0;
        let secs = median_secs(5, 1, || {
            let p = GaParams {
                seed: 0,
                ..GaParams::default()
            };
            if let Ok(r) = optimize(&wp, &wp.weights, Method::Ga(p), false) {
                calls = r.simulations;
            }
        });
        out.push((
            "hrta GA golf7-6tasks (paper 2's settings, seed 0)".into(),
            secs,
            format!("s per run ({calls} fitness calls)"),
        ));
    }
    if let Ok(wp) = example("golf7-12tasks.toml") {
        let mut calls = 0;
        let secs = median_secs(3, 1, || {
            let p = GaParams {
                seed: 1,
                ..GaParams::default()
            };
            if let Ok(r) = optimize(&wp, &wp.weights, Method::Ga(p), false) {
                calls = r.simulations;
            }
        });
        out.push((
            "hrta GA golf7-12tasks (4 agents, seed 1)".into(),
            secs,
            format!("s per run ({calls} fitness calls)"),
        ));
    }
    out
}
