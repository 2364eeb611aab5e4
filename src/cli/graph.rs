//! `cognicell graph`: draw a product's state graph (DOT or SVG, paper 1's Figure 3) or count
//! a large one (`graph stats`).

use crate::cell::file::load_product;
use crate::cell::ldraw::{self, LdrawOptions, PartTable};
use crate::cell::{ModelSpec, Product};
use crate::planner::{Criteria, EnumerateOptions, Method, PlanError, StateGraph, enumerate};
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `cognicell graph`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct GraphArgs {
    /// `stats` counts states and edges instead of drawing.
    #[command(subcommand)]
    pub action: Option<GraphAction>,
    /// Which product.
    #[command(flatten)]
    pub source: ProductSource,
    /// Write Graphviz DOT (the default).
    #[arg(long, conflicts_with = "svg")]
    pub dot: bool,
    /// Write a self-contained SVG picture (no graphviz needed).
    #[arg(long)]
    pub svg: bool,
    /// Write to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Refuse graphs with more states than this.
    #[arg(long, default_value_t = 5000)]
    pub max_states: u64,
}

/// Where the product and the criteria come from.
#[derive(Args, Debug, Clone)]
pub struct ProductSource {
    /// A generated model: plane-16, slab-8, block-12, stack-24, tower-4, ...
    #[arg(long, conflicts_with = "product")]
    pub model: Option<String>,
    /// A product file (.toml, .json, .ldr, .mpd).
    #[arg(long)]
    pub product: Option<PathBuf>,
    /// Planning criteria: a built-in name (basic, scenario-1, scenario-2, human-robot,
    /// strategies) or a TOML file; hard criteria remove edges.
    #[arg(long, default_value = "basic")]
    pub criteria: String,
    /// LDraw files: leave out parts without a known box size (listed on stderr) instead of
    /// failing.
    #[arg(long)]
    pub skip_unknown_parts: bool,
}

/// Sub-commands of `cognicell graph`.
#[derive(Subcommand, Debug)]
pub enum GraphAction {
    /// Count states and edges by enumeration and report time and memory.
    Stats {
        /// Which product.
        #[command(flatten)]
        source: ProductSource,
        /// Enumeration method.
        #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
        method: MethodArg,
        /// Print JSON (states, edges, seconds, peak_bytes, ...).
        #[arg(long)]
        json: bool,
    },
}

/// The enumeration methods on the command line.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum MethodArg {
    /// Choose from size and rules.
    Auto,
    /// Test every subset for support closure (basic rule, n ≤ 40).
    Closure,
    /// Walk the tree of canonical parents depth first (basic rule; memory in proportion to
    /// the components, not the states).
    Tree,
    /// Forward sweep with a visited bit-vector.
    Bitmap,
    /// Layer-by-layer sweep.
    Layers,
}

fn input_error(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

fn runtime_error(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(1)
}

/// Read an LDraw file leaving out unknown parts (other formats as usual).
fn load_lenient(path: &std::path::Path) -> Result<Product, ExitCode> {
    let is_ldraw = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ldr") || e.eq_ignore_ascii_case("mpd"));
    if !is_ldraw {
        return load_product(path).map_err(input_error);
    }
    let file = path.display().to_string();
    let text =
        crate::input::read_to_string(path).map_err(|e| input_error(format!("{file}: {e}")))?;
    let options = LdrawOptions { skip_unknown: true };
    let model =
        ldraw::parse_with(&text, &file, &PartTable::builtin(), options).map_err(input_error)?;
    for s in &model.skipped {
        eprintln!(
            "warning: {file}:{}: skipped `{}` ({})",
            s.line, s.part, s.reason
        );
    }
    Ok(model.product)
}

/// Read the product and criteria named on the command line.
pub fn load(source: &ProductSource) -> Result<(Product, Criteria), ExitCode> {
    let product = match (&source.model, &source.product) {
        (Some(m), _) => m.parse::<ModelSpec>().map_err(input_error)?.generate(),
        (None, Some(path)) if source.skip_unknown_parts => load_lenient(path)?,
        (None, Some(path)) => load_product(path).map_err(input_error)?,
        (None, None) => return Err(input_error("give --model <name> or --product <file>")),
    };
    let path = std::path::Path::new(&source.criteria);
    let criteria = if Criteria::builtin_names().contains(&source.criteria.as_str()) {
        Criteria::builtin(&source.criteria)
    } else if path.exists() {
        Criteria::load(path)
    } else {
        return Err(input_error(format!(
            "--criteria `{}` is neither a built-in level ({}) nor a file",
            source.criteria,
            Criteria::builtin_names().join(", ")
        )));
    }
    .map_err(input_error)?;
    Ok((product, criteria))
}

fn write_out(output: &Option<PathBuf>, text: &str) -> ExitCode {
    match output {
        Some(path) => match std::fs::write(path, text) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => runtime_error(format!("{}: {e}", path.display())),
        },
        None => {
            print!("{text}");
            ExitCode::SUCCESS
        }
    }
}

fn stats(source: &ProductSource, method: MethodArg, json: bool) -> ExitCode {
    let (product, criteria) = match load(source) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let method = match method {
        MethodArg::Auto => Method::Auto,
        MethodArg::Closure => Method::Closure,
        MethodArg::Tree => Method::Tree,
        MethodArg::Bitmap => Method::Bitmap,
        MethodArg::Layers => Method::Layers,
    };
    let options = EnumerateOptions {
        method,
        ..EnumerateOptions::default()
    };
    match enumerate(&product, &criteria, &options) {
        Ok(s) if json => {
            println!("{}", serde_json::to_string_pretty(&s).unwrap_or_default());
            ExitCode::SUCCESS
        }
        Ok(s) => {
            println!(
                "{} ({} components, criteria {}): {} states, {} edges",
                s.product, s.components, s.criteria, s.states, s.edges
            );
            println!(
                "method {}, {:.3} s, peak {} bytes",
                s.method, s.seconds, s.peak_bytes
            );
            ExitCode::SUCCESS
        }
        // A method that does not apply is the user's choice: bad input.
        Err(e @ PlanError::MethodUnsuited { .. }) => input_error(e),
        Err(e) => runtime_error(e),
    }
}

/// Run `cognicell graph`.
pub fn run(args: &GraphArgs) -> ExitCode {
    if let Some(GraphAction::Stats {
        source,
        method,
        json,
    }) = &args.action
    {
        return stats(source, *method, *json);
    }
    let (product, criteria) = match load(&args.source) {
        Ok(x) => x,
        Err(code) => return code,
    };
    match StateGraph::build(&product, &criteria, args.max_states) {
        Ok(g) if args.svg => write_out(&args.output, &g.to_svg()),
        Ok(g) => write_out(&args.output, &g.to_dot()),
        Err(e) => runtime_error(e),
    }
}
