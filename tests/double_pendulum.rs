//! The double pendulum (a hook that swings too) planned end to end: the issue's case, the
//! two methods, the outputs, the refusals, and random cranes.

mod common;

use common::{craneplan, example_path, json};
use craneplan::problem::{Crane, Limits};
use craneplan::{plan_by, Method, Problem, Status};
use proptest::prelude::*;
use serde_json::Value;

fn column(doc: &Value, name: &str) -> Vec<f64> {
    doc["trajectory"][name]
        .as_array()
        .unwrap_or_else(|| panic!("no column {name}"))
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// `craneplan <command> <file> <args> --format json`, which must exit with `code`: its output.
fn cli_json(command: &str, file: &std::path::Path, args: &[&str], code: i32) -> Value {
    use std::ffi::OsStr;
    let mut all: Vec<&OsStr> = vec![OsStr::new(command), file.as_os_str()];
    all.extend(args.iter().map(OsStr::new));
    all.extend([OsStr::new("--format"), OsStr::new("json")]);
    let run = craneplan(all);
    assert_eq!(
        run.code,
        Some(code),
        "{command} {}: {}",
        file.display(),
        run.stderr
    );
    json(&run.stdout)
}

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The nonlinear double pendulum (this test's own Lagrangian, RK4 with 50 steps per sample)
/// under the trolley accelerations `a`, each held for `dt`; returns the largest angle over
/// the motion and the residual after it, `max |θ_i|, |ω_i|` at the end.
fn run_nonlinear(a: &[f64], dt: f64, [l1, l2, m1, m2, g]: [f64; 5]) -> (f64, f64) {
    let rates = |y: [f64; 4], acc: f64| {
        let [t1, w1, t2, w2] = y;
        let (s12, c12) = (t1 - t2).sin_cos();
        // [[(m1+m2) l1, m2 l2 c12], [l1 c12, l2]] [θ1'', θ2''] = [r1, r2]
        let r1 = -m2 * l2 * s12 * w2 * w2 - (m1 + m2) * (g * t1.sin() + acc * t1.cos());
        let r2 = l1 * s12 * w1 * w1 - g * t2.sin() - acc * t2.cos();
        let (m11, m12, m21, m22) = ((m1 + m2) * l1, m2 * l2 * c12, l1 * c12, l2);
        let det = m11 * m22 - m12 * m21;
        [
            w1,
            (r1 * m22 - m12 * r2) / det,
            w2,
            (m11 * r2 - m21 * r1) / det,
        ]
    };
    let steps = 50;
    let h = dt / steps as f64;
    let mut y = [0.0; 4];
    let mut peak = 0.0f64;
    for &acc in a {
        for _ in 0..steps {
            y = common::rk4_step(|_, y| rates(y, acc), 0.0, y, h);
            peak = peak.max(y[0].abs()).max(y[2].abs());
        }
    }
    (peak, y.iter().fold(0.0f64, |m, v| m.max(v.abs())))
}

#[test]
fn the_issues_double_pendulum_arrives_in_12_05_s_on_both_methods_with_a_proof() {
    // l1 = 5 m, l2 = 1.5 m, hook 1 kg, payload 4 kg, 10 m at v <= 1, a <= 0.5, swing <= 0.1,
    // T = 0.05: the issue's independent calculation finds 12.05 s.
    let file = example_path("double-pendulum");
    for method in ["fast", "reference"] {
        let doc = cli_json("plan", &file, &["--method", method], 0);
        assert_eq!(doc["samples"], 241, "{method}");
        assert!(readme().contains("**12.05 s (241 samples)** on both methods"));
        assert_eq!(doc["arrival_time"], 12.05, "{method}");
        assert_eq!(doc["infeasible_samples"], 240, "{method}");
        assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{method}");
        // Both angles are columns, both within the limit, both at rest at the end.
        let (theta, theta2, omega2) = (
            column(&doc, "theta"),
            column(&doc, "theta2"),
            column(&doc, "omega2"),
        );
        assert!(max_abs(&theta) <= 0.1 * (1.0 + 1e-6));
        assert!(max_abs(&theta2) <= 0.1 * (1.0 + 1e-6));
        // The payload's angle is the one the limit holds here.
        assert!(max_abs(&theta2) > 0.0995, "{}", max_abs(&theta2));
        assert!(theta2.last().unwrap().abs() < 1e-9 && omega2.last().unwrap().abs() < 1e-9);
        let mut keys: Vec<&str> = doc["trajectory"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            ["a", "omega", "omega2", "t", "theta", "theta2", "v", "x"]
        );
    }
}

#[test]
fn the_double_pendulum_in_the_jerk_model_gets_the_same_proven_minimum_on_both_methods() {
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap();
    let limits = "[limits]\n";
    assert!(text.contains(limits));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("jerk.toml");
    std::fs::write(&path, text.replace(limits, "[limits]\njerk = 1.0\n")).unwrap();
    for method in ["fast", "reference"] {
        let doc = cli_json("plan", &path, &["--method", method], 0);
        assert_eq!(doc["model"], "jerk");
        assert_eq!(doc["samples"], 251, "{method}");
        assert_eq!(doc["arrival_time"], 12.55, "{method}");
        assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{method}");
        assert!(max_abs(&column(&doc, "theta2")) <= 0.1 * (1.0 + 1e-6));
        assert!(max_abs(&column(&doc, "jerk")) <= 1.0 * (1.0 + 1e-6));
    }
    let readme = readme();
    assert!(readme.contains("it takes\n**12.55 s (251 samples)**"));
}

#[test]
fn jerk_model_soak_cases_start_their_search_at_the_jerk_limited_bound() {
    // Soak seed 21 (all double pendulums): cases 2219 (a 10 mm move from rest) and 1968
    // (6 mm from a moving start decelerating at 1.29 m/s²) ended in solver failures: their
    // searches began near the bound without the jerk limit (53 and 25 samples), where the
    // margins are 1e8 and no backend answers. From the S-curve bound (rest) and |a0|/j_max
    // (moving), 2219 plans in 774 samples, as the reference path finds, and 1968 is proven
    // to have no plan within its cap.
    // The cases as the soak saved them (`--save`).
    let at_rest = craneplan::io::problem_file::parse(SOAK_21_2219)
        .unwrap()
        .problem;
    let plan = plan_by(&at_rest, Method::Fast).unwrap();
    assert_eq!(plan.status(), Status::Optimal, "{:?}", plan.message());
    let optimal = plan.optimal().unwrap();
    assert_eq!(optimal.certificate.samples, 774);
    assert!(
        optimal
            .certificate
            .infeasibility
            .as_ref()
            .unwrap()
            .farkas
            .proven
    );
    let moving = craneplan::io::problem_file::parse(SOAK_21_1968)
        .unwrap()
        .problem;
    let plan = plan_by(&moving, Method::Fast).unwrap();
    assert_eq!(plan.status(), Status::Infeasible, "{:?}", plan.message());
}

const SOAK_21_2219: &str = r#"
[crane]
rope_length = 7.390208532341104
gravity = 9.81
rigging_length = 5.699191406788249
hook_mass = 2.141932887111828
payload_mass = 0.15524431377482958

[start]
position = -7.988700790829277
velocity = 0.0
swing_angle = 0.0
swing_rate = 0.0
acceleration = 0.0

[target]
position = -7.978286710375246

[limits]
swing_angle = 0.09811593703973677
velocity = 0.1683762992033116
acceleration = 1.5567434066141346
jerk = 4.125732108274408

[planner]
sample_period = 0.004091792638943826
no_overshoot = false
max_duration = 17.000935187646096
between_samples = false
model = "linear"
"#;

const SOAK_21_1968: &str = r#"
[crane]
rope_length = 9.38401485309779
gravity = 9.81
rigging_length = 2.383616588778407
hook_mass = 2.301116496634353
payload_mass = 9.696458767311125

[start]
position = -1.468511709337502
velocity = -0.0015748998666258978
swing_angle = 0.0
swing_rate = 0.0
acceleration = -1.2929961306656654

[target]
position = -1.462433816515335

[limits]
swing_angle = 0.3187345312102968
velocity = 0.5280501231538527
acceleration = 1.9001664891297898
jerk = 0.5331952114119289

[planner]
sample_period = 0.004558904898241563
no_overshoot = true
max_duration = 28.940683450166254
between_samples = false
model = "linear"
"#;

#[test]
fn the_plan_holds_on_the_nonlinear_double_pendulum_and_a_single_pendulum_plan_does_not() {
    let parameters = [5.0, 1.5, 1.0, 4.0, 9.81];
    let doc = cli_json("plan", &example_path("double-pendulum"), &[], 0);
    let a = column(&doc, "a");
    let (peak, residual) = run_nonlinear(&a[..a.len() - 1], 0.05, parameters);
    // Planned on the linearization: within 1 % of the limit and nearly at rest on the
    // nonlinear crane (angles of 0.1 rad differ from their sines by 0.17 %).
    assert!(peak < 0.101, "{peak}");
    assert!(residual < 2e-3, "{residual}");

    // The paper's single pendulum at the total length 6.5 m, planned as if the hook did not
    // swing, leaves both modes swinging on the same crane.
    let mut single = std::fs::read_to_string(example_path("double-pendulum")).unwrap();
    for key in ["rigging_length", "hook_mass", "payload_mass"] {
        single = single
            .lines()
            .filter(|l| !l.starts_with(key))
            .collect::<Vec<_>>()
            .join("\n");
    }
    let single = single.replace("rope_length = 5.0", "rope_length = 6.5");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("single.toml");
    std::fs::write(&path, single).unwrap();
    let a = column(&cli_json("plan", &path, &[], 0), "a");
    let (_, residual_single) = run_nonlinear(&a[..a.len() - 1], 0.05, parameters);
    eprintln!("residual on the nonlinear double pendulum: {residual} (double plan), {residual_single} (single plan at 6.5 m), peak {peak}");
    assert!(
        residual_single > 10.0 * residual && residual_single > 5e-3,
        "{residual_single} vs {residual}"
    );
}

#[test]
fn compare_runs_every_method_on_the_double_pendulum() {
    // The issue's case: two-mode ZV shaping takes about 15 s, the minimum-time plan 12.05 s.
    let doc = cli_json("compare", &example_path("double-pendulum"), &[], 0);
    let methods = doc["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["mttp", "bang-bang", "zv-zv", "zvd-zvd", "single-pendulum"]
    );
    let method = |name: &str| methods.iter().find(|m| m["name"] == name).unwrap();
    let f = |m: &Value, key: &str| m[key].as_f64().unwrap();
    let mttp = method("mttp");
    assert_eq!(f(mttp, "arrival_time"), 12.05);
    assert!(f(mttp, "residual_swing") < 1e-9);
    assert!(mttp["satisfies"]["swing"].as_bool().unwrap());
    // The normal modes from the characteristic equation, written out here:
    // m1 l1 l2 λ² − (m1+m2) g (l1+l2) λ + (m1+m2) g² = 0.
    let (l1, l2, m1, m2, g) = (5.0f64, 1.5f64, 1.0f64, 4.0f64, 9.81f64);
    let (qa, qb, qc) = (m1 * l1 * l2, -(m1 + m2) * g * (l1 + l2), (m1 + m2) * g * g);
    let root = (qb * qb - 4.0 * qa * qc).sqrt();
    let modes = [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)].map(f64::sqrt);
    // The rigid move (10 m at 1 m/s and 0.5 m/s²: 12 s), delayed by half a period of each
    // mode for ZV and a whole period for ZVD, and nothing left swinging on either mode.
    let pi = std::f64::consts::PI;
    for (name, periods) in [("zv-zv", 1.0), ("zvd-zvd", 2.0)] {
        let m = method(name);
        let expected = 12.0 + periods * modes.iter().map(|w| pi / w).sum::<f64>();
        assert!(
            (f(m, "arrival_time") - expected).abs() < 1e-6,
            "{name}: {} vs {expected}",
            f(m, "arrival_time")
        );
        assert!(
            f(m, "residual_swing") < 1e-9,
            "{name}: {}",
            f(m, "residual_swing")
        );
        assert!(m["satisfies"]["swing"].as_bool().unwrap());
    }
    assert!((f(method("zv-zv"), "arrival_time") - 15.0).abs() < 0.01);
    // Planned for one rope of 6.5 m, the plan breaks the swing limit on the real crane and
    // leaves it swinging.
    let single = method("single-pendulum");
    assert!(!single["satisfies"]["swing"].as_bool().unwrap());
    assert!(
        f(single, "residual_swing") > 0.02,
        "{}",
        f(single, "residual_swing")
    );
    let readme = readme();
    assert!(readme.contains("two-mode ZV shaping takes **15.00 s**"));
    assert!(readme.contains("two-mode ZVD 18.00 s"));
    assert!((f(method("zvd-zvd"), "arrival_time") - 18.0).abs() < 0.005);
    assert!(readme.contains("leaves it swinging (1.43°)"));
    let residual = f(single, "residual_swing").to_degrees();
    assert!((residual - 1.43).abs() < 0.005, "{residual}");
}

#[test]
fn the_plan_simulated_on_the_double_pendulum_keeps_its_limits_and_comes_to_rest() {
    use craneplan::analysis::simulate::{simulate, Setup, SimulationOptions};
    use craneplan::problem::SwingModel;
    let problem = common::example("double-pendulum");
    // On the linearized double pendulum the simulation's own RK4 reproduces the plan: both
    // angles within the limit, and both modes at rest.
    let linear = SimulationOptions {
        pendulum: SwingModel::Linear,
        ..SimulationOptions::default()
    };
    let outcome = simulate(&problem, &Setup::default(), &linear, &Default::default()).unwrap();
    let sim = outcome.simulation.unwrap();
    assert!(sim.passed, "{sim:?}");
    assert!(sim.residual_swing < 1e-6, "{}", sim.residual_swing);
    assert!(sim.max_swing <= 0.1 * (1.0 + 1e-6) && sim.max_swing > 0.0995);
    assert!(sim.trajectory.run.theta2.is_some());
    // On the nonlinear double pendulum the plan still keeps the limit and leaves under
    // 1e-3 rad, as the CLI reports.
    let sim = &cli_json("simulate", &example_path("double-pendulum"), &[], 0);
    let residual = sim["residual_swing"].as_f64().unwrap();
    assert!(residual < 1e-3 && residual > 1e-5, "{residual}");
    assert_eq!(sim["passed"], true);
    let readme = readme();
    let quoted = format!(
        "leaves a residual swing of {} rad",
        craneplan::numbers::sci(residual, 2)
    );
    assert!(readme.contains(&quoted), "README should say: {quoted}");
}

#[test]
fn evaluate_judges_both_angles_simulated_from_the_recorded_trolley_motion() {
    // compare's sampled motions, with only t, x, v, a kept, evaluated on the double pendulum:
    // the minimum-time plan passes at 100 %, the single-rope plan breaks the swing limit,
    // as compare measured it.
    let dir = tempfile::tempdir().unwrap();
    let file = example_path("double-pendulum");
    let run = craneplan([
        "compare".as_ref(),
        file.as_os_str(),
        "--trajectories".as_ref(),
        dir.path().as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let evaluate = |name: &str| {
        let text = std::fs::read_to_string(dir.path().join(format!("{name}.csv"))).unwrap();
        let kept: String = text
            .lines()
            .map(|line| {
                let cells: Vec<&str> = line.split(',').collect();
                // t, x, v, theta, omega, theta2, omega2, a
                format!("{},{},{},{}\n", cells[0], cells[1], cells[2], cells[7])
            })
            .collect();
        let path = dir.path().join(format!("{name}-trolley.csv"));
        std::fs::write(&path, kept).unwrap();
        let (code, report) = common::evaluate_json(&file, &path);
        (report, code)
    };
    let (mttp, code) = evaluate("mttp");
    assert_eq!(code, Some(0), "{mttp}");
    assert_eq!(mttp["efficiency"], 1.0);
    assert!(mttp["residual_swing"].as_f64().unwrap() < 1e-9);
    assert!(mttp["max_swing"].as_f64().unwrap() > 0.0995);
    let (single, code) = evaluate("single-pendulum");
    assert_eq!(code, Some(1), "{single}");
    let violations = single["violations"].as_array().unwrap();
    assert_eq!(violations.len(), 1, "{single}");
    assert_eq!(violations[0]["limit"], "swing");
    // The same motion as compare measured it: its sampled maximum at most compare's
    // continuous one, its residual the same (both from the modes, exactly).
    let cmp = cli_json("compare", &file, &[], 0);
    let single_cmp = cmp["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "single-pendulum")
        .unwrap()
        .clone();
    let sampled = single["max_swing"].as_f64().unwrap();
    let continuous = single_cmp["max_swing"].as_f64().unwrap();
    assert!(sampled <= continuous * (1.0 + 1e-9) && sampled > 0.999 * continuous);
    let residual = single["residual_swing"].as_f64().unwrap();
    let residual_cmp = single_cmp["residual_swing"].as_f64().unwrap();
    assert!(
        (residual - residual_cmp).abs() < 1e-6 * residual_cmp,
        "{residual} vs {residual_cmp}"
    );
}

#[test]
fn a_rigging_without_its_masses_and_the_commands_that_cannot_model_it_yet_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crane.toml");
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap();
    std::fs::write(&path, text.replace("hook_mass = 1.0", "")).unwrap();
    let run = craneplan(["plan".as_ref(), path.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("line 7: crane.rigging_length = 1.5: needs crane.hook_mass too"),
        "{}",
        run.stderr
    );
    // A recorded angle alone could be either the hook's or the payload's; theta2 needs
    // theta, and a single pendulum has no theta2.
    let recording = dir.path().join("run.csv");
    for (crane, csv, message) in [
        (
            "double-pendulum",
            "t,x,theta\n0,0,0\n1,1,0\n",
            "a recorded theta (the hook's angle) needs theta2 (the payload's) too",
        ),
        (
            "double-pendulum",
            "t,x,theta2\n0,0,0\n1,1,0\n",
            "column theta2 (the payload's angle) needs theta (the hook's)",
        ),
        (
            "paper-simulation",
            "t,x,theta,theta2\n0,0,0,0\n1,1,0,0\n",
            "column theta2 (the payload's angle) needs theta (the hook's)",
        ),
    ] {
        std::fs::write(&recording, csv).unwrap();
        let run = craneplan([
            "evaluate".as_ref(),
            example_path(crane).as_os_str(),
            "--trajectory".as_ref(),
            recording.as_os_str(),
        ]);
        assert_eq!(run.code, Some(2), "{}", run.stderr);
        assert!(
            run.stderr.contains(message),
            "{crane} {csv:?}: {}",
            run.stderr
        );
    }
}

#[test]
fn pd_control_of_the_double_pendulum_tracks_the_plan_and_rejects_a_push() {
    use craneplan::analysis::simulate::{simulate_trajectory, ControllerKind, SimulationOptions};
    use craneplan::io::problem_file::load_with_setup;
    use craneplan::problem::SwingModel;
    let file = load_with_setup(&example_path("double-pendulum")).unwrap();
    let plan = plan_by(&file.problem, Method::Fast).unwrap();
    let tr = plan.trajectory().unwrap();
    // On the linearized double pendulum the force-driven crane under PD with its
    // feedforward is the planner's own model: both angles at every sample as planned (the
    // plan's exact discretization against RK4 on the 3x3 mass matrix).
    let options = SimulationOptions {
        controller: ControllerKind::Pd,
        pendulum: SwingModel::Linear,
        ..SimulationOptions::default()
    };
    let sim = simulate_trajectory(&file.problem, &file.setup, tr, &options).unwrap();
    let run = &sim.trajectory.run;
    let differs = |planned: &[f64], simulated: &[f64]| {
        planned
            .iter()
            .zip(simulated)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(differs(&tr.theta, &run.theta) < 1e-8);
    assert!(differs(tr.theta2.as_ref().unwrap(), run.theta2.as_ref().unwrap()) < 1e-8);
    assert!(sim.max_tracking_error < 1e-9, "{}", sim.max_tracking_error);
    assert!(sim.residual_swing < 1e-8 && sim.passed);
    // The nonlinear crane under PD, pushed by 20 N for 0.05 s at t = 2 s: the controller
    // pulls the trolley back to the plan, and it arrives; the push leaves the swing the
    // controller does not see.
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap()
        + "\n[disturbance]\nkind = \"impulse\"\ntime = 2.0\nforce = 20.0\nduration = 0.05\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pushed.toml");
    std::fs::write(&path, text).unwrap();
    let mut doc = cli_json("simulate", &path, &["--controller", "pd"], 1);
    let trajectory = doc["trajectory"].take();
    // The push moves the trolley off the plan by millimetres; the controller's answer breaks
    // the acceleration limit (exit 1), and it is back on the plan before the end.
    let error = doc["max_tracking_error"].as_f64().unwrap();
    assert!(error > 1e-4 && error < 0.05, "{doc}");
    assert_eq!(doc["limits_kept"]["acceleration"], false, "{doc}");
    assert!(
        doc["final_position_error"].as_f64().unwrap().abs() < 1e-6,
        "{doc}"
    );
    // PD does not look at the swing: the push leaves more of it than the plan alone does.
    let plain = cli_json(
        "simulate",
        &example_path("double-pendulum"),
        &["--controller", "pd"],
        0,
    );
    let (pushed, alone) = (
        doc["residual_swing"].as_f64().unwrap(),
        plain["residual_swing"].as_f64().unwrap(),
    );
    // The README's figures: 6.3e-4 rad and a tracking error of 4e-13 m unpushed, 5.4 mm
    // pushed, and the residual about doubled.
    assert!((6.25e-4..6.4e-4).contains(&alone), "{alone}");
    assert!(
        plain["max_tracking_error"].as_f64().unwrap() < 1e-12,
        "{plain}"
    );
    assert!((5e-3..6e-3).contains(&error), "{error}");
    assert!(
        (1.8..2.3).contains(&(pushed / alone)),
        "{pushed} vs {alone}"
    );
    let rows = trajectory["t"].as_array().unwrap().len();
    assert_eq!(trajectory["theta2"].as_array().unwrap().len(), rows);
}

#[test]
fn evaluate_judges_the_recorded_angles_of_a_double_pendulum_as_craneplan_writes_them() {
    // The plan's own CSV (t, x, v, theta, omega, theta2, omega2, a) passes at 100 %; the
    // payload's recorded angle, scaled past the limit, breaks it: the recorded angles are
    // the ones judged, not a simulation of the trolley's motion.
    let dir = tempfile::tempdir().unwrap();
    let file = example_path("double-pendulum");
    let run = craneplan([
        "plan".as_ref(),
        file.as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run
        .stdout
        .starts_with("t,x,v,theta,omega,theta2,omega2,a\n"));
    let evaluate = |csv: &str| {
        let path = dir.path().join("run.csv");
        std::fs::write(&path, csv).unwrap();
        let (code, report) = common::evaluate_json(&file, &path);
        (report, code)
    };
    let (own, code) = evaluate(&run.stdout);
    assert_eq!(code, Some(0), "{own}");
    assert_eq!(own["efficiency"], 1.0);
    assert_eq!(own["derived_columns"].as_array().unwrap().len(), 0, "{own}");
    let plan = cli_json("plan", &file, &[], 0);
    let planned = plan["verification"]["max_swing"].as_f64().unwrap();
    assert!(
        (own["max_swing"].as_f64().unwrap() - planned).abs() < 1e-12,
        "{own}"
    );
    // theta2 (column 5) and omega2 (column 6) twice as large.
    let doubled: String = run
        .stdout
        .lines()
        .enumerate()
        .map(|(i, line)| {
            let mut cells: Vec<String> = line.split(',').map(String::from).collect();
            if i > 0 {
                for c in [5, 6] {
                    cells[c] = (2.0 * cells[c].parse::<f64>().unwrap()).to_string();
                }
            }
            cells.join(",") + "\n"
        })
        .collect();
    let (broken, code) = evaluate(&doubled);
    assert_eq!(code, Some(1), "{broken}");
    assert_eq!(broken["violations"][0]["limit"], "swing");
    assert!(broken["max_swing"].as_f64().unwrap() > 0.15, "{broken}");
    // Without omega2 it is derived from theta2.
    let no_rate: String = run
        .stdout
        .lines()
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            [&cells[..6], &cells[7..]].concat().join(",") + "\n"
        })
        .collect();
    let (derived, code) = evaluate(&no_rate);
    assert_eq!(code, Some(0), "{derived}");
    assert_eq!(derived["derived_columns"], serde_json::json!(["omega2"]));
}

fn any_double_pendulum() -> impl Strategy<Value = Problem> {
    (
        (1.0f64..8.0, 0.3f64..3.0, 0.5f64..5.0, 0.5f64..10.0),
        (0.5f64..12.0, 0.05f64..0.2, 0.5f64..2.0, 0.3f64..1.5),
        (any::<bool>(), any::<bool>(), 0.5f64..3.0),
    )
        .prop_map(
            |((l1, l2, m1, m2), (target, swing, velocity, acceleration), (jerk, overshoot, j))| {
                let crane = Crane::double(l1, l2, m1, m2, 9.81);
                let mut p = Problem::new(
                    crane,
                    target,
                    Limits::new(swing, velocity, acceleration),
                    0.1,
                );
                // A tenth of the fastest mode's period, at most 0.1 s.
                let period = 2.0 * std::f64::consts::PI / p.swing_frequency();
                p.planner.sample_period = (period / 10.0).min(0.1);
                p.limits.jerk = jerk.then_some(j);
                p.planner.no_overshoot = overshoot;
                p
            },
        )
}

/// [`any_double_pendulum`] with both blocks swinging at the start, the free swing they would
/// make alone at most half the limit (so that a plan exists), and the trolley moving.
fn any_swinging_double_pendulum() -> impl Strategy<Value = Problem> {
    (
        any_double_pendulum(),
        (
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -0.5f64..0.5,
        ),
    )
        .prop_map(|(mut p, (t1, w1, t2, w2, v))| {
            use craneplan::crane::double_pendulum::DoublePendulum;
            let double = DoublePendulum::of(&p.crane).unwrap();
            let w = p.swing_frequency();
            let swing = [t1, w1 * w, t2, w2 * w];
            let scale = 0.5 * p.limits.swing_angle / double.free_swing_bound(&swing).max(1e-12);
            let s = &mut p.start;
            (s.swing_angle, s.swing_rate) = (swing[0] * scale, swing[1] * scale);
            (s.swing_angle2, s.swing_rate2) = (swing[2] * scale, swing[3] * scale);
            s.velocity = v * p.limits.velocity;
            p.planner.no_overshoot = false;
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, rng_seed: common::proptest_seed(), ..ProptestConfig::default() })]

    #[test]
    fn random_swinging_double_pendulums_get_the_same_proven_minimum_and_start_as_given(
        p in any_swinging_double_pendulum()
    ) {
        let (f, r) = common::on_both_methods(&p)?;
        for o in [&f, &r] {
            if o.certificate.samples > 1 {
                prop_assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
            }
            let tr = &o.trajectory;
            let payload = tr.theta2.as_deref().expect("the payload's column");
            prop_assert_eq!((tr.theta[0], payload[0]), (p.start.swing_angle, p.start.swing_angle2));
            prop_assert!(max_abs(payload) <= p.limits.swing_angle * (1.0 + 1e-6));
            prop_assert!(max_abs(&tr.theta) <= p.limits.swing_angle * (1.0 + 1e-6));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: common::proptest_seed(), ..ProptestConfig::default() })]

    #[test]
    fn random_double_pendulums_get_the_same_proven_minimum_on_both_methods(p in any_double_pendulum()) {
        let (f, r) = common::on_both_methods(&p)?;
        let (f, r) = (&f, &r);
        for o in [f, r] {
            if o.certificate.samples > 1 {
                prop_assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
            }
            let tr = &o.trajectory;
            let payload = tr.theta2.as_deref().expect("the payload's column");
            prop_assert!(max_abs(payload) <= p.limits.swing_angle * (1.0 + 1e-6));
            prop_assert!(max_abs(&tr.theta) <= p.limits.swing_angle * (1.0 + 1e-6));
        }
    }
}

#[test]
fn between_samples_both_angles_hold_on_both_methods_in_12_05_s_and_12_55_s() {
    // The issue's case with the limits held for all t, in both input models: both methods
    // agree and prove N*, and this test's own fine RK4 on the linearized double pendulum (the
    // mass-matrix form, eliminated by hand) finds both angles within the limit between samples.
    for jerk in [None, Some(1.0)] {
        let mut p = common::example("double-pendulum");
        p.limits.jerk = jerk;
        p.planner.between_samples = true;
        let (l1, l2, m1, m2, g) = (5.0, 1.5, 1.0, 4.0, p.crane.gravity);
        let mut samples = Vec::new();
        for method in [Method::Fast, Method::Reference] {
            let plan = plan_by(&p, method).unwrap();
            let o = plan.optimal().expect("a plan");
            samples.push(o.certificate.samples);
            assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
            let (t, steps) = (p.planner.sample_period, 200);
            let h = t / steps as f64;
            // [θ1, ω1, θ2, ω2, a]
            let mut y = [0.0f64; 5];
            let mut peak = 0.0f64;
            for &u in &o.inputs {
                let (held, jerk_u) = match jerk {
                    None => (Some(u), 0.0),
                    Some(_) => (None, u),
                };
                if let Some(a) = held {
                    y[4] = a;
                }
                let f = |y: [f64; 5]| {
                    let [t1, w1, t2, w2, a] = y;
                    // θ1'' from eliminating θ2'': m1 l1 θ1'' = −(m1+m2)(a + g θ1) + m2 (a + g θ2).
                    let a1 = (-(m1 + m2) * (a + g * t1) + m2 * (a + g * t2)) / (m1 * l1);
                    let a2 = (-(a + g * t2) - l1 * a1) / l2;
                    [w1, a1, w2, a2, jerk_u]
                };
                for _ in 0..steps {
                    y = common::rk4_step(|_, y| f(y), 0.0, y, h);
                    peak = peak.max(y[0].abs()).max(y[2].abs());
                }
            }
            assert!(peak <= 0.1 * (1.0 + 1e-6), "{jerk:?} {method:?}: {peak}");
        }
        assert_eq!(samples[0], samples[1], "{jerk:?}");
        assert_eq!(samples[0], if jerk.is_some() { 251 } else { 241 });
    }
}

#[test]
fn a_swinging_start_plans_on_both_methods_and_the_evaluation_of_its_trolley_motion_agrees() {
    // Both blocks swinging and the trolley moving at the start: both methods find the same
    // proven minimum, the plan starts where the file says, and evaluating its trolley
    // columns alone (both angles simulated from the start's swing, mode by mode) finds the
    // plan's own arrival and no residual swing.
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap().replacen(
        "[target]",
        "[start]\nswing_angle = 0.02\nswing_angle2 = 0.03\nswing_rate2 = -0.02\nvelocity = 0.3\n\n[target]",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("swinging.toml");
    std::fs::write(&path, &text).unwrap();
    let fast = cli_json("plan", &path, &[], 0);
    let reference = cli_json("plan", &path, &["--method", "reference"], 0);
    assert_eq!(fast["samples"], reference["samples"]);
    assert_eq!(fast["samples"], 233, "from rest it is 241");
    for doc in [&fast, &reference] {
        assert_eq!(doc["certificate"]["farkas"]["proven"], true);
    }
    let tr = &fast["trajectory"];
    assert_eq!(
        (tr["theta"][0].as_f64(), tr["theta2"][0].as_f64()),
        (Some(0.02), Some(0.03))
    );
    assert_eq!(
        (tr["omega2"][0].as_f64(), tr["v"][0].as_f64()),
        (Some(-0.02), Some(0.3))
    );
    let columns = ["t", "x", "v", "a"].map(|c| column(&fast, c));
    let csv: String = std::iter::once("t,x,v,a\n".to_string())
        .chain((0..columns[0].len()).map(|k| {
            format!(
                "{},{},{},{}\n",
                columns[0][k], columns[1][k], columns[2][k], columns[3][k]
            )
        }))
        .collect();
    let recording = dir.path().join("trolley.csv");
    std::fs::write(&recording, csv).unwrap();
    let verdict = cli_json(
        "evaluate",
        &path,
        &["--trajectory", recording.to_str().unwrap()],
        0,
    );
    assert_eq!(verdict["efficiency"], 1.0, "{verdict}");
    assert!(
        verdict["residual_swing"].as_f64().unwrap() < 1e-9,
        "{verdict}"
    );
    let planned = fast["verification"]["max_swing"].as_f64().unwrap();
    assert!(
        (verdict["max_swing"].as_f64().unwrap() - planned).abs() < 1e-9,
        "{verdict}"
    );
}

#[test]
fn a_last_correction_of_a_few_hundredths_of_a_millimetre_plans_on_both_methods() {
    // The state a replanner met 12 s into the example under a trolley impulse: 84 µm to go,
    // the hook still swinging 1.7e-5 rad, the payload 1.1e-7 rad. The payload's own travel
    // is a hundredth of the hook's, and the arrival tolerance once followed it alone
    // (1.1e-13 rad): both methods failed on rounding. The angles share their scale now.
    // Five samples once planned too, arriving within that tolerance; but with six states, five
    // inputs reach only a five-dimensional set of end states, and this start is off it: the
    // dynamics alone prove it, so no plan of five samples exists and six is the minimum.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap();
    let start = "[start]\nposition = 9.999915991140272\nvelocity = 0.0033617090663268625\n\
                 swing_angle = 0.00001676769262643401\nswing_rate = -0.0006696108013050934\n\
                 swing_angle2 = 0.00000011351307285940429\n\
                 swing_rate2 = -0.000009095520040468286\n\n[target]";
    let path = dir.path().join("last.toml");
    std::fs::write(&path, text.replacen("[target]", start, 1)).unwrap();
    for method in ["fast", "reference"] {
        let doc = cli_json("plan", &path, &["--method", method], 0);
        assert_eq!(doc["samples"], 6, "{method}");
        assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{method}");
        // No loosening of any limit would do: the dynamics alone are the reason.
        assert!(doc["certificate"]["limit_shortfall"].is_null(), "{method}");
        // It arrives: every angle within a millionth of the hook's swing of rest.
        let (theta, theta2) = (column(&doc, "theta"), column(&doc, "theta2"));
        let scale = max_abs(&theta).max(max_abs(&theta2));
        assert!(theta2.last().unwrap().abs() <= 1e-6 * scale, "{method}");
        assert!(theta.last().unwrap().abs() <= 1e-6 * scale, "{method}");
    }
}
