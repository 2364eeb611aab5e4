//! The explicit state graph and its DOT/SVG pictures (paper 1, Figure 3), and the
//! `cognicell graph` command.

use assert_cmd::Command;
use cognicell::cell::ModelSpec;
use cognicell::planner::{Criteria, StateGraph};
use predicates::prelude::*;

fn graph(model: &str, level: &str) -> StateGraph {
    let p = model.parse::<ModelSpec>().unwrap().generate();
    StateGraph::build(&p, &Criteria::builtin(level).unwrap(), 10_000).unwrap()
}

#[test]
fn plane_4_graph_is_figure_3_like() {
    let g = graph("plane-4", "basic");
    assert_eq!((g.state_count(), g.edge_count()), (16, 32));
    // manual steps in a 2x2 square: the last cube always, and the third cube after two
    // diagonal ones (both of its neighbours are placed, one along x and one along y)
    let manual = g.graph.edge_weights().filter(|e| e.manual).count();
    assert_eq!(manual, 4 + 4);
    insta::assert_snapshot!(g.to_dot());
}

#[test]
fn slab_5_svg_has_every_state_and_dashes_manual_steps() {
    let g = graph("slab-5", "basic");
    let svg = g.to_svg();
    assert!(svg.starts_with("<svg"));
    assert_eq!(svg.matches("<rect").count(), g.state_count());
    assert_eq!(svg.matches("<line").count(), g.edge_count());
    let dashed = g.graph.edge_weights().filter(|e| e.manual).count();
    assert_eq!(svg.matches("stroke-dasharray").count(), dashed);
    assert!(svg.contains(">1 2 3 4 5<"));
    insta::assert_snapshot!(svg);
}

#[test]
fn hard_criteria_prune_the_graph() {
    let basic = graph("plane-9", "basic");
    let adjacent = graph("plane-9", "scenario-1");
    assert_eq!(basic.state_count(), 512);
    assert!(adjacent.state_count() < basic.state_count());
    let too_big = StateGraph::build(
        &"plane-16".parse::<ModelSpec>().unwrap().generate(),
        &Criteria::default(),
        1000,
    );
    assert!(too_big.unwrap_err().to_string().contains("graph stats"));
}

#[test]
fn cli_draws_and_counts() {
    Command::cargo_bin("cognicell")
        .unwrap()
        .args(["graph", "--model", "plane-4", "--dot"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("digraph \"plane-4\""))
        .stdout(predicate::str::contains("style=dashed"));
    Command::cargo_bin("cognicell")
        .unwrap()
        .args(["graph", "--model", "tower-3", "--svg"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("<svg"));
    let out = Command::cargo_bin("cognicell")
        .unwrap()
        .args(["graph", "stats", "--model", "plane-12", "--json"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["states"], 4096);
    assert_eq!(v["edges"], 12 * 2048);
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
    assert!(v["peak_bytes"].as_u64().is_some());
    Command::cargo_bin("cognicell")
        .unwrap()
        .args([
            "graph",
            "stats",
            "--model",
            "slab-8",
            "--criteria",
            "scenario-2",
            "--method",
            "layers",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("states"));
}

#[test]
fn cli_bad_input_exits_2() {
    for args in [
        &["graph", "--model", "cube-4"][..],
        &[
            "graph",
            "stats",
            "--model",
            "plane-4",
            "--criteria",
            "no-such-level",
        ],
        &["graph"],
        &["graph", "--product", "/no/such/file.toml"],
    ] {
        Command::cargo_bin("cognicell")
            .unwrap()
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("error"));
    }
}
