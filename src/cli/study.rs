//! `cognicell study run|merge|report`: paper 1's simulation study from a study file.

use crate::study::{self, RunOptions, Study, StudyError};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// What to do with a study.
#[derive(clap::Subcommand, Debug)]
pub enum StudyCommand {
    /// Run every cell of a study file not yet in the output CSV (resumes when rerun).
    Run {
        /// The study file (TOML).
        file: PathBuf,
        /// Output folder (default: `study-out/<study file's stem>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Run shard I of N (cells whose number is I−1 modulo N), e.g. `2/8`.
        #[arg(long)]
        shard: Option<String>,
    },
    /// Join the shards' CSVs of the folders into `OUT/runs.csv`.
    Merge {
        /// Folders holding runs*.csv.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder (default: the first folder).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write report.md and the SVG figures from a study folder's CSV.
    Report {
        /// The folder holding runs*.csv.
        dir: PathBuf,
        /// Output folder (default: the same folder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The report's title.
        #[arg(long, default_value = "Simulation study")]
        title: String,
    },
}

fn fail(e: StudyError) -> ExitCode {
    eprintln!("error: {e}");
    match e {
        StudyError::Input(_) => ExitCode::from(2),
        StudyError::Runtime(_) => ExitCode::from(1),
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize), StudyError> {
    let bad = || {
        StudyError::Input(format!(
            "--shard `{s}`: expected I/N with 1 ≤ I ≤ N, e.g. 2/8"
        ))
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || n == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Run `cognicell study`.
pub fn run(cmd: StudyCommand) -> ExitCode {
    match cmd {
        StudyCommand::Run {
            file,
            out,
            jobs,
            shard,
        } => {
            let shard = match shard.as_deref().map(parse_shard).transpose() {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            let study = match Study::load(&file) {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            let out = out.unwrap_or_else(|| {
                PathBuf::from("study-out").join(file.file_stem().unwrap_or_default())
            });
            let opts = RunOptions {
                out,
                jobs,
                shard,
                progress: std::io::stderr().is_terminal(),
            };
            match study::run(&study, &opts) {
                Ok(s) => {
                    println!(
                        "{}: {} cells, {} already done, {} run in {:.1} s",
                        s.csv.display(),
                        s.cells,
                        s.kept,
                        s.ran,
                        s.seconds
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
        StudyCommand::Merge { dirs, out } => {
            let out = out.unwrap_or_else(|| dirs[0].clone());
            match study::merge(&dirs, &out) {
                Ok(n) => {
                    println!("{}: {n} rows", out.join("runs.csv").display());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
        StudyCommand::Report { dir, out, title } => {
            let out = out.unwrap_or_else(|| dir.clone());
            match study::report::report(&dir, &out, &title) {
                Ok(r) => {
                    println!("{}: {} runs", r.markdown.display(), r.runs);
                    for s in r.svgs {
                        println!("{}", s.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
    }
}
