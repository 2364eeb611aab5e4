//! Join ordering: the order in which a production's conditions become nodes.
//!
//! Conditions form a set, so any order has the same meaning; the order only decides how
//! many partial matches the network builds. The planner is greedy: at each step it takes
//! the positive pattern with the smallest estimated number of matches per incoming token
//! given the variables bound so far (a pattern whose fields are all known is a check, and
//! checks go before any pattern that binds; one reached by a bound value through a
//! constant attribute is a hashed lookup; a
//! pattern connected to nothing is a cross product and comes last; an augmentation of the
//! selected operator has one value, whatever `multi-attributes` says), breaking ties in
//! favour of the object bound most recently (so an object's attributes are tested
//! together) and then by rule order. A negation is placed as soon as every variable it
//! shares with the enclosing conditions is bound. A test of a control flag against a
//! constant (`(<ctx> ^state assign_seats)`, see `kernel::valued`) goes last, whatever
//! its cost: its flips then rebuild one level of the chain, not the whole chain.

use super::cond::{Cond, Operand, Pattern, Rel, Rule, Test, Var};
use super::store::{FxMap, FxSet};
use crate::wm::Symbol;

/// What the planner knows beyond a level's conditions: which variables hold identifiers
/// (they appear in some identifier field of the rule) and the fan-out users declared for
/// attributes (Soar's `multi-attributes`).
pub(crate) struct Hints {
    /// Per variable: used as an identifier somewhere in the rule.
    pub id_vars: Vec<bool>,
    /// Declared number of values per attribute.
    pub multi: FxMap<Symbol, u32>,
    /// Per variable: bound to a selected operator (`(<s> ^operator <o>)`, no `+`). A
    /// state has one selected operator, and operators are described by single-valued
    /// augmentations (`^name`, `^disk`, `^from`, `^to`), so following an attribute of
    /// one fans out to one value whatever `multi-attributes` says of the attribute on
    /// other objects (Towers of Hanoi declares `disk 7` for the state's disks).
    pub op_vars: Vec<bool>,
    /// The `operator` attribute, when the symbol table has it.
    pub operator: Option<Symbol>,
    /// Attributes the productions keep single-valued (every action that makes one makes
    /// a single value on a new object, or replaces the value it removes; see
    /// `kernel::valued`): following one from a known object fans out to one value.
    pub single: FxSet<Symbol>,
    /// Control flags: attributes the productions step between constants on one object
    /// (`(<ctx> ^state start - ^state assign_seats)`). A test of one against a constant
    /// holds only for a while; see [`Rete::set_flag_attribute`].
    ///
    /// [`Rete::set_flag_attribute`]: super::Rete::set_flag_attribute
    pub flags: FxSet<Symbol>,
}

impl Hints {
    /// The hints for `rule`.
    pub(crate) fn for_rule(
        rule: &Rule,
        multi: &FxMap<Symbol, u32>,
        single: &FxSet<Symbol>,
        flags: &FxSet<Symbol>,
        operator: Option<Symbol>,
    ) -> Hints {
        fn walk(cs: &[Cond], ids: &mut [bool]) {
            for c in cs {
                match c {
                    Cond::Pos(p) | Cond::Neg(p) => {
                        for t in &p.id {
                            if let Test::Eq(Operand::Var(v)) = t {
                                ids[*v as usize] = true;
                            }
                        }
                    }
                    Cond::Ncc(cs) => walk(cs, ids),
                }
            }
        }
        fn selected(cs: &[Cond], operator: Symbol, ops: &mut [bool]) {
            for c in cs {
                if let Cond::Pos(p) = c
                    && !p.acceptable
                    && p.attr == [Test::Eq(Operand::Const(operator))]
                {
                    for t in &p.value {
                        if let Test::Eq(Operand::Var(v)) = t {
                            ops[*v as usize] = true;
                        }
                    }
                }
            }
        }
        let mut id_vars = vec![false; rule.nvars as usize];
        walk(&rule.conds, &mut id_vars);
        let mut op_vars = vec![false; rule.nvars as usize];
        if let Some(op) = operator {
            selected(&rule.conds, op, &mut op_vars);
        }
        Hints {
            id_vars,
            multi: multi.clone(),
            op_vars,
            operator,
            single: single.clone(),
            flags: flags.clone(),
        }
    }
}

/// How a field of a pattern is known when the pattern is joined.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Known {
    Const,
    Bound,
    Free,
}

fn field_known(tests: &[Test], bound: &[bool]) -> Known {
    let mut k = Known::Free;
    for t in tests {
        match t {
            Test::Eq(Operand::Const(_)) => return Known::Const,
            Test::Eq(Operand::Var(v)) if bound[*v as usize] => k = Known::Bound,
            _ => {}
        }
    }
    k
}

/// Estimated matches per incoming token of `p` when the variables in `bound` are bound.
pub(crate) fn cost(p: &Pattern, bound: &[bool], hints: &Hints) -> f64 {
    let [id, attr, value] = p.fields().map(|f| field_known(f, bound));
    let known = |k: Known| k != Known::Free;
    let declared = p.attr.iter().find_map(|t| match t {
        Test::Eq(Operand::Const(a)) => hints.multi.get(a).copied(),
        _ => None,
    });
    // A bound value that is an identifier: many objects may point to one object (all
    // the holds on a peg), so finding them is no cheaper than following an attribute.
    let value_is_id = p.value.iter().any(|t| {
        matches!(t, Test::Eq(Operand::Var(v)) if bound[*v as usize] && hints.id_vars[*v as usize])
    });
    // A pattern on a known object and attribute that binds nothing new only filters
    // (`(<g2> ^sex <> <s1>)`): it is a check, and one with a relational test is the
    // sharper check (`<>` counts here: it drops a value the object may well have).
    let filter = known(id)
        && known(attr)
        && !known(value)
        && declared.is_none()
        && !p.acceptable
        && p.value
            .iter()
            .any(|t| matches!(t, Test::Rel(..) | Test::OneOf(_)))
        && p.value
            .iter()
            .all(|t| !matches!(t, Test::Eq(Operand::Var(v)) if !bound[*v as usize]));
    if filter {
        return 0.8;
    }
    // The selected operator of a state, or an augmentation of one: a single value.
    let single = !p.acceptable
        && id == Known::Bound
        && attr == Known::Const
        && (p
            .id
            .iter()
            .any(|t| matches!(t, Test::Eq(Operand::Var(v)) if hints.op_vars[*v as usize]))
            || hints
                .operator
                .is_some_and(|op| p.attr == [Test::Eq(Operand::Const(op))]));
    // An attribute the productions keep single-valued (not declared otherwise).
    let inferred_single = declared.is_none()
        && p.attr
            .iter()
            .any(|t| matches!(t, Test::Eq(Operand::Const(a)) if hints.single.contains(a)));
    let mut c = match (known(id), known(attr), known(value)) {
        (true, true, true) => 0.9,
        (true, true, false) if single || (inferred_single && !p.acceptable) => 1.0,
        (true, true, false) if declared.is_some() => declared.unwrap_or(1).max(1) as f64,
        // Acceptable preferences: a state has one per proposed operator, often many.
        (true, true, false) if p.acceptable => 10.0,
        (true, true, false) => 4.0,
        (true, false, true) => 4.0,
        (true, false, false) => 10.0,
        (false, true, true) if value == Known::Bound && value_is_id => 6.0,
        (false, true, true) if value == Known::Bound => 2.0,
        // Objects with a given constant (`^name path-done`): usually few.
        (false, true, true) => 8.0,
        (false, false, true) if value == Known::Bound => 10.0,
        (false, false, true) => 50.0,
        (false, true, false) => 200.0,
        (false, false, false) => 1000.0,
    };
    if id == Known::Free && p.id.iter().any(|t| matches!(t, Test::Goal | Test::Impasse)) {
        // Few identifiers are states or impasses: such a pattern is a good root.
        c *= 0.01;
    }
    for f in p.fields() {
        for t in f {
            // How much of the field's values a test lets through: `<>` excludes one value
            // and `<=>` a kind, so they do not count; orderings and disjunctions keep
            // about half.
            let keep = |r: &Rel| {
                if matches!(r, Rel::Ne | Rel::SameType) {
                    1.0
                } else {
                    0.5
                }
            };
            c *= match t {
                Test::OneOf(_) => 0.5,
                Test::Rel(r, Operand::Const(_)) => keep(r),
                Test::Rel(r, Operand::Var(v)) if bound[*v as usize] => keep(r),
                _ => 1.0,
            };
        }
    }
    c
}

/// The variables an equality test in `p` binds (or tests).
pub(crate) fn eq_vars(p: &Pattern) -> impl Iterator<Item = Var> + '_ {
    p.fields().into_iter().flatten().filter_map(|t| match t {
        Test::Eq(Operand::Var(v)) => Some(*v),
        _ => None,
    })
}

/// Every variable `c` mentions, at any depth.
pub(crate) fn mentioned(c: &Cond, out: &mut Vec<Var>) {
    let pattern = |p: &Pattern, out: &mut Vec<Var>| {
        for f in p.fields() {
            for t in f {
                if let Test::Eq(Operand::Var(v)) | Test::Rel(_, Operand::Var(v)) = t {
                    out.push(*v);
                }
            }
        }
    };
    match c {
        Cond::Pos(p) | Cond::Neg(p) => pattern(p, out),
        Cond::Ncc(cs) => cs.iter().for_each(|c| mentioned(c, out)),
    }
}

/// The cheapest positive pattern among `pos` (its index in `pos` and its cost): lowest
/// estimated cost, then the one whose identifier was bound most recently, then the first.
fn best_positive(
    conds: &[Cond],
    pos: &[usize],
    reach: &Reach,
    bound: &[bool],
    when: &[usize],
    hints: &Hints,
) -> Option<(usize, f64)> {
    let recency = |p: &Pattern| {
        p.id.iter()
            .filter_map(|t| match t {
                Test::Eq(Operand::Var(v)) if bound[*v as usize] => Some(when[*v as usize]),
                _ => None,
            })
            .max()
            .unwrap_or(0)
    };
    let mut best: Option<(usize, (bool, f64, usize), f64)> = None;
    let mut after = bound.to_vec();
    for (k, &i) in pos.iter().enumerate() {
        let Cond::Pos(p) = &conds[i] else { continue };
        let raw = cost(p, bound, hints);
        // A pattern that binds no new variable (a check, or a filter like `^sex <> <s1>`)
        // adds no partial matches beyond the values it tests: it goes before any pattern
        // that binds something, however promising that one's look-ahead.
        let binds = eq_vars(p).any(|v| !bound[v as usize]);
        let ahead = lookahead(conds, reach, p, raw, bound, hints, &mut after);
        let key = (binds, raw * ahead, recency(p));
        let better = match best {
            None => true,
            Some((_, b, _)) => match key.0.cmp(&b.0) {
                std::cmp::Ordering::Less => true,
                std::cmp::Ordering::Greater => false,
                std::cmp::Ordering::Equal => key.1 < b.1 || (key.1 == b.1 && key.2 > b.2),
            },
        };
        if better {
            best = Some((k, key, raw));
        }
    }
    best.map(|(k, _, c)| (k, c))
}

/// One step of look-ahead for the greedy planner: how much the checks that pattern `p`
/// (one of `conds`) makes possible on the object it reaches — a constant value, or a
/// variable bound by then (Hanoi's `(<h> ^on <source-peg>)` once `(<h> ^disk <m-disk>)`
/// found `<h>`) — will cut its matches. A pattern reaching an
/// object whose `^name 11` is then tested is cheaper than its fan-out says; without this a
/// declared multi-valued attribute (`multi-attributes disk 7`) can lead the planner into
/// chains of unconstrained objects (Towers of Hanoi's success test: 2^k partial matches).
/// A check counts only if it could not be had as cheaply now, on its own (a preference
/// rule's `(<o2> ^name path-done)` is better found by name than through every proposed
/// operator). `raw` is `p`'s own cost; `after` is a copy of `bound`, left as it came.
fn lookahead(
    conds: &[Cond],
    reach: &Reach,
    p: &Pattern,
    raw: f64,
    bound: &[bool],
    hints: &Hints,
    after: &mut [bool],
) -> f64 {
    let fresh: Vec<Var> = eq_vars(p).filter(|&v| !bound[v as usize]).collect();
    if fresh.is_empty() {
        return 1.0;
    }
    for &v in &fresh {
        after[v as usize] = true;
    }
    let mut f: f64 = 1.0;
    // Only the patterns whose identifier is one of the fresh variables can count: look
    // them up instead of passing over every pattern left (a rule of a thousand
    // conditions was planned in cubic time).
    for (n, &v) in fresh.iter().enumerate() {
        for &j in &reach.by_id[v as usize] {
            if !reach.live[j] {
                continue;
            }
            let Cond::Pos(q) = &conds[j] else { continue };
            // once per pattern, however many of the fresh variables it is reached by
            let seen =
                q.id.iter()
                    .any(|t| matches!(t, Test::Eq(Operand::Var(u)) if fresh[..n].contains(u)));
            if seen || std::ptr::eq(q, p) {
                continue;
            }
            let value_known = q.value.iter().any(|t| match t {
                Test::Eq(Operand::Const(_)) => true,
                Test::Eq(Operand::Var(v)) => after[*v as usize],
                _ => false,
            });
            let [id, attr, value] = q.fields().map(|fl| field_known(fl, after));
            if value_known
                && id != Known::Free
                && attr != Known::Free
                && value != Known::Free
                && cost(q, bound, hints) >= raw
            {
                f *= 0.5;
            }
        }
    }
    for &v in &fresh {
        after[v as usize] = false;
    }
    f.max(0.25)
}

/// The positive patterns still to be placed, found by the variable their identifier
/// field tests (what `lookahead` asks).
struct Reach {
    /// Per variable, the positive conditions of the level whose identifier tests it.
    by_id: Vec<Vec<usize>>,
    /// Per condition, whether it is a positive pattern not placed yet.
    live: Vec<bool>,
}

impl Reach {
    fn new(conds: &[Cond], pos: &[usize], vars: usize) -> Reach {
        let mut by_id = vec![Vec::new(); vars];
        let mut live = vec![false; conds.len()];
        for &i in pos {
            live[i] = true;
            if let Cond::Pos(p) = &conds[i] {
                for t in &p.id {
                    if let Test::Eq(Operand::Var(v)) = t
                        && by_id[*v as usize].last() != Some(&i)
                    {
                        by_id[*v as usize].push(i);
                    }
                }
            }
        }
        Reach { by_id, live }
    }
}

/// The order (indices into `conds`) in which to build the conditions of one level (the
/// top level or a conjunctive negation's body), given the variables bound before it.
pub(crate) fn plan(conds: &[Cond], bound_before: &[bool], hints: &Hints) -> Vec<usize> {
    let mut bound = bound_before.to_vec();
    // Variables this level's positive patterns bind.
    let mut bindable = bound_before.to_vec();
    for c in conds {
        if let Cond::Pos(p) = c {
            eq_vars(p).for_each(|v| bindable[v as usize] = true);
        }
    }
    // When each variable was bound (tie-break: latest first); 0 = before this level.
    let mut when = vec![0usize; bound.len()];
    let mut pos: Vec<usize> = Vec::new();
    let mut negs: Vec<(usize, Vec<Var>)> = Vec::new();
    for (i, c) in conds.iter().enumerate() {
        match c {
            Cond::Pos(_) => pos.push(i),
            _ => {
                let mut vs = Vec::new();
                mentioned(c, &mut vs);
                vs.retain(|&v| bindable[v as usize]);
                negs.push((i, vs));
            }
        }
    }
    // Tests of a control flag against a constant (`(<ctx> ^state assign_seats)`) go
    // last: the rest of the chain then stays built while the flag flips, and each flip
    // rebuilds one level instead of every partial match below it (Miss Manners'
    // `find-seating` rebuilt its whole chain at each phase).
    let mut deferred = Vec::new();
    pos.retain(|&i| {
        let later = deferred_flag_test(conds, i, bound_before, hints);
        if later {
            deferred.push(i);
        }
        !later
    });
    let mut reach = Reach::new(conds, &pos, bound.len());
    let mut order = Vec::with_capacity(conds.len());
    loop {
        let best = best_positive(conds, &pos, &reach, &bound, &when, hints);
        // A check (a pattern whose fields are all known) filters as cheaply as a
        // negation and keeps the chains of similar productions alike, so it goes first.
        let check = best.is_some_and(|(_, c)| c < 1.0);
        if !check {
            negs.retain(|(i, needs)| {
                let ready = needs.iter().all(|&v| bound[v as usize]);
                if ready {
                    order.push(*i);
                }
                !ready
            });
        }
        let Some((k, _)) = best else { break };
        let i = pos.remove(k);
        reach.live[i] = false;
        order.push(i);
        // Binding rank: later steps first; within a step the value field (the object
        // reached) before the identifier (the object we came from).
        let step = order.len() * 4;
        if let Cond::Pos(p) = &conds[i] {
            for (f, tests) in p.fields().into_iter().enumerate() {
                for t in tests {
                    if let Test::Eq(Operand::Var(v)) = t
                        && !bound[*v as usize]
                    {
                        bound[*v as usize] = true;
                        when[*v as usize] = step + f;
                    }
                }
            }
        }
    }
    order.extend(deferred);
    order.extend(negs.into_iter().map(|(i, _)| i));
    order
}

/// Whether positive condition `i` of `conds` tests a control flag against a constant
/// and binds nothing that the level's other positive patterns (or the levels above) do
/// not bind, so that it can wait until the end of the chain.
fn deferred_flag_test(conds: &[Cond], i: usize, bound_before: &[bool], hints: &Hints) -> bool {
    let Cond::Pos(p) = &conds[i] else {
        return false;
    };
    flag_test(p, &hints.flags)
        && eq_vars(p).all(|v| {
            bound_before[v as usize]
                || conds.iter().enumerate().any(|(j, c)| {
                    j != i
                        && matches!(c, Cond::Pos(q) if !flag_test(q, &hints.flags)
                            && eq_vars(q).any(|w| w == v))
                })
        })
}

/// Whether `p` tests one of the control `flags` (see [`Hints::flags`]) against a
/// constant: on a state or impasse pattern, or an acceptable preference, it is never one.
pub(crate) fn flag_test(p: &Pattern, flags: &FxSet<Symbol>) -> bool {
    !p.acceptable
        && p.attr
            .iter()
            .any(|t| matches!(t, Test::Eq(Operand::Const(a)) if flags.contains(a)))
        && p.value
            .iter()
            .any(|t| matches!(t, Test::Eq(Operand::Const(_))))
        && !p.id.iter().any(|t| matches!(t, Test::Goal | Test::Impasse))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wm::Symbols;

    fn pat(id: Vec<Test>, attr: Vec<Test>, value: Vec<Test>) -> Pattern {
        Pattern {
            id,
            attr,
            value,
            acceptable: false,
        }
    }
    fn v(x: Var) -> Vec<Test> {
        vec![Test::Eq(Operand::Var(x))]
    }
    fn c(s: Symbol) -> Vec<Test> {
        vec![Test::Eq(Operand::Const(s))]
    }
    /// `state <x>`: variable `x`, tested to be a goal.
    fn state(x: Var) -> Vec<Test> {
        vec![Test::Eq(Operand::Var(x)), Test::Goal]
    }
    fn hints(conds: &[Cond]) -> Hints {
        hints_with(conds, None)
    }
    fn hints_with(conds: &[Cond], operator: Option<Symbol>) -> Hints {
        let rule = Rule {
            name: "t".into(),
            conds: conds.to_vec(),
            nvars: 8,
            var_names: vec![],
        };
        Hints::for_rule(
            &rule,
            &FxMap::default(),
            &Default::default(),
            &Default::default(),
            operator,
        )
    }

    #[test]
    fn bound_value_lookup_beats_multivalued_attribute() {
        let mut syms = Symbols::new();
        let (guest, name, seating, name2) = (
            syms.str("guest"),
            syms.str("name"),
            syms.str("seating"),
            syms.str("name2"),
        );
        let sid = state(0);
        // (state <s> ^seating <st> ^guest <g>) (<st> ^name2 <n>) (<g> ^name <n>)
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(seating), v(3))),
            Cond::Pos(pat(sid, c(guest), v(1))),
            Cond::Pos(pat(v(3), c(name2), v(2))),
            Cond::Pos(pat(v(1), c(name), v(2))),
        ];
        // The seating first (the state's first attribute), then its ^name2 (the object
        // reached most recently), then the guest found by name before the guest check.
        assert_eq!(plan(&conds, &[false; 4], &hints(&conds)), vec![0, 2, 3, 1]);
    }

    /// Manners' `find-seating`: once the second guest is reached by hobby, its
    /// `(<g2> ^sex <> <s1>)` filters before the guest check (it halves the matches, the
    /// check keeps them all).
    #[test]
    fn relational_filter_before_existence_check() {
        let mut syms = Symbols::new();
        let (guest, hobby, sex) = (syms.str("guest"), syms.str("hobby"), syms.str("sex"));
        let sid = state(0);
        // (<g1> ^hobby <h> ^sex <s1>) (<g2> ^hobby <h>) (state <s> ^guest <g2>)
        // (<g2> ^sex <> <s1>), with <s>, <g1> bound above.
        let conds = vec![
            Cond::Pos(pat(v(1), c(hobby), v(3))),
            Cond::Pos(pat(v(1), c(sex), v(4))),
            Cond::Pos(pat(v(2), c(hobby), v(3))),
            Cond::Pos(pat(sid, c(guest), v(2))),
            Cond::Pos(pat(v(2), c(sex), vec![Test::Rel(Rel::Ne, Operand::Var(4))])),
        ];
        let bound = [true, true, false, false, false];
        let order = plan(&conds, &bound, &hints(&conds));
        let at = |i| order.iter().position(|&x| x == i).expect("placed");
        assert!(at(2) < at(4) && at(4) < at(3), "{order:?}");
    }

    /// Towers of Hanoi's `apply*move-disk*target-not-clear`, after the operator's fields:
    /// the moved disk's holds object, found by value, makes `(<h> ^on <source-peg>)` and
    /// `(state <s> ^holds <h>)` checks, so it goes before the state's upper disks (a
    /// fan-out of three that nothing narrows until later).
    #[test]
    fn a_lookup_that_makes_checks_of_variable_tests_goes_first() {
        let mut syms = Symbols::new();
        let (upper, disk, on, holds) = (
            syms.str("upper-disk"),
            syms.str("disk"),
            syms.str("on"),
            syms.str("holds"),
        );
        let sid = state(0);
        // <s> 0, <m-disk> 2, <source-peg> 3, <target-peg> 4 are bound by the operator.
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(upper), v(5))), // A: ^upper-disk <o-disk>
            Cond::Pos(pat(v(6), c(disk), v(2))),         // B: (<h> ^disk <m-disk>)
            Cond::Pos(pat(v(6), c(on), v(3))),           // C: (<h> ^on <source-peg>)
            Cond::Pos(pat(sid, c(holds), v(6))),         // D: (state <s> ^holds <h>)
            Cond::Pos(pat(v(7), c(disk), v(5))),         // E: (<i> ^disk <o-disk>)
            Cond::Pos(pat(v(7), c(on), v(4))),           // F: (<i> ^on <target-peg>)
        ];
        let mut h = hints(&conds);
        // Disks and pegs are objects (other conditions of the rule test their fields).
        h.id_vars = vec![true; 8];
        let bound = [true, true, true, true, true, false, false, false];
        let order = plan(&conds, &bound, &h);
        let at = |i| order.iter().position(|&x| x == i).expect("placed");
        assert!(at(1).max(at(2)).max(at(3)) < at(0), "{order:?}");
    }

    /// CountTest's `apply*no-next-test`: the constant check on the current test goes
    /// before the selected operator, though the operator's look-ahead (it makes a check
    /// of `(<o> ^current-test <ct>)`) promises fewer matches than a check keeps.
    #[test]
    fn a_check_goes_before_any_pattern_that_binds() {
        let mut syms = Symbols::new();
        let (current, next, operator, nil) = (
            syms.str("current-test"),
            syms.str("next-test"),
            syms.str("operator"),
            syms.str("nil"),
        );
        let sid = state(0);
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(current), v(1))),
            Cond::Pos(pat(v(1), c(next), c(nil))),
            Cond::Pos(pat(sid, c(operator), v(2))),
            Cond::Pos(pat(v(2), c(current), v(1))),
        ];
        let h = hints_with(&conds, Some(operator));
        assert_eq!(plan(&conds, &[false; 8], &h), vec![0, 1, 2, 3]);
    }

    #[test]
    fn negation_placed_when_its_variables_are_bound() {
        let mut syms = Symbols::new();
        let (a, b) = (syms.str("a"), syms.str("b"));
        let conds = vec![
            Cond::Neg(pat(v(1), c(b), vec![])),
            Cond::Pos(pat(v(0), c(a), v(1))),
            Cond::Pos(pat(v(1), c(a), v(2))),
            Cond::Neg(pat(v(5), c(b), vec![])),
        ];
        let order = plan(&conds, &[false; 6], &hints(&conds));
        // The negation mentioning only a local variable goes first; the other right after
        // the pattern that binds <1>.
        assert_eq!(order, vec![3, 1, 0, 2]);
        // A check on bound fields goes before a ready negation.
        let conds = vec![
            Cond::Pos(pat(v(0), c(a), v(1))),
            Cond::Neg(pat(v(1), c(b), vec![])),
            Cond::Pos(pat(v(1), c(a), v(0))),
        ];
        assert_eq!(plan(&conds, &[false; 6], &hints(&conds)), vec![0, 2, 1]);
    }

    /// Regression (Manners, `prefer*make-path*over*path-done`): a preference rule
    /// comparing two proposed operators must find the second one by its name, not join
    /// with every acceptable operator on the state first.
    #[test]
    fn r_second_proposal_found_by_name() {
        let mut syms = Symbols::new();
        let (operator, name, mp, pd) = (
            syms.str("operator"),
            syms.str("name"),
            syms.str("make-path"),
            syms.str("path-done"),
        );
        let sid = state(0);
        let acc = |id, attr, value| {
            Cond::Pos(Pattern {
                id,
                attr,
                value,
                acceptable: true,
            })
        };
        // (state <s> ^operator <o1> + ^operator <o2> +) (<o1> ^name make-path) (<o2> ^name path-done)
        let conds = vec![
            acc(sid.clone(), c(operator), v(1)),
            acc(sid, c(operator), v(2)),
            Cond::Pos(pat(v(1), c(name), c(mp))),
            Cond::Pos(pat(v(2), c(name), c(pd))),
        ];
        let order = plan(&conds, &[false; 3], &hints(&conds));
        let at = |i| order.iter().position(|&x| x == i).expect("placed");
        assert!(at(3) < at(1), "{order:?}");
    }

    /// Towers of Hanoi's success test cut to two holds: `(state <s> ^holds <h1> <h2>)
    /// (<h1> ^disk <d1> ^on <p>) (<h2> ^disk <d2> ^on <p>) (<d1> ^name 1) (<d2> ^name 2)
    /// (<p> ^name 3)`, with the `holds` and `disk` attribute symbols.
    fn two_holds_on_one_peg() -> (Vec<Cond>, [Symbol; 2]) {
        let mut syms = Symbols::new();
        let (holds, disk, on, name) = (
            syms.str("holds"),
            syms.str("disk"),
            syms.str("on"),
            syms.str("name"),
        );
        let sid = state(0);
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(holds), v(1))),
            Cond::Pos(pat(sid, c(holds), v(2))),
            Cond::Pos(pat(v(1), c(disk), v(3))),
            Cond::Pos(pat(v(1), c(on), v(5))),
            Cond::Pos(pat(v(2), c(disk), v(4))),
            Cond::Pos(pat(v(2), c(on), v(5))),
            Cond::Pos(pat(v(3), c(name), c(Symbol::int(1)))),
            Cond::Pos(pat(v(4), c(name), c(Symbol::int(2)))),
            Cond::Pos(pat(v(5), c(name), c(Symbol::int(3)))),
        ];
        (conds, [holds, disk])
    }

    /// Regression (Towers of Hanoi, `desired-of-disk*satisfied`, 11 holds on one peg):
    /// a hold must be reached from the state, where its disk test pins it, not looked up
    /// through the peg (a reverse lookup on an identifier), or the joins enumerate
    /// permutations of the holds on the peg.
    #[test]
    fn r_objects_pointing_at_one_identifier_are_pinned_first() {
        let (conds, _) = two_holds_on_one_peg();
        let order = plan(&conds, &[false; 6], &hints(&conds));
        let at = |i| order.iter().position(|&x| x == i).expect("placed");
        // <h2> is reached from the state, not looked up through the peg.
        assert!(at(1) < at(5), "{order:?}");
    }

    /// Regression (Towers of Hanoi declares `multi-attributes disk 7` and `holds 8`): with
    /// the declared fan-outs, each hold is still pinned by its disk's name before the next
    /// hold is reached; otherwise the holds on the peg chain up unconstrained.
    #[test]
    fn r_declared_fan_out_still_pins_each_hold() {
        let (conds, [holds, disk]) = two_holds_on_one_peg();
        let mut h = hints(&conds);
        h.multi.insert(disk, 7);
        h.multi.insert(holds, 8);
        let order = plan(&conds, &[false; 6], &h);
        let at = |i| order.iter().position(|&x| x == i).expect("placed");
        // Whichever hold comes first, its disk's name is tested before the other is reached.
        let (first_name, second_reached) = if at(0) < at(1).min(at(4)) {
            (at(6), at(1).min(at(5)))
        } else {
            (at(7), at(0).min(at(3)))
        };
        assert!(first_name < second_reached, "{order:?}");
    }

    /// Towers of Hanoi's `apply*move-disk*target-not-clear`: with `multi-attributes disk
    /// 7` and `upper-disk 2` declared, the selected operator's `^disk`, `^from` and `^to`
    /// (one value each) still come before the state's upper disks (two or three), which
    /// would multiply every later join.
    #[test]
    fn selected_operator_augmentations_are_single_valued() {
        let mut syms = Symbols::new();
        let (operator, name, disk, from, upper) = (
            syms.str("operator"),
            syms.str("name"),
            syms.str("disk"),
            syms.str("from"),
            syms.str("upper-disk"),
        );
        let sid = state(0);
        // (state <s> ^operator <o> ^upper-disk <u>) (<o> ^name move ^disk <d> ^from <f>)
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(operator), v(1))),
            Cond::Pos(pat(sid, c(upper), v(2))),
            Cond::Pos(pat(v(1), c(name), c(name))),
            Cond::Pos(pat(v(1), c(disk), v(3))),
            Cond::Pos(pat(v(1), c(from), v(4))),
        ];
        let rule = Rule {
            name: "t".into(),
            conds: conds.clone(),
            nvars: 8,
            var_names: vec![],
        };
        let mut multi = FxMap::default();
        multi.insert(disk, 7);
        multi.insert(upper, 2);
        let order = plan(
            &conds,
            &[false; 8],
            &Hints::for_rule(
                &rule,
                &multi,
                &Default::default(),
                &Default::default(),
                Some(operator),
            ),
        );
        assert_eq!(order.last(), Some(&1), "{order:?}");
        // Without knowing the operator attribute, the declared fan-outs decide.
        let order = plan(
            &conds,
            &[false; 8],
            &Hints::for_rule(
                &rule,
                &multi,
                &Default::default(),
                &Default::default(),
                None,
            ),
        );
        assert_ne!(order.last(), Some(&1), "{order:?}");
    }

    #[test]
    fn a_single_valued_attribute_joins_before_the_matches_multiply() {
        let mut syms = Symbols::new();
        let (seating, id, name2, name) = (
            syms.str("seating"),
            syms.str("id"),
            syms.str("name2"),
            syms.str("name"),
        );
        // (state <s> ^seating <st>) (<st> ^name2 <n>) (<g> ^name <n>) (<st> ^id <i>): with
        // `^id` a few values per seating it is followed last, after the guests are found;
        // known single-valued, it is joined as soon as the seating is found.
        let conds = vec![
            Cond::Pos(pat(state(0), c(seating), v(1))),
            Cond::Pos(pat(v(1), c(name2), v(2))),
            Cond::Pos(pat(v(3), c(name), v(2))),
            Cond::Pos(pat(v(1), c(id), v(4))),
        ];
        let bound = [false; 8];
        let mut h = hints(&conds);
        assert_eq!(plan(&conds, &bound, &h), vec![0, 1, 2, 3]);
        h.single.insert(id);
        assert_eq!(plan(&conds, &bound, &h), vec![0, 3, 1, 2]);
        // A declared count still wins over the hint.
        h.multi.insert(id, 4);
        assert_eq!(plan(&conds, &bound, &h), vec![0, 1, 2, 3]);
    }

    #[test]
    fn a_control_flag_is_tested_after_the_chain_it_would_rebuild() {
        let mut syms = Symbols::new();
        let (context, st, assign, seating, name2, name, ctx_root) = (
            syms.str("context"),
            syms.str("state"),
            syms.str("assign_seats"),
            syms.str("seating"),
            syms.str("name2"),
            syms.str("name"),
            syms.str("root"),
        );
        // (state <s> ^context <c>) (<c> ^state assign_seats) (<s> ^seating <st>)
        // (<st> ^name2 <n>) (<g> ^name <n>): a check on the context comes first by cost;
        // with `^state` a control flag it waits for the end, where a flip rebuilds one
        // level. Its object stays bound by the pattern that reaches it.
        let conds = vec![
            Cond::Pos(pat(state(0), c(context), v(1))),
            Cond::Pos(pat(v(1), c(st), c(assign))),
            Cond::Pos(pat(state(0), c(seating), v(2))),
            Cond::Pos(pat(v(2), c(name2), v(3))),
            Cond::Pos(pat(v(4), c(name), v(3))),
        ];
        let bound = [false; 8];
        let mut h = hints(&conds);
        assert_eq!(plan(&conds, &bound, &h)[..2], [0, 1]);
        h.flags.insert(st);
        let order = plan(&conds, &bound, &h);
        assert_eq!(order.last(), Some(&1), "{order:?}");
        assert_eq!(order.len(), 5);
        // A flag test that is the only way to its object is not deferred: it binds it,
        // and as the cheapest pattern it comes before an unrelated costly one.
        let alone = vec![
            Cond::Pos(pat(v(1), c(st), c(assign))),
            Cond::Pos(pat(v(2), c(ctx_root), v(3))),
        ];
        let h = {
            let mut h = hints(&alone);
            h.flags.insert(st);
            h
        };
        assert_eq!(plan(&alone, &bound, &h), vec![0, 1]);
        // Two flag tests on one object found by neither: neither counts on the other to
        // bind it, so neither is deferred behind the costly pattern.
        let both = vec![
            Cond::Pos(pat(v(1), c(st), c(assign))),
            Cond::Pos(pat(v(1), c(st), c(name))),
            Cond::Pos(pat(v(2), c(ctx_root), v(3))),
        ];
        let h = {
            let mut h = hints(&both);
            h.flags.insert(st);
            h
        };
        assert_eq!(plan(&both, &bound, &h).last(), Some(&2));
    }

    #[test]
    fn declared_multi_attributes_change_the_order() {
        let mut syms = Symbols::new();
        let (item, tag, x) = (syms.str("item"), syms.str("tag"), syms.str("x"));
        let sid = state(0);
        // (state <s> ^item <i>) (<i> ^tag x): by default items are followed from the state;
        // declared as 100 per state, the tagged items are found first.
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(item), v(1))),
            Cond::Pos(pat(v(1), c(tag), c(x))),
        ];
        let bound = [true, false];
        let mut h = hints(&conds);
        assert_eq!(plan(&conds, &bound, &h), vec![0, 1]);
        h.multi.insert(item, 100);
        assert_eq!(plan(&conds, &bound, &h), vec![1, 0]);
    }

    /// Regression (selection default rules, `compare*equal-evaluation-indifferent`): a
    /// `<>` test does not make a pattern selective; the second evaluation is found by its
    /// value instead of pairing every two evaluations.
    #[test]
    fn r_not_equal_is_not_a_filter() {
        let mut syms = Symbols::new();
        let (evaluation, value) = (syms.str("evaluation"), syms.str("numeric-value"));
        let sid = state(0);
        let mut e2 = v(2);
        e2.push(Test::Rel(Rel::Ne, Operand::Var(1)));
        // (state <s> ^evaluation <e1> ^evaluation {<> <e1> <e2>})
        // (<e1> ^numeric-value <v>) (<e2> ^numeric-value <v>)
        let conds = vec![
            Cond::Pos(pat(sid.clone(), c(evaluation), v(1))),
            Cond::Pos(pat(sid, c(evaluation), e2)),
            Cond::Pos(pat(v(1), c(value), v(3))),
            Cond::Pos(pat(v(2), c(value), v(3))),
        ];
        assert_eq!(plan(&conds, &[false; 4], &hints(&conds)), vec![0, 2, 3, 1]);
    }
}
