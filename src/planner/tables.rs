//! Exact cost-to-go tables from a backward pass over all support-closed states.
//!
//! For every state s and previous agent a the table holds the *key* of the best maximal
//! continuation: `deficit * M + cost`, where the deficit is the number of components a
//! continuation leaves unplaced (non-zero only at dead ends made by hard criteria) and M
//! exceeds any path cost. Minimising the key therefore maximises the reachable progress
//! first and minimises the cost second, and the backward pass is a plain shortest-path
//! recursion: key(s) = min over allowed steps c of cost(s, c) + key(s + c), and
//! key(s) = (n − |s|)·M when no step is allowed.
//!
//! Two layouts: *dense* (n ≤ 32, one cell per integer 0..2^n, the state is the index) and
//! *sparse* (a hash index over the support-closed states, enumerated layer by layer).
//! Cells are `u16` when the largest key fits, `u32` otherwise.

use super::bits::StateSet;
use super::error::PlanError;
use super::model::{Agent, StepModel};
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::Ordering::Relaxed;
use std::sync::atomic::{AtomicU16, AtomicU32};

/// A small multiplicative hasher for bitset keys (std's SipHash is slow for them).
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl Hasher for FastHasher {
    fn finish(&self) -> u64 {
        // Hash tables index by the low bits, which the folded multiply (`write_u64`)
        // makes depend on every bit of the key: with the low half of a product alone,
        // states that differ only in their high components (a 64-part plate's upper
        // half) all fell into one probe chain, and counting its graph ran for hours.
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // Slices of integers come here as their bytes (a wide state's words, a search
        // node's availability counts): take them a word at a time, not a byte.
        let mut words = bytes.chunks_exact(8);
        for w in &mut words {
            self.write_u64(u64::from_le_bytes(w.try_into().expect("eight bytes")));
        }
        let rest = words.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u64(&mut self, v: u64) {
        // A folded multiply (both halves of the 128-bit product, xored: one `mul` on
        // x86-64): the low half alone lets a word's top bits reach only the top bits,
        // so a slice's words collided (byte 7 of one against byte 0 of the next).
        let p = u128::from(self.0.rotate_left(5) ^ v) * 0x51_7c_c1_b7_27_22_0a_95;
        self.0 = p as u64 ^ (p >> 64) as u64;
    }
    fn write_u32(&mut self, v: u32) {
        self.write_u64(u64::from(v));
    }
    fn write_u16(&mut self, v: u16) {
        self.write_u64(u64::from(v));
    }
    fn write_u8(&mut self, v: u8) {
        self.write_u64(u64::from(v));
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// Hash maps keyed by states.
pub(crate) type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;

/// One table cell. Cells are atomics so that the dense backward pass can fill disjoint
/// chunks of one table from several threads while reading finished chunks; relaxed loads
/// and stores compile to plain moves.
trait Cell: Send + Sync + Sized {
    fn zeroed(len: usize) -> Vec<Self>;
    fn get(&self) -> u64;
    fn put(&self, v: u64);
}

impl Cell for AtomicU16 {
    fn zeroed(len: usize) -> Vec<Self> {
        (0..len).map(|_| AtomicU16::new(0)).collect()
    }
    #[inline]
    fn get(&self) -> u64 {
        u64::from(AtomicU16::load(self, Relaxed))
    }
    #[inline]
    fn put(&self, v: u64) {
        AtomicU16::store(self, v as u16, Relaxed)
    }
}

impl Cell for AtomicU32 {
    fn zeroed(len: usize) -> Vec<Self> {
        (0..len).map(|_| AtomicU32::new(0)).collect()
    }
    #[inline]
    fn get(&self) -> u64 {
        u64::from(AtomicU32::load(self, Relaxed))
    }
    #[inline]
    fn put(&self, v: u64) {
        AtomicU32::store(self, v as u32, Relaxed)
    }
}

/// Table cells of the narrowest width that holds every key.
#[derive(Debug)]
pub(crate) enum Cells {
    U16(Vec<AtomicU16>),
    U32(Vec<AtomicU32>),
}

impl Cells {
    fn new(len: usize, max_key: u64) -> Cells {
        if max_key < u64::from(u16::MAX) {
            Cells::U16(AtomicU16::zeroed(len))
        } else {
            Cells::U32(AtomicU32::zeroed(len))
        }
    }
    #[inline]
    fn get(&self, i: usize) -> u64 {
        match self {
            Cells::U16(v) => Cell::get(&v[i]),
            Cells::U32(v) => Cell::get(&v[i]),
        }
    }
    #[inline]
    fn set(&self, i: usize, value: u64) {
        match self {
            Cells::U16(v) => v[i].put(value),
            Cells::U32(v) => v[i].put(value),
        }
    }
    fn bytes(&self) -> u64 {
        match self {
            Cells::U16(v) => v.len() as u64 * 2,
            Cells::U32(v) => v.len() as u64 * 4,
        }
    }
}

/// How states map to table rows.
#[derive(Debug)]
enum Index<S> {
    Dense,
    Sparse(FastMap<S, u32>),
}

/// Exact keys per state and previous agent.
#[derive(Debug)]
pub(crate) struct Tables<S> {
    index: Index<S>,
    /// One table when there is no changeover criterion, else one per previous agent.
    keys: Vec<Cells>,
    n: usize,
    /// Rows (states covered).
    pub rows: u64,
    /// Bytes of tables and index.
    pub bytes: u64,
}

/// The largest key: every component missing and the most expensive path.
pub(crate) fn max_key<S: StateSet>(m: &StepModel<S>) -> Result<u64, PlanError> {
    let scale = u128::from(m.deficit_scale());
    let max = (m.n as u128 + 1) * scale;
    if max >= u128::from(u32::MAX) {
        return Err(PlanError::CostOverflow(max));
    }
    Ok(max as u64)
}

/// Number of tables (1, or 2 with a changeover criterion).
pub(crate) fn agents<S: StateSet>(m: &StepModel<S>) -> usize {
    if m.changeover > 0 { 2 } else { 1 }
}

/// Bytes per table row.
pub(crate) fn row_bytes<S: StateSet>(m: &StepModel<S>) -> Result<u64, PlanError> {
    let cell = if max_key(m)? < u64::from(u16::MAX) {
        2
    } else {
        4
    };
    Ok(cell * agents(m) as u64)
}

/// The backward recursion at one state, given the successors' rows.
#[inline]
fn best_keys<S: StateSet>(
    m: &StepModel<S>,
    s: S,
    scale: u64,
    mut successor: impl FnMut(S, Agent) -> u64,
) -> [u64; 2] {
    let mut best = [u64::MAX; 2];
    let two = m.changeover > 0;
    m.candidates(s).for_each(|c| {
        if let Some(r) = m.rate(s, c) {
            let next = u64::from(r.cost) + successor(s.with(c), r.agent);
            if two {
                for (a, b) in best.iter_mut().enumerate() {
                    let ch = if a == r.agent.index() {
                        0
                    } else {
                        u64::from(m.changeover)
                    };
                    *b = (*b).min(next + ch);
                }
            } else {
                best[0] = best[0].min(next);
            }
        }
    });
    if best[0] == u64::MAX {
        let dead = (m.n as u64 - u64::from(s.count())) * scale;
        best = [dead, dead];
    }
    best
}

impl<S: StateSet> Tables<S> {
    /// Dense tables over all 2^n states (n ≤ 32). The states are cut into chunks of equal
    /// high bits; a step either stays in its chunk (at a higher index, done earlier in the
    /// descending sweep) or moves to a chunk with more high bits set, so chunks are filled
    /// in parallel group by group, by decreasing number of high bits set.
    pub fn dense(m: &StepModel<S>) -> Result<Tables<S>, PlanError> {
        let n = m.n;
        let len = 1usize << n;
        let max = max_key(m)?;
        let keys: Vec<Cells> = (0..agents(m)).map(|_| Cells::new(len, max)).collect();
        match &keys[..] {
            [Cells::U16(a)] => dense_pass(m, &[a]),
            [Cells::U32(a)] => dense_pass(m, &[a]),
            [Cells::U16(a), Cells::U16(b)] => dense_pass(m, &[a, b]),
            [Cells::U32(a), Cells::U32(b)] => dense_pass(m, &[a, b]),
            _ => unreachable!("tables of one agent count share a cell width"),
        }
        let bytes = keys.iter().map(Cells::bytes).sum();
        Ok(Tables {
            index: Index::Dense,
            keys,
            n,
            rows: len as u64,
            bytes,
        })
    }

    /// Sparse tables over the support-closed states, given layer by layer (layer k holds
    /// the states with k components).
    pub fn sparse(m: &StepModel<S>, layers: &[Vec<S>]) -> Result<Tables<S>, PlanError> {
        let max = max_key(m)?;
        let scale = m.deficit_scale();
        let rows: usize = layers.iter().map(Vec::len).sum();
        let mut index: FastMap<S, u32> = FastMap::default();
        index.reserve(rows);
        for s in layers.iter().flatten() {
            let next = index.len() as u32;
            index.insert(*s, next);
        }
        let keys: Vec<Cells> = (0..agents(m)).map(|_| Cells::new(rows, max)).collect();
        for layer in layers.iter().rev() {
            for s in layer {
                let best = best_keys(m, *s, scale, |t, agent| {
                    let row = index[&t] as usize;
                    let table = if keys.len() == 2 { agent.index() } else { 0 };
                    keys[table].get(row)
                });
                let row = index[s] as usize;
                for (a, table) in keys.iter().enumerate() {
                    table.set(row, best[a]);
                }
            }
        }
        let entry = std::mem::size_of::<(S, u32)>() as u64 + 8;
        let bytes = keys.iter().map(Cells::bytes).sum::<u64>() + index.capacity() as u64 * entry;
        Ok(Tables {
            index: Index::Sparse(index),
            keys,
            n: m.n,
            rows: rows as u64,
            bytes,
        })
    }

    /// Whether the layout is dense (one row per integer below 2^n).
    pub fn is_dense(&self) -> bool {
        matches!(self.index, Index::Dense)
    }

    fn row(&self, s: S) -> Option<usize> {
        match &self.index {
            Index::Dense => Some(s.extract(0, self.n) as usize),
            Index::Sparse(map) => map.get(&s).map(|&r| r as usize),
        }
    }

    /// The exact key of state `s` after a step by `prev` (`None`: no previous step), or
    /// `None` when the state is not covered (not support-closed).
    pub fn key(&self, s: S, prev: Option<Agent>) -> Option<u64> {
        let row = self.row(s)?;
        Some(match (self.keys.len(), prev) {
            (1, _) => self.keys[0].get(row),
            (_, Some(a)) => self.keys[a.index()].get(row),
            (_, None) => self.keys[0].get(row).min(self.keys[1].get(row)),
        })
    }
}

/// The dense backward pass over typed cells (one slice per previous agent).
fn dense_pass<S: StateSet, T: Cell>(m: &StepModel<S>, tables: &[&Vec<T>]) {
    let n = m.n;
    let scale = m.deficit_scale();
    let low = n.min(14);
    let high = n - low;
    let chunk = 1usize << low;
    let fill = |h: usize| {
        for i in (h * chunk..(h + 1) * chunk).rev() {
            let s = S::deposit(0, i as u64);
            let best = best_keys(m, s, scale, |t, agent| {
                let row = t.extract(0, n) as usize;
                let table = if tables.len() == 2 { agent.index() } else { 0 };
                tables[table][row].get()
            });
            for (a, table) in tables.iter().enumerate() {
                table[i].put(best[a]);
            }
        }
    };
    for ones in (0..=high).rev() {
        let group: Vec<usize> = (0..1usize << high)
            .filter(|h| h.count_ones() as usize == ones)
            .collect();
        group.into_par_iter().for_each(fill);
    }
}

/// All support-closed states, layer by layer; `None` when there are more than `cap`.
///
/// Each state is made once (`StepModel::next_layer`), so the layers hold exactly the
/// states and the count is checked as they are made: an 85-part model whose states pass
/// the cap is refused after `cap` states, not after sorting a layer with every state
/// repeated once per parent (ten gigabytes and a minute for `quad_nested.mpd` under a
/// one-gigabyte budget).
pub(crate) fn support_closed_layers<S: StateSet>(
    m: &StepModel<S>,
    cap: u64,
) -> Option<Vec<Vec<S>>> {
    let mut layers: Vec<Vec<S>> = vec![vec![S::empty()]];
    let mut total = 1u64;
    loop {
        let last = layers.last().expect("at least one layer");
        let next = m
            .next_layer(last, cap.saturating_sub(total), |_, _| {})
            .ok()?;
        if next.is_empty() {
            return Some(layers);
        }
        total += next.len() as u64;
        layers.push(next);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hash tables index by a hash's low bits, so keys that differ only in their high
    /// bits (states of a plate's upper half) must still spread over the low bits: with
    /// the low half of the product alone, these thousand keys shared one bucket.
    #[test]
    fn keys_differing_only_in_high_bits_spread_over_the_low_bits() {
        let low: std::collections::HashSet<u64> = (0..1000u64)
            .map(|i| {
                let mut h = FastHasher::default();
                h.write_u64(i << 40);
                h.finish() & 0xffff
            })
            .collect();
        assert!(low.len() > 900, "{} distinct low parts", low.len());
    }

    /// Slices (a wide state's words, a search node's availability counts) are hashed a
    /// word at a time: every byte still counts, the tail after the last full word too
    /// and wide states differing only in their upper word spread over the low bits.
    #[test]
    fn slices_hash_by_words_with_every_byte_counted() {
        use std::hash::{BuildHasher, BuildHasherDefault};
        let build = BuildHasherDefault::<FastHasher>::default();
        for len in 1..=20usize {
            let mut seen = std::collections::HashSet::new();
            for at in 0..len {
                for v in 1..=255u8 {
                    let mut bytes = vec![0u8; len];
                    bytes[at] = v;
                    seen.insert(build.hash_one(&bytes));
                }
            }
            assert_eq!(seen.len(), 255 * len, "{len} bytes");
        }
        let low: std::collections::HashSet<u64> = (0..1000u64)
            .map(|i| build.hash_one(crate::planner::bits::Bits::<2>([0, i << 40])) & 0xffff)
            .collect();
        assert!(low.len() > 900, "{} distinct low parts", low.len());
    }

    /// The estimate of the support-closed states (`StepModel::estimate_states`, Chen's
    /// stratified sampling of the canonical tree; the sparse preparation's early way out)
    /// is near the count where the count is known (10 to 14 million states; Knuth's
    /// single random paths missed block-30 by a factor of 25), the same for the same
    /// seed, stops once it is sure to pass what is enough, and puts products whose states
    /// are astronomically many far beyond any memory budget's cap.
    #[test]
    fn the_estimate_of_the_states_is_near_their_count() {
        let basic = crate::planner::Criteria::default();
        let model = |name: &str| {
            let product = name.parse::<crate::cell::ModelSpec>().unwrap().generate();
            let m = StepModel::<crate::planner::bits::Bits<2>>::new(&product, &basic).unwrap();
            (product, m)
        };
        for name in [
            "plane-12", "slab-16", "block-20", "stack-24", "block-30", "tower-9",
        ] {
            let (product, m) = model(name);
            let count = crate::planner::enumerate(&product, &basic, &Default::default())
                .unwrap()
                .states as f64;
            let e = m.estimate_states(10, 1, f64::INFINITY);
            assert!(
                e > 0.75 * count && e < 1.25 * count,
                "{name}: {count} states, estimate {e}"
            );
            assert_eq!(m.estimate_states(10, 1, f64::INFINITY), e, "{name}: seeded");
            let enough = count / 100.0;
            assert!(m.estimate_states(10, 1, enough) > enough, "{name}");
        }
        for name in ["block-64", "slab-64"] {
            let (_, m) = model(name);
            let e = m.estimate_states(10, 1, 1e15);
            assert!(e > 1e15, "{name}: estimate {e}");
        }
    }

    /// Checks that the canonical layers of `product` hold every support-closed state
    /// exactly once (the subsets that pass `support_closed`, tested one by one), each in
    /// the layer of its size, that the cap stops the enumeration at the count, and that
    /// the depth-first walk of the same tree (`StepModel::walk_subtree`, graph stats'
    /// tree method) visits the same states once each, with their candidates.
    fn check_layers(product: &crate::cell::Product) -> Result<(), String> {
        let m = StepModel::<u64>::new(product, &crate::planner::Criteria::default()).unwrap();
        let layers = support_closed_layers(&m, u64::MAX).unwrap();
        for (k, layer) in layers.iter().enumerate() {
            if !layer.iter().all(|s| s.count() as usize == k) {
                return Err(format!("layer {k} holds a state of another size"));
            }
        }
        let mut made: Vec<u64> = layers.iter().flatten().copied().collect();
        let len = made.len();
        made.sort_unstable();
        made.dedup();
        if made.len() != len {
            return Err(format!("{} states made more than once", len - made.len()));
        }
        let closed: Vec<u64> = (0..1u64 << m.n).filter(|&s| m.support_closed(s)).collect();
        if made != closed {
            return Err(format!(
                "{} states made, {} support-closed",
                len,
                closed.len()
            ));
        }
        let mut walked = Vec::new();
        let mut wrong_candidates = 0;
        m.walk_subtree(0, |s, c| {
            walked.push(s);
            wrong_candidates += usize::from(c != m.candidates(s));
            true
        });
        let walked_len = walked.len();
        walked.sort_unstable();
        walked.dedup();
        if walked.len() != walked_len || walked != closed || wrong_candidates > 0 {
            return Err(format!(
                "the walk visited {walked_len} states ({} distinct, {wrong_candidates} with wrong candidates), {} support-closed",
                walked.len(),
                closed.len()
            ));
        }
        if support_closed_layers(&m, len as u64 - 1).is_some() {
            return Err("a cap below the count did not stop it".into());
        }
        if support_closed_layers(&m, len as u64).is_none() {
            return Err("a cap of the count stopped it".into());
        }
        Ok(())
    }

    /// Random walls of bricks one or two units long (four wide, two deep, four high),
    /// so that a brick may stand on two: a component with several bottom neighbours,
    /// whose removal order the canonical parent must get right. (Heaps of unit cubes,
    /// where each stands on at most one, go through the same `StepModel::next_layer` in
    /// `tests/planner_counts.rs`: the layers method against the closure and bitmap
    /// counts, layer by layer.)
    fn walls() -> impl proptest::strategy::Strategy<Value = crate::cell::Product> {
        use proptest::strategy::Strategy;
        let brick = (0i64..4, 0i64..2, 0i64..4, proptest::bool::ANY);
        proptest::collection::vec(brick, 1..16).prop_map(|bricks| {
            let mut comps: Vec<crate::cell::Component> = Vec::new();
            for (x, y, z, long) in bricks {
                let mut c = crate::cell::Component::unit_cube(format!("b{}", comps.len()), x, y, z);
                if long {
                    c.size.x = 2.0;
                }
                if !comps.iter().any(|o| o.intersects(&c)) {
                    comps.push(c);
                }
            }
            crate::cell::Product::new("wall", comps).unwrap()
        })
    }

    proptest::proptest! {
        #[test]
        fn canonical_layers_of_random_brick_walls_are_their_support_closed_states(product in walls()) {
            proptest::prop_assert_eq!(check_layers(&product), Ok(()));
        }
    }

    /// Enough of the random walls have a bridge that the property above tests it.
    #[test]
    fn random_brick_walls_include_bridges() {
        use proptest::strategy::{Strategy, ValueTree};
        let mut runner = proptest::test_runner::TestRunner::deterministic();
        let bridged = (0..100)
            .filter(|_| {
                let product = walls().new_tree(&mut runner).unwrap().current();
                let m =
                    StepModel::<u64>::new(&product, &crate::planner::Criteria::default()).unwrap();
                (0..m.n).any(|c| m.support_of(c).count() > 1)
            })
            .count();
        assert!(bridged >= 10, "{bridged} of 100 walls have a bridge");
    }

    #[test]
    fn canonical_layers_of_the_generated_models_are_their_support_closed_states() {
        for name in ["plane-12", "slab-10", "block-12", "stack-12", "tower-5"] {
            let product = name.parse::<crate::cell::ModelSpec>().unwrap().generate();
            check_layers(&product).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
