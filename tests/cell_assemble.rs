//! The assembly cell under rule control: the study's models assemble completely with no
//! refused command, runs are reproducible, invalid commands are refused and counted.

use cognicell::cell::assemble::{AssembleOptions, assemble};
use cognicell::cell::conveyor::Supply;
use cognicell::cell::env::{CellConfig, CellEnv};
use cognicell::cell::levels::Levels;
use cognicell::cell::{ModelSpec, Product, study_models};
use cognicell::kernel::Agent;

fn model(name: &str) -> Product {
    name.parse::<ModelSpec>().unwrap().generate()
}

fn opts(levels: &[&str], supply: Supply, feed: usize, seed: u64) -> AssembleOptions {
    let mut o = AssembleOptions {
        levels: levels.iter().map(|s| s.to_string()).collect(),
        seed,
        ..Default::default()
    };
    o.cell.supply = supply;
    o.cell.feed = feed;
    o.cell.seed = seed;
    o.cell.distractors = if supply == Supply::Stochastic { 3 } else { 0 };
    o
}

const SCENARIO_1: &[&str] = &["basic", "adjacency"];
const SCENARIO_2: &[&str] = &["basic", "adjacency", "gripper"];

/// All 30 study models x both supplies x both scenarios x 3 seeds: complete, nothing refused.
#[test]
fn study_models_assemble_completely_without_refusals() {
    let lv = Levels::embedded();
    let mut runs = 0;
    for m in study_models() {
        let product = m.generate();
        for levels in [SCENARIO_1, SCENARIO_2] {
            for supply in [Supply::Deterministic, Supply::Stochastic] {
                for seed in 1..=3 {
                    let (r, _) = assemble(&product, &lv, &opts(levels, supply, 4, seed)).unwrap();
                    assert!(
                        r.complete,
                        "{m} {levels:?} {supply:?} seed {seed}:\n{}",
                        r.text()
                    );
                    assert_eq!(
                        r.refused, 0,
                        "{m} {levels:?} {supply:?} {seed}: {:?}",
                        r.refusals
                    );
                    assert_eq!(r.steps.len(), product.len());
                    runs += 1;
                }
            }
        }
    }
    assert_eq!(runs, 360);
}

#[test]
fn same_seed_same_run_other_seed_other_sequence() {
    let lv = Levels::embedded();
    let p = model("plane-16");
    let a = assemble(&p, &lv, &opts(&["basic"], Supply::Stochastic, 4, 7))
        .unwrap()
        .0;
    let b = assemble(&p, &lv, &opts(&["basic"], Supply::Stochastic, 4, 7))
        .unwrap()
        .0;
    assert_eq!(a.sequence(), b.sequence());
    assert_eq!(a.decisions, b.decisions);
    let seqs: std::collections::BTreeSet<Vec<String>> = (1..=6)
        .map(|s| {
            let r = assemble(&p, &lv, &opts(&["basic"], Supply::Stochastic, 4, s))
                .unwrap()
                .0;
            r.sequence().iter().map(|x| x.to_string()).collect()
        })
        .collect();
    assert!(
        seqs.len() > 1,
        "the basic level explores: seeds give different sequences"
    );
}

#[test]
fn gripper_scenario_has_manual_steps_and_scenario_1_has_none() {
    let lv = Levels::embedded();
    let p = model("plane-16");
    let r1 = assemble(&p, &lv, &opts(SCENARIO_1, Supply::Deterministic, 4, 1))
        .unwrap()
        .0;
    let r2 = assemble(&p, &lv, &opts(SCENARIO_2, Supply::Deterministic, 4, 1))
        .unwrap()
        .0;
    assert_eq!(r1.manual_steps, 0);
    assert!(r2.manual_steps > 0, "{}", r2.text());
    assert_eq!(r2.manual_positions.len(), r2.manual_steps);
    assert!(r2.human_mtm_seconds > 0.0 && r2.robot_mtm_seconds > 0.0);
}

#[test]
fn lower_first_strategy_fills_layers_in_order() {
    let lv = Levels::embedded();
    let p = model("block-16");
    for seed in 1..=3 {
        let r = assemble(
            &p,
            &lv,
            &opts(&["basic", "lower-first"], Supply::Deterministic, 16, seed),
        )
        .unwrap()
        .0;
        assert!(r.complete);
        let zs: Vec<f64> = r.steps.iter().map(|s| s.position[2]).collect();
        assert!(zs.windows(2).all(|w| w[0] <= w[1]), "{zs:?}");
    }
}

#[test]
fn row_first_strategy_builds_rows_in_order() {
    let lv = Levels::embedded();
    let p = model("plane-16");
    let r = assemble(
        &p,
        &lv,
        &opts(&["basic", "row-first"], Supply::Deterministic, 16, 3),
    )
    .unwrap()
    .0;
    assert!(r.complete);
    let ys: Vec<f64> = r.steps.iter().map(|s| s.position[1]).collect();
    assert!(ys.windows(2).all(|w| w[0] <= w[1]), "{ys:?}");
}

#[test]
fn invalid_command_is_refused_counted_and_not_applied() {
    let mut agent = Agent::new(1);
    let d = agent.load_text(
        "sp {bad*propose (state <s> ^superstate nil -^done yes) --> (<s> ^operator <o> + =) (<o> ^name bad)}\n\
         sp {bad*apply (state <s> ^operator.name bad ^io.output-link <ol>) --> (<ol> ^build <b>) (<b> ^component |c7| ^part |p1|) (<s> ^done yes)}",
    );
    assert!(d.is_empty(), "{d:?}");
    let mut env = CellEnv::new(model("slab-8"), CellConfig::default());
    agent.run_in(&mut env, Some(3));
    assert_eq!(env.refusals().len(), 1);
    assert_eq!(env.refusals()[0].reason, "bottom-neighbour-missing");
    assert!(env.steps().is_empty());
    let status: Vec<String> = agent
        .wm
        .iter()
        .filter(|(_, w)| agent.syms.to_text(w.attr) == "reason")
        .map(|(_, w)| agent.syms.to_text(w.value))
        .collect();
    assert_eq!(status, ["bottom-neighbour-missing"]);
}

#[test]
fn unknown_level_is_a_clear_error() {
    let e = assemble(
        &model("plane-4"),
        &Levels::embedded(),
        &opts(&["basic", "nope"], Supply::Deterministic, 1, 1),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("unknown level `nope`") && e.contains("adjacency"),
        "{e}"
    );
}

#[test]
fn bench_workloads_run_and_report_positive_times() {
    let (per, total) = cognicell::cell::bench::plane_24(4, 1);
    assert!(per > 0.0 && total >= per);
    let rows = cognicell::cell::bench::run();
    assert_eq!(rows.len(), 12);
    for (name, secs, unit) in rows {
        assert!(secs > 0.0);
        println!("{name}: {:.3} ms ({unit})", secs * 1e3);
    }
}

/// Level 2: every robot build runs as REACH, GRASP, MOVE, POSITION, RELEASE in the build
/// operator's no-change substate; the human's steps stay one command each.
#[test]
fn mtm_level_runs_each_robot_build_as_five_motions() {
    let lv = Levels::embedded();
    for m in ["plane-8", "slab-8", "tower-4"] {
        let levels = ["basic", "adjacency", "gripper", "mtm"];
        let (r, _) = assemble(&model(m), &lv, &opts(&levels, Supply::Stochastic, 2, 5)).unwrap();
        assert!(r.complete, "{}", r.text());
        assert_eq!(r.refused, 0, "{:?}", r.refusals);
        let robot = r.steps.len() - r.manual_steps;
        assert_eq!(
            r.commands,
            5 * robot + r.manual_steps + r.rotations as usize,
            "{m}"
        );
    }
}
