//! Tokens: partial matches, stored as a tree of records in one pool.
//!
//! A token is one step of a partial match: a pointer to its parent token and the WME the
//! step added (or none, for steps through a negation or conjunctive negation). Every beta
//! node keeps the tokens arriving at it in its own memory, so a token belongs to exactly
//! one node. A token is on three intrusive lists: its parent's children (so deleting a
//! token deletes the matches built on it), its WME's tokens (so removing a WME finds them
//! at once), and a bucket of its node's memory (hashed on the join key).

use super::store::{NONE, Pool};

/// The counter of a conjunctive-negation owner whose subtree is being deleted: its
/// results going away must not re-activate it.
pub(crate) const DYING: u32 = u32::MAX;

/// The epoch of a token that will go with a WME announced for removal (no call has it).
pub(crate) const DOOMED: u32 = u32::MAX;

/// One token.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Tok {
    /// The parent token (`NONE` for a node's root token).
    pub parent: u32,
    /// The WME this step matched (`NONE` through negations).
    pub wme: u32,
    /// The node whose memory holds it.
    pub node: u32,
    /// First child token.
    pub first_child: u32,
    /// Next sibling (same parent).
    pub next_sib: u32,
    /// Previous sibling.
    pub prev_sib: u32,
    /// Next token with the same WME.
    pub wme_next: u32,
    /// Previous token with the same WME.
    pub wme_prev: u32,
    /// Next token in the memory bucket.
    pub mem_next: u32,
    /// Previous token in the memory bucket.
    pub mem_prev: u32,
    /// The memory bucket.
    pub bucket: u32,
    /// Negative node: number of WMEs blocking it. Conjunctive-negation node: number of
    /// results of its subnetwork ([`DYING`] while being deleted).
    pub count: u32,
    /// The call (WME addition, removal, ...) that made it: a right activation skips
    /// tokens made by the same call, which already saw the WME from the left.
    /// [`DOOMED`] once a WME it is built on is announced for removal.
    pub epoch: u32,
}

/// The token pool and the per-WME token lists.
#[derive(Default)]
pub(crate) struct Tokens {
    /// The tokens.
    pub pool: Pool<Tok>,
    /// Per WME (by arena index): its first token.
    pub by_wme: Vec<u32>,
}

impl Tokens {
    /// A new token of `node` under `parent` with `wme`, linked as the parent's first
    /// child and its WME's first token.
    #[inline(always)]
    pub(crate) fn make(&mut self, node: u32, parent: u32, wme: u32, epoch: u32) -> u32 {
        let next_sib = if parent == NONE {
            NONE
        } else {
            self.pool[parent].first_child
        };
        let wme_next = if wme == NONE {
            NONE
        } else {
            self.by_wme[wme as usize]
        };
        let t = self.pool.alloc(Tok {
            parent,
            wme,
            node,
            first_child: NONE,
            next_sib,
            prev_sib: NONE,
            wme_next,
            wme_prev: NONE,
            mem_next: NONE,
            mem_prev: NONE,
            bucket: NONE,
            count: 0,
            epoch,
        });
        if parent != NONE {
            if next_sib != NONE {
                self.pool[next_sib].prev_sib = t;
            }
            self.pool[parent].first_child = t;
        }
        if wme != NONE {
            if wme_next != NONE {
                self.pool[wme_next].wme_prev = t;
            }
            self.by_wme[wme as usize] = t;
        }
        t
    }

    /// Take `t` off its parent's and its WME's lists and free it (its memory bucket is
    /// the node's business).
    #[inline(always)]
    pub(crate) fn unlink_and_free(&mut self, t: u32) {
        let Tok {
            parent,
            wme,
            next_sib,
            prev_sib,
            wme_next,
            wme_prev,
            ..
        } = self.pool[t];
        if prev_sib != NONE {
            self.pool[prev_sib].next_sib = next_sib;
        } else if parent != NONE {
            self.pool[parent].first_child = next_sib;
        }
        if next_sib != NONE {
            self.pool[next_sib].prev_sib = prev_sib;
        }
        if wme != NONE {
            if wme_prev != NONE {
                self.pool[wme_prev].wme_next = wme_next;
            } else {
                self.by_wme[wme as usize] = wme_next;
            }
            if wme_next != NONE {
                self.pool[wme_next].wme_prev = wme_prev;
            }
        }
        self.pool.free(t);
    }

    /// The ancestor of `t` that is `up` steps above it.
    #[inline(always)]
    pub(crate) fn up(&self, mut t: u32, up: u16) -> u32 {
        for _ in 0..up {
            t = self.pool[t].parent;
        }
        t
    }
}
