//! Speed workloads of the cell under rule control: kernel time per decision on plane-24
//! as the number of parts within reach (k) grows.

use super::assemble::{AssembleOptions, assemble};
use super::levels::Levels;
use super::{ModelSpec, ModelType};

/// The feeds measured.
pub const FEEDS: [usize; 6] = [1, 2, 4, 8, 16, 24];

/// One plane-24 assembly with basic, adjacency and gripper knowledge and `feed` parts in
/// reach: (kernel seconds per decision, kernel seconds in all).
pub fn plane_24(feed: usize, seed: u64) -> (f64, f64) {
    let product = ModelSpec::new(ModelType::Plane, 24).generate();
    let mut o = AssembleOptions {
        levels: ["basic", "adjacency", "gripper"].map(String::from).to_vec(),
        seed,
        ..Default::default()
    };
    o.cell.feed = feed;
    let (r, _) = assemble(&product, &Levels::embedded(), &o).expect("embedded rules load");
    (
        r.kernel_seconds / r.decisions.max(1) as f64,
        r.kernel_seconds,
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median kernel time per decision and per whole run on plane-24 for each k in [`FEEDS`]
/// (7 runs each), as (workload, seconds, unit note).
pub fn run() -> Vec<(String, f64, String)> {
    let mut out = Vec::new();
    for k in FEEDS {
        let runs: Vec<(f64, f64)> = (1..=7).map(|s| plane_24(k, s)).collect();
        out.push((
            format!("cell plane-24 k={k} per decision"),
            median(runs.iter().map(|r| r.0).collect()),
            "kernel seconds per decision".into(),
        ));
        out.push((
            format!("cell plane-24 k={k} whole assembly"),
            median(runs.iter().map(|r| r.1).collect()),
            "kernel seconds per assembly".into(),
        ));
    }
    out
}

/// One assembly of `model` (scenario 2, deterministic supply, feed 4, seed `seed`) with the
/// planner off (`None`) or on with a prepared planner: (kernel seconds without the planner,
/// planner query seconds, manual steps).
pub fn assembly_with_planner(
    product: &super::Product,
    planner: Option<&std::sync::Arc<crate::planner::Planner>>,
    seed: u64,
) -> (f64, f64, usize) {
    let mut o = AssembleOptions {
        levels: ["basic", "adjacency", "gripper"].map(String::from).to_vec(),
        seed,
        ..Default::default()
    };
    o.cell.feed = 4;
    o.planner = planner.map(|p| super::assemble::PlannerChoice {
        prepared: Some(p.clone()),
        ..Default::default()
    });
    let (r, _) = assemble(product, &Levels::embedded(), &o).expect("embedded rules load");
    (r.kernel_seconds, r.planner_seconds, r.manual_steps)
}

/// Whole assemblies with the planner off and on (scenario-2 criteria, K = 5): plane-24
/// over 15 seeds (medians), and one run each of 48- and 64-component planes and slabs,
/// whose planner uses the pattern-database heuristic. Rows as (workload, seconds, note).
pub fn planner_rows() -> Vec<(String, f64, String)> {
    use crate::planner::{Criteria, Planner};
    use std::sync::Arc;
    let criteria = Criteria::builtin("scenario-2").expect("built-in criteria parse");
    let mut out = Vec::new();
    for (name, runs) in [
        ("plane-24", 15u64),
        ("plane-48", 1),
        ("slab-48", 1),
        ("plane-64", 1),
        ("slab-64", 1),
    ] {
        let product = name
            .parse::<ModelSpec>()
            .expect("valid model names")
            .generate();
        let planner = Arc::new(Planner::new(&product, &criteria).expect("the planner prepares"));
        let (mut off, mut on_kernel, mut on_planner, mut on_total) =
            (vec![], vec![], vec![], vec![]);
        let (mut manual_off, mut manual_on) = (0, 0);
        for seed in 1..=runs {
            let (k, _, m) = assembly_with_planner(&product, None, seed);
            off.push(k);
            manual_off += m;
            let (k, p, m) = assembly_with_planner(&product, Some(&planner), seed);
            on_kernel.push(k);
            on_planner.push(p);
            on_total.push(k + p);
            manual_on += m;
        }
        let (off, on_kernel, on_planner, on_total) = (
            median(off),
            median(on_kernel),
            median(on_planner),
            median(on_total),
        );
        let prep = planner.preparation();
        out.push((
            format!("assemble {name} planner off"),
            off,
            format!("kernel seconds per assembly ({runs} seeds); manual steps {manual_off}"),
        ));
        out.push((
            format!("assemble {name} planner on"),
            on_total,
            format!(
                "kernel {on_kernel:.6} s + planner queries {on_planner:.6} s = {:.2}x off; manual steps {manual_on}; one-time preparation {:.3} s ({}, {} bytes)",
                on_total / off,
                prep.seconds,
                prep.mode,
                prep.bytes
            ),
        ));
    }
    out
}
