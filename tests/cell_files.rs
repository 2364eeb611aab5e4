//! Product files (TOML, JSON) with their error positions, and the LDraw loader on the shared
//! LEGO models.

use cognicell::cell::file::{FileError, parse_json, parse_toml, to_toml};
use cognicell::cell::ldraw::{self, LdrawError, LdrawOptions, PartTable};
use cognicell::cell::{ModelSpec, Neighbours, ProductError};
use std::path::PathBuf;

const TWO: &str = r#"
name = "two"
unit_mm = 32.0

[[component]]
name = "base"
position = [0, 0, 0]
size = [2, 1, 1]

[[component]]
name = "top"
kind = "brick"
position = [0, 0, 1]
size = [1, 2, 1]
orientation = [0.7071067811865476, 0, 0, 0.7071067811865476]
mass_kg = 0.1
"#;

#[test]
fn toml_product_with_orientation() {
    let p = parse_toml(TWO, "two.toml").unwrap();
    assert_eq!(p.name(), "two");
    assert_eq!(p.unit_mm(), Some(32.0));
    let top = p.component(p.find("top").unwrap());
    // 90 degrees about z turns the 1x2 footprint into 2x1
    assert!((top.size.x - 2.0).abs() < 1e-9 && (top.size.y - 1.0).abs() < 1e-9);
    assert_eq!(top.kind, "brick");
    assert_eq!(top.mass_kg, Some(0.1));
    assert_eq!(p.component(p.find("base").unwrap()).kind, "cube");
    let n = Neighbours::of(&p);
    assert_eq!(n.bottom(p.find("top").unwrap()), &[p.find("base").unwrap()]);
}

#[test]
fn toml_round_trip_of_a_generated_model() {
    let p = "stack-12".parse::<ModelSpec>().unwrap().generate();
    let back = parse_toml(&to_toml(&p), "x.toml").unwrap();
    assert_eq!(back, p);
}

#[test]
fn toml_errors_name_file_line_and_field() {
    let overlap = TWO.replace("position = [0, 0, 1]", "position = [1, 0, 0]");
    match parse_toml(&overlap, "bad.toml").unwrap_err() {
        FileError::Invalid {
            file,
            line,
            field,
            source,
        } => {
            assert_eq!(file, "bad.toml");
            assert_eq!(line, Some(13), "line of the second component's position");
            assert_eq!(field, "component[1].position");
            assert!(matches!(*source, ProductError::Overlap { .. }));
        }
        e => panic!("unexpected {e}"),
    }
    let negative = TWO.replace("size = [2, 1, 1]", "size = [2, -1, 1]");
    let e = parse_toml(&negative, "neg.toml").unwrap_err();
    assert!(
        matches!(&e, FileError::Invalid { line: Some(8), .. }),
        "{e}"
    );
    assert!(
        e.to_string().starts_with("neg.toml:8: component[0].size"),
        "{e}"
    );
    let typo = TWO.replace("mass_kg", "mass");
    match parse_toml(&typo, "typo.toml").unwrap_err() {
        FileError::Syntax { line, message, .. } => {
            assert_eq!(line, 16);
            assert!(message.contains("mass"), "{message}");
        }
        e => panic!("unexpected {e}"),
    }
    let skew = TWO.replace(
        "0.7071067811865476, 0, 0, 0.7071067811865476",
        "0.9238795, 0, 0, 0.3826834",
    );
    let e = parse_toml(&skew, "skew.toml").unwrap_err();
    assert!(
        matches!(&e, FileError::Orientation { line: Some(15), .. }),
        "{e}"
    );
    // finite components whose length overflows are the orientation's fault, not the size's
    for q in ["1e308, 1e308, 0, 0", "0, 0, 0, 0", "nan, 0, 0, 1"] {
        let huge = TWO.replace("0.7071067811865476, 0, 0, 0.7071067811865476", q);
        let e = parse_toml(&huge, "huge.toml").unwrap_err();
        assert!(
            matches!(&e, FileError::Orientation { line: Some(15), field, .. } if field == "component[1].orientation"),
            "[{q}]: {e}"
        );
    }
    let dup = TWO.replace("name = \"top\"", "name = \"base\"");
    let e = parse_toml(&dup, "dup.toml").unwrap_err();
    assert!(e.to_string().contains("component[1].name"), "{e}");
    let empty = parse_toml("name = \"x\"\n", "empty.toml").unwrap_err();
    assert!(matches!(&empty, FileError::Invalid { source, .. } if **source == ProductError::Empty));
}

#[test]
fn json_products_and_errors() {
    let json = r#"{"name": "j", "component": [
        {"name": "a", "position": [0, 0, 0]},
        {"name": "b", "position": [0, 0, 1], "size": [1, 1, 2]}
    ]}"#;
    let p = parse_json(json, "j.json").unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p.component(p.find("b").unwrap()).size.z, 2.0);
    let broken = json.replace("\"position\": [0, 0, 1]", "\"position\": [0, 0]");
    match parse_json(&broken, "b.json").unwrap_err() {
        FileError::Syntax { line, .. } => assert_eq!(line, 3),
        e => panic!("unexpected {e}"),
    }
    let below = json.replace("[0, 0, 1]", "[0, 0, -2]");
    let e = parse_json(&below, "below.json").unwrap_err();
    assert!(e.to_string().contains("component[1].position"), "{e}");
}

fn models_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/models/ldraw"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: {} is absent", dir.display());
        None
    }
}

#[test]
fn ldraw_colored_8x8_is_a_plate_with_two_layers_of_bricks() {
    let Some(dir) = models_dir() else { return };
    let path = dir.join("colored_8x8.ldr");
    let text = std::fs::read_to_string(&path).unwrap();
    let model = ldraw::parse(&text, "colored_8x8.ldr", &PartTable::builtin()).unwrap();
    let p = &model.product;
    assert_eq!(p.len(), 33);
    assert_eq!(p.unit_mm(), Some(0.4));
    let plate = p.find("plate-8x8-1").unwrap();
    let c = p.component(plate);
    assert_eq!((c.size.x, c.size.y, c.size.z), (160.0, 160.0, 8.0));
    assert_eq!(c.min.z, 0.0);
    let n = Neighbours::of(p);
    // the 16 bricks of the first layer stand on the plate, the second layer on them
    assert_eq!(n.top(plate).len(), 16);
    let upper: Vec<_> = p.ids().filter(|&i| p.component(i).min.z > 30.0).collect();
    assert_eq!(upper.len(), 16);
    assert!(upper.iter().all(|&u| n.bottom(u).len() == 1));
    assert_eq!(model.source_lines[0], 4);
}

#[test]
fn ldraw_nested_submodels_expand() {
    let Some(dir) = models_dir() else { return };
    let text = std::fs::read_to_string(dir.join("quad_nested.mpd")).unwrap();
    let p = ldraw::parse(&text, "quad_nested.mpd", &PartTable::builtin())
        .unwrap()
        .product;
    // 1 plate 8x8 + 4 x (plate 4x4 + 4 x (brick 2x2 + 4 bricks 1x1))
    assert_eq!(p.len(), 1 + 4 * (1 + 4 * 5));
    assert_eq!(
        p.components()
            .iter()
            .filter(|c| c.kind == "brick-1x1")
            .count(),
        64
    );
    let n = Neighbours::of(&p);
    for i in p.ids() {
        let c = p.component(i);
        if c.kind == "brick-1x1" {
            assert_eq!(n.bottom(i).len(), 1, "{} stands on its 2x2 brick", c.name);
        }
    }
}

#[test]
fn ldraw_unknown_parts_fail_or_are_skipped() {
    let Some(dir) = models_dir() else { return };
    let text = std::fs::read_to_string(dir.join("tractor.mpd")).unwrap();
    let err = ldraw::parse(&text, "tractor.mpd", &PartTable::builtin()).unwrap_err();
    assert!(matches!(&err, LdrawError::UnknownPart { .. }), "{err}");
    assert!(err.to_string().starts_with("tractor.mpd:"), "{err}");
    let lenient = LdrawOptions { skip_unknown: true };
    let model = ldraw::parse_with(&text, "tractor.mpd", &PartTable::builtin(), lenient).unwrap();
    assert!(!model.skipped.is_empty());
    assert!(
        model
            .product
            .components()
            .iter()
            .any(|c| c.kind == "brick-2x4")
    );
    let tie = std::fs::read_to_string(dir.join("8028-1_-_TIE_Fighter_-_Mini.mpd")).unwrap();
    let e = ldraw::parse(&tie, "tie.mpd", &PartTable::builtin()).unwrap_err();
    assert!(
        matches!(e, LdrawError::UnknownPart { .. } | LdrawError::Empty { .. }),
        "{e}"
    );
}

#[test]
fn ldraw_syntax_and_cycles() {
    let table = PartTable::builtin();
    let bad = "1 4 0 0 x 1 0 0 0 1 0 0 0 1 3001.dat\n";
    let e = ldraw::parse(bad, "bad.ldr", &table).unwrap_err();
    assert!(matches!(e, LdrawError::Syntax { line: 1, .. }), "{e}");
    let cyclic = "0 FILE a.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 b.ldr\n0 NOFILE\n0 FILE b.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 a.ldr\n0 NOFILE\n";
    assert!(matches!(
        ldraw::parse(cyclic, "c.mpd", &table).unwrap_err(),
        LdrawError::Cycle { .. }
    ));
    // A chain of sub-models with no cycle: 32 levels read, 33 are too deep (and said so,
    // not called a cycle).
    let chain = |n: usize| {
        let mut t = String::new();
        for i in 0..n {
            t += &format!(
                "0 FILE s{i}.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 s{}.ldr\n0 NOFILE\n",
                i + 1
            );
        }
        t + &format!("0 FILE s{n}.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 NOFILE\n")
    };
    assert_eq!(
        ldraw::parse(&chain(32), "deep.mpd", &table)
            .unwrap()
            .source_lines
            .len(),
        1
    );
    let e = ldraw::parse(&chain(33), "deep.mpd", &table).unwrap_err();
    assert!(matches!(e, LdrawError::TooDeep { max: 32, .. }), "{e}");
    assert!(e.to_string().contains("nests more than 32 levels"), "{e}");
    // Each sub-model used twice doubles the parts: 2^20 from a 20-line file.
    let mut doubling = String::new();
    for i in 0..20 {
        doubling += &format!(
            "0 FILE d{i}.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 d{j}.ldr\n1 4 0 24 0 1 0 0 0 1 0 0 0 1 d{j}.ldr\n0 NOFILE\n",
            j = i + 1
        );
    }
    doubling += "0 FILE d20.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 NOFILE\n";
    assert!(matches!(
        ldraw::parse(&doubling, "d.mpd", &table).unwrap_err(),
        LdrawError::TooManyParts {
            max: ldraw::MAX_PARTS,
            ..
        }
    ));
    let turned = "1 4 0 0 0 0.7071 0 0.7071 0 1 0 -0.7071 0 0.7071 3001.dat\n";
    assert!(matches!(
        ldraw::parse(turned, "t.ldr", &table).unwrap_err(),
        LdrawError::OffAxis { line: 1, .. }
    ));
    // a 2x4 brick turned by 90 degrees about the vertical axis lies along the product's y
    let quarter = "1 4 0 -24 0 0 0 1 0 1 0 -1 0 0 3001.dat\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n";
    let p = ldraw::parse(quarter, "q.ldr", &table).unwrap().product;
    let (upper, lower) = (
        p.component(p.ids().next().unwrap()),
        p.component(p.ids().nth(1).unwrap()),
    );
    assert_eq!((upper.size.x, upper.size.y), (40.0, 80.0));
    assert_eq!((lower.size.x, lower.size.y), (80.0, 40.0));
    assert_eq!(upper.min.z, 24.0);
    assert!(upper.orientation.is_some());
}
