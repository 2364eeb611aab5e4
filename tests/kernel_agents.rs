//! The kernel on real agents: Soar's unit-test agents that need only the top state, the
//! bundled counting agent, and the RETE against the brute-force matcher on the same run.

mod common;

use cognicell::kernel::{Agent, StopReason};
use cognicell::lang::load::{LoadOptions, load_file};
use cognicell::rete::{Matcher, Rete, naive::NaiveMatcher};
use std::path::Path;

fn agent_for(path: &Path, matcher: Box<dyn Matcher>) -> Agent {
    let loaded = load_file(path, &LoadOptions::default());
    assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
    let mut a = Agent::with_matcher(matcher, 1);
    let (_, problems) = a.load(&loaded);
    assert!(problems.is_empty(), "{problems:?}");
    a
}

fn run_with(
    path: &Path,
    matcher: Box<dyn Matcher>,
    decisions: Option<u64>,
) -> (StopReason, Agent, String) {
    let mut a = agent_for(path, matcher);
    a.tracer.watch = 1;
    a.tracer.capture();
    let r = a.run(decisions);
    let t = a.tracer.take_captured();
    (r, a, t)
}

#[test]
fn soar_unit_top_state_agents_succeed_with_zero_decisions() {
    for f in [
        "soar-unit/BasicTests_testBasicElaborationAndMatch.soar",
        "soar-unit/BasicTests_testInitialState.soar",
        "soar-unit/BuiltinRHSTests_testString.soar",
    ] {
        let Some(p) = common::soar_agent(f) else {
            return;
        };
        for m in [
            Box::new(Rete::new()) as Box<dyn Matcher>,
            Box::new(NaiveMatcher::new()),
        ] {
            let (r, a, _) = run_with(&p, m, Some(10));
            assert_eq!(r, StopReason::Succeeded, "{f}");
            assert_eq!(a.stats.decisions, 0, "{f}");
        }
    }
}

#[test]
fn counting_agent_counts_to_its_limit_and_halts() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/agents/count.soar");
    let (r, a, trace) = run_with(&p, Box::new(Rete::new()), Some(100));
    assert_eq!(r, StopReason::Halted);
    // initialize + 10 increments; the halt fires in the apply phase of the eleventh decision
    assert_eq!(a.stats.decisions, 11);
    assert!(trace.contains("count: 10"), "{trace}");
    assert!(trace.contains("    11:    O: O11 (increment)"), "{trace}");
}

#[test]
fn same_seed_gives_an_identical_trace() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/agents/count.soar");
    let (_, _, t1) = run_with(&p, Box::new(Rete::new()), Some(100));
    let (_, _, t2) = run_with(&p, Box::new(Rete::new()), Some(100));
    assert_eq!(t1, t2);
}

/// A decision line without the operator's identifier number, which depends on the order
/// in which a matcher reports simultaneous matches (see ARCHITECTURE.md, kernel/).
fn unnumbered(line: &str) -> String {
    let mut out = String::new();
    let mut in_id = false;
    for c in line.chars() {
        if in_id && c.is_ascii_digit() {
            continue;
        }
        in_id = c == 'O' || c == 'S';
        out.push(c);
    }
    out
}

#[test]
fn towers_of_hanoi_first_decisions_follow_soars_trace_with_both_matchers() {
    let Some(p) = common::soar_agent("soar-unit/FunctionalTests_testTowersOfHanoi.soar") else {
        return;
    };
    let Some(expected) = common::soar_agent("traces/towers-of-hanoi.watch1.txt") else {
        return;
    };
    let expected = std::fs::read_to_string(expected).expect("trace");
    let decisions = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| {
                l.trim_start()
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_digit())
            })
            .map(unnumbered)
            .collect()
    };
    let want: Vec<String> = decisions(&expected).into_iter().take(9).collect();
    // The brute-force matcher recomputes every match after each WME change: three
    // decisions of it are enough to cross-check the RETE here.
    for (m, n) in [
        (Box::new(Rete::new()) as Box<dyn Matcher>, 9),
        (Box::new(NaiveMatcher::new()), 3),
    ] {
        let (r, _, t) = run_with(&p, m, Some(n));
        assert_eq!(r, StopReason::DecisionLimit);
        assert_eq!(decisions(&t), want[..n as usize]);
    }
}

/// A production's precomputed binders give the same bindings as the matcher's reading of
/// the left-hand side, for every match of every production along a Towers of Hanoi run.
#[test]
fn precomputed_bindings_equal_the_matchers() {
    let Some(p) = common::soar_agent("soar-unit/FunctionalTests_testTowersOfHanoi.soar") else {
        return;
    };
    let mut a = agent_for(&p, Box::new(Rete::new()));
    a.tracer.watch = 0;
    let names: Vec<String> = a.productions().map(|p| p.name.clone()).collect();
    let mut compared = 0;
    for _ in 0..60 {
        a.run(Some(1));
        let ctx = cognicell::rete::Ctx::new(&a.wm, &a.syms);
        for n in &names {
            let prod = a.production(n).expect("production");
            for t in a.matches(n) {
                let want = cognicell::rete::bindings(&prod.lhs, &t.wmes, &ctx);
                let got = prod.bind(&t.wmes, &a.wm);
                assert_eq!(got[..want.len()], want[..], "{n}");
                assert!(got[want.len()..].iter().all(Option::is_none), "{n}");
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "only {compared} matches compared");
}

/// Pre-commands (`srand 3`, `chunk never`) apply; one that does not is an error naming it.
#[test]
fn pre_commands_apply_or_name_the_bad_one() {
    let mut a = cognicell::kernel::Agent::new(1);
    assert_eq!(a.apply_pre_commands(&["srand 3", "chunk never"]), Ok(()));
    let e = a
        .apply_pre_commands(&["srand 3", "no-such-command 1"])
        .expect_err("an unknown command is refused");
    assert!(e.contains("no-such-command 1"), "{e}");
}

/// A state with more attributes than the kernel finds by scanning (it indexes the slots
/// of such identifiers), grown, changed, shrunk below the threshold and grown again: every
/// attribute ends with the value the rules give it, and its elaboration follows.
#[test]
fn a_state_with_many_attributes_keeps_each_slot_straight() {
    let n = 30;
    let shrunk = 28;
    let mut rules = String::from(
        "sp {propose*init (state <s> ^superstate nil -^phase) --> (<s> ^operator <o> + =) (<o> ^name init)}\n\
         sp {apply*init (state <s> ^operator.name init) --> (<s> ^phase grow)}\n",
    );
    let stage = |rules: &mut String, name: &str, next: &str, body: &str| {
        rules.push_str(&format!(
            "sp {{propose*{name} (state <s> ^phase {name}) --> (<s> ^operator <o> + =) (<o> ^name {name})}}\n\
             sp {{apply*{name}*done (state <s> ^operator.name {name}) --> (<s> ^phase {name} - ^phase {next}{body})}}\n"
        ));
    };
    let all = |k: usize, v: &str| (1..=k).map(|i| format!(" ^at-{i} {v}")).collect::<String>();
    stage(&mut rules, "grow", "bump", &all(n, "1"));
    stage(&mut rules, "bump", "shrink", "");
    stage(&mut rules, "shrink", "regrow", "");
    stage(&mut rules, "regrow", "done", &all(shrunk, "7"));
    rules.push_str("sp {finish (state <s> ^phase done) --> (halt)}\n");
    for i in 1..=n {
        rules.push_str(&format!(
            "sp {{apply*bump*{i} (state <s> ^operator.name bump ^at-{i} <v>) --> (<s> ^at-{i} <v> - ^at-{i} (+ <v> 1))}}\n\
             sp {{elab*{i} (state <s> ^at-{i} <v>) --> (<s> ^el-{i} <v>)}}\n"
        ));
        if i <= shrunk {
            rules.push_str(&format!(
                "sp {{apply*shrink*{i} (state <s> ^operator.name shrink ^at-{i} <v>) --> (<s> ^at-{i} <v> -)}}\n"
            ));
        }
    }
    let mut a = Agent::new(1);
    let diags = a.load_text(&rules);
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    assert_eq!(a.run(Some(20)), StopReason::Halted);
    let s1 = a.goal_stack()[0];
    let mut got: Vec<String> = a
        .children(s1)
        .into_iter()
        .map(|(at, v, _)| format!("{} {}", a.syms.display(at), a.syms.display(v)))
        .filter(|t| t.starts_with("at-") || t.starts_with("el-"))
        .collect();
    got.sort();
    let mut want: Vec<String> = (1..=n)
        .flat_map(|i| {
            let v = if i <= shrunk { 7 } else { 2 };
            [format!("at-{i} {v}"), format!("el-{i} {v}")]
        })
        .collect();
    want.sort();
    assert_eq!(got, want);
}
