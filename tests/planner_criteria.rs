//! Criteria files: the built-in knowledge levels parse, bad files are rejected with file,
//! line and field, and criteria change the planner's choices as specified.

use cognicell::cell::{ComponentId, ModelSpec};
use cognicell::planner::{
    Agent, ComponentSet, Criteria, CriteriaError, CriterionKind, Mode, Planner, Query,
};

#[test]
fn builtin_levels_parse() {
    for name in Criteria::builtin_names() {
        let c = Criteria::builtin(name).unwrap();
        assert_eq!(c.name, name);
        assert!(!c.description.is_empty(), "{name} explains itself");
    }
    let s2 = Criteria::builtin("scenario-2").unwrap();
    assert!(s2.gripper_rule);
    assert_eq!(s2.criteria.len(), 2);
    assert_eq!(
        (
            s2.criteria[1].kind,
            s2.criteria[1].mode,
            s2.criteria[1].cost
        ),
        (CriterionKind::ManualStep, Mode::Soft, 10.0)
    );
    assert!(matches!(
        Criteria::builtin("nope"),
        Err(CriteriaError::UnknownBuiltin { .. })
    ));
}

fn err(text: &str) -> (usize, String, String) {
    match Criteria::from_toml(text, "c.toml").unwrap_err() {
        CriteriaError::Invalid {
            line,
            field,
            message,
            ..
        } => (line, field, message),
        CriteriaError::Syntax { line, message, .. } => (line, "syntax".into(), message),
        e => panic!("unexpected {e}"),
    }
}

#[test]
fn bad_files_name_line_and_field() {
    let base = "name = \"x\"\nbasic_cost = 1.0\ngripper_rule = false\n\n[[criterion]]\nkind = \"adjacency\"\n";
    let (line, field, msg) = err(&format!("{base}mode = \"hard\"\ncost = 2.0\n"));
    assert_eq!((line, field.as_str()), (8, "criterion[0].cost"));
    assert!(msg.contains("no cost"), "{msg}");
    let (line, field, msg) = err(&format!("{base}mode = \"soft\"\n"));
    assert_eq!((line, field.as_str()), (6, "criterion[0].kind"));
    assert!(msg.contains("needs a `cost`"), "{msg}");
    let (line, field, _) = err("basic_cost = -1.0\n");
    assert_eq!((line, field.as_str()), (1, "basic_cost"));
    let (line, _, msg) = err("[[criterion]]\nkind = \"teleport\"\nmode = \"soft\"\ncost = 1.0\n");
    assert_eq!(line, 2);
    assert!(msg.contains("teleport") || msg.contains("variant"), "{msg}");
    let (line, field, msg) = err("[[criterion]]\nkind = \"manual-step\"\ncost = 1.0\n");
    assert_eq!((line, field.as_str()), (2, "criterion[0].kind"));
    assert!(msg.contains("gripper_rule"), "{msg}");
    let (line, field, _) =
        err("gripper_rule = true\n[[criterion]]\nkind = \"changeover\"\nmode = \"hard\"\n");
    assert_eq!((line, field.as_str()), (4, "criterion[0].mode"));
    let (_, field, msg) =
        err("gripper_rule = true\n[[criterion]]\nkind = \"dangerous\"\nmode = \"hard\"\n");
    assert_eq!(field, "criterion[0].kind");
    assert!(msg.contains("min_z"), "{msg}");
    let (line, field, _) = err("[[criterion]]\nkind = \"adjacency\"\ncost = 0.0001\n");
    assert_eq!((line, field.as_str()), (3, "criterion[0].cost"));
    let (line, _, msg) = err("basic_cost = 1.0\ncolour = \"red\"\n");
    assert_eq!(line, 2);
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn unknown_component_in_a_selector_is_an_error() {
    let c = Criteria::from_toml(
        "gripper_rule = true\n[[criterion]]\nkind = \"dangerous\"\nmode = \"hard\"\ncomponents = [\"c99\"]\n",
        "d.toml",
    )
    .unwrap();
    let p = "plane-4".parse::<ModelSpec>().unwrap().generate();
    let e = Planner::new(&p, &c).err().unwrap();
    assert!(e.to_string().contains("c99"), "{e}");
}

#[test]
fn changeovers_move_manual_steps_together() {
    // plane-24 is large; a 3x3 plane shows the effect: with a changeover cost the manual
    // steps of the best continuation are consecutive
    let p = "plane-9".parse::<ModelSpec>().unwrap().generate();
    let plan = Planner::new(&p, &Criteria::builtin("human-robot").unwrap())
        .unwrap()
        .suggest(&Query::new(ComponentSet::new(), 1))
        .unwrap();
    let agents: Vec<bool> = plan.suggestions[0].path.iter().map(|s| s.manual).collect();
    let switches = agents.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(switches, 1, "robot first, then the human once: {agents:?}");
    assert!(!agents[0] && *agents.last().unwrap());
}

#[test]
fn hard_adjacency_removes_detached_first_steps_and_soft_costs_add_up() {
    let p = "plane-9".parse::<ModelSpec>().unwrap().generate();
    let planner = Planner::new(&p, &Criteria::builtin("scenario-1").unwrap()).unwrap();
    let built = ComponentSet::from_ids([ComponentId(0)]);
    let plan = planner.suggest(&Query::new(built.clone(), 9)).unwrap();
    let firsts: Vec<&str> = plan.suggestions.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(firsts, ["c2", "c4"], "only the neighbours of c1");
    assert!(planner.rate_step(&built, ComponentId(8), None).is_none());
    let strategies = Planner::new(&p, &Criteria::builtin("strategies").unwrap()).unwrap();
    let r = strategies
        .rate_step(&built, ComponentId(8), Some(Agent::Robot))
        .unwrap();
    assert_eq!(
        (r.cost, r.agent),
        (1.0 + 2.0, Agent::Robot),
        "basic + stay-adjacent"
    );
}

#[test]
fn dangerous_manual_steps_are_never_planned() {
    // slab-5: four cubes in a 2x2 square, the fifth on c1; it never needs the human
    let p = "slab-5".parse::<ModelSpec>().unwrap().generate();
    let planner = Planner::new(&p, &Criteria::builtin("human-robot").unwrap()).unwrap();
    let plan = planner
        .suggest(&Query::new(ComponentSet::new(), 4))
        .unwrap();
    assert_eq!(plan.suggestions.len(), 4);
    assert!(plan.suggestions.iter().all(|s| s.final_progress == 5));
    // block-8: two 2x2 layers. The last cube of the top layer always has placed
    // neighbours along x and y, so it needs the human, which is forbidden up there:
    // every continuation ends one cube short, and the planner says so.
    let p = "block-8".parse::<ModelSpec>().unwrap().generate();
    let planner = Planner::new(&p, &Criteria::builtin("human-robot").unwrap()).unwrap();
    let plan = planner
        .suggest(&Query::new(ComponentSet::new(), 4))
        .unwrap();
    assert_eq!(plan.suggestions.len(), 4);
    for s in &plan.suggestions {
        assert_eq!(
            (s.progress, s.final_progress, s.path.len()),
            (7, 7, 7),
            "{}",
            s.name
        );
        assert!(!s.path.iter().any(|x| x.component.index() >= 4 && x.manual));
    }
}
