//! The `cognicell` command line: a thin layer over the library. Each subcommand lives in its
//! own file and is a call into the library; this file only parses arguments and maps errors to
//! exit codes (0 success, 1 runtime failure, 2 bad usage or input).

pub mod assemble;
pub mod bench;
pub mod check;
pub mod conformance;
pub mod hrta;
pub mod run;
pub mod study;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod graph;

/// cognicell: a cognitive control unit for human-robot assembly cells.
#[derive(Parser, Debug)]
#[command(name = "cognicell", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print the version.
    Version,
    /// Run a Soar agent: load rule files, run decision cycles, print the trace and stats.
    Run(run::RunArgs),
    /// Run real Soar agents against an expectations file and print a table.
    Conformance(conformance::ConformanceArgs),
    /// Measure the benchmark workloads and print medians.
    Bench(bench::BenchArgs),
    /// Check rule files: parse, follow `source`, expand `gp`, make Soar's pre-load checks.
    Check(check::CheckArgs),
    /// Human-robot workplaces: simulate a cycle, optimize the task allocation.
    Hrta {
        /// What to do with the workplace.
        #[command(subcommand)]
        command: hrta::HrtaCommand,
    },
    /// Draw a product's assembly state graph (DOT or SVG), or count it (`graph stats`).
    Graph(Box<graph::GraphArgs>),
    /// Assemble a product in the cell under rule control, with chosen knowledge levels.
    Assemble(Box<assemble::AssembleArgs>),
    /// Assemble one product under several level sets and compare them side by side.
    Compare(Box<assemble::CompareArgs>),
    /// Assemble plane-8 with basic, adjacency and gripper knowledge and print a summary.
    Demo,
    /// Manual steps with the graph-based planner and without (scenario 2, models of types
    /// 2–4), averaged over seeds and supplies, as a table.
    PlannerEffect(Box<assemble::EffectArgs>),
    /// Simulation studies: run a study file, merge shards, write the report.
    Study {
        /// What to do.
        #[command(subcommand)]
        command: study::StudyCommand,
    },
}

/// Parse the process arguments, run the command and return its exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.command {
        Command::Version => {
            println!("cognicell {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        Command::Check(args) => check::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Conformance(args) => conformance::run(&args),
        Command::Hrta { command } => hrta::run(command),
        Command::Graph(args) => graph::run(&args),
        Command::Assemble(args) => assemble::run(&args),
        Command::Compare(args) => assemble::compare(&args),
        Command::Demo => assemble::demo(),
        Command::PlannerEffect(args) => assemble::effect(&args),
        Command::Study { command } => study::run(command),
    }
}
