//! Products, neighbour extraction (against the O(n²) definition), the model generators and
//! the placement predicates.

use cognicell::cell::{
    Component, ComponentId, Direction, ModelSpec, ModelType, Neighbours, Product, ProductError,
    adjacent_to_placed, gripper_can_place, neighbours_brute_force, study_models, supported,
};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use std::collections::BTreeSet;

fn boxed(name: &str, min: [f64; 3], size: [f64; 3]) -> Component {
    Component {
        name: name.into(),
        kind: "box".into(),
        min: Point3::from(min),
        size: Vector3::from(size),
        orientation: None,
        mass_kg: None,
    }
}

fn id(p: &Product, name: &str) -> ComponentId {
    p.find(name).unwrap()
}

#[test]
fn model_names_parse_and_print() {
    for name in ["plane-16", "slab-8", "block-12", "stack-24", "tower-4"] {
        let spec: ModelSpec = name.parse().unwrap();
        assert_eq!(spec.to_string(), name);
        assert_eq!(spec.generate().len(), spec.size);
        assert_eq!(spec.generate().name(), name);
    }
    assert_eq!(
        "type3-8".parse::<ModelSpec>().unwrap().model_type,
        ModelType::Block
    );
    for bad in [
        "plane",
        "plane-0",
        "plane-x",
        "cube-4",
        "plane--3",
        "plane-1000000",
        "",
    ] {
        let e = bad.parse::<ModelSpec>().unwrap_err();
        assert!(e.to_string().contains("model name"), "{bad}: {e}");
    }
}

#[test]
fn layer_sizes_follow_the_spec() {
    assert_eq!(ModelType::Plane.layer_sizes(12), vec![12]);
    assert_eq!(ModelType::Slab.layer_sizes(8), vec![6, 2]);
    assert_eq!(ModelType::Slab.layer_sizes(24), vec![18, 6]);
    assert_eq!(ModelType::Slab.layer_sizes(4), vec![3, 1]);
    assert_eq!(ModelType::Block.layer_sizes(12), vec![6, 6]);
    assert_eq!(ModelType::Block.layer_sizes(5), vec![3, 2]);
    assert_eq!(ModelType::Stack.layer_sizes(4), vec![2, 1, 1]);
    assert_eq!(ModelType::Stack.layer_sizes(8), vec![3, 3, 2]);
    assert_eq!(ModelType::Stack.layer_sizes(24), vec![8, 8, 8]);
    assert_eq!(ModelType::Tower.layer_sizes(3), vec![1, 1, 1]);
    assert_eq!(ModelSpec::new(ModelType::Plane, 24).row_width(), 5);
    assert_eq!(ModelSpec::new(ModelType::Plane, 16).row_width(), 4);
    assert_eq!(ModelSpec::new(ModelType::Slab, 24).row_width(), 5); // bottom 18
    assert_eq!(ModelSpec::new(ModelType::Tower, 24).row_width(), 1);
    assert_eq!(study_models().len(), 30);
}

#[test]
fn generated_layers_sit_on_the_first_cells_below() {
    let p = "slab-8".parse::<ModelSpec>().unwrap().generate(); // 6 + 2, w = 3
    let pos: Vec<[f64; 3]> = p
        .components()
        .iter()
        .map(|c| [c.min.x, c.min.y, c.min.z])
        .collect();
    assert_eq!(pos[0], [0.0, 0.0, 0.0]);
    assert_eq!(pos[2], [2.0, 0.0, 0.0]);
    assert_eq!(pos[3], [0.0, 1.0, 0.0]);
    assert_eq!(pos[6], [0.0, 0.0, 1.0]);
    assert_eq!(pos[7], [1.0, 0.0, 1.0]);
    let n = Neighbours::of(&p);
    for c in p.ids() {
        let comp = p.component(c);
        if comp.min.z > 0.0 {
            assert_eq!(
                n.bottom(c).len(),
                1,
                "{} is supported by one cube",
                comp.name
            );
        } else {
            assert!(
                n.bottom(c).is_empty(),
                "ground cubes have no bottom neighbours"
            );
        }
    }
}

#[test]
fn plane_neighbours_in_a_grid() {
    let p = "plane-9".parse::<ModelSpec>().unwrap().generate(); // 3x3
    let n = Neighbours::of(&p);
    let centre = id(&p, "c5");
    assert_eq!(n.get(centre, Direction::PosX), &[id(&p, "c6")]);
    assert_eq!(n.get(centre, Direction::NegX), &[id(&p, "c4")]);
    assert_eq!(n.get(centre, Direction::PosY), &[id(&p, "c8")]);
    assert_eq!(n.get(centre, Direction::NegY), &[id(&p, "c2")]);
    assert!(n.get(centre, Direction::PosZ).is_empty());
    assert_eq!(n.all(centre).len(), 4);
    assert_eq!(n.pair_count(), 12);
    assert_eq!(n, neighbours_brute_force(&p));
}

#[test]
fn touching_needs_positive_area_and_tolerance() {
    let p = Product::new(
        "edge-cases",
        vec![
            boxed("a", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            boxed("edge", [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]), // shares only an edge with a
            boxed("gap", [0.0, 0.0, 1.0 + 5e-7], [1.0, 1.0, 1.0]), // within tolerance above a
            boxed("far", [3.0, 0.0, 0.0], [1.0, 1.0, 1.0]),  // 2 units away
            boxed("wide", [3.0, 0.0, 1.0], [2.0, 2.0, 0.5]), // on far, overhanging
        ],
    )
    .unwrap();
    let n = Neighbours::of(&p);
    let (a, edge, gap, far, wide) = (
        id(&p, "a"),
        id(&p, "edge"),
        id(&p, "gap"),
        id(&p, "far"),
        id(&p, "wide"),
    );
    assert!(n.all(a).iter().all(|&m| m != edge));
    assert_eq!(n.top(a), &[gap]);
    assert_eq!(n.bottom(gap), &[a]);
    assert_eq!(n.bottom(wide), &[far]);
    assert_eq!(n.top(far), &[wide]);
    assert!(n.all(far).iter().all(|&m| m != a));
    assert_eq!(n, neighbours_brute_force(&p));
}

#[test]
fn invalid_products_are_rejected() {
    let cube = |name: &str, x| Component::unit_cube(name, x, 0, 0);
    assert_eq!(Product::new("e", vec![]).unwrap_err(), ProductError::Empty);
    let dup = Product::new("d", vec![cube("a", 0), cube("a", 1)]).unwrap_err();
    assert!(matches!(
        dup,
        ProductError::DuplicateName {
            first: 0,
            second: 1,
            ..
        }
    ));
    let overlap = Product::new(
        "o",
        vec![cube("a", 0), boxed("b", [0.5, 0.0, 0.0], [1.0, 1.0, 1.0])],
    )
    .unwrap_err();
    assert!(
        matches!(
            overlap,
            ProductError::Overlap {
                first: 0,
                second: 1,
                ..
            }
        ),
        "{overlap}"
    );
    let below = Product::new("b", vec![boxed("a", [0.0, 0.0, -1.0], [1.0, 1.0, 1.0])]).unwrap_err();
    assert!(matches!(below, ProductError::BelowGround { .. }));
    let flat = Product::new("f", vec![boxed("a", [0.0, 0.0, 0.0], [1.0, 0.0, 1.0])]).unwrap_err();
    assert_eq!(flat.field(), Some("size"));
    let nan =
        Product::new("n", vec![boxed("a", [f64::NAN, 0.0, 0.0], [1.0, 1.0, 1.0])]).unwrap_err();
    assert_eq!(nan.field(), Some("position"));
    let spaced = Product::new("s", vec![cube("a b", 0)]).unwrap_err();
    assert!(matches!(
        spaced,
        ProductError::BadName { field: "name", .. }
    ));
}

#[test]
fn placement_predicates() {
    let p = "plane-9".parse::<ModelSpec>().unwrap().generate(); // 3x3, c5 in the centre
    let n = Neighbours::of(&p);
    let c = |name: &str| id(&p, name);
    let mut placed: BTreeSet<ComponentId> = BTreeSet::new();
    assert!(
        adjacent_to_placed(&n, &placed, c("c9")),
        "the first step is free"
    );
    placed.insert(c("c4"));
    assert!(adjacent_to_placed(&n, &placed, c("c5")));
    assert!(!adjacent_to_placed(&n, &placed, c("c9")));
    // c5 with c4 placed (-x): the y axis is free
    assert!(gripper_can_place(&n, &placed, c("c5")));
    placed.insert(c("c2")); // -y of c5 placed as well: both axes blocked on one side
    assert!(!gripper_can_place(&n, &placed, c("c5")));
    placed.remove(&c("c2"));
    placed.insert(c("c6")); // both x sides placed, y free
    assert!(gripper_can_place(&n, &placed, c("c5")));
    // towers: the cube above needs the one below
    let t = "tower-3".parse::<ModelSpec>().unwrap().generate();
    let tn = Neighbours::of(&t);
    let mut tp = vec![false; 3];
    assert!(supported(&tn, &tp, ComponentId(0)));
    assert!(!supported(&tn, &tp, ComponentId(1)));
    tp[0] = true;
    assert!(supported(&tn, &tp, ComponentId(1)));
    assert!(
        gripper_can_place(&tn, &tp, ComponentId(1)),
        "vertical neighbours never block the gripper"
    );
}

/// Random boxes on a coarse grid with random sizes, made non-overlapping by dropping
/// any box that intersects an earlier one.
fn random_product() -> impl Strategy<Value = Product> {
    prop::collection::vec(
        (
            (0u8..6, 0u8..6, 0u8..4),
            (1u8..4, 1u8..4, 1u8..3),
            prop::bool::ANY,
        ),
        1..40,
    )
    .prop_map(|raw| {
        let mut comps: Vec<Component> = Vec::new();
        for (i, ((x, y, z), (sx, sy, sz), half)) in raw.into_iter().enumerate() {
            let s = if half { 0.5 } else { 1.0 };
            let c = boxed(
                &format!("b{i}"),
                [f64::from(x) * s, f64::from(y) * s, f64::from(z) * s],
                [f64::from(sx) * s, f64::from(sy) * s, f64::from(sz) * s],
            );
            if !comps.iter().any(|o| o.intersects(&c)) {
                comps.push(c);
            }
        }
        Product::new("random", comps).unwrap()
    })
}

proptest! {
    #[test]
    fn neighbours_match_the_definition(p in random_product()) {
        prop_assert_eq!(Neighbours::of(&p), neighbours_brute_force(&p));
    }

    #[test]
    fn neighbour_relation_is_symmetric(p in random_product()) {
        let n = Neighbours::of(&p);
        let opposite = [(Direction::PosX, Direction::NegX), (Direction::PosY, Direction::NegY), (Direction::PosZ, Direction::NegZ)];
        for a in p.ids() {
            for (d, o) in opposite {
                for &b in n.get(a, d) {
                    prop_assert!(n.get(b, o).contains(&a));
                }
            }
            if p.component(a).min.z.abs() < 1e-9 {
                prop_assert!(n.bottom(a).is_empty());
            }
        }
    }

    #[test]
    fn gripper_rule_is_monotone(p in random_product(), mask in prop::collection::vec(prop::bool::ANY, 40), extra in 0usize..40) {
        // placing more components can only take the gripper's freedom away
        let n = Neighbours::of(&p);
        let mut placed: Vec<bool> = (0..p.len()).map(|i| mask[i]).collect();
        let before: Vec<bool> = p.ids().map(|c| gripper_can_place(&n, &placed, c)).collect();
        placed[extra % p.len()] = true;
        for c in p.ids() {
            prop_assert!(before[c.index()] || !gripper_can_place(&n, &placed, c));
        }
    }
}
