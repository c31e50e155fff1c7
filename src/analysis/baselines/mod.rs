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

use crate::planner::plan::Unplanned;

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
    /// The planner gave no optimal plan for the method's problem.
    #[error(transparent)]
    Unplanned(Unplanned),
}
