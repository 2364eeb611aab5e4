//! `cognicell assemble`, `compare` and `demo`: run the assembly cell under rule control and
//! report the sequence, manual steps, MTM times and the kernel's counters.

use crate::cell::assemble::{AssembleOptions, PlannerChoice, assemble};
use crate::cell::conveyor::Supply;
use crate::cell::file::load_product;
use crate::cell::levels::{CriteriaSource, Levels};
use crate::cell::report::AssemblyReport;
use crate::cell::{ModelSpec, Product};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// The cell set-up shared by `assemble` and `compare`.
#[derive(Args, Debug, Clone)]
pub struct CellArgs {
    /// A generated model: plane-16, slab-8, block-12, stack-24, tower-4, ...
    #[arg(long, conflicts_with = "product", default_value = "plane-8")]
    pub model: String,
    /// A product file (.toml, .json, .ldr, .mpd) instead of a model.
    #[arg(long)]
    pub product: Option<PathBuf>,
    /// `deterministic` (in the order needed) or `stochastic` (seeded order, distractors).
    #[arg(long, default_value = "deterministic")]
    pub supply: Supply,
    /// Parts within reach on the conveyor (k).
    #[arg(long, default_value_t = 4)]
    pub feed: usize,
    /// Distractor parts mixed into stochastic supply.
    #[arg(long, default_value_t = 3)]
    pub distractors: usize,
    /// Seed of the agent's exploration and the stochastic supply.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A levels.toml of your own (its rule files are read relative to it).
    #[arg(long)]
    pub rules: Option<PathBuf>,
    /// Decision limit.
    #[arg(long, default_value_t = 10_000)]
    pub max_decisions: u64,
}

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

/// The graph-based planner's options.
#[derive(Args, Debug, Clone)]
pub struct PlannerArgs {
    /// Consult the graph-based planner (adds the `planner` level); `off` removes any
    /// planner level. Default: off, unless `--levels` names the planner level.
    #[arg(long)]
    pub planner: Option<Switch>,
    /// Distinct first steps the planner suggests (K).
    #[arg(long, default_value_t = 5)]
    pub k: usize,
    /// Reject suggestions costing more than this above the best one.
    #[arg(long, allow_negative_numbers = true)]
    pub planner_threshold: Option<f64>,
    /// Planning criteria: a built-in name (basic, scenario-1, scenario-2, human-robot,
    /// strategies) or a TOML file; default: the levels file's choice for the levels.
    #[arg(long)]
    pub criteria: Option<String>,
}

impl PlannerArgs {
    /// Apply to assembly options (levels already set); errors are bad input.
    pub fn apply(&self, o: &mut AssembleOptions, levels: &Levels) -> Result<(), String> {
        if self.k == 0 {
            return Err("--k: expected at least 1 suggestion, found 0".into());
        }
        if let Some(t) = self.planner_threshold
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(format!(
                "--planner-threshold: expected a cost of 0 or more, found {t}"
            ));
        }
        let on = match self.planner {
            Some(Switch::On) => true,
            Some(Switch::Off) => {
                o.levels.retain(|n| !levels.get(n).is_ok_and(|l| l.planner));
                false
            }
            None => levels.planner(&o.levels),
        };
        if on {
            o.planner = Some(PlannerChoice {
                k: self.k,
                threshold: self.planner_threshold,
                criteria: self.criteria.as_deref().map(CriteriaSource::parse),
                prepared: None,
            });
        } else if self.criteria.is_some() || self.planner_threshold.is_some() {
            return Err(
                "--criteria and --planner-threshold need the planner: add --planner on".into(),
            );
        }
        Ok(())
    }
}

/// `cognicell assemble`.
#[derive(Args, Debug)]
pub struct AssembleArgs {
    /// The cell.
    #[command(flatten)]
    pub cell: CellArgs,
    /// The planner.
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Knowledge levels, comma-separated, in load order.
    #[arg(long, default_value = "basic,adjacency,gripper", value_delimiter = ',')]
    pub levels: Vec<String>,
    /// Print the Soar trace at this watch level (1: decisions).
    #[arg(long)]
    pub watch: Option<u8>,
    /// Write the JSON Lines trace to this file.
    #[arg(long)]
    pub trace_json: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cognicell compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The cell.
    #[command(flatten)]
    pub cell: CellArgs,
    /// Level sets separated by `;`, each comma-separated.
    #[arg(
        long,
        default_value = "basic;basic,adjacency;basic,adjacency,gripper;basic,adjacency,gripper,lower-first,row-first"
    )]
    pub sets: String,
    /// Print CSV instead of a table.
    #[arg(long)]
    pub csv: bool,
}

fn product_of(c: &CellArgs) -> Result<Product, String> {
    match &c.product {
        Some(p) => load_product(p).map_err(|e| e.to_string()),
        None => c
            .model
            .parse::<ModelSpec>()
            .map(|m| m.generate())
            .map_err(|e| format!("--model: {e}")),
    }
}

fn levels_of(c: &CellArgs) -> Result<Levels, String> {
    match &c.rules {
        Some(p) => Levels::from_file(p).map_err(|e| e.to_string()),
        None => Ok(Levels::embedded()),
    }
}

fn options(c: &CellArgs, levels: &[String]) -> AssembleOptions {
    let mut o = AssembleOptions {
        levels: levels.to_vec(),
        seed: c.seed,
        max_decisions: c.max_decisions,
        ..Default::default()
    };
    o.cell.supply = c.supply;
    o.cell.feed = c.feed.max(1);
    o.cell.seed = c.seed;
    o.cell.distractors = c.distractors;
    o
}

fn bad(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

/// Run `cognicell assemble`.
pub fn run(a: &AssembleArgs) -> ExitCode {
    let (product, levels) = match (product_of(&a.cell), levels_of(&a.cell)) {
        (Ok(p), Ok(l)) => (p, l),
        (Err(e), _) | (_, Err(e)) => return bad(e),
    };
    let mut o = options(&a.cell, &a.levels);
    if let Err(e) = a.planner.apply(&mut o, &levels) {
        return bad(e);
    }
    if a.cell.rules.is_some() {
        match crate::cell::assemble::rule_warnings(&levels, &o) {
            Ok(warnings) => warnings.iter().for_each(|w| eprintln!("{w}")),
            Err(e) => return bad(e),
        }
    }
    o.watch = a.watch.unwrap_or(0);
    o.capture = a.watch.is_some();
    let trace_json = match &a.trace_json {
        Some(p) => match std::fs::File::create(p) {
            Ok(f) => Some(f),
            Err(e) => return bad(format!("{}: {e}", p.display())),
        },
        None => None,
    };
    let result = crate::cell::assemble::assemble_with(&product, &levels, &o, trace_json);
    match result {
        Ok((r, trace)) => {
            if a.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&r).expect("report serializes")
                );
            } else {
                print!("{trace}");
                print!("{}", r.text());
            }
            if r.complete {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => bad(e),
    }
}

/// Run `cognicell compare`.
pub fn compare(a: &CompareArgs) -> ExitCode {
    let (product, levels) = match (product_of(&a.cell), levels_of(&a.cell)) {
        (Ok(p), Ok(l)) => (p, l),
        (Err(e), _) | (_, Err(e)) => return bad(e),
    };
    let mut rows: Vec<AssemblyReport> = Vec::new();
    // A user's rule files: each set's warnings, every line once.
    let mut warned: std::collections::HashSet<String> = Default::default();
    for set in a.sets.split(';').filter(|s| !s.trim().is_empty()) {
        let names: Vec<String> = set.split(',').map(|s| s.trim().to_string()).collect();
        if a.cell.rules.is_some() {
            match crate::cell::assemble::rule_warnings(&levels, &options(&a.cell, &names)) {
                Ok(warnings) => warnings
                    .into_iter()
                    .filter(|w| warned.insert(w.clone()))
                    .for_each(|w| eprintln!("{w}")),
                Err(e) => return bad(e),
            }
        }
        match assemble(&product, &levels, &options(&a.cell, &names)) {
            Ok((r, _)) => rows.push(r),
            Err(e) => return bad(e),
        }
    }
    if a.csv {
        println!(
            "levels,complete,steps,refused,manual_steps,robot_mtm_s,human_mtm_s,decisions,elaboration_cycles,firings,kernel_ms"
        );
        for r in &rows {
            println!(
                "\"{}\",{},{},{},{},{:.3},{:.3},{},{},{},{:.3}",
                r.levels.join(","),
                r.complete,
                r.steps.len(),
                r.refused,
                r.manual_steps,
                r.robot_mtm_seconds,
                r.human_mtm_seconds,
                r.decisions,
                r.elaboration_cycles,
                r.firings,
                r.kernel_seconds * 1e3
            );
        }
    } else {
        println!(
            "{:<48} {:>5} {:>5} {:>7} {:>6} {:>8} {:>8} {:>9} {:>7} {:>9}",
            "levels",
            "done",
            "steps",
            "refused",
            "manual",
            "robot s",
            "human s",
            "decisions",
            "firings",
            "kernel ms"
        );
        for r in &rows {
            println!(
                "{:<48} {:>5} {:>5} {:>7} {:>6} {:>8.3} {:>8.3} {:>9} {:>7} {:>9.3}",
                r.levels.join(","),
                if r.complete { "yes" } else { "no" },
                r.steps.len(),
                r.refused,
                r.manual_steps,
                r.robot_mtm_seconds,
                r.human_mtm_seconds,
                r.decisions,
                r.firings,
                r.kernel_seconds * 1e3
            );
        }
    }
    ExitCode::SUCCESS
}

/// Run `cognicell demo`: plane-8 with basic, adjacency and gripper knowledge, embedded rules.
pub fn demo() -> ExitCode {
    let product = ModelSpec::new(crate::cell::ModelType::Plane, 8).generate();
    let names: Vec<String> = ["basic", "adjacency", "gripper"].map(String::from).to_vec();
    let mut o = AssembleOptions {
        levels: names,
        ..Default::default()
    };
    o.cell.feed = 4;
    match assemble(&product, &Levels::embedded(), &o) {
        Ok((r, _)) => {
            println!(
                "The cell assembles {} (8 unit cubes, one layer) under rule control:",
                r.product
            );
            println!("basic knowledge, the adjacency rule and the robot's gripper rule.\n");
            print!("{}", r.text());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// `cognicell planner-effect`.
#[derive(Args, Debug)]
pub struct EffectArgs {
    /// Model types by name or number (slab or 2, block or 3, stack or 4, ...).
    #[arg(long, default_value = "slab,block,stack", value_delimiter = ',')]
    pub types: Vec<String>,
    /// Model sizes.
    #[arg(long, default_value = "8,12,16,20,24", value_delimiter = ',')]
    pub sizes: Vec<usize>,
    /// Seeds (of the agent's exploration and the stochastic supply).
    #[arg(long, default_value = "1,2,3,4,5", value_delimiter = ',')]
    pub seeds: Vec<u64>,
    /// Supplies.
    #[arg(
        long,
        default_value = "deterministic,stochastic",
        value_delimiter = ','
    )]
    pub supply: Vec<Supply>,
    /// Parts within reach on the conveyor (k).
    #[arg(long, default_value_t = 4)]
    pub feed: usize,
    /// Distractor parts mixed into stochastic supply.
    #[arg(long, default_value_t = 3)]
    pub distractors: usize,
    /// Distinct first steps the planner suggests (K).
    #[arg(long, default_value_t = 5)]
    pub k: usize,
    /// Planning criteria (default: the levels file's choice, scenario-2).
    #[arg(long)]
    pub criteria: Option<String>,
    /// A levels.toml of your own.
    #[arg(long)]
    pub rules: Option<PathBuf>,
    /// Print CSV instead of a table.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print the rows as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Run `cognicell planner-effect`.
pub fn effect(a: &EffectArgs) -> ExitCode {
    use crate::cell::ModelType;
    use crate::cell::effect::{EffectOptions, csv, planner_effect, table};
    let mut types = Vec::new();
    for t in &a.types {
        let l = t.trim().to_ascii_lowercase();
        match ModelType::ALL
            .into_iter()
            .find(|m| m.name() == l || m.number().to_string() == l)
        {
            Some(m) => types.push(m),
            None => {
                return bad(format!(
                    "--types: unknown model type `{t}` (expected plane, slab, block, stack, tower or 1-5)"
                ));
            }
        }
    }
    if let Some(s) = a.sizes.iter().find(|&&s| s == 0 || s > 64) {
        return bad(format!("--sizes: expected sizes from 1 to 64, found {s}"));
    }
    if a.k == 0 {
        return bad("--k: expected at least 1 suggestion, found 0");
    }
    let levels = match &a.rules {
        Some(p) => match Levels::from_file(p) {
            Ok(l) => l,
            Err(e) => return bad(e),
        },
        None => Levels::embedded(),
    };
    if a.rules.is_some() {
        // The runs load the scenario's levels with the planner's.
        let o = AssembleOptions {
            levels: crate::cell::effect::SCENARIO.map(String::from).to_vec(),
            planner: Some(PlannerChoice::default()),
            ..Default::default()
        };
        match crate::cell::assemble::rule_warnings(&levels, &o) {
            Ok(warnings) => warnings.iter().for_each(|w| eprintln!("{w}")),
            Err(e) => return bad(e),
        }
    }
    let opts = EffectOptions {
        types,
        sizes: a.sizes.clone(),
        seeds: a.seeds.clone(),
        supplies: a.supply.clone(),
        feed: a.feed.max(1),
        distractors: a.distractors,
        k: a.k,
        criteria: a.criteria.as_deref().map(CriteriaSource::parse),
    };
    match planner_effect(&levels, &opts) {
        Ok(rows) => {
            if a.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&rows).expect("rows serialize")
                );
            } else if a.csv {
                print!("{}", csv(&rows));
            } else {
                println!(
                    "Manual steps without and with the graph-based planner (levels basic,adjacency,gripper;"
                );
                println!(
                    "feed {}, K = {}, seeds {:?}, supply {}). Human position: mean ± sd of manual-step",
                    opts.feed,
                    opts.k,
                    opts.seeds,
                    a.supply
                        .iter()
                        .map(|s| match s {
                            Supply::Deterministic => "deterministic",
                            Supply::Stochastic => "stochastic",
                        })
                        .collect::<Vec<_>>()
                        .join("+")
                );
                println!(
                    "positions / n (1 = last step); optimum: fewest manual steps of any valid sequence.\n"
                );
                print!("{}", table(&rows));
            }
            ExitCode::SUCCESS
        }
        Err(e) => bad(e),
    }
}
