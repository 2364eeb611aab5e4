//! `cognicell hrta simulate` end to end: the text table, `--json` fields, the CSV, SVG and
//! HTML files, and exit code 2 with a reason for bad files and refused allocations.

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::PathBuf;

const GOLF7: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/workplaces/golf7.toml"
);
const SIX: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/workplaces/golf7-6tasks.toml"
);

fn cognicell() -> Command {
    Command::cargo_bin("cognicell").unwrap()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cognicell-hrta-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn simulate_prints_the_timeline() {
    cognicell()
        .args(["hrta", "simulate", GOLF7])
        .assert()
        .success()
        .stdout(predicate::str::contains("Walk to mounting location"))
        .stdout(predicate::str::contains("fitness"));
}

#[test]
fn json_has_the_documented_fields() {
    let out = cognicell()
        .args([
            "hrta", "simulate", SIX, "--worker", "1,5,3", "--robot", "4,2,6", "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["total_time_s"].as_f64().unwrap() > 0.0);
    let f = v["fitness"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&f));
    let agents = v["agents"].as_array().unwrap();
    assert_eq!(agents.len(), 2);
    for a in agents {
        for key in ["time_s", "walking_m", "waiting_s"] {
            assert!(a[key].as_f64().unwrap() >= 0.0, "{key}");
        }
        let skills = a["skills"].as_array().unwrap();
        assert_eq!(skills[0]["name"], "Initial position");
        assert!(skills.iter().all(|s| s["incr_s"].as_f64().unwrap() >= 0.0));
    }
    assert_eq!(agents[0]["tasks"], serde_json::json!([1, 5, 3]));
    let total: f64 = agents
        .iter()
        .map(|a| a["time_s"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(total, v["total_time_s"].as_f64().unwrap());
}

#[test]
fn writes_csv_svg_and_html() {
    let (csv, svg, html) = (temp("t.csv"), temp("t.svg"), temp("t.html"));
    cognicell()
        .args(["hrta", "simulate", GOLF7, "--csv"])
        .arg(&csv)
        .arg("--svg")
        .arg(&svg)
        .arg("--html")
        .arg(&html)
        .assert()
        .success();
    let csv = std::fs::read_to_string(csv).unwrap();
    assert!(csv.starts_with("agent,kind,task,skill,name,incr_s,total_s,incr_m,total_m,wait_s"));
    assert_eq!(csv.lines().count(), 17, "header + 16 terminated skills");
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("<polyline") && svg.trim_end().ends_with("</svg>")
    );
    let html = std::fs::read_to_string(html).unwrap();
    assert!(
        html.contains("<script>") && html.contains("const D = {") && !html.contains("src=\"http")
    );
}

#[test]
fn bad_file_exits_2_with_its_location() {
    let bad = temp("bad.toml");
    let text = std::fs::read_to_string(GOLF7)
        .unwrap()
        .replace("radius_m = 0.25", "radius_m = -0.25");
    std::fs::write(&bad, text).unwrap();
    cognicell()
        .args(["hrta", "simulate"])
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("bad.toml:"))
        .stderr(predicate::str::contains("agents[1].radius_m"));
    cognicell()
        .args(["hrta", "simulate", "no/such/file.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("cannot read"));
}

#[test]
fn refused_allocations_exit_2_with_the_reason() {
    cognicell()
        .args([
            "hrta", "simulate", SIX, "--worker", "1,2,4,5", "--robot", "3,6",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "task 3 (Visually check the fixation) cannot be done by robot",
        ));
    cognicell()
        .args([
            "hrta", "simulate", SIX, "--worker", "1,3,4", "--robot", "5,2,6",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("the order deadlocks"));
    cognicell()
        .args([
            "hrta", "simulate", SIX, "--worker", "1,6,3", "--robot", "5,2,4",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("task 5 must come after task 4"));
    cognicell()
        .args(["hrta", "simulate", SIX, "--worker", "1,2,3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is given to nobody"));
    cognicell()
        .args(["hrta", "simulate", SIX, "--worker", "1,2,x"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("not a task number"));
}

#[test]
fn unwritable_output_is_a_runtime_failure() {
    cognicell()
        .args(["hrta", "simulate", GOLF7, "--svg", "/nonexistent-dir/x.svg"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("cannot write"));
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = cognicell().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn optimize_exhaustive_json_and_files() {
    let (csv, svg) = (temp("opt.csv"), temp("opt.svg"));
    let v = json_of(&[
        "hrta",
        "optimize",
        SIX,
        "--method",
        "exhaustive",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(v["scenarios"]["scenarios"], 5040);
    assert_eq!(v["method"], "exhaustive");
    let worker: Vec<u64> = serde_json::from_value(v["worker"].clone()).unwrap();
    let robot: Vec<u64> = serde_json::from_value(v["robot"].clone()).unwrap();
    let mut all: Vec<u64> = worker.iter().chain(&robot).copied().collect();
    all.sort_unstable();
    assert_eq!(all, vec![1, 2, 3, 4, 5, 6]);
    assert!(worker.contains(&3), "the check is the worker's");
    assert!(v["total_time_s"].as_f64().unwrap() > 0.0);
    assert!(v["fitness"].as_f64().unwrap() > 0.5);
    assert_eq!(v["fitness_calls"], v["scenarios"]["simulated"]);
    let csv = std::fs::read_to_string(csv).unwrap();
    assert!(csv.starts_with("allocation,fitness,"));
    assert_eq!(
        csv.lines().count() as u64 - 1,
        v["requests"].as_u64().unwrap()
    );
    assert!(
        std::fs::read_to_string(svg)
            .unwrap()
            .contains("Pareto front")
    );
}

#[test]
fn optimize_ga_is_seeded() {
    let args = [
        "hrta", "optimize", SIX, "--method", "ga", "--seed", "3", "--json",
    ];
    let (mut a, mut b) = (json_of(&args), json_of(&args));
    a["elapsed_s"] = serde_json::Value::Null;
    b["elapsed_s"] = serde_json::Value::Null;
    assert_eq!(a, b);
    assert!(a["fitness_calls"].as_u64().unwrap() > 0);
    assert!(a["generations"].as_u64().unwrap() >= 3);
    cognicell()
        .args(["hrta", "optimize", SIX, "--repeat", "3"])
        .assert()
        .success()
        .stdout(predicate::str::contains("3 runs: best fitness"));
}

#[test]
fn optimize_refuses_bad_settings() {
    cognicell()
        .args([
            "hrta",
            "optimize",
            SIX,
            "--method",
            "exhaustive",
            "--repeat",
            "2",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--repeat runs the GA"));
    cognicell()
        .args(["hrta", "optimize", SIX, "--dist-pop", "1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("at least 2"));
    cognicell()
        .args(["hrta", "optimize", SIX, "--weights", "1,2"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--weights"));
}
