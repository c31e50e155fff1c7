//! Side-by-side comparison of the minimum-time plan (MTTP) with the methods in use today,
//! like the paper's Tables I and II. Every figure is measured on the method's motion in
//! continuous time ([`crate::analysis::metrics`]), not taken from the method's own claims.

use crate::analysis::baselines::bang_bang::bang_bang_motion;
use crate::analysis::baselines::shaping::{shaped_motion, Shaper};
use crate::analysis::metrics::{measure, Metrics, Satisfies};
use crate::analysis::motion::Motion;
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::plan::{plan, Status};
use crate::problem::Problem;

/// One method's motion and what it does.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRun {
    /// `mttp`, `bang-bang`, `zv` or `zvd`.
    pub name: &'static str,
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
    /// One line per method left out, with the reason.
    pub notes: Vec<String>,
}

/// Runs every method on `problem` (validated first).
pub fn compare(problem: &Problem) -> Result<Comparison, Error> {
    problem.validate()?;
    let mut comparison = Comparison {
        methods: Vec::new(),
        notes: Vec::new(),
    };
    let mttp = plan(problem)?;
    let candidates: [(&'static str, Result<Motion, String>); 4] = [
        (
            "mttp",
            match (mttp.status, mttp.trajectory) {
                (Status::Optimal, Some(tr)) => Ok(Motion::from_trajectory(&tr)),
                _ => Err(mttp.message.unwrap_or_else(|| "no plan".into())),
            },
        ),
        ("bang-bang", bang_bang_motion(problem)),
        (Shaper::Zv.name(), shaped_motion(problem, Shaper::Zv)),
        (Shaper::Zvd.name(), shaped_motion(problem, Shaper::Zvd)),
    ];
    for (name, motion) in candidates {
        match motion {
            Ok(motion) => {
                let metrics = measure(&motion, &problem.crane);
                let satisfies = metrics.satisfies(&problem.limits);
                comparison.methods.push(MethodRun {
                    name,
                    motion,
                    metrics,
                    satisfies,
                });
            }
            Err(why) => comparison.notes.push(format!("{name} left out: {why}")),
        }
    }
    Ok(comparison)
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
