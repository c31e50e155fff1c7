//! Rooms beside the planner that use it: continuous motions ([`motion`]) and their exact
//! extremes ([`metrics`]), the methods in use today ([`baselines`]) and the comparison with
//! them ([`compare`]; on two axes [`compare_axes`]), judging recorded motions ([`evaluate`]), and the plan on the nonlinear
//! crane, open loop or under PD control ([`simulate`]); what each limit costs
//! ([`sensitivity`]) and whether a required time can be met ([`requirement`]).
//!
//! They import the planner and the physics; the planner never imports them.

pub mod baselines;
pub mod compare;
pub mod compare_axes;
pub mod evaluate;
pub mod metrics;
pub mod motion;
pub mod requirement;
pub mod sensitivity;
pub mod simulate;

/// Arrival tolerance on the position (m) of `evaluate` (its default) and `simulate`: 1 mm.
pub const ARRIVAL_POSITION_TOLERANCE: f64 = 1e-3;
/// Arrival tolerance on the velocity (m/s) of `evaluate` (its default) and `simulate`: 1 mm/s.
pub const ARRIVAL_VELOCITY_TOLERANCE: f64 = 1e-3;
