//! Kernel workloads for `cognicell bench kernel` and `benches/kernel.rs`: the propose–apply
//! counting agent (one operator per decision) run for many decisions.

use super::Agent;
use std::time::Instant;

/// The counting agent with a limit of `n` decisions' worth of increments.
pub fn counting_agent(n: u64) -> String {
    include_str!("../../examples/agents/count.soar")
        .replace("^limit 10", &format!("^limit {n}"))
        .replace("(write |count: | (+ <c> 1) (crlf))", "")
}

/// Run the counting agent to its limit; returns (decisions, kernel seconds).
pub fn run_counting(n: u64) -> (u64, f64) {
    let mut a = Agent::new(1);
    let diags = a.load_text(&counting_agent(n));
    debug_assert!(diags.iter().all(|d| !d.is_error()));
    let start = Instant::now();
    a.run(Some(n + 10));
    (a.stats.decisions, start.elapsed().as_secs_f64())
}

/// Median-of-runs figures: (name, median, note).
pub fn run() -> Vec<(String, f64, String)> {
    let n = 200_000;
    let mut times: Vec<f64> = (0..5)
        .map(|_| run_counting(n))
        .map(|(d, s)| s / d as f64 * 1e6)
        .collect();
    times.sort_by(f64::total_cmp);
    vec![(
        "kernel.counting_decision".into(),
        times[2],
        format!("µs per decision, counting agent, {n} decisions, median of 5"),
    )]
}
