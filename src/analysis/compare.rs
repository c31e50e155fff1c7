//! Side-by-side comparison of the minimum-time plan (MTTP) with the methods in use today,
//! like the paper's Tables I and II. Every figure is measured on the method's motion in
//! continuous time ([`crate::analysis::metrics`]), not taken from the method's own claims.
//!
//! With hoisting (`[[hoist]]`) the methods are the minimum-time plan, bang-bang and the
//! sequential way (the lifts first, then the travel planned by craneplan on the short rope,
//! then the lowering, the trolley standing still while the rope moves), each measured on the
//! varying rope it moves under ([`crate::analysis::metrics::measure_on_rope`]); the input
//! shapers, tuned to one rope length, are left out with a note.
//!
//! With an uncertain rope length (`[robust]`) the methods are the robust minimum-time plan,
//! the nominal one (planned for `crane.rope_length` alone), bang-bang, ZV, ZVD and the EI
//! shaper, all tuned to the nominal length, each measured on the nominal rope and, on
//! [`RANGE_POINTS`] lengths across the range, for its worst residual swing and swing
//! ([`RangeMetrics`]: a grid, not a proof; the robust plan's proof is in its plan report).
//! The EI shaper's vibration tolerance is `V = residual_swing / (a_max / g)`: the residual
//! allowed as a fraction of the swing amplitude one acceleration step of `a_max` excites
//! (at most [`EI_MAX_TOLERANCE`]).

use crate::analysis::baselines::bang_bang::bang_bang_motion;
use crate::analysis::baselines::shaping::{shaped_motion, Shaper};
use crate::analysis::baselines::Unavailable;
use crate::analysis::metrics::{measure, measure_on_rope, Metrics, Satisfies};
use crate::analysis::motion::{Motion, Segment};
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::plan::{plan_with, Unplanned};
use crate::planner::settings::PlanSettings;
use crate::problem::{Crane, HoistMove, Problem, RopeProfile, SwingModel};

/// One method's motion and what it does.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRun {
    /// `mttp`, `bang-bang`, `zv`, `zvd`, `zv-zv`, `zvd-zvd`, `single-pendulum` or
    /// `sequential`: the name in files (JSON, CSV file names).
    pub name: &'static str,
    /// The method as people know it, for tables and plots: `minimum-time plan`, ...
    pub label: &'static str,
    /// The trolley motion.
    pub motion: Motion,
    /// With hoisting, the rope's length over time under this method (the sequential way has
    /// its own); `None` on a rope of fixed length.
    pub rope: Option<RopeProfile>,
    /// Its measured figures.
    pub metrics: Metrics,
    /// Which limits it keeps.
    pub satisfies: Satisfies,
    /// With `[robust]`: what it does over the range of rope lengths.
    pub range: Option<RangeMetrics>,
}

/// A method measured across a range of rope lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeMetrics {
    /// The largest residual swing amplitude over the lengths (rad).
    pub worst_residual_swing: f64,
    /// The largest `max |θ(t)|` over the lengths (rad).
    pub worst_swing: f64,
    /// The lengths (m), [`RANGE_POINTS`] of them evenly across the range.
    pub lengths: Vec<f64>,
    /// The residual swing amplitude at each (rad): the sensitivity curve.
    pub residual: Vec<f64>,
}

/// Rope lengths a method is measured on across a `[robust]` range: those of the robust
/// plan's own sensitivity curve.
pub const RANGE_POINTS: usize = crate::planner::robust::CURVE_POINTS;
/// The largest vibration tolerance `V` the EI shaper is given.
pub const EI_MAX_TOLERANCE: f64 = 0.5;

/// `motion` measured on every length of `problem.robust`'s range ([`RANGE_POINTS`]).
fn measure_range(motion: &Motion, problem: &Problem) -> Option<RangeMetrics> {
    let lengths = problem.robust.as_ref()?.lengths(RANGE_POINTS);
    let measured: Vec<Metrics> = lengths
        .iter()
        .map(|&l| measure(motion, &Crane::new(l, problem.crane.gravity)))
        .collect();
    Some(RangeMetrics {
        worst_residual_swing: measured
            .iter()
            .map(|m| m.residual_swing)
            .fold(0.0, f64::max),
        worst_swing: measured.iter().map(|m| m.max_swing).fold(0.0, f64::max),
        residual: measured.iter().map(|m| m.residual_swing).collect(),
        lengths,
    })
}

/// The comparison: the methods that apply to the problem, and why any is missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// In order: `mttp`, `bang-bang`, then `zv`, `zvd` (or their two-mode forms and
    /// `single-pendulum` on the double pendulum), or `sequential` with hoisting (those that
    /// apply).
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
        "sequential" => "hoist, travel, hoist",
        "nominal" => "nominal plan",
        "ei" => "EI shaper",
        _ => "method",
    }
}

/// A method's trolley motion and, with hoisting, its rope; or why it is left out.
type MethodMotion = Result<(Motion, Option<RopeProfile>), Unavailable>;

/// Runs every method on `problem` (validated first), planning with `settings`.
pub fn compare(problem: &Problem, settings: &PlanSettings) -> Result<Comparison, Error> {
    problem.validate()?;
    let mut comparison = Comparison {
        methods: Vec::new(),
        notes: Vec::new(),
    };
    let mttp = plan_with(problem, settings)?;
    let mttp_motion = Unplanned::of(&mttp)
        .map(|optimal| Motion::from_trajectory(&optimal.trajectory))
        .map_err(Unavailable::Unplanned);
    // The baselines plan and shape for the nominal rope; the robust plan is `mttp`.
    let nominal = {
        let mut p = problem.clone();
        p.robust = None;
        p
    };
    let double = problem.crane.is_double();
    let shaper_name = |s: Shaper| if double { s.two_mode_name() } else { s.name() };
    // With hoisting every method but the sequential way moves on the problem's rope.
    let rope = problem.hoists().then(|| problem.rope_profile());
    let on_rope = |motion: Result<Motion, Unavailable>| motion.map(|m| (m, rope.clone()));
    let mut candidates: Vec<(&'static str, MethodMotion)> = vec![("mttp", on_rope(mttp_motion))];
    if problem.robust.is_some() {
        candidates.push(("nominal", on_rope(planned_motion(&nominal, settings))));
    }
    candidates.push(("bang-bang", on_rope(bang_bang_motion(&nominal, settings))));
    if problem.hoists() {
        candidates.push(("sequential", sequential_motion(problem, settings)));
    } else {
        candidates.push((
            shaper_name(Shaper::Zv),
            on_rope(shaped_motion(problem, Shaper::Zv)),
        ));
        candidates.push((
            shaper_name(Shaper::Zvd),
            on_rope(shaped_motion(problem, Shaper::Zvd)),
        ));
        if let Some(robust) = &problem.robust {
            let step = problem.limits.acceleration / problem.crane.gravity;
            let tolerance = (robust.residual_swing / step).min(EI_MAX_TOLERANCE);
            candidates.push(("ei", on_rope(shaped_motion(problem, Shaper::Ei(tolerance)))));
        }
    }
    if let Some(rigging) = problem.crane.rigging_length {
        candidates.push((
            "single-pendulum",
            on_rope(single_pendulum_motion(problem, rigging, settings)),
        ));
    }
    for (name, run) in candidates {
        match run {
            Ok((motion, rope)) => {
                let metrics = match &rope {
                    Some(profile) => measure_on_rope(&motion, profile, problem.crane.gravity),
                    None => measure(&motion, &problem.crane),
                };
                let satisfies = metrics.satisfies(&problem.limits);
                let range = measure_range(&motion, problem);
                comparison.methods.push(MethodRun {
                    name,
                    label: label(name),
                    motion,
                    rope,
                    metrics,
                    satisfies,
                    range,
                });
            }
            Err(why) => comparison.notes.push(format!("{name} left out: {why}")),
        }
    }
    if problem.hoists() {
        comparison.notes.push(format!(
            "with hoisting the swing is integrated on the varying rope ({} steps per period of \
             the shortest rope) and a method arrives when its trolley and its rope are both at \
             rest; the sequential way lifts first, travels on the short rope and lowers after; \
             the ZV and ZVD shapers are left out (each is tuned to one rope length)",
            (1.0 / crate::analysis::motion::ROPE_STEP_PERIODS).round(),
        ));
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
    if let Some(robust) = &problem.robust {
        comparison.notes.push(format!(
            "with [robust] each method is measured on the nominal rope and on {RANGE_POINTS} \
             lengths from {} to {} m (the worst residual and swing over them, a grid); the \
             minimum-time plan is the robust one, the nominal plan ignores the range; the \
             shapers are tuned to the nominal length, EI with V = residual_swing / (a_max / g)",
            crate::numbers::approx(robust.rope_length_min),
            crate::numbers::approx(robust.rope_length_max),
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

/// The minimum-time plan of `problem` as a motion.
fn planned_motion(problem: &Problem, settings: &PlanSettings) -> Result<Motion, Unavailable> {
    let plan = plan_with(problem, settings);
    let optimal = Unplanned::optimal(&plan).map_err(Unavailable::Unplanned)?;
    Ok(Motion::from_trajectory(&optimal.trajectory))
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
    planned_motion(&single, settings)
}

/// The sequential way: the hoist moves that shorten the rope first (one after the other from
/// t = 0), then the travel, planned by craneplan on the rope they leave, then the remaining
/// hoist moves; the trolley stands still while the rope moves. Its own rope profile.
fn sequential_motion(problem: &Problem, settings: &PlanSettings) -> MethodMotion {
    if !problem.start.is_at_rest() {
        return Err(Unavailable::NeedsStartAtRest);
    }
    let mut length = problem.crane.rope_length;
    let lifts = problem
        .hoist
        .iter()
        .take_while(|m| {
            let shortens = m.rope_length < length;
            if shortens {
                length = m.rope_length;
            }
            shortens
        })
        .count();
    let mut travel = problem.clone();
    travel.hoist.clear();
    travel.crane.rope_length = length;
    let plan = plan_with(&travel, settings);
    let optimal = Unplanned::optimal(&plan).map_err(Unavailable::Unplanned)?;
    let travel = Motion::from_trajectory(&optimal.trajectory);
    let before: Vec<HoistMove> = problem.hoist[..lifts]
        .iter()
        .map(|m| HoistMove::new(m.rope_length, m.velocity, m.acceleration))
        .collect();
    let lifted = RopeProfile::new(problem.crane.rope_length, &before).end_time();
    let mut moves = before;
    for (i, m) in problem.hoist[lifts..].iter().enumerate() {
        let m = HoistMove::new(m.rope_length, m.velocity, m.acceleration);
        moves.push(match i {
            0 => m.starting_at(lifted + travel.duration()),
            _ => m,
        });
    }
    let mut segments = Vec::with_capacity(travel.segments.len() + 1);
    if lifted > 0.0 {
        segments.push(Segment {
            duration: lifted,
            acceleration: 0.0,
            jerk: 0.0,
        });
    }
    segments.extend(travel.segments);
    let motion = Motion {
        start: travel.start,
        payload: travel.payload,
        segments,
    };
    Ok((
        motion,
        Some(RopeProfile::new(problem.crane.rope_length, &moves)),
    ))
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
                let dt = problem.planner.sample_period;
                let tr = match &m.rope {
                    Some(profile) => {
                        m.motion
                            .sample_on_rope(dt, end, profile, problem.crane.gravity, with_jerk)
                    }
                    None => m.motion.sample(dt, end, &problem.crane, with_jerk),
                };
                (m.name, tr)
            })
            .collect()
    }
}
