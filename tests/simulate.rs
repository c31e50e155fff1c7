//! The nonlinear simulation (`craneplan::analysis::simulate`, `craneplan simulate`) against independent
//! truth: the free pendulum's period and energy, RK4's convergence, the planner's own exact
//! solution on the linear pendulum, closed-form PD error dynamics, and the paper's numbers.

mod common;

use craneplan::analysis::simulate::{
    self, dynamics, simulate, simulate_trajectory, ControllerKind, Disturbance, DisturbanceKind,
    GainSource, Setup, Simulation, SimulationOptions,
};
use craneplan::crane::rk4;
use craneplan::io::problem_file;
use craneplan::problem::SwingModel;
use craneplan::{Error, PlanSettings, Problem, Status};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// The problem of an example and its simulation setup.
fn load(name: &str) -> (Problem, Setup) {
    let file = problem_file::load_with_setup(&common::example_path(name)).unwrap();
    (file.problem, file.setup)
}

fn run(problem: &Problem, setup: &Setup, options: SimulationOptions) -> Simulation {
    let outcome = simulate(problem, setup, &options, &PlanSettings::default()).unwrap();
    assert_eq!(outcome.plan.status(), Status::Optimal);
    outcome.simulation.unwrap()
}

fn open_loop() -> SimulationOptions {
    SimulationOptions::default()
}

fn pd() -> SimulationOptions {
    SimulationOptions {
        controller: ControllerKind::Pd,
        ..SimulationOptions::default()
    }
}

/// The free nonlinear pendulum `θ'' = −(g/l) sin θ` from rest at `θ0`, integrated with the
/// simulation's RK4 at step `h` for `steps` steps: `(θ, ω)` after every step (and at 0).
fn free_swing(l: f64, g: f64, theta0: f64, h: f64, steps: usize) -> Vec<[f64; 2]> {
    let f = |_: f64, y: &[f64; 2]| {
        let acc = dynamics::swing_acceleration(SwingModel::Nonlinear, l, g, y[0], 0.0);
        [y[1], acc]
    };
    let mut y = [theta0, 0.0];
    let mut out = Vec::with_capacity(steps + 1);
    out.push(y);
    for i in 0..steps {
        y = rk4::step(f, i as f64 * h, &y, h);
        out.push(y);
    }
    out
}

/// The step the simulation takes on the paper's case (1 ms).
fn paper_step() -> f64 {
    let (p, _) = load("paper-simulation");
    let w = (p.crane.gravity / p.crane.rope_length).sqrt();
    let n = simulate::steps_per_sample(p.planner.sample_period, w);
    p.planner.sample_period / n as f64
}

#[test]
fn the_step_is_a_whole_fraction_of_the_sample_period_of_at_most_1_ms() {
    assert_eq!(simulate::steps_per_sample(0.02, 2.86), 20);
    assert_eq!(simulate::steps_per_sample(0.1, 2.86), 100);
    assert_eq!(simulate::steps_per_sample(0.0005, 2.86), 1);
    // A fast loop refines it: h λ ≤ 0.1.
    assert_eq!(simulate::steps_per_sample(0.02, 1000.0), 200);
    assert!((paper_step() - 1e-3).abs() < 1e-15);
}

#[test]
fn the_small_oscillation_period_matches_the_series_to_1e_6() {
    // T(θ0) = 2π √(l/g) (1 + θ0²/16 + 11 θ0⁴/3072 + …); at θ0 = 0.01 the θ0⁴ term is 4e-11.
    let (l, g, theta0): (f64, f64, f64) = (1.2, 9.8, 0.01);
    let h = paper_step();
    let expected = 2.0 * PI * (l / g).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    let periods = 10.0;
    let run = free_swing(l, g, theta0, h, (periods * expected / h) as usize + 100);
    // Downward zero crossings, by linear interpolation between steps.
    let crossings: Vec<f64> = run
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0][0] > 0.0 && w[1][0] <= 0.0)
        .map(|(i, w)| (i as f64 + w[0][0] / (w[0][0] - w[1][0])) * h)
        .collect();
    assert!(crossings.len() >= 10, "{}", crossings.len());
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let rel = (measured / expected - 1.0).abs();
    eprintln!("period: measured {measured} s, series {expected} s, relative {rel:e}");
    assert!(
        rel < 1e-6,
        "period {measured} s vs {expected} s: relative {rel:e}"
    );
    // And the linear period alone is off by θ0²/16 = 6.25e-6: the test sees the nonlinearity.
    let linear = 2.0 * PI * (l / g).sqrt();
    assert!((measured / linear - 1.0) > 5e-6);
}

#[test]
fn the_free_pendulums_energy_is_conserved_over_50_periods_to_1e_9() {
    let (l, g, theta0): (f64, f64, f64) = (1.2, 9.8, 0.1);
    let h = paper_step();
    let period = 2.0 * PI * (l / g).sqrt();
    let run = free_swing(l, g, theta0, h, (50.0 * period / h) as usize);
    let energy = |y: &[f64; 2]| dynamics::swing_energy(SwingModel::Nonlinear, l, g, y[0], y[1]);
    let e0 = energy(&run[0]);
    let worst = run
        .iter()
        .map(|y| (energy(y) / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!("energy: worst relative drift over 50 periods {worst:e}");
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    // The amplitude from the energy is the release angle.
    let last = run.last().unwrap();
    let amp = dynamics::swing_amplitude(SwingModel::Nonlinear, l, g, last[0], last[1]);
    assert!((amp - theta0).abs() < 1e-10, "{amp}");
}

#[test]
fn halving_the_step_changes_the_paper_case_by_less_than_1e_9_rad() {
    let (problem, setup) = load("paper-simulation");
    let (_, optimal) = common::optimal(&problem);
    let tr = &optimal.trajectory;
    let at = |n: usize| {
        let options = SimulationOptions {
            steps_per_sample: Some(n),
            ..SimulationOptions::default()
        };
        simulate_trajectory(&problem, &setup, tr, &options).unwrap()
    };
    let (coarse, fine) = (at(20), at(40));
    assert!((coarse.step - 1e-3).abs() < 1e-15);
    let worst = coarse
        .trajectory
        .run
        .theta
        .iter()
        .zip(&fine.trajectory.run.theta)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "halving h: theta {worst:e} rad, max swing {:e}, residual {:e}",
        (coarse.max_swing - fine.max_swing).abs(),
        (coarse.residual_swing - fine.residual_swing).abs()
    );
    assert!(worst < 1e-9, "theta differs by {worst:e} rad");
    assert!((coarse.max_swing - fine.max_swing).abs() < 1e-9);
    assert!((coarse.residual_swing - fine.residual_swing).abs() < 1e-9);
}

#[test]
fn open_loop_the_small_angle_plan_overswings_the_nonlinear_pendulum() {
    // Measured: max |θ| = 0.100240 rad (0.24 % over the 0.1 rad limit the plan keeps on the
    // linear model), residual swing 7.76e-4 rad. An independent pure-Python RK4 (100 steps per
    // sample, no interpolation) on the plan's JSON gives 0.1002403 and 7.7644e-4.
    let (problem, setup) = load("paper-simulation");
    let sim = run(&problem, &setup, open_loop());
    eprintln!(
        "open loop, paper case: max swing {} rad, residual {} rad, arrival {:?} s",
        sim.max_swing, sim.residual_swing, sim.arrival_time
    );
    assert_eq!(sim.controller, ControllerKind::OpenLoop);
    assert_eq!(sim.pendulum, SwingModel::Nonlinear);
    assert!(
        sim.max_swing > problem.limits.swing_angle * 1.001,
        "{}",
        sim.max_swing
    );
    assert!((sim.max_swing - 0.100240).abs() < 2e-5, "{}", sim.max_swing);
    // So the run fails on the swing alone: the trolley follows the plan, which keeps the
    // velocity and acceleration limits, and arrives.
    assert!(!sim.limits_kept.swing, "{:?}", sim.limits_kept);
    assert!(sim.limits_kept.velocity && sim.limits_kept.acceleration);
    assert!(!sim.limits_kept.all());
    assert!(!sim.passed);
    let (_, optimal) = common::optimal(&problem);
    let ver = optimal.verification;
    assert!((sim.max_velocity - ver.max_velocity_continuous).abs() < 1e-9);
    assert!((sim.max_acceleration - ver.max_acceleration).abs() < 1e-12);
    assert!(
        (sim.residual_swing - 7.76e-4).abs() < 5e-5,
        "{}",
        sim.residual_swing
    );
    assert_eq!(sim.max_tracking_error, 0.0);
    assert!((sim.planned_arrival_time - 7.68).abs() < 1e-9);
    let arrival = sim.arrival_time.unwrap();
    assert!(arrival <= 7.68 + 1e-9 && arrival > 7.6, "{arrival}");
    // The window: planned arrival plus 3 pendulum periods, in whole samples.
    let settle = 3.0 * 2.0 * PI * (1.2f64 / 9.8).sqrt();
    assert!((sim.settle_window - settle).abs() < 1e-12);
    assert!(sim.end_time >= 7.68 + settle && sim.end_time < 7.68 + settle + 0.02 + 1e-9);
    assert_eq!(
        sim.trajectory.run.t.len(),
        (sim.end_time / 0.02).round() as usize + 1
    );
    assert!(sim.notes.is_empty(), "{:?}", sim.notes);
}

#[test]
fn with_the_linear_pendulum_the_simulation_reproduces_the_plan_to_1e_8() {
    let (problem, setup) = load("paper-simulation");
    let (_, optimal) = common::optimal(&problem);
    let tr = &optimal.trajectory;
    let options = SimulationOptions {
        pendulum: SwingModel::Linear,
        ..SimulationOptions::default()
    };
    let sim = simulate_trajectory(&problem, &setup, tr, &options).unwrap();
    let worst = tr
        .theta
        .iter()
        .zip(&sim.trajectory.run.theta)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("linear pendulum vs plan: theta {worst:e} rad");
    assert!(worst < 1e-8, "theta differs from the plan by {worst:e} rad");
    let worst_omega = tr
        .omega
        .iter()
        .zip(&sim.trajectory.run.omega)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst_omega < 1e-8, "{worst_omega:e}");
    // The plan ends at rest with no swing, and keeps the limit.
    assert!(sim.residual_swing < 1e-8, "{}", sim.residual_swing);
    assert!(sim.max_swing <= problem.limits.swing_angle * (1.0 + 1e-6));
    // On the model it was planned for, the plan passes.
    assert!(sim.limits_kept.all(), "{:?}", sim.limits_kept);
    assert!(sim.passed);
}

#[test]
fn pd_tracking_on_the_experimental_crane_arrives_near_the_computed_time() {
    // The paper measured 6.935 s on its testbed against 6.900 s computed; craneplan computes
    // 6.92 s (see the README), and the simulated PD loop arrives at 6.915 s (within 1 mm and
    // 1 mm/s from then on).
    let (problem, setup) = load("paper-experiment");
    let sim = run(&problem, &setup, pd());
    let arrival = sim.arrival_time.unwrap();
    eprintln!(
        "pd, experiment: arrival {arrival} s (planned {} s), tracking {:e} m, swing {} rad, residual {:e} rad",
        sim.planned_arrival_time, sim.max_tracking_error, sim.max_swing, sim.residual_swing
    );
    assert!((sim.planned_arrival_time - 6.92).abs() < 1e-9);
    assert!(
        (arrival / 6.92 - 1.0).abs() < 0.02,
        "arrival {arrival} s vs 6.92 s"
    );
    assert!((arrival - 6.915).abs() < 0.005, "{arrival}");
    let gains = sim.gains.unwrap();
    assert_eq!(gains.source, GainSource::Default);
    // Default gains: critically damped for M + m = 8 kg at 5 √(g/l).
    let wc = 5.0 * (9.8f64 / 0.75).sqrt();
    assert!((gains.kp - 8.0 * wc * wc).abs() < 1e-9 && (gains.kd - 16.0 * wc).abs() < 1e-9);
    // The feedforward knows the model: the tracking error is rounding, and the swing is the
    // open-loop swing.
    assert!(sim.max_tracking_error < 1e-9, "{}", sim.max_tracking_error);
    let open = run(&problem, &setup, open_loop());
    assert!((sim.max_swing - open.max_swing).abs() < 1e-9);
    assert!(sim.max_swing < problem.limits.swing_angle);
    assert!(sim.disturbance.is_none());
    // It keeps every limit and arrives: passed.
    assert!(sim.limits_kept.all(), "{:?}", sim.limits_kept);
    assert!(sim.passed);
    assert!(sim.max_velocity <= problem.limits.velocity * (1.0 + 1e-6));
    assert!(sim.max_acceleration <= problem.limits.acceleration * (1.0 + 1e-6));
}

#[test]
fn a_plan_made_for_the_nonlinear_pendulum_keeps_the_limit_on_it() {
    // planner.model = "nonlinear" refines the plan on eq. (1) with its own RK4 check; this
    // integrator agrees: within 0.1 rad (0.099615 measured at T = 0.1 s) and no residual swing.
    let (mut problem, setup) = load("paper-simulation");
    problem.planner.sample_period = 0.1;
    problem.planner.model = SwingModel::Nonlinear;
    let sim = run(&problem, &setup, open_loop());
    eprintln!(
        "nonlinear plan, T = 0.1: max swing {} rad, residual {:e} rad",
        sim.max_swing, sim.residual_swing
    );
    assert!(
        sim.max_swing <= problem.limits.swing_angle * (1.0 + 1e-6),
        "{}",
        sim.max_swing
    );
    assert!(sim.residual_swing < 1e-6, "{}", sim.residual_swing);
    assert!(sim.passed, "{:?}", sim.limits_kept);
    // The small-angle plan at the same T does not come to rest on eq. (1).
    problem.planner.model = SwingModel::Linear;
    let small_angle = run(&problem, &setup, open_loop());
    assert!(
        small_angle.residual_swing > 5e-4,
        "{}",
        small_angle.residual_swing
    );
}

fn with_disturbance(
    kind: DisturbanceKind,
    time: f64,
    force: f64,
    duration: f64,
) -> (Problem, Setup) {
    let (problem, mut setup) = load("paper-experiment");
    setup.disturbance = Some(Disturbance::new(kind, time, force, duration));
    (problem, setup)
}

#[test]
fn an_impulse_is_rejected_as_the_closed_form_error_dynamics_say() {
    // Under F = F_ff + kp e + kd e', δ = x − x_d obeys M_eff δ'' + kd δ' + kp δ = F_dist with
    // M_eff = M + m sin²θ (within 1.5e-4 of M here); measured and closed-form peaks agree to 3e-6. For a pulse of F for d seconds the
    // overdamped solution is a difference of two step responses.
    let (force, time, duration) = (20.0, 2.0, 0.05);
    let (problem, setup) = with_disturbance(DisturbanceKind::Impulse, time, force, duration);
    let sim = run(&problem, &setup, pd());
    let quiet = run(&problem, &load("paper-experiment").1, pd());
    let g = sim.gains.unwrap();
    let mass = setup.masses.trolley_mass;
    let (b, c) = (g.kd / mass, g.kp / mass);
    let disc = (b * b - 4.0 * c).sqrt();
    let (r1, r2) = (0.5 * (-b + disc), 0.5 * (-b - disc));
    let step = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            force / g.kp * (1.0 + (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r1 - r2))
        }
    };
    let peak = (0..20_000)
        .map(|i| {
            let t = i as f64 * 1e-4;
            (step(t) - step(t - duration)).abs()
        })
        .fold(0.0, f64::max);
    let rel = (sim.max_tracking_error / peak - 1.0).abs();
    eprintln!(
        "impulse: tracking error {} m, closed form {peak} m, arrival {:?} s",
        sim.max_tracking_error, sim.arrival_time
    );
    assert!(
        rel < 1e-3,
        "tracking error {} vs closed form {peak}",
        sim.max_tracking_error
    );
    // It changed the response: the swing and the residual swing, not only the trolley.
    assert!(sim.max_tracking_error > 1e-3 && quiet.max_tracking_error < 1e-9);
    assert!((sim.residual_swing - quiet.residual_swing).abs() > 1e-4);
    // And the loop still arrives, on time: the pulse at 2 s is long forgotten at 6.9 s.
    let arrival = sim.arrival_time.unwrap();
    assert!(
        (arrival - quiet.arrival_time.unwrap()).abs() < 0.02,
        "{arrival}"
    );
    assert!(sim.final_position_error.unwrap().abs() < 1e-9);
}

#[test]
fn a_step_force_leaves_the_steady_error_force_over_kp() {
    // No integral action: a constant F_dist holds the trolley at x − x_f = F_dist / kp. A
    // small force stays within the 1 mm arrival tolerance and the crane arrives; a larger one
    // does not, and the report says so instead of pretending.
    let (problem, quiet_setup) = load("paper-experiment");
    let quiet = run(&problem, &quiet_setup, pd());
    for (force, arrives) in [(2.0, true), (10.0, false), (-10.0, false)] {
        let (problem, setup) = with_disturbance(DisturbanceKind::Step, 3.0, force, 0.05);
        let sim = run(&problem, &setup, pd());
        let kp = sim.gains.unwrap().kp;
        let expected = force / kp;
        let rel = (sim.final_position_error.unwrap() / expected - 1.0).abs();
        eprintln!(
            "step {force} N: steady error {} m, F/kp {expected} m, arrival {:?}",
            sim.final_position_error.unwrap(),
            sim.arrival_time
        );
        assert!(
            rel < 1e-6,
            "{force} N: steady error {} m vs F/kp = {expected} m",
            sim.final_position_error.unwrap()
        );
        assert!(sim.final_velocity.abs() < 1e-9);
        assert!(sim.max_tracking_error >= expected.abs() * (1.0 - 1e-6));
        assert_eq!(sim.arrival_time.is_some(), arrives, "{force} N");
        // A run that does not arrive fails, whatever limits it keeps.
        if !arrives {
            assert!(!sim.passed, "{force} N");
        }
        assert!(
            (sim.residual_swing - quiet.residual_swing).abs() > 1e-4,
            "the step jolts the payload"
        );
        if arrives {
            let t = sim.arrival_time.unwrap();
            assert!((t - quiet.arrival_time.unwrap()).abs() < 0.02, "{t}");
        }
    }
    // A step after the plan's end extends the window so the settling is seen.
    let (late, late_setup) = with_disturbance(DisturbanceKind::Step, 9.0, 2.0, 0.05);
    let sim = run(&late, &late_setup, pd());
    assert!(sim.end_time >= 9.0 + sim.settle_window);
    assert!((sim.final_position_error.unwrap() * sim.gains.unwrap().kp / 2.0 - 1.0).abs() < 1e-6);
    // Open loop, the trolley follows the plan whatever pushes it; a note says so.
    let open = run(&late, &late_setup, open_loop());
    assert!(
        open.disturbance.is_none() && open.notes.len() == 1,
        "{:?}",
        open.notes
    );
}

#[test]
fn a_bad_setup_or_option_is_an_error() {
    let (problem, mut setup) = load("paper-experiment");
    let zero = SimulationOptions {
        steps_per_sample: Some(0),
        ..SimulationOptions::default()
    };
    match simulate(&problem, &setup, &zero, &PlanSettings::default()) {
        Err(Error::InvalidOption { option, .. }) => {
            assert_eq!(option, "SimulationOptions::steps_per_sample")
        }
        other => panic!("expected InvalidOption, got {other:?}"),
    }
    setup.masses.trolley_mass = -1.0;
    match simulate(&problem, &setup, &pd(), &PlanSettings::default()) {
        Err(Error::InvalidParameter { key, value, .. }) => {
            assert_eq!((key.as_str(), value.as_str()), ("crane.trolley_mass", "-1"))
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
    let (_, optimal) = common::optimal(&problem);
    assert!(simulate_trajectory(&problem, &setup, &optimal.trajectory, &pd()).is_err());
}

// The command line.

fn write_problem(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("problem.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// An example's path as an argument.
fn example(name: &str) -> String {
    common::example_path(name).to_str().unwrap().to_string()
}

#[test]
fn cli_json_has_the_interface_fields() {
    let file = example("paper-experiment");
    let run = common::craneplan(["simulate", &file, "--controller", "pd", "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = common::json(&run.stdout);
    for key in [
        "max_swing",
        "residual_swing",
        "arrival_time",
        "max_tracking_error",
        "max_velocity",
        "max_acceleration",
        "planned_arrival_time",
        "step",
        "sample_period",
        "settle_window",
        "end_time",
    ] {
        assert!(doc[key].is_f64(), "{key}: {}", doc[key]);
    }
    assert_eq!(doc["craneplan_version"], craneplan::VERSION);
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["passed"], true);
    for limit in ["swing", "velocity", "acceleration"] {
        assert_eq!(doc["limits_kept"][limit], true, "{limit}");
    }
    assert_eq!(doc["controller"], "pd");
    assert_eq!(doc["pendulum"], "nonlinear");
    assert!(doc["gains"]["kp"].is_f64() && doc["gains"]["kd"].is_f64());
    assert_eq!(doc["gains"]["source"], "default");
    let tr = &doc["trajectory"];
    let len = tr["t"].as_array().unwrap().len();
    for col in ["t", "x", "v", "theta", "omega", "a", "x_ref"] {
        assert_eq!(tr[col].as_array().unwrap().len(), len, "{col}");
    }
    let t = tr["t"].as_array().unwrap();
    assert!((t[1].as_f64().unwrap() - 0.02).abs() < 1e-12);
    assert!((doc["planned_arrival_time"].as_f64().unwrap() - 6.92).abs() < 1e-9);

    // Open loop is the default; its gains are null.
    let run = common::craneplan(["simulate", &file, "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = common::json(&run.stdout);
    assert_eq!(doc["controller"], "open-loop");
    assert!(doc["gains"].is_null());
    assert_eq!(doc["max_tracking_error"], 0.0);
    assert_eq!(doc["passed"], true);
}

#[test]
fn cli_open_loop_on_the_paper_case_fails_on_the_swing() {
    // 0.10024 rad on eq. (1) > 0.1 rad: exit 1, and the report says which limit.
    let file = example("paper-simulation");
    let run = common::craneplan(["simulate", &file, "--format", "json"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    let doc = common::json(&run.stdout);
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["passed"], false);
    assert_eq!(doc["limits_kept"]["swing"], false);
    assert_eq!(doc["limits_kept"]["velocity"], true);
    assert_eq!(doc["limits_kept"]["acceleration"], true);
    assert!(doc["arrival_time"].is_f64());
    let max_swing = doc["max_swing"].as_f64().unwrap();
    assert!((max_swing - 0.100240).abs() < 2e-5, "{max_swing}");
    let run = common::craneplan(["simulate", &file]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stdout.contains("failed: breaks the swing limit"),
        "{}",
        run.stdout
    );
}

#[test]
fn cli_gains_from_the_problem_and_a_readable_table() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::example_path("paper-experiment")).unwrap()
        + "\n[controller]\nkp = 500.0\nkd = 120.0\n";
    let file = write_problem(dir.path(), &text);
    // The gains are in the setup, not in the problem.
    let loaded = problem_file::load_with_setup(&file).unwrap();
    let gains = loaded.setup.controller.unwrap();
    assert_eq!((gains.kp, gains.kd), (500.0, 120.0));
    assert_eq!(loaded.problem, problem_file::load(&file).unwrap());
    let run = common::craneplan([
        "simulate".as_ref(),
        file.as_os_str(),
        "--controller".as_ref(),
        "pd".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let stdout = &run.stdout;
    assert!(
        stdout.contains("kp = 500.0000 N/m, kd = 120.0000 N s/m (from the problem)"),
        "{stdout}"
    );
    for label in [
        "arrival time",
        "planned arrival",
        "max |swing|",
        "residual swing",
        "theta [deg]",
        "x_ref [m]",
        "passed: keeps every limit and arrives",
    ] {
        assert!(stdout.contains(label), "{label}: {stdout}");
    }
}

#[test]
fn cli_exit_codes_no_plan_bad_input_and_bad_plot_extension() {
    let dir = tempfile::tempdir().unwrap();
    // No plan within 3 s for a 10 m move: exit 1 with the planner's message.
    let text = std::fs::read_to_string(common::example_path("paper-simulation")).unwrap()
        + "max_duration = 3.0\n";
    let file = write_problem(dir.path(), &text);
    let file = file.to_str().unwrap();
    let run = common::craneplan(["simulate", file]);
    assert_eq!(run.code, Some(1), "{}{}", run.stdout, run.stderr);
    assert!(
        run.stderr.contains("no plan arrives within"),
        "{}",
        run.stderr
    );
    let run = common::craneplan(["simulate", file, "--format", "json"]);
    assert_eq!(run.code, Some(1));
    let doc = common::json(&run.stdout);
    assert_eq!(doc["status"], "infeasible");
    assert!(doc["message"].is_string());
    assert_eq!(doc["craneplan_version"], craneplan::VERSION);

    // Bad input: exit 2.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[crane]\nrope_lenght = 1.2\n").unwrap();
    let run = common::craneplan(["simulate", bad.to_str().unwrap()]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr.contains("did you mean crane.rope_length"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.starts_with("craneplan: "), "{}", run.stderr);
    let run = common::craneplan(["simulate", "no/such/file.toml"]);
    assert_eq!(run.code, Some(2));
    let good = example("paper-experiment");
    let run = common::craneplan(["simulate", &good, "--controller", "lqr"]);
    assert_eq!(run.code, Some(2));

    // A bad plot extension is refused before any work.
    let pdf = dir.path().join("run.pdf");
    let run = common::craneplan(["simulate", &good, "--plot", pdf.to_str().unwrap()]);
    assert_eq!(run.code, Some(2));
    assert!(run.stdout.is_empty());
    assert!(
        run.stderr.contains("must end in .svg or .png"),
        "{}",
        run.stderr
    );
    assert!(!pdf.exists());
}

#[test]
fn cli_plot_draws_the_plan_and_the_simulated_run() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("run.svg");
    let file = example("paper-experiment");
    let run = common::craneplan([
        "simulate",
        &file,
        "--controller",
        "pd",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..80.min(text.len())]);
    for name in [">\nplan\n</text>", ">\nsimulated\n</text>", "theta [deg]"] {
        assert!(text.contains(name), "{name}");
    }
    // The title names the file, the plan's arrival time and the verdict.
    let title = format!(
        "{file}: plan arriving at 6.92 s and simulated run (nonlinear pendulum, PD control), passed"
    );
    assert!(text.contains(&title), "no title {title:?}");
    // The plan (first colour) is solid: one line per panel and its legend swatch; the
    // simulated run (second colour) is dashed over it, each dash a line of its own.
    let lines = |colour: &str| text.matches(&format!("stroke=\"{colour}\"")).count();
    let (plan, simulated) = (lines("#1F77B4"), lines("#D62728"));
    assert_eq!(plan, 5, "plan lines");
    assert!(simulated > 20 * plan, "{simulated} simulated dashes");
}
