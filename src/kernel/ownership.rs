//! Ownership: the goal-stack level of every identifier and the garbage collection of
//! identifiers nothing links to any more, as Soar 9.6 does it (`decide.cpp`, "Ownership
//! Calculations").
//!
//! A link is a WME or a preference in preference memory whose value (or referent) is an
//! identifier. Each identifier counts the links to it; goals have one special link while
//! they exist. A link from a higher level promotes the identifier and what it links to at
//! once. A removed link puts the identifier on a list of unknown level; at the end of the
//! phase, identifiers with no link left are collected, and the others are marked and found
//! again by walking the goals top down: those found take the level of the goal that reaches
//! them first, the rest are collected. Collecting an identifier removes its WMEs and its
//! preferences; WMEs the environment added (the input link) are left to the environment,
//! which owns them.

use super::agent::Agent;
use crate::wm::{Symbol, WmeId};

/// Per-identifier ownership state.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Own {
    pub(super) links: u32,
    /// Some link may come from a lower (deeper) level than the identifier's.
    pub(super) from_below: bool,
    /// On the list of identifiers whose level is unknown.
    pub(super) unknown: bool,
}

impl Agent {
    fn own(&mut self, s: Symbol) -> Option<&mut Own> {
        let Symbol::Id(i) = s else { return None };
        let i = i as usize;
        if self.own.len() <= i {
            self.own.resize(i + 1, Own::default());
        }
        Some(&mut self.own[i])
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
        self.own(to).expect("id").links += 1;
        let Some(from) = from else { return };
        let (lf, lt) = (self.level_of(from), self.level_of(to));
        if lf == lt || lf == 0 {
            return;
        }
        if lt != 0 && lf > lt {
            self.own(to).expect("id").from_below = true;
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
        let o = self.own(to).expect("id");
        let was = o.links;
        o.links = was.saturating_sub(1);
        let links = o.links;
        if was == 0 {
            return;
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
        let o = self.own(to).expect("id");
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
            for &s in ss {
                for list in &self.slots[s].lists {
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

    /// Promote `id` and everything it links to (deeper than `level`) to `level`.
    pub(super) fn promote(&mut self, id: Symbol, level: u32) {
        let mut stack = vec![id];
        let mut next = Vec::new();
        while let Some(s) = stack.pop() {
            let Symbol::Id(i) = s else { continue };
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
            self.own(s).expect("id").from_below = true;
            next.clear();
            self.links_of(s, &mut next);
            stack.extend(next.iter().copied());
        }
    }

    /// Collect an identifier: remove its WMEs (but the environment's) and its preferences.
    fn collect_id(&mut self, id: Symbol) {
        let wmes: Vec<WmeId> = self.wmes_of.get(&id).cloned().unwrap_or_default();
        for w in wmes {
            if self.inputs.contains(&w) || self.wm.get(w).is_none() {
                continue;
            }
            self.wm_remove(w);
        }
        let slots: Vec<usize> = self.slots_of.get(&id).cloned().unwrap_or_default();
        for &s in &slots {
            self.slots[s].wmes.clear();
            self.slots[s].acceptable_wmes.clear();
            let prefs: Vec<_> = self.slots[s].lists.iter().flatten().copied().collect();
            for p in prefs {
                if self.pref(p).in_tm {
                    self.remove_pref_from_tm(p);
                }
                let inst = self.pref(p).inst;
                if inst.is_none_or(|i| !self.insts.contains_key(&i.0)) {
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
    }

    /// Soar's `do_buffered_link_changes`: settle the levels of identifiers whose links
    /// went, and collect the ones that are disconnected.
    pub(super) fn ownership(&mut self) {
        if self.unknown_level.is_empty() {
            return;
        }
        // (1) No link left: certainly disconnected.
        let unknown = std::mem::take(&mut self.unknown_level);
        for s in unknown {
            if self.own(s).expect("id").links == 0 {
                self.own(s).expect("id").unknown = false;
                self.disconnected.push(s);
            } else {
                self.unknown_level.push(s);
            }
        }
        // (2) Collect them, and what they alone held.
        self.collecting = true;
        while let Some(s) = self.disconnected.pop() {
            if let Some(o) = self.own(s)
                && o.unknown
            {
                o.unknown = false;
                self.unknown_level.retain(|x| *x != s);
            }
            self.collect_id(s);
        }
        self.collecting = false;
        if self.unknown_level.is_empty() {
            return;
        }
        // (3) Mark what the remaining ones reach at or below their level.
        let mut fall_from = u32::MAX;
        let mut fall_to = 0u32;
        let mut marked = crate::rete::store::FxSet::default();
        let roots = self.unknown_level.clone();
        let mut links = Vec::new();
        for root in roots {
            let start = self.level_of(root);
            let mut stack = vec![root];
            while let Some(s) = stack.pop() {
                if marked.contains(&s) || self.level_of(s) < start {
                    continue;
                }
                marked.insert(s);
                let l = self.level_of(s);
                fall_from = fall_from.min(l);
                fall_to = fall_to.max(l);
                let o = self.own(s).expect("id");
                if o.from_below {
                    fall_to = u32::MAX;
                }
                if !o.unknown {
                    o.unknown = true;
                    self.unknown_level.push(s);
                }
                links.clear();
                self.links_of(s, &mut links);
                stack.extend(links.iter().copied());
            }
        }
        // (4) Walk the goals top down: what a goal reaches takes its level.
        for g in 0..self.goals.len() {
            let (gid, gl) = (self.goals[g].id, self.goals[g].level);
            if gl > fall_to {
                break;
            }
            if gl < fall_from {
                continue;
            }
            let mut walked = crate::rete::store::FxSet::default();
            let mut stack = vec![gid];
            while let Some(s) = stack.pop() {
                if !walked.insert(s) {
                    continue;
                }
                let o = *self.own(s).expect("id");
                if !o.unknown && self.level_of(s) < gl {
                    continue;
                }
                if o.unknown {
                    self.own(s).expect("id").unknown = false;
                    if let Symbol::Id(i) = s {
                        self.id_level[i as usize] = gl;
                    }
                }
                links.clear();
                self.links_of(s, &mut links);
                stack.extend(links.iter().copied().filter(|x| !walked.contains(x)));
            }
        }
        // (5) Whatever was not found is disconnected.
        let rest = std::mem::take(&mut self.unknown_level);
        self.collecting = true;
        let mut gone = Vec::new();
        for s in rest {
            let o = self.own(s).expect("id");
            if o.unknown {
                o.unknown = false;
                gone.push(s);
            }
        }
        for s in gone {
            self.collect_id(s);
        }
        self.disconnected.clear();
        self.collecting = false;
    }
}
