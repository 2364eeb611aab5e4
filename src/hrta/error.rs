//! The errors of the `hrta` module: unreadable or invalid workplace files (with file, line,
//! column and field) and refused allocations (with the reason).

use std::path::PathBuf;

/// Where in a workplace file something is: the file, a 1-based line and column, and the
/// dotted field path (`tasks[2].skills[1].object`, indices 1-based like task numbers).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file the text came from (as given by the caller).
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// The field path, empty when the whole file is meant.
    pub field: String,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)?;
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        Ok(())
    }
}

/// Everything that can go wrong when loading a workplace or running it.
#[derive(Debug, thiserror::Error)]
pub enum HrtaError {
    /// The file could not be read from disk.
    #[error("{}: cannot read the file: {source}", path.display())]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The text is not valid TOML, or a value has the wrong type, or a field is unknown or
    /// missing (the message is the toml parser's own).
    #[error("{at}: {message}")]
    Syntax {
        /// Where the parser stopped.
        at: Location,
        /// What was expected.
        message: String,
    },
    /// The file is well-formed TOML but a value makes no sense for a workplace (an unknown
    /// object, a negative speed, a cycle in the precedence, ...).
    #[error("{at}: {message}")]
    Invalid {
        /// The offending field.
        at: Location,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A task allocation was refused before simulating it (a task given twice or not at all,
    /// a task the agent cannot do, an order that breaks the precedence or deadlocks).
    #[error("allocation refused: {reason}")]
    Allocation {
        /// Why, in the terms of the work description.
        reason: String,
    },
    /// An option given on the command line or to the library is out of range.
    #[error("{0}")]
    Usage(String),
    /// An output file could not be written (a runtime failure, not bad input).
    #[error("{}: cannot write the file: {source}", path.display())]
    Write {
        /// The file that was to be written.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
}

impl HrtaError {
    /// True for errors caused by the user's input (exit code 2 in the CLI); false for
    /// runtime failures such as an output file that cannot be written (exit code 1).
    pub fn is_input_error(&self) -> bool {
        !matches!(self, HrtaError::Write { .. })
    }
}
