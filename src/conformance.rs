//! The conformance runner: real Soar agents run black-box against an expectations file
//! (how each must end, its decision count where Soar's is seed-independent, its `watch 1`
//! trace where Soar's is given), with a table of what each did.
//!
//! An entry may carry `status = "known-miss: why"`: it is reported, and not run unless asked,
//! so the suite stays honest about what does not conform yet without hiding it.

use crate::kernel::{Agent, StopReason};
use crate::lang::load::{LoadOptions, load_file};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The expectations file.
#[derive(Debug, Deserialize)]
pub struct Expectations {
    /// One entry per agent.
    pub agent: Vec<Entry>,
}

/// What one agent must do.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// The agent's file, relative to the agents' folder.
    pub path: String,
    /// `succeeded`, `halted` or `failed`.
    pub expect: String,
    /// The exact decision count, where it does not depend on the seed.
    pub decisions: Option<u64>,
    /// At most this many decisions.
    pub limit: u64,
    /// Commands applied before loading (`chunk never`, `srand 3`).
    #[serde(default)]
    pub pre: Vec<String>,
    /// Soar's `watch 1` trace, relative to the agents' folder, to compare line for line.
    pub trace: Option<String>,
    /// `known-miss: reason` for agents that do not conform yet.
    pub status: Option<String>,
}

/// The verdict for one agent.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Ended as expected.
    Pass,
    /// Did not.
    Miss(String),
    /// Marked as a known miss and not run.
    Known(String),
}

/// One row of the report.
#[derive(Debug, Clone)]
pub struct Row {
    /// The agent.
    pub path: String,
    /// What was expected, as text.
    pub expected: String,
    /// How it ended.
    pub got: String,
    /// Decisions run.
    pub decisions: u64,
    /// Elaboration cycles.
    pub elaborations: u64,
    /// Production firings.
    pub firings: u64,
    /// Wall time of the run, seconds.
    pub seconds: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// Why the runner could not start.
#[derive(Debug, thiserror::Error)]
pub enum ConformanceError {
    /// The expectations file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The expectations file is not valid.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What toml said, with line and column.
        message: String,
    },
}

/// Read an expectations file.
pub fn read_expectations(path: &Path) -> Result<Expectations, ConformanceError> {
    let text = crate::input::read_to_string(path).map_err(|source| ConformanceError::Read {
        path: path.into(),
        source,
    })?;
    toml::from_str(&text).map_err(|e| ConformanceError::Parse {
        path: path.into(),
        message: e.to_string(),
    })
}

fn stop_text(r: StopReason) -> &'static str {
    match r {
        StopReason::Halted => "halted",
        StopReason::Succeeded => "succeeded",
        StopReason::Failed => "failed",
        StopReason::Interrupted => "interrupted",
        StopReason::DecisionLimit => "decision limit",
        StopReason::GoalDepthExceeded => "max-goal-depth",
        StopReason::EnvironmentDone => "environment done",
    }
}

/// Run one entry from the agents' folder `dir`.
pub fn run_entry(dir: &Path, e: &Entry, run_known: bool) -> Row {
    let expected = match e.decisions {
        Some(d) => format!("{} in {d}", e.expect),
        None => e.expect.clone(),
    };
    let mut row = Row {
        path: e.path.clone(),
        expected,
        got: String::new(),
        decisions: 0,
        elaborations: 0,
        firings: 0,
        seconds: 0.0,
        verdict: Verdict::Pass,
    };
    if let Some(s) = &e.status
        && !run_known
    {
        row.got = "not run".into();
        row.verdict = Verdict::Known(s.clone());
        return row;
    }
    let mut agent = Agent::new(1);
    agent.tracer.watch = 1;
    agent.tracer.capture();
    if let Err(e) = agent.apply_pre_commands(&e.pre) {
        row.verdict = Verdict::Miss(e);
        return row;
    }
    let loaded = load_file(dir.join(&e.path), &LoadOptions::default());
    if loaded.has_errors() {
        row.got = "load error".into();
        row.verdict = Verdict::Miss(loaded.render_diagnostics(false));
        return row;
    }
    let (_, problems) = agent.load(&loaded);
    if !problems.is_empty() {
        row.got = "load error".into();
        row.verdict = Verdict::Miss(
            problems
                .iter()
                .map(|d| d.message.clone())
                .collect::<Vec<_>>()
                .join("; "),
        );
        return row;
    }
    agent.tracer.watch = 1;
    let start = Instant::now();
    let r = agent.run(Some(e.limit));
    row.seconds = start.elapsed().as_secs_f64();
    row.decisions = agent.stats.decisions;
    row.elaborations = agent.stats.elaboration_cycles;
    row.firings = agent.stats.firings;
    row.got = stop_text(r).to_owned();
    let trace = agent.tracer.take_captured();
    if row.got != e.expect {
        row.verdict = Verdict::Miss(format!("ended {}", row.got));
    } else if let Some(d) = e.decisions
        && d != row.decisions
    {
        row.verdict = Verdict::Miss(format!("{} decisions, expected {d}", row.decisions));
    } else if let Some(t) = &e.trace {
        match crate::input::read_to_string(dir.join(t)) {
            Ok(want) => {
                let got: Vec<&str> = trace.lines().filter(|l| is_decision_line(l)).collect();
                let want: Vec<&str> = want.lines().collect();
                if let Some(i) =
                    (0..got.len().max(want.len())).find(|i| got.get(*i) != want.get(*i))
                {
                    row.verdict = Verdict::Miss(format!(
                        "trace differs at line {}: got {:?}, Soar {:?}",
                        i + 1,
                        got.get(i).unwrap_or(&""),
                        want.get(i).unwrap_or(&"")
                    ));
                }
            }
            Err(err) => row.verdict = Verdict::Miss(format!("cannot read trace {t}: {err}")),
        }
    }
    row
}

/// A `watch 1` decision line (`     1:    O: O1 (name)`).
pub fn is_decision_line(l: &str) -> bool {
    let t = l.trim_start();
    t.split_once(':')
        .is_some_and(|(n, _)| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// Run every entry; rows in file order.
pub fn run_all(dir: &Path, ex: &Expectations, run_known: bool) -> Vec<Row> {
    ex.agent
        .iter()
        .map(|e| run_entry(dir, e, run_known))
        .collect()
}

/// The report as a text table.
pub fn table(rows: &[Row]) -> String {
    let mut out = format!(
        "{:<62} {:<18} {:<16} {:>9} {:>9} {:>9} {:>8}  verdict\n",
        "agent", "expected", "got", "decisions", "elab", "firings", "secs"
    );
    for r in rows {
        let v = match &r.verdict {
            Verdict::Pass => "pass".to_owned(),
            Verdict::Miss(m) => format!("MISS: {m}"),
            Verdict::Known(m) => format!("known ({m})"),
        };
        out.push_str(&format!(
            "{:<62} {:<18} {:<16} {:>9} {:>9} {:>9} {:>8.3}  {v}\n",
            r.path, r.expected, r.got, r.decisions, r.elaborations, r.firings, r.seconds
        ));
    }
    out
}
