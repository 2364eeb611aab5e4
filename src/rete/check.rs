//! The network's invariants, checked from scratch: what every call must leave true.
//!
//! Tests call [`Rete::check_invariants`] after each step; it recomputes what the
//! incremental structures summarise (memory counts, right-unlinking state, blocker and
//! result counts, alpha-memory contents) and reports the first disagreement.

use super::Ctx;
use super::alpha::{fields, has_key, masked};
use super::beta::Kind;
use super::network::{Rete, UNLINKED_CHILD};
use super::store::NONE;
use super::token::DYING;
use crate::wm::WmeId;

impl Rete {
    /// Check the network's invariants against working memory; `Err` names the first one
    /// broken. Costly (it recomputes every memory's summary): for tests and debugging.
    pub fn check_invariants(&self, ctx: &Ctx) -> Result<(), String> {
        self.check_alpha(ctx)?;
        self.check_left_unlinking()?;
        for (n, node) in self.nodes.iter() {
            let toks = self.memory(n);
            if toks.len() != node.count as usize {
                return Err(format!(
                    "node {n}: count {} but {} tokens",
                    node.count,
                    toks.len()
                ));
            }
            if node.spec().is_some() && node.linked != (node.count > 0) {
                return Err(format!(
                    "node {n}: linked {} with {} tokens",
                    node.linked, node.count
                ));
            }
            for &t in &toks {
                self.check_token(n, t, ctx)?;
            }
            self.check_memory_form(n, &toks, ctx)?;
        }
        Ok(())
    }

    /// A node that may left-unlink (listed on its alpha memory) is left-unlinked exactly
    /// while that memory is empty, then holds no tokens and is marked in its parent's
    /// list of children; no other node is ever left-unlinked.
    fn check_left_unlinking(&self) -> Result<(), String> {
        let mut waiting = std::collections::HashSet::new();
        for (a, amem) in self.alpha.amems.iter() {
            for &n in &amem.waiting {
                waiting.insert(n);
                let node = &self.nodes[n];
                if node.left_unlinked != (amem.count == 0) {
                    return Err(format!(
                        "node {n}: left-unlinked {} with {} WMEs in alpha memory {a}",
                        node.left_unlinked, amem.count
                    ));
                }
                if node.left_unlinked && node.count > 0 {
                    return Err(format!(
                        "node {n}: left-unlinked with {} tokens",
                        node.count
                    ));
                }
                let flagged = self.nodes[node.parent]
                    .children
                    .iter()
                    .find(|&&c| c & !UNLINKED_CHILD == n)
                    .map(|&c| c & UNLINKED_CHILD != 0);
                if flagged != Some(node.left_unlinked) {
                    return Err(format!("node {n}: its parent's list says {flagged:?}"));
                }
            }
        }
        for (n, node) in self.nodes.iter() {
            if node.left_unlinked && !waiting.contains(&n) {
                return Err(format!(
                    "node {n}: left-unlinked but on no alpha memory's list"
                ));
            }
        }
        Ok(())
    }

    /// A memory is one list (for good without a join key; while it is small with one) or
    /// hashed: then every token sits in the bucket of its own key.
    fn check_memory_form(&self, n: u32, toks: &[u32], ctx: &Ctx) -> Result<(), String> {
        let node = &self.nodes[n];
        let mask = node.mask();
        if node.single != NONE {
            if toks
                .iter()
                .any(|&t| self.toks.pool[t].bucket != node.single)
            {
                return Err(format!("node {n}: a token outside its one list"));
            }
            if mask != 0 && node.count > self.hash_at {
                return Err(format!(
                    "node {n}: a list of {} tokens, past the hash threshold {}",
                    node.count, self.hash_at
                ));
            }
            return Ok(());
        }
        for &t in toks {
            let key = self.left_key(n, t, ctx.wm);
            let b = self.toks.pool[t].bucket;
            if mask == 0 || self.left.get(n, mask, &key) != Some(b) || self.buckets[b].key != key {
                return Err(format!("node {n}: token {t} not in the bucket of its key"));
            }
        }
        Ok(())
    }

    fn check_alpha(&self, ctx: &Ctx) -> Result<(), String> {
        for (a, amem) in self.alpha.amems.iter() {
            let all = self.alpha.indexes[amem.indexes[0]].all;
            let mut e = self.alpha.buckets[all].head;
            let mut n = 0;
            while e != NONE {
                let w = WmeId(self.alpha.entries[e].wme);
                if !amem.spec.accepts(ctx.wm.wme(w), ctx.syms) {
                    return Err(format!("alpha memory {a} holds a WME it does not accept"));
                }
                n += 1;
                e = self.alpha.entries[e].next;
            }
            let expect = Rete::live_wmes(&self.known, ctx)
                .filter(|(_, w)| amem.spec.accepts(w, ctx.syms))
                .count();
            if n != amem.count as usize || n != expect {
                return Err(format!(
                    "alpha memory {a}: count {} list {n} expected {expect}",
                    amem.count
                ));
            }
            // With threshold 0 every alpha memory is hashed from its first WME; with another,
            // a list may run past it until lookups pay for hashing (`note_lookup`).
            if self.alpha.hash_at == 0 && !amem.hashed && amem.count > 0 {
                return Err(format!("alpha memory {a}: {n} WMEs, not hashed"));
            }
            // Each hashed index holds every WME once, in the bucket of its key, once the
            // memory is hashed; none before.
            let mut e = self.alpha.buckets[all].head;
            while e != NONE {
                let w = self.alpha.entries[e].wme;
                let f = fields(ctx.wm.wme(WmeId(w)));
                for &ix in &amem.indexes[1..] {
                    let mask = self.alpha.indexes[ix].mask;
                    let mut found = Vec::new();
                    let mut x = self.alpha.wme_entries[w as usize];
                    while x != NONE {
                        if self.alpha.entries[x].index == ix {
                            found.push(self.alpha.entries[x].bucket);
                        }
                        x = self.alpha.entries[x].next_of_wme;
                    }
                    let want = if amem.hashed {
                        vec![
                            self.alpha
                                .map
                                .get(ix, mask, &masked(f, mask))
                                .unwrap_or(NONE),
                        ]
                    } else {
                        Vec::new()
                    };
                    if found != want {
                        return Err(format!(
                            "alpha memory {a} index {ix}: WME {w} filed {found:?}, expected {want:?}"
                        ));
                    }
                }
                e = self.alpha.entries[e].next;
            }
        }
        Ok(())
    }

    fn check_token(&self, n: u32, t: u32, ctx: &Ctx) -> Result<(), String> {
        let node = &self.nodes[n];
        let tok = &self.toks.pool[t];
        if tok.node != n {
            return Err(format!(
                "token {t} in node {n}'s memory names node {}",
                tok.node
            ));
        }
        let parent_node = if tok.parent == NONE {
            NONE
        } else {
            self.toks.pool[tok.parent].node
        };
        if parent_node != node.parent {
            return Err(format!(
                "token {t}: parent in node {parent_node}, node's parent {}",
                node.parent
            ));
        }
        match &node.kind {
            Kind::Neg(_) => {
                let blockers = self.blockers(n, t, ctx);
                if blockers != tok.count {
                    return Err(format!(
                        "negative node {n} token {t}: count {} but {blockers} blockers",
                        tok.count
                    ));
                }
                if (tok.first_child == NONE) != (tok.count > 0) && !node.children.is_empty() {
                    return Err(format!(
                        "negative node {n} token {t}: children disagree with count"
                    ));
                }
            }
            Kind::Ncc { partner, .. } => {
                let results = self
                    .memory(*partner)
                    .into_iter()
                    .filter(|&r| self.owner(*partner, r) == t)
                    .count();
                if tok.count == DYING || results != tok.count as usize {
                    return Err(format!(
                        "NCC node {n} owner {t}: count {} but {results} results",
                        tok.count
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The number of WMEs that block token `t` of negative node `n`, recomputed.
    fn blockers(&self, n: u32, t: u32, ctx: &Ctx) -> u32 {
        let Some(s) = self.nodes[n].spec() else {
            return 0;
        };
        let all = self.alpha.indexes[self.alpha.amems[s.amem].indexes[0]].all;
        let key = self.left_key(n, t, ctx.wm);
        let mut count = 0;
        let mut e = self.alpha.buckets[all].head;
        while e != NONE {
            let f = fields(ctx.wm.wme(WmeId(self.alpha.entries[e].wme)));
            if has_key(&f, s.mask, &key) && self.join_tests(n, t, &f, ctx) {
                count += 1;
            }
            e = self.alpha.entries[e].next;
        }
        count
    }

    fn owner(&self, partner: u32, r: u32) -> u32 {
        let Kind::Partner { ncc } = self.nodes[partner].kind else {
            return NONE;
        };
        self.toks
            .up(r, self.nodes[partner].depth - self.nodes[ncc].depth)
    }
}
