//! Robust plans: every rope length of `[robust]`'s range, held by an exchange method and
//! proven over the whole range.
//!
//! The LP can hold finitely many lengths: one uncoupled pendulum block per model length, all
//! driven by the same trolley (`crane::linear_model`), the nominal block at rest at arrival
//! and every other one inside its residual-swing polygon (`planner::lp::formulation`). The
//! exchange method starts from the nominal length and the range's ends, plans the minimum
//! time, checks the plan on the whole range ([`interval`]), and adds the worst length it
//! finds, until the range is proven or [`MAX_MODEL_LENGTHS`] lengths are held.
//!
//! The planning LP holds the limits with room, [`MODEL_MARGIN`] less than the limits (and the
//! residual polygon inside the circle of that radius), so that the proof between the model
//! lengths, which needs the grid values a little below the limits, can succeed. The LP on
//! the same lengths with the limits themselves and the polygon around the residual circle
//! is a relaxation of the range's problem: its least horizon is a lower bound on any plan's
//! that holds the range (`robust.lower_bound_samples`), with its Farkas certificate.
//!
//! With `planner.between_samples` the planning LP holds every model length's swing at the
//! check points between the samples too (`planner::lp::intersample`, one block each), and
//! the proof bounds the swing at every instant of the move ([`interval::peak_within`]). The
//! relaxation then holds the limits at the samples only: the check points' rows keep the
//! swing a margin below its limit, which a relaxation may not.

pub mod interval;

use crate::planner::lp::formulation::RESIDUAL_SIDES;
use crate::planner::lp::LpBackend;
use crate::planner::search::{
    minimum_horizon, FailureCause, HorizonOracle, SearchFailure, SearchOutcome, Strategy, Work,
};
use crate::problem::{Problem, Robust};
use interval::IntervalCheck;
use serde::Serialize;

/// The most rope lengths one LP holds (the nominal included).
pub const MAX_MODEL_LENGTHS: usize = 12;
/// The most work `N (n³ + r n²)` an exchange step may add a length for: samples times the
/// Riccati step's cost per stage, the cube of the state dimension `n`, plus the assembly of
/// its `r` check-point rows per stage with `planner.between_samples` (each row's outer
/// product, `n²`). The paper's case at its 50 000-sample cap in the jerk model is `6.25e6`;
/// past this bound a robust LP's interior-point method takes tens of seconds, and the
/// exchange stops with the lengths it has.
pub const MAX_STEP_WORK: f64 = 2e7;
/// The planning LP holds the swing limit and the residual swing this fraction below the
/// limits at its model lengths (module docs).
pub const MODEL_MARGIN: f64 = 0.01;
/// Rope lengths of the reported sensitivity curve (`robust.lengths`, `robust.residual`).
pub const CURVE_POINTS: usize = 101;

/// What a robust plan holds, and how it is proven; serialized as the JSON report's `robust`
/// object, field for field.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct RobustReport {
    /// The shortest true length (m).
    pub rope_length_min: f64,
    /// The longest true length (m).
    pub rope_length_max: f64,
    /// The residual swing allowed (rad).
    pub residual_swing_limit: f64,
    /// The proven bound on the residual swing amplitude over the range (rad).
    pub max_residual_swing: f64,
    /// The proven bound on the swing at the samples over the range (rad).
    pub max_swing: f64,
    /// The lengths of the final LP (m), the nominal first.
    pub model_lengths: Vec<f64>,
    /// The least horizon of the relaxation on the final lengths: no plan holding the range
    /// arrives sooner (samples); `None` when that search gave no answer.
    pub lower_bound_samples: Option<usize>,
    /// Whether the relaxation's infeasibility one sample below is proven (Farkas).
    pub lower_bound_proven: bool,
    /// Lengths evaluated by the proof.
    pub evaluated_lengths: usize,
    /// [`CURVE_POINTS`] lengths across the range (m).
    pub lengths: Vec<f64>,
    /// The residual amplitude at each of `lengths` (rad).
    pub residual: Vec<f64>,
    /// The same for the nominal minimum-time plan (planned for `crane.rope_length` alone, the
    /// sensitivity a plan without `[robust]` has); `None` when it gave no plan.
    pub nominal_residual: Option<Vec<f64>>,
}

impl RobustReport {
    /// This report with the proven bounds of `check`, the proof of another plan on the same
    /// range (its swing and residual bounds and the lengths it evaluated).
    pub fn proven_by(self, check: &IntervalCheck) -> RobustReport {
        RobustReport {
            max_swing: check.max_swing,
            max_residual_swing: check.max_residual,
            evaluated_lengths: check.evaluated,
            ..self
        }
    }

    /// The report of a pendulum driven by `share` times this plan's drive from rest (the
    /// linearized pendulum of every length responds in proportion: each angle bound and
    /// residual scaled by `share`), held to `residual_swing_limit` (rad).
    pub fn scaled(&self, share: f64, residual_swing_limit: f64) -> RobustReport {
        let scale = |v: &[f64]| v.iter().map(|r| share * r).collect();
        RobustReport {
            residual_swing_limit,
            max_residual_swing: share * self.max_residual_swing,
            max_swing: share * self.max_swing,
            residual: scale(&self.residual),
            nominal_residual: self.nominal_residual.as_deref().map(scale),
            ..self.clone()
        }
    }
}

/// The robust search's answer: the plan's search outcome and, with a plan, its report.
pub(crate) fn search(
    problem: &Problem,
    range: &Robust,
    backends: &[&dyn LpBackend],
    work: &Work,
    strategy: Strategy,
) -> (SearchOutcome, Option<RobustReport>) {
    let mut lengths = first_lengths(problem, range);
    loop {
        let planned = with_lengths(problem, range, &lengths, true);
        let oracle = HorizonOracle::new(&planned, backends, work);
        let (certificate, plan) = match minimum_horizon(&planned, &oracle, strategy) {
            SearchOutcome::Found { certificate, plan } => (certificate, plan),
            other => return (other, None),
        };
        let check = interval::check(problem, range, &plan.inputs);
        if check.proven {
            let report = report(
                (problem, range),
                backends,
                work,
                strategy,
                (&lengths, &plan.inputs, &check),
            );
            return (SearchOutcome::Found { certificate, plan }, Some(report));
        }
        // One more length leaves the check points as they are: the range's ends, whose
        // shortest rope sets them, are held from the start.
        let work = certificate.samples as f64
            * stage_work(&planned, lengths.len() + 1, oracle.subintervals());
        match check.worst_length {
            Some(l)
                if lengths.len() < MAX_MODEL_LENGTHS
                    && work <= MAX_STEP_WORK
                    && !holds(&lengths, l) =>
            {
                lengths.push(l)
            }
            _ => {
                let failure = SearchFailure {
                    samples: certificate.samples,
                    cause: FailureCause::RobustUnproven {
                        model_lengths: lengths.len(),
                        work_bound: work > MAX_STEP_WORK,
                        max_swing: check.max_swing,
                        max_residual: check.max_residual,
                    },
                };
                return (SearchOutcome::Failed(failure), None);
            }
        }
    }
}

/// The work per stage `n³ + r n²` ([`MAX_STEP_WORK`]) of `problem`'s LP with `lengths` model
/// lengths: `n` states, and with `subintervals` check points per sample
/// (`planner.between_samples`) `r` check-point rows (two per length and interior check point,
/// plus two for the velocity in the jerk model).
fn stage_work(problem: &Problem, lengths: usize, subintervals: Option<usize>) -> f64 {
    // The drive's states, and an angle and its rate per length.
    let n = (problem.model_kind().state_dim() - 2 + 2 * lengths) as f64;
    let jerk = usize::from(problem.limits.jerk.is_some());
    let rows = subintervals.map_or(0, |m| 2 * (lengths + jerk) * (m - 1));
    n.powi(3) + rows as f64 * n * n
}

/// Whether `lengths` holds `l` already (to rounding).
pub(crate) fn holds(lengths: &[f64], l: f64) -> bool {
    lengths.iter().any(|m| (m - l).abs() <= 1e-9 * l)
}

/// The relaxation of `problem`'s range `range` on the model lengths `lengths` (the nominal
/// first): the limits themselves at those lengths, the residual polygon around its circle and
/// the limits at the samples only (module docs). A horizon it cannot do, no plan holding the
/// range can.
pub(crate) fn relaxation(problem: &Problem, range: &Robust, lengths: &[f64]) -> Problem {
    with_lengths(problem, range, lengths, false)
}

/// The lengths the exchange method starts from: the nominal and the ends of `range`
/// (`problem`'s `[robust]`).
pub(crate) fn first_lengths(problem: &Problem, range: &Robust) -> Vec<f64> {
    let mut lengths = problem.model_lengths();
    for end in [range.rope_length_min, range.rope_length_max] {
        if !holds(&lengths, end) {
            lengths.push(end);
        }
    }
    lengths
}

/// `problem` with the range `range` and the LP's model lengths `lengths` (the nominal
/// first); `margin`: the planning LP's limits ([`MODEL_MARGIN`] below, the polygon inside the
/// residual circle), otherwise the relaxation's (the limits, the polygon around the circle).
pub(crate) fn with_lengths(
    problem: &Problem,
    range: &Robust,
    lengths: &[f64],
    margin: bool,
) -> Problem {
    let mut p = problem.clone();
    let robust = p.robust.insert(range.clone());
    robust.model_lengths = lengths[1..].to_vec();
    if margin {
        let inside = (std::f64::consts::PI / RESIDUAL_SIDES as f64).cos();
        robust.residual_swing *= inside * (1.0 - MODEL_MARGIN);
        p.limits.swing_angle *= 1.0 - MODEL_MARGIN;
    } else {
        // The check points' rows hold the swing below its limit, by their margin: the
        // relaxation holds the limits at the samples alone.
        p.planner.between_samples = false;
    }
    p
}

/// The report of a plan of `inputs` proven over `robust` (`check`) with the model lengths
/// `lengths`: its proof's bounds, the relaxation's lower bound and both plans' residuals.
fn report(
    (problem, robust): (&Problem, &Robust),
    backends: &[&dyn LpBackend],
    work: &Work,
    strategy: Strategy,
    (lengths, inputs, check): (&[f64], &[f64], &IntervalCheck),
) -> RobustReport {
    let relaxed = with_lengths(problem, robust, lengths, false);
    let oracle = HorizonOracle::new(&relaxed, backends, work);
    let (lower_bound_samples, lower_bound_proven) =
        match minimum_horizon(&relaxed, &oracle, strategy) {
            SearchOutcome::Found { certificate, .. } => (
                Some(certificate.samples),
                certificate.samples == 0
                    || certificate
                        .infeasibility
                        .as_ref()
                        .is_some_and(|i| i.farkas.proven),
            ),
            _ => (None, false),
        };
    let mut nominal = problem.clone();
    nominal.robust = None;
    let oracle = HorizonOracle::new(&nominal, backends, work);
    let nominal_inputs = match minimum_horizon(&nominal, &oracle, strategy) {
        SearchOutcome::Found { plan, .. } => Some(plan.inputs),
        _ => None,
    };
    let curve = robust.lengths(CURVE_POINTS);
    RobustReport {
        rope_length_min: robust.rope_length_min,
        rope_length_max: robust.rope_length_max,
        residual_swing_limit: robust.residual_swing,
        max_residual_swing: check.max_residual,
        max_swing: check.max_swing,
        model_lengths: lengths.to_vec(),
        lower_bound_samples,
        lower_bound_proven,
        evaluated_lengths: check.evaluated,
        residual: interval::residuals(problem, inputs, &curve),
        nominal_residual: nominal_inputs.map(|u| interval::residuals(problem, &u, &curve)),
        lengths: curve,
    }
}
