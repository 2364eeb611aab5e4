//! Human-robot task allocation: work descriptions, layouts, the 2-D simulation, fitness and the genetic algorithm.
//!
//! # Brief overview
//! A work-design engineer describes a workplace in one TOML file (see
//! `examples/workplaces/golf7.toml`, commented): the work description (tasks as fixed
//! sequences of MTM-UAS skills, mounting locations, who may do what, precedence) and the
//! layout (line, cars, containers with tools and parts, agents).
//! - [`load`] reads and checks it into a [`Workplace`] (errors name file, line, field);
//! - an [`Allocation`] says which agent does which tasks in which order, checked by
//!   [`Allocation::check`];
//! - [`Simulator`] runs one cycle (paper 2's simulation loop) and returns an [`Outcome`];
//!   [`fitness()`] scores it; [`report::Report`] adds the timeline of Tables 4 and 5;
//! - [`render`] draws the layout and paths (SVG) and the animated cycle (HTML).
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
//! assert!((out.total_time_s - 57.85).abs() < 1.0);
//! ```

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
