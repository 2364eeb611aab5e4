//! The optimizer: sequence numbering against brute force, the exhaustive search's scenario
//! space against an independent enumeration, and on random small workplaces (4–6 tasks, two
//! to four agents) the GA's best never beats the exhaustive optimum (the hit rate is
//! printed). Also: seeded runs repeat exactly, no allocation is simulated twice, infeasible
//! allocations score 0 with their reason.

use cognicell::hrta::examples::example;
use cognicell::hrta::load::parse;
use cognicell::hrta::optimize::evaluate::Evaluator;
use cognicell::hrta::optimize::exhaustive;
use cognicell::hrta::optimize::ga::GaParams;
use cognicell::hrta::optimize::problem::Problem;
use cognicell::hrta::optimize::sequences::{SequenceSpace, precedence_closure};
use cognicell::hrta::optimize::{Method, optimize};
use cognicell::hrta::{Allocation, Weights, Workplace};
use proptest::prelude::*;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeSet;
use std::path::Path;

fn all_orders(v: &[usize]) -> Vec<Vec<usize>> {
    if v.is_empty() {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for i in 0..v.len() {
        let mut rest = v.to_vec();
        let first = rest.remove(i);
        for mut tail in all_orders(&rest) {
            tail.insert(0, first);
            out.push(tail);
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// The numbered orders are exactly the permutations that respect the precedence.
    #[test]
    fn sequence_numbering_matches_brute_force(k in 0usize..7, edges in prop::collection::vec((0usize..7, 0usize..7), 0..8)) {
        let mut closure = vec![0u64; 7];
        for (a, b) in edges {
            if a < b && b < k {
                closure[b] |= 1 << a; // a before b; a < b keeps it acyclic
            }
        }
        for _ in 0..7 {
            for t in 0..7 {
                let mut m = closure[t];
                for p in 0..7 {
                    if closure[t] & (1 << p) != 0 {
                        m |= closure[p];
                    }
                }
                closure[t] = m;
            }
        }
        let tasks: Vec<usize> = (0..k).collect();
        let space = SequenceSpace::new(&tasks, &closure).unwrap();
        let brute: BTreeSet<Vec<usize>> = all_orders(&tasks)
            .into_iter()
            .filter(|o| o.iter().enumerate().all(|(i, &t)| o[i + 1..].iter().all(|&u| closure[t] & (1 << u) == 0)))
            .collect();
        prop_assert_eq!(space.len() as usize, brute.len());
        let mut seen = BTreeSet::new();
        let mut v = Vec::new();
        for i in 0..space.len() {
            space.unrank(i, &mut v);
            prop_assert!(brute.contains(&v), "{:?} is not feasible", v);
            prop_assert_eq!(space.rank(&v), Some(i));
            seen.insert(v.clone());
        }
        prop_assert_eq!(seen, brute);
    }
}

#[test]
fn exhaustive_space_of_the_six_task_workplace() {
    let wp = example("golf7-6tasks.toml").unwrap();
    let problem = Problem::new(&wp).unwrap();
    let (counts, todo) = exhaustive::enumerate(&problem).unwrap();
    assert_eq!(counts.scenarios, 5040, "paper 2's count");
    // Independently: every split and every order of each share, filtered by the checks.
    let mut brute = BTreeSet::new();
    let (mut incapable, mut out_of_order, mut deadlocking) = (0, 0, 0);
    for bits in 0..64u32 {
        let (w, r): (Vec<usize>, Vec<usize>) = (0..6).partition(|&t| bits & (1 << t) != 0);
        for wo in all_orders(&w) {
            for ro in all_orders(&r) {
                let a = Allocation {
                    sequences: vec![wo.clone(), ro],
                };
                match a.check(&wp) {
                    Ok(()) => {
                        brute.insert(a);
                    }
                    Err(e) if e.to_string().contains("cannot be done") => incapable += 1,
                    Err(e) if e.to_string().contains("must come after") => out_of_order += 1,
                    Err(_) => deadlocking += 1,
                }
            }
        }
    }
    assert_eq!(counts.incapable, incapable);
    assert_eq!(counts.out_of_order, out_of_order);
    let listed: BTreeSet<Allocation> = todo.into_iter().collect();
    assert_eq!(
        listed.len() as u128,
        counts.scenarios - counts.incapable - counts.out_of_order
    );
    let feasible: BTreeSet<Allocation> = listed
        .iter()
        .filter(|a| a.check(&wp).is_ok())
        .cloned()
        .collect();
    assert_eq!(feasible, brute);
    assert_eq!((listed.len() - feasible.len()) as u128, deadlocking);
}

/// A random small workplace: 4–6 tasks of 1–3 skills at three mounting locations, random
/// precedence (a DAG), some tasks worker-only, and `workers` + `robots` agents.
fn random_workplace(seed: u64, workers: usize, robots: usize) -> Workplace {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Keep the exhaustive search small: fewer tasks when there are more agents.
    let most = match workers + robots {
        2 => 6,
        3 => 5,
        _ => 4,
    };
    let n = rng.random_range(4..=most);
    let mut text = String::from(
        r#"[workplace]
name = "random"
cycle_time_s = 40.0
[area]
min = [-4.0, -4.0]
max = [8.0, 4.0]
[line]
direction = [1.0, 0.0]
speed_m_s = 0.05
[[cars]]
id = "car"
origin = [0.0, 0.0]
outline = [[-2.0, -0.8], [2.0, -0.8], [2.0, 0.8], [-2.0, 0.8]]
[[containers]]
id = "rack"
center = [0.0, -2.5]
size = [1.0, 0.5]
access = [0.0, 0.6]
holds = ["driver", "clips"]
[[containers]]
id = "cart"
center = [2.5, -2.5]
size = [0.8, 0.5]
access = [0.0, 0.6]
holds = ["part", "hammer"]
[[tools]]
id = "driver"
[[tools]]
id = "hammer"
[[parts]]
id = "clips"
[[parts]]
id = "part"
[[mounts]]
id = "front"
at = [1.5, -0.7]
stand = [1.5, -1.3]
[[mounts]]
id = "mid"
at = [0.0, -0.7]
stand = [0.0, -1.3]
[[mounts]]
id = "rear"
at = [-1.5, -0.7]
stand = [-1.5, -1.3]
"#,
    );
    for i in 0..workers + robots {
        let kind = if i < workers { "worker" } else { "robot" };
        let x = -3.0 + 1.8 * i as f64;
        text.push_str(&format!(
            "[[agents]]\nid = \"{kind}{i}\"\nkind = \"{kind}\"\nstart = [{x}, -3.4]\nspeed_m_s = 1.0\nradius_m = 0.3\nreaction_m = 0.3\nreach_m = 0.7\n"
        ));
    }
    let menus: [&[(&str, &str, &str)]; 4] = [
        &[
            ("pick", "driver", "AA2"),
            ("screw", "driver", "3.0"),
            ("place", "driver", "PB2"),
        ],
        &[("pick", "part", "AH2"), ("place", "part", "PC2")],
        &[
            ("pick", "hammer", "AA1"),
            ("pick", "clips", "AG2"),
            ("place", "clips", "2.0"),
            ("place", "hammer", "PA2"),
        ],
        &[("walk", "", ""), ("check", "", "VA")],
    ];
    let mounts = ["front", "mid", "rear"];
    for t in 0..n {
        let kind = rng.random_range(0..menus.len());
        let mount = mounts[rng.random_range(0..mounts.len())];
        let after: Vec<usize> = (0..t)
            .filter(|_| rng.random_bool(0.25))
            .map(|p| p + 1)
            .collect();
        let human_only = kind == 3 || rng.random_bool(0.15);
        text.push_str(&format!(
            "[[tasks]]\nname = \"task {}\"\nmount = \"{mount}\"\nafter = {after:?}\n",
            t + 1
        ));
        if human_only {
            text.push_str("who = [\"worker\"]\n");
        }
        for (cat, obj, time) in menus[kind] {
            text.push_str(&format!(
                "[[tasks.skills]]\nname = \"{cat} {obj}\"\ncategory = \"{cat}\"\n"
            ));
            if !obj.is_empty() {
                text.push_str(&format!("object = \"{obj}\"\n"));
            }
            if let Ok(x) = time.parse::<f64>() {
                text.push_str(&format!("time_s = {x}\n"));
            } else if !time.is_empty() {
                text.push_str(&format!("mtm = \"{time}\"\n"));
            }
        }
    }
    parse(&text, Path::new("random.toml")).unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"))
}

#[test]
fn ga_never_beats_the_exhaustive_optimum_on_random_workplaces() {
    let count: u64 = std::env::var("HRTA_RANDOM_WORKPLACES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let w = Weights::default();
    let (mut hits, mut total) = ([0usize; 2], 0);
    for seed in 0..count {
        // Mostly one worker and one robot; every fifth with several of each.
        let (workers, robots) = match seed % 5 {
            4 => (2, 2),
            3 => (2, 1),
            _ => (1, 1),
        };
        let wp = random_workplace(seed, workers, robots);
        let ex = match optimize(&wp, &w, Method::Exhaustive, false) {
            Ok(r) => r,
            Err(e) => panic!("seed {seed}: {e}"),
        };
        let e = ex.best.fitness.value;
        for (k, params) in [
            GaParams {
                seed,
                ..GaParams::default()
            },
            GaParams {
                seed,
                tolerance: 0.0,
                stall_generations: 5,
                ..GaParams::default()
            },
        ]
        .into_iter()
        .enumerate()
        {
            let ga = optimize(&wp, &w, Method::Ga(params), false).unwrap();
            let g = ga.best.fitness.value;
            assert!(
                g <= e + 1e-12,
                "seed {seed}: GA {g} beats the exhaustive optimum {e}"
            );
            // The GA's best is one of the exhaustively scored allocations, same score.
            let same = ex
                .evaluations
                .iter()
                .find(|x| x.allocation == ga.best.allocation)
                .unwrap();
            assert_eq!(same.fitness, ga.best.fitness, "seed {seed}");
            hits[k] += usize::from(g >= e - 1e-12);
        }
        total += 1;
    }
    eprintln!(
        "GA reached the exhaustive optimum on {} of {total} random workplaces with paper 2's settings, {} with tolerance 0 over 5 generations",
        hits[0], hits[1]
    );
    assert!(total >= 20 || count < 20);
}

#[test]
fn seeded_ga_repeats_and_never_simulates_twice() {
    let wp = example("golf7-6tasks.toml").unwrap();
    let w = Weights::default();
    let run = |seed| {
        optimize(
            &wp,
            &w,
            Method::Ga(GaParams {
                seed,
                ..GaParams::default()
            }),
            false,
        )
        .unwrap()
    };
    let (a, b) = (run(7), run(7));
    assert_eq!(a.best, b.best);
    assert_eq!(
        (a.simulations, a.requests, &a.history),
        (b.simulations, b.requests, &b.history)
    );
    let distinct: BTreeSet<&Allocation> = a.evaluations.iter().map(|e| &e.allocation).collect();
    assert_eq!(
        distinct.len(),
        a.evaluations.len(),
        "each allocation scored once"
    );
    assert_eq!(
        a.simulations,
        a.evaluations.iter().filter(|e| e.is_feasible()).count()
    );
    assert!(a.requests >= a.evaluations.len());
    // The stop rule: the best changed by less than the tolerance over the last two generations.
    let h = &a.history;
    assert!(
        h.len() >= 3 && h[h.len() - 1] - h[h.len() - 3] < 0.005,
        "{h:?}"
    );
}

#[test]
fn infeasible_allocations_score_zero_with_the_reason() {
    let wp = example("golf7-6tasks.toml").unwrap();
    let mut ev = Evaluator::new(&wp, Weights::default());
    let cases = [
        (
            vec![vec![0, 1, 3, 4, 5], vec![2]],
            "cannot be done by robot",
        ),
        (vec![vec![0, 2, 3], vec![4, 1, 5]], "deadlocks"),
        (vec![vec![0, 2, 1], vec![3, 4, 5]], "must come after"),
    ];
    for (seqs, why) in cases {
        let e = ev.evaluate(&Allocation { sequences: seqs }).clone();
        assert_eq!(e.fitness.value, 0.0);
        assert!(
            e.infeasible.as_deref().unwrap_or("").contains(why),
            "{:?}",
            e.infeasible
        );
    }
    assert_eq!(ev.simulations, 0, "nothing infeasible is simulated");
    let closure = precedence_closure(&wp);
    assert_eq!(closure[2], 1 << 1, "3 after 2");
    assert_eq!(closure[4], 1 << 3, "5 after 4");
}
