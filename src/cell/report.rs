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
    /// CPU time in the kernel, seconds.
    pub kernel_seconds: f64,
    /// CPU time in the planner, seconds (0: the planner is not called by the rules yet).
    pub planner_seconds: f64,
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
        let _ = writeln!(
            s,
            "{:>4}  {:<10} {:<18} {:<6} {:>8}",
            "step", "component", "position", "by", "MTM s"
        );
        for (i, st) in self.steps.iter().enumerate() {
            let pos = format!(
                "({}, {}, {})",
                st.position[0], st.position[1], st.position[2]
            );
            let by = match st.by {
                Actor::Robot => "robot",
                Actor::Human => "human",
            };
            let _ = writeln!(
                s,
                "{:>4}  {:<10} {:<18} {:<6} {:>8.3}",
                i + 1,
                st.component,
                pos,
                by,
                st.seconds
            );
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
        s
    }
}
