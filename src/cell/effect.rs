//! The planner's effect on the cell (paper 1's study, scenario 2): manual steps and where
//! the human comes in, with the graph-based planner and without, over models, supplies and
//! seeds (`cognicell planner-effect`).
//!
//! Every run uses the levels `basic,adjacency,gripper` (the gripper rule holds physically);
//! "on" adds the `planner` level with its criteria (`scenario-2` by default). The planner
//! is prepared once per model and shared by that model's runs.

use super::assemble::{AssembleError, AssembleOptions, PlannerChoice, assemble, prepare_planner};
use super::conveyor::Supply;
use super::levels::{CriteriaSource, Levels};
use super::report::AssemblyReport;
use super::{ModelSpec, ModelType};
use crate::planner::{ComponentSet, Query};
use std::fmt::Write;

/// What to measure.
#[derive(Clone, Debug)]
pub struct EffectOptions {
    /// Model types.
    pub types: Vec<ModelType>,
    /// Model sizes.
    pub sizes: Vec<usize>,
    /// Seeds of the agent's exploration and the stochastic supply.
    pub seeds: Vec<u64>,
    /// Supplies.
    pub supplies: Vec<Supply>,
    /// Parts within reach.
    pub feed: usize,
    /// Distractor parts in stochastic supply.
    pub distractors: usize,
    /// Distinct first steps the planner suggests.
    pub k: usize,
    /// Planning criteria (`None`: the levels file's choice, `scenario-2`).
    pub criteria: Option<CriteriaSource>,
}

impl Default for EffectOptions {
    /// Types 2–4 at sizes 8–24, deterministic and stochastic supply, seeds 1–5, k = 4, K = 5.
    fn default() -> Self {
        EffectOptions {
            types: vec![ModelType::Slab, ModelType::Block, ModelType::Stack],
            sizes: vec![8, 12, 16, 20, 24],
            seeds: (1..=5).collect(),
            supplies: vec![Supply::Deterministic, Supply::Stochastic],
            feed: 4,
            distractors: 3,
            k: 5,
            criteria: None,
        }
    }
}

/// Manual steps and their positions of one side (planner off or on).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Side {
    /// Mean manual steps per run.
    pub manual_mean: f64,
    /// Mean position of a manual step in the sequence, divided by the number of
    /// components (1 = the last step), pooled over all manual steps of all runs.
    pub position_mean: Option<f64>,
    /// Standard deviation of those positions (pooled): the spread of the human's turns.
    pub position_sd: Option<f64>,
    /// Runs that completed the product.
    pub complete: usize,
    /// Refused commands in all runs.
    pub refused: usize,
    /// Mean kernel time per run (without the planner), milliseconds.
    pub kernel_ms: f64,
    /// Mean planner query time per run, milliseconds.
    pub planner_ms: f64,
}

/// One model's row.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EffectRow {
    /// The model, e.g. `slab-16`.
    pub model: String,
    /// The type number (2–4 in the study).
    pub model_type: u8,
    /// Components.
    pub size: usize,
    /// Runs per side (supplies × seeds).
    pub runs: usize,
    /// Without the planner.
    pub off: Side,
    /// With the planner.
    pub on: Side,
    /// The fewest manual steps any valid sequence needs, by the planner from the empty
    /// state (`None` when its ranking is not exact).
    pub optimum: Option<usize>,
    /// Change of the mean manual steps from off to on, percent (negative: fewer).
    pub change_percent: Option<f64>,
    /// The planner's one-time preparation, seconds.
    pub prepare_seconds: f64,
    /// Its preparation mode (`dense`, `sparse`, `heuristic`).
    pub mode: String,
}

fn side(runs: &[AssemblyReport]) -> Side {
    let n = runs.len().max(1) as f64;
    let positions: Vec<f64> = runs
        .iter()
        .flat_map(|r| {
            let c = r.components.max(1) as f64;
            r.manual_positions.iter().map(move |&p| p as f64 / c)
        })
        .collect();
    let (mean, sd) = if positions.is_empty() {
        (None, None)
    } else {
        let m = positions.iter().sum::<f64>() / positions.len() as f64;
        let v = positions.iter().map(|p| (p - m).powi(2)).sum::<f64>() / positions.len() as f64;
        (Some(m), Some(v.sqrt()))
    };
    Side {
        manual_mean: runs.iter().map(|r| r.manual_steps as f64).sum::<f64>() / n,
        position_mean: mean,
        position_sd: sd,
        complete: runs.iter().filter(|r| r.complete).count(),
        refused: runs.iter().map(|r| r.refused).sum(),
        kernel_ms: runs.iter().map(|r| r.kernel_seconds).sum::<f64>() * 1e3 / n,
        planner_ms: runs.iter().map(|r| r.planner_seconds).sum::<f64>() * 1e3 / n,
    }
}

/// The levels of every run (scenario 2 of the paper), the planner's added for the runs with it.
pub const SCENARIO: [&str; 3] = ["basic", "adjacency", "gripper"];

/// Run the grid: one row per model, in the order of `opts.types` then `opts.sizes`.
pub fn planner_effect(
    levels: &Levels,
    opts: &EffectOptions,
) -> Result<Vec<EffectRow>, AssembleError> {
    let scenario: Vec<String> = SCENARIO.map(String::from).to_vec();
    let mut rows = Vec::new();
    for &t in &opts.types {
        for &size in &opts.sizes {
            let spec = ModelSpec::new(t, size);
            let product = spec.generate();
            let base = PlannerChoice {
                k: opts.k,
                criteria: opts.criteria.clone(),
                ..PlannerChoice::default()
            };
            let mut with_planner = scenario.clone();
            with_planner.extend(levels.planner_level().map(|l| l.name.clone()));
            let (planner, _) = prepare_planner(&product, levels, &with_planner, &base)?;
            let best = planner
                .suggest(&Query::new(ComponentSet::new(), 1))
                .map_err(|e| AssembleError::Planner(e.to_string()))?;
            let optimum = best
                .exact
                .then(|| best.suggestions.first())
                .flatten()
                .map(|s| s.path.iter().filter(|p| p.manual).count());
            let (mut off, mut on) = (Vec::new(), Vec::new());
            for &supply in &opts.supplies {
                for &seed in &opts.seeds {
                    let mut o = AssembleOptions {
                        levels: scenario.clone(),
                        seed,
                        ..AssembleOptions::default()
                    };
                    o.cell.supply = supply;
                    o.cell.feed = opts.feed.max(1);
                    o.cell.seed = seed;
                    o.cell.distractors = if supply == Supply::Stochastic {
                        opts.distractors
                    } else {
                        0
                    };
                    off.push(assemble(&product, levels, &o)?.0);
                    o.planner = Some(PlannerChoice {
                        prepared: Some(planner.clone()),
                        ..base.clone()
                    });
                    on.push(assemble(&product, levels, &o)?.0);
                }
            }
            let (off, on) = (side(&off), side(&on));
            let change_percent = (off.manual_mean > 0.0)
                .then(|| (on.manual_mean - off.manual_mean) / off.manual_mean * 100.0);
            rows.push(EffectRow {
                model: spec.to_string(),
                model_type: t.number(),
                size,
                runs: opts.supplies.len() * opts.seeds.len(),
                off,
                on,
                optimum,
                change_percent,
                prepare_seconds: planner.preparation().seconds,
                mode: planner.preparation().mode.clone(),
            });
        }
    }
    Ok(rows)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// The rows as a table, with a line of means per type and over all rows.
pub fn table(rows: &[EffectRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<10} {:>4} {:>10} {:>9} {:>8} {:>7} {:>15} {:>15} {:>9} {:>10}",
        "model",
        "runs",
        "manual off",
        "manual on",
        "change",
        "optimum",
        "human pos off",
        "human pos on",
        "complete",
        "planner ms"
    );
    let line = |s: &mut String, name: &str, rs: &[&EffectRow]| {
        let n = rs.len().max(1) as f64;
        let mean = |f: &dyn Fn(&EffectRow) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / n;
        let mean_opt = |f: &dyn Fn(&EffectRow) -> Option<f64>| {
            let v: Vec<f64> = rs.iter().filter_map(|r| f(r)).collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        };
        let off = mean(&|r| r.off.manual_mean);
        let on = mean(&|r| r.on.manual_mean);
        let change = (off > 0.0).then(|| (on - off) / off * 100.0);
        let pos = |m: Option<f64>, sd: Option<f64>| match (m, sd) {
            (Some(m), Some(sd)) => format!("{m:.2} ± {sd:.2}"),
            _ => "-".into(),
        };
        let runs: usize = rs.iter().map(|r| r.runs).sum();
        let complete: usize = rs.iter().map(|r| r.off.complete.min(r.on.complete)).sum();
        let optimum: Option<f64> = rs
            .iter()
            .map(|r| r.optimum.map(|o| o as f64))
            .sum::<Option<f64>>()
            .map(|t| t / n);
        let _ = writeln!(
            s,
            "{:<10} {:>4} {:>10.2} {:>9.2} {:>8} {:>7} {:>15} {:>15} {:>9} {:>10.3}",
            name,
            if rs.len() == 1 { rs[0].runs } else { runs },
            off,
            on,
            change.map_or("-".into(), |c| format!("{c:+.1}%")),
            opt(optimum, if rs.len() == 1 { 0 } else { 2 }),
            pos(
                mean_opt(&|r| r.off.position_mean),
                mean_opt(&|r| r.off.position_sd)
            ),
            pos(
                mean_opt(&|r| r.on.position_mean),
                mean_opt(&|r| r.on.position_sd)
            ),
            format!(
                "{complete}/{}",
                if rs.len() == 1 { rs[0].runs } else { runs }
            ),
            mean(&|r| r.on.planner_ms),
        );
    };
    let mut types: Vec<u8> = rows.iter().map(|r| r.model_type).collect();
    types.dedup();
    for t in &types {
        let of_type: Vec<&EffectRow> = rows.iter().filter(|r| r.model_type == *t).collect();
        for r in &of_type {
            line(&mut s, &r.model, std::slice::from_ref(r));
        }
        if of_type.len() > 1 {
            let name = ModelType::ALL
                .iter()
                .find(|m| m.number() == *t)
                .map_or("type".into(), |m| format!("{} mean", m.name()));
            line(&mut s, &name, &of_type);
        }
    }
    if types.len() > 1 {
        let all: Vec<&EffectRow> = rows.iter().collect();
        line(&mut s, "all mean", &all);
    }
    s
}

/// The rows as CSV, one line per model.
pub fn csv(rows: &[EffectRow]) -> String {
    let mut s = String::from(
        "model,type,size,runs,manual_off,manual_on,change_percent,optimum,position_off,position_sd_off,position_on,position_sd_on,complete_off,complete_on,refused_off,refused_on,kernel_ms_off,kernel_ms_on,planner_ms_on,prepare_s,mode\n",
    );
    for r in rows {
        let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.4}"));
        let _ = writeln!(
            s,
            "{},{},{},{},{:.3},{:.3},{},{},{},{},{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.3},{}",
            r.model,
            r.model_type,
            r.size,
            r.runs,
            r.off.manual_mean,
            r.on.manual_mean,
            o(r.change_percent),
            r.optimum.map_or(String::new(), |x| x.to_string()),
            o(r.off.position_mean),
            o(r.off.position_sd),
            o(r.on.position_mean),
            o(r.on.position_sd),
            r.off.complete,
            r.on.complete,
            r.off.refused,
            r.on.refused,
            r.off.kernel_ms,
            r.on.kernel_ms,
            r.on.planner_ms,
            r.prepare_seconds,
            r.mode
        );
    }
    s
}
