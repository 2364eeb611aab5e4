//! MTM-1 REACH and MOVE from the inch data card, with centimetre input and weight allowances.
//!
//! The card's rows are distances in inches (0.75, 1, 2, ..., 10, 12, ..., 30). A distance in
//! centimetres is converted to inches and rounded *up* to the next row, as an analyst reading
//! the card would; beyond 30 in the card's per-inch addition is applied for every started inch.
//! The inch card is used because the metric rows in the available transcriptions are faulty
//! (see `reference/mtm/`).

use super::error::MtmError;
use super::tmu::Tmu;
use serde::{Deserialize, Serialize};

/// Centimetres per inch.
pub const CM_PER_INCH: f64 = 2.54;
/// Pounds per kilogram.
pub const LB_PER_KG: f64 = 2.204_622_621_8;
/// The longest REACH or MOVE accepted, in cm. The card extends linearly beyond 30 in
/// (76.2 cm); longer transports involve body motions, so this bound catches unit mistakes.
pub const MAX_DISTANCE_CM: f64 = 200.0;
/// The heaviest effective weight the MOVE allowance table covers, in pounds.
pub const MAX_WEIGHT_LB: f64 = 47.5;

/// Table rows in inches, shared by REACH and MOVE.
const ROWS_IN: [f64; 21] = [
    0.75, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0,
    24.0, 26.0, 28.0, 30.0,
];

/// REACH columns A, B, C/D, E, hand-in-motion A, hand-in-motion B (TMU), one line per row.
const REACH_TMU: [[f64; 6]; 21] = [
    [2.0, 2.0, 2.0, 2.0, 1.6, 1.6],
    [2.5, 2.5, 3.6, 2.4, 2.3, 2.3],
    [4.0, 4.0, 5.9, 3.8, 3.5, 2.7],
    [5.3, 5.3, 7.3, 5.3, 4.5, 3.6],
    [6.1, 6.4, 8.4, 6.8, 4.9, 4.3],
    [6.5, 7.8, 9.4, 7.4, 5.3, 5.0],
    [7.0, 8.6, 10.1, 8.0, 5.7, 5.7],
    [7.4, 9.3, 10.8, 8.7, 6.1, 6.5],
    [7.9, 10.1, 11.5, 9.3, 6.5, 7.2],
    [8.3, 10.8, 12.2, 9.9, 6.9, 7.9],
    [8.7, 11.5, 12.9, 10.5, 7.3, 8.6],
    [9.6, 12.9, 14.2, 11.8, 8.1, 10.1],
    [10.5, 14.4, 15.6, 13.0, 8.9, 11.5],
    [11.4, 15.8, 17.0, 14.2, 9.7, 12.9],
    [12.3, 17.2, 18.4, 15.5, 10.5, 14.4],
    [13.1, 18.6, 19.8, 16.7, 11.3, 15.8],
    [14.0, 20.1, 21.2, 18.0, 12.1, 17.3],
    [14.9, 21.5, 22.5, 19.2, 12.9, 18.8],
    [15.8, 22.9, 23.9, 20.4, 13.7, 20.2],
    [16.7, 24.4, 25.3, 21.7, 14.5, 21.7],
    [17.5, 25.8, 26.7, 22.9, 15.3, 23.2],
];

/// REACH TMU per inch over 30 in, for columns A, B, C/D, E. The card gives no addition for
/// the hand-in-motion columns; A's and B's are used for them.
const REACH_PER_INCH: [f64; 6] = [0.4, 0.7, 0.7, 0.6, 0.4, 0.7];

/// MOVE columns A, B, C, hand-in-motion B (TMU), one line per row.
const MOVE_TMU: [[f64; 4]; 21] = [
    [2.0, 2.0, 2.0, 1.7],
    [2.5, 2.9, 3.4, 2.3],
    [3.6, 4.6, 5.2, 2.9],
    [4.9, 5.7, 6.7, 3.6],
    [6.1, 6.9, 8.0, 4.3],
    [7.3, 8.0, 9.2, 5.0],
    [8.1, 8.9, 10.3, 5.7],
    [8.9, 9.7, 11.1, 6.5],
    [9.7, 10.6, 11.8, 7.2],
    [10.5, 11.5, 12.7, 7.9],
    [11.3, 12.2, 13.5, 8.6],
    [12.9, 13.4, 15.2, 10.0],
    [14.4, 14.6, 16.9, 11.4],
    [16.0, 15.8, 18.7, 12.8],
    [17.6, 17.0, 20.4, 14.2],
    [19.2, 18.2, 22.1, 15.6],
    [20.8, 19.4, 23.8, 17.0],
    [22.4, 20.6, 25.5, 18.4],
    [24.0, 21.8, 27.3, 19.8],
    [25.5, 23.1, 29.0, 21.2],
    [27.1, 24.3, 30.7, 22.7],
];

/// MOVE TMU per inch over 30 in, for A, B, C; hand-in-motion B uses B's.
const MOVE_PER_INCH: [f64; 4] = [0.8, 0.6, 0.85, 0.6];

/// MOVE weight allowance: (weight up to, lb; dynamic factor; static constant, TMU).
const WEIGHT_CLASSES: [(f64, f64, f64); 10] = [
    (2.5, 1.00, 0.0),
    (7.5, 1.06, 2.2),
    (12.5, 1.11, 3.9),
    (17.5, 1.17, 5.6),
    (22.5, 1.22, 7.4),
    (27.5, 1.28, 9.1),
    (32.5, 1.33, 10.8),
    (37.5, 1.39, 12.5),
    (42.5, 1.44, 14.3),
    (47.5, 1.50, 16.0),
];

/// Slack when comparing a converted distance or weight with a row boundary, so that
/// 25.4 cm is the 10 in row and not the 12 in row.
const ROW_SLACK: f64 = 1e-9;

/// The REACH cases of the card.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ReachCase {
    /// To an object in a fixed location, in the other hand, or on which the other hand rests.
    A,
    /// To a single object whose location may vary slightly from cycle to cycle.
    B,
    /// To an object jumbled with other objects, so that search and select occur.
    C,
    /// To a very small object or where an accurate grasp is required (same column as C).
    D,
    /// To an indefinite location: body balance, next motion, out of the way.
    E,
    /// Case A with the hand in motion (the card's `mA` column).
    AInMotion,
    /// Case B with the hand in motion (the card's `mB` column).
    BInMotion,
}

impl ReachCase {
    fn column(self) -> usize {
        match self {
            ReachCase::A => 0,
            ReachCase::B => 1,
            ReachCase::C | ReachCase::D => 2,
            ReachCase::E => 3,
            ReachCase::AInMotion => 4,
            ReachCase::BInMotion => 5,
        }
    }
}

/// The MOVE cases of the card.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MoveCase {
    /// To the other hand or against a stop.
    A,
    /// To an approximate or indefinite location.
    B,
    /// To an exact location.
    C,
    /// Case B with the hand in motion (the card's `mB` column).
    BInMotion,
}

impl MoveCase {
    fn column(self) -> usize {
        match self {
            MoveCase::A => 0,
            MoveCase::B => 1,
            MoveCase::C => 2,
            MoveCase::BInMotion => 3,
        }
    }
}

/// A REACH: moving the empty hand to a destination.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reach {
    /// Path length of the hand in centimetres (0 < d <= [`MAX_DISTANCE_CM`]).
    pub distance_cm: f64,
    /// The card's case.
    pub case: ReachCase,
}

/// A MOVE: transporting an object to a destination.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Move {
    /// Path length of the hand in centimetres (0 < d <= [`MAX_DISTANCE_CM`]).
    pub distance_cm: f64,
    /// The card's case.
    pub case: MoveCase,
    /// Effective weight carried by the moving hand, in kg: the full weight for one hand,
    /// half of it per hand when both hands carry (see [`effective_weight_kg`]).
    pub weight_kg: f64,
}

/// The effective weight per hand (standard MTM rule): all of it for one hand, half for two.
pub fn effective_weight_kg(total_kg: f64, two_hands: bool) -> f64 {
    if two_hands { total_kg / 2.0 } else { total_kg }
}

/// Where a distance in cm falls on the card: a row index, or the whole inches beyond 30 in.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Row {
    /// Index into the 21 card rows.
    Table(usize),
    /// Started inches beyond the 30 in row.
    Beyond(f64),
}

fn row_of(element: &'static str, distance_cm: f64) -> Result<Row, MtmError> {
    if !distance_cm.is_finite() || distance_cm <= 0.0 || distance_cm > MAX_DISTANCE_CM {
        return Err(MtmError::OutOfRange {
            element,
            quantity: "distance",
            value: distance_cm,
            unit: "cm",
            expected: format!("0 < distance <= {MAX_DISTANCE_CM} cm"),
            hint: if distance_cm > MAX_DISTANCE_CM {
                "; longer transports need body motions (walk)"
            } else {
                ""
            },
        });
    }
    let inches = distance_cm / CM_PER_INCH;
    match ROWS_IN.iter().position(|&r| inches <= r + ROW_SLACK) {
        Some(i) => Ok(Row::Table(i)),
        None => Ok(Row::Beyond((inches - 30.0 - ROW_SLACK).ceil())),
    }
}

/// The card row (in inches) a distance in cm is read from; beyond 30 in, the started inch.
///
/// Shown to users so that they can check a lookup against the card.
pub fn card_row_inches(distance_cm: f64) -> Result<f64, MtmError> {
    Ok(match row_of("REACH/MOVE", distance_cm)? {
        Row::Table(i) => ROWS_IN[i],
        Row::Beyond(extra) => 30.0 + extra,
    })
}

impl Reach {
    /// A REACH of `distance_cm` centimetres of the given case.
    pub fn new(distance_cm: f64, case: ReachCase) -> Reach {
        Reach { distance_cm, case }
    }

    /// The standard time from the inch card.
    pub fn tmu(&self) -> Result<Tmu, MtmError> {
        let col = self.case.column();
        Ok(Tmu(match row_of("REACH", self.distance_cm)? {
            Row::Table(i) => REACH_TMU[i][col],
            Row::Beyond(extra) => REACH_TMU[20][col] + REACH_PER_INCH[col] * extra,
        }))
    }
}

/// The MOVE weight allowance for an effective weight in kg: (dynamic factor, static TMU).
pub fn weight_allowance(weight_kg: f64) -> Result<(f64, Tmu), MtmError> {
    let lb = weight_kg * LB_PER_KG;
    let class = if weight_kg.is_finite() && weight_kg >= 0.0 {
        WEIGHT_CLASSES.iter().find(|c| lb <= c.0 + ROW_SLACK)
    } else {
        None
    };
    match class {
        Some(&(_, factor, constant)) => Ok((factor, Tmu(constant))),
        None => Err(MtmError::OutOfRange {
            element: "MOVE",
            quantity: "weight",
            value: weight_kg,
            unit: "kg",
            expected: format!(
                "0 <= effective weight <= {:.2} kg ({MAX_WEIGHT_LB} lb)",
                MAX_WEIGHT_LB / LB_PER_KG
            ),
            hint: "; share a heavy load between both hands (effective_weight_kg)",
        }),
    }
}

impl Move {
    /// A MOVE of `distance_cm` centimetres, of the given case, carrying `weight_kg`.
    pub fn new(distance_cm: f64, case: MoveCase, weight_kg: f64) -> Move {
        Move {
            distance_cm,
            case,
            weight_kg,
        }
    }

    /// The standard time: the card's value times the dynamic factor plus the static
    /// constant of the weight class.
    pub fn tmu(&self) -> Result<Tmu, MtmError> {
        let col = self.case.column();
        let base = match row_of("MOVE", self.distance_cm)? {
            Row::Table(i) => MOVE_TMU[i][col],
            Row::Beyond(extra) => MOVE_TMU[20][col] + MOVE_PER_INCH[col] * extra,
        };
        let (factor, constant) = weight_allowance(self.weight_kg)?;
        Ok(Tmu(base * factor) + constant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_increasing_and_columns_monotone() {
        assert!(ROWS_IN.windows(2).all(|w| w[0] < w[1]));
        for col in 0..6 {
            assert!(
                REACH_TMU.windows(2).all(|w| w[0][col] <= w[1][col]),
                "reach {col}"
            );
        }
        for col in 0..4 {
            assert!(
                MOVE_TMU.windows(2).all(|w| w[0][col] <= w[1][col]),
                "move {col}"
            );
        }
    }

    #[test]
    fn exact_inch_boundaries_stay_on_their_row() {
        assert_eq!(row_of("R", 25.4).unwrap(), Row::Table(10));
        assert_eq!(row_of("R", 2.54 * 30.0).unwrap(), Row::Table(20));
        assert_eq!(row_of("R", 2.54 * 31.0).unwrap(), Row::Beyond(1.0));
        assert_eq!(row_of("R", 2.54 * 30.5).unwrap(), Row::Beyond(1.0));
    }
}
