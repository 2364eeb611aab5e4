//! Hash tables from (memory, key values) to memory buckets, one table per key arity.
//!
//! Most joins hash on one field (an identifier), some on two; a table per arity keeps
//! an entry for a one-field key at 32 bytes instead of 64 and compares only the fields
//! used. Equality is exact; the hash folds the fields into one word.

use super::alpha::Key;
use super::store::FxMap;
use crate::wm::Symbol;
use std::hash::{Hash, Hasher};
use std::mem::size_of;

/// A symbol as one word for hashing (distinct kinds get distinct offsets).
#[inline]
fn word(s: Symbol) -> u64 {
    match s {
        Symbol::Id(i) => i as u64 ^ 0x9e37_79b9_7f4a_7c15,
        Symbol::Str(i) => i as u64 ^ 0xc2b2_ae3d_27d4_eb4f,
        Symbol::Int(i) => i as u64,
        Symbol::Float(b) => b.0 ^ 0x1656_67b1_9e37_79f9,
    }
}

#[inline]
fn fold(owner: u32, syms: &[Symbol]) -> u64 {
    const K: u64 = 0x2545_f491_4f6c_dd1d;
    let mut x = owner as u64;
    for &s in syms {
        x = (x ^ word(s)).wrapping_mul(K).rotate_left(29);
    }
    x
}

/// The name of a bucket or dispatch entry with up to three key fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct BucketKey {
    /// The owner (node, alpha index, dispatch mask).
    pub owner: u32,
    /// The key values.
    pub k: Key,
}

impl BucketKey {
    /// The key of `owner` for `k`.
    #[inline]
    pub(crate) fn new(owner: u32, k: Key) -> BucketKey {
        BucketKey { owner, k }
    }
}

impl Hash for BucketKey {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(self.owner, &self.k));
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
struct Key1 {
    owner: u32,
    a: Symbol,
}

impl Hash for Key1 {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(self.owner, &[self.a]));
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
struct Key2 {
    owner: u32,
    a: Symbol,
    b: Symbol,
}

impl Hash for Key2 {
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(fold(self.owner, &[self.a, self.b]));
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
    #[inline]
    pub(crate) fn get(&self, owner: u32, mask: u8, k: &Key) -> Option<u32> {
        match mask.count_ones() {
            1 => self
                .one
                .get(&Key1 {
                    owner,
                    a: k[mask.trailing_zeros() as usize],
                })
                .copied(),
            2 => {
                let (i, j) = pair(mask);
                self.two
                    .get(&Key2 {
                        owner,
                        a: k[i],
                        b: k[j],
                    })
                    .copied()
            }
            _ => self.three.get(&BucketKey::new(owner, *k)).copied(),
        }
    }

    /// Record bucket `b` for `owner` and `k`.
    #[inline]
    pub(crate) fn insert(&mut self, owner: u32, mask: u8, k: &Key, b: u32) {
        match mask.count_ones() {
            1 => {
                self.one.insert(
                    Key1 {
                        owner,
                        a: k[mask.trailing_zeros() as usize],
                    },
                    b,
                );
            }
            2 => {
                let (i, j) = pair(mask);
                self.two.insert(
                    Key2 {
                        owner,
                        a: k[i],
                        b: k[j],
                    },
                    b,
                );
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
                self.one.remove(&Key1 {
                    owner,
                    a: k[mask.trailing_zeros() as usize],
                });
            }
            2 => {
                let (i, j) = pair(mask);
                self.two.remove(&Key2 {
                    owner,
                    a: k[i],
                    b: k[j],
                });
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
        let k = [Symbol::Id(1), Symbol::Str(2), Symbol::Int(3)];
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
            m.get(7, 0b001, &[Symbol::Id(1), Symbol::Int(0), Symbol::Int(0)]),
            Some(10)
        );
        // Same word, different kind: no confusion.
        assert_eq!(
            m.get(7, 0b001, &[Symbol::Int(1), Symbol::Int(0), Symbol::Int(0)]),
            None
        );
        m.remove(7, 0b101, &k);
        assert_eq!(m.get(7, 0b101, &k), None);
        assert!(m.bytes() > 0);
    }
}
