//! `cognicell bench [AREA...]`: the benchmark workloads of each part, medians printed as a
//! table (release builds only give meaningful figures). Areas: lang, rete, kernel, cell, planner, hrta.

use std::process::ExitCode;

/// Arguments of `cognicell bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Areas to measure (all when none is given).
    #[arg(value_parser = ["lang", "rete", "kernel", "cell", "planner", "hrta"])]
    pub areas: Vec<String>,
}

/// Run `cognicell bench`.
pub fn run(args: &BenchArgs) -> ExitCode {
    let all = ["lang", "rete", "kernel", "cell", "planner", "hrta"];
    let areas: Vec<&str> = if args.areas.is_empty() {
        all.to_vec()
    } else {
        args.areas.iter().map(String::as_str).collect()
    };
    // Which build made the figures: `scripts/pgo-build` sets COGNICELL_BUILD=pgo.
    let build = if cfg!(debug_assertions) {
        eprintln!("note: a debug build; run `cargo run --release -- bench` for meaningful figures");
        "debug"
    } else {
        option_env!("COGNICELL_BUILD").unwrap_or("release")
    };
    println!("build: {build}");
    println!("{:<40} {:>14}  note", "workload", "median");
    for a in areas {
        let rows = match a {
            "lang" => crate::lang::bench::run(),
            "rete" => crate::rete::bench::run(),
            "kernel" => crate::kernel::bench::run(),
            "planner" => {
                let mut rows = crate::planner::bench::run();
                rows.extend(crate::cell::bench::planner_rows());
                rows
            }
            "cell" => crate::cell::bench::run(),
            _ => crate::hrta::bench::run(),
        };
        for (name, v, note) in rows {
            println!("{name:<40} {v:>14.6}  {note}");
        }
    }
    ExitCode::SUCCESS
}
