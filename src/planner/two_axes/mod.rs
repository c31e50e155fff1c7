//! Planning two axes that arrive together ([`TwoAxisProblem`]): the least horizon `N` at
//! which both axes reach their targets at rest on the same sample, under every limit.
//!
//! **Each axis alone first.** Every limit of the joint problem holds on each axis too (the
//! total swing bounds each component), so each axis's own minimum `N*_a` ([`crate::plan`],
//! with its certificate) bounds the joint one from below: `N* ≥ max(N*_x, N*_y)`, and the
//! slower axis's certificate at `N*_a − 1` proves the joint problem infeasible there.
//!
//! **Per-axis limits and a free path** couple nothing but `N`. An axis that arrives at rest
//! can stay there, so each axis is feasible at every `N ≥ N*_a`: `N* = max(N*_x, N*_y)`
//! exactly, and the faster axis is planned again at that horizon (its margin LP, verified).
//!
//! An axis that starts at rest at its target is left there: its swing could only add to the
//! total, and the other axis's own plan is the joint one.
//!
//! **An uncertain rope length** (`[robust]`). With the total swing on a free path, the
//! exchange method of [`crate::planner::robust`] runs on the program of both axes
//! (`robust_total`): every model length's total swing a cone at every sample, its total
//! residual `√(A_x² + A_y²)` a cone at arrival, each plan proven over the range for both axes
//! together ([`interval::check_total`]). With per-axis limits on a free path each axis's own
//! robust plan ([`crate::planner::robust`]) holds its component over the range. The faster
//! axis then waits at rest: its input is 0 after its arrival, so its nominal pendulum stays at
//! rest and every other length keeps its residual amplitude `√(θ² + ω²/w²)` (a rotation of
//! `(θ, ω/w)`), and the longer plan is proven over the range again ([`interval::check`]). A
//! plan holding the range on both axes holds it on each, so the larger of the axes' proven
//! lower bounds bounds the two-axis plan ([`TwoAxisOptimal::robust_lower_bound`]). On a
//! straight path (below) the line's robust plan is the two-axis one: every length's
//! linearized pendulum swings along the line only, each component `c_a` of the line's.
//!
//! **A straight path** from a start on its line is one axis along the line. On the
//! linearized crane, with `c` the line's direction ([`TwoAxisProblem::line_direction`]:
//! `(p_f − p_0)/|p_f − p_0|`, or a velocity target's) and `p_⊥` the payload's position across
//! the line, `p_⊥` follows the same linear dynamics as one axis, driven by the input across
//! it, `u_⊥`. The start is at rest, or moves and swings along the line (validated), so its
//! state across the line is zero; then `p_⊥,1 = h_p u_⊥,0` with `h_p ≠ 0`, so `p_⊥,k = 0` at
//! every sample forces `u_⊥ = 0` and keeps the state across the line zero, step by step: the
//! trolley moves along the line and the rope swings in its plane. The
//! two-axis plan is then a one-axis plan `s` along the line, `u_a = c_a u_s`, whose limits
//! are the axes' over their share of it, `v_s ≤ min_a v_a / |c_a|` (the same for
//! acceleration and jerk), and whose swing limit is `θ_max` for the total swing (`θ_⊥ = 0`)
//! or `θ_max / max_a |c_a|` per axis. That plan (the fast path's, one input per stage) and
//! its certificate are the joint problem's.
//!
//! **The total swing** couples the axes at every sample: one program of both ([`joint`]),
//! the total swing a second-order cone per sample, solved by Clarabel on both methods (the
//! structured interior-point method takes one input per stage and no cones). Its
//! certificate is an LP's, checked exactly ([`joint`]). The search starts at the lower
//! bound and goes up, then closes the bracket, assuming feasibility monotone in `N` as for
//! one axis (arrived at rest, both axes can stay); the minimum it finds is proven, `N* − 1`
//! infeasible. On the fast method each next horizon is where the line through the last two
//! margins `t*(N)` crosses 0 (a secant going up, at most eight times the step a doubling
//! gallop would take; regula falsi inside the bracket); on the reference method the step doubles and the
//! bracket is bisected.

pub mod joint;

use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::lp::ClarabelBackend;
use crate::planner::plan::{
    decide_horizon, plan_with, with_method, HorizonAnswer, NoPlan, Outcome, Plan,
};
use crate::planner::robust::{self, interval, RobustReport};
use crate::planner::search::{
    FailureCause, HorizonOracle, Infeasibility, NoPlanEvidence, Precision, Probe, SearchFailure,
    Solve, Strategy, Work,
};
use crate::planner::settings::{Method, PlanSettings};
use crate::planner::verify::{verify, Verification, VerifiedPlan};
use crate::problem::{PathShape, Robust, SwingLimit, TwoAxisProblem};
use crate::ModelKind;
use joint::{Coupled, JointOracle, JointPlan, JointProbe};
use std::time::Duration;

/// How far the payload may be from the line of a straight path, at every sample (m).
pub const PATH_TOLERANCE: f64 = 1e-6;

/// The result of planning a two-axis problem.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TwoAxisPlan {
    /// How planning ended.
    pub outcome: TwoAxisOutcome,
    /// What it took.
    pub stats: TwoAxisStats,
}

/// How planning two axes ended.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TwoAxisOutcome {
    /// A minimum-time plan of both axes.
    Optimal(Box<TwoAxisOptimal>),
    /// Nothing arrives within the cap; `axis` names the axis that cannot when it is one
    /// alone.
    Infeasible {
        /// The axis (0: x, 1: y) that has no plan alone; `None`: the joint problem.
        axis: Option<usize>,
        /// Why.
        no_plan: NoPlan,
    },
    /// No usable answer; `axis` as for [`TwoAxisOutcome::Infeasible`].
    SolverFailure {
        /// The axis planned alone that failed; `None`: the joint problem.
        axis: Option<usize>,
        /// Why.
        failure: SearchFailure,
    },
}

/// A minimum-time plan of both axes, verified axis by axis and jointly.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TwoAxisOptimal {
    /// `N*`: both axes arrive at rest at this sample.
    pub samples: usize,
    /// The plan of each axis (x, y).
    pub axes: [AxisPlan; 2],
    /// The evidence that no fewer samples do.
    pub certificate: JointCertificate,
    /// `max_k √(θ_x,k² + θ_y,k²)` as re-simulated (rad).
    pub max_total_swing: f64,
    /// The payload's largest distance from the line of a straight path (m).
    pub max_path_deviation: Option<f64>,
    /// The largest total swing for all `t` with `planner.between_samples` (rad).
    pub max_total_swing_continuous: Option<f64>,
    /// With `[robust]` and the total swing on a free path: the proof over the range of both
    /// axes together.
    pub robust_total: Option<TotalRange>,
}

/// What the proof over a robust range found for both axes together
/// ([`interval::check_total`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct TotalRange {
    /// The proven bound on the total swing at the samples over the range (rad).
    pub max_total_swing: f64,
    /// The proven bound on the total residual swing `√(A_x² + A_y²)` over the range (rad).
    pub max_total_residual_swing: f64,
    /// Lengths evaluated by the proof.
    pub evaluated_lengths: usize,
}

impl TwoAxisOptimal {
    /// With `[robust]`: the largest proven lower bound of the axes' relaxations and whose it
    /// is. Every plan holding the range on both axes holds it on each, so no such plan
    /// arrives in fewer samples (on a straight path both axes carry the line's bound, whose
    /// relaxation is the two-axis problem's); `None` when no bound is proven.
    pub fn robust_lower_bound(&self) -> Option<(usize, ProvenBy)> {
        let (n, a) = (0..2)
            .filter_map(|a| {
                let r = self.axes[a].robust.as_ref()?;
                let n = r.lower_bound_samples.filter(|_| r.lower_bound_proven)?;
                Some((n, a))
            })
            .max()?;
        Some(match self.certificate.proven_by {
            ProvenBy::Line => (n, ProvenBy::Line),
            _ => (n, ProvenBy::Axis(a)),
        })
    }
}

/// One axis of a two-axis plan.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AxisPlan {
    /// The axis's own minimum, planned alone (samples).
    pub alone_samples: usize,
    /// The model's input at samples `0 … N*−1`.
    pub inputs: Vec<f64>,
    /// The re-simulated trajectory, `N* + 1` samples.
    pub trajectory: Trajectory,
    /// Its extremes.
    pub verification: Verification,
    /// The range of rope lengths this axis's plan holds, proven (`[robust]` only).
    pub robust: Option<RobustReport>,
}

impl AxisPlan {
    fn of(alone_samples: usize, plan: VerifiedPlan) -> Self {
        AxisPlan {
            alone_samples,
            inputs: plan.inputs,
            trajectory: plan.trajectory,
            verification: plan.verification,
            robust: None,
        }
    }
}

/// Which LP's certificate proves the horizon below the plan's (or below the bound) infeasible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ProvenBy {
    /// One axis alone (0: x, 1: y): the joint problem holds all its limits.
    Axis(usize),
    /// The program of both axes (the total swing's cones, as tangent rows).
    Joint,
    /// The one-axis LP along a straight path's line (see the module docs).
    Line,
}

/// The evidence that no fewer samples than the plan's arrive.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct JointCertificate {
    /// The largest horizon shown infeasible, `N* − 1`; `None` when `N* = 0`.
    pub infeasible_samples: Option<usize>,
    /// Whose certificate it is.
    pub proven_by: ProvenBy,
    /// The certificate at `infeasible_samples`, checked; `None` when the dynamics or the
    /// hoist rule alone rule it out (see [`crate::planner::search::Certificate`]), or with
    /// `[robust]` and the total swing when the plan meets the axis's proven lower bound (its
    /// relaxation's, in [`AxisPlan::robust`]).
    pub infeasibility: Option<Infeasibility>,
}

/// What planning two axes took.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TwoAxisStats {
    /// The input model (both axes).
    pub model: ModelKind,
    /// Sample period `T` (s).
    pub sample_period: f64,
    /// The method.
    pub method: Method,
    /// LPs solved: both axes alone and the joint ones.
    pub lp_solves: usize,
    /// The joint LPs (and the faster axis's at `N*` with per-axis limits), in order.
    pub solves: Vec<Solve>,
    /// Wall time of the whole plan.
    pub solve_time: Duration,
}

impl TwoAxisPlan {
    /// The optimal plan, if there is one.
    pub fn optimal(&self) -> Option<&TwoAxisOptimal> {
        match &self.outcome {
            TwoAxisOutcome::Optimal(o) => Some(o),
            _ => None,
        }
    }

    /// Arrival time `N* T` (s), for an optimal plan.
    pub fn arrival_time(&self) -> Option<f64> {
        self.optimal()
            .map(|o| crate::numbers::grid_time(o.samples, self.stats.sample_period))
    }

    /// The outcome in one word.
    pub fn status(&self) -> crate::Status {
        match self.outcome {
            TwoAxisOutcome::Optimal(_) => crate::Status::Optimal,
            TwoAxisOutcome::Infeasible { .. } => crate::Status::Infeasible,
            TwoAxisOutcome::SolverFailure { .. } => crate::Status::SolverFailure,
        }
    }

    /// Why there is no plan; `None` for an optimal plan.
    pub fn message(&self) -> Option<String> {
        let on = |axis: &Option<usize>| match axis {
            Some(a) => format!("axis {} alone: ", crate::problem::AXIS_NAMES[*a]),
            None => String::new(),
        };
        match &self.outcome {
            TwoAxisOutcome::Optimal(_) => None,
            TwoAxisOutcome::Infeasible { axis, no_plan } => Some(format!("{}{no_plan}", on(axis))),
            TwoAxisOutcome::SolverFailure { axis, failure } => {
                Some(format!("{}{failure}", on(axis)))
            }
        }
    }
}

/// Plans `problem` with `settings`. Errors only for an invalid problem or settings.
pub fn plan_two_axes(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
) -> Result<TwoAxisPlan, Error> {
    problem.validate()?;
    settings.validate()?;
    let started = std::time::Instant::now();
    let alone = [
        plan_with(&problem.axes[0], settings)?,
        plan_with(&problem.axes[1], settings)?,
    ];
    let work = Work::new(settings);
    let (outcome, line_solves) = plan_jointly(problem, settings, &alone, &work)?;
    let x = &problem.axes[0];
    Ok(TwoAxisPlan {
        outcome,
        stats: TwoAxisStats {
            model: x.model_kind(),
            sample_period: x.planner.sample_period,
            method: settings.method,
            lp_solves: alone.iter().map(|p| p.stats.lp_solves).sum::<usize>()
                + line_solves
                + work.solves(),
            solves: work.into_record(),
            solve_time: started.elapsed(),
        },
    })
}

/// What the margin program of both axes says at exactly `samples ≥ 1` samples (one axis's
/// [`decide_horizon`], for both), with the axis whose LP it is when it is one axis's:
///
/// - per-axis limits on a free path: each axis's own LP. The axes are independent, so every
///   limit loosened by `t` holds both iff `t` is at least both axes' `t*`: the answer is the
///   axis with the larger shortfall (or the one that cannot reach its target at all);
/// - the total swing on a free path: the cone program of both axes ([`joint`]);
/// - a straight path: the line's LP.
///
/// Errors for an invalid problem or settings, `samples = 0` or `[robust]` (not yet);
/// `Ok(Err(failure))` when no backend answers.
pub fn decide_two_axis_horizon(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
    samples: usize,
) -> Result<Result<(HorizonAnswer, Option<usize>), SearchFailure>, Error> {
    problem.validate()?;
    settings.validate()?;
    if samples == 0 || problem.axes[0].robust.is_some() {
        return Err(Error::invalid_option(
            "samples",
            samples,
            "a horizon of two axes is decided for at least one sample, without [robust]",
        ));
    }
    match (problem.path, problem.swing_limit) {
        (PathShape::Straight, _) => {
            let (line, _) = line_problem(problem);
            Ok(decide_horizon(&line, settings, samples)?.map(|answer| (answer, None)))
        }
        (PathShape::Free, SwingLimit::PerAxis) => {
            let x = decide_horizon(&problem.axes[0], settings, samples)?;
            let y = decide_horizon(&problem.axes[1], settings, samples)?;
            let (x, y) = match (x, y) {
                (Ok(x), Ok(y)) => (x, y),
                (Err(failure), _) | (_, Err(failure)) => return Ok(Err(failure)),
            };
            // The larger shortfall, a target out of reach (no shortfall) the largest.
            let shortfall = |answer: &HorizonAnswer| match answer {
                HorizonAnswer::Infeasible(e) => Some(e.limit_shortfall.unwrap_or(f64::INFINITY)),
                _ => None,
            };
            Ok(Ok(match (x, y) {
                (HorizonAnswer::Feasible { slack: sx }, HorizonAnswer::Feasible { slack: sy }) => {
                    (HorizonAnswer::Feasible { slack: sx.min(sy) }, None)
                }
                (x, y) if shortfall(&y) > shortfall(&x) => (y, Some(1)),
                (x, _) => (x, Some(0)),
            }))
        }
        (PathShape::Free, _) => {
            let work = Work::new(settings);
            let backends = cone_backends();
            let oracle = JointOracle::new(problem, &backends, &work);
            Ok(oracle.probe(samples).map(|probe| match probe {
                JointProbe::Feasible(plan) => (HorizonAnswer::Feasible { slack: plan.slack }, None),
                JointProbe::Infeasible(evidence) => (HorizonAnswer::Infeasible(evidence), None),
            }))
        }
    }
}

/// The backends of the programs of both axes: Clarabel, then Clarabel at tighter
/// tolerances (the cones are Clarabel's alone).
fn cone_backends() -> [ClarabelBackend; 2] {
    [ClarabelBackend::default(), ClarabelBackend::tight()]
}

/// From the axes' plans alone to the joint plan.
fn plan_jointly(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
    alone: &[Plan; 2],
    work: &Work,
) -> Result<(TwoAxisOutcome, usize), Error> {
    let mut optimal = Vec::with_capacity(2);
    for (a, plan) in alone.iter().enumerate() {
        match &plan.outcome {
            Outcome::Infeasible(no_plan) => {
                let axis = Some(a);
                let no_plan = no_plan.clone();
                return Ok((TwoAxisOutcome::Infeasible { axis, no_plan }, 0));
            }
            Outcome::SolverFailure(failure) => {
                let (axis, failure) = (Some(a), failure.clone());
                return Ok((TwoAxisOutcome::SolverFailure { axis, failure }, 0));
            }
            Outcome::Optimal(o) => optimal.push(o.as_ref()),
        }
    }
    let [x, y] = optimal[..] else {
        unreachable!("both axes have a plan here")
    };
    let optimal = [x, y];
    let own = optimal.map(|o| o.certificate.samples);
    let slower = usize::from(own[1] > own[0]);
    let lower = own[slower];
    let axis_certificate = JointCertificate {
        infeasible_samples: optimal[slower].certificate.infeasible_samples,
        proven_by: ProvenBy::Axis(slower),
        infeasibility: optimal[slower].certificate.infeasibility.clone(),
    };
    // An axis that starts at rest at its target stays there (its swing only adds to the
    // total, and moves nothing on the line): the other axis's own plan is the joint one.
    let mut line_solves = 0;
    let result = if !problem.coupled() || own.contains(&0) {
        per_axis(problem, settings, &optimal, lower, work, axis_certificate)
    } else if problem.path == PathShape::Straight {
        let (found, line) = straight(problem, settings)?;
        line_solves = line.stats.lp_solves;
        Ok(found)
    } else if let Some(range) = &problem.axes[0].robust {
        robust_total(problem, range, &optimal, work)
    } else {
        total_swing(problem, lower, work, axis_certificate)
    };
    let outcome = match result {
        Ok(Found::Plan(mut plan)) => {
            for (a, axis) in plan.axes.iter_mut().enumerate() {
                axis.alone_samples = own[a];
            }
            TwoAxisOutcome::Optimal(plan)
        }
        Ok(Found::AtCap(evidence)) => TwoAxisOutcome::Infeasible {
            axis: None,
            no_plan: NoPlan {
                max_samples: problem.axes[0].max_samples(),
                max_duration: problem.axes[0].max_duration(),
                evidence: NoPlanEvidence::AtCap(evidence),
            },
        },
        Ok(Found::NoPlan(no_plan)) => TwoAxisOutcome::Infeasible {
            axis: None,
            no_plan,
        },
        Ok(Found::Failed(failure)) | Err(failure) => TwoAxisOutcome::SolverFailure {
            axis: None,
            failure,
        },
    };
    Ok((outcome, line_solves))
}

/// What a joint search found.
enum Found {
    Plan(Box<TwoAxisOptimal>),
    AtCap(Infeasibility),
    NoPlan(NoPlan),
    Failed(SearchFailure),
}

fn optimal_of(
    samples: usize,
    plans: [VerifiedPlan; 2],
    coupled: Coupled,
    certificate: JointCertificate,
) -> Box<TwoAxisOptimal> {
    let [x, y] = plans;
    Box::new(TwoAxisOptimal {
        samples,
        axes: [AxisPlan::of(0, x), AxisPlan::of(0, y)],
        certificate,
        max_total_swing: coupled.max_total_swing,
        max_path_deviation: coupled.max_path_deviation,
        max_total_swing_continuous: coupled.max_total_swing_continuous,
        robust_total: None,
    })
}

/// Per-axis limits on a free path, or an axis that does not move: `N* = max(N*_x, N*_y)`,
/// the faster axis planned again at `N*` (an axis at rest at its target stays there).
fn per_axis(
    problem: &TwoAxisProblem,
    settings: &PlanSettings,
    optimal: &[&crate::Optimal; 2],
    samples: usize,
    work: &Work,
    certificate: JointCertificate,
) -> Result<Found, SearchFailure> {
    let plan_axis = |a: usize| -> Result<(VerifiedPlan, Option<RobustReport>), SearchFailure> {
        let own = optimal[a];
        Ok(if own.certificate.samples == samples {
            let plan = VerifiedPlan {
                inputs: own.inputs.clone(),
                trajectory: own.trajectory.clone(),
                verification: own.verification,
            };
            (plan, own.robust.clone())
        } else if let Some(range) = &problem.axes[a].robust {
            let (plan, report) = robust_axis(&problem.axes[a], range, own, samples)?;
            (plan, Some(report))
        } else if own.certificate.samples == 0 {
            // At rest at its target: it stays, with no input.
            let inputs = vec![0.0; samples];
            let plan = verify(&problem.axes[a], inputs).map_err(|why| unverified(samples, why))?;
            (plan, None)
        } else {
            let probe = with_method(settings, |backends, _| {
                HorizonOracle::new(&problem.axes[a], backends, work)
                    .probe(samples, Precision::Margin)
            })?;
            match probe {
                Probe::Feasible { plan, .. } => (*plan, None),
                // An axis at rest at its target stays there: a horizon past its minimum that
                // the LP calls infeasible is a numerical failure, not an answer.
                Probe::Infeasible(_) => return Err(unanswered(samples)),
            }
        })
    };
    let [(x, x_robust), (y, y_robust)] = [plan_axis(0)?, plan_axis(1)?];
    let coupled = joint::check_coupling(problem, [&x.trajectory, &y.trajectory])
        .map_err(|why| unverified(samples, why))?;
    let mut plan = optimal_of(samples, [x, y], coupled, certificate);
    plan.axes[0].robust = x_robust;
    plan.axes[1].robust = y_robust;
    Ok(Found::Plan(plan))
}

/// A robust axis's own plan `own` held at rest until `samples` (its input 0 after its
/// arrival: the nominal pendulum stays at rest and every other length swings on with its
/// residual amplitude), verified and proven again over the range ([`interval::check`]),
/// with its report's proven bounds from that proof.
fn robust_axis(
    axis: &crate::Problem,
    range: &Robust,
    own: &crate::Optimal,
    samples: usize,
) -> Result<(VerifiedPlan, RobustReport), SearchFailure> {
    let mut inputs = own.inputs.clone();
    inputs.resize(samples, 0.0);
    let check = interval::check(axis, range, &inputs);
    let report = own.robust.as_ref().ok_or_else(|| unanswered(samples))?;
    if !check.proven {
        return Err(unproven(samples, report.model_lengths.len(), &check));
    }
    let plan = verify(axis, inputs).map_err(|why| unverified(samples, why))?;
    Ok((plan, report.clone().proven_by(&check)))
}

/// The least feasible horizon of the joint program in `from ..= to` (galloping up from
/// `from`, then bisecting), with its plan and the evidence at the horizon below it when that
/// was probed.
enum Least {
    Found {
        samples: usize,
        plan: Box<JointPlan>,
        below: Option<Infeasibility>,
    },
    /// Infeasible up to `to`, with the evidence there.
    None(Infeasibility),
}

fn least_feasible(
    oracle: &JointOracle,
    from: usize,
    to: usize,
    strategy: Strategy,
) -> Result<Least, SearchFailure> {
    let from = from.max(1);
    // The largest infeasible horizon so far with its evidence, and the one before it.
    let (mut bad, mut evidence) = match oracle.probe(from)? {
        JointProbe::Feasible(plan) => {
            return Ok(Least::Found {
                samples: from,
                plan,
                below: None,
            })
        }
        JointProbe::Infeasible(e) => (from, e),
    };
    let mut before: Option<(usize, f64)> = None;
    let mut step = 1;
    let (mut good, mut best) = loop {
        let guess = match (strategy, before, evidence.limit_shortfall) {
            (Strategy::Secant, Some(prior), Some(t)) => secant(prior, (bad, t)),
            _ => None,
        };
        // The secant's guess, but no further than eight steps of the gallop.
        let n = guess
            .map_or(bad + step, |g| g.clamp(bad + 1, bad + 8 * step))
            .min(to);
        if n <= bad {
            return Ok(Least::None(evidence));
        }
        match oracle.probe(n)? {
            JointProbe::Feasible(plan) => break (n, plan),
            JointProbe::Infeasible(e) => {
                before = evidence.limit_shortfall.map(|t| (bad, t));
                (bad, evidence) = (n, e);
            }
        }
        step *= 2;
    };
    while good - bad > 1 {
        // Regula falsi on the margins (infeasible `t > 0`, feasible `−slack ≤ 0`), or the
        // middle.
        let guess = match (strategy, evidence.limit_shortfall) {
            (Strategy::Secant, Some(t)) => secant((bad, t), (good, -best.slack)),
            _ => None,
        };
        let n = guess.map_or(bad + (good - bad) / 2, |g| g.clamp(bad + 1, good - 1));
        match oracle.probe(n)? {
            JointProbe::Feasible(plan) => (good, best) = (n, plan),
            JointProbe::Infeasible(e) => (bad, evidence) = (n, e),
        }
    }
    Ok(Least::Found {
        samples: good,
        plan: best,
        below: Some(evidence),
    })
}

/// Where the line through `(n_0, t_0)` and `(n_1, t_1)` (horizon, margin) crosses `t = 0`,
/// rounded up to a horizon; `None` when it does not fall beyond `n_0` going up.
fn secant((n0, t0): (usize, f64), (n1, t1): (usize, f64)) -> Option<usize> {
    let slope = (t1 - t0) / (n1 as f64 - n0 as f64);
    let root = n1 as f64 - t1 / slope;
    (slope < 0.0 && root.is_finite() && root > n0 as f64).then(|| root.ceil() as usize)
}

/// The total swing on a free path: the least horizon of the joint program from the lower
/// bound `lower`, whose proof `axis_certificate` stands when it is the minimum.
fn total_swing(
    problem: &TwoAxisProblem,
    lower: usize,
    work: &Work,
    axis_certificate: JointCertificate,
) -> Result<Found, SearchFailure> {
    let backends = cone_backends();
    let oracle = JointOracle::new(problem, &backends, work);
    match least_feasible(
        &oracle,
        lower,
        problem.axes[0].max_samples(),
        strategy(work),
    )? {
        Least::Found {
            samples,
            plan,
            below,
        } => {
            let certificate = match below {
                Some(infeasibility) => JointCertificate {
                    infeasible_samples: Some(samples - 1),
                    proven_by: ProvenBy::Joint,
                    infeasibility: Some(infeasibility),
                },
                // The bound is met: its own proof stands.
                None => axis_certificate,
            };
            let JointPlan { plans, coupled, .. } = *plan;
            Ok(Found::Plan(optimal_of(
                samples,
                plans,
                coupled,
                certificate,
            )))
        }
        Least::None(evidence) => Ok(Found::AtCap(evidence)),
    }
}

/// The total swing on a free path with `[robust]`: the exchange method of
/// [`crate::planner::robust`] on the program of both axes. Every model length's swing is a
/// cone at every sample ([`joint`]) and its total residual swing a cone at arrival
/// ([`JointOracle::with_total_residual`]), [`robust::MODEL_MARGIN`] below the limits; each
/// least horizon's plan is proven over the range ([`interval::check_total`]), or the length
/// it breaks most is added. The search starts at the axes' larger proven lower bound (no plan
/// holding the range arrives sooner, so nothing is lost below it) and, after a length is
/// added, at the last plan's horizon (more lengths only constrain more).
fn robust_total(
    problem: &TwoAxisProblem,
    range: &Robust,
    optimal: &[&crate::Optimal; 2],
    work: &Work,
) -> Result<Found, SearchFailure> {
    let x = &problem.axes[0];
    let residual = range.residual_swing * (1.0 - robust::MODEL_MARGIN);
    let backends = cone_backends();
    let bounds = (0..2).filter_map(|a| {
        let r = optimal[a].robust.as_ref()?;
        Some((r.lower_bound_samples.filter(|_| r.lower_bound_proven)?, a))
    });
    let lower = bounds.max();
    let mut from = lower.map_or(1, |(n, _)| n);
    let mut lengths = robust::first_lengths(x, range);
    // The joint program's evidence at `from − 1`, once a search has found it.
    let mut below: Option<Infeasibility> = None;
    loop {
        let mut planned = problem.clone();
        for axis in &mut planned.axes {
            *axis = robust::with_lengths(axis, range, &lengths, true);
        }
        let oracle = JointOracle::new(&planned, &backends, work).with_total_residual(residual);
        let (samples, plan) = match least_feasible(&oracle, from, x.max_samples(), strategy(work))?
        {
            Least::Found {
                samples,
                plan,
                below: evidence,
            } => {
                if evidence.is_some() {
                    below = evidence;
                }
                (samples, plan)
            }
            Least::None(evidence) => return Ok(Found::AtCap(evidence)),
        };
        let JointPlan { plans, coupled, .. } = *plan;
        let inputs = [&plans[0].inputs[..], &plans[1].inputs[..]];
        let check = interval::check_total(problem, range, inputs);
        if check.proven {
            let certificate = match (below, lower) {
                (Some(infeasibility), _) => JointCertificate {
                    infeasible_samples: Some(samples - 1),
                    proven_by: ProvenBy::Joint,
                    infeasibility: Some(infeasibility),
                },
                // At an axis's proven lower bound: its relaxation proves the horizon below.
                (None, bound) => JointCertificate {
                    infeasible_samples: samples.checked_sub(1),
                    proven_by: ProvenBy::Axis(bound.map_or(0, |(_, a)| a)),
                    infeasibility: None,
                },
            };
            let reports = [0, 1].map(|a| {
                let axis = &problem.axes[a];
                let own = interval::check(axis, range, inputs[a]);
                optimal[a].robust.clone().map(|r| {
                    let mut r = r.proven_by(&own);
                    r.model_lengths = lengths.clone();
                    r.residual = interval::residuals(axis, inputs[a], &r.lengths);
                    r
                })
            });
            let mut plan = optimal_of(samples, plans, coupled, certificate);
            for (axis, report) in plan.axes.iter_mut().zip(reports) {
                axis.robust = report;
            }
            plan.robust_total = Some(TotalRange {
                max_total_swing: check.max_swing,
                max_total_residual_swing: check.max_residual,
                evaluated_lengths: check.evaluated,
            });
            return Ok(Found::Plan(plan));
        }
        match check.worst_length {
            Some(l) if lengths.len() < robust::MAX_MODEL_LENGTHS && !robust::holds(&lengths, l) => {
                lengths.push(l)
            }
            _ => return Err(unproven(samples, lengths.len(), &check)),
        }
        from = samples;
    }
}

/// The straight path from a start on its line, as one axis along the line (module docs).
fn straight(problem: &TwoAxisProblem, settings: &PlanSettings) -> Result<(Found, Plan), Error> {
    let (line, c) = line_problem(problem);
    let plan = plan_with(&line, settings)?;
    let found = match &plan.outcome {
        Outcome::Optimal(o) => along_line(problem, o, c),
        Outcome::Infeasible(no_plan) => Ok(Found::NoPlan(no_plan.clone())),
        Outcome::SolverFailure(failure) => Err(failure.clone()),
    };
    Ok((
        match found {
            Ok(found) => found,
            Err(failure) => Found::Failed(failure),
        },
        plan,
    ))
}

/// The two-axis plan of the line's plan `o`, each axis driven by its share `c_a` of it,
/// verified and checked; with `[robust]`, each axis's report is the line's scaled by `|c_a|`
/// (the linearized pendulum of every length swings in proportion to its drive).
fn along_line(
    problem: &TwoAxisProblem,
    o: &crate::Optimal,
    c: [f64; 2],
) -> Result<Found, SearchFailure> {
    let samples = o.certificate.samples;
    let axis = |a: usize| -> Result<VerifiedPlan, SearchFailure> {
        let inputs: Vec<f64> = o.inputs.iter().map(|u| c[a] * u).collect();
        verify(&problem.axes[a], inputs).map_err(|why| unverified(samples, why))
    };
    let plans = [axis(0)?, axis(1)?];
    let coupled = joint::check_coupling(problem, [&plans[0].trajectory, &plans[1].trajectory])
        .map_err(|why| unverified(samples, why))?;
    let certificate = JointCertificate {
        infeasible_samples: o.certificate.infeasible_samples,
        proven_by: ProvenBy::Line,
        infeasibility: o.certificate.infeasibility.clone(),
    };
    let mut plan = optimal_of(samples, plans, coupled, certificate);
    if let (Some(line), Some(range)) = (&o.robust, &problem.axes[0].robust) {
        for (a, axis) in plan.axes.iter_mut().enumerate() {
            axis.robust = Some(line.scaled(c[a].abs(), range.residual_swing));
        }
    }
    Ok(Found::Plan(plan))
}

/// The one-axis problem along a straight path's line `ĉ`
/// ([`TwoAxisProblem::line_direction`]), and the axes' shares `c` of it: the trolley at
/// `x_a = x_a(0) + c_a s`, its start `ĉ ·` each of the start's vectors (which lie along the
/// line, [`TwoAxisProblem::validate`]), its target `ĉ · (x_f − x(0))`, or `ĉ · v_f`.
fn line_problem(problem: &TwoAxisProblem) -> (crate::Problem, [f64; 2]) {
    let [x, y] = &problem.axes;
    let c = problem
        .line_direction()
        .expect("a validated straight path has a line");
    let along = |w: [f64; 2]| c[0] * w[0] + c[1] * w[1];
    let (sx, sy) = (&x.start, &y.start);
    let over_share = |limit: [f64; 2]| {
        (0..2)
            .filter(|&a| c[a] != 0.0)
            .map(|a| limit[a] / c[a].abs())
            .fold(f64::INFINITY, f64::min)
    };
    // A vector `w` along the line has `|ĉ · w| = |w| ≤ limit_a / |c_a|` for each axis that
    // holds it, so the line's limits hold it but for rounding, which the clamps remove (a
    // start or a command at full speed).
    let within = |w: [f64; 2], limit: f64| along(w).clamp(-limit, limit);
    let line_velocity = over_share([x.limits.velocity, y.limits.velocity]);
    let line_acceleration = over_share([x.limits.acceleration, y.limits.acceleration]);
    let mut line = x.clone();
    line.start = crate::problem::Start {
        velocity: within([sx.velocity, sy.velocity], line_velocity),
        swing_angle: along([sx.swing_angle, sy.swing_angle]),
        swing_rate: along([sx.swing_rate, sy.swing_rate]),
        acceleration: within([sx.acceleration, sy.acceleration], line_acceleration),
        ..crate::problem::Start::default()
    };
    line.target = match (x.target.position, y.target.position) {
        (Some(xf), Some(yf)) => {
            crate::problem::Target::at(along([xf - sx.position, yf - sy.position]))
        }
        _ => crate::problem::Target::moving_at(within(
            [x.target.end_velocity(), y.target.end_velocity()],
            line_velocity,
        )),
    };
    line.limits.velocity = line_velocity;
    line.limits.acceleration = line_acceleration;
    line.limits.jerk = match (x.limits.jerk, y.limits.jerk) {
        (Some(jx), Some(jy)) => Some(over_share([jx, jy])),
        _ => None,
    };
    // The swing (and a robust plan's residual swing) along the line is the total one
    // (`θ_⊥ = 0` at every length); each component is `|c_a|` of it.
    if problem.swing_limit == SwingLimit::PerAxis {
        let widest = c[0].abs().max(c[1].abs());
        line.limits.swing_angle = x.limits.swing_angle / widest;
        if let Some(range) = &mut line.robust {
            range.residual_swing /= widest;
        }
    }
    (line, c)
}

/// The search on the reference method bisects; the fast method's takes secants.
fn strategy(work: &Work) -> Strategy {
    match work.settings().method {
        Method::Fast => Strategy::Secant,
        _ => Strategy::Bisection,
    }
}

/// A plan at `samples` on `model_lengths` lengths that `check` did not prove over the range.
fn unproven(
    samples: usize,
    model_lengths: usize,
    check: &interval::IntervalCheck,
) -> SearchFailure {
    SearchFailure {
        samples,
        cause: FailureCause::RobustUnproven {
            model_lengths,
            work_bound: false,
            max_swing: check.max_swing,
            max_residual: check.max_residual,
        },
    }
}

/// No usable answer at `samples`.
fn unanswered(samples: usize) -> SearchFailure {
    SearchFailure {
        samples,
        cause: FailureCause::Unanswered(Vec::new()),
    }
}

/// A plan that failed its check on two axes, as a failure at `samples`.
fn unverified(samples: usize, why: crate::planner::verify::VerificationFailure) -> SearchFailure {
    SearchFailure {
        samples,
        cause: FailureCause::Unanswered(vec![crate::planner::search::Attempt {
            backend: "two-axis check",
            problem: crate::planner::search::AttemptProblem::Unverified(why),
        }]),
    }
}
