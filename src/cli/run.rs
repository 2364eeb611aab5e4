//! `cognicell run FILE...`: load rule files into an agent, run it, print Soar's trace and a
//! `stats` block. Exit code 0 halted or succeeded, 1 failed, 2 bad input, 3 decision limit.

use crate::kernel::{Agent, Phase, StopReason};
use crate::lang::load;
use crate::rete::{Rete, naive::NaiveMatcher};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Which matcher an agent uses.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatcherKind {
    /// The RETE network (fast).
    Rete,
    /// The brute-force matcher (slow; a cross-check of the RETE).
    Naive,
}

/// Arguments of `cognicell run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Rule files, loaded in order (each with what it sources).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Stop after this many decisions.
    #[arg(long, short = 'd')]
    pub decisions: Option<u64>,
    /// Seed of the random generator (a file's `srand` overrides it where it stands).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Watch level 0–5 (overrides the files' `watch`).
    #[arg(long, short = 'w')]
    pub watch: Option<u8>,
    /// Also write the trace as JSON Lines to this file.
    #[arg(long)]
    pub trace_json: Option<PathBuf>,
    /// The phase after which a decision-count run stops.
    #[arg(long, value_parser = ["input", "proposal", "decision", "apply", "output"])]
    pub stop_phase: Option<String>,
    /// Unsupported commands are warnings instead of errors.
    #[arg(long)]
    pub lenient: bool,
    /// Which matcher to use.
    #[arg(long, value_enum, default_value_t = MatcherKind::Rete)]
    pub matcher: MatcherKind,
    /// Do not print the stats block.
    #[arg(long)]
    pub no_stats: bool,
    /// After the run, print how the matcher holds these productions (Soar's `print
    /// --internal`: join order, live and total tokens per node); `all` prints every one.
    #[arg(long, value_name = "NAME")]
    pub print_internal: Vec<String>,
}

/// Run `cognicell run`.
pub fn run(args: &RunArgs) -> ExitCode {
    let matcher: Box<dyn crate::rete::Matcher> = match args.matcher {
        MatcherKind::Rete => Box::new(Rete::new()),
        MatcherKind::Naive => Box::new(NaiveMatcher::new()),
    };
    let mut agent = Agent::with_matcher(matcher, args.seed);
    agent.tracer.watch = 1;
    let color = std::io::stderr().is_terminal();
    let options = load::LoadOptions {
        lenient: args.lenient,
    };
    // Where each loaded production was defined, to warn when a later file replaces it.
    let mut places: std::collections::HashMap<String, String> = Default::default();
    for f in &args.files {
        let loaded = load::load_file(f, &options);
        let mut diags = loaded.diagnostics.clone();
        diags.extend(crate::lang::check::check(&loaded));
        diags.extend(crate::lang::check::redefinitions(&loaded, |name| {
            agent.production(name).and(places.get(name).cloned())
        }));
        let errors = diags.iter().any(|d| d.is_error());
        for d in &diags {
            eprintln!("{}", d.render(&loaded.sources, color));
        }
        if errors {
            return ExitCode::from(2);
        }
        let (sum, problems) = agent.load(&loaded);
        for d in sum.ignored.iter().chain(&problems) {
            eprintln!("{}", d.render(&loaded.sources, color));
        }
        if !problems.is_empty() {
            return ExitCode::from(2);
        }
        crate::lang::check::note_definitions(&mut places, &loaded);
        for e in sum.echoed {
            println!("{e}");
        }
    }
    if let Some(w) = args.watch {
        agent.tracer.watch = w.min(5);
    }
    if let Some(p) = &args.stop_phase {
        agent.settings.stop_phase = match p.as_str() {
            "input" => Phase::Input,
            "proposal" => Phase::Propose,
            "decision" => Phase::Decide,
            "apply" => Phase::Apply,
            _ => Phase::Output,
        };
    }
    agent
        .tracer
        .text_to(Box::new(std::io::BufWriter::new(std::io::stdout())));
    if let Some(p) = &args.trace_json {
        match std::fs::File::create(p) {
            Ok(f) => agent.tracer.json_to(Box::new(std::io::BufWriter::new(f))),
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", p.display());
                return ExitCode::from(2);
            }
        }
    }
    let reason = agent.run(args.decisions);
    agent.tracer.flush();
    let mut out = std::io::stdout().lock();
    if !args.no_stats {
        let s = &agent.stats;
        let ms = s.kernel_time.as_secs_f64() * 1000.0;
        let per = if s.decisions > 0 {
            ms / s.decisions as f64
        } else {
            0.0
        };
        let _ = writeln!(out);
        let _ = writeln!(out, "stopped: {}", reason_text(reason));
        let _ = writeln!(out, "{} decisions ({per:.4} msec/decision)", s.decisions);
        let _ = writeln!(
            out,
            "{} elaboration cycles ({} PE cycles)",
            s.elaboration_cycles, s.pe_cycles
        );
        let _ = writeln!(out, "{} production firings", s.firings);
        let _ = writeln!(
            out,
            "{} wme changes ({} additions, {} removals); WM size max {}",
            s.wme_additions + s.wme_removals,
            s.wme_additions,
            s.wme_removals,
            s.max_wm_size
        );
        let _ = writeln!(out, "kernel time {:.3} s", s.kernel_time.as_secs_f64());
    }
    if !args.print_internal.is_empty() {
        let names: Vec<String> = if args.print_internal.iter().any(|n| n == "all") {
            agent.productions().map(|p| p.name.clone()).collect()
        } else {
            args.print_internal.clone()
        };
        for n in &names {
            match agent.describe(n) {
                Some(d) => {
                    let _ = writeln!(out, "{d}");
                }
                None if agent.production(n).is_none() => {
                    let _ = out.flush();
                    eprintln!("error: --print-internal: no production named {n}");
                    return ExitCode::from(2);
                }
                None => {
                    let _ = writeln!(out, "sp {{{n}}}: this matcher has no network to show");
                }
            }
        }
        if let Some(s) = agent.network_stats() {
            let _ = writeln!(out, "matcher:\n{s}");
        }
    }
    let _ = out.flush();
    match reason {
        StopReason::Halted
        | StopReason::Succeeded
        | StopReason::Interrupted
        | StopReason::EnvironmentDone => ExitCode::SUCCESS,
        StopReason::Failed | StopReason::GoalDepthExceeded => ExitCode::from(1),
        StopReason::DecisionLimit => ExitCode::from(3),
    }
}

fn reason_text(r: StopReason) -> &'static str {
    match r {
        StopReason::Halted => "halted",
        StopReason::Succeeded => "succeeded",
        StopReason::Failed => "failed",
        StopReason::Interrupted => "interrupted",
        StopReason::DecisionLimit => "decision limit reached",
        StopReason::GoalDepthExceeded => "max-goal-depth exceeded",
        StopReason::EnvironmentDone => "environment finished",
    }
}
