//! Planning: the feasibility LP for a horizon ([`lp`]), the search for the least horizon
//! ([`search`]), the independent verification of every answer ([`verify`]), the refinement
//! on the nonlinear crane ([`refine`]), how to plan ([`settings`]), the planner's front
//! door ([`mod@plan`]), replanning every cycle from the measured state ([`replan`]) and
//! moves of two axes that arrive together ([`two_axes`]).
//!
//! It imports the physics ([`crate::crane`]) and nothing above it.

pub mod lp;
pub mod plan;
pub mod refine;
pub mod replan;
pub mod robust;
pub mod search;
pub mod settings;
pub mod two_axes;
pub mod verify;
