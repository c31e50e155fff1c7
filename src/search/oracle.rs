//! One question to the LP backend: "can the crane arrive in `N` samples?", with the answer
//! checked before the search may use it.

use super::Failure;
use crate::discretize::{zero_order_hold, DiscreteModel};
use crate::lp::certificate::{self, InfeasibilityCheck};
use crate::lp::formulation::{start_state, target_state};
use crate::lp::{HorizonLp, LpAnswer, LpBackend};
use crate::model::ContinuousModel;
use crate::problem::Problem;
use crate::verify::{verify, VerifiedPlan};

/// A checked answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    /// A plan that re-simulates within every limit.
    Feasible(Box<VerifiedPlan>),
    /// Infeasible, with the check of the solver's Farkas certificate.
    Infeasible(InfeasibilityCheck),
}

/// Builds, solves and checks feasibility LPs for one problem; records every solve.
pub struct HorizonOracle<'a> {
    problem: &'a Problem,
    backend: &'a dyn LpBackend,
    model: DiscreteModel,
    /// Every LP solved: `(N, whether the solver called it feasible)`.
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
            probes: Vec::new(),
        }
    }

    /// Whether the start is already the target at rest (`N* = 0`).
    pub fn start_is_target(&self) -> bool {
        start_state(self.problem) == target_state(self.problem)
    }

    /// Decides horizon `samples ≥ 1`; a plan that fails verification is an error.
    pub fn probe(&mut self, samples: usize) -> Result<Probe, Failure> {
        let lp = HorizonLp::build(self.problem, &self.model, samples);
        let answer = self.backend.solve(&lp.lp);
        self.probes
            .push((samples, matches!(answer, LpAnswer::Feasible(_))));
        let probe = match answer {
            LpAnswer::Feasible(z) => {
                let plan = verify(self.problem, lp.inputs(&z)).map_err(|e| {
                    let reason = format!(
                        "{} reported N = {samples} feasible, but {e}",
                        self.backend.name()
                    );
                    (samples, reason)
                })?;
                Probe::Feasible(Box::new(plan))
            }
            LpAnswer::Infeasible(cert) => {
                let rebuilt = lp.rebuild_certificate(&cert);
                let check = certificate::check(&lp.lp, &lp.variable_bounds, &rebuilt);
                Probe::Infeasible(if check.proven {
                    check
                } else {
                    // The solver's own multipliers may still prove it where rebuilding lost
                    // accuracy; report the better of the two.
                    certificate::check(&lp.lp, &lp.variable_bounds, &cert)
                })
            }
            LpAnswer::Failed(reason) => return Err((samples, reason)),
        };
        Ok(probe)
    }
}
