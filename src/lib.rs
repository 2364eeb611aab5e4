//! cognicell: a cognitive control unit for human-robot assembly cells.
//!
//! # Brief overview
//! Three parts that work together, each usable on its own:
//! - a Soar-compatible production system: [`lang`] parses rule files in Soar's syntax,
//!   [`wm`] holds working memory, [`rete`] matches productions against it, and [`kernel`]
//!   runs Soar's decision cycle; [`trace`] records what happened and [`env`] connects the
//!   agent to the world it controls;
//! - an assembly cell ([`cell`]) with MTM motion times ([`mtm`]) and a graph-based planner
//!   ([`planner`]), studied with [`study`];
//! - a human-robot task-allocation simulator and optimizer ([`hrta`]).
//!
//! The command-line tool in [`cli`] is a thin layer over these.
#![warn(missing_docs)]

pub mod cell;
pub mod cli;
pub mod conformance;
pub mod env;
pub mod hrta;
pub mod input;
pub mod kernel;
pub mod lang;
pub mod mtm;
pub mod planner;
pub mod rete;
pub mod study;
pub mod trace;
pub mod wm;
