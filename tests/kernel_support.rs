//! Soar 9.6's support rule on small agents: which WMEs outlive the operator whose
//! application made them. An instantiation is o-supported when it tests the selected
//! operator of its goal and changes something other than that operator; one that also
//! changes the operator (an operator elaboration) is i-supported throughout, as is one
//! that proposes an operator; `:o-support` / `:i-support` override the rule. The operator
//! is compared by value: a variable bound elsewhere to the operator's identifier counts.
//!
//! Each agent selects `step` once; the apply side leaves marks on the state and on a
//! result object `^out`, then `step` is retracted by `^stepped` and `rest` follows. What
//! is left after the second decision is what was o-supported.

use cognicell::kernel::{Agent, StopReason};
use cognicell::lang::load::{LoadOptions, load_str};
use cognicell::wm::Symbol;

const BASE: &str = "
sp {propose*step
   (state <s> ^superstate nil -^stepped)
-->
   (<s> ^operator <o> +)
   (<o> ^name step)}
sp {apply*step*done
   (state <s> ^operator.name step)
-->
   (<s> ^stepped yes)}
sp {propose*rest
   (state <s> ^stepped yes)
-->
   (<s> ^operator <o> +)
   (<o> ^name rest)}
";

fn run(rules: &str) -> Agent {
    let src = format!("{BASE}{rules}");
    let loaded = load_str("support.soar", &src, &LoadOptions::default());
    assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
    let mut a = Agent::new(1);
    let (_, problems) = a.load(&loaded);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(a.run(Some(2)), StopReason::DecisionLimit);
    let op = a
        .selected_operator(1)
        .expect("an operator after two decisions");
    assert_eq!(
        values(&a, op, "name"),
        ["rest"],
        "the second decision selects rest"
    );
    a
}

/// The values of `attr` on `id`, as text, sorted.
fn values(a: &Agent, id: Symbol, attr: &str) -> Vec<String> {
    let attr = a.syms.find_str(attr);
    let mut v: Vec<String> = a
        .children(id)
        .into_iter()
        .filter(|c| Some(c.0) == attr)
        .map(|c| a.syms.display(c.1).to_string())
        .collect();
    v.sort();
    v
}

fn state_marks(rules: &str) -> Vec<String> {
    let a = run(rules);
    let s = a.top_state();
    values(&a, s, "mark")
}

#[test]
fn an_apply_rule_changing_the_state_is_o_supported() {
    let got = state_marks(
        "sp {apply*step*mark
            (state <s> ^operator <o>) (<o> ^name step)
         -->
            (<s> ^mark applied)}",
    );
    assert_eq!(got, ["applied"]);
}

#[test]
fn a_rule_not_testing_the_selected_operator_is_i_supported() {
    // Tests the acceptable preference only: its mark goes with `step`'s proposal.
    let got = state_marks(
        "sp {elaborate*proposed
            (state <s> ^operator <o> +) (<o> ^name step)
         -->
            (<s> ^mark proposed)}",
    );
    assert!(got.is_empty(), "{got:?}");
}

#[test]
fn an_operator_elaboration_is_i_supported_even_where_it_changes_the_state() {
    // One action on the operator makes the whole instantiation i-supported.
    let got = state_marks(
        "sp {elaborate*step
            (state <s> ^operator <o>) (<o> ^name step)
         -->
            (<o> ^extra yes)
            (<s> ^mark elaborated)}",
    );
    assert!(got.is_empty(), "{got:?}");
}

#[test]
fn the_operator_is_compared_by_value_not_by_variable() {
    // `<x>` is bound through `^copy` to the selected operator's identifier: changing it
    // is changing the operator, so the state's mark is i-supported too.
    let rules = |x_action: &str| {
        format!(
            "sp {{elaborate*copy
                (state <s> ^operator <o> +) (<o> ^name step)
             -->
                (<s> ^copy <o>)}}
             sp {{apply*through*copy
                (state <s> ^operator <o> ^copy <x>) (<o> ^name step) (<x> ^name step)
             -->
                {x_action}
                (<s> ^mark through-copy)}}"
        )
    };
    let got = state_marks(&rules("(<x> ^extra yes)"));
    assert!(got.is_empty(), "{got:?}");
    // The same rule without the change to `<x>` is an ordinary application.
    let got = state_marks(&rules(""));
    assert_eq!(got, ["through-copy"]);
}

#[test]
fn an_operator_proposal_is_i_supported_even_when_it_tests_the_selected_operator() {
    // Proposes a second operator while `step` is selected, and marks the state: the
    // proposal makes the instantiation i-supported.
    let got = state_marks(
        "sp {propose*while*step
            (state <s> ^operator <o>) (<o> ^name step)
         -->
            (<s> ^operator <p> + <)
            (<p> ^name side)
            (<s> ^mark proposing)}",
    );
    assert!(got.is_empty(), "{got:?}");
}

#[test]
fn declared_support_overrides_the_rule() {
    let got = state_marks(
        "sp {proposed*kept :o-support
            (state <s> ^operator <o> +) (<o> ^name step)
         -->
            (<s> ^mark declared-o)}
         sp {applied*dropped :i-support
            (state <s> ^operator <o>) (<o> ^name step)
         -->
            (<s> ^mark declared-i)}",
    );
    assert_eq!(got, ["declared-o"]);
}

#[test]
fn structure_made_under_a_new_identifier_is_o_supported_with_the_change() {
    let a = run("sp {apply*step*out
            (state <s> ^operator <o>) (<o> ^name step)
         -->
            (<s> ^out <r>)
            (<r> ^value 7 ^kind result)}");
    let s = a.top_state();
    let out = a.syms.find_str("out").expect("^out interned");
    let r = a
        .children(s)
        .into_iter()
        .find(|c| c.0 == out)
        .map(|c| c.1)
        .expect("the result object is still there");
    assert_eq!(values(&a, r, "value"), ["7"]);
    assert_eq!(values(&a, r, "kind"), ["result"]);
}
