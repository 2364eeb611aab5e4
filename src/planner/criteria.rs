//! Planning criteria per knowledge level, read from TOML files (`rules/criteria/*.toml`).
//!
//! A criteria file fixes the basic cost C_b of a step, whether the two-finger gripper rule
//! decides who places a component (robot, or the human for a manual step), and a list of
//! criteria. Each criterion has a condition on the step (the state before and after it, the
//! component and its neighbours) and is either *soft* (adds its cost when the condition
//! holds) or *hard* (removes the step from the graph):
//!
//! | kind | the condition holds when | modes |
//! |---|---|---|
//! | `manual-step` | the gripper rule forces the human to place the component | soft, hard |
//! | `changeover` | the agent differs from the previous step's (robot↔human) | soft |
//! | `adjacency` | something is placed but nothing placed touches the component | soft, hard |
//! | `dangerous` | a manual step places a selected component (`components`, `kinds`, `min_z`) | soft, hard |
//! | `lower-layer-first` | a component lower than this one is still missing | soft, hard |
//!
//! ```toml
//! name = "scenario-2"
//! basic_cost = 1.0
//! gripper_rule = true
//!
//! [[criterion]]
//! kind = "adjacency"
//! mode = "hard"
//!
//! [[criterion]]
//! kind = "manual-step"
//! mode = "soft"
//! cost = 10.0
//! ```
//! Costs are decimal numbers with at most three decimals (the planner computes in
//! thousandths, exactly).

use crate::cell::file::line_col;
use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

/// The built-in criteria files, by name (the files in `rules/criteria/`).
const BUILTIN: &[(&str, &str)] = &[
    ("basic", include_str!("../../rules/criteria/basic.toml")),
    (
        "scenario-1",
        include_str!("../../rules/criteria/scenario-1.toml"),
    ),
    (
        "scenario-2",
        include_str!("../../rules/criteria/scenario-2.toml"),
    ),
    (
        "human-robot",
        include_str!("../../rules/criteria/human-robot.toml"),
    ),
    (
        "strategies",
        include_str!("../../rules/criteria/strategies.toml"),
    ),
];

/// The largest cost accepted for one criterion or the basic cost.
pub const MAX_COST: f64 = 1e6;

/// What a criterion tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriterionKind {
    /// The gripper rule forces a manual step (needs `gripper_rule = true`).
    ManualStep,
    /// The agent changes between consecutive steps (needs `gripper_rule = true`; soft only).
    Changeover,
    /// After the first step, the component touches nothing placed.
    Adjacency,
    /// A manual step places a selected component (needs `gripper_rule = true`).
    Dangerous,
    /// A component lower than this one (smaller z) is not placed yet.
    LowerLayerFirst,
}

impl fmt::Display for CriterionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CriterionKind::ManualStep => "manual-step",
            CriterionKind::Changeover => "changeover",
            CriterionKind::Adjacency => "adjacency",
            CriterionKind::Dangerous => "dangerous",
            CriterionKind::LowerLayerFirst => "lower-layer-first",
        })
    }
}

/// Whether a violated criterion costs or forbids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Adds its cost to the step.
    Soft,
    /// Removes the step.
    Hard,
}

/// Which components a `dangerous` criterion is about (any of the lists matches).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Selector {
    /// Component names.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<String>,
    /// Component kinds.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kinds: Vec<String>,
    /// Components whose lowest z is at least this (placing high up is dangerous by hand).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_z: Option<f64>,
}

impl Selector {
    /// Whether nothing is selected by construction.
    pub fn is_empty(&self) -> bool {
        self.components.is_empty() && self.kinds.is_empty() && self.min_z.is_none()
    }
}

/// One planning criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    /// A label for reports (defaults to the kind).
    pub name: String,
    /// What is tested.
    pub kind: CriterionKind,
    /// Soft or hard.
    pub mode: Mode,
    /// Cost added when a soft criterion's condition holds (0 for hard ones).
    pub cost: f64,
    /// The components a `dangerous` criterion is about.
    pub selector: Selector,
}

/// The planning criteria of one knowledge level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    /// The level's name.
    pub name: String,
    /// What the level is for.
    pub description: String,
    /// The basic cost C_b of every step.
    pub basic_cost: f64,
    /// Whether the two-finger gripper rule assigns steps to the human operator.
    pub gripper_rule: bool,
    /// The criteria, in file order.
    pub criteria: Vec<Criterion>,
}

impl Default for Criteria {
    /// Basic knowledge only: every supported step costs 1, the robot does everything.
    fn default() -> Self {
        Criteria {
            name: "basic".into(),
            description: "basic knowledge: a component needs its bottom neighbours".into(),
            basic_cost: 1.0,
            gripper_rule: false,
            criteria: Vec::new(),
        }
    }
}

/// Why a criteria file was rejected.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CriteriaError {
    /// Not TOML, an unknown field or kind, or a wrong type.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field has a value that does not make sense.
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line of the field (or of its criterion).
        line: usize,
        /// The field path, e.g. `criterion[2].mode`.
        field: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// No built-in criteria file has this name.
    #[error("no built-in criteria `{name}` (available: {available})")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names there are.
        available: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CriterionDoc {
    name: Option<String>,
    kind: CriterionKind,
    mode: Option<Mode>,
    cost: Option<f64>,
    #[serde(default)]
    components: Vec<String>,
    #[serde(default)]
    kinds: Vec<String>,
    min_z: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CriteriaDoc {
    name: Option<String>,
    #[serde(default)]
    description: String,
    basic_cost: Option<f64>,
    #[serde(default)]
    gripper_rule: bool,
    #[serde(default)]
    criterion: Vec<CriterionDoc>,
}

/// Line of a top-level key, or of `criterion[index].field` (falling back to the table).
fn field_line(text: &str, index: Option<usize>, field: &str) -> usize {
    let Ok(doc) = toml::de::DeTable::parse(text) else {
        return 1;
    };
    let root = doc.get_ref();
    let span = match index {
        None => root.get(field).map(|v| v.span()),
        Some(i) => root
            .get("criterion")
            .and_then(|c| c.get_ref().get(i))
            .map(|t| {
                t.get_ref()
                    .as_table()
                    .and_then(|tab| tab.get(field))
                    .map_or(t.span(), |v| v.span())
            }),
    };
    span.map_or(1, |s| line_col(text, s.start).0)
}

/// Whether a cost is a decimal with at most three decimals, in [0, MAX_COST].
fn valid_cost(c: f64) -> bool {
    c.is_finite()
        && (0.0..=MAX_COST).contains(&c)
        && ((c * 1000.0).round() - c * 1000.0).abs() < 1e-6
}

impl Criteria {
    /// Read criteria from TOML text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Criteria, CriteriaError> {
        let doc: CriteriaDoc = toml::from_str(text).map_err(|e| {
            let (line, column) = line_col(text, e.span().map_or(0, |s| s.start));
            CriteriaError::Syntax {
                file: file.to_string(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        let invalid = |index: Option<usize>, field: &str, message: String| {
            let path = match index {
                Some(i) => format!("criterion[{i}].{field}"),
                None => field.to_string(),
            };
            CriteriaError::Invalid {
                file: file.to_string(),
                line: field_line(text, index, field),
                field: path,
                message,
            }
        };
        let basic_cost = doc.basic_cost.unwrap_or(1.0);
        if !valid_cost(basic_cost) {
            return Err(invalid(None, "basic_cost", cost_expectation(basic_cost)));
        }
        let mut criteria = Vec::with_capacity(doc.criterion.len());
        for (i, c) in doc.criterion.into_iter().enumerate() {
            criteria.push(check_criterion(i, c, doc.gripper_rule, &invalid)?);
        }
        Ok(Criteria {
            name: doc.name.unwrap_or_else(|| {
                std::path::Path::new(file)
                    .file_stem()
                    .map_or_else(|| "criteria".into(), |s| s.to_string_lossy().into_owned())
            }),
            description: doc.description,
            basic_cost,
            gripper_rule: doc.gripper_rule,
            criteria,
        })
    }

    /// Read a criteria file.
    pub fn load(path: &std::path::Path) -> Result<Criteria, CriteriaError> {
        let file = path.display().to_string();
        let text = crate::input::read_to_string(path).map_err(|e| CriteriaError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Criteria::from_toml(&text, &file)
    }

    /// A built-in knowledge level: `basic`, `scenario-1` (adjacency), `scenario-2`
    /// (adjacency and the gripper rule), `human-robot`, `strategies`.
    pub fn builtin(name: &str) -> Result<Criteria, CriteriaError> {
        match BUILTIN.iter().find(|(n, _)| *n == name) {
            Some((n, text)) => Criteria::from_toml(text, &format!("rules/criteria/{n}.toml")),
            None => Err(CriteriaError::UnknownBuiltin {
                name: name.to_string(),
                available: Criteria::builtin_names().join(", "),
            }),
        }
    }

    /// The names of the built-in criteria files.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// The text of a built-in criteria file.
    pub fn builtin_text(name: &str) -> Option<&'static str> {
        BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// Whether any criterion is hard (so that some states may become dead ends).
    pub fn has_hard(&self) -> bool {
        self.criteria.iter().any(|c| c.mode == Mode::Hard)
    }
}

fn cost_expectation(c: f64) -> String {
    format!("cost {c} must be a number from 0 to {MAX_COST} with at most three decimals")
}

fn check_criterion(
    i: usize,
    c: CriterionDoc,
    gripper_rule: bool,
    invalid: &dyn Fn(Option<usize>, &str, String) -> CriteriaError,
) -> Result<Criterion, CriteriaError> {
    let mode = c.mode.unwrap_or(Mode::Soft);
    let needs_gripper = matches!(
        c.kind,
        CriterionKind::ManualStep | CriterionKind::Changeover | CriterionKind::Dangerous
    );
    if needs_gripper && !gripper_rule {
        return Err(invalid(
            Some(i),
            "kind",
            format!(
                "`{}` needs `gripper_rule = true` (the gripper rule decides who places)",
                c.kind
            ),
        ));
    }
    if c.kind == CriterionKind::Changeover && mode == Mode::Hard {
        return Err(invalid(
            Some(i),
            "mode",
            "a changeover can only be soft".into(),
        ));
    }
    let cost = match (mode, c.cost) {
        (Mode::Soft, None) => {
            return Err(invalid(
                Some(i),
                "kind",
                "a soft criterion needs a `cost`".into(),
            ));
        }
        (Mode::Soft, Some(cost)) if !valid_cost(cost) => {
            return Err(invalid(Some(i), "cost", cost_expectation(cost)));
        }
        (Mode::Soft, Some(cost)) => cost,
        (Mode::Hard, Some(_)) => {
            return Err(invalid(
                Some(i),
                "cost",
                "a hard criterion removes the step, it has no cost".into(),
            ));
        }
        (Mode::Hard, None) => 0.0,
    };
    let selector = Selector {
        components: c.components,
        kinds: c.kinds,
        min_z: c.min_z,
    };
    if c.kind == CriterionKind::Dangerous && selector.is_empty() {
        return Err(invalid(
            Some(i),
            "kind",
            "`dangerous` needs `components`, `kinds` or `min_z`".into(),
        ));
    }
    if c.kind != CriterionKind::Dangerous && !selector.is_empty() {
        return Err(invalid(
            Some(i),
            "kind",
            "only `dangerous` takes `components`, `kinds` or `min_z`".into(),
        ));
    }
    if selector.min_z.is_some_and(|z| !z.is_finite()) {
        return Err(invalid(Some(i), "min_z", "expected a finite number".into()));
    }
    Ok(Criterion {
        name: c.name.unwrap_or_else(|| c.kind.to_string()),
        kind: c.kind,
        mode,
        cost,
        selector,
    })
}
