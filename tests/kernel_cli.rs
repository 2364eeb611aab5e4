//! `cognicell run` from the outside: its exit codes (0 halted, 2 bad input, 3 decision
//! limit), the stats block, and `--print-internal` (join orders, then the matcher's
//! activity).

use assert_cmd::Command;
use predicates::prelude::*;

fn cognicell() -> Command {
    Command::cargo_bin("cognicell").expect("binary built")
}

const COUNT: &str = "examples/agents/count.soar";

#[test]
fn a_halting_agent_exits_0_with_soars_stats_block() {
    cognicell()
        .args(["run", "-w", "0", COUNT])
        .assert()
        .code(0)
        .stdout(predicate::str::contains("stopped: halted"))
        .stdout(predicate::str::contains("production firings"))
        .stdout(predicate::str::contains("kernel time"));
}

#[test]
fn the_decision_limit_exits_3() {
    cognicell()
        .args(["run", "-w", "1", "--decisions", "3", COUNT])
        .assert()
        .code(3)
        .stdout(predicate::str::contains("     3:    O: O3 (increment)"))
        .stdout(predicate::str::contains("3 decisions"));
}

#[test]
fn a_missing_file_exits_2() {
    cognicell()
        .args(["run", "no/such/agent.soar"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no/such/agent.soar"));
}

#[test]
fn print_internal_shows_join_orders_then_the_networks_activity() {
    let out = cognicell()
        .args([
            "run",
            "-w",
            "0",
            "--decisions",
            "10",
            "--print-internal",
            "all",
            COUNT,
        ])
        .assert()
        .code(3)
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).expect("utf-8");
    let at = |needle: &str| {
        text.find(needle)
            .unwrap_or_else(|| panic!("{needle}:\n{text}"))
    };
    assert!(at("sp {count*apply*increment}") < at("matcher:"), "{text}");
    // Five productions; the counter's ten increments activated the network.
    assert!(text.contains("5 productions:"), "{text}");
    let activity = text
        .lines()
        .find(|l| l.contains("right activations"))
        .expect("activity line");
    let left: u64 = activity
        .split(", ")
        .find_map(|p| p.strip_suffix(" left activations"))
        .and_then(|n| n.trim().parse().ok())
        .expect("left activations");
    assert!(left >= 10, "{activity}");
    // An unknown production is bad input.
    cognicell()
        .args(["run", "--print-internal", "no-such-rule", COUNT])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no production named no-such-rule"));
}

/// A production with more variables than a variable number holds (an attribute path of
/// 65,535 steps names one per step, with `<s>` one more) is bad input, not a panic: the
/// count used to wrap to a small number and the matcher indexed past its bindings. `check`
/// says so too (it loads what passes its checks into a scratch agent).
#[test]
fn a_production_with_too_many_variables_exits_2() {
    let path = std::env::temp_dir().join(format!("cognicell-deep-{}.soar", std::process::id()));
    let chain = vec!["a"; 65_535].join(".");
    std::fs::write(
        &path,
        format!("sp {{deep (state <s> ^superstate nil ^{chain} <x>) --> (write <x>)}}\n"),
    )
    .unwrap();
    let outs: Vec<_> = [&["run", "--decisions", "1"][..], &["check"][..]]
        .iter()
        .map(|args| cognicell().args(*args).arg(&path).output().unwrap())
        .collect();
    std::fs::remove_file(&path).unwrap();
    for out in outs {
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            err.contains("production deep has 65536 variables in its conditions; at most 65535"),
            "{}",
            &err[..err.len().min(400)]
        );
    }
}
