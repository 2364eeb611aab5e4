//! One assembly run: an agent with the chosen knowledge levels controls the cell until the
//! product is complete or a decision limit is reached.

use super::Product;
use super::advice::PlannerLink;
use super::conveyor::Supply;
use super::env::{CellConfig, CellEnv};
use super::levels::{CriteriaSource, LevelError, Levels};
use super::report::{AssemblyReport, PlannerSummary};
use crate::kernel::{Agent, Policy, StopReason};
use crate::planner::Planner;
use std::sync::Arc;

/// How the cell consults the graph-based planner in one run.
#[derive(Clone)]
pub struct PlannerChoice {
    /// Distinct first steps asked for (K).
    pub k: usize,
    /// Reject suggestions costing more than this above the best (`^planner.threshold`).
    pub threshold: Option<f64>,
    /// Planning criteria; by default the levels file's `[[criteria]]` entry for the chosen
    /// levels (`basic` when none applies).
    pub criteria: Option<CriteriaSource>,
    /// A planner already prepared for this product and these criteria (prepared here
    /// when `None`); lets many runs share one preparation.
    pub prepared: Option<Arc<Planner>>,
}

impl Default for PlannerChoice {
    fn default() -> Self {
        PlannerChoice {
            k: 5,
            threshold: None,
            criteria: None,
            prepared: None,
        }
    }
}

impl std::fmt::Debug for PlannerChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannerChoice")
            .field("k", &self.k)
            .field("threshold", &self.threshold)
            .field("criteria", &self.criteria)
            .field("prepared", &self.prepared.as_ref().map(|p| p.preparation()))
            .finish()
    }
}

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
    /// Consult the planner. A chosen level with `planner = true` (`planner`) turns it on
    /// with the defaults; setting this adds that level when it is not chosen.
    pub planner: Option<PlannerChoice>,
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
            planner: None,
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
    /// The planner's criteria could not be read, or the planner could not be prepared.
    #[error("planner: {0}")]
    Planner(String),
    /// The cell's set-up is out of range ([`CellConfig::validate`]).
    ///
    /// [`CellConfig::validate`]: super::env::CellConfig::validate
    #[error("{0}")]
    Config(String),
}

/// The levels to load (the planner's level added when the planner is asked for) and the
/// planner's set-up, if it is used.
pub fn planner_levels(
    levels: &Levels,
    opts: &AssembleOptions,
) -> Result<(Vec<String>, Option<PlannerChoice>), AssembleError> {
    let mut names = opts.levels.clone();
    if opts.planner.is_none() && !levels.planner(&names) {
        return Ok((names, None));
    }
    if !levels.planner(&names) {
        let l = levels.planner_level().ok_or_else(|| {
            AssembleError::Planner("the levels file has no level with `planner = true`".into())
        })?;
        names.push(l.name.clone());
    }
    Ok((names, Some(opts.planner.clone().unwrap_or_default())))
}

/// Prepare the planner for `product` under the criteria `choice` names (or the levels
/// file gives for `names`): the planner and the criteria's description.
pub fn prepare_planner(
    product: &Product,
    levels: &Levels,
    names: &[String],
    choice: &PlannerChoice,
) -> Result<(Arc<Planner>, String), AssembleError> {
    let source = choice
        .criteria
        .clone()
        .or_else(|| levels.criteria_for(names))
        .unwrap_or(CriteriaSource::Builtin("basic".into()));
    let described = source.describe();
    if let Some(p) = &choice.prepared {
        if p.len() != product.len() {
            return Err(AssembleError::Planner(format!(
                "the prepared planner is for {} components, the product has {}",
                p.len(),
                product.len()
            )));
        }
        return Ok((p.clone(), described));
    }
    let criteria = source
        .load()
        .map_err(|e| AssembleError::Planner(e.to_string()))?;
    let planner =
        Planner::new(product, &criteria).map_err(|e| AssembleError::Planner(e.to_string()))?;
    Ok((Arc::new(planner), described))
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

/// The warnings of the rule files an assembly under `opts` loads, one line each
/// (`file:line:col: message`), in load order: Soar's pre-load checks' warnings per file
/// and, across files, a production that a later file replaces and one the kernel ignores
/// as a duplicate of another (as Soar does). [`load_levels`] refuses
/// on errors and says nothing of warnings; the CLI prints these for a user's `--rules`.
pub fn rule_warnings(
    levels: &Levels,
    opts: &AssembleOptions,
) -> Result<Vec<String>, AssembleError> {
    use crate::lang::check;
    let (names, _) = planner_levels(levels, opts)?;
    let mut out = Vec::new();
    // Where each production loaded so far was defined (an excise forgets it).
    let mut places: std::collections::HashMap<String, String> = Default::default();
    // The levels' rules loaded as the run loads them, for the productions it ignores as
    // duplicates of others.
    let mut agent = Agent::new(0);
    for (file, text) in levels.sources(&names)? {
        let loaded = crate::lang::load::load_str(&file, &text, &Default::default());
        let mut diags = check::check(&loaded);
        diags.extend(check::redefinitions(&loaded, |n| places.get(n).cloned()));
        if !loaded.has_errors() {
            diags.extend(agent.load(&loaded).0.ignored);
        }
        diags.sort_by_key(|d| (d.file, d.span.start));
        for d in diags.iter().filter(|d| !d.is_error()) {
            let (l, c) = loaded.sources.line_col(d.file, d.span.start);
            let path = loaded.sources.path(d.file).display();
            out.push(format!("{path}:{l}:{c}: warning: {}", d.message));
        }
        check::note_definitions(&mut places, &loaded);
    }
    Ok(out)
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
    opts.cell.validate().map_err(AssembleError::Config)?;
    let mut agent = Agent::new(opts.seed);
    agent.settings.exploration.policy = Policy::Softmax;
    agent.tracer.watch = opts.watch;
    if opts.capture {
        agent.tracer.capture();
    }
    if let Some(f) = trace_json {
        agent.tracer.json_to(Box::new(std::io::BufWriter::new(f)));
    }
    let (names, choice) = planner_levels(levels, opts)?;
    let prepared = match &choice {
        Some(c) => Some((prepare_planner(product, levels, &names, c)?, c)),
        None => None,
    };
    load_levels(&mut agent, levels, &names)?;
    let mut cell_cfg = opts.cell.clone();
    cell_cfg.gripper_rule = opts
        .gripper_rule
        .unwrap_or_else(|| levels.gripper_rule(&names));
    let mut env = match &prepared {
        Some(((planner, _), c)) => CellEnv::with_planner(
            product.clone(),
            cell_cfg,
            PlannerLink {
                planner: planner.clone(),
                k: c.k,
                threshold: c.threshold,
            },
        ),
        None => CellEnv::new(product.clone(), cell_cfg),
    };
    let stop = agent.run_in(&mut env, Some(opts.max_decisions));
    let planner_time = env.planner_time();
    agent.tracer.flush();
    let trace = if opts.capture {
        agent.tracer.take_captured()
    } else {
        String::new()
    };
    let mut r = AssemblyReport {
        product: product.name().to_string(),
        levels: names,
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
        kernel_seconds: agent
            .stats
            .kernel_time
            .saturating_sub(planner_time)
            .as_secs_f64(),
        planner_seconds: planner_time.as_secs_f64(),
        planner: prepared.map(|((planner, criteria), c)| {
            let p = planner.preparation();
            PlannerSummary {
                criteria,
                k: c.k,
                threshold: c.threshold,
                mode: p.mode.clone(),
                heuristic: p.heuristic.clone(),
                prepare_seconds: p.seconds,
                prepare_bytes: p.bytes,
                queries: env.planner_queries(),
                errors: env.planner_errors().to_vec(),
                followed_best: 0,
            }
        }),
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
