//! A [`Simulation`] for programs (JSON, CSV) and for people (a table, angles in degrees).
//!
//! The JSON field names are an interface: `craneplan_version`, `status` (`optimal`),
//! `passed` (the run keeps every limit and arrives), `controller` (`open-loop` or `pd`),
//! `pendulum` (`nonlinear` or `linear`), `planned_arrival_time`, `arrival_time` (`null` when
//! the trolley is not within the tolerances at the end), `max_swing`, `residual_swing`,
//! `max_tracking_error`, `max_velocity`, `max_acceleration`, `limits_kept` (`{swing,
//! velocity, acceleration}`), `final_position_error` (`null` for a velocity target),
//! `final_velocity`, `gains` (`{kp, kd,
//! source}` with `source` `problem` or `default`; `null` open loop), `disturbance` (as in the
//! problem file, `null` when none is applied), `sample_period`, `step`, `steps_per_sample`,
//! `settle_window`, `end_time`, `position_tolerance`, `velocity_tolerance`, `target`
//! (`null` for a velocity target, which adds `target_velocity`), `limits`, `notes`, and `trajectory` with equal-length arrays
//! `t, x, v, theta, omega, a, x_ref` at the plan's sample instants. SI units, radians.
//! With `--versus` it adds `versus`: `{controller, passed, arrival_time, max_swing,
//! residual_swing, replans}` of the same plan under the other controller.
//! Without a plan the document is `{craneplan_version, status, message}`.
//!
//! The CSV is the run at the sample instants: `t,x,v,theta,omega,a,x_ref`.

use crate::analysis::simulate::{DisturbanceKind, GainSource, Simulation};
use crate::numbers::{approx, exact, fixed, sci};
use crate::planner::plan::{Plan, Status};
use crate::problem::SwingModel;
use crate::schema::DEFAULT_CORRELATION_TIME;
use serde::Serialize;

/// Number of trajectory rows shown in the table, about.
const TABLE_ROWS: usize = 20;

#[derive(Serialize)]
struct Document<'a> {
    craneplan_version: &'static str,
    status: Status,
    #[serde(flatten)]
    simulation: &'a Simulation,
    #[serde(skip_serializing_if = "Option::is_none")]
    versus: Option<Versus>,
}

/// The summary of a run of the same plan under another controller (`--versus`).
#[derive(Serialize)]
struct Versus {
    controller: &'static str,
    passed: bool,
    arrival_time: Option<f64>,
    max_swing: f64,
    residual_swing: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    replans: Option<usize>,
}

impl Versus {
    fn of(sim: &Simulation) -> Self {
        Versus {
            controller: sim.controller.name(),
            passed: sim.passed,
            arrival_time: sim.arrival_time,
            max_swing: sim.max_swing,
            residual_swing: sim.residual_swing,
            replans: sim.replans,
        }
    }
}

#[derive(Serialize)]
struct NoPlan {
    craneplan_version: &'static str,
    status: Status,
    message: String,
}

/// The simulation as pretty-printed JSON with a trailing newline, with the summary of
/// `versus`, the same plan under another controller, when given.
pub fn simulation_json(simulation: &Simulation, versus: Option<&Simulation>) -> String {
    let doc = Document {
        craneplan_version: crate::VERSION,
        status: Status::Optimal,
        simulation,
        versus: versus.map(Versus::of),
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("the simulation serializes");
    text.push('\n');
    text
}

/// The status document when there is no plan to simulate: `{craneplan_version, status,
/// message}`.
pub fn no_plan_json(plan: &Plan) -> String {
    let doc = NoPlan {
        craneplan_version: crate::VERSION,
        status: plan.status(),
        message: plan.message().unwrap_or_else(|| "no plan".into()),
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("the status serializes");
    text.push('\n');
    text
}

/// The run at the sample instants as CSV: `t,x,v,theta,omega,a,x_ref`, with
/// `theta2,omega2` after `omega` on the double pendulum.
pub fn simulation_csv(sim: &Simulation) -> String {
    let (tr, x_ref) = (&sim.trajectory.run, &sim.trajectory.x_ref);
    let mut names = tr.column_names();
    names.push("x_ref");
    let mut out = names.join(",") + "\n";
    let columns = tr.columns();
    for (k, x_ref) in x_ref.iter().enumerate() {
        let mut cells: Vec<f64> = columns.iter().map(|c| c[k]).collect();
        cells.push(*x_ref);
        let row: Vec<String> = cells.iter().map(|v| exact(*v)).collect();
        out += &row.join(",");
        out.push('\n');
    }
    out
}

/// The simulation as a text report for a person: the summary (with a line for `versus`, the
/// same plan under another controller, when given), then the run at about 20 sample
/// instants. Angles in degrees, labelled.
pub fn simulation_table(sim: &Simulation, versus: Option<&Simulation>) -> String {
    let controller = match &sim.gains {
        Some(g) => format!(
            "pd, kp = {} N/m, kd = {} N s/m ({})",
            fixed(g.kp, 4),
            fixed(g.kd, 4),
            match g.source {
                GainSource::Problem => "from the problem",
                GainSource::Default => "default",
            }
        ),
        None => "open loop: the trolley follows the plan exactly".to_string(),
    };
    let double = sim.trajectory.run.theta2.is_some();
    let pendulum = match (sim.pendulum, double) {
        (SwingModel::Nonlinear, false) => "nonlinear pendulum, eq. 1",
        (SwingModel::Linear, false) => "linear pendulum, eq. 2",
        (SwingModel::Nonlinear, true) => "nonlinear double pendulum",
        (SwingModel::Linear, true) => "linearized double pendulum",
    };
    let tolerances = match sim.target_velocity {
        None => format!(
            "{} m of the target and {} m/s of rest",
            approx(sim.position_tolerance),
            approx(sim.velocity_tolerance)
        ),
        Some(v_f) => format!(
            "{} m/s of the target velocity {} m/s",
            approx(sim.velocity_tolerance),
            approx(v_f)
        ),
    };
    let lim = &sim.limits;
    let kept = &sim.limits_kept;
    let broken: Vec<&str> = [
        ("swing", kept.swing),
        ("velocity", kept.velocity),
        ("acceleration", kept.acceleration),
    ]
    .iter()
    .filter(|(_, ok)| !ok)
    .map(|(name, _)| *name)
    .collect();
    let verdict = match (broken.as_slice(), sim.arrival_time) {
        ([], Some(_)) => "passed: keeps every limit and arrives".to_string(),
        ([], None) => "failed: keeps every limit but does not arrive".to_string(),
        (names, _) => format!("failed: breaks the {} limit", names.join(", ")),
    };
    let mut lines = vec![
        format!("craneplan: simulation of the plan ({pendulum})"),
        format!("  verdict           {verdict}"),
        format!("  controller        {controller}"),
    ];
    if let (Some(replans), Some(spread)) = (sim.replans, sim.replan_time_ms) {
        lines.push(format!(
            "  replans           {replans}, each {} ms median, {} ms p99, {} ms max",
            fixed(spread.median, 3),
            fixed(spread.p99, 3),
            fixed(spread.max, 3)
        ));
    }
    lines.extend([
        format!(
            "  planned arrival   {} s  ({} samples of {} s)",
            fixed(sim.planned_arrival_time, 4),
            (sim.planned_arrival_time / sim.sample_period).round(),
            approx(sim.sample_period)
        ),
        match sim.arrival_time {
            Some(t) => format!(
                "  arrival time      {} s  (stays within {tolerances})",
                fixed(t, 4)
            ),
            None => format!("  arrival time      never  (not within {tolerances} at the end)"),
        },
        format!(
            "  max |swing|       {} deg = {} rad  (limit {} deg)",
            fixed(sim.max_swing.to_degrees(), 4),
            fixed(sim.max_swing, 6),
            fixed(lim.swing_angle.to_degrees(), 4)
        ),
        format!(
            "  max |velocity|    {} m/s  (limit {} m/s)",
            fixed(sim.max_velocity, 4),
            approx(lim.velocity)
        ),
        format!(
            "  max |accel.|      {} m/s^2  (limit {} m/s^2)",
            fixed(sim.max_acceleration, 4),
            approx(lim.acceleration)
        ),
        format!(
            "  residual swing    {} deg = {} rad  ({})",
            fixed(sim.residual_swing.to_degrees(), 4),
            sci(sim.residual_swing, 3),
            if double {
                "the largest angle the free swing left at the end reaches, from its modes"
            } else {
                "free-swing amplitude from the energy at the end"
            }
        ),
        format!(
            "  max tracking err. {} m  (max |x - x_d|)",
            sci(sim.max_tracking_error, 3)
        ),
        match (sim.final_position_error, sim.target_velocity) {
            (Some(error), _) => format!(
                "  at the end        x - x_f = {} m, v = {} m/s",
                sci(error, 3),
                sci(sim.final_velocity, 3)
            ),
            (None, v_f) => format!(
                "  at the end        v - v_f = {} m/s",
                sci(sim.final_velocity - v_f.unwrap_or(0.0), 3)
            ),
        },
    ]);
    if let Some(d) = &sim.disturbance {
        let kind = match d.kind {
            DisturbanceKind::Impulse => {
                format!(
                    "impulse of {} N for {} s",
                    approx(d.force),
                    approx(d.duration)
                )
            }
            DisturbanceKind::Step => format!("step of {} N", approx(d.force)),
            DisturbanceKind::Gust => format!(
                "gust of {} N on the payload for {} s",
                approx(d.force),
                approx(d.duration)
            ),
            DisturbanceKind::Wind => format!(
                "wind of {} N, turbulence {} N (correlation time {} s, seed {}), on the \
                 payload for {} s",
                approx(d.force),
                approx(d.turbulence.unwrap_or(0.0)),
                approx(d.correlation_time.unwrap_or(DEFAULT_CORRELATION_TIME)),
                approx(d.seed.unwrap_or(0.0)),
                approx(d.duration)
            ),
        };
        lines.push(format!(
            "  disturbance       {kind} from t = {} s",
            approx(d.time)
        ));
    }
    lines.push(format!(
        "  integration       RK4, step {} s ({} per sample), t = 0 to {} s (settle window {} s)",
        sci(sim.step, 4),
        sim.steps_per_sample,
        fixed(sim.end_time, 4),
        fixed(sim.settle_window, 4)
    ));
    if let Some(other) = versus {
        lines.push(format!(
            "  versus {:<10} {}, arrival {}, max |swing| {} rad, residual swing {} rad",
            other.controller.name(),
            if other.passed { "passed" } else { "failed" },
            other
                .arrival_time
                .map_or("never".to_string(), |t| format!("{} s", fixed(t, 4))),
            fixed(other.max_swing, 6),
            sci(other.residual_swing, 3)
        ));
    }
    lines.extend(sim.notes.iter().map(|n| format!("  note              {n}")));
    lines.push(String::new());
    lines.extend(rows(sim));
    lines.join("\n") + "\n"
}

fn rows(sim: &Simulation) -> Vec<String> {
    let (tr, x_ref) = (&sim.trajectory.run, &sim.trajectory.x_ref);
    let mut header = format!(
        "{:>9} {:>10} {:>10} {:>9} {:>11} {:>13}",
        "t [s]", "x [m]", "x_ref [m]", "v [m/s]", "theta [deg]", "omega [deg/s]"
    );
    if tr.theta2.is_some() {
        header += &format!(" {:>12} {:>14}", "theta2 [deg]", "omega2 [deg/s]");
    }
    header += &format!(" {:>10}", "a [m/s^2]");
    let last = tr.t.len().saturating_sub(1);
    let stride = last.div_ceil(TABLE_ROWS).max(1);
    let mut ks: Vec<usize> = (0..=last).step_by(stride).collect();
    if ks.last() != Some(&last) {
        ks.push(last);
    }
    let row = |k: usize| {
        let mut line = format!(
            "{:>9} {:>10} {:>10} {:>9} {:>11} {:>13}",
            fixed(tr.t[k], 3),
            fixed(tr.x[k], 4),
            fixed(x_ref[k], 4),
            fixed(tr.v[k], 4),
            fixed(tr.theta[k].to_degrees(), 4),
            fixed(tr.omega[k].to_degrees(), 4),
        );
        if let (Some(theta2), Some(omega2)) = (&tr.theta2, &tr.omega2) {
            line += &format!(
                " {:>12} {:>14}",
                fixed(theta2[k].to_degrees(), 4),
                fixed(omega2[k].to_degrees(), 4)
            );
        }
        line + &format!(" {:>10}", fixed(tr.a[k], 4))
    };
    std::iter::once(header)
        .chain(ks.into_iter().map(row))
        .collect()
}
