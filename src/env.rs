//! The [`Environment`] trait: what an agent controls fills its input link and reads its
//! output link.
//!
//! The kernel calls [`Environment::input`] in every input phase and
//! [`Environment::output`] in every output phase, handing over the agent itself: the
//! environment adds and removes input WMEs with [`Agent::add_input`] /
//! [`Agent::remove_input`] under [`Agent::input_link`], and reads commands under
//! [`Agent::output_link`] with [`Agent::children`]. Everything the agent controls — the
//! assembly cell, a test harness — implements this trait; the kernel knows nothing of what
//! is behind it.

use crate::kernel::Agent;

/// A world an agent perceives and acts on.
pub trait Environment {
    /// The input phase: update the agent's input link.
    fn input(&mut self, agent: &mut Agent);
    /// The output phase: read and answer the commands on the output link.
    fn output(&mut self, agent: &mut Agent);
    /// Whether the world is finished (the run stops after the output phase).
    fn done(&self) -> bool {
        false
    }
}

/// An environment with nothing in it: the agent runs on its rules alone.
pub struct Nothing;

impl Environment for Nothing {
    fn input(&mut self, _: &mut Agent) {}
    fn output(&mut self, _: &mut Agent) {}
}
