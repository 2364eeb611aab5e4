//! Unit tests of the RETE's node types, sharing, excision, adding productions to a
//! non-empty working memory, right unlinking and `describe`, each checked against the
//! brute-force matcher as well as against the expected instantiations.

use cognicell::rete::naive::NaiveMatcher;
use cognicell::rete::{
    Cond, Ctx, MatchChange, Matcher, Operand, Pattern, Rel, Rete, Rule, RuleId, Test, Token,
};
use cognicell::wm::{Symbol, Symbols, WmeId, WorkingMemory};
use std::collections::HashMap;

/// A small world: symbols, working memory and both matchers side by side.
struct World {
    syms: Symbols,
    wm: WorkingMemory,
    rete: Rete,
    naive: NaiveMatcher,
    ids: HashMap<String, Symbol>,
}

impl World {
    fn new() -> World {
        World {
            syms: Symbols::new(),
            wm: WorkingMemory::new(),
            rete: Rete::new(),
            naive: NaiveMatcher::new(),
            ids: HashMap::new(),
        }
    }

    /// A symbol: `S1`-style names are identifiers (made on first use; `S` ones are
    /// states), digits integers, anything else a string.
    fn sym(&mut self, s: &str) -> Symbol {
        if let Ok(i) = s.parse::<i64>() {
            return Symbol::int(i);
        }
        let b = s.as_bytes();
        if b.len() > 1 && b[0].is_ascii_uppercase() && b[1..].iter().all(u8::is_ascii_digit) {
            if let Some(&x) = self.ids.get(s) {
                return x;
            }
            let x = self.syms.new_id(b[0] as char);
            if b[0] == b'S' {
                self.syms.mark(x, true, false);
            }
            self.ids.insert(s.to_string(), x);
            return x;
        }
        self.syms.str(s)
    }

    fn add(&mut self, id: &str, attr: &str, value: &str) -> WmeId {
        self.add_acc(id, attr, value, false)
    }

    fn add_acc(&mut self, id: &str, attr: &str, value: &str, acceptable: bool) -> WmeId {
        let (i, a, v) = (self.sym(id), self.sym(attr), self.sym(value));
        let w = self.wm.add(i, a, v, acceptable);
        let ctx = Ctx::new(&self.wm, &self.syms);
        self.rete.add_wme(w, &ctx);
        self.naive.add_wme(w, &ctx);
        w
    }

    fn remove(&mut self, w: WmeId) {
        let ctx = Ctx::new(&self.wm, &self.syms);
        self.rete.remove_wme(w, &ctx);
        self.naive.remove_wme(w, &ctx);
        self.wm.remove(w);
    }

    fn rule(&mut self, text: &str) -> RuleId {
        let rule = parse_rule(self, text);
        let ctx = Ctx::new(&self.wm, &self.syms);
        let a = self.rete.add_rule(rule.clone(), &ctx);
        let b = self.naive.add_rule(rule, &ctx);
        assert_eq!(a, b);
        a
    }

    fn excise(&mut self, r: RuleId) {
        let ctx = Ctx::new(&self.wm, &self.syms);
        self.rete.remove_rule(r, &ctx);
        self.naive.remove_rule(r, &ctx);
    }

    /// The changes since last asked, checked equal between the matchers (and the
    /// network's invariants checked).
    fn changes(&mut self) -> Vec<MatchChange> {
        let ctx = Ctx::new(&self.wm, &self.syms);
        assert_eq!(self.rete.check_invariants(&ctx), Ok(()));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        self.rete.take_changes(&mut a);
        self.naive.take_changes(&mut b);
        assert_eq!(
            content(&a),
            content(&b),
            "RETE and naive report different changes"
        );
        a
    }

    /// The match set, checked equal between the matchers, sorted.
    fn matches(&self, r: RuleId) -> Vec<Vec<WmeId>> {
        let ctx = Ctx::new(&self.wm, &self.syms);
        assert_eq!(self.rete.check_invariants(&ctx), Ok(()));
        let mut a = self.rete.match_set(r);
        let mut b = self.naive.match_set(r);
        a.sort();
        b.sort();
        assert_eq!(a, b, "RETE and naive hold different match sets");
        a.into_iter().map(|t| t.wmes.to_vec()).collect()
    }
}

/// A rule in a small Soar-like notation: conditions separated by `;`, each
/// `id ^attr value` with optional `+`, prefixed by `-` for a negation; `-{ ... }` wraps a
/// conjunctive negation (conditions inside separated by `,`, nesting with `[ ... ]`).
/// A field is one or more tests separated by `&`: `<x>`, a constant, `state`, `<> <x>`,
/// `< 3`, `<< a b >>`.
fn parse_rule(w: &mut World, text: &str) -> Rule {
    let mut vars: Vec<String> = Vec::new();
    let conds = parse_conds(w, &mut vars, text, ';');
    Rule {
        name: "r".into(),
        conds,
        nvars: vars.len() as u16,
        var_names: vars,
    }
}

fn parse_conds(w: &mut World, vars: &mut Vec<String>, text: &str, sep: char) -> Vec<Cond> {
    split_top(text, sep)
        .into_iter()
        .map(|c| {
            let c = c.trim();
            if let Some(inner) = c.strip_prefix("-{").and_then(|c| c.strip_suffix('}')) {
                Cond::Ncc(parse_conds(w, vars, inner, ','))
            } else if let Some(inner) = c.strip_prefix("-[").and_then(|c| c.strip_suffix(']')) {
                Cond::Ncc(parse_conds(w, vars, inner, '|'))
            } else if let Some(p) = c.strip_prefix('-') {
                Cond::Neg(parse_pattern(w, vars, p))
            } else {
                Cond::Pos(parse_pattern(w, vars, c))
            }
        })
        .collect()
}

/// Split at `sep` outside brackets.
fn split_top(text: &str, sep: char) -> Vec<String> {
    let (mut out, mut cur, mut depth) = (Vec::new(), String::new(), 0);
    for ch in text.chars() {
        match ch {
            '{' | '[' => depth += 1,
            '}' | ']' => depth -= 1,
            _ => {}
        }
        if ch == sep && depth == 0 {
            out.push(std::mem::take(&mut cur));
        } else {
            cur.push(ch);
        }
    }
    if !cur.trim().is_empty() {
        out.push(cur);
    }
    out
}

fn parse_pattern(w: &mut World, vars: &mut Vec<String>, text: &str) -> Pattern {
    let mut text = text.trim().to_string();
    let acceptable = text.ends_with(" +");
    if acceptable {
        text.truncate(text.len() - 2);
    }
    let (id, rest) = text.split_once(" ^").expect("id ^attr value");
    let (attr, value) = rest.split_once(' ').unwrap_or((rest, ""));
    Pattern {
        id: parse_field(w, vars, id),
        attr: parse_field(w, vars, attr),
        value: parse_field(w, vars, value),
        acceptable,
    }
}

fn parse_field(w: &mut World, vars: &mut Vec<String>, text: &str) -> Vec<Test> {
    let mut out = Vec::new();
    for t in text.split('&').map(str::trim).filter(|t| !t.is_empty()) {
        let mut operand = |s: &str| -> Operand {
            if s.starts_with('<') && s.ends_with('>') {
                let v = vars.iter().position(|x| x == s).unwrap_or_else(|| {
                    vars.push(s.to_string());
                    vars.len() - 1
                });
                Operand::Var(v as u16)
            } else {
                Operand::Const(w.sym(s))
            }
        };
        let words: Vec<&str> = t.split_whitespace().collect();
        let rel = |s: &str| match s {
            "<>" => Some(Rel::Ne),
            "<" => Some(Rel::Lt),
            "<=" => Some(Rel::Le),
            ">" => Some(Rel::Gt),
            ">=" => Some(Rel::Ge),
            "<=>" => Some(Rel::SameType),
            _ => None,
        };
        let test = match words.as_slice() {
            ["state"] => Test::Goal,
            ["impasse"] => Test::Impasse,
            ["<<", rest @ .., ">>"] => Test::OneOf(rest.iter().map(|s| w.sym(s)).collect()),
            [r, x] if rel(r).is_some() => Test::Rel(rel(r).unwrap_or(Rel::Ne), operand(x)),
            [x] => Test::Eq(operand(x)),
            _ => panic!("bad test {t}"),
        };
        out.push(test);
    }
    out
}

fn asserts(cs: &[MatchChange]) -> usize {
    cs.iter()
        .filter(|c| matches!(c, MatchChange::Assert { .. }))
        .count()
}

fn retracts(cs: &[MatchChange]) -> usize {
    cs.iter()
        .filter(|c| matches!(c, MatchChange::Retract { .. }))
        .count()
}

#[test]
fn join_node_hashes_on_value_and_retracts_on_removal() {
    let mut w = World::new();
    let r = w.rule("<b> ^on <t>; <t> ^clear yes");
    let on = w.add("B1", "on", "T1");
    let mut clears = Vec::new();
    for i in 2..40 {
        clears.push(w.add(&format!("T{i}"), "clear", "yes"));
    }
    assert!(w.matches(r).is_empty());
    let c1 = w.add("T1", "clear", "yes");
    assert_eq!(w.matches(r), vec![vec![on, c1]]);
    assert_eq!(w.changes().len(), 1);
    w.remove(c1);
    assert!(w.matches(r).is_empty());
    let ch = w.changes();
    assert_eq!((asserts(&ch), retracts(&ch)), (0, 1));
    // Whichever side the join takes first, adding T1's clear WME makes at most the
    // partial match and the instantiation: the other 38 clear WMEs are in other buckets.
    let before = w.rete.stats().counters.left_activations;
    let _c = w.add("T1", "clear", "yes");
    let made = w.rete.stats().counters.left_activations - before;
    assert!(made <= 2, "{made} tokens made");
    assert_eq!(w.matches(r).len(), 1);
}

#[test]
fn join_tests_on_attribute_variables_and_predicates() {
    let mut w = World::new();
    let r = w.rule("<x> ^<a> <v>; <y> ^<a> > <v>");
    let a = w.add("X1", "size", "3");
    let b = w.add("X2", "size", "5");
    let _c = w.add("X3", "weight", "9");
    assert_eq!(w.matches(r), vec![vec![a, b]]);
    let d = w.add("X4", "weight", "10");
    assert_eq!(w.matches(r).len(), 2);
    w.remove(d);
    assert_eq!(w.matches(r).len(), 1);
}

#[test]
fn negative_node_counts_blockers() {
    let mut w = World::new();
    let r = w.rule("<b> ^on <t>; -<t> ^blocked yes");
    let on = w.add("B1", "on", "T1");
    assert_eq!(w.matches(r), vec![vec![on]]);
    let k1 = w.add("T1", "blocked", "yes");
    let k2 = w.add("T1", "blocked", "yes");
    assert!(w.matches(r).is_empty());
    w.remove(k1);
    assert!(w.matches(r).is_empty(), "still blocked by the second WME");
    w.remove(k2);
    assert_eq!(w.matches(r), vec![vec![on]]);
    let ch = w.changes();
    assert_eq!((asserts(&ch), retracts(&ch)), (2, 1));
}

#[test]
fn negation_with_local_variable_and_relation() {
    let mut w = World::new();
    // No other block is taller than <b>.
    let r = w.rule("<b> ^height <h>; -<o> ^height > <h>");
    let b1 = w.add("B1", "height", "3");
    assert_eq!(w.matches(r), vec![vec![b1]]);
    let b2 = w.add("B2", "height", "5");
    assert_eq!(w.matches(r), vec![vec![b2]]);
    w.remove(b2);
    assert_eq!(w.matches(r), vec![vec![b1]]);
}

#[test]
fn ncc_node_blocks_while_its_conjunction_matches() {
    let mut w = World::new();
    // <s> has an ^a <x> for which there is no ^b <y> with <y> ^c <x>.
    let r = w.rule("<s> ^a <x>; -{<s> ^b <y>, <y> ^c <x>}");
    let a = w.add("S1", "a", "1");
    assert_eq!(w.matches(r), vec![vec![a]]);
    let b = w.add("S1", "b", "Y1");
    assert_eq!(w.matches(r).len(), 1, "half the conjunction does not block");
    let c = w.add("Y1", "c", "1");
    assert!(w.matches(r).is_empty());
    let c2 = w.add("Y1", "c", "1");
    w.remove(c);
    assert!(w.matches(r).is_empty(), "the second result still blocks");
    w.remove(b);
    assert_eq!(w.matches(r), vec![vec![a]]);
    w.remove(c2);
    assert_eq!(w.matches(r), vec![vec![a]]);
}

#[test]
fn nested_ncc_with_negation_inside() {
    let mut w = World::new();
    let r = w.rule("<s> ^a <x>; -{<s> ^b <y>, -[<y> ^c <x> | <y> ^d <z>]}");
    let a = w.add("S1", "a", "1");
    let b = w.add("S1", "b", "Y1");
    assert!(
        w.matches(r).is_empty(),
        "Y1 has no c/d pair: the inner negation holds, so the outer blocks"
    );
    let c = w.add("Y1", "c", "1");
    assert!(w.matches(r).is_empty());
    let d = w.add("Y1", "d", "7");
    assert_eq!(w.matches(r), vec![vec![a]]);
    w.remove(c);
    assert!(w.matches(r).is_empty());
    w.remove(d);
    w.remove(b);
    assert_eq!(w.matches(r), vec![vec![a]]);
}

/// Regression: a token freed by a conjunctive negation during a WME's addition must count
/// that WME once at a negative node below, not also on the WME's right activation.
#[test]
fn r_negation_below_ncc_counts_a_wme_once() {
    let mut w = World::new();
    // The last negation mentions <s>, so it is placed below the NCC.
    let r = w.rule("<s> ^a 1; -{<s> ^b <y>, -<y> ^c <any>}; -<q> & <> <s> ^c d");
    let text = w.rete.describe(r, &w.syms);
    let at = |needle: &str| text.find(needle).expect(needle);
    assert!(at("ncc") < at("^c d"), "{text}");
    let _s2 = w.add("S2", "a", "1");
    let _s1 = w.add("S1", "a", "1");
    let _b = w.add("S1", "b", "Y1");
    assert_eq!(
        w.matches(r).len(),
        1,
        "S2 matches; S1 is blocked by its ^b without ^c"
    );
    let cd = w.add("Y1", "c", "d");
    assert!(w.matches(r).is_empty());
    let _ce = w.add("Y1", "c", "e");
    w.remove(cd);
    assert_eq!(
        w.matches(r).len(),
        2,
        "both states match once (Y1 ^c d) is gone"
    );
}

#[test]
fn acceptable_and_goal_tests() {
    let mut w = World::new();
    let r = w.rule("state & <s> ^operator <o> +; <o> ^name << go stop >>");
    let plain = w.add("S1", "operator", "O1");
    let name = w.add("O1", "name", "go");
    assert!(
        w.matches(r).is_empty(),
        "a plain WME does not match an acceptable test"
    );
    let acc = w.add_acc("S1", "operator", "O1", true);
    assert_eq!(w.matches(r), vec![vec![acc, name]]);
    let _x = w.add_acc("X1", "operator", "O1", true);
    assert_eq!(w.matches(r).len(), 1, "X1 is not a state");
    w.remove(plain);
    assert_eq!(w.matches(r).len(), 1);
}

#[test]
fn changes_of_one_call_come_in_canonical_order() {
    let mut w = World::new();
    let r1 = w.rule("<s> ^flag on; <s> ^item <i>");
    let r2 = w.rule("<s> ^item <i>; -<s> ^flag on");
    for i in 0..5 {
        w.add("S1", "item", &format!("I{i}"));
    }
    w.changes();
    let f = w.add("S1", "flag", "on");
    let ch = w.changes();
    assert_eq!(ch.len(), 10);
    let rules: Vec<RuleId> = ch
        .iter()
        .map(|c| match c {
            MatchChange::Assert { rule, .. } | MatchChange::Retract { rule, .. } => *rule,
        })
        .collect();
    assert!(rules[..5].iter().all(|r| *r == r1) && rules[5..].iter().all(|r| *r == r2));
    let tokens: Vec<&Token> = ch
        .iter()
        .map(|c| match c {
            MatchChange::Assert { token, .. } | MatchChange::Retract { token, .. } => token,
        })
        .collect();
    assert!(tokens[..5].is_sorted() && tokens[5..].is_sorted());
    w.remove(f);
    let ch = w.changes();
    assert_eq!((asserts(&ch), retracts(&ch)), (5, 5));
}

#[test]
fn excising_a_production_keeps_shared_nodes_for_the_other() {
    let mut w = World::new();
    let r1 = w.rule("state & <s> ^block <b>; <b> ^color red; <b> ^size <z>");
    let r2 = w.rule("state & <s> ^block <b>; <b> ^color red; -<b> ^size 1");
    let s = w.rule("state & <s> ^block <b>");
    let joins_all = w.rete.stats().joins;
    // r1 has 3 joins, r2 shares its first two, s shares the first.
    assert_eq!(joins_all, 3);
    let blk = w.add("S1", "block", "B1");
    let red = w.add("B1", "color", "red");
    let z = w.add("B1", "size", "2");
    assert_eq!(w.matches(r1), vec![vec![blk, red, z]]);
    assert_eq!(w.matches(r2), vec![vec![blk, red]]);
    w.changes();
    w.excise(r1);
    let ch = w.changes();
    assert_eq!((asserts(&ch), retracts(&ch)), (0, 1));
    assert_eq!(w.rete.stats().joins, 2);
    assert!(w.rete.match_set(r1).is_empty());
    let one = w.add("B1", "size", "1");
    assert!(w.matches(r2).is_empty());
    w.remove(one);
    assert_eq!(w.matches(r2), vec![vec![blk, red]]);
    assert_eq!(w.matches(s), vec![vec![blk]]);
    w.excise(r2);
    w.excise(s);
    let st = w.rete.stats();
    assert_eq!(
        (
            st.joins,
            st.negatives,
            st.pnodes,
            st.tokens,
            st.alpha_memories
        ),
        (0, 0, 0, 0, 0)
    );
}

#[test]
fn adding_a_production_to_a_non_empty_memory_matches_at_once() {
    let mut w = World::new();
    let base = w.rule("state & <s> ^block <b>; <b> ^color <c>");
    for i in 0..6 {
        let b = format!("B{i}");
        w.add("S1", "block", &b);
        w.add(&b, "color", if i % 2 == 0 { "red" } else { "blue" });
        if i < 3 {
            w.add(&b, "on", "T1");
        }
    }
    w.add("T1", "clear", "yes");
    w.changes();
    // Shares the first two joins (their memories are full) and adds new nodes below.
    let r = w.rule("state & <s> ^block <b>; <b> ^color <c>; <b> ^on <t>; -<t> ^clear no");
    let ch = w.changes();
    assert_eq!(asserts(&ch), 3);
    assert_eq!(w.matches(r).len(), 3);
    assert_eq!(w.matches(base).len(), 6);
    // An NCC production added late.
    let n = w.rule("state & <s> ^block <b>; -{<b> ^on <t>, <t> ^clear yes}");
    assert_eq!(w.matches(n).len(), 3);
    let st = w.rete.stats();
    assert_eq!(st.productions, 3);
}

#[test]
fn right_unlinking_keeps_wmes_away_from_empty_memories() {
    let mut w = World::new();
    let _r = w.rule("state & <s> ^item <x>; <x> ^weight <y>");
    for i in 0..50 {
        w.add(&format!("X{i}"), "weight", "3");
    }
    // The weight join's memory is empty (no ^item yet): no right activation reached it.
    assert_eq!(w.rete.stats().counters.right_activations, 0);
    w.add("S1", "item", "X7");
    assert_eq!(w.rete.stats().counters.right_activations, 1);
}

#[test]
fn describe_shows_the_join_order() {
    let mut w = World::new();
    let r = w.rule(
        "state & <s> ^seating <st>; <s> ^guest <g1>; <st> ^name2 <n2>; <g1> ^name <n2>; \
         -<st> ^chosen <g1>",
    );
    let text = w.rete.describe(r, &w.syms);
    let lines: Vec<&str> = text.lines().collect();
    let pos = |needle: &str| lines.iter().position(|l| l.contains(needle)).expect(needle);
    // The name lookup by value comes before the check that <g1> is a guest.
    assert!(pos("^name <n2>") < pos("^guest <g1>"), "{text}");
    assert!(text.contains("hash value=<n2>"), "{text}");
    assert!(
        lines[pos("^chosen")]
            .trim_start()
            .starts_with(|c: char| c.is_ascii_digit())
    );
    assert!(lines[pos("^chosen")].contains("neg"));
    assert!(lines.last().expect("p line").contains(" p "));
    insta::assert_snapshot!(text);
}

/// Emptied memory buckets are kept for their key's return and swept once they outnumber
/// the others: thousands of distinct join keys passing through leave the table small, and
/// matches through kept and swept buckets stay right.
#[test]
fn emptied_buckets_are_reused_then_swept() {
    let mut w = World::new();
    let r = w.rule("<x> ^a <v>; <y> ^b <v>");
    let base = w.rete.stats().beta_buckets;
    let y = w.add("Y1", "b", "7");
    // A key that comes and goes reuses its bucket.
    for _ in 0..3 {
        let x = w.add("X1", "a", "7");
        assert_eq!(w.matches(r), vec![vec![x, y]]);
        w.remove(x);
        assert!(w.matches(r).is_empty());
    }
    // 5,000 distinct keys on both sides, each matched and removed.
    let alpha_base = w.rete.stats().alpha_buckets;
    for k in 100..5100 {
        let x = w.add("X1", "a", &k.to_string());
        let z = w.add("Y2", "b", &k.to_string());
        assert_eq!(w.matches(r), vec![vec![x, z]]);
        w.remove(x);
        w.remove(z);
    }
    w.changes();
    let held = w.rete.stats().beta_buckets;
    assert!(
        held < base + 1100,
        "{held} beta buckets held after 5,000 keys"
    );
    let held = w.rete.stats().alpha_buckets;
    assert!(
        held < alpha_base + 1100,
        "{held} alpha buckets held after 5,000 keys"
    );
    let x = w.add("X1", "a", "7");
    assert_eq!(w.matches(r), vec![vec![x, y]]);
}

/// What two matchers must agree on in a list of changes (each names its matches its own way).
fn content(cs: &[MatchChange]) -> Vec<(bool, RuleId, &Token)> {
    cs.iter().map(|c| c.content()).collect()
}

/// Left unlinking: below `(state <s> ^operator <o>)`, a rule per operator name. Selecting
/// an operator makes a token only at the rules whose name is proposed (their alpha
/// memories hold a WME); a name proposed later fills its rule from the selected operators
/// at once, and one that goes away drops its tokens, with the matches right throughout.
#[test]
fn joins_below_a_first_pattern_hold_tokens_only_while_their_memory_has_wmes() {
    let mut w = World::new();
    let rules: Vec<RuleId> = (0..10)
        .map(|k| w.rule(&format!("state & <s> ^operator <o>; <o> ^name n{k}")))
        .collect();
    w.add("O1", "name", "n3");
    w.changes();
    let before = w.rete.stats().counters.left_activations;
    let op = w.add("S1", "operator", "O1");
    w.changes();
    // The operator's token reaches the n3 rule's join and its production, not the other
    // nine joins.
    assert_eq!(w.rete.stats().counters.left_activations - before, 2);
    assert_eq!(w.matches(rules[3]).len(), 1);
    // n5 is proposed for O1 while O1 is selected: its join is filled from above.
    let n5 = w.add("O1", "name", "n5");
    assert_eq!(w.changes().len(), 1);
    assert_eq!(w.matches(rules[5]), vec![vec![op, n5]]);
    assert_eq!(w.rete.stats().counters.left_relinks, 2);
    // It goes away again: the match with it, and its join keeps no token.
    w.remove(n5);
    assert_eq!(w.changes().len(), 1);
    assert!(w.matches(rules[5]).is_empty());
    let live = w.rete.stats().tokens;
    w.remove(op);
    w.changes();
    assert!(w.rete.stats().tokens < live);
    assert!(rules.iter().all(|&r| w.matches(r).is_empty()));
}

#[test]
fn an_alpha_memory_is_hashed_only_once_lookups_pass_over_enough_of_it() {
    // `(<o> ^val <v>)` is joined on its identifier. A hundred WMEs go into its memory while
    // nothing looks them up: it stays one list, one entry per WME (filing each under its
    // identifier as well would be a second). Lookups then pass over the whole list each,
    // until it is hashed: from then on each WME has an entry in the hashed index too, and
    // a lookup meets its own bucket only.
    let mut w = World::new();
    let r = w.rule("<s> ^ptr <o>; <o> ^val <v>");
    let vals: Vec<WmeId> = (1..=100)
        .map(|i| w.add(&format!("O{i}"), "val", &i.to_string()))
        .collect();
    assert_eq!(
        w.rete.stats().alpha_entries,
        100,
        "no lookup yet: a plain list"
    );
    let mut ptrs = Vec::new();
    for i in 1..=20 {
        ptrs.push(w.add("S1", "ptr", &format!("O{i}")));
        assert_eq!(w.matches(r).len(), i, "each pointer finds its value");
    }
    // 20 pointer WMEs, 100 value WMEs in the list and 100 more in the hashed index.
    assert_eq!(
        w.rete.stats().alpha_entries,
        220,
        "hashed after enough lookups"
    );
    assert_eq!(
        w.matches(r),
        (0..20).map(|i| vec![ptrs[i], vals[i]]).collect::<Vec<_>>()
    );
    // Hashed for good: a lookup now makes only its own match.
    let before = w.rete.stats().counters.left_activations;
    w.add("S1", "ptr", "O50");
    assert_eq!(w.rete.stats().counters.left_activations - before, 2);
    assert_eq!(w.matches(r).len(), 21);
}
