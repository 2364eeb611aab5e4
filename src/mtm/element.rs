//! One MTM-1 motion element of any kind, and reading element codes such as `R30B` or `P1SE`.
//!
//! Codes use centimetres for distances (`R30B` is a 30 cm REACH, case B) and kilograms for
//! weights (`M40C5` moves 5 kg 40 cm to an exact location); `m` after the case marks the hand
//! in motion (`R20Am`). TURN codes name the weight class (`T90S`, `T45M`, `T180L`).

use super::elements::{ApplyPressure, BodyMotion, Fit, Grasp, Position, Release, Symmetry, Turn};
use super::error::MtmError;
use super::reach_move::{Move, MoveCase, Reach, ReachCase};
use super::tmu::Tmu;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// An MTM-1 motion element with its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Element {
    /// REACH with the empty hand.
    Reach(Reach),
    /// MOVE an object.
    Move(Move),
    /// GRASP an object.
    Grasp(Grasp),
    /// POSITION one object on another.
    Position(Position),
    /// RELEASE an object.
    Release(Release),
    /// APPLY PRESSURE.
    ApplyPressure(ApplyPressure),
    /// TURN the hand.
    Turn(Turn),
    /// A body, leg or foot motion.
    Body(BodyMotion),
}

impl Element {
    /// The standard time of this element.
    pub fn tmu(&self) -> Result<Tmu, MtmError> {
        match self {
            Element::Reach(r) => r.tmu(),
            Element::Move(m) => m.tmu(),
            Element::Grasp(g) => Ok(g.tmu()),
            Element::Position(p) => Ok(p.tmu()),
            Element::Release(r) => Ok(r.tmu()),
            Element::ApplyPressure(a) => Ok(a.tmu()),
            Element::Turn(t) => t.tmu(),
            Element::Body(b) => b.tmu(),
        }
    }
}

/// The sum of the standard times of a motion sequence (e.g. one assembly step REACH →
/// GRASP → MOVE → POSITION → RELEASE); the first element out of range is the error.
pub fn total(elements: &[Element]) -> Result<Tmu, MtmError> {
    elements.iter().map(Element::tmu).sum()
}

fn unknown(code: &str, reason: &str) -> MtmError {
    MtmError::UnknownCode {
        system: "MTM-1",
        code: code.to_string(),
        reason: reason.to_string(),
    }
}

/// Split `30.5Bm7` into the leading number and the rest.
fn leading_number(s: &str) -> Option<(f64, &str)> {
    let end = s
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(s.len());
    let value = s[..end].parse().ok()?;
    Some((value, &s[end..]))
}

fn parse_reach(code: &str, rest: &str) -> Result<Element, MtmError> {
    let usage = "REACH is R<distance cm><case A-E>[m], e.g. R30B or R20Am";
    let (d, tail) = leading_number(rest).ok_or_else(|| unknown(code, usage))?;
    let case = match tail {
        "A" => ReachCase::A,
        "B" => ReachCase::B,
        "C" => ReachCase::C,
        "D" => ReachCase::D,
        "E" => ReachCase::E,
        "AM" => ReachCase::AInMotion,
        "BM" => ReachCase::BInMotion,
        _ => return Err(unknown(code, usage)),
    };
    Ok(Element::Reach(Reach::new(d, case)))
}

fn parse_move(code: &str, rest: &str) -> Result<Element, MtmError> {
    let usage = "MOVE is M<distance cm><case A-C>[m][weight kg], e.g. M40C or M40B5";
    let (d, tail) = leading_number(rest).ok_or_else(|| unknown(code, usage))?;
    let (case, weight) = match tail.split_at(tail.len().min(1)) {
        ("A", w) => (MoveCase::A, w),
        ("B", w) if w.starts_with('M') => (MoveCase::BInMotion, &w[1..]),
        ("B", w) => (MoveCase::B, w),
        ("C", w) => (MoveCase::C, w),
        _ => return Err(unknown(code, usage)),
    };
    let weight_kg = match weight {
        "" => 0.0,
        w => match leading_number(w) {
            Some((kg, "")) => kg,
            _ => return Err(unknown(code, usage)),
        },
    };
    Ok(Element::Move(Move::new(d, case, weight_kg)))
}

fn parse_position(code: &str, rest: &str) -> Result<Element, MtmError> {
    let usage = "POSITION is P<fit 1-3><S|SS|NS>[E|D], e.g. P1SE or P2NSD";
    let mut chars = rest.chars();
    let fit = match chars.next() {
        Some('1') => Fit::Loose,
        Some('2') => Fit::Close,
        Some('3') => Fit::Exact,
        _ => return Err(unknown(code, usage)),
    };
    let tail = chars.as_str();
    let (symmetry, handling) = if let Some(h) = tail.strip_prefix("SS") {
        (Symmetry::SemiSymmetrical, h)
    } else if let Some(h) = tail.strip_prefix("NS") {
        (Symmetry::NonSymmetrical, h)
    } else if let Some(h) = tail.strip_prefix('S') {
        (Symmetry::Symmetrical, h)
    } else {
        return Err(unknown(code, usage));
    };
    let difficult = match handling {
        "" | "E" => false,
        "D" => true,
        _ => return Err(unknown(code, usage)),
    };
    Ok(Element::Position(Position {
        fit,
        symmetry,
        difficult,
    }))
}

fn parse_turn(code: &str, rest: &str) -> Result<Element, MtmError> {
    let usage = "TURN is T<degrees><S|M|L>, e.g. T90S";
    let (degrees, class) = leading_number(rest).ok_or_else(|| unknown(code, usage))?;
    let weight_kg = match class {
        "S" => 1.0,
        "M" => 5.0,
        "L" => 16.0,
        _ => return Err(unknown(code, usage)),
    };
    Ok(Element::Turn(Turn { degrees, weight_kg }))
}

fn parse_fixed(up: &str) -> Option<Element> {
    use BodyMotion::*;
    Some(match up {
        "RL1" => Element::Release(Release::RL1),
        "RL2" => Element::Release(Release::RL2),
        "APA" => Element::ApplyPressure(ApplyPressure::APA),
        "APB" => Element::ApplyPressure(ApplyPressure::APB),
        "FM" => Element::Body(FootMotion),
        "FMP" => Element::Body(FootMotionHeavyPressure),
        "TBC1" => Element::Body(TurnBodyCase1),
        "TBC2" => Element::Body(TurnBodyCase2),
        "SIT" => Element::Body(Sit),
        "STD" => Element::Body(Stand),
        "B" | "S" | "B/S" => Element::Body(BendOrStoop),
        "AB" | "AS" | "AB/AS" => Element::Body(AriseFromBend),
        "KOK" => Element::Body(KneelOneKnee),
        "KBK" => Element::Body(KneelBothKnees),
        "AKOK" => Element::Body(AriseOneKnee),
        "AKBK" => Element::Body(AriseBothKnees),
        g => Element::Grasp(*Grasp::ALL.iter().find(|x| x.code() == g)?),
    })
}

impl FromStr for Element {
    type Err = MtmError;

    /// Read an MTM-1 code (case-insensitive except for the hand-in-motion `m`, which may be
    /// either case): `R30B`, `R20Am`, `M40C`, `M40B5`, `G1A`, `P1SE`, `RL1`, `APA`, `T90S`,
    /// `LM20`, `SS40C1`, `W5P`, `W5PO`, `W10FT`, and the fixed body motions (`FM`, `SIT`, ...).
    fn from_str(code: &str) -> Result<Element, MtmError> {
        let up = code.trim().to_ascii_uppercase();
        // Every code is ASCII; the parsers below split codes by byte position.
        if !up.is_ascii() {
            return Err(unknown(
                code,
                "an MTM-1 code is made of ASCII letters and digits",
            ));
        }
        if let Some(e) = parse_fixed(&up) {
            return Ok(e);
        }
        if let Some(rest) = up.strip_prefix("LM") {
            let (d, tail) = leading_number(rest).ok_or_else(|| unknown(code, "LM<cm>"))?;
            if tail.is_empty() {
                return Ok(Element::Body(BodyMotion::LegMotion { distance_cm: d }));
            }
        }
        if let Some(rest) = up.strip_prefix("SS") {
            let usage = "side step is SS<cm>C1 or SS<cm>C2";
            let (d, tail) = leading_number(rest).ok_or_else(|| unknown(code, usage))?;
            return match tail {
                "C1" => Ok(Element::Body(BodyMotion::SideStepCase1 { distance_cm: d })),
                "C2" => Ok(Element::Body(BodyMotion::SideStepCase2 { distance_cm: d })),
                _ => Err(unknown(code, usage)),
            };
        }
        if let Some(rest) = up.strip_prefix('W') {
            let usage = "walking is W<n>P, W<n>PO (paces) or W<n>FT (feet)";
            let (n, tail) = leading_number(rest).ok_or_else(|| unknown(code, usage))?;
            let paces = || {
                if n.fract() == 0.0 && n <= u32::MAX as f64 {
                    Ok(n as u32)
                } else {
                    Err(unknown(code, "the number of paces must be a whole number"))
                }
            };
            return match tail {
                "P" => Ok(Element::Body(BodyMotion::WalkPaces {
                    paces: paces()?,
                    obstructed: false,
                })),
                "PO" => Ok(Element::Body(BodyMotion::WalkPaces {
                    paces: paces()?,
                    obstructed: true,
                })),
                "FT" => Ok(Element::Body(BodyMotion::WalkFeet { feet: n })),
                _ => Err(unknown(code, usage)),
            };
        }
        match up.split_at(up.len().min(1)) {
            ("R", rest) => parse_reach(code, rest),
            ("M", rest) => parse_move(code, rest),
            ("P", rest) => parse_position(code, rest),
            ("T", rest) => parse_turn(code, rest),
            _ => Err(unknown(
                code,
                "expected an MTM-1 code such as R30B, M40C, G1A, P1SE, RL1, APA, T90S",
            )),
        }
    }
}
