//! The physics: the linearized crane and its exact discretization, the closed-form solution of
//! one interval, the nonlinear crane of eq. (1) with its integrator, and the sampled motion
//! every stage above hands around; the state layout of any number of pendulum blocks
//! ([`layout`]) and the double pendulum (a swinging hook, [`double_pendulum`]), the first
//! pieces of the stage model (`docs/stage-model.md`). [`linear_model`] is the linearized
//! crane a problem describes.
//!
//! Nothing here knows about linear programs, searches or reports.

pub mod closed_form;
pub mod discretize;
pub mod double_pendulum;
pub mod gauss_legendre;
pub mod hoisting;
pub mod layout;
pub mod model;
pub mod nonlinear;
pub mod rk4;
pub mod trajectory;

use crate::problem::Problem;
use double_pendulum::DoublePendulum;
use layout::StateLayout;
use model::{ContinuousModel, Pendulum};

/// Where each quantity of `problem`'s state sits: one pendulum block, or two (the hook, then
/// the payload) when `crane.rigging_length` is set.
pub fn state_layout(problem: &Problem) -> StateLayout {
    StateLayout::new(
        problem.model_kind(),
        1 + usize::from(problem.crane.is_double()),
    )
}

/// The linearized crane of `problem`: the paper's single pendulum (eq. 9 or 43), or the double
/// pendulum when `crane.rigging_length` is set, driven as `problem.model_kind()` says.
pub fn linear_model(problem: &Problem) -> ContinuousModel {
    let pendulum = match DoublePendulum::of(&problem.crane) {
        Some(double) => double.pendulum(),
        None => Pendulum::single(problem.crane.rope_length, problem.crane.gravity),
    };
    ContinuousModel::driven(problem.model_kind(), &pendulum)
}
