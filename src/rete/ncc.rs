//! Conjunctive negations: a token passes while its subnetwork has no result.
//!
//! The NCC node stores each arriving token (the *owner*) and first sends it down its
//! subnetwork, a chain of ordinary nodes below the NCC node that ends in a partner node;
//! results that reach the partner walk up a fixed number of steps to their owner and
//! count themselves there. Only when the subnetwork has had its say is the owner passed
//! on, if its count is zero. Results arriving later block the owner (its matches below
//! are deleted); the last result leaving frees it. Because the subnetwork hangs below
//! the owner, the partner never sees a result before its owner exists, so no result
//! buffer is needed.

use super::Ctx;
use super::alpha::PAD;
use super::beta::Kind;
use super::network::Rete;
use super::store::NONE;
use super::token::DYING;

impl Rete {
    /// A token arrives at NCC `node`: run the subnetwork, then pass it on if unblocked.
    pub(crate) fn ncc_left(&mut self, node: u32, t: u32, cx: &Ctx) {
        self.mem_insert(node, t, &[PAD; 3], cx.wm);
        let Kind::Ncc { entry, .. } = self.nodes[node].kind else {
            return;
        };
        self.activate(entry, t, NONE, cx);
        if self.toks.pool[t].count == 0 {
            self.emit_children(node, t, NONE, cx);
        }
    }

    /// The owner (NCC-node token) of result token `t` of partner `node`, and its NCC node.
    fn owner_of(&self, node: u32, t: u32) -> (u32, u32) {
        let Kind::Partner { ncc } = self.nodes[node].kind else {
            return (NONE, NONE);
        };
        let up = self.nodes[node].depth - self.nodes[ncc].depth;
        (self.toks.up(t, up), ncc)
    }

    /// A result arrives at partner `node`: its owner is blocked.
    pub(crate) fn partner_left(&mut self, node: u32, t: u32, cx: &Ctx) {
        self.mem_insert(node, t, &[PAD; 3], cx.wm);
        let (owner, ncc) = self.owner_of(node, t);
        self.toks.pool[owner].count += 1;
        if self.toks.pool[owner].count == 1 {
            self.block_owner(ncc, owner, cx);
        }
    }

    /// A result of partner `node` is being deleted: its owner, unless it is being deleted
    /// too, may be free again.
    pub(crate) fn partner_deleted(&mut self, node: u32, t: u32, cx: &Ctx) {
        let (owner, ncc) = self.owner_of(node, t);
        let count = &mut self.toks.pool[owner].count;
        if *count == DYING {
            return;
        }
        *count -= 1;
        if *count == 0 {
            self.emit_children(ncc, owner, NONE, cx);
        }
    }

    /// Delete the matches below `owner` (not its subnetwork tokens).
    fn block_owner(&mut self, ncc: u32, owner: u32, cx: &Ctx) {
        let Kind::Ncc { entry, .. } = self.nodes[ncc].kind else {
            return;
        };
        let mut c = self.toks.pool[owner].first_child;
        while c != NONE {
            let next = self.toks.pool[c].next_sib;
            if self.toks.pool[c].node != entry {
                self.delete_subtree(c, cx);
            }
            c = next;
        }
    }
}
