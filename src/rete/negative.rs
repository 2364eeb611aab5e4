//! Negative nodes: a token passes while no WME of the alpha memory joins with it.
//!
//! Each token keeps the number of WMEs that block it. Memories are hashed on the
//! negation's equality tests like a join's, so a WME arriving or leaving finds the tokens
//! it blocks or frees in one lookup. No per-pair records are kept: when a WME leaves, the
//! same lookup and tests tell which tokens it was blocking.

use super::Ctx;
use super::alpha::{fields, has_key};
use super::network::Rete;
use super::store::NONE;
use crate::wm::{Symbol, WmeId};

impl Rete {
    /// A token arrives at negative `node`: count its blockers; pass it on if none.
    pub(crate) fn neg_left(&mut self, node: u32, t: u32, cx: &Ctx) {
        let key = self.left_key(node, t, cx.wm);
        self.mem_insert(node, t, &key, cx.wm);
        let mut count = 0;
        if let Some((b, filter)) = self.right_bucket(node, &key, cx.wm) {
            let mut e = self.alpha.buckets[b].head;
            while e != NONE {
                let w = self.alpha.entries[e].wme;
                let f = fields(cx.wm.wme(WmeId(w)));
                if has_key(&f, filter, &key) && self.join_tests(node, t, &f, cx) {
                    count += 1;
                }
                e = self.alpha.entries[e].next;
            }
        }
        self.toks.pool[t].count = count;
        if count == 0 {
            self.emit_children(node, t, NONE, cx);
        }
    }

    /// A WME with fields `f` arrives at negative `node`: the tokens (from before this
    /// call) it joins with are blocked; those that were free lose their matches below.
    pub(crate) fn neg_right(&mut self, node: u32, f: &[Symbol; 3], cx: &Ctx) {
        let Some(b) = self.left_bucket(node, f) else {
            return;
        };
        let want = self.list_key(node, f);
        let mut t = self.buckets[b].head;
        while t != NONE {
            let next = self.toks.pool[t].mem_next;
            if self.toks.pool[t].epoch != self.epoch
                && self.token_has_key(node, t, &want, cx.wm)
                && self.join_tests(node, t, f, cx)
            {
                self.toks.pool[t].count += 1;
                if self.toks.pool[t].count == 1 {
                    self.delete_children(t, cx);
                }
            }
            t = next;
        }
    }

    /// A WME with fields `f` leaves negative `node`'s alpha memory: the tokens it was
    /// blocking count one blocker fewer; those now free are passed on.
    pub(crate) fn neg_removed(&mut self, node: u32, f: &[Symbol; 3], cx: &Ctx) {
        let Some(b) = self.left_bucket(node, f) else {
            return;
        };
        let want = self.list_key(node, f);
        let mut t = self.buckets[b].head;
        while t != NONE {
            let next = self.toks.pool[t].mem_next;
            if self.toks.pool[t].epoch != self.epoch
                && self.token_has_key(node, t, &want, cx.wm)
                && self.join_tests(node, t, f, cx)
            {
                self.toks.pool[t].count -= 1;
                if self.toks.pool[t].count == 0 {
                    self.emit_children(node, t, NONE, cx);
                }
            }
            t = next;
        }
    }
}
