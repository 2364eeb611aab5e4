//! `cognicell hrta ...`: simulate a human-robot workplace from its TOML file (timeline,
//! totals, fitness; CSV, JSON, SVG and HTML pictures). A thin layer over `crate::hrta`.

use crate::hrta::optimize::{self, Method, ga::GaParams};
use crate::hrta::report::Report;
use crate::hrta::{self, Allocation, HrtaError, Weights, Workplace};
use clap::{Args, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The `hrta` subcommands.
#[derive(Subcommand, Debug)]
pub enum HrtaCommand {
    /// Simulate one cycle of a workplace and report timeline, walking, waiting and fitness.
    Simulate(SimulateArgs),
    /// Find the best task allocation (two-layer GA or exhaustive search).
    Optimize(OptimizeArgs),
}

/// Search methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Paper 2's two-layer genetic algorithm.
    Ga,
    /// Every distribution and every feasible order (small workplaces).
    Exhaustive,
}

/// `cognicell hrta optimize`.
#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// The workplace file (TOML).
    pub workplace: PathBuf,
    /// Search method.
    #[arg(long, value_enum, default_value = "ga")]
    pub method: MethodArg,
    /// Random seed of the GA.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run the GA this many times with seeds seed, seed+1, ... and summarize.
    #[arg(long, value_name = "N")]
    pub repeat: Option<usize>,
    /// Fitness weights `progress,waiting,distance` (default from the file, else 0.5,0.1,0.4).
    #[arg(long, value_name = "WP,WT,WS")]
    pub weights: Option<String>,
    /// Write every evaluated allocation as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the Pareto scatter (time, walking, ergonomic load) as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// GA: distribution population.
    #[arg(long, default_value_t = 6)]
    pub dist_pop: usize,
    /// GA: distribution crossover fraction.
    #[arg(long, default_value_t = 0.65)]
    pub dist_xover: f64,
    /// GA: sequence population.
    #[arg(long, default_value_t = 8)]
    pub seq_pop: usize,
    /// GA: sequence crossover fraction.
    #[arg(long, default_value_t = 0.4)]
    pub seq_xover: f64,
    /// GA: stop when the best improved by less than this ...
    #[arg(long, default_value_t = 0.005)]
    pub tol: f64,
    /// GA: ... over this many generations.
    #[arg(long, default_value_t = 2)]
    pub stall: usize,
    /// GA: at most this many generations per layer.
    #[arg(long, default_value_t = 50)]
    pub max_gen: usize,
    /// GA: elite individuals kept per generation.
    #[arg(long, default_value_t = 1)]
    pub elite: usize,
    /// GA: sample distributions as paper 2 does (any agent per task; incapable ones score 0)
    /// instead of only from the agents able to do each task.
    #[arg(long)]
    pub any_agent: bool,
}

/// Which agent does which tasks (shared by the subcommands).
#[derive(Args, Debug, Clone, Default)]
pub struct AllocationArgs {
    /// Tasks of the (first) worker, in order, e.g. `1,3,6`.
    #[arg(long, value_name = "TASKS")]
    pub worker: Option<String>,
    /// Tasks of the (first) robot, in order, e.g. `2,4,5`.
    #[arg(long, value_name = "TASKS")]
    pub robot: Option<String>,
    /// Tasks of any agent by id, e.g. `--assign robot2=4,5` (repeatable).
    #[arg(long, value_name = "AGENT=TASKS")]
    pub assign: Vec<String>,
}

/// `cognicell hrta simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The workplace file (TOML).
    pub workplace: PathBuf,
    /// The allocation (default: the file's `[allocation]`, or everything to a lone agent).
    #[command(flatten)]
    pub alloc: AllocationArgs,
    /// Fitness weights `progress,waiting,distance` (default from the file, else 0.5,0.1,0.4).
    #[arg(long, value_name = "WP,WT,WS")]
    pub weights: Option<String>,
    /// Write an SVG of the layout, paths and waypoints.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write a self-contained HTML page animating the cycle.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Write the terminated-skill timeline as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Print JSON instead of the text table.
    #[arg(long)]
    pub json: bool,
}

/// Run an `hrta` subcommand.
pub fn run(cmd: HrtaCommand) -> ExitCode {
    let result = match cmd {
        HrtaCommand::Simulate(args) => simulate(&args),
        HrtaCommand::Optimize(args) => optimize_cmd(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input_error() { 2 } else { 1 })
        }
    }
}

fn simulate(args: &SimulateArgs) -> Result<(), HrtaError> {
    let wp = hrta::load(&args.workplace)?;
    let alloc = allocation(&wp, &args.alloc)?;
    alloc.check(&wp)?;
    let weights = parse_weights(args.weights.as_deref(), &wp)?;
    let report = Report::simulate(&wp, &alloc, &weights);
    if let Some(path) = &args.csv {
        let csv = report
            .to_csv()
            .map_err(|e| HrtaError::Usage(format!("cannot write CSV: {e}")))?;
        write(path, &csv)?;
    }
    if let Some(path) = &args.svg {
        write(path, &hrta::render::svg(&wp, &report))?;
    }
    if let Some(path) = &args.html {
        write(path, &hrta::render::html(&wp, &report))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.to_json()).unwrap_or_default()
        );
    } else {
        print!("{}", report.to_text());
    }
    Ok(())
}

fn ga_params(args: &OptimizeArgs, seed: u64) -> GaParams {
    GaParams {
        dist_population: args.dist_pop,
        dist_crossover: args.dist_xover,
        seq_population: args.seq_pop,
        seq_crossover: args.seq_xover,
        tolerance: args.tol,
        stall_generations: args.stall,
        max_generations: args.max_gen,
        elite: args.elite,
        capable_only: !args.any_agent,
        seed,
    }
}

fn optimize_cmd(args: &OptimizeArgs) -> Result<(), HrtaError> {
    let wp = hrta::load(&args.workplace)?;
    let weights = parse_weights(args.weights.as_deref(), &wp)?;
    if let Some(n) = args.repeat {
        if args.method != MethodArg::Ga {
            return Err(HrtaError::Usage(
                "--repeat runs the GA; use it with --method ga".into(),
            ));
        }
        return repeat(args, &wp, &weights, n);
    }
    let method = match args.method {
        MethodArg::Ga => Method::Ga(ga_params(args, args.seed)),
        MethodArg::Exhaustive => Method::Exhaustive,
    };
    let r = optimize::optimize(&wp, &weights, method, true)?;
    if let Some(path) = &args.csv {
        let csv = r
            .to_csv(&wp)
            .map_err(|e| HrtaError::Usage(format!("cannot write CSV: {e}")))?;
        write(path, &csv)?;
    }
    if let Some(path) = &args.svg {
        write(path, &r.pareto_svg(&wp))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r.to_json(&wp)).unwrap_or_default()
        );
    } else {
        print!("{}", r.to_text(&wp));
    }
    Ok(())
}

/// `--repeat N`: the GA with N seeds, one line each and a summary.
fn repeat(
    args: &OptimizeArgs,
    wp: &Workplace,
    weights: &Weights,
    n: usize,
) -> Result<(), HrtaError> {
    let mut runs = Vec::new();
    for k in 0..n as u64 {
        let seed = args.seed + k;
        let r = optimize::optimize(wp, weights, Method::Ga(ga_params(args, seed)), false)?;
        runs.push((seed, r));
    }
    let best = runs
        .iter()
        .map(|(_, r)| r.best.fitness.value)
        .fold(0.0, f64::max);
    let mut calls: Vec<usize> = runs.iter().map(|(_, r)| r.simulations).collect();
    calls.sort_unstable();
    let median = calls.get(calls.len() / 2).copied().unwrap_or(0);
    let hits = runs
        .iter()
        .filter(|(_, r)| r.best.fitness.value >= best - 1e-12)
        .count();
    if args.json {
        let v: Vec<serde_json::Value> = runs
            .iter()
            .map(|(seed, r)| {
                let mut j = r.to_json(wp);
                j["seed"] = serde_json::json!(seed);
                j.as_object_mut().map(|o| o.remove("pareto"));
                j
            })
            .collect();
        let out = serde_json::json!({
            "runs": v, "best_fitness": best, "runs_reaching_best": hits, "median_fitness_calls": median,
        });
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
        return Ok(());
    }
    println!(
        "{:>6} {:>8} {:>7} {:>6} {:>5}  allocation",
        "seed", "fitness", "time s", "calls", "gens"
    );
    for (seed, r) in &runs {
        let alloc: Vec<String> = wp
            .agents
            .iter()
            .enumerate()
            .map(|(a, g)| format!("{}={:?}", g.id, r.best.allocation.numbers(a)))
            .collect();
        println!(
            "{seed:>6} {:>8.4} {:>7.2} {:>6} {:>5}  {}",
            r.best.fitness.value,
            r.best.total_time_s,
            r.simulations,
            r.history.len(),
            alloc.join(" ")
        );
    }
    println!(
        "{n} runs: best fitness {best:.4} reached by {hits}; median fitness calls {median} (min {}, max {})",
        calls.first().unwrap_or(&0),
        calls.last().unwrap_or(&0)
    );
    Ok(())
}

/// Write an output file; failures are runtime errors (exit 1).
pub fn write(path: &Path, text: &str) -> Result<(), HrtaError> {
    std::fs::write(path, text).map_err(|source| HrtaError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Parse `--weights 0.5,0.1,0.4` (default: the workplace's own).
pub fn parse_weights(text: Option<&str>, wp: &Workplace) -> Result<Weights, HrtaError> {
    let Some(text) = text else {
        return Ok(wp.weights);
    };
    let v: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            HrtaError::Usage(format!(
                "--weights `{text}`: expected three numbers like 0.5,0.1,0.4"
            ))
        })?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite() || *x < 0.0) || v.iter().sum::<f64>() <= 0.0
    {
        return Err(HrtaError::Usage(format!(
            "--weights `{text}`: expected three non-negative numbers (not all zero) like 0.5,0.1,0.4"
        )));
    }
    Ok(Weights {
        progress: v[0],
        waiting: v[1],
        distance: v[2],
    })
}

/// The allocation from the flags, the file, or everything to a lone agent.
pub fn allocation(wp: &Workplace, args: &AllocationArgs) -> Result<Allocation, HrtaError> {
    let n = wp.tasks.len();
    if args.worker.is_none() && args.robot.is_none() && args.assign.is_empty() {
        if let Some(a) = &wp.default_allocation {
            return Ok(a.clone());
        }
        if wp.agents.len() == 1 {
            return Ok(Allocation::all_to(wp, 0));
        }
        return Err(HrtaError::Usage(
            "the workplace has several agents and no [allocation]: give --worker/--robot or --assign"
                .into(),
        ));
    }
    let mut sequences = vec![Vec::new(); wp.agents.len()];
    for (flag, kind, text) in [
        ("--worker", hrta::AgentKind::Worker, &args.worker),
        ("--robot", hrta::AgentKind::Robot, &args.robot),
    ] {
        if let Some(text) = text {
            let a = wp
                .agents
                .iter()
                .position(|g| g.kind == kind)
                .ok_or_else(|| {
                    HrtaError::Usage(format!("{flag}: the workplace has no {}", kind.name()))
                })?;
            sequences[a] = Allocation::parse_list(text, n)?;
        }
    }
    for item in &args.assign {
        let (id, tasks) = item.split_once('=').ok_or_else(|| {
            HrtaError::Usage(format!(
                "--assign `{item}`: expected AGENT=TASKS, e.g. robot=2,4"
            ))
        })?;
        let a = wp.agent_index(id.trim()).ok_or_else(|| {
            let ids: Vec<&str> = wp.agents.iter().map(|g| g.id.as_str()).collect();
            HrtaError::Usage(format!(
                "--assign: no agent `{id}` (agents: {})",
                ids.join(", ")
            ))
        })?;
        sequences[a] = Allocation::parse_list(tasks, n)?;
    }
    Ok(Allocation { sequences })
}
