//! MTM-1 elements other than REACH and MOVE: GRASP, POSITION, RELEASE, APPLY PRESSURE, TURN
//! and body, leg and foot motions, with their card values in TMU.

use super::error::MtmError;
use super::tmu::Tmu;
use serde::{Deserialize, Serialize};

/// The GRASP cases of the card.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Grasp {
    /// G1A, 2.0 TMU: pick-up grasp, small, medium or large object by itself, easily grasped.
    G1A,
    /// G1B, 3.5 TMU: very small object or object lying close against a flat surface.
    G1B,
    /// G1C1, 7.3 TMU: interference on bottom and one side of a nearly cylindrical object,
    /// diameter above 12 mm.
    G1C1,
    /// G1C2, 8.7 TMU: as G1C1, diameter 6 to 12 mm.
    G1C2,
    /// G1C3, 10.8 TMU: as G1C1, diameter up to 6 mm.
    G1C3,
    /// G2, 5.6 TMU: regrasp.
    G2,
    /// G3, 5.6 TMU: transfer grasp.
    G3,
    /// G4A, 7.3 TMU: jumbled objects, search and select, larger than 25x25x25 mm.
    G4A,
    /// G4B, 9.1 TMU: jumbled, up to 25x25x25 mm and larger than 6x6x3 mm.
    G4B,
    /// G4C, 12.9 TMU: jumbled, up to 6x6x3 mm.
    G4C,
    /// G5, 0 TMU: contact, sliding or hook grasp.
    G5,
}

impl Grasp {
    /// Every GRASP case, in card order.
    pub const ALL: [Grasp; 11] = [
        Grasp::G1A,
        Grasp::G1B,
        Grasp::G1C1,
        Grasp::G1C2,
        Grasp::G1C3,
        Grasp::G2,
        Grasp::G3,
        Grasp::G4A,
        Grasp::G4B,
        Grasp::G4C,
        Grasp::G5,
    ];

    /// The card code, e.g. `G1A`.
    pub fn code(self) -> &'static str {
        match self {
            Grasp::G1A => "G1A",
            Grasp::G1B => "G1B",
            Grasp::G1C1 => "G1C1",
            Grasp::G1C2 => "G1C2",
            Grasp::G1C3 => "G1C3",
            Grasp::G2 => "G2",
            Grasp::G3 => "G3",
            Grasp::G4A => "G4A",
            Grasp::G4B => "G4B",
            Grasp::G4C => "G4C",
            Grasp::G5 => "G5",
        }
    }

    /// The standard time.
    pub fn tmu(self) -> Tmu {
        Tmu(match self {
            Grasp::G1A => 2.0,
            Grasp::G1B => 3.5,
            Grasp::G1C1 => 7.3,
            Grasp::G1C2 => 8.7,
            Grasp::G1C3 => 10.8,
            Grasp::G2 | Grasp::G3 => 5.6,
            Grasp::G4A => 7.3,
            Grasp::G4B => 9.1,
            Grasp::G4C => 12.9,
            Grasp::G5 => 0.0,
        })
    }
}

/// The RELEASE cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Release {
    /// RL1, 2.0 TMU: normal release by opening the fingers.
    RL1,
    /// RL2, 0 TMU: contact release.
    RL2,
}

impl Release {
    /// The standard time.
    pub fn tmu(self) -> Tmu {
        match self {
            Release::RL1 => Tmu(2.0),
            Release::RL2 => Tmu(0.0),
        }
    }
}

/// The APPLY PRESSURE cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ApplyPressure {
    /// APA, 10.6 TMU: without regrasp.
    APA,
    /// APB, 16.2 TMU: with regrasp.
    APB,
}

impl ApplyPressure {
    /// The standard time.
    pub fn tmu(self) -> Tmu {
        match self {
            ApplyPressure::APA => Tmu(10.6),
            ApplyPressure::APB => Tmu(16.2),
        }
    }
}

/// Class of fit of a POSITION.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Fit {
    /// P1, loose: no pressure required.
    Loose,
    /// P2, close: light pressure required.
    Close,
    /// P3, exact: heavy pressure required.
    Exact,
}

/// Symmetry of the part being positioned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Symmetry {
    /// S: symmetrical, any orientation fits.
    Symmetrical,
    /// SS: semi-symmetrical, a few orientations fit.
    SemiSymmetrical,
    /// NS: non-symmetrical, one orientation fits.
    NonSymmetrical,
}

/// A POSITION: aligning, orienting and engaging one object with another.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Position {
    /// Class of fit.
    pub fit: Fit,
    /// Symmetry of the part.
    pub symmetry: Symmetry,
    /// Difficult to handle (the card's second column) rather than easy.
    pub difficult: bool,
}

/// POSITION values: rows P1S, P1SS, P1NS, P2S, ..., P3NS; columns easy, difficult to handle.
const POSITION_TMU: [[f64; 2]; 9] = [
    [5.6, 11.2],
    [9.1, 14.7],
    [10.4, 16.0],
    [16.2, 21.8],
    [19.7, 25.3],
    [21.0, 26.6],
    [43.0, 48.6],
    [46.5, 52.1],
    [47.8, 53.4],
];

impl Position {
    /// The standard time.
    pub fn tmu(&self) -> Tmu {
        let row = 3 * self.fit as usize + self.symmetry as usize;
        Tmu(POSITION_TMU[row][usize::from(self.difficult)])
    }

    /// The card code, e.g. `P1SE` (easy) or `P2NSD` (difficult).
    pub fn code(&self) -> String {
        let fit = 1 + self.fit as usize;
        let sym = ["S", "SS", "NS"][self.symmetry as usize];
        format!("P{fit}{sym}{}", if self.difficult { "D" } else { "E" })
    }
}

/// A TURN of the hand about the forearm's axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Turn {
    /// The angle turned, in degrees (0 < angle <= 180); read from the next 15-degree
    /// column, 30 degrees at least.
    pub degrees: f64,
    /// Weight or resistance turned, in kg: small up to 1 kg, medium up to 5, large up to 16.
    pub weight_kg: f64,
}

/// TURN columns (degrees) and values per weight class (small, medium, large).
const TURN_DEGREES: [f64; 11] = [
    30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 165.0, 180.0,
];
const TURN_TMU: [[f64; 11]; 3] = [
    [2.8, 3.5, 4.1, 4.8, 5.4, 6.1, 6.8, 7.4, 8.1, 8.7, 9.4],
    [4.4, 5.5, 6.5, 7.5, 8.5, 9.6, 10.6, 11.6, 12.7, 13.7, 14.8],
    [
        8.4, 10.5, 12.3, 14.4, 16.2, 18.3, 20.4, 22.2, 24.3, 26.1, 28.2,
    ],
];

impl Turn {
    /// The standard time.
    pub fn tmu(&self) -> Result<Tmu, MtmError> {
        let col = TURN_DEGREES
            .iter()
            .position(|&d| self.degrees > 0.0 && self.degrees <= d + 1e-9)
            .ok_or_else(|| MtmError::OutOfRange {
                element: "TURN",
                quantity: "angle",
                value: self.degrees,
                unit: "degrees",
                expected: "0 < angle <= 180 degrees".into(),
                hint: "; a larger turn is a regrasp and a second TURN",
            })?;
        let w = self.weight_kg;
        let class = if !(w.is_finite() && w >= 0.0) || w > 16.0 {
            return Err(MtmError::OutOfRange {
                element: "TURN",
                quantity: "weight",
                value: w,
                unit: "kg",
                expected: "0 <= weight <= 16 kg".into(),
                hint: "",
            });
        } else if w <= 1.0 {
            0
        } else if w <= 5.0 {
            1
        } else {
            2
        };
        Ok(Tmu(TURN_TMU[class][col]))
    }
}

/// Body, leg and foot motions of the MTM-1 card.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum BodyMotion {
    /// FM, 8.5 TMU: foot motion up to 10 cm.
    FootMotion,
    /// FMP, 19.1 TMU: foot motion with heavy pressure.
    FootMotionHeavyPressure,
    /// LM: leg motion, 7.1 TMU up to 15 cm plus 0.5 TMU per further started cm.
    LegMotion {
        /// Distance in cm (0 < d <= 100).
        distance_cm: f64,
    },
    /// SS-C1: side step case I (the next motion starts before the leg lands), 17.0 TMU at
    /// 30 cm plus 0.2 per further started cm. Shorter side steps are REACH or MOVE time.
    SideStepCase1 {
        /// Distance in cm (30 <= d <= 200).
        distance_cm: f64,
    },
    /// SS-C2: side step case II (both legs move), 34.1 TMU at 30 cm plus 0.4 per further cm.
    SideStepCase2 {
        /// Distance in cm (30 <= d <= 200).
        distance_cm: f64,
    },
    /// TBC1, 18.6 TMU: turn body 45 to 90 degrees, case I.
    TurnBodyCase1,
    /// TBC2, 37.2 TMU: turn body 45 to 90 degrees, case II.
    TurnBodyCase2,
    /// SIT, 34.7 TMU.
    Sit,
    /// STD, 43.4 TMU: stand from a sitting position.
    Stand,
    /// B/S, 29.0 TMU: bend or stoop.
    BendOrStoop,
    /// AB/AS, 31.9 TMU: arise from bend or stoop.
    AriseFromBend,
    /// KOK, 29.0 TMU: kneel on one knee.
    KneelOneKnee,
    /// KBK, 69.4 TMU: kneel on both knees.
    KneelBothKnees,
    /// AKOK, 31.9 TMU: arise from kneeling on one knee.
    AriseOneKnee,
    /// AKBK, 76.7 TMU: arise from kneeling on both knees.
    AriseBothKnees,
    /// W-P: walk, 15.0 TMU per pace, 17.0 when obstructed.
    WalkPaces {
        /// Number of paces (0 to 1000).
        paces: u32,
        /// Obstructed walking (W-PO).
        obstructed: bool,
    },
    /// W-FT: walk, 5.3 TMU per foot of distance.
    WalkFeet {
        /// Distance in feet (0 <= d <= 3000).
        feet: f64,
    },
}

fn check_range(
    element: &'static str,
    quantity: &'static str,
    value: f64,
    unit: &'static str,
    (min, max): (f64, f64),
    hint: &'static str,
) -> Result<f64, MtmError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(MtmError::OutOfRange {
            element,
            quantity,
            value,
            unit,
            expected: format!("{min} <= {quantity} <= {max} {unit}"),
            hint,
        })
    }
}

/// Started units of `value` above `base` (0 when at or below it).
fn started_above(value: f64, base: f64) -> f64 {
    (value - base - 1e-9).ceil().max(0.0)
}

impl BodyMotion {
    /// The standard time.
    pub fn tmu(&self) -> Result<Tmu, MtmError> {
        Ok(Tmu(match *self {
            BodyMotion::FootMotion => 8.5,
            BodyMotion::FootMotionHeavyPressure => 19.1,
            BodyMotion::LegMotion { distance_cm } => {
                let d = check_range("LM", "distance", distance_cm, "cm", (1e-9, 100.0), "")?;
                7.1 + 0.5 * started_above(d, 15.0)
            }
            BodyMotion::SideStepCase1 { distance_cm } => {
                let hint = "; shorter side steps are REACH or MOVE time";
                let d = check_range("SS-C1", "distance", distance_cm, "cm", (30.0, 200.0), hint)?;
                17.0 + 0.2 * started_above(d, 30.0)
            }
            BodyMotion::SideStepCase2 { distance_cm } => {
                let hint = "; shorter side steps are REACH or MOVE time";
                let d = check_range("SS-C2", "distance", distance_cm, "cm", (30.0, 200.0), hint)?;
                34.1 + 0.4 * started_above(d, 30.0)
            }
            BodyMotion::TurnBodyCase1 => 18.6,
            BodyMotion::TurnBodyCase2 => 37.2,
            BodyMotion::Sit => 34.7,
            BodyMotion::Stand => 43.4,
            BodyMotion::BendOrStoop | BodyMotion::KneelOneKnee => 29.0,
            BodyMotion::AriseFromBend | BodyMotion::AriseOneKnee => 31.9,
            BodyMotion::KneelBothKnees => 69.4,
            BodyMotion::AriseBothKnees => 76.7,
            BodyMotion::WalkPaces { paces, obstructed } => {
                check_range("W-P", "paces", f64::from(paces), "paces", (0.0, 1000.0), "")?;
                f64::from(paces) * if obstructed { 17.0 } else { 15.0 }
            }
            BodyMotion::WalkFeet { feet } => {
                5.3 * check_range("W-FT", "distance", feet, "ft", (0.0, 3000.0), "")?
            }
        }))
    }
}
