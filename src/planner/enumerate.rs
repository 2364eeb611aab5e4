//! Counting the states and edges of a state graph by enumeration, without storing it.
//!
//! Four methods, chosen by [`Method::Auto`] from the product and the rules:
//! - **closure** (basic rule only): a set of components is a reachable state exactly when
//!   every member's bottom neighbours are members (place them bottom-up), so every subset
//!   is tested independently, in parallel chunks, with no visited set at all — the
//!   fastest per subset, so chosen where most subsets are states (at most three of 30 or
//!   fewer components off the ground);
//! - **tree** (basic rule only, any n): every support-closed state has one canonical
//!   parent (`StepModel::canonical_steps`), so the states form a tree, walked depth first
//!   in parallel subtrees holding only a path each (`StepModel::walk_subtree`): time in
//!   proportion to the states, memory to the number of components;
//! - **bitmap** (any hard criteria, n ≤ 32): a forward sweep over states in increasing
//!   numeric order with a dense visited bit-vector of 2^n bits (2 MB for n = 24); adding a
//!   component only increases the number, so every predecessor is swept first;
//! - **layers** (any n): breadth-first by number of placed components, keeping two layers
//!   in memory; under the basic rule each state is made once, from its canonical parent
//!   (`StepModel::next_layer`), with hard criteria a layer is deduplicated in a hash
//!   set.
//!
//! Edges are counted per state as the popcount of the set of enabled components.

use super::bits::{Bits, StateSet};
use super::criteria::Criteria;
use super::error::PlanError;
use super::model::StepModel;
use super::tables::FastHasher;
use crate::cell::Product;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// How to enumerate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Method {
    /// Under the basic rule closure where most subsets are states (n ≤ 30, at most three
    /// components off the ground), else tree; with hard criteria bitmap for n ≤ 30, else
    /// layers.
    Auto,
    /// Test every subset for support closure (basic rule only, n ≤ 40).
    Closure,
    /// Walk the tree of canonical parents depth first (basic rule only).
    Tree,
    /// Forward sweep with a dense visited bit-vector (n ≤ 32).
    Bitmap,
    /// Layer-by-layer breadth-first sweep.
    Layers,
}

/// Limits for [`enumerate`].
#[derive(Clone, Copy, Debug)]
pub struct EnumerateOptions {
    /// The method.
    pub method: Method,
    /// Stop with an error beyond this many states (layers method).
    pub max_states: u64,
}

impl Default for EnumerateOptions {
    fn default() -> Self {
        EnumerateOptions {
            method: Method::Auto,
            max_states: 200_000_000,
        }
    }
}

/// What an enumeration found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphStats {
    /// The product's name.
    pub product: String,
    /// Its number of components.
    pub components: usize,
    /// The criteria's name.
    pub criteria: String,
    /// States reachable from the empty state (including the empty and the full state).
    pub states: u64,
    /// Edges (assembly steps) between them.
    pub edges: u64,
    /// States per number of placed components, from 0 to n.
    pub layers: Vec<u64>,
    /// The method used: `closure`, `bitmap` or `layers`.
    pub method: String,
    /// Wall-clock time of the enumeration.
    pub seconds: f64,
    /// Peak bytes of the enumeration's own data (visited set, layers, counters).
    pub peak_bytes: u64,
}

/// `$method(&model, $limit)` on the step model of the narrowest state type that holds the
/// product's components.
macro_rules! by_width {
    ($method:ident, $product:expr, $criteria:expr, $limit:expr) => {
        match $product.len() {
            0..=64 => $method(&StepModel::<u64>::new($product, $criteria)?, $limit),
            65..=128 => $method(&StepModel::<Bits<2>>::new($product, $criteria)?, $limit),
            129..=256 => $method(&StepModel::<Bits<4>>::new($product, $criteria)?, $limit),
            _ => $method(&StepModel::<Bits<8>>::new($product, $criteria)?, $limit),
        }
    };
}

/// Count the states and edges of `product`'s graph under `criteria` (hard criteria remove
/// edges; soft ones do not matter here).
pub fn enumerate(
    product: &Product,
    criteria: &Criteria,
    options: &EnumerateOptions,
) -> Result<GraphStats, PlanError> {
    let n = product.len();
    let method = match options.method {
        Method::Auto if !criteria.has_hard() => {
            // At least 2^ground of the 2^n subsets are states: the closure test of every
            // subset (a few ns each) wins where that is an eighth or more, the tree walk
            // (tens of ns per state) elsewhere — 4 s against 0.05 s on stack-30.
            let dense = n <= 30
                && StepModel::<u64>::new(product, criteria)
                    .is_ok_and(|m| m.ground_count() as usize + 3 >= n);
            if dense { Method::Closure } else { Method::Tree }
        }
        Method::Auto if n <= 30 => Method::Bitmap,
        Method::Auto => Method::Layers,
        m => m,
    };
    let start = Instant::now();
    let (states, edges, layers, peak_bytes) = match method {
        Method::Closure if n <= 40 && !criteria.has_hard() => {
            closure(&StepModel::<u64>::new(product, criteria)?)
        }
        Method::Closure => {
            return Err(PlanError::MethodUnsuited {
                method: "closure",
                needs: "needs the basic rule only and at most 40 components; use tree",
            });
        }
        Method::Tree if criteria.has_hard() => {
            return Err(PlanError::MethodUnsuited {
                method: "tree",
                needs: "needs the basic rule only (these criteria remove steps); use bitmap or layers",
            });
        }
        Method::Tree => by_width!(tree, product, criteria, options.max_states)?,
        Method::Bitmap if n <= 32 => bitmap(&StepModel::<u64>::new(product, criteria)?),
        Method::Bitmap => {
            return Err(PlanError::MethodUnsuited {
                method: "bitmap",
                needs: "needs at most 32 components; use layers (or tree under the basic rule)",
            });
        }
        _ => by_width!(layers, product, criteria, options.max_states)?,
    };
    Ok(GraphStats {
        product: product.name().to_string(),
        components: n,
        criteria: criteria.name.clone(),
        states,
        edges,
        layers,
        method: format!("{method:?}").to_lowercase(),
        seconds: start.elapsed().as_secs_f64(),
        peak_bytes,
    })
}

type Counts = (u64, u64, Vec<u64>, u64);

type FastSet<S> = std::collections::HashSet<S, std::hash::BuildHasherDefault<FastHasher>>;

/// Number of enabled (and allowed) successors of `s`.
#[inline]
fn out_degree<S: StateSet>(m: &StepModel<S>, s: S) -> u64 {
    let cand = m.candidates(s);
    if !m.has_hard {
        return u64::from(cand.count());
    }
    let mut d = 0;
    cand.for_each(|c| d += u64::from(m.rate(s, c).is_some()));
    d
}

fn closure(m: &StepModel<u64>) -> Counts {
    let n = m.n;
    let total: u64 = 1 << n;
    let chunk: u64 = 1 << 16.min(n);
    let per_chunk = |k: u64| {
        let mut layers = vec![0u64; n + 1];
        let mut edges = 0u64;
        for s in k * chunk..(k + 1) * chunk {
            if m.support_closed(s) {
                layers[s.count_ones() as usize] += 1;
                edges += out_degree(m, s);
            }
        }
        (layers, edges)
    };
    let (layers, edges) = (0..total / chunk).into_par_iter().map(per_chunk).reduce(
        || (vec![0u64; n + 1], 0),
        |(mut la, ea), (lb, eb)| {
            la.iter_mut().zip(&lb).for_each(|(a, b)| *a += b);
            (la, ea + eb)
        },
    );
    let peak = (rayon::current_num_threads() * (n + 2) * 8) as u64;
    (layers.iter().sum(), edges, layers, peak)
}

fn bitmap(m: &StepModel<u64>) -> Counts {
    let n = m.n;
    let words = ((1u64 << n) / 64).max(1) as usize;
    let mut visited = vec![0u64; words];
    visited[0] = 1;
    let mut layers = vec![0u64; n + 1];
    let mut edges = 0u64;
    for w in 0..words {
        let mut done = 0u64;
        loop {
            let pending = visited[w] & !done;
            if pending == 0 {
                break;
            }
            let i = pending.trailing_zeros();
            done |= 1 << i;
            let s = (w as u64) << 6 | u64::from(i);
            layers[s.count_ones() as usize] += 1;
            let cand = m.candidates(s);
            let mut mark = |c: usize| {
                let t = s | (1 << c);
                visited[(t >> 6) as usize] |= 1 << (t & 63);
                edges += 1;
            };
            if m.has_hard {
                cand.for_each(|c| {
                    if m.rate(s, c).is_some() {
                        mark(c)
                    }
                });
            } else {
                cand.for_each(&mut mark);
            }
        }
    }
    let peak = (words * 8 + (n + 1) * 8) as u64;
    (layers.iter().sum(), edges, layers, peak)
}

/// The tree method: the first layers breadth-first until there are enough subtrees to
/// share among the threads, then each subtree walked depth first on its own.
fn tree<S: StateSet>(m: &StepModel<S>, max_states: u64) -> Result<Counts, PlanError> {
    let too_many = || PlanError::TooManyStates {
        limit: max_states,
        // Threads pass the limit in no fixed order: say what is certain, the same each run.
        found: max_states.saturating_add(1),
        hint: "the graph is too large to enumerate",
    };
    let size = std::mem::size_of::<S>() as u64;
    let (mut layers, mut edges, mut states) = (vec![0u64; m.n + 1], 0u64, 0u64);
    let mut top = vec![S::empty()];
    let mut peak = size;
    let want = 64 * rayon::current_num_threads();
    while !top.is_empty() && top.len() < want {
        let next = m
            .next_layer(&top, max_states - states, |s, c| {
                layers[s.count() as usize] += 1;
                edges += u64::from(c.count());
            })
            .map_err(|_| too_many())?;
        states += top.len() as u64;
        if states > max_states {
            return Err(too_many());
        }
        peak = peak.max((top.capacity() + next.capacity()) as u64 * size);
        top = next;
    }
    // States counted by all threads, in batches, to stop them all at the limit.
    const BATCH: u64 = 4096;
    let made = std::sync::atomic::AtomicU64::new(states);
    let over = std::sync::atomic::AtomicBool::new(false);
    let walk = |root: &S| {
        use std::sync::atomic::Ordering::Relaxed;
        let mut layers = vec![0u64; m.n + 1];
        let (mut edges, mut batch) = (0u64, 0u64);
        let done = m.walk_subtree(*root, |s, c| {
            layers[s.count() as usize] += 1;
            edges += u64::from(c.count());
            batch += 1;
            if batch == BATCH {
                batch = 0;
                if made.fetch_add(BATCH, Relaxed) + BATCH > max_states || over.load(Relaxed) {
                    return false;
                }
            }
            true
        });
        if !done || made.fetch_add(batch, Relaxed) + batch > max_states {
            over.store(true, Relaxed);
        }
        (layers, edges)
    };
    let (sub, sub_edges) = top.par_iter().map(walk).reduce(
        || (vec![0u64; m.n + 1], 0),
        |(mut la, ea), (lb, eb)| {
            la.iter_mut().zip(&lb).for_each(|(a, b)| *a += b);
            (la, ea + eb)
        },
    );
    if over.into_inner() {
        return Err(too_many());
    }
    layers.iter_mut().zip(&sub).for_each(|(a, b)| *a += b);
    edges += sub_edges;
    // the split's last layer, and each thread's path and counters
    let threads = rayon::current_num_threads() as u64;
    peak = peak.max(top.capacity() as u64 * size + threads * (m.n as u64 + 1) * (2 * size + 8));
    Ok((layers.iter().sum(), edges, layers, peak))
}

fn layers<S: StateSet>(m: &StepModel<S>, max_states: u64) -> Result<Counts, PlanError> {
    let size = std::mem::size_of::<S>() as u64;
    let mut layer: Vec<S> = vec![S::empty()];
    let (mut states, mut edges, mut peak) = (0u64, 0u64, 0u64);
    let mut counts = Vec::with_capacity(m.n + 1);
    loop {
        states += layer.len() as u64;
        counts.push(layer.len() as u64);
        if states > max_states {
            return Err(PlanError::TooManyStates {
                limit: max_states,
                found: states,
                hint: "the graph is too large to enumerate",
            });
        }
        let too_many = |found: u64| PlanError::TooManyStates {
            limit: max_states,
            found,
            hint: "the graph is too large to enumerate",
        };
        let next: Vec<S> = if m.has_hard {
            // Hard criteria cut steps, so a state's canonical parent may be unreachable:
            // deduplicate in a hash set.
            let mut next: FastSet<S> = FastSet::default();
            for &s in &layer {
                m.candidates(s).for_each(|c| {
                    if m.rate(s, c).is_some() {
                        next.insert(s.with(c));
                        edges += 1;
                    }
                });
                // One layer alone can pass the limit many times over (C(64, 32)
                // states): stop while it is being built, not after.
                if states + next.len() as u64 > max_states {
                    return Err(too_many(states + next.len() as u64));
                }
            }
            // a hash set entry costs about its key plus a control byte, at most 8/7 full
            let set_bytes = next.capacity() as u64 * (size + 1);
            peak = peak.max(layer.capacity() as u64 * size + set_bytes + next.len() as u64 * size);
            next.into_iter().collect()
        } else {
            // Every support-closed state is reachable: each is made once, from its
            // canonical parent, and needs no set.
            let next = m
                .next_layer(&layer, max_states - states, |_, c| {
                    edges += u64::from(c.count())
                })
                .map_err(|made| too_many(states + made))?;
            peak = peak.max((layer.capacity() + next.capacity()) as u64 * size);
            next
        };
        if next.is_empty() {
            break;
        }
        layer = next;
    }
    counts.resize(m.n + 1, 0);
    Ok((states, edges, counts, peak))
}
