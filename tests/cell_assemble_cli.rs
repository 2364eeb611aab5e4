//! `cognicell assemble`, `compare` and `demo` from the command line, and a golden trace.

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("cognicell").unwrap()
}

#[test]
fn assemble_json_has_the_report_fields() {
    let out = cli()
        .args([
            "assemble",
            "--model",
            "slab-8",
            "--levels",
            "basic,adjacency,gripper",
            "--supply",
            "stochastic",
            "--feed",
            "2",
            "--seed",
            "3",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "complete",
        "refused",
        "steps",
        "manual_steps",
        "manual_positions",
        "decisions",
        "firings",
        "kernel_seconds",
        "planner_seconds",
        "robot_mtm_seconds",
        "human_mtm_seconds",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["complete"], true);
    assert_eq!(v["refused"], 0);
    assert_eq!(v["steps"].as_array().unwrap().len(), 8);
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let out = cli()
        .args(["assemble", "--model", "wing-4"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--model"));
    let out = cli()
        .args(["assemble", "--levels", "basic,wings"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown level `wings`"));
}

#[test]
fn compare_csv_has_one_row_per_set() {
    let out = cli()
        .args([
            "compare",
            "--model",
            "plane-8",
            "--sets",
            "basic;basic,adjacency,gripper",
            "--csv",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[1].starts_with("\"basic\",true,8,0,0,"), "{text}");
    assert!(
        lines[2].starts_with("\"basic,adjacency,gripper\",true,8,0,"),
        "{text}"
    );
}

#[test]
fn demo_prints_a_complete_assembly() {
    let out = cli().arg("demo").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("complete: yes (8 of 8 steps)"), "{text}");
}

/// The stdout of `cognicell assemble ARGS`, with the kernel time (which varies) left out.
fn assemble_text(args: &[&str]) -> String {
    let out = cli().arg("assemble").args(args).output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| match l.find(", kernel ") {
            Some(i) => format!("{}\n", &l[..i]),
            None => format!("{l}\n"),
        })
        .collect()
}

/// Golden: the decision trace and sequence of one small assembly (plane-4 with the gripper
/// rule shows a manual step).
#[test]
fn golden_plane_4_trace() {
    let text = assemble_text(&[
        "--model",
        "plane-4",
        "--levels",
        "basic,adjacency,gripper",
        "--watch",
        "1",
        "--seed",
        "2",
    ]);
    insta::assert_snapshot!(text);
}

/// Golden: one small assembly at the MTM level — each build decomposed into REACH, GRASP,
/// MOVE, POSITION and RELEASE operators in an operator no-change substate.
#[test]
fn golden_plane_4_mtm_trace() {
    let text = assemble_text(&[
        "--model",
        "plane-4",
        "--levels",
        "basic,mtm",
        "--watch",
        "1",
        "--seed",
        "2",
    ]);
    assert_eq!(text.matches("(release)").count(), 4, "{text}");
    insta::assert_snapshot!(text);
}
