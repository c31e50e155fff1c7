//! Valid problems at the edges of the documented range, each with the bound the issue sets
//! on its time (10 s) and memory (1 GiB): the binary runs under `ulimit -v` and a
//! wall-clock timeout, one case at a time. Each ends in a verified plan, a proven
//! "no plan", or a solver failure that says why, never in a hang.
//!
//! The machine is shared: another process on its two cores slows a case by half or more
//! (the search decides two horizons at once on two threads), so a case over 10 s is run
//! again, up to [`TRIES`] times, and its fastest run must keep the bound. A process still
//! running after [`WALL_SECONDS`] is killed and fails the test at once. These are the only
//! tests with a time bound, because the bound is the property under test; the README's
//! *Bounded work* gives each case's time on a quiet machine.

mod common;

use common::json;
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One case at a time: the bounds are per process, and two at once would share the cores.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The time bound (s).
const SECONDS: u64 = 10;
/// Runs of a case at most, while its runs take longer than [`SECONDS`].
const TRIES: usize = 3;
/// The wall-clock limit of one run (s): past it the process is killed as hung.
const WALL_SECONDS: u64 = 30;
/// The memory bound: 1 GiB of address space, in KiB for `ulimit -v`.
const KIB: u64 = 1 << 20;

/// Runs `craneplan COMMAND` on `text` with JSON output under the bounds; returns the
/// document and the exit code of the fastest run.
fn run_bounded(command: &str, text: &str) -> (serde_json::Value, i32) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("problem.toml");
    std::fs::write(&file, text).unwrap();
    let binary = env!("CARGO_BIN_EXE_craneplan");
    let script = format!(
        "ulimit -v {KIB}; exec timeout {WALL_SECONDS} '{binary}' {command} '{}' --format json",
        file.display()
    );
    let mut times = Vec::new();
    loop {
        let started = Instant::now();
        let out = Command::new("sh").arg("-c").arg(&script).output().unwrap();
        let took = started.elapsed();
        let code = out.status.code().unwrap_or(-1);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            code != 124,
            "still running after {WALL_SECONDS} s (killed):\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            !stderr.contains("memory allocation") && !stderr.contains("out of memory"),
            "needed more than 1 GiB:\n{stderr}"
        );
        times.push(took);
        if took <= Duration::from_secs(SECONDS) {
            return (json(&String::from_utf8_lossy(&out.stdout)), code);
        }
        assert!(
            times.len() < TRIES,
            "took more than {SECONDS} s in each of {TRIES} runs: {times:?}"
        );
    }
}

/// [`run_bounded`] for `plan`.
fn plan_bounded(text: &str) -> (serde_json::Value, i32) {
    run_bounded("plan", text)
}

/// The plan ended as "no plan", proven by a Farkas certificate of the LP at the cap.
fn assert_proven_no_plan_at_the_cap(doc: &serde_json::Value, code: i32) {
    assert_eq!(code, 1, "{doc}");
    assert_eq!(doc["status"], "infeasible", "{doc}");
    assert_eq!(doc["no_plan"]["evidence"]["kind"], "at_cap", "{doc}");
    assert_eq!(
        doc["no_plan"]["evidence"]["farkas"]["proven"], true,
        "{doc}"
    );
}

fn problem(crane: &str, target: f64, limits: &str, planner: &str) -> String {
    format!(
        "[crane]\n{crane}\n[target]\nposition = {target:e}\n[limits]\n{limits}\n[planner]\n{planner}\n"
    )
}

fn paper_limits(jerk: bool) -> String {
    let mut limits = "swing_angle = 0.1\nvelocity = 2.0\nacceleration = 1.0".to_string();
    if jerk {
        limits += "\njerk = 2.0";
    }
    limits
}

#[test]
fn the_paper_move_near_the_horizon_cap_plans_within_the_bounds() {
    // 7.68 s at T = 0.000155 s: N* = 49 545 of the 50 000 allowed.
    let text = problem(
        "rope_length = 1.2\ngravity = 9.8",
        10.0,
        &paper_limits(false),
        "sample_period = 0.000155",
    );
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 49545);
    assert_eq!(doc["certificate"]["farkas"]["proven"], true);
}

#[test]
fn the_jerk_model_near_the_horizon_cap_plans_within_the_bounds() {
    let text = problem(
        "rope_length = 1.2\ngravity = 9.8",
        10.0,
        &paper_limits(true),
        "sample_period = 0.000165",
    );
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    assert!(
        doc["samples"].as_u64().unwrap() > 49_000,
        "{}",
        doc["samples"]
    );
}

#[test]
fn a_moving_start_near_the_horizon_cap_plans_within_the_bounds() {
    // The moving start needs the most LPs (its margin is flat in N once feasible).
    let text = std::fs::read_to_string(common::example_path("paper-moving-start"))
        .unwrap()
        .replace("sample_period = 0.02", "sample_period = 0.00014");
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    assert!(
        doc["samples"].as_u64().unwrap() > 49_000,
        "{}",
        doc["samples"]
    );
}

#[test]
fn a_moving_start_in_the_jerk_model_near_the_horizon_cap_plans_within_the_bounds() {
    // The slowest case found at the cap: the moving start in the jerk model, N* = 48 744 of
    // 50 000 at T = 0.000152 s, in 9 LPs (10.2-17.2 s before the search's steps were solved
    // to a percent of their margin).
    let text = std::fs::read_to_string(common::example_path("paper-moving-start"))
        .unwrap()
        .replace("sample_period = 0.02", "sample_period = 0.000152")
        .replace("acceleration = 1.0 ", "jerk = 2.0\nacceleration = 1.0 ");
    assert!(text.contains("jerk = 2.0"));
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 48744, "{doc}");
    assert_eq!(doc["infeasible_samples"], 48743, "{doc}");
    assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{doc}");
}

#[test]
fn no_plan_at_the_horizon_cap_is_proven_within_the_bounds() {
    // 7.68 s does not fit in 7.6 s: the LP at the cap (47 500 samples) proves it.
    let text = problem(
        "rope_length = 1.2\ngravity = 9.8",
        10.0,
        &paper_limits(false),
        "sample_period = 0.00016\nmax_duration = 7.6",
    );
    let (doc, code) = plan_bounded(&text);
    assert_proven_no_plan_at_the_cap(&doc, code);
}

#[test]
fn every_limit_at_the_top_of_the_range_plans_within_the_bounds() {
    // Target, velocity and acceleration 1e6, swing 1.5 rad: the swing alone binds, and the
    // plan needs 26 084 samples. It used to end in "x - x_f = -46 m".
    let text = problem(
        "rope_length = 1.2\ngravity = 9.8",
        1e6,
        "swing_angle = 1.5\nvelocity = 1e6\nacceleration = 1e6",
        "sample_period = 0.02",
    );
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 26084);
}

#[test]
fn a_tight_swing_limit_over_a_kilometre_is_no_plan_by_the_payload_bound() {
    // 1 km with |θ| ≤ 1e-5 rad at T = 0.003 s, both models: the payload alone needs about
    // 6100 s, far past the cap, so no LP is solved. It used to take 82 s and 2.3 GiB.
    for jerk in ["", "\njerk = 2.0"] {
        let text = problem(
            "rope_length = 1.2\ngravity = 9.8",
            1000.0,
            &format!("swing_angle = 1e-5\nvelocity = 2.0\nacceleration = 1.0{jerk}"),
            "sample_period = 0.003",
        );
        let (doc, code) = plan_bounded(&text);
        assert_eq!(code, 1);
        assert_eq!(doc["status"], "infeasible");
        assert_eq!(doc["no_plan"]["evidence"]["kind"], "lower_bound", "{doc}");
        assert_eq!(doc["lp_solves"], 0);
    }
}

/// The nonlinear crane with |θ| ≤ 1.5 rad.
fn wide_swinging_nonlinear_crane() -> String {
    problem(
        "rope_length = 1.2\ngravity = 9.8",
        10.0,
        "swing_angle = 1.5\nvelocity = 40\nacceleration = 9",
        "sample_period = 0.05\nmodel = \"nonlinear\"",
    )
}

#[test]
fn a_wide_swinging_nonlinear_crane_ends_with_a_reason_instead_of_running_for_minutes() {
    // |θ| ≤ 1.5 rad on eq. (1): the refinement cannot settle; it used to run for minutes.
    let (doc, code) = plan_bounded(&wide_swinging_nonlinear_crane());
    assert_eq!(code, 1);
    assert_eq!(doc["status"], "solver_failure", "{doc}");
    assert!(
        doc["message"]
            .as_str()
            .unwrap()
            .contains("nonlinear refinement"),
        "{doc}"
    );
}

#[test]
fn compare_on_the_wide_swinging_nonlinear_crane_ends_within_the_bounds() {
    // It used to hang: the bang-bang baseline kept the nonlinear model. Now every method
    // has a row, and the minimum-time plan's says why there is none.
    let (doc, code) = run_bounded("compare", &wide_swinging_nonlinear_crane());
    assert!(code == 0 || code == 1, "{code}: {doc}");
    let methods = doc["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"bang-bang"), "{names:?}");
    let bang_bang = methods.iter().find(|m| m["name"] == "bang-bang").unwrap();
    assert!(
        bang_bang["arrival_time"].as_f64().unwrap() > 0.0,
        "{bang_bang}"
    );
}

#[test]
fn tiny_moves_plan_in_the_samples_their_states_need() {
    // 1e-7 m in the jerk model (5 states) and 1e-9 m in the acceleration model (4 states):
    // they used to end in a solver failure, or in 2-3 samples no exact plan has.
    for (target, jerk, samples) in [(1e-7, true, 5), (1e-9, false, 4)] {
        let text = problem(
            "rope_length = 1.2\ngravity = 9.8",
            target,
            &paper_limits(jerk),
            "sample_period = 0.1",
        );
        let (doc, code) = plan_bounded(&text);
        assert_eq!(code, 0, "{doc}");
        assert_eq!(doc["samples"], samples, "{doc}");
        assert_eq!(doc["certificate"]["farkas"]["proven"], true);
    }
}

#[test]
fn a_femtometre_plans_in_four_samples_and_no_move_is_made_in_fewer_than_its_states_need() {
    // 1e-15 m with limits 1e15 times the move: the dynamics-only certificate of three samples
    // was lost in the rounding of A^T y times the a-priori bounds (1e13 in the LP's units);
    // with its costates rebuilt (A^T y = 0 on the states by construction) it is proven.
    let limits = "swing_angle = 0.1\nvelocity = 1.0\nacceleration = 1.0";
    let text = problem(
        "rope_length = 0.5\ngravity = 9.8",
        1e-15,
        limits,
        "sample_period = 0.05",
    );
    for method in ["fast", "reference"] {
        let (doc, code) = run_bounded(&format!("plan --method {method}"), &text);
        assert_eq!(code, 0, "{method}: {doc}");
        assert_eq!(doc["samples"], 4, "{method}: {doc}");
        assert_eq!(
            doc["certificate"]["farkas"]["proven"], true,
            "{method}: {doc}"
        );
    }
    // Far below anything physical, no plan of fewer samples than states is accepted: a
    // 1e-30 m move once "arrived" in one sample, its velocity 4e-29 m/s counted as rest
    // against a floor of 1e-12 of the velocity limit.
    for target in [1e-20, 1e-30, 1e-100] {
        let text = problem(
            "rope_length = 0.5\ngravity = 9.8",
            target,
            limits,
            "sample_period = 0.05",
        );
        let (doc, _) = plan_bounded(&text);
        if doc["status"] == "optimal" {
            assert!(doc["samples"].as_u64().unwrap() >= 4, "{target:e}: {doc}");
        }
    }
}

#[test]
fn a_tiny_move_under_limits_at_the_top_of_the_range_plans_in_as_many_samples_as_states() {
    // Soak seed 707, case 1525: 2.9e-8 m with the velocity limit at 1e6 m/s. At N = 4 the
    // dynamics allow one plan, every limit 90 000 times loose; both interior-point solvers
    // stalled on it (solver failure).
    let text = "[crane]\nrope_length = 4.038130692361285\ngravity = 9.81\n\
        [start]\nposition = -6.4161715954643395\n\
        [target]\nposition = -6.416171566141609\n\
        [limits]\nswing_angle = 1.1872340200544476\nvelocity = 1e6\nacceleration = 1354.73\n\
        [planner]\nsample_period = 0.7381531163415619\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 4, "{doc}");
    assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{doc}");
    let at_four: Vec<_> = doc["solves"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["samples"] == 4)
        .collect();
    assert_eq!(at_four.len(), 1, "{doc}");
    assert_eq!(at_four[0]["backend"], "dynamics-only", "{doc}");
}

#[test]
fn a_tiny_move_on_the_nonlinear_crane_is_refused_fewer_samples_than_states_exactly() {
    // Soak seed 808, case 4717: 3.6e-9 m on the nonlinear crane. The linearization at N = 3
    // cannot reach the target with 3 inputs; its LP's margin of 7e6 ended the refinement as
    // "diverged" instead of proving N = 3 infeasible.
    let text = "[crane]\nrope_length = 1.689210833819186\ngravity = 9.81\n\
        [start]\nposition = 5.654766054204144\n\
        [target]\nposition = 5.6547660577689225\n\
        [limits]\nswing_angle = 0.021213479231331503\nvelocity = 0.15370678237216265\n\
        acceleration = 0.6648993417541236\n\
        [planner]\nsample_period = 0.009818971685395392\nmodel = \"nonlinear\"\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 4, "{doc}");
    assert_eq!(
        doc["certificate"]["limit_shortfall"],
        serde_json::Value::Null,
        "{doc}"
    );
    assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{doc}");
}

#[test]
fn a_velocity_limit_far_above_the_move_plans_on_both_methods() {
    // It used to fail verification on the reference path (1.4e-5 m off the target).
    let text = problem(
        "rope_length = 1.2\ngravity = 9.8",
        10.0,
        "swing_angle = 0.1\nvelocity = 1e4\nacceleration = 1.0",
        "sample_period = 0.02",
    );
    let (doc, code) = plan_bounded(&text);
    assert_eq!(code, 0, "{doc}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.toml");
    std::fs::write(&file, &text).unwrap();
    let reference = common::craneplan([
        "plan",
        file.to_str().unwrap(),
        "--format",
        "json",
        "--method",
        "reference",
    ]);
    assert_eq!(reference.code, Some(0), "{}", reference.stderr);
    assert_eq!(json(&reference.stdout)["samples"], doc["samples"]);
}

#[test]
fn a_horizon_whose_lp_would_pass_the_size_limit_is_a_solver_failure_that_says_so() {
    // A 78 km/s start 1.7 mm before the target with no overshoot has no plan. Its limits held
    // at 64 check points per 1.79 s sample make the LP at the lower bound (10 042 samples)
    // 9.2 million nonzeros, and at the cap (40 000) 37 million: this took 68 s and 3 GB.
    let text = "[crane]\nrope_length = 12.8\ngravity = 9.81\n\
        [start]\nvelocity = 7.8e4\nswing_angle = -0.27\nswing_rate = 0.065\nacceleration = 87.6\n\
        [target]\nposition = 0.0017\n\
        [limits]\nswing_angle = 1.06\nvelocity = 1e6\nacceleration = 216.0\njerk = 7.7\n\
        [planner]\nsample_period = 1.79\nno_overshoot = true\nbetween_samples = true\n\
        max_duration = 71600.0\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 1, "{doc}");
    assert_eq!(doc["status"], "solver_failure", "{doc}");
    let cause = doc["failure"]["cause"].as_str().unwrap();
    assert!(
        cause.contains("more than the plan's limit of 8000000"),
        "{cause}"
    );
    assert!(cause.contains("max_lp_size"), "{cause}");
    assert_eq!(doc["lp_solves"], 0, "{doc}");
}

#[test]
fn a_long_jerk_model_move_held_between_samples_plans_where_the_newton_step_breaks_down() {
    // A soak case (seed 101, case 7729): 96 m at 0.17 m/s with |θ| ≤ 0.0147 rad held between
    // samples. Near the optimum of the LP at N* the Riccati pivots lose positivity at an
    // error of 1.4e-7, and Clarabel is not asked at 916 000 nonzeros: with the iterate
    // accepted only below 1e-7 this was a solver failure. The iterate there is a plan that
    // lands and verifies.
    let text = "[crane]\nrope_length = 10.654283540479438\ngravity = 9.81\n\
        [start]\nposition = 5.290489870742213\n\
        [target]\nposition = -90.92098017029718\n\
        [limits]\nswing_angle = 0.014731982649507331\nvelocity = 0.17393801244141585\n\
        acceleration = 1.8974565464534257\njerk = 3.5943885764698846\n\
        [planner]\nsample_period = 0.5532282071083908\nbetween_samples = true\n\
        max_duration = 22129.12828433563\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 1005, "{doc}");
    assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{doc}");
}

#[test]
fn a_nonlinear_start_the_limits_cannot_hold_ends_when_longer_plans_stop_helping() {
    // A soak case (seed 202, case 591): swinging and moving away at the start, on a
    // nonlinear crane. The converged linearization's shortfall stays at 0.198 whatever the
    // horizon; growing it 5 % at a time to the 13 326-sample cap took 247 s.
    let text = "[crane]\nrope_length = 9.496253966951945\ngravity = 23.165495283514478\n\
        [start]\nposition = 9.321805157149097\nvelocity = -0.09607609704149427\n\
        swing_angle = -0.00023051792525108613\nswing_rate = 0.023920454638286202\n\
        acceleration = -0.573265816993696\n\
        [target]\nposition = -14.84830946622899\n\
        [limits]\nswing_angle = 0.05309204271480217\nvelocity = 0.18064492028423831\n\
        acceleration = 0.7887436323172136\njerk = 6.966103810783902\n\
        [planner]\nsample_period = 1.0057157292174836\nno_overshoot = true\n\
        max_duration = 13402.805600400614\nmodel = \"nonlinear\"\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 1, "{doc}");
    assert_eq!(doc["status"], "solver_failure", "{doc}");
    let message = doc["message"].as_str().unwrap();
    assert!(message.contains("a longer plan does not help"), "{message}");
}

#[test]
fn a_fast_start_beside_the_target_is_proven_no_plan_at_the_cap_within_the_bounds() {
    // A soak case (seed 101, case 3481): 14 km/s at the start, 4 cm from the target, with
    // limits of 1e6 m/s and 1.8e4 m/s². The structured IPM's margin solves break down at
    // every horizon once their sign is decided, and Clarabel took 40 s on the LP at the
    // 40 000-sample cap (840 000 nonzeros); this was a solver failure after Clarabel's 4 s
    // per fallback. Answering with the last iterate that decided the sign proves it no plan
    // at the cap, as the reference path does in 40 s (`--method reference`).
    let text = "[crane]\nrope_length = 0.2928063844761792\ngravity = 9.81\n\
        [start]\nposition = -4.827800393947584\nvelocity = 14317.95048919604\n\
        swing_angle = -0.8148853376771945\nswing_rate = -2.4656202508536613\n\
        [target]\nposition = -4.868907707942439\n\
        [limits]\nswing_angle = 1.1031579373625804\nvelocity = 1000000.0\n\
        acceleration = 18088.575030114596\n\
        [planner]\nsample_period = 0.05528351454322588\nmax_duration = 2211.340581729035\n";
    let (doc, code) = plan_bounded(text);
    assert_proven_no_plan_at_the_cap(&doc, code);
    assert_eq!(doc["fallback_solves"], 0, "{doc}");
}

#[test]
fn a_jerk_bound_move_is_not_probed_far_above_its_minimum() {
    // A soak case (seed 101, case 2011): 1.2 m with only the jerk limit binding. From one
    // probe at 36 samples (margin 2.4e4) the rigid-body model guessed 5595 samples; the LPs
    // between there and N* = 265 took 11 of the plan's 14 s.
    let text = "[crane]\nrope_length = 8.214730573537395\ngravity = 9.81\n\
        [start]\nposition = -9.663675743562239\n\
        [target]\nposition = -10.84392301560793\n\
        [limits]\nswing_angle = 1.4201975924246668\nvelocity = 1000000.0\n\
        acceleration = 171469.10389993948\njerk = 3.6302769983930094\n\
        [planner]\nsample_period = 0.016328410350508367\nno_overshoot = true\n\
        max_duration = 583.1955609679343\nbetween_samples = true\n";
    let (doc, code) = plan_bounded(text);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(doc["samples"], 265);
    let largest = doc["solves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["samples"].as_u64().unwrap())
        .max()
        .unwrap();
    assert!(largest <= 4 * 265, "an LP at {largest} samples");
}

#[test]
fn a_start_no_horizon_can_rescue_is_proven_no_plan_by_the_lp_at_the_cap() {
    // A soak case (seed 505, case 4602): accelerating at 2.86 m/s² at the start with a jerk
    // limit of 2.3 m/s³, the swing passes its 0.0225 rad limit whatever follows; the margin
    // is 4.310 at 929 samples, at 1741, and at the 40 000-sample cap. Two equal margins now
    // send the search to the cap: 3 LPs. It probed 17 horizons near 7000 and 28 000 first
    // (16 s with the soak running beside it).
    let text = "[crane]
rope_length = 0.5389750397991576
gravity = 9.81
[start]
position = -8.872675278866407
velocity = -0.11123331450530777
swing_angle = 0.004212372860709318
swing_rate = 0.015859094888731516
acceleration = -2.858545379192215
[target]
position = -49.80727577290759
[limits]
swing_angle = 0.022457826570575826
velocity = 0.184219073779781
acceleration = 4.085055104831277
jerk = 2.3018222223990805
[planner]
sample_period = 0.22225118806414304
max_duration = 8890.047522565721
";
    let (doc, code) = plan_bounded(text);
    assert_proven_no_plan_at_the_cap(&doc, code);
    let probed: Vec<u64> = doc["solves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["samples"].as_u64().unwrap())
        .collect();
    assert_eq!(probed, [929, 1741, 40000], "{doc}");
}
