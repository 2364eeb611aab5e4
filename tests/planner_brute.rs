//! The planner against brute force: for random products of up to 9 components, random
//! criteria, random states, availabilities and K, the suggested first steps and their
//! values (reachable progress, final progress, cost) equal the best of every valid
//! sequence, in all three preparation modes (dense, sparse, pattern-database heuristic).

use cognicell::cell::{Component, ComponentId, Neighbours, Product, supported};
use cognicell::planner::brute::{BruteStep, best_per_first_step};
use cognicell::planner::{
    Agent, Availability, ComponentSet, Criteria, Criterion, CriterionKind, Mode, Plan, Planner,
    PlannerOptions, PrepMode, Query, Selector,
};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

/// Up to 9 boxes on a 3x3x3 grid: unit cubes, some 2x1 bars, two kinds.
fn product() -> impl Strategy<Value = Product> {
    prop::collection::vec(
        (
            0u8..3,
            0u8..3,
            0u8..3,
            prop::bool::weighted(0.15),
            prop::bool::ANY,
        ),
        1..=9,
    )
    .prop_map(|cells| {
        let mut comps: Vec<Component> = Vec::new();
        for (x, y, z, bar, kind) in cells {
            let c = Component {
                name: format!("p{}", comps.len() + 1),
                kind: if kind { "red".into() } else { "blue".into() },
                min: Point3::new(f64::from(x), f64::from(y), f64::from(z)),
                size: Vector3::new(if bar { 2.0 } else { 1.0 }, 1.0, 1.0),
                orientation: None,
                mass_kg: None,
            };
            if !comps.iter().any(|o| o.intersects(&c)) {
                comps.push(c);
            }
        }
        Product::new("random", comps).expect("non-overlapping boxes")
    })
}

fn criterion(kind: CriterionKind, hard: bool, cost: u8, selector: Selector) -> Criterion {
    Criterion {
        name: kind.to_string(),
        kind,
        mode: if hard { Mode::Hard } else { Mode::Soft },
        cost: if hard { 0.0 } else { f64::from(cost) / 2.0 },
        selector,
    }
}

/// Random criteria: any subset of the kinds, soft or hard, costs in halves.
fn criteria() -> impl Strategy<Value = Criteria> {
    (
        1u8..4,
        prop::bool::ANY,
        prop::collection::vec((0u8..5, prop::bool::ANY, 0u8..21, 0u8..3), 0..4),
    )
        .prop_map(|(basic, gripper, raw)| {
            let mut list = Vec::new();
            for (k, hard, cost, sel) in raw {
                let kind = [
                    CriterionKind::ManualStep,
                    CriterionKind::Changeover,
                    CriterionKind::Adjacency,
                    CriterionKind::Dangerous,
                    CriterionKind::LowerLayerFirst,
                ][k as usize];
                let needs_gripper = matches!(
                    kind,
                    CriterionKind::ManualStep
                        | CriterionKind::Changeover
                        | CriterionKind::Dangerous
                );
                if needs_gripper && !gripper {
                    continue;
                }
                let hard = hard && kind != CriterionKind::Changeover;
                let selector = if kind == CriterionKind::Dangerous {
                    match sel {
                        0 => Selector {
                            min_z: Some(1.0),
                            ..Selector::default()
                        },
                        1 => Selector {
                            kinds: vec!["red".into()],
                            ..Selector::default()
                        },
                        _ => Selector {
                            components: vec!["p1".into()],
                            ..Selector::default()
                        },
                    }
                } else {
                    Selector::default()
                };
                list.push(criterion(kind, hard, cost, selector));
            }
            Criteria {
                name: "random".into(),
                description: String::new(),
                basic_cost: f64::from(basic) / 2.0,
                gripper_rule: gripper,
                criteria: list,
            }
        })
}

/// A state reached by placing `steps` supported components in the order given by `order`.
fn state(product: &Product, order: &[usize], steps: usize) -> ComponentSet {
    let n = Neighbours::of(product);
    let mut placed = vec![false; product.len()];
    let mut count = 0;
    'outer: while count < steps {
        for &i in order {
            let c = ComponentId((i % product.len()) as u32);
            if !placed[c.index()] && supported(&n, &placed, c) {
                placed[c.index()] = true;
                count += 1;
                continue 'outer;
            }
        }
        break;
    }
    ComponentSet::from_ids(product.ids().filter(|c| placed[c.index()]))
}

#[derive(Clone, Debug)]
struct QuerySpec {
    order: Vec<usize>,
    steps: usize,
    avail: u8,
    picks: Vec<usize>,
    red: usize,
    blue: usize,
    k: usize,
    last: u8,
}

fn query_spec() -> impl Strategy<Value = QuerySpec> {
    (
        prop::collection::vec(0usize..9, 9),
        0usize..5,
        0u8..3,
        prop::collection::vec(0usize..9, 0..5),
        0usize..4,
        0usize..4,
        1usize..10,
        0u8..3,
    )
        .prop_map(
            |(order, steps, avail, picks, red, blue, k, last)| QuerySpec {
                order,
                steps,
                avail,
                picks,
                red,
                blue,
                k,
                last,
            },
        )
}

fn make_query(product: &Product, q: &QuerySpec) -> Query {
    let built = state(product, &q.order, q.steps);
    let available = match q.avail {
        0 => Availability::All,
        1 => Availability::Components(
            q.picks
                .iter()
                .map(|&i| ComponentId((i % product.len()) as u32))
                .collect(),
        ),
        _ => Availability::Kinds(vec![
            ("red".into(), q.red),
            ("blue".into(), q.blue),
            ("bolt".into(), 2),
        ]),
    };
    Query {
        built,
        available,
        k: q.k,
        last_agent: [None, Some(Agent::Robot), Some(Agent::Human)][q.last as usize],
    }
}

fn value(s: &BruteStep) -> (usize, usize, u64) {
    (s.progress, s.final_progress, s.cost_milli)
}

fn check(
    planner: &Planner,
    query: &Query,
    plan: &Plan,
    brute: &[BruteStep],
) -> Result<(), TestCaseError> {
    prop_assert!(
        plan.exact,
        "the search is exact without a binding node budget"
    );
    prop_assert_eq!(plan.suggestions.len(), query.k.min(brute.len()));
    let order = |v: (usize, usize, u64)| (std::cmp::Reverse(v.0), std::cmp::Reverse(v.1), v.2);
    let mut last = None;
    for (i, s) in plan.suggestions.iter().enumerate() {
        prop_assert_eq!(s.rank, i + 1);
        let b = brute.iter().find(|b| b.component == s.component);
        prop_assert!(b.is_some(), "first step {} is not valid", s.name);
        let got = (
            s.progress,
            s.final_progress,
            (s.cost * 1000.0).round() as u64,
        );
        prop_assert_eq!(got, value(b.unwrap()), "value of first step {}", s.name);
        // the rank order, and the same values as brute force's k best
        prop_assert_eq!(order(got), order(value(&brute[i])), "rank {}", i + 1);
        if let Some(prev) = last {
            prop_assert!(order(prev) <= order(got));
        }
        last = Some(got);
        // the path is a valid continuation with that cost
        prop_assert_eq!(s.path.first().map(|p| p.component), Some(s.component));
        prop_assert_eq!(s.path.len(), s.final_progress - query.built.len());
        let mut built = query.built.clone();
        let mut prev = query.last_agent;
        let mut total = 0.0;
        for step in &s.path {
            let r = planner.rate_step(&built, step.component, prev);
            prop_assert!(
                r.is_some(),
                "step {} of {} is not allowed",
                step.component,
                s.name
            );
            let r = r.unwrap();
            prop_assert_eq!(r.cost, step.cost);
            prop_assert_eq!(r.agent == Agent::Human, step.manual);
            total += r.cost;
            built.insert(step.component);
            prev = Some(r.agent);
        }
        prop_assert!((total - s.cost).abs() < 1e-9);
        // a continuation that runs out of available components stops being reliable there
        let reliable = s.path.iter().take_while(|p| p.reliable).count();
        if s.progress < s.final_progress {
            prop_assert_eq!(s.progress, query.built.len() + reliable);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn k_best_first_steps_equal_brute_force(p in product(), c in criteria(), q in query_spec()) {
        let query = make_query(&p, &q);
        let brute = best_per_first_step(&p, &c, &query).unwrap();
        for mode in [PrepMode::Dense, PrepMode::Sparse, PrepMode::Heuristic] {
            let options = PlannerOptions { mode, group_size: 3, node_budget: u64::MAX, ..PlannerOptions::default() };
            let planner = Planner::with_options(&p, &c, options).unwrap();
            let plan = planner.suggest(&query).unwrap();
            check(&planner, &query, &plan, &brute)?;
        }
    }
}

/// The random cases reach the interesting situations: continuations blocked by supply,
/// dead ends made by hard criteria, manual steps, changeover costs, reliable steps.
#[test]
fn random_cases_cover_blocking_dead_ends_and_manual_steps() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = (product(), criteria(), query_spec());
    let (mut blocked, mut dead, mut manual, mut reliable, mut big) = (0, 0, 0, 0, 0);
    for _ in 0..400 {
        let (p, c, q) = strategy.new_tree(&mut runner).unwrap().current();
        let query = make_query(&p, &q);
        let planner = Planner::new(&p, &c).unwrap();
        let plan = planner.suggest(&query).unwrap();
        big += usize::from(p.len() >= 7);
        for s in &plan.suggestions {
            blocked += usize::from(s.progress < s.final_progress);
            dead += usize::from(s.final_progress < p.len());
            manual += usize::from(s.path.iter().any(|x| x.manual));
            reliable += usize::from(s.path.iter().any(|x| x.reliable));
        }
    }
    eprintln!("coverage: {blocked} {dead} {manual} {reliable} {big}");
    assert!(
        blocked > 20 && dead > 20 && manual > 20 && reliable > 20 && big > 40,
        "{blocked} {dead} {manual} {reliable} {big}"
    );
}
