//! The decision cycle: phases, preferences, decide, impasses and the goal stack, support,
//! right-hand-side actions and functions, exploration policies.
//!
//! # Brief overview
//! An [`Agent`] owns working memory, a matcher (anything implementing
//! [`crate::rete::Matcher`]), preference memory and the goal stack as separate values.
//! [`Agent::add_production`] loads a parsed production; [`Agent::run`] runs decision
//! cycles until a right-hand side halts, or a decision limit; [`Agent::step_phase`] steps one
//! phase at a time. What happened is reported as typed events through [`Agent::tracer`].
//! The kernel knows nothing of assembly: that knowledge lives in rule files.

mod agent;
pub mod bench;
mod by_id;
mod cycle;
mod duplicate;
pub mod exploration;
pub mod load;
mod ownership;
mod pending;
pub mod prefs;
pub mod production;
mod results;
pub mod rhs;
mod valued;

pub use agent::{Agent, Known, Phase, Settings, Stats, StopReason};
pub use exploration::{Exploration, NumericMode, Policy};
pub use rhs::Halt;
