//! The mutable state of one simulation run — agents, where tools and containers are, which
//! tasks are done — kept in reusable buffers so that repeated runs do not allocate.

use crate::hrta::geom::Vec2;
use crate::hrta::nav::{Frame, NavScratch, Waypoint};
use crate::hrta::workplace::Workplace;

/// What an agent is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Look at the next task of the sequence.
    NextTask,
    /// The next task's predecessors are not finished (by another agent): waiting.
    WaitPrecedence,
    /// Work out the destination of the current skill.
    StartSkill,
    /// The object of the skill is with another agent: waiting.
    WaitResource,
    /// Walking to the skill's destination.
    Approach,
    /// At the destination; the skill's time runs.
    Execute,
    /// All tasks done; walking back to the initial position.
    Returning,
    /// Back at the initial position.
    Done,
    /// Its destination left the workplace area with the car: it can never get there.
    Stranded,
}

/// Where a tool or container is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Loc {
    /// In its home container (a tool) or at its initial place (a container).
    Home,
    /// Carried by agent `a`, at an offset from its centre (a trolley stays in front of
    /// whoever pushes it; tools and compartments sit at the centre).
    Held(u16, Vec2),
    /// Coupled to car `k` at an offset from its origin.
    Car(u16, Vec2),
}

/// One agent's run state.
#[derive(Debug, Clone)]
pub struct AgentState {
    /// Position.
    pub pos: Vec2,
    /// Velocity.
    pub vel: Vec2,
    /// What it is doing.
    pub phase: Phase,
    /// Position in its task sequence.
    pub seq_pos: usize,
    /// Current task (0-based), `usize::MAX` for none.
    pub task: usize,
    /// Current skill within the task.
    pub skill: usize,
    /// Seconds of the current skill done.
    pub progress: f64,
    /// Destination of the current skill (or the initial position when returning).
    pub goal: Waypoint,
    /// Planned intermediate waypoints to the goal.
    pub path: Vec<Waypoint>,
    /// Next waypoint in `path`.
    pub path_i: usize,
    /// When the path was last planned.
    pub planned_at: f64,
    /// Distance walked so far.
    pub walked: f64,
    /// Time spent waiting for other agents (precedence or objects).
    pub waiting: f64,
    /// Time it was back at its initial position, if it is.
    pub done_at: Option<f64>,
    /// Skills completed.
    pub skills_done: usize,
    /// Skills completed within the cycle time.
    pub skills_in_cycle: usize,
    /// Tasks completed.
    pub tasks_done: usize,
    /// Ergonomic load accumulated.
    pub ergo: f64,
    /// Time, distance and waiting at the last terminated skill (for increments).
    pub last_row: (f64, f64, f64),
}

impl AgentState {
    fn new(start: Vec2) -> Self {
        Self {
            pos: start,
            vel: Vec2::zeros(),
            phase: Phase::NextTask,
            seq_pos: 0,
            task: usize::MAX,
            skill: 0,
            progress: 0.0,
            goal: Waypoint {
                frame: Frame::World,
                local: start,
            },
            path: Vec::with_capacity(64),
            path_i: 0,
            planned_at: 0.0,
            walked: 0.0,
            waiting: 0.0,
            done_at: None,
            skills_done: 0,
            skills_in_cycle: 0,
            tasks_done: 0,
            ergo: 0.0,
            last_row: (0.0, 0.0, 0.0),
        }
    }

    fn reset(&mut self, start: Vec2) {
        let path = std::mem::take(&mut self.path);
        *self = Self {
            path,
            ..Self::new(start)
        };
        self.path.clear();
    }
}

/// All mutable state of a run; create once with [`SimState::new`] and reuse.
#[derive(Debug, Clone)]
pub struct SimState {
    /// Simulated time.
    pub t: f64,
    /// Agents, in workplace order.
    pub agents: Vec<AgentState>,
    /// Location of each tool (indexed by object; unused for other kinds).
    pub tools: Vec<Loc>,
    /// Location of each container.
    pub containers: Vec<Loc>,
    /// Parts each agent carries: `parts[a * n_objects + o]`.
    pub parts: Vec<u16>,
    /// Bit mask of finished tasks.
    pub tasks_done: u64,
    /// Car origins now.
    pub shifts: Vec<Vec2>,
    /// Path-finding buffers.
    pub nav: NavScratch,
    /// Agents in the order they act: workers first (primacy), then robots.
    pub order: Vec<usize>,
}

impl SimState {
    /// Buffers sized for `wp`.
    pub fn new(wp: &Workplace) -> Self {
        let mut s = Self {
            t: 0.0,
            agents: wp.agents.iter().map(|a| AgentState::new(a.start)).collect(),
            tools: vec![Loc::Home; wp.objects.len()],
            containers: vec![Loc::Home; wp.containers.len()],
            parts: vec![0; wp.objects.len() * wp.agents.len()],
            tasks_done: 0,
            shifts: wp.cars.iter().map(|c| c.origin).collect(),
            nav: NavScratch::default(),
            order: Vec::new(),
        };
        s.reset(wp);
        s
    }

    /// Back to the start of a cycle, keeping the buffers.
    pub fn reset(&mut self, wp: &Workplace) {
        self.t = 0.0;
        for (st, a) in self.agents.iter_mut().zip(&wp.agents) {
            st.reset(a.start);
        }
        self.tools.fill(Loc::Home);
        self.containers.fill(Loc::Home);
        self.parts.fill(0);
        self.tasks_done = 0;
        self.set_time(wp, 0.0);
        self.order.clear();
        use crate::hrta::workplace::AgentKind;
        for kind in [AgentKind::Worker, AgentKind::Robot] {
            self.order
                .extend((0..wp.agents.len()).filter(|&a| wp.agents[a].kind == kind));
        }
    }

    /// Advance the environment to time `t`: the cars move with the line.
    pub fn set_time(&mut self, wp: &Workplace, t: f64) {
        self.t = t;
        let v = wp.line_velocity();
        for (s, c) in self.shifts.iter_mut().zip(&wp.cars) {
            *s = c.origin + v * t;
        }
    }

    /// Centre of container `c` now (following its parents, carriers and cars).
    pub fn container_center(&self, wp: &Workplace, c: usize) -> Vec2 {
        match self.containers[c] {
            Loc::Home => match wp.containers[c].parent {
                Some(par) => {
                    self.container_center(wp, par) + wp.containers[c].center
                        - wp.containers[par].center
                }
                None => wp.containers[c].center,
            },
            Loc::Held(a, off) => self.agents[a as usize].pos + off,
            Loc::Car(k, off) => self.shifts[k as usize] + off,
        }
    }

    /// The agent carrying container `c` or one of the containers around it, if any.
    pub fn container_carrier(&self, wp: &Workplace, c: usize) -> Option<usize> {
        let mut k = c;
        loop {
            match self.containers[k] {
                Loc::Held(a, _) => return Some(a as usize),
                Loc::Car(..) => return None,
                Loc::Home => k = wp.containers[k].parent?,
            }
        }
    }

    /// True when container `c` (or what it sits in) travels with a car.
    pub fn container_on_car(&self, wp: &Workplace, c: usize) -> bool {
        let mut k = c;
        loop {
            match self.containers[k] {
                Loc::Car(..) => return true,
                Loc::Held(..) => return false,
                Loc::Home => match wp.containers[k].parent {
                    Some(p) => k = p,
                    None => return false,
                },
            }
        }
    }

    /// A frame's origin now.
    pub fn frame_origin(&self, wp: &Workplace, f: Frame) -> Vec2 {
        match f {
            Frame::World => Vec2::zeros(),
            Frame::Car(k) => self.shifts[k as usize],
            Frame::Container(c) => self.container_center(wp, c as usize),
        }
    }

    /// A frame's velocity (the line's for anything on a car, else zero).
    pub fn frame_velocity(&self, wp: &Workplace, f: Frame) -> Vec2 {
        match f {
            Frame::World => Vec2::zeros(),
            Frame::Car(_) => wp.line_velocity(),
            Frame::Container(c) if self.container_on_car(wp, c as usize) => wp.line_velocity(),
            Frame::Container(_) => Vec2::zeros(),
        }
    }

    /// A waypoint in floor coordinates now.
    pub fn world(&self, wp: &Workplace, w: Waypoint) -> Vec2 {
        self.frame_origin(wp, w.frame) + w.local
    }
}
