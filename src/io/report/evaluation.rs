//! An [`Evaluation`] for programs (JSON) and for people (a table, angles in degrees).
//!
//! The JSON field names are an interface: `arrival_time`, `minimum_time`, `efficiency` (each
//! `null` when unknown), `violations` (a list of `{"limit", "time", "value"}`, `limit` one of
//! `swing`, `velocity`, `acceleration`, `jerk`, `overshoot`), `max_swing`, `max_velocity`,
//! `max_acceleration`, `max_jerk`, `residual_swing`, `position_tolerance`,
//! `velocity_tolerance`, `derived_columns` and `notes`. SI units, radians.

use crate::analysis::evaluate::{Evaluation, Limit, Violation};

/// The evaluation as pretty-printed JSON with a trailing newline.
pub fn evaluation_json(evaluation: &Evaluation) -> String {
    let mut text = serde_json::to_string_pretty(evaluation).expect("evaluation JSON serializes");
    text.push('\n');
    text
}

/// The evaluation as a text report for a person: the times, the extremes against the
/// limits, a line per violation, then the notes. Angles in degrees, labelled.
pub fn evaluation_table(ev: &Evaluation) -> String {
    let cx = &ev.context;
    let lim = &cx.limits;
    let derived = match ev.derived_columns.as_slice() {
        [] => "none".to_string(),
        names => names.join(", "),
    };
    let tolerances = format!(
        "{} m of the target and {} m/s of rest",
        ev.position_tolerance, ev.velocity_tolerance
    );
    let mut lines = vec![
        format!(
            "craneplan: evaluation of a recorded motion ({} rows, t = {} to {} s; derived: {derived})",
            cx.rows, cx.span.0, cx.span.1
        ),
        match ev.arrival_time {
            Some(t) => format!("  arrival time      {t:.4} s  (stays within {tolerances})"),
            None => format!("  arrival time      never  (not within {tolerances} at the end)"),
        },
        match ev.minimum_time {
            Some(t) => format!(
                "  minimum time      {t:.4} s  (craneplan's plan, sample period {} s)",
                cx.sample_period
            ),
            None => "  minimum time      unknown  (see the notes)".to_string(),
        },
        match ev.efficiency {
            Some(e) => format!("  efficiency        {:.2} %  (minimum / arrival)", 100.0 * e),
            None => "  efficiency        unknown".to_string(),
        },
        format!(
            "  max |swing|       {:.4} deg  (limit {:.4} deg)",
            ev.max_swing.to_degrees(),
            lim.swing_angle.to_degrees()
        ),
        format!(
            "  max |velocity|    {:.4} m/s  (limit {} m/s)",
            ev.max_velocity, lim.velocity
        ),
        format!(
            "  max |accel.|      {:.4} m/s^2  (limit {} m/s^2)",
            ev.max_acceleration, lim.acceleration
        ),
        match lim.jerk {
            Some(j) => format!("  max |jerk|        {:.4} m/s^3  (limit {j} m/s^3)", ev.max_jerk),
            None => format!("  max |jerk|        {:.4} m/s^3  (no limit)", ev.max_jerk),
        },
        format!(
            "  residual swing    {:.4} deg  (free-swing amplitude at the last row)",
            ev.residual_swing.to_degrees()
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

/// `violation         swing -6.2000 deg at t = 3.2000 s  (limit 5.7296 deg, 8.21 % over)`.
fn violation_line(v: &Violation) -> String {
    let over = 100.0 * (v.value.abs() / v.bound - 1.0);
    let (value, bound, unit) = match v.limit {
        Limit::Swing => (v.value.to_degrees(), v.bound.to_degrees(), "deg"),
        Limit::Velocity => (v.value, v.bound, "m/s"),
        Limit::Acceleration => (v.value, v.bound, "m/s^2"),
        Limit::Jerk => (v.value, v.bound, "m/s^3"),
        Limit::Overshoot => {
            return format!(
                "  violation         overshoot x - x_f = {:.4} m at t = {:.4} s  (tolerance {} m)",
                v.value, v.time, v.bound
            )
        }
    };
    format!(
        "  violation         {} {value:.4} {unit} at t = {:.4} s  (limit {bound:.4} {unit}, {over:.2} % over)",
        v.limit.name(),
        v.time
    )
}
