//! Errors of MTM lookups: values outside a card's range and unknown codes.

use thiserror::Error;

/// Why an MTM time could not be determined.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MtmError {
    /// A parameter (distance, weight, angle, count) is outside the range the card covers, or
    /// not a finite number.
    #[error("{element}: {quantity} {value} {unit} is out of range (expected {expected}){hint}")]
    OutOfRange {
        /// The motion element, e.g. `REACH`.
        element: &'static str,
        /// The parameter, e.g. `distance`.
        quantity: &'static str,
        /// The value given.
        value: f64,
        /// Its unit, e.g. `cm`.
        unit: &'static str,
        /// The accepted range in words, e.g. `0 < distance <= 200 cm`.
        expected: String,
        /// Extra advice, starting with `; ` when present (e.g. which element to use instead).
        hint: &'static str,
    },
    /// A combination the card has no column for (e.g. hand in motion with REACH case C).
    #[error("{element}: {what}")]
    NoSuchColumn {
        /// The motion element.
        element: &'static str,
        /// What was asked for.
        what: String,
    },
    /// An element code that could not be read (MTM-1 like `R30B`, MTM-UAS like `AA2`).
    #[error("unknown {system} code `{code}`: {reason}")]
    UnknownCode {
        /// `MTM-1` or `MTM-UAS`.
        system: &'static str,
        /// The code as given.
        code: String,
        /// What was expected.
        reason: String,
    },
}
