//! The implicit state graph: per-component masks from the cell's neighbour relation and the
//! criteria compiled against a product, so that a step can be rated with a few bit
//! operations. Successors are generated on demand; no edge lists are stored.

use super::bits::StateSet;
use super::criteria::{Criteria, CriterionKind, Mode};
use super::error::PlanError;
use crate::cell::{ComponentId, Direction, Neighbours, Product, TOUCH_TOLERANCE};
use serde::{Deserialize, Serialize};

/// Who places a component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Agent {
    /// The robot with its two-finger gripper.
    Robot,
    /// The human operator (a manual step).
    Human,
}

impl Agent {
    /// 0 for the robot, 1 for the human (table index).
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// Per-component masks and dangerous-step weights.
#[derive(Clone, Copy, Debug)]
struct Local<S> {
    x_nb: S,
    y_nb: S,
    nb: S,
    lower: S,
    danger_cost: u32,
    danger_hard: bool,
}

/// The summed soft cost and the hardness of all criteria testing one condition.
#[derive(Clone, Copy, Debug, Default)]
struct Weight {
    cost: u32,
    hard: bool,
}

/// The rating of one step: its cost in units and who does it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rating {
    /// Basic cost plus soft penalties, without changeover.
    pub cost: u32,
    /// Who places the component.
    pub agent: Agent,
}

/// The state graph of one product under one set of criteria.
#[derive(Clone, Debug)]
pub(crate) struct StepModel<S> {
    /// Number of components.
    pub n: usize,
    /// All components.
    pub full: S,
    ground: S,
    supported: Vec<(usize, S)>,
    support: Vec<S>,
    /// Per component, the components standing on it (the inverse of `support`).
    dependents: Vec<S>,
    local: Vec<Local<S>>,
    gripper_rule: bool,
    basic: u32,
    manual_w: Weight,
    adjacency_w: Weight,
    lower_w: Weight,
    /// Cost of a robot↔human changeover, in units (0 when not a criterion).
    pub changeover: u32,
    /// Thousandths of a cost unit per internal unit.
    pub unit_milli: u64,
    /// An upper bound on one step's cost including changeover, in units.
    pub max_edge: u64,
    /// Whether any hard criterion exists.
    pub has_hard: bool,
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn milli(cost: f64) -> u64 {
    (cost * 1000.0).round() as u64
}

fn mask<S: StateSet>(ids: impl IntoIterator<Item = ComponentId>) -> S {
    ids.into_iter().fold(S::empty(), |m, c| m.with(c.index()))
}

impl<S: StateSet> StepModel<S> {
    /// Compile `criteria` against `product`.
    pub fn new(product: &Product, criteria: &Criteria) -> Result<StepModel<S>, PlanError> {
        let n = product.len();
        if n > S::CAPACITY {
            return Err(PlanError::TooManyComponents {
                components: n,
                max: S::CAPACITY,
            });
        }
        let neighbours = Neighbours::of(product);
        let dir = |c: ComponentId, d: Direction| mask::<S>(neighbours.get(c, d).iter().copied());
        let mut m = StepModel {
            n,
            full: S::first_n(n),
            ground: S::empty(),
            supported: Vec::new(),
            support: Vec::with_capacity(n),
            dependents: vec![S::empty(); n],
            local: Vec::with_capacity(n),
            gripper_rule: criteria.gripper_rule,
            basic: 0,
            manual_w: Weight::default(),
            adjacency_w: Weight::default(),
            lower_w: Weight::default(),
            changeover: 0,
            unit_milli: 1000,
            max_edge: 0,
            has_hard: criteria.has_hard(),
        };
        for c in product.ids() {
            let support = mask::<S>(neighbours.bottom(c).iter().copied());
            if support.is_empty() {
                m.ground = m.ground.with(c.index());
            } else {
                m.supported.push((c.index(), support));
            }
            m.support.push(support);
            let z = product.component(c).min.z;
            m.local.push(Local {
                x_nb: dir(c, Direction::PosX).or(dir(c, Direction::NegX)),
                y_nb: dir(c, Direction::PosY).or(dir(c, Direction::NegY)),
                nb: mask(neighbours.all(c)),
                lower: mask(
                    product
                        .ids()
                        .filter(|&o| product.component(o).min.z < z - TOUCH_TOLERANCE),
                ),
                danger_cost: 0,
                danger_hard: false,
            });
        }
        for &(i, sup) in &m.supported {
            sup.for_each(|j| m.dependents[j] = m.dependents[j].with(i));
        }
        m.compile_rules(product, criteria)?;
        Ok(m)
    }

    fn compile_rules(&mut self, product: &Product, criteria: &Criteria) -> Result<(), PlanError> {
        let all_costs = std::iter::once(criteria.basic_cost)
            .chain(criteria.criteria.iter().map(|c| c.cost))
            .map(milli);
        let unit = all_costs.fold(0, gcd).max(1);
        self.unit_milli = unit;
        let units = |cost: f64| (milli(cost) / unit) as u32;
        self.basic = units(criteria.basic_cost);
        let add = |w: &mut Weight, hard: bool, cost: u32| {
            w.hard |= hard;
            w.cost += cost;
        };
        for c in &criteria.criteria {
            let hard = c.mode == Mode::Hard;
            let cost = if hard { 0 } else { units(c.cost) };
            match c.kind {
                CriterionKind::ManualStep => add(&mut self.manual_w, hard, cost),
                CriterionKind::Adjacency => add(&mut self.adjacency_w, hard, cost),
                CriterionKind::LowerLayerFirst => add(&mut self.lower_w, hard, cost),
                CriterionKind::Changeover => self.changeover += cost,
                CriterionKind::Dangerous => {
                    for name in &c.selector.components {
                        if product.find(name).is_none() {
                            return Err(PlanError::UnknownComponent {
                                criterion: c.name.clone(),
                                name: name.clone(),
                            });
                        }
                    }
                    for id in product.ids() {
                        let comp = product.component(id);
                        let selected = c.selector.components.contains(&comp.name)
                            || c.selector.kinds.contains(&comp.kind)
                            || c.selector
                                .min_z
                                .is_some_and(|z| comp.min.z >= z - TOUCH_TOLERANCE);
                        if selected {
                            let l = &mut self.local[id.index()];
                            l.danger_hard |= hard;
                            l.danger_cost += cost;
                        }
                    }
                }
            }
        }
        let max_danger = self.local.iter().map(|l| l.danger_cost).max().unwrap_or(0);
        self.max_edge = [
            self.basic,
            self.manual_w.cost,
            self.adjacency_w.cost,
            self.lower_w.cost,
            max_danger,
            self.changeover,
        ]
        .iter()
        .map(|&c| u64::from(c))
        .sum();
        Ok(())
    }

    /// Unplaced components whose bottom neighbours are all placed.
    #[inline]
    pub fn candidates(&self, s: S) -> S {
        let mut c = self.ground;
        for &(i, sup) in &self.supported {
            if sup.is_subset(s) {
                c = c.with(i);
            }
        }
        c.and_not(s)
    }

    /// The placed components no other placed component stands on: taking one of them
    /// away from a support-closed `s` leaves a support-closed state.
    fn removable(&self, s: S) -> S {
        let mut r = S::empty();
        s.for_each(|j| {
            if !self.dependents[j].intersects(s) {
                r = r.with(j);
            }
        });
        r
    }

    /// The candidates `c` of a support-closed `s` for which `s + c` is generated from `s`
    /// in a canonical enumeration: `s + c` has exactly one parent, `s + c` minus its
    /// highest-numbered removable component, so the states of a layer come out once each
    /// and need no deduplication (a plate's layer repeats each state once per removable
    /// component otherwise). `c` is always removable in `s + c` (nothing in the
    /// support-closed `s` stands on the unplaced `c`); a removable `j` of `s` stays
    /// removable unless `c` stands on it; so the test is that every removable component
    /// of `s` above `c` supports `c`. `candidates` is `self.candidates(s)`.
    fn canonical_steps(&self, s: S, candidates: S) -> S {
        let removable = self.removable(s);
        let mut out = S::empty();
        candidates.for_each(|c| {
            let above = removable.and_not(S::first_n(c + 1));
            if above.is_subset(self.support[c]) {
                out = out.with(c);
            }
        });
        out
    }

    /// The support-closed states one component larger than those of `layer` (itself all
    /// the support-closed states of one size), each made once, from its canonical parent
    /// (`canonical_steps`), so that no layer is sorted or hashed to drop repeats;
    /// `Err(made)` as soon as more than `room` are made. `each` sees every state of
    /// `layer` with its candidates (graph stats counts them as edges).
    pub fn next_layer(
        &self,
        layer: &[S],
        room: u64,
        mut each: impl FnMut(S, S),
    ) -> Result<Vec<S>, u64> {
        let mut next = Vec::new();
        for &s in layer {
            let candidates = self.candidates(s);
            each(s, candidates);
            let steps = self.canonical_steps(s, candidates);
            let made = next.len() as u64 + u64::from(steps.count());
            if made > room {
                return Err(made);
            }
            steps.for_each(|c| next.push(s.with(c)));
        }
        Ok(next)
    }

    /// Walk, depth first, the support-closed states that hang below `root` (itself one) in
    /// the tree of canonical parents: every support-closed state has exactly one parent
    /// (`canonical_steps`), so from the empty state the walk meets each once, holding only
    /// the path to the current state — a layer of a 34-part plate is gigabytes, the path
    /// a few hundred bytes (Avis and Fukuda's reverse search). `visit(s, candidates)` sees
    /// each state, `root` first, with `self.candidates(s)`; the walk stops, returning
    /// false, when `visit` does.
    pub fn walk_subtree(&self, root: S, mut visit: impl FnMut(S, S) -> bool) -> bool {
        let candidates = self.candidates(root);
        if !visit(root, candidates) {
            return false;
        }
        let mut path = Vec::with_capacity(self.n + 1);
        path.push((root, self.canonical_steps(root, candidates)));
        while let Some((s, steps)) = path.last_mut() {
            let Some(c) = steps.first() else {
                path.pop();
                continue;
            };
            *steps = steps.without(c);
            let t = s.with(c);
            let candidates = self.candidates(t);
            if !visit(t, candidates) {
                return false;
            }
            path.push((t, self.canonical_steps(t, candidates)));
        }
        true
    }

    /// An estimate of the number of support-closed states by Chen's heuristic sampling
    /// of the tree of canonical parents: level by level, the states are grouped into
    /// strata by their numbers of children and of candidates, one random state stands
    /// for each stratum, weighted by the states it stands for, and only those are
    /// expanded; the weights summed over all levels estimate the tree's size without
    /// bias (Knuth's single random path is the case of one stratum per level, and
    /// misses by a factor of 25 on block-30's lopsided tree). The mean of `probes`
    /// samples, seeded, so the same model gives the same figure; each costs about a
    /// level's strata times `n` candidate tests per level — milliseconds, where making
    /// the states up to a memory budget's cap takes seconds. Sampling stops once the
    /// mean is sure to pass `enough` (the sums only grow), with a figure above it.
    pub fn estimate_states(&self, probes: u32, seed: u64, enough: f64) -> f64 {
        use rand::{RngExt, SeedableRng};
        use std::collections::BTreeMap;
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        let stratum = |s: S| {
            let candidates = self.candidates(s);
            let steps = self.canonical_steps(s, candidates);
            ((steps.count(), candidates.count()), steps)
        };
        let probes = probes.max(1);
        let sure = enough * f64::from(probes);
        let mut sum = 0.0;
        for _ in 0..probes {
            let (key, steps) = stratum(S::empty());
            let mut level = BTreeMap::from([(key, (S::empty(), steps, 1.0f64))]);
            let mut total = 1.0;
            while !level.is_empty() {
                let mut next: BTreeMap<(u32, u32), (S, S, f64)> = BTreeMap::new();
                for (s, steps, weight) in level.into_values() {
                    steps.for_each(|c| {
                        let t = s.with(c);
                        let (key, t_steps) = stratum(t);
                        let entry = next.entry(key).or_insert((t, t_steps, 0.0));
                        entry.2 += weight;
                        if rng.random::<f64>() * entry.2 < weight {
                            (entry.0, entry.1) = (t, t_steps);
                        }
                    });
                }
                total += next.values().map(|e| e.2).sum::<f64>();
                if sum + total > sure {
                    return (sum + total) / f64::from(probes);
                }
                level = next;
            }
            sum += total;
        }
        sum / f64::from(probes)
    }

    /// Whether every placed component has its bottom neighbours placed.
    pub fn support_closed(&self, s: S) -> bool {
        self.supported
            .iter()
            .all(|&(i, sup)| !s.contains(i) || sup.is_subset(s))
    }

    /// Components on the ground (no bottom neighbours): every subset of them is a
    /// support-closed state, so there are at least 2^this many.
    pub fn ground_count(&self) -> u32 {
        self.ground.count()
    }

    /// The bottom neighbours of component `c`.
    pub fn support_of(&self, c: usize) -> S {
        self.support[c]
    }

    /// Whether the gripper rule makes placing `c` in state `s` a manual step.
    #[inline]
    pub fn manual(&self, s: S, c: usize) -> bool {
        let l = &self.local[c];
        self.gripper_rule && s.intersects(l.x_nb) && s.intersects(l.y_nb)
    }

    /// The three state conditions of placing `c` in `s`: manual step, no placed neighbour
    /// after the first step, a lower component missing.
    #[inline]
    fn conditions(&self, s: S, c: usize) -> (bool, bool, bool) {
        let l = &self.local[c];
        (
            self.manual(s, c),
            !s.is_empty() && !s.intersects(l.nb),
            !l.lower.is_subset(s),
        )
    }

    /// Cost of a step with the given conditions, or `None` when a hard criterion applies.
    #[inline]
    fn weigh(&self, c: usize, (manual, lonely, low): (bool, bool, bool)) -> Option<u32> {
        let l = &self.local[c];
        let forbidden = (manual && (self.manual_w.hard || l.danger_hard))
            || (lonely && self.adjacency_w.hard)
            || (low && self.lower_w.hard);
        if forbidden {
            return None;
        }
        let on = |b: bool, cost: u32| if b { cost } else { 0 };
        Some(
            self.basic
                + on(manual, self.manual_w.cost + l.danger_cost)
                + on(lonely, self.adjacency_w.cost)
                + on(low, self.lower_w.cost),
        )
    }

    /// Rate placing candidate `c` in state `s`: `None` when a hard criterion forbids it.
    #[inline]
    pub fn rate(&self, s: S, c: usize) -> Option<Rating> {
        let cond = self.conditions(s, c);
        let cost = self.weigh(c, cond)?;
        let agent = if cond.0 { Agent::Human } else { Agent::Robot };
        Some(Rating { cost, agent })
    }

    /// The changeover cost of doing a step by `agent` after a step by `prev`.
    #[inline]
    pub fn changeover_cost(&self, prev: Option<Agent>, agent: Agent) -> u32 {
        match prev {
            Some(p) if p != agent => self.changeover,
            _ => 0,
        }
    }

    /// Rate `c` in a relaxation where the components of `outside` may be placed or not,
    /// whichever is cheaper: a penalty (or a removal) applies only if its condition holds
    /// with none of them placed and with all of them placed. Changeovers are dropped. For
    /// the conditions here (monotone, or adjacency) this is the minimum over all outside
    /// states, so costs in the relaxation are lower bounds.
    pub fn rate_relaxed(&self, s_in: S, outside: S, c: usize) -> Option<u32> {
        let lo = self.conditions(s_in, c);
        let hi = self.conditions(s_in.or(outside), c);
        self.weigh(c, (lo.0 && hi.0, lo.1 && hi.1, lo.2 && hi.2))
    }

    /// Cost units to the file's cost scale.
    pub fn to_cost(&self, units: u64) -> f64 {
        (units * self.unit_milli) as f64 / 1000.0
    }

    /// `M`: one more than the cost of the longest path, so that `deficit * M + cost`
    /// orders first by missing components, then by cost.
    pub fn deficit_scale(&self) -> u64 {
        self.max_edge * self.n as u64 + 1
    }
}
