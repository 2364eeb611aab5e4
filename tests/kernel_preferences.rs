//! Soar's preference semantics, one rule at a time: each test proposes a few operators on
//! the top state, adds the preferences under test, runs one decision and asserts what Soar
//! decides there — the operator selected, or the impasse and its substate's WMEs.

use cognicell::kernel::Agent;

/// Proposals (one acceptable preference per named operator) plus `rules`.
fn text(ops: &[&str], rules: &str) -> String {
    let mut s = String::new();
    for op in ops {
        s.push_str(&format!(
            "sp {{propose*{op}\n (state <s> ^superstate nil)\n-->\n (<s> ^operator <o> +)\n (<o> ^name {op})}}\n"
        ));
    }
    s.push_str(rules);
    s
}

/// A preference rule on the operators named `a` (and `b`): `pref` is the RHS preference,
/// with `<a>` and `<b>` bound to those operators.
fn pref2(name: &str, a: &str, b: &str, pref: &str) -> String {
    format!(
        "sp {{pref*{name}\n (state <s> ^operator <a> + ^operator <b> +)\n (<a> ^name {a})\n (<b> ^name {b})\n-->\n (<s> ^operator {pref})}}\n"
    )
}

fn pref1(name: &str, a: &str, pref: &str) -> String {
    format!(
        "sp {{pref*{name}\n (state <s> ^operator <a> +)\n (<a> ^name {a})\n-->\n (<s> ^operator {pref})}}\n"
    )
}

#[derive(Debug, PartialEq, Eq)]
enum Outcome {
    /// The top state's selected operator, by name.
    Selected(String),
    /// An impasse: its kind and the substate's WMEs (as `^attr value`, sorted).
    Impasse(String, Vec<String>),
}

fn agent(ops: &[&str], rules: &str, seed: u64) -> Agent {
    let mut a = Agent::new(seed);
    let diags = a.load_text(&text(ops, rules));
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    a
}

/// Run one decision and say what it decided.
fn decide(ops: &[&str], rules: &str, seed: u64) -> Outcome {
    let mut a = agent(ops, rules, seed);
    a.run(Some(1));
    outcome(&a)
}

fn outcome(a: &Agent) -> Outcome {
    let stack = a.goal_stack();
    if stack.len() > 1 {
        let sub = stack[1];
        let mut wmes: Vec<String> = a
            .children(sub)
            .into_iter()
            .map(|(_, _, w)| {
                let t = a.wme_text(w);
                // `(S2 ^impasse tie)` -> `^impasse tie`
                t.trim_end_matches(')')
                    .split_once(' ')
                    .map(|(_, r)| r.to_string())
                    .unwrap_or(t)
            })
            .collect();
        wmes.sort();
        let kind = wmes
            .iter()
            .find_map(|w| w.strip_prefix("^impasse ").map(str::to_string))
            .unwrap_or_default();
        return Outcome::Impasse(kind, wmes);
    }
    let op = a.selected_operator(1).expect("an operator is selected");
    Outcome::Selected(a.operator_name(op).expect("operator has a name"))
}

fn selected(o: &Outcome) -> &str {
    match o {
        Outcome::Selected(s) => s,
        Outcome::Impasse(k, w) => panic!("expected a selection, got a {k} impasse: {w:?}"),
    }
}

fn impasse(o: &Outcome) -> &str {
    match o {
        Outcome::Impasse(k, _) => k,
        Outcome::Selected(s) => panic!("expected an impasse, got {s} selected"),
    }
}

fn has(o: &Outcome, wme: &str) -> bool {
    matches!(o, Outcome::Impasse(_, w) if w.iter().any(|x| x == wme))
}

#[test]
fn one_acceptable_operator_is_selected() {
    assert_eq!(selected(&decide(&["a"], "", 1)), "a");
}

/// The substate's full WME set per impasse kind is `tests/kernel_impasses.rs`'s job; here
/// only what the preferences decide.
#[test]
fn two_acceptables_without_other_preferences_tie() {
    let o = decide(&["a", "b"], "", 1);
    assert_eq!(impasse(&o), "tie");
    assert!(has(&o, "^item-count 2"), "{o:?}");
}

#[test]
fn require_wins_over_better_preferences_for_others() {
    let rules = pref1("req", "b", "<a> !") + &pref2("better", "a", "b", "<a> > <b>");
    assert_eq!(selected(&decide(&["a", "b", "c"], &rules, 1)), "b");
}

#[test]
fn two_requires_are_a_constraint_failure() {
    let rules = pref1("req-a", "a", "<a> !") + &pref1("req-b", "b", "<a> !");
    let o = decide(&["a", "b"], &rules, 1);
    assert_eq!(impasse(&o), "constraint-failure");
    // Soar 9.6's own impasse test expects `^choices none` here.
    assert!(has(&o, "^choices none"), "{o:?}");
    assert!(has(&o, "^attribute operator"), "{o:?}");
}

#[test]
fn require_and_prohibit_of_one_operator_is_a_constraint_failure() {
    let rules = pref1("req", "a", "<a> !") + &pref1("proh", "a", "<a> ~");
    assert_eq!(
        impasse(&decide(&["a", "b"], &rules, 1)),
        "constraint-failure"
    );
}

#[test]
fn prohibit_removes_a_candidate() {
    let rules = pref1("proh", "a", "<a> ~");
    assert_eq!(selected(&decide(&["a", "b"], &rules, 1)), "b");
}

#[test]
fn reject_removes_a_candidate() {
    let rules = pref1("rej", "b", "<a> -");
    assert_eq!(selected(&decide(&["a", "b"], &rules, 1)), "a");
}

#[test]
fn rejecting_every_candidate_is_a_state_no_change() {
    let rules = pref1("rej-a", "a", "<a> -") + &pref1("rej-b", "b", "<a> -");
    let o = decide(&["a", "b"], &rules, 1);
    assert_eq!(impasse(&o), "no-change");
    assert!(has(&o, "^attribute state"), "{o:?}");
    assert!(has(&o, "^choices none"), "{o:?}");
}

#[test]
fn better_picks_the_dominant_candidate() {
    let rules = pref2("ab", "a", "b", "<a> > <b>") + &pref2("bc", "b", "c", "<a> > <b>");
    assert_eq!(selected(&decide(&["a", "b", "c"], &rules, 1)), "a");
}

#[test]
fn worse_is_the_mirror_of_better() {
    let rules = pref2("ab", "a", "b", "<a> < <b>");
    assert_eq!(selected(&decide(&["a", "b"], &rules, 1)), "b");
}

#[test]
fn a_better_worse_cycle_is_a_conflict() {
    let rules = pref2("ab", "a", "b", "<a> > <b>") + &pref2("ba", "b", "a", "<a> > <b>");
    let o = decide(&["a", "b"], &rules, 1);
    assert_eq!(impasse(&o), "conflict");
    assert!(has(&o, "^choices multiple"), "{o:?}");
}

#[test]
fn best_is_chosen_over_the_rest() {
    let rules = pref1("best", "c", "<a> >");
    assert_eq!(selected(&decide(&["a", "b", "c"], &rules, 1)), "c");
}

#[test]
fn worst_is_avoided() {
    let rules = pref1("worst-a", "a", "<a> <") + &pref1("worst-b", "b", "<a> <");
    assert_eq!(selected(&decide(&["a", "b", "c"], &rules, 1)), "c");
}

#[test]
fn better_is_applied_before_best() {
    // b is best, but a is better than b: Soar's order (better/worse before best) keeps a.
    let rules = pref1("best-b", "b", "<a> >") + &pref2("ab", "a", "b", "<a> > <b>");
    assert_eq!(selected(&decide(&["a", "b"], &rules, 1)), "a");
}

#[test]
fn unary_indifferent_candidates_are_chosen_among_without_a_tie() {
    let rules = pref1("ia", "a", "<a> =") + &pref1("ib", "b", "<a> =");
    let name = selected(&decide(&["a", "b"], &rules, 1)).to_string();
    assert!(name == "a" || name == "b", "{name}");
}

#[test]
fn one_indifferent_and_one_plain_candidate_tie() {
    let rules = pref1("ia", "a", "<a> =");
    assert_eq!(impasse(&decide(&["a", "b"], &rules, 1)), "tie");
}

#[test]
fn binary_indifference_between_the_pair_removes_the_tie() {
    let rules = pref2("ab", "a", "b", "<a> = <b>");
    let name = selected(&decide(&["a", "b"], &rules, 1)).to_string();
    assert!(name == "a" || name == "b", "{name}");
}

/// Numeric preferences: `values` per operator, several rules per operator sum (or average).
fn numeric(values: &[(&str, f64)], policy: &str) -> String {
    let mut r = format!("indifferent-selection {policy}\n");
    for (i, (op, v)) in values.iter().enumerate() {
        r.push_str(&pref1(&format!("num{i}"), op, &format!("<a> = {v}")));
    }
    r
}

#[test]
fn numeric_values_sum_per_operator_under_epsilon_greedy_with_epsilon_zero() {
    // a: 2 + 4 = 6 beats b: 5 when summed.
    let rules = numeric(
        &[("a", 2.0), ("a", 4.0), ("b", 5.0)],
        "--epsilon-greedy --epsilon 0",
    );
    for seed in 1..=5 {
        assert_eq!(selected(&decide(&["a", "b"], &rules, seed)), "a");
    }
}

#[test]
fn numeric_values_average_per_operator_in_avg_mode() {
    // a: (2 + 4) / 2 = 3 loses to b: 5 when averaged.
    let rules = numeric(
        &[("a", 2.0), ("a", 4.0), ("b", 5.0)],
        "--epsilon-greedy --epsilon 0 --numeric-indifferent-mode avg",
    );
    for seed in 1..=5 {
        assert_eq!(selected(&decide(&["a", "b"], &rules, seed)), "b");
    }
}

#[test]
fn a_duplicate_rule_adds_no_second_numeric_value() {
    // Two rules giving `a` 3 with the same conditions and actions are one production to
    // Soar: it ignores the second ("Ignoring pref*num1 because it is a duplicate of
    // pref*num0"), so a has 3, not 6, and b's 5 wins (Soar 9.6 selects b here).
    let rules = numeric(
        &[("a", 3.0), ("a", 3.0), ("b", 5.0)],
        "--epsilon-greedy --epsilon 0",
    );
    let mut a = Agent::new(1);
    let loaded =
        cognicell::lang::load::load_str("<test>", &text(&["a", "b"], &rules), &Default::default());
    let (sum, refused) = a.load(&loaded);
    assert!(refused.is_empty(), "{refused:?}");
    let ignored: Vec<&str> = sum.ignored.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        ignored,
        ["Ignoring pref*num1 because it is a duplicate of pref*num0"]
    );
    assert!(a.production("pref*num1").is_none());
    for seed in 1..=5 {
        assert_eq!(selected(&decide(&["a", "b"], &rules, seed)), "b");
    }
}

/// How often each operator is chosen over `n` seeds.
fn tally(ops: &[&str], rules: &str, n: u64) -> std::collections::BTreeMap<String, u64> {
    let mut t = std::collections::BTreeMap::new();
    for seed in 1..=n {
        *t.entry(selected(&decide(ops, rules, seed)).to_string())
            .or_default() += 1;
    }
    t
}

#[test]
fn first_and_last_are_deterministic_and_opposite() {
    let vals = [("a", 1.0), ("b", 1.0), ("c", 1.0)];
    let first = tally(&["a", "b", "c"], &numeric(&vals, "--first"), 10);
    let last = tally(&["a", "b", "c"], &numeric(&vals, "--last"), 10);
    assert_eq!(first.len(), 1, "{first:?}");
    assert_eq!(last.len(), 1, "{last:?}");
    assert_ne!(first.keys().next(), last.keys().next());
}

#[test]
fn softmax_never_picks_a_zero_valued_operator_next_to_a_positive_one() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 2.0), ("b", 0.0)], "--softmax"),
        40,
    );
    assert_eq!(t.get("a"), Some(&40), "{t:?}");
}

#[test]
fn softmax_is_proportional_to_positive_values() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 3.0), ("b", 1.0)], "--softmax"),
        400,
    );
    let a = *t.get("a").unwrap_or(&0) as f64 / 400.0;
    // Expected 0.75; 400 draws put a binomial's 4-sigma band at about +-0.09.
    assert!((a - 0.75).abs() < 0.09, "{t:?}");
}

#[test]
fn boltzmann_at_low_temperature_picks_the_highest_value() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 1.0), ("b", 2.0)], "--boltzmann --temperature 0.01"),
        40,
    );
    assert_eq!(t.get("b"), Some(&40), "{t:?}");
}

#[test]
fn boltzmann_at_high_temperature_picks_both() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 1.0), ("b", 2.0)], "--boltzmann --temperature 1000"),
        100,
    );
    assert_eq!(t.len(), 2, "{t:?}");
}

#[test]
fn epsilon_greedy_with_epsilon_one_explores_uniformly() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 1.0), ("b", 9.0)], "--epsilon-greedy --epsilon 1"),
        400,
    );
    let a = *t.get("a").unwrap_or(&0) as f64 / 400.0;
    assert!((a - 0.5).abs() < 0.1, "{t:?}");
}

#[test]
fn random_uniform_ignores_values() {
    let t = tally(
        &["a", "b"],
        &numeric(&[("a", 1.0), ("b", 100.0)], "--random"),
        400,
    );
    let a = *t.get("a").unwrap_or(&0) as f64 / 400.0;
    assert!((a - 0.5).abs() < 0.1, "{t:?}");
}

#[test]
fn the_same_seed_gives_the_same_choice() {
    let rules = numeric(&[("a", 1.0), ("b", 1.0), ("c", 1.0)], "--softmax");
    for seed in 1..=20 {
        assert_eq!(
            decide(&["a", "b", "c"], &rules, seed),
            decide(&["a", "b", "c"], &rules, seed)
        );
    }
}

#[test]
fn a_selected_operator_stays_until_it_is_rejected() {
    // Decision 1 selects a (best); the apply phase rejects it, so decision 2 must change.
    let rules = pref1("best", "a", "<a> >")
        + "sp {reject*a\n (state <s> ^operator <o>)\n (<o> ^name a)\n-->\n (<s> ^operator <o> -)}\n";
    let mut ag = agent(&["a", "b"], &rules, 1);
    ag.run(Some(1));
    assert_eq!(selected(&outcome(&ag)), "a");
    ag.run(Some(1));
    assert_eq!(selected(&outcome(&ag)), "b");
}
