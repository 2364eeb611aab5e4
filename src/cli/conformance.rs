//! `cognicell conformance DIR [--expect FILE] [--all]`: run real Soar agents against their
//! expectations and print a table. Exit 0 when every agent run ends as expected, 1 otherwise,
//! 2 for a bad expectations file.

use crate::conformance::{Verdict, read_expectations, run_all, table};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `cognicell conformance`.
#[derive(clap::Args, Debug)]
pub struct ConformanceArgs {
    /// The agents' folder (e.g. ../shared/soar-agents).
    pub dir: PathBuf,
    /// The expectations file (default: DIR/expectations.toml).
    #[arg(long)]
    pub expect: Option<PathBuf>,
    /// Also run the entries marked as known misses.
    #[arg(long)]
    pub all: bool,
}

/// Run `cognicell conformance`.
pub fn run(args: &ConformanceArgs) -> ExitCode {
    let file = args
        .expect
        .clone()
        .unwrap_or_else(|| args.dir.join("expectations.toml"));
    let ex = match read_expectations(&file) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let rows = run_all(&args.dir, &ex, args.all);
    print!("{}", table(&rows));
    let pass = rows.iter().filter(|r| r.verdict == Verdict::Pass).count();
    let miss = rows
        .iter()
        .filter(|r| matches!(r.verdict, Verdict::Miss(_)))
        .count();
    let known = rows.len() - pass - miss;
    println!("{pass} passed, {miss} failed, {known} skipped");
    if miss > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
