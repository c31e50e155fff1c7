//! The human-readable report: a summary, then the trajectory at about 20 instants
//! (angles in degrees, labelled; everything else SI).

use crate::crane::trajectory::Trajectory;
use crate::planner::plan::Plan;
use crate::planner::search::Certificate;
use crate::problem::Problem;

/// Number of trajectory rows shown, about.
const TABLE_ROWS: usize = 20;

/// The plan as a text report for a person.
pub fn plan_table(plan: &Plan, problem: &Problem) -> String {
    let (Some(cert), Some(tr), Some(ver)) =
        (&plan.certificate, &plan.trajectory, &plan.verification)
    else {
        let msg = plan.message.as_deref().unwrap_or("no plan");
        return format!("status: {}\n{msg}\n", plan.status.name());
    };
    let t = plan.sample_period;
    let lim = &problem.limits;
    let mut lines = vec![
        format!("craneplan: minimum-time plan ({} model)", plan.model.name()),
        format!(
            "  arrival time      {:.4} s  ({} samples of {t} s)",
            cert.samples as f64 * t,
            cert.samples
        ),
        certificate_line(cert),
        format!(
            "  limit slack       {:.4} %  (every limit holds with this margin)",
            100.0 * cert.limit_slack
        ),
        format!(
            "  LP solves         {} in {:.1} ms  ({}, {} search)",
            plan.lp_solves,
            plan.solve_time.as_secs_f64() * 1e3,
            plan.lp_backend,
            plan.search.name()
        ),
        format!(
            "  max |swing|       {:.4} deg  (limit {:.4} deg)",
            ver.max_swing.to_degrees(),
            lim.swing_angle.to_degrees()
        ),
        format!(
            "  between samples   {:.4} deg  (max |swing| over continuous time)",
            ver.max_swing_continuous.to_degrees()
        ),
        format!(
            "  max |velocity|    {:.4} m/s  (limit {} m/s)",
            ver.max_velocity, lim.velocity
        ),
        format!(
            "  max |accel.|      {:.4} m/s^2  (limit {} m/s^2)",
            ver.max_acceleration, lim.acceleration
        ),
    ];
    if let (Some(j), Some(jl)) = (ver.max_jerk, lim.jerk) {
        lines.push(format!(
            "  max |jerk|        {j:.4} m/s^3  (limit {jl} m/s^3)"
        ));
    }
    lines.push(format!("  terminal error    {:.1e}", ver.terminal_error));
    lines.push(String::new());
    lines.extend(rows(tr));
    lines.join("\n") + "\n"
}

fn certificate_line(cert: &Certificate) -> String {
    let (Some(n), Some(inf)) = (cert.infeasible_samples, &cert.infeasibility) else {
        return match cert.infeasible_samples {
            Some(n) => format!("  certificate       {n} samples cannot leave the start"),
            None => "  certificate       already at rest at the target".to_string(),
        };
    };
    let proof = if inf.farkas.proven {
        "Farkas certificate checked"
    } else {
        "solver's word: its certificate did not check"
    };
    match inf.limit_shortfall {
        Some(s) => format!(
            "  certificate       {n} samples infeasible: every limit would have to be {:.4} % looser ({proof})",
            100.0 * s
        ),
        None => format!(
            "  certificate       {n} samples cannot reach the target at any limits ({proof})"
        ),
    }
}

fn rows(tr: &Trajectory) -> Vec<String> {
    let mut header = format!(
        "{:>9} {:>10} {:>9} {:>11} {:>13} {:>10}",
        "t [s]", "x [m]", "v [m/s]", "theta [deg]", "omega [deg/s]", "a [m/s^2]"
    );
    if tr.jerk.is_some() {
        header += &format!(" {:>12}", "jerk [m/s^3]");
    }
    let stride = tr.samples().div_ceil(TABLE_ROWS).max(1);
    let mut ks: Vec<usize> = (0..=tr.samples()).step_by(stride).collect();
    if ks.last() != Some(&tr.samples()) {
        ks.push(tr.samples());
    }
    let row = |k: usize| {
        let mut line = format!(
            "{:>9.3} {:>10.4} {:>9.4} {:>11.4} {:>13.4} {:>10.4}",
            tr.t[k],
            tr.x[k],
            tr.v[k],
            tr.theta[k].to_degrees(),
            tr.omega[k].to_degrees(),
            tr.a[k]
        );
        if let Some(j) = &tr.jerk {
            line += &format!(" {:>12.4}", j[k]);
        }
        line
    };
    std::iter::once(header)
        .chain(ks.into_iter().map(row))
        .collect()
}
