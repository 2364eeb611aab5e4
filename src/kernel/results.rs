//! Results and justifications, as Soar 9.6 makes them when it does not learn
//! (`ebc_build.cpp`, `ebc_backtrace.cpp`, `instantiation.cpp`).
//!
//! An instantiation in a substate whose preferences reach a superstate's structure returns
//! results: those preferences and, through identifiers still local to the substate, every
//! preference on the structure they link in (the transitive closure of Soar's
//! `add_results_if_needed`). Backtracing through the instantiations that made the results
//! (and, through local WMEs, those that made what they tested) collects the *grounds*: the
//! superstate WMEs they depended on. The justification is an instantiation at the level of
//! the deepest goal among the grounds; it holds a copy (Soar's *clone*) of every result.
//! Its support is computed from the grounds as for any instantiation: o-support when they
//! test the operator of that goal (and the results do not elaborate that operator), unless
//! the instantiation that fired proposed an operator. An i-supported justification retracts
//! when one of its grounds leaves working memory; an o-supported one leaves its clones.
//!
//! To backtrace after the instantiations themselves are gone, each substate instantiation
//! keeps a [`Record`] of the WMEs it matched and, for the local ones, the record of the
//! instantiation whose preference supported it; records are reference-counted by the
//! preferences and records that point at them.

use super::agent::{Agent, Inst};
use super::prefs::{InstId, Pref, PrefId};
use super::production::PrefType;
use crate::rete::cond::{Cond as RCond, Operand, Pattern, Test};
use crate::rete::naive::field_ok;
use crate::wm::{Symbol, WmeId};

/// The production index of a justification's instantiation (it has no production).
pub(super) const JUSTIFICATION: usize = usize::MAX;

/// A WME an instantiation matched, as backtracing needs it after the WME is gone.
#[derive(Clone, Debug)]
pub(super) struct Cond {
    pub(super) timetag: u64,
    pub(super) wme: WmeId,
    pub(super) id: Symbol,
    pub(super) attr: Symbol,
    pub(super) value: Symbol,
    pub(super) acceptable: bool,
    /// For a WME local to the instantiation's goal: the record of the instantiation whose
    /// preference supported it (none for architectural WMEs).
    pub(super) trace: Option<u64>,
}

/// A negated condition of an instantiation with its variables replaced by their values,
/// as Soar copies it into a justification: a relational test against a variable is lost on
/// the way (so the justification of `-^x { <> <a> }` no longer matches while `^x` exists;
/// Soar 9.6 behaves so), a variable local to the negation matches anything.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct NegCond {
    pub(super) id: Symbol,
    pub(super) pattern: Pattern,
}

impl NegCond {
    /// Whether WME `(id attr value)` is one the negation forbids.
    pub(super) fn forbids(&self, w: &crate::wm::Wme, syms: &crate::wm::Symbols) -> bool {
        w.id == self.id
            && w.acceptable() == self.pattern.acceptable
            && [&self.pattern.attr, &self.pattern.value]
                .into_iter()
                .zip([w.attr, w.value])
                .all(|(tests, v)| tests.iter().all(|t| field_ok(t, v, syms, &[], false)))
    }
}

/// What an instantiation at a substate matched (Soar keeps the instantiation itself).
#[derive(Clone, Debug)]
pub(super) struct Record {
    pub(super) conds: Box<[Cond]>,
    /// Its negated conditions (for a justification, those on the grounds' structure).
    pub(super) negs: Box<[NegCond]>,
    /// Preferences (`Pref::origin`) and records (`Cond::trace`) pointing here.
    pub(super) refs: u32,
}

impl Record {
    /// Call `f` on each identifier it names (with repeats), without collecting them: a
    /// record is walked once when kept and once when let go. (Plain loops: the chain of
    /// iterator adaptors this was cost arithmetic 4 % of its instructions.)
    pub(super) fn for_each_id(&self, mut f: impl FnMut(Symbol)) {
        let mut id = |s: Symbol| {
            if s.is_id() {
                f(s)
            }
        };
        for c in self.conds.iter() {
            id(c.id);
            id(c.attr);
            id(c.value);
        }
        for n in self.negs.iter() {
            id(n.id);
            for tests in [&n.pattern.id, &n.pattern.attr, &n.pattern.value] {
                for t in tests {
                    match t {
                        Test::Eq(Operand::Const(c)) | Test::Rel(_, Operand::Const(c)) => id(*c),
                        Test::OneOf(cs) => cs.iter().for_each(|c| id(*c)),
                        _ => {}
                    }
                }
            }
        }
    }
}

impl Agent {
    /// The preference a WME stands on, as Soar's `wme->preference`: for a slot's WME the
    /// first acceptable (or require) preference for its value, the one at `level` if any.
    pub(super) fn supporting_pref(&self, w: WmeId, level: u32) -> Option<PrefId> {
        let wme = self.wm.get(w)?;
        let s = self.find_slot(wme.id, wme.attr)?;
        let slot = &self.slots[s];
        let mut first = None;
        for t in [PrefType::Require, PrefType::Acceptable] {
            for p in slot.of(t) {
                let q = self.pref(*p);
                if q.value != wme.value {
                    continue;
                }
                if q.level == level {
                    return Some(*p);
                }
                first.get_or_insert(*p);
            }
        }
        first
    }

    /// The negated conditions of a rule under bindings `b`, as a justification keeps them.
    pub(super) fn instantiated_negations(conds: &[RCond], b: &[Option<Symbol>]) -> Vec<NegCond> {
        let mut out = Vec::new();
        for c in conds {
            let RCond::Neg(p) = c else { continue };
            let Some(id) = p.id.iter().find_map(|t| match t {
                Test::Eq(Operand::Const(c)) => Some(*c),
                Test::Eq(Operand::Var(v)) => b.get(*v as usize).copied().flatten(),
                _ => None,
            }) else {
                continue;
            };
            let field = |tests: &[Test]| -> Vec<Test> {
                tests
                    .iter()
                    .filter_map(|t| match t {
                        Test::Eq(Operand::Var(v)) => b
                            .get(*v as usize)
                            .copied()
                            .flatten()
                            .map(|x| Test::Eq(Operand::Const(x))),
                        Test::Rel(_, Operand::Var(_)) => None,
                        other => Some(other.clone()),
                    })
                    .collect()
            };
            out.push(NegCond {
                id,
                pattern: Pattern {
                    id: Vec::new(),
                    attr: field(&p.attr),
                    value: field(&p.value),
                    acceptable: p.acceptable,
                },
            });
        }
        out
    }

    /// Record what an instantiation at a substate matched; returns whether it was kept.
    pub(super) fn make_record(
        &mut self,
        key: u64,
        token: &[WmeId],
        level: u32,
        negs: Vec<NegCond>,
    ) {
        let mut conds = Vec::with_capacity(token.len());
        for &w in token {
            let Some(wme) = self.wm.get(w) else { continue };
            let (id, attr, value, acceptable, timetag) =
                (wme.id, wme.attr, wme.value, wme.acceptable(), wme.timetag());
            // Soar keeps `wme->preference` for every condition: a WME above the goal now
            // may be local to the goal of a justification made later (bottom-up).
            let _ = level;
            let trace = self
                .supporting_pref(w, self.level_of(id))
                .and_then(|p| self.pref(p).origin.map(InstId::key))
                .filter(|o| self.records.contains_key(o));
            if let Some(t) = trace {
                self.records.get_mut(&t).expect("record").refs += 1;
            }
            conds.push(Cond {
                timetag,
                wme: w,
                id,
                attr,
                value,
                acceptable,
                trace,
            });
        }
        self.insert_record(
            key,
            Record {
                conds: conds.into_boxed_slice(),
                negs: negs.into_boxed_slice(),
                refs: 0,
            },
        );
    }

    /// Keep a record; the identifiers it names keep their table entries while it lives.
    fn insert_record(&mut self, key: u64, r: Record) {
        self.hold_ids(&r, true);
        if let Some(old) = self.records.insert(key, r) {
            self.hold_ids(&old, false);
        }
    }

    /// Forget a record, letting go of the identifiers it names.
    fn remove_record(&mut self, key: u64) -> Option<Record> {
        let r = self.records.remove(&key)?;
        self.hold_ids(&r, false);
        Some(r)
    }

    /// Drop one reference to a record, freeing it (and what only it held) at zero.
    pub(super) fn release_record(&mut self, key: u64) {
        // The records freed in turn; storage kept (a retraction at a substate comes here
        // once per preference).
        let mut stack = std::mem::take(&mut self.release_scratch);
        stack.clear();
        stack.push(key);
        while let Some(k) = stack.pop() {
            let Some(r) = self.records.get_mut(&k) else {
                continue;
            };
            r.refs = r.refs.saturating_sub(1);
            if r.refs == 0 {
                let r = self.remove_record(k).expect("record");
                stack.extend(r.conds.iter().filter_map(|c| c.trace));
            }
        }
        self.release_scratch = stack;
    }

    /// Free a record nothing points at (an instantiation that made no preference).
    pub(super) fn drop_record_if_unused(&mut self, key: u64) {
        if self.records.get(&key).is_some_and(|r| r.refs == 0) {
            let r = self.remove_record(key).expect("record");
            for t in r.conds.iter().filter_map(|c| c.trace) {
                self.release_record(t);
            }
        }
    }

    /// Soar's `get_results_for_instantiation`: the preferences of instantiation `key`
    /// (matched at `level`, made `made`) that are results, in the order Soar finds them.
    fn find_results(&self, level: u32, made: &[PrefId]) -> Vec<PrefId> {
        let mut results: Vec<PrefId> = Vec::new();
        let mut seen_ids = crate::rete::store::FxSet::default();
        let mut work: Vec<Work> = Vec::new();
        // Soar walks `preferences_generated`, newest first.
        for pid in made.iter().rev() {
            let l = self.level_of(self.pref(*pid).id);
            if l != 0 && l < level {
                work.push(Work::Pref(*pid));
                self.drain_results(level, made, &mut work, &mut results, &mut seen_ids);
            }
        }
        results
    }

    fn drain_results(
        &self,
        level: u32,
        made: &[PrefId],
        work: &mut Vec<Work>,
        results: &mut Vec<PrefId>,
        seen_ids: &mut crate::rete::store::FxSet<Symbol>,
    ) {
        // Depth first, in Soar's recursion order: a stack of pending steps.
        while let Some(step) = work.pop() {
            match step {
                Work::Pref(pid) => {
                    let p = self.pref(pid);
                    let equivalent = |q: &Pref| {
                        q.id == p.id
                            && q.attr == p.attr
                            && q.value == p.value
                            && q.ty == p.ty
                            && (!p.ty.is_binary() || q.referent == p.referent)
                    };
                    if results.iter().any(|r| equivalent(self.pref(*r))) {
                        continue;
                    }
                    let pid =
                        if p.level == level {
                            pid
                        } else {
                            // A clone at the instantiation's level, if there is one.
                            let Some(s) = self.find_slot(p.id, p.attr) else {
                                continue;
                            };
                            match self.slots[s].of(p.ty).iter().find(|q| {
                                self.pref(**q).level == level && equivalent(self.pref(**q))
                            }) {
                                Some(c) => *c,
                                None => continue,
                            }
                        };
                    results.push(pid);
                    let p = self.pref(pid);
                    if p.ty.is_binary()
                        && let Some(r) = p.referent
                    {
                        work.push(Work::Sym(r));
                    }
                    work.push(Work::Sym(p.value));
                }
                Work::Sym(sym) => {
                    if !sym.is_id() || self.level_of(sym) < level || !seen_ids.insert(sym) {
                        continue;
                    }
                    // Steps run in reverse push order: push the tail first.
                    let mut steps: Vec<Work> = Vec::new();
                    if let Some(slots) = self.slots_of.get(&sym) {
                        for &(_, s) in slots {
                            let slot = &self.slots[s];
                            for list in slot.lists.iter() {
                                for q in list {
                                    steps.push(Work::Pref(*q));
                                }
                            }
                            for (v, _) in &slot.wmes {
                                steps.push(Work::Sym(*v));
                            }
                        }
                    }
                    for q in made.iter().rev() {
                        if self.pref(*q).id == sym {
                            steps.push(Work::Pref(*q));
                        }
                    }
                    work.extend(steps.into_iter().rev());
                }
            }
        }
    }

    /// Backtrace from the results' instantiations to the grounds: WMEs whose identifier
    /// is at or above `goal_level` (Soar's `perform_dependency_analysis`, without learning).
    fn grounds(
        &self,
        origins: &[u64],
        goal_level: u32,
        scratch: &mut GroundScratch,
    ) -> (Vec<Cond>, Vec<u64>) {
        let mut grounds: Vec<Cond> = Vec::new();
        let GroundScratch {
            timetags: seen_tt,
            records: seen_rec,
            locals,
        } = scratch;
        seen_tt.clear();
        seen_rec.clear();
        locals.clear();
        let through = |k: u64,
                       locals: &mut Vec<Cond>,
                       grounds: &mut Vec<Cond>,
                       seen_tt: &mut crate::rete::store::FxSet<u64>,
                       seen_rec: &mut crate::rete::store::FxSet<u64>| {
            if !seen_rec.insert(k) {
                return;
            }
            let Some(r) = self.records.get(&k) else {
                return;
            };
            for c in r.conds.iter() {
                let l = self.level_of(c.id);
                if l != 0 && l <= goal_level {
                    if seen_tt.insert(c.timetag) {
                        grounds.push(c.clone());
                    }
                } else {
                    locals.push(c.clone());
                }
            }
        };
        for &k in origins {
            through(k, locals, &mut grounds, seen_tt, seen_rec);
        }
        while let Some(c) = locals.pop() {
            if let Some(t) = c.trace {
                through(t, locals, &mut grounds, seen_tt, seen_rec);
                continue;
            }
            // An `^item` of an impasse stands on the superstate's acceptable preference.
            if self.syms.is_goal(c.id)
                && Some(c.attr) == self.syms.find_str("item")
                && let Some(g) = self.goals.iter().position(|g| g.id == c.id)
                && g > 0
            {
                let slot = &self.slots[self.goals[g - 1].slot];
                if let Some((_, w)) = slot.acceptable_wmes.iter().find(|(v, _)| *v == c.value)
                    && let Some(wme) = self.wm.get(*w)
                    && seen_tt.insert(wme.timetag())
                {
                    grounds.push(Cond {
                        timetag: wme.timetag(),
                        wme: *w,
                        id: wme.id,
                        attr: wme.attr,
                        value: wme.value,
                        acceptable: true,
                        trace: None,
                    });
                }
            }
        }
        let mut visited: Vec<u64> = seen_rec.iter().copied().collect();
        visited.sort_unstable();
        (grounds, visited)
    }

    /// After instantiation `key` (matched at `level > 1`, made `made`) fired: find its
    /// results and build their justification. Returns the justification's key.
    pub(super) fn learn(&mut self, key: u64, level: u32, made: &[PrefId]) -> Option<u64> {
        let results = self.find_results(level, made);
        if results.is_empty() {
            return None;
        }
        let mut origins: Vec<u64> = Vec::new();
        for r in &results {
            if let Some(o) = self.pref(*r).origin.map(InstId::key)
                && !origins.contains(&o)
            {
                origins.push(o);
            }
        }
        let mut scratch = std::mem::take(&mut self.ground_scratch);
        let (grounds, visited) = self.grounds(&origins, level - 1, &mut scratch);
        self.ground_scratch = scratch;
        if grounds.is_empty() {
            return None;
        }
        // Negated conditions on the grounds' structure join the justification.
        let tc: crate::rete::store::FxSet<Symbol> =
            grounds.iter().flat_map(|c| [c.id, c.value]).collect();
        let mut negs: Vec<NegCond> = Vec::new();
        for k in &visited {
            if let Some(r) = self.records.get(k) {
                for n in r.negs.iter() {
                    if tc.contains(&n.id) && !negs.contains(n) {
                        negs.push(n.clone());
                    }
                }
            }
        }
        // The justification's goal: the deepest goal among the grounds.
        let mut jlevel = 0;
        let mut lowest_goal: Option<Symbol> = None;
        for c in &grounds {
            if self.syms.is_goal(c.id) {
                let l = self.level_of(c.id);
                if l > jlevel {
                    jlevel = l;
                    lowest_goal = Some(c.id);
                }
            }
        }
        if jlevel == 0 {
            jlevel = grounds
                .iter()
                .map(|c| self.level_of(c.id))
                .max()
                .unwrap_or(1)
                .max(1);
        }
        // Support, as `calculate_support_for_instantiation_preferences` gives it.
        let proposal = made.iter().any(|p| {
            let p = self.pref(*p);
            p.attr == self.known.operator && p.ty == PrefType::Acceptable && self.syms.is_goal(p.id)
        });
        let mut o = false;
        let mut op_elab = false;
        if !proposal && let Some(g) = lowest_goal {
            for c in grounds
                .iter()
                .filter(|c| c.id == g && c.attr == self.known.operator && !c.acceptable)
            {
                for r in &results {
                    if self.pref(*r).id == c.value {
                        op_elab = true;
                    } else {
                        o = true;
                    }
                }
            }
        }
        if o && op_elab {
            self.warn(format!(
                "operator elaborations mixed with operator applications: i-support for the results of {}",
                self.insts
                    .get(&key)
                    .map(|i| self.prod_name(i.prod))
                    .unwrap_or_default()
            ));
            o = false;
        }
        // Soar asserts an i-supported justification's clones only if it still matches.
        let matches = grounds
            .iter()
            .all(|c| self.wm.get(c.wme).is_some_and(|w| w.timetag() == c.timetag))
            && !negs.iter().any(|n| {
                self.wmes_of.get(&n.id).is_some_and(|ws| {
                    ws.iter()
                        .any(|w| self.wm.get(*w).is_some_and(|w| n.forbids(w, &self.syms)))
                })
            });
        if !matches && !o {
            // Soar builds it all the same (its instantiation does not match), so it takes
            // a justification's number.
            self.next_justification += 1;
            return None;
        }
        let jkey = self.next_justification << 1 | 1;
        self.next_justification += 1;
        // A justification that duplicates a live one (the same grounds, negations and
        // results: a substate derived the same result again) replaces it. Soar 9.6 excises
        // the old one ("Excising justification justify1 to replace with duplicate
        // justify5"), so its instantiation retracts, at its own level, in an elaboration
        // cycle of its own.
        let signature = justification_signature(&grounds, &negs, &results, self);
        let bucket = self
            .justifications_by_signature
            .remove(&signature)
            .unwrap_or_default();
        let mut live = Vec::with_capacity(bucket.len() + 1);
        for old in bucket {
            if self.insts.get(&old).is_none_or(|i| i.prod != JUSTIFICATION) {
                continue;
            }
            if self.same_justification(old, &grounds, &negs, &results) {
                if !self.retractions.iter().any(|r| r.0 == old) {
                    let level = self.retraction_level(old);
                    self.retractions.push((old, level));
                }
            } else {
                live.push(old);
            }
        }
        live.push(jkey);
        self.justifications_by_signature.insert(signature, live);
        self.signature_of_justification.insert(jkey, signature);
        // The justification's record: its grounds, keeping their traces alive.
        for t in grounds.iter().filter_map(|c| c.trace) {
            if let Some(r) = self.records.get_mut(&t) {
                r.refs += 1;
            }
        }
        let token: Box<[WmeId]> = grounds.iter().map(|c| c.wme).collect();
        for c in &grounds {
            self.justified_by.entry(c.timetag).or_default().push(jkey);
        }
        self.insert_record(
            jkey,
            Record {
                conds: grounds.into_boxed_slice(),
                negs: negs.clone().into_boxed_slice(),
                refs: 0,
            },
        );
        let mut clones = Vec::with_capacity(results.len());
        for r in results.iter().rev() {
            let p = self.pref(*r).clone();
            let c = self.alloc_pref(Pref {
                o_supported: o,
                inst: Some(InstId::new(jkey)),
                origin: Some(InstId::new(jkey)),
                level: jlevel,
                in_tm: false,
                slot: u32::MAX,
                ..p
            });
            self.records.get_mut(&jkey).expect("record").refs += 1;
            clones.push(c);
        }
        if matches {
            for n in &negs {
                let v = self.neg_watch.entry(n.id).or_default();
                if !v.contains(&jkey) {
                    v.push(jkey);
                }
            }
        }
        self.insts.insert(
            jkey,
            Inst {
                prod: JUSTIFICATION,
                token,
                level: jlevel,
                prefs: clones,
                o,
                gds_done: false,
                goal: self
                    .goals
                    .get(jlevel as usize - 1)
                    .map_or(self.known.nil, |g| g.id),
            },
        );
        if !matches {
            self.retractions.push((jkey, 0));
        }
        Some(jkey)
    }
}

/// The name Soar gives justification `key` in its traces: `justify1`, `justify3`, ... (Soar
/// counts by two; keys are `2n + 1` from n = 1, see `Agent::match_key`).
pub(super) fn justification_name(key: u64) -> String {
    format!("justify{}", key - 2)
}

/// A hash of what a justification is: its grounds as a set of `(id ^attr value)` (their
/// timetags do not count: the same structure made anew is the same condition), its
/// negated conditions' identifiers, and its results in order.
fn justification_signature(
    grounds: &[Cond],
    negs: &[NegCond],
    results: &[PrefId],
    a: &Agent,
) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut g: Vec<(u64, u64, u64, bool)> = grounds
        .iter()
        .map(|c| (c.id.bits(), c.attr.bits(), c.value.bits(), c.acceptable))
        .collect();
    g.sort_unstable();
    g.dedup();
    let mut h = crate::rete::store::FxHasher::default();
    g.hash(&mut h);
    let mut n: Vec<u64> = negs.iter().map(|n| n.id.bits()).collect();
    n.sort_unstable();
    n.hash(&mut h);
    for r in results {
        let p = a.pref(*r);
        (
            p.ty,
            p.id.bits(),
            p.attr.bits(),
            p.value.bits(),
            p.referent.map(|r| r.bits()),
        )
            .hash(&mut h);
    }
    h.finish()
}

impl Agent {
    /// Whether live justification `old` has these grounds (as a set of `(id ^attr
    /// value)`), negations (as a set) and results (in order, compared by what they say).
    fn same_justification(
        &self,
        old: u64,
        grounds: &[Cond],
        negs: &[NegCond],
        results: &[PrefId],
    ) -> bool {
        let (Some(rec), Some(inst)) = (self.records.get(&old), self.insts.get(&old)) else {
            return false;
        };
        let key = |c: &Cond| (c.id, c.attr, c.value, c.acceptable);
        let covers = |a: &[Cond], b: &[Cond]| a.iter().all(|x| b.iter().any(|y| key(x) == key(y)));
        if !covers(&rec.conds, grounds) || !covers(grounds, &rec.conds) {
            return false;
        }
        if rec.negs.len() != negs.len() || !negs.iter().all(|n| rec.negs.contains(n)) {
            return false;
        }
        // The clones were made from the results in reverse order.
        if inst.prefs.len() != results.len() {
            return false;
        }
        let what = |p: PrefId| {
            let p = self.pref(p);
            (p.ty, p.id, p.attr, p.value, p.referent)
        };
        inst.prefs
            .iter()
            .rev()
            .zip(results)
            .all(|(c, r)| what(*c) == what(*r))
    }

    /// Justification `key` is gone: it can no longer be replaced.
    pub(super) fn forget_justification(&mut self, key: u64) {
        let Some(sig) = self.signature_of_justification.remove(&key) else {
            return;
        };
        if let Some(bucket) = self.justifications_by_signature.get_mut(&sig) {
            bucket.retain(|k| *k != key);
            if bucket.is_empty() {
                self.justifications_by_signature.remove(&sig);
            }
        }
    }

    /// A WME is being added: a justification whose negated condition it violates retracts.
    pub(super) fn check_negations(&mut self, w: WmeId) {
        // No justification watches a negation (the usual case): no probe per WME.
        if self.neg_watch.is_empty() {
            return;
        }
        let Some(wme) = self.wm.get(w) else { return };
        let Some(keys) = self.neg_watch.get(&wme.id) else {
            return;
        };
        let mut hit = Vec::new();
        let mut keep = Vec::new();
        for &k in keys {
            if !self.insts.contains_key(&k) {
                continue;
            }
            let violated = self
                .records
                .get(&k)
                .is_some_and(|r| r.negs.iter().any(|n| n.forbids(wme, &self.syms)));
            if violated {
                hit.push(k);
            } else {
                keep.push(k);
            }
        }
        let id = wme.id;
        if keep.is_empty() {
            self.neg_watch.remove(&id);
        } else {
            self.neg_watch.insert(id, keep);
        }
        for k in hit {
            if !self.retractions.iter().any(|r| r.0 == k) {
                let level = self.retraction_level(k);
                self.retractions.push((k, level));
            }
        }
    }
}

/// The backtrace's working sets, kept between results (a substate agent returns results
/// every few decisions, and the sets would otherwise be grown afresh each time).
#[derive(Default)]
pub(super) struct GroundScratch {
    /// Timetags of the grounds found.
    timetags: crate::rete::store::FxSet<u64>,
    /// Records passed through.
    records: crate::rete::store::FxSet<u64>,
    /// Local conditions still to trace.
    locals: Vec<Cond>,
}

enum Work {
    Pref(PrefId),
    Sym(Symbol),
}
