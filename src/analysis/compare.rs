//! Side-by-side comparison of the minimum-time plan (MTTP) with the methods in use today,
//! like the paper's Tables I and II. Every figure is measured on the method's motion in
//! continuous time ([`crate::analysis::metrics`]), not taken from the method's own claims.

use crate::analysis::baselines::bang_bang::bang_bang_motion;
use crate::analysis::baselines::shaping::{shaped_motion, Shaper};
use crate::analysis::baselines::Unavailable;
use crate::analysis::metrics::{measure, Metrics, Satisfies};
use crate::analysis::motion::Motion;
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::plan::plan_with;
use crate::planner::settings::PlanSettings;
use crate::problem::{Crane, Problem, SwingModel};

/// One method's motion and what it does.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRun {
    /// `mttp`, `bang-bang`, `zv` or `zvd`: the name in files (JSON, CSV file names).
    pub name: &'static str,
    /// The method as people know it, for tables and plots: `minimum-time plan`, ...
    pub label: &'static str,
    /// The trolley motion.
    pub motion: Motion,
    /// Its measured figures.
    pub metrics: Metrics,
    /// Which limits it keeps.
    pub satisfies: Satisfies,
}

/// The comparison: the methods that apply to the problem, and why any is missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// In order: `mttp`, `bang-bang`, `zv`, `zvd` (those that apply).
    pub methods: Vec<MethodRun>,
    /// One line per method left out, with the reason, and remarks on the measurement.
    pub notes: Vec<String>,
}

/// The label of the method named `name` (see [`MethodRun::label`]).
pub fn label(name: &str) -> &'static str {
    match name {
        "mttp" => "minimum-time plan",
        "bang-bang" => "bang-bang",
        "zv" => "ZV shaper",
        "zvd" => "ZVD shaper",
        "zv-zv" => "two-mode ZV shaper",
        "zvd-zvd" => "two-mode ZVD shaper",
        "single-pendulum" => "single-pendulum plan",
        _ => "method",
    }
}

/// Runs every method on `problem` (validated first), planning with `settings`.
pub fn compare(problem: &Problem, settings: &PlanSettings) -> Result<Comparison, Error> {
    problem.validate()?;
    problem.refuse_hoisting("craneplan compare")?;
    let mut comparison = Comparison {
        methods: Vec::new(),
        notes: Vec::new(),
    };
    let mttp = plan_with(problem, settings)?;
    let mttp_motion = match mttp.optimal() {
        Some(optimal) => Ok(Motion::from_trajectory(&optimal.trajectory)),
        None => Err(Unavailable::NoPlan(
            mttp.message().unwrap_or_else(|| "no plan".into()),
        )),
    };
    let double = problem.crane.is_double();
    let shaper_name = |s: Shaper| if double { s.two_mode_name() } else { s.name() };
    let mut candidates: Vec<(&'static str, Result<Motion, Unavailable>)> = vec![
        ("mttp", mttp_motion),
        ("bang-bang", bang_bang_motion(problem, settings)),
        (shaper_name(Shaper::Zv), shaped_motion(problem, Shaper::Zv)),
        (
            shaper_name(Shaper::Zvd),
            shaped_motion(problem, Shaper::Zvd),
        ),
    ];
    if let Some(rigging) = problem.crane.rigging_length {
        candidates.push((
            "single-pendulum",
            single_pendulum_motion(problem, rigging, settings),
        ));
    }
    for (name, motion) in candidates {
        match motion {
            Ok(motion) => {
                let metrics = measure(&motion, &problem.crane);
                let satisfies = metrics.satisfies(&problem.limits);
                comparison.methods.push(MethodRun {
                    name,
                    label: label(name),
                    motion,
                    metrics,
                    satisfies,
                });
            }
            Err(why) => comparison.notes.push(format!("{name} left out: {why}")),
        }
    }
    if let Some(rigging) = problem.crane.rigging_length {
        comparison.notes.push(format!(
            "on the double pendulum max|θ| and the residual are over both angles (the hook's and \
             the payload's), the angles between samples on a grid of {} points per period of \
             the fast mode; the shapers act on both modes; the single-pendulum plan is made for \
             one rope of the whole length {} m",
            crate::analysis::metrics::GRID_PER_PERIOD,
            crate::numbers::approx(problem.crane.rope_length + rigging),
        ));
    }
    if problem.planner.model == SwingModel::Nonlinear {
        comparison.notes.push(
            "every method is measured on the small-angle model (eq. 2); the minimum-time plan \
             is the one refined for eq. (1), bang-bang is planned on eq. (2)"
                .to_string(),
        );
    }
    Ok(comparison)
}

/// The minimum-time plan for the single pendulum of the whole length `l1 + l2` (the hook
/// taken as not swinging), as a planner for one rope would make it; it is measured on the
/// double pendulum like every other method.
fn single_pendulum_motion(
    problem: &Problem,
    rigging: f64,
    settings: &PlanSettings,
) -> Result<Motion, Unavailable> {
    let mut single = problem.clone();
    single.crane = Crane::new(problem.crane.rope_length + rigging, problem.crane.gravity);
    let plan = plan_with(&single, settings).map_err(|e| Unavailable::NoPlan(e.to_string()))?;
    match plan.optimal() {
        Some(optimal) => Ok(Motion::from_trajectory(&optimal.trajectory)),
        None => Err(Unavailable::NoPlan(
            plan.message().unwrap_or_else(|| "no plan".into()),
        )),
    }
}

impl Comparison {
    /// Every method sampled at `t_k = k T` up to the latest arrival (rounded up to the grid),
    /// so that all share one time axis; after its own arrival a method stands still.
    pub fn trajectories(&self, problem: &Problem) -> Vec<(&'static str, Trajectory)> {
        let end = self
            .methods
            .iter()
            .map(|m| m.metrics.arrival_time)
            .fold(0.0, f64::max);
        let with_jerk = problem.limits.jerk.is_some();
        self.methods
            .iter()
            .map(|m| {
                let tr = m.motion.sample(
                    problem.planner.sample_period,
                    end,
                    &problem.crane,
                    with_jerk,
                );
                (m.name, tr)
            })
            .collect()
    }
}
