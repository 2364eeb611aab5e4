//! The MTM-UAS standard times that work descriptions refer to, kept as a small table behind
//! one lookup function ([`standard_time_s`]) so that the crate's general `mtm` module can
//! replace it later without touching the rest of `hrta`.
//!
//! Values in TMU (1 TMU = 0.036 s) from the MTM-UAS basic-value card (metric), distance
//! classes 1 = up to 20 cm, 2 = over 20 up to 50 cm, 3 = over 50 up to 80 cm. Walking (KA) is
//! deliberately absent: the simulation walks the agents, so a walking time in the work
//! description would be counted twice.

/// Seconds per time measurement unit.
pub const TMU_S: f64 = 0.036;

/// Why an MTM-UAS code was not accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MtmCodeError {
    /// The two-letter code is not in the table.
    #[error("unknown MTM-UAS code `{0}` (known: {known})", known = known_codes())]
    Unknown(String),
    /// A code that depends on the distance was given without class 1, 2 or 3.
    #[error("MTM-UAS code `{0}` needs a distance class 1, 2 or 3, e.g. `{0}2`")]
    MissingClass(String),
    /// A distance class on a code that has none, or a class other than 1..3.
    #[error("MTM-UAS code `{code}` takes no distance class `{class}`")]
    BadClass {
        /// The two-letter code.
        code: String,
        /// The class text that followed it.
        class: String,
    },
    /// Walking per metre: the simulation walks, so it must not be in the description too.
    #[error(
        "`KA` is walking per metre; the simulation walks the agents, so use category = \"walk\" without a code"
    )]
    Walking,
}

/// One row of the table: code, TMU for classes 1..3 (all three equal for codes without a
/// distance class) and whether the code takes a class.
struct Row(&'static str, [u32; 3], bool);

const TABLE: &[Row] = &[
    Row("AA", [20, 35, 50], true),
    Row("AB", [30, 45, 60], true),
    Row("AC", [40, 55, 70], true),
    Row("AD", [20, 45, 60], true),
    Row("AE", [30, 55, 70], true),
    Row("AF", [40, 65, 80], true),
    Row("AG", [40, 65, 80], true),
    Row("AH", [25, 45, 55], true),
    Row("AJ", [40, 65, 75], true),
    Row("AK", [50, 75, 85], true),
    Row("AL", [80, 105, 115], true),
    Row("AM", [95, 120, 130], true),
    Row("AN", [120, 145, 160], true),
    Row("PA", [10, 20, 25], true),
    Row("PB", [20, 30, 35], true),
    Row("PC", [30, 40, 45], true),
    Row("HA", [25, 45, 65], true),
    Row("HB", [40, 60, 75], true),
    Row("HC", [50, 70, 85], true),
    Row("BA", [10, 25, 40], true),
    Row("BB", [30, 45, 60], true),
    Row("ZA", [5, 15, 20], true),
    Row("ZB", [10, 30, 40], true),
    Row("ZC", [30, 45, 55], true),
    Row("ZD", [20, 20, 20], false),
    Row("KB", [60, 60, 60], false),
    Row("KC", [110, 110, 110], false),
    Row("VA", [15, 15, 15], false),
];

fn known_codes() -> String {
    TABLE.iter().map(|r| r.0).collect::<Vec<_>>().join(" ")
}

/// The standard time in seconds of an MTM-UAS code such as `AA2`, `HB1`, `KB` or `VA`
/// (case-insensitive). The one place where `hrta` reads MTM values.
pub fn standard_time_s(code: &str) -> Result<f64, MtmCodeError> {
    Ok(standard_time_tmu(code)? as f64 * TMU_S)
}

/// The standard time in TMU of an MTM-UAS code (see [`standard_time_s`]).
pub fn standard_time_tmu(code: &str) -> Result<u32, MtmCodeError> {
    let code = code.trim().to_ascii_uppercase();
    // Every code is ASCII; a code with other characters is unknown (and must not be
    // split inside a character).
    if !code.is_ascii() {
        return Err(MtmCodeError::Unknown(code));
    }
    let (head, class) = code.split_at(code.len().min(2));
    if head == "KA" {
        return Err(MtmCodeError::Walking);
    }
    let row = TABLE
        .iter()
        .find(|r| r.0 == head)
        .ok_or_else(|| MtmCodeError::Unknown(code.clone()))?;
    if !row.2 {
        return if class.is_empty() {
            Ok(row.1[0])
        } else {
            Err(MtmCodeError::BadClass {
                code: head.to_string(),
                class: class.to_string(),
            })
        };
    }
    match class {
        "" => Err(MtmCodeError::MissingClass(head.to_string())),
        "1" => Ok(row.1[0]),
        "2" => Ok(row.1[1]),
        "3" => Ok(row.1[2]),
        other => Err(MtmCodeError::BadClass {
            code: head.to_string(),
            class: other.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchor_values_of_the_data_card() {
        // The anchors the reference's transcriber checked against the manual's examples.
        assert_eq!(standard_time_tmu("AD1"), Ok(20));
        assert_eq!(standard_time_tmu("PC2"), Ok(40));
        assert_eq!(standard_time_tmu("HC3"), Ok(85));
        assert_eq!(standard_time_tmu("BA2"), Ok(25));
        assert_eq!(standard_time_tmu("zc1"), Ok(30));
        assert_eq!(standard_time_tmu("VA"), Ok(15));
        assert!((standard_time_s("KB").unwrap() - 2.16).abs() < 1e-12);
    }

    #[test]
    fn malformed_codes_are_explained() {
        assert_eq!(
            standard_time_tmu("AA"),
            Err(MtmCodeError::MissingClass("AA".into()))
        );
        assert!(matches!(
            standard_time_tmu("AA4"),
            Err(MtmCodeError::BadClass { .. })
        ));
        assert!(matches!(
            standard_time_tmu("VA2"),
            Err(MtmCodeError::BadClass { .. })
        ));
        assert!(matches!(
            standard_time_tmu("QQ1"),
            Err(MtmCodeError::Unknown(_))
        ));
        assert_eq!(standard_time_tmu("KA"), Err(MtmCodeError::Walking));
    }
}
