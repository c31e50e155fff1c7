//! Search over the horizon: the least `N` whose feasibility LP has a solution (Algorithm 1).
//!
//! Feasibility is monotone in `N`: a plan that arrives in `N` samples arrives in `N + 1` by
//! holding the target at rest one more sample (`G q_f = q_f`, zero input). So the least
//! feasible `N*` is found by bracketing and bisection:
//!
//! 1. `lo = N_rb − 1` is infeasible, with `N_rb` the rigid-body bound ([`bounds`]);
//! 2. gallop up from `lo` in steps growing ×2 until an LP is feasible (`hi`), or the cap
//!    `max_duration / T` is infeasible (no plan);
//! 3. bisect `(lo, hi]` until `hi = lo + 1`;
//! 4. the result carries the certificate: `N* = hi` feasible (verified by re-simulation) and
//!    `N* − 1` infeasible by an LP whose Farkas certificate is checked ([`crate::lp::certificate`]).
//!    If `N* − 1` was only known infeasible from the bound, its LP is solved now.
//!
//! Every "feasible" answer is re-simulated and checked ([`crate::verify`]) before the search
//! uses it.

pub mod bounds;
mod oracle;

pub use oracle::{HorizonOracle, Infeasibility, Probe};

use crate::lp::LpBackend;
use crate::problem::Problem;
use crate::verify::{verify, VerifiedPlan};
use serde::Serialize;

/// The evidence that `samples` is the minimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Certificate {
    /// `N*`: the LP at this horizon is feasible and its plan verifies.
    pub samples: usize,
    /// Relative slack of every limit in the plan at `N*` (`−t*` of its margin LP, ≥ 0).
    pub limit_slack: f64,
    /// `N* − 1`, shown infeasible; `None` when `N* = 0`.
    pub infeasible_samples: Option<usize>,
    /// The evidence at `N* − 1`; `None` when `N* − 1 = 0` (zero samples cannot reach a
    /// target different from the start).
    pub infeasibility: Option<Infeasibility>,
}

/// How the search ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SearchOutcome {
    /// The minimum horizon and its inputs.
    Found {
        /// The evidence.
        certificate: Certificate,
        /// The verified plan at `N*`.
        plan: Box<VerifiedPlan>,
    },
    /// Nothing arrives within `max_samples`.
    NoPlan {
        /// The cap searched (samples).
        max_samples: usize,
        /// Whether the rigid-body bound alone already exceeds the cap (no LP needed).
        by_bound: bool,
    },
    /// A solver gave no answer, or a plan it returned failed verification.
    Failed {
        /// The horizon at which it happened.
        samples: usize,
        /// What went wrong.
        reason: String,
    },
}

/// The outcome with the LP work it took.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// How the search ended.
    pub outcome: SearchOutcome,
    /// Every LP solved, in order: `(N, feasible)`.
    pub probes: Vec<(usize, bool)>,
}

/// Finds the minimum horizon for a validated `problem` with `backend`.
pub fn minimum_horizon(problem: &Problem, backend: &dyn LpBackend) -> SearchResult {
    let mut oracle = HorizonOracle::new(problem, backend);
    let outcome = match search(problem, &mut oracle) {
        Ok(outcome) => outcome,
        Err((samples, reason)) => SearchOutcome::Failed { samples, reason },
    };
    SearchResult {
        outcome,
        probes: oracle.probes,
    }
}

type Failure = (usize, String);

fn search(problem: &Problem, oracle: &mut HorizonOracle) -> Result<SearchOutcome, Failure> {
    if oracle.start_is_target() {
        let certificate = Certificate {
            samples: 0,
            limit_slack: 0.0,
            infeasible_samples: None,
            infeasibility: None,
        };
        let plan = verify(problem, Vec::new()).map_err(|e| (0, e.to_string()))?;
        return Ok(SearchOutcome::Found {
            certificate,
            plan: Box::new(plan),
        });
    }
    let max_samples = problem.max_samples();
    let lower = bounds::lower_bound_samples(problem);
    if lower > max_samples {
        return Ok(SearchOutcome::NoPlan {
            max_samples,
            by_bound: true,
        });
    }
    // Invariant: `lo` infeasible (by the bound, by N = 0, or by `lo_check`), `hi` feasible.
    let mut lo = lower - 1;
    let mut lo_check: Option<Infeasibility> = None;
    let (mut hi, (mut plan, mut slack)) = match gallop(oracle, &mut lo, &mut lo_check, lower, max_samples)? {
        Some(found) => found,
        None => {
            return Ok(SearchOutcome::NoPlan {
                max_samples,
                by_bound: false,
            })
        }
    };
    loop {
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            match oracle.probe(mid)? {
                Probe::Feasible { plan: p, slack: s } => (hi, plan, slack) = (mid, p, s),
                Probe::Infeasible(check) => (lo, lo_check) = (mid, Some(check)),
            }
        }
        if lo == 0 || lo_check.is_some() {
            break;
        }
        match oracle.probe(lo)? {
            Probe::Infeasible(check) => {
                lo_check = Some(check);
                break;
            }
            // The bound said infeasible and the LP disagrees: trust neither, search below.
            Probe::Feasible { plan: p, slack: s } => (hi, plan, slack, lo) = (lo, p, s, 0),
        }
    }
    let certificate = Certificate {
        samples: hi,
        limit_slack: slack,
        infeasible_samples: Some(lo),
        infeasibility: lo_check,
    };
    Ok(SearchOutcome::Found { certificate, plan })
}

/// Steps up from `lo` by `max(1, lower/10)`, doubling, until a feasible horizon.
fn gallop(
    oracle: &mut HorizonOracle,
    lo: &mut usize,
    lo_check: &mut Option<Infeasibility>,
    lower: usize,
    max_samples: usize,
) -> Result<Option<(usize, (Box<VerifiedPlan>, f64))>, Failure> {
    let mut step = (lower / 10).max(1);
    loop {
        let candidate = (*lo + step).min(max_samples);
        match oracle.probe(candidate)? {
            Probe::Feasible { plan, slack } => return Ok(Some((candidate, (plan, slack)))),
            Probe::Infeasible(check) => {
                (*lo, *lo_check) = (candidate, Some(check));
                if candidate == max_samples {
                    return Ok(None);
                }
                step *= 2;
            }
        }
    }
}
