//! Can the move be done in a required time (`[requirement] arrival_time`)?
//!
//! The required time allows `N_r = ⌊arrival_time / T⌋` samples. When the plan needs no more,
//! the requirement is met with `arrival_time − N* T` to spare. When it needs more, the margin
//! LP at `N_r` says by how much every limit would have to loosen together (its optimum
//! `t*`, solved to the optimum, not only its sign), its Farkas certificate proves that it
//! must, and the certificate's multipliers say which limits are the reason
//! ([`crate::planner::lp::binding`]); the sensitivities say what loosening each alone would
//! save ([`super::sensitivity`]).
//!
//! With `[robust]` the LP at `N_r` is the relaxation on the plan's model lengths
//! ([`crate::planner::robust::relaxation`]): its infeasibility proves that no plan holding the
//! range arrives in `N_r`, and its shortfall is how much every limit must loosen at least
//! (`lower_bound`). When the relaxation is feasible nothing is proven either way.

use super::sensitivity::{sensitivity, Sensitivity};
use crate::error::Error;
use crate::planner::lp::binding::Binding;
use crate::planner::plan::{decide_horizon, decide_relaxed_horizon, HorizonAnswer, Plan};
use crate::planner::robust::first_lengths;
use crate::planner::settings::PlanSettings;
use crate::problem::Problem;
use serde::Serialize;

/// The answer to a requirement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementCheck {
    /// The required arrival time (s).
    pub arrival_time: f64,
    /// The samples it allows, `N_r`.
    pub samples: usize,
    /// Whether a plan arrives within it.
    pub met: bool,
    /// Met: the required time less the plan's (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spare_time: Option<f64>,
    /// Not met: how much every limit would have to loosen together for `N_r` samples to do
    /// (a fraction; `null` when no loosening would, because the dynamics alone cannot reach
    /// the target in `N_r` samples).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shortfall: Option<Option<f64>>,
    /// Not met: whether the infeasibility at `N_r` is proven (Farkas, checked).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub proven: Option<bool>,
    /// Not met: the limits that set the time, from the certificate at `N_r`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding: Option<Binding>,
    /// Not met: what loosening each limit by 1 % would save.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<Sensitivity>,
    /// Why the LP at `N_r` was not decided, when no backend answered it (or, with
    /// `[robust]`, when its relaxation holds `N_r`: then nothing is proven either way).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// With `[robust]`: the shortfall, its proof and the binding limits are the relaxation's
    /// on the plan's model lengths (the limits at those lengths alone), so every limit must
    /// loosen at least `shortfall`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub lower_bound: bool,
}

/// Checks `problem`'s requirement against its `plan` (made with `settings`); `None` when the
/// problem has none. Errors only for an invalid problem.
pub fn check(
    problem: &Problem,
    settings: &PlanSettings,
    plan: &Plan,
) -> Result<Option<RequirementCheck>, Error> {
    let Some(requirement) = problem.requirement else {
        return Ok(None);
    };
    let period = problem.planner.sample_period;
    let required = requirement.arrival_time;
    // Within rounding of a whole number of samples: 7.68 s of 0.02 s is 384, not 383.
    let samples = (required / period * (1.0 + 1e-12)).floor() as usize;
    let mut answer = RequirementCheck {
        arrival_time: required,
        samples,
        met: false,
        spare_time: None,
        shortfall: None,
        proven: None,
        binding: None,
        sensitivity: None,
        failure: None,
        lower_bound: problem.robust.is_some(),
    };
    if let Some(needed) = plan.optimal().map(|o| o.certificate.samples) {
        if needed <= samples {
            answer.met = true;
            answer.spare_time = plan.arrival_time().map(|t| required - t);
            return Ok(Some(answer));
        }
    }
    if samples == 0 {
        answer.shortfall = Some(None);
        answer.proven = Some(true);
    } else {
        let report = plan.optimal().and_then(|o| o.robust.as_ref());
        let decided = match (&problem.robust, report) {
            (Some(_), Some(report)) => {
                decide_relaxed_horizon(problem, settings, &report.model_lengths, samples)?
            }
            (Some(_), None) => {
                decide_relaxed_horizon(problem, settings, &first_lengths(problem), samples)?
            }
            (None, _) => decide_horizon(problem, settings, samples)?,
        };
        match decided {
            Ok(HorizonAnswer::Feasible { .. }) if problem.robust.is_some() => {
                answer.proven = Some(false);
                answer.failure = Some(format!(
                    "the relaxation on the model lengths does {samples} samples: no plan holding \
                     the range was found in so few, and none is proven impossible"
                ));
            }
            Ok(HorizonAnswer::Feasible { .. }) => {
                // Only when the plan stopped at its cap below the requirement.
                answer.met = true;
                return Ok(Some(answer));
            }
            Ok(HorizonAnswer::Infeasible(evidence)) => {
                answer.shortfall = Some(evidence.limit_shortfall);
                answer.proven = Some(evidence.farkas.proven);
                answer.binding = evidence.binding;
            }
            Err(failure) => answer.failure = Some(failure.to_string()),
        }
    }
    answer.sensitivity = Some(sensitivity(problem, settings, plan)?);
    Ok(Some(answer))
}
