//! Optimizing the task allocation (paper 2's second part): the two-layer GA ([`ga`]), the
//! exhaustive search that proves it on small workplaces ([`exhaustive`]), the fitness
//! function with its cache and call counts ([`evaluate`]), the search space
//! ([`problem`], [`sequences`]) and the Pareto view ([`pareto`]).
//!
//! ```
//! use cognicell::hrta::{examples::example, optimize};
//! let wp = example("golf7-6tasks.toml").unwrap();
//! let params = optimize::ga::GaParams { seed: 1, ..Default::default() };
//! let r = optimize::optimize(&wp, &wp.weights, optimize::Method::Ga(params), false).unwrap();
//! assert!(r.best.fitness.value > 0.0 && r.simulations > 0);
//! ```

pub mod evaluate;
pub mod exhaustive;
pub mod ga;
pub mod pareto;
pub mod problem;
pub mod sequences;

use crate::hrta::error::HrtaError;
use crate::hrta::workplace::{AgentKind, Weights, Workplace};
use evaluate::{Evaluation, Evaluator};
use exhaustive::ScenarioCounts;
use problem::Problem;
use std::fmt::Write as _;

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Paper 2's two-layer genetic algorithm.
    Ga(ga::GaParams),
    /// Every scenario (small workplaces).
    Exhaustive,
}

/// What a search found.
#[derive(Debug, Clone)]
pub struct OptimizeResult {
    /// `"ga"` or `"exhaustive"`.
    pub method: &'static str,
    /// The best allocation (highest fitness; the first found among equals).
    pub best: Evaluation,
    /// Every distinct allocation scored.
    pub evaluations: Vec<Evaluation>,
    /// Fitness calls that ran a simulation.
    pub simulations: usize,
    /// Fitness requests including cache hits (GA) or allocations scored (exhaustive).
    pub requests: usize,
    /// GA: outer generations and the best fitness after each.
    pub history: Vec<f64>,
    /// GA: distinct distributions scored.
    pub distributions: usize,
    /// Exhaustive: how the scenario space splits.
    pub counts: Option<ScenarioCounts>,
    /// Indices into `evaluations` of the Pareto front (time, walking, ergonomic load).
    pub pareto: Vec<usize>,
    /// Wall-clock seconds.
    pub elapsed_s: f64,
    /// GA settings, if the GA ran.
    pub params: Option<ga::GaParams>,
}

/// Search the allocation of `wp` scored with `weights`; `progress` shows a progress bar on
/// a terminal (exhaustive search).
pub fn optimize(
    wp: &Workplace,
    weights: &Weights,
    method: Method,
    progress: bool,
) -> Result<OptimizeResult, HrtaError> {
    let t0 = std::time::Instant::now();
    let problem = Problem::new(wp)?;
    let mut r = match method {
        Method::Ga(params) => {
            let mut ev = Evaluator::new(wp, *weights);
            let g = ga::run(&problem, &mut ev, &params)?;
            OptimizeResult {
                method: "ga",
                best: g.best,
                simulations: ev.simulations,
                requests: ev.requests,
                evaluations: ev.into_evaluations(),
                history: g.history,
                distributions: g.distributions,
                counts: None,
                pareto: Vec::new(),
                elapsed_s: 0.0,
                params: Some(params),
            }
        }
        Method::Exhaustive => {
            let (counts, evaluations) = exhaustive::run(&problem, weights, progress)?;
            let best = best_of(&evaluations)
                .cloned()
                .ok_or_else(|| HrtaError::Allocation {
                    reason: "no allocation lets every agent do its tasks in a feasible order"
                        .into(),
                })?;
            OptimizeResult {
                method: "exhaustive",
                best,
                simulations: counts.simulated as usize,
                requests: evaluations.len(),
                evaluations,
                history: Vec::new(),
                distributions: 0,
                counts: Some(counts),
                pareto: Vec::new(),
                elapsed_s: 0.0,
                params: None,
            }
        }
    };
    r.pareto = pareto::front(&r.evaluations);
    r.elapsed_s = t0.elapsed().as_secs_f64();
    Ok(r)
}

/// The evaluation with the highest fitness (the first among equals).
pub fn best_of(evals: &[Evaluation]) -> Option<&Evaluation> {
    evals
        .iter()
        .fold(None, |best: Option<&Evaluation>, e| match best {
            Some(b) if b.fitness.value >= e.fitness.value => Some(b),
            _ if e.is_feasible() => Some(e),
            other => other,
        })
}

fn tasks_of(wp: &Workplace, e: &Evaluation, kind: AgentKind) -> Vec<usize> {
    wp.agents
        .iter()
        .position(|a| a.kind == kind)
        .map_or(Vec::new(), |a| e.allocation.numbers(a))
}

fn allocation_text(wp: &Workplace, e: &Evaluation) -> String {
    wp.agents
        .iter()
        .enumerate()
        .map(|(a, g)| format!("{}={:?}", g.id, e.allocation.numbers(a)))
        .collect::<Vec<_>>()
        .join(" ")
}

impl OptimizeResult {
    fn index_of_best(&self) -> Option<usize> {
        self.evaluations
            .iter()
            .position(|e| e.allocation == self.best.allocation)
    }

    /// The human-readable summary.
    pub fn to_text(&self, wp: &Workplace) -> String {
        let mut s = String::new();
        let b = &self.best;
        let problem = Problem::new(wp).ok();
        let _ = writeln!(s, "{} — {} search", wp.name, self.method);
        let _ = writeln!(s, "best allocation: {}", allocation_text(wp, b));
        if let Some(p) = &problem {
            let _ = writeln!(
                s,
                "{}",
                p.distribution_text(&p.distribution_of(&b.allocation))
            );
        }
        let _ = writeln!(
            s,
            "total time {:.2} s, walking {:.2} m, workers' ergonomic load {:.1}",
            b.total_time_s, b.walking_m, b.ergo
        );
        for (a, g) in wp.agents.iter().enumerate() {
            let (t, w, q) = b.agents[a];
            let _ = writeln!(
                s,
                "  {} `{}`: {t:.2} s, walking {w:.2} m, waiting {q:.2} s",
                g.kind.name(),
                g.id
            );
        }
        let f = &b.fitness;
        let _ = writeln!(
            s,
            "fitness {:.4} (p_n {:.4}, t_n {:.4}, s_n {:.4})",
            f.value, f.progress, f.waiting, f.distance
        );
        let _ = writeln!(
            s,
            "fitness calls (simulations) {}, requests {}, {:.2} s",
            self.simulations, self.requests, self.elapsed_s
        );
        if !self.history.is_empty() {
            let h: Vec<String> = self.history.iter().map(|x| format!("{x:.4}")).collect();
            let _ = writeln!(
                s,
                "generations {} (best per generation: {}), distributions scored {}",
                self.history.len(),
                h.join(" "),
                self.distributions
            );
        }
        if let Some(c) = &self.counts {
            let _ = writeln!(
                s,
                "scenarios {}: {} give a task to an agent that cannot do it, {} break the precedence within an agent, {} deadlock across agents, {} simulated",
                c.scenarios, c.incapable, c.out_of_order, c.deadlocking, c.simulated
            );
        }
        let _ = writeln!(
            s,
            "Pareto front (total time, walking, ergonomic load), {} allocations:",
            self.pareto.len()
        );
        let mut front: Vec<&Evaluation> =
            self.pareto.iter().map(|&i| &self.evaluations[i]).collect();
        front.sort_by(|a, b| a.total_time_s.total_cmp(&b.total_time_s));
        for e in front.iter().take(20) {
            let _ = writeln!(
                s,
                "  {:>7.2} s {:>6.2} m {:>5.1}  fitness {:.4}  {}",
                e.total_time_s,
                e.walking_m,
                e.ergo,
                e.fitness.value,
                allocation_text(wp, e)
            );
        }
        if front.len() > 20 {
            let _ = writeln!(s, "  … {} more (see --csv)", front.len() - 20);
        }
        s
    }

    /// One CSV row per evaluated allocation.
    pub fn to_csv(&self, wp: &Workplace) -> Result<String, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "allocation",
            "fitness",
            "p_n",
            "t_n",
            "s_n",
            "total_time_s",
            "walking_m",
            "ergo",
            "end",
            "pareto",
            "infeasible",
        ])?;
        for (i, e) in self.evaluations.iter().enumerate() {
            w.write_record([
                allocation_text(wp, e),
                format!("{:.6}", e.fitness.value),
                format!("{:.6}", e.fitness.progress),
                format!("{:.6}", e.fitness.waiting),
                format!("{:.6}", e.fitness.distance),
                format!("{:.3}", e.total_time_s),
                format!("{:.3}", e.walking_m),
                format!("{:.3}", e.ergo),
                e.end
                    .map_or("-".into(), |x| format!("{x:?}").to_lowercase()),
                self.pareto.contains(&i).to_string(),
                e.infeasible.clone().unwrap_or_default(),
            ])?;
        }
        let bytes = w.into_inner().map_err(|e| e.into_error())?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The machine-readable summary.
    pub fn to_json(&self, wp: &Workplace) -> serde_json::Value {
        let b = &self.best;
        let alloc: serde_json::Map<String, serde_json::Value> = wp
            .agents
            .iter()
            .enumerate()
            .map(|(a, g)| (g.id.clone(), serde_json::json!(b.allocation.numbers(a))))
            .collect();
        let front: Vec<serde_json::Value> = self
            .pareto
            .iter()
            .map(|&i| {
                let e = &self.evaluations[i];
                serde_json::json!({
                    "allocation": wp.agents.iter().enumerate()
                        .map(|(a, g)| (g.id.clone(), serde_json::json!(e.allocation.numbers(a))))
                        .collect::<serde_json::Map<_, _>>(),
                    "total_time_s": e.total_time_s,
                    "walking_m": e.walking_m,
                    "ergo": e.ergo,
                    "fitness": e.fitness.value,
                })
            })
            .collect();
        serde_json::json!({
            "workplace": wp.name,
            "method": self.method,
            "worker": tasks_of(wp, b, AgentKind::Worker),
            "robot": tasks_of(wp, b, AgentKind::Robot),
            "allocation": alloc,
            "total_time_s": b.total_time_s,
            "walking_m": b.walking_m,
            "ergo": b.ergo,
            "fitness": b.fitness.value,
            "fitness_terms": b.fitness,
            "fitness_calls": self.simulations,
            "requests": self.requests,
            "generations": self.history.len(),
            "history": self.history,
            "distributions": self.distributions,
            "scenarios": self.counts,
            "params": self.params,
            "elapsed_s": self.elapsed_s,
            "pareto": front,
        })
    }

    /// The Pareto scatter as SVG.
    pub fn pareto_svg(&self, wp: &Workplace) -> String {
        pareto::svg(
            &self.evaluations,
            &self.pareto,
            self.index_of_best(),
            &format!(
                "{} — {} allocations ({})",
                wp.name,
                self.evaluations.len(),
                self.method
            ),
        )
    }
}
