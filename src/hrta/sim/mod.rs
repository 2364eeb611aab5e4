//! The simulation loop of paper 2: per step, move the cars, move the agents (path to the next
//! waypoint, proportional control, potential-field avoidance, the worker's primacy), then run
//! each agent's job execution logic (task, skill, destination, progress, attach/detach).
//!
//! # Brief overview
//! - [`Simulator`] holds what does not change between runs of one workplace (navigation
//!   graphs per agent, fixed obstacles); it is `Sync`, so threads can share it.
//! - [`SimState`] holds what a run changes; reuse one per thread so runs do not allocate.
//! - [`Simulator::run`] is the fast path (an [`Outcome`]), [`Simulator::run_traced`] also
//!   records the timeline, paths and samples for reports and pictures.

mod job;
mod motion;
pub mod record;
pub mod state;

use super::allocation::Allocation;
use super::geom::ConvexPolygon;
use super::nav::NavGraph;
use super::workplace::{AgentKind, Workplace};
use record::{NoRecord, Recorder, Sample, SkillRow, Trace};
pub use state::{Phase, SimState};

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// Every agent finished its tasks and is back at its initial position.
    Finished,
    /// Every unfinished agent waits for another: nothing can change any more.
    Deadlock,
    /// The simulated time reached `max_time_s`.
    TimeLimit,
    /// An agent's destination left the workplace area with the car (the rest finished or
    /// wait): the allocation cannot be completed.
    Stranded,
}

/// The figures of one agent after a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AgentOutcome {
    /// Time it was back at its initial position (or the end of the run if never).
    pub time_s: f64,
    /// Distance walked (including following the car while working).
    pub walking_m: f64,
    /// Time spent waiting for other agents (precedence, objects in use).
    pub waiting_s: f64,
    /// Skills completed.
    pub skills_done: usize,
    /// Skills completed within the cycle time.
    pub skills_in_cycle: usize,
    /// Tasks completed.
    pub tasks_done: usize,
    /// Ergonomic load taken (workers only; 0 for robots).
    pub ergo: f64,
    /// Whether it finished and returned.
    pub finished: bool,
}

/// What a run produced: the inputs of the fitness and of the report totals.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Outcome {
    /// Time until the last agent was back at its initial position.
    pub total_time_s: f64,
    /// Per agent, in workplace order.
    pub agents: Vec<AgentOutcome>,
    /// Skills of the whole work description.
    pub skills_total: usize,
    /// Skills completed within the cycle time (all agents).
    pub skills_in_cycle: usize,
    /// Why the run ended.
    pub end: EndReason,
    /// Steps simulated.
    pub steps: usize,
}

/// The precomputed, shareable part of the simulation of one workplace.
#[derive(Debug, Clone)]
pub struct Simulator<'w> {
    /// The workplace.
    pub wp: &'w Workplace,
    /// Visibility graph per agent (sized by its radius).
    navs: Vec<NavGraph>,
    /// Fixed obstacle outlines (obstacles and fixed containers), not grown.
    statics: Vec<ConvexPolygon>,
}

impl<'w> Simulator<'w> {
    /// Precompute navigation for every agent of `wp`.
    pub fn new(wp: &'w Workplace) -> Self {
        let statics = fixed_obstacles(wp);
        let cars: Vec<ConvexPolygon> = wp.cars.iter().map(|c| c.outline.clone()).collect();
        let navs = wp
            .agents
            .iter()
            .map(|a| {
                NavGraph::new(
                    &statics,
                    &cars,
                    a.radius_m + wp.settings.clearance_m,
                    wp.area,
                )
            })
            .collect();
        Self { wp, navs, statics }
    }

    /// The navigation graph of agent `a`.
    pub fn nav(&self, a: usize) -> &NavGraph {
        &self.navs[a]
    }

    /// The fixed obstacle outlines the agents avoid (obstacles and containers nobody moves).
    pub fn statics(&self) -> &[ConvexPolygon] {
        &self.statics
    }

    /// Simulate one cycle of `alloc` (which must have passed [`Allocation::check`]) with
    /// reusable state `st`; records nothing.
    pub fn run(&self, alloc: &Allocation, st: &mut SimState) -> Outcome {
        self.run_with(alloc, st, &mut NoRecord)
    }

    /// Simulate one cycle and record the timeline, paths and samples (one sample per
    /// `sample_every` steps).
    pub fn run_traced(&self, alloc: &Allocation, sample_every: usize) -> (Outcome, Trace) {
        let mut st = SimState::new(self.wp);
        let movable: Vec<usize> = (0..self.wp.containers.len())
            .filter(|&c| self.wp.containers[c].movable)
            .collect();
        let mut trace = Trace::new(sample_every, movable);
        let out = self.run_with(alloc, &mut st, &mut trace);
        (out, trace)
    }

    fn run_with<R: Recorder>(&self, alloc: &Allocation, st: &mut SimState, rec: &mut R) -> Outcome {
        let wp = self.wp;
        st.reset(wp);
        let dt = wp.settings.dt_s;
        let max_steps = (wp.settings.max_time_s / dt).ceil() as usize;
        if R::ACTIVE {
            for a in 0..wp.agents.len() {
                rec.skill_done(SkillRow {
                    agent: a,
                    task: 0,
                    skill: 1,
                    name: "Initial position".into(),
                    incr_s: 0.0,
                    total_s: 0.0,
                    incr_m: 0.0,
                    total_m: 0.0,
                    wait_s: 0.0,
                });
            }
            self.sample(st, rec);
        }
        // Instant transitions at t = 0 (take the first task, plan the first path).
        for i in 0..st.order.len() {
            let a = st.order[i];
            self.job(a, alloc, st, rec);
        }
        let mut end = EndReason::TimeLimit;
        let mut steps = 0;
        for step in 1..=max_steps {
            steps = step;
            // Rounded so that reported times read 43.9, not 43.900000000000006.
            st.set_time(wp, (step as f64 * dt * 1e9).round() / 1e9);
            for i in 0..st.order.len() {
                let a = st.order[i];
                self.motion(a, st, dt);
            }
            for i in 0..st.order.len() {
                let a = st.order[i];
                let ag = &mut st.agents[a];
                match ag.phase {
                    Phase::Execute => ag.progress += dt,
                    Phase::WaitPrecedence | Phase::WaitResource => ag.waiting += dt,
                    _ => {}
                }
                self.job(a, alloc, st, rec);
            }
            if R::ACTIVE {
                self.sample(st, rec);
            }
            if st.agents.iter().all(|g| g.phase == Phase::Done) {
                end = EndReason::Finished;
                break;
            }
            if all_waiting(st) {
                // An agent earlier in this pass may have waited for a task that a later one
                // finished in the same pass: give every agent one more look first.
                for i in 0..st.order.len() {
                    let a = st.order[i];
                    self.job(a, alloc, st, rec);
                }
                if all_waiting(st) {
                    end = if st.agents.iter().any(|g| g.phase == Phase::Stranded) {
                        EndReason::Stranded
                    } else {
                        EndReason::Deadlock
                    };
                    break;
                }
            }
        }
        self.outcome(st, end, steps)
    }

    fn sample<R: Recorder>(&self, st: &SimState, rec: &mut R) {
        let wp = self.wp;
        rec.sample(|| Sample {
            t: st.t,
            agents: st.agents.iter().map(|g| g.pos).collect(),
            containers: (0..wp.containers.len())
                .filter(|&c| wp.containers[c].movable)
                .map(|c| st.container_center(wp, c))
                .collect(),
            doing: st
                .agents
                .iter()
                .map(|g| (g.phase, g.task, g.skill))
                .collect(),
        });
    }

    fn outcome(&self, st: &SimState, end: EndReason, steps: usize) -> Outcome {
        let agents: Vec<AgentOutcome> = st
            .agents
            .iter()
            .map(|g| AgentOutcome {
                time_s: g.done_at.unwrap_or(st.t),
                walking_m: g.walked,
                waiting_s: g.waiting,
                skills_done: g.skills_done,
                skills_in_cycle: g.skills_in_cycle,
                tasks_done: g.tasks_done,
                ergo: g.ergo,
                finished: g.done_at.is_some(),
            })
            .collect();
        Outcome {
            total_time_s: agents.iter().map(|a| a.time_s).fold(0.0, f64::max),
            skills_in_cycle: agents.iter().map(|a| a.skills_in_cycle).sum(),
            skills_total: self.wp.skill_count(),
            agents,
            end,
            steps,
        }
    }
}

/// Fixed obstacles: the `[[obstacles]]` and every container with an outline that no skill
/// moves.
pub fn fixed_obstacles(wp: &Workplace) -> Vec<ConvexPolygon> {
    let mut v: Vec<ConvexPolygon> = wp.obstacles.iter().map(|o| o.shape.clone()).collect();
    for c in &wp.containers {
        if let (Some(half), false) = (c.half, c.movable) {
            v.push(ConvexPolygon::rect(c.center, half));
        }
    }
    v
}

/// True when every unfinished agent waits for another or is stranded: nothing can change
/// any more.
fn all_waiting(st: &SimState) -> bool {
    st.agents.iter().all(|g| {
        matches!(
            g.phase,
            Phase::Done | Phase::WaitPrecedence | Phase::WaitResource | Phase::Stranded
        )
    })
}

/// True when agent kind `a` evades agent kind `b` (workers have primacy over robots).
pub fn yields(a: AgentKind, b: AgentKind) -> bool {
    !(a == AgentKind::Worker && b == AgentKind::Robot)
}
