//! One question to the LP backends: "can the crane arrive in `N` samples?", with the answer
//! checked before the search may use it.

use super::failure::{Attempt, AttemptProblem, FailureCause, SearchFailure};
use super::work::{Purpose, Solve, Work};
use crate::crane::discretize::{zero_order_hold, DiscreteModel};
use crate::crane::hoisting::StageMaps;
use crate::crane::linear_model;
use crate::planner::lp::binding::Binding;
use crate::planner::lp::certificate::{self, InfeasibilityCheck};
use crate::planner::lp::dynamics_only;
use crate::planner::lp::formulation::Dynamics;
use crate::planner::lp::formulation::{start_state, target_state, SizeRule};
use crate::planner::lp::intersample::Intersample;
use crate::planner::lp::landing::land;
use crate::planner::lp::warm_start::{StageMultipliers, WarmStart};
use crate::planner::lp::{FarkasCertificate, HorizonLp, LpAnswer, LpBackend};
use crate::planner::verify::{verify, Verification, VerificationFailure, VerifiedPlan};
use crate::problem::Problem;
use serde::Serialize;
use std::borrow::Cow;
use std::time::Instant;

/// How precisely a probe's margin is needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    /// `t*` itself ([`LpBackend::solve`]).
    Margin,
    /// Its sign, with the evidence ([`LpBackend::solve_for_sign`]): the margin reported is
    /// then the slack of the plan returned, or a lower bound on the shortfall.
    Sign,
    /// `t*` to about a percent, with the evidence ([`LpBackend::solve_roughly`]): the
    /// margin reported is the slack of the plan returned, or a lower bound on the shortfall
    /// within that accuracy.
    Rough,
}

impl Precision {
    /// Whether an infeasible answer's margin is a lower bound on the shortfall, not `t*`.
    pub fn bounds_shortfall(self) -> bool {
        self != Precision::Margin
    }
}

/// A checked answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    /// A plan that re-simulates within every limit.
    Feasible {
        /// The verified plan.
        plan: Box<VerifiedPlan>,
        /// `−t*`: every limit holds with this relative slack to spare (≥ 0).
        slack: f64,
    },
    /// No plan at this horizon.
    Infeasible(Infeasibility),
}

/// The evidence that a horizon is infeasible.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Infeasibility {
    /// `t* > 0`: the relative relaxation of every limit that would make the horizon feasible
    /// (a lower bound on it when solved for the sign only); `None` when
    /// the start cannot reach the target in so few samples whatever the limits.
    pub limit_shortfall: Option<f64>,
    /// The independent check of the Farkas certificate.
    pub farkas: InfeasibilityCheck,
    /// Solved for the sign only, or to about a percent of the margin (a search step once a
    /// horizon is feasible): `limit_shortfall` is a lower bound.
    pub sign_only: bool,
    /// The certificate's multipliers by limit: which limits set the time
    /// ([`crate::planner::lp::binding`]); `None` when the dynamics alone are the reason.
    #[serde(skip)]
    pub binding: Option<Binding>,
    /// The proven certificate's multipliers in physical units, for a replan's warm start
    /// ([`crate::planner::lp::warm_start`]); `None` when no LP's certificate proved it.
    #[serde(skip)]
    pub multipliers: Option<StageMultipliers>,
}

/// Builds, solves and checks feasibility LPs for one problem.
///
/// A probe asks the backends in order. The first checked answer is the probe's: a plan that
/// passes verification, or an infeasibility whose certificate is proven. A backend that fails,
/// claims a plan that fails verification, or claims infeasibility without a proof passes the
/// question to the next one (an unproven infeasibility is kept, and is the answer when no
/// backend does better). Every solve counts against the [`Work`] budget.
pub struct HorizonOracle<'a> {
    problem: &'a Problem,
    backends: &'a [&'a dyn LpBackend],
    work: &'a Work<'a>,
    model: DiscreteModel,
    /// The maps of a hoisting rope, when the problem has `[[hoist]]` moves: made here, or
    /// a replan's ([`HorizonOracle::on_stages`]).
    stages: Option<Cow<'a, StageMaps>>,
    intersample: Option<Intersample>,
    size: SizeRule,
    /// A replan's candidate answers ([`HorizonOracle::with_warm_start`]).
    warm: Option<&'a WarmStart>,
}

/// A backend's answer, checked.
enum Checked {
    Feasible(Box<VerifiedPlan>, f64),
    Infeasible(Infeasibility),
    Unusable(AttemptProblem),
}

impl<'a> HorizonOracle<'a> {
    /// Discretizes the problem's model once for all probes (with hoisting, every interval
    /// while the rope moves).
    pub fn new(
        problem: &'a Problem,
        backends: &'a [&'a dyn LpBackend],
        work: &'a Work<'a>,
    ) -> Self {
        Self::on_stages(problem, backends, work, None)
    }

    /// [`HorizonOracle::new`] on the problem's stage maps `given` (what `StageMaps::of`
    /// would make, as a replan has them moved on); made here when `None` and the rope hoists.
    pub fn on_stages(
        problem: &'a Problem,
        backends: &'a [&'a dyn LpBackend],
        work: &'a Work<'a>,
        given: Option<&'a StageMaps>,
    ) -> Self {
        let continuous = linear_model(problem);
        let model = zero_order_hold(&continuous, problem.planner.sample_period);
        let stages = problem.hoists().then(|| match given {
            Some(maps) => Cow::Borrowed(maps),
            None => Cow::Owned(StageMaps::of(problem)),
        });
        let intersample = problem.planner.between_samples.then(|| match &stages {
            Some(maps) => Intersample::hoisting(problem, maps),
            None => Intersample::new(problem, &continuous),
        });
        HorizonOracle {
            problem,
            backends,
            work,
            size: SizeRule::of(problem, &model, intersample.as_ref()),
            stages,
            model,
            intersample,
            warm: None,
        }
    }

    /// Tries `warm`'s candidates first where they apply: its plan at its own horizon, its
    /// certificate at the one below, each checked as a backend's answer would be
    /// ([`crate::planner::lp::warm_start`]), for a probe of the sign only.
    pub fn with_warm_start(mut self, warm: &'a WarmStart) -> Self {
        self.warm = Some(warm);
        self
    }

    /// The maps of the dynamics rows.
    fn dynamics(&self) -> Dynamics<'_> {
        match &self.stages {
            Some(maps) => Dynamics::Staged(maps.as_ref()),
            None => Dynamics::Invariant(&self.model),
        }
    }

    /// The backends, in the order they are asked.
    pub fn backends(&self) -> &'a [&'a dyn LpBackend] {
        self.backends
    }

    /// The work budget.
    pub fn work(&self) -> &'a Work<'a> {
        self.work
    }

    /// Sub-intervals per sample of the check points between samples
    /// (`planner.between_samples`), if any.
    pub fn subintervals(&self) -> Option<usize> {
        self.intersample.as_ref().map(|checks| checks.subintervals)
    }

    /// Whether the start is already the target at rest (`N* = 0`).
    pub fn start_is_target(&self) -> bool {
        start_state(self.problem) == target_state(self.problem)
    }

    /// Decides horizon `samples ≥ 1`.
    pub fn probe(&self, samples: usize, precision: Precision) -> Result<Probe, SearchFailure> {
        let fail = |cause| SearchFailure { samples, cause };
        let lp = self.build(samples)?;
        let mut attempts = Vec::new();
        let mut unproven = None;
        // The dynamics alone decide only when every component of q_N is held.
        if samples <= lp.state_dim && lp.layout.free_at_arrival().is_empty() {
            if let Some(decided) = self.dynamics_only(&lp)? {
                return Ok(decided);
            }
        }
        if let (Some(warm), Precision::Sign) = (self.warm, precision) {
            if let Some(decided) = self.warm_answer(&lp, warm)? {
                return Ok(decided);
            }
        }
        let size = lp.lp.nonzeros();
        for (position, &backend) in self.backends.iter().enumerate() {
            if !self
                .work
                .admit(position, backend, size, &mut attempts)
                .map_err(fail)?
            {
                continue;
            }
            let started = Instant::now();
            let context = self.work.context();
            let answer = match precision {
                Precision::Margin => backend.solve(&lp.lp, &context),
                Precision::Sign => backend.solve_for_sign(&lp.lp, &context),
                Precision::Rough => backend.solve_roughly(&lp.lp, &context),
            };
            let margin = match &answer {
                LpAnswer::Margin { margin, .. } => Some(*margin),
                _ => None,
            };
            let checked = self.check(&lp, answer, precision);
            let feasible = match &checked {
                Checked::Feasible(..) => Some(true),
                Checked::Infeasible(_) => Some(false),
                Checked::Unusable(_) => None,
            };
            let solve = Solve {
                samples,
                purpose: Purpose::Search,
                backend: backend.name(),
                feasible,
                sign_only: precision == Precision::Sign,
            };
            let problem = match &checked {
                Checked::Unusable(AttemptProblem::Failed(why)) => Some(why.to_string()),
                Checked::Unusable(AttemptProblem::Unverified(why)) => Some(why.to_string()),
                _ => None,
            };
            self.work.record(solve, margin, problem, started.elapsed());
            match checked {
                Checked::Feasible(plan, slack) => return Ok(Probe::Feasible { plan, slack }),
                Checked::Infeasible(evidence) if evidence.farkas.proven => {
                    return Ok(Probe::Infeasible(evidence))
                }
                Checked::Infeasible(evidence) => {
                    unproven.get_or_insert(evidence);
                }
                Checked::Unusable(problem) => attempts.push(Attempt {
                    backend: backend.name(),
                    problem,
                }),
            }
        }
        match unproven {
            Some(evidence) => Ok(Probe::Infeasible(evidence)),
            None => Err(fail(FailureCause::Unanswered(attempts))),
        }
    }

    /// No more samples than states, where the dynamics alone decide
    /// ([`crate::planner::lp::dynamics_only`]): fewer, the proven infeasibility of a target
    /// they cannot reach; as many, the one point they allow, checked as any backend's answer
    /// (verified, or its certificate proven). `None` leaves the horizon to the backends.
    fn dynamics_only(&self, lp: &HorizonLp) -> Result<Option<Probe>, SearchFailure> {
        self.decide_without_lp(lp, dynamics_only::NAME, false, || {
            if lp.horizon < lp.state_dim {
                return (unreachable(lp).map(Probe::Infeasible), None);
            }
            let Some(answer) = dynamics_only::fixed(&lp.lp) else {
                return (None, None);
            };
            let margin = match &answer {
                LpAnswer::Margin { margin, .. } => Some(*margin),
                _ => None,
            };
            let decided = match self.check(lp, answer, Precision::Margin) {
                Checked::Feasible(plan, slack) => Some(Probe::Feasible { plan, slack }),
                Checked::Infeasible(evidence) if evidence.farkas.proven => {
                    Some(Probe::Infeasible(evidence))
                }
                _ => None,
            };
            (decided, margin)
        })
    }

    /// `warm`'s candidate for `lp`'s horizon, checked: its plan landed and verified, or its
    /// certificate rebuilt and proven; `None` when it has none for this horizon or the
    /// candidate does not check (the backends are asked then).
    fn warm_answer(
        &self,
        lp: &HorizonLp,
        warm: &WarmStart,
    ) -> Result<Option<Probe>, SearchFailure> {
        let plan = warm.inputs.len() == lp.horizon;
        let multipliers = warm
            .multipliers
            .as_ref()
            .filter(|m| m.horizon() == lp.horizon);
        if !plan && multipliers.is_none() {
            return Ok(None);
        }
        self.decide_without_lp(lp, WARM_START, true, || {
            // The moved plan must be this LP's plan, as a solver's is: within its rows (the
            // limits tightened between samples), not only within the limits themselves, or
            // a horizon whose LP is proven infeasible would be taken as feasible.
            let decided = if plan {
                self.land_and_verify(lp, warm.inputs.clone())
                    .ok()
                    .filter(|plan| {
                        let start = start_state(self.problem);
                        lp.margin_at(self.dynamics(), &start, &plan.inputs) <= 0.0
                    })
                    .map(|plan| Probe::Feasible {
                        slack: limit_slack(self.problem, &plan.verification),
                        plan: Box::new(plan),
                    })
            } else {
                multipliers
                    .and_then(|m| m.certificate_for(lp))
                    .map(|candidate| lp.rebuild_certificate(&candidate))
                    .and_then(|cert| {
                        let farkas = certificate::check(&lp.lp, &lp.variable_bounds, &cert);
                        farkas.proven.then(|| {
                            Probe::Infeasible(Infeasibility {
                                limit_shortfall: Some(shortfall_bound(lp, &cert, &farkas)),
                                farkas,
                                sign_only: true,
                                binding: lp.binding(&cert.y_le, self.problem.planner.sample_period),
                                multipliers: Some(StageMultipliers::of(lp, &cert)),
                            })
                        })
                    })
            };
            (decided, None)
        })
    }

    /// A horizon decided without asking a backend (by `backend`, e.g. the dynamics alone):
    /// `decide` gives the answer, if any, and its margin; it counts as one solve of the
    /// budget and is recorded like a backend's.
    fn decide_without_lp(
        &self,
        lp: &HorizonLp,
        backend: &'static str,
        sign_only: bool,
        decide: impl FnOnce() -> (Option<Probe>, Option<f64>),
    ) -> Result<Option<Probe>, SearchFailure> {
        let samples = lp.horizon;
        self.work
            .spend()
            .map_err(|cause| SearchFailure { samples, cause })?;
        let started = Instant::now();
        let (decided, margin) = decide();
        let solve = Solve {
            samples,
            purpose: Purpose::Search,
            backend,
            feasible: decided
                .as_ref()
                .map(|probe| matches!(probe, Probe::Feasible { .. })),
            sign_only,
        };
        self.work.record(solve, margin, None, started.elapsed());
        Ok(decided)
    }

    /// Decides two horizons at once, the second on another thread (the LPs are
    /// independent); the results in the same order.
    pub fn probe_pair(
        &self,
        (first, second): (usize, usize),
        precision: Precision,
    ) -> [Result<Probe, SearchFailure>; 2] {
        std::thread::scope(|scope| {
            let other = scope.spawn(move || self.probe(second, precision));
            let here = self.probe(first, precision);
            let there = other.join().unwrap_or_else(|_| {
                Err(SearchFailure {
                    samples: second,
                    cause: FailureCause::Unanswered(Vec::new()),
                })
            });
            [here, there]
        })
    }

    /// The margin `t*` of horizon `samples` from the first backend, unchecked (for the
    /// calibration of the secant search); `None` when it gives none.
    pub fn margin(&self, samples: usize) -> Result<Option<f64>, SearchFailure> {
        let Some(&backend) = self.backends.first() else {
            return Ok(None);
        };
        let lp = self.build(samples)?;
        self.work
            .spend()
            .map_err(|cause| SearchFailure { samples, cause })?;
        let started = Instant::now();
        let answer = backend.solve(&lp.lp, &self.work.context());
        let (margin, problem) = match answer {
            LpAnswer::Margin { margin, .. } => (Some(margin), None),
            LpAnswer::Failed(why) => (None, Some(why.to_string())),
            LpAnswer::Infeasible(_) => (None, None),
        };
        let solve = Solve {
            samples,
            purpose: Purpose::Calibration,
            backend: backend.name(),
            feasible: margin.map(|t| t <= 0.0),
            sign_only: false,
        };
        self.work.record(solve, margin, problem, started.elapsed());
        Ok(margin)
    }

    /// The LP of horizon `samples`, unless it would pass the plan's size limit.
    fn build(&self, samples: usize) -> Result<HorizonLp, SearchFailure> {
        self.work
            .may_build(self.size.size(samples))
            .map_err(|cause| SearchFailure { samples, cause })?;
        Ok(HorizonLp::build_with(
            self.problem,
            self.dynamics(),
            samples,
            self.intersample.as_ref(),
        ))
    }

    /// `inputs` for `lp`'s horizon landed exactly on the target
    /// ([`crate::planner::lp::landing`]) and re-simulated.
    fn land_and_verify(
        &self,
        lp: &HorizonLp,
        mut inputs: Vec<f64>,
    ) -> Result<VerifiedPlan, VerificationFailure> {
        land(
            self.dynamics(),
            &start_state(self.problem),
            &target_state(self.problem),
            &lp.state_scale,
            lp.input_scale,
            &mut inputs,
            lp.layout.free_at_arrival(),
        );
        verify(self.problem, inputs)
    }

    /// Checks `answer` for `lp`: a plan is landed exactly on the target
    /// ([`crate::planner::lp::landing`]) and re-simulated, a certificate checked.
    fn check(&self, lp: &HorizonLp, answer: LpAnswer, precision: Precision) -> Checked {
        let sign_only = precision.bounds_shortfall();
        match answer {
            LpAnswer::Margin { margin, z, .. } if margin <= 0.0 => {
                match self.land_and_verify(lp, lp.inputs(&z)) {
                    Ok(plan) => Checked::Feasible(Box::new(plan), -margin),
                    Err(why) => Checked::Unusable(AttemptProblem::Unverified(why)),
                }
            }
            LpAnswer::Margin { margin, dual, .. } => {
                let (farkas, multipliers) = best_check(lp, &dual);
                Checked::Infeasible(Infeasibility {
                    limit_shortfall: Some(margin),
                    farkas,
                    sign_only,
                    binding: lp.binding(&dual.y_le, self.problem.planner.sample_period),
                    multipliers,
                })
            }
            LpAnswer::Infeasible(cert) => {
                let (farkas, multipliers) = best_check(lp, &cert);
                Checked::Infeasible(Infeasibility {
                    limit_shortfall: None,
                    farkas,
                    sign_only: false,
                    binding: lp.binding(&cert.y_le, self.problem.planner.sample_period),
                    multipliers,
                })
            }
            LpAnswer::Failed(why) => Checked::Unusable(AttemptProblem::Failed(why)),
        }
    }
}

/// The proven infeasibility of a horizon of fewer samples than states whose dynamics alone
/// cannot reach the target ([`crate::planner::lp::dynamics_only::certificate`]); `None` when
/// they can, or it is not proven.
pub(crate) fn unreachable(lp: &HorizonLp) -> Option<Infeasibility> {
    dynamics_only::certificate(&lp.lp)
        .map(|cert| best_check(lp, &cert).0)
        .filter(|check| check.proven)
        .map(|farkas| Infeasibility {
            limit_shortfall: None,
            farkas,
            sign_only: false,
            binding: None,
            multipliers: None,
        })
}

/// The name a warm start's answers are recorded under ([`crate::planner::lp::warm_start`]).
pub const WARM_START: &str = "warm-start";

/// Checks the rebuilt certificate, and the solver's own where rebuilding did not prove it;
/// with the proven one's multipliers in physical units.
fn best_check(
    lp: &HorizonLp,
    cert: &FarkasCertificate,
) -> (InfeasibilityCheck, Option<StageMultipliers>) {
    let rebuilt_cert = lp.rebuild_certificate(cert);
    let rebuilt = certificate::check(&lp.lp, &lp.variable_bounds, &rebuilt_cert);
    if rebuilt.proven {
        return (rebuilt, Some(StageMultipliers::of(lp, &rebuilt_cert)));
    }
    let own = certificate::check(&lp.lp, &lp.variable_bounds, cert);
    (own, own.proven.then(|| StageMultipliers::of(lp, cert)))
}

/// The least relaxation `t` of the margin LP that a proven certificate `cert` of `lp`
/// allows: any `z` with `A z ≤ b + w t` gives `0 ≤ yᵀ(b + w t) + R` (`R` the check's
/// residual term), so `t ≥ (−yᵀb − R) / wᵀy_le > 0`.
fn shortfall_bound(lp: &HorizonLp, cert: &FarkasCertificate, check: &InfeasibilityCheck) -> f64 {
    let weighted: f64 = cert
        .y_le
        .iter()
        .zip(&lp.lp.relaxation_weights)
        .map(|(y, w)| y.max(0.0) * w)
        .sum();
    match weighted > 0.0 {
        true => ((-check.farkas_value - check.residual_term) / weighted).max(0.0),
        false => 0.0,
    }
}

/// The relative slack of the tightest limit in a verified plan: `1 − max(value / limit)`
/// over the swing, velocity and input (continuous maxima where the limits hold between
/// samples), at least 0.
fn limit_slack(problem: &Problem, v: &Verification) -> f64 {
    let l = &problem.limits;
    let (swing, velocity) = match problem.planner.between_samples {
        true => (v.max_swing_continuous, v.max_velocity_continuous),
        false => (v.max_swing, v.max_velocity),
    };
    let input = match (v.max_jerk, l.jerk) {
        (Some(jerk), Some(limit)) => jerk / limit,
        _ => v.max_acceleration / l.acceleration,
    };
    let acceleration = match l.jerk {
        Some(_) => v.max_acceleration / l.acceleration,
        None => input,
    };
    let used = (swing / l.swing_angle)
        .max(velocity / l.velocity)
        .max(input)
        .max(acceleration);
    (1.0 - used).max(0.0)
}
