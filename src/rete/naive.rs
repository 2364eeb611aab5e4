//! A brute-force matcher: after every WME change it recomputes each rule's match set by
//! backtracking over the WMEs it has been given and reports the difference.
//!
//! It matches only WMEs announced with `add_wme` (and not yet removed), not everything in
//! working memory: the kernel adds a batch of WMEs to working memory and then announces
//! them one by one, and the changes reported for each announcement must not depend on the
//! WMEs still to come (the RETE cannot see them either).
//!
//! It is the specification the RETE is tested against (the differential property test),
//! and `--matcher naive` on the command line, for cross-checking an agent. It shares no
//! code with the RETE beyond the [`Rule`] it reads and the test semantics in
//! [`field_ok`]/[`rel_holds`].

use super::cond::{Cond, Operand, Pattern, Rel, Rule, Test};
use super::{Ctx, MatchChange, MatchId, Matcher, RuleId, Token};
use crate::wm::{Symbol, Symbols, Wme, WmeId, compare};
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

/// The brute-force matcher.
#[derive(Default)]
pub struct NaiveMatcher {
    rules: Vec<Option<Rule>>,
    known: BTreeSet<WmeId>,
    /// Per rule, its matches with their names.
    sets: Vec<BTreeMap<Box<[WmeId]>, MatchId>>,
    changes: Vec<MatchChange>,
    next_id: u64,
}

impl NaiveMatcher {
    /// An empty matcher.
    pub fn new() -> NaiveMatcher {
        NaiveMatcher::default()
    }

    fn refresh(&mut self, ctx: &Ctx) {
        for (r, rule) in self.rules.iter().enumerate() {
            let Some(rule) = rule else { continue };
            let now: BTreeSet<Box<[WmeId]>> =
                matches_among(rule, ctx, &self.known).into_iter().collect();
            let old = &mut self.sets[r];
            let gone: Vec<Box<[WmeId]>> =
                old.keys().filter(|t| !now.contains(*t)).cloned().collect();
            for t in gone {
                let id = old.remove(&t).expect("a live match");
                self.changes.push(MatchChange::Retract {
                    rule: RuleId(r as u32),
                    token: Token { wmes: t },
                    id,
                });
            }
            for t in now {
                if old.contains_key(&t) {
                    continue;
                }
                let id = MatchId(self.next_id);
                self.next_id += 1;
                old.insert(t.clone(), id);
                self.changes.push(MatchChange::Assert {
                    rule: RuleId(r as u32),
                    token: Token { wmes: t },
                    id,
                });
            }
        }
    }
}

impl Matcher for NaiveMatcher {
    fn add_rule(&mut self, rule: Rule, ctx: &Ctx) -> RuleId {
        let rid = RuleId(self.rules.len() as u32);
        let now: BTreeSet<_> = matches_among(&rule, ctx, &self.known).into_iter().collect();
        let mut named = BTreeMap::new();
        for t in now {
            let id = MatchId(self.next_id);
            self.next_id += 1;
            self.changes.push(MatchChange::Assert {
                rule: rid,
                token: Token { wmes: t.clone() },
                id,
            });
            named.insert(t, id);
        }
        self.rules.push(Some(rule));
        self.sets.push(named);
        rid
    }

    fn remove_rule(&mut self, id: RuleId, _ctx: &Ctx) {
        if let Some(slot) = self.rules.get_mut(id.0 as usize) {
            *slot = None;
            for (t, mid) in std::mem::take(&mut self.sets[id.0 as usize]) {
                self.changes.push(MatchChange::Retract {
                    rule: id,
                    token: Token { wmes: t },
                    id: mid,
                });
            }
        }
    }

    fn add_wme(&mut self, w: WmeId, ctx: &Ctx) {
        self.known.insert(w);
        self.refresh(ctx);
    }

    fn remove_wme(&mut self, w: WmeId, ctx: &Ctx) {
        // The WME is still in working memory: match as if it were gone.
        self.known.remove(&w);
        self.refresh(ctx);
    }

    fn take_changes(&mut self, out: &mut Vec<MatchChange>) {
        out.append(&mut self.changes);
    }

    fn has_changes(&self) -> bool {
        !self.changes.is_empty()
    }

    fn match_set(&self, rule: RuleId) -> Vec<Token> {
        self.sets
            .get(rule.0 as usize)
            .map(|s| s.keys().map(|w| Token { wmes: w.clone() }).collect())
            .unwrap_or_default()
    }
}

/// Every match of `rule` in working memory: the WMEs for its top-level positive patterns,
/// in rule order.
pub fn all_matches(rule: &Rule, ctx: &Ctx) -> Vec<Box<[WmeId]>> {
    let wmes: Vec<(WmeId, Wme)> = ctx
        .wm
        .iter()
        .filter(|(id, _)| Some(*id) != ctx.hide)
        .map(|(i, w)| (i, *w))
        .collect();
    matches_in(rule, &wmes, ctx.syms)
}

/// Every match of `rule` among the live WMEs in `known` (except `ctx.hide`).
fn matches_among(rule: &Rule, ctx: &Ctx, known: &BTreeSet<WmeId>) -> Vec<Box<[WmeId]>> {
    let wmes: Vec<(WmeId, Wme)> = known
        .iter()
        .filter(|id| Some(**id) != ctx.hide)
        .filter_map(|&id| ctx.wm.get(id).map(|w| (id, *w)))
        .collect();
    matches_in(rule, &wmes, ctx.syms)
}

fn matches_in(rule: &Rule, wmes: &[(WmeId, Wme)], syms: &Symbols) -> Vec<Box<[WmeId]>> {
    let mut out = Vec::new();
    let mut b = vec![None; rule.nvars as usize];
    let pos: Vec<&Pattern> = rule.positives().collect();
    let mut chosen = vec![None; pos.len()];
    search(rule, &pos, wmes, syms, &mut b, &mut chosen, &mut out);
    out
}

/// How many of a pattern's equality-tested fields are already bound: the search takes
/// the most constrained pattern next, so that it joins through bound identifiers instead
/// of enumerating cross products. The order changes nothing but speed.
fn bound_count(p: &Pattern, b: &[Option<Symbol>]) -> usize {
    let mut n = 0;
    for (i, f) in p.fields().iter().enumerate() {
        for t in f.iter() {
            match t {
                Test::Eq(Operand::Var(v)) if b[*v as usize].is_some() => {
                    n += if i == 0 { 4 } else { 2 }
                }
                Test::Eq(Operand::Const(_)) => n += 1,
                _ => {}
            }
        }
    }
    n
}

fn search(
    rule: &Rule,
    pos: &[&Pattern],
    wmes: &[(WmeId, Wme)],
    syms: &Symbols,
    b: &mut Vec<Option<Symbol>>,
    chosen: &mut Vec<Option<usize>>,
    out: &mut Vec<Box<[WmeId]>>,
) {
    let next = (0..pos.len())
        .filter(|i| chosen[*i].is_none())
        .max_by_key(|i| (bound_count(pos[*i], b), usize::MAX - i));
    let Some(i) = next else {
        let picked: Vec<usize> = chosen.iter().map(|k| k.expect("assigned")).collect();
        if all_hold(pos, &picked, wmes, syms, b)
            && rule.conds.iter().all(|c| negation_holds(c, wmes, syms, b))
        {
            out.push(picked.iter().map(|&k| wmes[k].0).collect());
        }
        return;
    };
    for (k, (_, w)) in wmes.iter().enumerate() {
        let saved = b.clone();
        if unify(pos[i], w, syms, b) {
            chosen[i] = Some(k);
            search(rule, pos, wmes, syms, b, chosen, out);
            chosen[i] = None;
        }
        *b = saved;
    }
}

/// Bind the equality tests of `p` against `w`; check the tests that need no unbound
/// variable. Relational tests with unbound operands are checked again by [`all_hold`]
/// once every pattern has its WME.
fn unify(p: &Pattern, w: &Wme, syms: &Symbols, b: &mut [Option<Symbol>]) -> bool {
    if p.acceptable != w.acceptable() {
        return false;
    }
    for (tests, val) in p.fields().into_iter().zip([w.id, w.attr, w.value]) {
        for t in tests {
            if let Test::Eq(Operand::Var(v)) = t {
                match b[*v as usize] {
                    Some(x) if x != val => return false,
                    Some(_) => {}
                    None => b[*v as usize] = Some(val),
                }
            }
        }
        for t in tests {
            if !field_ok(t, val, syms, b, true) {
                return false;
            }
        }
    }
    true
}

/// Whether test `t` holds for field value `val` under bindings `b`. With `lenient`, a test
/// against an unbound variable counts as holding (to be checked again when bound).
pub fn field_ok(
    t: &Test,
    val: Symbol,
    syms: &Symbols,
    b: &[Option<Symbol>],
    lenient: bool,
) -> bool {
    let operand = |o: &Operand| match o {
        Operand::Const(c) => Some(*c),
        Operand::Var(v) => b[*v as usize],
    };
    match t {
        Test::Eq(o) => match operand(o) {
            Some(x) => x == val,
            None => lenient,
        },
        Test::Rel(r, o) => match operand(o) {
            Some(x) => rel_holds(*r, val, x, syms),
            None => lenient,
        },
        Test::OneOf(cs) => cs.contains(&val),
        Test::Goal => syms.is_goal(val),
        Test::Impasse => syms.is_impasse(val),
    }
}

/// Soar's relational test `val REL x`.
pub fn rel_holds(r: Rel, val: Symbol, x: Symbol, syms: &Symbols) -> bool {
    match r {
        Rel::Ne => val != x,
        Rel::SameType => val.kind() == x.kind(),
        _ => match compare(syms, val, x) {
            None => false,
            Some(o) => match r {
                Rel::Lt => o == Ordering::Less,
                Rel::Le => o != Ordering::Greater,
                Rel::Gt => o == Ordering::Greater,
                Rel::Ge => o != Ordering::Less,
                Rel::Ne | Rel::SameType => unreachable!(),
            },
        },
    }
}

/// Whether every pattern of `pos` holds, with all its tests, for the WME chosen for it,
/// now that the bindings are complete (a relational test may name a variable bound by a
/// later pattern, and the field it tests need not have an equality test; such a test on
/// a variable nothing binds fails).
fn all_hold(
    pos: &[&Pattern],
    chosen: &[usize],
    wmes: &[(WmeId, Wme)],
    syms: &Symbols,
    b: &[Option<Symbol>],
) -> bool {
    pos.iter().zip(chosen).all(|(p, &k)| {
        let w = &wmes[k].1;
        p.fields()
            .into_iter()
            .zip([w.id, w.attr, w.value])
            .all(|(tests, val)| tests.iter().all(|t| field_ok(t, val, syms, b, false)))
    })
}

/// Whether the negation `c` holds (positive conditions hold trivially here).
fn negation_holds(c: &Cond, wmes: &[(WmeId, Wme)], syms: &Symbols, b: &[Option<Symbol>]) -> bool {
    match c {
        Cond::Pos(_) => true,
        Cond::Neg(p) => !exists(vec![p], &[], wmes, syms, b),
        Cond::Ncc(cs) => {
            let pos: Vec<&Pattern> = cs
                .iter()
                .filter_map(|c| if let Cond::Pos(p) = c { Some(p) } else { None })
                .collect();
            !exists(pos, cs, wmes, syms, b)
        }
    }
}

/// Whether the positive patterns `pos` (with the negations among `conds`) have a match
/// extending bindings `b`; variables unbound in `b` are local.
fn exists(
    pos: Vec<&Pattern>,
    conds: &[Cond],
    wmes: &[(WmeId, Wme)],
    syms: &Symbols,
    b: &[Option<Symbol>],
) -> bool {
    fn go(
        pos: &[&Pattern],
        conds: &[Cond],
        wmes: &[(WmeId, Wme)],
        syms: &Symbols,
        b: &mut Vec<Option<Symbol>>,
        chosen: &mut Vec<usize>,
    ) -> bool {
        let i = chosen.len();
        if i == pos.len() {
            return all_hold(pos, chosen, wmes, syms, b)
                && conds.iter().all(|c| negation_holds(c, wmes, syms, b));
        }
        for (k, (_, w)) in wmes.iter().enumerate() {
            let saved = b.clone();
            chosen.push(k);
            if unify(pos[i], w, syms, b) && go(pos, conds, wmes, syms, b, chosen) {
                return true;
            }
            chosen.pop();
            *b = saved;
        }
        false
    }
    let mut b = b.to_vec();
    go(&pos, conds, wmes, syms, &mut b, &mut Vec::new())
}

/// The variable bindings of a match: for each variable bound by a top-level positive
/// pattern, its value. Used by tests and by the kernel through [`super::bindings`].
pub fn bindings_of(rule: &Rule, wmes: &[WmeId], ctx: &Ctx) -> Vec<Option<Symbol>> {
    let mut b: Vec<Option<Symbol>> = vec![None; rule.nvars as usize];
    for (p, w) in rule.positives().zip(wmes) {
        let w = ctx.wm.wme(*w);
        for (tests, val) in p.fields().into_iter().zip([w.id, w.attr, w.value]) {
            for t in tests {
                if let Test::Eq(Operand::Var(v)) = t {
                    b[*v as usize] = Some(val);
                }
            }
        }
    }
    b
}
