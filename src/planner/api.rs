//! The planner's public face: [`Planner::new`] prepares a product under one knowledge
//! level, [`Planner::suggest`] answers "what next?" queries with ranked suggestions.

use super::bits::{Bits, ComponentSet, StateSet};
use super::criteria::Criteria;
use super::error::PlanError;
use super::model::{Agent, StepModel};
use super::pdb::{MAX_GROUP, Pdb};
use super::search::{Avail, Bound, NONE, search};
use super::tables::{Tables, row_bytes, support_closed_layers};
use crate::cell::{ComponentId, Product};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// How to prepare.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PrepMode {
    /// Exact tables when they fit the memory budget (dense or sparse, whichever is smaller),
    /// otherwise the pattern-database heuristic.
    Auto,
    /// Exact dense tables (n ≤ 32, within the budget).
    Dense,
    /// Exact sparse tables over the support-closed states.
    Sparse,
    /// No exact tables: a pattern-database lower bound and A* search per query.
    Heuristic,
}

/// Preparation settings.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PlannerOptions {
    /// Preparation mode.
    pub mode: PrepMode,
    /// Largest memory the exact tables may use, in bytes (default 1 GiB).
    pub memory_budget: u64,
    /// Largest component group of the pattern database (at most 20).
    pub group_size: usize,
    /// Search expansions per query before the remaining first steps are completed
    /// by beam search (heuristic mode; exact mode rarely needs many). Each expansion keeps
    /// about n search nodes of ~150 bytes: the default (5,000) bounds a query's memory to
    /// roughly 40 MB for 48 components.
    pub node_budget: u64,
    /// Width of the beam search that completes the first steps left open when the node
    /// budget runs out (1 = greedy).
    pub beam_width: usize,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        PlannerOptions {
            mode: PrepMode::Auto,
            memory_budget: 1 << 30,
            group_size: MAX_GROUP,
            node_budget: 5_000,
            beam_width: 32,
        }
    }
}

/// What the preparation did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Preparation {
    /// `dense`, `sparse` or `heuristic`.
    pub mode: String,
    /// The cost-to-go bound used by queries, in words.
    pub heuristic: String,
    /// Table rows (states covered; 0 for the heuristic).
    pub rows: u64,
    /// Bytes kept for queries.
    pub bytes: u64,
    /// Peak bytes during preparation (including temporary state lists).
    pub peak_bytes: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// The sampled estimate of the support-closed states, where one was made to decide
    /// between sparse tables and the heuristic (products over 26 components whose
    /// ground subsets fit the budget); past ten times the tables' cap it may stop early,
    /// with a figure above that.
    pub estimated_states: Option<f64>,
    /// The state type: `u64`, `Bits<2>`, `Bits<4>` or `Bits<8>`.
    pub state_type: &'static str,
}

/// What is available for the next steps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Availability {
    /// Everything: no step is constrained by supply.
    All,
    /// These components (on the conveyor and in the buffer).
    Components(Vec<ComponentId>),
    /// So many components of each kind (kinds the product does not use are ignored).
    Kinds(Vec<(String, usize)>),
}

/// A "what next?" question.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Query {
    /// The components placed so far.
    pub built: ComponentSet,
    /// What is available.
    pub available: Availability,
    /// How many distinct first steps to suggest.
    pub k: usize,
    /// Who did the previous step (for changeover costs); `None` at the start.
    pub last_agent: Option<Agent>,
}

impl Query {
    /// `k` suggestions from `built` with everything available and no previous step.
    pub fn new(built: ComponentSet, k: usize) -> Query {
        Query {
            built,
            available: Availability::All,
            k,
            last_agent: None,
        }
    }
}

/// One step of a suggested continuation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathStep {
    /// The component placed.
    pub component: ComponentId,
    /// Whether the human places it.
    pub manual: bool,
    /// The step's cost (basic, penalties, changeover).
    pub cost: f64,
    /// Whether the step uses an available component (reliable phase).
    pub reliable: bool,
}

/// One suggested next step with the best continuation that starts with it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Suggestion {
    /// 1 for the best.
    pub rank: usize,
    /// The component to place next.
    pub component: ComponentId,
    /// Its name.
    pub name: String,
    /// Cost of the whole continuation.
    pub cost: f64,
    /// A lower bound on the cost of the best continuation with this first step: the cost
    /// itself when the search was exact; from the open search frontier when the heuristic
    /// search ran out of budget (`None` if that bound is about a different progress).
    pub lower_bound: Option<f64>,
    /// Whether the first step is manual (the human places it).
    pub manual: bool,
    /// Reachable progress: components placed when the continuation runs out of available
    /// components (or all it places when supply does not stop it).
    pub progress: usize,
    /// Components placed at the end of the continuation (less than all at a dead end).
    pub final_progress: usize,
    /// The continuation, first step first.
    pub path: Vec<PathStep>,
}

/// The answer to a query.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// Suggestions, best first, one per distinct first step.
    pub suggestions: Vec<Suggestion>,
    /// Search expansions.
    pub expansions: u64,
    /// Whether the ranking is exact (false when the heuristic search hit its node budget).
    pub exact: bool,
    /// Wall-clock seconds of the query.
    pub seconds: f64,
}

/// A rated single step, for the environment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepRating {
    /// Cost of the step.
    pub cost: f64,
    /// Who places the component.
    pub agent: Agent,
}

enum Store<S> {
    Exact(Tables<S>),
    Heuristic(Pdb),
}

struct Core<S> {
    model: StepModel<S>,
    store: Store<S>,
}

enum Inner {
    W1(Box<Core<u64>>),
    W2(Box<Core<Bits<2>>>),
    W4(Box<Core<Bits<4>>>),
    W8(Box<Core<Bits<8>>>),
}

/// The graph-based planner for one product and one knowledge level.
///
/// Preparation (the constructor) builds the exact cost-to-go tables or the heuristic;
/// queries are then cheap and can run from several threads (`Planner` is `Sync`).
pub struct Planner {
    inner: Inner,
    names: Vec<String>,
    kinds: Vec<String>,
    kind_of: Vec<usize>,
    options: PlannerOptions,
    preparation: Preparation,
}

macro_rules! with_core {
    ($inner:expr, $core:ident => $body:expr) => {
        match $inner {
            Inner::W1($core) => $body,
            Inner::W2($core) => $body,
            Inner::W4($core) => $body,
            Inner::W8($core) => $body,
        }
    };
}

/// Count support-closed states by testing every subset (n ≤ 26), in parallel.
fn closure_count<S: StateSet>(m: &StepModel<S>) -> u64 {
    let total = 1u64 << m.n;
    let chunk = 1u64 << m.n.min(16);
    (0..total / chunk)
        .into_par_iter()
        .map(|k| {
            (k * chunk..(k + 1) * chunk)
                .filter(|&i| m.support_closed(S::deposit(0, i)))
                .count() as u64
        })
        .sum()
}

/// Samples taken to estimate the support-closed states before making them.
const ESTIMATE_PROBES: u32 = 4;
/// How far beyond the sparse tables' cap the estimate must be to skip them: a wrong skip
/// would give up exact tables, and the estimate, unbiased, has come within a quarter of
/// the count on every model counted (`tables::tests`).
const SURE_OVER: f64 = 10.0;

fn prepare<S: StateSet>(
    m: StepModel<S>,
    options: &PlannerOptions,
) -> Result<(Core<S>, Preparation), PlanError> {
    let start = Instant::now();
    let rb = row_bytes(&m)?;
    let per_sparse = rb + std::mem::size_of::<(S, u32)>() as u64 + 16;
    let dense_bytes = (m.n <= 32).then(|| (1u64 << m.n) * rb);
    let dense_fits = dense_bytes.is_some_and(|b| b <= options.memory_budget);
    let cap = options.memory_budget / per_sparse;
    let mut mode = options.mode;
    let mut estimated_states = None;
    if mode == PrepMode::Auto {
        mode = if m.n <= 26 {
            let sparse_bytes = closure_count(&m) * per_sparse;
            match dense_bytes {
                Some(d) if dense_fits && d <= sparse_bytes => PrepMode::Dense,
                _ if sparse_bytes <= options.memory_budget => PrepMode::Sparse,
                _ => PrepMode::Heuristic,
            }
        } else if dense_fits {
            PrepMode::Dense
        } else if m.ground_count() >= 64
            || (1u64 << m.ground_count()).saturating_mul(per_sparse) > options.memory_budget
        {
            // the subsets of the ground components alone overflow the budget: do not
            // enumerate the support-closed states only to find out
            PrepMode::Heuristic
        } else {
            // nor when a sample of the state tree puts them far beyond the cap (85-part
            // quad_nested.mpd: 17 million states, 450 MB and 1.4 s were made before)
            let enough = SURE_OVER * cap as f64;
            let estimate = m.estimate_states(ESTIMATE_PROBES, 1, enough);
            estimated_states = Some(estimate);
            if estimate > enough {
                PrepMode::Heuristic
            } else {
                PrepMode::Sparse
            }
        };
    }
    let mut peak = 0;
    let store = match mode {
        PrepMode::Dense if dense_fits => Store::Exact(Tables::dense(&m)?),
        PrepMode::Sparse => match support_closed_layers(&m, cap) {
            Some(layers) => {
                let rows: u64 = layers.iter().map(|l| l.len() as u64).sum();
                peak = rows * std::mem::size_of::<S>() as u64;
                Store::Exact(Tables::sparse(&m, &layers)?)
            }
            None if dense_fits => Store::Exact(Tables::dense(&m)?),
            None => Store::Heuristic(Pdb::new(&m, options.group_size)),
        },
        _ => Store::Heuristic(Pdb::new(&m, options.group_size)),
    };
    let (mode, heuristic, rows, bytes) = match &store {
        Store::Exact(t) => {
            let mode = if t.is_dense() { "dense" } else { "sparse" };
            (
                mode,
                "exact cost-to-go from a backward pass".to_string(),
                t.rows,
                t.bytes,
            )
        }
        Store::Heuristic(p) => ("heuristic", p.describe(), 0, p.bytes),
    };
    let preparation = Preparation {
        mode: mode.into(),
        heuristic,
        rows,
        bytes,
        peak_bytes: bytes + peak,
        seconds: start.elapsed().as_secs_f64(),
        estimated_states,
        state_type: match S::CAPACITY {
            64 => "u64",
            128 => "Bits<2>",
            256 => "Bits<4>",
            _ => "Bits<8>",
        },
    };
    Ok((Core { model: m, store }, preparation))
}

impl Planner {
    /// Prepare `product` under `criteria` with default options.
    pub fn new(product: &Product, criteria: &Criteria) -> Result<Planner, PlanError> {
        Planner::with_options(product, criteria, PlannerOptions::default())
    }

    /// Prepare with explicit options.
    pub fn with_options(
        product: &Product,
        criteria: &Criteria,
        options: PlannerOptions,
    ) -> Result<Planner, PlanError> {
        let n = product.len();
        let (inner, preparation) = match n {
            0..=64 => {
                let (c, p) = prepare(StepModel::<u64>::new(product, criteria)?, &options)?;
                (Inner::W1(Box::new(c)), p)
            }
            65..=128 => {
                let (c, p) = prepare(StepModel::<Bits<2>>::new(product, criteria)?, &options)?;
                (Inner::W2(Box::new(c)), p)
            }
            129..=256 => {
                let (c, p) = prepare(StepModel::<Bits<4>>::new(product, criteria)?, &options)?;
                (Inner::W4(Box::new(c)), p)
            }
            257..=512 => {
                let (c, p) = prepare(StepModel::<Bits<8>>::new(product, criteria)?, &options)?;
                (Inner::W8(Box::new(c)), p)
            }
            _ => {
                return Err(PlanError::TooManyComponents {
                    components: n,
                    max: 512,
                });
            }
        };
        let kinds: Vec<String> = product.kinds().into_iter().map(String::from).collect();
        let kind_of = product
            .components()
            .iter()
            .map(|c| kinds.iter().position(|k| *k == c.kind).unwrap_or(0))
            .collect();
        Ok(Planner {
            inner,
            names: product
                .components()
                .iter()
                .map(|c| c.name.clone())
                .collect(),
            kinds,
            kind_of,
            options,
            preparation,
        })
    }

    /// What the preparation did (mode, memory, time).
    pub fn preparation(&self) -> &Preparation {
        &self.preparation
    }

    /// Number of components of the product.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Always false: products have components.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    fn check_built(&self, built: &ComponentSet) -> Result<(), PlanError> {
        if built.bound() > self.len() {
            return Err(PlanError::InvalidState(format!(
                "component {} does not exist (the product has {})",
                built.bound() - 1,
                self.len()
            )));
        }
        with_core!(&self.inner, core => {
            let s = built.to_state();
            for c in built.iter() {
                let missing = core.model.support_of(c.index()).and_not(s);
                if let Some(b) = missing.to_vec().first() {
                    return Err(PlanError::InvalidState(format!(
                        "`{}` is placed but its bottom neighbour `{}` is not",
                        self.names[c.index()], self.names[*b]
                    )));
                }
            }
            Ok(())
        })
    }

    /// Availability classes for the reliable phase.
    fn avail(&self, built: &ComponentSet, available: &Availability) -> Result<Avail, PlanError> {
        let n = self.len();
        let unplaced: Vec<usize> = (0..n)
            .filter(|&c| !built.contains(ComponentId(c as u32)))
            .collect();
        let mut class_of = vec![NONE; n];
        let mut counts: Vec<u16> = Vec::new();
        match available {
            Availability::All => {}
            Availability::Components(ids) => {
                for id in ids {
                    if id.index() >= n {
                        return Err(PlanError::InvalidAvailability(format!(
                            "component {id} does not exist"
                        )));
                    }
                    if !built.contains(*id) && class_of[id.index()] == NONE {
                        class_of[id.index()] = counts.len() as u16;
                        counts.push(1);
                    }
                }
                if counts.len() == unplaced.len() {
                    counts.clear(); // everything needed is there: nothing constrains
                }
            }
            Availability::Kinds(list) => {
                let mut per_kind = vec![0usize; self.kinds.len()];
                for (kind, count) in list {
                    if let Some(k) = self.kinds.iter().position(|x| x == kind) {
                        per_kind[k] += count;
                    }
                }
                let mut unplaced_of = vec![0usize; self.kinds.len()];
                for &c in &unplaced {
                    unplaced_of[self.kind_of[c]] += 1;
                }
                let kinds_left = unplaced_of.iter().filter(|&&u| u > 0).count();
                let covers = per_kind.iter().zip(&unplaced_of).all(|(p, u)| p >= u);
                if kinds_left > 1 && !covers {
                    counts = per_kind
                        .iter()
                        .zip(&unplaced_of)
                        .map(|(&p, &u)| p.min(u).min(u16::MAX as usize) as u16)
                        .collect();
                    for &c in &unplaced {
                        class_of[c] = self.kind_of[c] as u16;
                    }
                }
            }
        }
        let j: u32 = counts.iter().map(|&c| u32::from(c)).sum();
        if j == 0 {
            class_of.iter_mut().for_each(|k| *k = NONE);
            counts.clear();
        }
        Ok(Avail {
            class_of,
            counts,
            j,
        })
    }

    /// Suggest up to `query.k` distinct next steps, best first.
    pub fn suggest(&self, query: &Query) -> Result<Plan, PlanError> {
        let start = Instant::now();
        self.check_built(&query.built)?;
        let avail = self.avail(&query.built, &query.available)?;
        let budget = (self.options.node_budget, self.options.beam_width);
        let (outcome, scale, unit) = with_core!(&self.inner, core => {
            let bound = match &core.store {
                Store::Exact(t) => Bound::Exact(t),
                Store::Heuristic(p) => Bound::Pdb(p),
            };
            let s0 = query.built.to_state();
            let out = search(&core.model, bound, &avail, (s0, query.last_agent), query.k, budget);
            (out, core.model.deficit_scale(), core.model.unit_milli)
        });
        let to_cost = |units: u64| (units * unit) as f64 / 1000.0;
        let n = self.len() as u64;
        let suggestions = outcome
            .found
            .iter()
            .enumerate()
            .map(|(i, f)| Suggestion {
                rank: i + 1,
                component: ComponentId(f.c1 as u32),
                name: self.names[f.c1].clone(),
                cost: to_cost(f.key % scale),
                lower_bound: match f.bound {
                    None => Some(to_cost(f.key % scale)),
                    Some((rho, key)) if rho == f.rho && key / scale == f.key / scale => {
                        Some(to_cost(key % scale))
                    }
                    Some(_) => None,
                },
                manual: f.steps.first().is_some_and(|s| s.agent == Agent::Human),
                progress: f.rho as usize,
                final_progress: (n - f.key / scale) as usize,
                path: f
                    .steps
                    .iter()
                    .map(|s| PathStep {
                        component: ComponentId(s.comp as u32),
                        manual: s.agent == Agent::Human,
                        cost: to_cost(s.cost),
                        reliable: s.reliable,
                    })
                    .collect(),
            })
            .collect();
        Ok(Plan {
            suggestions,
            expansions: outcome.expansions,
            exact: outcome.exact && outcome.found.iter().all(|f| f.exact),
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// The next steps the planner rules out from `built`: unplaced components whose bottom
    /// neighbours are placed but which a hard criterion forbids now, or after which every
    /// continuation provably leaves more components unplaced than the best continuation of
    /// `plan` (the answer to a query from `built`) does. With exact tables "provably" is
    /// exact; with the pattern database it uses the lower bound, so it never rules out a
    /// step that could do as well. Ascending by component.
    pub fn infeasible_steps(
        &self,
        built: &ComponentSet,
        plan: &Plan,
    ) -> Result<Vec<ComponentId>, PlanError> {
        self.check_built(built)?;
        let n = self.len() as u64;
        let target = plan
            .suggestions
            .iter()
            .map(|s| n - s.final_progress as u64)
            .min();
        Ok(with_core!(&self.inner, core => {
            let m = &core.model;
            let s = built.to_state();
            let scale = m.deficit_scale();
            let mut out = Vec::new();
            m.candidates(s).for_each(|c| {
                let ruled_out = match m.rate(s, c) {
                    None => true,
                    Some(r) => target.is_some_and(|t| {
                        let next = s.with(c);
                        let key = match &core.store {
                            Store::Exact(tab) => tab.key(next, Some(r.agent)),
                            Store::Heuristic(p) => Some(p.key(next)),
                        };
                        key.is_some_and(|k| k / scale > t)
                    }),
                };
                if ruled_out {
                    out.push(ComponentId(c as u32));
                }
            });
            out
        }))
    }

    /// Rate one step: `None` when a hard criterion forbids it, it is already placed or not
    /// supported yet.
    pub fn rate_step(
        &self,
        built: &ComponentSet,
        component: ComponentId,
        last_agent: Option<Agent>,
    ) -> Option<StepRating> {
        if component.index() >= self.len() || built.bound() > self.len() {
            return None;
        }
        with_core!(&self.inner, core => {
            let s = built.to_state();
            let m = &core.model;
            if !m.candidates(s).contains(component.index()) {
                return None;
            }
            m.rate(s, component.index()).map(|r| StepRating {
                cost: m.to_cost(u64::from(r.cost + m.changeover_cost(last_agent, r.agent))),
                agent: r.agent,
            })
        })
    }
}
