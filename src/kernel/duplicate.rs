//! Soar's check for a duplicate production. A production whose conditions and actions are
//! those of one already loaded is not added: Soar 9.6 says "Ignoring B because it is a
//! duplicate of A" and goes on, so B never fires (and never adds a second numeric
//! preference to A's, which would change the sums that choose an operator).
//!
//! Soar finds a duplicate through its RETE: the new production's conditions, once its
//! reorderer has put them in order, end at the beta node of an old production's, and the
//! two right-hand sides are the same action for action. So the names of variables, the
//! order in which conditions are written, the documentation string and flags such as
//! `:o-support` do not matter; the order of the actions does (checked against Soar 9.6 on
//! each of these cases). Here the conditions are compared as a set, up to a one-to-one
//! renaming of variables (what Soar's condition order makes of them): the matcher's join
//! order is its own, so there is no shared node to look for.

use super::production::{Action, Production, RhsValue};
use crate::rete::Var;
use crate::rete::cond::{Cond, Operand, Pattern, Test};
use std::hash::{Hash, Hasher};

/// How many pairings of conditions or tests one comparison may try: productions with many
/// conditions of one shape could otherwise take factorial time. A comparison that runs out
/// says "not a duplicate" (the production is added, as before this check existed).
const BUDGET: u32 = 100_000;

/// A hash that duplicates share: the shapes of the conditions (as a multiset) and of the
/// actions (in order), with variables left out.
pub(super) fn signature(p: &Production) -> u64 {
    let mut conds: Vec<u64> = p.lhs.conds.iter().map(cond_shape).collect();
    conds.sort_unstable();
    let mut h = crate::rete::store::FxHasher::default();
    conds.hash(&mut h);
    for a in &p.actions {
        action_shape(a, &mut h);
    }
    h.finish()
}

/// Whether `a` is a duplicate of `b`, as Soar judges it (see the module's comment).
pub(super) fn same(a: &Production, b: &Production) -> bool {
    if a.lhs.conds.len() != b.lhs.conds.len()
        || a.actions.len() != b.actions.len()
        || a.nvars != b.nvars
        || a.lhs.nvars != b.lhs.nvars
    {
        return false;
    }
    let n = a.nvars.max(a.lhs.nvars as usize);
    let bs: Vec<&Cond> = b.lhs.conds.iter().collect();
    let mut search = Search {
        budget: BUDGET,
        actions: (&a.actions, &b.actions),
    };
    let mut used = vec![false; bs.len()];
    search.top(&a.lhs.conds, &bs, &mut used, Renaming::new(n))
}

/// A one-to-one map between the variables of two productions, built up as they are
/// compared.
#[derive(Clone)]
struct Renaming {
    ab: Vec<Option<Var>>,
    ba: Vec<Option<Var>>,
}

impl Renaming {
    fn new(n: usize) -> Renaming {
        Renaming {
            ab: vec![None; n],
            ba: vec![None; n],
        }
    }

    /// Pair `a` with `b`; false if either is already paired with another.
    fn bind(&mut self, a: Var, b: Var) -> bool {
        let (i, j) = (a as usize, b as usize);
        if i >= self.ab.len() || j >= self.ba.len() {
            return false;
        }
        match (self.ab[i], self.ba[j]) {
            (None, None) => {
                self.ab[i] = Some(b);
                self.ba[j] = Some(a);
                true
            }
            (Some(x), Some(y)) => x == b && y == a,
            _ => false,
        }
    }

    fn operand(mut self, a: &Operand, b: &Operand) -> Option<Renaming> {
        match (a, b) {
            (Operand::Var(x), Operand::Var(y)) => self.bind(*x, *y).then_some(self),
            (Operand::Const(x), Operand::Const(y)) => (x == y).then_some(self),
            _ => None,
        }
    }

    fn test(self, a: &Test, b: &Test) -> Option<Renaming> {
        match (a, b) {
            (Test::Eq(x), Test::Eq(y)) => self.operand(x, y),
            (Test::Rel(r, x), Test::Rel(s, y)) if r == s => self.operand(x, y),
            (Test::OneOf(xs), Test::OneOf(ys)) => {
                let same = xs.len() == ys.len() && xs.iter().all(|x| ys.contains(x));
                same.then_some(self)
            }
            (Test::Goal, Test::Goal) | (Test::Impasse, Test::Impasse) => Some(self),
            _ => None,
        }
    }

    fn value(&mut self, a: &RhsValue, b: &RhsValue) -> bool {
        match (a, b) {
            (RhsValue::Const(x), RhsValue::Const(y)) => x == y,
            (RhsValue::Var(x), RhsValue::Var(y)) => self.bind(*x, *y),
            (RhsValue::Call(f, xs), RhsValue::Call(g, ys)) => {
                f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| self.value(x, y))
            }
            _ => false,
        }
    }
}

/// The actions, in order, under the renaming the conditions gave (extended to the
/// variables only the actions use).
fn actions_match(a: &[Action], b: &[Action], mut r: Renaming) -> bool {
    a.iter().zip(b).all(|(x, y)| match (x, y) {
        (
            Action::Make {
                id,
                attr,
                value,
                pref,
                referent,
            },
            Action::Make {
                id: id2,
                attr: attr2,
                value: value2,
                pref: pref2,
                referent: referent2,
            },
        ) => {
            pref == pref2
                && r.value(id, id2)
                && r.value(attr, attr2)
                && r.value(value, value2)
                && match (referent, referent2) {
                    (None, None) => true,
                    (Some(x), Some(y)) => r.value(x, y),
                    _ => false,
                }
        }
        (Action::Call(f, xs), Action::Call(g, ys)) => {
            f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| r.value(x, y))
        }
        _ => false,
    })
}

/// A backtracking search for a pairing of the conditions (and, within each field, of
/// the tests) under which the two productions are the same.
struct Search<'a> {
    budget: u32,
    actions: (&'a [Action], &'a [Action]),
}

impl Search<'_> {
    /// One try at pairing two things; false once the budget is spent.
    fn spend(&mut self) -> bool {
        if self.budget == 0 {
            return false;
        }
        self.budget -= 1;
        true
    }

    /// Pair the top-level conditions `a` with those of `b` not `used`, depth first,
    /// stopping at the first pairing under which the actions are the same too.
    fn top(&mut self, a: &[Cond], b: &[&Cond], used: &mut [bool], r: Renaming) -> bool {
        let Some((first, rest)) = a.split_first() else {
            return actions_match(self.actions.0, self.actions.1, r);
        };
        for j in 0..b.len() {
            if used[j] || !self.spend() {
                continue;
            }
            for r1 in self.cond(first, b[j], r.clone()) {
                used[j] = true;
                let found = self.top(rest, b, used, r1);
                used[j] = false;
                if found {
                    return true;
                }
            }
        }
        false
    }

    /// Every renaming (extending `r`) under which list `a` pairs with list `b`: the
    /// inside of a conjunctive negation.
    fn all_conds(&mut self, a: &[Cond], b: &[&Cond], r: Renaming) -> Vec<Renaming> {
        let Some((first, rest)) = a.split_first() else {
            return vec![r];
        };
        let mut out = Vec::new();
        for j in 0..b.len() {
            if !self.spend() {
                return Vec::new();
            }
            let others: Vec<&Cond> = b
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != j)
                .map(|(_, c)| *c)
                .collect();
            for r1 in self.cond(first, b[j], r.clone()) {
                out.extend(self.all_conds(rest, &others, r1));
            }
        }
        out
    }

    /// Every renaming under which condition `a` is condition `b`.
    fn cond(&mut self, a: &Cond, b: &Cond, r: Renaming) -> Vec<Renaming> {
        match (a, b) {
            (Cond::Pos(x), Cond::Pos(y)) | (Cond::Neg(x), Cond::Neg(y)) => self.pattern(x, y, r),
            (Cond::Ncc(xs), Cond::Ncc(ys)) if xs.len() == ys.len() => {
                let ys: Vec<&Cond> = ys.iter().collect();
                self.all_conds(xs, &ys, r)
            }
            _ => Vec::new(),
        }
    }

    fn pattern(&mut self, a: &Pattern, b: &Pattern, r: Renaming) -> Vec<Renaming> {
        if a.acceptable != b.acceptable {
            return Vec::new();
        }
        let mut now = vec![r];
        for (fa, fb) in a.fields().into_iter().zip(b.fields()) {
            let mut next = Vec::new();
            for r in now {
                next.extend(self.tests(fa, fb, r));
            }
            now = next;
        }
        now
    }

    /// Every renaming under which the tests on one field, a conjunction (a set), are
    /// the same.
    fn tests(&mut self, a: &[Test], b: &[Test], r: Renaming) -> Vec<Renaming> {
        if a.len() != b.len() {
            return Vec::new();
        }
        let Some((first, rest)) = a.split_first() else {
            return vec![r];
        };
        let mut out = Vec::new();
        for j in 0..b.len() {
            if !self.spend() {
                return Vec::new();
            }
            if let Some(r1) = r.clone().test(first, &b[j]) {
                let others: Vec<Test> = b
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != j)
                    .map(|(_, t)| t.clone())
                    .collect();
                out.extend(self.tests(rest, &others, r1));
            }
        }
        out
    }
}

/// A condition's shape, with variables left out (conjunctions and negations' insides as
/// multisets).
fn cond_shape(c: &Cond) -> u64 {
    let mut h = crate::rete::store::FxHasher::default();
    match c {
        Cond::Pos(p) => {
            0u8.hash(&mut h);
            pattern_shape(p, &mut h);
        }
        Cond::Neg(p) => {
            1u8.hash(&mut h);
            pattern_shape(p, &mut h);
        }
        Cond::Ncc(cs) => {
            2u8.hash(&mut h);
            let mut inner: Vec<u64> = cs.iter().map(cond_shape).collect();
            inner.sort_unstable();
            inner.hash(&mut h);
        }
    }
    h.finish()
}

fn pattern_shape(p: &Pattern, h: &mut impl Hasher) {
    p.acceptable.hash(h);
    for field in p.fields() {
        let mut tests: Vec<u64> = field.iter().map(test_shape).collect();
        tests.sort_unstable();
        tests.hash(h);
    }
}

fn test_shape(t: &Test) -> u64 {
    let mut h = crate::rete::store::FxHasher::default();
    let operand = |o: &Operand, h: &mut crate::rete::store::FxHasher| match o {
        Operand::Var(_) => 0u64.hash(h),
        Operand::Const(c) => c.bits().hash(h),
    };
    match t {
        Test::Eq(o) => {
            0u8.hash(&mut h);
            operand(o, &mut h);
        }
        Test::Rel(r, o) => {
            1u8.hash(&mut h);
            r.hash(&mut h);
            operand(o, &mut h);
        }
        Test::OneOf(cs) => {
            2u8.hash(&mut h);
            let mut bits: Vec<u64> = cs.iter().map(|c| c.bits()).collect();
            bits.sort_unstable();
            bits.hash(&mut h);
        }
        Test::Goal => 3u8.hash(&mut h),
        Test::Impasse => 4u8.hash(&mut h),
    }
    h.finish()
}

fn action_shape(a: &Action, h: &mut impl Hasher) {
    match a {
        Action::Make {
            id,
            attr,
            value,
            pref,
            referent,
        } => {
            0u8.hash(h);
            pref.hash(h);
            for v in [Some(id), Some(attr), Some(value), referent.as_ref()] {
                match v {
                    Some(v) => value_shape(v, h),
                    None => 9u8.hash(h),
                }
            }
        }
        Action::Call(f, args) => {
            1u8.hash(h);
            f.hash(h);
            for v in args {
                value_shape(v, h);
            }
        }
    }
}

fn value_shape(v: &RhsValue, h: &mut impl Hasher) {
    match v {
        RhsValue::Const(c) => {
            0u8.hash(h);
            c.bits().hash(h);
        }
        RhsValue::Var(_) => 1u8.hash(h),
        RhsValue::Call(f, args) => {
            2u8.hash(h);
            f.hash(h);
            args.len().hash(h);
            for a in args {
                value_shape(a, h);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wm::Symbols;

    fn production(text: &str, syms: &mut Symbols) -> Production {
        let loaded = crate::lang::load::load_str("<test>", text, &Default::default());
        assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
        let (p, _) = loaded.productions().next().expect("a production");
        Production::compile(p, syms).expect("compiles")
    }

    /// Whether the second production is a duplicate of the first, and the signatures
    /// agree whenever it is.
    fn duplicate(a: &str, b: &str) -> bool {
        let mut syms = Symbols::default();
        let (a, b) = (production(a, &mut syms), production(b, &mut syms));
        let dup = same(&b, &a);
        assert_eq!(dup, same(&a, &b), "the judgement is symmetric");
        if dup {
            assert_eq!(signature(&a), signature(&b));
        }
        dup
    }

    // The first six are the cases checked against Soar 9.6 (its "Ignoring ... because it
    // is a duplicate of ..." message, or its absence).

    #[test]
    fn renamed_variables_are_a_duplicate() {
        assert!(duplicate(
            "sp {r-a1 (state <s> ^superstate nil) --> (<s> ^operator <o> + =) (<o> ^name x)}",
            "sp {r-a2 (state <t> ^superstate nil) --> (<t> ^operator <p> + =) (<p> ^name x)}",
        ));
    }

    #[test]
    fn conditions_in_another_order_are_a_duplicate() {
        assert!(duplicate(
            "sp {r-b1 (state <s> ^superstate nil ^io <i>) --> (<s> ^foo bar)}",
            "sp {r-b2 (state <s> ^io <i> ^superstate nil) --> (<s> ^foo bar)}",
        ));
    }

    #[test]
    fn flags_do_not_count() {
        assert!(duplicate(
            "sp {r-c1 (state <s> ^type state) --> (<s> ^zip 1)}",
            "sp {r-c2 \"the same\" :o-support (state <s> ^type state) --> (<s> ^zip 1)}",
        ));
    }

    #[test]
    fn actions_in_another_order_are_not_a_duplicate() {
        assert!(!duplicate(
            "sp {r-d1 (state <s> ^type state) --> (<s> ^zap 1 ^zap 2)}",
            "sp {r-d2 (state <s> ^type state) --> (<s> ^zap 2 ^zap 1)}",
        ));
    }

    #[test]
    fn a_renamed_new_identifier_is_a_duplicate() {
        assert!(duplicate(
            "sp {r-e1 (state <s> ^type state) --> (<s> ^zep <n>)}",
            "sp {r-e2 (state <s> ^type state) --> (<s> ^zep <m>)}",
        ));
    }

    #[test]
    fn function_calls_are_compared() {
        assert!(duplicate(
            "sp {r-f1 (state <s> ^type state) --> (write |hi|)}",
            "sp {r-f2 (state <s> ^type state) --> (write |hi|)}",
        ));
        assert!(!duplicate(
            "sp {r-f1 (state <s> ^type state) --> (write |hi|)}",
            "sp {r-f2 (state <s> ^type state) --> (write |ho|)}",
        ));
    }

    #[test]
    fn the_renaming_is_one_to_one() {
        // <a> and <b> are one variable in the first, two in the second.
        assert!(!duplicate(
            "sp {one (state <s> ^x <a> ^y <a>) --> (<s> ^z 1)}",
            "sp {two (state <s> ^x <a> ^y <b>) --> (<s> ^z 1)}",
        ));
        assert!(!duplicate(
            "sp {one (state <s> ^x <a> ^y <b>) --> (<s> ^z <a>)}",
            "sp {two (state <s> ^x <a> ^y <b>) --> (<s> ^z <b>)}",
        ));
        // Swapping which variable each attribute binds, consistently, is a renaming.
        assert!(duplicate(
            "sp {one (state <s> ^x <a> ^y <b>) --> (<s> ^z <a>)}",
            "sp {two (state <s> ^y <a> ^x <b>) --> (<s> ^z <b>)}",
        ));
    }

    #[test]
    fn constants_tests_and_negations_must_agree() {
        assert!(!duplicate(
            "sp {one (state <s> ^x 1) --> (<s> ^z 1)}",
            "sp {two (state <s> ^x 2) --> (<s> ^z 1)}",
        ));
        assert!(!duplicate(
            "sp {one (state <s> ^x > 1) --> (<s> ^z 1)}",
            "sp {two (state <s> ^x < 1) --> (<s> ^z 1)}",
        ));
        assert!(!duplicate(
            "sp {one (state <s> ^type state ^x 1) --> (<s> ^z 1)}",
            "sp {two (state <s> ^type state -^x 1) --> (<s> ^z 1)}",
        ));
        assert!(duplicate(
            "sp {one (state <s> ^x { <a> > 1 < 5 }) --> (<s> ^z <a>)}",
            "sp {two (state <s> ^x { < 5 <q> > 1 }) --> (<s> ^z <q>)}",
        ));
    }

    #[test]
    fn conjunctive_negations_are_compared_inside() {
        assert!(duplicate(
            "sp {one (state <s> ^v <v>) -{(<s> ^o <o>) (<o> ^n <v>)} --> (<s> ^z 1)}",
            "sp {two (state <t> ^v <w>) -{(<p> ^n <w>) (<t> ^o <p>)} --> (<t> ^z 1)}",
        ));
        assert!(!duplicate(
            "sp {one (state <s> ^v <v>) -{(<s> ^o <o>) (<o> ^n <v>)} --> (<s> ^z 1)}",
            "sp {two (state <s> ^v <v>) -{(<s> ^o <o>) (<o> ^m <v>)} --> (<s> ^z 1)}",
        ));
    }

    #[test]
    fn many_conditions_of_one_shape_end_in_time() {
        // Twelve interchangeable conditions: 12! pairings if the search did not stop
        // at the first that works (and at the budget when none does).
        let conds = |v: &str| -> String {
            (0..12)
                .map(|i| format!("(<s> ^item <{v}{i}>) "))
                .collect::<String>()
        };
        let a = format!(
            "sp {{one (state <s> ^type state) {} --> (<s> ^z 1)}}",
            conds("a")
        );
        let b = format!(
            "sp {{two (state <s> ^type state) {} --> (<s> ^z 1)}}",
            conds("b")
        );
        assert!(duplicate(&a, &b));
        let c = format!(
            "sp {{three (state <s> ^type state) {} --> (<s> ^z 2)}}",
            conds("c")
        );
        assert!(!duplicate(&a, &c));
    }
}
