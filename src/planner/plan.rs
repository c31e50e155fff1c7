//! The planner's front door: validate, search, and return a verified plan or a status.

use crate::crane::discretize::zero_order_hold;
use crate::crane::model::ContinuousModel;
use crate::crane::model::ModelKind;
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::lp::structured::WithFallback;
use crate::planner::lp::{ClarabelBackend, LpBackend};
use crate::planner::refine::{refine, NonlinearReport};
use crate::planner::search::{minimum_horizon, Certificate, SearchOutcome, Strategy};
use crate::planner::verify::Verification;
use crate::problem::{Problem, SwingModel};
use serde::Serialize;
use std::time::{Duration, Instant};

/// How planning ended. "No plan" is an answer, not an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A minimum-time plan, verified, with its certificate.
    Optimal,
    /// Nothing arrives within `planner.max_duration`.
    Infeasible,
    /// The LP solver gave no answer, or a plan it returned failed verification.
    SolverFailure,
}

impl Status {
    /// The name used in reports: `optimal`, `infeasible`, `solver_failure`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Infeasible => "infeasible",
            Status::SolverFailure => "solver_failure",
        }
    }
}

/// The result of planning one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// How planning ended.
    pub status: Status,
    /// Which model was planned on.
    pub model: ModelKind,
    /// Sample period `T` (s).
    pub sample_period: f64,
    /// `N*` and the evidence for it (optimal plans only).
    pub certificate: Option<Certificate>,
    /// The verified trajectory (optimal plans only).
    pub trajectory: Option<Trajectory>,
    /// The trajectory's extremes as verified (optimal plans only).
    pub verification: Option<Verification>,
    /// The LP backend ([`LpBackend::name`]).
    pub lp_backend: &'static str,
    /// The search strategy.
    pub search: Strategy,
    /// Number of LPs solved.
    pub lp_solves: usize,
    /// Wall time of the whole search, every LP and every verification included.
    pub solve_time: Duration,
    /// Why there is no plan (non-optimal plans only).
    pub message: Option<String>,
    /// What refining on the nonlinear crane cost (`planner.model = "nonlinear"` only).
    pub nonlinear: Option<NonlinearReport>,
}

impl Plan {
    /// Arrival time `N* T` (s), for an optimal plan.
    pub fn arrival_time(&self) -> Option<f64> {
        self.certificate
            .map(|c| c.samples as f64 * self.sample_period)
    }
}

/// Which LP solver and which search plan a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The structured interior-point method ([`crate::planner::lp::structured`], Clarabel on any LP it
    /// fails) and the secant search ([`crate::planner::search::secant`]).
    #[default]
    Fast,
    /// Clarabel on every LP and plain bisection: the straightforward path, kept as the
    /// reference the fast one is checked against.
    Reference,
}

impl Method {
    /// The name used on the command line and in reports: `fast`, `reference`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Fast => "fast",
            Method::Reference => "reference",
        }
    }
}

/// Plans `problem` the fast way ([`Method::Fast`]).
pub fn plan(problem: &Problem) -> Result<Plan, Error> {
    plan_by(problem, Method::Fast)
}

/// Plans `problem` with `method`.
pub fn plan_by(problem: &Problem, method: Method) -> Result<Plan, Error> {
    match method {
        Method::Fast => plan_with(
            problem,
            &WithFallback {
                fallback: ClarabelBackend,
            },
            Strategy::Secant,
        ),
        Method::Reference => plan_with(problem, &ClarabelBackend, Strategy::Bisection),
    }
}

/// Plans `problem` with `backend` and the search `strategy`. Errors only for an invalid
/// problem.
pub fn plan_with(
    problem: &Problem,
    backend: &dyn LpBackend,
    strategy: Strategy,
) -> Result<Plan, Error> {
    problem.validate()?;
    let started = Instant::now();
    let result = minimum_horizon(problem, backend, strategy);
    let mut plan = Plan {
        status: Status::Optimal,
        model: problem.model_kind(),
        sample_period: problem.planner.sample_period,
        certificate: None,
        trajectory: None,
        verification: None,
        lp_backend: backend.name(),
        search: strategy,
        lp_solves: result.probes.len() + result.calibration_solves,
        solve_time: Duration::ZERO,
        message: None,
        nonlinear: None,
    };
    match result.outcome {
        SearchOutcome::Found {
            certificate,
            plan: verified,
        } if problem.planner.model == SwingModel::Nonlinear && certificate.samples > 0 => {
            let continuous = ContinuousModel::crane(
                problem.model_kind(),
                problem.crane.rope_length,
                problem.crane.gravity,
            );
            let model = zero_order_hold(&continuous, problem.planner.sample_period);
            match refine(problem, &model, backend, &verified.inputs) {
                Ok(refined) => {
                    plan.certificate = Some(Certificate {
                        samples: refined.samples,
                        limit_slack: refined.slack,
                        infeasible_samples: Some(refined.samples - 1),
                        infeasibility: refined.below,
                    });
                    plan.trajectory = Some(refined.plan.trajectory);
                    plan.verification = Some(refined.plan.verification);
                    plan.nonlinear = Some(refined.report);
                }
                Err(why) => {
                    plan.status = Status::SolverFailure;
                    plan.message = Some(format!("nonlinear refinement: {why}"));
                }
            }
        }
        SearchOutcome::Found {
            certificate,
            plan: verified,
        } => {
            plan.certificate = Some(certificate);
            plan.trajectory = Some(verified.trajectory);
            plan.verification = Some(verified.verification);
        }
        SearchOutcome::NoPlan {
            max_samples,
            at_cap,
        } => {
            plan.status = Status::Infeasible;
            let why = match at_cap.and_then(|e| e.limit_shortfall) {
                None if at_cap.is_none() => {
                    "even the rigid-body time-optimal move (no swing limit) takes longer"
                        .to_string()
                }
                None => "the target cannot be reached in that many samples".to_string(),
                Some(s) => format!(
                    "at the cap every limit would have to be {:.3} % looser",
                    100.0 * s
                ),
            };
            plan.message = Some(format!(
                "no plan arrives within planner.max_duration = {} s ({max_samples} samples): {why}",
                problem.planner.max_duration
            ));
        }
        SearchOutcome::Failed { samples, reason } => {
            plan.status = Status::SolverFailure;
            plan.message = Some(format!("solver failure at N = {samples}: {reason}"));
        }
    }
    plan.lp_solves += plan.nonlinear.map_or(0, |r| r.iterations);
    plan.solve_time = started.elapsed();
    Ok(plan)
}
