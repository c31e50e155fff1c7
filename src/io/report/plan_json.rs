//! JSON report of a plan. Field names are an interface:
//!
//! * every plan: `craneplan_version`, `status` (`optimal`, `infeasible`, `solver_failure`),
//!   `model` (`acceleration` or `jerk`), `swing_model` (`linear` or `nonlinear`),
//!   `sample_period`, `method` (`fast` or `reference`), `lp_backend` (the first backend
//!   asked: `structured-ipm` or `clarabel`), `search` (`secant` or `bisection`), `lp_solves`
//!   (the coarse calibration LP of the fast path and every backend asked included),
//!   `fallback_solves` (LPs answered by a later backend), `solve_time_ms` (the whole plan:
//!   every LP, every verification), `limits`, and `solves`: every LP in order, as
//!   `{samples, purpose, backend, feasible, sign_only}` (`purpose` is `search`,
//!   `calibration` or `refinement`; `feasible` is `null` when the backend's answer was not
//!   usable);
//! * an optimal plan: `samples`, `arrival_time`, `infeasible_samples`, `max_swing_continuous`
//!   (the exact `max |θ(t)|` between samples too), `verification` (extremes as
//!   re-simulated), `certificate` (`limit_slack` of the plan at `N*`; at `N* − 1` the
//!   `limit_shortfall`, `sign_only` and the `farkas` check; with hoisting
//!   `hoist_end_samples`, the first sample after the last hoist move, and when that is `N*`
//!   no LP evidence at `N* − 1`: the rule rules it out), `nonlinear` (when refined for
//!   eq. 1), `robust` (with `[robust]`: `rope_length_min`, `rope_length_max`,
//!   `residual_swing_limit`, `max_residual_swing` and `max_swing` (the proven bounds over the
//!   range), `model_lengths` (the final LP's, the nominal first), `lower_bound_samples` and
//!   `lower_bound_proven` (the relaxation's least horizon and whether its certificate one
//!   below is proven), `evaluated_lengths`, and the sensitivity curve `lengths`,
//!   `residual`, with `nominal_residual` the nominal plan's at the same lengths), and
//!   `trajectory` (`t`, `x`, `v`, `theta`, `omega`, `theta2` and `omega2` on the
//!   double pendulum, `a`, `jerk` in the jerk model, `rope_length` and `rope_rate` with
//!   hoisting);
//! * no plan: `message`, and `no_plan` (`max_samples`, `max_duration`, `evidence`) or
//!   `failure` (`samples`, `cause`).
//!
//! With `--method reference` the slack and the shortfall are the LP optima `−t*` and `t*`;
//! the fast path solves the last probes for the sign only (and, once a horizon is feasible,
//! its other steps to a percent of their margin), so its slack is the returned plan's own and
//! its shortfall a lower bound on `t*` (`sign_only: true`), proven by the same certificate.

use crate::analysis::requirement::RequirementCheck;
use crate::analysis::sensitivity::Sensitivity;
use crate::crane::trajectory::Trajectory;
use crate::planner::lp::binding::Binding;
use crate::planner::plan::{Outcome, Plan, Status};
use crate::planner::refine::NonlinearReport;
use crate::planner::robust::RobustReport;
use crate::planner::search::{Infeasibility, NoPlanEvidence, Solve, Strategy};
use crate::planner::verify::Verification;
use crate::problem::Limits;
use serde::Serialize;

#[derive(Serialize)]
struct PlanJson<'a> {
    craneplan_version: &'static str,
    status: Status,
    model: &'static str,
    swing_model: &'static str,
    sample_period: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    samples: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    arrival_time: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    infeasible_samples: Option<Option<usize>>,
    method: &'static str,
    lp_backend: &'static str,
    search: Strategy,
    lp_solves: usize,
    fallback_solves: usize,
    solve_time_ms: f64,
    limits: &'a Limits,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_swing_continuous: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    verification: Option<&'a Verification>,
    #[serde(skip_serializing_if = "Option::is_none")]
    certificate: Option<CertificateJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    binding: Option<&'a Binding>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensitivity: Option<&'a Sensitivity>,
    #[serde(skip_serializing_if = "Option::is_none")]
    requirement: Option<&'a RequirementCheck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nonlinear: Option<&'a NonlinearReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    robust: Option<&'a RobustReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    no_plan: Option<NoPlanJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<FailureJson>,
    solves: &'a [Solve],
    #[serde(skip_serializing_if = "Option::is_none")]
    trajectory: Option<&'a Trajectory>,
}

#[derive(Serialize)]
struct CertificateJson<'a> {
    limit_slack: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    hoist_end_samples: Option<usize>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    infeasible: Option<&'a Infeasibility>,
}

#[derive(Serialize)]
struct NoPlanJson<'a> {
    max_samples: usize,
    max_duration: f64,
    evidence: &'a NoPlanEvidence,
}

#[derive(Serialize)]
struct FailureJson {
    samples: usize,
    cause: String,
}

/// What a plan's report may answer besides the plan: the requirement check and the
/// sensitivities (`requirement` and `sensitivity` in the JSON).
#[derive(Debug, Clone, Copy, Default)]
pub struct Answers<'a> {
    /// `[requirement]`'s answer.
    pub requirement: Option<&'a RequirementCheck>,
    /// `--sensitivity`'s answer.
    pub sensitivity: Option<&'a Sensitivity>,
}

/// The plan as pretty-printed JSON with a trailing newline.
pub fn plan_json(plan: &Plan, limits: &Limits) -> String {
    plan_json_with(plan, limits, Answers::default())
}

/// [`plan_json`] with `answers`.
pub fn plan_json_with(plan: &Plan, limits: &Limits, answers: Answers) -> String {
    let doc = document(plan, limits, answers);
    // Only maps with non-string keys fail to serialize, and the document has none.
    let mut text = serde_json::to_string_pretty(&doc).expect("the plan serializes");
    text.push('\n');
    text
}

/// The same document as [`plan_json_with`] on one line, without a newline (for JSON lines).
pub fn plan_json_line(plan: &Plan, limits: &Limits, answers: Answers) -> String {
    serde_json::to_string(&document(plan, limits, answers)).expect("the plan serializes")
}

fn document<'a>(plan: &'a Plan, limits: &'a Limits, answers: Answers<'a>) -> PlanJson<'a> {
    let stats = &plan.stats;
    let optimal = plan.optimal();
    let cert = optimal.map(|o| &o.certificate);
    PlanJson {
        craneplan_version: crate::VERSION,
        status: plan.status(),
        model: stats.model.name(),
        swing_model: stats.swing_model.name(),
        sample_period: stats.sample_period,
        samples: cert.map(|c| c.samples),
        arrival_time: plan.arrival_time(),
        infeasible_samples: cert.map(|c| c.infeasible_samples),
        method: stats.method.name(),
        lp_backend: stats.lp_backend,
        search: stats.search,
        lp_solves: stats.lp_solves,
        fallback_solves: stats.fallback_solves,
        solve_time_ms: stats.solve_time.as_secs_f64() * 1e3,
        limits,
        max_swing_continuous: optimal.map(|o| o.verification.max_swing_continuous),
        verification: optimal.map(|o| &o.verification),
        certificate: cert.map(|c| CertificateJson {
            limit_slack: c.limit_slack,
            hoist_end_samples: c.hoist_end_samples,
            infeasible: c.infeasibility.as_ref(),
        }),
        binding: cert
            .and_then(|c| c.infeasibility.as_ref())
            .and_then(|i| i.binding.as_ref()),
        sensitivity: answers.sensitivity,
        requirement: answers.requirement,
        nonlinear: optimal.and_then(|o| o.nonlinear.as_ref()),
        robust: optimal.and_then(|o| o.robust.as_ref()),
        message: plan.message(),
        no_plan: match &plan.outcome {
            Outcome::Infeasible(no) => Some(NoPlanJson {
                max_samples: no.max_samples,
                max_duration: no.max_duration,
                evidence: &no.evidence,
            }),
            _ => None,
        },
        failure: match &plan.outcome {
            Outcome::SolverFailure(f) => Some(FailureJson {
                samples: f.samples,
                cause: f.cause.to_string(),
            }),
            _ => None,
        },
        solves: &stats.solves,
        trajectory: optimal.map(|o| &o.trajectory),
    }
}
