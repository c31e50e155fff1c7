//! What each limit costs (`plan --sensitivity`): the problem planned again with that one
//! limit loosened by [`LOOSENING`], and the change in the arrival time.
//!
//! The time is a whole number of samples, so a small loosening can save nothing even where
//! the limit binds; a limit the plan never touches saves 0.

use crate::error::Error;
use crate::numbers::grid_time;
use crate::planner::plan::{plan_with, Plan};
use crate::planner::settings::PlanSettings;
use crate::planner::two_axes::{plan_two_axes, TwoAxisPlan};
use crate::problem::{Limit, Problem, TwoAxisProblem, AXIS_NAMES};
use rayon::prelude::*;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use std::cmp::Ordering;

/// How much each limit is loosened: 1 %.
pub const LOOSENING: f64 = 0.01;

/// One limit loosened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saving {
    /// The limit.
    pub limit: Limit,
    /// On two axes, the axis whose drive limit it is (0: x, 1: y); `None` for a limit of
    /// both (the swing) or of one axis's problem.
    pub axis: Option<usize>,
    /// The arrival time with the limit loosened, less the plan's (s): ≤ 0 when loosening
    /// helps. `None` when either has no plan, or the loosened value breaks a rule of the file.
    pub change: Option<f64>,
}

/// The savings of every limit of the problem, in the order swing, velocity, acceleration,
/// jerk, residual swing.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// One per limit the problem has.
    pub savings: Vec<Saving>,
}

impl Serialize for Sensitivity {
    /// `{"swing": -0.02, "velocity": -0.04, ...}` (s).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.savings.len()))?;
        for s in &self.savings {
            map.serialize_entry(&s.key(), &s.change)?;
        }
        map.end()
    }
}

impl Saving {
    /// Its name in reports: the limit's (`velocity`), with the axis on two axes
    /// (`velocity_x`).
    pub fn key(&self) -> String {
        match self.axis {
            Some(a) => format!("{}_{}", self.limit.name(), AXIS_NAMES[a]),
            None => self.limit.name().to_string(),
        }
    }
}

/// The change in the arrival time from `before` to `after` samples of `period` (s), on the
/// time grid as people write it: -0.02 s, not -0.019999999999999574 s.
fn change(before: usize, after: usize, period: f64) -> f64 {
    match after.cmp(&before) {
        Ordering::Less => -grid_time(before - after, period),
        Ordering::Equal => 0.0,
        Ordering::Greater => grid_time(after - before, period),
    }
}

/// `problem` with `limit` loosened by [`LOOSENING`]; `None` when it has no such limit.
fn loosened(problem: &Problem, limit: Limit) -> Option<Problem> {
    let mut p = problem.clone();
    let factor = 1.0 + LOOSENING;
    match limit {
        Limit::Swing => p.limits.swing_angle *= factor,
        Limit::Velocity => p.limits.velocity *= factor,
        Limit::Acceleration => p.limits.acceleration *= factor,
        Limit::Jerk => *p.limits.jerk.as_mut()? *= factor,
        Limit::ResidualSwing => p.robust.as_mut()?.residual_swing *= factor,
        _ => return None,
    }
    Some(p)
}

/// The change in `plan`'s arrival time when each limit of `problem` is loosened by 1 %, each
/// planned with `settings` (several at once). Errors only for an invalid problem.
pub fn sensitivity(
    problem: &Problem,
    settings: &PlanSettings,
    plan: &Plan,
) -> Result<Sensitivity, Error> {
    problem.validate()?;
    let base = plan.optimal().map(|o| o.certificate.samples);
    let period = problem.planner.sample_period;
    let limits = [
        Limit::Swing,
        Limit::Velocity,
        Limit::Acceleration,
        Limit::Jerk,
        Limit::ResidualSwing,
    ];
    let savings = limits
        .par_iter()
        .filter_map(|&limit| {
            let looser = loosened(problem, limit)?;
            let after = plan_with(&looser, settings)
                .ok()
                .and_then(|p| p.optimal().map(|o| o.certificate.samples));
            let change = base
                .zip(after)
                .map(|(before, after)| change(before, after, period));
            Some(Saving {
                limit,
                axis: None,
                change,
            })
        })
        .collect();
    Ok(Sensitivity { savings })
}

/// The change in a two-axis `plan`'s arrival time when each limit of `problem` is loosened
/// by 1 %: the swing (both axes'), then each drive's velocity, acceleration and jerk, axis
/// x first, each planned with `settings` (several at once). Errors only for an invalid
/// problem.
pub fn sensitivity_two_axes(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
    plan: &TwoAxisPlan,
) -> Result<Sensitivity, Error> {
    problem.validate()?;
    let base = plan.optimal().map(|o| o.samples);
    let period = problem.axes[0].planner.sample_period;
    let mut limits = vec![(Limit::Swing, None)];
    for a in 0..2 {
        for limit in [Limit::Velocity, Limit::Acceleration, Limit::Jerk] {
            limits.push((limit, Some(a)));
        }
    }
    let savings = limits
        .par_iter()
        .filter_map(|&(limit, axis)| {
            let mut looser = problem.clone();
            for (a, one) in looser.axes.iter_mut().enumerate() {
                if axis.is_none_or(|b| b == a) {
                    *one = loosened(one, limit)?;
                }
            }
            let after = plan_two_axes(&looser, settings)
                .ok()
                .and_then(|p| p.optimal().map(|o| o.samples));
            let change = base
                .zip(after)
                .map(|(before, after)| change(before, after, period));
            Some(Saving {
                limit,
                axis,
                change,
            })
        })
        .collect();
    Ok(Sensitivity { savings })
}
