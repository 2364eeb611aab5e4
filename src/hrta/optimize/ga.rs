//! Paper 2's two-layer genetic algorithm. The outer GA evolves distributions (which agent
//! does which task; population 6, crossover fraction 0.65); a distribution's fitness is the
//! best found by an inner GA over sequence indices per agent (population 8, crossover 0.4).
//! Both stop when their best improved by less than 0.005 over the last two generations.
//! Seeded; every allocation is simulated at most once (the evaluator's cache).
//!
//! Operators, in the spirit of MATLAB's `ga` that the paper used: one elite, binary
//! tournament selection, scattered (uniform) crossover, and mutation that changes at least one
//! gene (a distribution gene moves the task to another agent; a sequence gene is reset at
//! random or stepped by up to ±3 orders).
//!
//! With `capable_only` (the default) distribution genes are drawn only from the agents able
//! to do the task, so no individual is wasted on a distribution that scores 0; scattered
//! crossover of such parents stays capable. Switch it off to sample as paper 2 does (any
//! agent, incapable distributions score 0).

use super::evaluate::{Evaluation, Evaluator};
use super::problem::{Distribution, Problem};
use super::sequences::SequenceSpace;
use crate::hrta::error::HrtaError;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::collections::HashMap;

/// Settings of the two layers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GaParams {
    /// Outer (distribution) population.
    pub dist_population: usize,
    /// Outer crossover fraction.
    pub dist_crossover: f64,
    /// Inner (sequence) population.
    pub seq_population: usize,
    /// Inner crossover fraction.
    pub seq_crossover: f64,
    /// Stop when the best improved by less than this ...
    pub tolerance: f64,
    /// ... over this many generations.
    pub stall_generations: usize,
    /// Hard limit of generations per layer.
    pub max_generations: usize,
    /// Individuals copied unchanged into the next generation.
    pub elite: usize,
    /// Draw distribution genes only from the agents able to do each task.
    pub capable_only: bool,
    /// Random seed.
    pub seed: u64,
}

impl Default for GaParams {
    fn default() -> Self {
        Self {
            dist_population: 6,
            dist_crossover: 0.65,
            seq_population: 8,
            seq_crossover: 0.4,
            tolerance: 0.005,
            stall_generations: 2,
            max_generations: 50,
            elite: 1,
            capable_only: true,
            seed: 0,
        }
    }
}

impl GaParams {
    /// Refuse settings that cannot run.
    pub fn check(&self) -> Result<(), HrtaError> {
        let bad = |m: &str| Err(HrtaError::Usage(m.to_string()));
        if self.dist_population < 2 || self.seq_population < 2 {
            return bad("GA populations need at least 2 individuals");
        }
        if !(0.0..=1.0).contains(&self.dist_crossover) || !(0.0..=1.0).contains(&self.seq_crossover)
        {
            return bad("crossover fractions lie between 0 and 1");
        }
        if self.elite >= self.dist_population.min(self.seq_population) {
            return bad("the elite must be smaller than the populations");
        }
        if self.stall_generations == 0 || self.max_generations == 0 {
            return bad("stall and maximum generations must be at least 1");
        }
        if !self.tolerance.is_finite() || self.tolerance < 0.0 {
            return bad("the tolerance must be zero or positive");
        }
        Ok(())
    }
}

/// What a GA run found.
#[derive(Debug, Clone)]
pub struct GaResult {
    /// The best allocation scored.
    pub best: Evaluation,
    /// Outer generations run (the initial population counts as the first).
    pub generations: usize,
    /// Best fitness after each outer generation.
    pub history: Vec<f64>,
    /// Distinct distributions scored.
    pub distributions: usize,
}

/// Run the two-layer GA with the evaluator `ev`.
pub fn run(
    problem: &Problem<'_>,
    ev: &mut Evaluator<'_>,
    p: &GaParams,
) -> Result<GaResult, HrtaError> {
    p.check()?;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let n = problem.tasks();
    let k = problem.agents();
    let mut memo: HashMap<Distribution, f64> = HashMap::new();
    let mut best: Option<Evaluation> = None;
    let mut score = |d: &Distribution,
                     rng: &mut ChaCha8Rng,
                     ev: &mut Evaluator<'_>|
     -> Result<f64, HrtaError> {
        if let Some(&f) = memo.get(d) {
            return Ok(f);
        }
        let f = match problem.incapable(d) {
            Some(_) => 0.0,
            None => {
                let e = inner(problem, ev, p, d, rng)?;
                let f = e.fitness.value;
                if best.as_ref().is_none_or(|b| f > b.fitness.value) {
                    best = Some(e);
                }
                f
            }
        };
        memo.insert(d.clone(), f);
        Ok(f)
    };
    // Per task, the agents a gene may name.
    let choices: Vec<Vec<u8>> = (0..n)
        .map(|t| {
            (0..k as u8)
                .filter(|&a| {
                    !p.capable_only || problem.wp.can_do(problem.wp.agents[a as usize].kind, t)
                })
                .collect()
        })
        .collect();
    if let Some(t) = choices.iter().position(Vec::is_empty) {
        return Err(HrtaError::Allocation {
            reason: format!(
                "no agent can do task {} ({})",
                t + 1,
                problem.wp.tasks[t].name
            ),
        });
    }
    let mut pop: Vec<Distribution> = (0..p.dist_population)
        .map(|_| {
            (0..n)
                .map(|t| choices[t][rng.random_range(0..choices[t].len())])
                .collect()
        })
        .collect();
    let mut fit = Vec::with_capacity(pop.len());
    for d in &pop {
        fit.push(score(d, &mut rng, ev)?);
    }
    let mut history = vec![max(&fit)];
    while !stalled(&history, p) {
        let next = breed(&pop, &fit, p.dist_crossover, p.elite, &mut rng, |d, rng| {
            mutate_distribution(d, &choices, rng)
        });
        fit.clear();
        for d in &next {
            fit.push(score(d, &mut rng, ev)?);
        }
        pop = next;
        history.push(max(&fit).max(*history.last().unwrap_or(&0.0)));
    }
    let distributions = memo.len();
    let best = match best {
        Some(b) => b,
        None => {
            return Err(HrtaError::Allocation {
                reason: "no distribution the GA tried lets every agent do its tasks".into(),
            });
        }
    };
    Ok(GaResult {
        best,
        generations: history.len(),
        history,
        distributions,
    })
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

fn stalled(history: &[f64], p: &GaParams) -> bool {
    let g = history.len();
    if g >= p.max_generations {
        return true;
    }
    g > p.stall_generations && history[g - 1] - history[g - 1 - p.stall_generations] < p.tolerance
}

/// The inner GA: the best order of each agent's share for distribution `d`.
fn inner(
    problem: &Problem<'_>,
    ev: &mut Evaluator<'_>,
    p: &GaParams,
    d: &Distribution,
    rng: &mut ChaCha8Rng,
) -> Result<Evaluation, HrtaError> {
    let spaces = problem.spaces(d)?;
    let sizes: Vec<u64> = spaces.iter().map(SequenceSpace::len).collect();
    let mut best: Option<Evaluation> = None;
    let mut score = |idx: &Vec<u64>, ev: &mut Evaluator<'_>| {
        let alloc = problem.allocation(&spaces, idx);
        let e = ev.evaluate(&alloc);
        let f = e.fitness.value;
        if best.as_ref().is_none_or(|b| f > b.fitness.value) {
            best = Some(e.clone());
        }
        f
    };
    let mut pop: Vec<Vec<u64>> = (0..p.seq_population)
        .map(|_| sizes.iter().map(|&s| rng.random_range(0..s)).collect())
        .collect();
    let mut fit: Vec<f64> = pop.iter().map(|i| score(i, ev)).collect();
    let mut history = vec![max(&fit)];
    while !stalled(&history, p) {
        let next = breed(&pop, &fit, p.seq_crossover, p.elite, rng, |g, rng| {
            mutate_sequence(g, &sizes, rng)
        });
        fit = next.iter().map(|i| score(i, ev)).collect();
        pop = next;
        history.push(max(&fit).max(*history.last().unwrap_or(&0.0)));
    }
    best.ok_or_else(|| HrtaError::Usage("empty sequence population".into()))
}

/// One generation: elite, crossover children, mutation children.
fn breed<G: Clone>(
    pop: &[Vec<G>],
    fit: &[f64],
    crossover: f64,
    elite: usize,
    rng: &mut ChaCha8Rng,
    mut mutate: impl FnMut(&mut Vec<G>, &mut ChaCha8Rng),
) -> Vec<Vec<G>> {
    let n = pop.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| fit[b].total_cmp(&fit[a]).then(a.cmp(&b)));
    let mut next: Vec<Vec<G>> = order[..elite].iter().map(|&i| pop[i].clone()).collect();
    let kids = n - elite;
    let n_cross = ((crossover * kids as f64).round() as usize).min(kids);
    let pick = |rng: &mut ChaCha8Rng| {
        let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
        if fit[a] >= fit[b] { a } else { b }
    };
    for _ in 0..n_cross {
        let (a, b) = (pick(rng), pick(rng));
        let child = pop[a]
            .iter()
            .zip(&pop[b])
            .map(|(x, y)| {
                if rng.random_bool(0.5) {
                    x.clone()
                } else {
                    y.clone()
                }
            })
            .collect();
        next.push(child);
    }
    while next.len() < n {
        let mut child = pop[pick(rng)].clone();
        mutate(&mut child, rng);
        next.push(child);
    }
    next
}

fn mutate_distribution(d: &mut Distribution, choices: &[Vec<u8>], rng: &mut ChaCha8Rng) {
    let movable: Vec<usize> = (0..d.len()).filter(|&t| choices[t].len() > 1).collect();
    if movable.is_empty() {
        return;
    }
    let rate = 1.0 / d.len() as f64;
    let mut changed = false;
    for &t in &movable {
        if rng.random_bool(rate) {
            d[t] = other_agent(d[t], &choices[t], rng);
            changed = true;
        }
    }
    if !changed {
        let t = movable[rng.random_range(0..movable.len())];
        d[t] = other_agent(d[t], &choices[t], rng);
    }
}

/// Another agent than `a` from `choices` (which holds at least two).
fn other_agent(a: u8, choices: &[u8], rng: &mut ChaCha8Rng) -> u8 {
    let others: Vec<u8> = choices.iter().copied().filter(|&c| c != a).collect();
    others[rng.random_range(0..others.len())]
}

fn mutate_sequence(g: &mut [u64], sizes: &[u64], rng: &mut ChaCha8Rng) {
    let movable: Vec<usize> = (0..g.len()).filter(|&i| sizes[i] > 1).collect();
    if movable.is_empty() {
        return;
    }
    let i = movable[rng.random_range(0..movable.len())];
    let s = sizes[i];
    let old = g[i];
    if rng.random_bool(0.5) {
        let v = rng.random_range(0..s - 1);
        g[i] = if v >= old { v + 1 } else { v };
    } else {
        let step = rng.random_range(1..=3u64).min(s - 1);
        g[i] = if rng.random_bool(0.5) {
            (old + step) % s
        } else {
            (old + s - step) % s
        };
    }
}
