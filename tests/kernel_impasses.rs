//! Impasses and the goal dependency set on small agents written for these tests. The
//! expected substate WMEs are what Soar 9.6 prints for the same agents (`print S2` after
//! the first decision), identifiers included: the kernel names them as Soar does.

use cognicell::kernel::{Agent, StopReason};
use cognicell::lang::load::{LoadOptions, load_str};
use cognicell::wm::Symbol;

fn agent(src: &str) -> Agent {
    let loaded = load_str("test.soar", src, &LoadOptions::default());
    assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
    let mut a = Agent::new(1);
    let (_, problems) = a.load(&loaded);
    assert!(problems.is_empty(), "{problems:?}");
    a.tracer.watch = 1;
    a.tracer.capture();
    a
}

/// A state's WMEs as Soar prints them: `attr value`, sorted.
fn wmes_of(a: &Agent, s: Symbol) -> Vec<String> {
    let mut v: Vec<String> = a
        .children(s)
        .into_iter()
        .map(|(attr, value, _)| format!("{} {}", a.syms.display(attr), a.syms.display(value)))
        .collect();
    v.sort();
    v
}

/// The trace of `src` run for `decisions` decisions at watch level `watch`.
fn traced(src: &str, watch: u8, decisions: u64) -> String {
    let mut a = agent(src);
    a.tracer.watch = watch;
    a.run(Some(decisions));
    a.tracer.take_captured()
}

fn substate_after(src: &str, decisions: u64) -> (Agent, Vec<String>, String) {
    let mut a = agent(src);
    let r = a.run(Some(decisions));
    assert_eq!(r, StopReason::DecisionLimit);
    let trace = a.tracer.take_captured();
    let stack = a.goal_stack();
    assert_eq!(stack.len(), 2, "{trace}");
    let w = wmes_of(&a, stack[1]);
    (a, w, trace)
}

fn expect(got: &[String], want: &[&str]) {
    let mut want: Vec<String> = want.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(got, want.as_slice());
}

const TWO: &str = "
sp {test*a
   (state <s> ^superstate nil)
-->
   (<s> ^operator <o> +)
   (<o> ^name a)}
sp {test*b
   (state <s> ^superstate nil)
-->
   (<s> ^operator <o> +)
   (<o> ^name b)}
";

#[test]
fn tie_substate_has_items_counts_and_non_numeric_items() {
    let src = format!(
        "{TWO}
sp {{test*c
   (state <s> ^superstate nil)
-->
   (<s> ^operator <o> + = 0.5)
   (<o> ^name c)}}"
    );
    let (a, w, trace) = substate_after(&src, 1);
    assert!(
        trace.contains("     1:    ==>S: S2 (operator tie)"),
        "{trace}"
    );
    expect(
        &w,
        &[
            "attribute operator",
            "choices multiple",
            "epmem E2",
            "impasse tie",
            "item O1",
            "item O2",
            "item O3",
            "item-count 3",
            "non-numeric O2",
            "non-numeric O3",
            "non-numeric-count 2",
            "quiescence t",
            "reward-link R4",
            "smem L2",
            "superstate S1",
            "type state",
        ],
    );
    // O1 is the operator with the numeric preference.
    let s2 = a.goal_stack()[1];
    let o1 = a
        .children(s2)
        .into_iter()
        .map(|(_, v, _)| v)
        .find(|v| a.syms.display(*v).to_string() == "O1")
        .expect("O1");
    assert_eq!(a.operator_name(o1).as_deref(), Some("c"));
}

#[test]
fn conflict_substate_lists_the_conflicting_operators() {
    let src = format!(
        "{TWO}
sp {{test*a-better
   (state <s> ^operator <x> + <y> +)
   (<x> ^name a)
   (<y> ^name b)
-->
   (<s> ^operator <x> > <y>)}}
sp {{test*b-better
   (state <s> ^operator <x> + <y> +)
   (<x> ^name a)
   (<y> ^name b)
-->
   (<s> ^operator <y> > <x>)}}"
    );
    let (_, w, trace) = substate_after(&src, 1);
    assert!(trace.contains("==>S: S2 (operator conflict)"), "{trace}");
    expect(
        &w,
        &[
            "attribute operator",
            "choices multiple",
            "epmem E2",
            "impasse conflict",
            "item O1",
            "item O2",
            "item-count 2",
            "non-numeric O1",
            "non-numeric O2",
            "non-numeric-count 2",
            "quiescence t",
            "reward-link R4",
            "smem L2",
            "superstate S1",
            "type state",
        ],
    );
}

#[test]
fn constraint_failure_substate_has_no_choices() {
    let src = TWO.replace("^operator <o> +", "^operator <o> !");
    let (_, w, trace) = substate_after(&src, 1);
    assert!(
        trace.contains("==>S: S2 (operator constraint-failure)"),
        "{trace}"
    );
    expect(
        &w,
        &[
            "attribute operator",
            "choices none",
            "epmem E2",
            "impasse constraint-failure",
            "item O1",
            "item O2",
            "item-count 2",
            "non-numeric O1",
            "non-numeric O2",
            "non-numeric-count 2",
            "quiescence t",
            "reward-link R4",
            "smem L2",
            "superstate S1",
            "type state",
        ],
    );
}

#[test]
fn state_no_change_substate_has_no_items() {
    let src = "
sp {test*elaborate
   (state <s> ^superstate nil)
-->
   (<s> ^foo bar)}";
    let (_, w, trace) = substate_after(src, 1);
    assert!(
        trace.contains("     1:    ==>S: S2 (state no-change)"),
        "{trace}"
    );
    expect(
        &w,
        &[
            "attribute state",
            "choices none",
            "epmem E2",
            "impasse no-change",
            "quiescence t",
            "reward-link R4",
            "smem L2",
            "superstate S1",
            "type state",
        ],
    );
}

#[test]
fn operator_no_change_substate_names_the_operator_attribute() {
    let src = "
sp {test*a
   (state <s> ^superstate nil)
-->
   (<s> ^operator <o> +)
   (<o> ^name a)}";
    let (_, w, trace) = substate_after(src, 2);
    assert!(trace.contains("     1:    O: O1 (a)"), "{trace}");
    assert!(
        trace.contains("     2:    ==>S: S2 (operator no-change)"),
        "{trace}"
    );
    expect(
        &w,
        &[
            "attribute operator",
            "choices none",
            "epmem E2",
            "impasse no-change",
            "quiescence t",
            "reward-link R4",
            "smem L2",
            "superstate S1",
            "type state",
        ],
    );
}

#[test]
fn an_unchanged_impasse_keeps_its_substate() {
    // The tie persists: S2 stays (Soar does not make it again); having no operator, S2
    // gets a state no-change below it each decision, as in Soar.
    let (mut a, _, _) = substate_after(TWO, 1);
    let s2 = a.goal_stack()[1];
    a.run(Some(3));
    let trace = a.tracer.take_captured();
    let stack = a.goal_stack();
    assert_eq!(stack.len(), 5, "{trace}");
    assert_eq!(stack[1], s2);
    assert!(
        trace.contains("     4:             ==>S: S5 (state no-change)"),
        "{trace}"
    );
}

/// The substate makes two o-supported WMEs, the first depending on `^a`, the second on
/// `^b` of the top state; its last operator removes `^b` or `^a` (`TRIGGER`).
const GDS: &str = "
sp {test*propose*init
   (state <s> ^superstate nil -^init)
-->
   (<s> ^operator.name init)}
sp {test*apply*init
   (state <s> ^operator.name init)
-->
   (<s> ^a 1 ^b 1 ^init done)}
sp {test*propose*sub
   (state <s> ^init done)
-->
   (<s> ^operator.name sub)}
sp {test*propose*first
   (state <s> ^superstate <ss> -^first)
   (<ss> ^operator.name sub ^a 1)
-->
   (<s> ^operator.name first)}
sp {test*apply*first
   (state <s> ^operator.name first ^superstate.a 1)
-->
   (<s> ^first t)}
sp {test*propose*second
   (state <s> ^superstate <ss> ^first -^second)
   (<ss> ^operator.name sub ^b 1)
-->
   (<s> ^operator.name second)}
sp {test*apply*second
   (state <s> ^operator.name second ^superstate.b 1)
-->
   (<s> ^second t)}
sp {test*propose*trigger
   (state <s> ^superstate <ss> ^second)
   (<ss> ^operator.name sub)
-->
   (<s> ^operator.name trigger)}
sp {test*apply*trigger
   (state <s> ^operator.name trigger ^superstate <ss>)
   (<ss> ^TRIGGER 1)
-->
   (<ss> ^TRIGGER 1 - ^TRIGGER 2)}
";

#[test]
fn goal_dependency_set_removes_the_substate_when_a_dependency_goes() {
    let mut a = agent(&GDS.replace("TRIGGER", "a"));
    a.run(Some(7));
    let trace = a.tracer.take_captured();
    // `^a 1` was in S2's dependency set: S2 went in decision 6's apply phase, and the
    // still-selected `sub` gets a new operator no-change substate.
    assert!(trace.contains("     6:       O: O5 (trigger)"), "{trace}");
    assert!(
        trace.contains("     7:    ==>S: S3 (operator no-change)"),
        "{trace}"
    );
    let stack = a.goal_stack();
    assert_eq!(stack.len(), 2, "{trace}");
    assert_eq!(a.syms.display(stack[1]).to_string(), "S3");
}

#[test]
fn goal_dependency_set_is_made_by_the_first_o_supported_wme_only() {
    // As in Soar 9.6: the set is elaborated when the state's first o-supported WME
    // appears; `^second` depends on `^b`, which is therefore not in it, and S2 survives
    // the removal of `^b` (Soar prints "still there: S2" here too).
    let src = GDS.replace("TRIGGER", "b")
        + "
sp {test*report
   (state <s> ^superstate <ss>)
   (<ss> ^b 2)
-->
   (write |still there: | <s>)
   (halt)}";
    let mut a = agent(&src);
    let r = a.run(Some(20));
    let trace = a.tracer.take_captured();
    assert_eq!(r, StopReason::Halted, "{trace}");
    assert!(trace.contains("still there: S2"), "{trace}");
    assert_eq!(a.stats.decisions, 6, "{trace}");
}

#[test]
fn a_result_brings_its_substructure_and_outlives_the_substate() {
    // The structure is made in the substate by one operator and returned by another:
    // the whole of it becomes a result (Soar's transitive closure), o-supported because
    // the justification tests the top state's operator. Soar: 5 decisions, `result T1`.
    let mut a = agent(
        r#"sp {test*propose*build
   (state <s> ^superstate nil -^result)
-->
   (<s> ^operator.name build)}
sp {test*elaborate*name
   (state <s> ^superstate.operator.name <n>)
-->
   (<s> ^name <n>)}
sp {test*propose*make
   (state <s> ^name build -^tmp)
-->
   (<s> ^operator.name make)}
sp {test*apply*make
   (state <s> ^operator.name make)
-->
   (<s> ^tmp <t>)
   (<t> ^v 1 ^part <p>)
   (<p> ^w 2)}
sp {test*propose*return
   (state <s> ^name build ^tmp)
-->
   (<s> ^operator.name return)}
sp {test*apply*return
   (state <s> ^operator.name return ^tmp <t> ^superstate <ss>)
-->
   (<ss> ^result <t>)}
sp {test*propose*check
   (state <s> ^superstate nil ^result <r>)
   (<r> ^v 1 ^part.w 2)
-->
   (<s> ^operator.name check)}
sp {test*apply*check
   (state <s> ^operator.name check ^result <r>)
-->
   (write |result | <r>)
   (halt)}
"#,
    );
    let r = a.run(Some(20));
    let trace = a.tracer.take_captured();
    assert_eq!(r, StopReason::Halted, "{trace}");
    assert_eq!(a.stats.decisions, 5, "{trace}");
    assert!(trace.contains("     5:    O: O4 (check)"), "{trace}");
    assert!(trace.contains("result T1"), "{trace}");
    assert_eq!(a.goal_stack().len(), 1);
}

#[test]
fn an_i_supported_result_goes_with_its_grounds() {
    // A state no-change substate derives `^y` from the top state's `^x`: no operator in
    // the grounds, so the justification is i-supported; it outlives the substate but not
    // `^x 1`. Soar ends with `^x 2 ^y 2` on S1 after 8 decisions.
    let mut a = agent(
        r#"sp {test*propose*init
   (state <s> ^superstate nil -^x)
-->
   (<s> ^operator.name init)}
sp {test*apply*init
   (state <s> ^operator.name init)
-->
   (<s> ^x 1)}
sp {test*elaborate*y
   (state <s> ^superstate <ss>)
   (<ss> ^x <v>)
-->
   (<ss> ^y <v>)}
sp {test*propose*drop
   (state <s> ^superstate nil ^y 1)
-->
   (<s> ^operator.name drop)}
sp {test*apply*drop
   (state <s> ^operator.name drop)
-->
   (<s> ^x 1 - ^x 2)}
"#,
    );
    a.run(Some(8));
    let trace = a.tracer.take_captured();
    assert!(trace.contains("     3:    O: O2 (drop)"), "{trace}");
    let top = wmes_of(&a, a.top_state());
    assert!(top.contains(&"x 2".to_string()), "{top:?}");
    assert!(top.contains(&"y 2".to_string()), "{top:?}");
    assert!(!top.contains(&"y 1".to_string()), "{top:?}");
}

#[test]
fn a_disconnected_structure_is_garbage_collected() {
    // `(S1 ^thing T1)` goes; T1's structure, cycle included, goes with it.
    let mut a = agent(
        "
sp {test*propose*make
   (state <s> ^superstate nil -^made)
-->
   (<s> ^operator.name make)}
sp {test*apply*make
   (state <s> ^operator.name make)
-->
   (<s> ^made yes ^thing <t>)
   (<t> ^a 1 ^sub <u>)
   (<u> ^b 2 ^back <t>)}
sp {test*propose*drop
   (state <s> ^thing <t>)
-->
   (<s> ^operator.name drop)}
sp {test*apply*drop
   (state <s> ^operator.name drop ^thing <t>)
-->
   (<s> ^thing <t> -)}",
    );
    a.run(Some(2));
    let id_of = |a: &Agent, name: &str| {
        a.wm.iter()
            .find(|(_, w)| a.syms.display(w.id).to_string() == name)
            .is_some()
    };
    assert!(id_of(&a, "T1") && id_of(&a, "U1"));
    a.run(Some(2));
    let trace = a.tracer.take_captured();
    assert!(trace.contains("     2:    O: O2 (drop)"), "{trace}");
    assert!(!id_of(&a, "T1") && !id_of(&a, "U1"), "{trace}");
    let linked = a.wm.iter().any(|(_, w)| {
        let v = a.syms.display(w.value).to_string();
        v == "T1" || v == "U1"
    });
    assert!(!linked, "{trace}");
}

#[test]
fn a_justification_retracts_when_its_negated_condition_appears() {
    // `^y 1` is derived under `-^stop`; the operator it proposes adds `^stop`, and the
    // result goes (Soar: S1 ends with `^stop yes ^x 1`, no `^y`).
    let mut a = agent(
        r#"sp {test*propose*init
   (state <s> ^superstate nil -^x)
-->
   (<s> ^operator.name init)}
sp {test*apply*init
   (state <s> ^operator.name init)
-->
   (<s> ^x 1)}
sp {test*elaborate*y
   (state <s> ^superstate <ss>)
   (<ss> ^x 1 -^stop)
-->
   (<ss> ^y 1)}
sp {test*propose*stopper
   (state <s> ^superstate nil ^y 1)
-->
   (<s> ^operator.name stopper)}
sp {test*apply*stopper
   (state <s> ^operator.name stopper)
-->
   (<s> ^stop yes)}
"#,
    );
    a.run(Some(5));
    let trace = a.tracer.take_captured();
    assert!(trace.contains("     3:    O: O2 (stopper)"), "{trace}");
    assert!(
        trace.contains("     4:    ==>S: S3 (state no-change)"),
        "{trace}"
    );
    let top = wmes_of(&a, a.top_state());
    assert!(top.contains(&"stop yes".to_string()), "{top:?}");
    assert!(!top.iter().any(|w| w.starts_with("y ")), "{top:?}");
}

/// A state no-change substate derives `^result` under a negated condition `NEG`.
const NEG: &str = r#"sp {init
(state <s> ^superstate nil -^a)
-->
(<s> ^operator <o> +)
(<o> ^name init)}
sp {apply*init
(state <s> ^operator.name init)
-->
(<s> ^a <a> ^x <a>)}
sp {elab
(state <s> ^superstate <ss>)
(<ss> ^a <a> NEG)
-->
(<ss> ^result yes)}
sp {propose*go
(state <s> ^superstate nil ^result yes)
-->
(<s> ^operator <o> +)
(<o> ^name go)}
sp {apply*go
(state <s> ^operator.name go)
-->
(write (crlf) |go|)}
"#;

#[test]
fn justification_negations_lose_relational_tests_on_variables_as_in_soar() {
    // Soar 9.6 copies `-^x { <> <a> }` into the justification without its test, so the
    // justification does not match while `^x` exists and the i-supported result is not
    // kept: `go` is never selected. With a test on a constant it is kept.
    for (neg, go) in [
        ("-^x {<> <a>}", false),
        ("-^x 5", true),
        ("-^y {<> <a>}", true),
    ] {
        let mut a = agent(&NEG.replace("NEG", neg));
        a.run(Some(4));
        let trace = a.tracer.take_captured();
        assert_eq!(trace.contains("O: O2 (go)"), go, "{neg}: {trace}");
    }
}

/// Two tied operators, each made best by a rule in the tie substate; the rule for `a`
/// tests `^item-count`, a WME the architecture makes anew every decision while the tie
/// lasts, so it fires again each decision and returns the same result.
const REDERIVED: &str = "
sp {propose*a (state <s> ^superstate nil) --> (<s> ^operator <o> +) (<o> ^name a)}
sp {propose*b (state <s> ^superstate nil) --> (<s> ^operator <o> +) (<o> ^name b)}
sp {tie*best*a
   (state <s> ^impasse tie ^item-count 2 ^superstate <ss> ^item <i>)
   (<i> ^name a)
-->
   (<ss> ^operator <i> >)}
sp {tie*best*b
   (state <s> ^impasse tie ^superstate <ss> ^item <i>)
   (<i> ^name b)
-->
   (<ss> ^operator <i> >)}
";

#[test]
fn a_tie_keeps_its_items_and_makes_its_counts_anew_each_decision() {
    // Soar 9.6's watch-4 lines on REDERIVED, in its order: the tie's WMEs are (32, 33:
    // ^item), (34: ^item-count), (35, 36: ^non-numeric), (37: ^non-numeric-count), handed
    // to the matcher (and printed) newest first; each later decision makes the two counts
    // anew (38 and 39 at the second, 54 and 55 at the third) and keeps the others.
    let trace = traced(REDERIVED, 4, 3);
    let tie: Vec<&str> = trace
        .lines()
        .filter(|l| l.contains(" S2 ^item") || l.contains(" S2 ^non-numeric"))
        .collect();
    assert_eq!(
        tie,
        [
            "=>WM: (37: S2 ^non-numeric-count 2)",
            "=>WM: (36: S2 ^non-numeric O1)",
            "=>WM: (35: S2 ^non-numeric O2)",
            "=>WM: (34: S2 ^item-count 2)",
            "=>WM: (33: S2 ^item O1)",
            "=>WM: (32: S2 ^item O2)",
            "=>WM: (39: S2 ^non-numeric-count 2)",
            "=>WM: (38: S2 ^item-count 2)",
            "<=WM: (37: S2 ^non-numeric-count 2)",
            "<=WM: (34: S2 ^item-count 2)",
            "=>WM: (55: S2 ^non-numeric-count 2)",
            "=>WM: (54: S2 ^item-count 2)",
            "<=WM: (39: S2 ^non-numeric-count 2)",
            "<=WM: (38: S2 ^item-count 2)",
        ],
        "{trace}"
    );
}

#[test]
fn a_result_derived_again_replaces_its_justification() {
    // Each decision `tie*best*a` fires again and its new justification duplicates the
    // last one, which Soar 9.6 excises: the old justification's instantiation retracts in
    // an elaboration cycle of its own at the top state. Soar's counts after each of six
    // decisions: elaboration cycles 1 2 4 6 8 10, firings 2 4 5 6 7 8.
    let mut got = Vec::new();
    for d in 1..=6 {
        let mut a = agent(REDERIVED);
        a.tracer.watch = 0;
        a.run(Some(d));
        got.push((a.stats.elaboration_cycles, a.stats.firings));
    }
    assert_eq!(
        got,
        [(1, 2), (2, 4), (4, 5), (6, 6), (8, 7), (10, 8)],
        "(elaboration cycles, firings) after 1..6 decisions"
    );
}

#[test]
fn watch_5_prints_preferences_and_justifications_as_soar_does() {
    // Lines Soar 9.6 prints at `watch 5` for the same agents: a substate's preference
    // carries its level, a justification's copy of a result and its retraction name the
    // justification (`justifyN`, N odd), an o-supported one says `:O`, and a second
    // o-supported copy of a top-state value is ignored.
    let trace = traced(REDERIVED, 5, 3);
    let second = &trace[trace.find("     2:").expect("decision 2")..];
    let lines: Vec<&str> = second
        .lines()
        .filter(|l| l.starts_with("+ ") || l.starts_with("- ") || l.starts_with("Retracting"))
        .collect();
    assert_eq!(
        lines,
        [
            "+ (S1 ^operator O2 >) (justify5)",
            "+ (S1 ^operator O2 >) [level 2] (tie*best*a)",
            "Retracting tie*best*a",
            "- (S1 ^operator O2 >) [level 2] (tie*best*a)",
            "Retracting justify1",
            "- (S1 ^operator O2 >) (justify1)",
        ],
        "{trace}"
    );
    let trace = traced(
        "sp {init*propose (state <s> ^superstate nil -^ready) --> (<s> ^operator <o> + =) (<o> ^name init)}
         sp {init*apply (state <s> ^operator.name init) --> (<s> ^ready yes ^x 1 ^x 2)}
         sp {go*propose (state <s> ^ready yes -^done) --> (<s> ^operator <o> +) (<o> ^name go)}
         sp {go*apply (state <s> ^operator.name go ^x <x>) --> (<s> ^done yes)}",
        5,
        3,
    );
    let done: Vec<&str> = trace.lines().filter(|l| l.contains("^done")).collect();
    assert_eq!(
        done,
        [
            "+ (S1 ^done yes +  :O ) (go*apply)",
            "+ (S1 ^done yes +  :O ) (go*apply) ALREADY SUPPORTED ON TOP LEVEL.  IGNORING.",
            "=>WM: (23: S1 ^done yes)",
        ],
        "{trace}"
    );
}

/// The watch-4 lines of a run (working-memory changes and decisions), as Soar prints them.
fn wm_lines(trace: &str) -> Vec<&str> {
    trace
        .lines()
        .filter(|l| {
            l.starts_with("=>WM: ")
                || l.starts_with("<=WM: ")
                || l.trim_start()
                    .split_once(':')
                    .is_some_and(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
        })
        .collect()
}

#[test]
fn watch_4_prints_working_memory_changes_as_soar_does() {
    // Soar 9.6's watch-4 lines on two agents (tests/data/soar-traces, recorded from the
    // PyPI build): timetags, and the order in which each phase's changes reach the
    // matcher and the trace. A proposal's `^name` is numbered before its acceptable
    // preference's WME and the two are printed newest first; a decision is printed after
    // the WME it makes; a removed state gives up its impasse WMEs, then (with the
    // ownership pass) its proposals and its `^smem`/`^epmem`/`^reward-link` structure;
    // two states removed at once go deepest first.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/soar-traces");
    for (name, decisions) in [("substate-removed", 4), ("two-states-removed", 5)] {
        let src = std::fs::read_to_string(dir.join(format!("{name}.soar"))).expect("agent");
        let want =
            std::fs::read_to_string(dir.join(format!("{name}.watch4.soar9.txt"))).expect("lines");
        let trace = traced(&src, 4, decisions);
        let got = wm_lines(&trace);
        let want: Vec<&str> = want.lines().collect();
        assert_eq!(got, want, "{name}:\n{trace}");
    }
}

#[test]
fn watch_5_prints_every_line_as_soar_does() {
    // Every non-blank line of Soar 9.6's watch-5 trace on three agents (tests/data/
    // soar-traces): the phases and their ends, the apply phase's "Firing Productions (PE)
    // For State At Depth 2" and "Change Working Memory (PE)", the waterfall's "Inner
    // Elaboration Phase, active level 1 goal S1", firings and retractions with their
    // preferences (a retraction's in the order they were asserted, a removed state's
    // oldest first), the consistency messages ("REMOVING: Operator from context slot
    // (proposal no longer matches): ...", "Removing state S2 because of an operator
    // removal."), WMEs and decisions. Blank lines are Soar's layout and not compared.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/soar-traces");
    for (name, decisions) in [
        ("substate-removed", 4),
        ("two-states-removed", 5),
        ("o-rejects", 3),
    ] {
        let src = std::fs::read_to_string(dir.join(format!("{name}.soar"))).expect("agent");
        let want =
            std::fs::read_to_string(dir.join(format!("{name}.watch5.soar9.txt"))).expect("lines");
        let trace = traced(&src, 5, decisions);
        let got: Vec<&str> = trace.lines().filter(|l| !l.trim().is_empty()).collect();
        let want: Vec<&str> = want.lines().collect();
        assert_eq!(got, want, "{name}:\n{trace}");
    }
}
