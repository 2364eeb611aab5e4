//! The workplace file format as it is written (serde structs mirroring the TOML), before
//! validation. See `examples/workplaces/README.md` and the commented `golf7.toml` for the
//! format; [`super::load()`] turns this into a checked [`super::Workplace`].

use super::destination::{Category, ObjectKind};
use serde::Deserialize;

/// A point or size `[x, y]` in metres.
pub type P2 = [f64; 2];

/// The whole file. A workplace file may hold everything, or name a separate layout file in
/// `layout` that supplies `area`, `line`, `cars`, `obstacles`, `containers`, `tools`, `parts`,
/// `mounts` and `agents` (then the work file must not define them itself).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDoc {
    /// Name, cycle time and description.
    pub workplace: Option<FileMeta>,
    /// Path of a layout file, relative to this file.
    pub layout: Option<String>,
    /// Simulation settings.
    pub simulation: Option<FileSim>,
    /// Fitness weights.
    pub fitness: Option<FileWeights>,
    /// The workplace area.
    pub area: Option<FileArea>,
    /// The assembly line.
    pub line: Option<FileLine>,
    /// Cars on the line.
    #[serde(default)]
    pub cars: Vec<FileCar>,
    /// Fixed obstacles (pillars, conveyors, racks that hold nothing).
    #[serde(default)]
    pub obstacles: Vec<FileObstacle>,
    /// Containers.
    #[serde(default)]
    pub containers: Vec<FileContainer>,
    /// Tools.
    #[serde(default)]
    pub tools: Vec<FileObject>,
    /// Parts.
    #[serde(default)]
    pub parts: Vec<FileObject>,
    /// Mounting locations on cars.
    #[serde(default)]
    pub mounts: Vec<FileMount>,
    /// Workers and robots.
    #[serde(default)]
    pub agents: Vec<FileAgent>,
    /// The tasks of the work description.
    #[serde(default)]
    pub tasks: Vec<FileTask>,
    /// Optional precedence matrix: `precedence[i][j] = 1` means task i+1 must be finished
    /// before task j+1 starts.
    pub precedence: Option<Vec<Vec<u8>>>,
    /// Default allocation: agent id → task numbers in order.
    pub allocation: Option<indexmap::IndexMap<String, Vec<usize>>>,
}

/// `[workplace]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileMeta {
    /// Display name.
    pub name: String,
    /// Cycle time of the line in seconds.
    pub cycle_time_s: f64,
    /// Free text.
    pub description: Option<String>,
}

/// `[simulation]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileSim {
    /// Time step in seconds (default 0.05).
    pub dt_s: Option<f64>,
    /// Give up after this simulated time (default 5 × the cycle time).
    pub max_time_s: Option<f64>,
    /// How close an agent must come to a destination, in metres (default 0.05).
    pub arrive_m: Option<f64>,
    /// Extra clearance paths keep from obstacles, in metres (default 0.05).
    pub clearance_m: Option<f64>,
    /// How often a path is re-planned while its goal or obstacles move, in seconds (0.5).
    pub replan_s: Option<f64>,
}

/// `[fitness]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileWeights {
    /// Weight of the task progress within the cycle.
    pub progress: Option<f64>,
    /// Weight of the waiting (finish-time imbalance) term.
    pub waiting: Option<f64>,
    /// Weight of the walking-distance term.
    pub distance: Option<f64>,
}

/// `[area]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileArea {
    /// Lower-left corner.
    pub min: P2,
    /// Upper-right corner.
    pub max: P2,
}

/// `[line]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileLine {
    /// Direction the cars move (normalised on load).
    pub direction: P2,
    /// Speed in m/s.
    pub speed_m_s: f64,
}

/// `[[cars]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileCar {
    /// Identifier mounts refer to.
    pub id: String,
    /// Position of the car's origin at the start of the cycle.
    pub origin: P2,
    /// Convex outline, relative to the origin.
    pub outline: Vec<P2>,
}

/// `[[obstacles]]`: a rectangle (`center` + `size`) or a convex `outline`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileObstacle {
    /// Identifier for messages and pictures.
    pub id: String,
    /// Rectangle centre.
    pub center: Option<P2>,
    /// Rectangle size.
    pub size: Option<P2>,
    /// Convex outline (absolute).
    pub outline: Option<Vec<P2>>,
}

/// `[[containers]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileContainer {
    /// Identifier (shares the namespace of tools and parts).
    pub id: String,
    /// Centre at the start (absolute); optional for a container inside another.
    pub center: Option<P2>,
    /// Width and depth.
    pub size: Option<P2>,
    /// Where an agent stands to reach it, relative to its centre.
    pub access: Option<P2>,
    /// Ids of tools, parts and containers inside.
    #[serde(default)]
    pub holds: Vec<String>,
}

/// `[[tools]]` and `[[parts]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileObject {
    /// Identifier.
    pub id: String,
    /// Free text.
    pub description: Option<String>,
}

/// `[[mounts]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileMount {
    /// Identifier tasks refer to.
    pub id: String,
    /// The car (default: the first car).
    pub car: Option<String>,
    /// The mounting point, relative to the car's origin.
    pub at: P2,
    /// Where the agent stands, relative to the car's origin (default: computed from reach).
    pub stand: Option<P2>,
}

/// Agent kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AgentKind {
    /// A human worker: has primacy, never yields to a robot.
    Worker,
    /// A mobile robot: yields to workers.
    Robot,
}

impl AgentKind {
    /// The lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            AgentKind::Worker => "worker",
            AgentKind::Robot => "robot",
        }
    }
}

/// `[[agents]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileAgent {
    /// Identifier (used in allocations: `--assign ID=1,2`).
    pub id: String,
    /// Worker or robot.
    pub kind: AgentKind,
    /// Initial position (and where it returns at the end).
    pub start: P2,
    /// Top speed in m/s.
    pub speed_m_s: f64,
    /// Acceleration and braking limit in m/s² (default 1.0).
    pub accel_m_s2: Option<f64>,
    /// Body radius in metres.
    pub radius_m: f64,
    /// Reaction distance in metres: how close another agent may come before this one evades.
    pub reaction_m: f64,
    /// Reach in metres from the body centre (default 0.6).
    pub reach_m: Option<f64>,
    /// Proportional gain of the position controller, 1/s (default 4).
    pub gain: Option<f64>,
}

/// `[[tasks]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileTask {
    /// What the task is.
    pub name: String,
    /// Mounting location id.
    pub mount: String,
    /// Which agent kinds may do it (default both).
    pub who: Option<Vec<AgentKind>>,
    /// Task numbers that must be finished first.
    #[serde(default)]
    pub after: Vec<usize>,
    /// The skills, in their fixed order.
    pub skills: Vec<FileSkill>,
}

/// `[[tasks.skills]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSkill {
    /// What the step is (the terminated-skill label in the timeline).
    pub name: String,
    /// Pick, place, handle, walk, wait, screw or check.
    pub category: Category,
    /// The object handled (tool, part or container id).
    pub object: Option<String>,
    /// MTM-UAS code with distance class, e.g. `AA2`, or a list of codes done one after
    /// the other (`["AA2", "AG2"]`), whose times add up.
    pub mtm: Option<MtmCodes>,
    /// Explicit standard time in seconds (instead of `mtm`).
    pub time_s: Option<f64>,
    /// How often the motion is repeated (default 1).
    pub repetitions: Option<u32>,
    /// Ergonomic load of one repetition for a worker (points).
    pub ergo: Option<f64>,
    /// The robot's time in seconds, if it differs.
    pub robot_time_s: Option<f64>,
    /// The robot's MTM-UAS code(s), if they differ.
    pub robot_mtm: Option<MtmCodes>,
    /// False when a robot cannot do this skill (then the whole task is worker-only).
    pub robot: Option<bool>,
}

/// One MTM-UAS code or a sequence of them.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum MtmCodes {
    /// A single code.
    One(String),
    /// Codes done one after the other.
    Many(Vec<String>),
}

impl MtmCodes {
    /// The codes as a slice-like list.
    pub fn codes(&self) -> Vec<&str> {
        match self {
            MtmCodes::One(c) => vec![c.as_str()],
            MtmCodes::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }

    /// The codes joined with `+`, for display.
    pub fn joined(&self) -> String {
        self.codes().join("+")
    }
}

/// The kind an object id was declared with.
pub fn declared_kind(doc: &FileDoc, id: &str) -> Option<ObjectKind> {
    if doc.tools.iter().any(|t| t.id == id) {
        Some(ObjectKind::Tool)
    } else if doc.parts.iter().any(|t| t.id == id) {
        Some(ObjectKind::Part)
    } else if doc.containers.iter().any(|t| t.id == id) {
        Some(ObjectKind::Container)
    } else {
        None
    }
}
