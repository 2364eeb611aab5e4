//! Motion times of the cell: one placement as MTM-1 REACH, GRASP, MOVE, POSITION, RELEASE,
//! scaled per actor (robot and human, equal by default).

use super::Product;
use super::env::Actor;
use crate::mtm::{Fit, Grasp, Move, MoveCase, Position, Reach, ReachCase, Release, Symmetry};

/// Where the gripper is in one placement's motion sequence (MTM level).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Nothing in progress.
    Idle,
    /// Reached for the part with this id.
    Reached(u32),
    /// Holding a part.
    Grasped,
    /// Moved the held part to the component with this index.
    Moved(usize),
    /// Positioned it there; RELEASE places it.
    Positioned(usize),
}

impl Motion {
    /// The name shown as the gripper's `^motion` on the input link.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Idle => "idle",
            Motion::Reached(_) => "reached",
            Motion::Grasped => "grasped",
            Motion::Moved(_) => "moved",
            Motion::Positioned(_) => "positioned",
        }
    }
}

/// Distances and speed factors from which each motion's MTM time follows.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct MotionTimes {
    /// Distance from the gripper's rest point to the conveyor, cm (REACH).
    pub reach_cm: f64,
    /// Distance from the conveyor to the product's origin, cm (added to MOVE).
    pub move_base_cm: f64,
    /// Length of one product unit, cm (when the product gives no unit).
    pub unit_cm: f64,
    /// Weight of a part, kg (MOVE's weight allowance).
    pub weight_kg: f64,
    /// Factor on the MTM time for robot motions.
    pub robot_factor: f64,
    /// Factor on the MTM time for the human operator.
    pub human_factor: f64,
}

impl Default for MotionTimes {
    fn default() -> Self {
        MotionTimes {
            reach_cm: 30.0,
            move_base_cm: 20.0,
            unit_cm: 0.8,
            weight_kg: 0.01,
            robot_factor: 1.0,
            human_factor: 1.0,
        }
    }
}

impl MotionTimes {
    /// REACH to a part in a varying location (case B), seconds.
    pub fn reach_s(&self) -> f64 {
        Reach::new(self.reach_cm.clamp(1.0, 300.0), ReachCase::B)
            .tmu()
            .map(|t| t.seconds())
            .unwrap_or(0.0)
    }
    /// GRASP of a small part (G1A), seconds.
    pub fn grasp_s(&self) -> f64 {
        Grasp::G1A.tmu().seconds()
    }
    /// MOVE to an exact location (case C) at component `c`, seconds.
    pub fn move_s(&self, product: &Product, c: usize) -> f64 {
        let unit = product
            .unit_mm()
            .map(|mm| mm / 10.0)
            .unwrap_or(self.unit_cm);
        let centre = product.components()[c].center();
        let d = self.move_base_cm + unit * centre.coords.norm();
        Move::new(d.clamp(1.0, 300.0), MoveCase::C, self.weight_kg)
            .tmu()
            .map(|t| t.seconds())
            .unwrap_or(0.0)
    }
    /// POSITION with a loose fit of a symmetrical part, easy to handle (P1SE), seconds.
    pub fn position_s(&self) -> f64 {
        Position {
            fit: Fit::Loose,
            symmetry: Symmetry::Symmetrical,
            difficult: false,
        }
        .tmu()
        .seconds()
    }
    /// RELEASE by opening the fingers (RL1), seconds.
    pub fn release_s(&self) -> f64 {
        Release::RL1.tmu().seconds()
    }
    /// One whole placement of component `c` by `by`, seconds.
    pub fn placement(&self, product: &Product, c: usize, by: Actor) -> f64 {
        let raw = self.reach_s()
            + self.grasp_s()
            + self.move_s(product, c)
            + self.position_s()
            + self.release_s();
        raw * match by {
            Actor::Robot => self.robot_factor,
            Actor::Human => self.human_factor,
        }
    }
}
