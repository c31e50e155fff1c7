//! A recorded motion and its CSV form.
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
//! | `a` | trolley acceleration | m/s² | forward differences of `v` |
//! | `jerk` | trolley jerk | m/s³ | forward differences of `a` |
//!
//! craneplan's own CSV output (`t,x,v,theta,omega,a[,jerk]`) is such a file. The derivation
//! rules are in [`super::derive`].
//!
//! # What is refused
//!
//! Each with the 1-based line number of the file (the header is where column errors are):
//!
//! * an unknown column (with the nearest known name), a repeated or unnamed column, no `t` or
//!   no `x` column, `omega` without `theta`, and a first row of numbers instead of names;
//! * a row with more or fewer cells than the header has columns;
//! * an empty cell, a cell that is not a number, NaN, and an infinite value;
//! * a row whose `t` is not after the previous row's (rows must be in time order);
//! * a time step more than [`MAX_STEP_RATIO`] times the median step (a gap in the log);
//! * fewer than [`MIN_ROWS`] data rows.

use super::derive;
use crate::problem::Problem;

/// The columns a recording may have, in craneplan's output order.
pub const KNOWN_COLUMNS: [&str; 7] = ["t", "x", "v", "theta", "omega", "a", "jerk"];

/// A step between rows larger than this multiple of the median step is a gap, and an error:
/// differences across it would not be derivatives, nor would the swing simulation hold the
/// acceleration constant over it.
pub const MAX_STEP_RATIO: f64 = 2.0;

/// Fewest data rows a recording may have: the derivations need one interval.
pub const MIN_ROWS: usize = 2;

/// Which columns of a [`Recording`] were derived rather than recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Derived {
    /// `v` from `x`.
    pub v: bool,
    /// `theta` simulated from the trolley motion (`omega` with it).
    pub theta: bool,
    /// `omega` simulated with `theta`, or from `theta` by differences.
    pub omega: bool,
    /// `a` from `v`.
    pub a: bool,
    /// `jerk` from `a`.
    pub jerk: bool,
}

impl Derived {
    /// The derived columns' names, in [`KNOWN_COLUMNS`] order.
    pub fn names(&self) -> Vec<&'static str> {
        [
            ("v", self.v),
            ("theta", self.theta),
            ("omega", self.omega),
            ("a", self.a),
            ("jerk", self.jerk),
        ]
        .into_iter()
        .filter_map(|(name, derived)| derived.then_some(name))
        .collect()
    }
}

/// A recorded motion: one entry per row in every column, SI units and radians, `t` strictly
/// increasing.
///
/// The swing needs the crane (rope length, gravity) and the start swing, which the CSV does
/// not have. So when `theta` was not recorded, [`read_csv`] leaves `theta` and `omega` empty
/// and sets `derived.theta`; [`Recording::simulate_swing`] fills them for a problem, and
/// [`super::evaluate`] does so itself. Every other column is filled by [`read_csv`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// Time (s).
    pub t: Vec<f64>,
    /// Trolley position (m).
    pub x: Vec<f64>,
    /// Trolley velocity (m/s).
    pub v: Vec<f64>,
    /// Trolley acceleration (m/s²). Entry `k` is the acceleration on `[t_k, t_(k+1))`.
    pub a: Vec<f64>,
    /// Swing angle (rad).
    pub theta: Vec<f64>,
    /// Swing rate (rad/s).
    pub omega: Vec<f64>,
    /// Trolley jerk (m/s³). Entry `k` is the jerk on `[t_k, t_(k+1))`.
    pub jerk: Vec<f64>,
    /// Which columns were derived.
    pub derived: Derived,
}

impl Recording {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Whether the acceleration is piecewise linear (`a_k + jerk_k τ` on each interval): when
    /// both `a` and `jerk` were recorded, as in craneplan's jerk-model output. Otherwise `a_k`
    /// is held on each interval (zero-order hold).
    pub fn piecewise_linear_acceleration(&self) -> bool {
        !self.derived.a && !self.derived.jerk
    }

    /// When `theta` was not recorded (`derived.theta`), simulates `theta` and `omega` for
    /// `problem` (see [`super::derive::simulate_swing`]); otherwise does nothing.
    pub fn simulate_swing(&mut self, problem: &Problem) {
        if self.derived.theta {
            let (theta, omega) = derive::simulate_swing(self, problem);
            self.theta = theta;
            self.omega = omega;
        }
    }
}

/// Reads a recording from CSV text (see the module docs); derives the missing trolley
/// columns. The error is a message without the file name (the caller prefixes the path), for
/// example `line 7: column v = "abc": not a number`.
pub fn read_csv(text: &str) -> Result<Recording, String> {
    let table = parse(text)?;
    check_steps(&table)?;
    Ok(complete(table))
}

/// The cells of a CSV file, by column, with the line of each row.
struct Table {
    /// For each of [`KNOWN_COLUMNS`], its values when the file has it.
    columns: [Option<Vec<f64>>; 7],
    /// The `t` cells as written, for messages.
    t_text: Vec<String>,
    /// The 1-based line of each row.
    lines: Vec<usize>,
}

impl Table {
    fn column(&mut self, name: &str) -> Option<Vec<f64>> {
        let index = column_index(name).expect("a known column");
        self.columns[index].take()
    }
}

fn column_index(name: &str) -> Option<usize> {
    KNOWN_COLUMNS.iter().position(|c| *c == name)
}

/// Header, cells and time order.
fn parse(text: &str) -> Result<Table, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line))
        .filter(|(_, line)| !line.trim().is_empty());
    let Some((header_line, header)) = rows.next() else {
        return Err(
            "the file is empty: expected a header row naming the columns, at least t,x".to_string(),
        );
    };
    let names = parse_header(header_line, header)?;
    let mut table = Table {
        columns: Default::default(),
        t_text: Vec::new(),
        lines: Vec::new(),
    };
    for &index in &names {
        table.columns[index] = Some(Vec::new());
    }
    let t_cell = names.iter().position(|&i| i == 0).expect("t is present");
    for (line, row) in rows {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(format!(
                "line {line}: {} cells, but the header names {} columns ({})",
                cells.len(),
                names.len(),
                names
                    .iter()
                    .map(|&i| KNOWN_COLUMNS[i])
                    .collect::<Vec<_>>()
                    .join(",")
            ));
        }
        for (&index, cell) in names.iter().zip(&cells) {
            let value = parse_cell(line, KNOWN_COLUMNS[index], cell)?;
            table.columns[index]
                .as_mut()
                .expect("a column of the header")
                .push(value);
        }
        let t = table.columns[0].as_ref().expect("t is present");
        if let [.., before, now] = t.as_slice() {
            if now <= before {
                return Err(format!(
                    "line {line}: t = {} is not after the previous row's t = {} \
                     (rows must be in time order)",
                    cells[t_cell],
                    table.t_text.last().expect("a previous row"),
                ));
            }
        }
        table.t_text.push(cells[t_cell].to_string());
        table.lines.push(line);
    }
    match table.lines.len() {
        0 => Err(format!(
            "no data rows after the header: a recording needs at least {MIN_ROWS}"
        )),
        n if n < MIN_ROWS => Err(format!(
            "{n} data row{}: a recording needs at least {MIN_ROWS}",
            if n == 1 { "" } else { "s" }
        )),
        _ => Ok(table),
    }
}

/// The header's columns as indices into [`KNOWN_COLUMNS`], in file order.
fn parse_header(line: usize, header: &str) -> Result<Vec<usize>, String> {
    let mut names = Vec::new();
    for (position, cell) in header.split(',').map(str::trim).enumerate() {
        if cell.is_empty() {
            return Err(format!(
                "line {line}: column {} of the header has no name",
                position + 1
            ));
        }
        let name = cell.to_ascii_lowercase();
        let Some(index) = column_index(&name) else {
            if cell.parse::<f64>().is_ok() {
                return Err(format!(
                    "line {line}: the first row must be a header naming the columns \
                     (e.g. t,x,v), not data"
                ));
            }
            return Err(format!(
                "line {line}: unknown column {cell}{}",
                suggestion(&name)
            ));
        };
        if names.contains(&index) {
            return Err(format!(
                "line {line}: column {name} appears twice in the header"
            ));
        }
        names.push(index);
    }
    for required in ["t", "x"] {
        if !names.contains(&column_index(required).expect("known")) {
            return Err(format!(
                "line {line}: no column {required}: a recording needs at least the columns t and x"
            ));
        }
    }
    let has = |name: &str| names.contains(&column_index(name).expect("known"));
    if has("omega") && !has("theta") {
        return Err(format!(
            "line {line}: column omega without column theta: give theta too, or leave out \
             omega to have both simulated from the trolley motion"
        ));
    }
    Ok(names)
}

/// `", did you mean theta?"` when one known column is nearest and close; otherwise the list.
fn suggestion(name: &str) -> String {
    let mut by_distance: Vec<(usize, &str)> = KNOWN_COLUMNS
        .iter()
        .map(|k| (strsim::damerau_levenshtein(name, k), *k))
        .collect();
    by_distance.sort();
    let close = (name.chars().count() / 3).max(2);
    match by_distance.as_slice() {
        [(d, best), (next, _), ..] if *d <= close && d < next => {
            format!(", did you mean {best}?")
        }
        _ => format!(" (known columns: {})", KNOWN_COLUMNS.join(", ")),
    }
}

fn parse_cell(line: usize, column: &str, cell: &str) -> Result<f64, String> {
    if cell.is_empty() {
        return Err(format!("line {line}: column {column} is empty"));
    }
    match cell.parse::<f64>() {
        Err(_) => Err(format!(
            "line {line}: column {column} = \"{cell}\": not a number"
        )),
        Ok(v) if v.is_nan() => Err(format!("line {line}: NaN in column {column}")),
        Ok(v) if v.is_infinite() => Err(format!(
            "line {line}: column {column} = {cell}: not a finite number"
        )),
        Ok(v) => Ok(v),
    }
}

/// Refuses a step more than [`MAX_STEP_RATIO`] times the median step.
fn check_steps(table: &Table) -> Result<(), String> {
    let t = table.columns[0].as_ref().expect("t is present");
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let median = median(&steps);
    match steps.iter().position(|&s| s > MAX_STEP_RATIO * median) {
        None => Ok(()),
        Some(k) => Err(format!(
            "line {}: time gap: {} s after t = {} s, more than {}x the median step {} s",
            table.lines[k + 1],
            shown(steps[k]),
            table.t_text[k],
            MAX_STEP_RATIO,
            shown(median)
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

/// A computed value for a message: 12 significant digits, shortest form (`0.02`, not
/// `0.019999999999999997`).
fn shown(value: f64) -> String {
    let rounded: f64 = format!("{value:.11e}").parse().unwrap_or(value);
    rounded.to_string()
}

/// The recording with every trolley column filled (see [`super::derive`]).
fn complete(mut table: Table) -> Recording {
    let t = table.column("t").expect("t is present");
    let x = table.column("x").expect("x is present");
    let mut derived = Derived::default();
    let v = table.column("v").unwrap_or_else(|| {
        derived.v = true;
        derive::central_difference(&t, &x)
    });
    let a = table.column("a").unwrap_or_else(|| {
        derived.a = true;
        derive::forward_difference(&t, &v)
    });
    let jerk = table.column("jerk").unwrap_or_else(|| {
        derived.jerk = true;
        derive::forward_difference(&t, &a)
    });
    let (theta, omega) = match table.column("theta") {
        Some(theta) => {
            let omega = table.column("omega").unwrap_or_else(|| {
                derived.omega = true;
                derive::central_difference(&t, &theta)
            });
            (theta, omega)
        }
        None => {
            derived.theta = true;
            derived.omega = true;
            (Vec::new(), Vec::new())
        }
    };
    Recording {
        t,
        x,
        v,
        a,
        theta,
        omega,
        jerk,
        derived,
    }
}
