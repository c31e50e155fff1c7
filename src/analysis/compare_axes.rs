//! Comparing the ways to move two axes (`craneplan compare` on a two-axis problem):
//!
//! * `independent`: each axis its own minimum-time plan, started together; they arrive apart,
//!   and the move is done when the later one arrives;
//! * `per_axis`: both arriving together, each swing component within the limit
//!   ([`SwingLimit::PerAxis`]);
//! * `total`: both arriving together, the rope's total angle within the limit
//!   ([`SwingLimit::Total`]);
//! * `straight`: `total` with the payload on the line from start to target
//!   ([`PathShape::Straight`]), when the problem allows it (a start that moves along the line).
//!
//! For each: the arrival time of each axis and of the move, the largest total swing
//! `max_k √(θ_x,k² + θ_y,k²)` of the re-simulated samples (an axis that has arrived hangs
//! still at its target), and its re-simulated trajectories ([`AxesTrajectories`]).

use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::settings::PlanSettings;
use crate::planner::two_axes::{plan_two_axes, TwoAxisOptimal};
use crate::problem::{PathShape, SwingLimit, TwoAxisProblem};
use serde::Serialize;

/// One way to move both axes, and what it gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AxesMethod {
    /// `independent`, `per_axis`, `total` or `straight`.
    pub name: &'static str,
    /// When each axis arrives (s), `[x, y]`; `None` without a plan.
    pub arrival_times: Option<[f64; 2]>,
    /// When the move is done: the later arrival (s).
    pub arrival_time: Option<f64>,
    /// The largest total swing (rad).
    pub max_total_swing: Option<f64>,
    /// Why there is no plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// The re-simulated trajectories; `None` without a plan.
    #[serde(skip)]
    pub trajectories: Option<AxesTrajectories>,
}

/// The trajectories of one way to move both axes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AxesTrajectories {
    /// Each axis's own plan, `[x, y]`, each ending at its own arrival.
    Apart(Box<[Trajectory; 2]>),
    /// A plan of both axes, arriving together.
    Together(Box<TwoAxisOptimal>),
}

impl AxesTrajectories {
    /// The x axis's and the y axis's trajectories.
    pub fn axes(&self) -> [&Trajectory; 2] {
        match self {
            AxesTrajectories::Apart(axes) => [&axes[0], &axes[1]],
            AxesTrajectories::Together(plan) => {
                [&plan.axes[0].trajectory, &plan.axes[1].trajectory]
            }
        }
    }
}

impl AxesMethod {
    fn none(name: &'static str, message: String) -> Self {
        AxesMethod {
            name,
            arrival_times: None,
            arrival_time: None,
            max_total_swing: None,
            message: Some(message),
            trajectories: None,
        }
    }
}

/// The ways to move `problem`'s axes (module docs), in that order.
pub fn compare_axes(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
) -> Result<Vec<AxesMethod>, Error> {
    problem.validate()?;
    let mut methods = vec![independent(problem, settings)?];
    let modes = [
        ("per_axis", SwingLimit::PerAxis, PathShape::Free),
        ("total", SwingLimit::Total, PathShape::Free),
        ("straight", SwingLimit::Total, PathShape::Straight),
    ];
    for (name, swing_limit, path) in modes {
        let mut mode = problem.clone();
        mode.swing_limit = swing_limit;
        mode.path = path;
        if let Err(why) = mode.validate() {
            methods.push(AxesMethod::none(name, why.to_string()));
            continue;
        }
        let plan = plan_two_axes(&mode, settings)?;
        methods.push(match (plan.optimal(), plan.arrival_time()) {
            (Some(o), Some(t)) => AxesMethod {
                name,
                arrival_times: Some([t, t]),
                arrival_time: Some(t),
                max_total_swing: Some(o.max_total_swing),
                message: None,
                trajectories: Some(AxesTrajectories::Together(Box::new(o.clone()))),
            },
            _ => AxesMethod::none(name, plan.message().unwrap_or_default()),
        });
    }
    Ok(methods)
}

/// Each axis planned alone, both started at `t = 0`.
fn independent(problem: &TwoAxisProblem, settings: &PlanSettings) -> Result<AxesMethod, Error> {
    let mut plans = Vec::with_capacity(2);
    for axis in &problem.axes {
        let plan = crate::plan_with(axis, settings)?;
        match (plan.trajectory(), plan.arrival_time()) {
            (Some(tr), Some(t)) => plans.push((tr.clone(), t)),
            _ => {
                let why = plan.message().unwrap_or_default();
                return Ok(AxesMethod::none("independent", why));
            }
        }
    }
    let (x, y) = (&plans[0].0.theta, &plans[1].0.theta);
    // Past its arrival an axis hangs still: its angle is 0.
    let angle = |theta: &[f64], k: usize| theta.get(k).copied().unwrap_or(0.0);
    let max_total_swing = (0..x.len().max(y.len()))
        .map(|k| angle(x, k).hypot(angle(y, k)))
        .fold(0.0, f64::max);
    let times = [plans[0].1, plans[1].1];
    Ok(AxesMethod {
        name: "independent",
        arrival_times: Some(times),
        arrival_time: Some(times[0].max(times[1])),
        max_total_swing: Some(max_total_swing),
        message: None,
        trajectories: Some(AxesTrajectories::Apart(Box::new([
            plans[0].0.clone(),
            plans[1].0.clone(),
        ]))),
    })
}
