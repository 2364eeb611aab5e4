//! Human-robot task allocation: work descriptions, layouts, the 2-D simulation, fitness and the genetic algorithm.
//!
//! # Brief overview
//! A work-design engineer describes a workplace in TOML (see
//! `examples/workplaces/README.md` and the commented `golf7.toml`): the work description
//! (tasks as fixed sequences of MTM-UAS skills, mounting locations, who may do what,
//! precedence) and the layout (line, cars, containers with tools and parts, agents).
//! - [`load()`] reads and checks it into a [`Workplace`] (errors name file, line, field);
//! - an [`Allocation`] says which agent does which tasks in which order, checked by
//!   [`Allocation::check`] (capability, precedence, deadlocks);
//! - [`Simulator`] runs one cycle (paper 2's loop) into an [`Outcome`]; [`fitness()`]
//!   scores it (SPEC §5); [`report::Report`] adds the timeline of paper 2's Tables 4 and 5
//!   as text, CSV and JSON;
//! - [`render`] draws the layout and paths (SVG, paper 2's Fig. 3) and animates the cycle
//!   (self-contained HTML);
//! - [`optimize`] searches allocations: the two-layer GA and the exhaustive search, with a
//!   cached, counted fitness function and a Pareto view.
//!
//! ```
//! use cognicell::hrta;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/workplaces/golf7.toml");
//! let wp = hrta::load(std::path::Path::new(path)).unwrap();
//! let alloc = wp.default_allocation.clone().unwrap();
//! let sim = hrta::Simulator::new(&wp);
//! let mut state = hrta::SimState::new(&wp);
//! let out = sim.run(&alloc, &mut state);
//! assert_eq!(out.end, hrta::EndReason::Finished);
//! assert!((out.total_time_s - 57.85).abs() < 1.0); // paper 2's measured cycle
//! ```
//!
//! # Code map
//! - `file.rs` (the TOML as written), `load.rs` (checks → `Workplace`), `locate.rs` (field
//!   path → line and column), `workplace.rs` (the checked, index-based model),
//!   `mtm_uas.rs` (the only place MTM values are read: [`mtm_uas::standard_time_s`]).
//! - `destination.rs`: Table 2. `geom.rs`, `nav.rs`: convex polygons, the visibility graph.
//! - `sim/`: `state` (what a run changes), `job` (job execution logic), `motion` (control,
//!   evasion, constraints), `record` (timeline and samples), `mod` (the loop).
//! - `fitness.rs`, `report.rs`, `render/`, `optimize/`, `examples.rs`, `bench.rs`.
//!
//! Architecture invariants:
//! - The simulation never looks a name up: `load` resolves every id to an index.
//! - A run allocates nothing in its step loop once its [`SimState`] exists: paths,
//!   navigation scratch and object locations live in reusable buffers; recording goes
//!   through a `Recorder` whose no-op version compiles away.
//! - Workers never evade robots; bodies never overlap (checked by a property test).
//! - Everything random in `optimize` takes a seed; the simulation itself has no randomness.
//! - `hrta` knows nothing of the Soar kernel, the assembly cell or the planner.

pub mod allocation;
pub mod bench;
pub mod destination;
pub mod error;
pub mod examples;
pub mod file;
pub mod fitness;
pub mod geom;
pub mod load;
pub mod locate;
pub mod mtm_uas;
pub mod nav;
pub mod optimize;
pub mod render;
pub mod report;
pub mod sim;
pub mod workplace;

pub use allocation::Allocation;
pub use error::HrtaError;
pub use fitness::{Fitness, fitness};
pub use load::load;
pub use sim::{AgentOutcome, EndReason, Outcome, SimState, Simulator};
pub use workplace::{AgentKind, Weights, Workplace};
