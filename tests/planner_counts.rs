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
        for method in [
            Method::Closure,
            Method::Tree,
            Method::Bitmap,
            Method::Layers,
        ] {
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
        for method in [
            Method::Closure,
            Method::Tree,
            Method::Bitmap,
            Method::Layers,
        ] {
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
        for method in [Method::Closure, Method::Tree, Method::Bitmap, Method::Layers] {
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
            let tree = count(&p, &criteria, Method::Tree);
            prop_assert_eq!((tree.states, tree.edges, &tree.layers), (bitmap.states, bitmap.edges, &bitmap.layers));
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

/// Under the basic rule, Auto tests every subset only where most subsets are states (a
/// plane); elsewhere it walks the tree of canonical parents, of any width, which stops at
/// the state limit with the same report every run (its threads pass the limit in no fixed
/// order). With hard criteria the tree does not apply (a state's canonical parent may be
/// cut off) and says so.
#[test]
fn auto_walks_the_tree_where_few_subsets_are_states() {
    let basic = Criteria::default();
    let method = |name: &str| count(&model(name), &basic, Method::Auto).method;
    assert_eq!(method("plane-20"), "closure");
    assert_eq!(method("stack-20"), "tree");
    assert_eq!(method("tower-40"), "tree");
    let wide = count(&model("tower-100"), &basic, Method::Auto);
    assert_eq!((wide.states, wide.edges), (101, 100));
    // stack-36 has 2^24 states: a layer of 2.7 million held by the layers method
    let stack = count(&model("stack-36"), &basic, Method::Tree);
    let layers = count(&model("stack-36"), &basic, Method::Layers);
    assert_eq!(
        (stack.states, stack.edges, &stack.layers),
        (1 << 24, layers.edges, &layers.layers)
    );
    assert!(stack.peak_bytes < 100_000 && layers.peak_bytes > 10_000_000);
    let limited = |method| {
        enumerate(
            &model("plane-40"),
            &basic,
            &EnumerateOptions {
                method,
                max_states: 100_000,
            },
        )
        .unwrap_err()
        .to_string()
    };
    let first = limited(Method::Tree);
    assert!(
        first.contains("more than 100000 states (found 100001 so far)"),
        "{first}"
    );
    for _ in 0..5 {
        assert_eq!(limited(Method::Tree), first);
    }
    assert!(limited(Method::Layers).contains("more than 100000 states"));
    let hard = Criteria::builtin("scenario-1").unwrap();
    let options = EnumerateOptions {
        method: Method::Tree,
        ..EnumerateOptions::default()
    };
    let err = enumerate(&model("plane-4"), &hard, &options)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("the tree method needs the basic rule only"),
        "{err}"
    );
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
