//! `cognicell check FILE... [--lenient]`: load rule files (following `source`, expanding
//! `gp`), make Soar's pre-load checks, print every problem with its place, and a summary.
//! A file that passes the checks is also loaded into a scratch agent (one for all the
//! files, in their order, as `run` loads them), so that what `run`
//! would still refuse (a production the matcher cannot compile, a directive with a bad
//! argument) is reported here too. Exit code 0 when there is no error (warnings are fine),
//! 2 otherwise.

use crate::lang::{Severity, check, load};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `cognicell check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// Rule files to check (each with everything it sources).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Report unsupported commands as warnings instead of errors.
    #[arg(long)]
    pub lenient: bool,
}

/// The figures `check` prints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Files read, sourced ones included.
    pub files: usize,
    /// Productions loaded (`gp` expansions counted one by one).
    pub productions: usize,
    /// Commands other than `sp`/`gp`/`source`/`pushd`/`popd`.
    pub commands: usize,
    /// Errors found.
    pub errors: usize,
    /// Warnings found.
    pub warnings: usize,
}

/// Check the files; returns the rendered diagnostics and the summary.
pub fn check_files(args: &CheckArgs, color: bool) -> (String, Summary) {
    let options = load::LoadOptions {
        lenient: args.lenient,
    };
    let mut out = String::new();
    let mut sum = Summary::default();
    // One scratch agent for all the files, as `run` loads them (a later file may excise
    // or redefine a production of an earlier one).
    let mut agent = crate::kernel::Agent::new(0);
    // Where each loaded production was defined, to warn when a later file replaces it.
    let mut places: std::collections::HashMap<String, String> = Default::default();
    for path in &args.files {
        let mut loaded = load::load_file(path, &options);
        let more = check::check(&loaded);
        loaded.diagnostics.extend(more);
        let replaced = check::redefinitions(&loaded, |name| {
            agent.production(name).and(places.get(name).cloned())
        });
        loaded.diagnostics.extend(replaced);
        if !loaded.diagnostics.iter().any(|d| d.is_error()) {
            let (sum, refused) = agent.load(&loaded);
            if refused.is_empty() {
                check::note_definitions(&mut places, &loaded);
            }
            loaded.diagnostics.extend(refused);
            loaded.diagnostics.extend(sum.ignored);
        }
        loaded.diagnostics.sort_by_key(|d| (d.file, d.span.start));
        for d in &loaded.diagnostics {
            out.push_str(&d.render(&loaded.sources, color));
            out.push('\n');
            match d.severity {
                Severity::Error => sum.errors += 1,
                Severity::Warning => sum.warnings += 1,
            }
        }
        sum.files += loaded.sources.len();
        sum.productions += loaded.productions().count();
        sum.commands += loaded.directives().count();
    }
    (out, sum)
}

/// Run `cognicell check`.
pub fn run(args: &CheckArgs) -> ExitCode {
    let (report, s) = check_files(args, std::io::stderr().is_terminal());
    eprint!("{report}");
    println!(
        "checked {} file{}: {} production{}, {} command{}; {} error{}, {} warning{}",
        s.files,
        plural(s.files),
        s.productions,
        plural(s.productions),
        s.commands,
        plural(s.commands),
        s.errors,
        plural(s.errors),
        s.warnings,
        plural(s.warnings)
    );
    if s.errors > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
