//! Hash tables from (memory, key values) to memory buckets, one table per key arity.
//!
//! Most joins hash on one field (an identifier), some on two; a table per arity keeps
//! an entry for a one-field key at 24 bytes instead of 40 and compares only the fields
//! used. A key is stored as plain words (the owner, then each symbol's word, which
//! names its kind too), so equality is exact and cheap and the hash folds the words
//! into one.

use super::alpha::Key;
use super::store::FxMap;
use crate::wm::Symbol;
use std::hash::{Hash, Hasher};
use std::mem::size_of;

#[inline]
fn fold(words: &[u64]) -> u64 {
    const K: u64 = 0x2545_f491_4f6c_dd1d;
    let mut x = 0u64;
    for &w in words {
        x = (x ^ w).wrapping_mul(K).rotate_left(29);
    }
    x
}

/// The name of a bucket or dispatch entry with three key fields: the owner, then the
/// fields' symbols.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct BucketKey([u64; 4]);

impl BucketKey {
    /// The key of `owner` (node, alpha index, dispatch mask) for `k`.
    #[inline]
    pub(crate) fn new(owner: u32, k: Key) -> BucketKey {
        let [a, b, c] = k.map(Symbol::bits);
        BucketKey([owner as u64, a, b, c])
    }
}

impl Hash for BucketKey {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(&self.0));
    }
}

/// A one-field key: owner, symbol.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Key1([u64; 2]);

impl Key1 {
    #[inline]
    fn new(owner: u32, a: Symbol) -> Key1 {
        Key1([owner as u64, a.bits()])
    }
}

impl Hash for Key1 {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(&self.0));
    }
}

/// A two-field key: owner, symbols.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Key2([u64; 3]);

impl Key2 {
    #[inline]
    fn new(owner: u32, a: Symbol, b: Symbol) -> Key2 {
        Key2([owner as u64, a.bits(), b.bits()])
    }
}

impl Hash for Key2 {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(&self.0));
    }
}

/// Buckets of hashed memories by (owner, key values under a field mask).
#[derive(Default)]
pub(crate) struct BucketMap {
    one: FxMap<Key1, u32>,
    two: FxMap<Key2, u32>,
    three: FxMap<BucketKey, u32>,
}

/// The two field positions of a two-field mask.
#[inline]
fn pair(mask: u8) -> (usize, usize) {
    let i = mask.trailing_zeros() as usize;
    let j = (mask & !(1 << i)).trailing_zeros() as usize;
    (i, j)
}

impl BucketMap {
    /// The bucket of `owner` for `k` (fields in `mask`, which is not 0).
    #[inline(always)]
    pub(crate) fn get(&self, owner: u32, mask: u8, k: &Key) -> Option<u32> {
        match mask.count_ones() {
            1 => self
                .one
                .get(&Key1::new(owner, k[mask.trailing_zeros() as usize]))
                .copied(),
            2 => {
                let (i, j) = pair(mask);
                self.two.get(&Key2::new(owner, k[i], k[j])).copied()
            }
            _ => self.three.get(&BucketKey::new(owner, *k)).copied(),
        }
    }

    /// Record bucket `b` for `owner` and `k`.
    #[inline]
    pub(crate) fn insert(&mut self, owner: u32, mask: u8, k: &Key, b: u32) {
        match mask.count_ones() {
            1 => {
                self.one
                    .insert(Key1::new(owner, k[mask.trailing_zeros() as usize]), b);
            }
            2 => {
                let (i, j) = pair(mask);
                self.two.insert(Key2::new(owner, k[i], k[j]), b);
            }
            _ => {
                self.three.insert(BucketKey::new(owner, *k), b);
            }
        }
    }

    /// Keep only the buckets `keep` says to (all owners, all arities).
    pub(crate) fn retain(&mut self, mut keep: impl FnMut(u32) -> bool) {
        self.one.retain(|_, b| keep(*b));
        self.two.retain(|_, b| keep(*b));
        self.three.retain(|_, b| keep(*b));
    }

    /// Forget the bucket of `owner` for `k`.
    #[inline]
    pub(crate) fn remove(&mut self, owner: u32, mask: u8, k: &Key) {
        match mask.count_ones() {
            1 => {
                self.one
                    .remove(&Key1::new(owner, k[mask.trailing_zeros() as usize]));
            }
            2 => {
                let (i, j) = pair(mask);
                self.two.remove(&Key2::new(owner, k[i], k[j]));
            }
            _ => {
                self.three.remove(&BucketKey::new(owner, *k));
            }
        }
    }

    /// Bytes held by the tables (slots with a control byte each).
    pub(crate) fn bytes(&self) -> usize {
        self.one.capacity() * (size_of::<(Key1, u32)>() + 1)
            + self.two.capacity() * (size_of::<(Key2, u32)>() + 1)
            + self.three.capacity() * (size_of::<(BucketKey, u32)>() + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arities_are_kept_apart_and_exact() {
        let mut m = BucketMap::default();
        let k = [Symbol::id(1), Symbol::string(2), Symbol::int(3)];
        m.insert(7, 0b001, &k, 10);
        m.insert(7, 0b101, &k, 11);
        m.insert(7, 0b111, &k, 12);
        m.insert(8, 0b001, &k, 13);
        assert_eq!(m.get(7, 0b001, &k), Some(10));
        assert_eq!(m.get(7, 0b101, &k), Some(11));
        assert_eq!(m.get(7, 0b111, &k), Some(12));
        assert_eq!(m.get(8, 0b001, &k), Some(13));
        // Only the masked fields count.
        assert_eq!(
            m.get(7, 0b001, &[Symbol::id(1), Symbol::int(0), Symbol::int(0)]),
            Some(10)
        );
        // Same word, different kind: no confusion.
        assert_eq!(
            m.get(7, 0b001, &[Symbol::int(1), Symbol::int(0), Symbol::int(0)]),
            None
        );
        m.remove(7, 0b101, &k);
        assert_eq!(m.get(7, 0b101, &k), None);
        assert!(m.bytes() > 0);
    }
}
