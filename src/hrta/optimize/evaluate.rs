//! The fitness function of the optimizer: simulate an allocation and score it (SPEC §5),
//! score 0 with the reason when it cannot run, never simulate the same allocation twice, and
//! count what was asked for and what was simulated.

use crate::hrta::allocation::Allocation;
use crate::hrta::fitness::{Fitness, fitness};
use crate::hrta::sim::{EndReason, Outcome, SimState, Simulator};
use crate::hrta::workplace::{AgentKind, Weights, Workplace};
use serde::Serialize;
use std::collections::HashMap;

/// One scored allocation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// What was scored.
    pub allocation: Allocation,
    /// Its fitness (all zero when infeasible).
    pub fitness: Fitness,
    /// Why it could not be simulated, if it could not.
    pub infeasible: Option<String>,
    /// Time until every agent was back at its initial position.
    pub total_time_s: f64,
    /// Walking of all agents.
    pub walking_m: f64,
    /// Ergonomic load taken by the workers.
    pub ergo: f64,
    /// Per agent: (time, walking, waiting).
    pub agents: Vec<(f64, f64, f64)>,
    /// How the run ended (`None` when not simulated).
    pub end: Option<EndReason>,
}

impl Evaluation {
    /// The score of an allocation that is not simulated.
    pub fn infeasible(allocation: Allocation, reason: String) -> Self {
        Self {
            agents: vec![(0.0, 0.0, 0.0); allocation.sequences.len()],
            allocation,
            fitness: Fitness::INFEASIBLE,
            infeasible: Some(reason),
            total_time_s: 0.0,
            walking_m: 0.0,
            ergo: 0.0,
            end: None,
        }
    }

    fn from_outcome(wp: &Workplace, allocation: Allocation, out: &Outcome, w: &Weights) -> Self {
        Self {
            fitness: fitness(wp, out, w),
            infeasible: None,
            total_time_s: out.total_time_s,
            walking_m: out.agents.iter().map(|a| a.walking_m).sum(),
            ergo: out
                .agents
                .iter()
                .zip(&wp.agents)
                .filter(|(_, g)| g.kind == AgentKind::Worker)
                .map(|(a, _)| a.ergo)
                .sum(),
            agents: out
                .agents
                .iter()
                .map(|a| (a.time_s, a.walking_m, a.waiting_s))
                .collect(),
            end: Some(out.end),
            allocation,
        }
    }

    /// True when it was simulated.
    pub fn is_feasible(&self) -> bool {
        self.infeasible.is_none()
    }
}

/// Score `alloc` without a cache: check it, simulate it if it passes.
pub fn evaluate_once(
    sim: &Simulator<'_>,
    state: &mut SimState,
    weights: &Weights,
    alloc: &Allocation,
) -> Evaluation {
    if let Err(e) = alloc.check(sim.wp) {
        let reason = match e {
            crate::hrta::HrtaError::Allocation { reason } => reason,
            other => other.to_string(),
        };
        return Evaluation::infeasible(alloc.clone(), reason);
    }
    let out = sim.run(alloc, state);
    Evaluation::from_outcome(sim.wp, alloc.clone(), &out, weights)
}

/// The cached, counting fitness function.
#[derive(Debug)]
pub struct Evaluator<'w> {
    sim: Simulator<'w>,
    state: SimState,
    weights: Weights,
    cache: HashMap<Allocation, usize>,
    evaluations: Vec<Evaluation>,
    /// Fitness requests, including those answered from the cache.
    pub requests: usize,
    /// Simulations run (distinct feasible allocations): the fitness calls.
    pub simulations: usize,
}

impl<'w> Evaluator<'w> {
    /// A fitness function for `wp` with `weights`.
    pub fn new(wp: &'w Workplace, weights: Weights) -> Self {
        Self {
            sim: Simulator::new(wp),
            state: SimState::new(wp),
            weights,
            cache: HashMap::new(),
            evaluations: Vec::new(),
            requests: 0,
            simulations: 0,
        }
    }

    /// The workplace.
    pub fn workplace(&self) -> &'w Workplace {
        self.sim.wp
    }

    /// Score an allocation (from the cache if it was scored before).
    pub fn evaluate(&mut self, alloc: &Allocation) -> &Evaluation {
        self.requests += 1;
        if let Some(&i) = self.cache.get(alloc) {
            return &self.evaluations[i];
        }
        let e = evaluate_once(&self.sim, &mut self.state, &self.weights, alloc);
        if e.is_feasible() {
            self.simulations += 1;
        }
        self.cache.insert(alloc.clone(), self.evaluations.len());
        self.evaluations.push(e);
        let last = self.evaluations.len() - 1;
        &self.evaluations[last]
    }

    /// Every distinct allocation scored so far, in the order first asked for.
    pub fn evaluations(&self) -> &[Evaluation] {
        &self.evaluations
    }

    /// Give up the scored allocations.
    pub fn into_evaluations(self) -> Vec<Evaluation> {
        self.evaluations
    }
}
