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
