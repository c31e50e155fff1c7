//! Planning: the feasibility LP for a horizon ([`lp`]), the search for the least horizon
//! ([`search`]), the independent verification of every answer ([`verify`]), the refinement
//! on the nonlinear crane ([`refine`]), how to plan ([`settings`]) and the planner's front
//! door ([`mod@plan`]).
//!
//! It imports the physics ([`crate::crane`]) and nothing above it.

pub mod lp;
pub mod plan;
pub mod refine;
pub mod robust;
pub mod search;
pub mod settings;
pub mod verify;
