//! The time measurement unit (TMU) of MTM and its conversion to seconds.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::iter::Sum;
use std::ops::{Add, AddAssign, Mul};

/// Seconds per TMU: 1 TMU = 0.00001 h = 0.0006 min = 0.036 s.
pub const SECONDS_PER_TMU: f64 = 0.036;

/// A standard time in TMU (time measurement units), the unit every MTM card is written in.
///
/// Kept as its own type so that TMU and seconds cannot be mixed up; convert with
/// [`Tmu::seconds`] and [`Tmu::from_seconds`].
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd, Serialize, Deserialize)]
pub struct Tmu(pub f64);

impl Tmu {
    /// Zero time, the neutral element of adding times.
    pub const ZERO: Tmu = Tmu(0.0);

    /// The value in TMU.
    pub fn value(self) -> f64 {
        self.0
    }

    /// The time in seconds (1 TMU = 0.036 s).
    pub fn seconds(self) -> f64 {
        self.0 * SECONDS_PER_TMU
    }

    /// The time in minutes (1 TMU = 0.0006 min).
    pub fn minutes(self) -> f64 {
        self.0 * 0.0006
    }

    /// The TMU value of a time given in seconds.
    pub fn from_seconds(seconds: f64) -> Tmu {
        Tmu(seconds / SECONDS_PER_TMU)
    }
}

impl fmt::Display for Tmu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.1} TMU", self.0)
    }
}

impl Add for Tmu {
    type Output = Tmu;
    fn add(self, rhs: Tmu) -> Tmu {
        Tmu(self.0 + rhs.0)
    }
}

impl AddAssign for Tmu {
    fn add_assign(&mut self, rhs: Tmu) {
        self.0 += rhs.0;
    }
}

impl Mul<f64> for Tmu {
    type Output = Tmu;
    fn mul(self, rhs: f64) -> Tmu {
        Tmu(self.0 * rhs)
    }
}

impl Sum for Tmu {
    fn sum<I: Iterator<Item = Tmu>>(iter: I) -> Tmu {
        iter.fold(Tmu::ZERO, Add::add)
    }
}
