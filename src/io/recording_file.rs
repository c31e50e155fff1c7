//! A recorded motion's CSV form.
//!
//! # The file
//!
//! Comma-separated text: a header row naming the columns, then one row per sample. Cells may
//! have surrounding whitespace; there is no quoting. Blank lines are skipped (line numbers in
//! messages still count them). Column names are matched without regard to ASCII case:
//!
//! | column | quantity | unit | when absent |
//! | --- | --- | --- | --- |
//! | `t` | time | s | required |
//! | `x` | trolley position | m | required |
//! | `v` | trolley velocity | m/s | central differences of `x` |
//! | `theta` | swing angle | rad | simulated from the trolley motion (with `omega`) |
//! | `omega` | swing rate | rad/s | central differences of `theta`, or simulated |
//! | `theta2` | the payload's angle on the double pendulum (`theta` is the hook's) | rad | simulated with `theta` |
//! | `omega2` | its rate | rad/s | central differences of `theta2`, or simulated |
//! | `a` | trolley acceleration | m/s² | forward differences of `v` |
//! | `jerk` | trolley jerk | m/s³ | none: the acceleration is held over each row |
//! | `rope_length`, `rope_rate` | the rope's length and rate | m, m/s | the problem's rope |
//!
//! The rope's columns are compared with the rope the problem prescribes (a note names the
//! largest difference), never used in its place. craneplan's own CSV output
//! (`t,x,v,theta,omega[,theta2,omega2],a[,jerk][,rope_length,rope_rate]`) is such a file. The derivation
//! rules are in [`crate::analysis::evaluate::derive`].
//!
//! # Two axes
//!
//! A two-axis problem's recording ([`load_two_axes`]) has both axes' columns in one file, as
//! craneplan's two-axis CSV writes them: the first axis's under the names above, the second's
//! as `y` and `v_y`, `theta_y`, `omega_y`, `a_y`, `jerk_y` (one `t` and one rope for both).
//! `t`, `x` and `y` are required; each axis's other columns are derived as above when absent.
//!
//! # What is refused
//!
//! Each with the 1-based line number of the file (the header is where column errors are):
//!
//! * an unknown column (with the nearest known name), a repeated or unnamed column, no `t` or
//!   no `x` column, `omega` without `theta`, `theta2` without `theta` or `omega2` without
//!   `theta2`, and a first row of numbers instead of names;
//! * a row with more or fewer cells than the header has columns;
//! * an empty cell, a cell that is not a number, NaN, and an infinite value;
//! * a row whose `t` is not after the previous row's (rows must be in time order);
//! * a time step more than [`MAX_STEP_RATIO`] times the median step (a gap in the log);
//! * fewer than [`MIN_ROWS`] data rows.

use crate::analysis::evaluate::recording::{Columns, Recording, KNOWN_COLUMNS, MIN_ROWS};
use crate::error::{shortened, Error, RecordingError, RecordingErrorKind};
use crate::numbers::approx;
use std::path::Path;

/// A step between rows larger than this multiple of the median step is a gap, and an error:
/// differences across it would not be derivatives, nor would the swing simulation hold the
/// acceleration constant over it.
pub const MAX_STEP_RATIO: f64 = 2.0;

/// Longest cell a message quotes, in characters.
const SHOWN_CHARACTERS: usize = 40;

/// Reads the recording in `path` (see the module docs).
pub fn load(path: &Path) -> Result<Recording, Error> {
    read_file(path, read_csv)
}

/// Reads a two-axis recording in `path` (module docs): the first axis's, then the second's.
pub fn load_two_axes(path: &Path) -> Result<[Recording; 2], Error> {
    read_file(path, read_two_axis_csv)
}

/// `read` of the text in `path`, its errors (and a file that cannot be read) naming `path`.
fn read_file<T>(
    path: &Path,
    read: impl FnOnce(&str) -> Result<T, RecordingError>,
) -> Result<T, Error> {
    let in_file = |error| Error::Recording {
        path: Some(path.to_path_buf()),
        error: Box::new(error),
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        in_file(RecordingError {
            line: None,
            kind: RecordingErrorKind::Read(e.to_string()),
        })
    })?;
    read(&text).map_err(in_file)
}

/// Reads a two-axis recording from CSV text (module docs), as [`read_csv`] reads one axis.
pub fn read_two_axis_csv(text: &str) -> Result<[Recording; 2], RecordingError> {
    let [x, y] = parse_axes(text, Axes::Two)?;
    check_steps(&x)?;
    Ok([x, y].map(|table| Recording::from_columns(table.columns)))
}

/// Reads a recording from CSV text (see the module docs); derives the missing trolley
/// columns. The error has no file name (the caller has it), for example
/// `line 7: column v = "abc": not a number`.
pub fn read_csv(text: &str) -> Result<Recording, RecordingError> {
    let [table, _] = parse_axes(text, Axes::One)?;
    check_steps(&table)?;
    Ok(Recording::from_columns(table.columns))
}

/// How many axes a file's columns are read for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axes {
    One,
    Two,
}

/// The second axis's name of each column of [`KNOWN_COLUMNS`], the shared ones (`t`, the
/// rope's) as they are.
const SECOND_AXIS_COLUMNS: [&str; 11] = [
    "t",
    "y",
    "v_y",
    "theta_y",
    "omega_y",
    "theta2_y",
    "omega2_y",
    "a_y",
    "jerk_y",
    "rope_length",
    "rope_rate",
];

/// Whether column `index` of [`KNOWN_COLUMNS`] is one for both axes.
fn shared(index: usize) -> bool {
    matches!(KNOWN_COLUMNS[index], "t" | "rope_length" | "rope_rate")
}

/// An error at `line`.
fn at(line: usize, kind: RecordingErrorKind) -> RecordingError {
    RecordingError {
        line: Some(line),
        kind,
    }
}

/// The cells of a CSV file, by column, with the line of each row.
struct Table {
    /// The columns the file has.
    columns: Columns,
    /// The `t` cells as written, for messages.
    t_text: Vec<String>,
    /// The 1-based line of each row.
    lines: Vec<usize>,
}

fn column_index(name: &str) -> Option<usize> {
    KNOWN_COLUMNS.iter().position(|c| *c == name)
}

/// The axis and the [`KNOWN_COLUMNS`] index of a header name (lower case).
fn axis_column(name: &str, axes: Axes) -> Option<(usize, usize)> {
    match column_index(name) {
        Some(index) => Some((0, index)),
        None if axes == Axes::Two => SECOND_AXIS_COLUMNS
            .iter()
            .position(|c| *c == name)
            .map(|index| (1, index)),
        None => None,
    }
}

/// The name of column `index` of axis `axis`, as a file writes it.
fn column_name(axis: usize, index: usize) -> &'static str {
    match axis {
        0 => KNOWN_COLUMNS[index],
        _ => SECOND_AXIS_COLUMNS[index],
    }
}

/// Header, cells and time order, for each axis (the second empty for one axis); the shared
/// columns are each axis's.
fn parse_axes(text: &str, axes: Axes) -> Result<[Table; 2], RecordingError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line))
        .filter(|(_, line)| !line.trim().is_empty());
    let Some((header_line, header)) = rows.next() else {
        return Err(RecordingError {
            line: None,
            kind: RecordingErrorKind::Empty,
        });
    };
    let names = parse_header(header_line, header, axes)?;
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let (mut t_text, mut lines) = (Vec::new(), Vec::new());
    let t_cell = names.iter().position(|&c| c == (0, 0)).unwrap_or(0);
    for (line, row) in rows {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            let list: Vec<&str> = names.iter().map(|&(a, i)| column_name(a, i)).collect();
            return Err(at(
                line,
                RecordingErrorKind::CellCount {
                    cells: cells.len(),
                    columns: names.len(),
                    names: list.join(","),
                },
            ));
        }
        for ((&(axis, index), cell), column) in names.iter().zip(&cells).zip(&mut values) {
            column.push(parse_cell(line, column_name(axis, index), cell)?);
        }
        if let [.., before, now] = values[t_cell].as_slice() {
            if now <= before {
                return Err(at(
                    line,
                    RecordingErrorKind::TimeOrder {
                        t: shortened(cells[t_cell], SHOWN_CHARACTERS),
                        previous: t_text.last().cloned().unwrap_or_default(),
                    },
                ));
            }
        }
        t_text.push(shortened(cells[t_cell], SHOWN_CHARACTERS));
        lines.push(line);
    }
    if lines.len() < MIN_ROWS {
        return Err(RecordingError {
            line: None,
            kind: RecordingErrorKind::TooFewRows {
                rows: lines.len(),
                needed: MIN_ROWS,
            },
        });
    }
    let mut by_name: [[Option<Vec<f64>>; 11]; 2] = Default::default();
    for (&(axis, index), column) in names.iter().zip(values) {
        if shared(index) {
            by_name[1][index] = Some(column.clone());
        }
        by_name[axis][index] = Some(column);
    }
    Ok(by_name.map(|columns| {
        let [t, x, v, theta, omega, theta2, omega2, a, jerk, rope_length, rope_rate] = columns;
        Table {
            columns: Columns {
                t: t.unwrap_or_default(),
                x: x.unwrap_or_default(),
                v,
                theta,
                omega,
                theta2,
                omega2,
                a,
                jerk,
                rope_length,
                rope_rate,
            },
            t_text: t_text.clone(),
            lines: lines.clone(),
        }
    }))
}

/// The header's columns as axes and indices into [`KNOWN_COLUMNS`], in file order.
fn parse_header(
    line: usize,
    header: &str,
    axes: Axes,
) -> Result<Vec<(usize, usize)>, RecordingError> {
    let mut names = Vec::new();
    for (position, cell) in header.split(',').map(str::trim).enumerate() {
        if cell.is_empty() {
            return Err(at(
                line,
                RecordingErrorKind::UnnamedColumn {
                    position: position + 1,
                },
            ));
        }
        let name = cell.to_ascii_lowercase();
        let Some(index) = axis_column(&name, axes) else {
            if cell.parse::<f64>().is_ok() {
                return Err(at(line, RecordingErrorKind::HeaderIsData));
            }
            return Err(at(
                line,
                RecordingErrorKind::UnknownColumn {
                    name: shortened(cell, SHOWN_CHARACTERS),
                    hint: suggestion(&name, axes),
                },
            ));
        };
        if names.contains(&index) {
            return Err(at(line, RecordingErrorKind::RepeatedColumn(name)));
        }
        names.push(index);
    }
    let has = |name: &str| axis_column(name, axes).is_some_and(|c| names.contains(&c));
    let required: &[&'static str] = match axes {
        Axes::One => &["t", "x"],
        Axes::Two => &["t", "x", "y"],
    };
    for &required in required {
        if !has(required) {
            return Err(at(line, RecordingErrorKind::MissingColumn(required)));
        }
    }
    if has("omega") && !has("theta") {
        return Err(at(line, RecordingErrorKind::OmegaWithoutTheta));
    }
    if has("omega_y") && !has("theta_y") {
        let (rate, angle) = ("omega_y", "theta_y");
        return Err(at(
            line,
            RecordingErrorKind::RateWithoutAngle { rate, angle },
        ));
    }
    Ok(names)
}

/// `", did you mean theta?"` when one known column is nearest and close; otherwise the list.
fn suggestion(name: &str, axes: Axes) -> String {
    let second: &[&str] = match axes {
        Axes::One => &[],
        Axes::Two => &SECOND_AXIS_COLUMNS,
    };
    let mut known: Vec<&str> = KNOWN_COLUMNS.to_vec();
    known.extend(second.iter().filter(|c| !KNOWN_COLUMNS.contains(c)));
    let mut by_distance: Vec<(usize, &str)> = known
        .iter()
        .map(|k| (strsim::damerau_levenshtein(name, k), *k))
        .collect();
    by_distance.sort();
    let close = (name.chars().count() / 3).max(2);
    match by_distance.as_slice() {
        [(d, best), (next, _), ..] if *d <= close && d < next => {
            format!(", did you mean {best}?")
        }
        _ => format!(" (known columns: {})", known.join(", ")),
    }
}

fn parse_cell(line: usize, column: &'static str, cell: &str) -> Result<f64, RecordingError> {
    if cell.is_empty() {
        return Err(at(line, RecordingErrorKind::EmptyCell(column)));
    }
    match cell.parse::<f64>() {
        Err(_) => Err(at(
            line,
            RecordingErrorKind::NotANumber {
                column,
                cell: shortened(cell, SHOWN_CHARACTERS),
            },
        )),
        Ok(v) if v.is_nan() => Err(at(line, RecordingErrorKind::NotANumberValue(column))),
        Ok(v) if v.is_infinite() => Err(at(
            line,
            RecordingErrorKind::Infinite {
                column,
                cell: shortened(cell, SHOWN_CHARACTERS),
            },
        )),
        Ok(v) => Ok(v),
    }
}

/// Refuses a step more than [`MAX_STEP_RATIO`] times the median step.
fn check_steps(table: &Table) -> Result<(), RecordingError> {
    let t = &table.columns.t;
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let median = median(&steps);
    match steps.iter().position(|&s| s > MAX_STEP_RATIO * median) {
        None => Ok(()),
        Some(k) => Err(at(
            table.lines[k + 1],
            RecordingErrorKind::Gap {
                step: approx(steps[k]),
                after: table.t_text[k].clone(),
                ratio: MAX_STEP_RATIO,
                median: approx(median),
            },
        )),
    }
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    }
}
