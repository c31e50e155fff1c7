//! Why a plan could not be made: every backend failed or was refuted at some horizon, the
//! work budget or the time ran out, or the nonlinear refinement did not settle.

use crate::planner::lp::LpFailure;
use crate::planner::verify::VerificationFailure;
use std::fmt;
use std::time::Duration;

/// A solver failure: where, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("solver failure at N = {samples}: {cause}")]
pub struct SearchFailure {
    /// The horizon at which it happened (samples).
    pub samples: usize,
    /// Why.
    pub cause: FailureCause,
}

/// Why no answer could be had.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FailureCause {
    /// Every backend asked failed, or claimed a plan that failed verification.
    Unanswered(Vec<Attempt>),
    /// [`crate::planner::settings::PlanSettings::max_lp_solves`] LPs were solved.
    LpLimit(usize),
    /// [`crate::planner::settings::PlanSettings::time_limit`] passed.
    TimeLimit(Duration),
    /// The horizon's LP would have `size` nonzeros, more than
    /// [`crate::planner::settings::PlanSettings::max_lp_size`] (`limit`).
    LpTooLarge {
        /// Its nonzeros.
        size: usize,
        /// The limit.
        limit: usize,
    },
    /// The nonlinear refinement gave no plan.
    Refinement(RefineFailure),
    /// A robust plan's range of rope lengths could not be proven
    /// ([`crate::planner::robust`]).
    RobustUnproven {
        /// The lengths the last LP held.
        model_lengths: usize,
        /// Whether another length would pass [`crate::planner::robust::MAX_STEP_WORK`] (else
        /// [`crate::planner::robust::MAX_MODEL_LENGTHS`] is reached or the worst length is
        /// already held).
        work_bound: bool,
        /// The largest bound found on the swing over the range (rad).
        max_swing: f64,
        /// The largest bound found on the residual swing (rad).
        max_residual: f64,
    },
}

/// One backend's try at a horizon that gave nothing usable.
#[derive(Debug, Clone, PartialEq)]
pub struct Attempt {
    /// The backend.
    pub backend: &'static str,
    /// What went wrong.
    pub problem: AttemptProblem,
}

/// What went wrong in an [`Attempt`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AttemptProblem {
    /// The backend gave no answer.
    Failed(LpFailure),
    /// The backend claimed a plan, and re-simulating it broke a check.
    Unverified(VerificationFailure),
}

/// Why the nonlinear refinement gave no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RefineFailure {
    /// The linearizations at a horizon did not settle.
    #[error("the linearization at N = {samples} did not settle in {iterations} iterations")]
    NotSettled {
        /// The horizon.
        samples: usize,
        /// Iterations tried there.
        iterations: usize,
    },
    /// The linearization's plan moves the pendulum outside the range where the iteration
    /// means anything (its margin grows without bound).
    #[error(
        "the linearization at N = {samples} diverges (every limit would have to be {} times looser)",
        crate::numbers::sci(1.0 + .margin, 4)
    )]
    Diverged {
        /// The horizon.
        samples: usize,
        /// The margin when it was given up.
        margin: f64,
    },
    /// Growing the horizon did not lower the converged linearization's shortfall: what
    /// binds does not depend on the move's duration (a start the limits cannot hold on the
    /// nonlinear crane, say), and a longer plan would not help.
    #[error(
        "the linearization's shortfall stays at {} from N = {from} to N = {to}: a longer plan does not help",
        crate::numbers::sci(*.shortfall, 3)
    )]
    Stalled {
        /// The horizon where the shortfall last fell.
        from: usize,
        /// The horizon where the refinement gave up.
        to: usize,
        /// The shortfall there (every limit would have to be this fraction looser).
        shortfall: f64,
    },
    /// The refinement solved its limit of linearizations without a plan.
    #[error("the refinement reached its limit of {linearizations} linearizations without a plan")]
    Budget {
        /// The limit ([`crate::planner::refine::MAX_LINEARIZATIONS`]).
        linearizations: usize,
    },
    /// Every horizon up to the cap was infeasible for its converged linearization.
    #[error("no nonlinear plan within planner.max_duration ({max_samples} samples)")]
    Cap {
        /// The cap (samples).
        max_samples: usize,
    },
    /// The converged plan failed the independent nonlinear re-simulation.
    #[error("the refined plan fails verification: {0}")]
    Unverified(VerificationFailure),
}

impl fmt::Display for FailureCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FailureCause::Unanswered(attempts) if attempts.is_empty() => {
                write!(f, "no backend answered")
            }
            FailureCause::Unanswered(attempts) => {
                let parts: Vec<String> = attempts.iter().map(|a| a.to_string()).collect();
                write!(f, "{}", parts.join("; then "))
            }
            FailureCause::LpLimit(n) => write!(
                f,
                "the plan reached its limit of {n} LP solves (PlanSettings::max_lp_solves)"
            ),
            FailureCause::TimeLimit(limit) => {
                write!(f, "the time limit of {} s passed", limit.as_secs_f64())
            }
            FailureCause::LpTooLarge { size, limit } => write!(
                f,
                "its LP would have {size} nonzeros, more than the plan's limit of {limit} \
                 (PlanSettings::max_lp_size); fewer samples (a longer planner.sample_period) or \
                 fewer rows per sample (planner.between_samples = false) make it smaller"
            ),
            FailureCause::Refinement(r) => write!(f, "nonlinear refinement: {r}"),
            FailureCause::RobustUnproven {
                model_lengths,
                work_bound,
                max_swing,
                max_residual,
            } => write!(
                f,
                "the range of rope lengths is not proven with {model_lengths} model lengths \
                 (bounds found: swing {} rad, residual swing {} rad){}",
                crate::numbers::sci(*max_swing, 3),
                crate::numbers::sci(*max_residual, 3),
                match work_bound {
                    true => format!(
                        "; one more length would pass the work bound of N (n^3 + r n^2) = {}: a \
                         narrower range, a larger residual_swing or a longer sample period \
                         needs fewer",
                        crate::numbers::sci(crate::planner::robust::MAX_STEP_WORK, 1)
                    ),
                    false => String::new(),
                }
            ),
        }
    }
}

impl fmt::Display for Attempt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.problem {
            AttemptProblem::Failed(why) => write!(f, "{}: {why}", self.backend),
            AttemptProblem::Unverified(why) => {
                write!(f, "{} reported a plan, but {why}", self.backend)
            }
        }
    }
}
