//! The problem layer's error type: every bad input names the file, the line and column, the
//! field path and what was expected.

use std::fmt;
use std::path::PathBuf;

use super::validate::elide_echoes;

/// Longest field path (characters) a message shows.
const FIELD_CHARS: usize = 200;
/// Longest message part (characters) a message shows.
const PART_CHARS: usize = 2000;

/// Where in which file a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file that holds the bad input (the problem file or a data file it references).
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<u32>,
    /// 1-based column, where known.
    pub column: Option<u32>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        Ok(())
    }
}

/// An error of the problem layer: reading, parsing or checking a problem file or a data file
/// it references. The CLI maps every variant to exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum ProblemError {
    /// The file could not be read at all.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file that could not be read.
        file: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed, a key is unknown or missing, or a value has the wrong type.
    /// Echoed values are cut ([`super::elide_echoes`]): a 10 MB value is not repeated.
    #[error(
        "{location}: {}: {}",
        elide_echoes(.field, FIELD_CHARS),
        elide_echoes(.message, PART_CHARS)
    )]
    Syntax {
        /// Where the error is.
        location: Location,
        /// Dotted path of the table or key concerned (`track.lateral.pad_stiffness`).
        field: String,
        /// The parser's message (what was found, what was expected).
        message: String,
    },
    /// A value parsed but is not physical or not consistent with the others.
    #[error(
        "{location}: {}: expected {}, found {}",
        elide_echoes(.field, FIELD_CHARS),
        elide_echoes(.expected, PART_CHARS),
        elide_echoes(.found, PART_CHARS)
    )]
    Invalid {
        /// Where the value is.
        location: Location,
        /// Dotted path of the key (`track.lateral.pad_stiffness`).
        field: String,
        /// What was expected, with the unit (`a positive stiffness in N/m`).
        expected: String,
        /// What was found.
        found: String,
    },
    /// A variant of a study (`dither-opt study`) is not a problem the loader accepts, or
    /// its row is malformed: located at the row of the study file or table (the key's
    /// line and column where the error is about a key the row sets, the row's otherwise).
    #[error(
        "{location}: variant `{}`: {}: {}",
        elide_echoes(.variant, FIELD_CHARS),
        elide_echoes(.field, FIELD_CHARS),
        elide_echoes(.message, PART_CHARS)
    )]
    Variant {
        /// Where the row, or its key, is.
        location: Location,
        /// The variant's name.
        variant: String,
        /// Dotted path of the key concerned (`operating.speed_kmh`).
        field: String,
        /// What was expected and what was found.
        message: String,
    },
}

impl ProblemError {
    /// The dotted field path the error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            ProblemError::Io { .. } => None,
            ProblemError::Syntax { field, .. }
            | ProblemError::Invalid { field, .. }
            | ProblemError::Variant { field, .. } => Some(field),
        }
    }
}
