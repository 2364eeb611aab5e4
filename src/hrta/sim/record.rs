//! What a run reports as it goes: terminated skills, planned paths and position samples. The
//! fast path (fitness evaluation) uses [`NoRecord`], whose hooks compile to nothing.

use super::state::Phase;
use crate::hrta::geom::Vec2;

/// One terminated skill (a row of paper 2's Tables 4 and 5).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SkillRow {
    /// Agent index.
    pub agent: usize,
    /// Task number, 1-based; 0 for the initial row and `tasks + 1` for the return row.
    pub task: usize,
    /// Skill number within the task, 1-based.
    pub skill: usize,
    /// The skill's label.
    pub name: String,
    /// Time since the previous row.
    pub incr_s: f64,
    /// Time at the end of the skill.
    pub total_s: f64,
    /// Distance walked since the previous row.
    pub incr_m: f64,
    /// Distance walked so far.
    pub total_m: f64,
    /// Part of `incr_s` spent waiting for other agents.
    pub wait_s: f64,
}

/// A planned path, in floor coordinates at the time it was planned.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPath {
    /// Agent index.
    pub agent: usize,
    /// When.
    pub t: f64,
    /// From where.
    pub from: Vec2,
    /// Intermediate waypoints.
    pub waypoints: Vec<Vec2>,
    /// The goal.
    pub goal: Vec2,
}

/// Positions at one instant, for the animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Agent positions.
    pub agents: Vec<Vec2>,
    /// Centres of the movable containers (in [`Trace::movable`] order).
    pub containers: Vec<Vec2>,
    /// What each agent is doing: phase, task (0-based, `usize::MAX` for none), skill.
    pub doing: Vec<(Phase, usize, usize)>,
}

/// Hooks the simulation calls. `ACTIVE = false` lets the compiler drop the calls.
pub trait Recorder {
    /// Whether anything is recorded at all.
    const ACTIVE: bool;
    /// A skill (or the return to the initial position) terminated.
    fn skill_done(&mut self, row: SkillRow);
    /// A path was planned for a new destination.
    fn planned(&mut self, path: PlannedPath);
    /// Positions after a step (called every step when active).
    fn sample(&mut self, sample: impl FnOnce() -> Sample);
}

/// Records nothing (fitness evaluation).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoRecord;

impl Recorder for NoRecord {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn skill_done(&mut self, _: SkillRow) {}
    #[inline(always)]
    fn planned(&mut self, _: PlannedPath) {}
    #[inline(always)]
    fn sample(&mut self, _: impl FnOnce() -> Sample) {}
}

/// Records everything (reports, pictures).
#[derive(Debug, Default, Clone)]
pub struct Trace {
    /// Terminated skills, in time order.
    pub rows: Vec<SkillRow>,
    /// Planned paths.
    pub plans: Vec<PlannedPath>,
    /// Position samples every `sample_every` steps.
    pub samples: Vec<Sample>,
    /// Container indices whose positions are sampled.
    pub movable: Vec<usize>,
    /// Sampling period in steps.
    pub sample_every: usize,
    step: usize,
}

impl Trace {
    /// A trace sampling every `sample_every` steps the given movable containers.
    pub fn new(sample_every: usize, movable: Vec<usize>) -> Self {
        Self {
            sample_every: sample_every.max(1),
            movable,
            ..Self::default()
        }
    }
}

impl Recorder for Trace {
    const ACTIVE: bool = true;
    fn skill_done(&mut self, row: SkillRow) {
        self.rows.push(row);
    }
    fn planned(&mut self, path: PlannedPath) {
        self.plans.push(path);
    }
    fn sample(&mut self, sample: impl FnOnce() -> Sample) {
        if self.step.is_multiple_of(self.sample_every) {
            self.samples.push(sample());
        }
        self.step += 1;
    }
}
