//! Judging a recorded motion (an operator's log, another planner's output, a PLC trace)
//! against a problem's limits and against the minimum time craneplan plans for it.
//!
//! ```no_run
//! use craneplan::analysis::evaluate::{evaluate, read_csv, EvaluateOptions};
//! use craneplan::io::report::evaluation::evaluation_table;
//! let problem = craneplan::io::problem_file::load("examples/paper-simulation.toml".as_ref())?;
//! let text = std::fs::read_to_string("run.csv").expect("readable");
//! let recording = read_csv(&text).map_err(|m| format!("run.csv: {m}")).expect("valid CSV");
//! let evaluation = evaluate(&problem, &recording, &EvaluateOptions::default())?;
//! print!("{}", evaluation_table(&evaluation));
//! # Ok::<(), craneplan::Error>(())
//! ```
//!
//! The rules, over the rows `k = 0 … n−1` of the recording (its CSV form and the derivation of
//! missing columns are in [`recording`] and [`mod@derive`]):
//!
//! * **Arrival**: the first row `k` such that at every row from `k` on
//!   `|x − x_f| ≤ position_tolerance` and `|v| ≤ velocity_tolerance`; `arrival_time` is
//!   `t_k − t_0`, counted from the first row. None (JSON `null`) when the last row is outside
//!   the tolerances. Nothing is known after the last row: a log that ends the instant the
//!   trolley stops arrives at its last row. The swing is not part of arrival; it is reported as
//!   `residual_swing`.
//! * **Minimum time**: `N* T` of [`crate::plan()`] for the same problem, None when that plan is
//!   not optimal (a note says why). It is the least number of whole sample periods
//!   `T = planner.sample_period` in which the crane comes to rest exactly; a recording
//!   sampled more finely, or counted as arrived within the tolerances, may beat it by up to
//!   about one sample period without breaking a limit.
//! * **Efficiency**: `minimum_time / arrival_time`; 1 when the recording is at the target from
//!   its first row (`arrival_time = 0`); None when either time is None.
//! * **Limits**, checked at every row as craneplan's own verification does (between rows the
//!   swing of a recording may peak higher): swing (C1, `|θ| ≤ limits.swing_angle`), velocity
//!   (C2), acceleration (C3), jerk (C4, only when `limits.jerk` is set), each broken when
//!   `|value| > limit (1 + LIMIT_TOLERANCE)` ([`crate::planner::verify::LIMIT_TOLERANCE`]); and
//!   overshoot when `planner.no_overshoot`, broken when `s (x − x_f) > position_tolerance`
//!   with `s` the direction of the move. One [`Violation`] per broken limit, at the row of the
//!   worst breach (the first such row on a tie), with the signed value there: `θ`, `v`, `a`,
//!   `jerk`, or `x − x_f` for overshoot.
//! * **Maxima**: `max |θ|`, `max |v|`, `max |a|`, `max |jerk|` over the rows, whether or not a
//!   limit applies.
//! * **Residual swing**: the free-swing amplitude at the last row,
//!   `√(θ² + (ω/w)²)`, `w = √(g/l)` (rad).

pub mod derive;
pub mod recording;

pub use recording::{read_csv, Derived, Recording};

use crate::error::Error;
use crate::planner::plan::{Plan, Status};
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{Limits, Problem};
use serde::Serialize;
use std::borrow::Cow;

/// Default arrival tolerance on position (m): 1 mm, the positioning accuracy of a well-tuned
/// automated crane, and far below what a load's placement needs.
pub const DEFAULT_POSITION_TOLERANCE: f64 = 1e-3;
/// Default arrival tolerance on velocity (m/s): 1 mm/s, at which the trolley drifts less
/// than the position tolerance in a second. A velocity derived from a noisy position trace
/// carries noise of about `resolution / (2 Δt)` (5 mm/s for 0.1 mm steps logged every 10 ms):
/// raise the tolerance for such traces.
pub const DEFAULT_VELOCITY_TOLERANCE: f64 = 1e-3;

/// Settings of an evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaluateOptions {
    /// Arrival tolerance `|x − x_f|` (m), ≥ 0; also the overshoot allowed (m).
    pub position_tolerance: f64,
    /// Arrival tolerance `|v|` (m/s), ≥ 0.
    pub velocity_tolerance: f64,
}

impl Default for EvaluateOptions {
    fn default() -> Self {
        EvaluateOptions {
            position_tolerance: DEFAULT_POSITION_TOLERANCE,
            velocity_tolerance: DEFAULT_VELOCITY_TOLERANCE,
        }
    }
}

impl EvaluateOptions {
    /// Checks that both tolerances are finite and ≥ 0.
    pub fn validate(&self) -> Result<(), Error> {
        for (key, value, unit) in [
            ("position_tolerance", self.position_tolerance, "m"),
            ("velocity_tolerance", self.velocity_tolerance, "m/s"),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::invalid(
                    key,
                    value,
                    format!("must be a finite number >= 0 ({unit})"),
                ));
            }
        }
        Ok(())
    }
}

/// A limit a motion can break. Serialized as its [`Limit::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// C1, `|θ| ≤ limits.swing_angle` (rad).
    Swing,
    /// C2, `|v| ≤ limits.velocity` (m/s).
    Velocity,
    /// C3, `|a| ≤ limits.acceleration` (m/s²).
    Acceleration,
    /// C4, `|jerk| ≤ limits.jerk` (m/s³).
    Jerk,
    /// `planner.no_overshoot`: never pass the target (m).
    Overshoot,
}

impl Limit {
    /// `swing`, `velocity`, `acceleration`, `jerk` or `overshoot`.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Swing => "swing",
            Limit::Velocity => "velocity",
            Limit::Acceleration => "acceleration",
            Limit::Jerk => "jerk",
            Limit::Overshoot => "overshoot",
        }
    }
}

/// A broken limit: its worst breach. JSON: `{"limit", "time", "value"}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Violation {
    /// Which limit.
    pub limit: Limit,
    /// Time of the worst breach (s), on the recording's clock (its `t` column).
    pub time: f64,
    /// The signed value there (rad, m/s, m/s², m/s³; for overshoot `x − x_f` in m).
    pub value: f64,
    /// The limit's bound (for overshoot, the position tolerance). Not in the JSON.
    #[serde(skip)]
    pub bound: f64,
}

/// What the human report needs beside the interface fields. Not in the JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct Context {
    /// The problem's limits.
    pub limits: Limits,
    /// `planner.no_overshoot`.
    pub no_overshoot: bool,
    /// `planner.sample_period` (s), of the minimum-time plan.
    pub sample_period: f64,
    /// Number of rows.
    pub rows: usize,
    /// First and last `t` (s).
    pub span: (f64, f64),
}

/// The verdict on a recording. The JSON field names are an interface (see [`crate::io::report::evaluation::evaluation_json`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// When it stays at the target, from its first row (s); None if it never does.
    pub arrival_time: Option<f64>,
    /// craneplan's minimum time for the problem (s); None when there is no optimal plan.
    pub minimum_time: Option<f64>,
    /// `minimum_time / arrival_time`.
    pub efficiency: Option<f64>,
    /// Every broken limit, in the order swing, velocity, acceleration, jerk, overshoot.
    pub violations: Vec<Violation>,
    /// `max |θ|` (rad).
    pub max_swing: f64,
    /// `max |v|` (m/s).
    pub max_velocity: f64,
    /// `max |a|` (m/s²).
    pub max_acceleration: f64,
    /// `max |jerk|` (m/s³).
    pub max_jerk: f64,
    /// Free-swing amplitude at the last row (rad).
    pub residual_swing: f64,
    /// Arrival tolerance used on position (m).
    pub position_tolerance: f64,
    /// Arrival tolerance used on velocity (m/s).
    pub velocity_tolerance: f64,
    /// The columns derived rather than recorded, among `v, theta, omega, a, jerk`.
    pub derived_columns: Vec<&'static str>,
    /// Remarks: why there is no minimum time, a start that differs from the problem's, ...
    pub notes: Vec<String>,
    /// For the human report.
    #[serde(skip)]
    pub context: Context,
}

/// Evaluates `recording` for `problem`: plans the minimum time with [`crate::plan()`], then
/// [`evaluate_with_plan`]. Errors for an invalid problem, options or recording.
pub fn evaluate(
    problem: &Problem,
    recording: &Recording,
    options: &EvaluateOptions,
) -> Result<Evaluation, Error> {
    problem.validate()?;
    options.validate()?;
    check_recording(recording)?;
    let plan = crate::plan(problem)?;
    evaluate_with_plan(problem, recording, options, &plan)
}

/// Evaluates `recording` for `problem` against a plan already made for the same problem
/// (its arrival time is the minimum). See the module docs for the rules.
pub fn evaluate_with_plan(
    problem: &Problem,
    recording: &Recording,
    options: &EvaluateOptions,
    plan: &Plan,
) -> Result<Evaluation, Error> {
    problem.validate()?;
    options.validate()?;
    check_recording(recording)?;
    let r: Cow<Recording> = if recording.derived.theta {
        let mut completed = recording.clone();
        completed.simulate_swing(problem);
        Cow::Owned(completed)
    } else {
        Cow::Borrowed(recording)
    };
    let n = r.len();
    let mut notes = Vec::new();

    let xf = problem.target.position;
    let arrived = (0..n)
        .rev()
        .take_while(|&k| {
            (r.x[k] - xf).abs() <= options.position_tolerance
                && r.v[k].abs() <= options.velocity_tolerance
        })
        .last();
    let arrival_time = arrived.map(|k| r.t[k] - r.t[0]);
    if arrived.is_none() {
        notes.push(format!(
            "no arrival: at the last row (t = {} s) x - x_f = {:e} m and v = {:e} m/s, \
             tolerances {} m and {} m/s",
            r.t[n - 1],
            r.x[n - 1] - xf,
            r.v[n - 1],
            options.position_tolerance,
            options.velocity_tolerance
        ));
    }

    let minimum_time = match plan.status {
        Status::Optimal => plan.arrival_time(),
        status => {
            notes.push(format!(
                "no minimum time: craneplan's plan for this problem is {}: {}",
                status.name(),
                plan.message.as_deref().unwrap_or("no plan")
            ));
            None
        }
    };
    let efficiency = match (minimum_time, arrival_time) {
        (Some(_), Some(0.0)) => Some(1.0),
        (Some(minimum), Some(arrival)) => Some(minimum / arrival),
        _ => None,
    };

    let lim = &problem.limits;
    let mut violations = Vec::new();
    let mut check = |limit: Limit, values: &[f64], bound: f64| -> f64 {
        let k = worst(values);
        if values[k].abs() > bound * (1.0 + LIMIT_TOLERANCE) {
            violations.push(Violation {
                limit,
                time: r.t[k],
                value: values[k],
                bound,
            });
        }
        values[k].abs()
    };
    let max_swing = check(Limit::Swing, &r.theta, lim.swing_angle);
    let max_velocity = check(Limit::Velocity, &r.v, lim.velocity);
    let max_acceleration = check(Limit::Acceleration, &r.a, lim.acceleration);
    let max_jerk = check(Limit::Jerk, &r.jerk, lim.jerk.unwrap_or(f64::INFINITY));
    if problem.planner.no_overshoot {
        let s = problem.direction();
        let past: Vec<f64> = r.x.iter().map(|x| s * (x - xf)).collect();
        let k = (0..n).fold(0, |best, k| if past[k] > past[best] { k } else { best });
        if past[k] > options.position_tolerance {
            violations.push(Violation {
                limit: Limit::Overshoot,
                time: r.t[k],
                value: r.x[k] - xf,
                bound: options.position_tolerance,
            });
        }
    }

    let w = problem.swing_frequency();
    let residual_swing = r.theta[n - 1].hypot(r.omega[n - 1] / w);

    start_notes(problem, &r, options, &mut notes);
    if efficiency.is_some_and(|e| e > 1.0) {
        notes.push(if violations.is_empty() {
            format!(
                "efficiency > 1: the recording counts as arrived within the tolerances, \
                 while the minimum is for exact rest in whole sample periods of {} s",
                problem.planner.sample_period
            )
        } else {
            "efficiency > 1: the recording arrives before the minimum time, and it breaks limits"
                .to_string()
        });
    }

    Ok(Evaluation {
        arrival_time,
        minimum_time,
        efficiency,
        violations,
        max_swing,
        max_velocity,
        max_acceleration,
        max_jerk,
        residual_swing,
        position_tolerance: options.position_tolerance,
        velocity_tolerance: options.velocity_tolerance,
        derived_columns: recording.derived.names(),
        notes,
        context: Context {
            limits: *lim,
            no_overshoot: problem.planner.no_overshoot,
            sample_period: problem.planner.sample_period,
            rows: n,
            span: (r.t[0], r.t[n - 1]),
        },
    })
}

/// Index of the largest `|value|`, the first one on a tie.
fn worst(values: &[f64]) -> usize {
    let mut best = 0;
    for (k, v) in values.iter().enumerate() {
        if v.abs() > values[best].abs() {
            best = k;
        }
    }
    best
}

/// Notes on a recording that does not start where the problem does.
fn start_notes(
    problem: &Problem,
    r: &Recording,
    options: &EvaluateOptions,
    notes: &mut Vec<String>,
) {
    if r.t[0] != 0.0 {
        notes.push(format!(
            "the recording starts at t = {} s: arrival_time counts from there, violation \
             times are on the recording's clock",
            r.t[0]
        ));
    }
    let s = &problem.start;
    if (r.x[0] - s.position).abs() > options.position_tolerance {
        notes.push(format!(
            "the recording starts at x = {} m, the problem at start.position = {} m: \
             minimum_time is for the problem's move",
            r.x[0], s.position
        ));
    }
    // A derived v_0 is a difference, not a measurement: only a recorded one is compared.
    if !r.derived.v && (r.v[0] - s.velocity).abs() > options.velocity_tolerance {
        notes.push(format!(
            "the recording starts at v = {} m/s, the problem at start.velocity = {} m/s: \
             minimum_time is for the problem's move",
            r.v[0], s.velocity
        ));
    }
}

/// Checks the shape of a recording built by hand: at least 2 rows, one entry per row in every
/// column (`theta`, `omega` may be empty when `derived.theta`), finite values, `t` strictly
/// increasing.
fn check_recording(r: &Recording) -> Result<(), Error> {
    let n = r.len();
    if n < recording::MIN_ROWS {
        return Err(Error::invalid(
            "recording.t",
            format!("{n} rows"),
            format!("a recording needs at least {} rows", recording::MIN_ROWS),
        ));
    }
    let swing_pending = r.derived.theta;
    let columns: [(&str, &[f64], bool); 7] = [
        ("t", &r.t, false),
        ("x", &r.x, false),
        ("v", &r.v, false),
        ("theta", &r.theta, swing_pending),
        ("omega", &r.omega, swing_pending),
        ("a", &r.a, false),
        ("jerk", &r.jerk, false),
    ];
    for (name, values, may_be_empty) in columns {
        let key = format!("recording.{name}");
        if values.len() != n && !(may_be_empty && values.is_empty()) {
            return Err(Error::invalid(
                &key,
                format!("{} entries", values.len()),
                format!("must have one entry per row of recording.t ({n})"),
            ));
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                &format!("{key}[{k}]"),
                values[k],
                "must be a finite number",
            ));
        }
    }
    if let Some(k) = r.t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            &format!("recording.t[{}]", k + 1),
            r.t[k + 1],
            format!(
                "must be after recording.t[{k}] = {} (rows in time order)",
                r.t[k]
            ),
        ));
    }
    Ok(())
}
