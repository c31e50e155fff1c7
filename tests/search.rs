//! The search does not take the solver's word: lying and failing backends.

use craneplan::io::problem_file;
use craneplan::planner::lp::{ClarabelBackend, FeasibilityLp, LpAnswer, LpBackend};
use craneplan::planner::search::Strategy;
use craneplan::{plan_with, Problem, Status};
use std::sync::Mutex;

fn paper_case_coarse() -> Problem {
    let path = format!(
        "{}/examples/paper-simulation.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut p = problem_file::load(path.as_ref()).unwrap();
    p.planner.sample_period = 0.1;
    p
}

/// Claims every LP feasible with the point z = 0 (which never reaches the target).
struct Optimist;

impl LpBackend for Optimist {
    fn name(&self) -> &'static str {
        "optimist"
    }
    fn solve(&self, lp: &FeasibilityLp) -> LpAnswer {
        let clarabel = ClarabelBackend.solve(lp);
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

/// Delegates to clarabel and records the horizons asked (4 dynamics rows per sample).
struct Recorder(Mutex<Vec<usize>>);

impl LpBackend for Recorder {
    fn name(&self) -> &'static str {
        "recorder"
    }
    fn solve(&self, lp: &FeasibilityLp) -> LpAnswer {
        self.0.lock().unwrap().push(lp.equalities.len() / 4);
        ClarabelBackend.solve(lp)
    }
}

/// Gives up on every LP.
struct Quitter;

impl LpBackend for Quitter {
    fn name(&self) -> &'static str {
        "quitter"
    }
    fn solve(&self, _: &FeasibilityLp) -> LpAnswer {
        LpAnswer::Failed("gave up".into())
    }
}

#[test]
fn a_false_feasible_claim_is_caught_by_verification() {
    let result = plan_with(&paper_case_coarse(), &Optimist, Strategy::Bisection).unwrap();
    assert_eq!(result.status, Status::SolverFailure);
    assert!(result.trajectory.is_none());
    let msg = result.message.unwrap();
    assert!(msg.contains("optimist reported N = "), "{msg}");
    assert!(msg.contains("does not arrive at rest"), "{msg}");
}

#[test]
fn a_solver_failure_is_a_status_with_the_horizon() {
    let result = plan_with(&paper_case_coarse(), &Quitter, Strategy::Bisection).unwrap();
    assert_eq!(result.status, Status::SolverFailure);
    assert!(result.message.unwrap().contains("gave up"));
}

#[test]
fn the_search_solves_n_star_and_n_star_minus_one_and_nothing_below_the_bound() {
    let recorder = Recorder(Mutex::new(Vec::new()));
    let result = plan_with(&paper_case_coarse(), &recorder, Strategy::Bisection).unwrap();
    let asked = recorder.0.into_inner().unwrap();
    assert_eq!(result.lp_solves, asked.len());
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
fn a_target_out_of_reach_within_the_cap_is_no_plan_not_an_error() {
    let mut p = paper_case_coarse();
    p.planner.max_duration = 7.5; // below 7.7 s, above the 7.0 s bound: decided by an LP
    let result = plan_with(&p, &ClarabelBackend, Strategy::Bisection).unwrap();
    assert_eq!(result.status, Status::Infeasible);
    assert!(result.lp_solves >= 1);
    p.planner.max_duration = 6.0; // below the bound: decided without any LP
    let result = plan_with(&p, &ClarabelBackend, Strategy::Bisection).unwrap();
    assert_eq!(result.status, Status::Infeasible);
    assert_eq!(result.lp_solves, 0);
}

#[test]
fn already_at_the_target_is_a_zero_sample_plan() {
    let mut p = paper_case_coarse();
    p.target.position = p.start.position;
    let result = plan_with(&p, &ClarabelBackend, Strategy::Bisection).unwrap();
    assert_eq!(result.status, Status::Optimal);
    let cert = result.certificate.unwrap();
    assert_eq!((cert.samples, cert.infeasible_samples), (0, None));
    assert_eq!(result.trajectory.unwrap().t, vec![0.0]);
}
