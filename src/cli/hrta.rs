//! `cognicell hrta ...`: simulate a human-robot workplace from its TOML file (timeline,
//! totals, fitness; CSV, JSON, SVG and HTML pictures). A thin layer over `crate::hrta`.

use crate::hrta::report::Report;
use crate::hrta::{self, Allocation, HrtaError, Weights, Workplace};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The `hrta` subcommands.
#[derive(Subcommand, Debug)]
pub enum HrtaCommand {
    /// Simulate one cycle of a workplace and report timeline, walking, waiting and fitness.
    Simulate(SimulateArgs),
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
