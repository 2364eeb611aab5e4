//! MTM-1 and MTM-UAS lookups against the card values, conversions and range errors, plus
//! property tests (monotone in distance, weight and angle; codes agree with the typed API).

use cognicell::mtm::{
    self, ApplyPressure, BodyMotion, Element, Fit, Grasp, Move, MoveCase, MtmError, Position,
    Reach, ReachCase, Release, Symmetry, Tmu, Turn, uas,
};
use proptest::prelude::*;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn reach(cm: f64, case: ReachCase) -> f64 {
    Reach::new(cm, case).tmu().unwrap().value()
}

fn mv(cm: f64, case: MoveCase, kg: f64) -> f64 {
    Move::new(cm, case, kg).tmu().unwrap().value()
}

#[test]
fn reach_rows_from_the_inch_card() {
    // (cm, case, expected TMU, card row in inches)
    let cases = [
        (1.0, ReachCase::A, 2.0, 0.75),           // 0.39 in
        (2.54, ReachCase::B, 2.5, 1.0),           // exactly 1 in
        (5.0, ReachCase::C, 5.9, 2.0),            // 1.97 in
        (10.0, ReachCase::D, 8.4, 4.0),           // 3.94 in; D reads the C/D column
        (25.4, ReachCase::E, 10.5, 10.0),         // exactly 10 in
        (26.0, ReachCase::A, 9.6, 12.0),          // 10.24 in
        (30.0, ReachCase::B, 12.9, 12.0),         // 11.81 in
        (40.0, ReachCase::C, 17.0, 16.0),         // 15.75 in
        (50.0, ReachCase::AInMotion, 11.3, 20.0), // 19.69 in
        (60.0, ReachCase::BInMotion, 18.8, 24.0), // 23.62 in
        (76.2, ReachCase::B, 25.8, 30.0),         // exactly 30 in
    ];
    for (cm, case, tmu, row) in cases {
        assert!(
            close(reach(cm, case), tmu),
            "R{cm}{case:?}: {}",
            reach(cm, case)
        );
        assert_eq!(mtm::card_row_inches(cm).unwrap(), row, "{cm} cm");
    }
}

#[test]
fn reach_beyond_30_inches_adds_per_started_inch() {
    // 80 cm = 31.5 in: two started inches over 30.
    assert!(close(reach(80.0, ReachCase::A), 17.5 + 2.0 * 0.4));
    assert!(close(reach(80.0, ReachCase::B), 25.8 + 2.0 * 0.7));
    assert!(close(reach(80.0, ReachCase::C), 26.7 + 2.0 * 0.7));
    assert!(close(reach(80.0, ReachCase::E), 22.9 + 2.0 * 0.6));
    assert_eq!(mtm::card_row_inches(80.0).unwrap(), 32.0);
}

#[test]
fn move_rows_and_weight_allowance() {
    assert!(close(mv(20.0, MoveCase::B, 0.5), 10.6)); // 7.87 in -> 8 in; 1.1 lb: no allowance
    assert!(close(mv(30.0, MoveCase::C, 0.0), 15.2)); // 12 in row
    assert!(close(mv(45.0, MoveCase::A, 1.0), 17.6)); // 17.72 in -> 18 in; 2.2 lb
    assert!(close(mv(60.0, MoveCase::BInMotion, 0.0), 18.4)); // 24 in row
    // 5 kg = 11.0 lb: factor 1.11, constant 3.9
    assert!(close(mv(30.0, MoveCase::C, 5.0), 15.2 * 1.11 + 3.9));
    // 10 kg = 22.0 lb: factor 1.22, constant 7.4; 10 cm -> 4 in row, B = 6.9
    assert!(close(mv(10.0, MoveCase::B, 10.0), 6.9 * 1.22 + 7.4));
    // 100 cm = 39.37 in: ten started inches over 30
    assert!(close(mv(100.0, MoveCase::A, 0.0), 27.1 + 10.0 * 0.8));
    assert!(close(mv(100.0, MoveCase::C, 0.0), 30.7 + 10.0 * 0.85));
    // 15 kg carried with both hands: 7.5 kg per hand = 16.5 lb -> factor 1.17, constant 5.6
    let per_hand = mtm::effective_weight_kg(15.0, true);
    assert!(close(mv(30.0, MoveCase::B, per_hand), 13.4 * 1.17 + 5.6));
}

#[test]
fn move_row_below_one_inch() {
    // 2 cm = 0.79 in is above the 0.75 in row, so the 1 in row applies.
    assert!(close(mv(2.0, MoveCase::A, 0.0), 2.5));
    assert!(close(mv(1.9, MoveCase::A, 0.0), 2.0)); // 0.748 in
}

#[test]
fn grasp_position_release_pressure() {
    assert_eq!(Grasp::G1A.tmu(), Tmu(2.0));
    assert_eq!(Grasp::G1C2.tmu(), Tmu(8.7));
    assert_eq!(Grasp::G4B.tmu(), Tmu(9.1));
    assert_eq!(Grasp::G5.tmu(), Tmu(0.0));
    let p = |fit, symmetry, difficult| {
        Position {
            fit,
            symmetry,
            difficult,
        }
        .tmu()
        .value()
    };
    assert_eq!(p(Fit::Loose, Symmetry::Symmetrical, false), 5.6);
    assert_eq!(p(Fit::Close, Symmetry::SemiSymmetrical, true), 25.3);
    assert_eq!(p(Fit::Exact, Symmetry::NonSymmetrical, true), 53.4);
    assert_eq!(p(Fit::Exact, Symmetry::Symmetrical, false), 43.0);
    assert_eq!(Release::RL1.tmu(), Tmu(2.0));
    assert_eq!(Release::RL2.tmu(), Tmu(0.0));
    assert_eq!(ApplyPressure::APA.tmu(), Tmu(10.6));
    assert_eq!(ApplyPressure::APB.tmu(), Tmu(16.2));
}

#[test]
fn turn_and_body_motions() {
    let t = |degrees, weight_kg| Turn { degrees, weight_kg }.tmu().unwrap().value();
    assert_eq!(t(90.0, 3.0), 8.5); // medium
    assert_eq!(t(100.0, 0.5), 6.1); // 105 degree column, small
    assert_eq!(t(10.0, 10.0), 8.4); // at least the 30 degree column, large
    assert_eq!(t(180.0, 16.0), 28.2);
    let b = |m: BodyMotion| m.tmu().unwrap().value();
    assert!(close(
        b(BodyMotion::LegMotion { distance_cm: 20.0 }),
        7.1 + 5.0 * 0.5
    ));
    assert!(close(b(BodyMotion::LegMotion { distance_cm: 10.0 }), 7.1));
    assert!(close(
        b(BodyMotion::SideStepCase1 { distance_cm: 40.0 }),
        19.0
    ));
    assert!(close(
        b(BodyMotion::SideStepCase2 { distance_cm: 30.0 }),
        34.1
    ));
    assert_eq!(
        b(BodyMotion::WalkPaces {
            paces: 4,
            obstructed: false
        }),
        60.0
    );
    assert!(close(b(BodyMotion::WalkFeet { feet: 10.0 }), 53.0));
    assert_eq!(b(BodyMotion::Sit), 34.7);
    assert_eq!(b(BodyMotion::AriseBothKnees), 76.7);
}

#[test]
fn uas_lookups() {
    for (code, tmu) in [
        ("AA2", 35.0),
        ("AD1", 20.0),
        ("AK3", 85.0),
        ("AN1", 120.0),
        ("PC2", 40.0),
        ("pb3", 35.0),
        ("HC3", 85.0),
        ("BA2", 25.0),
        ("ZC1", 30.0),
        ("ZD", 20.0),
        ("KB", 60.0),
        ("KC", 110.0),
        ("VA", 15.0),
        ("KA", 25.0),
    ] {
        assert_eq!(uas::standard_time(code).unwrap(), Tmu(tmu), "{code}");
    }
    let twenty = uas::UasSettings {
        walking_tmu_per_m: 20.0,
    };
    assert_eq!(uas::standard_time_with("KA", &twenty).unwrap(), Tmu(20.0));
    assert_eq!(
        uas::walking(3.0, &uas::UasSettings::default()).unwrap(),
        Tmu(75.0)
    );
    assert_eq!(
        uas::DistanceClass::from_cm(20.0).unwrap(),
        uas::DistanceClass::One
    );
    assert_eq!(
        uas::DistanceClass::from_cm(20.5).unwrap(),
        uas::DistanceClass::Two
    );
    assert_eq!(
        uas::DistanceClass::from_cm(80.0).unwrap(),
        uas::DistanceClass::Three
    );
}

#[test]
fn tmu_conversions() {
    assert!(close(Tmu(1.0).seconds(), 0.036));
    assert!(close(Tmu(100_000.0).seconds(), 3600.0));
    assert!(close(Tmu(1666.7).minutes(), 1.00002));
    assert!(close(Tmu::from_seconds(3.6).value(), 100.0));
    assert!(close(Tmu(12.9).seconds(), 0.4644));
    let step: Tmu = [Tmu(12.9), Tmu(2.0), Tmu(15.2), Tmu(5.6), Tmu(2.0)]
        .into_iter()
        .sum();
    assert!(close(step.value(), 37.7));
}

#[test]
fn codes_read_like_the_card() {
    let t = |code: &str| code.parse::<Element>().unwrap().tmu().unwrap().value();
    assert_eq!(t("R30B"), 12.9);
    assert_eq!(t("r60bm"), 18.8);
    assert!(close(t("M30C5"), 15.2 * 1.11 + 3.9));
    assert_eq!(t("M60Bm"), 18.4);
    assert_eq!(t("G1A"), 2.0);
    assert_eq!(t("P2SSD"), 25.3);
    assert_eq!(t("P1S"), 5.6);
    assert_eq!(t("RL1"), 2.0);
    assert_eq!(t("APB"), 16.2);
    assert_eq!(t("T90M"), 8.5);
    assert_eq!(t("W4P"), 60.0);
    assert_eq!(t("SS40C1"), 19.0);
    assert_eq!(t("TBC2"), 37.2);
    // One assembly step: REACH, GRASP, MOVE, POSITION, RELEASE.
    let step: Vec<Element> = ["R30B", "G1A", "M30C", "P1SE", "RL1"]
        .iter()
        .map(|c| c.parse().unwrap())
        .collect();
    assert!(close(
        mtm::total(&step).unwrap().value(),
        12.9 + 2.0 + 15.2 + 5.6 + 2.0
    ));
}

#[test]
fn out_of_range_inputs_are_typed_errors() {
    for cm in [0.0, -3.0, f64::NAN, 250.0] {
        let e = Reach::new(cm, ReachCase::A).tmu().unwrap_err();
        assert!(matches!(
            e,
            MtmError::OutOfRange {
                element: "REACH",
                quantity: "distance",
                ..
            }
        ));
    }
    let heavy = Move::new(30.0, MoveCase::B, 22.0).tmu().unwrap_err();
    assert!(
        matches!(
            heavy,
            MtmError::OutOfRange {
                quantity: "weight",
                ..
            }
        ),
        "{heavy}"
    );
    assert!(heavy.to_string().contains("both hands"), "{heavy}");
    assert!(Move::new(30.0, MoveCase::B, -1.0).tmu().is_err());
    assert!(
        Turn {
            degrees: 200.0,
            weight_kg: 1.0
        }
        .tmu()
        .is_err()
    );
    assert!(
        Turn {
            degrees: 90.0,
            weight_kg: 20.0
        }
        .tmu()
        .is_err()
    );
    assert!(
        BodyMotion::SideStepCase1 { distance_cm: 20.0 }
            .tmu()
            .is_err()
    );
    let msg = uas::standard_time("AA").unwrap_err().to_string();
    assert!(msg.contains("distance class"), "{msg}");
    assert!(uas::standard_time("AA4").is_err());
    assert!(uas::standard_time("KB2").is_err());
    assert!(uas::standard_time("XY1").is_err());
    assert!(uas::DistanceClass::from_cm(81.0).is_err());
    assert!(uas::walking(-1.0, &uas::UasSettings::default()).is_err());
    for bad in ["Q12", "R30", "R30F", "M30D", "P4S", "T90X", "W2.5P", ""] {
        assert!(bad.parse::<Element>().is_err(), "{bad}");
    }
}

fn reach_case() -> impl Strategy<Value = ReachCase> {
    prop::sample::select(vec![
        ReachCase::A,
        ReachCase::B,
        ReachCase::C,
        ReachCase::D,
        ReachCase::E,
        ReachCase::AInMotion,
        ReachCase::BInMotion,
    ])
}

fn move_case() -> impl Strategy<Value = MoveCase> {
    prop::sample::select(vec![
        MoveCase::A,
        MoveCase::B,
        MoveCase::C,
        MoveCase::BInMotion,
    ])
}

proptest! {
    #[test]
    fn reach_is_monotone_in_distance(a in 0.01f64..200.0, b in 0.01f64..200.0, case in reach_case()) {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let (tl, th) = (reach(lo, case), reach(hi, case));
        prop_assert!(tl <= th, "{lo} cm: {tl}, {hi} cm: {th}");
        prop_assert!(tl >= 1.6);
    }

    #[test]
    fn move_is_monotone_in_distance_and_weight(
        a in 0.01f64..200.0, b in 0.01f64..200.0,
        wa in 0.0f64..21.5, wb in 0.0f64..21.5, case in move_case(),
    ) {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let (wl, wh) = if wa <= wb { (wa, wb) } else { (wb, wa) };
        prop_assert!(mv(lo, case, wl) <= mv(hi, case, wl));
        prop_assert!(mv(lo, case, wl) <= mv(lo, case, wh));
        prop_assert!(mv(lo, case, 0.0) <= mv(lo, case, wl));
    }

    #[test]
    fn move_case_c_is_never_faster(d in 0.01f64..200.0) {
        let c = mv(d, MoveCase::C, 0.0);
        prop_assert!(c >= mv(d, MoveCase::A, 0.0) && c >= mv(d, MoveCase::B, 0.0));
    }

    #[test]
    fn turn_is_monotone(d1 in 0.1f64..180.0, d2 in 0.1f64..180.0, w1 in 0.0f64..16.0, w2 in 0.0f64..16.0) {
        let t = |degrees, weight_kg| Turn { degrees, weight_kg }.tmu().unwrap().value();
        let (dl, dh) = if d1 <= d2 { (d1, d2) } else { (d2, d1) };
        let (wl, wh) = if w1 <= w2 { (w1, w2) } else { (w2, w1) };
        prop_assert!(t(dl, wl) <= t(dh, wl));
        prop_assert!(t(dl, wl) <= t(dl, wh));
    }

    #[test]
    fn seconds_are_tmu_times_0_036(v in 0.0f64..1e6) {
        prop_assert!((Tmu(v).seconds() - v * 0.036).abs() < 1e-9 * (1.0 + v));
        prop_assert!((Tmu::from_seconds(Tmu(v).seconds()).value() - v).abs() < 1e-6 * (1.0 + v));
    }

    #[test]
    fn reach_codes_agree_with_the_typed_api(cm in 1u32..200, case in reach_case()) {
        let suffix = match case {
            ReachCase::A => "A", ReachCase::B => "B", ReachCase::C => "C", ReachCase::D => "D",
            ReachCase::E => "E", ReachCase::AInMotion => "Am", ReachCase::BInMotion => "Bm",
        };
        let parsed: Element = format!("R{cm}{suffix}").parse().unwrap();
        prop_assert_eq!(parsed.tmu().unwrap().value(), reach(f64::from(cm), case));
    }

    #[test]
    fn uas_classes_grow_with_distance(d1 in 0.0f64..80.0, d2 in 0.0f64..80.0) {
        let (lo, hi) = if d1 <= d2 { (d1, d2) } else { (d2, d1) };
        let settings = uas::UasSettings::default();
        let (cl, ch) = (uas::DistanceClass::from_cm(lo).unwrap(), uas::DistanceClass::from_cm(hi).unwrap());
        prop_assert!(cl <= ch);
        for code in uas::UasCode::all().filter(|c| c.has_distance_class()) {
            let tl = uas::lookup(code, Some(cl), &settings).unwrap();
            let th = uas::lookup(code, Some(ch), &settings).unwrap();
            prop_assert!(tl <= th, "{code}");
        }
    }

    /// Any text given as a code, ASCII or not (a workplace file's `mtm = "Aé"`), is read
    /// or refused with an error: never a panic from splitting inside a character.
    #[test]
    fn any_code_text_is_read_or_refused(code in "[A-Za-z0-9é€ß ._-]{0,6}") {
        let mtm1 = code.parse::<Element>();
        let uas = uas::standard_time(&code);
        let hrta = cognicell::hrta::mtm_uas::standard_time_s(&code);
        if !code.is_ascii() {
            prop_assert!(mtm1.is_err() && uas.is_err() && hrta.is_err(), "{code}");
        }
    }
}
