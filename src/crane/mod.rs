//! The physics: the linearized crane and its exact discretization, the closed-form solution of
//! one interval, the nonlinear crane of eq. (1) with its integrator, and the sampled motion
//! every stage above hands around. The state layout of any number of pendulum blocks and the
//! double pendulum (a swinging hook) are the first pieces of the stage model
//! (`docs/stage-model.md`); the planner does not use them yet.
//!
//! Nothing here knows about linear programs, searches or reports.

pub mod closed_form;
pub mod discretize;
pub mod double_pendulum;
pub mod layout;
pub mod model;
pub mod nonlinear;
pub mod rk4;
pub mod trajectory;
