//! The reference the planner is tested against: every valid maximal assembly sequence from
//! the query's state, enumerated one by one, rated with the cell's own predicates.
//!
//! Nothing here is shared with the fast planner except the types: steps are checked with
//! [`supported`], [`gripper_can_place`] and [`adjacent_to_placed`] on plain `bool` slices,
//! criteria are evaluated from the criteria file's values in thousandths, and the value of a
//! sequence follows the definitions literally. Exponential; for products of about ten
//! components.

use super::api::{Availability, Query};
use super::criteria::{Criteria, CriterionKind, Mode};
use super::error::PlanError;
use super::model::Agent;
use crate::cell::{
    ComponentId, Neighbours, Product, TOUCH_TOLERANCE, adjacent_to_placed, gripper_can_place,
    supported,
};
use std::collections::HashMap;

/// The best sequence starting with one component.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BruteStep {
    /// The first step.
    pub component: ComponentId,
    /// Reachable progress ρ of the best sequence.
    pub progress: usize,
    /// Components placed at its end.
    pub final_progress: usize,
    /// Its cost in thousandths.
    pub cost_milli: u64,
}

struct Reference<'a> {
    product: &'a Product,
    n: Neighbours,
    criteria: &'a Criteria,
    s0: usize,
    j: usize,
    best: HashMap<ComponentId, (usize, usize, u64)>,
}

fn milli(c: f64) -> u64 {
    (c * 1000.0).round() as u64
}

/// Availability state along one sequence.
#[derive(Clone)]
enum Supply {
    Components(Vec<bool>),
    Kinds(HashMap<String, usize>),
}

impl Supply {
    /// Use the item for component `c` if there is one.
    fn take(&mut self, product: &Product, c: ComponentId) -> bool {
        match self {
            Supply::Components(v) => std::mem::replace(&mut v[c.index()], false),
            Supply::Kinds(k) => match k.get_mut(&product.component(c).kind) {
                Some(count) if *count > 0 => {
                    *count -= 1;
                    true
                }
                _ => false,
            },
        }
    }
}

impl Reference<'_> {
    /// Cost (thousandths, without changeover) and agent of placing `c`, or `None`.
    fn step(&self, placed: &[bool], c: ComponentId) -> Option<(u64, Agent)> {
        if placed[c.index()] || !supported(&self.n, placed, c) {
            return None;
        }
        let comp = self.product.component(c);
        let manual = self.criteria.gripper_rule && !gripper_can_place(&self.n, placed, c);
        let mut cost = milli(self.criteria.basic_cost);
        for cr in &self.criteria.criteria {
            let holds = match cr.kind {
                CriterionKind::ManualStep => manual,
                CriterionKind::Changeover => continue,
                CriterionKind::Adjacency => !adjacent_to_placed(&self.n, placed, c),
                CriterionKind::Dangerous => {
                    let sel = &cr.selector;
                    manual
                        && (sel.components.contains(&comp.name)
                            || sel.kinds.contains(&comp.kind)
                            || sel.min_z.is_some_and(|z| comp.min.z >= z - TOUCH_TOLERANCE))
                }
                CriterionKind::LowerLayerFirst => self.product.ids().any(|o| {
                    !placed[o.index()]
                        && self.product.component(o).min.z < comp.min.z - TOUCH_TOLERANCE
                }),
            };
            if holds {
                match cr.mode {
                    Mode::Hard => return None,
                    Mode::Soft => cost += milli(cr.cost),
                }
            }
        }
        Some((cost, if manual { Agent::Human } else { Agent::Robot }))
    }

    fn changeover(&self, prev: Option<Agent>, agent: Agent) -> u64 {
        let differs = prev.is_some_and(|p| p != agent);
        self.criteria
            .criteria
            .iter()
            .filter(|c| differs && c.kind == CriterionKind::Changeover)
            .map(|c| milli(c.cost))
            .sum()
    }

    #[allow(clippy::too_many_arguments)]
    fn dfs(
        &mut self,
        placed: &mut Vec<bool>,
        prev: Option<Agent>,
        cost: u64,
        steps: usize,
        first: Option<ComponentId>,
        matched: usize,
        blocked: bool,
        supply: &Supply,
    ) {
        let mut any = false;
        for c in self.product.ids() {
            let Some((step_cost, agent)) = self.step(placed, c) else {
                continue;
            };
            any = true;
            let mut next_supply = supply.clone();
            let (mut m, mut b) = (matched, blocked);
            if !b && m < self.j {
                if next_supply.take(self.product, c) {
                    m += 1;
                } else {
                    b = true;
                }
            }
            placed[c.index()] = true;
            let total = cost + step_cost + self.changeover(prev, agent);
            self.dfs(
                placed,
                Some(agent),
                total,
                steps + 1,
                first.or(Some(c)),
                m,
                b,
                &next_supply,
            );
            placed[c.index()] = false;
        }
        if let (false, Some(first)) = (any, first) {
            let rho = self.s0
                + if matched < self.j && matched < steps {
                    matched
                } else {
                    steps
                };
            let value = (rho, self.s0 + steps, cost);
            let better = |old: &(usize, usize, u64)| {
                (value.0, value.1, std::cmp::Reverse(value.2))
                    > (old.0, old.1, std::cmp::Reverse(old.2))
            };
            match self.best.get(&first) {
                Some(old) if !better(old) => {}
                _ => {
                    self.best.insert(first, value);
                }
            }
        }
    }
}

/// The best sequence for every possible first step from the query's state, best first
/// (by progress, then final progress, then cost, then component id).
pub fn best_per_first_step(
    product: &Product,
    criteria: &Criteria,
    query: &Query,
) -> Result<Vec<BruteStep>, PlanError> {
    let mut placed = vec![false; product.len()];
    for c in query.built.iter() {
        if c.index() >= product.len() {
            return Err(PlanError::InvalidState(format!(
                "component {c} does not exist"
            )));
        }
        placed[c.index()] = true;
    }
    let unplaced: Vec<ComponentId> = product.ids().filter(|c| !placed[c.index()]).collect();
    let (supply, j) = match &query.available {
        Availability::All => (Supply::Components(vec![false; product.len()]), 0),
        Availability::Components(ids) => {
            let mut v = vec![false; product.len()];
            for id in ids {
                if id.index() < product.len() && !placed[id.index()] {
                    v[id.index()] = true;
                }
            }
            let j = v.iter().filter(|&&b| b).count();
            (Supply::Components(v), j)
        }
        Availability::Kinds(list) => {
            let mut counts: HashMap<String, usize> = HashMap::new();
            for (k, c) in list {
                *counts.entry(k.clone()).or_default() += c;
            }
            let j = counts
                .iter()
                .map(|(k, &c)| {
                    c.min(
                        unplaced
                            .iter()
                            .filter(|&&u| product.component(u).kind == *k)
                            .count(),
                    )
                })
                .sum();
            (Supply::Kinds(counts), j)
        }
    };
    let mut r = Reference {
        product,
        n: Neighbours::of(product),
        criteria,
        s0: product.len() - unplaced.len(),
        j,
        best: HashMap::new(),
    };
    r.dfs(&mut placed, query.last_agent, 0, 0, None, 0, false, &supply);
    let mut out: Vec<BruteStep> = r
        .best
        .into_iter()
        .map(
            |(component, (progress, final_progress, cost_milli))| BruteStep {
                component,
                progress,
                final_progress,
                cost_milli,
            },
        )
        .collect();
    out.sort_by(|a, b| {
        b.progress
            .cmp(&a.progress)
            .then(b.final_progress.cmp(&a.final_progress))
            .then(a.cost_milli.cmp(&b.cost_milli))
            .then(a.component.cmp(&b.component))
    });
    Ok(out)
}
