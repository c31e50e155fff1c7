//! The methods crane builders use today, as full motions to compare against the minimum.
//!
//! * [`bang_bang`]: time-optimal under `|a| ≤ a_max` only (paper ref. \[29\], BBOC);
//! * [`rigid_body`] profiles shaped by [`shaping`]: ZV and ZVD input shaping (Singer and
//!   Seering) of the trapezoidal or S-curve rigid-body move.
//!
//! CABM (ref. \[14\]) and PPBM (ref. \[26\]) are not included; see the README.

pub mod bang_bang;
pub mod rigid_body;
pub mod shaping;

use crate::error::Error;
use crate::planner::plan::{NoPlan, Optimal, Outcome, Plan};
use crate::planner::search::SearchFailure;

/// Why a baseline does not apply to a problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unavailable {
    /// The method is defined for a start at rest only.
    #[error("needs a start at rest with no swing")]
    NeedsStartAtRest,
    /// The method is defined for a start with no swing and no acceleration only.
    #[error("needs a start with no swing and no acceleration")]
    NeedsSteadyStart,
    /// Bang-bang control swings past the small-angle model even with the swing limit lifted.
    #[error("the bang-bang move swings beyond the small-angle model")]
    SwingsBeyondModel,
    /// Nothing arrives within the cap for the method's problem.
    #[error("{0}")]
    NoPlan(Box<NoPlan>),
    /// The planner had no usable answer for the method's problem.
    #[error("{0}")]
    SolverFailure(Box<SearchFailure>),
    /// The method's problem is refused (its message: a limit relaxed past the range, say).
    #[error("{0}")]
    Refused(String),
}

impl Unavailable {
    /// The minimum-time plan of `plan`, or why it has none.
    pub fn optimal(plan: &Plan) -> Result<&Optimal, Unavailable> {
        match &plan.outcome {
            Outcome::Optimal(optimal) => Ok(optimal),
            Outcome::Infeasible(no_plan) => Err(Unavailable::NoPlan(Box::new(no_plan.clone()))),
            Outcome::SolverFailure(failure) => {
                Err(Unavailable::SolverFailure(Box::new(failure.clone())))
            }
        }
    }

    /// A method's problem that the planner refused.
    pub fn refused(error: Error) -> Unavailable {
        Unavailable::Refused(error.to_string())
    }
}
