//! The human-readable report: a summary, then the trajectory at about 20 instants
//! (angles in degrees, labelled; everything else SI). Numbers print as [`crate::numbers`]
//! says: fixed decimals per column, no negative zero.

use crate::analysis::sensitivity::Sensitivity;
use crate::crane::trajectory::Trajectory;
use crate::io::report::plan_json::Answers;
use crate::numbers::{approx, fixed, sci};
use crate::planner::lp::binding::Binding;
use crate::planner::plan::{Optimal, Plan};
use crate::planner::robust::RobustReport;
use crate::planner::search::Certificate;
use crate::problem::Problem;

/// Number of trajectory rows shown, about.
const TABLE_ROWS: usize = 20;

/// The plan as a text report for a person, with what `answers` adds (the requirement check
/// and the sensitivities).
pub fn plan_table(plan: &Plan, problem: &Problem, answers: Answers) -> String {
    let questions = answer_lines(answers);
    let Some(optimal) = plan.optimal() else {
        let msg = plan.message().unwrap_or_else(|| "no plan".into());
        let mut text = format!("status: {}\n{msg}\n", plan.status().name());
        for line in questions {
            text += &(line + "\n");
        }
        return text;
    };
    let mut lines = summary(plan, optimal, problem);
    lines.extend(questions);
    lines.push(String::new());
    lines.extend(rows(&optimal.trajectory));
    lines.join("\n") + "\n"
}

fn summary(plan: &Plan, optimal: &Optimal, problem: &Problem) -> Vec<String> {
    let (stats, cert, ver) = (&plan.stats, &optimal.certificate, &optimal.verification);
    let t = stats.sample_period;
    let lim = &problem.limits;
    let mut lines = vec![
        format!(
            "craneplan: minimum-time plan ({} model, {} {}pendulum)",
            stats.model.name(),
            stats.swing_model.name(),
            if problem.crane.is_double() {
                "double "
            } else {
                ""
            }
        ),
        format!(
            "  arrival time      {} s  ({} samples of {} s)",
            fixed(plan.arrival_time().unwrap_or(0.0), 4),
            cert.samples,
            approx(t)
        ),
        certificate_line(cert),
    ];
    lines.extend(binding_line(cert));
    lines.extend([format!(
        "  limit slack       {} %  (every limit holds with this margin)",
        fixed(100.0 * cert.limit_slack, 4)
    )]);
    if let Some(nl) = &optimal.nonlinear {
        lines.push(format!(
            "  nonlinear         refined for eq. (1) in {} linearizations: {} samples on the \
             small-angle model, {:+} s here",
            nl.iterations,
            nl.linear_samples,
            approx(nl.extra_time)
        ));
        if let Some(why) = &nl.below_undecided {
            lines.push(format!(
                "  one sample less   undecided: {why} (the plan is verified; that it is the \
                 least is not shown)"
            ));
        }
    }
    if let Some(r) = &optimal.robust {
        lines.extend([
            format!("  rope lengths      {}", range_proven(r)),
            format!(
                "  robust LP         {} model lengths, {}",
                r.model_lengths.len(),
                lower_bound(r)
            ),
        ]);
    }
    let fallback = match stats.fallback_solves {
        0 => String::new(),
        n => format!(", {n} answered by a fallback backend"),
    };
    lines.extend([
        format!(
            "  LP solves         {} in {} ms  ({}, {} search, {} method{fallback})",
            stats.lp_solves,
            fixed(stats.solve_time.as_secs_f64() * 1e3, 1),
            stats.lp_backend,
            stats.search.name(),
            stats.method.name()
        ),
        format!(
            "  max |swing|       {} deg  (limit {} deg)",
            fixed(ver.max_swing.to_degrees(), 4),
            fixed(lim.swing_angle.to_degrees(), 4)
        ),
        format!(
            "  between samples   {} deg  (max |swing| over continuous time)",
            fixed(ver.max_swing_continuous.to_degrees(), 4)
        ),
        format!(
            "  max |velocity|    {} m/s  (limit {} m/s)",
            fixed(ver.max_velocity, 4),
            approx(lim.velocity)
        ),
        format!(
            "  max |accel.|      {} m/s^2  (limit {} m/s^2)",
            fixed(ver.max_acceleration, 4),
            approx(lim.acceleration)
        ),
    ]);
    if let (Some(j), Some(jl)) = (ver.max_jerk, lim.jerk) {
        lines.push(format!(
            "  max |jerk|        {} m/s^3  (limit {} m/s^3)",
            fixed(j, 4),
            approx(jl)
        ));
    }
    lines.push(format!(
        "  terminal error    {}",
        sci(ver.terminal_error, 2)
    ));
    lines
}

fn certificate_line(cert: &Certificate) -> String {
    let (Some(n), Some(inf)) = (cert.infeasible_samples, &cert.infeasibility) else {
        return match cert.infeasible_samples {
            Some(n) if cert.hoist_end_samples == Some(n + 1) => format!(
                "  certificate       {n} samples end before the last hoist move does (the \
                 move may not arrive while the rope moves)"
            ),
            Some(0) => "  certificate       0 samples cannot leave the start".to_string(),
            Some(n) => format!("  certificate       none: {n} samples were not decided"),
            None => "  certificate       already at rest at the target".to_string(),
        };
    };
    let proof = if inf.farkas.proven {
        "Farkas certificate checked"
    } else {
        "solver's word: its certificate did not check"
    };
    let at_least = if inf.sign_only { "at least " } else { "" };
    match inf.limit_shortfall {
        Some(s) => format!(
            "  certificate       {n} samples infeasible: every limit would have to be \
             {at_least}{} % looser ({proof})",
            fixed(100.0 * s, 4)
        ),
        None => format!(
            "  certificate       {n} samples cannot reach the target at any limits ({proof})"
        ),
    }
}

/// "set by  velocity 62 %, swing 31 %, acceleration 7 %", from the certificate at N* − 1;
/// nothing without one.
fn binding_line(cert: &Certificate) -> Option<String> {
    let binding = cert.infeasibility.as_ref()?.binding.as_ref()?;
    Some(format!("  set by            {}", shares(binding)))
}

/// "velocity 62 %, swing 31 %, acceleration 7 %".
fn shares(binding: &Binding) -> String {
    let parts: Vec<String> = binding
        .shares()
        .map(|s| format!("{} {} %", s.limit.name(), fixed(100.0 * s.share, 0)))
        .collect();
    parts.join(", ")
}

/// "velocity -0.04 s, swing -0.02 s, acceleration 0 s".
fn savings(sensitivity: &Sensitivity) -> String {
    let parts: Vec<String> = sensitivity
        .savings
        .iter()
        .map(|s| match s.change {
            Some(dt) => format!("{} {} s", s.key(), approx(dt)),
            None => format!("{} (no plan)", s.key()),
        })
        .collect();
    parts.join(", ")
}

/// The lines of the requirement check and the sensitivities.
pub(crate) fn answer_lines(answers: Answers) -> Vec<String> {
    let mut lines = Vec::new();
    if let Some(r) = answers.requirement {
        let within = format!(
            "arrive within {} s ({} samples)",
            approx(r.arrival_time),
            r.samples
        );
        lines.push(match (r.met, r.spare_time) {
            (true, Some(spare)) => {
                format!(
                    "  requirement       {within}: met, {} s to spare",
                    approx(spare)
                )
            }
            (true, None) => format!("  requirement       {within}: met"),
            (false, _) => format!("  requirement       {within}: NOT met"),
        });
        if !r.met {
            let proof = match (r.proven, r.axis) {
                (Some(true), None) => "proven".to_string(),
                (Some(true), Some(axis)) => format!("proven, axis {axis} alone"),
                (_, None) => "not proven".to_string(),
                (_, Some(axis)) => format!("not proven, axis {axis} alone"),
            };
            lines.push(match (r.shortfall, &r.failure) {
                (_, Some(why)) => format!("  shortfall         not decided: {why}"),
                (Some(Some(s)), _) => format!(
                    "  shortfall         every limit would have to be {}{} % looser ({proof})",
                    if r.lower_bound { "at least " } else { "" },
                    fixed(100.0 * s, 4)
                ),
                _ => format!(
                    "  shortfall         the target cannot be reached in so few samples at \
                     any limits ({proof})"
                ),
            });
            if let Some(binding) = &r.binding {
                lines.push(format!("  set by            {}", shares(binding)));
            }
        }
        if let Some(sensitivity) = &r.sensitivity {
            lines.push(format!("  1 % looser saves  {}", savings(sensitivity)));
        }
    }
    if let Some(sensitivity) = answers.sensitivity {
        lines.push(format!("  1 % looser saves  {}", savings(sensitivity)));
    }
    lines
}

fn rows(tr: &Trajectory) -> Vec<String> {
    let mut header = format!(
        "{:>9} {:>10} {:>9} {:>11} {:>13}",
        "t [s]", "x [m]", "v [m/s]", "theta [deg]", "omega [deg/s]"
    );
    if tr.theta2.is_some() {
        header += &format!(" {:>12} {:>14}", "theta2 [deg]", "omega2 [deg/s]");
    }
    header += &format!(" {:>10}", "a [m/s^2]");
    if tr.jerk.is_some() {
        header += &format!(" {:>12}", "jerk [m/s^3]");
    }
    if tr.rope_length.is_some() {
        header += &format!(" {:>8}", "l [m]");
    }
    let stride = tr.samples().div_ceil(TABLE_ROWS).max(1);
    let mut ks: Vec<usize> = (0..=tr.samples()).step_by(stride).collect();
    if ks.last() != Some(&tr.samples()) {
        ks.push(tr.samples());
    }
    let row = |k: usize| {
        let mut line = format!(
            "{:>9} {:>10} {:>9} {:>11} {:>13}",
            fixed(tr.t[k], 3),
            fixed(tr.x[k], 4),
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
        line += &format!(" {:>10}", fixed(tr.a[k], 4));
        if let Some(j) = &tr.jerk {
            line += &format!(" {:>12}", fixed(j[k], 4));
        }
        if let Some(l) = &tr.rope_length {
            line += &format!(" {:>8}", fixed(l[k], 4));
        }
        line
    };
    std::iter::once(header)
        .chain(ks.into_iter().map(row))
        .collect()
}

/// What a robust plan holds over its range: `0.96 to 1.44 m proven: residual swing <= ...`.
pub(crate) fn range_proven(r: &RobustReport) -> String {
    format!(
        "{} to {} m proven: residual swing <= {} deg (limit {} deg), swing <= {} deg",
        approx(r.rope_length_min),
        approx(r.rope_length_max),
        fixed(r.max_residual_swing.to_degrees(), 4),
        fixed(r.residual_swing_limit.to_degrees(), 4),
        fixed(r.max_swing.to_degrees(), 4),
    )
}

/// The relaxation's lower bound of a robust plan, in words.
pub(crate) fn lower_bound(r: &RobustReport) -> String {
    match (r.lower_bound_samples, r.lower_bound_proven) {
        (Some(n), true) => {
            format!("no plan holding the range arrives in fewer than {n} samples (proven)")
        }
        (Some(n), false) => format!("the relaxation's least horizon is {n} samples (unproven)"),
        (None, _) => "no lower bound (its search gave no answer)".to_string(),
    }
}
