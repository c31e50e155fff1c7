//! Reports of a two-axis plan ([`crate::planner::two_axes`]): JSON, CSV and a table.
//!
//! **Columns.** The first axis keeps the one-axis names (`t`, `x`, `v`, `theta`, `omega`,
//! `theta2`, `omega2` on the double pendulum, `a`, `jerk` in the jerk model, `rope_length`,
//! `rope_rate` with hoisting); the second adds `y`, `v_y`, `theta_y`, `omega_y` (`theta2_y`,
//! `omega2_y`), `a_y` (and `jerk_y`). CSV has them in that order with a header row; JSON has
//! them as `trajectory`, one array per column.
//!
//! **JSON fields** (an interface): `craneplan_version`, `status`, `axes` (2), `model`,
//! `sample_period`, `swing_limit` (`total` or `per_axis`), `path` (`free` or `straight`),
//! `method`, `lp_solves`, `solve_time_ms`, `limits` (`x`, `y`: each axis's limits), and
//! `solves` (the joint LPs); an optimal plan adds `samples`, `arrival_time`,
//! `alone_samples` (each axis's own minimum, `[x, y]`), `infeasible_samples` (`samples − 1`),
//! `proven_by` (`joint`, `line` or `{"axis": 0|1}`: whose certificate), `max_total_swing` (rad), `max_path_deviation` (m,
//! straight paths), `max_total_swing_continuous` (rad, for all t with `between_samples`), `certificate` (the checked Farkas certificate at `infeasible_samples`:
//! `limit_shortfall`, `farkas`, `sign_only`), `verification` (`x`, `y`: each axis's extremes
//! as re-simulated) and `trajectory`; with `[robust]`, `robust`: `x` and
//! `y` (each axis's report, the one-axis plan's `robust` object, its bounds proven for the
//! plan of both axes), `lower_bound_samples` (the larger proven lower bound of the two, no
//! plan holding the range on both axes arrives sooner) and `lower_bound_by` (`x`, `y`, or
//! `line` on a straight path, each axis's report then the line's scaled), and with the total
//! swing on a free path `max_total_swing`, `max_total_residual_swing` (rad, proven over the
//! range for both axes together) and `evaluated_lengths`; no plan adds
//! `message`, and `axis` (`x` or `y`) when one axis alone has none.
//!
//! **Simulation** on the spherical pendulum ([`crate::analysis::simulate::spherical`]): JSON
//! `craneplan_version`, `status` (`optimal`, as one axis's), `axes` (2), `pendulum`
//! (`spherical`), `controller` (`open-loop`), `passed`, and the run's `planned_arrival_time`, `window` (s), `max_total_swing`,
//! `max_swing` (`[x, y]`), `residual_swing` (rad), `constraint_drift`, `limits_kept`, `step`.
//!
//! **Comparison** ([`crate::analysis::compare_axes`]): JSON `craneplan_version`, `axes` (2),
//! and `methods`, each `{name, arrival_times: [x, y], arrival_time, max_total_swing}` (times
//! in s, the swing in rad; `null` and a `message` without a plan); CSV the same columns,
//! `method,arrival_time_x,arrival_time_y,arrival_time,max_total_swing`; `--trajectories` files
//! as [`comparison_files`] names them.

use crate::analysis::compare_axes::{AxesMethod, AxesTrajectories};
use crate::analysis::simulate::spherical::SphericalRun;
use crate::io::report::csv::trajectory_csv;
use crate::io::report::plan_json::Answers;
use crate::io::report::plan_table::{answer_lines, lower_bound, range_proven};
use crate::numbers::{approx, exact, fixed};
use crate::planner::two_axes::{ProvenBy, TwoAxisOptimal, TwoAxisOutcome, TwoAxisPlan};
use crate::problem::{SwingLimit, TwoAxisProblem, AXIS_NAMES};
use serde_json::{json, Map, Value};

/// Column names and columns of both axes, in output order (module docs).
pub fn columns(optimal: &TwoAxisOptimal) -> Vec<(String, &[f64])> {
    let [x, y] = [&optimal.axes[0].trajectory, &optimal.axes[1].trajectory];
    let mut out: Vec<(String, &[f64])> = x
        .column_names()
        .into_iter()
        .map(String::from)
        .zip(x.columns())
        .collect();
    for (name, column) in y.column_names().into_iter().zip(y.columns()) {
        let named = match name {
            "t" | "rope_length" | "rope_rate" => continue,
            "x" => "y".to_string(),
            other => format!("{other}_y"),
        };
        out.push((named, column));
    }
    out
}

/// The trajectory of both axes as CSV text (SI units, radians).
pub fn two_axis_csv(optimal: &TwoAxisOptimal) -> String {
    let cols = columns(optimal);
    let names: Vec<&str> = cols.iter().map(|(n, _)| n.as_str()).collect();
    let mut out = names.join(",") + "\n";
    for k in 0..cols[0].1.len() {
        let row: Vec<String> = cols.iter().map(|(_, c)| exact(c[k])).collect();
        out += &row.join(",");
        out.push('\n');
    }
    out
}

/// `x`, `y` or `line`.
fn proven_by_name(by: ProvenBy) -> &'static str {
    match by {
        ProvenBy::Axis(a) => AXIS_NAMES[a],
        ProvenBy::Line => "line",
        ProvenBy::Joint => "joint",
    }
}

/// The plan as pretty-printed JSON with a trailing newline.
pub fn two_axis_json(plan: &TwoAxisPlan, problem: &TwoAxisProblem, answers: Answers) -> String {
    let doc = document(plan, problem, answers);
    let mut text = serde_json::to_string_pretty(&doc).expect("JSON values");
    text.push('\n');
    text
}

/// The same document on one line, without a newline (for JSON lines).
pub fn two_axis_json_line(
    plan: &TwoAxisPlan,
    problem: &TwoAxisProblem,
    answers: Answers,
) -> String {
    serde_json::to_string(&document(plan, problem, answers)).expect("JSON values")
}

fn document(plan: &TwoAxisPlan, problem: &TwoAxisProblem, answers: Answers) -> Value {
    let stats = &plan.stats;
    let mut doc = Map::new();
    let mut put = |key: &str, value: Value| {
        doc.insert(key.to_string(), value);
    };
    put("craneplan_version", json!(crate::VERSION));
    put("status", json!(plan.status()));
    put("axes", json!(2));
    put("model", json!(stats.model.name()));
    put("sample_period", json!(stats.sample_period));
    put("swing_limit", json!(problem.swing_limit.name()));
    put("path", json!(problem.path.name()));
    put("method", json!(stats.method.name()));
    put("lp_solves", json!(stats.lp_solves));
    put("solve_time_ms", json!(stats.solve_time.as_secs_f64() * 1e3));
    put(
        "limits",
        json!({"x": &problem.axes[0].limits, "y": &problem.axes[1].limits}),
    );
    match &plan.outcome {
        TwoAxisOutcome::Optimal(o) => {
            let cert = &o.certificate;
            put("samples", json!(o.samples));
            put("arrival_time", json!(plan.arrival_time()));
            put(
                "alone_samples",
                json!([o.axes[0].alone_samples, o.axes[1].alone_samples]),
            );
            put("infeasible_samples", json!(cert.infeasible_samples));
            put(
                "proven_by",
                match cert.proven_by {
                    ProvenBy::Axis(a) => json!({"axis": a}),
                    other => json!(other),
                },
            );
            put("max_total_swing", json!(o.max_total_swing));
            put("max_path_deviation", json!(o.max_path_deviation));
            put(
                "max_total_swing_continuous",
                json!(o.max_total_swing_continuous),
            );
            put("certificate", json!(cert.infeasibility));
            if let [Some(rx), Some(ry)] = [&o.axes[0].robust, &o.axes[1].robust] {
                let bound = o.robust_lower_bound();
                let mut robust = json!({
                    "x": rx,
                    "y": ry,
                    "lower_bound_samples": bound.map(|(n, _)| n),
                    "lower_bound_by": bound.map(|(_, by)| proven_by_name(by)),
                });
                if let (Value::Object(fields), Some(total)) = (&mut robust, &o.robust_total) {
                    if let Ok(Value::Object(more)) = serde_json::to_value(total) {
                        fields.extend(more);
                    }
                }
                put("robust", robust);
            }
            put(
                "verification",
                json!({"x": &o.axes[0].verification, "y": &o.axes[1].verification}),
            );
            let trajectory: Map<String, Value> = columns(o)
                .into_iter()
                .map(|(name, column)| (name, json!(column)))
                .collect();
            put("trajectory", Value::Object(trajectory));
        }
        TwoAxisOutcome::Infeasible { axis, .. } | TwoAxisOutcome::SolverFailure { axis, .. } => {
            put("message", json!(plan.message()));
            if let Some(a) = axis {
                put("axis", json!(AXIS_NAMES[*a]));
            }
        }
    }
    if let Some(r) = answers.requirement {
        put("requirement", json!(r));
    }
    if let Some(s) = answers.sensitivity {
        put("sensitivity", json!(s));
    }
    put("solves", json!(stats.solves));
    Value::Object(doc)
}

/// The plan as a text report for a person: a summary and each axis's extremes (angles also
/// in degrees, labelled).
pub fn two_axis_table(plan: &TwoAxisPlan, problem: &TwoAxisProblem, answers: Answers) -> String {
    let questions = answer_lines(answers);
    let Some(o) = plan.optimal() else {
        let msg = plan.message().unwrap_or_else(|| "no plan".into());
        let mut text = format!("status: {}\n{msg}\n", plan.status().name());
        for line in questions {
            text += &(line + "\n");
        }
        return text;
    };
    let limit = problem.axes[0].limits.swing_angle;
    let cert = &o.certificate;
    let deg = |rad: f64| fixed(rad.to_degrees(), 3);
    let swing = match problem.swing_limit {
        SwingLimit::Total => format!(
            "total swing sqrt(theta_x^2 + theta_y^2) <= {} rad",
            approx(limit)
        ),
        _ => format!("each swing component <= {} rad", approx(limit)),
    };
    // With [robust] the LP is the planning LP: its model lengths, the limits held a margin
    // below (the range's lower bound is its relaxation's, on the robust line).
    let robust = o.axes.iter().any(|a| a.robust.is_some());
    let proof = match (cert.proven_by, robust) {
        (ProvenBy::Axis(a), false) => format!("axis {} alone", AXIS_NAMES[a]),
        (ProvenBy::Axis(a), true) if o.robust_total.is_some() => format!(
            "axis {}'s relaxation over the range: the plan meets its lower bound",
            AXIS_NAMES[a]
        ),
        (ProvenBy::Axis(a), true) => {
            format!(
                "axis {}'s robust LP alone, on its model lengths",
                AXIS_NAMES[a]
            )
        }
        (ProvenBy::Joint, true) => {
            "both axes' robust program on its model lengths, the cones as tangent rows".to_string()
        }
        (ProvenBy::Line, false) => "the one-axis LP along the line".to_string(),
        (ProvenBy::Line, true) => "the robust LP along the line, on its model lengths".to_string(),
        _ => "both axes, the total swing's cones as tangent rows".to_string(),
    };
    let proven = cert.infeasibility.as_ref().is_none_or(|i| i.farkas.proven);
    let certificate = match (cert.infeasible_samples, proven) {
        (None, _) => "  certificate       none needed: the start is the target".to_string(),
        (Some(n), true) => format!("  certificate       {n} samples proven infeasible ({proof})"),
        (Some(n), false) => format!(
            "  certificate       {n} samples infeasible by the solver ({proof}); its \
             certificate is not proven"
        ),
    };
    let mut lines = vec![
        format!(
            "craneplan: minimum-time plan of two axes ({} model; {swing}; {} path)",
            plan.stats.model.name(),
            problem.path.name()
        ),
        format!(
            "  arrival time      {} s  ({} samples of {} s; alone: x {}, y {})",
            fixed(plan.arrival_time().unwrap_or(0.0), 4),
            o.samples,
            approx(plan.stats.sample_period),
            o.axes[0].alone_samples,
            o.axes[1].alone_samples
        ),
        certificate,
        format!(
            "  total swing       max {} rad ({} deg)",
            fixed(o.max_total_swing, 5),
            deg(o.max_total_swing)
        ),
    ];
    if let Some(c) = o.max_total_swing_continuous {
        lines.push(format!(
            "  between samples   max total swing {} rad ({} deg)",
            fixed(c, 5),
            deg(c)
        ));
    }
    if let Some(d) = o.max_path_deviation {
        lines.push(format!(
            "  straight path     the payload within {} m of the line",
            crate::numbers::sci(d, 2)
        ));
    }
    if let (Some(total), Some(range)) = (&o.robust_total, &problem.axes[0].robust) {
        lines.push(format!(
            "  rope lengths      {} to {} m proven for both axes: total swing <= {} deg, total \
             residual swing <= {} deg ({} lengths evaluated)",
            approx(range.rope_length_min),
            approx(range.rope_length_max),
            fixed(total.max_total_swing.to_degrees(), 4),
            fixed(total.max_total_residual_swing.to_degrees(), 4),
            total.evaluated_lengths
        ));
    }
    if robust {
        lines.push(match o.robust_lower_bound() {
            Some((n, by)) => format!(
                "  robust            no plan holding the range on both axes arrives in fewer \
                 than {n} samples (proven: {}'s relaxation)",
                match by {
                    ProvenBy::Axis(a) => format!("axis {}", AXIS_NAMES[a]),
                    _ => "the line".to_string(),
                }
            ),
            None => "  robust            no proven lower bound".to_string(),
        });
    }
    for (a, axis) in o.axes.iter().enumerate() {
        if let Some(r) = &axis.robust {
            lines.push(format!(
                "  axis {} range      {}; {} model lengths, {}",
                AXIS_NAMES[a],
                range_proven(r),
                r.model_lengths.len(),
                lower_bound(r)
            ));
        }
    }
    for (a, axis) in o.axes.iter().enumerate() {
        let v = &axis.verification;
        lines.push(format!(
            "  axis {}            max |theta| {} deg, |v| {} m/s, |a| {} m/s^2{}",
            AXIS_NAMES[a],
            deg(v.max_swing),
            fixed(v.max_velocity, 4),
            fixed(v.max_acceleration, 4),
            v.max_jerk
                .map(|j| format!(", |jerk| {} m/s^3", fixed(j, 4)))
                .unwrap_or_default()
        ));
    }
    lines.extend(questions);
    lines.push(format!(
        "  work              {} LPs in {} ms",
        plan.stats.lp_solves,
        fixed(plan.stats.solve_time.as_secs_f64() * 1e3, 1)
    ));
    lines.join("\n") + "\n"
}

/// The comparison as pretty-printed JSON with a trailing newline.
pub fn comparison_json(methods: &[AxesMethod]) -> String {
    let doc = json!({
        "craneplan_version": crate::VERSION,
        "axes": 2,
        "methods": methods,
    });
    let mut text = serde_json::to_string_pretty(&doc).expect("JSON values");
    text.push('\n');
    text
}

/// `compare --trajectories`' files of a two-axis comparison (name, CSV text): a method of
/// both axes together as `NAME.csv` with both axes' columns ([`two_axis_csv`]), the axes
/// planned apart as `independent_x.csv` and `independent_y.csv` (one axis's columns, each
/// ending at its own arrival); nothing for a method without a plan.
pub fn comparison_files(methods: &[AxesMethod]) -> Vec<(String, String)> {
    let mut files = Vec::new();
    for m in methods {
        match &m.trajectories {
            Some(AxesTrajectories::Together(o)) => {
                files.push((format!("{}.csv", m.name), two_axis_csv(o)))
            }
            Some(AxesTrajectories::Apart(axes)) => {
                for (axis, tr) in AXIS_NAMES.iter().zip(axes.iter()) {
                    files.push((format!("{}_{axis}.csv", m.name), trajectory_csv(tr)));
                }
            }
            None => {}
        }
    }
    files
}

/// The comparison as CSV (module docs); an empty cell where a method has no plan.
pub fn comparison_csv(methods: &[AxesMethod]) -> String {
    let cell = |v: Option<f64>| v.map(exact).unwrap_or_default();
    let mut out = "method,arrival_time_x,arrival_time_y,arrival_time,max_total_swing\n".to_string();
    for m in methods {
        let times = m.arrival_times.map(|[x, y]| (Some(x), Some(y)));
        let (x, y) = times.unwrap_or((None, None));
        out += &format!(
            "{},{},{},{},{}\n",
            m.name,
            cell(x),
            cell(y),
            cell(m.arrival_time),
            cell(m.max_total_swing)
        );
    }
    out
}

/// The comparison as a table for a person (angles also in degrees, labelled).
pub fn comparison_table(methods: &[AxesMethod], problem: &TwoAxisProblem) -> String {
    let limit = problem.axes[0].limits.swing_angle;
    let mut lines = vec![
        format!(
            "craneplan: ways to move both axes (total swing limit {} rad = {} deg)",
            approx(limit),
            fixed(limit.to_degrees(), 3)
        ),
        format!(
            "  {:<12} {:>10} {:>10} {:>10} {:>16} {:>16}",
            "method", "x [s]", "y [s]", "done [s]", "total swing [rad]", "total swing [deg]"
        ),
    ];
    for m in methods {
        match (m.arrival_times, m.arrival_time, m.max_total_swing) {
            (Some([x, y]), Some(t), Some(swing)) => lines.push(format!(
                "  {:<12} {:>10} {:>10} {:>10} {:>16} {:>16}",
                m.name,
                fixed(x, 2),
                fixed(y, 2),
                fixed(t, 2),
                fixed(swing, 4),
                fixed(swing.to_degrees(), 2)
            )),
            _ => lines.push(format!(
                "  {:<12} no plan: {}",
                m.name,
                m.message.as_deref().unwrap_or("")
            )),
        }
    }
    lines.join("\n") + "\n"
}

/// A spherical-pendulum run as pretty-printed JSON with a trailing newline.
pub fn simulation_json(run: &SphericalRun) -> String {
    let mut doc = json!({
        "craneplan_version": crate::VERSION,
        "status": "optimal",
        "axes": 2,
        "pendulum": "spherical",
        "controller": "open-loop",
        "passed": run.limits_kept,
    });
    if let (Value::Object(doc), Ok(Value::Object(fields))) = (&mut doc, serde_json::to_value(run)) {
        doc.extend(fields);
    }
    let mut text = serde_json::to_string_pretty(&doc).expect("JSON values");
    text.push('\n');
    text
}

/// A spherical-pendulum run as a table for a person (angles also in degrees, labelled).
pub fn simulation_table(run: &SphericalRun, problem: &TwoAxisProblem) -> String {
    let deg = |rad: f64| fixed(rad.to_degrees(), 3);
    let limit = problem.axes[0].limits.swing_angle;
    let lines = [
        format!(
            "craneplan: the two-axis plan on the nonlinear spherical pendulum, open loop: {}",
            if run.limits_kept { "passed" } else { "failed" }
        ),
        format!(
            "  planned arrival   {} s; run until {} s (step {} s)",
            fixed(run.planned_arrival_time, 4),
            fixed(run.window, 4),
            crate::numbers::sci(run.step, 3)
        ),
        format!(
            "  total swing       max {} rad ({} deg), limit {} rad ({})",
            fixed(run.max_total_swing, 5),
            deg(run.max_total_swing),
            approx(limit),
            problem.swing_limit.name()
        ),
        format!(
            "  components        max |theta_x| {} deg, |theta_y| {} deg",
            deg(run.max_swing[0]),
            deg(run.max_swing[1])
        ),
        format!(
            "  residual swing    {} rad ({} deg) at the end",
            crate::numbers::sci(run.residual_swing, 3),
            deg(run.residual_swing)
        ),
    ];
    lines.join("\n") + "\n"
}
