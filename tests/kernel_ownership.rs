//! Ownership (identifier levels and garbage collection) against a brute-force walk:
//! real agents run decision by decision, and after each audited decision every
//! identifier's incrementally kept level must equal the level a top-down walk of the goal
//! stack gives, and nothing that still holds WMEs or preferences may be unreachable.

mod common;

use cognicell::kernel::Agent;
use cognicell::kernel::bench::load_agent;
use std::path::Path;

/// Run `agent` for up to `decisions` decisions, auditing every `every`-th; returns how
/// many audits ran.
fn audit_run(name: &str, mut a: Agent, decisions: u64, every: u64) -> u64 {
    let mut audits = 0;
    for d in 1..=decisions {
        a.run(Some(1));
        if d % every == 0 || a.halted().is_some() {
            let problems = a.audit_ownership();
            assert!(
                problems.is_empty(),
                "{name}, decision {}: {:?}",
                a.stats.decisions,
                &problems[..problems.len().min(10)]
            );
            audits += 1;
        }
        if a.halted().is_some() {
            break;
        }
    }
    audits
}

fn soar(rel: &str, pre: &[&str]) -> Option<Agent> {
    let p = common::soar_agent(rel)?;
    Some(load_agent(&p, pre).expect("agent loads"))
}

#[test]
fn levels_agree_with_a_walk_on_substate_agents() {
    for (rel, pre, n, every) in [
        (
            "soar-unit/FunctionalTests_testBlocksWorldOperatorSubgoaling.soar",
            &[][..],
            100,
            1,
        ),
        (
            "jsoar/WaterfallTests_testWaterfallFiveStates.soar",
            &[],
            100,
            1,
        ),
        ("jsoar/GDSTests_testSimple.soar", &[], 100, 1),
        (
            "soar-unit/FunctionalTests_testEightPuzzle.soar",
            &[],
            5000,
            1,
        ),
        (
            "soar-unit/FunctionalTests_testCountTest.soar",
            &["chunk never"],
            70000,
            97,
        ),
        ("soar-perf/arithmetic.soar", &["srand 3"], 3000, 7),
        ("soar-unit/FunctionalTests_testWaterJug.soar", &[], 20000, 3),
    ] {
        let Some(a) = soar(rel, pre) else { return };
        let audits = audit_run(rel, a, n, every);
        assert!(audits > 0, "{rel}: no audit ran");
    }
}

#[test]
fn levels_agree_with_a_walk_on_hanoi_and_manners() {
    let Some(a) = soar("soar-unit/FunctionalTests_testTowersOfHanoi.soar", &[]) else {
        return;
    };
    assert!(audit_run("hanoi", a, 3000, 1) > 2000);
    let m = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/bench/manners/manners16-idiomatic.soar");
    if !m.exists() {
        eprintln!("skipped: {} is absent (../shared/bench)", m.display());
        return;
    }
    let a = load_agent(
        &m,
        &[
            "srand 3",
            "decide indifferent-selection --epsilon-greedy",
            "decide indifferent-selection --epsilon 0",
        ],
    )
    .expect("manners loads");
    assert!(audit_run("manners16", a, 1000, 1) > 100);
}

/// A result the substate later takes back: the structure, promoted to the top level when it
/// became a result, is reached only from the substate afterwards and must fall to level 2
/// (Soar's demotion), not be collected.
const DEMOTION: &str = r#"
sp {top*propose*work (state <s> ^superstate nil) --> (<s> ^operator <o> +) (<o> ^name work)}
sp {sub*propose*make
   (state <s> ^superstate <ss> -^local) (<ss> ^operator.name work)
--> (<s> ^operator <o> + =) (<o> ^name make)}
sp {sub*apply*make
   (state <s> ^operator.name make ^superstate <ss>)
--> (<s> ^local <r>) (<r> ^v 1 ^part <p>) (<p> ^w 2) (<ss> ^result <r>)}
sp {sub*propose*unlink
   (state <s> ^local <r> ^superstate <ss>) (<ss> ^result <r>)
--> (<s> ^operator <o> + =) (<o> ^name unlink)}
sp {sub*apply*unlink
   (state <s> ^operator.name unlink ^local <r> ^superstate <ss>) (<ss> ^result <r>)
--> (<ss> ^result <r> -)}
sp {sub*propose*stop
   (state <s> ^local <r> ^superstate <ss>) -(<ss> ^result <r>)
--> (<s> ^operator <o> + =) (<o> ^name stop)}
sp {sub*apply*stop (state <s> ^operator.name stop) --> (halt)}
"#;

#[test]
fn a_result_taken_back_falls_to_the_substate_level() {
    let mut a = Agent::new(1);
    let diags = a.load_text(DEMOTION);
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    let mut levels = Vec::new();
    for _ in 0..10 {
        a.run(Some(1));
        let problems = a.audit_ownership();
        assert!(
            problems.is_empty(),
            "decision {}: {problems:?}",
            a.stats.decisions
        );
        if let Some(&s2) = a.goal_stack().get(1) {
            let local = a.syms.find_str("local");
            if let Some((_, r, _)) = a.children(s2).into_iter().find(|c| Some(c.0) == local) {
                let part = a.children(r).into_iter().find(|c| c.1.is_id()).map(|c| c.1);
                levels.push((a.level_of(r), part.map(|p| a.level_of(p))));
            }
        }
        if a.halted().is_some() {
            break;
        }
    }
    assert!(a.halted().is_some(), "the agent halts");
    // While it is a result the structure is at the top; taken back, it is the substate's.
    assert_eq!(levels.first(), Some(&(1, Some(1))), "{levels:?}");
    assert_eq!(levels.last(), Some(&(2, Some(2))), "{levels:?}");
}

/// wait.soar proposes a new operator every decision: collected operators give their
/// identifier-table entries back, so the table stays as small as working memory while
/// the names keep counting up (Soar's O100000 is ours too).
#[test]
fn identifier_table_stays_flat_over_a_long_run() {
    let Some(a) = soar("soar-perf/wait.soar", &[]) else {
        return;
    };
    let mut a = a;
    a.run(Some(1000));
    let after_1k = a.syms.id_count();
    a.run(Some(99_000));
    assert_eq!(a.stats.decisions, 100_000);
    assert_eq!(a.syms.id_count(), after_1k, "table grew after warm-up");
    assert!(after_1k < 100, "{after_1k} entries for a 16-WME agent");
    let op = a.selected_operator(1).expect("an operator is selected");
    assert_eq!(a.syms.display(op).to_string(), "O100000");
}

/// A production that fails Soar's pre-load checks (no condition tests a state, an action
/// on an unbound identifier) is refused by `Agent::load` itself, with the checks' errors,
/// whoever loads it: before, a caller that skipped `lang::check` (the cell's `--rules`
/// levels) got it added, and the ownership walk panicked on the unlinked WME it made.
#[test]
fn a_production_failing_the_checks_is_refused_and_the_rest_runs() {
    let mut a = Agent::new(1);
    let diags = a.load_text(
        "sp {bad (<o> ^name build) --> (<s> ^r <o>)}\n\
         sp {propose (state <s> ^superstate nil -^done) --> (<s> ^operator <o> + =) (<o> ^name build)}\n\
         sp {apply (state <s> ^operator.name build) --> (<s> ^done yes)}\n\
         sp {stop (state <s> ^done yes) --> (halt)}\n",
    );
    let errors: Vec<&str> = diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.as_str())
        .collect();
    assert!(
        errors.iter().any(|m| m.contains("tests a state")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|m| m.contains("bound nowhere")),
        "{errors:?}"
    );
    assert!(a.production("bad").is_none());
    assert!(a.production("propose").is_some());
    let stop = a.run(Some(10));
    assert_eq!(stop, cognicell::kernel::StopReason::Halted);
    assert_eq!(a.stats.decisions, 1);
    assert!(a.audit_ownership().is_empty());
}
