//! One assembly run: an agent with the chosen knowledge levels controls the cell until the
//! product is complete or a decision limit is reached.

use super::Product;
use super::conveyor::Supply;
use super::env::{CellConfig, CellEnv};
use super::levels::{LevelError, Levels};
use super::report::AssemblyReport;
use crate::kernel::{Agent, Policy, StopReason};

/// How to run one assembly.
#[derive(Clone, Debug)]
pub struct AssembleOptions {
    /// Level names, in load order.
    pub levels: Vec<String>,
    /// The cell's set-up (its `gripper_rule` is overridden by [`Self::gripper_rule`]).
    pub cell: CellConfig,
    /// Force the physical gripper rule on or off; by default it holds when a chosen level
    /// says so (`gripper`).
    pub gripper_rule: Option<bool>,
    /// Seed of the agent's exploration.
    pub seed: u64,
    /// Decision limit (a run that needs more stops incomplete).
    pub max_decisions: u64,
    /// Soar watch level of the text trace (0: none).
    pub watch: u8,
    /// Capture the trace instead of discarding it.
    pub capture: bool,
}

impl Default for AssembleOptions {
    fn default() -> Self {
        AssembleOptions {
            levels: vec!["basic".into()],
            cell: CellConfig::default(),
            gripper_rule: None,
            seed: 1,
            max_decisions: 10_000,
            watch: 0,
            capture: false,
        }
    }
}

/// Why an assembly could not run.
#[derive(Debug, thiserror::Error)]
pub enum AssembleError {
    /// A level could not be found or read.
    #[error(transparent)]
    Level(#[from] LevelError),
    /// A rule file has errors: file, line, column and message.
    #[error("{0}")]
    Rules(String),
}

/// Load the rules of `names` from `levels` into `agent`.
pub fn load_levels(
    agent: &mut Agent,
    levels: &Levels,
    names: &[String],
) -> Result<(), AssembleError> {
    for (file, text) in levels.sources(names)? {
        let loaded = crate::lang::load::load_str(&file, &text, &Default::default());
        let mut diags = loaded.diagnostics.clone();
        if !loaded.has_errors() {
            diags.extend(agent.load(&loaded).1);
        }
        let errs: Vec<String> = diags
            .iter()
            .filter(|d| d.is_error())
            .map(|d| {
                let (l, c) = loaded.sources.line_col(d.file, d.span.start);
                format!("{file}:{l}:{c}: {}", d.message)
            })
            .collect();
        if !errs.is_empty() {
            return Err(AssembleError::Rules(errs.join("\n")));
        }
    }
    Ok(())
}

/// Assemble `product` under `opts` with rules from `levels`; the run's report and, when
/// `opts.capture` is set, the captured trace.
pub fn assemble(
    product: &Product,
    levels: &Levels,
    opts: &AssembleOptions,
) -> Result<(AssemblyReport, String), AssembleError> {
    assemble_with(product, levels, opts, None)
}

/// [`assemble`], also writing the JSON Lines trace to `trace_json` when given.
pub fn assemble_with(
    product: &Product,
    levels: &Levels,
    opts: &AssembleOptions,
    trace_json: Option<std::fs::File>,
) -> Result<(AssemblyReport, String), AssembleError> {
    let mut agent = Agent::new(opts.seed);
    agent.settings.exploration.policy = Policy::Softmax;
    agent.tracer.watch = opts.watch;
    if opts.capture {
        agent.tracer.capture();
    }
    if let Some(f) = trace_json {
        agent.tracer.json_to(Box::new(std::io::BufWriter::new(f)));
    }
    load_levels(&mut agent, levels, &opts.levels)?;
    let mut cell_cfg = opts.cell.clone();
    cell_cfg.gripper_rule = opts
        .gripper_rule
        .unwrap_or_else(|| levels.gripper_rule(&opts.levels));
    let mut env = CellEnv::new(product.clone(), cell_cfg);
    let stop = agent.run_in(&mut env, Some(opts.max_decisions));
    agent.tracer.flush();
    let trace = if opts.capture {
        agent.tracer.take_captured()
    } else {
        String::new()
    };
    let mut r = AssemblyReport {
        product: product.name().to_string(),
        levels: opts.levels.clone(),
        supply: match opts.cell.supply {
            Supply::Deterministic => "deterministic".into(),
            Supply::Stochastic => "stochastic".into(),
        },
        feed: opts.cell.feed,
        seed: opts.seed,
        components: product.len(),
        complete: env.complete(),
        stop: stop_name(stop).into(),
        refused: 0,
        refusals: env.refusals().to_vec(),
        commands: env.commands(),
        rotations: env.rotations(),
        steps: env.steps().to_vec(),
        manual_steps: 0,
        manual_positions: Vec::new(),
        robot_mtm_seconds: 0.0,
        human_mtm_seconds: 0.0,
        decisions: agent.stats.decisions,
        elaboration_cycles: agent.stats.elaboration_cycles,
        firings: agent.stats.firings,
        kernel_seconds: agent.stats.kernel_time.as_secs_f64(),
        planner_seconds: 0.0,
    };
    r.derive();
    Ok((r, trace))
}

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Halted => "halted",
        StopReason::Succeeded => "succeeded",
        StopReason::Failed => "failed",
        StopReason::Interrupted => "interrupted",
        StopReason::DecisionLimit => "decision-limit",
        StopReason::GoalDepthExceeded => "goal-depth-exceeded",
        StopReason::EnvironmentDone => "environment-done",
    }
}
