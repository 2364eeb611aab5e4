//! The cell's knowledge levels: named sets of rule files (`rules/levels.toml`), embedded in
//! the binary or read from a folder the user gives.

use std::path::{Path, PathBuf};

/// The embedded `rules/levels.toml`.
pub const LEVELS_TOML: &str = include_str!("../../rules/levels.toml");

/// The embedded rule files, by their path relative to `rules/`.
pub const EMBEDDED: &[(&str, &str)] = &[
    ("basic.soar", include_str!("../../rules/basic.soar")),
    ("adjacency.soar", include_str!("../../rules/adjacency.soar")),
    ("gripper.soar", include_str!("../../rules/gripper.soar")),
    ("mtm.soar", include_str!("../../rules/mtm.soar")),
    ("planner.soar", include_str!("../../rules/planner.soar")),
    (
        "strategies/row-first.soar",
        include_str!("../../rules/strategies/row-first.soar"),
    ),
    (
        "strategies/corner-start.soar",
        include_str!("../../rules/strategies/corner-start.soar"),
    ),
    (
        "strategies/next-to-last.soar",
        include_str!("../../rules/strategies/next-to-last.soar"),
    ),
    (
        "strategies/lower-first.soar",
        include_str!("../../rules/strategies/lower-first.soar"),
    ),
];

/// One level as `levels.toml` names it.
#[derive(Clone, Debug, serde::Deserialize, serde::Serialize)]
pub struct Level {
    /// The level's name (`basic`, `gripper`, ...).
    pub name: String,
    /// Its rule files, relative to the levels file.
    pub files: Vec<String>,
    /// What the level knows, one line.
    #[serde(default)]
    pub about: String,
    /// Whether choosing this level makes the gripper rule hold physically in the cell.
    #[serde(default)]
    pub gripper_rule: bool,
    /// Whether choosing this level makes the cell consult the graph-based planner.
    #[serde(default)]
    pub planner: bool,
}

/// Which planning criteria the planner uses for a set of chosen levels.
#[derive(Clone, Debug, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CriteriaChoice {
    /// The levels that must all be chosen.
    pub when: Vec<String>,
    /// A built-in criteria name (`scenario-2`) or a TOML file relative to the levels file.
    pub criteria: String,
}

#[derive(serde::Deserialize)]
struct LevelsDoc {
    level: Vec<Level>,
    #[serde(default)]
    criteria: Vec<CriteriaChoice>,
}

/// What can go wrong reading levels.
#[derive(Debug, thiserror::Error)]
pub enum LevelError {
    /// The levels file is not valid TOML of the expected shape.
    #[error("{file}: {message}")]
    Toml {
        /// The file.
        file: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A level name not in the levels file.
    #[error("unknown level `{name}`: expected one of {known}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The names there are, comma-separated.
        known: String,
    },
    /// A rule file could not be read.
    #[error("{path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
}

/// The levels and where their files come from.
#[derive(Clone, Debug)]
pub struct Levels {
    /// The levels in file order.
    pub levels: Vec<Level>,
    /// The planning criteria per level set, in file order.
    pub criteria: Vec<CriteriaChoice>,
    dir: Option<PathBuf>,
}

impl Levels {
    /// The embedded levels.
    pub fn embedded() -> Levels {
        Levels::parse(LEVELS_TOML, "rules/levels.toml", None).expect("embedded levels parse")
    }

    /// Levels from a `levels.toml` on disk; its files are read relative to its folder.
    pub fn from_file(path: &Path) -> Result<Levels, LevelError> {
        let text = crate::input::read_to_string(path).map_err(|e| LevelError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Levels::parse(&text, &path.display().to_string(), Some(dir))
    }

    fn parse(text: &str, file: &str, dir: Option<PathBuf>) -> Result<Levels, LevelError> {
        let doc: LevelsDoc = toml::from_str(text).map_err(|e| LevelError::Toml {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        for c in &doc.criteria {
            for n in &c.when {
                if !doc.level.iter().any(|l| &l.name == n) {
                    return Err(LevelError::Toml {
                        file: file.to_string(),
                        message: format!(
                            "[[criteria]] `{}`: `when` names the unknown level `{n}`",
                            c.criteria
                        ),
                    });
                }
            }
        }
        Ok(Levels {
            levels: doc.level,
            criteria: doc.criteria,
            dir,
        })
    }

    /// The level called `name`.
    pub fn get(&self, name: &str) -> Result<&Level, LevelError> {
        self.levels
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| LevelError::Unknown {
                name: name.to_string(),
                known: self
                    .levels
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The (file name, text) of every rule file of the named levels, in order.
    pub fn sources(&self, names: &[String]) -> Result<Vec<(String, String)>, LevelError> {
        let mut out = Vec::new();
        for n in names {
            for f in &self.get(n)?.files {
                out.push(self.read(f)?);
            }
        }
        Ok(out)
    }

    fn read(&self, f: &str) -> Result<(String, String), LevelError> {
        match &self.dir {
            Some(d) => {
                let p = d.join(f);
                crate::input::read_to_string(&p)
                    .map(|t| (p.display().to_string(), t))
                    .map_err(|e| LevelError::Read {
                        path: p.display().to_string(),
                        message: e.to_string(),
                    })
            }
            None => EMBEDDED
                .iter()
                .find(|(n, _)| *n == f)
                .map(|(n, t)| (format!("rules/{n}"), t.to_string()))
                .ok_or_else(|| LevelError::Read {
                    path: format!("rules/{f}"),
                    message: "not an embedded rule file".into(),
                }),
        }
    }

    /// Whether any of the named levels makes the cell consult the planner.
    pub fn planner(&self, names: &[String]) -> bool {
        names.iter().any(|n| self.get(n).is_ok_and(|l| l.planner))
    }

    /// The first level that consults the planner (`planner` in the embedded file).
    pub fn planner_level(&self) -> Option<&Level> {
        self.levels.iter().find(|l| l.planner)
    }

    /// The planning criteria for the chosen levels: of the `[[criteria]]` entries whose
    /// `when` levels are all chosen, the one with the most levels (the first on a tie).
    /// Built-in criteria names are returned as they are; file names relative to the levels
    /// file's folder become paths. `None` when no entry applies.
    pub fn criteria_for(&self, names: &[String]) -> Option<CriteriaSource> {
        let mut best: Option<&CriteriaChoice> = None;
        for c in &self.criteria {
            if c.when.iter().all(|w| names.contains(w))
                && best.is_none_or(|b| c.when.len() > b.when.len())
            {
                best = Some(c);
            }
        }
        let c = best?;
        Some(
            if crate::planner::Criteria::builtin_names().contains(&c.criteria.as_str()) {
                CriteriaSource::Builtin(c.criteria.clone())
            } else {
                let p = PathBuf::from(&c.criteria);
                CriteriaSource::File(match &self.dir {
                    Some(d) => d.join(p),
                    None => p,
                })
            },
        )
    }

    /// Whether any of the named levels makes the gripper rule physical.
    pub fn gripper_rule(&self, names: &[String]) -> bool {
        names
            .iter()
            .any(|n| self.get(n).is_ok_and(|l| l.gripper_rule))
    }
}

/// Where planning criteria come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CriteriaSource {
    /// A built-in criteria file by name (`rules/criteria/NAME.toml`).
    Builtin(String),
    /// A criteria file on disk.
    File(PathBuf),
}

impl CriteriaSource {
    /// `scenario-2`, or the file's path.
    pub fn describe(&self) -> String {
        match self {
            CriteriaSource::Builtin(n) => n.clone(),
            CriteriaSource::File(p) => p.display().to_string(),
        }
    }

    /// A name given by a user: a built-in name, or else a path.
    pub fn parse(text: &str) -> CriteriaSource {
        if crate::planner::Criteria::builtin_names().contains(&text) {
            CriteriaSource::Builtin(text.to_string())
        } else {
            CriteriaSource::File(PathBuf::from(text))
        }
    }

    /// Read the criteria.
    pub fn load(&self) -> Result<crate::planner::Criteria, crate::planner::CriteriaError> {
        match self {
            CriteriaSource::Builtin(n) => crate::planner::Criteria::builtin(n),
            CriteriaSource::File(p) => crate::planner::Criteria::load(p),
        }
    }
}
