//! The library's error type: bad input and I/O. "No plan" is not an error; it is a
//! [`crate::planner::plan::Status`].

use std::path::PathBuf;

/// Errors for invalid problems, unreadable or malformed files, and failed writes.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter breaks a rule: names the key, the value and the rule with its units.
    #[error("{key} = {value}: {rule}")]
    InvalidParameter {
        /// Dotted key as in the problem file, e.g. `limits.swing_angle`.
        key: String,
        /// The offending value as written.
        value: String,
        /// The rule it breaks, in units, e.g. `must be > 0 (rad)`.
        rule: String,
    },
    /// The problem file cannot be read or parsed, or one of its values is invalid.
    #[error("{}: {message}", path.display())]
    ProblemFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, with key, line and column where known.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(key: &str, value: impl ToString, rule: impl Into<String>) -> Self {
        Error::InvalidParameter {
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }
}
