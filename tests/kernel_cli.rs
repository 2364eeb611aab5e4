//! `cognicell run` from the outside: its exit codes (0 halted, 2 bad input, 3 decision
//! limit), the stats block, and `--print-internal` (join orders, then the matcher's
//! activity).

use assert_cmd::Command;
use predicates::prelude::*;

fn cognicell() -> Command {
    Command::cargo_bin("cognicell").expect("binary built")
}

const COUNT: &str = "examples/agents/count.soar";

/// Rule files `a.soar`, `b.soar`, `c.soar` with these texts in a fresh directory (removed
/// by the caller).
fn scratch_files(tag: &str, texts: [&str; 3]) -> (std::path::PathBuf, [std::path::PathBuf; 3]) {
    let dir = std::env::temp_dir().join(format!("cognicell-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let paths = ["a", "b", "c"].map(|n| dir.join(format!("{n}.soar")));
    for (p, t) in paths.iter().zip(texts) {
        std::fs::write(p, t).unwrap();
    }
    (dir, paths)
}

/// `cognicell run --decisions 5 FILES` or `cognicell check FILES`.
fn run(cmd: &str, files: &[&std::path::Path]) -> std::process::Output {
    let mut command = cognicell();
    command.arg(cmd);
    if cmd == "run" {
        command.args(["--decisions", "5"]);
    }
    command.args(files).output().unwrap()
}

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

/// `excise` is judged by the kernel, which knows every file loaded so far: a production of
/// an earlier file is excised without a word (a per-file check used to warn "no production
/// of that name is loaded" here), and an unknown name is one error, not an error and a
/// warning about the same line.
#[test]
fn excise_sees_earlier_files_and_reports_an_unknown_name_once() {
    let (dir, [a, b, c]) = scratch_files(
        "excise",
        [
            "sp {a (state <s> ^superstate nil) --> (<s> ^x 1)}\nsp {halt (state <s> ^superstate nil) --> (halt)}\n",
            "excise a\n",
            "excise nosuch\n",
        ],
    );
    for cmd in ["run", "check"] {
        let out = run(cmd, &[&a, &b]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{cmd}: {err}");
        assert!(!err.contains("excise"), "{cmd}: {err}");

        let out = run(cmd, &[&a, &c]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert_eq!(err.matches("excise nosuch").count(), 1, "{cmd}: {err}");
        assert!(
            err.contains("no production named nosuch") && err.contains("c.soar:1:1"),
            "{cmd}: {err}"
        );
        assert!(
            !err.contains("⚠") && !err.contains("warning"),
            "{cmd}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A production that a later top-level file defines again replaces the earlier one, as in
/// Soar, and both `run` and `check` say so (the lang check alone sees one file at a time);
/// a file that excises the name first, or that defines it twice itself, gets no second
/// warning for the same definition.
#[test]
fn a_later_file_that_replaces_a_production_is_warned_of() {
    let (dir, [a, b, c]) = scratch_files(
        "redefine",
        [
            "sp {halt (state <s> ^superstate nil ^x 2) --> (halt)}\nsp {a (state <s> ^superstate nil) --> (<s> ^x 1)}\n",
            // Replaces `a`; its second definition is the lang check's within-file warning.
            "sp {a (state <s> ^superstate nil) --> (<s> ^x 2)}\nsp {a (state <s> ^superstate nil) --> (<s> ^x 2)}\n",
            "excise a\nsp {a (state <s> ^superstate nil) --> (<s> ^x 2)}\n",
        ],
    );
    for cmd in ["run", "check"] {
        let out = run(cmd, &[&a, &b]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{cmd}: {err}");
        assert_eq!(err.matches("is defined again").count(), 2, "{cmd}: {err}");
        assert!(
            err.contains("replaces the one loaded from") && err.contains("a.soar:2"),
            "{cmd}: {err}"
        );
        assert!(err.contains("replaces the one at line 1"), "{cmd}: {err}");
        if cmd == "run" {
            // The replacement is what runs: `^x 2` makes `halt` fire.
            let stdout = String::from_utf8_lossy(&out.stdout);
            assert!(stdout.contains("stopped: halted"), "{stdout}");
        }

        let out = run(cmd, &[&a, &c]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{cmd}: {err}");
        assert!(!err.contains("defined again"), "{cmd}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_production_that_duplicates_another_is_ignored_with_soars_warning() {
    // `b` is `a` with other variable names and its conditions in another order; `c`
    // (another file) repeats `a` word for word. Soar 9.6 ignores both: "Ignoring b
    // because it is a duplicate of a". `d` differs in the order of its actions, which
    // makes it another production to Soar.
    let (dir, [one, two, _]) = scratch_files(
        "duplicate",
        [
            "sp {a (state <s> ^superstate nil ^io <i>) --> (<s> ^x 1 ^y 2)}\n\
             sp {b (state <t> ^io <j> ^superstate nil) --> (<t> ^x 1 ^y 2)}\n\
             sp {d (state <s> ^superstate nil ^io <i>) --> (<s> ^y 2 ^x 1)}\n",
            "sp {c (state <s> ^superstate nil ^io <i>) --> (<s> ^x 1 ^y 2)}\n",
            "",
        ],
    );
    for cmd in ["run", "check"] {
        let out = run(cmd, &[&one, &two]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(if cmd == "run" { 3 } else { 0 }),
            "{cmd}: {err}"
        );
        assert!(
            err.contains("Ignoring b because it is a duplicate of a"),
            "{cmd}: {err}"
        );
        assert!(
            err.contains("Ignoring c because it is a duplicate of a"),
            "{cmd}: {err}"
        );
        assert!(!err.contains("Ignoring d"), "{cmd}: {err}");
        assert!(
            err.contains("a.soar:2:5") || err.contains("a.soar:2"),
            "{cmd}: {err}"
        );
        if cmd == "run" {
            // a and d fire once each; b and c are not there to fire.
            let stdout = String::from_utf8_lossy(&out.stdout);
            assert!(stdout.contains("\n2 production firings"), "{stdout}");
        } else {
            let stdout = String::from_utf8_lossy(&out.stdout);
            assert!(stdout.contains("0 errors, 2 warnings"), "{stdout}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
