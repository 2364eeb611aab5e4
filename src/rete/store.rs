//! Flat storage for the network: index-addressed pools with free lists, and a fast hasher
//! for the hash tables that index memories by join-key values.
//!
//! Everything in the RETE lives in one of these pools and is named by a `u32`; links
//! between records are indices, never references, so the network has no `Rc<RefCell>`
//! webs and its memory stays flat when tokens and WMEs come and go.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The "no record" index.
pub(crate) const NONE: u32 = u32::MAX;

/// A pool of plain records with a free list. Freed slots keep stale data until reused;
/// callers only follow indices they hold.
///
/// Indexing checks the bound only with debug assertions on (debug builds, and CI's test
/// run): every index a caller holds was returned by `alloc` of this pool, a pool never
/// shrinks (no operation here removes slots), and [`NONE`] is tested before it is used
/// as an index, so every index is in bounds. The matcher indexes its pools on every step
/// of a join; the checks were 4–10 % of the kernel benchmarks' instructions.
#[derive(Clone, Debug, Default)]
pub(crate) struct Pool<T: Copy> {
    items: Vec<T>,
    free: Vec<u32>,
}

impl<T: Copy> Pool<T> {
    /// Store `x` and return its index.
    #[inline]
    pub(crate) fn alloc(&mut self, x: T) -> u32 {
        match self.free.pop() {
            Some(i) => {
                self.items[i as usize] = x;
                i
            }
            None => {
                self.items.push(x);
                self.items.len() as u32 - 1
            }
        }
    }

    /// Give slot `i` back.
    #[inline]
    pub(crate) fn free(&mut self, i: u32) {
        self.free.push(i);
    }

    /// Number of live records.
    pub(crate) fn live(&self) -> usize {
        self.items.len() - self.free.len()
    }

    /// Number of slots (live and free).
    pub(crate) fn capacity(&self) -> usize {
        self.items.len()
    }
}

impl<T: Copy> std::ops::Index<u32> for Pool<T> {
    type Output = T;
    #[inline]
    fn index(&self, i: u32) -> &T {
        debug_assert!((i as usize) < self.items.len(), "index {i} out of the pool");
        // SAFETY: `i` came from `alloc` and the pool never shrinks (see `Pool`).
        unsafe { self.items.get_unchecked(i as usize) }
    }
}

impl<T: Copy> std::ops::IndexMut<u32> for Pool<T> {
    #[inline]
    fn index_mut(&mut self, i: u32) -> &mut T {
        debug_assert!((i as usize) < self.items.len(), "index {i} out of the pool");
        // SAFETY: `i` came from `alloc` and the pool never shrinks (see `Pool`).
        unsafe { self.items.get_unchecked_mut(i as usize) }
    }
}

/// A pool of records that own heap data (nodes, alpha memories). A freed slot holds a
/// default record (its heap data dropped) until reused, and is marked dead for `get` and
/// `iter`; indexing does not look at the mark. Nothing links to a freed record, and an
/// `Option` per slot cost a check on every access to a node in the hot paths (2–5 % of
/// the kernel benchmarks' instructions). Indexing checks neither the mark nor the bound
/// without debug assertions, for the reasons given at [`Pool`].
#[derive(Clone, Debug)]
pub(crate) struct Slots<T> {
    items: Vec<T>,
    live: Vec<bool>,
    free: Vec<u32>,
}

impl<T> Default for Slots<T> {
    fn default() -> Self {
        Slots {
            items: Vec::new(),
            live: Vec::new(),
            free: Vec::new(),
        }
    }
}

impl<T> Slots<T> {
    /// Store `x` and return its index.
    pub(crate) fn alloc(&mut self, x: T) -> u32 {
        match self.free.pop() {
            Some(i) => {
                self.items[i as usize] = x;
                self.live[i as usize] = true;
                i
            }
            None => {
                self.items.push(x);
                self.live.push(true);
                self.items.len() as u32 - 1
            }
        }
    }

    /// Drop the record at `i` and give its slot back (a default record stands in).
    pub(crate) fn free(&mut self, i: u32) -> Option<T>
    where
        T: Default,
    {
        let live = self.live.get_mut(i as usize)?;
        if !*live {
            return None;
        }
        *live = false;
        self.free.push(i);
        Some(std::mem::take(&mut self.items[i as usize]))
    }

    /// The record at `i`, if live.
    pub(crate) fn get(&self, i: u32) -> Option<&T> {
        self.live
            .get(i as usize)
            .copied()
            .unwrap_or(false)
            .then(|| &self.items[i as usize])
    }

    /// Live records with their indices, in index order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (u32, &T)> {
        self.items
            .iter()
            .zip(&self.live)
            .enumerate()
            .filter_map(|(i, (x, live))| live.then_some((i as u32, x)))
    }

    /// Number of live records.
    pub(crate) fn live(&self) -> usize {
        self.items.len() - self.free.len()
    }
}

impl<T> std::ops::Index<u32> for Slots<T> {
    type Output = T;
    #[inline]
    fn index(&self, i: u32) -> &T {
        debug_assert!(self.live[i as usize], "a freed slot");
        // SAFETY: `i` came from `alloc` and the slots never shrink (see `Pool`).
        unsafe { self.items.get_unchecked(i as usize) }
    }
}

impl<T> std::ops::IndexMut<u32> for Slots<T> {
    #[inline]
    fn index_mut(&mut self, i: u32) -> &mut T {
        debug_assert!(self.live[i as usize], "a freed slot");
        // SAFETY: `i` came from `alloc` and the slots never shrink (see `Pool`).
        unsafe { self.items.get_unchecked_mut(i as usize) }
    }
}

/// A multiply-rotate hasher (the scheme rustc uses): keys here are small integers and
/// symbols, for which SipHash's protection against adversarial input is not needed and
/// costs most of a join's time.
#[derive(Clone, Copy, Default)]
pub(crate) struct FxHasher {
    hash: u64,
}

const SEED: u64 = 0xf135_7aea_2e62_a9c5;

impl FxHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.hash = (self.hash ^ x).wrapping_mul(SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let mut rest = 0u64;
        for (i, b) in chunks.remainder().iter().enumerate() {
            rest |= (*b as u64) << (8 * i);
        }
        self.add(rest);
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u16(&mut self, i: u16) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn write_isize(&mut self, i: isize) {
        self.add(i as u64);
    }
    #[inline]
    fn write_i64(&mut self, i: i64) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        // The multiply leaves the best bits at the top; the table indexes by the low ones.
        self.hash.rotate_left(26)
    }
}

/// A hash map with [`FxHasher`].
pub(crate) type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// A hash set with [`FxHasher`].
pub(crate) type FxSet<K> = std::collections::HashSet<K, BuildHasherDefault<FxHasher>>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pool_reuses_freed_slots() {
        let mut p: Pool<u64> = Pool::default();
        let a = p.alloc(1);
        let b = p.alloc(2);
        p.free(a);
        assert_eq!(p.live(), 1);
        let c = p.alloc(3);
        assert_eq!(c, a);
        assert_eq!((p[b], p[c]), (2, 3));
        assert_eq!(p.capacity(), 2);
    }

    #[test]
    fn slots_drop_and_reuse() {
        let mut s: Slots<String> = Slots::default();
        let a = s.alloc("a".into());
        let _b = s.alloc("b".into());
        assert_eq!(s.free(a).as_deref(), Some("a"));
        assert!(s.get(a).is_none());
        assert_eq!(s.free(a), None);
        assert_eq!(s.alloc("c".into()), a);
        assert_eq!(
            s.iter().map(|(_, x)| x.as_str()).collect::<Vec<_>>(),
            ["c", "b"]
        );
    }

    #[test]
    fn fx_map_works_with_symbol_keys() {
        use crate::wm::Symbol;
        let mut m: FxMap<(u32, [Symbol; 3]), u32> = FxMap::default();
        for i in 0..1000 {
            m.insert(
                (
                    i % 7,
                    [Symbol::int(i as i64), Symbol::string(i), Symbol::id(3)],
                ),
                i,
            );
        }
        assert_eq!(m.len(), 1000);
        assert_eq!(
            m[&(5, [Symbol::int(12), Symbol::string(12), Symbol::id(3)])],
            12
        );
    }
}
