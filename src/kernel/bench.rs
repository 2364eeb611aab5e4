//! Kernel workloads for `cognicell bench kernel` and `benches/kernel.rs`: the propose–apply
//! counting agent (one operator per decision) run for many decisions, and, where
//! `../shared/soar-agents` is beside the working directory (or `COGNICELL_SHARED` names the
//! shared folder), Soar's own agents run as `../shared/bench/README.md` says.

use super::{Agent, StopReason};
use crate::lang::load::{LoadOptions, load_file};
use std::path::{Path, PathBuf};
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

/// The shared data folder: `$COGNICELL_SHARED`, else `../shared` from the working
/// directory or from the crate's own folder.
pub fn shared_dir() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("COGNICELL_SHARED") {
        return Some(PathBuf::from(p)).filter(|p| p.exists());
    }
    [
        PathBuf::from("../shared"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
    ]
    .into_iter()
    .find(|p| p.join("soar-agents").exists())
}

/// Load a Soar agent file with `pre` commands applied first (`srand 3`, `chunk never`).
pub fn load_agent(path: &Path, pre: &[&str]) -> Result<Agent, String> {
    let mut a = Agent::new(1);
    a.tracer.watch = 0;
    a.apply_pre_commands(pre)?;
    let loaded = load_file(path, &LoadOptions::default());
    if loaded.has_errors() {
        return Err(format!("{} does not load", path.display()));
    }
    let (_, problems) = a.load(&loaded);
    if !problems.is_empty() {
        return Err(format!("{} does not load", path.display()));
    }
    a.tracer.watch = 0;
    Ok(a)
}

/// Run a loaded agent for at most `n` decisions: (decisions, kernel seconds, how it ended).
pub fn run_agent(mut a: Agent, n: u64) -> (u64, f64, StopReason) {
    let r = a.run(Some(n));
    (a.stats.decisions, a.stats.kernel_time.as_secs_f64(), r)
}

/// One Soar-agent workload: row name, file, pre-commands, decision limit, trials, and
/// whether to report per decision (else total kernel seconds).
type Workload = (
    &'static str,
    &'static str,
    &'static [&'static str],
    u64,
    usize,
    bool,
);

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median-of-runs figures: (name, median, note).
pub fn run() -> Vec<(String, f64, String)> {
    let n = 200_000;
    let times: Vec<f64> = (0..5)
        .map(|_| run_counting(n))
        .map(|(d, s)| s / d as f64 * 1e6)
        .collect();
    let mut rows = vec![(
        "kernel.counting_decision".into(),
        median(times),
        format!("µs per decision, counting agent, {n} decisions, median of 5"),
    )];
    let Some(shared) = shared_dir() else {
        eprintln!(
            "note: ../shared/soar-agents not found (set COGNICELL_SHARED): Soar agents skipped"
        );
        return rows;
    };
    const MANNERS: &[&str] = &[
        "srand 3",
        "decide indifferent-selection --epsilon-greedy",
        "decide indifferent-selection --epsilon 0",
    ];
    let work: [Workload; 6] = [
        (
            "kernel.hanoi",
            "soar-agents/soar-unit/FunctionalTests_testTowersOfHanoi.soar",
            &[],
            3000,
            5,
            false,
        ),
        (
            "kernel.wait_decision",
            "soar-agents/soar-perf/wait.soar",
            &[],
            1_000_000,
            3,
            true,
        ),
        (
            "kernel.count_test",
            "soar-agents/soar-unit/FunctionalTests_testCountTest.soar",
            &["chunk never"],
            70_000,
            3,
            false,
        ),
        (
            "kernel.arithmetic",
            "soar-agents/soar-perf/arithmetic.soar",
            &["srand 3"],
            60_000,
            3,
            false,
        ),
        // Miss Manners, Soar port B, run as ../shared/bench/README.md says (valid with
        // 624 and 2272 decisions and the seating it prints).
        (
            "kernel.manners32",
            "bench/manners/manners32-idiomatic.soar",
            MANNERS,
            100_000,
            3,
            false,
        ),
        (
            "kernel.manners64",
            "bench/manners/manners64-idiomatic.soar",
            MANNERS,
            100_000,
            3,
            false,
        ),
    ];
    for (name, file, pre, limit, trials, per) in work {
        let path = shared.join(file);
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..trials {
            let a = match load_agent(&path, pre) {
                Ok(a) => a,
                Err(e) => {
                    eprintln!("note: {name}: {e}");
                    break;
                }
            };
            let (d, s, r) = run_agent(a, limit);
            times.push(if per { s / d.max(1) as f64 * 1e6 } else { s });
            last = Some((d, r));
        }
        let Some((d, r)) = last else { continue };
        let unit = if per {
            "µs per decision"
        } else {
            "s kernel time"
        };
        rows.push((
            name.into(),
            median(times),
            format!("{unit}, {file}, {d} decisions, ended {r:?}, median of {trials}"),
        ));
    }
    rows
}
