//! A recorded motion: its columns as recorded, and the ones derived from them.
//!
//! A recording comes from a CSV file ([`crate::io::recording_file`]) or from code
//! ([`Recording::new`]). Missing trolley columns are derived from the ones present
//! ([`super::derive`]); the swing needs the crane and the start swing, so it is simulated for
//! a problem ([`Recording::simulate_swing`]).
//!
//! **How the acceleration is read between rows.** When both `a` and `jerk` are recorded (as in
//! craneplan's jerk-model output) the acceleration on `[t_k, t_(k+1))` is `a_k + jerk_k τ`;
//! otherwise `a_k` is held there, as in craneplan's acceleration-model output. Between rows
//! the acceleration may jump, and a jump is an unbounded jerk ([`super::Evaluation::max_jerk`]
//! is then `None`), exactly as [`crate::analysis::metrics`] counts it for `compare`.

use super::derive;
use crate::error::{Error, RecordingError, RecordingErrorKind};
use crate::problem::Problem;

/// The columns a recording may have, in craneplan's output order.
pub const KNOWN_COLUMNS: [&str; 11] = [
    "t",
    "x",
    "v",
    "theta",
    "omega",
    "theta2",
    "omega2",
    "a",
    "jerk",
    "rope_length",
    "rope_rate",
];

/// Fewest rows a recording may have: the derivations need one interval.
pub const MIN_ROWS: usize = 2;

/// The columns of a recording as recorded (SI units, radians), before anything is derived.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Columns {
    /// Time (s), strictly increasing.
    pub t: Vec<f64>,
    /// Trolley position (m).
    pub x: Vec<f64>,
    /// Trolley velocity (m/s).
    pub v: Option<Vec<f64>>,
    /// Swing angle (rad).
    pub theta: Option<Vec<f64>>,
    /// Swing rate (rad/s); only with `theta`.
    pub omega: Option<Vec<f64>>,
    /// The payload's angle on the double pendulum (rad; `theta` is then the hook's), as
    /// craneplan writes it; only with `theta`.
    pub theta2: Option<Vec<f64>>,
    /// The payload's rate (rad/s); only with `theta2`.
    pub omega2: Option<Vec<f64>>,
    /// Trolley acceleration (m/s²), entry `k` on `[t_k, t_(k+1))`.
    pub a: Option<Vec<f64>>,
    /// Trolley jerk (m/s³), entry `k` on `[t_k, t_(k+1))`.
    pub jerk: Option<Vec<f64>>,
    /// The rope's length (m), as craneplan writes it with hoisting: compared with the
    /// problem's rope, never used in its place.
    pub rope_length: Option<Vec<f64>>,
    /// The rope's rate (m/s), likewise.
    pub rope_rate: Option<Vec<f64>>,
}

/// Which columns of a [`Recording`] were derived rather than recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Derived {
    /// `v` from `x`.
    pub v: bool,
    /// `theta` simulated from the trolley motion (`omega` with it).
    pub theta: bool,
    /// `omega` simulated with `theta`, or from `theta` by differences.
    pub omega: bool,
    /// `omega2` from `theta2` by differences.
    pub omega2: bool,
    /// `a` from `v`.
    pub a: bool,
}

impl Derived {
    /// The derived columns' names, in [`KNOWN_COLUMNS`] order.
    pub fn names(&self) -> Vec<&'static str> {
        [
            ("v", self.v),
            ("theta", self.theta),
            ("omega", self.omega),
            ("omega2", self.omega2),
            ("a", self.a),
        ]
        .into_iter()
        .filter_map(|(name, derived)| derived.then_some(name))
        .collect()
    }
}

/// A recorded motion: one entry per row in every column, SI units and radians, `t` strictly
/// increasing.
///
/// When `theta` was not recorded, `theta` and `omega` are empty and `derived.theta` is set
/// until [`Recording::simulate_swing`] fills them for a problem ([`super::evaluate`] does so
/// itself).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// Time (s).
    pub t: Vec<f64>,
    /// Trolley position (m).
    pub x: Vec<f64>,
    /// Trolley velocity (m/s).
    pub v: Vec<f64>,
    /// Trolley acceleration (m/s²). Entry `k` is the acceleration at the start of
    /// `[t_k, t_(k+1))` (module docs).
    pub a: Vec<f64>,
    /// Swing angle (rad).
    pub theta: Vec<f64>,
    /// Swing rate (rad/s).
    pub omega: Vec<f64>,
    /// The payload's angle and rate on the double pendulum (rad, rad/s), when recorded
    /// (`omega2` from `theta2` by differences when only `theta2` was).
    pub payload: Option<(Vec<f64>, Vec<f64>)>,
    /// Trolley jerk (m/s³) on `[t_k, t_(k+1))`, when recorded.
    pub jerk: Option<Vec<f64>>,
    /// The rope's length (m), when recorded ([`Columns::rope_length`]).
    pub rope_length: Option<Vec<f64>>,
    /// The rope's rate (m/s), when recorded.
    pub rope_rate: Option<Vec<f64>>,
    /// Which columns were derived.
    pub derived: Derived,
}

impl Recording {
    /// The recording of `columns`, with the missing trolley columns derived
    /// ([`super::derive`]). Checked: at least [`MIN_ROWS`] rows, one entry per row in every
    /// column, finite values, `t` strictly increasing.
    pub fn new(columns: Columns) -> Result<Self, Error> {
        check(&columns).map_err(in_code)?;
        Ok(Recording::from_columns(columns))
    }

    /// [`Recording::new`] for columns already checked (a parsed file).
    pub(crate) fn from_columns(c: Columns) -> Self {
        let mut derived = Derived::default();
        let v = c.v.unwrap_or_else(|| {
            derived.v = true;
            derive::central_difference(&c.t, &c.x)
        });
        let a = c.a.unwrap_or_else(|| {
            derived.a = true;
            derive::forward_difference(&c.t, &v)
        });
        let (theta, omega) = match c.theta {
            Some(theta) => {
                let omega = c.omega.unwrap_or_else(|| {
                    derived.omega = true;
                    derive::central_difference(&c.t, &theta)
                });
                (theta, omega)
            }
            None => {
                derived.theta = true;
                derived.omega = true;
                (Vec::new(), Vec::new())
            }
        };
        let payload = c.theta2.map(|theta2| {
            let omega2 = c.omega2.unwrap_or_else(|| {
                derived.omega2 = true;
                derive::central_difference(&c.t, &theta2)
            });
            (theta2, omega2)
        });
        Recording {
            t: c.t,
            x: c.x,
            v,
            a,
            theta,
            omega,
            payload,
            jerk: c.jerk,
            rope_length: c.rope_length,
            rope_rate: c.rope_rate,
            derived,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The jerk on row `k`'s interval: the recorded one when the acceleration is piecewise
    /// linear (both `a` and `jerk` recorded), else 0 (the acceleration is held).
    pub fn jerk_at(&self, k: usize) -> f64 {
        match &self.jerk {
            Some(j) if self.piecewise_linear_acceleration() => j[k],
            _ => 0.0,
        }
    }

    /// Whether the acceleration is piecewise linear (`a_k + jerk_k τ` on each interval): when
    /// both `a` and `jerk` were recorded. Otherwise `a_k` is held on each interval.
    pub fn piecewise_linear_acceleration(&self) -> bool {
        self.jerk.is_some() && !self.derived.a
    }

    /// When `theta` was not recorded (`derived.theta`), simulates `theta` and `omega` for
    /// `problem` (see [`super::derive::simulate_swing`]); otherwise does nothing.
    pub fn simulate_swing(&mut self, problem: &Problem) {
        if self.derived.theta && self.theta.is_empty() {
            let (theta, omega) = derive::simulate_swing(self, problem);
            self.theta = theta;
            self.omega = omega;
        }
    }

    /// Checks a recording built or changed in code (see [`Recording::new`]).
    pub fn check(&self) -> Result<(), Error> {
        let columns = Columns {
            t: self.t.clone(),
            x: self.x.clone(),
            v: Some(self.v.clone()),
            theta: (!self.theta.is_empty() || !self.derived.theta).then(|| self.theta.clone()),
            omega: (!self.omega.is_empty() || !self.derived.theta).then(|| self.omega.clone()),
            theta2: self.payload.as_ref().map(|p| p.0.clone()),
            omega2: self.payload.as_ref().map(|p| p.1.clone()),
            a: Some(self.a.clone()),
            jerk: self.jerk.clone(),
            rope_length: self.rope_length.clone(),
            rope_rate: self.rope_rate.clone(),
        };
        check(&columns).map_err(in_code)
    }
}

/// The error of a recording built in code (no file, no line).
fn in_code(kind: RecordingErrorKind) -> Error {
    Error::Recording {
        path: None,
        error: Box::new(RecordingError { line: None, kind }),
    }
}

/// The shape rules of [`Recording::new`].
fn check(c: &Columns) -> Result<(), RecordingErrorKind> {
    let rows = c.t.len();
    if rows < MIN_ROWS {
        return Err(RecordingErrorKind::TooFewRows {
            rows,
            needed: MIN_ROWS,
        });
    }
    let named: [(&'static str, Option<&Vec<f64>>); 11] = [
        ("t", Some(&c.t)),
        ("x", Some(&c.x)),
        ("v", c.v.as_ref()),
        ("theta", c.theta.as_ref()),
        ("omega", c.omega.as_ref()),
        ("theta2", c.theta2.as_ref()),
        ("omega2", c.omega2.as_ref()),
        ("a", c.a.as_ref()),
        ("jerk", c.jerk.as_ref()),
        ("rope_length", c.rope_length.as_ref()),
        ("rope_rate", c.rope_rate.as_ref()),
    ];
    if c.omega.is_some() && c.theta.is_none() {
        return Err(RecordingErrorKind::OmegaWithoutTheta);
    }
    if (c.theta2.is_some() && c.theta.is_none()) || (c.omega2.is_some() && c.theta2.is_none()) {
        return Err(RecordingErrorKind::PayloadWithoutHook);
    }
    for (column, values) in named {
        let Some(values) = values else { continue };
        if values.len() != rows {
            return Err(RecordingErrorKind::ColumnLength {
                column,
                len: values.len(),
                rows,
            });
        }
        if let Some(row) = values.iter().position(|v| !v.is_finite()) {
            return Err(RecordingErrorKind::NotFinite {
                column,
                row,
                value: values[row],
            });
        }
    }
    if let Some(k) = c.t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(RecordingErrorKind::NotIncreasing {
            row: k + 1,
            value: c.t[k + 1],
        });
    }
    Ok(())
}
