//! The library's errors: bad input and I/O. "No plan" is not an error; it is a
//! [`crate::planner::plan::Outcome`].
//!
//! Every message names what is wrong where a person can find it: the file, the line, the key
//! (or the option), the value and the rule, in units.

use std::fmt;
use std::path::PathBuf;

/// Errors for invalid problems and options, unreadable or malformed files, and failed writes.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value of the problem breaks a rule: names its problem-file key, the value and the
    /// rule with its units.
    #[error("{key} = {value}: {rule}")]
    InvalidParameter {
        /// Dotted key as in the problem file, e.g. `limits.swing_angle`.
        key: String,
        /// The offending value.
        value: String,
        /// The rule it breaks, in units, e.g. `must be > 0 (rad)`.
        rule: String,
    },
    /// An option of a command or of a library call breaks a rule.
    #[error("{option} = {value}: {rule}")]
    InvalidOption {
        /// The option: a command-line flag (`--position-tolerance`) or, for options only the
        /// library has, the field (`SimulationOptions::steps_per_sample`).
        option: String,
        /// The offending value.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// The problem file cannot be read, or it is malformed, or one of its values is invalid.
    #[error("{}: {error}", path.display())]
    ProblemFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        error: Box<ProblemFileError>,
    },
    /// A recorded motion (a CSV file, or columns built in code) cannot be used.
    #[error("{}{error}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Recording {
        /// The file, when the recording came from one.
        path: Option<PathBuf>,
        /// What is wrong, and where.
        error: Box<RecordingError>,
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
    pub fn invalid(key: &str, value: impl fmt::Display, rule: impl Into<String>) -> Self {
        Error::InvalidParameter {
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// Shorthand for [`Error::InvalidOption`].
    pub fn invalid_option(option: &str, value: impl fmt::Display, rule: impl Into<String>) -> Self {
        Error::InvalidOption {
            option: option.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// Whether the error is the caller's input (exit code 2), not a failed operation.
    pub fn is_invalid_input(&self) -> bool {
        !matches!(self, Error::Output { .. })
    }
}

/// Where in a file: a 1-based line, and a 1-based column in characters when known.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self.column {
            Some(c) => write!(f, "line {}, column {c}", self.line),
            None => write!(f, "line {}", self.line),
        }
    }
}

/// `"line 3, column 1: "`, or nothing.
fn at(location: &Option<Location>) -> String {
    location.map(|l| format!("{l}: ")).unwrap_or_default()
}

/// What is wrong with a problem file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemFileError {
    /// The file cannot be read.
    #[error("cannot read the problem file: {0}")]
    Read(std::io::Error),
    /// It is not valid TOML.
    #[error("{}TOML syntax: {message}{}", at(.location), .excerpt.as_ref().map(|e| format!(": `{e}`")).unwrap_or_default())]
    Syntax {
        /// Where.
        location: Option<Location>,
        /// The parser's message.
        message: String,
        /// The offending line, shortened when long.
        excerpt: Option<String>,
    },
    /// A table or key is unknown, missing, or of the wrong kind.
    #[error("{}{message}", at(.location))]
    Schema {
        /// Where, when the file has the place.
        location: Option<Location>,
        /// What is wrong, with the nearest known name for a typo.
        message: String,
    },
    /// A value breaks a rule ([`Error::InvalidParameter`] with its line).
    #[error("{}{key} = {value}: {rule}", at(.location))]
    Value {
        /// Where the value is written.
        location: Option<Location>,
        /// Dotted key.
        key: String,
        /// The value.
        value: String,
        /// The rule.
        rule: String,
    },
}

impl ProblemFileError {
    /// The same error without its place: for a problem given as a tree of tables, whose
    /// TOML text (and so its line numbers) the user never saw.
    pub fn without_location(self) -> Self {
        match self {
            ProblemFileError::Syntax {
                message, excerpt, ..
            } => ProblemFileError::Syntax {
                location: None,
                message,
                excerpt,
            },
            ProblemFileError::Schema { message, .. } => ProblemFileError::Schema {
                location: None,
                message,
            },
            ProblemFileError::Value {
                key, value, rule, ..
            } => ProblemFileError::Value {
                location: None,
                key,
                value,
                rule,
            },
            read @ ProblemFileError::Read(_) => read,
        }
    }
}

/// What is wrong with a recorded motion, and at which line of its file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{kind}", .line.map(|l| format!("line {l}: ")).unwrap_or_default())]
pub struct RecordingError {
    /// The 1-based line of the file; `None` for a recording built in code, or for the file
    /// as a whole.
    pub line: Option<usize>,
    /// What.
    pub kind: RecordingErrorKind,
}

/// The ways a recording can be unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RecordingErrorKind {
    /// The file cannot be read.
    #[error("cannot read the trajectory: {0}")]
    Read(String),
    /// No header.
    #[error("the file is empty: expected a header row naming the columns, at least t,x")]
    Empty,
    /// The first row holds numbers.
    #[error("the first row must be a header naming the columns (e.g. t,x,v), not data")]
    HeaderIsData,
    /// A header cell is empty.
    #[error("column {position} of the header has no name")]
    UnnamedColumn {
        /// 1-based.
        position: usize,
    },
    /// A header cell names no known column.
    #[error("unknown column {name}{hint}")]
    UnknownColumn {
        /// As written.
        name: String,
        /// `, did you mean theta?` or the list of known columns.
        hint: String,
    },
    /// A column appears twice.
    #[error("column {0} appears twice in the header")]
    RepeatedColumn(String),
    /// `t` or `x` is missing.
    #[error("no column {0}: a recording needs at least the columns t and x")]
    MissingColumn(&'static str),
    /// `omega` without `theta`.
    #[error(
        "column omega without column theta: give theta too, or leave out omega to have both \
         simulated from the trolley motion"
    )]
    OmegaWithoutTheta,
    /// A second axis's rate without its angle (`omega_y` without `theta_y`).
    #[error(
        "column {rate} without column {angle}: give {angle} too, or leave out {rate} to have \
         both simulated from the trolley motion"
    )]
    RateWithoutAngle {
        /// The rate's column.
        rate: &'static str,
        /// The angle's column.
        angle: &'static str,
    },
    /// `theta2` without `theta`, or `omega2` without `theta2`.
    #[error(
        "column theta2 (the payload's angle) needs theta (the hook's), and omega2 needs \
         theta2: give them together, or leave them all out to have both angles simulated \
         from the trolley motion"
    )]
    PayloadWithoutHook,
    /// A row has the wrong number of cells.
    #[error("{cells} cells, but the header names {columns} columns ({names})")]
    CellCount {
        /// Cells in the row.
        cells: usize,
        /// Columns in the header.
        columns: usize,
        /// Their names, comma-separated.
        names: String,
    },
    /// A cell is empty.
    #[error("column {0} is empty")]
    EmptyCell(&'static str),
    /// A cell is not a number.
    #[error("column {column} = \"{cell}\": not a number")]
    NotANumber {
        /// The column.
        column: &'static str,
        /// The cell, shortened when long.
        cell: String,
    },
    /// A cell is NaN.
    #[error("NaN in column {0}")]
    NotANumberValue(&'static str),
    /// A cell is infinite.
    #[error("column {column} = {cell}: not a finite number")]
    Infinite {
        /// The column.
        column: &'static str,
        /// The cell.
        cell: String,
    },
    /// Rows out of time order.
    #[error("t = {t} is not after the previous row's t = {previous} (rows must be in time order)")]
    TimeOrder {
        /// This row's `t`, as written.
        t: String,
        /// The previous row's.
        previous: String,
    },
    /// A gap in the log.
    #[error(
        "time gap: {step} s after t = {after} s, more than {ratio}x the median step {median} s"
    )]
    Gap {
        /// The step (s).
        step: String,
        /// The `t` before it.
        after: String,
        /// The allowed multiple of the median.
        ratio: f64,
        /// The median step (s).
        median: String,
    },
    /// Too few rows.
    #[error("{}: a recording needs at least {needed}", match .rows {
        0 => "no data rows after the header".to_string(),
        1 => "1 data row".to_string(),
        n => format!("{n} data rows"),
    })]
    TooFewRows {
        /// Rows present.
        rows: usize,
        /// Rows needed.
        needed: usize,
    },
    /// A column built in code has the wrong length.
    #[error("column {column} has {len} entries, but t has {rows}")]
    ColumnLength {
        /// The column.
        column: &'static str,
        /// Its length.
        len: usize,
        /// Rows of `t`.
        rows: usize,
    },
    /// A value built in code is not finite.
    #[error("{column}[{row}] = {value}: not a finite number")]
    NotFinite {
        /// The column.
        column: &'static str,
        /// 0-based row.
        row: usize,
        /// The value.
        value: f64,
    },
    /// `t` of a recording built in code does not increase.
    #[error(
        "t[{row}] = {} is not after t[{}] (rows in time order)",
        crate::numbers::approx(*.value),
        .row - 1
    )]
    NotIncreasing {
        /// 0-based row.
        row: usize,
        /// Its `t`.
        value: f64,
    },
}

/// `text`, or its first `max` characters and a note of how long it is.
pub fn shortened(text: &str, max: usize) -> String {
    let count = text.chars().count();
    if count <= max {
        return text.to_string();
    }
    let head: String = text.chars().take(max).collect();
    format!("{head}... ({count} characters)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_text_is_shortened_with_its_length() {
        assert_eq!(shortened("abc", 5), "abc");
        assert_eq!(shortened("abcdefgh", 3), "abc... (8 characters)");
    }

    #[test]
    fn a_recording_error_names_its_line() {
        let e = RecordingError {
            line: Some(7),
            kind: RecordingErrorKind::NotANumber {
                column: "v",
                cell: "abc".into(),
            },
        };
        assert_eq!(e.to_string(), "line 7: column v = \"abc\": not a number");
    }
}
