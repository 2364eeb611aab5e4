//! Products beyond exact tables: the heuristic mode's answers are valid continuations with
//! honest bounds, wide bitsets behave like integers, and bad queries are errors.

use cognicell::cell::{ComponentId, ModelSpec};
use cognicell::planner::{
    Availability, Bits, ComponentSet, Criteria, PlanError, Planner, PlannerOptions, PrepMode,
    Query, StateSet,
};
use proptest::prelude::*;

fn valid(planner: &Planner, built: &ComponentSet, plan: &cognicell::planner::Plan, n: usize) {
    let mut firsts = Vec::new();
    for s in &plan.suggestions {
        assert!(!firsts.contains(&s.component), "first steps are distinct");
        firsts.push(s.component);
        let mut b = built.clone();
        let mut prev = None;
        let mut total = 0.0;
        for step in &s.path {
            let r = planner
                .rate_step(&b, step.component, prev)
                .expect("every step is allowed");
            total += r.cost;
            b.insert(step.component);
            prev = Some(r.agent);
        }
        assert_eq!(b.len(), s.final_progress);
        assert_eq!(s.final_progress, n);
        assert!((total - s.cost).abs() < 1e-9);
        if let Some(lb) = s.lower_bound {
            assert!(lb <= s.cost + 1e-9, "{lb} <= {}", s.cost);
        }
    }
}

#[test]
fn plane_48_heuristic_gives_valid_ranked_continuations() {
    let p = "plane-48".parse::<ModelSpec>().unwrap().generate();
    let options = PlannerOptions {
        mode: PrepMode::Heuristic,
        node_budget: 300,
        beam_width: 4,
        ..PlannerOptions::default()
    };
    let planner =
        Planner::with_options(&p, &Criteria::builtin("scenario-2").unwrap(), options).unwrap();
    assert_eq!(planner.preparation().mode, "heuristic");
    assert!(planner.preparation().heuristic.contains("pattern database"));
    let plan = planner
        .suggest(&Query::new(ComponentSet::new(), 5))
        .unwrap();
    assert_eq!(plan.suggestions.len(), 5);
    assert!(
        !plan.exact,
        "300 expansions cannot prove a 48-component plan"
    );
    valid(&planner, &ComponentSet::new(), &plan, 48);
    let costs: Vec<f64> = plan.suggestions.iter().map(|s| s.cost).collect();
    assert!(
        costs.windows(2).all(|w| w[0] <= w[1]),
        "ranked by cost: {costs:?}"
    );
}

#[test]
fn hundred_components_use_wide_bitsets() {
    let p = "plane-100".parse::<ModelSpec>().unwrap().generate();
    let options = PlannerOptions {
        mode: PrepMode::Heuristic,
        group_size: 10,
        node_budget: 2_000,
        beam_width: 2,
        ..PlannerOptions::default()
    };
    let planner =
        Planner::with_options(&p, &Criteria::builtin("scenario-1").unwrap(), options).unwrap();
    assert_eq!(planner.preparation().state_type, "Bits<2>");
    let built = ComponentSet::from_ids((0..10).map(ComponentId));
    let plan = planner.suggest(&Query::new(built.clone(), 3)).unwrap();
    assert_eq!(plan.suggestions.len(), 3);
    valid(&planner, &built, &plan, 100);
    // basic costs only: every continuation costs the 90 remaining steps, the bound is
    // exact and the search proves it
    assert!(plan.exact);
    assert!(plan.suggestions.iter().all(|s| s.cost == 90.0));
}

/// Automatic preparation of products too large for exact tables: when the subsets of the
/// ground components alone overflow the memory budget, the heuristic is chosen at once
/// (no enumeration of the support-closed states first); a tall product over 26 components
/// still gets exact sparse tables.
#[test]
fn automatic_preparation_chooses_the_heuristic_for_wide_products() {
    let criteria = Criteria::builtin("scenario-2").unwrap();
    for name in ["plane-48", "slab-64"] {
        let p = name.parse::<ModelSpec>().unwrap().generate();
        let planner = Planner::new(&p, &criteria).unwrap();
        let prep = planner.preparation();
        assert_eq!(prep.mode, "heuristic", "{name}");
        assert!(prep.heuristic.starts_with("pattern database"), "{name}");
        assert_eq!(prep.rows, 0);
    }
    let tower = "tower-40".parse::<ModelSpec>().unwrap().generate();
    let prep = Planner::new(&tower, &criteria)
        .unwrap()
        .preparation()
        .clone();
    assert_eq!((prep.mode.as_str(), prep.rows), ("sparse", 41));
}

/// Between those, a stratified sample of the state tree decides: stack-48 and block-40
/// (their ground subsets fit, their states are billions) go to the heuristic without
/// making the support-closed states up to the tables' cap first (that took 1.4 s and
/// 1.3 s); stack-30 (2^20 states, the estimate within a quarter of that) gets its sparse
/// tables. Products decided by size alone carry no estimate.
#[test]
fn a_sample_of_the_state_tree_decides_between_sparse_tables_and_the_heuristic() {
    let criteria = Criteria::builtin("scenario-2").unwrap();
    let prep = |name: &str| {
        let p = name.parse::<ModelSpec>().unwrap().generate();
        Planner::new(&p, &criteria).unwrap().preparation().clone()
    };
    for name in ["stack-48", "block-40"] {
        let big = prep(name);
        assert_eq!((big.mode.as_str(), big.rows), ("heuristic", 0), "{name}");
        assert!(
            big.estimated_states.is_some_and(|e| e > 1e8),
            "{name}: {big:?}"
        );
    }
    let stack = prep("stack-30");
    assert_eq!((stack.mode.as_str(), stack.rows), ("sparse", 1 << 20));
    let e = stack.estimated_states.expect("estimated");
    assert!((e - 1048576.0).abs() < 262144.0, "{e}");
    assert_eq!(prep("plane-48").estimated_states, None);
    assert_eq!(prep("plane-12").estimated_states, None);
}

#[test]
fn sparse_tables_for_stacks() {
    let p = "stack-24".parse::<ModelSpec>().unwrap().generate();
    let planner = Planner::new(&p, &Criteria::builtin("scenario-2").unwrap()).unwrap();
    let prep = planner.preparation();
    assert_eq!((prep.mode.as_str(), prep.rows), ("sparse", 65_536));
    let plan = planner
        .suggest(&Query::new(ComponentSet::new(), 3))
        .unwrap();
    assert!(plan.exact);
    valid(&planner, &ComponentSet::new(), &plan, 24);
}

#[test]
fn bad_queries_are_errors() {
    let p = "slab-8".parse::<ModelSpec>().unwrap().generate();
    let planner = Planner::new(&p, &Criteria::default()).unwrap();
    let floating = ComponentSet::from_ids([ComponentId(6)]); // c7 sits on c1
    let e = planner.suggest(&Query::new(floating, 3)).unwrap_err();
    assert!(
        matches!(&e, PlanError::InvalidState(m) if m.contains("c7") && m.contains("c1")),
        "{e}"
    );
    let e = planner
        .suggest(&Query::new(ComponentSet::from_ids([ComponentId(40)]), 3))
        .unwrap_err();
    assert!(matches!(e, PlanError::InvalidState(_)));
    let mut q = Query::new(ComponentSet::new(), 3);
    q.available = Availability::Components(vec![ComponentId(99)]);
    assert!(matches!(
        planner.suggest(&q),
        Err(PlanError::InvalidAvailability(_))
    ));
    let full = ComponentSet::from_ids(p.ids());
    assert!(
        planner
            .suggest(&Query::new(full, 3))
            .unwrap()
            .suggestions
            .is_empty()
    );
    let big = "plane-600".parse::<ModelSpec>().unwrap().generate();
    assert!(matches!(
        Planner::new(&big, &Criteria::default()),
        Err(PlanError::TooManyComponents { .. })
    ));
}

proptest! {
    #[test]
    fn wide_bitsets_match_u128(a in any::<u128>(), b in any::<u128>(), i in 0usize..128, lo in 0usize..100, len in 1usize..29) {
        let w = |v: u128| Bits::<2>([v as u64, (v >> 64) as u64]);
        let (x, y) = (w(a), w(b));
        prop_assert_eq!(x.and(y), w(a & b));
        prop_assert_eq!(x.or(y), w(a | b));
        prop_assert_eq!(x.and_not(y), w(a & !b));
        prop_assert_eq!(x.count(), a.count_ones());
        prop_assert_eq!(x.with(i), w(a | 1 << i));
        prop_assert_eq!(x.without(i), w(a & !(1 << i)));
        prop_assert_eq!(x.contains(i), (a >> i) & 1 == 1);
        prop_assert_eq!(x.is_subset(y), a & !b == 0);
        prop_assert_eq!(x.extract(lo, len) as u128, (a >> lo) & ((1u128 << len) - 1));
        let d = (a as u64) & ((1u64 << len) - 1);
        prop_assert_eq!(Bits::<2>::deposit(lo, d), w((d as u128) << lo));
        prop_assert_eq!(Bits::<2>::first_n(i), w((1u128 << i) - 1));
        let ones: Vec<usize> = (0..128).filter(|&k| (a >> k) & 1 == 1).collect();
        prop_assert_eq!(x.to_vec(), ones.clone());
        let set = ComponentSet::from_state(x);
        prop_assert_eq!(set.iter().map(|c| c.index()).collect::<Vec<_>>(), ones);
        prop_assert_eq!(set.to_state::<Bits<2>>(), x);
    }
}
