//! Experiment grids over products, knowledge levels and supply; CSV, plots and reports
//! (paper 1's simulation study, `cognicell study run|merge|report`).
//!
//! A study file ([`StudyFile`], TOML) names the factors and their levels. The design is the
//! product of the factors ([`Study::cells`], one cell per run, numbered in a fixed order);
//! [`run`] runs the cells not yet in the output CSV in parallel and appends one row per run
//! as it finishes, so an interrupted study resumes where it stopped. `--shard I/N` takes the
//! cells whose number is I−1 modulo N; [`merge`] joins the shards' CSVs.

pub mod report;

use crate::cell::assemble::{AssembleOptions, PlannerChoice, assemble, prepare_planner};
use crate::cell::conveyor::Supply;
use crate::cell::env::{MAX_DISTRACTORS, MAX_FEED};
use crate::cell::file::load_product;
use crate::cell::levels::{CriteriaSource, Levels};
use crate::cell::{ModelSpec, ModelType, Product};
use crate::planner::Planner;
use crate::planner::{EnumerateOptions, enumerate};
use indexmap::IndexMap;
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// A study file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// A name for the study (shown in the report).
    #[serde(default)]
    pub name: Option<String>,
    /// Generated model types (1 plane, 2 slab, 3 block, 4 stack, 5 tower), crossed with `sizes`.
    #[serde(default)]
    pub types: Vec<u8>,
    /// Generated model sizes, crossed with `types`.
    #[serde(default)]
    pub sizes: Vec<usize>,
    /// Further generated models by name (`plane-16`, ...).
    #[serde(default)]
    pub models: Vec<String>,
    /// Product files (.toml, .json, .ldr, .mpd), relative to the study file.
    #[serde(default)]
    pub products: Vec<PathBuf>,
    /// Supplies: `deterministic`, `stochastic`.
    pub supply: Vec<String>,
    /// Components fed at a time (parts within reach); levels above a model's size are skipped.
    pub k: Vec<usize>,
    /// Knowledge-level sets: a name and the level names (from the levels file) in load order.
    pub levels: IndexMap<String, Vec<String>>,
    /// Planner factor: `off`, `on`.
    pub planner: Vec<String>,
    /// Distinct first steps the planner suggests (K), for the `on` level.
    #[serde(default = "default_planner_k")]
    pub planner_k: Vec<usize>,
    /// Seeds (of the agent's exploration and of the stochastic supply).
    pub seeds: Vec<u64>,
    /// Measures to record (default: all of [`MEASURES`]).
    #[serde(default)]
    pub measures: Vec<String>,
    /// A levels.toml of your own, relative to the study file (default: the embedded one).
    #[serde(default)]
    pub rules: Option<PathBuf>,
    /// Distractor parts mixed into stochastic supply.
    #[serde(default = "default_distractors")]
    pub distractors: usize,
    /// Decision limit per run.
    #[serde(default = "default_max_decisions")]
    pub max_decisions: u64,
}

fn default_planner_k() -> Vec<usize> {
    vec![5]
}
fn default_distractors() -> usize {
    3
}
fn default_max_decisions() -> u64 {
    10_000
}

/// The factor columns of the CSV, in order.
pub const FACTORS: [&str; 10] = [
    "cell",
    "model",
    "type",
    "size",
    "levels",
    "supply",
    "k",
    "planner",
    "planner_k",
    "seed",
];

/// The measures a study can record, in CSV order. `basic_*`: the model's state graph under
/// the basic rule alone (paper 1's Figure 5; counted once per model); `graph_*`: under the
/// planning criteria of the run's level set (hard criteria such as adjacency remove states);
/// `prepare_seconds`: the planner's one-time preparation for the model (0 when off);
/// `kernel_seconds`/`planner_seconds`: CPU time of the kernel and of the planner's queries;
/// `manual_positions`: 1-based positions of the manual steps, space-separated; the `*_seconds`
/// of counting and preparation are wall-clock, measured inside the parallel run.
pub const MEASURES: [&str; 19] = [
    "basic_nodes",
    "basic_seconds",
    "graph_nodes",
    "graph_edges",
    "graph_seconds",
    "prepare_seconds",
    "kernel_seconds",
    "planner_seconds",
    "decisions",
    "elaboration_cycles",
    "firings",
    "complete",
    "stop",
    "refused",
    "manual_steps",
    "manual_positions",
    "robot_mtm_seconds",
    "human_mtm_seconds",
    "wall_seconds",
];

/// Columns that hold times (they differ between two runs of the same cell).
pub const TIMING: [&str; 6] = [
    "basic_seconds",
    "graph_seconds",
    "prepare_seconds",
    "kernel_seconds",
    "planner_seconds",
    "wall_seconds",
];

/// Why a study could not be read or run.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file (or another input) is wrong: exit code 2.
    #[error("{0}")]
    Input(String),
    /// Something failed while running: exit code 1.
    #[error("{0}")]
    Runtime(String),
}

/// One model of the design.
#[derive(Clone, Debug)]
pub struct Model {
    /// Its name (`plane-16` or the product's name).
    pub name: String,
    /// Type number 1–5, 0 for product files.
    pub model_type: u8,
    /// The product.
    pub product: Product,
}

/// One run of the design.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cell {
    /// Its number in the full design.
    pub index: usize,
    /// Index into [`Study::models`].
    pub model: usize,
    /// Index into [`Study::level_sets`].
    pub levels: usize,
    /// The supply.
    pub supply: Supply,
    /// Components fed at a time.
    pub k: usize,
    /// The planner's K, `None` when it is off.
    pub planner_k: Option<usize>,
    /// The seed.
    pub seed: u64,
}

/// A study ready to run.
pub struct Study {
    /// The study's name.
    pub name: String,
    /// The models.
    pub models: Vec<Model>,
    /// The level sets: name and levels.
    pub level_sets: Vec<(String, Vec<String>)>,
    /// The levels file.
    pub rules: Levels,
    /// The recorded measures, in CSV order.
    pub measures: Vec<&'static str>,
    /// The file as written.
    pub file: StudyFile,
    cells: Vec<Cell>,
}

fn supply_name(s: Supply) -> &'static str {
    match s {
        Supply::Deterministic => "deterministic",
        Supply::Stochastic => "stochastic",
    }
}

fn input(file: &Path, msg: impl std::fmt::Display) -> StudyError {
    StudyError::Input(format!("{}: {msg}", file.display()))
}

impl Study {
    /// Read and check a study file.
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let text = crate::input::read_to_string(path)
            .map_err(|e| StudyError::Input(format!("{}: {e}", path.display())))?;
        let file: StudyFile = toml::from_str(&text).map_err(|e| input(path, e))?;
        Study::new(file, path)
    }

    /// Check a parsed study file; `path` names it in messages and anchors relative paths.
    pub fn new(file: StudyFile, path: &Path) -> Result<Study, StudyError> {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let rules = match &file.rules {
            Some(r) => {
                Levels::from_file(&dir.join(r)).map_err(|e| input(path, format!("rules: {e}")))?
            }
            None => Levels::embedded(),
        };
        let mut models = Vec::new();
        if file.types.is_empty() != file.sizes.is_empty() {
            return Err(input(
                path,
                "`types` and `sizes` go together: give both or neither",
            ));
        }
        for &t in &file.types {
            let mt = ModelType::ALL
                .iter()
                .copied()
                .find(|m| m.number() == t)
                .ok_or_else(|| input(path, format!("types: {t} is not a model type (1–5)")))?;
            for &s in &file.sizes {
                if s == 0 || s > 64 {
                    return Err(input(path, format!("sizes: {s} is out of range (1–64)")));
                }
                let spec = ModelSpec::new(mt, s);
                models.push(Model {
                    name: spec.to_string(),
                    model_type: t,
                    product: spec.generate(),
                });
            }
        }
        for m in &file.models {
            let spec: ModelSpec = m
                .parse()
                .map_err(|e| input(path, format!("models: `{m}`: {e}")))?;
            models.push(Model {
                name: spec.to_string(),
                model_type: spec.model_type.number(),
                product: spec.generate(),
            });
        }
        for p in &file.products {
            let product = load_product(&dir.join(p))
                .map_err(|e| input(path, format!("products: {}: {e}", p.display())))?;
            models.push(Model {
                name: product.name().to_string(),
                model_type: 0,
                product,
            });
        }
        if models.is_empty() {
            return Err(input(
                path,
                "no models: give `types` and `sizes`, `models` or `products`",
            ));
        }
        let mut names = std::collections::HashSet::new();
        for m in &models {
            if !names.insert(m.name.clone()) {
                return Err(input(path, format!("models: `{}` appears twice", m.name)));
            }
        }
        let supplies = file
            .supply
            .iter()
            .map(|s| match s.as_str() {
                "deterministic" => Ok(Supply::Deterministic),
                "stochastic" => Ok(Supply::Stochastic),
                _ => Err(input(
                    path,
                    format!("supply: `{s}`: expected `deterministic` or `stochastic`"),
                )),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let planner = file
            .planner
            .iter()
            .map(|s| match s.as_str() {
                "off" => Ok(false),
                "on" => Ok(true),
                _ => Err(input(
                    path,
                    format!("planner: `{s}`: expected `off` or `on`"),
                )),
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(&k) = file.k.iter().find(|&&k| k == 0 || k > MAX_FEED) {
            return Err(input(
                path,
                format!("k: {k}: expected 1 to {MAX_FEED} parts within reach"),
            ));
        }
        if file.distractors > MAX_DISTRACTORS {
            return Err(input(
                path,
                format!(
                    "distractors: {}: expected at most {MAX_DISTRACTORS}",
                    file.distractors
                ),
            ));
        }
        if let Some(&k) = file.planner_k.iter().find(|&&k| k == 0) {
            return Err(input(path, format!("planner_k: {k}: expected at least 1")));
        }
        let empty = [
            ("supply", file.supply.is_empty()),
            ("k", file.k.is_empty()),
            ("levels", file.levels.is_empty()),
            ("planner", file.planner.is_empty()),
            ("seeds", file.seeds.is_empty()),
            (
                "planner_k",
                planner.contains(&true) && file.planner_k.is_empty(),
            ),
        ];
        if let Some((f, _)) = empty.iter().find(|(_, e)| *e) {
            return Err(input(path, format!("{f}: expected at least one level")));
        }
        let mut level_sets = Vec::new();
        for (name, ls) in &file.levels {
            if name.contains(',') || name.trim().is_empty() {
                return Err(input(
                    path,
                    format!("levels: `{name}`: a name without commas"),
                ));
            }
            for l in ls {
                let level = rules
                    .get(l)
                    .map_err(|e| input(path, format!("levels.{name}: {e}")))?;
                if level.planner {
                    return Err(input(
                        path,
                        format!(
                            "levels.{name}: `{l}` is the planner's level; use the `planner` factor"
                        ),
                    ));
                }
            }
            level_sets.push((name.clone(), ls.clone()));
        }
        let measures = if file.measures.is_empty() {
            MEASURES.to_vec()
        } else {
            for m in &file.measures {
                if !MEASURES.contains(&m.as_str()) {
                    return Err(input(
                        path,
                        format!("measures: `{m}`: expected one of {}", MEASURES.join(", ")),
                    ));
                }
            }
            MEASURES
                .iter()
                .copied()
                .filter(|m| file.measures.iter().any(|x| x == m))
                .collect()
        };
        let mut planner_levels: Vec<Option<usize>> = Vec::new();
        for &p in &planner {
            if p {
                planner_levels.extend(file.planner_k.iter().map(|&k| Some(k)));
            } else {
                planner_levels.push(None);
            }
        }
        let mut cells = Vec::new();
        for (mi, m) in models.iter().enumerate() {
            for li in 0..level_sets.len() {
                for &supply in &supplies {
                    for &k in file.k.iter().filter(|&&k| k <= m.product.len()) {
                        for &pk in &planner_levels {
                            for &seed in &file.seeds {
                                cells.push(Cell {
                                    index: cells.len(),
                                    model: mi,
                                    levels: li,
                                    supply,
                                    k,
                                    planner_k: pk,
                                    seed,
                                });
                            }
                        }
                    }
                }
            }
        }
        Ok(Study {
            name: file.name.clone().unwrap_or_else(|| {
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            models,
            level_sets,
            rules,
            measures,
            file,
            cells,
        })
    }

    /// Every cell of the design, in order.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The cells of shard `i` of `n` (1-based): those whose number is i−1 modulo n.
    pub fn shard(&self, i: usize, n: usize) -> Vec<&Cell> {
        self.cells.iter().filter(|c| c.index % n == i - 1).collect()
    }

    /// The CSV header: factors, then the recorded measures.
    pub fn header(&self) -> Vec<String> {
        FACTORS
            .iter()
            .chain(self.measures.iter())
            .map(|s| s.to_string())
            .collect()
    }

    /// The factor values of a cell, as in the CSV.
    pub fn factor_values(&self, c: &Cell) -> Vec<String> {
        let m = &self.models[c.model];
        vec![
            c.index.to_string(),
            m.name.clone(),
            m.model_type.to_string(),
            m.product.len().to_string(),
            self.level_sets[c.levels].0.clone(),
            supply_name(c.supply).to_string(),
            c.k.to_string(),
            if c.planner_k.is_some() { "on" } else { "off" }.to_string(),
            c.planner_k.map_or(String::new(), |k| k.to_string()),
            c.seed.to_string(),
        ]
    }
}

/// The most states a study's graph measures count per model (the paper's largest
/// models have 2^24); a larger graph is an error of its cells.
pub const STUDY_MAX_STATES: u64 = 20_000_000;

/// The state graph of a model under a level set's criteria, counted once.
#[derive(Clone, Debug)]
struct GraphInfo {
    nodes: u64,
    edges: u64,
    seconds: f64,
}

struct Caches {
    basic: Vec<OnceLock<Result<GraphInfo, String>>>,
    graphs: Vec<OnceLock<Result<GraphInfo, String>>>,
    planners: Vec<OnceLock<Result<Arc<Planner>, String>>>,
}

impl Study {
    fn planner_names(&self, set: usize) -> Vec<String> {
        let mut names = self.level_sets[set].1.clone();
        names.extend(self.rules.planner_level().map(|l| l.name.clone()));
        names
    }

    /// The state graph under the basic rule alone (`basic = true`, paper 1's Figure 5) or
    /// under the criteria the planner uses for the cell's level set.
    fn graph(&self, caches: &Caches, c: &Cell, basic: bool) -> Result<GraphInfo, String> {
        let slot = if basic {
            &caches.basic[c.model]
        } else {
            &caches.graphs[c.model * self.level_sets.len() + c.levels]
        };
        slot.get_or_init(|| {
            let source = if basic {
                CriteriaSource::Builtin("basic".into())
            } else {
                self.rules
                    .criteria_for(&self.planner_names(c.levels))
                    .unwrap_or(CriteriaSource::Builtin("basic".into()))
            };
            let criteria = source.load().map_err(|e| e.to_string())?;
            // A study counts many graphs: one too large to count in seconds fails its
            // cell (naming the limit) instead of holding the study for minutes.
            let options = EnumerateOptions {
                max_states: STUDY_MAX_STATES,
                ..EnumerateOptions::default()
            };
            let s = enumerate(&self.models[c.model].product, &criteria, &options)
                .map_err(|e| e.to_string())?;
            Ok(GraphInfo {
                nodes: s.states,
                edges: s.edges,
                seconds: s.seconds,
            })
        })
        .clone()
    }

    fn planner(&self, caches: &Caches, c: &Cell) -> Result<Arc<Planner>, String> {
        let slot = &caches.planners[c.model * self.level_sets.len() + c.levels];
        slot.get_or_init(|| {
            prepare_planner(
                &self.models[c.model].product,
                &self.rules,
                &self.planner_names(c.levels),
                &PlannerChoice::default(),
            )
            .map(|(p, _)| p)
            .map_err(|e| e.to_string())
        })
        .clone()
    }

    /// Run one cell: its CSV row (factors and measures).
    fn run_cell(&self, caches: &Caches, c: &Cell) -> Result<Vec<String>, String> {
        let start = std::time::Instant::now();
        let model = &self.models[c.model];
        let g = if self.measures.iter().any(|m| m.starts_with("graph_")) {
            Some(self.graph(caches, c, false)?)
        } else {
            None
        };
        let b = if self.measures.iter().any(|m| m.starts_with("basic_")) {
            Some(self.graph(caches, c, true)?)
        } else {
            None
        };
        let mut o = AssembleOptions {
            levels: self.level_sets[c.levels].1.clone(),
            seed: c.seed,
            max_decisions: self.file.max_decisions,
            ..AssembleOptions::default()
        };
        o.cell.supply = c.supply;
        o.cell.feed = c.k;
        o.cell.seed = c.seed;
        o.cell.distractors = if c.supply == Supply::Stochastic {
            self.file.distractors
        } else {
            0
        };
        let mut prepare = 0.0;
        if let Some(k) = c.planner_k {
            let p = self.planner(caches, c)?;
            prepare = p.preparation().seconds;
            o.planner = Some(PlannerChoice {
                k,
                prepared: Some(p),
                ..PlannerChoice::default()
            });
        }
        let (r, _) = assemble(&model.product, &self.rules, &o).map_err(|e| e.to_string())?;
        let wall = start.elapsed().as_secs_f64();
        let mut row = self.factor_values(c);
        for m in &self.measures {
            row.push(match *m {
                "basic_nodes" => b.as_ref().map_or(String::new(), |g| g.nodes.to_string()),
                "basic_seconds" => b
                    .as_ref()
                    .map_or(String::new(), |g| format!("{:.6}", g.seconds)),
                "graph_nodes" => g.as_ref().map_or(String::new(), |g| g.nodes.to_string()),
                "graph_edges" => g.as_ref().map_or(String::new(), |g| g.edges.to_string()),
                "graph_seconds" => g
                    .as_ref()
                    .map_or(String::new(), |g| format!("{:.6}", g.seconds)),
                "prepare_seconds" => format!("{prepare:.6}"),
                "kernel_seconds" => format!("{:.6}", r.kernel_seconds),
                "planner_seconds" => format!("{:.6}", r.planner_seconds),
                "decisions" => r.decisions.to_string(),
                "elaboration_cycles" => r.elaboration_cycles.to_string(),
                "firings" => r.firings.to_string(),
                "complete" => r.complete.to_string(),
                "stop" => r.stop.clone(),
                "refused" => r.refused.to_string(),
                "manual_steps" => r.manual_steps.to_string(),
                "manual_positions" => r
                    .manual_positions
                    .iter()
                    .map(|p| p.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
                "robot_mtm_seconds" => format!("{:.3}", r.robot_mtm_seconds),
                "human_mtm_seconds" => format!("{:.3}", r.human_mtm_seconds),
                "wall_seconds" => format!("{wall:.6}"),
                _ => String::new(),
            });
        }
        Ok(row)
    }
}

/// The most worker threads a run may ask for.
pub const MAX_JOBS: usize = 1_024;

/// How to run a study.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Worker threads (0: rayon's default; at most [`MAX_JOBS`], and never more than
    /// there are runs to do).
    pub jobs: usize,
    /// Shard `(i, n)`, 1-based.
    pub shard: Option<(usize, usize)>,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// The CSV written.
    pub csv: PathBuf,
    /// Cells in this shard (or the design).
    pub cells: usize,
    /// Rows found already written and kept.
    pub kept: usize,
    /// Cells run now.
    pub ran: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// The CSV file name of a shard (or of the whole design).
pub fn csv_name(shard: Option<(usize, usize)>) -> String {
    match shard {
        Some((i, n)) if n > 1 => format!("runs-shard-{i}-of-{n}.csv"),
        _ => "runs.csv".into(),
    }
}

/// Rows of an existing CSV that match the design (same header, a known cell whose factors
/// agree, all fields present): cell number → row. Other lines are dropped.
fn existing_rows(study: &Study, path: &Path) -> Result<BTreeMap<usize, Vec<String>>, StudyError> {
    let mut kept = BTreeMap::new();
    if !path.exists() {
        return Ok(kept);
    }
    let mut rd = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(path)
        .map_err(|e| StudyError::Runtime(format!("{}: {e}", path.display())))?;
    let header: Vec<String> = match rd.headers() {
        Ok(h) => h.iter().map(String::from).collect(),
        Err(_) => return Ok(kept),
    };
    if header.is_empty() {
        return Ok(kept);
    }
    if header != study.header() {
        return Err(StudyError::Input(format!(
            "{}: its columns differ from this study's; use another --out folder",
            path.display()
        )));
    }
    for rec in rd.records() {
        let Ok(rec) = rec else { continue };
        let row: Vec<String> = rec.iter().map(String::from).collect();
        if row.len() != header.len() {
            continue;
        }
        let Ok(idx) = row[0].parse::<usize>() else {
            continue;
        };
        let Some(c) = study.cells.get(idx) else {
            continue;
        };
        if study.factor_values(c) != row[..FACTORS.len()] {
            continue;
        }
        kept.entry(idx).or_insert(row);
    }
    Ok(kept)
}

/// Run the cells of `study` (or of its shard) that the output CSV does not hold yet.
pub fn run(study: &Study, opts: &RunOptions) -> Result<RunSummary, StudyError> {
    let start = std::time::Instant::now();
    if let Some((i, n)) = opts.shard
        && (n == 0 || i == 0 || i > n)
    {
        return Err(StudyError::Input(format!(
            "--shard {i}/{n}: expected I/N with 1 ≤ I ≤ N"
        )));
    }
    if opts.jobs > MAX_JOBS {
        return Err(StudyError::Input(format!(
            "--jobs {}: expected at most {MAX_JOBS} worker threads",
            opts.jobs
        )));
    }
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| StudyError::Runtime(format!("{}: {e}", opts.out.display())))?;
    let csv_path = opts.out.join(csv_name(opts.shard));
    let cells: Vec<&Cell> = match opts.shard {
        Some((i, n)) => study.shard(i, n),
        None => study.cells.iter().collect(),
    };
    let kept = existing_rows(study, &csv_path)?;
    let kept_n = cells.iter().filter(|c| kept.contains_key(&c.index)).count();
    // Rewrite the kept rows (drops a torn last line), then append.
    let runtime =
        |e: &dyn std::fmt::Display| StudyError::Runtime(format!("{}: {e}", csv_path.display()));
    let mut w = csv::Writer::from_path(&csv_path).map_err(|e| runtime(&e))?;
    w.write_record(study.header()).map_err(|e| runtime(&e))?;
    for row in kept.values() {
        w.write_record(row).map_err(|e| runtime(&e))?;
    }
    w.flush().map_err(|e| runtime(&e))?;
    let todo: Vec<&Cell> = cells
        .iter()
        .copied()
        .filter(|c| !kept.contains_key(&c.index))
        .collect();
    let n_slots = study.models.len() * study.level_sets.len();
    let caches = Caches {
        basic: (0..study.models.len()).map(|_| OnceLock::new()).collect(),
        graphs: (0..n_slots).map(|_| OnceLock::new()).collect(),
        planners: (0..n_slots).map(|_| OnceLock::new()).collect(),
    };
    let bar = if opts.progress {
        let b = indicatif::ProgressBar::new(todo.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
        ) {
            b.set_style(style);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let writer = Mutex::new(w);
    let first_error: Mutex<Option<String>> = Mutex::new(None);
    let work = || {
        todo.par_iter().for_each(|c| {
            if first_error.lock().map(|e| e.is_some()).unwrap_or(true) {
                return;
            }
            match study.run_cell(&caches, c) {
                Ok(row) => {
                    if let Ok(mut w) = writer.lock() {
                        let res = w.write_record(&row).and_then(|_| Ok(w.flush()?));
                        if let Err(e) = res
                            && let Ok(mut fe) = first_error.lock()
                        {
                            fe.get_or_insert(format!("{}: {e}", csv_path.display()));
                        }
                    }
                }
                Err(e) => {
                    if let Ok(mut fe) = first_error.lock() {
                        fe.get_or_insert(format!(
                            "cell {} ({}): {e}",
                            c.index,
                            study.factor_values(c)[1..].join(",")
                        ));
                    }
                }
            }
            bar.inc(1);
        })
    };
    if opts.jobs > 0 {
        rayon::ThreadPoolBuilder::new()
            .num_threads(opts.jobs.min(todo.len().max(1)))
            .build()
            .map_err(|e| StudyError::Runtime(e.to_string()))?
            .install(work);
    } else {
        work();
    }
    bar.finish_and_clear();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(StudyError::Runtime(e));
    }
    Ok(RunSummary {
        csv: csv_path,
        cells: cells.len(),
        kept: kept_n,
        ran: todo.len(),
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// A CSV table: header and rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The index of a column.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// The CSV files of a study folder: `runs.csv` and `runs-shard-*.csv`.
pub fn csv_files(dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    let rd =
        std::fs::read_dir(dir).map_err(|e| StudyError::Input(format!("{}: {e}", dir.display())))?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("runs") && n.ends_with(".csv"))
        })
        .collect();
    v.sort();
    Ok(v)
}

/// Read the study CSVs of `dirs` into one table: rows with the same cell number are one
/// (the first kept), sorted by cell number; all files must have the same columns.
pub fn read_dirs(dirs: &[PathBuf]) -> Result<Table, StudyError> {
    let mut header: Option<Vec<String>> = None;
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    let mut files = Vec::new();
    for d in dirs {
        files.extend(csv_files(d)?);
    }
    if files.is_empty() {
        return Err(StudyError::Input(format!(
            "no runs*.csv in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    for f in files {
        let mut rd = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(&f)
            .map_err(|e| StudyError::Input(format!("{}: {e}", f.display())))?;
        let h: Vec<String> = rd
            .headers()
            .map_err(|e| StudyError::Input(format!("{}: {e}", f.display())))?
            .iter()
            .map(String::from)
            .collect();
        if h.first().map(String::as_str) != Some("cell") {
            return Err(StudyError::Input(format!(
                "{}: not a study CSV (the first column must be `cell`)",
                f.display()
            )));
        }
        match &header {
            Some(x) if *x != h => {
                return Err(StudyError::Input(format!(
                    "{}: its columns differ from the other files'",
                    f.display()
                )));
            }
            Some(_) => {}
            None => header = Some(h.clone()),
        }
        for rec in rd.records() {
            let Ok(rec) = rec else { continue };
            if rec.len() != h.len() {
                continue;
            }
            let Ok(idx) = rec[0].parse::<usize>() else {
                continue;
            };
            rows.entry(idx)
                .or_insert_with(|| rec.iter().map(String::from).collect());
        }
    }
    Ok(Table {
        header: header.unwrap_or_default(),
        rows: rows.into_values().collect(),
    })
}

/// Join the shards (and any `runs.csv`) of `dirs` into `out/runs.csv`; the row count.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize, StudyError> {
    let t = read_dirs(dirs)?;
    std::fs::create_dir_all(out)
        .map_err(|e| StudyError::Runtime(format!("{}: {e}", out.display())))?;
    let path = out.join("runs.csv");
    let err = |e: &dyn std::fmt::Display| StudyError::Runtime(format!("{}: {e}", path.display()));
    let mut w = csv::Writer::from_path(&path).map_err(|e| err(&e))?;
    w.write_record(&t.header).map_err(|e| err(&e))?;
    for r in &t.rows {
        w.write_record(r).map_err(|e| err(&e))?;
    }
    w.flush().map_err(|e| err(&e))?;
    Ok(t.rows.len())
}
