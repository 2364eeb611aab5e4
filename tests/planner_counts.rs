//! State and edge counts: closed forms (plane-n = 2^n, tower-n = n + 1, independent towers =
//! product of (height + 1)), agreement of the three enumeration methods and of the explicit
//! graph, and the table of the 30 study models.

use cognicell::cell::{Component, ModelSpec, ModelType, Product, study_models};
use cognicell::planner::{Criteria, EnumerateOptions, GraphStats, Method, StateGraph, enumerate};
use proptest::prelude::*;

fn count(p: &Product, c: &Criteria, method: Method) -> GraphStats {
    let options = EnumerateOptions {
        method,
        ..EnumerateOptions::default()
    };
    enumerate(p, c, &options).unwrap()
}

fn model(name: &str) -> Product {
    name.parse::<ModelSpec>().unwrap().generate()
}

#[test]
fn plane_has_two_to_the_n_states_and_n_two_to_the_n_minus_one_edges() {
    let basic = Criteria::default();
    for n in 1..=16u32 {
        let p = model(&format!("plane-{n}"));
        for method in [Method::Closure, Method::Bitmap, Method::Layers] {
            let s = count(&p, &basic, method);
            assert_eq!(s.states, 1 << n, "plane-{n} {method:?}");
            assert_eq!(s.edges, u64::from(n) << (n - 1), "plane-{n} {method:?}");
            assert_eq!(s.layers.iter().sum::<u64>(), s.states);
        }
    }
}

#[test]
fn tower_has_n_plus_one_states() {
    for n in 1..=24u64 {
        let p = model(&format!("tower-{n}"));
        for method in [Method::Closure, Method::Bitmap, Method::Layers] {
            let s = count(&p, &Criteria::default(), method);
            assert_eq!((s.states, s.edges), (n + 1, n), "tower-{n} {method:?}");
        }
    }
}

/// Towers of the given heights in a row, `gap` apart (0: side by side, touching).
fn towers(heights: &[u8], gap: i64) -> Product {
    let mut comps = Vec::new();
    for (t, &h) in heights.iter().enumerate() {
        for z in 0..i64::from(h) {
            comps.push(Component::unit_cube(
                format!("t{t}z{z}"),
                t as i64 * (1 + gap),
                0,
                z,
            ));
        }
    }
    Product::new("towers", comps).unwrap()
}

proptest! {
    #[test]
    fn independent_towers_multiply(heights in prop::collection::vec(1u8..6, 1..5), gap in 0i64..2) {
        let p = towers(&heights, gap);
        let expected: u64 = heights.iter().map(|&h| u64::from(h) + 1).product();
        for method in [Method::Closure, Method::Bitmap, Method::Layers] {
            prop_assert_eq!(count(&p, &Criteria::default(), method).states, expected);
        }
        prop_assert_eq!(StateGraph::build(&p, &Criteria::default(), 100_000).unwrap().state_count() as u64, expected);
    }

    #[test]
    fn methods_and_explicit_graph_agree(
        cells in prop::collection::vec((0i64..3, 0i64..3, 0i64..3), 1..12),
        level in prop::sample::select(vec!["basic", "scenario-1", "scenario-2", "human-robot", "strategies"]),
    ) {
        let mut comps: Vec<Component> = Vec::new();
        for (x, y, z) in cells {
            let c = Component::unit_cube(format!("c{}", comps.len()), x, y, z);
            if !comps.iter().any(|o| o.intersects(&c)) {
                comps.push(c);
            }
        }
        let p = Product::new("random", comps).unwrap();
        let criteria = Criteria::builtin(level).unwrap();
        let bitmap = count(&p, &criteria, Method::Bitmap);
        let layers = count(&p, &criteria, Method::Layers);
        prop_assert_eq!((bitmap.states, bitmap.edges, &bitmap.layers), (layers.states, layers.edges, &layers.layers));
        if !criteria.has_hard() {
            let closure = count(&p, &criteria, Method::Closure);
            prop_assert_eq!((closure.states, closure.edges), (bitmap.states, bitmap.edges));
            let g = StateGraph::build(&p, &criteria, 100_000).unwrap();
            prop_assert_eq!((g.state_count() as u64, g.edge_count() as u64), (bitmap.states, bitmap.edges));
        } else {
            // the explicit graph keeps the states on complete sequences: a subset
            let g = StateGraph::build(&p, &criteria, 100_000).unwrap();
            prop_assert!(g.state_count() as u64 <= bitmap.states);
        }
    }
}

#[test]
fn adjacency_keeps_only_connected_states() {
    // a 3-cube row: connected subsets are {}, 3 singles, 2 pairs, the whole row
    let p = model("plane-3");
    let s = count(&p, &Criteria::builtin("scenario-1").unwrap(), Method::Auto);
    assert_eq!((s.states, s.method.as_str()), (7, "bitmap"));
    assert_eq!(s.edges, 3 + 4 + 2);
}

#[test]
fn bigger_products_fall_back_to_layers() {
    let p = model("tower-40");
    let s = count(&p, &Criteria::default(), Method::Auto);
    assert_eq!((s.states, s.method.as_str()), (41, "layers"));
    let wide = model("tower-100");
    assert_eq!(count(&wide, &Criteria::default(), Method::Auto).states, 101);
    let too_many = enumerate(
        &model("plane-40"),
        &Criteria::default(),
        &EnumerateOptions {
            method: Method::Layers,
            max_states: 10_000,
        },
    );
    assert!(too_many.is_err());
}

/// The state counts of the 30 study models under the basic rule (paper 1, Figure 5).
#[test]
fn study_model_state_counts() {
    let mut table = String::from("model      type  states     edges\n");
    for spec in study_models() {
        let s = count(&spec.generate(), &Criteria::default(), Method::Auto);
        if spec.model_type == ModelType::Plane {
            assert_eq!(s.states, 1 << spec.size);
        }
        if spec.model_type == ModelType::Tower {
            assert_eq!(s.states, spec.size as u64 + 1);
        }
        table.push_str(&format!(
            "{:<10} {:>4} {:>10} {:>10}\n",
            spec.to_string(),
            spec.model_type.number(),
            s.states,
            s.edges
        ));
    }
    insta::assert_snapshot!(table);
}
