//! The queue of matched instantiations that have not fired yet (Soar's per-goal
//! `ms_o_assertions` / `ms_i_assertions` lists).
//!
//! Matches fire newest first within a goal; a match the matcher retracts before it fires
//! leaves the queue. Both must be cheap when hundreds of matches wait at once (Manners
//! proposes an operator per candidate seating): the queue keeps matches in arrival order
//! with holes where some left, finds a match by a hash of its rule and timetags through a
//! chain of same-hash entries, and counts the waiting matches per goal level and support,
//! so that "is there activity at this level" is a lookup, not a scan.

use crate::rete::RuleId;
use crate::rete::store::FxMap;
use crate::wm::WmeId;

/// A match waiting to fire.
#[derive(Clone, Debug)]
pub(super) struct Pending {
    pub(super) rule: RuleId,
    pub(super) token: Box<[WmeId]>,
    /// The token's timetags, which name the instantiation it becomes.
    pub(super) key: MatchKey,
    pub(super) level: u32,
    pub(super) o: bool,
}

/// No entry.
const NONE: u32 = u32::MAX;

/// Waiting matches, oldest first, with holes.
#[derive(Default)]
pub(super) struct PendingQueue {
    items: Vec<Option<Pending>>,
    /// Per item, the previous item with the same hash (`NONE` ends the chain).
    older_same_hash: Vec<u32>,
    hashes: Vec<u64>,
    /// The newest item with each hash.
    newest: FxMap<u64, u32>,
    /// Waiting matches per goal level: `[i-supported, o-supported]`.
    per_level: Vec<[u32; 2]>,
    live: usize,
}

impl PendingQueue {
    /// Queue a match.
    pub(super) fn push(&mut self, p: Pending) {
        self.compact_if_sparse();
        let h = match_hash(p.rule, &p.key);
        let i = self.items.len() as u32;
        let older = self.newest.insert(h, i).unwrap_or(NONE);
        self.count(p.level, p.o, true);
        self.items.push(Some(p));
        self.older_same_hash.push(older);
        self.hashes.push(h);
        self.live += 1;
    }

    /// The position of the waiting match of `rule` with timetags `key`, newest first.
    pub(super) fn find(&self, rule: RuleId, key: &[u64]) -> Option<usize> {
        let h = match_hash(rule, key);
        let mut i = *self.newest.get(&h)?;
        while i != NONE {
            if let Some(p) = &self.items[i as usize]
                && p.rule == rule
                && *p.key == *key
            {
                return Some(i as usize);
            }
            i = self.older_same_hash[i as usize];
        }
        None
    }

    /// Take the match at position `i` out of the queue (positions of the others stay).
    pub(super) fn take(&mut self, i: usize) -> Pending {
        let p = self.items[i].take().expect("a waiting match");
        self.count(p.level, p.o, false);
        self.live -= 1;
        if self.live == 0 && i + 1 == self.items.len() {
            // The usual case: the queue ran dry from its newest end. Start afresh.
            self.items.clear();
            self.older_same_hash.clear();
            self.hashes.clear();
            self.newest.clear();
        }
        p
    }

    /// The match at position `i`, if it still waits.
    pub(super) fn get(&self, i: usize) -> Option<&Pending> {
        self.items.get(i).and_then(|p| p.as_ref())
    }

    /// One past the last position.
    pub(super) fn end(&self) -> usize {
        self.items.len()
    }

    /// Whether matches of this support wait at `level`.
    pub(super) fn waiting(&self, level: u32, o: bool) -> bool {
        self.per_level
            .get(level as usize)
            .is_some_and(|c| c[usize::from(o)] > 0)
    }

    fn count(&mut self, level: u32, o: bool, add: bool) {
        let l = level as usize;
        if self.per_level.len() <= l {
            self.per_level.resize(l + 1, [0, 0]);
        }
        let c = &mut self.per_level[l][usize::from(o)];
        if add {
            *c += 1;
        } else {
            *c -= 1;
        }
    }

    /// Close the holes when they outnumber the waiting matches (positions change, so only
    /// between firings: `push` is called from the working-memory phase).
    fn compact_if_sparse(&mut self) {
        let holes = self.items.len() - self.live;
        if holes < 32 || holes < self.live {
            return;
        }
        let items = std::mem::take(&mut self.items);
        let hashes = std::mem::take(&mut self.hashes);
        self.older_same_hash.clear();
        self.newest.clear();
        for (p, h) in items.into_iter().zip(hashes) {
            if let Some(p) = p {
                let i = self.items.len() as u32;
                let older = self.newest.insert(h, i).unwrap_or(NONE);
                self.items.push(Some(p));
                self.older_same_hash.push(older);
                self.hashes.push(h);
            }
        }
    }
}

/// A hash of a match: its rule and its WMEs' timetags.
/// A match's timetags, shared by its pending entry, its instantiation and the index
/// from matches to instantiations (a count bump where a copy would allocate).
pub(super) type MatchKey = std::rc::Rc<[u64]>;

pub(super) fn match_hash(rule: RuleId, key: &[u64]) -> u64 {
    use std::hash::{BuildHasher, BuildHasherDefault};
    BuildHasherDefault::<crate::rete::store::FxHasher>::default().hash_one((rule, key))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rule: u32, key: &[u64], level: u32, o: bool) -> Pending {
        Pending {
            rule: RuleId(rule),
            token: Box::new([]),
            key: key.into(),
            level,
            o,
        }
    }

    #[test]
    fn finds_takes_and_counts_through_compaction() {
        let mut q = PendingQueue::default();
        for k in 0..200u64 {
            q.push(m(
                (k % 3) as u32,
                &[k, k + 1],
                1 + (k % 2) as u32,
                k % 5 == 0,
            ));
        }
        assert!(q.waiting(1, false) && q.waiting(2, false) && q.waiting(1, true));
        // Take every match but those with k % 7 == 0, then push more (compacts).
        for k in 0..200u64 {
            if k % 7 != 0 {
                let i = q.find(RuleId((k % 3) as u32), &[k, k + 1]).expect("found");
                let p = q.take(i);
                assert_eq!(*p.key, [k, k + 1]);
            }
        }
        assert!(q.find(RuleId(1), &[1, 2]).is_none());
        q.push(m(9, &[1, 2], 3, true));
        assert!(q.end() < 200, "holes closed");
        for k in (0..200u64).filter(|k| k % 7 == 0) {
            let i = q.find(RuleId((k % 3) as u32), &[k, k + 1]).expect("kept");
            assert_eq!(q.get(i).map(|p| p.key[0]), Some(k));
        }
        // The order of the kept ones is arrival order.
        let order: Vec<u64> = (0..q.end())
            .filter_map(|i| q.get(i))
            .map(|p| p.key[0])
            .collect();
        assert!(order[..order.len() - 1].windows(2).all(|w| w[0] < w[1]));
        assert_eq!(order.last(), Some(&1));
        assert!(q.waiting(3, true) && !q.waiting(3, false));
        assert_eq!(q.live, order.len());
    }

    #[test]
    fn same_rule_and_key_twice_finds_the_newest() {
        let mut q = PendingQueue::default();
        q.push(m(1, &[5], 1, false));
        q.push(m(1, &[5], 2, false));
        let i = q.find(RuleId(1), &[5]).expect("found");
        assert_eq!(q.take(i).level, 2);
        let j = q.find(RuleId(1), &[5]).expect("older");
        assert_eq!(q.take(j).level, 1);
        assert!(q.find(RuleId(1), &[5]).is_none() && q.live == 0);
    }
}
