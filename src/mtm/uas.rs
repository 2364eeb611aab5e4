//! MTM-UAS basic values: lookup by code and distance class (`AA2`, `PB1`, `KA`).
//!
//! MTM-UAS aggregates MTM-1 motions into basic operations (get and place, place, handle an
//! aid, operate, motion cycles, body motions, visual control). Most values depend on a
//! distance class: 1 up to 20 cm, 2 above 20 up to 50 cm, 3 above 50 up to 80 cm.
//!
//! Walking (`KA`) is given as 25 TMU per metre by one transcription of the card and as 20 by
//! another; it is therefore a setting ([`UasSettings::walking_tmu_per_m`], default 25).

use super::error::MtmError;
use super::tmu::Tmu;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Walking time per metre used unless a setting says otherwise (TMU/m).
pub const DEFAULT_WALKING_TMU_PER_M: f64 = 25.0;

/// Tunable values of the UAS card where sources disagree.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct UasSettings {
    /// TMU per metre walked (`KA`): 25 by default; 20 on another source.
    pub walking_tmu_per_m: f64,
}

impl Default for UasSettings {
    fn default() -> Self {
        UasSettings {
            walking_tmu_per_m: DEFAULT_WALKING_TMU_PER_M,
        }
    }
}

/// A UAS distance class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum DistanceClass {
    /// Class 1: up to 20 cm.
    One = 1,
    /// Class 2: above 20 cm up to 50 cm.
    Two = 2,
    /// Class 3: above 50 cm up to 80 cm.
    Three = 3,
}

impl DistanceClass {
    /// The class a hand distance in cm falls into.
    pub fn from_cm(distance_cm: f64) -> Result<DistanceClass, MtmError> {
        match distance_cm {
            d if (0.0..=20.0).contains(&d) => Ok(DistanceClass::One),
            d if d > 20.0 && d <= 50.0 => Ok(DistanceClass::Two),
            d if d > 50.0 && d <= 80.0 => Ok(DistanceClass::Three),
            d => Err(MtmError::OutOfRange {
                element: "MTM-UAS",
                quantity: "distance",
                value: d,
                unit: "cm",
                expected: "0 <= distance <= 80 cm".into(),
                hint: "; beyond 80 cm add walking (KA)",
            }),
        }
    }

    fn index(self) -> usize {
        self as usize - 1
    }
}

/// The UAS basic operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum UasCode {
    /// AA: get and place, up to 1 kg, easy, approximate.
    AA,
    /// AB: get and place, up to 1 kg, easy, loose.
    AB,
    /// AC: get and place, up to 1 kg, easy, tight.
    AC,
    /// AD: get and place, up to 1 kg, difficult, approximate.
    AD,
    /// AE: get and place, up to 1 kg, difficult, loose.
    AE,
    /// AF: get and place, up to 1 kg, difficult, tight.
    AF,
    /// AG: get and place, up to 1 kg, handful, approximate.
    AG,
    /// AH: get and place, above 1 up to 8 kg, approximate.
    AH,
    /// AJ: get and place, above 1 up to 8 kg, loose.
    AJ,
    /// AK: get and place, above 1 up to 8 kg, tight.
    AK,
    /// AL: get and place, above 8 up to 22 kg, approximate.
    AL,
    /// AM: get and place, above 8 up to 22 kg, loose.
    AM,
    /// AN: get and place, above 8 up to 22 kg, tight.
    AN,
    /// PA: place, approximate.
    PA,
    /// PB: place, loose.
    PB,
    /// PC: place, tight.
    PC,
    /// HA: handle an aid or tool, approximate.
    HA,
    /// HB: handle an aid or tool, loose.
    HB,
    /// HC: handle an aid or tool, tight.
    HC,
    /// BA: operate, simple.
    BA,
    /// BB: operate, compound.
    BB,
    /// ZA: motion cycle, one motion.
    ZA,
    /// ZB: motion cycle, motion sequence.
    ZB,
    /// ZC: motion cycle, re-grip or tighten and one motion.
    ZC,
    /// ZD: tighten or loosen.
    ZD,
    /// KA: walk, per metre.
    KA,
    /// KB: bend, stoop or kneel, including arising.
    KB,
    /// KC: sit down and stand up.
    KC,
    /// VA: visual control.
    VA,
}

/// How a code's time is given.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Values {
    /// One value per distance class.
    Classes([f64; 3]),
    /// A single value, no distance class.
    Single(f64),
    /// Per metre walked (the setting).
    PerMetre,
}

/// Every code with its description and values (TMU), in card order.
const CODES: [(UasCode, &str, Values); 29] = {
    use UasCode::*;
    use Values::*;
    [
        (
            AA,
            "get and place, up to 1 kg, easy, approximate",
            Classes([20.0, 35.0, 50.0]),
        ),
        (
            AB,
            "get and place, up to 1 kg, easy, loose",
            Classes([30.0, 45.0, 60.0]),
        ),
        (
            AC,
            "get and place, up to 1 kg, easy, tight",
            Classes([40.0, 55.0, 70.0]),
        ),
        (
            AD,
            "get and place, up to 1 kg, difficult, approximate",
            Classes([20.0, 45.0, 60.0]),
        ),
        (
            AE,
            "get and place, up to 1 kg, difficult, loose",
            Classes([30.0, 55.0, 70.0]),
        ),
        (
            AF,
            "get and place, up to 1 kg, difficult, tight",
            Classes([40.0, 65.0, 80.0]),
        ),
        (
            AG,
            "get and place, up to 1 kg, handful, approximate",
            Classes([40.0, 65.0, 80.0]),
        ),
        (
            AH,
            "get and place, above 1 up to 8 kg, approximate",
            Classes([25.0, 45.0, 55.0]),
        ),
        (
            AJ,
            "get and place, above 1 up to 8 kg, loose",
            Classes([40.0, 65.0, 75.0]),
        ),
        (
            AK,
            "get and place, above 1 up to 8 kg, tight",
            Classes([50.0, 75.0, 85.0]),
        ),
        (
            AL,
            "get and place, above 8 up to 22 kg, approximate",
            Classes([80.0, 105.0, 115.0]),
        ),
        (
            AM,
            "get and place, above 8 up to 22 kg, loose",
            Classes([95.0, 120.0, 130.0]),
        ),
        (
            AN,
            "get and place, above 8 up to 22 kg, tight",
            Classes([120.0, 145.0, 160.0]),
        ),
        (PA, "place, approximate", Classes([10.0, 20.0, 25.0])),
        (PB, "place, loose", Classes([20.0, 30.0, 35.0])),
        (PC, "place, tight", Classes([30.0, 40.0, 45.0])),
        (
            HA,
            "handle an aid or tool, approximate",
            Classes([25.0, 45.0, 65.0]),
        ),
        (
            HB,
            "handle an aid or tool, loose",
            Classes([40.0, 60.0, 75.0]),
        ),
        (
            HC,
            "handle an aid or tool, tight",
            Classes([50.0, 70.0, 85.0]),
        ),
        (BA, "operate, simple", Classes([10.0, 25.0, 40.0])),
        (BB, "operate, compound", Classes([30.0, 45.0, 60.0])),
        (ZA, "motion cycle, one motion", Classes([5.0, 15.0, 20.0])),
        (
            ZB,
            "motion cycle, motion sequence",
            Classes([10.0, 30.0, 40.0]),
        ),
        (
            ZC,
            "motion cycle, re-grip or tighten and one motion",
            Classes([30.0, 45.0, 55.0]),
        ),
        (ZD, "tighten or loosen", Single(20.0)),
        (KA, "walk, per metre", PerMetre),
        (KB, "bend, stoop or kneel, including arising", Single(60.0)),
        (KC, "sit down and stand up", Single(110.0)),
        (VA, "visual control", Single(15.0)),
    ]
};

impl UasCode {
    /// Every code, in card order.
    pub fn all() -> impl Iterator<Item = UasCode> {
        CODES.iter().map(|c| c.0)
    }

    fn entry(self) -> &'static (UasCode, &'static str, Values) {
        CODES
            .iter()
            .find(|c| c.0 == self)
            .expect("CODES lists every variant")
    }

    /// What the operation is, in words.
    pub fn description(self) -> &'static str {
        self.entry().1
    }

    /// Whether the time depends on a distance class (1–3).
    pub fn has_distance_class(self) -> bool {
        matches!(self.entry().2, Values::Classes(_))
    }
}

impl fmt::Display for UasCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl FromStr for UasCode {
    type Err = MtmError;
    fn from_str(s: &str) -> Result<UasCode, MtmError> {
        let up = s.trim().to_ascii_uppercase();
        UasCode::all()
            .find(|c| c.to_string() == up)
            .ok_or_else(|| MtmError::UnknownCode {
                system: "MTM-UAS",
                code: s.to_string(),
                reason: "expected one of AA..AN, PA..PC, HA..HC, BA, BB, ZA..ZD, KA, KB, KC, VA"
                    .into(),
            })
    }
}

/// The standard time of a code in a distance class (`None` for codes without classes).
///
/// For `KA` (walking) the result is the time per metre from `settings`.
pub fn lookup(
    code: UasCode,
    class: Option<DistanceClass>,
    settings: &UasSettings,
) -> Result<Tmu, MtmError> {
    let bad = |reason: String| MtmError::UnknownCode {
        system: "MTM-UAS",
        code: match class {
            Some(c) => format!("{code}{}", c as u8),
            None => code.to_string(),
        },
        reason,
    };
    match (code.entry().2, class) {
        (Values::Classes(v), Some(c)) => Ok(Tmu(v[c.index()])),
        (Values::Classes(_), None) => Err(bad(format!(
            "{code} needs a distance class 1, 2 or 3 (e.g. {code}2)"
        ))),
        (Values::Single(v), None) => Ok(Tmu(v)),
        (Values::PerMetre, None) => Ok(Tmu(settings.walking_tmu_per_m)),
        (_, Some(_)) => Err(bad(format!("{code} has no distance class"))),
    }
}

/// The standard time of a code such as `AA2`, `pb1`, `ZD` or `KA` (per metre), with the
/// default settings.
pub fn standard_time(code: &str) -> Result<Tmu, MtmError> {
    standard_time_with(code, &UasSettings::default())
}

/// [`standard_time`] with explicit settings (e.g. 20 TMU per metre walked).
pub fn standard_time_with(code: &str, settings: &UasSettings) -> Result<Tmu, MtmError> {
    let trimmed = code.trim();
    let (letters, digits) = trimmed.split_at(
        trimmed
            .find(|ch: char| ch.is_ascii_digit())
            .unwrap_or(trimmed.len()),
    );
    let op: UasCode = letters.parse().map_err(|_| MtmError::UnknownCode {
        system: "MTM-UAS",
        code: code.to_string(),
        reason: "expected two letters (AA..VA) and an optional distance class 1-3".into(),
    })?;
    let class = match digits {
        "" => None,
        "1" => Some(DistanceClass::One),
        "2" => Some(DistanceClass::Two),
        "3" => Some(DistanceClass::Three),
        other => {
            return Err(MtmError::UnknownCode {
                system: "MTM-UAS",
                code: code.to_string(),
                reason: format!("distance class `{other}` is not 1, 2 or 3"),
            });
        }
    };
    lookup(op, class, settings)
}

/// Walking time for a distance in metres (`KA` times metres).
pub fn walking(metres: f64, settings: &UasSettings) -> Result<Tmu, MtmError> {
    if metres.is_finite() && metres >= 0.0 {
        Ok(Tmu(metres * settings.walking_tmu_per_m))
    } else {
        Err(MtmError::OutOfRange {
            element: "MTM-UAS KA",
            quantity: "distance",
            value: metres,
            unit: "m",
            expected: "a distance >= 0 m".into(),
            hint: "",
        })
    }
}
