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
//! (`planner::robust::relaxation`): its infeasibility proves that no plan holding the
//! range arrives in `N_r`, and its shortfall is how much every limit must loosen at least
//! (`lower_bound`). When the relaxation is feasible nothing is proven either way.

use super::sensitivity::{sensitivity, sensitivity_two_axes, Sensitivity};
use crate::error::Error;
use crate::planner::lp::binding::Binding;
use crate::planner::plan::{decide_horizon, decide_relaxed_horizon, HorizonAnswer, Plan};
use crate::planner::robust::first_lengths;
use crate::planner::search::Infeasibility;
use crate::planner::settings::PlanSettings;
use crate::planner::two_axes::{decide_two_axis_horizon, TwoAxisPlan};
use crate::problem::{Problem, TwoAxisProblem, AXIS_NAMES};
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
    /// Not met on two axes with per-axis limits: the axis whose LP the shortfall, its proof
    /// and the binding limits are (`"x"`, `"y"`), the one that needs the most.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis: Option<&'static str>,
}

impl RequirementCheck {
    /// The requirement `arrival_time` (s) on the grid of `period` (s), not yet answered.
    fn new(arrival_time: f64, period: f64) -> Self {
        RequirementCheck {
            arrival_time,
            // Within rounding of a whole number of samples: 7.68 s of 0.02 s is 384, not 383.
            samples: (arrival_time / period * (1.0 + 1e-12)).floor() as usize,
            met: false,
            spare_time: None,
            shortfall: None,
            proven: None,
            binding: None,
            sensitivity: None,
            failure: None,
            lower_bound: false,
            axis: None,
        }
    }

    /// Whether a plan of `planned` samples arriving at `arrival` (s) meets it; then it is
    /// met with the time to spare.
    fn met_by(&mut self, planned: Option<(usize, Option<f64>)>) -> bool {
        match planned {
            Some((needed, arrival)) if needed <= self.samples => {
                self.met = true;
                self.spare_time = arrival.map(|t| self.arrival_time - t);
                true
            }
            _ => false,
        }
    }

    /// Not met: no sample at all, where no loosening helps.
    fn in_no_samples(&mut self) {
        self.shortfall = Some(None);
        self.proven = Some(true);
    }

    /// Not met, by `evidence` at the required horizon.
    fn short_by(&mut self, evidence: Infeasibility) {
        self.shortfall = Some(evidence.limit_shortfall);
        self.proven = Some(evidence.farkas.proven);
        self.binding = evidence.binding;
    }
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
    let required = requirement.arrival_time;
    let mut answer = RequirementCheck::new(required, problem.planner.sample_period);
    answer.lower_bound = problem.robust.is_some();
    let samples = answer.samples;
    let planned = plan
        .optimal()
        .map(|o| (o.certificate.samples, plan.arrival_time()));
    if answer.met_by(planned) {
        return Ok(Some(answer));
    }
    if samples == 0 {
        answer.in_no_samples();
    } else {
        let report = plan.optimal().and_then(|o| o.robust.as_ref());
        let decided = match (&problem.robust, report) {
            (Some(_), Some(report)) => {
                decide_relaxed_horizon(problem, settings, &report.model_lengths, samples)?
            }
            (Some(range), None) => {
                let lengths = first_lengths(problem, range);
                decide_relaxed_horizon(problem, settings, &lengths, samples)?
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
            Ok(HorizonAnswer::Infeasible(evidence)) => answer.short_by(evidence),
            Err(failure) => answer.failure = Some(failure.to_string()),
        }
    }
    answer.sensitivity = Some(sensitivity(problem, settings, plan)?);
    Ok(Some(answer))
}

/// [`check`] on two axes: met when the plan of both arrives within the time; else the margin
/// program of both at the required horizon
/// ([`crate::planner::two_axes::decide_two_axis_horizon`]) says by how much every limit must
/// loosen, proves it and blames the limits, and the sensitivities are both axes' drives'.
/// `None` when the problem has no requirement. Errors only for an invalid problem.
pub fn check_two_axes(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
    plan: &TwoAxisPlan,
) -> Result<Option<RequirementCheck>, Error> {
    let x = &problem.axes[0];
    let Some(requirement) = x.requirement else {
        return Ok(None);
    };
    let required = requirement.arrival_time;
    let mut answer = RequirementCheck::new(required, x.planner.sample_period);
    let samples = answer.samples;
    if answer.met_by(plan.optimal().map(|o| (o.samples, plan.arrival_time()))) {
        return Ok(Some(answer));
    }
    if samples == 0 {
        answer.in_no_samples();
    } else {
        match decide_two_axis_horizon(problem, settings, samples)? {
            Ok((HorizonAnswer::Feasible { .. }, _)) => {
                // Only when the plan stopped at its cap below the requirement.
                answer.met = true;
                return Ok(Some(answer));
            }
            Ok((HorizonAnswer::Infeasible(evidence), axis)) => {
                answer.short_by(evidence);
                answer.axis = axis.map(|a| AXIS_NAMES[a]);
            }
            Err(failure) => answer.failure = Some(failure.to_string()),
        }
    }
    answer.sensitivity = Some(sensitivity_two_axes(problem, settings, plan)?);
    Ok(Some(answer))
}
