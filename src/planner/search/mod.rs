//! Search over the horizon: the least `N` whose feasibility LP has a solution (Algorithm 1).
//!
//! Feasibility is monotone in `N`: a plan that arrives in `N` samples arrives in `N + 1` by
//! holding the target at rest one more sample (`G q_f = q_f`, zero input; for a velocity
//! target `G q_f` differs from `q_f` only in the position, which is free). So the least
//! feasible `N*` is found by bracketing and bisection:
//!
//! 1. `lo = N_rb − 1` is infeasible, with `N_rb` the rigid-body bound ([`bounds`]);
//! 2. gallop up from `lo` in steps growing ×2 until an LP is feasible (`hi`), or the cap
//!    `max_duration / T` is infeasible (no plan);
//! 3. bisect `(lo, hi]` until `hi = lo + 1`;
//! 4. the result carries the certificate: `N* = hi` feasible (verified by re-simulation) and
//!    `N* − 1` infeasible by an LP whose Farkas certificate is checked ([`crate::planner::lp::certificate`]).
//!    If `N* − 1` was only known infeasible from the bound, its LP is solved now.
//!
//! With a horizon hint ([`crate::PlanSettings::horizon_hint`], a replanner's previous plan
//! shifted) the hint and the horizon below it are decided first, both for their sign; when
//! they bracket `N*` nothing else is solved. When both are feasible, or both infeasible, the
//! next two that way are decided as well (a replan's `N*` moves by a sample or two when the
//! crane is pushed off its plan), before the search goes on as usual.
//!
//! Every "feasible" answer is re-simulated and checked ([`crate::planner::verify`]) before the search
//! uses it.
//!
//! A horizon that no backend answers (each failed, or claimed a plan that did not verify) is
//! passed over while others can still narrow the bracket: the search goes on with the nearest
//! horizon not yet passed over, at most [`MAX_PASSED_OVER`] times and
//! [`MAX_PASSED_OVER_IN_A_ROW`] in a row. Only `N*` and `N* − 1`
//! must be decided, so this costs no certainty; a failure at `N* − 1` ends the search.
//!
//! [`Strategy::Bisection`] is exactly that. [`Strategy::Secant`] keeps the bracket and the
//! checks but picks each horizon from the margins seen so far (`search::secant`), and solves the
//! probes that are likely `N*` or `N* − 1` for the sign of their margin only, both at once on
//! two threads when the guess is sharp.

pub mod bounds;
pub mod failure;
mod oracle;
pub(crate) mod secant;
pub(crate) mod work;

pub use failure::{Attempt, AttemptProblem, FailureCause, RefineFailure, SearchFailure};
pub(crate) use oracle::unreachable;
pub(crate) use oracle::{HorizonOracle, Precision, Probe};
pub use oracle::{Infeasibility, WARM_START};
pub(crate) use work::Work;
pub use work::{Purpose, Solve};

use crate::planner::settings::Event;
use crate::planner::verify::{verify, VerifiedPlan};
use crate::problem::Problem;
use bounds::LowerBound;
use serde::Serialize;

/// Most horizons one search passes over when no backend answers them.
pub const MAX_PASSED_OVER: usize = 8;
/// Pairs of horizons a hint probes at most, the hint's and then the next one way
/// ([`crate::PlanSettings::horizon_hint`]).
pub const HINT_PAIRS: usize = 2;
/// Most horizons passed over in a row: where the backends fail on one horizon after another
/// (large LPs the interior-point method cannot solve, too large for the fallback), more
/// tries cost seconds each and do not help.
pub const MAX_PASSED_OVER_IN_A_ROW: usize = 2;

/// The evidence that `samples` is the minimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Certificate {
    /// `N*`: the LP at this horizon is feasible and its plan verifies.
    pub samples: usize,
    /// Relative slack of every limit in the plan at `N*` (`≥ 0`): `−t*` of its margin LP, or
    /// less when that LP was solved for its sign only.
    pub limit_slack: f64,
    /// `N* − 1`, shown infeasible; `None` when `N* = 0`.
    pub infeasible_samples: Option<usize>,
    /// The evidence at `N* − 1`; `None` when `N* − 1 = 0` (zero samples cannot reach a
    /// target different from the start) or when the last hoist move ends after `N* − 1`
    /// samples (`hoist_end_samples`).
    pub infeasibility: Option<Infeasibility>,
    /// With hoisting, the first sample at which the last hoist move has ended
    /// ([`bounds::hoist_samples`]): no horizon below it is a plan, by the problem's rule.
    pub hoist_end_samples: Option<usize>,
}

/// Why nothing arrives within the cap.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum NoPlanEvidence {
    /// A lower bound on `N*` beyond the cap: no LP needed ([`bounds`]).
    LowerBound(LowerBound),
    /// The LP at the cap is infeasible, with its checked certificate.
    AtCap(Infeasibility),
}

/// How the search ended.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SearchOutcome {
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
        /// Why.
        evidence: NoPlanEvidence,
    },
    /// No backend gave a usable answer at some horizon, or the work budget ran out.
    Failed(SearchFailure),
}

/// How the search picks the next horizon to probe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Strategy {
    /// Gallop from the bound, then bisect (steps 2 and 3 above): the straightforward path.
    Bisection,
    /// Interpolate the margin `t*(N)` (`search::secant`): usually three or four LPs in all.
    Secant,
}

impl Strategy {
    /// The name used in reports: `bisection`, `secant`.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Bisection => "bisection",
            Strategy::Secant => "secant",
        }
    }
}

/// Finds the minimum horizon for a validated `problem`, asking `oracle`'s backends.
pub(crate) fn minimum_horizon(
    problem: &Problem,
    oracle: &HorizonOracle,
    strategy: Strategy,
) -> SearchOutcome {
    match search(problem, oracle, strategy) {
        Ok(outcome) => outcome,
        Err(failure) => SearchOutcome::Failed(failure),
    }
}

fn search(
    problem: &Problem,
    oracle: &HorizonOracle,
    strategy: Strategy,
) -> Result<SearchOutcome, SearchFailure> {
    if oracle.start_is_target() {
        let certificate = Certificate {
            samples: 0,
            limit_slack: 0.0,
            infeasible_samples: None,
            infeasibility: None,
            hoist_end_samples: None,
        };
        let plan = verify(problem, Vec::new()).map_err(|e| SearchFailure {
            samples: 0,
            cause: FailureCause::Unanswered(vec![Attempt {
                backend: "none",
                problem: AttemptProblem::Unverified(e),
            }]),
        })?;
        return Ok(SearchOutcome::Found {
            certificate,
            plan: Box::new(plan),
        });
    }
    let max_samples = problem.max_samples();
    let lower = bounds::lower_bound(problem);
    oracle.work().settings().notify(&Event::Search {
        lower_bound: lower.samples,
        max_samples,
    });
    if lower.samples > max_samples {
        return Ok(SearchOutcome::NoPlan {
            max_samples,
            evidence: NoPlanEvidence::LowerBound(lower),
        });
    }
    // Below the end of the last hoist move nothing is a plan, by the problem's rule.
    let floor = bounds::hoist_samples(problem).saturating_sub(1);
    let mut bracket = Bracket {
        lo: lower.samples - 1,
        lo_evidence: None,
        hi: None,
        floor,
    };
    let mut passed = PassedOver::default();
    // A hint and the horizon below it, at once: when they bracket N*, the search is done
    // (before the secant's calibration LP, which it then does not need). When both are on
    // one side of N*, the next pair that way ([`HINT_PAIRS`]): a replan's N* moves by a
    // sample or two when the crane is pushed off its plan.
    let hint = oracle.work().settings().horizon_hint;
    // (horizon, answer, whether it was expected feasible), in the order probed.
    let mut hinted: Vec<(usize, Probe, bool)> = Vec::new();
    // A hint at the lower bound is worth its pair too: the horizon below it needs an LP's
    // evidence for the certificate all the same.
    if let Some(at) = hint.filter(|&n| n > bracket.lo.max(1) && n <= max_samples) {
        let mut pair = (at, at - 1);
        for round in 1..=HINT_PAIRS {
            let [above, below] = oracle.probe_pair(pair, Precision::Sign);
            let (Some(above), Some(below)) = (passed.answer(above)?, passed.answer(below)?) else {
                break;
            };
            let feasible = |p: &Probe| matches!(p, Probe::Feasible { .. });
            let next = match (feasible(&above), feasible(&below)) {
                (false, _) if pair.0 + 2 <= max_samples => Some((pair.0 + 2, pair.0 + 1)),
                (true, true) if pair.1 >= bracket.lo.max(1) + 3 => Some((pair.1 - 1, pair.1 - 2)),
                _ => None,
            };
            hinted.push((pair.1, below, false));
            hinted.push((pair.0, above, true));
            match next {
                Some(further) if round < HINT_PAIRS => pair = further,
                _ => break,
            }
        }
    }
    let feasible_at = |n: usize| {
        hinted
            .iter()
            .find(|(m, ..)| *m == n)
            .map(|(_, p, _)| matches!(p, Probe::Feasible { .. }))
    };
    let decided = hinted.iter().any(|&(n, ref p, _)| {
        matches!(p, Probe::Feasible { .. }) && feasible_at(n - 1) == Some(false)
    });
    let mut next = match strategy {
        Strategy::Bisection => Next::Bisection(Gallop::new(lower.samples)),
        Strategy::Secant if decided => Next::Bisection(Gallop::new(lower.samples)),
        Strategy::Secant => Next::Secant(secant::Secant::new(problem, oracle)?),
    };
    for (n, probe, expected) in hinted {
        if let Next::Secant(secant) = &mut next {
            secant.record(n, &probe, Precision::Sign, expected, expected);
        }
        bracket.record(n, probe);
    }
    let hi = loop {
        if bracket.hi_samples() == bracket.lo + 1 {
            // Make sure N* − 1 has an LP's evidence, not only the bound's (unless the rope
            // is still moving there).
            if bracket.lo == bracket.floor || bracket.lo_evidence.is_some() {
                if let Some(hi) = bracket.hi.take() {
                    break hi;
                }
            }
            let lo = bracket.lo;
            let precision = match next {
                Next::Secant(_) => Precision::Sign,
                Next::Bisection(_) => Precision::Margin,
            };
            bracket.record(lo, oracle.probe(lo, precision)?);
            continue;
        }
        if bracket.hi.is_none() && bracket.lo >= max_samples {
            let evidence = match bracket.lo_evidence {
                Some(e) => NoPlanEvidence::AtCap(e),
                None => NoPlanEvidence::LowerBound(lower),
            };
            return Ok(SearchOutcome::NoPlan {
                max_samples,
                evidence,
            });
        }
        let (guess, near) = match &mut next {
            Next::Bisection(gallop) => (gallop.next(&bracket), false),
            Next::Secant(secant) => secant.next(&bracket),
        };
        let candidate = guess
            .clamp(bracket.lo + 1, bracket.hi_samples().saturating_sub(1))
            .min(max_samples);
        let candidate = passed.nearest_other(candidate, &bracket, max_samples)?;
        // Next to an end of the bracket that a probe set, either answer ends the search or
        // moves the end by one: only the sign matters there too.
        let above_lo = candidate == bracket.lo + 1 && bracket.lo_evidence.is_some();
        let adjacent = above_lo || candidate + 1 == bracket.hi_samples();
        let precision = match &next {
            Next::Secant(s) if s.may_decide_sign_only(adjacent) && (near || adjacent) => {
                Precision::Sign
            }
            // Once a horizon is feasible the interpolation needs the margins to a percent
            // (before, the plateau test compares two to 0.2 %).
            Next::Secant(_) if bracket.hi.is_some() => Precision::Rough,
            _ => Precision::Margin,
        };
        // A sharp guess with room below it: N* and N* − 1 at once, on two threads.
        let pair = precision == Precision::Sign && near && candidate == guess;
        let below = candidate - 1;
        if pair && below > bracket.lo && !passed.horizons.contains(&below) {
            let [at, under] = oracle.probe_pair((candidate, below), precision);
            let (Some(at), Some(under)) = (passed.answer(at)?, passed.answer(under)?) else {
                continue;
            };
            if let Next::Secant(secant) = &mut next {
                secant.record(below, &under, precision, false, false);
                secant.record(candidate, &at, precision, true, true);
            }
            bracket.record(below, under);
            bracket.record(candidate, at);
            continue;
        }
        let Some(probe) = passed.answer(oracle.probe(candidate, precision))? else {
            continue;
        };
        if let Next::Secant(secant) = &mut next {
            secant.record(candidate, &probe, precision, candidate >= guess, false);
        }
        bracket.record(candidate, probe);
    };
    let certificate = Certificate {
        samples: hi.samples,
        limit_slack: hi.slack,
        infeasible_samples: Some(bracket.lo),
        infeasibility: bracket.lo_evidence,
        hoist_end_samples: problem.hoists().then_some(floor + 1),
    };
    Ok(SearchOutcome::Found {
        certificate,
        plan: hi.plan,
    })
}

/// The horizons no backend answered, passed over while others can narrow the bracket.
#[derive(Default)]
struct PassedOver {
    horizons: std::collections::BTreeSet<usize>,
    in_a_row: usize,
    last: Option<SearchFailure>,
}

impl PassedOver {
    /// The probe's answer; `None` when no backend answered and the horizon is passed over;
    /// the failure when it is of another kind (budget, time, size) or too many were.
    fn answer(
        &mut self,
        probe: Result<Probe, SearchFailure>,
    ) -> Result<Option<Probe>, SearchFailure> {
        match probe {
            Ok(probe) => {
                self.in_a_row = 0;
                Ok(Some(probe))
            }
            Err(failure)
                if matches!(failure.cause, FailureCause::Unanswered(_))
                    && self.horizons.len() < MAX_PASSED_OVER
                    && self.in_a_row < MAX_PASSED_OVER_IN_A_ROW =>
            {
                self.horizons.insert(failure.samples);
                self.in_a_row += 1;
                self.last = Some(failure);
                Ok(None)
            }
            Err(failure) => Err(failure),
        }
    }

    /// `candidate`, or the nearest horizon inside the bracket (and the cap) not passed over;
    /// the last failure when there is none.
    fn nearest_other(
        &self,
        candidate: usize,
        bracket: &Bracket,
        max_samples: usize,
    ) -> Result<usize, SearchFailure> {
        if !self.horizons.contains(&candidate) {
            return Ok(candidate);
        }
        let (first, last) = (
            bracket.lo + 1,
            bracket.hi_samples().saturating_sub(1).min(max_samples),
        );
        let open = |n: &usize| (first..=last).contains(n) && !self.horizons.contains(n);
        let up = (candidate + 1..=last).find(|n| open(n));
        let down = (first..candidate).rev().find(|n| open(n));
        match (up, down) {
            (Some(u), Some(d)) => Ok(if u - candidate <= candidate - d { u } else { d }),
            (Some(n), None) | (None, Some(n)) => Ok(n),
            (None, None) => Err(self.last.clone().unwrap_or(SearchFailure {
                samples: candidate,
                cause: FailureCause::Unanswered(Vec::new()),
            })),
        }
    }
}

/// The rule for the next horizon.
enum Next {
    Bisection(Gallop),
    Secant(secant::Secant),
}

/// Gallop up in steps of `max(1, lower/10)`, doubling, until a horizon is feasible; then
/// bisect.
struct Gallop {
    step: usize,
}

impl Gallop {
    fn new(lower: usize) -> Self {
        Gallop {
            step: (lower / 10).max(1),
        }
    }

    fn next(&mut self, bracket: &Bracket) -> usize {
        match bracket.hi {
            None => {
                let candidate = bracket.lo.saturating_add(self.step);
                self.step = self.step.saturating_mul(2);
                candidate
            }
            Some(_) => bracket.lo + (bracket.hi_samples() - bracket.lo) / 2,
        }
    }
}

/// A feasible horizon with its verified plan.
struct Feasible {
    samples: usize,
    plan: Box<VerifiedPlan>,
    slack: f64,
}

/// The search state: `lo` is infeasible (by the bound, by `N = 0` or the hoist rule at
/// `floor`, or by `lo_evidence`), `hi` is the least horizon found feasible.
pub(crate) struct Bracket {
    lo: usize,
    lo_evidence: Option<Infeasibility>,
    hi: Option<Feasible>,
    /// The largest horizon infeasible by definition: 0, or with hoisting the last sample
    /// before the last hoist move ends.
    floor: usize,
}

impl Bracket {
    fn hi_samples(&self) -> usize {
        self.hi.as_ref().map_or(usize::MAX, |h| h.samples)
    }

    /// Narrows the bracket with what a probe at `samples` showed; a probe outside it
    /// changes nothing, except a feasible one at or below `lo` (see below).
    fn record(&mut self, samples: usize, probe: Probe) {
        match probe {
            Probe::Feasible { plan, slack } if samples < self.hi_samples() => {
                self.hi = Some(Feasible {
                    samples,
                    plan,
                    slack,
                });
                if samples <= self.lo {
                    // The bound said infeasible and the LP disagrees: trust neither and
                    // search down to the floor, the horizon surely infeasible.
                    (self.lo, self.lo_evidence) = (self.floor, None);
                }
            }
            // Above `hi` an infeasible claim contradicts a verified plan: the plan stands.
            Probe::Infeasible(evidence) if samples >= self.lo && samples < self.hi_samples() => {
                (self.lo, self.lo_evidence) = (samples, Some(evidence))
            }
            _ => {}
        }
    }
}
