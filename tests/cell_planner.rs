//! The graph-based planner in the cell: its suggestions on the input link, the kernel's
//! choice following the best of them, infeasible placements rejected, the threshold, and
//! the effect on manual steps.

use cognicell::cell::advice::PlannerLink;
use cognicell::cell::assemble::{AssembleOptions, PlannerChoice, assemble, load_levels};
use cognicell::cell::conveyor::Supply;
use cognicell::cell::effect::{EffectOptions, planner_effect};
use cognicell::cell::env::{Actor, CellConfig, CellEnv};
use cognicell::cell::levels::{CriteriaSource, Levels};
use cognicell::cell::{ComponentId, ModelSpec, ModelType, Product};
use cognicell::env::Environment;
use cognicell::kernel::{Agent, Policy};
use cognicell::planner::{self, Availability, ComponentSet, Criteria, Planner, Query};
use cognicell::wm::Symbol;
use std::sync::Arc;

fn model(name: &str) -> Product {
    name.parse::<ModelSpec>().unwrap().generate()
}

const SCENARIO_2: [&str; 4] = ["basic", "adjacency", "gripper", "planner"];

/// One suggestion as read from working memory.
#[derive(Clone, Debug, PartialEq)]
struct Seen {
    component: String,
    rank: i64,
    cost: f64,
    delta: f64,
    manual: bool,
    position: [f64; 3],
}

/// What working memory held at one decision.
#[derive(Debug)]
struct Decision {
    built: Vec<usize>,
    last: Option<planner::Agent>,
    suggestions: Vec<Seen>,
    infeasible: Vec<String>,
    threshold: Option<f64>,
    chosen: Option<(String, String)>,
    threshold_rejections: usize,
    infeasible_rejections: usize,
}

fn child(agent: &Agent, id: Symbol, attr: &str) -> Vec<Symbol> {
    agent
        .children(id)
        .into_iter()
        .filter(|(a, _, _)| agent.syms.to_text(*a) == attr)
        .map(|(_, v, _)| v)
        .collect()
}

fn one(agent: &Agent, id: Symbol, attr: &str) -> Symbol {
    let v = child(agent, id, attr);
    assert_eq!(v.len(), 1, "{attr} of {}", agent.syms.to_text(id));
    v[0]
}

fn text(agent: &Agent, s: Symbol) -> String {
    agent.syms.to_text(s)
}

fn num(s: Symbol) -> f64 {
    s.as_f64().expect("a number")
}

/// Read the `^planner` structure and the top state's selected operator.
fn observe(agent: &Agent, env: &CellEnv) -> Decision {
    let planner = one(agent, agent.input_link, "planner");
    let mut suggestions: Vec<Seen> = child(agent, planner, "suggestion")
        .into_iter()
        .map(|g| {
            let pos = one(agent, g, "position");
            Seen {
                component: text(agent, one(agent, one(agent, g, "component"), "name")),
                rank: num(one(agent, g, "rank")) as i64,
                cost: num(one(agent, g, "cost")),
                delta: num(one(agent, g, "delta")),
                manual: text(agent, one(agent, g, "manual")) == "yes",
                position: ["x", "y", "z"].map(|a| num(one(agent, pos, a))),
            }
        })
        .collect();
    suggestions.sort_by_key(|s| s.rank);
    let mut infeasible: Vec<String> = child(agent, planner, "infeasible")
        .into_iter()
        .map(|x| text(agent, one(agent, x, "name")))
        .collect();
    infeasible.sort();
    let threshold = child(agent, planner, "threshold").first().map(|&t| num(t));
    let chosen = agent.selected_operator(1).and_then(|o| {
        let name = text(agent, one(agent, o, "name"));
        let c = child(agent, o, "component");
        c.first()
            .map(|&c| (name, text(agent, one(agent, c, "name"))))
    });
    Decision {
        built: env.steps().iter().map(|s| s.index).collect(),
        last: env.steps().last().map(|s| match s.by {
            Actor::Robot => planner::Agent::Robot,
            Actor::Human => planner::Agent::Human,
        }),
        suggestions,
        infeasible,
        threshold,
        chosen,
        threshold_rejections: agent.matches("planner*reject*above-threshold").len(),
        infeasible_rejections: agent.matches("planner*reject*infeasible").len(),
    }
}

/// Run an assembly phase by phase with the planner, observing every decision.
fn run_observed(
    product: &Product,
    planner: &Arc<Planner>,
    supply: Supply,
    seed: u64,
    threshold: Option<f64>,
) -> (Vec<Decision>, CellEnv) {
    let mut agent = Agent::new(seed);
    agent.settings.exploration.policy = Policy::Softmax;
    let names: Vec<String> = SCENARIO_2.map(String::from).to_vec();
    load_levels(&mut agent, &Levels::embedded(), &names).unwrap();
    assert_eq!(
        agent.settings.exploration.policy,
        Policy::EpsilonGreedy,
        "planner.soar sets the greedy policy"
    );
    assert_eq!(agent.settings.exploration.epsilon, 0.0);
    let config = CellConfig {
        supply,
        seed,
        feed: 3,
        distractors: if supply == Supply::Stochastic { 2 } else { 0 },
        ..CellConfig::default()
    };
    let link = PlannerLink {
        planner: planner.clone(),
        k: 5,
        threshold,
    };
    let mut env = CellEnv::with_planner(product.clone(), config, link);
    let mut out = Vec::new();
    for phase in 0..5 * 2000 {
        agent.step_phase_in(&mut env);
        match phase % 5 {
            2 => out.push(observe(&agent, &env)),
            4 if env.done() => break,
            _ => {}
        }
    }
    assert!(env.complete(), "{product:?} did not complete");
    (out, env)
}

fn prepared(product: &Product, criteria: &str) -> Arc<Planner> {
    Arc::new(Planner::new(product, &Criteria::builtin(criteria).unwrap()).unwrap())
}

fn built_set(d: &Decision) -> ComponentSet {
    ComponentSet::from_ids(d.built.iter().map(|&i| ComponentId(i as u32)))
}

/// The suggestions on the input link are the planner's answer for the cell's state, and
/// the operator the kernel selects places a best suggestion (the rank-1 one when it is the
/// only one at the best cost).
#[test]
fn suggestions_reach_the_input_link_and_the_choice_follows_the_best() {
    let mut clear_winners = 0;
    for name in ["plane-8", "slab-12", "stack-12"] {
        let product = model(name);
        let planner = prepared(&product, "scenario-2");
        for (supply, seed) in [(Supply::Deterministic, 1), (Supply::Stochastic, 2)] {
            let (decisions, env) = run_observed(&product, &planner, supply, seed, None);
            let mut placements = 0;
            for d in &decisions {
                let Some((op, comp)) = &d.chosen else {
                    continue;
                };
                if op != "build" && op != "request-human" {
                    continue;
                }
                placements += 1;
                // the planner's own answer for this state (one kind of part: supply never
                // constrains the plan)
                let mut q = Query::new(built_set(d), 5);
                q.last_agent = d.last;
                let plan = planner.suggest(&q).unwrap();
                let expect: Vec<(String, i64, f64, bool)> = plan
                    .suggestions
                    .iter()
                    .map(|s| (s.name.clone(), s.rank as i64, s.cost, s.manual))
                    .collect();
                let seen: Vec<(String, i64, f64, bool)> = d
                    .suggestions
                    .iter()
                    .map(|s| (s.component.clone(), s.rank, s.cost, s.manual))
                    .collect();
                assert_eq!(seen, expect, "{name} after {:?}", d.built);
                assert!(!seen.is_empty() && seen.len() <= 5);
                let best = d.suggestions[0].cost;
                for s in &d.suggestions {
                    assert_eq!(s.delta, s.cost - best);
                    let c = product.component(product.find(&s.component).unwrap());
                    assert_eq!(s.position, [c.min.x, c.min.y, c.min.z]);
                }
                let pick = d
                    .suggestions
                    .iter()
                    .find(|s| &s.component == comp)
                    .unwrap_or_else(|| panic!("{name}: {comp} chosen, not suggested: {d:?}"));
                assert_eq!(pick.delta, 0.0, "{name}: {comp} is not a best suggestion");
                assert_eq!(pick.manual, op == "request-human", "{name}: {d:?}");
                if d.suggestions.get(1).is_none_or(|s| s.delta > 0.0) {
                    clear_winners += 1;
                    assert_eq!(comp, &d.suggestions[0].component);
                }
            }
            assert_eq!(placements, product.len(), "{name}");
            // following the best suggestion all the way gives the fewest manual steps
            let optimum = planner
                .suggest(&Query::new(ComponentSet::new(), 1))
                .unwrap()
                .suggestions[0]
                .path
                .iter()
                .filter(|p| p.manual)
                .count();
            let manual = env.steps().iter().filter(|s| s.by == Actor::Human).count();
            assert_eq!(manual, optimum, "{name} {supply:?}");
        }
    }
    eprintln!("{clear_winners} decisions with one best suggestion");
    assert!(
        clear_winners > 10,
        "only {clear_winners} decisions had one best suggestion"
    );
}

/// Under the human-robot criteria manual placing above the first layer is forbidden: the
/// planner names those placements on the input link and the rules never choose them while
/// the planner has something else to suggest.
#[test]
fn placements_the_planner_rules_out_are_rejected() {
    let (mut ruled_out, mut rejected) = (0, 0);
    for name in ["slab-8", "block-12", "stack-12"] {
        let product = model(name);
        let planner = prepared(&product, "human-robot");
        let (decisions, _) = run_observed(&product, &planner, Supply::Deterministic, 3, None);
        for d in &decisions {
            let mut q = Query::new(built_set(d), 5);
            q.last_agent = d.last;
            let plan = planner.suggest(&q).unwrap();
            let mut expect: Vec<String> = if plan.suggestions.is_empty() {
                Vec::new()
            } else {
                planner
                    .infeasible_steps(&built_set(d), &plan)
                    .unwrap()
                    .iter()
                    .map(|c| product.component(*c).name.clone())
                    .collect()
            };
            expect.sort();
            assert_eq!(d.infeasible, expect, "{name} after {:?}", d.built);
            if let Some((_, comp)) = &d.chosen {
                assert!(!d.infeasible.contains(comp), "{name}: {comp} was ruled out");
            }
            ruled_out += d.infeasible.len();
            rejected += d.infeasible_rejections;
        }
    }
    eprintln!("{ruled_out} placements ruled out in all, {rejected} proposals rejected");
    assert!(ruled_out > 0, "no placement was ever ruled out");
    assert!(
        rejected > 0,
        "no proposal was ever rejected for the planner"
    );
}

/// With a threshold the rules reject suggestions costing more than it above the best; the
/// threshold is on the input link.
#[test]
fn threshold_rejects_suggestions_far_from_the_best() {
    let product = model("slab-12");
    let planner = prepared(&product, "scenario-2");
    let (with, _) = run_observed(&product, &planner, Supply::Deterministic, 1, Some(0.5));
    let far: usize = with
        .iter()
        .map(|d| d.suggestions.iter().filter(|s| s.delta > 0.5).count())
        .sum();
    assert!(far > 0, "no suggestion was ever far from the best");
    assert!(with.iter().all(|d| d.threshold == Some(0.5)));
    let rejected: usize = with.iter().map(|d| d.threshold_rejections).sum();
    eprintln!("{far} suggestions beyond the threshold, {rejected} rejections");
    assert!(rejected > 0);
    let (without, _) = run_observed(&product, &planner, Supply::Deterministic, 1, None);
    assert!(
        without
            .iter()
            .all(|d| d.threshold.is_none() && d.threshold_rejections == 0)
    );
}

/// `assemble` with the planner: the level is added, the report separates the planner's
/// time and counts its queries; without it nothing of the planner shows.
#[test]
fn assemble_reports_the_planner_apart() {
    let lv = Levels::embedded();
    let product = model("block-8");
    let mut o = AssembleOptions {
        levels: ["basic", "adjacency", "gripper"].map(String::from).to_vec(),
        ..AssembleOptions::default()
    };
    let (off, _) = assemble(&product, &lv, &o).unwrap();
    assert!(off.planner.is_none() && off.planner_seconds == 0.0);
    assert!(off.steps.iter().all(|s| s.suggested_rank.is_none()));
    o.planner = Some(PlannerChoice::default());
    let (on, _) = assemble(&product, &lv, &o).unwrap();
    assert_eq!(on.levels.last().map(String::as_str), Some("planner"));
    let p = on.planner.as_ref().unwrap();
    assert_eq!(p.criteria, "scenario-2");
    assert_eq!(p.k, 5);
    assert!(p.queries >= on.steps.len() as u64 - 1 && p.errors.is_empty());
    assert!(on.planner_seconds > 0.0 && on.kernel_seconds > 0.0);
    assert_eq!(p.followed_best, on.steps.len());
    // an explicit criteria file wins over the levels file's choice
    o.planner = Some(PlannerChoice {
        criteria: Some(CriteriaSource::Builtin("scenario-1".into())),
        ..PlannerChoice::default()
    });
    let (s1, _) = assemble(&product, &lv, &o).unwrap();
    assert_eq!(s1.planner.unwrap().criteria, "scenario-1");
}

/// Paper 1's effect on small models of types 2–4: every run completes, and with the planner
/// the cell needs exactly the fewest manual steps any valid sequence needs, never more than
/// without it.
#[test]
fn planner_effect_reaches_the_optimum() {
    let opts = EffectOptions {
        types: vec![ModelType::Slab, ModelType::Block, ModelType::Stack],
        sizes: vec![4, 8, 12],
        seeds: vec![1, 2],
        ..EffectOptions::default()
    };
    let rows = planner_effect(&Levels::embedded(), &opts).unwrap();
    assert_eq!(rows.len(), 9);
    let mut fewer = 0;
    for r in &rows {
        assert_eq!(r.runs, 4);
        assert_eq!((r.off.complete, r.on.complete), (4, 4), "{}", r.model);
        assert_eq!((r.off.refused, r.on.refused), (0, 0), "{}", r.model);
        let optimum = r.optimum.expect("exact tables for small models") as f64;
        assert_eq!(r.on.manual_mean, optimum, "{}", r.model);
        assert!(r.off.manual_mean >= optimum, "{}", r.model);
        if r.off.manual_mean > r.on.manual_mean {
            fewer += 1;
        }
    }
    assert!(fewer >= 4, "the planner helped in only {fewer} of 9 models");
}

/// The planner's availability follows the parts at hand: with two kinds of part and one
/// part in reach, the first suggestions use what is there.
#[test]
fn availability_reaches_the_planner() {
    let mut comps = model("plane-4").components().to_vec();
    comps[3].kind = "plate".into();
    let product = Product::new("mixed-4", comps).unwrap();
    let planner = prepared(&product, "scenario-1");
    let q = Query {
        built: ComponentSet::new(),
        available: Availability::Kinds(vec![("plate".into(), 1)]),
        k: 5,
        last_agent: None,
    };
    let plan = planner.suggest(&q).unwrap();
    assert_eq!(plan.suggestions[0].name, "c4");
    let config = CellConfig {
        feed: 1,
        ..CellConfig::default()
    };
    let link = PlannerLink {
        planner,
        k: 5,
        threshold: None,
    };
    let mut agent = Agent::new(1);
    load_levels(
        &mut agent,
        &Levels::embedded(),
        &SCENARIO_2.map(String::from),
    )
    .unwrap();
    let mut env = CellEnv::with_planner(product.clone(), config, link);
    env.input(&mut agent);
    let d = observe(&agent, &env);
    // deterministic supply brings the cubes first: one cube in reach, so the planner puts
    // the cubes first and c4 (the plate) last
    assert!(!d.suggestions.is_empty());
    assert_ne!(d.suggestions[0].component, "c4", "{d:?}");
}

/// The levels file picks the planner's criteria: the entry naming the most chosen levels;
/// an entry naming an unknown level is an error with the file and the name.
#[test]
fn levels_file_chooses_the_criteria() {
    let lv = Levels::embedded();
    let pick = |names: &[&str]| {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        lv.criteria_for(&names)
    };
    let b = |n: &str| Some(CriteriaSource::Builtin(n.into()));
    assert_eq!(pick(&["basic"]), b("basic"));
    assert_eq!(pick(&["basic", "gripper"]), b("basic"));
    assert_eq!(pick(&["basic", "adjacency", "planner"]), b("scenario-1"));
    assert_eq!(
        pick(&["basic", "adjacency", "gripper", "mtm"]),
        b("scenario-2")
    );
    assert_eq!(pick(&["mtm"]), None);
    let dir = std::env::temp_dir().join(format!("cognicell-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("levels.toml");
    std::fs::write(
        &file,
        "[[level]]\nname = \"basic\"\nfiles = [\"basic.soar\"]\n\n[[criteria]]\nwhen = [\"basic\", \"wings\"]\ncriteria = \"mine.toml\"\n",
    )
    .unwrap();
    let e = Levels::from_file(&file).unwrap_err().to_string();
    assert!(e.contains("levels.toml") && e.contains("`wings`"), "{e}");
    std::fs::write(
        &file,
        "[[level]]\nname = \"basic\"\nfiles = [\"basic.soar\"]\n\n[[criteria]]\nwhen = [\"basic\"]\ncriteria = \"mine.toml\"\n",
    )
    .unwrap();
    let own = Levels::from_file(&file).unwrap();
    assert_eq!(
        own.criteria_for(&["basic".to_string()]),
        Some(CriteriaSource::File(dir.join("mine.toml")))
    );
    assert!(own.planner_level().is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}
