//! Judging a recorded motion (an operator's log, another planner's output, a PLC trace)
//! against a problem's limits and against the minimum time craneplan plans for it.
//!
//! ```no_run
//! use craneplan::analysis::evaluate::{evaluate, EvaluateOptions};
//! use craneplan::io::{problem_file, recording_file};
//! use craneplan::PlanSettings;
//! let problem = problem_file::load("examples/paper-simulation.toml".as_ref())?;
//! let recording = recording_file::load("run.csv".as_ref())?;
//! let evaluation = evaluate(&problem, &recording, &EvaluateOptions::default(), &PlanSettings::default())?;
//! println!("passed: {}", evaluation.passed);
//! # Ok::<(), craneplan::Error>(())
//! ```
//!
//! The rules, over the rows `k = 0 … n−1` of the recording (its CSV form is in
//! [`crate::io::recording_file`], the derivation of missing columns in [`mod@derive`], how the
//! acceleration is read between rows in [`recording`]):
//!
//! * **Arrival**: the first row `k` such that at every row from `k` on
//!   `|x − x_f| ≤ position_tolerance` and `|v| ≤ velocity_tolerance`; `arrival_time` is
//!   `t_k − t_0`, counted from the first row. None (JSON `null`) when the last row is outside
//!   the tolerances. Nothing is known after the last row: a log that ends the instant the
//!   trolley stops arrives at its last row. The swing is not part of arrival; it is reported as
//!   `residual_swing`.
//! * **Minimum time**: `N* T` of craneplan's plan for the same problem, None when that plan is
//!   not optimal (a note says why). It is the least number of whole sample periods
//!   `T = planner.sample_period` in which the crane comes to rest exactly; a recording
//!   sampled more finely, or counted as arrived within the tolerances, may beat it by up to
//!   about one sample period without breaking a limit.
//! * **Efficiency**: `minimum_time / arrival_time`; 1 when the recording is at the target from
//!   its first row (`arrival_time = 0`); None when either time is None.
//! * **Limits**, checked at every row as craneplan's own verification does (between rows the
//!   swing of a recording may peak higher): swing (C1, `|θ| ≤ limits.swing_angle`), velocity
//!   (C2), acceleration (C3), jerk (C4, only when `limits.jerk` is set), each broken when
//!   `|value| > limit (1 + LIMIT_TOLERANCE)` ([`crate::planner::verify::LIMIT_TOLERANCE`]);
//!   and overshoot when `planner.no_overshoot`, broken when `s (x − x_f) > position_tolerance`
//!   with `s` the direction of the move. One [`Violation`] per broken limit, at the row of the
//!   worst breach (the first such row on a tie), with the signed value there: `θ`, `v`, `a`,
//!   `jerk`, or `x − x_f` for overshoot.
//! * **Jerk**, measured as `compare` measures it ([`crate::analysis::metrics`]): the recorded
//!   jerk where the acceleration is piecewise linear, 0 where it is held, and unbounded where
//!   it jumps between rows (by more than [`crate::analysis::metrics::JUMP_TOLERANCE`] relative to its size). An
//!   unbounded jerk is `max_jerk: null`, and with a jerk limit a violation whose `value` is
//!   `null`, at the largest jump. A finite-difference "jerk" of a held acceleration would only
//!   measure the sample period.
//! * **Maxima**: `max |θ|`, `max |v|`, `max |a|`, `max |jerk|` over the rows, whether or not a
//!   limit applies.
//! * **Residual swing**: the free-swing amplitude at the last row,
//!   `√(θ² + (ω/w)²)`, `w = √(g/l)` (rad), with hoisting `l` the rope's length at the last
//!   row (the hoist profile's time counted from the first row; the swing is simulated on the
//!   varying rope when not recorded, [`mod@derive`]).
//! * **The double pendulum** (`crane.rigging_length`): the hook's and the payload's angles
//!   are the recorded `theta` (the hook's) and `theta2` (the payload's), with `omega` and
//!   `omega2` (from the angles by differences when not recorded), as craneplan's own CSV
//!   writes them; when neither angle is recorded both are simulated from the recorded trolley
//!   motion ([`derive::double_pendulum_swing`]) from the start's swing (a `theta` without `theta2` is
//!   refused: it could be either angle, and `theta2` on a single pendulum is refused too);
//!   C1 is checked on both, `θ` in a violation is the angle with the
//!   larger magnitude at that row, `max_swing` is over both, and the residual swing is the
//!   largest angle the free swing left at the last row reaches
//!   ([`crate::crane::double_pendulum::DoublePendulum::free_swing_bound`]).
//! * **Verdict**: `passed` is true when the recording arrives and breaks no limit; the
//!   command's exit code is 0 then and 1 otherwise.
//!
//! Two axes are judged axis by axis by these rules, with the total swing and the path of
//! both ([`two_axes`]).

pub mod derive;
pub mod recording;
pub mod two_axes;

pub use recording::{Columns, Derived, Recording};

use crate::analysis::metrics::jumps;
use crate::crane::double_pendulum::DoublePendulum;
use crate::error::Error;
use crate::numbers::{self, approx};
use crate::planner::plan::{plan_with, Plan};
use crate::planner::settings::PlanSettings;
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{Limit, Limits, Problem};
use serde::Serialize;
use std::borrow::Cow;

/// Default arrival tolerance on position (m): 1 mm, the positioning accuracy of a well-tuned
/// automated crane, and far below what a load's placement needs.
pub const DEFAULT_POSITION_TOLERANCE: f64 = crate::analysis::ARRIVAL_POSITION_TOLERANCE;
/// Default arrival tolerance on velocity (m/s): 1 mm/s, at which the trolley drifts less
/// than the position tolerance in a second. A velocity derived from a noisy position trace
/// carries noise of about `resolution / (2 Δt)` (5 mm/s for 0.1 mm steps logged every 10 ms):
/// raise the tolerance for such traces.
pub const DEFAULT_VELOCITY_TOLERANCE: f64 = crate::analysis::ARRIVAL_VELOCITY_TOLERANCE;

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
    /// Checks that both tolerances are finite and ≥ 0; the error names the command-line flag.
    pub fn validate(&self) -> Result<(), Error> {
        for (option, value, unit) in [
            ("--position-tolerance", self.position_tolerance, "m"),
            ("--velocity-tolerance", self.velocity_tolerance, "m/s"),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::invalid_option(
                    option,
                    approx(value),
                    format!("must be a finite number >= 0 ({unit})"),
                ));
            }
        }
        Ok(())
    }
}

/// A broken limit: its worst breach. JSON: `{"limit", "time", "value"}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Violation {
    /// Which limit.
    pub limit: Limit,
    /// Time of the worst breach (s), on the recording's clock (its `t` column).
    pub time: f64,
    /// The signed value there (rad, m/s, m/s², m/s³; for overshoot `x − x_f` in m); `None`
    /// (JSON `null`) for an unbounded jerk.
    pub value: Option<f64>,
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
    /// The velocity target `v_f` (m/s), when the move ends at a speed (its position free).
    pub target_velocity: Option<f64>,
}

/// The verdict on a recording. The JSON field names are an interface (see
/// [`crate::io::report::evaluation::evaluation_json`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Arrives and breaks no limit (the command exits 0 then, 1 otherwise).
    pub passed: bool,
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
    /// `max |jerk|` (m/s³); None (JSON `null`) when the acceleration jumps between rows.
    pub max_jerk: Option<f64>,
    /// Free-swing amplitude at the last row (rad).
    pub residual_swing: f64,
    /// Arrival tolerance used on position (m).
    pub position_tolerance: f64,
    /// Arrival tolerance used on velocity (m/s).
    pub velocity_tolerance: f64,
    /// The columns derived rather than recorded, among `v, theta, omega, a`.
    pub derived_columns: Vec<&'static str>,
    /// Remarks: why there is no minimum time, a start that differs from the problem's, ...
    pub notes: Vec<String>,
    /// For the human report.
    #[serde(skip)]
    pub context: Context,
}

/// Evaluates `recording` for `problem`: plans the minimum time with `settings`, then
/// [`evaluate_with_plan`]. Errors for an invalid problem, options or recording.
pub fn evaluate(
    problem: &Problem,
    recording: &Recording,
    options: &EvaluateOptions,
    settings: &PlanSettings,
) -> Result<Evaluation, Error> {
    problem.validate()?;
    double_pendulum_swing_not_recorded(problem, recording)?;
    options.validate()?;
    recording.check()?;
    let plan = plan_with(problem, settings)?;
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
    let minimum = MinimumTime::of(plan.arrival_time(), plan.status(), plan.message());
    judge(problem, recording, options, minimum)
}

/// The minimum time a recording is measured against.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum MinimumTime {
    /// The optimal plan's arrival time (s).
    Planned(f64),
    /// No optimal plan; the note says why.
    Unknown(String),
}

impl MinimumTime {
    /// The arrival time of a plan of `status`, or the note for one that is not optimal
    /// (saying `message`).
    pub(crate) fn of(arrival: Option<f64>, status: crate::Status, message: Option<String>) -> Self {
        match arrival {
            Some(t) => MinimumTime::Planned(t),
            None => MinimumTime::Unknown(format!(
                "no minimum time: craneplan's plan for this problem is {}: {}",
                status.name(),
                message.unwrap_or_else(|| "no plan".into())
            )),
        }
    }
}

/// Evaluates `recording` for `problem` against `minimum`.
pub(crate) fn judge(
    problem: &Problem,
    recording: &Recording,
    options: &EvaluateOptions,
    minimum: MinimumTime,
) -> Result<Evaluation, Error> {
    problem.validate()?;
    double_pendulum_swing_not_recorded(problem, recording)?;
    options.validate()?;
    recording.check()?;
    let double = DoublePendulum::of(&problem.crane);
    let r: Cow<Recording> =
        if double.is_none() && recording.derived.theta && recording.theta.is_empty() {
            let mut completed = recording.clone();
            completed.simulate_swing(problem);
            Cow::Owned(completed)
        } else {
            Cow::Borrowed(recording)
        };
    let n = r.len();
    let mut notes = Vec::new();

    // A velocity target arrives at its speed, anywhere.
    let xf = problem.target.position;
    let v_f = problem.target.end_velocity();
    let arrived = (0..n)
        .rev()
        .take_while(|&k| {
            xf.is_none_or(|xf| (r.x[k] - xf).abs() <= options.position_tolerance)
                && (r.v[k] - v_f).abs() <= options.velocity_tolerance
        })
        .last();
    let arrival_time = arrived.map(|k| r.t[k] - r.t[0]);
    if arrived.is_none() {
        notes.push(match xf {
            Some(xf) => format!(
                "no arrival: at the last row (t = {} s) x - x_f = {} m and v = {} m/s, \
                 tolerances {} m and {} m/s",
                approx(r.t[n - 1]),
                approx(r.x[n - 1] - xf),
                approx(r.v[n - 1]),
                approx(options.position_tolerance),
                approx(options.velocity_tolerance)
            ),
            None => format!(
                "no arrival: at the last row (t = {} s) v - v_f = {} m/s, tolerance {} m/s",
                approx(r.t[n - 1]),
                approx(r.v[n - 1] - v_f),
                approx(options.velocity_tolerance)
            ),
        });
    }

    let minimum_time = match minimum {
        MinimumTime::Planned(t) => Some(t),
        MinimumTime::Unknown(note) => {
            notes.push(note);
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
                value: Some(values[k]),
                bound,
            });
        }
        values[k].abs()
    };
    // On the double pendulum both angles are the recorded ones, or else the simulated ones;
    // each row judged by the larger.
    let both = double.as_ref().map(|d| match &r.payload {
        Some((theta2, omega2)) => [
            r.theta.clone(),
            r.omega.clone(),
            theta2.clone(),
            omega2.clone(),
        ],
        None => derive::double_pendulum_swing(&r, problem, d),
    });
    let swing: Cow<[f64]> = match &both {
        Some([theta1, _, theta2, _]) => theta1
            .iter()
            .zip(theta2)
            .map(|(a, b)| if b.abs() > a.abs() { *b } else { *a })
            .collect::<Vec<f64>>()
            .into(),
        None => Cow::Borrowed(r.theta.as_slice()),
    };
    let max_swing = check(Limit::Swing, &swing, lim.swing_angle);
    let max_velocity = check(Limit::Velocity, &r.v, lim.velocity);
    let max_acceleration = check(Limit::Acceleration, &r.a, lim.acceleration);
    let max_jerk = match largest_jump(&r) {
        Some(k) => {
            if let Some(bound) = lim.jerk {
                violations.push(Violation {
                    limit: Limit::Jerk,
                    time: r.t[k + 1],
                    value: None,
                    bound,
                });
            }
            None
        }
        None => {
            let jerks: Vec<f64> = (0..n).map(|k| r.jerk_at(k)).collect();
            Some(check(
                Limit::Jerk,
                &jerks,
                lim.jerk.unwrap_or(f64::INFINITY),
            ))
        }
    };
    if let (true, Some(xf)) = (problem.planner.no_overshoot, xf) {
        let s = problem.direction();
        let past: Vec<f64> = r.x.iter().map(|x| s * (x - xf)).collect();
        let k = (0..n).fold(0, |best, k| if past[k] > past[best] { k } else { best });
        if past[k] > options.position_tolerance {
            violations.push(Violation {
                limit: Limit::Overshoot,
                time: r.t[k],
                value: Some(r.x[k] - xf),
                bound: options.position_tolerance,
            });
        }
    }

    let residual_swing = match (&double, &both) {
        (Some(d), Some([theta1, omega1, theta2, omega2])) => {
            d.free_swing_bound(&[theta1[n - 1], omega1[n - 1], theta2[n - 1], omega2[n - 1]])
        }
        _ => {
            // On the rope as it is at the last row (hoisting: counted from the first row).
            let length = problem.rope_profile().length(r.t[n - 1] - r.t[0]);
            let w = (problem.crane.gravity / length).sqrt();
            r.theta[n - 1].hypot(r.omega[n - 1] / w)
        }
    };

    start_notes(problem, &r, options, &mut notes);
    rope_notes(problem, &r, &mut notes);
    if let Some(robust) = &problem.robust {
        notes.push(format!(
            "with [robust] the recording is judged on crane.rope_length = {} m, not over the \
             range {} to {} m; minimum_time is the least time of a plan that holds the whole \
             range",
            approx(problem.crane.rope_length),
            approx(robust.rope_length_min),
            approx(robust.rope_length_max),
        ));
    }
    if lim.jerk.is_some() && max_jerk.is_none() && !r.piecewise_linear_acceleration() {
        notes.push(
            "the recording has no jerk column, so its acceleration is held over each row and \
             every change of it is a jump: record a and jerk to check C4 on a continuous \
             acceleration"
                .to_string(),
        );
    }
    if efficiency.is_some_and(|e| e > 1.0) {
        notes.push(if violations.is_empty() {
            format!(
                "efficiency > 1: the recording counts as arrived within the tolerances, \
                 while the minimum is for exact rest in whole sample periods of {} s",
                approx(problem.planner.sample_period)
            )
        } else {
            "efficiency > 1: the recording arrives before the minimum time, and it breaks limits"
                .to_string()
        });
    }

    Ok(Evaluation {
        passed: arrival_time.is_some() && violations.is_empty(),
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
            target_velocity: problem.target.velocity,
        },
    })
}

/// The row `k` after whose interval the acceleration jumps the most, if it jumps at all:
/// `a_(k+1)` differs from `a_k + jerk_k (t_(k+1) − t_k)` ([`jumps`]).
fn largest_jump(r: &Recording) -> Option<usize> {
    let end = |k: usize| r.a[k] + r.jerk_at(k) * (r.t[k + 1] - r.t[k]);
    let size = |k: usize| (r.a[k + 1] - end(k)).abs();
    let mut largest: Option<usize> = None;
    for k in (0..r.len() - 1).filter(|&k| jumps(end(k), r.a[k + 1])) {
        // The first of equal jumps, as every other worst breach.
        if largest.is_none_or(|best| size(k) > size(best)) {
            largest = Some(k);
        }
    }
    largest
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

/// Refuses a recorded `theta` on the double pendulum (module docs).
fn double_pendulum_swing_not_recorded(
    problem: &Problem,
    recording: &Recording,
) -> Result<(), Error> {
    match (problem.crane.rigging_length, &recording.payload) {
        (Some(rigging), None) if !recording.derived.theta => Err(Error::invalid(
            "crane.rigging_length",
            approx(rigging),
            "on the double pendulum a recorded theta (the hook's angle) needs theta2 (the \
             payload's) too, as craneplan writes them; or leave out theta and omega to have \
             both angles simulated from the trolley motion (m)",
        )),
        (None, Some(_)) => Err(Error::Recording {
            path: None,
            error: Box::new(crate::error::RecordingError {
                line: None,
                kind: crate::error::RecordingErrorKind::PayloadWithoutHook,
            }),
        }),
        _ => Ok(()),
    }
}

/// Differences larger than this (m, m/s) between a recorded rope column and the problem's
/// rope are noted.
pub const ROPE_TOLERANCE: f64 = 1e-6;

/// Notes on recorded rope columns that differ from the rope the problem prescribes (the
/// hoist profile, its time counted from the first row): the swing is judged on the problem's.
fn rope_notes(problem: &Problem, r: &Recording, notes: &mut Vec<String>) {
    let profile = problem.rope_profile();
    for (name, unit, column, part) in [
        ("rope_length", "m", &r.rope_length, 0),
        ("rope_rate", "m/s", &r.rope_rate, 1),
    ] {
        let Some(values) = column else { continue };
        let differences = values.iter().zip(&r.t).map(|(value, t)| {
            let (l, rate, _) = profile.at(t - r.t[0]);
            ((value - [l, rate][part]).abs(), *t)
        });
        let (worst, at) = differences.fold((0.0, r.t[0]), |m, d| if d.0 > m.0 { d } else { m });
        if worst > ROPE_TOLERANCE {
            notes.push(format!(
                "the recorded {name} differs from the problem's rope by up to {} {unit} (at t = \
                 {} s): the swing is judged on the problem's rope",
                numbers::sci(worst, 3),
                approx(at)
            ));
        }
    }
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
            approx(r.t[0])
        ));
    }
    let s = &problem.start;
    if (r.x[0] - s.position).abs() > options.position_tolerance {
        notes.push(format!(
            "the recording starts at x = {} m, the problem at start.position = {} m: \
             minimum_time is for the problem's move",
            approx(r.x[0]),
            approx(s.position)
        ));
    }
    // A derived v_0 is a difference, not a measurement: only a recorded one is compared.
    if !r.derived.v && (r.v[0] - s.velocity).abs() > options.velocity_tolerance {
        notes.push(format!(
            "the recording starts at v = {} m/s, the problem at start.velocity = {} m/s: \
             minimum_time is for the problem's move",
            approx(r.v[0]),
            approx(s.velocity)
        ));
    }
}
