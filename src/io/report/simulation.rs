//! A [`Simulation`] for programs (JSON) and for people (a table, angles in degrees).
//!
//! The JSON field names are an interface: `status` (`optimal`), `controller` (`open-loop` or
//! `pd`), `pendulum` (`nonlinear` or `linear`), `planned_arrival_time`, `arrival_time`
//! (`null` when the trolley is not within the tolerances at the end), `max_swing`,
//! `residual_swing`, `max_tracking_error`, `final_position_error`, `final_velocity`, `gains`
//! (`{kp, kd, source}` with `source` `problem` or `default`; `null` open loop),
//! `disturbance` (as in the problem file, `null` when none is applied), `sample_period`,
//! `step`, `steps_per_sample`, `settle_window`, `end_time`, `position_tolerance`,
//! `velocity_tolerance`, `target`, `limits`, `notes`, and `trajectory` with equal-length
//! arrays `t, x, v, theta, omega, a, x_ref` at the plan's sample instants. SI units,
//! radians. Without a plan the document is `{status, message}`.

use crate::analysis::simulate::{GainSource, Simulation};
use crate::planner::plan::{Plan, Status};
use serde::Serialize;

/// Number of trajectory rows shown in the table, about.
const TABLE_ROWS: usize = 20;

#[derive(Serialize)]
struct Document<'a> {
    status: Status,
    #[serde(flatten)]
    simulation: &'a Simulation,
}

#[derive(Serialize)]
struct NoPlan<'a> {
    status: Status,
    message: &'a str,
}

/// The simulation as pretty-printed JSON with a trailing newline.
pub fn simulation_json(simulation: &Simulation) -> String {
    let doc = Document {
        status: Status::Optimal,
        simulation,
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("simulation JSON serializes");
    text.push('\n');
    text
}

/// The status document when there is no plan to simulate: `{status, message}`.
pub fn no_plan_json(plan: &Plan) -> String {
    let doc = NoPlan {
        status: plan.status,
        message: plan.message.as_deref().unwrap_or("no plan"),
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("status JSON serializes");
    text.push('\n');
    text
}

/// The simulation as a text report for a person: the summary, then the run at about 20
/// sample instants. Angles in degrees, labelled.
pub fn simulation_table(sim: &Simulation) -> String {
    let controller = match &sim.gains {
        Some(g) => format!(
            "pd, kp = {:.4} N/m, kd = {:.4} N s/m ({})",
            g.kp,
            g.kd,
            match g.source {
                GainSource::Problem => "from the problem",
                GainSource::Default => "default",
            }
        ),
        None => "open loop: the trolley follows the plan exactly".to_string(),
    };
    let pendulum = match sim.pendulum {
        crate::problem::SwingModel::Nonlinear => "nonlinear pendulum, eq. 1",
        crate::problem::SwingModel::Linear => "linear pendulum, eq. 2",
    };
    let tolerances = format!(
        "{} m of the target and {} m/s of rest",
        sim.position_tolerance, sim.velocity_tolerance
    );
    let lim = &sim.limits;
    let mut lines = vec![
        format!("craneplan: simulation of the plan ({pendulum})"),
        format!("  controller        {controller}"),
        format!(
            "  planned arrival   {:.4} s  ({} samples of {} s)",
            sim.planned_arrival_time,
            (sim.planned_arrival_time / sim.sample_period).round(),
            sim.sample_period
        ),
        match sim.arrival_time {
            Some(t) => format!("  arrival time      {t:.4} s  (stays within {tolerances})"),
            None => format!("  arrival time      never  (not within {tolerances} at the end)"),
        },
        format!(
            "  max |swing|       {:.4} deg = {:.6} rad  (limit {:.4} deg)",
            sim.max_swing.to_degrees(),
            sim.max_swing,
            lim.swing_angle.to_degrees()
        ),
        format!(
            "  residual swing    {:.4} deg = {:.3e} rad  (free-swing amplitude from the energy at the end)",
            sim.residual_swing.to_degrees(),
            sim.residual_swing
        ),
        format!(
            "  max tracking err. {:.3e} m  (max |x - x_d|)",
            sim.max_tracking_error
        ),
        format!(
            "  at the end        x - x_f = {:.3e} m, v = {:.3e} m/s",
            sim.final_position_error, sim.final_velocity
        ),
    ];
    if let Some(d) = &sim.disturbance {
        let kind = match d.kind {
            crate::problem::DisturbanceKind::Impulse => {
                format!("impulse of {} N for {} s", d.force, d.duration)
            }
            crate::problem::DisturbanceKind::Step => format!("step of {} N", d.force),
        };
        lines.push(format!("  disturbance       {kind} from t = {} s", d.time));
    }
    lines.push(format!(
        "  integration       RK4, step {:.4e} s ({} per sample), t = 0 to {:.4} s (settle window {:.4} s)",
        sim.step, sim.steps_per_sample, sim.end_time, sim.settle_window
    ));
    lines.extend(sim.notes.iter().map(|n| format!("  note              {n}")));
    lines.push(String::new());
    lines.extend(rows(sim));
    lines.join("\n") + "\n"
}

fn rows(sim: &Simulation) -> Vec<String> {
    let (tr, x_ref) = (&sim.trajectory.run, &sim.trajectory.x_ref);
    let header = format!(
        "{:>9} {:>10} {:>10} {:>9} {:>11} {:>13} {:>10}",
        "t [s]", "x [m]", "x_ref [m]", "v [m/s]", "theta [deg]", "omega [deg/s]", "a [m/s^2]"
    );
    let last = tr.t.len().saturating_sub(1);
    let stride = last.div_ceil(TABLE_ROWS).max(1);
    let mut ks: Vec<usize> = (0..=last).step_by(stride).collect();
    if ks.last() != Some(&last) {
        ks.push(last);
    }
    let row = |k: usize| {
        format!(
            "{:>9.3} {:>10.4} {:>10.4} {:>9.4} {:>11.4} {:>13.4} {:>10.4}",
            tr.t[k],
            tr.x[k],
            x_ref[k],
            tr.v[k],
            tr.theta[k].to_degrees(),
            tr.omega[k].to_degrees(),
            tr.a[k]
        )
    };
    std::iter::once(header)
        .chain(ks.into_iter().map(row))
        .collect()
}
