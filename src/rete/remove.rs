//! Removal: deleting tokens with everything built on them, and excising productions
//! (freeing the nodes and alpha memories no other production uses).
//!
//! Token deletion is tree-based (Doorenbos): a token's children are deleted before the
//! token, so a production token can still read its WMEs from its ancestors when it is
//! reported as retracted.

use super::beta::Kind;
use super::network::{Rete, UNLINKED_CHILD};
use super::store::NONE;
use super::token::DYING;
use super::{Ctx, RuleId};

impl Rete {
    /// Delete token `t` and every token below it.
    pub(crate) fn delete_subtree(&mut self, t: u32, cx: &Ctx) {
        let node = self.toks.pool[t].node;
        if let Kind::Ncc { .. } = self.nodes[node].kind {
            // Its results are about to go: they must not pass it on.
            self.toks.pool[t].count = DYING;
        }
        loop {
            let c = self.toks.pool[t].first_child;
            if c == NONE {
                break;
            }
            self.delete_subtree(c, cx);
        }
        match self.nodes[node].kind {
            Kind::Prod { .. } => self.record(node, t, false),
            Kind::Partner { .. } => self.partner_deleted(node, t, cx),
            _ => {}
        }
        self.mem_remove(t);
        self.toks.unlink_and_free(t);
        self.counters.tokens_deleted += 1;
    }

    /// Delete every token below `t` (it is blocked).
    pub(crate) fn delete_children(&mut self, t: u32, cx: &Ctx) {
        loop {
            let c = self.toks.pool[t].first_child;
            if c == NONE {
                break;
            }
            self.delete_subtree(c, cx);
        }
    }

    /// Excise rule `id`: report its instantiations as retracted and free what only it used.
    pub(crate) fn excise(&mut self, id: RuleId, cx: &Ctx) {
        let Some(prod) = self.prods.get_mut(id.0 as usize).and_then(|p| p.take()) else {
            return;
        };
        for &node in prod.nodes.iter().rev() {
            self.nodes[node].refs -= 1;
            if self.nodes[node].refs == 0 {
                self.free_node(node, cx);
            }
        }
    }

    /// Free `node`, which no production uses any more (its children are gone already).
    fn free_node(&mut self, node: u32, cx: &Ctx) {
        for t in self.memory(node) {
            self.delete_subtree(t, cx);
        }
        let parent = self.nodes[node].parent;
        if parent != NONE {
            let p = &mut self.nodes[parent];
            p.children.retain(|&c| c & !UNLINKED_CHILD != node);
        }
        if self.nodes[node].linked {
            self.unlink(node);
        }
        if let Some(key) = self.share_key_of(node)
            && self.share.get(&key) == Some(&node)
        {
            self.share.remove(&key);
        }
        self.drop_empty_buckets(node);
        let single = self.nodes[node].single;
        if single != NONE {
            self.buckets.free(single);
        }
        let n = self.nodes.free(node).expect("live node");
        if let Some(s) = n.spec() {
            self.alpha.amems[s.amem].waiting.retain(|&x| x != node);
            self.alpha.release_index(s.index, cx.wm);
            self.alpha.release(s.amem, cx.wm);
        }
    }
}
