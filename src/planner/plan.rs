//! The planner's front door: validate, search, refine when asked, and return a verified plan
//! or the reason there is none.
//!
//! A [`Plan`] is an [`Outcome`] and the [`Stats`] every outcome has. The outcome cannot be
//! read wrong: an optimal plan always carries its trajectory, its certificate and its
//! verification; "no plan within the cap" carries its evidence; a solver failure its cause.
//! None of them is an error: [`crate::Error`] is for bad input.
//!
//! ```
//! use craneplan::problem::{Crane, Limits, Problem};
//! use craneplan::Outcome;
//! let problem = Problem::new(Crane::new(1.2, 9.8), 10.0, Limits::new(0.1, 2.0, 1.0), 0.1);
//! let plan = craneplan::plan(&problem)?;
//! match &plan.outcome {
//!     Outcome::Optimal(optimal) => {
//!         assert_eq!(optimal.certificate.samples, 77);
//!         assert!(optimal.verification.max_swing <= 0.1 * (1.0 + 1e-6));
//!     }
//!     other => panic!("{other:?}"),
//! }
//! # Ok::<(), craneplan::Error>(())
//! ```

use crate::crane::discretize::zero_order_hold;
use crate::crane::model::{ContinuousModel, ModelKind};
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::lp::warm_start::WarmStart;
use crate::planner::lp::{dynamics_only, ClarabelBackend, LpBackend, StructuredBackend};
use crate::planner::refine::{refine, NonlinearReport};
use crate::planner::robust::{self, RobustReport};
use crate::planner::search::{
    minimum_horizon, Certificate, HorizonOracle, Infeasibility, NoPlanEvidence, Precision, Probe,
    SearchFailure, SearchOutcome, Solve, Strategy, Work, WARM_START,
};
use crate::planner::settings::{Method, PlanSettings};
use crate::planner::verify::Verification;
use crate::problem::{Problem, SwingModel};
use serde::Serialize;
use std::time::Duration;

/// How planning ended, in one word. "No plan" is an answer, not an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Status {
    /// A minimum-time plan, verified, with its certificate.
    Optimal,
    /// Nothing arrives within `planner.max_duration`.
    Infeasible,
    /// No backend gave a usable answer, or the work budget ran out.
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
#[non_exhaustive]
pub struct Plan {
    /// How planning ended, with what each ending carries.
    pub outcome: Outcome,
    /// What it took.
    pub stats: Stats,
}

/// How planning ended.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Outcome {
    /// A minimum-time plan.
    Optimal(Box<Optimal>),
    /// Nothing arrives within the cap.
    Infeasible(NoPlan),
    /// No usable answer.
    SolverFailure(SearchFailure),
}

/// A minimum-time plan: verified, with the evidence that it is the minimum.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Optimal {
    /// `N*` and the evidence for it.
    pub certificate: Certificate,
    /// The re-simulated trajectory, `N* + 1` samples.
    pub trajectory: Trajectory,
    /// Its extremes as verified.
    pub verification: Verification,
    /// The model's input at samples `0 … N*−1`.
    pub inputs: Vec<f64>,
    /// What refining on the nonlinear crane cost (`planner.model = "nonlinear"` only).
    pub nonlinear: Option<NonlinearReport>,
    /// The range of rope lengths the plan holds, proven (`[robust]` only).
    pub robust: Option<RobustReport>,
}

/// Why planning gave no optimal plan, for those who plan on another's behalf (a replan, a
/// baseline of `compare`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unplanned {
    /// Nothing arrives within the cap.
    #[error("{0}")]
    NoPlan(Box<NoPlan>),
    /// No usable answer (a passed deadline is [`crate::planner::search::FailureCause::TimeLimit`]).
    #[error("{0}")]
    SolverFailure(Box<SearchFailure>),
    /// The problem is refused (a value out of the range rule, say); the refusal's message.
    #[error("{0}")]
    Refused(String),
}

impl Unplanned {
    /// The optimal plan of `planned`, or why there is none.
    pub fn optimal(planned: &Result<Plan, Error>) -> Result<&Optimal, Unplanned> {
        let plan = planned
            .as_ref()
            .map_err(|e| Unplanned::Refused(e.to_string()))?;
        Unplanned::of(plan)
    }

    /// The optimal plan of `plan`, or why it has none.
    pub fn of(plan: &Plan) -> Result<&Optimal, Unplanned> {
        match &plan.outcome {
            Outcome::Optimal(optimal) => Ok(optimal),
            Outcome::Infeasible(no_plan) => Err(Unplanned::NoPlan(Box::new(no_plan.clone()))),
            Outcome::SolverFailure(failure) => {
                Err(Unplanned::SolverFailure(Box::new(failure.clone())))
            }
        }
    }
}

/// Nothing arrives within the cap.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct NoPlan {
    /// The cap searched (samples).
    pub max_samples: usize,
    /// The cap (s).
    pub max_duration: f64,
    /// Why.
    pub evidence: NoPlanEvidence,
}

/// What every plan has: the model, the method and the work it took.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Stats {
    /// Which model was planned on.
    pub model: ModelKind,
    /// Which pendulum the plan holds on.
    pub swing_model: SwingModel,
    /// Sample period `T` (s).
    pub sample_period: f64,
    /// The method.
    pub method: Method,
    /// The first LP backend asked ([`LpBackend::name`]).
    pub lp_backend: &'static str,
    /// The search strategy.
    pub search: Strategy,
    /// Number of LPs solved (the coarse calibration and every backend asked included), with
    /// the horizons decided without one: by the dynamics alone (`lp::dynamics_only`) or by a
    /// replan's warm start (`backend: "warm-start"`, [`crate::planner::lp::warm_start`]).
    pub lp_solves: usize,
    /// LPs answered by a backend after the first (a failure or an answer that did not
    /// check passed them on); the exact decisions of the dynamics alone
    /// (`lp::dynamics_only`) and a warm start's are not among them.
    pub fallback_solves: usize,
    /// Every LP solved, in order.
    pub solves: Vec<Solve>,
    /// Wall time of the whole plan, every LP and every verification included.
    pub solve_time: Duration,
}

impl Plan {
    /// The outcome in one word.
    pub fn status(&self) -> Status {
        match self.outcome {
            Outcome::Optimal(_) => Status::Optimal,
            Outcome::Infeasible(_) => Status::Infeasible,
            Outcome::SolverFailure(_) => Status::SolverFailure,
        }
    }

    /// The optimal plan, if there is one.
    pub fn optimal(&self) -> Option<&Optimal> {
        match &self.outcome {
            Outcome::Optimal(o) => Some(o),
            _ => None,
        }
    }

    /// The verified trajectory of an optimal plan.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.optimal().map(|o| &o.trajectory)
    }

    /// Arrival time `N* T` (s), for an optimal plan.
    pub fn arrival_time(&self) -> Option<f64> {
        self.optimal()
            .map(|o| crate::numbers::grid_time(o.certificate.samples, self.stats.sample_period))
    }

    /// Why there is no plan; `None` for an optimal plan.
    pub fn message(&self) -> Option<String> {
        match &self.outcome {
            Outcome::Optimal(_) => None,
            Outcome::Infeasible(no) => Some(no.to_string()),
            Outcome::SolverFailure(f) => Some(f.to_string()),
        }
    }
}

impl std::fmt::Display for NoPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::planner::search::bounds::BoundKind;
        let why = match &self.evidence {
            NoPlanEvidence::LowerBound(b) => match b.kind {
                BoundKind::RigidBody => format!(
                    "even the rigid-body time-optimal move (no swing limit) takes {} samples",
                    b.samples
                ),
                BoundKind::Payload => format!(
                    "even the payload alone, whose acceleration the swing limit bounds by g \
                     theta_max, takes {} samples",
                    b.samples
                ),
                BoundKind::Hoist => format!(
                    "the last hoist move ends after {} samples, and the move may not arrive \
                     before it",
                    b.samples
                ),
            },
            NoPlanEvidence::AtCap(e) => match e.limit_shortfall {
                None => "the target cannot be reached in that many samples".to_string(),
                Some(s) => format!(
                    "at the cap every limit would have to be at least {} % looser",
                    crate::numbers::approx(100.0 * s)
                ),
            },
        };
        write!(
            f,
            "no plan arrives within planner.max_duration = {} s ({} samples): {why}",
            crate::numbers::approx(self.max_duration),
            self.max_samples
        )
    }
}

/// The largest LP (nonzeros) Clarabel answers as the fast method's fallback: about 4 s and
/// 350 MiB there.
pub const FALLBACK_SIZE: usize = 900_000;
/// The largest LP its tighter second try answers (about 1 s).
pub const TIGHT_FALLBACK_SIZE: usize = 250_000;
/// The longest one fallback solve may take (s), whatever its size: a plan keeps within
/// seconds, and a horizon it gives up on is passed over like any unanswered one.
pub const FALLBACK_SECONDS: f64 = 4.0;

/// Plans `problem` with the default settings ([`Method::Fast`]).
pub fn plan(problem: &Problem) -> Result<Plan, Error> {
    plan_with(problem, &PlanSettings::default())
}

/// Plans `problem` with `method` and otherwise the default settings.
pub fn plan_by(problem: &Problem, method: Method) -> Result<Plan, Error> {
    plan_with(problem, &PlanSettings::with_method(method))
}

/// Plans `problem` with `settings`. Errors only for an invalid problem or settings.
pub fn plan_with(problem: &Problem, settings: &PlanSettings) -> Result<Plan, Error> {
    with_method(settings, |backends, strategy| {
        plan_with_backends(problem, backends, strategy, settings)
    })
}

/// Plans `problem` with `settings`, trying `warm`'s candidate plan and certificate first
/// (a replan's: [`crate::planner::lp::warm_start`]) on the linearized crane with one rope
/// model (not `[robust]`, not nonlinear, where they would not be the LPs' answers). Errors
/// only for an invalid problem or settings.
pub fn plan_warm(
    problem: &Problem,
    settings: &PlanSettings,
    warm: &WarmStart,
) -> Result<Plan, Error> {
    with_method(settings, |backends, strategy| {
        plan_on(problem, backends, strategy, settings, Some(warm))
    })
}

/// Runs `run` with the backends and the search strategy of `settings.method`.
pub(crate) fn with_method<R>(
    settings: &PlanSettings,
    run: impl FnOnce(&[&dyn LpBackend], Strategy) -> R,
) -> R {
    let structured = StructuredBackend;
    let clarabel = ClarabelBackend::default();
    let tight = ClarabelBackend::tight();
    match settings.method {
        Method::Fast => run(
            &[
                &structured,
                &clarabel.up_to(FALLBACK_SIZE).within(FALLBACK_SECONDS),
                &tight.up_to(TIGHT_FALLBACK_SIZE).within(FALLBACK_SECONDS),
            ],
            Strategy::Secant,
        ),
        Method::Reference => run(&[&clarabel, &tight], Strategy::Bisection),
    }
}

/// What the margin LP of one horizon says ([`decide_horizon`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum HorizonAnswer {
    /// A plan of this many samples exists (verified): every limit holds with `slack` (a
    /// fraction) to spare.
    Feasible {
        /// `−t*`.
        slack: f64,
    },
    /// No plan of this many samples: the shortfall `t*`, the certificate's check and the
    /// limits it blames.
    Infeasible(Infeasibility),
}

/// Decides whether `problem` can arrive in exactly `samples ≥ 1` samples, solving its margin
/// LP to the optimum (not only its sign) on `settings`' method, with every answer checked as
/// the search checks it. For problems of one rope model (not `[robust]`, not nonlinear: the
/// LP is the linearized crane's). Errors for an invalid problem or settings;
/// `Ok(Err(failure))` when no backend answers.
pub fn decide_horizon(
    problem: &Problem,
    settings: &PlanSettings,
    samples: usize,
) -> Result<Result<HorizonAnswer, SearchFailure>, Error> {
    problem.validate()?;
    settings.validate()?;
    if samples == 0 || problem.robust.is_some() || problem.planner.model == SwingModel::Nonlinear {
        return Err(Error::invalid_option(
            "samples",
            samples,
            "a horizon is decided for at least one sample, on a problem without [robust] on \
             the linearized crane",
        ));
    }
    Ok(probe_horizon(problem, settings, samples))
}

/// [`decide_horizon`] for the relaxation of a robust `problem` on the model `lengths` (the
/// nominal first, `planner::robust::relaxation`): infeasible there, no plan that
/// holds the range arrives in `samples`, and every limit must loosen at least its shortfall.
pub fn decide_relaxed_horizon(
    problem: &Problem,
    settings: &PlanSettings,
    lengths: &[f64],
    samples: usize,
) -> Result<Result<HorizonAnswer, SearchFailure>, Error> {
    problem.validate()?;
    settings.validate()?;
    let (Some(range), true) = (&problem.robust, samples > 0) else {
        return Err(Error::invalid_option(
            "samples",
            samples,
            "a relaxation's horizon is decided for at least one sample, on a problem with \
             [robust]",
        ));
    };
    let relaxed = crate::planner::robust::relaxation(problem, range, lengths);
    Ok(probe_horizon(&relaxed, settings, samples))
}

/// The margin LP of `problem` at `samples`, to its optimum.
fn probe_horizon(
    problem: &Problem,
    settings: &PlanSettings,
    samples: usize,
) -> Result<HorizonAnswer, SearchFailure> {
    with_method(settings, |backends, _| {
        let work = Work::new(settings);
        let oracle = HorizonOracle::new(problem, backends, &work);
        oracle
            .probe(samples, Precision::Margin)
            .map(|probe| match probe {
                Probe::Feasible { slack, .. } => HorizonAnswer::Feasible { slack },
                Probe::Infeasible(evidence) => HorizonAnswer::Infeasible(evidence),
            })
    })
}

/// Plans `problem` asking `backends` in order for every LP (the next one answers what the one
/// before fails, or answers in a way that does not check), with the search `strategy`. This
/// is the seam tests drive with backends that lie or fail. Errors only for an invalid problem
/// or settings, or no backend.
pub fn plan_with_backends(
    problem: &Problem,
    backends: &[&dyn LpBackend],
    strategy: Strategy,
    settings: &PlanSettings,
) -> Result<Plan, Error> {
    plan_on(problem, backends, strategy, settings, None)
}

/// [`plan_with_backends`], with a warm start where it applies ([`plan_warm`]).
fn plan_on(
    problem: &Problem,
    backends: &[&dyn LpBackend],
    strategy: Strategy,
    settings: &PlanSettings,
    warm: Option<&WarmStart>,
) -> Result<Plan, Error> {
    problem.validate()?;
    settings.validate()?;
    let Some(first) = backends.first() else {
        return Err(Error::invalid_option(
            "backends",
            "[]",
            "must name at least one LP backend",
        ));
    };
    let work = Work::new(settings);
    let (searched, robust) = match &problem.robust {
        Some(range) => robust::search(problem, range, backends, &work, strategy),
        None => {
            let given = warm.and_then(|w| w.stages.as_ref());
            let oracle = HorizonOracle::on_stages(problem, backends, &work, given);
            let oracle = match warm {
                Some(warm) if problem.planner.model == SwingModel::Linear => {
                    oracle.with_warm_start(warm)
                }
                _ => oracle,
            };
            (minimum_horizon(problem, &oracle, strategy), None)
        }
    };
    let outcome = match searched {
        SearchOutcome::Found { certificate, plan }
            if problem.planner.model == SwingModel::Nonlinear && certificate.samples > 0 =>
        {
            let continuous = ContinuousModel::crane(
                problem.model_kind(),
                problem.crane.rope_length,
                problem.crane.gravity,
            );
            let model = zero_order_hold(&continuous, problem.planner.sample_period);
            match refine(problem, &model, backends, &work, &plan.inputs) {
                Ok(refined) => Outcome::Optimal(Box::new(Optimal {
                    certificate: Certificate {
                        samples: refined.samples,
                        limit_slack: refined.slack,
                        infeasible_samples: Some(refined.samples - 1),
                        infeasibility: refined.below,
                        hoist_end_samples: problem
                            .hoists()
                            .then(|| crate::planner::search::bounds::hoist_samples(problem)),
                    },
                    trajectory: refined.plan.trajectory,
                    verification: refined.plan.verification,
                    inputs: refined.plan.inputs,
                    nonlinear: Some(refined.report),
                    robust: None,
                })),
                Err(failure) => Outcome::SolverFailure(failure),
            }
        }
        SearchOutcome::Found { certificate, plan } => {
            let plan = *plan;
            Outcome::Optimal(Box::new(Optimal {
                certificate,
                trajectory: plan.trajectory,
                verification: plan.verification,
                inputs: plan.inputs,
                nonlinear: None,
                robust,
            }))
        }
        SearchOutcome::NoPlan {
            max_samples,
            evidence,
        } => Outcome::Infeasible(NoPlan {
            max_samples,
            max_duration: problem.max_duration(),
            evidence,
        }),
        SearchOutcome::Failed(failure) => Outcome::SolverFailure(failure),
    };
    let solve_time = work.elapsed();
    let lp_solves = work.solves();
    let solves = work.into_record();
    let fallback_solves = solves
        .iter()
        .filter(|s| s.feasible.is_some())
        .filter(|s| ![first.name(), dynamics_only::NAME, WARM_START].contains(&s.backend))
        .count();
    Ok(Plan {
        outcome,
        stats: Stats {
            model: problem.model_kind(),
            swing_model: problem.planner.model,
            sample_period: problem.planner.sample_period,
            method: settings.method,
            lp_backend: first.name(),
            search: strategy,
            lp_solves,
            fallback_solves,
            solves,
            solve_time,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The backends a method asks, in order, with the largest LP each is asked about.
    fn chain(method: Method) -> (Vec<(&'static str, Option<usize>)>, Strategy) {
        let settings = PlanSettings {
            method,
            ..PlanSettings::default()
        };
        with_method(&settings, |backends, strategy| {
            let named = backends.iter().map(|b| (b.name(), b.max_size())).collect();
            (named, strategy)
        })
    }

    #[test]
    fn an_answer_that_fails_its_check_is_asked_again_of_clarabel_then_clarabel_tighter() {
        let (fast, strategy) = chain(Method::Fast);
        assert_eq!(
            fast,
            [
                ("structured-ipm", None),
                ("clarabel", Some(FALLBACK_SIZE)),
                ("clarabel-tight", Some(TIGHT_FALLBACK_SIZE)),
            ]
        );
        assert_eq!(strategy, Strategy::Secant);
        let (reference, strategy) = chain(Method::Reference);
        assert_eq!(reference, [("clarabel", None), ("clarabel-tight", None)]);
        assert_eq!(strategy, Strategy::Bisection);
    }
}
