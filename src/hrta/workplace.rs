//! The checked workplace: work description (tasks, skills, precedence) and layout (line, cars,
//! containers, mounting locations, agents), index-based so the simulation never looks a name
//! up. Built only by [`super::load()`], which enforces the invariants listed on each type.

use super::allocation::Allocation;
use super::destination::{Category, Destination, ObjectKind};
pub use super::file::AgentKind;
use super::geom::{ConvexPolygon, Vec2};
use serde::Serialize;
use std::path::PathBuf;

/// A workplace ready to simulate.
///
/// Invariants: every index points into its vector; the precedence relation is acyclic; at
/// most 64 tasks; every tool and part sits in a container; every skill's destination is
/// decided (paper 2's Table 2).
#[derive(Debug, Clone)]
pub struct Workplace {
    /// Display name.
    pub name: String,
    /// Free text from the file.
    pub description: Option<String>,
    /// The file it was loaded from.
    pub source: PathBuf,
    /// The line's cycle time in seconds.
    pub cycle_time_s: f64,
    /// Simulation settings.
    pub settings: Settings,
    /// Default fitness weights.
    pub weights: Weights,
    /// Lower-left and upper-right corner of the workplace area.
    pub area: (Vec2, Vec2),
    /// Unit direction the line moves in.
    pub line_direction: Vec2,
    /// Line speed in m/s.
    pub line_speed: f64,
    /// Cars on the line.
    pub cars: Vec<Car>,
    /// Fixed obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Tools, parts and containers, in one namespace.
    pub objects: Vec<Object>,
    /// The containers (each is also an object).
    pub containers: Vec<Container>,
    /// Mounting locations on cars.
    pub mounts: Vec<Mount>,
    /// Workers and robots, in file order.
    pub agents: Vec<Agent>,
    /// The tasks, numbered 1.. in file order.
    pub tasks: Vec<Task>,
    /// The allocation given in the file, if any.
    pub default_allocation: Option<Allocation>,
}

impl Workplace {
    /// The line's velocity vector (m/s).
    pub fn line_velocity(&self) -> Vec2 {
        self.line_direction * self.line_speed
    }

    /// How far the line moves in one cycle: paper 2's `s_c`.
    pub fn cycle_length_m(&self) -> f64 {
        self.line_speed * self.cycle_time_s
    }

    /// Total number of skills over all tasks.
    pub fn skill_count(&self) -> usize {
        self.tasks.iter().map(|t| t.skills.len()).sum()
    }

    /// Index of the agent with this id.
    pub fn agent_index(&self, id: &str) -> Option<usize> {
        self.agents.iter().position(|a| a.id == id)
    }

    /// Whether an agent of `kind` may do task `task` (0-based).
    pub fn can_do(&self, kind: AgentKind, task: usize) -> bool {
        let t = &self.tasks[task];
        match kind {
            AgentKind::Worker => t.worker_ok,
            AgentKind::Robot => t.robot_ok,
        }
    }
}

/// Simulation settings (`[simulation]`).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Settings {
    /// Time step in seconds.
    pub dt_s: f64,
    /// The run stops unfinished after this simulated time.
    pub max_time_s: f64,
    /// Arrival tolerance in metres.
    pub arrive_m: f64,
    /// Extra clearance between planned paths and obstacles, in metres.
    pub clearance_m: f64,
    /// Re-planning period while goals or obstacles move, in seconds.
    pub replan_s: f64,
}

/// Fitness weights of SPEC §5: `f = progress·p_n + waiting·t_n + distance·s_n`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// Weight of the task progress p_n.
    pub progress: f64,
    /// Weight of the waiting term t_n.
    pub waiting: f64,
    /// Weight of the distance term s_n.
    pub distance: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Self {
            progress: 0.5,
            waiting: 0.1,
            distance: 0.4,
        }
    }
}

/// A car: a convex outline that moves with the line.
#[derive(Debug, Clone)]
pub struct Car {
    /// Identifier.
    pub id: String,
    /// Origin at the start of the cycle.
    pub origin: Vec2,
    /// Outline relative to the origin.
    pub outline: ConvexPolygon,
}

/// A fixed obstacle.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Identifier.
    pub id: String,
    /// Absolute outline.
    pub shape: ConvexPolygon,
}

/// A tool, part or container.
#[derive(Debug, Clone)]
pub struct Object {
    /// Identifier.
    pub id: String,
    /// What it is.
    pub kind: ObjectKind,
    /// The container it starts in (its home), if any. Always set for tools and parts.
    pub home: Option<usize>,
    /// For a container object: its index in [`Workplace::containers`].
    pub container: Option<usize>,
}

/// A container: holds objects; has a rectangle unless it only marks a place inside its parent.
#[derive(Debug, Clone)]
pub struct Container {
    /// Identifier (same as its object's).
    pub id: String,
    /// Its index in [`Workplace::objects`].
    pub object: usize,
    /// The container it sits in at the start.
    pub parent: Option<usize>,
    /// Centre at the start, absolute.
    pub center: Vec2,
    /// Half width and depth; `None` for a compartment without its own outline.
    pub half: Option<Vec2>,
    /// Standing point relative to the centre, if given.
    pub access: Option<Vec2>,
    /// True when some skill carries it (or its parent): then it is no navigation obstacle.
    pub movable: bool,
}

/// A mounting location on a car.
#[derive(Debug, Clone)]
pub struct Mount {
    /// Identifier.
    pub id: String,
    /// Index of the car.
    pub car: usize,
    /// The mounting point relative to the car's origin.
    pub at: Vec2,
    /// Standing point relative to the car's origin, if given.
    pub stand: Option<Vec2>,
}

/// A worker or robot and its physical parameters.
#[derive(Debug, Clone)]
pub struct Agent {
    /// Identifier.
    pub id: String,
    /// Worker or robot.
    pub kind: AgentKind,
    /// Initial position.
    pub start: Vec2,
    /// Top speed, m/s.
    pub speed_m_s: f64,
    /// Acceleration limit, m/s².
    pub accel_m_s2: f64,
    /// Body radius, m.
    pub radius_m: f64,
    /// Reaction distance, m.
    pub reaction_m: f64,
    /// Reach from the body centre, m (always above the radius).
    pub reach_m: f64,
    /// Proportional controller gain, 1/s.
    pub gain: f64,
}

/// A task: a fixed sequence of skills at one mounting location.
#[derive(Debug, Clone)]
pub struct Task {
    /// What it is.
    pub name: String,
    /// Index of its mounting location.
    pub mount: usize,
    /// A worker may do it.
    pub worker_ok: bool,
    /// A robot may do it (false also when one of its skills is marked `robot = false`).
    pub robot_ok: bool,
    /// Tasks (0-based) that must be finished before it starts.
    pub after: Vec<usize>,
    /// The same as a bit mask.
    pub after_mask: u64,
    /// The skills in order.
    pub skills: Vec<Skill>,
}

/// One skill of a task.
#[derive(Debug, Clone)]
pub struct Skill {
    /// Label for the timeline.
    pub name: String,
    /// What it does.
    pub category: Category,
    /// The object handled, an index into [`Workplace::objects`].
    pub object: Option<usize>,
    /// Where the agent goes first (from Table 2).
    pub destination: Destination,
    /// Total standard time (all repetitions) for a worker and for a robot, in seconds.
    pub time_s: [f64; 2],
    /// Repetitions (already included in `time_s`).
    pub repetitions: u32,
    /// Ergonomic load for a worker, all repetitions.
    pub ergo: f64,
    /// The MTM-UAS code, if the time came from one.
    pub mtm: Option<String>,
}

impl Skill {
    /// The standard time for an agent of `kind`.
    pub fn time_for(&self, kind: AgentKind) -> f64 {
        match kind {
            AgentKind::Worker => self.time_s[0],
            AgentKind::Robot => self.time_s[1],
        }
    }
}
