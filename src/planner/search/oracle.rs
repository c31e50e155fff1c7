//! One question to the LP backend: "can the crane arrive in `N` samples?", with the answer
//! checked before the search may use it.

use super::Failure;
use crate::crane::discretize::{zero_order_hold, DiscreteModel};
use crate::crane::model::ContinuousModel;
use crate::planner::lp::certificate::{self, InfeasibilityCheck};
use crate::planner::lp::formulation::Dynamics;
use crate::planner::lp::formulation::{start_state, target_state};
use crate::planner::lp::intersample::Intersample;
use crate::planner::lp::{FarkasCertificate, HorizonLp, LpAnswer, LpBackend};
use crate::planner::verify::{verify, VerifiedPlan};
use crate::problem::Problem;
use serde::Serialize;

/// How precisely a probe's margin is needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// `t*` itself ([`LpBackend::solve`]).
    Margin,
    /// Its sign, with the evidence ([`LpBackend::solve_for_sign`]): the margin reported is
    /// then the slack of the plan returned, or a lower bound on the shortfall.
    Sign,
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Infeasibility {
    /// `t* > 0`: the relative relaxation of every limit that would make the horizon feasible
    /// (a lower bound on it when solved for the sign only, [`Precision::Sign`]); `None` when
    /// the start cannot reach the target in so few samples whatever the limits.
    pub limit_shortfall: Option<f64>,
    /// The independent check of the Farkas certificate.
    pub farkas: InfeasibilityCheck,
}

/// Builds, solves and checks feasibility LPs for one problem; records every solve.
pub struct HorizonOracle<'a> {
    problem: &'a Problem,
    backend: &'a dyn LpBackend,
    model: DiscreteModel,
    intersample: Option<Intersample>,
    /// Every LP solved: `(N, feasible)`.
    pub probes: Vec<(usize, bool)>,
}

impl<'a> HorizonOracle<'a> {
    /// Discretizes the problem's model once for all probes.
    pub fn new(problem: &'a Problem, backend: &'a dyn LpBackend) -> Self {
        let continuous = ContinuousModel::crane(
            problem.model_kind(),
            problem.crane.rope_length,
            problem.crane.gravity,
        );
        HorizonOracle {
            problem,
            backend,
            model: zero_order_hold(&continuous, problem.planner.sample_period),
            intersample: problem
                .planner
                .between_samples
                .then(|| Intersample::new(problem, &continuous)),
            probes: Vec::new(),
        }
    }

    /// The LP backend.
    pub fn backend(&self) -> &'a dyn LpBackend {
        self.backend
    }

    /// Whether the start is already the target at rest (`N* = 0`).
    pub fn start_is_target(&self) -> bool {
        start_state(self.problem) == target_state(self.problem)
    }

    /// Decides horizon `samples ≥ 1`; a plan that fails verification is an error.
    pub fn probe(&mut self, samples: usize, precision: Precision) -> Result<Probe, Failure> {
        let (lp, answer) = self.solve(samples, precision);
        self.check(samples, &lp, answer)
    }

    /// Decides two horizons at once, the second on another thread (the LPs are
    /// independent); the results in the same order.
    pub fn probe_pair(
        &mut self,
        (first, second): (usize, usize),
        precision: Precision,
    ) -> [Result<Probe, Failure>; 2] {
        let this = &*self;
        let (a, b) = std::thread::scope(|scope| {
            let other = scope.spawn(move || this.solve(second, precision));
            let here = this.solve(first, precision);
            (here, other.join().expect("an LP solve does not panic"))
        });
        [self.check(first, &a.0, a.1), self.check(second, &b.0, b.1)]
    }

    /// Builds and solves the LP of horizon `samples`.
    pub(super) fn solve(&self, samples: usize, precision: Precision) -> (HorizonLp, LpAnswer) {
        let checks = self.intersample.as_ref();
        let lp = HorizonLp::build_with(
            self.problem,
            Dynamics::Invariant(&self.model),
            samples,
            checks,
        );
        let answer = match precision {
            Precision::Margin => self.backend.solve(&lp.lp),
            Precision::Sign => self.backend.solve_for_sign(&lp.lp),
        };
        (lp, answer)
    }

    /// Checks `answer` for `lp` and records the probe.
    fn check(
        &mut self,
        samples: usize,
        lp: &HorizonLp,
        answer: LpAnswer,
    ) -> Result<Probe, Failure> {
        let probe = match answer {
            LpAnswer::Margin { margin, z, .. } if margin <= 0.0 => {
                let plan = verify(self.problem, lp.inputs(&z)).map_err(|e| {
                    let reason = format!(
                        "{} reported N = {samples} feasible, but {e}",
                        self.backend.name()
                    );
                    (samples, reason)
                })?;
                Probe::Feasible {
                    plan: Box::new(plan),
                    slack: -margin,
                }
            }
            LpAnswer::Margin { margin, dual, .. } => Probe::Infeasible(Infeasibility {
                limit_shortfall: Some(margin),
                farkas: best_check(lp, &dual),
            }),
            LpAnswer::Infeasible(cert) => Probe::Infeasible(Infeasibility {
                limit_shortfall: None,
                farkas: best_check(lp, &cert),
            }),
            LpAnswer::Failed(reason) => return Err((samples, reason)),
        };
        self.probes
            .push((samples, matches!(probe, Probe::Feasible { .. })));
        Ok(probe)
    }
}

/// Checks the rebuilt certificate, and the solver's own where rebuilding did not prove it.
fn best_check(lp: &HorizonLp, cert: &FarkasCertificate) -> InfeasibilityCheck {
    let rebuilt = certificate::check(&lp.lp, &lp.variable_bounds, &lp.rebuild_certificate(cert));
    if rebuilt.proven {
        rebuilt
    } else {
        certificate::check(&lp.lp, &lp.variable_bounds, cert)
    }
}
