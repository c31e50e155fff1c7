//! Bang-bang optimal control (BBOC, paper ref. \[29\]): the minimum-time move under
//! `|a| ≤ a_max` alone, ending at rest with no residual swing on the linear model; the swing
//! and velocity limits are ignored during the motion.
//!
//! It is the planner itself on a relaxed problem: the acceleration-driven model on the
//! small-angle pendulum, at the samples only, no jerk limit, no overshoot rule, and swing and
//! velocity limits so loose that they never bind (checked on the result, loosened further if
//! they do). On the sample grid this is the discrete-time bang-bang control. It is defined on
//! the linear model whatever the problem's `planner.model`: with the swing limit lifted, the
//! nonlinear pendulum would swing far past where its refinement means anything.

use super::Unavailable;
use crate::analysis::motion::Motion;
use crate::planner::plan::{plan_with, Unplanned};
use crate::planner::settings::PlanSettings;
use crate::problem::{Problem, SwingModel};

/// The relaxed limits must stay below π/2 rad for the swing (small-angle model).
const MAX_RELAXED_SWING: f64 = 1.5;

/// The BBOC motion for `problem`, planned with `settings`.
pub fn bang_bang_motion(problem: &Problem, settings: &PlanSettings) -> Result<Motion, Unavailable> {
    let mut relaxed = problem.clone();
    let (l, s) = (&mut relaxed.limits, &mut relaxed.start);
    l.jerk = None;
    s.acceleration = 0.0;
    relaxed.planner.no_overshoot = false;
    relaxed.planner.between_samples = false;
    relaxed.planner.model = SwingModel::Linear;
    let distance = problem
        .target
        .position
        .map_or(0.0, |x_f| (x_f - s.position).abs());
    let end = problem.target.end_velocity().abs();
    let mut velocity = 4.0 * (s.velocity.abs() + end + (l.acceleration * distance).sqrt());
    let mut swing =
        (s.swing_angle.abs() + 4.0 * l.acceleration / problem.crane.gravity).min(MAX_RELAXED_SWING);
    for _ in 0..4 {
        relaxed.limits.velocity = velocity;
        relaxed.limits.swing_angle = swing;
        let result = plan_with(&relaxed, settings);
        let optimal = Unplanned::optimal(&result).map_err(Unavailable::Unplanned)?;
        let ver = &optimal.verification;
        let binds = |value: f64, limit: f64| value > 0.99 * limit;
        if !binds(ver.max_velocity, velocity) && !binds(ver.max_swing, swing) {
            return Ok(Motion::from_trajectory(&optimal.trajectory));
        }
        if swing >= MAX_RELAXED_SWING && binds(ver.max_swing, swing) {
            break;
        }
        velocity *= 2.0;
        swing = (2.0 * swing).min(MAX_RELAXED_SWING);
    }
    Err(Unavailable::SwingsBeyondModel)
}
