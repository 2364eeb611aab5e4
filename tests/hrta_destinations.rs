//! Paper 2's Table 2 (and its extension to walk, screw, check, wait): where a skill sends its
//! agent, one test per category × object kind, observed in a simulated run — the goal the
//! agent was sent to when the skill started, and that the run finished.

use cognicell::hrta::geom::Vec2;
use cognicell::hrta::load::parse;
use cognicell::hrta::report::Report;
use cognicell::hrta::{EndReason, Weights};
use std::path::Path;

/// A small static workplace: a car that does not move, a shelf holding a wrench, bolts and
/// a compartment with nuts, and a crate (a movable container) holding pins.
fn workplace(skills: &str) -> String {
    format!(
        r#"
[workplace]
name = "table 2"
cycle_time_s = 60.0
[area]
min = [-10.0, -10.0]
max = [10.0, 10.0]
[line]
direction = [1.0, 0.0]
speed_m_s = 0.0
[[cars]]
id = "car"
origin = [0.0, 0.0]
outline = [[-2.0, -1.0], [2.0, -1.0], [2.0, 1.0], [-2.0, 1.0]]
[[containers]]
id = "shelf"
center = [0.0, -4.0]
size = [1.0, 0.6]
access = [0.0, 0.8]
holds = ["wrench", "bolt", "box"]
[[containers]]
id = "box"
holds = ["nut"]
[[containers]]
id = "crate"
center = [4.0, -4.0]
size = [0.6, 0.6]
access = [0.0, 0.7]
holds = ["pin"]
[[tools]]
id = "wrench"
[[parts]]
id = "bolt"
[[parts]]
id = "nut"
[[parts]]
id = "pin"
[[mounts]]
id = "m"
at = [1.0, -0.9]
stand = [1.0, -1.6]
[[agents]]
id = "w"
kind = "worker"
start = [-4.0, -3.0]
speed_m_s = 1.0
radius_m = 0.25
reaction_m = 0.3
[[tasks]]
name = "probe"
mount = "m"
{skills}
"#
    )
}

fn skill(category: &str, object: Option<&str>) -> String {
    let obj = object.map_or(String::new(), |o| format!("object = \"{o}\"\n"));
    format!(
        "[[tasks.skills]]\nname = \"{category} {}\"\ncategory = \"{category}\"\n{obj}time_s = 0.5\n",
        object.unwrap_or("-")
    )
}

const SHELF: Vec2 = Vec2::new(0.0, -3.2);
const CRATE: Vec2 = Vec2::new(4.0, -3.3);
const MOUNT: Vec2 = Vec2::new(1.0, -1.6);
const START: Vec2 = Vec2::new(-4.0, -3.0);

/// Simulate the task made of `skills` and return the goal of each skill in order.
fn goals(skills: &[String]) -> Vec<Vec2> {
    let text = workplace(&skills.concat());
    let wp = parse(&text, Path::new("table2.toml")).unwrap_or_else(|e| panic!("{e}"));
    let alloc = cognicell::hrta::Allocation::all_to(&wp, 0);
    alloc.check(&wp).unwrap();
    let report = Report::simulate(&wp, &alloc, &Weights::default());
    assert_eq!(
        report.outcome.end,
        EndReason::Finished,
        "{}",
        report.to_text()
    );
    // One plan per skill start, then one for the return to the initial position.
    assert_eq!(report.trace.plans.len(), skills.len() + 1);
    report.trace.plans[..skills.len()]
        .iter()
        .map(|p| p.goal)
        .collect()
}

fn assert_near(got: Vec2, want: Vec2, what: &str) {
    assert!(
        (got - want).norm() < 1e-6,
        "{what}: went to {got:?}, expected {want:?}"
    );
}

#[test]
fn pick_tool_goes_to_the_container_holding_it() {
    assert_near(
        goals(&[skill("pick", Some("wrench"))])[0],
        SHELF,
        "pick tool",
    );
}

#[test]
fn pick_part_goes_to_the_container_holding_it() {
    assert_near(goals(&[skill("pick", Some("bolt"))])[0], SHELF, "pick part");
}

#[test]
fn pick_part_in_a_compartment_is_found_recursively() {
    assert_near(
        goals(&[skill("pick", Some("nut"))])[0],
        SHELF,
        "pick nested part",
    );
}

#[test]
fn pick_container_goes_to_the_container() {
    assert_near(
        goals(&[skill("pick", Some("crate"))])[0],
        CRATE,
        "pick container",
    );
}

#[test]
fn place_tool_goes_back_to_its_container() {
    let g = goals(&[
        skill("pick", Some("wrench")),
        skill("walk", None),
        skill("place", Some("wrench")),
    ]);
    assert_near(g[1], MOUNT, "walk");
    assert_near(g[2], SHELF, "place tool");
}

#[test]
fn place_part_goes_to_the_mounting_location() {
    let g = goals(&[skill("pick", Some("bolt")), skill("place", Some("bolt"))]);
    assert_near(g[1], MOUNT, "place part");
}

#[test]
fn place_container_goes_to_its_initial_position() {
    let g = goals(&[
        skill("pick", Some("crate")),
        skill("walk", None),
        skill("place", Some("crate")),
    ]);
    assert_near(g[2], CRATE, "place container");
}

#[test]
fn handle_tool_goes_to_the_mounting_location() {
    let g = goals(&[
        skill("pick", Some("wrench")),
        skill("handle", Some("wrench")),
    ]);
    assert_near(g[1], MOUNT, "handle tool");
}

#[test]
fn handle_part_goes_to_the_mounting_location() {
    let g = goals(&[skill("pick", Some("bolt")), skill("handle", Some("bolt"))]);
    assert_near(g[1], MOUNT, "handle part");
}

#[test]
fn handle_container_goes_to_the_mounting_location_and_leaves_it_there() {
    let g = goals(&[
        skill("pick", Some("crate")),
        skill("handle", Some("crate")),
        skill("pick", Some("pin")),
    ]);
    assert_near(g[1], MOUNT, "handle container");
    // The crate is now coupled to the car next to the mount: its pins are picked there, not
    // at the crate's initial place.
    assert!((g[2] - MOUNT).norm() < 0.8, "pins picked at {:?}", g[2]);
}

#[test]
fn walk_to_tool_part_or_container_goes_to_its_container() {
    assert_near(
        goals(&[skill("walk", Some("wrench"))])[0],
        SHELF,
        "walk tool",
    );
    assert_near(goals(&[skill("walk", Some("bolt"))])[0], SHELF, "walk part");
    assert_near(
        goals(&[skill("walk", Some("crate"))])[0],
        CRATE,
        "walk container",
    );
}

#[test]
fn walk_without_object_goes_to_the_mounting_location() {
    assert_near(goals(&[skill("walk", None)])[0], MOUNT, "walk");
}

#[test]
fn screw_and_check_happen_at_the_mounting_location() {
    assert_near(goals(&[skill("screw", None)])[0], MOUNT, "screw");
    assert_near(
        goals(&[skill("check", Some("bolt"))])[0],
        MOUNT,
        "check part",
    );
}

#[test]
fn wait_stays_where_the_agent_is() {
    assert_near(goals(&[skill("wait", None)])[0], START, "wait at start");
    let g = goals(&[skill("walk", None), skill("wait", Some("wrench"))]);
    assert!(
        (g[1] - MOUNT).norm() <= 0.05 + 1e-9,
        "wait after walking: {:?}",
        g[1]
    );
}

#[test]
fn pick_or_place_without_object_is_refused_with_its_location() {
    for cat in ["pick", "place"] {
        let text = workplace(&skill(cat, None));
        let err = parse(&text, Path::new("t2.toml")).unwrap_err().to_string();
        assert!(
            err.contains("t2.toml:") && err.contains("tasks[1].skills[1].category"),
            "{err}"
        );
        assert!(err.contains("needs an `object`"), "{err}");
    }
}

#[test]
fn placing_what_was_never_picked_is_refused() {
    let text = workplace(&skill("place", Some("wrench")));
    let err = parse(&text, Path::new("t2.toml")).unwrap_err().to_string();
    assert!(err.contains("no earlier skill of this task picks"), "{err}");
}
