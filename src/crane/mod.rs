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
/// With `[robust]`, one block per model rope length ([`Problem::model_lengths`]), the
/// nominal first and the others free at arrival.
pub fn state_layout(problem: &Problem) -> StateLayout {
    let kind = problem.model_kind();
    match &problem.robust {
        Some(robust) => StateLayout::robust(kind, 1 + robust.model_lengths.len()),
        None => StateLayout::new(kind, 1 + usize::from(problem.crane.is_double())),
    }
}

/// The linearized crane of `problem`: the paper's single pendulum (eq. 9 or 43), the double
/// pendulum when `crane.rigging_length` is set, or one pendulum per model rope length with
/// `[robust]`, driven as `problem.model_kind()` says.
pub fn linear_model(problem: &Problem) -> ContinuousModel {
    let g = problem.crane.gravity;
    let pendulum = match (DoublePendulum::of(&problem.crane), &problem.robust) {
        (Some(double), _) => double.pendulum(),
        (None, Some(_)) => Pendulum::uncoupled(&problem.model_lengths(), g),
        (None, None) => Pendulum::single(problem.crane.rope_length, g),
    };
    let mut model = ContinuousModel::driven(problem.model_kind(), &pendulum);
    model.layout = state_layout(problem);
    model
}
