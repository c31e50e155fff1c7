//! An [`Evaluation`] for programs (JSON) and for people (a table, angles in degrees).
//!
//! The JSON field names are an interface: `craneplan_version`, `passed` (arrives and breaks
//! no limit), `arrival_time`, `minimum_time`, `efficiency` (each `null` when unknown),
//! `violations` (a list of `{"limit", "time", "value"}`, `limit` one of `swing`, `velocity`,
//! `acceleration`, `jerk`, `overshoot`; `value` is `null` for an unbounded jerk),
//! `max_swing`, `max_velocity`, `max_acceleration`, `max_jerk` (`null` when unbounded),
//! `residual_swing`, `position_tolerance`, `velocity_tolerance`, `derived_columns` and
//! `notes`. SI units, radians.
//!
//! On two axes ([`two_axis_evaluation_json`]): `craneplan_version`, `passed`,
//! `arrival_time`, `minimum_time`, `efficiency`, `violations` (each
//! `{"axis", "limit", "time", "value"}`: `axis` `x`, `y` or `null`, `limit` one of the above
//! or `total_swing`, `path`), `max_total_swing`, `max_path_deviation` (`null` on a free path)
//! and `axes` (`{"x": …, "y": …}`, each axis's evaluation with the fields above).

use crate::analysis::evaluate::two_axes::{TwoAxisEvaluation, AXES};
use crate::analysis::evaluate::{Evaluation, Violation};
use crate::numbers::{approx, fixed};
use crate::problem::Limit;
use serde::Serialize;

#[derive(Serialize)]
struct Document<'a> {
    craneplan_version: &'static str,
    #[serde(flatten)]
    evaluation: &'a Evaluation,
}

/// The evaluation as pretty-printed JSON with a trailing newline.
pub fn evaluation_json(evaluation: &Evaluation) -> String {
    let doc = Document {
        craneplan_version: crate::VERSION,
        evaluation,
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("the evaluation serializes");
    text.push('\n');
    text
}

/// The evaluation as a text report for a person: the verdict, the times, the extremes
/// against the limits, a line per violation, then the notes. Angles in degrees, labelled.
pub fn evaluation_table(ev: &Evaluation) -> String {
    let cx = &ev.context;
    let lim = &cx.limits;
    let derived = match ev.derived_columns.as_slice() {
        [] => "none".to_string(),
        names => names.join(", "),
    };
    let tolerances = match cx.target_velocity {
        None => format!(
            "{} m of the target and {} m/s of rest",
            approx(ev.position_tolerance),
            approx(ev.velocity_tolerance)
        ),
        Some(v_f) => format!(
            "{} m/s of the target velocity {} m/s",
            approx(ev.velocity_tolerance),
            approx(v_f)
        ),
    };
    let mut lines = vec![
        format!(
            "craneplan: evaluation of a recorded motion ({} rows, t = {} to {} s; derived: {derived})",
            cx.rows,
            approx(cx.span.0),
            approx(cx.span.1)
        ),
        format!(
            "  verdict           {}",
            if ev.passed {
                "passed: arrives and keeps every limit"
            } else {
                "failed: see the violations and the arrival"
            }
        ),
        match ev.arrival_time {
            Some(t) => format!("  arrival time      {} s  (stays within {tolerances})", fixed(t, 4)),
            None => format!("  arrival time      never  (not within {tolerances} at the end)"),
        },
        match ev.minimum_time {
            Some(t) => format!(
                "  minimum time      {} s  (craneplan's plan, sample period {} s)",
                fixed(t, 4),
                approx(cx.sample_period)
            ),
            None => "  minimum time      unknown  (see the notes)".to_string(),
        },
        match ev.efficiency {
            Some(e) => format!("  efficiency        {} %  (minimum / arrival)", fixed(100.0 * e, 2)),
            None => "  efficiency        unknown".to_string(),
        },
        format!(
            "  max |swing|       {} deg  (limit {} deg)",
            fixed(ev.max_swing.to_degrees(), 4),
            limit_value(Limit::Swing, lim.swing_angle)
        ),
        format!(
            "  max |velocity|    {} m/s  (limit {} m/s)",
            fixed(ev.max_velocity, 4),
            approx(lim.velocity)
        ),
        format!(
            "  max |accel.|      {} m/s^2  (limit {} m/s^2)",
            fixed(ev.max_acceleration, 4),
            approx(lim.acceleration)
        ),
        {
            let measured = match ev.max_jerk {
                Some(j) => format!("{} m/s^3", fixed(j, 4)),
                None => "unbounded (the acceleration jumps between rows)".to_string(),
            };
            match lim.jerk {
                Some(j) => format!("  max |jerk|        {measured}  (limit {} m/s^3)", approx(j)),
                None => format!("  max |jerk|        {measured}  (no limit)"),
            }
        },
        format!(
            "  residual swing    {} deg  (the largest angle the free swing left at the last row reaches)",
            fixed(ev.residual_swing.to_degrees(), 4)
        ),
    ];
    if cx.no_overshoot && !ev.violations.iter().any(|v| v.limit == Limit::Overshoot) {
        lines.push("  overshoot         none".to_string());
    }
    if ev.violations.is_empty() {
        lines.push("  violations        none".to_string());
    }
    lines.extend(ev.violations.iter().map(violation_line));
    lines.extend(ev.notes.iter().map(|n| format!("  note              {n}")));
    lines.join("\n") + "\n"
}

/// Where a violation happened: the recording's own time of the row, as written.
fn at_time(time: f64) -> String {
    format!("at t = {} s", approx(time))
}

/// A limit as the problem gives it: in its unit as written, a swing limit in degrees to 4
/// decimals (its radians converted).
fn limit_value(limit: Limit, bound: f64) -> String {
    match limit {
        Limit::Swing => fixed(bound.to_degrees(), 4),
        _ => approx(bound),
    }
}

/// `violation         swing -6.2000 deg at t = 3.2 s  (limit 5.7296 deg, 8.21 % over)`.
fn violation_line(v: &Violation) -> String {
    let at = at_time(v.time);
    let Some(value) = v.value else {
        return format!(
            "  violation         {} unbounded (the acceleration jumps) {at}  (limit {} {})",
            v.limit.name(),
            approx(v.bound),
            v.limit.unit()
        );
    };
    if v.limit == Limit::Overshoot {
        return format!(
            "  violation         overshoot x - x_f = {} m {at}  (tolerance {} m)",
            fixed(value, 4),
            approx(v.bound)
        );
    }
    let over = 100.0 * (value.abs() / v.bound - 1.0);
    let (value, unit) = match v.limit {
        Limit::Swing => (value.to_degrees(), "deg"),
        limit => (value, limit.unit()),
    };
    format!(
        "  violation         {} {} {unit} {at}  (limit {} {unit}, {} % over)",
        v.limit.name(),
        fixed(value, 4),
        limit_value(v.limit, v.bound),
        fixed(over, 2)
    )
}

#[derive(Serialize)]
struct TwoAxisDocument<'a> {
    craneplan_version: &'static str,
    passed: bool,
    arrival_time: Option<f64>,
    minimum_time: Option<f64>,
    efficiency: Option<f64>,
    violations: &'a [crate::analysis::evaluate::two_axes::TwoAxisViolation],
    max_total_swing: f64,
    max_path_deviation: Option<f64>,
    axes: ByAxis<'a>,
}

#[derive(Serialize)]
struct ByAxis<'a> {
    x: &'a Evaluation,
    y: &'a Evaluation,
}

/// The two-axis evaluation as pretty-printed JSON with a trailing newline (module docs).
pub fn two_axis_evaluation_json(ev: &TwoAxisEvaluation) -> String {
    let doc = TwoAxisDocument {
        craneplan_version: crate::VERSION,
        passed: ev.passed,
        arrival_time: ev.arrival_time,
        minimum_time: ev.minimum_time,
        efficiency: ev.efficiency,
        violations: &ev.violations,
        max_total_swing: ev.max_total_swing,
        max_path_deviation: ev.max_path_deviation,
        axes: ByAxis {
            x: &ev.axes[0],
            y: &ev.axes[1],
        },
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("the evaluation serializes");
    text.push('\n');
    text
}

/// The two-axis evaluation for a person: the verdict and times of the move, the total swing
/// and the path, the coupled violations, then each axis's own report, indented.
pub fn two_axis_evaluation_table(ev: &TwoAxisEvaluation) -> String {
    let limit = ev.axes[0].context.limits.swing_angle;
    let mut lines = vec![
        "craneplan: evaluation of a recorded motion of two axes".to_string(),
        format!(
            "  verdict           {}",
            if ev.passed {
                "passed: both axes arrive and keep every limit"
            } else {
                "failed: see the violations and the arrival"
            }
        ),
        match ev.arrival_time {
            Some(t) => format!("  arrival time      {} s  (the later axis)", fixed(t, 4)),
            None => "  arrival time      never  (an axis does not arrive)".to_string(),
        },
        match ev.minimum_time {
            Some(t) => format!(
                "  minimum time      {} s  (craneplan's plan of both axes)",
                fixed(t, 4)
            ),
            None => "  minimum time      unknown  (see each axis's notes)".to_string(),
        },
        match ev.efficiency {
            Some(e) => format!(
                "  efficiency        {} %  (minimum / arrival)",
                fixed(100.0 * e, 2)
            ),
            None => "  efficiency        unknown".to_string(),
        },
        format!(
            "  total swing       max {} deg  (limit {} deg)",
            fixed(ev.max_total_swing.to_degrees(), 4),
            fixed(limit.to_degrees(), 4)
        ),
    ];
    if let Some(d) = ev.max_path_deviation {
        lines.push(format!(
            "  straight path     the payload within {} m of the line",
            approx(d)
        ));
    }
    for v in ev.violations.iter().filter(|v| v.axis.is_none()) {
        let at = at_time(v.time);
        let value = v.value.unwrap_or(f64::NAN);
        lines.push(match v.limit {
            "path" => format!(
                "  violation         path: the payload {} m off the line {at}  (tolerance {} m)",
                approx(value),
                approx(v.bound)
            ),
            _ => format!(
                "  violation         total swing {} deg {at}  (limit {} deg, {} % over)",
                fixed(value.to_degrees(), 4),
                fixed(v.bound.to_degrees(), 4),
                fixed(100.0 * (value / v.bound - 1.0), 2)
            ),
        });
    }
    let mut text = lines.join("\n") + "\n";
    for (name, axis) in AXES.iter().zip(&ev.axes) {
        text.push_str(&format!("axis {name}:\n"));
        for line in evaluation_table(axis).lines() {
            text.push_str(&format!("  {line}\n"));
        }
    }
    text
}
