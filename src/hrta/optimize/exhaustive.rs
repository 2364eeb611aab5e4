//! Exhaustive search: every distribution and every pair (tuple) of precedence-feasible
//! orders, simulated in parallel (rayon) with a progress bar on a terminal. Proves what the
//! GA finds on small workplaces; for six tasks and two agents paper 2 counts 5,040 scenarios.

use super::evaluate::{Evaluation, evaluate_once};
use super::problem::{Distribution, Problem, factorial};
use crate::hrta::error::HrtaError;
use crate::hrta::sim::{SimState, Simulator};
use crate::hrta::workplace::Weights;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

/// Most allocations an exhaustive search will simulate.
pub const MAX_SCENARIOS: u128 = 2_000_000;

/// How the scenario space splits up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct ScenarioCounts {
    /// All distributions × all orders of each agent's share (paper 2's count).
    pub scenarios: u128,
    /// Of those, with a task given to an agent that cannot do it.
    pub incapable: u128,
    /// Of the rest, with an order that breaks the precedence within an agent.
    pub out_of_order: u128,
    /// Of the rest, whose orders deadlock across agents.
    pub deadlocking: u128,
    /// Simulated: the rest.
    pub simulated: u128,
}

/// Count the scenarios of `problem` and list the allocations worth simulating.
pub fn enumerate(
    problem: &Problem<'_>,
) -> Result<(ScenarioCounts, Vec<crate::hrta::Allocation>), HrtaError> {
    let (n, k) = (problem.tasks(), problem.agents());
    let distributions = (k as u128).checked_pow(n as u32).unwrap_or(u128::MAX);
    if distributions > MAX_SCENARIOS {
        return Err(too_many(distributions));
    }
    let mut counts = ScenarioCounts::default();
    let mut todo = Vec::new();
    let mut d: Distribution = vec![0; n];
    for _ in 0..distributions {
        let all: u128 = (0..k)
            .map(|a| factorial(d.iter().filter(|&&x| x as usize == a).count()))
            .product();
        counts.scenarios += all;
        if problem.incapable(&d).is_some() {
            counts.incapable += all;
        } else {
            let spaces = problem.spaces(&d)?;
            let feasible: u128 = spaces.iter().map(|s| s.len() as u128).product();
            counts.out_of_order += all - feasible;
            if todo.len() as u128 + feasible > MAX_SCENARIOS {
                return Err(too_many(todo.len() as u128 + feasible));
            }
            let mut idx = vec![0u64; k];
            for _ in 0..feasible {
                todo.push(problem.allocation(&spaces, &idx));
                for (a, s) in spaces.iter().enumerate() {
                    idx[a] += 1;
                    if idx[a] < s.len() {
                        break;
                    }
                    idx[a] = 0;
                }
            }
        }
        for g in d.iter_mut() {
            *g += 1;
            if (*g as usize) < k {
                break;
            }
            *g = 0;
        }
    }
    Ok((counts, todo))
}

fn too_many(n: u128) -> HrtaError {
    HrtaError::Usage(format!(
        "{n} scenarios are too many for an exhaustive search (limit {MAX_SCENARIOS}); use --method ga"
    ))
}

/// Simulate every feasible allocation of `problem` in parallel; `progress` shows a bar on
/// standard error when it is a terminal. Returns the counts and every evaluation (deadlocking
/// ones scored 0 with their reason), in enumeration order.
pub fn run(
    problem: &Problem<'_>,
    weights: &Weights,
    progress: bool,
) -> Result<(ScenarioCounts, Vec<Evaluation>), HrtaError> {
    let (mut counts, todo) = enumerate(problem)?;
    let sim = Simulator::new(problem.wp);
    let bar = progress_bar(todo.len() as u64, progress);
    let evals: Vec<Evaluation> = todo
        .par_iter()
        .map_init(
            || SimState::new(problem.wp),
            |st, alloc| {
                let e = evaluate_once(&sim, st, weights, alloc);
                bar.inc(1);
                e
            },
        )
        .collect();
    bar.finish_and_clear();
    counts.deadlocking = evals.iter().filter(|e| !e.is_feasible()).count() as u128;
    counts.simulated = evals.len() as u128 - counts.deadlocking;
    Ok((counts, evals))
}

/// A progress bar drawn on standard error only when asked and when it is a terminal.
pub fn progress_bar(len: u64, show: bool) -> ProgressBar {
    use std::io::IsTerminal;
    let target = if show && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(len), target);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} scenarios, {eta} left") {
        bar.set_style(style);
    }
    bar
}
