//! Nonlinear plans (`planner.model = "nonlinear"`): successive linearization of the
//! nonlinear crane (eq. 1) about the previous plan, each step a linear program.
//!
//! About a trajectory `(q̄_k, ū_k)` the nonlinear flow over one sample is, to first order,
//! `q_{k+1} = F(q̄_k, ū_k) + G_k (q_k − q̄_k) + H_k (u_k − ū_k)` ([`crate::crane::nonlinear::step_map`]), a
//! linear time-varying model. The limits are held between samples as in
//! [`crate::planner::lp::intersample`], with check points linearized the same way (the bound on `θ''`
//! that sizes their margin holds for the nonlinear pendulum too: `|sin θ| ≤ |θ|`,
//! `|cos θ| ≤ 1`; with hoisting the margin of [`Intersample::hoisting_margins`], whose rate
//! bound comes from the small-angle maps: there the step-by-step nonlinear verification is
//! what proves the limits between samples). The horizon LP with these maps ([`Dynamics::Varying`]) gives new
//! inputs, the nonlinear re-simulation of those inputs gives the next `q̄`, and so on until the
//! inputs change by less than [`CONVERGED_CHANGE`] of the input limit, or until a feasible
//! margin has settled (within [`SHORTFALL_SPREAD`]) and the inputs already pass
//! [`crate::planner::verify::verify_nonlinear`]. At the fixed point the
//! LP's dynamics are the nonlinear flow itself, so its limits and its arrival hold on the
//! nonlinear model; [`crate::planner::verify::verify_nonlinear`] checks that independently.
//!
//! The horizon starts at the small-angle minimum `N*`: up while the converged LP is
//! infeasible, down one sample at a time while it is feasible (never below the end of the last
//! hoist move). An infeasible horizon has
//! settled when its shortfall has: it no longer changes, or it cycles and could not close
//! before [`MAX_ITERATIONS`] at the rate it falls ([`SHORTFALL_WINDOW`]). The evidence for
//! `N − 1` is the last linearization's LP: a Farkas certificate about that linearization, not
//! a proof for the nonlinear problem. When the linearizations at `N − 1` do not settle (or
//! diverge) after `N` was feasible, the plan at `N` stands, verified, and the report says
//! that `N − 1` is undecided (`below_undecided`).
//!
//! The work is bounded: every linearization counts against the plan's LP budget
//! ([`crate::planner::settings::PlanSettings::max_lp_solves`]), a horizon gets at most
//! [`MAX_ITERATIONS`], and a linearization whose margin exceeds [`DIVERGED_MARGIN`] ends the
//! refinement ([`RefineFailure::Diverged`]): its plan has left the range where the
//! linearization describes the crane. So does a shortfall that does not fall while the
//! horizon grows by [`STALL_GROWTH`] ([`RefineFailure::Stalled`]).

use crate::crane::discretize::DiscreteModel;
use crate::crane::hoisting::StageMaps;
use crate::crane::model::ContinuousModel;
use crate::crane::nonlinear::{check_point_maps, step_map};
use crate::planner::lp::certificate;
use crate::planner::lp::formulation::{start_state, Dynamics, SizeRule};
use crate::planner::lp::intersample::Intersample;
use crate::planner::lp::{HorizonLp, LpAnswer, LpBackend};
use crate::planner::search::bounds::hoist_samples;
use crate::planner::search::{
    unreachable, Attempt, AttemptProblem, FailureCause, Infeasibility, Purpose, RefineFailure,
    SearchFailure, Solve, Work,
};
use crate::planner::settings::Event;
use crate::planner::verify::{verify_nonlinear, VerifiedPlan};
use crate::problem::{Problem, RopeProfile};
use serde::Serialize;
use std::time::Instant;

/// Convergence: the largest change of an input between iterations, relative to its limit
/// (feasible horizons), or of the margin between iterations, relative to itself (infeasible).
pub const CONVERGED_CHANGE: f64 = 1e-7;
/// Iterations allowed at one horizon.
pub const MAX_ITERATIONS: usize = 40;
/// Relative spread of successive positive shortfalls that counts as settled.
pub const SHORTFALL_SPREAD: f64 = 1e-2;
/// Positive shortfalls in a row after which one that cycles instead of settling is judged by
/// its trend: settled when, at the rate the least of them falls, they could not close before
/// [`MAX_ITERATIONS`].
pub const SHORTFALL_WINDOW: usize = 6;
/// First trust-region radius, relative to the input limit.
pub const TRUST_REGION: f64 = 0.1;
/// Linearizations one refinement may solve, over every horizon.
pub const MAX_LINEARIZATIONS: usize = 200;
/// The smallest trust-region radius, relative to the input limit, before a horizon is
/// given up as not settling.
pub const MIN_TRUST_REGION: f64 = 1e-6;
/// The growth of the horizon, as a fraction, over which an infeasible linearization's
/// shortfall must fall by [`SHORTFALL_SPREAD`] of itself; otherwise the refinement stops
/// ([`RefineFailure::Stalled`]).
pub const STALL_GROWTH: f64 = 0.25;
/// A linearization whose margin exceeds this has left the range where it means anything:
/// every limit would have to be ten times looser. The refinement gives up there.
pub const DIVERGED_MARGIN: f64 = 9.0;

/// What refining cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearReport {
    /// The small-angle plan's `N*`.
    pub linear_samples: usize,
    /// The nonlinear plan's arrival time minus the small-angle plan's (s).
    pub extra_time: f64,
    /// Linearizations solved, over every horizon tried.
    pub iterations: usize,
    /// Why `N − 1` has no evidence, when its linearizations neither settled nor gave one
    /// (they did not settle, or diverged): the plan at `N` stands, verified, but nothing says
    /// that `N − 1` cannot be done. `None`: `N − 1` was decided (or is below the hoist's end).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub below_undecided: Option<String>,
}

/// A refined plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// Its horizon.
    pub samples: usize,
    /// Relative slack of every limit at the converged linearization.
    pub slack: f64,
    /// The evidence at `samples − 1`, when it was tried.
    pub below: Option<Infeasibility>,
    /// The plan, verified on the nonlinear model.
    pub plan: VerifiedPlan,
    /// What it cost.
    pub report: NonlinearReport,
}

enum AtHorizon {
    Feasible { inputs: Vec<f64>, slack: f64 },
    Infeasible(Infeasibility),
}

/// The linearizations of one refinement: the problem, its check points, the backends and the
/// budget.
struct Linearizer<'a> {
    problem: &'a Problem,
    /// The problem's rope (still without hoisting), made once for every flow.
    rope: RopeProfile,
    model: &'a DiscreteModel,
    checks: Intersample,
    size: SizeRule,
    backends: &'a [&'a dyn LpBackend],
    work: &'a Work<'a>,
    iterations: usize,
}

/// Refines the small-angle plan (`linear_inputs`, `N*` samples) on the nonlinear crane.
///
/// The horizon moves from `N*`: up while the converged linearization is infeasible (by
/// `max(1, ⌈N t*/4⌉)` samples, a quarter of what scaling the motion's time by `1 + t*` would
/// take), then down one sample at a time while it is feasible.
pub fn refine(
    problem: &Problem,
    model: &DiscreteModel,
    backends: &[&dyn LpBackend],
    work: &Work,
    linear_inputs: &[f64],
) -> Result<Refined, SearchFailure> {
    let linear_samples = linear_inputs.len();
    let checks = match problem.hoists() {
        // The linear maps' rate bound stands in for the nonlinear crane's (the plan is
        // verified on eq. 1 step by step, which is the proof).
        true => Intersample::hoisting_margins(problem, &StageMaps::of(problem)),
        false => {
            let continuous = ContinuousModel::crane(
                problem.model_kind(),
                problem.crane.rope_length,
                problem.crane.gravity,
            );
            Intersample::new(problem, &continuous)
        }
    };
    let mut lin = Linearizer {
        problem,
        rope: problem.rope_profile(),
        model,
        size: SizeRule::of(problem, model, Some(&checks)),
        checks,
        backends,
        work,
        iterations: 0,
    };
    let max_samples = problem.max_samples();
    let mut n = linear_samples;
    let mut inputs = linear_inputs.to_vec();
    let mut below = None;
    let mut below_undecided = None;
    // The horizon and shortfall where the shortfall last fell.
    let mut progress: Option<(usize, f64)> = None;
    let (inputs, slack) = loop {
        match lin.converge(inputs.clone())? {
            AtHorizon::Feasible { inputs: u, slack } => {
                // Below the end of the last hoist move no horizon is a plan, by the rule.
                if below.is_some() || n == 1 || n <= hoist_samples(problem) {
                    break (u, slack);
                }
                match lin.converge(u[..n - 1].to_vec()) {
                    Ok(AtHorizon::Feasible {
                        inputs: shorter, ..
                    }) => {
                        (n, inputs) = (n - 1, shorter);
                    }
                    Ok(AtHorizon::Infeasible(evidence)) => {
                        below = Some(evidence);
                        break (u, slack);
                    }
                    // `N − 1` that does not settle leaves `N`'s plan standing, undecided below.
                    Err(SearchFailure {
                        cause:
                            FailureCause::Refinement(
                                why @ (RefineFailure::NotSettled { .. }
                                | RefineFailure::Diverged { .. }),
                            ),
                        ..
                    }) => {
                        below_undecided = Some(why.to_string());
                        break (u, slack);
                    }
                    Err(failure) => return Err(failure),
                }
            }
            AtHorizon::Infeasible(evidence) => {
                if n >= max_samples {
                    return Err(SearchFailure {
                        samples: n,
                        cause: FailureCause::Refinement(RefineFailure::Cap { max_samples }),
                    });
                }
                let shortfall = evidence.limit_shortfall.unwrap_or(0.0).max(0.0);
                match progress {
                    Some((from, before)) if shortfall > (1.0 - SHORTFALL_SPREAD) * before => {
                        if n as f64 >= (1.0 + STALL_GROWTH) * from as f64 && n >= from + 4 {
                            return Err(SearchFailure {
                                samples: n,
                                cause: FailureCause::Refinement(RefineFailure::Stalled {
                                    from,
                                    to: n,
                                    shortfall,
                                }),
                            });
                        }
                    }
                    _ => progress = Some((n, shortfall)),
                }
                let step = ((n as f64 * shortfall / 4.0).ceil() as usize).max(1);
                let next = (n + step).min(max_samples);
                below = (next == n + 1).then_some(evidence);
                inputs.resize(next, 0.0);
                n = next;
            }
        }
    };
    let plan = verify_nonlinear(problem, inputs).map_err(|e| SearchFailure {
        samples: n,
        cause: FailureCause::Refinement(RefineFailure::Unverified(e)),
    })?;
    let t = problem.planner.sample_period;
    Ok(Refined {
        samples: n,
        slack,
        below,
        plan,
        report: NonlinearReport {
            linear_samples,
            extra_time: (n as f64 - linear_samples as f64) * t,
            iterations: lin.iterations,
            below_undecided,
        },
    })
}

impl Linearizer<'_> {
    /// The LP of the linearization about `inputs` (simulated on eq. 1 from the start), with
    /// the trust region `|u − inputs| ≤ radius` when given; unless it would pass the plan's
    /// size limit.
    fn linearized_lp(
        &self,
        inputs: &[f64],
        radius: Option<f64>,
    ) -> Result<HorizonLp, SearchFailure> {
        let (problem, checks) = (self.problem, &self.checks);
        let n = inputs.len();
        // Two rows of one nonzero per input for the trust region.
        let trust_region = if radius.is_some() { 2 * n } else { 0 };
        self.work
            .may_build(self.size.size(n) + trust_region)
            .map_err(|cause| SearchFailure { samples: n, cause })?;
        let mut q = start_state(problem);
        let mut steps = Vec::with_capacity(n);
        let mut points = Vec::with_capacity(n);
        for (k, &u) in inputs.iter().enumerate() {
            let map = step_map(problem, &self.rope, k, &q, u);
            let subintervals = checks.subintervals;
            points.push(check_point_maps(
                problem,
                &self.rope,
                k,
                &q,
                u,
                subintervals,
            ));
            // At the linearization point the map is the flow itself (its constant makes it so).
            q = map.apply(&q, u);
            steps.push(map);
        }
        let dynamics = Dynamics::Varying {
            model: self.model,
            steps: &steps,
        };
        let mut lp = HorizonLp::build_with(problem, dynamics, n, Some(checks));
        lp.add_varying_intersample_rows(problem, checks, &points);
        if let Some(r) = radius {
            lp.add_trust_region(inputs, r);
        }
        Ok(lp)
    }

    /// Solves `lp` with the backends in order until one answers.
    fn solve(&mut self, lp: &HorizonLp) -> Result<LpAnswer, SearchFailure> {
        let samples = lp.horizon;
        let mut attempts = Vec::new();
        let size = lp.lp.nonzeros();
        for (position, &backend) in self.backends.iter().enumerate() {
            let admitted = self.work.admit(position, backend, size, &mut attempts);
            if !admitted.map_err(|cause| SearchFailure { samples, cause })? {
                continue;
            }
            let started = Instant::now();
            let answer = backend.solve(&lp.lp, &self.work.context());
            let (feasible, margin, problem) = match &answer {
                LpAnswer::Margin { margin, .. } => (Some(*margin <= 0.0), Some(*margin), None),
                LpAnswer::Infeasible(_) => (Some(false), None, None),
                LpAnswer::Failed(why) => (None, None, Some(why.to_string())),
            };
            let solve = Solve {
                samples,
                purpose: Purpose::Refinement,
                backend: backend.name(),
                feasible,
                sign_only: false,
            };
            self.work.record(solve, margin, problem, started.elapsed());
            match answer {
                LpAnswer::Failed(why) => attempts.push(Attempt {
                    backend: backend.name(),
                    problem: AttemptProblem::Failed(why),
                }),
                answer => return Ok(answer),
            }
        }
        Err(SearchFailure {
            samples,
            cause: FailureCause::Unanswered(attempts),
        })
    }

    /// Iterates the linearization at the horizon `inputs.len()` until the inputs settle.
    fn converge(&mut self, mut inputs: Vec<f64>) -> Result<AtHorizon, SearchFailure> {
        let n = inputs.len();
        let u_max = self.problem.input_limit();
        let mut shortfalls = Shortfalls::default();
        let mut previous_feasible = f64::NAN;
        // Once a linearization is feasible, a feasible optimum need not be unique in the
        // inputs, and the iterates may jump between optima: a trust region
        // `|u − ū| ≤ radius`, halved at every iteration, then makes them settle.
        let mut radius: Option<f64> = None;
        // The linearization point of the last feasible LP: a trust-region LP that comes out
        // infeasible rejects the step that led away from it.
        let mut anchor: Option<Vec<f64>> = None;
        for iteration in 1..=MAX_ITERATIONS {
            self.iterations += 1;
            if self.iterations > MAX_LINEARIZATIONS {
                return Err(SearchFailure {
                    samples: n,
                    cause: FailureCause::Refinement(RefineFailure::Budget {
                        linearizations: MAX_LINEARIZATIONS,
                    }),
                });
            }
            let lp = self.linearized_lp(&inputs, radius)?;
            if n < lp.state_dim {
                // Fewer samples than states: the linearization's dynamics alone may not reach
                // the target, which an interior-point solver reports as a diverging margin.
                if let Some(evidence) = unreachable(&lp) {
                    return Ok(AtHorizon::Infeasible(evidence));
                }
            }
            let answer = self.solve(&lp)?;
            let refuted = match &answer {
                LpAnswer::Infeasible(_) => true,
                LpAnswer::Margin { margin, .. } => *margin > 0.0,
                LpAnswer::Failed(_) => false,
            };
            if let (true, Some(r), Some(a)) = (refuted, radius, &anchor) {
                // Within the trust region about the new point the target is out of reach:
                // the step there was too long. Take a shorter one from the anchor instead.
                if r / 4.0 < MIN_TRUST_REGION * u_max {
                    return Err(SearchFailure {
                        samples: n,
                        cause: FailureCause::Refinement(RefineFailure::NotSettled {
                            samples: n,
                            iterations: self.iterations,
                        }),
                    });
                }
                inputs = a.clone();
                radius = Some(r / 4.0);
                continue;
            }
            let (margin, z, dual) = match answer {
                LpAnswer::Margin { margin, z, dual } => (margin, z, dual),
                LpAnswer::Infeasible(cert) => {
                    let check = certificate::check(&lp.lp, &lp.variable_bounds, &cert);
                    return Ok(AtHorizon::Infeasible(Infeasibility {
                        limit_shortfall: None,
                        farkas: check,
                        sign_only: false,
                        binding: lp.binding(&cert.y_le, self.problem.planner.sample_period),
                        multipliers: None,
                    }));
                }
                LpAnswer::Failed(why) => {
                    // `solve` passes failures to the next backend; none is left.
                    return Err(SearchFailure {
                        samples: n,
                        cause: FailureCause::Unanswered(vec![Attempt {
                            backend: "none",
                            problem: AttemptProblem::Failed(why),
                        }]),
                    });
                }
            };
            let sensible = margin <= DIVERGED_MARGIN;
            if !sensible {
                return Err(SearchFailure {
                    samples: n,
                    cause: FailureCause::Refinement(RefineFailure::Diverged { samples: n, margin }),
                });
            }
            let next = lp.inputs(&z);
            let lp_point = inputs.clone();
            let change = next
                .iter()
                .zip(&inputs)
                .map(|(a, b)| (a - b).abs() / u_max)
                .fold(0.0, f64::max);
            self.work.settings().notify(&Event::Linearization {
                samples: n,
                margin,
                change,
            });
            inputs = next;
            // An infeasible horizon's optimum is not unique in the inputs (any that reach the
            // least shortfall will do), so there the margin settling is what counts.
            shortfalls.push(margin);
            // A feasible margin that has settled while the inputs still move (the trust
            // region halving between optima, an iteration a second on long horizons) ends
            // the iteration as soon as the inputs pass the nonlinear verification.
            let feasible_settled = margin < 0.0
                && previous_feasible < 0.0
                && (margin - previous_feasible).abs() <= SHORTFALL_SPREAD * margin.abs();
            previous_feasible = if margin < 0.0 { margin } else { f64::NAN };
            let converged = change < CONVERGED_CHANGE
                || (feasible_settled && verify_nonlinear(self.problem, inputs.clone()).is_ok());
            if converged && margin <= 0.0 {
                return Ok(AtHorizon::Feasible {
                    inputs,
                    slack: -margin,
                });
            }
            if margin <= 0.0 {
                radius = Some(radius.map_or(TRUST_REGION * u_max, |r| r / 2.0));
                anchor = Some(lp_point);
            }
            let settled = shortfalls.settled(MAX_ITERATIONS - iteration);
            if margin > 0.0 && (change < CONVERGED_CHANGE || settled) {
                let rebuilt = lp.rebuild_certificate(&dual);
                let farkas = certificate::check(&lp.lp, &lp.variable_bounds, &rebuilt);
                return Ok(AtHorizon::Infeasible(Infeasibility {
                    limit_shortfall: Some(margin),
                    farkas,
                    sign_only: false,
                    binding: lp.binding(&dual.y_le, self.problem.planner.sample_period),
                    multipliers: None,
                }));
            }
        }
        Err(SearchFailure {
            samples: n,
            cause: FailureCause::Refinement(RefineFailure::NotSettled {
                samples: n,
                iterations: MAX_ITERATIONS,
            }),
        })
    }
}

/// The positive shortfalls (margins) of the successive linearizations at one infeasible
/// horizon, since the last feasible one.
#[derive(Debug, Default)]
struct Shortfalls(Vec<f64>);

impl Shortfalls {
    /// Records a linearization's margin; a feasible one (`≤ 0`) starts the run again.
    fn push(&mut self, margin: f64) {
        if margin > 0.0 {
            self.0.push(margin);
        } else {
            self.0.clear();
        }
    }

    /// Whether the shortfall has settled, with `iterations_left` at this horizon:
    ///
    /// - the last three are within [`SHORTFALL_SPREAD`] of each other, one to the next (the
    ///   linearization points alternate between optima, the shortfall with them, by a little);
    /// - or, when the points cycle and the shortfall with them by more, the last
    ///   [`SHORTFALL_WINDOW`] cannot close within the iterations left: with `s₁` the least of
    ///   the window's first half, `s₂` of its second half (`h` each), the fall per iteration
    ///   `d = max(0, s₁ − s₂) / h` keeps `d · iterations_left < s₂`. Past that the horizon
    ///   would end at [`MAX_ITERATIONS`] with the shortfall still positive.
    fn settled(&self, iterations_left: usize) -> bool {
        let s = &self.0;
        let close = |a: f64, b: f64| (a - b).abs() <= SHORTFALL_SPREAD * a;
        if s.len() >= 3 {
            let [a, b, c] = [s[s.len() - 3], s[s.len() - 2], s[s.len() - 1]];
            if close(b, a) && close(c, b) {
                return true;
            }
        }
        if s.len() < SHORTFALL_WINDOW {
            return false;
        }
        let window = &s[s.len() - SHORTFALL_WINDOW..];
        let (first, second) = window.split_at(SHORTFALL_WINDOW / 2);
        let least = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let (s1, s2) = (least(first), least(second));
        let fall = (s1 - s2).max(0.0) / second.len() as f64;
        fall * (iterations_left as f64) < s2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shortfalls(margins: &[f64]) -> Shortfalls {
        let mut s = Shortfalls::default();
        for &m in margins {
            s.push(m);
        }
        s
    }

    #[test]
    fn three_shortfalls_within_the_spread_settle() {
        assert!(shortfalls(&[3.0e-4, 3.01e-4, 3.005e-4]).settled(30));
        assert!(!shortfalls(&[3.0e-4, 3.1e-4, 3.005e-4]).settled(30));
        assert!(!shortfalls(&[3.01e-4, 3.005e-4]).settled(30));
    }

    /// The margins of a nonlinear soak case (seed 1, case 274) at its infeasible `N = 1245`:
    /// they cycle between 3.18e-4 and 3.51e-4 for 40 iterations, never three within 1 %.
    const CYCLING: [f64; 10] = [
        3.338e-4, 3.234e-4, 3.478e-4, 3.504e-4, 3.293e-4, 3.177e-4, 3.495e-4, 3.514e-4, 3.308e-4,
        3.182e-4,
    ];

    #[test]
    fn a_shortfall_that_cycles_about_a_level_settles_after_the_window() {
        assert!(!shortfalls(&CYCLING[..SHORTFALL_WINDOW - 1]).settled(35));
        assert!(shortfalls(&CYCLING[..SHORTFALL_WINDOW]).settled(34));
    }

    #[test]
    fn a_shortfall_falling_fast_enough_to_close_does_not_settle() {
        // 4 % of its first value per iteration: about 25 iterations to close.
        let falling: Vec<f64> = (0..SHORTFALL_WINDOW)
            .map(|k| 1e-3 * (1.0 - 0.04 * k as f64))
            .collect();
        assert!(!shortfalls(&falling).settled(34));
        // With only 5 iterations left it cannot close before the cap.
        assert!(shortfalls(&falling).settled(5));
    }

    #[test]
    fn a_feasible_linearization_starts_the_run_again() {
        let mut s = shortfalls(&CYCLING[..SHORTFALL_WINDOW - 1]);
        s.push(-1e-4);
        s.push(CYCLING[SHORTFALL_WINDOW - 1]);
        assert!(!s.settled(34));
    }
}
