//! Positive join nodes: a token meets the WMEs of an alpha memory.
//!
//! Both memories are hashed on the join's equality tests, so an activation from either
//! side visits only the partners whose key values are equal; the remaining tests
//! (relations between variables, second equalities on one field) are checked per pair.

use super::Ctx;
use super::alpha::{Key, fields, has_key, masked};
use super::beta::Kind;
use super::network::Rete;
use super::store::NONE;
use super::token::DOOMED;
use crate::wm::{Symbol, WmeId, WorkingMemory};

impl Rete {
    /// Whether WME fields `f` pass the non-key tests of join or negative `node` against
    /// token `t`.
    #[inline(always)]
    pub(crate) fn join_tests(&self, node: u32, t: u32, f: &[Symbol; 3], cx: &Ctx) -> bool {
        let n = &self.nodes[node];
        let Some(s) = n.spec() else { return true };
        s.tests
            .iter()
            .all(|bt| bt.holds(f, self.loc_value(t, n.depth, bt.loc, cx.wm), cx.syms))
    }

    /// The alpha-side bucket of join or negative `node` for key `key`, and the fields its
    /// WMEs must still be checked on (0: none; the join's mask while the alpha memory is a
    /// plain list, not yet hashed).
    #[inline(always)]
    pub(crate) fn right_bucket(
        &mut self,
        node: u32,
        key: &Key,
        wm: &WorkingMemory,
    ) -> Option<(u32, u8)> {
        let s = self.nodes[node].spec()?;
        let (a, mask, index) = (s.amem, s.mask, s.index);
        let amem = &self.alpha.amems[a];
        if amem.count == 0 {
            return None;
        }
        // An unhashed list: pass it, filtered by key, unless this lookup has it hashed.
        if mask != 0
            && !amem.hashed
            && (amem.count <= self.alpha.hash_at || !self.alpha.note_lookup(a, wm))
        {
            let amem = &self.alpha.amems[a];
            return Some((self.alpha.indexes[amem.indexes[0]].all, mask));
        }
        self.alpha.bucket(index, key).map(|b| (b, 0))
    }

    /// The left-memory bucket of `node` for a WME with fields `f`.
    #[inline]
    pub(crate) fn left_bucket(&self, node: u32, f: &[Symbol; 3]) -> Option<u32> {
        let n = &self.nodes[node];
        if n.single != NONE {
            return Some(n.single);
        }
        self.left.get(node, n.mask(), &masked(*f, n.mask()))
    }

    /// A token arrives at join `node`: store it, then join it with the matching WMEs.
    /// WMEs announced for removal are passed over outside conjunctive negations: every
    /// match through them would be retracted in the same phase (see
    /// [`crate::rete::Matcher::will_remove`]). Inside a subnetwork such a match would
    /// block its owner meanwhile, which Soar's order makes visible, so it is built.
    #[inline(always)]
    pub(crate) fn join_left(&mut self, node: u32, t: u32, cx: &Ctx) {
        let key = self.left_key(node, t, cx.wm);
        self.mem_insert(node, t, &key, cx.wm);
        let Some((b, filter)) = self.right_bucket(node, &key, cx.wm) else {
            return;
        };
        let skip_doomed = !self.nodes[node].in_subnetwork;
        let mut e = self.alpha.buckets[b].head;
        while e != NONE {
            let next = self.alpha.entries[e].next;
            let w = self.alpha.entries[e].wme;
            if !(skip_doomed && self.doomed[w as usize]) {
                let f = fields(cx.wm.wme(WmeId(w)));
                if has_key(&f, filter, &key) && self.join_tests(node, t, &f, cx) {
                    self.emit_children(node, t, w, cx);
                }
            }
            e = next;
        }
    }

    /// WME `w` (fields `f`) arrives at join `node`: join it with the matching tokens that
    /// were there before this call, except (outside subnetworks, as in
    /// [`Rete::join_left`]) those that will go with a WME announced for removal.
    #[inline(always)]
    pub(crate) fn join_right(&mut self, node: u32, w: u32, f: &[Symbol; 3], cx: &Ctx) {
        let Some(b) = self.left_bucket(node, f) else {
            return;
        };
        let skip_doomed = !self.nodes[node].in_subnetwork;
        let want = self.list_key(node, f);
        let mut t = self.buckets[b].head;
        while t != NONE {
            let next = self.toks.pool[t].mem_next;
            let epoch = self.toks.pool[t].epoch;
            if epoch != self.epoch
                && !(skip_doomed && epoch == DOOMED)
                && self.token_has_key(node, t, &want, cx.wm)
                && self.join_tests(node, t, f, cx)
            {
                self.emit_children(node, t, w, cx);
            }
            t = next;
        }
    }

    /// Pass every token `parent` would emit to the new node `child` alone (a node added
    /// below an existing one gets the matches from above; a left-unlinked node gets
    /// them when its alpha memory is no longer empty). When relinking, `fresh` is the
    /// WME being added: the parent's own right activation by it follows and passes its
    /// joins on, so they are left to that; and WMEs announced for removal are passed
    /// over, as in [`Rete::join_left`].
    pub(crate) fn feed(&mut self, parent: u32, child: u32, fresh: Option<u32>, cx: &Ctx) {
        let skip_doomed = fresh.is_some();
        let is_join = matches!(self.nodes[parent].kind, Kind::Join(_));
        let passes = matches!(self.nodes[parent].kind, Kind::Neg(_) | Kind::Ncc { .. });
        for t in self.memory(parent) {
            if is_join {
                let key = self.left_key(parent, t, cx.wm);
                let Some((b, filter)) = self.right_bucket(parent, &key, cx.wm) else {
                    continue;
                };
                let mut e = self.alpha.buckets[b].head;
                while e != NONE {
                    let next = self.alpha.entries[e].next;
                    let w = self.alpha.entries[e].wme;
                    if !(skip_doomed && self.doomed[w as usize]) && Some(w) != fresh {
                        let f = fields(cx.wm.wme(WmeId(w)));
                        if has_key(&f, filter, &key) && self.join_tests(parent, t, &f, cx) {
                            self.activate(child, t, w, cx);
                        }
                    }
                    e = next;
                }
            } else if passes && self.toks.pool[t].count == 0 {
                self.activate(child, t, NONE, cx);
            }
        }
    }
}
