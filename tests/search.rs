//! The search does not take the solver's word: lying and failing backends, alone and followed
//! by Clarabel; the work limits; the progress events.

mod common;

use common::{example, example_at};
use craneplan::planner::lp::{
    ClarabelBackend, FarkasCertificate, FeasibilityLp, LpAnswer, LpBackend, LpFailure, SolveContext,
};
use craneplan::planner::plan::plan_with_backends;
use craneplan::planner::search::{
    Attempt, AttemptProblem, FailureCause, Purpose, Strategy, MAX_PASSED_OVER_IN_A_ROW,
};
use craneplan::planner::settings::{Event, PlanSettings};
use craneplan::planner::verify::VerificationFailure;
use craneplan::problem::Limit;
use craneplan::{plan_with, Outcome, Plan, Problem, Status};
use std::sync::{Arc, Mutex};
use std::time::Duration;

fn paper_case_coarse() -> Problem {
    example_at("paper-simulation", 0.1)
}

/// Plans `p` with `backends` in order, bisection and the default settings.
fn plan_on(p: &Problem, backends: &[&dyn LpBackend]) -> Plan {
    plan_with_backends(p, backends, Strategy::Bisection, &PlanSettings::default())
        .expect("a valid problem")
}

/// The horizon of a horizon LP.
fn horizon(lp: &FeasibilityLp) -> usize {
    lp.stages
        .expect("a horizon LP has its stage layout")
        .horizon
}

/// Claims every LP feasible with the point z = 0: inputs that never reach the target.
struct Optimist;

impl LpBackend for Optimist {
    fn name(&self) -> &'static str {
        "optimist"
    }
    fn solve(&self, lp: &FeasibilityLp, ctx: &SolveContext) -> LpAnswer {
        let clarabel = ClarabelBackend::default().solve(lp, ctx);
        let dual = match clarabel {
            LpAnswer::Margin { dual, .. } => dual,
            other => panic!("clarabel: {other:?}"),
        };
        LpAnswer::Margin {
            margin: -0.5,
            z: vec![0.0; lp.num_vars],
            dual,
        }
    }
}

/// Claims every LP infeasible, with multipliers that prove nothing (all zero).
struct Pessimist;

impl LpBackend for Pessimist {
    fn name(&self) -> &'static str {
        "pessimist"
    }
    fn solve(&self, lp: &FeasibilityLp, _: &SolveContext) -> LpAnswer {
        LpAnswer::Margin {
            margin: 0.5,
            z: vec![0.0; lp.num_vars],
            dual: FarkasCertificate {
                y_eq: vec![0.0; lp.equalities.len()],
                y_le: vec![0.0; lp.inequalities.len()],
            },
        }
    }
}

/// Delegates to clarabel and records the horizons asked.
struct Recorder(Mutex<Vec<usize>>);

impl LpBackend for Recorder {
    fn name(&self) -> &'static str {
        "recorder"
    }
    fn solve(&self, lp: &FeasibilityLp, ctx: &SolveContext) -> LpAnswer {
        self.0.lock().unwrap().push(horizon(lp));
        ClarabelBackend::default().solve(lp, ctx)
    }
}

/// Gives up on every LP.
struct Quitter;

impl LpBackend for Quitter {
    fn name(&self) -> &'static str {
        "quitter"
    }
    fn solve(&self, _: &FeasibilityLp, _: &SolveContext) -> LpAnswer {
        LpAnswer::Failed(LpFailure::NoConvergence(80))
    }
}

/// Fails on the horizons given, delegates to clarabel on the others.
struct FailsAt(Vec<usize>);

impl LpBackend for FailsAt {
    fn name(&self) -> &'static str {
        "fails-at"
    }
    fn solve(&self, lp: &FeasibilityLp, ctx: &SolveContext) -> LpAnswer {
        if self.0.contains(&horizon(lp)) {
            return LpAnswer::Failed(LpFailure::NoConvergence(80));
        }
        ClarabelBackend::default().solve(lp, ctx)
    }
}

/// `N*` of an optimal plan, with its certificate at `N* − 1` proven.
fn proven_samples(plan: &Plan) -> usize {
    let optimal = plan
        .optimal()
        .unwrap_or_else(|| panic!("not optimal: {:?}", plan.message()));
    let cert = &optimal.certificate;
    assert_eq!(cert.infeasible_samples, Some(cert.samples - 1));
    let below = cert.infeasibility.as_ref().expect("an LP at N* - 1");
    assert!(below.farkas.proven, "{below:?}");
    cert.samples
}

#[test]
fn a_false_feasible_claim_is_caught_by_verification() {
    let result = plan_on(&paper_case_coarse(), &[&Optimist]);
    assert_eq!(result.status(), Status::SolverFailure);
    assert!(result.trajectory().is_none());
    let Outcome::SolverFailure(failure) = &result.outcome else {
        unreachable!()
    };
    let FailureCause::Unanswered(attempts) = &failure.cause else {
        panic!("{failure:?}")
    };
    assert_eq!(attempts.len(), 1, "{attempts:?}");
    assert_eq!(attempts[0].backend, "optimist");
    // The oracle lands the claimed inputs (all zero) exactly on the target before it checks
    // them: what gives the lie away is then the swing that this costs, not the arrival.
    assert!(
        matches!(
            attempts[0].problem,
            AttemptProblem::Unverified(VerificationFailure::Limit {
                limit: Limit::Swing,
                ..
            })
        ),
        "{attempts:?}"
    );
    let msg = result.message().unwrap();
    assert!(
        msg.contains(&format!(
            "solver failure at N = {}: optimist reported a plan, but re-simulation breaks the \
             swing angle (C1) limit",
            failure.samples
        )),
        "{msg}"
    );
}

#[test]
fn a_solver_failure_is_a_status_with_the_horizon() {
    let result = plan_on(&paper_case_coarse(), &[&Quitter]);
    assert_eq!(result.status(), Status::SolverFailure);
    let msg = result.message().unwrap();
    // Bisection first asks the last horizon the bound rules out plus a tenth of the bound:
    // 69 + 7 = 76 samples; it passes over MAX_PASSED_OVER_IN_A_ROW unanswered horizons, and
    // the failure is the next one's.
    let first = result.stats.solves[0].samples;
    assert_eq!(first, 76);
    let last = result.stats.solves.last().unwrap().samples;
    assert!(
        msg.contains(&format!(
            "solver failure at N = {last}: quitter: no convergence in 80"
        )),
        "{msg}"
    );
}

#[test]
fn a_single_failing_backend_is_a_solver_failure_whose_cause_lists_the_attempt() {
    let result = plan_on(&paper_case_coarse(), &[&Quitter]);
    let Outcome::SolverFailure(failure) = &result.outcome else {
        panic!("{:?}", result.outcome)
    };
    assert_eq!(
        failure.cause,
        FailureCause::Unanswered(vec![Attempt {
            backend: "quitter",
            problem: AttemptProblem::Failed(LpFailure::NoConvergence(80)),
        }])
    );
    // MAX_PASSED_OVER_IN_A_ROW horizons passed over, then the failure.
    assert_eq!(result.stats.lp_solves, MAX_PASSED_OVER_IN_A_ROW + 1);
    assert_eq!(result.stats.fallback_solves, 0);
    assert_eq!(result.stats.solves.len(), MAX_PASSED_OVER_IN_A_ROW + 1);
    let solve = *result.stats.solves.last().unwrap();
    assert_eq!(
        (solve.samples, solve.backend, solve.feasible),
        (failure.samples, "quitter", None)
    );
}

#[test]
fn a_backend_that_fails_every_lp_followed_by_clarabel_still_gives_the_optimal_plan() {
    let p = paper_case_coarse();
    let clarabel = ClarabelBackend::default();
    let result = plan_on(&p, &[&Quitter, &clarabel]);
    assert_eq!(proven_samples(&result), 77);
    let alone = plan_on(&p, &[&clarabel]);
    assert_eq!(
        result.optimal().unwrap().certificate,
        alone.optimal().unwrap().certificate
    );
    let stats = &result.stats;
    assert_eq!(stats.lp_backend, "quitter");
    assert!(stats.fallback_solves > 0, "{stats:?}");
    // Every LP asked twice: the quitter fails, clarabel answers.
    assert_eq!(stats.lp_solves, 2 * alone.stats.lp_solves);
    assert_eq!(stats.fallback_solves, alone.stats.lp_solves);
    for solve in &stats.solves {
        match solve.feasible {
            Some(_) => assert_eq!(solve.backend, "clarabel", "{solve:?}"),
            None => assert_eq!(solve.backend, "quitter", "{solve:?}"),
        }
    }
    let answered = stats.solves.iter().filter(|s| s.feasible.is_some());
    assert_eq!(answered.count(), stats.fallback_solves);
}

#[test]
fn an_infeasibility_claimed_without_proof_is_passed_to_the_next_backend() {
    let p = paper_case_coarse();
    let clarabel = ClarabelBackend::default();
    let result = plan_on(&p, &[&Pessimist, &clarabel]);
    assert_eq!(proven_samples(&result), 77);
    let alone = plan_on(&p, &[&clarabel]);
    assert_eq!(
        result.optimal().unwrap().trajectory,
        alone.optimal().unwrap().trajectory
    );
    // Every claim is followed by clarabel's answer at the same horizon.
    let solves = &result.stats.solves;
    assert!(!solves.is_empty());
    for pair in solves.chunks(2) {
        assert_eq!(pair[0].backend, "pessimist", "{solves:?}");
        assert_eq!(pair[1].backend, "clarabel", "{solves:?}");
        assert_eq!(pair[0].samples, pair[1].samples);
    }
}

#[test]
fn a_lying_backend_followed_by_clarabel_gives_the_verified_optimum() {
    let p = paper_case_coarse();
    let clarabel = ClarabelBackend::default();
    let result = plan_on(&p, &[&Optimist, &clarabel]);
    assert_eq!(proven_samples(&result), 77);
    let alone = plan_on(&p, &[&clarabel]);
    assert_eq!(result.optimal().unwrap().certificate.samples, 77);
    assert_eq!(
        result.optimal().unwrap().trajectory,
        alone.optimal().unwrap().trajectory
    );
    // The lie is passed on, never accepted: every optimist answer is unusable, and clarabel
    // answers each LP after it.
    let solves = &result.stats.solves;
    assert!(!solves.is_empty());
    assert_eq!(solves.len() % 2, 0, "{solves:?}");
    for pair in solves.chunks(2) {
        assert_eq!((pair[0].backend, pair[0].feasible), ("optimist", None));
        assert_eq!(pair[1].backend, "clarabel");
        assert!(pair[1].feasible.is_some(), "{pair:?}");
        assert_eq!(pair[0].samples, pair[1].samples);
    }
    assert_eq!(result.stats.fallback_solves, solves.len() / 2);
}

#[test]
fn the_search_solves_n_star_and_n_star_minus_one_and_nothing_below_the_bound() {
    let recorder = Recorder(Mutex::new(Vec::new()));
    let result = plan_on(&paper_case_coarse(), &[&recorder]);
    let asked = recorder.0.into_inner().unwrap();
    assert_eq!(result.stats.lp_solves, asked.len());
    assert!(asked.contains(&77) && asked.contains(&76), "{asked:?}");
    // The rigid-body bound is 7.0 s = 70 samples: nothing below it is ever asked.
    assert!(asked.iter().all(|&n| n >= 70), "{asked:?}");
    // Bisection: no horizon twice.
    let mut unique = asked.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), asked.len(), "{asked:?}");
}

#[test]
fn a_horizon_no_backend_answers_is_passed_over_unless_it_is_n_star_minus_one() {
    // Bisection on the coarse paper case asks 70 + 7 = 77 first (feasible), then horizons
    // between 70 and 77, ending at N* = 77 and N* - 1 = 76.
    let p = paper_case_coarse();
    let recorder = Recorder(Mutex::new(Vec::new()));
    plan_on(&p, &[&recorder]);
    let asked = recorder.0.into_inner().unwrap();
    let away: Vec<usize> = asked
        .iter()
        .copied()
        .filter(|&n| n != 77 && n != 76)
        .collect();
    assert!(!away.is_empty(), "{asked:?}");
    // Failing at every horizon away from N* and N* - 1: the search goes round them.
    let result = plan_on(&p, &[&FailsAt(away.clone())]);
    assert_eq!(proven_samples(&result), 77, "{:?}", result.message());
    let unanswered = result.stats.solves.iter().filter(|s| s.feasible.is_none());
    assert!(unanswered.count() >= 1, "{:?}", result.stats.solves);
    // Failing at N* - 1: the certificate cannot be had, and the plan says where.
    let result = plan_on(&p, &[&FailsAt(vec![76])]);
    let Outcome::SolverFailure(failure) = &result.outcome else {
        panic!("{:?}", result.outcome)
    };
    assert_eq!(failure.samples, 76);
}

#[test]
fn a_target_out_of_reach_within_the_cap_is_no_plan_not_an_error() {
    let mut p = paper_case_coarse();
    let clarabel = ClarabelBackend::default();
    p.planner.max_duration = Some(7.5); // below 7.7 s, above the 7.0 s bound: decided by an LP
    let result = plan_on(&p, &[&clarabel]);
    assert_eq!(result.status(), Status::Infeasible);
    assert!(result.stats.lp_solves >= 1);
    p.planner.max_duration = Some(6.0); // below the bound: decided without any LP
    let result = plan_on(&p, &[&clarabel]);
    assert_eq!(result.status(), Status::Infeasible);
    assert_eq!(result.stats.lp_solves, 0);
}

#[test]
fn already_at_the_target_is_a_zero_sample_plan() {
    let mut p = paper_case_coarse();
    p.target.position = Some(p.start.position);
    let result = plan_on(&p, &[&ClarabelBackend::default()]);
    assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
    let optimal = result.optimal().unwrap();
    let cert = &optimal.certificate;
    assert_eq!((cert.samples, cert.infeasible_samples), (0, None));
    assert_eq!(optimal.trajectory.t, vec![0.0]);
}

#[test]
fn already_at_the_target_away_from_the_origin_is_a_zero_sample_plan() {
    let mut p = paper_case_coarse();
    p.start.position = 5.0;
    p.target.position = Some(5.0);
    let result = plan_on(&p, &[&ClarabelBackend::default()]);
    assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
    let optimal = result.optimal().unwrap();
    assert_eq!(optimal.certificate.samples, 0);
    assert_eq!(optimal.trajectory.x, vec![5.0]);
    assert_eq!(result.stats.lp_solves, 0);
}

#[test]
fn two_lp_solves_are_not_enough_for_the_paper_case_and_the_plan_says_so() {
    // PlanSettings is #[non_exhaustive]: set fields on the defaults.
    let mut settings = PlanSettings::default();
    settings.max_lp_solves = 2;
    let result = plan_with(&example("paper-simulation"), &settings).unwrap();
    assert_eq!(result.status(), Status::SolverFailure);
    let Outcome::SolverFailure(failure) = &result.outcome else {
        unreachable!()
    };
    assert_eq!(failure.cause, FailureCause::LpLimit(2));
    assert!(result.stats.lp_solves <= 2, "{:?}", result.stats);
    let msg = result.message().unwrap();
    assert!(msg.contains("limit of 2 LP solves"), "{msg}");
}

#[test]
fn an_lp_size_limit_below_the_first_horizon_s_lp_is_a_failure_before_any_solve() {
    let mut settings = PlanSettings::default();
    settings.max_lp_size = 100;
    let result = plan_with(&example("paper-simulation"), &settings).unwrap();
    let Outcome::SolverFailure(failure) = &result.outcome else {
        panic!("{:?}", result.outcome)
    };
    let FailureCause::LpTooLarge { size, limit } = failure.cause else {
        panic!("{:?}", failure.cause)
    };
    assert_eq!(limit, 100);
    assert!(size > 100, "{size}");
    assert_eq!(result.stats.lp_solves, 0);
    // The default is far above the paper case's LPs: it plans.
    let planned = plan_with(&example("paper-simulation"), &PlanSettings::default()).unwrap();
    assert_eq!(planned.status(), Status::Optimal);
}

#[test]
fn a_time_limit_of_one_nanosecond_ends_as_a_time_limit_failure() {
    let limit = Duration::from_nanos(1);
    let mut settings = PlanSettings::default();
    settings.time_limit = Some(limit);
    let result = plan_with(&example("paper-simulation"), &settings).unwrap();
    let Outcome::SolverFailure(failure) = &result.outcome else {
        panic!("{:?}", result.outcome)
    };
    assert_eq!(failure.cause, FailureCause::TimeLimit(limit));
}

#[test]
fn the_observer_hears_every_lp_and_the_iterations_of_each_at_its_horizon() {
    let events = Arc::new(Mutex::new(Vec::<Event>::new()));
    let heard = Arc::clone(&events);
    let mut settings = PlanSettings::default();
    settings.observer = Some(Arc::new(move |e: &Event| {
        heard.lock().unwrap().push(e.clone())
    }));
    let result = plan_with(&example("paper-simulation"), &settings).unwrap();
    assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
    let events = events.lock().unwrap();
    let lps: Vec<(usize, &str)> = events
        .iter()
        .filter_map(|e| match e {
            Event::Lp {
                samples, backend, ..
            } => Some((*samples, *backend)),
            _ => None,
        })
        .collect();
    assert_eq!(lps.len(), result.stats.lp_solves);
    let recorded: Vec<(usize, &str)> = result
        .stats
        .solves
        .iter()
        .map(|s| (s.samples, s.backend))
        .collect();
    let (mut heard_lps, mut solved) = (lps.clone(), recorded);
    heard_lps.sort();
    solved.sort();
    assert_eq!(heard_lps, solved);
    let iterations: Vec<usize> = events
        .iter()
        .filter_map(|e| match e {
            Event::Iteration { samples, .. } => Some(*samples),
            _ => None,
        })
        .collect();
    assert!(!iterations.is_empty());
    // Every iteration belongs to an LP of its horizon solved by the structured backend, and
    // every LP that backend solved reported its iterations.
    let structured: Vec<usize> = lps
        .iter()
        .filter(|(_, backend)| *backend == "structured-ipm")
        .map(|(n, _)| *n)
        .collect();
    assert!(!structured.is_empty(), "{lps:?}");
    assert!(
        iterations.iter().all(|n| structured.contains(n)),
        "{iterations:?} vs {lps:?}"
    );
    assert!(
        structured.iter().all(|n| iterations.contains(n)),
        "{iterations:?} vs {lps:?}"
    );
    // The first iteration of each LP is numbered 0.
    let firsts = events
        .iter()
        .filter(|e| matches!(e, Event::Iteration { iteration: 0, .. }))
        .count();
    assert_eq!(firsts, structured.len());
    // The secant search calibrates once on a coarse grid.
    let calibrations = result
        .stats
        .solves
        .iter()
        .filter(|s| s.purpose == Purpose::Calibration)
        .count();
    let coarse = events
        .iter()
        .filter(|e| matches!(e, Event::Lp { coarse: true, .. }))
        .count();
    assert_eq!(coarse, calibrations);
}

/// A hint decides its horizon and the one below first; a sample or two off `N*` (384 on the
/// paper's case), the next pair that way brackets it, with no calibration LP; farther off,
/// the search goes on as usual and still finds 384.
#[test]
fn a_hint_off_by_a_sample_or_two_is_settled_by_the_next_pair_that_way() {
    let p = example("paper-simulation");
    for (hint, solves) in [(384, 2), (383, 4), (386, 4), (380, 0)] {
        let mut settings = PlanSettings::default();
        settings.horizon_hint = Some(hint);
        let plan = plan_with(&p, &settings).unwrap();
        let optimal = plan.optimal().expect("a plan");
        assert_eq!(optimal.certificate.samples, 384, "hint {hint}");
        let calibrated = plan
            .stats
            .solves
            .iter()
            .any(|s| s.purpose == Purpose::Calibration);
        if solves > 0 {
            assert_eq!(
                plan.stats.lp_solves, solves,
                "hint {hint}: {:?}",
                plan.stats.solves
            );
            assert!(!calibrated, "hint {hint}");
        } else {
            // Two pairs below N*, then the secant (with its calibration) from there.
            assert!(
                plan.stats.lp_solves > 4 && calibrated,
                "{:?}",
                plan.stats.solves
            );
        }
    }
}
