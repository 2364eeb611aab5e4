//! The modified A*Prune: the best continuation for each of the K best distinct first steps.
//!
//! Search objects are paths from the current state (not states), as in A*Prune. A path is
//! in one of three phases: *reliable* while its steps use the available components (at
//! most j of them), *free* once j were used (the rest assumes the needed components will
//! come), or *blocked* when a step needs a component that is not available; a blocked path
//! keeps its reliable progress ρ = components placed when it blocked, and continues freely.
//!
//! Paths compare by (1) reachable progress ρ, higher first, (2) the key of the whole
//! continuation, `deficit * M + cost`, lower first (fewer components left unplaced by hard
//! criteria, then lower cost), (3) progress so far, higher first. Open paths carry
//! optimistic values (an upper bound on ρ, a lower bound on the key from the cost-to-go
//! bound), so the first complete path popped for a first step is that step's best. Paths
//! with the same first step and the same search state (state, phase, remaining available
//! components, last agent) are merged, keeping the cheaper; paths with different first
//! steps are never merged, which keeps an equivalent path with another first step for
//! later. With exact tables, free and blocked paths are complete at once (their best
//! continuation is read off the tables); with the pattern-database bound they are searched
//! to the end, within a node budget after which the remaining first steps are completed
//! greedily (and the result is marked inexact).

use super::bits::StateSet;
use super::model::{Agent, StepModel};
use super::pdb::Pdb;
use super::tables::{FastMap, Tables};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The cost-to-go bound the search uses.
pub(crate) enum Bound<'a, S> {
    /// Exact keys from a backward pass.
    Exact(&'a Tables<S>),
    /// A lower bound from a pattern database.
    Pdb(&'a Pdb),
}

impl<S: StateSet> Bound<'_, S> {
    fn key(&self, s: S, prev: Option<Agent>) -> u64 {
        match self {
            Bound::Exact(t) => t.key(s, prev).expect("search states are support-closed"),
            Bound::Pdb(p) => p.key(s),
        }
    }
    fn exact(&self) -> bool {
        matches!(self, Bound::Exact(_))
    }
}

/// What is available for the reliable phase, mapped onto components.
#[derive(Clone, Debug)]
pub(crate) struct Avail {
    /// Per component: the index of its availability class, or `NONE`.
    pub class_of: Vec<u16>,
    /// Items per class (never more than the unplaced components of the class).
    pub counts: Vec<u16>,
    /// j: the number of reliable steps (0 = everything is free).
    pub j: u32,
}

/// A component in no availability class.
pub(crate) const NONE: u16 = u16::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Phase {
    Reliable,
    Free,
    Blocked(u32),
}

#[derive(Clone, Debug)]
struct Node<S> {
    s: S,
    parent: u32,
    comp: u16,
    agent: Option<Agent>,
    step_cost: u32,
    g: u64,
    c1: u16,
    phase: Phase,
    counts: Vec<u16>,
    depth: u16,
    reliable: bool,
}

/// A heap entry; "greater" is better.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Item {
    rho: u32,
    f: u64,
    complete: bool,
    depth: u16,
    c1: u16,
    seq: u64,
    node: u32,
}

impl Ord for Item {
    fn cmp(&self, o: &Item) -> Ordering {
        self.rho
            .cmp(&o.rho)
            .then(o.f.cmp(&self.f))
            .then(self.complete.cmp(&o.complete))
            .then(self.depth.cmp(&o.depth))
            .then(o.c1.cmp(&self.c1))
            .then(o.seq.cmp(&self.seq))
    }
}

impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Item) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// One step of a found path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct RawStep {
    pub comp: usize,
    pub agent: Agent,
    pub cost: u64,
    pub reliable: bool,
}

/// The best continuation found for one first step.
#[derive(Clone, Debug)]
pub(crate) struct Found {
    pub c1: usize,
    pub rho: u32,
    pub key: u64,
    pub steps: Vec<RawStep>,
    pub exact: bool,
    /// For inexact results: the optimistic (ρ, key) of the open path the greedy completion
    /// started from, which bounds every continuation with this first step.
    pub bound: Option<(u32, u64)>,
}

/// The outcome of one query.
#[derive(Clone, Debug)]
pub(crate) struct Outcome {
    pub found: Vec<Found>,
    pub expansions: u64,
    pub exact: bool,
}

type ClosedKey<S> = (u16, S, Phase, Option<Agent>, Vec<u16>);

struct Search<'a, S: StateSet> {
    m: &'a StepModel<S>,
    bound: Bound<'a, S>,
    avail: &'a Avail,
    s0: S,
    scale: u64,
    nodes: Vec<Node<S>>,
    heap: BinaryHeap<Item>,
    closed: FastMap<ClosedKey<S>, u64>,
    seq: u64,
    expansions: u64,
}

const ROOT: u16 = u16::MAX;

impl<'a, S: StateSet> Search<'a, S> {
    /// Components reachable from `s` using only available classes, ignoring hard criteria:
    /// an upper bound on further reliable steps.
    fn max_matches(&self, s: S, counts: &[u16]) -> u32 {
        let mut usable = S::empty();
        for (c, &k) in self.avail.class_of.iter().enumerate() {
            if k != NONE && counts[k as usize] > 0 {
                usable = usable.with(c);
            }
        }
        let mut closure = s;
        loop {
            let add = self.m.candidates(closure).and(usable);
            if add.is_empty() {
                break;
            }
            closure = closure.or(add);
        }
        let mut per_class = vec![0u16; counts.len()];
        closure
            .and_not(s)
            .for_each(|c| per_class[self.avail.class_of[c] as usize] += 1);
        per_class
            .iter()
            .zip(counts)
            .map(|(&r, &c)| u32::from(r.min(c)))
            .sum()
    }

    /// Optimistic (ρ, key, complete) of a node that still has steps to take.
    fn evaluate(&self, node: &Node<S>) -> (u32, u64, bool) {
        let lb = self.bound.key(node.s, node.agent);
        let n = self.m.n as u32;
        let p_ub = n - (lb / self.scale) as u32;
        let f = node.g + lb;
        let exact = self.bound.exact();
        match node.phase {
            Phase::Reliable => {
                let placed = node.s.count();
                let remaining = self.avail.j - (placed - self.s0.count());
                let mm = self.max_matches(node.s, &node.counts);
                let rho = if mm >= remaining {
                    p_ub
                } else {
                    p_ub.min(placed + mm)
                };
                (rho, f, false)
            }
            Phase::Free => (p_ub, f, exact),
            Phase::Blocked(rho) => (rho, f, exact),
        }
    }

    fn push(&mut self, node: Node<S>) {
        let key = (node.c1, node.s, node.phase, node.agent, node.counts.clone());
        if self.closed.get(&key).is_some_and(|&g| g <= node.g) {
            return;
        }
        self.closed.insert(key, node.g);
        let (rho, f, complete) = self.evaluate(&node);
        self.push_item(node, rho, f, complete);
    }

    fn push_item(&mut self, node: Node<S>, rho: u32, f: u64, complete: bool) {
        self.seq += 1;
        let item = Item {
            rho,
            f,
            complete,
            depth: node.depth,
            c1: node.c1,
            seq: self.seq,
            node: self.nodes.len() as u32,
        };
        self.nodes.push(node);
        self.heap.push(item);
    }

    /// The children of node `idx` (not yet pushed).
    fn children(&self, idx: u32) -> Vec<Node<S>> {
        let x = &self.nodes[idx as usize];
        let mut out = Vec::new();
        let s = x.s;
        self.m.candidates(s).for_each(|c| {
            let Some(r) = self.m.rate(s, c) else { return };
            let cost = r.cost + self.m.changeover_cost(x.agent, r.agent);
            let t = s.with(c);
            let mut counts = Vec::new();
            let mut reliable = false;
            let phase = match x.phase {
                Phase::Reliable => {
                    let k = self.avail.class_of[c];
                    if k != NONE && x.counts[k as usize] > 0 {
                        reliable = true;
                        if t.count() - self.s0.count() == self.avail.j {
                            Phase::Free
                        } else {
                            counts = x.counts.clone();
                            counts[k as usize] -= 1;
                            Phase::Reliable
                        }
                    } else {
                        Phase::Blocked(s.count())
                    }
                }
                other => other,
            };
            out.push(Node {
                s: t,
                parent: idx,
                comp: c as u16,
                agent: Some(r.agent),
                step_cost: cost,
                g: x.g + u64::from(cost),
                c1: if x.c1 == ROOT { c as u16 } else { x.c1 },
                phase,
                counts,
                depth: x.depth + 1,
                reliable,
            });
        });
        out
    }

    /// Value of a node without steps left (full product or dead end).
    fn terminal(&self, node: &Node<S>) -> (u32, u64) {
        let placed = node.s.count();
        let rho = match node.phase {
            Phase::Blocked(rho) => rho,
            _ => placed,
        };
        (
            rho,
            node.g + u64::from(self.m.n as u32 - placed) * self.scale,
        )
    }

    fn expand(&mut self, idx: u32) {
        self.expansions += 1;
        let kids = self.children(idx);
        if kids.is_empty() {
            let node = self.nodes[idx as usize].clone();
            let (rho, f) = self.terminal(&node);
            self.push_item(node, rho, f, true);
            return;
        }
        for kid in kids {
            self.push(kid);
        }
    }

    fn record(&self, item: &Item, exact: bool) -> Found {
        let mut steps = Vec::new();
        let mut i = item.node;
        while self.nodes[i as usize].c1 != ROOT {
            let n = &self.nodes[i as usize];
            steps.push(RawStep {
                comp: n.comp as usize,
                agent: n.agent.unwrap_or(Agent::Robot),
                cost: u64::from(n.step_cost),
                reliable: n.reliable,
            });
            i = n.parent;
        }
        steps.reverse();
        let last = &self.nodes[item.node as usize];
        if let Bound::Exact(t) = self.bound {
            steps.extend(tail(self.m, t, last.s, last.agent));
        }
        Found {
            c1: item.c1 as usize,
            rho: item.rho,
            key: item.f,
            steps,
            exact,
            bound: None,
        }
    }

    /// Beam search from node `start`: keep the `width` best open paths per depth (merged
    /// by search state), return the best complete path met. Width 1 is a greedy descent.
    fn beam(&mut self, start: u32, width: usize) -> Found {
        let optimistic = |i: &Item| (i.rho, std::cmp::Reverse(i.f));
        let mut level = vec![start];
        let mut best: Option<Item> = None;
        while !level.is_empty() {
            let mut next: Vec<Item> = Vec::new();
            let mut seen: FastMap<(S, Phase, Option<Agent>, Vec<u16>), usize> = FastMap::default();
            for idx in level {
                let kids = self.children(idx);
                if kids.is_empty() {
                    let node = self.nodes[idx as usize].clone();
                    let (rho, f) = self.terminal(&node);
                    let item = self.item_for(node, rho, f, true);
                    if best.is_none_or(|b| item > b) {
                        best = Some(item);
                    }
                    continue;
                }
                for kid in kids {
                    let (rho, f, complete) = self.evaluate(&kid);
                    let key = (kid.s, kid.phase, kid.agent, kid.counts.clone());
                    let item = self.item_for(kid, rho, f, complete);
                    if complete {
                        if best.is_none_or(|b| item > b) {
                            best = Some(item);
                        }
                        continue;
                    }
                    match seen.get(&key) {
                        Some(&i) if next[i] >= item => {}
                        Some(&i) => next[i] = item,
                        None => {
                            seen.insert(key, next.len());
                            next.push(item);
                        }
                    }
                }
            }
            next.sort_by(|a, b| b.cmp(a));
            next.truncate(width.max(1));
            if let Some(b) = &best {
                // bounds are optimistic: paths that cannot beat the best complete one go
                next.retain(|i| optimistic(i) > optimistic(b));
            }
            level = next.iter().map(|i| i.node).collect();
        }
        let best = best.expect("every descent ends in a complete path");
        self.record(&best, false)
    }

    /// After the node budget: complete the best remaining first steps (in order of their
    /// best open path) by beam search from their first node, recording the open bound.
    fn complete_open(
        &mut self,
        found: &mut Vec<Found>,
        k: usize,
        done: &[bool],
        first_node: &[Option<u32>],
        beam_width: usize,
    ) {
        // Best first, popped only as far as needed (sorting the whole open list cost more
        // than the search on an 85-part product).
        let mut open = std::mem::take(&mut self.heap);
        let mut seen = done.to_vec();
        while let Some(item) = open.pop() {
            let c1 = item.c1 as usize;
            if found.len() >= k {
                break;
            }
            if seen[c1] {
                continue;
            }
            seen[c1] = true;
            let mut f = match (item.complete, first_node[c1]) {
                (false, Some(start)) => self.beam(start, beam_width),
                _ => self.record(&item, false),
            };
            f.bound = Some((item.rho, item.f));
            found.push(f);
        }
    }

    fn item_for(&mut self, node: Node<S>, rho: u32, f: u64, complete: bool) -> Item {
        self.seq += 1;
        let item = Item {
            rho,
            f,
            complete,
            depth: node.depth,
            c1: node.c1,
            seq: self.seq,
            node: self.nodes.len() as u32,
        };
        self.nodes.push(node);
        item
    }
}

/// The optimal continuation from `s` read off exact tables (lowest component on ties).
fn tail<S: StateSet>(
    m: &StepModel<S>,
    t: &Tables<S>,
    mut s: S,
    mut prev: Option<Agent>,
) -> Vec<RawStep> {
    let key = |s: S, a: Option<Agent>| t.key(s, a).expect("tail states are support-closed");
    let mut steps = Vec::new();
    loop {
        let target = key(s, prev);
        let mut chosen = None;
        m.candidates(s).for_each(|c| {
            if chosen.is_some() {
                return;
            }
            if let Some(r) = m.rate(s, c) {
                let cost = u64::from(r.cost + m.changeover_cost(prev, r.agent));
                if cost + key(s.with(c), Some(r.agent)) == target {
                    chosen = Some((c, r.agent, cost));
                }
            }
        });
        let Some((c, agent, cost)) = chosen else {
            break;
        };
        steps.push(RawStep {
            comp: c,
            agent,
            cost,
            reliable: false,
        });
        s = s.with(c);
        prev = Some(agent);
    }
    steps
}

/// Run the query: the best continuation for each of up to `k` first steps, best first.
pub(crate) fn search<S: StateSet>(
    m: &StepModel<S>,
    bound: Bound<'_, S>,
    avail: &Avail,
    start: (S, Option<Agent>),
    k: usize,
    (node_budget, beam_width): (u64, usize),
) -> Outcome {
    let (s0, prev) = start;
    let mut sr = Search {
        m,
        bound,
        avail,
        s0,
        scale: m.deficit_scale(),
        nodes: Vec::new(),
        heap: BinaryHeap::new(),
        closed: FastMap::default(),
        seq: 0,
        expansions: 0,
    };
    let root = Node {
        s: s0,
        parent: 0,
        comp: 0,
        agent: prev,
        step_cost: 0,
        g: 0,
        c1: ROOT,
        phase: if avail.j == 0 {
            Phase::Free
        } else {
            Phase::Reliable
        },
        counts: avail.counts.clone(),
        depth: 0,
        reliable: false,
    };
    sr.nodes.push(root);
    for kid in sr.children(0) {
        sr.push(kid);
    }
    // the depth-1 node of every first step, where a beam search starts when the budget ends
    let mut first_node = vec![None; m.n];
    for (i, node) in sr.nodes.iter().enumerate().skip(1) {
        first_node[node.c1 as usize] = Some(i as u32);
    }
    let mut found: Vec<Found> = Vec::new();
    let mut done = vec![false; m.n];
    let mut exact = true;
    while found.len() < k {
        let Some(item) = sr.heap.pop() else { break };
        let c1 = item.c1 as usize;
        if done[c1] {
            continue;
        }
        if item.complete {
            done[c1] = true;
            found.push(sr.record(&item, true));
            continue;
        }
        let node = &sr.nodes[item.node as usize];
        let key = (node.c1, node.s, node.phase, node.agent, node.counts.clone());
        if sr.closed.get(&key).is_some_and(|&g| g < node.g) {
            continue;
        }
        if sr.expansions >= node_budget {
            exact = false;
            sr.heap.push(item);
            break;
        }
        sr.expand(item.node);
    }
    if found.len() < k && !exact {
        sr.complete_open(&mut found, k, &done, &first_node, beam_width);
    }
    found.sort_by(|a, b| {
        b.rho
            .cmp(&a.rho)
            .then(a.key.cmp(&b.key))
            .then(a.c1.cmp(&b.c1))
    });
    Outcome {
        found,
        expansions: sr.expansions,
        exact,
    }
}
