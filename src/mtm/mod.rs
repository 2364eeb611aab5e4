//! MTM-1 and MTM-UAS tables and motion-time calculation.
//!
//! # Brief overview
//! Methods-Time Measurement gives every basic human motion a standard time in [`Tmu`]
//! (1 TMU = 0.036 s). This module holds the card values and a typed API over them:
//! - [`Reach`] and [`Move`] (distance in cm, the card's case, for MOVE the effective weight)
//!   read the MTM-1 *inch* card: the distance is converted to inches and rounded up to the
//!   next card row; beyond 30 in the card's per-inch addition applies. The inch card is used
//!   because the metric rows of the available transcriptions are known to be faulty.
//! - [`Grasp`], [`Position`], [`Release`], [`ApplyPressure`], [`Turn`] and [`BodyMotion`]
//!   cover the other MTM-1 elements; [`Element`] is any of them and parses codes such as
//!   `R30B`, `M40C5` or `P1SE`.
//! - [`uas`] looks up MTM-UAS basic values by code and distance class (`AA2`); walking
//!   (`KA`) is a setting, 25 TMU/m by default (another source gives 20).
//!
//! Out-of-range inputs (a distance of 0 or 500 cm, a 30 kg MOVE, a 200 degree TURN) are
//! [`MtmError`]s that name the element, the quantity and the accepted range.
//!
//! ```
//! use cognicell::mtm::{Reach, ReachCase, Move, MoveCase, uas};
//! // 30 cm = 11.8 in, read from the 12 in row: R12B = 12.9 TMU.
//! let reach = Reach::new(30.0, ReachCase::B).tmu().unwrap();
//! assert_eq!(reach.value(), 12.9);
//! assert!((reach.seconds() - 0.4644).abs() < 1e-9);
//! // 5 kg is 11 lb: dynamic factor 1.11, static constant 3.9 TMU on M12C = 15.2 TMU.
//! let mv = Move::new(30.0, MoveCase::C, 5.0).tmu().unwrap();
//! assert!((mv.value() - (15.2 * 1.11 + 3.9)).abs() < 1e-9);
//! assert_eq!(uas::standard_time("AA2").unwrap().value(), 35.0);
//! ```

mod element;
mod elements;
mod error;
mod reach_move;
mod tmu;
pub mod uas;

pub use element::{Element, total};
pub use elements::{ApplyPressure, BodyMotion, Fit, Grasp, Position, Release, Symmetry, Turn};
pub use error::MtmError;
pub use reach_move::{
    CM_PER_INCH, LB_PER_KG, MAX_DISTANCE_CM, MAX_WEIGHT_LB, Move, MoveCase, Reach, ReachCase,
    card_row_inches, effective_weight_kg, weight_allowance,
};
pub use tmu::{SECONDS_PER_TMU, Tmu};
