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
    // Sizes past any cell's are refused before anything is allocated for them.
    for (args, says) in [
        (
            ["--feed", "18446744073709551615"],
            "feed (parts within reach, k) is 18446744073709551615; at most 1000",
        ),
        (
            ["--distractors", "4294967295"],
            "distractors is 4294967295; at most 10000",
        ),
    ] {
        let out = cli()
            .args(["assemble", "--supply", "stochastic"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{err}");
    }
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

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = cli().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn assemble_with_the_planner_reports_it_apart() {
    let v = json_of(&[
        "assemble",
        "--model",
        "slab-8",
        "--planner",
        "on",
        "--k",
        "3",
        "--json",
    ]);
    assert_eq!(v["complete"], true);
    assert_eq!(v["levels"].as_array().unwrap().last().unwrap(), "planner");
    let p = &v["planner"];
    assert_eq!(p["criteria"], "scenario-2");
    assert_eq!(p["k"], 3);
    assert_eq!(p["mode"], "dense");
    assert!(p["queries"].as_u64().unwrap() >= 7);
    assert!(v["planner_seconds"].as_f64().unwrap() > 0.0);
    let steps = v["steps"].as_array().unwrap();
    assert!(
        steps
            .iter()
            .all(|s| s["suggested_rank"].as_u64().unwrap() <= 3)
    );
    // the text report has the planner's line and a rank column
    let out = cli()
        .args(["assemble", "--model", "slab-8", "--planner", "on"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("planner rank"), "{text}");
    assert!(text.contains("planner: criteria scenario-2, K=5"), "{text}");
    // off wins over a planner level in --levels
    let v = json_of(&[
        "assemble",
        "--model",
        "slab-8",
        "--levels",
        "basic,adjacency,gripper,planner",
        "--planner",
        "off",
        "--json",
    ]);
    assert!(v["planner"].is_null());
    assert_eq!(v["levels"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_planner_options_exit_2_with_a_message() {
    for (args, msg) in [
        (vec!["--planner", "on", "--k", "0"], "--k"),
        (
            vec!["--planner", "on", "--criteria", "no/such/criteria.toml"],
            "no/such/criteria.toml",
        ),
        (vec!["--planner-threshold", "2"], "--planner on"),
        (
            vec!["--planner", "on", "--planner-threshold", "-1"],
            "--planner-threshold",
        ),
    ] {
        let out = cli().arg("assemble").args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    let out = cli()
        .args(["planner-effect", "--types", "wing"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--types"));
}

#[test]
fn planner_effect_csv_has_one_row_per_model() {
    let out = cli()
        .args([
            "planner-effect",
            "--types",
            "slab,4",
            "--sizes",
            "8",
            "--seeds",
            "1,2",
            "--csv",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[0].starts_with("model,type,size,runs,manual_off,manual_on,"));
    assert!(lines[1].starts_with("slab-8,2,8,4,"), "{text}");
    assert!(lines[2].starts_with("stack-8,4,8,4,"), "{text}");
}

/// A levels file whose rules fail Soar's pre-load checks is bad input: exit 2, the rule
/// file with line and column and what is wrong (it used to panic in the kernel).
#[test]
fn rules_failing_the_checks_exit_2_with_file_line_and_column() {
    let dir = std::env::temp_dir().join(format!("cognicell-bad-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rules = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    std::fs::copy(rules.join("basic.soar"), dir.join("basic.soar")).unwrap();
    std::fs::write(
        dir.join("bad.soar"),
        "sp {a(<o>^name build)-->(<s>^r <o>)}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("levels.toml"),
        "[[level]]\nname = \"basic\"\nfiles = [\"basic.soar\", \"bad.soar\"]\nabout = \"x\"\n",
    )
    .unwrap();
    let out = cli()
        .args(["assemble", "--levels", "basic", "--rules"])
        .arg(dir.join("levels.toml"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.soar:1:6"), "{err}");
    assert!(err.contains("tests a state"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A user's rule files get the warnings `check` would give, on stderr, and the run goes
/// on: a file that defines a production of an earlier level's file again (the later one
/// replaces it, as in Soar) and a production defined twice in one file.
#[test]
fn warnings_of_a_users_rule_files_are_printed_and_the_run_goes_on() {
    let dir = std::env::temp_dir().join(format!("cognicell-warn-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rules = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    let basic = std::fs::read_to_string(rules.join("basic.soar")).unwrap();
    std::fs::write(dir.join("basic.soar"), &basic).unwrap();
    // The first production of basic.soar, word for word, and one defined twice.
    let start = basic.find("sp {cell*propose*build").unwrap();
    let end = start + basic[start..].find("}\n").unwrap() + 2;
    let twice = "sp {extra*mark (state <s> ^superstate nil) --> (<s> ^extra yes)}\n";
    std::fs::write(
        dir.join("extra.soar"),
        format!("{}{twice}{twice}", &basic[start..end]),
    )
    .unwrap();
    std::fs::write(
        dir.join("levels.toml"),
        "[[level]]\nname = \"basic\"\nfiles = [\"basic.soar\"]\nabout = \"x\"\n\n[[level]]\nname = \"extra\"\nfiles = [\"extra.soar\"]\nabout = \"y\"\n",
    )
    .unwrap();
    let out = cli()
        .args([
            "assemble",
            "--model",
            "plane-4",
            "--levels",
            "basic,extra",
            "--rules",
        ])
        .arg(dir.join("levels.toml"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    // `compare` over two sets that load the same files says each warning once.
    let cmp = cli()
        .args([
            "compare",
            "--model",
            "plane-4",
            "--sets",
            "basic,extra;basic,extra",
            "--csv",
            "--rules",
        ])
        .arg(dir.join("levels.toml"))
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(stdout.contains("complete: yes"), "{stdout}");
    assert_eq!(cmp.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&cmp.stderr),
        err,
        "compare's warnings"
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(
        lines[0]
            .contains("extra.soar:1:5: warning: production `cell*propose*build` is defined again"),
        "{err}"
    );
    assert!(
        lines[1].contains("extra.soar:11:5: warning: production `extra*mark` is defined again"),
        "{err}"
    );
}

/// `planner-effect --rules` prints the rule files' warnings as `assemble` does, once.
#[test]
fn planner_effect_prints_the_warnings_of_a_users_rule_files() {
    let dir = std::env::temp_dir().join(format!("cognicell-warn-effect-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("strategies")).unwrap();
    let rules = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    for f in [
        "levels.toml",
        "basic.soar",
        "adjacency.soar",
        "gripper.soar",
        "mtm.soar",
        "planner.soar",
    ] {
        std::fs::copy(rules.join(f), dir.join(f)).unwrap();
    }
    let mut gripper = std::fs::read_to_string(rules.join("gripper.soar")).unwrap();
    gripper.push_str("sp {extra*mark (state <s> ^superstate nil) --> (<s> ^extra yes)}\n");
    gripper.push_str("sp {extra*mark (state <s> ^superstate nil) --> (<s> ^extra yes)}\n");
    std::fs::write(dir.join("gripper.soar"), &gripper).unwrap();
    let out = cli()
        .args([
            "planner-effect",
            "--types",
            "slab",
            "--sizes",
            "8",
            "--seeds",
            "1",
            "--csv",
            "--rules",
        ])
        .arg(dir.join("levels.toml"))
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(0), "{err}");
    let line = gripper.lines().count();
    let want = format!("gripper.soar:{line}:5: warning: production `extra*mark` is defined again");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(&want), "{err}");
}
