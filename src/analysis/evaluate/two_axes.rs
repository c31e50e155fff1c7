//! Judging a recorded motion of both axes against a two-axis problem
//! ([`crate::problem::TwoAxisProblem`]), its recording read by
//! [`crate::io::recording_file::load_two_axes`].
//!
//! The rules, over the rows `k` of the recording:
//!
//! * **Each axis** is judged by the one-axis rules ([`super`]) on its own problem (its drive's
//!   limits, its target, its start) against the minimum time of both axes: its arrival, its
//!   velocity, acceleration, jerk and overshoot, its maxima and residual swing. Its swing
//!   angle is the recorded one, or the one simulated from its trolley motion: linearized, the
//!   two swing planes decouple ([`crate::problem::TwoAxisProblem`]).
//! * **The swing**: with `planner.swing_limit = "per_axis"` each component is judged in its
//!   axis (C1, `|θ_a| ≤ limits.swing_angle`); with `"total"` the total `√(θ_x² + θ_y²)` is,
//!   at every row, instead (`total_swing`, broken when above the limit by more than
//!   [`LIMIT_TOLERANCE`]).
//! * **A straight path**: the payload's distance from the line at every row, the payload
//!   linearized at `(x + l θ_x, y + l θ_y)` and the line the planner's
//!   ([`crate::problem::TwoAxisProblem::line_direction`] through the payload's start), broken
//!   when above the position tolerance (`path`, the distance in m).
//! * **Arrival**: the later of the two axes' arrivals, none when either never arrives;
//!   `efficiency` is `minimum_time / arrival_time` as for one axis.
//! * **Verdict**: `passed` when both axes arrive and nothing above is broken; the command
//!   exits 0 then and 1 otherwise.
//!
//! The double pendulum on two axes is refused (two angles per axis, not yet).

use super::{judge, worst, EvaluateOptions, Evaluation, MinimumTime, Recording};
use crate::error::Error;
use crate::planner::two_axes::TwoAxisPlan;
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{Limit, PathShape, SwingLimit, TwoAxisProblem};
use serde::Serialize;

/// The axes' names, as files and reports write them.
pub const AXES: [&str; 2] = ["x", "y"];

/// A broken limit of a two-axis recording: its worst breach. JSON:
/// `{"axis", "limit", "time", "value"}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwoAxisViolation {
    /// `x` or `y` for a limit of one axis's drive or swing component; `None` (JSON `null`)
    /// for the total swing and the path.
    pub axis: Option<&'static str>,
    /// `swing`, `velocity`, `acceleration`, `jerk`, `overshoot` (of one axis), `total_swing`
    /// or `path`.
    pub limit: &'static str,
    /// Time of the worst breach (s), on the recording's clock.
    pub time: f64,
    /// The signed value there (one axis's, as [`super::Violation::value`]), the total swing
    /// (rad) or the distance from the line (m); `None` for an unbounded jerk.
    pub value: Option<f64>,
    /// The bound broken. Not in the JSON.
    #[serde(skip)]
    pub bound: f64,
}

/// The verdict on a two-axis recording. The JSON field names are an interface
/// ([`crate::io::report::evaluation::two_axis_evaluation_json`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoAxisEvaluation {
    /// Both axes arrive and nothing is broken.
    pub passed: bool,
    /// The later axis's arrival (s), from the first row; None if either never arrives.
    pub arrival_time: Option<f64>,
    /// craneplan's minimum time for the two-axis problem (s); None without an optimal plan.
    pub minimum_time: Option<f64>,
    /// `minimum_time / arrival_time`.
    pub efficiency: Option<f64>,
    /// Every broken limit: the total swing, the path, then each axis's.
    pub violations: Vec<TwoAxisViolation>,
    /// `max_k √(θ_x,k² + θ_y,k²)` (rad), whichever swing limit applies.
    pub max_total_swing: f64,
    /// The payload's largest distance from the line of a straight path (m); None on a free
    /// path.
    pub max_path_deviation: Option<f64>,
    /// Each axis's own evaluation (its `violations` of the swing left out with the total
    /// swing limited; its `minimum_time` both axes').
    pub axes: [Evaluation; 2],
}

/// Evaluates the recordings of both axes for `problem` against a plan already made for it.
/// See the module docs for the rules.
pub fn evaluate_two_axes_with_plan(
    problem: &TwoAxisProblem,
    recordings: &[Recording; 2],
    options: &EvaluateOptions,
    plan: &TwoAxisPlan,
) -> Result<TwoAxisEvaluation, Error> {
    problem.validate()?;
    if problem.axes[0].crane.is_double() {
        return Err(Error::invalid(
            "crane.rigging_length",
            "(set)",
            "evaluate on two axes does not support the double pendulum yet (two angles on each \
             axis); evaluate one axis's columns as a one-axis problem",
        ));
    }
    for r in recordings {
        r.check()?;
    }
    if recordings[0].t != recordings[1].t {
        return Err(Error::invalid_option(
            "--trajectory",
            "(two axes)",
            "both axes' recordings must share one time column",
        ));
    }
    let minimum = MinimumTime::of(plan.arrival_time(), plan.status(), plan.message());
    let mut completed = recordings.clone();
    let mut axes = Vec::with_capacity(2);
    for (axis, r) in problem.axes.iter().zip(&mut completed) {
        if r.derived.theta && r.theta.is_empty() {
            r.simulate_swing(axis);
        }
        axes.push(judge(axis, r, options, minimum.clone())?);
    }
    let [mut x, mut y]: [Evaluation; 2] = axes.try_into().expect("two axes");
    let [rx, ry] = &completed;
    let t = &rx.t;
    let mut violations = Vec::new();

    let totals: Vec<f64> = rx
        .theta
        .iter()
        .zip(&ry.theta)
        .map(|(a, b)| a.hypot(*b))
        .collect();
    let k = worst(&totals);
    let limit = problem.axes[0].limits.swing_angle;
    if problem.swing_limit == SwingLimit::Total {
        for axis in [&mut x, &mut y] {
            axis.violations.retain(|v| v.limit != Limit::Swing);
            axis.passed = axis.arrival_time.is_some() && axis.violations.is_empty();
        }
        if totals[k] > limit * (1.0 + LIMIT_TOLERANCE) {
            violations.push(TwoAxisViolation {
                axis: None,
                limit: "total_swing",
                time: t[k],
                value: Some(totals[k]),
                bound: limit,
            });
        }
    }
    let max_path_deviation = match problem.path {
        PathShape::Free => None,
        PathShape::Straight => {
            let l = problem.axes[0].crane.rope_length;
            let c = problem
                .line_direction()
                .expect("a validated straight path has a line");
            let p0 = [problem.payload_start(0), problem.payload_start(1)];
            let distances: Vec<f64> = (0..t.len())
                .map(|k| {
                    let p = [rx.x[k] + l * rx.theta[k], ry.x[k] + l * ry.theta[k]];
                    (c[0] * (p[1] - p0[1]) - c[1] * (p[0] - p0[0])).abs()
                })
                .collect();
            let k = worst(&distances);
            if distances[k] > options.position_tolerance {
                violations.push(TwoAxisViolation {
                    axis: None,
                    limit: "path",
                    time: t[k],
                    value: Some(distances[k]),
                    bound: options.position_tolerance,
                });
            }
            Some(distances[k])
        }
    };
    for (name, axis) in AXES.iter().zip([&x, &y]) {
        violations.extend(axis.violations.iter().map(|v| TwoAxisViolation {
            axis: Some(name),
            limit: v.limit.name(),
            time: v.time,
            value: v.value,
            bound: v.bound,
        }));
    }
    let arrival_time = match (x.arrival_time, y.arrival_time) {
        (Some(a), Some(b)) => Some(a.max(b)),
        _ => None,
    };
    let minimum_time = x.minimum_time;
    let efficiency = match (minimum_time, arrival_time) {
        (Some(_), Some(0.0)) => Some(1.0),
        (Some(minimum), Some(arrival)) => Some(minimum / arrival),
        _ => None,
    };
    Ok(TwoAxisEvaluation {
        passed: arrival_time.is_some() && violations.is_empty(),
        arrival_time,
        minimum_time,
        efficiency,
        violations,
        max_total_swing: totals[k],
        max_path_deviation,
        axes: [x, y],
    })
}
