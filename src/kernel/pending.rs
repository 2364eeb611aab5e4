//! The queue of matched instantiations that have not fired yet (Soar's per-goal
//! `ms_o_assertions` / `ms_i_assertions` lists).
//!
//! Matches fire newest first within a goal; a match the matcher retracts before it fires
//! leaves the queue. Both must be cheap when hundreds of matches wait at once (Manners
//! proposes an operator per candidate seating): the queue keeps matches in arrival order
//! with holes where some left, finds a match by the name the matcher gave it (one probe:
//! names are never reused), and counts the waiting matches per goal level and support,
//! so that "is there activity at this level" is a lookup, not a scan.

use crate::rete::store::FxMap;
use crate::rete::{MatchId, RuleId};
use crate::wm::WmeId;

/// A match waiting to fire.
#[derive(Clone, Debug)]
pub(super) struct Pending {
    pub(super) rule: RuleId,
    pub(super) token: Box<[WmeId]>,
    /// The matcher's name for the match, which names the instantiation it becomes.
    pub(super) id: MatchId,
    pub(super) level: u32,
    pub(super) o: bool,
}

/// Up to this many positions, a waiting match is found by scanning the queue.
const SCAN_UP_TO: usize = 16;

/// Waiting matches, oldest first, with holes.
#[derive(Default)]
pub(super) struct PendingQueue {
    items: Vec<Option<Pending>>,
    /// Where each waiting match is, while the queue is long enough to need it (a short
    /// queue, the usual one, is scanned instead of hashed into).
    at: FxMap<MatchId, u32>,
    /// Whether `at` is kept (the queue has outgrown [`SCAN_UP_TO`] since it last ran dry).
    indexed: bool,
    /// Waiting matches per goal level: `[i-supported, o-supported]`.
    per_level: Vec<[u32; 2]>,
    live: usize,
}

impl PendingQueue {
    /// Queue a match.
    pub(super) fn push(&mut self, p: Pending) {
        self.compact_if_sparse();
        if self.indexed {
            self.at.insert(p.id, self.items.len() as u32);
        } else if self.items.len() >= SCAN_UP_TO {
            self.indexed = true;
            self.at.clear();
            for (i, q) in self.items.iter().enumerate() {
                if let Some(q) = q {
                    self.at.insert(q.id, i as u32);
                }
            }
            self.at.insert(p.id, self.items.len() as u32);
        }
        self.count(p.level, p.o, true);
        self.items.push(Some(p));
        self.live += 1;
    }

    /// The position of the waiting match named `id`.
    pub(super) fn find(&self, id: MatchId) -> Option<usize> {
        if self.indexed {
            self.at.get(&id).map(|&i| i as usize)
        } else {
            self.items
                .iter()
                .rposition(|q| q.as_ref().is_some_and(|q| q.id == id))
        }
    }

    /// Take the match at position `i` out of the queue (positions of the others stay).
    pub(super) fn take(&mut self, i: usize) -> Pending {
        let p = self.items[i].take().expect("a waiting match");
        if self.indexed {
            self.at.remove(&p.id);
        }
        self.count(p.level, p.o, false);
        self.live -= 1;
        if self.live == 0 && i + 1 == self.items.len() {
            // The usual case: the queue ran dry from its newest end. Start afresh.
            self.items.clear();
            self.at.clear();
            self.indexed = false;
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
        for p in items.into_iter().flatten() {
            if self.indexed {
                self.at.insert(p.id, self.items.len() as u32);
            }
            self.items.push(Some(p));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rule: u32, id: u64, level: u32, o: bool) -> Pending {
        Pending {
            rule: RuleId(rule),
            token: Box::new([]),
            id: MatchId(id),
            level,
            o,
        }
    }

    #[test]
    fn finds_takes_and_counts_through_compaction() {
        let mut q = PendingQueue::default();
        for k in 0..200u64 {
            q.push(m((k % 3) as u32, k, 1 + (k % 2) as u32, k % 5 == 0));
        }
        assert!(q.waiting(1, false) && q.waiting(2, false) && q.waiting(1, true));
        // Take every match but those with k % 7 == 0, then push more (compacts).
        for k in 0..200u64 {
            if k % 7 != 0 {
                let i = q.find(MatchId(k)).expect("found");
                let p = q.take(i);
                assert_eq!(p.id, MatchId(k));
            }
        }
        assert!(q.find(MatchId(1)).is_none());
        q.push(m(9, 1000, 3, true));
        assert!(q.end() < 200, "holes closed");
        for k in (0..200u64).filter(|k| k % 7 == 0) {
            let i = q.find(MatchId(k)).expect("kept");
            assert_eq!(q.get(i).map(|p| p.id), Some(MatchId(k)));
        }
        // The order of the kept ones is arrival order.
        let order: Vec<u64> = (0..q.end())
            .filter_map(|i| q.get(i))
            .map(|p| p.id.0)
            .collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(order.last(), Some(&1000));
        assert!(q.waiting(3, true) && !q.waiting(3, false));
        assert_eq!(q.live, order.len());
    }

    #[test]
    fn running_dry_starts_afresh_and_names_still_resolve() {
        let mut q = PendingQueue::default();
        q.push(m(1, 5, 1, false));
        q.push(m(1, 6, 2, false));
        let i = q.find(MatchId(5)).expect("older");
        assert_eq!(q.take(i).level, 1);
        assert!(
            q.find(MatchId(5)).is_none() && q.end() == 2,
            "a hole, not a shift"
        );
        let j = q.find(MatchId(6)).expect("newer");
        assert_eq!(q.take(j).level, 2);
        assert!(q.find(MatchId(6)).is_none() && q.live == 0 && q.end() == 0);
        q.push(m(2, 7, 1, true));
        assert_eq!(q.find(MatchId(7)), Some(0));
    }
}
