//! Non-context slots with many values: the kernel decides a large slot by the values
//! whose preferences changed since its last decision instead of passing over all of them.
//! Random agents grow one slot (`^v`) past that threshold with o-supported values,
//! o-rejects and i-supported rejects; the trace must be byte-identical to the one the
//! whole-slot decision gives, and the slot must hold exactly what Soar's semantics say.

use cognicell::kernel::Agent;
use proptest::prelude::*;

/// Each decision adds three random values below `range`, removes one (when present) and
/// sets up a reject of another; rejects persist until a later decision lifts them (two
/// tries per decision).
fn agent_text(range: u32, steps: u32) -> String {
    format!(
        r#"
sp {{propose*init
   (state <s> ^superstate nil -^n)
-->
   (<s> ^operator <o> + =)
   (<o> ^name init)}}

sp {{apply*init
   (state <s> ^operator.name init)
-->
   (<s> ^n 0)}}

sp {{done
   (state <s> ^n {steps})
-->
   (halt)}}

sp {{propose*step
   (state <s> ^n {{ <n> < {steps} }})
-->
   (<s> ^operator <o> + =)
   (<o> ^name step)}}

sp {{apply*step
   (state <s> ^operator <o> ^n <n>)
   (<o> ^name step)
-->
   (<s> ^n <n> - (+ <n> 1)
        ^v (rand-int {range}) (rand-int {range}) (rand-int {range})
        ^drop (rand-int {range})
        ^bad (rand-int {range})
        ^unbad (rand-int {range}) (rand-int {range}))}}

sp {{apply*drop
   (state <s> ^operator.name step ^drop <d> ^v <d>)
-->
   (<s> ^v <d> - ^drop <d> -)}}

sp {{apply*unbad
   (state <s> ^operator.name step ^unbad <b> ^bad <b>)
-->
   (<s> ^bad <b> - ^unbad <b> -)}}

sp {{elaborate*reject*bad
   (state <s> ^bad <b>)
-->
   (<s> ^v <b> -)}}
"#
    )
}

/// The watch-5 trace of the agent, its `^v` and `^bad` values at the end, and the most
/// `^v` values it had after a decision.
fn run(
    text: &str,
    seed: u64,
    by_changed_values: bool,
) -> (String, Vec<String>, Vec<String>, usize) {
    let mut a = Agent::new(seed);
    let diags = a.load_text(text);
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    a.settings.by_changed_values = by_changed_values;
    a.tracer.watch = 5;
    a.tracer.capture();
    let top = a.top_state();
    let mut largest = 0;
    while a.halted().is_none() && a.stats.decisions < 10 * 120 {
        a.run(Some(1));
        largest = largest.max(values(&a, top, "v").len());
    }
    let (v, bad) = (values(&a, top, "v"), values(&a, top, "bad"));
    (a.tracer.take_captured(), v, bad, largest)
}

/// The values of `id`'s `^attr` WMEs, sorted.
fn values(a: &Agent, id: cognicell::wm::Symbol, attr: &str) -> Vec<String> {
    let mut v: Vec<String> = a
        .children(id)
        .into_iter()
        .filter(|(at, _, _)| a.syms.display(*at).to_string() == attr)
        .map(|(_, v, _)| a.syms.display(v).to_string())
        .collect();
    v.sort();
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn a_large_slot_decided_by_its_changed_values_matches_the_whole_slot_decision(
        seed in any::<u64>(),
        range in 40u32..80,
    ) {
        let text = agent_text(range, 120);
        let (fast, v, bad, largest) = run(&text, seed, true);
        let (whole, v2, bad2, _) = run(&text, seed, false);
        prop_assert_eq!(&v, &v2);
        prop_assert_eq!(&bad, &bad2);
        // The slot grew past the size where it is decided by changed values.
        prop_assert!(largest > 16, "at most {} values of ^v", largest);
        // A rejected value has no WME.
        for b in &bad {
            prop_assert!(!v.contains(b), "^v {} is rejected but present", b);
        }
        prop_assert!(fast == whole, "traces differ");
    }
}

/// One application rejects and replaces two o-supported values (`^a`, `^flag`). Soar takes
/// out what o-rejects reject in the order the actions wrote them, so the slots are decided
/// flag first: `^flag on` gets the older timetag, `^a 1` goes into the RETE (and the trace)
/// first (Soar adds a phase's WMEs newest first), and the reject that `^flag on` completes
/// fires before the proposal `^a 1` completes. The lines are Soar 9.6's on this agent.
#[test]
fn o_rejects_are_taken_out_in_the_order_of_the_actions() {
    let mut a = Agent::new(1);
    let diags = a.load_text(
        "sp {init*propose (state <s> ^superstate nil -^ready) --> (<s> ^operator <o> + =) (<o> ^name init)}
         sp {init*apply (state <s> ^operator.name init) --> (<s> ^ready yes ^a 0 ^flag off)}
         sp {zeta*propose (state <s> ^ready yes ^a < 3) --> (<s> ^operator <o> + =) (<o> ^name zeta)}
         sp {zeta*apply (state <s> ^operator.name zeta ^a <a> ^flag <f>)
            --> (<s> ^a <a> - ^a (+ <a> 1)) (<s> ^flag <f> - ^flag (ifeq <f> on off on))}
         sp {reject*zeta (state <s> ^operator <o> + ^flag on) (<o> ^name zeta) --> (<s> ^operator <o> -)}",
    );
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    a.tracer.watch = 4;
    a.tracer.capture();
    a.run(Some(3));
    let trace = a.tracer.take_captured();
    let after = &trace[trace.find("Firing zeta*apply").expect("zeta applies")..];
    // The phase and subphase lines (`--- ... ---`) aside.
    let lines: Vec<&str> = after
        .lines()
        .filter(|l| !l.trim_start().starts_with("---"))
        .take(7)
        .collect();
    assert_eq!(
        lines,
        [
            "Firing zeta*apply",
            "=>WM: (24: S1 ^a 1)",
            "=>WM: (23: S1 ^flag on)",
            "<=WM: (18: S1 ^a 0)",
            "<=WM: (19: S1 ^flag off)",
            "Firing reject*zeta",
            "Firing zeta*propose",
        ],
        "{trace}"
    );
}
