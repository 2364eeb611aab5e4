//! Ownership: the goal-stack level of every identifier and the garbage collection of
//! identifiers nothing links to any more, with Soar 9.6's results (`decide.cpp`,
//! "Ownership Calculations").
//!
//! A link is a WME or a preference in preference memory whose value (or referent) is an
//! identifier. Each identifier counts the links to it and remembers where they come from;
//! goals have one special link while they exist. A link from a higher level promotes the
//! identifier and what it links to at once. A removed link puts the identifier on a list of
//! unknown level; at the end of the phase, identifiers with no link left are collected, and
//! what the others reach at or below their level is marked. Soar then walks every goal's
//! structure top down to find the marked identifiers again, which costs the size of
//! working memory per demotion (Manners: thousands of WMEs, every decision). Here the levels
//! come from the other side: a marked identifier takes the highest level among the
//! unmarked identifiers that link to it, passed on through links between marked ones
//! (a shortest-path pass over small integer levels), which gives the level Soar's walk
//! gives, in time proportional to the marked part. Marked identifiers no level reaches are
//! collected. Collecting an identifier removes its WMEs and its preferences; WMEs the
//! environment added (the input link) are left to the environment, which owns them.

use super::agent::Agent;
use crate::wm::{Symbol, WmeId};

/// Per-identifier ownership state.
#[derive(Clone, Debug, Default)]
pub(super) struct Own {
    pub(super) links: u32,
    /// The identifiers the links come from (identifier numbers, one entry per link; a
    /// goal's special link has none).
    pub(super) from: Vec<u32>,
    /// Some link may come from a lower (deeper) level than the identifier's.
    pub(super) from_below: bool,
    /// On the list of identifiers whose level is unknown.
    pub(super) unknown: bool,
    /// Records of substate instantiations that name it (see `results.rs`): while any do,
    /// its table entry is not reused.
    pub(super) held: u32,
    /// Collected, its table entry waiting for the records that name it to go.
    pub(super) collected: bool,
    /// Made by the environment (`new_input_id`), which may hold it: never reused.
    pub(super) pinned: bool,
}

/// The ownership pass's working storage, kept between calls so that a pass allocates
/// only when it meets more identifiers than any pass before.
#[derive(Default)]
pub(super) struct OwnScratch {
    /// `anchored`'s visited sources and search stack (the stack also serves the marking).
    seen: Vec<u32>,
    stack: Vec<Symbol>,
    /// Identifiers marked as of unknown level.
    marked: Vec<Symbol>,
    /// One identifier's links.
    links: Vec<Symbol>,
    /// Per marked identifier, the best level found; the levels still to pass on.
    best: crate::rete::store::FxMap<Symbol, u32>,
    heap: std::collections::BinaryHeap<std::cmp::Reverse<(u32, u32)>>,
    /// Marked identifiers no level reaches.
    gone: Vec<Symbol>,
}

impl Agent {
    fn own(&mut self, s: Symbol) -> Option<&mut Own> {
        let i = s.as_id()?;
        let i = i as usize;
        if self.own.len() <= i {
            self.own.resize(i + 1, Own::default());
        }
        Some(&mut self.own[i])
    }

    /// The ownership state of `s`, which the caller knows to be an identifier.
    fn own_of(&mut self, s: Symbol) -> &mut Own {
        self.own(s).expect("ownership is kept for identifiers only")
    }

    /// A link `from -> to` appeared (a WME or a preference); `from` is `None` for a
    /// goal's special link.
    pub(super) fn link_added(&mut self, from: Option<Symbol>, to: Symbol) {
        if !to.is_id() {
            return;
        }
        if from.is_some() && (self.syms.is_goal(to) || self.syms.is_impasse(to)) {
            return;
        }
        let o = self.own_of(to);
        o.links += 1;
        let Some(from) = from else { return };
        if let Some(f) = from.as_id() {
            o.from.push(f);
        }
        let (lf, lt) = (self.level_of(from), self.level_of(to));
        if lf == lt || lf == 0 {
            return;
        }
        if lt != 0 && lf > lt {
            self.own_of(to).from_below = true;
            return;
        }
        self.promote(to, lf);
    }

    /// A link `from -> to` went away.
    pub(super) fn link_removed(&mut self, from: Option<Symbol>, to: Symbol) {
        if !to.is_id() {
            return;
        }
        if from.is_some() && (self.syms.is_goal(to) || self.syms.is_impasse(to)) {
            return;
        }
        let collecting = self.collecting;
        let o = self.own_of(to);
        let was = o.links;
        o.links = was.saturating_sub(1);
        let links = o.links;
        if was == 0 {
            return;
        }
        if let Some(f) = from.and_then(Symbol::as_id)
            && let Some(i) = o.from.iter().rposition(|x| *x == f)
        {
            o.from.swap_remove(i);
        }
        if collecting {
            if links == 0 {
                self.disconnected.push(to);
            }
            return;
        }
        if links > 0
            && let Some(f) = from
            && self.level_of(f) != self.level_of(to)
        {
            return;
        }
        let o = self.own_of(to);
        if !o.unknown {
            o.unknown = true;
            self.unknown_level.push(to);
        }
    }

    /// The identifiers an identifier links to: its WMEs' values and its preferences'
    /// values and referents.
    pub(super) fn links_of(&self, id: Symbol, out: &mut Vec<Symbol>) {
        if let Some(ws) = self.wmes_of.get(&id) {
            for w in ws {
                let v = self.wm.wme(*w).value;
                if v.is_id() {
                    out.push(v);
                }
            }
        }
        if let Some(ss) = self.slots_of.get(&id) {
            for &(_, s) in ss {
                for list in self.slots[s].lists.iter() {
                    for p in list {
                        let p = self.pref(*p);
                        if p.value.is_id() {
                            out.push(p.value);
                        }
                        if let Some(r) = p.referent
                            && r.is_id()
                        {
                            out.push(r);
                        }
                    }
                }
            }
        }
    }

    /// Whether a chain of links that exist now leads from a goal on the stack at `id`'s
    /// level (or above) to `id`: then `id` keeps its level and needs no marking (what it
    /// reaches keeps its own). A short backward search from the links' sources; most
    /// demotions (an operator losing its proposal while still selected) end at once.
    fn anchored(&self, id: Symbol, seen: &mut Vec<u32>, stack: &mut Vec<Symbol>) -> bool {
        const LIMIT: usize = 32;
        let level = self.level_of(id);
        seen.clear();
        stack.clear();
        stack.push(id);
        while let Some(s) = stack.pop() {
            let Some(i) = s.as_id() else { continue };
            for &f in &self.own[i as usize].from {
                let src = Symbol::id(f);
                if self.syms.is_goal(src) {
                    let l = self.level_of(src);
                    if l != 0
                        && l <= level
                        && self.goals.get(l as usize - 1).is_some_and(|g| g.id == src)
                    {
                        return true;
                    }
                    continue;
                }
                if seen.contains(&f) {
                    continue;
                }
                if seen.len() >= LIMIT {
                    return false;
                }
                seen.push(f);
                stack.push(src);
            }
        }
        false
    }

    /// Promote `id` and everything it links to (deeper than `level`) to `level`.
    pub(super) fn promote(&mut self, id: Symbol, level: u32) {
        let mut stack = vec![id];
        let mut next = Vec::new();
        while let Some(s) = stack.pop() {
            let Some(i) = s.as_id() else { continue };
            if self.syms.is_goal(s) || self.syms.is_impasse(s) {
                continue;
            }
            let cur = self.id_level.get(i as usize).copied().unwrap_or(0);
            if cur != 0 && cur <= level {
                continue;
            }
            if self.id_level.len() <= i as usize {
                self.id_level.resize(i as usize + 1, 0);
            }
            self.id_level[i as usize] = level;
            self.own_of(s).from_below = true;
            next.clear();
            self.links_of(s, &mut next);
            stack.extend(next.iter().copied());
        }
    }

    /// Take out the WMEs removed states left behind (their module links and what hangs
    /// from them), in the order `remove_goals_from` gave: those of state `only`, or of
    /// every removed state.
    pub(super) fn collect_goal_garbage(&mut self, only: Option<Symbol>) {
        let mut k = 0;
        while k < self.goal_garbage.len() {
            if only.is_some_and(|g| g != self.goal_garbage[k].0) {
                k += 1;
                continue;
            }
            let (_, wmes) = self.goal_garbage.remove(k);
            for w in wmes {
                // No flush has come between the state's removal and this pass, so each is
                // still the WME it was (a second removal of a buffered one does nothing).
                if self.wm.get(w).is_some() {
                    self.wm_remove(w);
                }
            }
        }
    }

    /// Collect an identifier: remove its WMEs (but the environment's) and its preferences.
    fn collect_id(&mut self, id: Symbol) {
        if !self.goal_garbage.is_empty() {
            self.collect_goal_garbage(Some(id));
        }
        // Soar's `garbage_collect_id` order: slot by slot, the newest slot first, each
        // slot's WMEs in its list's order (the newest first); then the rest (the
        // environment's are in no slot).
        let slots: Vec<usize> = self
            .slots_of
            .get(&id)
            .map(|l| l.iter().rev().map(|(_, s)| *s).collect())
            .unwrap_or_default();
        for &s in &slots {
            for k in 0..self.slots[s].wmes.len() {
                let w = self.slots[s].wmes[k].1;
                if self.wm.get(w).is_some() {
                    self.wm_remove(w);
                }
            }
        }
        let wmes: Vec<WmeId> = self.wmes_of.get(&id).cloned().unwrap_or_default();
        for w in wmes {
            if self.inputs.contains(&w) || self.wm.get(w).is_none() {
                continue;
            }
            self.wm_remove(w);
        }
        for &s in &slots {
            self.slots[s].wmes.clear();
            self.slots[s].acceptable_wmes.clear();
            let prefs: Vec<_> = self.slots[s].lists.iter().flatten().copied().collect();
            for p in prefs {
                if self.pref(p).in_tm {
                    self.remove_pref_from_tm(p);
                }
                let inst = self.pref(p).inst;
                if inst.is_none_or(|i| !self.insts.contains_key(&i.key())) {
                    self.free_pref(p);
                }
            }
        }
        self.neg_watch.remove(&id);
        // Its slots go too (Soar's `remove_garbage_slots`); a goal is collected only once
        // it has left the stack.
        self.slots_of.remove(&id);
        for s in slots {
            let (sid, attr) = (self.slots[s].id, self.slots[s].attr);
            self.slot_index.remove(&(sid, attr));
            self.slots[s] = super::prefs::Slot::new(sid, attr, false);
            self.free_slots.push(s);
        }
        if let Some(o) = self.own(id) {
            o.collected = true;
        }
        self.release_if_unheld(id);
    }

    /// Give a collected identifier's table entry back once nothing names it: no link, no
    /// record, no WME (the environment's may outlive the collection), not the
    /// environment's own, not a goal (instantiations remember their goal). The entry is
    /// queued and reused only after the buffered WME changes reached the matcher.
    pub(super) fn release_if_unheld(&mut self, id: Symbol) {
        if self.syms.is_goal(id) || self.syms.is_impasse(id) {
            return;
        }
        if self.wmes_of.contains_key(&id) || self.slots_of.contains_key(&id) {
            return;
        }
        let Some(o) = self.own(id) else { return };
        if !o.collected || o.pinned || o.links != 0 || o.held != 0 || o.unknown {
            return;
        }
        o.collected = false;
        o.from.clear();
        self.release_queue.push(id);
    }

    /// Release the queued identifier entries (called when no WME change is buffered).
    pub(super) fn release_queued_ids(&mut self) {
        let mut queue = std::mem::take(&mut self.release_queue);
        for &id in &queue {
            let Some(i) = id.as_id() else { continue };
            let o = &mut self.own[i as usize];
            if o.links == 0 && o.held == 0 && !self.wmes_of.contains_key(&id) {
                self.syms.release_id(id);
            } else {
                o.collected = true;
            }
        }
        // Nothing is queued while releasing: the storage goes back for the next round.
        queue.clear();
        self.release_queue = queue;
    }

    /// Records name identifiers: count them, so that a collected identifier's entry is
    /// reused only after the last record naming it is gone.
    pub(super) fn hold_ids(&mut self, r: &super::results::Record, hold: bool) {
        r.for_each_id(|s| {
            let Some(o) = self.own(s) else { return };
            if hold {
                o.held += 1;
            } else {
                o.held = o.held.saturating_sub(1);
                if o.held == 0 && o.collected {
                    self.release_if_unheld(s);
                }
            }
        });
    }

    /// Soar's `do_buffered_link_changes`: settle the levels of identifiers whose links
    /// went, and collect the ones that are disconnected (a removed state among them, with
    /// what its removal left); then what removed states still connected left.
    #[inline]
    pub(super) fn ownership(&mut self) {
        if !self.changed_context_slots.is_empty() {
            self.sync_context_slots();
        }
        if !self.unknown_level.is_empty() {
            self.settle_links();
        }
        if !self.goal_garbage.is_empty() {
            self.collect_goal_garbage(None);
        }
    }

    fn settle_links(&mut self) {
        // (1) No link left: certainly disconnected (the rest keep their order). They are
        // collected in the order their links went, as Soar's `do_demotion` takes them;
        // what their collection disconnects is collected next, the last first.
        let mut kept = 0;
        let first = self.disconnected.len();
        for k in 0..self.unknown_level.len() {
            let s = self.unknown_level[k];
            if self.own_of(s).links == 0 {
                self.own_of(s).unknown = false;
                self.disconnected.push(s);
            } else {
                self.unknown_level[kept] = s;
                kept += 1;
            }
        }
        self.unknown_level.truncate(kept);
        self.disconnected[first..].reverse();
        // (2) Collect them, and what they alone held.
        self.collecting = true;
        while let Some(s) = self.disconnected.pop() {
            // Off the unknown list too (step 3 skips entries no longer flagged).
            self.own_of(s).unknown = false;
            self.collect_id(s);
        }
        self.collecting = false;
        // (3) Mark what the remaining ones reach at or below their level (goals keep
        // theirs: they are the anchors).
        let mut roots = std::mem::take(&mut self.unknown_level);
        roots.retain(|r| r.as_id().is_some_and(|i| self.own[i as usize].unknown));
        if roots.is_empty() {
            // Its storage back, for the next phase's links.
            self.unknown_level = roots;
            return;
        }
        for &r in &roots {
            self.own_of(r).unknown = false;
        }
        // Working lists kept between calls (this runs at every phase that removed a link).
        let mut sc = std::mem::take(&mut self.own_scratch);
        sc.marked.clear();
        for &root in &roots {
            if self.anchored(root, &mut sc.seen, &mut sc.stack) {
                continue;
            }
            let start = self.level_of(root);
            sc.stack.clear();
            sc.stack.push(root);
            while let Some(s) = sc.stack.pop() {
                if self.syms.is_goal(s) || self.syms.is_impasse(s) || self.level_of(s) < start {
                    continue;
                }
                let o = self.own_of(s);
                if o.unknown {
                    continue;
                }
                o.unknown = true;
                sc.marked.push(s);
                sc.links.clear();
                self.links_of(s, &mut sc.links);
                sc.stack.extend(sc.links.iter().copied());
            }
        }
        // (4) Levels from the unmarked side: each marked identifier starts at the highest
        // level among its unmarked referrers, then levels flow along links between marked
        // identifiers, highest level first (Dijkstra over levels).
        sc.best.clear();
        sc.heap.clear();
        for &m in &sc.marked {
            let Some(i) = m.as_id() else { continue };
            let mut b = u32::MAX;
            for &f in &self.own[i as usize].from {
                let src = Symbol::id(f);
                let known = self.own.get(f as usize).is_none_or(|o| !o.unknown);
                let l = self.level_of(src);
                if known && l != 0 {
                    b = b.min(l);
                }
            }
            sc.best.insert(m, b);
            if b != u32::MAX {
                sc.heap.push(std::cmp::Reverse((b, i)));
            }
        }
        while let Some(std::cmp::Reverse((l, i))) = sc.heap.pop() {
            let m = Symbol::id(i);
            if sc.best.get(&m).is_some_and(|b| *b < l) {
                continue;
            }
            sc.links.clear();
            self.links_of(m, &mut sc.links);
            for &c in &sc.links {
                if let Some(b) = sc.best.get_mut(&c)
                    && l < *b
                {
                    *b = l;
                    if let Some(ci) = c.as_id() {
                        sc.heap.push(std::cmp::Reverse((l, ci)));
                    }
                }
            }
        }
        // (5) Whatever no level reaches is disconnected.
        self.collecting = true;
        sc.gone.clear();
        for &m in &sc.marked {
            let b = sc.best[&m];
            self.own_of(m).unknown = false;
            if b == u32::MAX {
                sc.gone.push(m);
            } else if let Some(i) = m.as_id() {
                self.id_level[i as usize] = b;
            }
        }
        for &s in &sc.gone {
            self.collect_id(s);
        }
        // A garbage cycle's members still linked to each other while the first of them
        // was collected: their entries can go now.
        for &s in &sc.gone {
            self.release_if_unheld(s);
        }
        self.disconnected.clear();
        self.collecting = false;
        if self.unknown_level.is_empty() {
            // Its storage back, for the next phase's links (collecting may have queued
            // new ones meanwhile; then those stay).
            roots.clear();
            self.unknown_level = roots;
        }
        self.own_scratch = sc;
    }
}

impl Agent {
    /// Check the ownership state against a brute-force recomputation: walk every goal's
    /// structure top down (the first goal to reach an identifier gives its level) and
    /// compare with the levels kept incrementally; every identifier that still has WMEs
    /// or preferences must be reached. Returns the differences (empty when all agree).
    /// Slow (the size of working memory); for tests.
    pub fn audit_ownership(&self) -> Vec<String> {
        let mut level: crate::rete::store::FxMap<Symbol, u32> = Default::default();
        let mut links = Vec::new();
        for g in &self.goals {
            let mut stack = vec![g.id];
            while let Some(s) = stack.pop() {
                if level.contains_key(&s) {
                    continue;
                }
                if self.syms.is_goal(s) && s != g.id {
                    continue;
                }
                level.insert(s, g.level);
                links.clear();
                self.links_of(s, &mut links);
                stack.extend(links.iter().copied());
            }
        }
        let mut problems = Vec::new();
        let mut live: Vec<Symbol> = self.wmes_of.keys().chain(self.slots_of.keys()).collect();
        live.sort_by_key(|s| s.as_id().unwrap_or(0));
        live.dedup();
        for s in live {
            match level.get(&s) {
                None => problems.push(format!(
                    "{} holds WMEs or preferences but no goal reaches it",
                    self.syms.display(s)
                )),
                Some(&l) if l != self.level_of(s) => problems.push(format!(
                    "{} is at level {} but the walk finds it at {l}",
                    self.syms.display(s),
                    self.level_of(s)
                )),
                Some(_) => {}
            }
        }
        for (&s, &l) in &level {
            if let Some(i) = s.as_id() {
                let links = self.own.get(i as usize).map_or(0, |o| o.links);
                if links == 0 && !self.syms.is_goal(s) {
                    problems.push(format!(
                        "{} (level {l}) is reached but counts no link",
                        self.syms.display(s)
                    ));
                }
            }
        }
        problems
    }
}
