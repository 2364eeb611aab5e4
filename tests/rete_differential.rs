//! The RETE against the brute-force matcher: random rules (shared variables in every
//! field, constants, predicates, disjunctions, negations, nested conjunctive negations,
//! acceptable patterns, goal and impasse tests) and random runs of WME additions and
//! removals with rules added and excised in between. After every step both matchers must
//! report the same changes, in the same order, and hold the same match sets; the changes
//! must account exactly for the match sets.
//!
//! `PROPTEST_CASES` sets the number of cases (default 10,000).

use cognicell::rete::naive::NaiveMatcher;
use cognicell::rete::{
    Cond, Ctx, MatchChange, MatchId, Matcher, Operand, Pattern, Rel, Rete, Rule, RuleId, Test,
    Token,
};
use cognicell::wm::{Symbol, Symbols, WmeId, WorkingMemory};
use proptest::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// Number of variables a random rule draws from.
const NVARS: u16 = 5;

/// The symbol universe: identifiers (two states, one impasse, three others), strings,
/// and numbers (2 and 2.0 differ for equality, not for order).
struct Universe {
    syms: Symbols,
    ids: Vec<Symbol>,
    attrs: Vec<Symbol>,
    values: Vec<Symbol>,
}

fn universe() -> Universe {
    let mut syms = Symbols::new();
    let ids: Vec<Symbol> = ['s', 's', 'i', 'o', 'o', 'x']
        .iter()
        .map(|&c| syms.new_id(c))
        .collect();
    syms.mark(ids[0], true, false);
    syms.mark(ids[1], true, false);
    syms.mark(ids[2], false, true);
    let a = syms.str("a");
    let b = syms.str("b");
    let c = syms.str("c");
    let attrs = vec![a, b, c];
    let mut values = vec![ids[0], ids[3], ids[4], ids[2], a, b];
    values.extend([Symbol::int(1), Symbol::int(2), Symbol::float(2.0)]);
    Universe {
        syms,
        ids,
        attrs,
        values,
    }
}

/// The constants a test on field `field` draws from (0 id, 1 attr, 2 value): what WMEs
/// carry in that field, so that random rules match often.
fn constant(u: &Universe, field: usize, k: usize) -> Symbol {
    match field {
        0 => u.ids[k % u.ids.len()],
        1 => {
            if k % 8 == 7 {
                u.ids[3]
            } else {
                u.attrs[k % 3]
            }
        }
        _ => u.values[k % u.values.len()],
    }
}

/// A test as drawn: resolved against the universe later.
#[derive(Clone, Debug)]
enum T {
    Var(u16),
    Const(usize),
    Rel(u8, bool, u16, usize),
    OneOf(Vec<usize>),
    Goal,
    Impasse,
}

#[derive(Clone, Debug)]
struct P {
    id: Vec<T>,
    attr: Vec<T>,
    value: Vec<T>,
    acceptable: bool,
}

#[derive(Clone, Debug)]
enum C {
    Pos(P),
    Neg(P),
    Ncc(Vec<C>),
}

fn test_strategy(kinds: u8) -> impl Strategy<Value = T> {
    // kinds: 0 id field, 1 attr field, 2 value field. Identifier fields mostly use
    // variables 0-2 and attribute fields 3-4 (values hold both kinds), so that random
    // rules are often satisfiable; any variable may still appear anywhere.
    let var = match kinds {
        0 => prop_oneof![6 => 0..3u16, 1 => 0..NVARS]
            .prop_map(T::Var)
            .boxed(),
        1 => prop_oneof![6 => 3..NVARS, 1 => 0..NVARS]
            .prop_map(T::Var)
            .boxed(),
        _ => (0..NVARS).prop_map(T::Var).boxed(),
    };
    let konst = (0usize..12).prop_map(T::Const);
    let rel =
        (0u8..6, any::<bool>(), 0..NVARS, 0usize..12).prop_map(|(r, v, x, k)| T::Rel(r, v, x, k));
    let oneof = prop::collection::vec(0usize..12, 1..4).prop_map(T::OneOf);
    match kinds {
        0 => {
            prop_oneof![12 => var, 1 => konst, 3 => Just(T::Goal), 1 => Just(T::Impasse), 1 => rel]
                .boxed()
        }
        1 => prop_oneof![2 => var, 10 => konst, 1 => oneof, 1 => rel].boxed(),
        _ => prop_oneof![8 => var, 3 => konst, 2 => rel, 1 => oneof].boxed(),
    }
}

fn field_strategy(kind: u8) -> impl Strategy<Value = Vec<T>> {
    prop_oneof![
        16 => prop::collection::vec(test_strategy(kind), 1..2),
        3 => prop::collection::vec(test_strategy(kind), 2..4),
        1 => Just(vec![]),
    ]
}

fn pattern_strategy() -> impl Strategy<Value = P> {
    (
        field_strategy(0),
        field_strategy(1),
        field_strategy(2),
        prop::bool::weighted(0.1),
    )
        .prop_map(|(id, attr, value, acceptable)| P {
            id,
            attr,
            value,
            acceptable,
        })
}

fn cond_strategy() -> impl Strategy<Value = C> {
    let leaf = prop_oneof![5 => pattern_strategy().prop_map(C::Pos), 1 => pattern_strategy().prop_map(C::Neg)];
    leaf.prop_recursive(3, 10, 3, |inner| {
        prop_oneof![
            4 => pattern_strategy().prop_map(C::Pos),
            1 => pattern_strategy().prop_map(C::Neg),
            1 => prop::collection::vec(inner, 1..4).prop_map(C::Ncc),
        ]
    })
}

fn rule_strategy() -> impl Strategy<Value = Vec<C>> {
    (
        pattern_strategy(),
        prop::collection::vec(cond_strategy(), 0..7),
    )
        .prop_map(|(first, mut rest)| {
            rest.insert(0, C::Pos(first));
            rest
        })
}

/// One step of a run.
#[derive(Clone, Debug)]
enum Op {
    /// Add a WME: id, attr, value indices and the acceptable flag.
    Add(usize, usize, usize, bool),
    /// Remove the k-th live WME (modulo the number live).
    Remove(usize),
    /// Add a rule.
    AddRule(Vec<C>),
    /// Excise the k-th live rule.
    Excise(usize),
}

fn add_strategy() -> impl Strategy<Value = Op> {
    (0usize..6, 0usize..25, 0usize..9, prop::bool::weighted(0.1))
        .prop_map(|(i, a, v, acc)| Op::Add(i, a, v, acc))
}

fn op_strategy() -> impl Strategy<Value = Op> {
    prop_oneof![
        14 => add_strategy(),
        4 => (0usize..64).prop_map(Op::Remove),
        1 => rule_strategy().prop_map(Op::AddRule),
        1 => (0usize..8).prop_map(Op::Excise),
    ]
}

fn rel_of(r: u8) -> Rel {
    [Rel::Ne, Rel::Lt, Rel::Le, Rel::Gt, Rel::Ge, Rel::SameType][r as usize % 6]
}

/// Resolve drawn conditions to a [`Rule`], replacing relational tests on variables that
/// are not bound in their scope by tests on constants (as the compiler would reject them).
fn make_rule(u: &Universe, name: &str, cs: &[C]) -> Rule {
    fn test(u: &Universe, f: usize, t: &T) -> Test {
        match t {
            T::Var(v) => Test::Eq(Operand::Var(*v)),
            T::Const(k) => Test::Eq(Operand::Const(constant(u, f, *k))),
            T::Rel(r, true, v, _) => Test::Rel(rel_of(*r), Operand::Var(*v)),
            T::Rel(r, false, _, k) => Test::Rel(rel_of(*r), Operand::Const(constant(u, f, *k))),
            T::OneOf(ks) => Test::OneOf(ks.iter().map(|k| constant(u, f, *k)).collect()),
            T::Goal => Test::Goal,
            T::Impasse => Test::Impasse,
        }
    }
    fn pattern(u: &Universe, p: &P) -> Pattern {
        let f = |k: usize, ts: &Vec<T>| ts.iter().map(|t| test(u, k, t)).collect();
        Pattern {
            id: f(0, &p.id),
            attr: f(1, &p.attr),
            value: f(2, &p.value),
            acceptable: p.acceptable,
        }
    }
    fn conds(u: &Universe, cs: &[C]) -> Vec<Cond> {
        cs.iter()
            .map(|c| match c {
                C::Pos(p) => Cond::Pos(pattern(u, p)),
                C::Neg(p) => Cond::Neg(pattern(u, p)),
                C::Ncc(cs) => Cond::Ncc(conds(u, cs)),
            })
            .collect()
    }
    let mut rule = Rule {
        name: name.to_string(),
        conds: conds(u, cs),
        nvars: NVARS,
        var_names: (0..NVARS).map(|v| format!("<v{v}>")).collect(),
    };
    let top = rule.bound_vars();
    fix_scopes(&mut rule.conds, &top, u);
    rule
}

fn eq_bound(conds: &[Cond], scope: &mut [bool], include_neg: bool) {
    for c in conds {
        let p = match c {
            Cond::Pos(p) => p,
            Cond::Neg(p) if include_neg => p,
            _ => continue,
        };
        for f in p.fields() {
            for t in f {
                if let Test::Eq(Operand::Var(v)) = t {
                    scope[*v as usize] = true;
                }
            }
        }
    }
}

fn fix_pattern(p: &mut Pattern, scope: &[bool], u: &Universe) {
    for f in [&mut p.id, &mut p.attr, &mut p.value] {
        for t in f.iter_mut() {
            if let Test::Rel(r, Operand::Var(v)) = t
                && !scope[*v as usize]
            {
                *t = Test::Rel(*r, Operand::Const(u.values[*v as usize % u.values.len()]));
            }
        }
    }
}

fn fix_scopes(conds: &mut [Cond], scope: &[bool], u: &Universe) {
    for c in conds.iter_mut() {
        match c {
            Cond::Pos(p) => fix_pattern(p, scope, u),
            Cond::Neg(p) => {
                let mut inner = scope.to_vec();
                eq_bound(
                    std::slice::from_ref(&Cond::Neg(p.clone())),
                    &mut inner,
                    true,
                );
                fix_pattern(p, &inner, u);
            }
            Cond::Ncc(cs) => {
                let mut inner = scope.to_vec();
                eq_bound(cs, &mut inner, false);
                fix_scopes(cs, &inner, u);
            }
        }
    }
}

/// Both matchers, the working memory they watch, and the match sets the changes imply.
struct Harness {
    u: Universe,
    wm: WorkingMemory,
    live: Vec<WmeId>,
    rete: Rete,
    naive: NaiveMatcher,
    rules: Vec<RuleId>,
    /// The RETE's match sets as its changes imply them, with the name of each match.
    implied: BTreeMap<RuleId, BTreeMap<Token, MatchId>>,
    /// Every match name the RETE has given.
    named: BTreeSet<MatchId>,
    names: usize,
    /// The most changes one call reported.
    largest_call: usize,
}

impl Harness {
    fn new() -> Harness {
        Harness {
            u: universe(),
            wm: WorkingMemory::new(),
            live: Vec::new(),
            rete: Rete::new(),
            naive: NaiveMatcher::new(),
            rules: Vec::new(),
            implied: BTreeMap::new(),
            named: BTreeSet::new(),
            names: 0,
            largest_call: 0,
        }
    }

    fn step(&mut self, op: &Op) -> Result<(), TestCaseError> {
        match op {
            Op::Add(i, a, v, acc) => {
                let (id, attr, value) = (self.u.ids[*i], self.attr(*a), self.u.values[*v]);
                let w = self.wm.add(id, attr, value, *acc);
                self.live.push(w);
                let ctx = Ctx::new(&self.wm, &self.u.syms);
                self.rete.add_wme(w, &ctx);
                self.naive.add_wme(w, &ctx);
            }
            Op::Remove(k) => {
                if self.live.is_empty() {
                    return Ok(());
                }
                let w = self.live.remove(k % self.live.len());
                let ctx = Ctx::new(&self.wm, &self.u.syms);
                self.rete.remove_wme(w, &ctx);
                self.naive.remove_wme(w, &ctx);
                self.wm.remove(w);
            }
            Op::AddRule(cs) => {
                self.names += 1;
                let rule = make_rule(&self.u, &format!("r{}", self.names), cs);
                let ctx = Ctx::new(&self.wm, &self.u.syms);
                let a = self.rete.add_rule(rule.clone(), &ctx);
                let b = self.naive.add_rule(rule, &ctx);
                prop_assert_eq!(a, b);
                self.rules.push(a);
            }
            Op::Excise(k) => {
                if self.rules.is_empty() {
                    return Ok(());
                }
                let r = self.rules.remove(k % self.rules.len());
                let ctx = Ctx::new(&self.wm, &self.u.syms);
                self.rete.remove_rule(r, &ctx);
                self.naive.remove_rule(r, &ctx);
            }
        }
        self.compare()
    }

    /// Attribute by index: one of the three strings, rarely an identifier.
    fn attr(&self, a: usize) -> Symbol {
        if a == 24 {
            self.u.ids[3]
        } else {
            self.u.attrs[a % 3]
        }
    }

    fn compare(&mut self) -> Result<(), TestCaseError> {
        let ctx = Ctx::new(&self.wm, &self.u.syms);
        if let Err(e) = self.rete.check_invariants(&ctx) {
            return Err(TestCaseError::fail(format!("invariant broken: {e}")));
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        self.rete.take_changes(&mut a);
        self.naive.take_changes(&mut b);
        self.largest_call = self.largest_call.max(a.len());
        prop_assert_eq!(content(&a), content(&b), "changes differ");
        for c in &a {
            match c {
                MatchChange::Assert { rule, token, id } => {
                    prop_assert!(self.named.insert(*id), "a match name given twice: {:?}", c);
                    let old = self
                        .implied
                        .entry(*rule)
                        .or_default()
                        .insert(token.clone(), *id);
                    prop_assert!(old.is_none(), "asserted twice: {:?}", c);
                }
                MatchChange::Retract { rule, token, id } => {
                    let was = self.implied.entry(*rule).or_default().remove(token);
                    prop_assert_eq!(was, Some(*id), "retracted under another name: {:?}", c);
                }
            }
        }
        for &r in &self.rules {
            let mut x = self.rete.match_set(r);
            let mut y = self.naive.match_set(r);
            x.sort();
            y.sort();
            prop_assert_eq!(&x, &y, "match sets differ for {:?}", r);
            let implied: Vec<Token> = self
                .implied
                .get(&r)
                .map(|s| s.keys().cloned().collect())
                .unwrap_or_default();
            prop_assert_eq!(
                &x,
                &implied,
                "changes do not account for the match set of {:?}",
                r
            );
        }
        Ok(())
    }
}

/// When the RETE hashes a memory (beta memories and alpha indexes alike): from the first
/// entry, after a few (so that cases cross over while entries are live), or at the default.
fn hash_threshold() -> impl Strategy<Value = u32> {
    prop_oneof![Just(0u32), Just(1), Just(2), Just(8)]
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), max_shrink_iters: 20_000, ..ProptestConfig::default() })]

    /// Random rules and runs: the RETE reports what the brute-force matcher reports.
    #[test]
    fn rete_equals_naive(
        initial in prop::collection::vec(add_strategy(), 0..14),
        rules in prop::collection::vec(rule_strategy(), 1..4),
        ops in prop::collection::vec(op_strategy(), 1..40),
        hash_at in hash_threshold(),
        hints in 0u8..64,
    ) {
        let mut h = Harness::new();
        h.rete.set_hash_threshold(hash_at);
        // Join-order hints (bits 0-2: attributes a, b, c are control flags; bits 3-5:
        // single-valued): they change the order of the joins, never the matches.
        for (k, &a) in h.u.attrs.clone().iter().enumerate() {
            h.rete.set_flag_attribute(a, hints & (1 << k) != 0);
            h.rete.set_single_valued(a, hints & (8 << k) != 0);
        }
        for op in &initial {
            h.step(op)?;
        }
        for cs in &rules {
            h.step(&Op::AddRule(cs.clone()))?;
        }
        for op in &ops {
            h.step(op)?;
        }
        // Drain: remove every WME, then excise every rule.
        while !h.live.is_empty() {
            h.step(&Op::Remove(0))?;
        }
        for r in std::mem::take(&mut h.rules) {
            let ctx = Ctx::new(&h.wm, &h.u.syms);
            h.rete.remove_rule(r, &ctx);
            h.naive.remove_rule(r, &ctx);
            h.compare()?;
        }
        prop_assert_eq!(h.rete.stats().tokens, 0, "tokens left after draining");
        prop_assert_eq!(h.rete.stats().alpha_memories, 0, "alpha memories left after excising all");
    }
}

/// A call that completes or takes back many matches at once (a rule added over a full
/// working memory, a WME that 27 matches share) reports them in the brute-force matcher's
/// order: past 24 changes the RETE sorts them on keys, by the token positions that
/// differ, three at a time; four cross-product patterns make 81 tokens whose first three
/// positions tie in threes, so the second round of keys decides.
#[test]
fn calls_with_many_changes_keep_the_canonical_order() {
    let any = |attr: usize| {
        C::Pos(P {
            id: vec![],
            attr: vec![T::Const(attr)],
            value: vec![],
            acceptable: false,
        })
    };
    let mut h = Harness::new();
    // Three WMEs per attribute a, b, c, added in an order unlike their timetags' sort.
    for (i, v) in [(4, 2), (0, 7), (2, 5)] {
        for a in [2, 0, 1] {
            h.step(&Op::Add(i, a, v, false)).expect("same changes");
        }
    }
    h.step(&Op::AddRule(vec![any(0), any(1), any(2), any(0)]))
        .expect("same changes");
    assert_eq!(h.largest_call, 81, "the rule's matches came in one call");
    h.step(&Op::AddRule(vec![any(1), any(0), any(1)]))
        .expect("same changes");
    // A ^b WME: a third of the first rule's matches and 15 of the second's go.
    let b = h
        .live
        .iter()
        .position(|w| h.wm.wme(*w).attr == h.u.attrs[1])
        .expect("a ^b WME");
    h.step(&Op::Remove(b)).expect("same changes");
    // And a WME joining many at once, then the drain.
    h.step(&Op::Add(5, 1, 1, false)).expect("same changes");
    while !h.live.is_empty() {
        h.step(&Op::Remove(h.live.len() - 1)).expect("same changes");
    }
    while !h.rules.is_empty() {
        h.step(&Op::Excise(0)).expect("same changes");
    }
    assert_eq!(h.rete.stats().tokens, 0, "tokens left after draining");
}

/// One phase of working-memory changes as the kernel makes it: additions, then removals
/// of WMEs that were live before the phase (by index among them, modulo their number).
#[derive(Clone, Debug)]
struct Phase {
    adds: Vec<Op>,
    removes: Vec<usize>,
}

fn phase_strategy() -> impl Strategy<Value = Phase> {
    (
        prop::collection::vec(add_strategy(), 0..5),
        prop::collection::vec(0usize..64, 0..4),
    )
        .prop_map(|(adds, removes)| Phase { adds, removes })
}

/// The same rules and phases run twice, once telling the RETE what each phase will
/// remove ([`Matcher::will_remove`]) and once not.
struct AnnounceRun {
    u: Universe,
    wm: WorkingMemory,
    live: Vec<WmeId>,
    plain: Rete,
    told: Rete,
    rules: Vec<RuleId>,
}

impl AnnounceRun {
    fn add(&mut self, op: &Op) -> (Vec<MatchChange>, Vec<MatchChange>) {
        let Op::Add(i, a, v, acc) = op else {
            unreachable!("phases only add")
        };
        let attr = if *a == 24 {
            self.u.ids[3]
        } else {
            self.u.attrs[*a % 3]
        };
        let w = self.wm.add(self.u.ids[*i], attr, self.u.values[*v], *acc);
        self.live.push(w);
        let ctx = Ctx::new(&self.wm, &self.u.syms);
        self.plain.add_wme(w, &ctx);
        self.told.add_wme(w, &ctx);
        self.take()
    }

    fn take(&mut self) -> (Vec<MatchChange>, Vec<MatchChange>) {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        self.plain.take_changes(&mut a);
        self.told.take_changes(&mut b);
        (a, b)
    }

    /// Run one phase. The told run's changes must be the plain run's less some matches
    /// through a removed WME that the phase made and then took back: each left-out
    /// assertion is of such a match, and its retraction is left out with it.
    fn phase(&mut self, p: &Phase) -> Result<(), TestCaseError> {
        let mut gone: Vec<WmeId> = Vec::new();
        for &k in &p.removes {
            if self.live.is_empty() {
                break;
            }
            let w = self.live[k % self.live.len()];
            if !gone.contains(&w) {
                gone.push(w);
            }
        }
        for &w in &gone {
            self.told.will_remove(w);
        }
        let mut left_out: BTreeSet<(RuleId, Token)> = BTreeSet::new();
        for op in &p.adds {
            let (plain, told) = self.add(op);
            less_left_out(&plain, &told, &gone, &mut left_out)?;
        }
        for &w in &gone {
            self.live.retain(|x| *x != w);
            let ctx = Ctx::new(&self.wm, &self.u.syms);
            self.plain.remove_wme(w, &ctx);
            self.told.remove_wme(w, &ctx);
            self.wm.remove(w);
            let (plain, told) = self.take();
            less_left_out(&plain, &told, &gone, &mut left_out)?;
        }
        prop_assert!(
            left_out.is_empty(),
            "left out, never retracted: {:?}",
            left_out
        );
        let ctx = Ctx::new(&self.wm, &self.u.syms);
        if let Err(e) = self.told.check_invariants(&ctx) {
            return Err(TestCaseError::fail(format!("invariant broken: {e}")));
        }
        for &r in &self.rules {
            let (mut x, mut y) = (self.plain.match_set(r), self.told.match_set(r));
            x.sort();
            y.sort();
            prop_assert_eq!(&x, &y, "match sets differ for {:?}", r);
        }
        Ok(())
    }
}

/// Check that one call's `told` changes are its `plain` ones less left-out matches (see
/// [`AnnounceRun::phase`]), recording the assertions left out.
fn less_left_out(
    plain: &[MatchChange],
    told: &[MatchChange],
    gone: &[WmeId],
    left_out: &mut BTreeSet<(RuleId, Token)>,
) -> Result<(), TestCaseError> {
    let mut j = 0;
    for c in plain {
        if told.get(j).map(|t| t.content()) == Some(c.content()) {
            j += 1;
            continue;
        }
        match c {
            MatchChange::Assert { rule, token, .. }
                if token.wmes.iter().any(|w| gone.contains(w)) =>
            {
                left_out.insert((*rule, token.clone()));
            }
            MatchChange::Retract { rule, token, .. }
                if left_out.remove(&(*rule, token.clone())) => {}
            _ => {
                return Err(TestCaseError::fail(format!(
                    "the told run left out {c:?}\n plain: {plain:?}\n told: {told:?}"
                )));
            }
        }
    }
    prop_assert_eq!(
        j,
        told.len(),
        "the told run reported more: {:?} vs {:?}",
        told,
        plain
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 4, max_shrink_iters: 20_000, ..ProptestConfig::default() })]

    /// Announcing a phase's removals (Soar adds a phase's WMEs before it removes the
    /// phase's removals) changes nothing the kernel can see: the RETE only leaves out
    /// matches through the removed WMEs that the phase would make and take back, in the
    /// same order otherwise, conjunctive negations included.
    #[test]
    fn announced_removals_leave_out_only_matches_taken_back(
        initial in prop::collection::vec(add_strategy(), 0..14),
        rules in prop::collection::vec(rule_strategy(), 1..4),
        phases in prop::collection::vec(phase_strategy(), 1..12),
        hash_at in hash_threshold(),
    ) {
        let mut run = AnnounceRun {
            u: universe(),
            wm: WorkingMemory::new(),
            live: Vec::new(),
            plain: Rete::new(),
            told: Rete::new(),
            rules: Vec::new(),
        };
        run.plain.set_hash_threshold(hash_at);
        run.told.set_hash_threshold(hash_at);
        for op in &initial {
            let (a, b) = run.add(op);
            prop_assert_eq!(a, b);
        }
        for (n, cs) in rules.iter().enumerate() {
            let rule = make_rule(&run.u, &format!("r{n}"), cs);
            let ctx = Ctx::new(&run.wm, &run.u.syms);
            let a = run.plain.add_rule(rule.clone(), &ctx);
            let b = run.told.add_rule(rule, &ctx);
            prop_assert_eq!(a, b);
            run.rules.push(a);
            let (x, y) = run.take();
            prop_assert_eq!(x, y);
        }
        for p in &phases {
            run.phase(p)?;
        }
    }
}

/// What two matchers must agree on in a list of changes (each names its matches its own way).
fn content(cs: &[MatchChange]) -> Vec<(bool, RuleId, &Token)> {
    cs.iter().map(|c| c.content()).collect()
}
