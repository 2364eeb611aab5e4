//! Properties of the simulation on the six-task workplace with a worker and a robot, over
//! random allocations: bodies never overlap (each other, fixed obstacles or the moving car),
//! the same inputs give identical results, and the static deadlock check of
//! `Allocation::check` agrees with what the simulation does.

use cognicell::hrta::examples::example;
use cognicell::hrta::geom::Vec2;
use cognicell::hrta::report::Report;
use cognicell::hrta::{Allocation, EndReason, SimState, Simulator, Weights, Workplace};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(48)
}

fn six() -> Workplace {
    example("golf7-6tasks.toml").unwrap()
}

/// A permutation of the tasks and, per task, whether the worker (agent 0) does it.
fn allocation_parts() -> impl Strategy<Value = (Vec<usize>, u64)> {
    (
        Just((0..6usize).collect::<Vec<_>>()).prop_shuffle(),
        0u64..64,
    )
}

/// Every allocation of the six tasks that passes `Allocation::check`, from all 5,040
/// scenarios (each split of the tasks, each order of each agent's share).
fn feasible() -> &'static [Allocation] {
    static ALL: std::sync::OnceLock<Vec<Allocation>> = std::sync::OnceLock::new();
    ALL.get_or_init(|| {
        let wp = six();
        let all = scenarios(6);
        assert_eq!(all.len(), 5040);
        all.into_iter().filter(|a| a.check(&wp).is_ok()).collect()
    })
}

fn scenarios(n: usize) -> Vec<Allocation> {
    let mut out = Vec::new();
    for bits in 0..(1u64 << n) {
        let (w, r): (Vec<usize>, Vec<usize>) = (0..n).partition(|&t| bits & (1 << t) != 0);
        for wp in orders(&w) {
            for rp in orders(&r) {
                out.push(Allocation {
                    sequences: vec![wp.clone(), rp],
                });
            }
        }
    }
    out
}

fn orders(v: &[usize]) -> Vec<Vec<usize>> {
    if v.is_empty() {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for i in 0..v.len() {
        let mut rest = v.to_vec();
        let first = rest.remove(i);
        for mut tail in orders(&rest) {
            tail.insert(0, first);
            out.push(tail);
        }
    }
    out
}

fn feasible_allocation() -> impl Strategy<Value = Allocation> {
    (0..feasible().len()).prop_map(|i| feasible()[i].clone())
}

fn build(order: &[usize], worker_bits: u64) -> Allocation {
    let mut sequences = vec![Vec::new(), Vec::new()];
    for &t in order {
        let a = if worker_bits & (1 << t) != 0 { 0 } else { 1 };
        sequences[a].push(t);
    }
    Allocation { sequences }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn bodies_never_overlap(alloc in feasible_allocation(), dx in -0.5..0.5f64) {
        let mut wp = six();
        wp.agents[1].start.x += dx;
        let sim = Simulator::new(&wp);
        let (_, trace) = sim.run_traced(&alloc, 1);
        let (r0, r1) = (wp.agents[0].radius_m, wp.agents[1].radius_m);
        let v = wp.line_velocity();
        for s in &trace.samples {
            let d = (s.agents[0] - s.agents[1]).norm();
            prop_assert!(d >= r0 + r1 - 1e-9, "t = {:.2}: bodies {:.4} m apart", s.t, d);
            for (a, p) in s.agents.iter().enumerate() {
                let r = wp.agents[a].radius_m;
                for shape in sim.statics() {
                    let (dist, _) = shape.signed_distance(*p, Vec2::zeros());
                    prop_assert!(dist >= r - 1e-6, "t = {:.2}: agent {} {:.4} m from an obstacle", s.t, a, dist);
                }
                for car in &wp.cars {
                    let (dist, _) = car.outline.signed_distance(*p, car.origin + v * s.t);
                    // The car keeps moving while the step's constraint is applied: allow what
                    // it travels in one step.
                    let slack = wp.line_speed * wp.settings.dt_s + 1e-6;
                    prop_assert!(dist >= r - slack, "t = {:.2}: agent {} {:.4} m from the car", s.t, a, dist);
                }
            }
        }
    }

    #[test]
    fn static_deadlock_check_agrees_with_the_simulation((order, bits) in allocation_parts()) {
        let wp = six();
        let alloc = build(&order, bits);
        // Only the order may be wrong: every task once and to an agent able to do it.
        prop_assume!(alloc.sequences[1].iter().all(|&t| wp.can_do(wp.agents[1].kind, t)));
        let predicted = alloc.order_cycle(&wp).is_some();
        let sim = Simulator::new(&wp);
        let out = sim.run(&alloc, &mut SimState::new(&wp));
        // A predicted deadlock never finishes (it may also end by the time limit when an
        // agent first chases a car out of the area); an accepted order never deadlocks.
        if predicted {
            prop_assert_ne!(out.end, EndReason::Finished, "{:?}", alloc);
        } else {
            prop_assert_ne!(out.end, EndReason::Deadlock, "{:?}", alloc);
        }
        prop_assert_eq!(alloc.check(&wp).is_ok(), !predicted);
    }

    #[test]
    fn same_inputs_give_identical_results(alloc in feasible_allocation()) {
        let wp = six();
        let sim = Simulator::new(&wp);
        let mut reused = SimState::new(&wp);
        let first = sim.run(&Allocation { sequences: vec![vec![], (0..6).filter(|&t| t != 2).collect()] }, &mut reused);
        let _ = first;
        let a = sim.run(&alloc, &mut reused);
        let b = sim.run(&alloc, &mut SimState::new(&wp));
        prop_assert_eq!(&a, &b);
        let ra = Report::simulate(&wp, &alloc, &Weights::default());
        let rb = Report::simulate(&wp, &alloc, &Weights::default());
        prop_assert_eq!(&ra.trace.rows, &rb.trace.rows);
        prop_assert_eq!(ra.to_json(), rb.to_json());
        prop_assert_eq!(&ra.outcome, &a);
    }
}

#[test]
fn feasible_allocations_respect_capability_and_precedence() {
    let wp = six();
    let all = feasible();
    assert!(!all.is_empty() && all.len() < 5040, "{}", all.len());
    for a in all {
        // Task 3 (index 2) is the worker's; within an agent 2 comes before 3 and 4 before 5.
        assert!(a.sequences[0].contains(&2), "{a:?}");
        for seq in &a.sequences {
            let pos = |t| seq.iter().position(|&x| x == t);
            for (before, after) in [(1, 2), (3, 4)] {
                if let (Some(b), Some(c)) = (pos(before), pos(after)) {
                    assert!(b < c, "{a:?}");
                }
            }
        }
        assert!(a.order_cycle(&wp).is_none());
    }
}

#[test]
fn an_idle_robot_in_the_way_yields_to_the_worker() {
    // The worker does everything; the robot has nothing to do. Parked off the worker's way
    // it stays put; parked on his way to the first rack it makes room, and the worker is
    // hardly slowed down.
    let alloc = Allocation {
        sequences: vec![(0..6).collect(), vec![]],
    };
    let run = |robot_start: Vec2| {
        let mut wp = six();
        wp.agents[1].start = robot_start;
        alloc.check(&wp).unwrap();
        Report::simulate(&wp, &alloc, &Weights::default())
    };
    let off = run(cognicell::hrta::geom::v2(8.5, -3.2));
    let on = run(cognicell::hrta::geom::v2(1.2, -1.6));
    assert_eq!(on.outcome.end, EndReason::Finished, "{}", on.to_text());
    assert!(
        off.outcome.agents[1].walking_m < 1e-9,
        "the robot off the way never moves"
    );
    assert!(
        on.outcome.agents[1].walking_m > 0.3,
        "the robot in the way made room"
    );
    let (t_off, t_on) = (off.outcome.agents[0].time_s, on.outcome.agents[0].time_s);
    assert!(
        t_on < t_off + 1.0,
        "worker {t_on:.2} s with the robot in the way vs {t_off:.2} s"
    );
}
