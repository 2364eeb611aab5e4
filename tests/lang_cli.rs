//! `cognicell check` from the outside: exit code 2 and a located report for bad rule files,
//! 0 and a summary for good ones, `--lenient` for unsupported commands.

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::Path;

fn cognicell() -> Command {
    Command::cargo_bin("cognicell").expect("binary built")
}

#[test]
fn a_malformed_file_exits_2_with_file_line_and_column() {
    cognicell()
        .args(["check", "tests/lang/malformed/missing-arrow.soar"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "tests/lang/malformed/missing-arrow.soar:5:20",
        ))
        .stderr(predicate::str::contains("this production has no `-->`"))
        .stderr(predicate::str::contains("help: write `-->` between"))
        .stdout(predicate::str::contains("1 error"));
}

#[test]
fn every_problem_of_a_file_is_reported() {
    cognicell()
        .args([
            "check",
            "tests/lang/malformed/errors-in-two-productions.soar",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("expected an attribute after `^`"))
        .stderr(predicate::str::contains("this production has no `-->`"))
        .stdout(predicate::str::contains(
            "checked 1 file: 1 production, 0 commands; 2 errors, 0 warnings",
        ));
}

#[test]
fn unsupported_commands_are_errors_unless_lenient() {
    let file = "tests/lang/malformed/unsupported-command.soar";
    cognicell()
        .args(["check", file])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("`rete-net` is not a command"));
    cognicell()
        .args(["check", "--lenient", file])
        .assert()
        .code(0)
        .stderr(predicate::str::contains("skipped (--lenient)"))
        .stdout(predicate::str::contains("0 errors, 1 warning"));
}

#[test]
fn warnings_alone_exit_0() {
    cognicell()
        .args(["check", "tests/lang/malformed/duplicate-production.soar"])
        .assert()
        .code(0)
        .stderr(predicate::str::contains(
            "production `same` is defined again",
        ));
}

#[test]
fn no_file_is_a_usage_error() {
    cognicell().arg("check").assert().code(2);
}

#[test]
fn a_real_agent_checks_clean() {
    let agent = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/soar-agents/agents/water-jug-simple/water-jug.soar"
    );
    if !Path::new(agent).exists() {
        eprintln!("skipped: {agent} is absent");
        return;
    }
    cognicell()
        .args(["check", agent])
        .assert()
        .code(0)
        .stdout(predicate::str::contains(
            "checked 14 files: 15 productions, 2 commands; 0 errors, 0 warnings",
        ));
}
