//! The results of one simulated cycle for people and tools: per agent the terminated-skill
//! timeline with incremental and total time and distance (paper 2's Tables 4 and 5), totals,
//! waiting, task progress and the fitness — as a text table, CSV and JSON.

use super::allocation::Allocation;
use super::fitness::{Fitness, fitness};
use super::sim::record::{SkillRow, Trace};
use super::sim::{EndReason, Outcome, Simulator};
use super::workplace::{Weights, Workplace};
use serde::Serialize;
use std::fmt::Write as _;

/// Everything one traced run produced.
#[derive(Debug, Clone)]
pub struct Report {
    /// Workplace name.
    pub workplace: String,
    /// Cycle time.
    pub cycle_time_s: f64,
    /// The allocation simulated.
    pub allocation: Allocation,
    /// Agent ids and kinds, in order.
    pub agents: Vec<(String, &'static str)>,
    /// Task names, in order.
    pub task_names: Vec<String>,
    /// The run's figures.
    pub outcome: Outcome,
    /// Its fitness.
    pub fitness: Fitness,
    /// The weights used.
    pub weights: Weights,
    /// Everything recorded (rows, paths, samples).
    pub trace: Trace,
}

/// Samples per second kept for pictures.
const SAMPLES_PER_S: f64 = 10.0;

impl Report {
    /// Simulate `alloc` (already checked) on `wp` and keep the whole trace.
    pub fn simulate(wp: &Workplace, alloc: &Allocation, weights: &Weights) -> Report {
        let sim = Simulator::new(wp);
        let every = ((1.0 / SAMPLES_PER_S) / wp.settings.dt_s).round().max(1.0) as usize;
        let (outcome, trace) = sim.run_traced(alloc, every);
        Report {
            workplace: wp.name.clone(),
            cycle_time_s: wp.cycle_time_s,
            allocation: alloc.clone(),
            agents: wp
                .agents
                .iter()
                .map(|a| (a.id.clone(), a.kind.name()))
                .collect(),
            task_names: wp.tasks.iter().map(|t| t.name.clone()).collect(),
            fitness: fitness(wp, &outcome, weights),
            weights: *weights,
            outcome,
            trace,
        }
    }

    /// The timeline rows of agent `a`.
    pub fn rows_of(&self, a: usize) -> impl Iterator<Item = &SkillRow> {
        self.trace.rows.iter().filter(move |r| r.agent == a)
    }

    /// Per task: which agent, skills done of all, and when it finished.
    pub fn task_progress(&self) -> Vec<TaskProgress> {
        (0..self.task_names.len())
            .map(|t| {
                let agent = self.allocation.agent_of(t);
                let rows: Vec<&SkillRow> =
                    self.trace.rows.iter().filter(|r| r.task == t + 1).collect();
                TaskProgress {
                    task: t + 1,
                    name: self.task_names[t].clone(),
                    agent: agent.map(|a| self.agents[a].0.clone()),
                    skills_done: rows.len(),
                    finished_s: rows.last().map(|r| r.total_s),
                }
            })
            .collect()
    }

    fn end_text(&self) -> &'static str {
        match self.outcome.end {
            EndReason::Finished => "finished",
            EndReason::Deadlock => "deadlock (every unfinished agent waits for another)",
            EndReason::TimeLimit => "time limit reached before all tasks were done",
            EndReason::Stranded => "stopped: a destination left the workplace with its car",
        }
    }

    /// The human-readable table.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} — cycle time {:.1} s, {}",
            self.workplace,
            self.cycle_time_s,
            self.end_text()
        );
        for (a, (id, kind)) in self.agents.iter().enumerate() {
            let o = &self.outcome.agents[a];
            let _ = writeln!(s, "\n{kind} `{id}`: tasks {:?}", self.allocation.numbers(a));
            let _ = writeln!(
                s,
                "{:>4} {:>5}  {:<32} {:>7} {:>8} {:>7} {:>8} {:>7}",
                "task",
                "skill",
                "terminated skill",
                "incr s",
                "total s",
                "incr m",
                "total m",
                "wait s"
            );
            for r in self.rows_of(a) {
                let _ = writeln!(
                    s,
                    "{:>4} {:>5}  {:<32} {:>7.2} {:>8.2} {:>7.2} {:>8.2} {:>7.2}",
                    r.task,
                    r.skill,
                    truncate(&r.name, 32),
                    r.incr_s,
                    r.total_s,
                    r.incr_m,
                    r.total_m,
                    r.wait_s
                );
            }
            let _ = writeln!(
                s,
                "total: {:.2} s, walking {:.2} m, waiting {:.2} s, ergonomic load {:.1}{}",
                o.time_s,
                o.walking_m,
                o.waiting_s,
                o.ergo,
                if o.finished { "" } else { " (not finished)" }
            );
        }
        let _ = writeln!(s, "\ntask progress:");
        for t in self.task_progress() {
            let _ = writeln!(
                s,
                "  {:>2} {:<48} {:<10} {}",
                t.task,
                truncate(&t.name, 48),
                t.agent.as_deref().unwrap_or("-"),
                t.finished_s
                    .map_or("not finished".to_string(), |f| format!("done at {f:.2} s"))
            );
        }
        let f = &self.fitness;
        let _ = writeln!(
            s,
            "\ntotal time {:.2} s; fitness {:.4} = {}·p_n {:.4} + {}·t_n {:.4} + {}·s_n {:.4}",
            self.outcome.total_time_s,
            f.value,
            self.weights.progress,
            f.progress,
            self.weights.waiting,
            f.waiting,
            self.weights.distance,
            f.distance
        );
        s
    }

    /// One CSV row per terminated skill.
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "agent", "kind", "task", "skill", "name", "incr_s", "total_s", "incr_m", "total_m",
            "wait_s",
        ])?;
        for r in &self.trace.rows {
            let (id, kind) = &self.agents[r.agent];
            w.write_record([
                id.clone(),
                kind.to_string(),
                r.task.to_string(),
                r.skill.to_string(),
                r.name.clone(),
                format!("{:.3}", r.incr_s),
                format!("{:.3}", r.total_s),
                format!("{:.3}", r.incr_m),
                format!("{:.3}", r.total_m),
                format!("{:.3}", r.wait_s),
            ])?;
        }
        let bytes = w.into_inner().map_err(|e| e.into_error())?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The machine-readable form.
    pub fn to_json(&self) -> serde_json::Value {
        let agents: Vec<JsonAgent> = self
            .agents
            .iter()
            .enumerate()
            .map(|(a, (id, kind))| {
                let o = &self.outcome.agents[a];
                JsonAgent {
                    id: id.clone(),
                    kind,
                    tasks: self.allocation.numbers(a),
                    time_s: o.time_s,
                    walking_m: o.walking_m,
                    waiting_s: o.waiting_s,
                    ergo: o.ergo,
                    finished: o.finished,
                    skills: self.rows_of(a).cloned().collect(),
                }
            })
            .collect();
        serde_json::json!({
            "workplace": self.workplace,
            "cycle_time_s": self.cycle_time_s,
            "end": self.outcome.end,
            "total_time_s": self.outcome.total_time_s,
            "fitness": self.fitness.value,
            "fitness_terms": self.fitness,
            "weights": self.weights,
            "skills_total": self.outcome.skills_total,
            "skills_in_cycle": self.outcome.skills_in_cycle,
            "agents": agents,
            "tasks": self.task_progress(),
        })
    }
}

/// One task's progress.
#[derive(Debug, Clone, Serialize)]
pub struct TaskProgress {
    /// Task number (1-based).
    pub task: usize,
    /// Its name.
    pub name: String,
    /// The agent doing it.
    pub agent: Option<String>,
    /// Skills completed.
    pub skills_done: usize,
    /// When its last skill completed.
    pub finished_s: Option<f64>,
}

#[derive(Serialize)]
struct JsonAgent {
    id: String,
    kind: &'static str,
    tasks: Vec<usize>,
    time_s: f64,
    walking_m: f64,
    waiting_s: f64,
    ergo: f64,
    finished: bool,
    skills: Vec<SkillRow>,
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n - 1).collect();
        t.push('…');
        t
    }
}
