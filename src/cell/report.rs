//! What one assembly run reports: the sequence, manual steps, MTM time per agent and the
//! kernel's counters, as text or one JSON object.

use super::env::{Actor, Refusal, Step};
use std::fmt::Write;

/// The outcome of one assembly run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AssemblyReport {
    /// The product's name.
    pub product: String,
    /// The knowledge levels loaded, in order.
    pub levels: Vec<String>,
    /// `deterministic` or `stochastic`.
    pub supply: String,
    /// Parts within reach (k).
    pub feed: usize,
    /// The seed.
    pub seed: u64,
    /// Components in the product.
    pub components: usize,
    /// Whether every component was placed.
    pub complete: bool,
    /// Why the agent stopped (`environment-done`, `decision-limit`, ...).
    pub stop: String,
    /// Commands the cell refused.
    pub refused: usize,
    /// The refusals in order.
    pub refusals: Vec<Refusal>,
    /// Commands read in all.
    pub commands: usize,
    /// Conveyor turns.
    pub rotations: u64,
    /// The accepted placements in order.
    pub steps: Vec<Step>,
    /// Number of placements done by the human operator.
    pub manual_steps: usize,
    /// 1-based positions in the sequence of the manual steps.
    pub manual_positions: Vec<usize>,
    /// MTM time of the robot's placements, seconds.
    pub robot_mtm_seconds: f64,
    /// MTM time of the human's placements, seconds.
    pub human_mtm_seconds: f64,
    /// Decisions.
    pub decisions: u64,
    /// Elaboration cycles.
    pub elaboration_cycles: u64,
    /// Production firings.
    pub firings: u64,
    /// Time in the kernel's phases, seconds, without the planner's queries (which run in
    /// the input phase).
    pub kernel_seconds: f64,
    /// Time in the planner's queries, seconds (0 without the planner; its one-time
    /// preparation is in [`PlannerSummary::prepare_seconds`]).
    pub planner_seconds: f64,
    /// How the planner was consulted (`None`: it was off).
    pub planner: Option<PlannerSummary>,
}

/// The planner's part of a run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlannerSummary {
    /// The planning criteria (a built-in name or a file).
    pub criteria: String,
    /// Distinct first steps asked for.
    pub k: usize,
    /// The cost threshold shown to the rules.
    pub threshold: Option<f64>,
    /// `dense`, `sparse` or `heuristic` (see `planner::Preparation`).
    pub mode: String,
    /// The cost-to-go bound in words.
    pub heuristic: String,
    /// The one-time preparation's time, seconds (done once per product and criteria;
    /// shared when runs reuse a prepared planner).
    pub prepare_seconds: f64,
    /// Bytes the preparation keeps.
    pub prepare_bytes: u64,
    /// Queries made (the planner is asked again only when the built set, the parts at
    /// hand or the last agent changed).
    pub queries: u64,
    /// Queries that failed, with their messages.
    pub errors: Vec<String>,
    /// Placements of a component the planner suggested at the best cost (rank 1 or tied
    /// with it).
    pub followed_best: usize,
}

impl AssemblyReport {
    /// Fill the derived fields (manual steps, per-agent time) from the steps.
    pub fn derive(&mut self) {
        self.manual_positions = self
            .steps
            .iter()
            .enumerate()
            .filter(|(_, s)| s.by == Actor::Human)
            .map(|(i, _)| i + 1)
            .collect();
        self.manual_steps = self.manual_positions.len();
        let sum = |a: Actor| {
            self.steps
                .iter()
                .filter(|s| s.by == a)
                .map(|s| s.seconds)
                .sum::<f64>()
                + 0.0
        };
        self.robot_mtm_seconds = sum(Actor::Robot);
        self.human_mtm_seconds = sum(Actor::Human);
        self.refused = self.refusals.len();
        let followed = self
            .steps
            .iter()
            .filter(|s| s.suggested_delta == Some(0.0))
            .count();
        if let Some(p) = &mut self.planner {
            p.followed_best = followed;
        }
    }

    /// Mean position of the manual steps in the sequence, each divided by the number of
    /// components (1.0 = the last step); `None` without manual steps.
    pub fn mean_manual_position(&self) -> Option<f64> {
        let n = self.components.max(1) as f64;
        let p = &self.manual_positions;
        (!p.is_empty()).then(|| p.iter().map(|&i| i as f64 / n).sum::<f64>() / p.len() as f64)
    }

    /// The component names in placement order.
    pub fn sequence(&self) -> Vec<&str> {
        self.steps.iter().map(|s| s.component.as_str()).collect()
    }

    /// A readable report: the sequence, then the totals.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "product {} | levels {} | supply {} | feed {} | seed {}",
            self.product,
            self.levels.join(","),
            self.supply,
            self.feed,
            self.seed
        );
        let ranks = self.planner.is_some();
        let _ = write!(
            s,
            "{:>4}  {:<10} {:<18} {:<6} {:>8}",
            "step", "component", "position", "by", "MTM s"
        );
        let _ = writeln!(s, "{}", if ranks { "  planner rank" } else { "" });
        for (i, st) in self.steps.iter().enumerate() {
            let pos = format!(
                "({}, {}, {})",
                st.position[0], st.position[1], st.position[2]
            );
            let by = match st.by {
                Actor::Robot => "robot",
                Actor::Human => "human",
            };
            let _ = write!(
                s,
                "{:>4}  {:<10} {:<18} {:<6} {:>8.3}",
                i + 1,
                st.component,
                pos,
                by,
                st.seconds
            );
            let rank = match (ranks, st.suggested_rank) {
                (false, _) => String::new(),
                (true, Some(r)) => format!("  {r:>12}"),
                (true, None) => format!("  {:>12}", "-"),
            };
            let _ = writeln!(s, "{rank}");
        }
        let _ = writeln!(
            s,
            "complete: {} ({} of {} steps), stop: {}",
            if self.complete { "yes" } else { "no" },
            self.steps.len(),
            self.components,
            self.stop
        );
        let _ = writeln!(
            s,
            "manual steps: {} at {:?}",
            self.manual_steps, self.manual_positions
        );
        let _ = writeln!(
            s,
            "refused commands: {} of {}; conveyor turns: {}",
            self.refused, self.commands, self.rotations
        );
        let _ = writeln!(
            s,
            "MTM time: robot {:.3} s, human {:.3} s",
            self.robot_mtm_seconds, self.human_mtm_seconds
        );
        let _ = writeln!(
            s,
            "decisions {}, elaboration cycles {}, firings {}, kernel {:.3} ms, planner {:.3} ms",
            self.decisions,
            self.elaboration_cycles,
            self.firings,
            self.kernel_seconds * 1e3,
            self.planner_seconds * 1e3
        );
        if let Some(p) = &self.planner {
            let _ = writeln!(
                s,
                "planner: criteria {}, K={}{}, {} ({}), {} queries in {:.3} ms, a best suggestion followed in {} of {} steps; one-time preparation {:.3} s, {} bytes",
                p.criteria,
                p.k,
                p.threshold
                    .map_or(String::new(), |t| format!(", threshold {t}")),
                p.mode,
                p.heuristic,
                p.queries,
                self.planner_seconds * 1e3,
                p.followed_best,
                self.steps.len(),
                p.prepare_seconds,
                p.prepare_bytes
            );
            for e in &p.errors {
                let _ = writeln!(s, "planner error: {e}");
            }
        }
        s
    }
}
