//! JSON report of a plan. Field names are an interface:
//! `status`, `model`, `sample_period`, `samples`, `arrival_time`, `infeasible_samples`,
//! `lp_solves` (the coarse calibration LP of the fast path included), `solve_time_ms` (the
//! whole search: every LP, every verification), `lp_backend` (`structured-ipm` or
//! `clarabel`), `search` (`secant` or `bisection`), `trajectory` (`t`, `x`, `v`, `theta`,
//! `omega`, `a`, `jerk`), `max_swing_continuous` (the exact `max |θ(t)|` between samples
//! too), plus `limits`, `verification` (extremes as re-simulated), `certificate`
//! (`limit_slack` of the plan at `N*`; at `N* − 1` the `limit_shortfall` and the `farkas`
//! check), and `message` when there is no plan. With `--method reference` the slack and the
//! shortfall are the LP optima `−t*` and `t*`; the fast path solves the last probes for the
//! sign only, so its slack is the returned plan's own and its shortfall a lower bound on
//! `t*`, proven by the same certificate.

use crate::crane::trajectory::Trajectory;
use crate::planner::plan::{Plan, Status};
use crate::planner::refine::NonlinearReport;
use crate::planner::search::{Certificate, Infeasibility, Strategy};
use crate::planner::verify::Verification;
use crate::problem::Limits;
use serde::Serialize;

#[derive(Serialize)]
struct PlanJson<'a> {
    status: Status,
    model: &'static str,
    sample_period: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    samples: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    arrival_time: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    infeasible_samples: Option<Option<usize>>,
    lp_backend: &'static str,
    search: Strategy,
    lp_solves: usize,
    solve_time_ms: f64,
    limits: &'a Limits,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_swing_continuous: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    verification: Option<&'a Verification>,
    #[serde(skip_serializing_if = "Option::is_none")]
    certificate: Option<CertificateJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nonlinear: Option<&'a NonlinearReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trajectory: Option<&'a Trajectory>,
}

#[derive(Serialize)]
struct CertificateJson<'a> {
    limit_slack: f64,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    infeasible: Option<&'a Infeasibility>,
}

impl<'a> From<&'a Certificate> for CertificateJson<'a> {
    fn from(c: &'a Certificate) -> Self {
        CertificateJson {
            limit_slack: c.limit_slack,
            infeasible: c.infeasibility.as_ref(),
        }
    }
}

/// The plan as pretty-printed JSON with a trailing newline.
pub fn plan_json(plan: &Plan, limits: &Limits) -> String {
    let cert = plan.certificate.as_ref();
    let doc = PlanJson {
        status: plan.status,
        model: plan.model.name(),
        sample_period: plan.sample_period,
        samples: cert.map(|c| c.samples),
        arrival_time: plan.arrival_time(),
        infeasible_samples: cert.map(|c| c.infeasible_samples),
        lp_backend: plan.lp_backend,
        search: plan.search,
        lp_solves: plan.lp_solves,
        solve_time_ms: plan.solve_time.as_secs_f64() * 1e3,
        limits,
        max_swing_continuous: plan.verification.map(|v| v.max_swing_continuous),
        verification: plan.verification.as_ref(),
        certificate: cert.map(CertificateJson::from),
        nonlinear: plan.nonlinear.as_ref(),
        message: plan.message.as_deref(),
        trajectory: plan.trajectory.as_ref(),
    };
    let mut text = serde_json::to_string_pretty(&doc).expect("plan JSON serializes");
    text.push('\n');
    text
}
