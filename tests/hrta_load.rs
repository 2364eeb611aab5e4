//! Bad workplace files get errors that name the file, line, column and field and say what
//! was expected (golden messages), and good ones load: a work description may name a
//! separate layout file.

use cognicell::hrta::load::{parse, parse_with};
use std::path::Path;

const BASE: &str = r#"[workplace]
name = "small"
cycle_time_s = 60.0

[area]
min = [-5.0, -5.0]
max = [5.0, 5.0]

[line]
direction = [1.0, 0.0]
speed_m_s = 0.1

[[cars]]
id = "car"
origin = [0.0, 0.0]
outline = [[-2.0, -1.0], [2.0, -1.0], [2.0, 1.0], [-2.0, 1.0]]

[[containers]]
id = "shelf"
center = [0.0, -3.0]
size = [1.0, 0.5]
holds = ["wrench"]

[[tools]]
id = "wrench"

[[mounts]]
id = "m"
at = [1.0, -1.0]

[[agents]]
id = "w"
kind = "worker"
start = [-3.0, -2.0]
speed_m_s = 1.0
radius_m = 0.25
reaction_m = 0.4

[[tasks]]
name = "one"
mount = "m"
  [[tasks.skills]]
  name = "Pick"
  category = "pick"
  object = "wrench"
  mtm = "AA2"
  [[tasks.skills]]
  name = "Use"
  category = "handle"
  object = "wrench"
  time_s = 3.0

[[tasks]]
name = "two"
mount = "m"
after = [1]
  [[tasks.skills]]
  name = "Look"
  category = "check"
  mtm = "VA"
"#;

fn error_of(text: &str) -> String {
    match parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

fn with(from: &str, to: &str) -> String {
    assert!(
        BASE.contains(from),
        "test setup: `{from}` not in the base file"
    );
    BASE.replacen(from, to, 1)
}

#[test]
fn the_base_file_loads() {
    let wp = parse(BASE, Path::new("ok.toml")).unwrap();
    assert_eq!(wp.tasks.len(), 2);
    assert_eq!(wp.tasks[1].after, vec![0]);
    assert!((wp.tasks[0].skills[0].time_s[0] - 35.0 * 0.036).abs() < 1e-12);
}

#[test]
fn errors_name_file_line_column_and_field() {
    let cases = [
        ("syntax", with("name = \"small\"", "name = \"small")),
        ("unknown_field", with("speed_m_s = 1.0", "spead_m_s = 1.0")),
        (
            "wrong_type",
            with("cycle_time_s = 60.0", "cycle_time_s = \"60\""),
        ),
        (
            "unknown_category",
            with("category = \"check\"", "category = \"inspect\""),
        ),
        (
            "unknown_object",
            with("object = \"wrench\"\n  mtm", "object = \"spanner\"\n  mtm"),
        ),
        (
            "unknown_mount",
            with("mount = \"m\"\nafter", "mount = \"roof\"\nafter"),
        ),
        (
            "negative_speed",
            with("speed_m_s = 1.0", "speed_m_s = -1.0"),
        ),
        (
            "precedence_cycle",
            with(
                "name = \"one\"\nmount = \"m\"",
                "name = \"one\"\nmount = \"m\"\nafter = [2]",
            ),
        ),
        (
            "not_convex",
            with("[2.0, 1.0], [-2.0, 1.0]]", "[0.0, -0.5], [-2.0, 1.0]]"),
        ),
        (
            "duplicate_id",
            with("[[tools]]\nid = \"wrench\"", "[[tools]]\nid = \"shelf\""),
        ),
        ("unknown_mtm", with("mtm = \"AA2\"", "mtm = \"QQ2\"")),
        ("mtm_not_ascii", with("mtm = \"AA2\"", "mtm = \"Aé\"")),
        (
            "too_many_steps",
            format!("{BASE}\n[simulation]\ndt_s = 1e-9\n"),
        ),
        ("mtm_without_class", with("mtm = \"AA2\"", "mtm = \"AA\"")),
        (
            "mtm_and_time",
            with("time_s = 3.0", "time_s = 3.0\n  mtm = \"AA1\""),
        ),
        ("tool_nowhere", with("holds = [\"wrench\"]", "holds = []")),
        (
            "reach_below_radius",
            with("reaction_m = 0.4", "reaction_m = 0.4\nreach_m = 0.2"),
        ),
        ("after_missing_task", with("after = [1]", "after = [7]")),
        (
            "allocation_refused",
            format!("{BASE}\n[allocation]\nw = [2, 1]\n"),
        ),
        (
            "allocation_unknown_agent",
            format!("{BASE}\n[allocation]\nrobot = [1, 2]\n"),
        ),
        ("layout_twice", format!("layout = \"nowhere.toml\"\n{BASE}")),
        ("layout_missing", {
            let meta = &BASE[..BASE.find("[area]").unwrap()];
            let tasks = &BASE[BASE.find("[[tasks]]").unwrap()..];
            format!("layout = \"nowhere.toml\"\n{meta}{tasks}")
        }),
    ];
    let mut out = String::new();
    for (name, text) in &cases {
        out.push_str(&format!("{name}:\n  {}\n", error_of(text)));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn a_work_description_can_name_its_layout_file() {
    let split = BASE.find("[[tasks]]").unwrap();
    let (head, tasks) = BASE.split_at(split);
    let (meta, layout) = head.split_at(head.find("[area]").unwrap());
    let work = format!("layout = \"cell.toml\"\n{meta}{tasks}");
    let read = |p: &Path| {
        assert_eq!(p, Path::new("dir/cell.toml"));
        Ok(layout.to_string())
    };
    let wp = parse_with(&work, Path::new("dir/work.toml"), &read).unwrap();
    assert_eq!(wp.agents.len(), 1);
    assert_eq!(wp.tasks.len(), 2);
    // A layout error points into the layout file.
    let bad_layout = layout.replace("radius_m = 0.25", "radius_m = 0.0");
    let read_bad = |_: &Path| Ok(bad_layout.clone());
    let err = parse_with(&work, Path::new("dir/work.toml"), &read_bad)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("dir/cell.toml:"), "{err}");
    assert!(err.contains("agents[1].radius_m"), "{err}");
    // Layout sections may not be given twice.
    let twice = format!("layout = \"cell.toml\"\n{head}{tasks}");
    let err = parse_with(&twice, Path::new("dir/work.toml"), &read)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("although `layout` names a layout file"),
        "{err}"
    );
}

#[test]
fn robot_times_default_to_the_workers_and_can_be_overridden() {
    let text = with(
        "time_s = 3.0",
        "time_s = 3.0\n  repetitions = 2\n  robot_time_s = 2.5",
    );
    let text = text.replacen(
        "mtm = \"VA\"",
        "mtm = \"VA\"\n  robot_mtm = [\"VA\", \"VA\"]",
        1,
    );
    let wp = parse(&text, Path::new("ok.toml")).unwrap();
    let pick = &wp.tasks[0].skills[0];
    assert_eq!(pick.time_s[0], pick.time_s[1], "equal by default");
    assert_eq!(
        wp.tasks[0].skills[1].time_s,
        [6.0, 5.0],
        "repetitions apply to both"
    );
    let look = &wp.tasks[1].skills[0];
    assert!((look.time_s[1] - 2.0 * look.time_s[0]).abs() < 1e-12);
    let capable = with("mtm = \"VA\"", "mtm = \"VA\"\n  robot = false");
    let wp = parse(&capable, Path::new("ok.toml")).unwrap();
    assert!(wp.tasks[0].robot_ok && !wp.tasks[1].robot_ok);
}
