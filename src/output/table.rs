//! The human-readable report: a summary, then the trajectory every ~0.5 s (angles in degrees).

use crate::plan::Plan;
use crate::problem::Problem;
use crate::trajectory::Trajectory;
use std::fmt::Write;

/// Number of trajectory rows shown, about.
const TABLE_ROWS: usize = 20;

/// The plan as a text report for a person.
pub fn plan_table(plan: &Plan, problem: &Problem) -> String {
    let mut out = String::new();
    let w = &mut out;
    let (Some(cert), Some(tr), Some(ver)) =
        (&plan.certificate, &plan.trajectory, &plan.verification)
    else {
        let msg = plan.message.as_deref().unwrap_or("no plan");
        writeln!(w, "status: {}\n{msg}", plan.status.name()).unwrap();
        return out;
    };
    let t = plan.sample_period;
    let lim = &problem.limits;
    writeln!(
        w,
        "craneplan: minimum-time plan ({} model)",
        plan.model.name()
    )
    .unwrap();
    writeln!(
        w,
        "  arrival time      {:.4} s  ({} samples of {t} s)",
        cert.samples as f64 * t,
        cert.samples
    )
    .unwrap();
    match (cert.infeasible_samples, &cert.infeasibility) {
        (Some(n), Some(c)) => writeln!(
            w,
            "  certificate       {n} samples infeasible (Farkas check {})",
            if c.farkas.proven {
                "proven"
            } else {
                "inconclusive; solver's word"
            }
        ),
        (Some(n), None) => writeln!(w, "  certificate       {n} samples cannot leave the start"),
        _ => writeln!(w, "  certificate       already at rest at the target"),
    }
    .unwrap();
    writeln!(
        w,
        "  LP solves         {} in {:.1} ms",
        plan.lp_solves,
        plan.solve_time.as_secs_f64() * 1e3
    )
    .unwrap();
    writeln!(
        w,
        "  max |swing|       {:.4} deg  (limit {:.4} deg)",
        ver.max_swing.to_degrees(),
        lim.swing_angle.to_degrees()
    )
    .unwrap();
    writeln!(
        w,
        "  max |velocity|    {:.4} m/s  (limit {} m/s)",
        ver.max_velocity, lim.velocity
    )
    .unwrap();
    writeln!(
        w,
        "  max |accel.|      {:.4} m/s^2  (limit {} m/s^2)",
        ver.max_acceleration, lim.acceleration
    )
    .unwrap();
    if let (Some(j), Some(jl)) = (ver.max_jerk, lim.jerk) {
        writeln!(w, "  max |jerk|        {j:.4} m/s^3  (limit {jl} m/s^3)").unwrap();
    }
    writeln!(w, "  terminal error    {:.1e}", ver.terminal_error).unwrap();
    writeln!(w).unwrap();
    rows(w, tr);
    out
}

fn rows(w: &mut String, tr: &Trajectory) {
    let jerk = tr.jerk.is_some();
    write!(
        w,
        "{:>9} {:>10} {:>9} {:>10} {:>12} {:>9}",
        "t [s]", "x [m]", "v [m/s]", "theta [deg]", "omega [deg/s]", "a [m/s^2]"
    )
    .unwrap();
    if jerk {
        write!(w, " {:>11}", "jerk [m/s^3]").unwrap();
    }
    writeln!(w).unwrap();
    let stride = tr.samples().div_ceil(TABLE_ROWS).max(1);
    let mut ks: Vec<usize> = (0..=tr.samples()).step_by(stride).collect();
    if ks.last() != Some(&tr.samples()) {
        ks.push(tr.samples());
    }
    for k in ks {
        write!(
            w,
            "{:>9.3} {:>10.4} {:>9.4} {:>10.4} {:>12.4} {:>9.4}",
            tr.t[k],
            tr.x[k],
            tr.v[k],
            tr.theta[k].to_degrees(),
            tr.omega[k].to_degrees(),
            tr.a[k]
        )
        .unwrap();
        if let Some(j) = &tr.jerk {
            write!(w, " {:>11.4}", j[k]).unwrap();
        }
        writeln!(w).unwrap();
    }
}
