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
}

#[derive(serde::Deserialize)]
struct LevelsDoc {
    level: Vec<Level>,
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
    dir: Option<PathBuf>,
}

impl Levels {
    /// The embedded levels.
    pub fn embedded() -> Levels {
        Levels::parse(LEVELS_TOML, "rules/levels.toml", None).expect("embedded levels parse")
    }

    /// Levels from a `levels.toml` on disk; its files are read relative to its folder.
    pub fn from_file(path: &Path) -> Result<Levels, LevelError> {
        let text = std::fs::read_to_string(path).map_err(|e| LevelError::Read {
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
        Ok(Levels {
            levels: doc.level,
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
                std::fs::read_to_string(&p)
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

    /// Whether any of the named levels makes the gripper rule physical.
    pub fn gripper_rule(&self, names: &[String]) -> bool {
        names
            .iter()
            .any(|n| self.get(n).is_ok_and(|l| l.gripper_rule))
    }
}
