//! Rooms beside the planner that use it: continuous motions ([`motion`]) and their exact
//! extremes ([`metrics`]), the methods in use today ([`baselines`]) and the comparison with
//! them ([`compare`]), judging recorded motions ([`evaluate`]), and the plan on the nonlinear
//! crane, open loop or under PD control ([`simulate`]).
//!
//! They import the planner and the physics; the planner never imports them.

pub mod baselines;
pub mod compare;
pub mod evaluate;
pub mod metrics;
pub mod motion;
pub mod simulate;

/// Arrival tolerance on the position (m) of `evaluate` (its default) and `simulate`: 1 mm.
pub const ARRIVAL_POSITION_TOLERANCE: f64 = 1e-3;
/// Arrival tolerance on the velocity (m/s) of `evaluate` (its default) and `simulate`: 1 mm/s.
pub const ARRIVAL_VELOCITY_TOLERANCE: f64 = 1e-3;

use crate::error::Error;
use crate::problem::Problem;

/// Refuses a double pendulum (`crane.rigging_length`) in `command`, which models the single
/// pendulum only: the refusal says so instead of analysing the wrong crane.
pub(crate) fn single_pendulum_only(problem: &Problem, command: &str) -> Result<(), Error> {
    match problem.crane.rigging_length {
        Some(rigging) => Err(Error::invalid(
            "crane.rigging_length",
            crate::numbers::approx(rigging),
            format!(
                "{command} does not support the double pendulum yet (craneplan plan does); \
                 remove the key to {command} the single pendulum of crane.rope_length (m)"
            ),
        )),
        None => Ok(()),
    }
}
