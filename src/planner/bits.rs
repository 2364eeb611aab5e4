//! Assembly states as bitsets: `u64` for up to 64 components, [`Bits`] for wider products,
//! and the dynamic [`ComponentSet`] used at the planner's API.

use crate::cell::ComponentId;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;
use std::hash::Hash;

/// A set of component indices with the operations the state graph needs. Bit `i` set means
/// component `i` is placed.
pub trait StateSet: Copy + Eq + Ord + Hash + Debug + Send + Sync + 'static {
    /// How many components the type can hold.
    const CAPACITY: usize;
    /// The empty set.
    fn empty() -> Self;
    /// The set {0, ..., n-1}.
    fn first_n(n: usize) -> Self;
    /// Whether `i` is in the set.
    fn contains(&self, i: usize) -> bool;
    /// The set with `i` added.
    fn with(self, i: usize) -> Self;
    /// The set with `i` removed.
    fn without(self, i: usize) -> Self;
    /// Intersection.
    fn and(self, other: Self) -> Self;
    /// Union.
    fn or(self, other: Self) -> Self;
    /// Difference: the elements of `self` not in `other`.
    fn and_not(self, other: Self) -> Self;
    /// Whether the set is empty.
    fn is_empty(&self) -> bool;
    /// Number of elements.
    fn count(&self) -> u32;
    /// Call `f` for every element, in increasing order.
    fn for_each(self, f: impl FnMut(usize));
    /// The smallest element.
    fn first(&self) -> Option<usize>;
    /// Bits `lo..lo + len` as an integer (`len <= 64`), for table indices.
    fn extract(&self, lo: usize, len: usize) -> u64;
    /// The set whose elements `lo..lo + 64` are the bits of `v` (the inverse of `extract`).
    fn deposit(lo: usize, v: u64) -> Self;

    /// Whether the two sets share an element.
    fn intersects(self, other: Self) -> bool {
        !self.and(other).is_empty()
    }
    /// Whether every element of `self` is in `other`.
    fn is_subset(self, other: Self) -> bool {
        self.and_not(other).is_empty()
    }
    /// The elements, in increasing order.
    fn to_vec(self) -> Vec<usize> {
        let mut v = Vec::with_capacity(self.count() as usize);
        self.for_each(|i| v.push(i));
        v
    }
}

impl StateSet for u64 {
    const CAPACITY: usize = 64;
    fn empty() -> u64 {
        0
    }
    fn first_n(n: usize) -> u64 {
        if n >= 64 { u64::MAX } else { (1u64 << n) - 1 }
    }
    fn contains(&self, i: usize) -> bool {
        (self >> i) & 1 == 1
    }
    fn with(self, i: usize) -> u64 {
        self | (1 << i)
    }
    fn without(self, i: usize) -> u64 {
        self & !(1 << i)
    }
    fn and(self, o: u64) -> u64 {
        self & o
    }
    fn or(self, o: u64) -> u64 {
        self | o
    }
    fn and_not(self, o: u64) -> u64 {
        self & !o
    }
    fn is_empty(&self) -> bool {
        *self == 0
    }
    fn count(&self) -> u32 {
        self.count_ones()
    }
    fn for_each(self, mut f: impl FnMut(usize)) {
        let mut m = self;
        while m != 0 {
            f(m.trailing_zeros() as usize);
            m &= m - 1;
        }
    }
    fn first(&self) -> Option<usize> {
        (*self != 0).then(|| self.trailing_zeros() as usize)
    }
    fn extract(&self, lo: usize, len: usize) -> u64 {
        if lo >= 64 {
            0
        } else {
            (self >> lo) & u64::first_n(len)
        }
    }
    fn deposit(lo: usize, v: u64) -> u64 {
        if lo >= 64 { 0 } else { v << lo }
    }
}

/// A fixed-width bitset of `64 * W` bits for products with more than 64 components.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Bits<const W: usize>(pub [u64; W]);

impl<const W: usize> StateSet for Bits<W> {
    const CAPACITY: usize = 64 * W;
    fn empty() -> Self {
        Bits([0; W])
    }
    fn first_n(n: usize) -> Self {
        let mut b = [0u64; W];
        for (w, word) in b.iter_mut().enumerate() {
            *word = u64::first_n(n.saturating_sub(64 * w));
        }
        Bits(b)
    }
    fn contains(&self, i: usize) -> bool {
        (self.0[i / 64] >> (i % 64)) & 1 == 1
    }
    fn with(mut self, i: usize) -> Self {
        self.0[i / 64] |= 1 << (i % 64);
        self
    }
    fn without(mut self, i: usize) -> Self {
        self.0[i / 64] &= !(1 << (i % 64));
        self
    }
    fn and(mut self, o: Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a &= b;
        }
        self
    }
    fn or(mut self, o: Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a |= b;
        }
        self
    }
    fn and_not(mut self, o: Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a &= !b;
        }
        self
    }
    fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }
    fn count(&self) -> u32 {
        self.0.iter().map(|w| w.count_ones()).sum()
    }
    fn for_each(self, mut f: impl FnMut(usize)) {
        for (w, word) in self.0.iter().enumerate() {
            word.for_each(|i| f(64 * w + i));
        }
    }
    fn first(&self) -> Option<usize> {
        let w = self.0.iter().position(|&w| w != 0)?;
        Some(64 * w + self.0[w].trailing_zeros() as usize)
    }
    fn extract(&self, lo: usize, len: usize) -> u64 {
        let (w, shift) = (lo / 64, lo % 64);
        let mut v = self.0[w] >> shift;
        if shift > 0 && w + 1 < W {
            v |= self.0[w + 1] << (64 - shift);
        }
        v & u64::first_n(len)
    }
    fn deposit(lo: usize, v: u64) -> Self {
        let mut b = [0u64; W];
        let (w, shift) = (lo / 64, lo % 64);
        if w < W {
            b[w] = v << shift;
            if shift > 0 && w + 1 < W {
                b[w + 1] = v >> (64 - shift);
            }
        }
        Bits(b)
    }
}

/// A set of components of any product size, as passed to and returned by the planner.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ComponentSet {
    words: Vec<u64>,
}

impl ComponentSet {
    /// The empty set.
    pub fn new() -> ComponentSet {
        ComponentSet::default()
    }

    /// The set of the given components.
    pub fn from_ids(ids: impl IntoIterator<Item = ComponentId>) -> ComponentSet {
        let mut s = ComponentSet::new();
        for id in ids {
            s.insert(id);
        }
        s
    }

    /// Add a component.
    pub fn insert(&mut self, id: ComponentId) {
        let (w, b) = (id.index() / 64, id.index() % 64);
        if self.words.len() <= w {
            self.words.resize(w + 1, 0);
        }
        self.words[w] |= 1 << b;
    }

    /// Remove a component.
    pub fn remove(&mut self, id: ComponentId) {
        if let Some(word) = self.words.get_mut(id.index() / 64) {
            *word &= !(1 << (id.index() % 64));
        }
    }

    /// Whether a component is in the set.
    pub fn contains(&self, id: ComponentId) -> bool {
        self.words
            .get(id.index() / 64)
            .is_some_and(|w| (w >> (id.index() % 64)) & 1 == 1)
    }

    /// The number of components in the set.
    pub fn len(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// The components, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = ComponentId> + '_ {
        self.words.iter().enumerate().flat_map(|(w, &word)| {
            let mut v = Vec::new();
            word.for_each(|i| v.push(ComponentId((64 * w + i) as u32)));
            v
        })
    }

    /// The largest index plus one (0 when empty).
    pub fn bound(&self) -> usize {
        self.iter().last().map_or(0, |c| c.index() + 1)
    }

    /// As a fixed-width state (elements beyond the capacity are dropped; callers check
    /// [`ComponentSet::bound`] first).
    pub fn to_state<S: StateSet>(&self) -> S {
        let mut s = S::empty();
        for id in self.iter() {
            if id.index() < S::CAPACITY {
                s = s.with(id.index());
            }
        }
        s
    }

    /// From a fixed-width state.
    pub fn from_state<S: StateSet>(s: S) -> ComponentSet {
        let mut out = ComponentSet::new();
        s.for_each(|i| out.insert(ComponentId(i as u32)));
        out
    }
}

impl crate::cell::PlacedSet for ComponentSet {
    fn is_placed(&self, id: ComponentId) -> bool {
        self.contains(id)
    }
    fn nothing_placed(&self) -> bool {
        self.is_empty()
    }
}
