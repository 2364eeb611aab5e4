//! The graph-based planner: assembly state graph by disassembly, planning criteria, modified A*Prune.
//!
//! # Brief overview
//! - A state is the set of placed components, a bitset ([`StateSet`]: `u64`, or [`Bits`]
//!   for more than 64 components); an edge adds one component whose bottom neighbours are
//!   all placed and that no hard criterion forbids. Successors are generated on demand from
//!   per-component masks; [`StateGraph`] is the explicit petgraph form for small products
//!   (DOT/SVG of paper 1's Figure 3) and [`enumerate`] counts large graphs without storing
//!   them.
//! - [`Criteria`] are the planning criteria of one knowledge level, read from
//!   `rules/criteria/*.toml`: a basic cost per step, the gripper rule, and soft (cost) or
//!   hard (forbid) criteria on manual steps, changeovers, adjacency, dangerous steps and
//!   layer order.
//! - [`Planner::new`] prepares a product under a knowledge level: exact cost-to-go tables
//!   from one backward pass (dense for up to ~26 components, sparse over the reachable
//!   states otherwise) or, when they do not fit, a pattern-database lower bound.
//!   [`Planner::suggest`] runs the modified A*Prune from the current state and returns one
//!   [`Suggestion`] per distinct first step, ranked by reachable progress, then cost.
//!   [`Planner::infeasible_steps`] names the next steps it rules out (a hard criterion
//!   forbids them, or every continuation after them provably falls short of the best).
//!   The cell shows both on the input link (`cell::advice`, `rules/planner.soar`).
//! - [`brute::best_per_first_step`] enumerates every sequence; the tests compare the
//!   planner against it.
//!
//! ```
//! use cognicell::cell::ModelSpec;
//! use cognicell::planner::{ComponentSet, Criteria, Planner, Query};
//! let product = "plane-4".parse::<ModelSpec>().unwrap().generate(); // a 2x2 square
//! let criteria = Criteria::builtin("scenario-2").unwrap(); // adjacency + gripper rule
//! let planner = Planner::new(&product, &criteria).unwrap();
//! let plan = planner.suggest(&Query::new(ComponentSet::new(), 3)).unwrap();
//! // in a 2x2 square the last cube always has placed neighbours along x and y: one
//! // manual step (cost 1 + 10) is unavoidable, so every continuation costs 4 + 10
//! assert_eq!(plan.suggestions.len(), 3);
//! assert!(plan.suggestions.iter().all(|s| s.cost == 14.0 && !s.manual));
//! assert!(plan.suggestions[0].path.last().unwrap().manual);
//! ```

mod api;
pub mod bench;
mod bits;
pub mod brute;
mod criteria;
mod enumerate;
mod error;
mod graph;
mod model;
mod pdb;
mod search;
mod tables;

pub use api::{
    Availability, PathStep, Plan, Planner, PlannerOptions, PrepMode, Preparation, Query,
    StepRating, Suggestion,
};
pub use bits::{Bits, ComponentSet, StateSet};
pub use criteria::{Criteria, CriteriaError, Criterion, CriterionKind, MAX_COST, Mode, Selector};
pub use enumerate::{EnumerateOptions, GraphStats, Method, enumerate};
pub use error::PlanError;
pub use graph::{GraphState, GraphStep, StateGraph};
pub use model::Agent;
pub use pdb::MAX_GROUP;
