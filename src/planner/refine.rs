//! Nonlinear plans (`planner.model = "nonlinear"`): successive linearization of the
//! nonlinear crane (eq. 1) about the previous plan, each step a linear program.
//!
//! About a trajectory `(q̄_k, ū_k)` the nonlinear flow over one sample is, to first order,
//! `q_{k+1} = F(q̄_k, ū_k) + G_k (q_k − q̄_k) + H_k (u_k − ū_k)` ([`crate::crane::nonlinear::step_map`]), a
//! linear time-varying model. The limits are held between samples as in
//! [`crate::planner::lp::intersample`], with check points linearized the same way (the bound on `θ''`
//! that sizes their margin holds for the nonlinear pendulum too: `|sin θ| ≤ |θ|`,
//! `|cos θ| ≤ 1`). The horizon LP with these maps ([`Dynamics::Varying`]) gives new
//! inputs, the nonlinear re-simulation of those inputs gives the next `q̄`, and so on until the
//! inputs change by less than [`CONVERGED_CHANGE`] of the input limit. At the fixed point the
//! LP's dynamics are the nonlinear flow itself, so its limits and its arrival hold on the
//! nonlinear model; [`crate::planner::verify::verify_nonlinear`] checks that independently.
//!
//! The horizon starts at the small-angle minimum `N*` and moves one sample at a time: up while
//! the converged LP is infeasible, down while it is feasible. The evidence for `N − 1` is the
//! converged linearization's LP: a Farkas certificate about that linearization, not a proof
//! for the nonlinear problem.

use crate::crane::discretize::DiscreteModel;
use crate::crane::model::ContinuousModel;
use crate::crane::nonlinear::{step_map, step_map_over};
use crate::planner::lp::certificate;
use crate::planner::lp::formulation::{start_state, Dynamics};
use crate::planner::lp::intersample::Intersample;
use crate::planner::lp::{HorizonLp, LpAnswer, LpBackend};
use crate::planner::search::Infeasibility;
use crate::planner::verify::{verify_nonlinear, VerifiedPlan};
use crate::problem::Problem;
use serde::Serialize;

/// Convergence: the largest change of an input between iterations, relative to its limit
/// (feasible horizons), or of the margin between iterations, relative to itself (infeasible).
pub const CONVERGED_CHANGE: f64 = 1e-7;
/// Iterations allowed at one horizon.
pub const MAX_ITERATIONS: usize = 40;
/// Relative spread of successive positive shortfalls that counts as settled.
pub const SHORTFALL_SPREAD: f64 = 1e-2;
/// First trust-region radius, relative to the input limit.
pub const TRUST_REGION: f64 = 0.1;

/// What refining cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NonlinearReport {
    /// The small-angle plan's `N*`.
    pub linear_samples: usize,
    /// The nonlinear plan's arrival time minus the small-angle plan's (s).
    pub extra_time: f64,
    /// Linearizations solved, over every horizon tried.
    pub iterations: usize,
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

/// Refines the small-angle plan (`linear_inputs`, `N*` samples) on the nonlinear crane.
pub fn refine(
    problem: &Problem,
    model: &DiscreteModel,
    backend: &dyn LpBackend,
    linear_inputs: &[f64],
) -> Result<Refined, String> {
    let linear_samples = linear_inputs.len();
    let mut iterations = 0;
    let continuous = ContinuousModel::crane(
        problem.model_kind(),
        problem.crane.rope_length,
        problem.crane.gravity,
    );
    let checks = Intersample::new(problem, &continuous);
    let mut solve =
        |inputs: Vec<f64>| converge(problem, model, &checks, backend, inputs, &mut iterations);
    let max_samples = problem.max_samples();
    let mut n = linear_samples;
    let mut inputs = linear_inputs.to_vec();
    let mut below = None;
    let (inputs, slack) = loop {
        match solve(inputs.clone())? {
            AtHorizon::Feasible { inputs: u, slack } => {
                if below.is_some() || n == 1 {
                    break (u, slack);
                }
                match solve(u[..n - 1].to_vec())? {
                    AtHorizon::Feasible {
                        inputs: shorter, ..
                    } => {
                        (n, inputs) = (n - 1, shorter);
                    }
                    AtHorizon::Infeasible(evidence) => {
                        below = Some(evidence);
                        break (u, slack);
                    }
                }
            }
            AtHorizon::Infeasible(evidence) => {
                if n >= max_samples {
                    return Err(format!(
                        "no nonlinear plan within planner.max_duration ({max_samples} samples)"
                    ));
                }
                below = Some(evidence);
                n += 1;
                inputs.push(0.0);
            }
        }
    };
    let plan = verify_nonlinear(problem, inputs).map_err(|e| e.to_string())?;
    let t = problem.planner.sample_period;
    Ok(Refined {
        samples: n,
        slack,
        below,
        plan,
        report: NonlinearReport {
            linear_samples,
            extra_time: (n as f64 - linear_samples as f64) * t,
            iterations,
        },
    })
}

/// Iterates the linearization at the horizon `inputs.len()` until the inputs settle.
fn converge(
    problem: &Problem,
    model: &DiscreteModel,
    checks: &Intersample,
    backend: &dyn LpBackend,
    mut inputs: Vec<f64>,
    iterations: &mut usize,
) -> Result<AtHorizon, String> {
    let n = inputs.len();
    let u_max = problem.input_limit();
    let mut previous_margin = f64::NAN;
    let mut positive_in_a_row = 0;
    // Once a linearization is feasible, a feasible optimum need not be unique in the inputs,
    // and the iterates may jump between optima: a trust region `|u − ū| ≤ radius`, halved at
    // every iteration, then makes them settle.
    let mut radius: Option<f64> = None;
    for _ in 0..MAX_ITERATIONS {
        *iterations += 1;
        let mut q = start_state(problem);
        let mut steps = Vec::with_capacity(n);
        let mut points = Vec::with_capacity(n);
        let h = problem.planner.sample_period / checks.subintervals as f64;
        for &u in &inputs {
            let map = step_map(problem, &q, u);
            points.push(
                (1..checks.subintervals)
                    .map(|i| step_map_over(problem, &q, u, i as f64 * h))
                    .collect::<Vec<_>>(),
            );
            // At the linearization point the map is the flow itself (its constant makes it so).
            q = map.apply(&q, u);
            steps.push(map);
        }
        let dynamics = Dynamics::Varying {
            model,
            steps: &steps,
        };
        let mut lp = HorizonLp::build_with(problem, dynamics, n, Some(checks));
        lp.add_varying_intersample_rows(problem, checks, &points);
        if let Some(r) = radius {
            lp.add_trust_region(&inputs, r);
        }
        let (margin, z, dual) = match backend.solve(&lp.lp) {
            LpAnswer::Margin { margin, z, dual } => (margin, z, dual),
            LpAnswer::Infeasible(cert) => {
                let check = certificate::check(&lp.lp, &lp.variable_bounds, &cert);
                return Ok(AtHorizon::Infeasible(Infeasibility {
                    limit_shortfall: None,
                    farkas: check,
                }));
            }
            LpAnswer::Failed(reason) => return Err(format!("N = {n}: {reason}")),
        };
        let next = lp.inputs(&z);
        let change = next
            .iter()
            .zip(&inputs)
            .map(|(a, b)| (a - b).abs() / u_max)
            .fold(0.0, f64::max);
        inputs = next;
        // An infeasible horizon's optimum is not unique in the inputs (any that reach the
        // least shortfall will do), so there the margin settling is what counts.
        // The linearization points may alternate between optima, and the shortfall with
        // them, by a little: three positive shortfalls in a row within [`SHORTFALL_SPREAD`]
        // of each other settle it.
        let margin_settled = margin > 0.0
            && previous_margin > 0.0
            && (margin - previous_margin).abs() <= SHORTFALL_SPREAD * margin;
        positive_in_a_row = if margin_settled {
            positive_in_a_row + 1
        } else {
            0
        };
        previous_margin = margin;
        if change < CONVERGED_CHANGE && margin <= 0.0 {
            return Ok(AtHorizon::Feasible {
                inputs,
                slack: -margin,
            });
        }
        if margin <= 0.0 {
            radius = Some(radius.map_or(TRUST_REGION * u_max, |r| r / 2.0));
        }
        if margin > 0.0 && (change < CONVERGED_CHANGE || positive_in_a_row >= 2) {
            let rebuilt = lp.rebuild_certificate(&dual);
            let farkas = certificate::check(&lp.lp, &lp.variable_bounds, &rebuilt);
            return Ok(AtHorizon::Infeasible(Infeasibility {
                limit_shortfall: Some(margin),
                farkas,
            }));
        }
    }
    Err(format!(
        "the linearization at N = {n} did not settle in {MAX_ITERATIONS} iterations"
    ))
}
