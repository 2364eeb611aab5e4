//! Properties of the cell under rule control on random products: every accepted sequence
//! respects the bottom-neighbour rule, and with the gripper rule the manual steps are
//! exactly the steps where neither horizontal axis was free.

use cognicell::cell::assemble::{AssembleOptions, assemble};
use cognicell::cell::conveyor::Supply;
use cognicell::cell::env::Actor;
use cognicell::cell::levels::Levels;
use cognicell::cell::{Component, ComponentId, Neighbours, Product, gripper_can_place, supported};
use proptest::prelude::*;

/// A product of unit-cube columns on a w x d grid with the given heights (all at least 1, so
/// the product is connected and the adjacency rule can finish it).
fn columns(w: usize, heights: &[u8]) -> Option<Product> {
    let mut cs = Vec::new();
    for (i, &h) in heights.iter().enumerate() {
        for z in 0..h {
            let name = format!("c{}", cs.len() + 1);
            cs.push(Component::unit_cube(
                name,
                (i % w) as i64,
                (i / w) as i64,
                z as i64,
            ));
        }
    }
    if cs.is_empty() {
        return None;
    }
    Product::new("random", cs).ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(48)))]

    #[test]
    fn accepted_sequences_obey_the_cell_rules(
        w in 1usize..5,
        heights in proptest::collection::vec(1u8..4, 1..13),
        gripper in any::<bool>(),
        adjacency in any::<bool>(),
        stochastic in any::<bool>(),
        feed in 1usize..6,
        seed in 0u64..1000,
    ) {
        let Some(product) = columns(w, &heights) else { return Ok(()); };
        let mut levels = vec!["basic".to_string()];
        if adjacency { levels.push("adjacency".into()); }
        if gripper { levels.push("gripper".into()); }
        let mut o = AssembleOptions { levels, seed, ..Default::default() };
        o.cell.feed = feed;
        o.cell.seed = seed;
        o.cell.supply = if stochastic { Supply::Stochastic } else { Supply::Deterministic };
        o.cell.distractors = 2;
        let (r, _) = assemble(&product, &Levels::embedded(), &o).unwrap();
        prop_assert!(r.complete, "{}", r.text());
        prop_assert_eq!(r.refused, 0);
        let n = Neighbours::of(&product);
        let mut placed = vec![false; product.len()];
        for s in &r.steps {
            let id = ComponentId(s.index as u32);
            prop_assert!(!placed[s.index], "placed twice");
            prop_assert!(supported(&n, &placed, id), "{} placed before its bottom neighbours", s.component);
            let robot_can = gripper_can_place(&n, &placed, id);
            if gripper {
                prop_assert_eq!(s.by == Actor::Human, !robot_can, "step {}", s.component);
            } else {
                prop_assert_eq!(s.by, Actor::Robot);
            }
            placed[s.index] = true;
        }
    }
}
