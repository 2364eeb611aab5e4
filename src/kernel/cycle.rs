//! The decision cycle over the goal stack: phases, elaboration waves with Soar's
//! waterfall (the highest active goal first), the decision procedure for each state's
//! operator slot, impasses and substates, and the consistency check that removes an
//! operator the preferences no longer support.

use super::agent::{Agent, Goal, Pending, Phase, StopReason};
use super::exploration::{NumericMode, choose};
use super::prefs::{ImpasseKind, PrefId, run_semantics};
use super::production::PrefType;
use super::rhs::Halt;
use crate::trace::{Candidate, Event};
use crate::wm::{Symbol, WmeId};
use std::time::Instant;

impl Agent {
    /// Create a state: the top state when `superstate` is `None`, else a substate for an
    /// impasse of `kind` on `attribute` with the candidate `items`.
    pub(super) fn create_goal(
        &mut self,
        superstate: Option<Symbol>,
        kind: ImpasseKind,
        attribute: Option<Symbol>,
        items: &[PrefId],
    ) {
        let level = self.goals.len() as u32 + 1;
        let s = self.new_id('S', level);
        self.syms.mark(s, true, false);
        self.link_added(None, s);
        let mut wmes = Vec::new();
        let n = self.known.arch;
        let ty = n.type_;
        let state = self.known.state;
        wmes.push(self.wm_add(s, ty, state, false));
        let sup_attr = n.superstate;
        let sup = superstate.unwrap_or(self.known.nil);
        wmes.push(self.wm_add(s, sup_attr, sup, false));
        let r = self.new_id('R', level);
        let a = n.reward_link;
        wmes.push(self.wm_add(s, a, r, false));
        let e = self.new_id('E', level);
        let a = n.epmem;
        wmes.push(self.wm_add(s, a, e, false));
        let c = self.new_id('C', level);
        let a = n.command;
        wmes.push(self.wm_add(e, a, c, false));
        let r2 = self.new_id('R', level);
        let a = n.result;
        wmes.push(self.wm_add(e, a, r2, false));
        let a = n.present_id;
        wmes.push(self.wm_add(e, a, Symbol::int(1), false));
        let l = self.new_id('L', level);
        let a = n.smem;
        wmes.push(self.wm_add(s, a, l, false));
        let c2 = self.new_id('C', level);
        let a = n.command;
        wmes.push(self.wm_add(l, a, c2, false));
        let r3 = self.new_id('R', level);
        let a = n.result;
        wmes.push(self.wm_add(l, a, r3, false));
        if let Some(at) = attribute {
            let a = n.attribute;
            wmes.push(self.wm_add(s, a, at, false));
        }
        if superstate.is_some() {
            let a = n.impasse;
            let v = n.impasse_value(kind);
            wmes.push(self.wm_add(s, a, v, false));
            let a = n.choices;
            let v = match kind {
                ImpasseKind::Tie | ImpasseKind::Conflict => n.multiple,
                _ => n.none,
            };
            wmes.push(self.wm_add(s, a, v, false));
            let a = n.quiescence;
            let t = n.t;
            wmes.push(self.wm_add(s, a, t, false));
        }
        let slot = self.slot_for(s, self.known.operator);
        self.goals.push(Goal {
            id: s,
            level,
            slot,
            wmes,
            impasse: kind,
            attribute,
            items: Vec::new(),
            counts: Vec::new(),
            gds: Default::default(),
        });
        if superstate.is_some() {
            self.update_items(level as usize - 1, items);
        }
    }

    /// Keep the `^item`, `^item-count`, `^non-numeric` and `^non-numeric-count` WMEs of
    /// goal `g` equal to `items`, as Soar's `update_impasse_items` does: `^item` and
    /// `^non-numeric` WMEs whose value stays are kept, the two counts are made anew every
    /// time (so a rule testing `^item-count` matches again), items before non-numerics.
    fn update_items(&mut self, g: usize, items: &[PrefId]) {
        let s = self.goals[g].id;
        let values: Vec<Symbol> = items.iter().map(|p| self.pref(*p).value).collect();
        let slot = self.goals.get(g.wrapping_sub(1)).map(|sup| sup.slot);
        let non_numeric: Vec<Symbol> = values
            .iter()
            .copied()
            .filter(|v| {
                slot.is_none_or(|sl| {
                    !self.slots[sl]
                        .of(PrefType::NumericIndifferent)
                        .iter()
                        .any(|p| self.pref(*p).value == *v)
                })
            })
            .collect();
        let arch = self.known.arch;
        let old_items = std::mem::take(&mut self.goals[g].items);
        let old_counts = std::mem::take(&mut self.goals[g].counts);
        // The items and their count. What goes is taken out newest first, as Soar walks
        // the state's impasse WMEs (the count, made last, goes first).
        let newest_first = |a: &Agent, ws: &mut Vec<WmeId>| {
            ws.sort_by_key(|w| std::cmp::Reverse(a.wm.wme(*w).timetag()));
        };
        let mut keep = Vec::new();
        let mut gone = Vec::new();
        for (v, w) in old_items {
            if values.contains(&v) {
                keep.push((v, w))
            } else {
                gone.push(w);
            }
        }
        gone.extend(
            old_counts
                .iter()
                .filter(|w| self.wm.wme(**w).attr == arch.item_count),
        );
        newest_first(self, &mut gone);
        for &w in &gone {
            self.wm_remove(w);
        }
        for v in &values {
            if !keep.iter().any(|(x, _)| x == v) {
                let w = self.wm_add(s, arch.item, *v, false);
                keep.push((*v, w));
            }
        }
        self.goals[g].items = keep;
        let mut counts = Vec::new();
        if !values.is_empty() {
            counts.push(self.wm_add(s, arch.item_count, Symbol::int(values.len() as i64), false));
        }
        // The non-numeric items and their count.
        let mut kept_nn = Vec::new();
        gone.clear();
        for &w in &old_counts {
            let (a, v) = {
                let x = self.wm.wme(w);
                (x.attr, x.value)
            };
            if a == arch.non_numeric {
                if non_numeric.contains(&v) {
                    kept_nn.push((v, w));
                } else {
                    gone.push(w);
                }
            } else if a == arch.non_numeric_count {
                gone.push(w);
            }
        }
        newest_first(self, &mut gone);
        for &w in &gone {
            self.wm_remove(w);
        }
        for v in &non_numeric {
            if !kept_nn.iter().any(|(x, _)| x == v) {
                let w = self.wm_add(s, arch.non_numeric, *v, false);
                kept_nn.push((*v, w));
            }
        }
        counts.extend(kept_nn.iter().map(|(_, w)| *w));
        if !non_numeric.is_empty() {
            counts.push(self.wm_add(
                s,
                arch.non_numeric_count,
                Symbol::int(non_numeric.len() as i64),
                false,
            ));
        }
        self.goals[g].counts = counts;
    }

    /// Remove the goal at stack index `g` and every goal below it, with the preferences
    /// their instantiations made.
    pub(super) fn remove_goals_from(&mut self, g: usize) {
        while self.goals.len() > g {
            let goal = self.goals.pop().expect("goal");
            let slot = goal.slot;
            self.remove_operator(slot);
            let level = goal.level;
            let doomed = self.take_level_prefs(level);
            for p in doomed {
                self.remove_pref_from_tm(p);
                let inst = self.pref(p).inst;
                if inst.is_none() {
                    self.free_pref(p);
                }
            }
            // Soar's order (`remove_existing_context_and_descendents`), which decides the
            // order of the removals in the trace and in the matcher: the items and their
            // count, then the non-numerics and theirs (`update_impasse_items` walks the
            // state's impasse WMEs newest first), then the impasse WMEs newest first. The
            // module links (`^reward-link`, `^epmem`, `^smem`, newest first) and what hangs
            // from them go in the next ownership pass, as Soar's garbage collection of the
            // state takes them: the links, then each linked object's WMEs, newest first.
            let arch = self.known.arch;
            let tt = |a: &Agent, w: &WmeId| a.wm.wme(*w).timetag();
            let mut items: Vec<WmeId> = goal.items.iter().map(|(_, w)| *w).collect();
            let (mut item_count, mut non_numeric): (Vec<WmeId>, Vec<WmeId>) = goal
                .counts
                .iter()
                .partition(|w| self.wm.wme(**w).attr == arch.item_count);
            items.append(&mut item_count);
            items.sort_by_key(|w| std::cmp::Reverse(tt(self, w)));
            non_numeric.sort_by_key(|w| std::cmp::Reverse(tt(self, w)));
            for w in items.into_iter().chain(non_numeric) {
                self.wm_remove(w);
            }
            let is_link = |a: &Agent, w: &WmeId| {
                let x = a.wm.wme(*w);
                x.id == goal.id && [arch.reward_link, arch.epmem, arch.smem].contains(&x.attr)
            };
            let (mut own, rest): (Vec<WmeId>, Vec<WmeId>) = goal
                .wmes
                .iter()
                .partition(|w| self.wm.wme(**w).id == goal.id);
            let mut links: Vec<WmeId> = own.iter().copied().filter(|w| is_link(self, w)).collect();
            own.retain(|w| !is_link(self, w));
            own.sort_by_key(|w| std::cmp::Reverse(tt(self, w)));
            for w in own {
                self.wm_remove(w);
            }
            // The linked objects in the order their links were made.
            let objects: Vec<Symbol> = links.iter().map(|w| self.wm.wme(*w).value).collect();
            links.sort_by_key(|w| std::cmp::Reverse(tt(self, w)));
            let mut garbage = links;
            for o in &objects {
                let mut of: Vec<WmeId> = rest
                    .iter()
                    .copied()
                    .filter(|w| self.wm.wme(*w).id == *o)
                    .collect();
                of.sort_by_key(|w| std::cmp::Reverse(tt(self, w)));
                garbage.extend(of);
            }
            // Anything else the state made (the top state's `^io` structure), last.
            garbage.extend(
                rest.iter()
                    .rev()
                    .filter(|w| !objects.contains(&self.wm.wme(**w).id)),
            );
            self.goal_garbage.push((goal.id, garbage));
            // The state's own link goes last, as in Soar, which decides when its collection
            // comes among the objects its removal disconnected.
            self.link_removed(None, goal.id);
            // Retractions pending at the removed level become nil-goal retractions.
            for r in self.retractions.iter_mut() {
                if r.1 == level {
                    r.1 = 0;
                }
            }
        }
        if let Some(h) = self.highest_changed
            && h as usize > self.goals.len()
        {
            self.highest_changed = None;
        }
    }

    // ----- the decision procedure -----

    fn slot_decidable(&self, g: usize) -> bool {
        let s = &self.slots[self.goals[g].slot];
        s.wmes.is_empty() && s.changed
    }

    /// Soar's `decide_context_slots`: decide the highest changed slot, or the bottom one.
    fn decide_context_slots(&mut self) {
        let mut g = match self.highest_changed {
            Some(l) if (l as usize) <= self.goals.len() && l >= 1 => l as usize - 1,
            _ => self.goals.len() - 1,
        };
        loop {
            while !self.slot_decidable(g) && g + 1 < self.goals.len() {
                g += 1;
            }
            if self.decide_slot(g) {
                break;
            }
            if g + 1 >= self.goals.len() {
                break;
            }
        }
        self.highest_changed = None;
    }

    /// Decide goal `g`'s operator slot; false if only the items of an existing impasse changed.
    fn decide_slot(&mut self, g: usize) -> bool {
        let s = self.goals[g].slot;
        let (kind, mut cands, sem) = if !self.slot_decidable(g) {
            (ImpasseKind::NoChange, Vec::new(), None)
        } else {
            let sem = run_semantics(&self.slots[s], &self.prefs);
            self.remove_operator(s);
            let mut kind = sem.impasse;
            let mut cands = sem.candidates.clone();
            if kind == ImpasseKind::None {
                if cands.is_empty() {
                    kind = ImpasseKind::NoChange;
                } else if sem.indifferent && cands.len() > 1 {
                    let values = self.numeric_values(s, cands.iter().map(|c| self.pref(*c).value));
                    let pick = choose(&self.settings.exploration, &values, &mut self.rng);
                    cands = vec![cands[pick]];
                }
            }
            (kind, cands, Some(sem))
        };
        self.slots[s].changed = false;
        let attribute = if kind == ImpasseKind::NoChange {
            if self.slots[s].wmes.is_empty() {
                self.known.state
            } else {
                self.known.operator
            }
        } else {
            self.known.operator
        };
        if attribute == self.known.state {
            self.remove_operator(s);
        }
        if kind == ImpasseKind::None {
            if g + 1 < self.goals.len() {
                self.trace_state_removal(g + 1, "because of a decision");
                self.remove_goals_from(g + 1);
            }
            let winner = cands[0];
            let value = self.pref(winner).value;
            let id = self.goals[g].id;
            let w = self.wm_add(id, self.known.operator, value, false);
            self.slots[s].wmes.push((value, w));
            if self.tracer.wants(1) {
                let chosen_by = match &sem {
                    Some(x) if x.indifferent => self.settings.exploration.policy.name().to_owned(),
                    Some(x) => x.stage.to_owned(),
                    None => "unique".into(),
                };
                // Only the JSON trace shows the candidates (and Manners has hundreds).
                let all = sem
                    .as_ref()
                    .filter(|_| self.tracer.wants_json())
                    .map(|x| x.candidates.clone())
                    .unwrap_or_default();
                let candidates = all
                    .iter()
                    .map(|c| self.candidate(s, self.pref(*c).value))
                    .collect();
                let e = Event::Operator {
                    decision: self.stats.decisions,
                    level: self.goals[g].level,
                    id: self.syms.display(value).to_string(),
                    name: self.operator_name(value),
                    candidates,
                    chosen_by,
                };
                self.tracer.emit(&e);
            }
            return true;
        }
        if kind == ImpasseKind::NoChange {
            cands.clear();
        }
        if g + 1 < self.goals.len() {
            let lower = &self.goals[g + 1];
            if lower.impasse == kind && lower.attribute == Some(attribute) {
                self.update_items(g + 1, &cands);
                return false;
            }
            self.trace_state_removal(g + 1, "because it's the wrong type of impasse");
            self.remove_goals_from(g + 1);
        }
        if self.goals.len() as u32 >= self.settings.max_goal_depth {
            self.goal_depth_exceeded = true;
            return true;
        }
        let sup = self.goals[g].id;
        self.create_goal(Some(sup), kind, Some(attribute), &cands);
        if self.tracer.wants(1) {
            let sub = self.goals.last().expect("new goal");
            let what = if kind == ImpasseKind::NoChange {
                format!("{} no-change", self.syms.display(attribute))
            } else {
                format!("{} {}", self.syms.display(attribute), kind.symbol())
            };
            let items = cands
                .iter()
                .map(|c| self.syms.display(self.pref(*c).value).to_string())
                .collect();
            let e = Event::Substate {
                decision: self.stats.decisions,
                level: self.goals[g].level,
                id: self.syms.display(sub.id).to_string(),
                impasse: what,
                items,
            };
            self.tracer.emit(&e);
        }
        true
    }

    /// The numeric values of `values` in slot `s`, in one pass over the slot's
    /// numeric-indifferent preferences (summed or averaged as the settings say; 0 for a
    /// value with none).
    fn numeric_values(&self, s: usize, values: impl Iterator<Item = Symbol>) -> Vec<f64> {
        let mut acc: crate::rete::store::FxMap<Symbol, (f64, u32)> = Default::default();
        for p in self.slots[s].of(PrefType::NumericIndifferent) {
            let p = self.pref(*p);
            if let Some(x) = p.referent.and_then(|r| r.as_f64()) {
                let e = acc.entry(p.value).or_insert((0.0, 0));
                e.0 += x;
                e.1 += 1;
            }
        }
        values
            .map(|v| match acc.get(&v) {
                None => 0.0,
                Some(&(sum, n)) => match self.settings.exploration.mode {
                    NumericMode::Sum => sum,
                    NumericMode::Avg => sum / f64::from(n),
                },
            })
            .collect()
    }

    fn candidate(&self, s: usize, v: Symbol) -> Candidate {
        let slot = &self.slots[s];
        let mut preferences = Vec::new();
        let mut numeric = None;
        for list in slot.lists.iter() {
            for p in list {
                let p = self.pref(*p);
                if p.value != v {
                    continue;
                }
                let r = p
                    .referent
                    .map(|r| format!(" {}", self.syms.display(r)))
                    .unwrap_or_default();
                preferences.push(format!("{}{r}", p.ty.symbol()));
                if p.ty == PrefType::NumericIndifferent {
                    numeric = Some(self.numeric_values(s, std::iter::once(v))[0]);
                }
            }
        }
        Candidate {
            id: self.syms.display(v).to_string(),
            name: self.operator_name(v),
            preferences,
            numeric,
        }
    }

    /// The `^name` of an operator, if it has one.
    pub fn operator_name(&self, op: Symbol) -> Option<String> {
        let s = self.find_slot(op, self.known.name)?;
        self.slots[s]
            .wmes
            .first()
            .map(|(v, _)| self.syms.to_text(*v))
    }

    // ----- consistency -----

    /// Whether goal `g`'s current decision still follows from its preferences.
    fn consistent(&self, g: usize) -> bool {
        let s = self.goals[g].slot;
        let op = self.slots[s].wmes.first().map(|(v, _)| *v);
        let mut current = if g + 1 < self.goals.len() {
            self.goals[g + 1].impasse
        } else {
            ImpasseKind::None
        };
        if op.is_some() && current == ImpasseKind::NoChange {
            current = ImpasseKind::None;
        }
        let sem = run_semantics(&self.slots[s], &self.prefs);
        if sem.impasse != current {
            return false;
        }
        match sem.impasse {
            ImpasseKind::None => match op {
                Some(v) => sem.candidates.iter().any(|c| self.pref(*c).value == v),
                None => g + 1 >= self.goals.len(),
            },
            _ => true,
        }
    }

    /// Soar's `check_context_slot_decisions` through goal level `level`; false if a decision was removed.
    fn check_consistency(&mut self, level: u32) -> bool {
        let Some(h) = self.highest_changed else {
            return true;
        };
        let mut g = h as usize - 1;
        while g < self.goals.len() && self.goals[g].level <= level {
            let s = self.goals[g].slot;
            if (g + 1 < self.goals.len() || !self.slots[s].wmes.is_empty())
                && self.slots[s].changed
                && !self.consistent(g)
            {
                if self.tracer.wants(2) {
                    let goal = self.syms.display(self.goals[g].id).to_string();
                    self.consistency(format!(
                        "Removing substates of {goal} because the operator last selected in {goal} is not\nconsistent with the current preferences."
                    ));
                    if self.slots[s].wmes.is_empty() {
                        self.consistency(format!(
                            "       REMOVING CONTEXT SLOT: Slot Identifier [{goal}] and attribute [operator]"
                        ));
                    }
                    self.consistency(format!(
                        "          Decision for goal [{goal}] is inconsistent.  Replacing it with...."
                    ));
                }
                self.remove_operator(s);
                if g + 1 < self.goals.len() {
                    self.remove_goals_from(g + 1);
                }
                self.ownership();
                self.flush_wm();
                return false;
            }
            g += 1;
        }
        true
    }

    // ----- elaboration -----

    fn i_activity(&self, level: u32) -> bool {
        self.pending.waiting(level, false) || self.retractions.iter().any(|r| r.1 == level)
    }

    fn activity(&self, level: u32, apply: bool) -> bool {
        self.i_activity(level) || (apply && self.pending.waiting(level, true))
    }

    fn highest_active(&self, from: usize, apply: bool) -> Option<usize> {
        (from..self.goals.len()).find(|g| self.activity(self.goals[*g].level, apply))
    }

    /// One preference phase (Soar's `do_preference_phase`) starting at goal `active`.
    fn preference_phase(&mut self, active: usize, pe: bool, apply: bool) {
        let highest = active;
        let highest_level = self.goals[highest].level;
        let mut next_change_level = highest_level;
        let mut g = active;
        loop {
            let change_level = next_change_level;
            let level = self.goals[g].level;
            if self.tracer.wants(3) {
                self.trace_inner_elaboration(g);
            }
            let mut fired = std::mem::take(&mut self.fired_scratch);
            fired.clear();
            let mut any = false;
            let mut i = if self.pending.waiting(level, pe) {
                self.pending.end()
            } else {
                0
            };
            while i > 0 {
                i -= 1;
                let Some(p) = self.pending.get(i) else {
                    continue;
                };
                if p.level != level || p.o != pe {
                    continue;
                }
                any = true;
                if g == highest || self.may_fire_below(p, change_level) {
                    let p: Pending = self.pending.take(i);
                    fired.push(self.fire(p));
                    fired.append(&mut self.new_justifications);
                } else if self.tracer.wants(3) {
                    self.trace_waterfall_block(i, change_level);
                }
            }
            if any && level > next_change_level {
                next_change_level = level;
            }
            self.assert_new_preferences(&fired);
            self.fired_scratch = fired;
            if g + 1 >= self.goals.len() {
                break;
            }
            match self.highest_active(g + 1, apply) {
                Some(x) => g = x,
                None => break,
            }
        }
        // Retractions at the highest active goal, then those whose goal is gone.
        self.retract_where(|level| level == highest_level || level == 0);
    }

    /// Retract the queued instantiations whose retraction level passes `due`, newest
    /// first (Soar's order), keeping the others queued in their order. One pass: a
    /// phase can retract hundreds (Manners' proposals when the context changes).
    fn retract_where(&mut self, due: impl Fn(u32) -> bool) {
        let mut now = std::mem::take(&mut self.retraction_scratch);
        now.clear();
        self.retractions.retain(|&(k, level)| {
            let go = due(level);
            if go {
                now.push(k);
            }
            !go
        });
        for &k in now.iter().rev() {
            self.retract_instantiation(k);
        }
        self.retraction_scratch = now;
    }

    /// The new waterfall: below the highest active goal, an instantiation fires only if
    /// it changes nothing at or above the change level.
    fn may_fire_below(&self, p: &Pending, change_level: u32) -> bool {
        self.blocking_id(p, change_level).is_none()
    }

    /// Soar's "*** Waterfall: aborting firing because (S1 * *) level 1 is on or higher
    /// (lower int) than change level 1" (watch 3) for waiting match `i`.
    #[cold]
    fn trace_waterfall_block(&mut self, i: usize, change_level: u32) {
        let Some(p) = self.pending.get(i) else { return };
        let Some(Some(id)) = self.blocking_id(p, change_level) else {
            return;
        };
        let message = format!(
            "*** Waterfall: aborting firing because ({} * *) level {} is on or higher (lower int) than change level {change_level}",
            self.syms.display(id),
            self.level_of(id)
        );
        self.tracer.emit(&Event::Waterfall { message });
    }

    /// What keeps waiting match `p` from firing below the highest active goal: the first
    /// identifier an action changes at or above the change level (`Some(None)` when the
    /// production is gone), or `None` when it may fire.
    fn blocking_id(&self, p: &Pending, change_level: u32) -> Option<Option<Symbol>> {
        let Some(prod) = self
            .by_rule
            .get(p.rule)
            .and_then(|i| self.prods[i].as_deref())
        else {
            return Some(None);
        };
        let b = prod.bind(&p.token, &self.wm);
        for a in &prod.actions {
            if let super::production::Action::Make {
                id: super::production::RhsValue::Var(v),
                ..
            } = a
                && let Some(Some(s)) = b.get(*v as usize)
                && self.level_of(*s) <= change_level
            {
                return Some(Some(*s));
            }
        }
        None
    }

    fn elaborate(&mut self, apply: bool) {
        self.e_cycles_this_phase = 0;
        // The apply phase's subphase lines (watch 2).
        let subphases = apply && self.tracer.wants(2);
        let mut previous: Option<usize> = None;
        let mut firing_pe = false;
        loop {
            let any = (0..self.goals.len()).any(|g| self.activity(self.goals[g].level, apply))
                || self.retractions.iter().any(|r| r.1 == 0);
            if !any {
                let bottom = self.goals.len() - 1;
                if !firing_pe && !self.i_activity(self.goals[bottom].level) {
                    self.check_consistency(self.goals[bottom].level);
                }
                return;
            }
            if self.e_cycles_this_phase >= self.settings.max_elaborations {
                // Soar 9.6's words.
                let m = format!(
                    "reached max-elaborations; proceeding to {} phase.",
                    if apply { "output" } else { "decide" }
                );
                self.warn(m);
                return;
            }
            let Some(active) = self.highest_active(0, apply) else {
                // Only retractions whose goal is gone: an elaboration cycle of their own
                // (Soar's nil-goal retractions, "active level 0").
                if subphases {
                    self.trace_apply_cycle(true, false, 0);
                }
                if self.tracer.wants(3) {
                    // Soar prints the missing goal as `#`.
                    let goal = "#".to_owned();
                    self.tracer
                        .emit(&Event::InnerElaboration { level: 0, goal });
                }
                self.retract_where(|level| level == 0);
                if subphases {
                    self.trace_apply_cycle(false, false, 0);
                }
                self.working_memory_phase();
                self.stats.elaboration_cycles += 1;
                self.e_cycles_this_phase += 1;
                previous = None;
                continue;
            };
            let level = self.goals[active].level;
            if let Some(prev) = previous {
                let prev_level = self.goals.get(prev).map(|g| g.level).unwrap_or(level);
                if level != prev_level {
                    let check_at = if level > prev_level {
                        prev_level
                    } else {
                        level
                    };
                    if !self.check_consistency(check_at) {
                        return;
                    }
                } else if apply
                    && !firing_pe
                    && !self.i_activity(level)
                    && !self.check_consistency(level)
                {
                    return;
                }
            }
            let Some(active) = self.highest_active(0, apply) else {
                continue;
            };
            firing_pe = apply && !self.i_activity(self.goals[active].level);
            if subphases {
                self.trace_apply_cycle(true, firing_pe, self.goals[active].level);
            }
            self.preference_phase(active, firing_pe, apply);
            if subphases {
                self.trace_apply_cycle(false, firing_pe, self.goals[active].level);
            }
            self.working_memory_phase();
            self.stats.elaboration_cycles += 1;
            if firing_pe {
                self.stats.pe_cycles += 1;
            }
            self.e_cycles_this_phase += 1;
            previous = Some(active);
            if self.halt.is_some() {
                return;
            }
        }
    }

    #[cold]
    fn trace_inner_elaboration(&mut self, g: usize) {
        let level = self.goals[g].level;
        let goal = self.syms.display(self.goals[g].id).to_string();
        self.tracer.emit(&Event::InnerElaboration { level, goal });
    }

    #[cold]
    fn trace_apply_cycle(&mut self, firing: bool, pe: bool, level: u32) {
        self.tracer.emit(&Event::ApplyCycle { firing, pe, level });
    }

    #[cold]
    fn trace_phase(&mut self, p: Phase, end: bool) {
        let e = Event::Phase {
            phase: p.name(),
            decision: self.stats.decisions,
            end,
        };
        self.tracer.emit(&e);
    }

    /// Run one phase with no environment.
    pub fn step_phase(&mut self) {
        self.step_phase_in(&mut crate::env::Nothing);
    }

    /// Run one phase; the input and output phases call `env`.
    pub fn step_phase_in(&mut self, env: &mut dyn crate::env::Environment) {
        let start = Instant::now();
        self.phase_step(env);
        self.stats.kernel_time += start.elapsed();
    }

    /// One phase, untimed (`run_in` times whole runs: reading the clock per phase cost
    /// more than a short phase).
    fn phase_step(&mut self, env: &mut dyn crate::env::Environment) {
        let p = self.phase;
        let phases = self.tracer.wants(2);
        if phases {
            self.trace_phase(p, false);
        }
        match p {
            Phase::Input => {
                env.input(self);
                self.ownership();
                self.flush_wm();
                self.phase = Phase::Propose;
            }
            Phase::Propose => {
                self.elaborate(false);
                self.phase = Phase::Decide;
            }
            Phase::Decide => {
                self.stats.decisions += 1;
                self.tracer.hold_decisions();
                self.decide_context_slots();
                self.ownership();
                self.flush_wm();
                self.decide_non_context_slots();
                self.ownership();
                self.flush_wm();
                self.tracer.release_decisions();
                self.phase = Phase::Apply;
            }
            Phase::Apply => {
                self.elaborate(true);
                self.phase = Phase::Output;
            }
            Phase::Output => {
                env.output(self);
                self.ownership();
                self.flush_wm();
                self.cycles += 1;
                self.phase = Phase::Input;
            }
        }
        if phases {
            self.trace_phase(p, true);
        }
    }

    /// Run whole decision cycles until a stop, or `n` decisions (stopping after the
    /// `stop-phase`, as Soar's `run N` does).
    pub fn run(&mut self, n: Option<u64>) -> StopReason {
        self.run_in(&mut crate::env::Nothing, n)
    }

    /// Run decision cycles against an environment, until a stop, `n` decisions, or the
    /// environment says it is done (checked after each output phase).
    pub fn run_in(&mut self, env: &mut dyn crate::env::Environment, n: Option<u64>) -> StopReason {
        let start = Instant::now();
        let reason = self.run_loop(env, n);
        self.stats.kernel_time += start.elapsed();
        reason
    }

    fn run_loop(&mut self, env: &mut dyn crate::env::Environment, n: Option<u64>) -> StopReason {
        let mut decided = 0u64;
        let mut first = true;
        loop {
            if let Some(h) = self.halt {
                return match h {
                    Halt::Halted => StopReason::Halted,
                    Halt::Succeeded => StopReason::Succeeded,
                    Halt::Failed => StopReason::Failed,
                    Halt::Interrupted => {
                        self.halt = None;
                        StopReason::Interrupted
                    }
                };
            }
            if self.goal_depth_exceeded {
                return StopReason::GoalDepthExceeded;
            }
            if let Some(n) = n
                && decided >= n
                && self.phase == self.settings.stop_phase
                && !first
            {
                return StopReason::DecisionLimit;
            }
            first = false;
            if self.phase == Phase::Decide {
                decided += 1;
            }
            let was_output = self.phase == Phase::Output;
            self.phase_step(env);
            if was_output && env.done() {
                return StopReason::EnvironmentDone;
            }
        }
    }
}
