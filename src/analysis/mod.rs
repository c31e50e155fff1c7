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
