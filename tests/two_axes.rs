//! Two axes moving together (issue 11): the per-axis minimum, the total swing held at every
//! sample, the straight path, certificates, both methods, the problem file and the CLI.
//!
//! Every plan is re-simulated here with the tests' own RK4 on the linearized pendulum of
//! each axis (`l θ'' + g θ = −a`), sharing nothing with the planner's closed form.

mod common;

use common::{craneplan, example_path, json, rk4_step};
use craneplan::io::problem_file::{self, Axes};
use craneplan::planner::two_axes::{plan_two_axes, ProvenBy, TwoAxisOptimal};
use craneplan::problem::{Crane, Limits, PathShape, Problem, SwingLimit, TwoAxisProblem};
use craneplan::{plan, Method, PlanSettings};
use proptest::prelude::*;

/// The problem of `examples/<name>.toml`, which must have two axes.
fn two_axis_example(name: &str) -> TwoAxisProblem {
    match problem_file::load_axes(&example_path(name)).expect("the example loads") {
        Axes::Two(problem) => *problem,
        Axes::One(_) => panic!("{name} has one axis"),
    }
}

/// The diagonal example with `swing_limit` and `path`.
fn diagonal(swing_limit: SwingLimit, path: PathShape) -> TwoAxisProblem {
    let mut p = two_axis_example("two-axis-diagonal");
    p.swing_limit = swing_limit;
    p.path = path;
    p
}

fn optimal_of(problem: &TwoAxisProblem, method: Method) -> TwoAxisOptimal {
    let plan = plan_two_axes(problem, &PlanSettings::with_method(method)).expect("valid");
    plan.optimal()
        .unwrap_or_else(|| panic!("no plan: {:?}", plan.message()))
        .clone()
}

/// Whether `plan`'s certificate is there and its Farkas check proved the horizon below
/// infeasible.
fn proven(plan: &TwoAxisOptimal) -> bool {
    plan.certificate
        .infeasibility
        .as_ref()
        .is_some_and(|i| i.farkas.proven)
}

/// Samples `(x, v, θ, ω)` of one axis driven by `inputs` (the held acceleration, or the jerk
/// with `jerk`), by RK4 with 64 steps per sample, from `problem`'s start.
fn resimulate(problem: &Problem, inputs: &[f64]) -> Vec<[f64; 4]> {
    let (l, g, t) = (
        problem.crane.rope_length,
        problem.crane.gravity,
        problem.planner.sample_period,
    );
    let jerk = problem.limits.jerk.is_some();
    let s = &problem.start;
    // (x, v, θ, ω, a)
    let mut y = [
        s.position,
        s.velocity,
        s.swing_angle,
        s.swing_rate,
        s.acceleration,
    ];
    let mut out = vec![[y[0], y[1], y[2], y[3]]];
    let steps = 64;
    for &u in inputs {
        if !jerk {
            y[4] = u;
        }
        let f = |_t: f64, q: [f64; 5]| {
            let a = q[4];
            [
                q[1],
                a,
                q[3],
                -(g * q[2] + a) / l,
                if jerk { u } else { 0.0 },
            ]
        };
        for _ in 0..steps {
            y = rk4_step(f, 0.0, y, t / steps as f64);
        }
        out.push([y[0], y[1], y[2], y[3]]);
    }
    out
}

/// The re-simulated samples of both axes; asserts that both arrive at rest at their targets
/// on the same last sample.
fn both_axes(problem: &TwoAxisProblem, plan: &TwoAxisOptimal) -> [Vec<[f64; 4]>; 2] {
    let runs = [0, 1].map(|a| resimulate(&problem.axes[a], &plan.axes[a].inputs));
    for (a, run) in runs.iter().enumerate() {
        assert_eq!(run.len(), plan.samples + 1);
        let end = run.last().unwrap();
        let target = problem.axes[a].target.position.unwrap();
        assert!((end[0] - target).abs() < 1e-6, "axis {a} ends at {end:?}");
        assert!(
            end[1].abs() < 1e-6 && end[2].abs() < 1e-6,
            "axis {a}: {end:?}"
        );
    }
    runs
}

/// `max_k √(θ_x,k² + θ_y,k²)` of two re-simulated runs.
fn max_total_swing(runs: &[Vec<[f64; 4]>; 2]) -> f64 {
    runs[0]
        .iter()
        .zip(&runs[1])
        .map(|(x, y)| x[2].hypot(y[2]))
        .fold(0.0, f64::max)
}

/// Each axis's own minimum from its start, planned alone.
fn alone(problem: &TwoAxisProblem) -> [usize; 2] {
    [0, 1].map(|a| {
        let plan = plan(&problem.axes[a]).unwrap();
        plan.optimal().expect("an axis plan").certificate.samples
    })
}

#[test]
fn per_axis_limits_arrive_at_the_larger_of_the_two_one_axis_minima() {
    let problem = diagonal(SwingLimit::PerAxis, PathShape::Free);
    let own = alone(&problem);
    // The paper's 10 m move alone takes 384 samples; the y axis (6 m at half the limits) 404.
    assert_eq!(own, [384, 404]);
    let plan = optimal_of(&problem, Method::Fast);
    assert_eq!(plan.samples, own[0].max(own[1]));
    assert_eq!(plan.certificate.proven_by, ProvenBy::Axis(1));
    assert_eq!(plan.certificate.infeasible_samples, Some(403));
    let runs = both_axes(&problem, &plan);
    for (a, run) in runs.iter().enumerate() {
        let swing = run.iter().map(|q| q[2].abs()).fold(0.0, f64::max);
        assert!(swing <= 0.1 * (1.0 + 1e-6), "axis {a}: {swing}");
    }
    // Each component within 0.1 rad, the rope's total angle well beyond it: the reason for
    // the total limit.
    let total = max_total_swing(&runs);
    assert!(total > 0.13, "{total}");
}

#[test]
fn the_total_swing_holds_at_every_sample_and_costs_time() {
    let problem = diagonal(SwingLimit::Total, PathShape::Free);
    let plan = optimal_of(&problem, Method::Fast);
    let runs = both_axes(&problem, &plan);
    let total = max_total_swing(&runs);
    assert!(total <= 0.1 * (1.0 + 1e-6), "{total}");
    // The limit binds: the plan uses it.
    assert!(total > 0.099, "{total}");
    assert!((plan.max_total_swing - total).abs() < 1e-8);
    // Slower than per-axis limits, never faster than the lower bound.
    assert!(plan.samples > 404, "{}", plan.samples);
    // The minimum, proven: the certificate of the cone program at N* − 1, an LP's.
    let cert = &plan.certificate;
    assert_eq!(cert.infeasible_samples, Some(plan.samples - 1));
    assert_eq!(cert.proven_by, ProvenBy::Joint);
    let farkas = cert.infeasibility.as_ref().unwrap().farkas;
    assert!(farkas.proven, "{farkas:?}");
    // 412 samples: the 128-sided inscribed polygon's plan and circumscribed polygon's proof
    // (an earlier design, measured by hand) found the same.
    assert_eq!(plan.samples, 412);
}

#[test]
fn both_methods_find_the_same_two_axis_minimum() {
    for (limit, path) in [
        (SwingLimit::Total, PathShape::Free),
        (SwingLimit::PerAxis, PathShape::Free),
        (SwingLimit::Total, PathShape::Straight),
    ] {
        let problem = diagonal(limit, path);
        let fast = optimal_of(&problem, Method::Fast);
        let reference = optimal_of(&problem, Method::Reference);
        assert_eq!(fast.samples, reference.samples, "{limit:?} {path:?}");
    }
}

#[test]
fn a_straight_path_keeps_the_payload_on_the_line() {
    let problem = two_axis_example("two-axis-straight");
    let plan = optimal_of(&problem, Method::Fast);
    let runs = both_axes(&problem, &plan);
    let l = problem.axes[0].crane.rope_length;
    // The line from (0, 0) to (10, 6): distance |6 p_x − 10 p_y| / √136.
    let off = runs[0]
        .iter()
        .zip(&runs[1])
        .map(|(x, y)| (6.0 * (x[0] + l * x[2]) - 10.0 * (y[0] + l * y[2])).abs() / 136f64.sqrt())
        .fold(0.0, f64::max);
    assert!(off <= 1e-6, "{off}");
    assert!(max_total_swing(&runs) <= 0.1 * (1.0 + 1e-6));
    // The same move along the line as one axis: 1 m/s and 0.5 m/s^2 of y are its share
    // 6/√136 of the line's limits, the binding ones.
    let share = 6.0 / 136f64.sqrt();
    let mut line = Problem::new(
        Crane::new(1.2, 9.8),
        136f64.sqrt(),
        Limits::new(0.1, 1.0 / share, 0.5 / share),
        0.02,
    );
    line.planner.sample_period = 0.02;
    let own = plan_samples(&line);
    assert_eq!(plan.samples, own);
    assert_eq!(plan.certificate.infeasible_samples, Some(plan.samples - 1));
    // A straight path costs time against a free one.
    let free = optimal_of(&diagonal(SwingLimit::Total, PathShape::Free), Method::Fast);
    assert!(
        plan.samples > free.samples,
        "{} {}",
        plan.samples,
        free.samples
    );
}

fn plan_samples(problem: &Problem) -> usize {
    let plan = plan(problem).unwrap();
    plan.optimal().unwrap().certificate.samples
}

#[test]
fn a_move_on_one_axis_of_two_is_the_one_axis_move() {
    let mut problem = diagonal(SwingLimit::Total, PathShape::Free);
    problem.axes[1].target = craneplan::problem::Target::at(0.0);
    for path in [PathShape::Free, PathShape::Straight] {
        problem.path = path;
        let plan = optimal_of(&problem, Method::Fast);
        // The paper's simulation case: 7.68 s.
        assert_eq!(plan.samples, 384, "{path:?}");
        assert!(plan.axes[1].inputs.iter().all(|u| u.abs() < 1e-9));
    }
}

#[test]
fn hoisting_on_two_axes_holds_the_total_swing() {
    let problem = two_axis_example("two-axis-hoisting");
    let plan = optimal_of(&problem, Method::Fast);
    assert!(plan.axes[0].trajectory.rope_length.is_some());
    assert!(plan.max_total_swing <= 0.1 * (1.0 + 1e-6));
    let own = alone(&problem);
    assert!(plan.samples >= own[0].max(own[1]));
    assert!(proven(&plan));
}

#[test]
fn a_one_axis_file_reads_as_one_axis() {
    let text = std::fs::read_to_string(example_path("paper-simulation")).unwrap();
    match problem_file::parse_axes(&text).unwrap() {
        Axes::One(file) => assert_eq!(file.problem, common::example("paper-simulation")),
        Axes::Two(_) => panic!("two axes"),
    }
}

/// The diagonal file with `line` replacing the line that starts with `starting`.
fn diagonal_with(starting: &str, line: &str) -> String {
    let text = std::fs::read_to_string(example_path("two-axis-diagonal")).unwrap();
    let lines: Vec<String> = text
        .lines()
        .map(|l| match l.starts_with(starting) {
            true => line.to_string(),
            false => l.to_string(),
        })
        .collect();
    assert!(lines.iter().any(|l| l == line), "{starting}");
    lines.join("\n") + "\n"
}

#[test]
fn a_bad_component_is_named_with_its_axis_and_line() {
    let error = |text: &str| problem_file::parse_axes(text).unwrap_err().to_string();
    let e = error(&diagonal_with("velocity", "velocity = [2.0, -1.0]"));
    assert!(e.contains("limits.velocity[2] = -1.0: must be > 0"), "{e}");
    assert!(e.contains("line 16"), "{e}");
    // The component as the file writes it, not as a number prints.
    let e = error(&diagonal_with("position = [10", "position = [1e-7, 1e7]"));
    assert!(
        e.contains("target.position[2] = 1e7: must be at most 1e6 in magnitude (m)"),
        "{e}"
    );
    let e = error(&diagonal_with("velocity", "velocity = [ 2.5e-7 , 1.0 ]"));
    assert!(
        e.contains("limits.velocity[1] = 2.5e-7: must be at least 1e-6 (m/s)"),
        "{e}"
    );
    let e = error(&diagonal_with(
        "position = [10",
        "position = [10.0, 6.0, 1.0]",
    ));
    assert!(e.contains("target.position") && e.contains("not 3"), "{e}");
    let e = error(&diagonal_with(
        "position = [10",
        "position = [10.0, \"six\"]",
    ));
    assert!(
        e.contains("target.position") && e.contains("a string"),
        "{e}"
    );
    let e = error(&diagonal_with(
        "position = [0",
        "swing_angle = [0.08, 0.08]",
    ));
    assert!(
        e.contains("start.swing_angle") && e.contains("total swing"),
        "{e}"
    );
    // A one-axis reader refuses two axes, naming the key.
    let e = problem_file::parse(&diagonal_with("position = [10", "position = [10.0, 6.0]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("= [") && e.contains("line ") && e.contains("two-axis"),
        "{e}"
    );
}

#[test]
fn plan_reports_both_axes_in_json_and_csv() {
    let file = example_path("two-axis-diagonal");
    let run = craneplan(["plan", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["swing_limit"], "total");
    assert_eq!(doc["alone_samples"], serde_json::json!([384, 404]));
    let samples = doc["samples"].as_u64().unwrap() as usize;
    let tr = &doc["trajectory"];
    for column in [
        "t", "x", "v", "theta", "omega", "a", "y", "v_y", "theta_y", "omega_y", "a_y",
    ] {
        assert_eq!(
            tr[column].as_array().unwrap().len(),
            samples + 1,
            "{column}"
        );
    }
    assert!(doc["max_total_swing"].as_f64().unwrap() <= 0.1 * (1.0 + 1e-6));
    let run = craneplan(["plan", file.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(
        run.stdout.lines().next().unwrap(),
        "t,x,v,theta,omega,a,y,v_y,theta_y,omega_y,a_y"
    );
    assert_eq!(run.stdout.lines().count(), samples + 2);
}

#[test]
fn compare_puts_independent_per_axis_total_and_straight_side_by_side() {
    let file = example_path("two-axis-diagonal");
    let run = craneplan(["compare", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    let methods = doc["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["independent", "per_axis", "total", "straight"]);
    let time = |i: usize| methods[i]["arrival_time"].as_f64().unwrap();
    let swing = |i: usize| methods[i]["max_total_swing"].as_f64().unwrap();
    // Planned alone the axes arrive apart (7.68 s and 8.08 s), swinging 0.14 rad in total.
    assert_eq!(methods[0]["arrival_times"], serde_json::json!([7.68, 8.08]));
    assert!(swing(0) > 0.14, "{}", swing(0));
    // Together under per-axis limits: the later axis's time, the total swing still over.
    assert_eq!(time(1), 8.08);
    assert!(swing(1) > 0.13);
    // The total limit held costs time; the straight line more.
    assert!(swing(2) <= 0.1 * (1.0 + 1e-6) && swing(3) <= 0.1 * (1.0 + 1e-6));
    assert!(time(2) > time(1) && time(3) > time(2), "{methods:?}");
}

#[test]
fn compare_writes_each_method_s_trajectories_to_a_directory() {
    let file = example_path("two-axis-diagonal");
    let dir =
        std::env::temp_dir().join(format!("craneplan-two-axis-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = craneplan([
        "compare",
        file.to_str().unwrap(),
        "--format",
        "json",
        "--trajectories",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    let read = |name: &str| read_csv(&dir.join(name));
    // Apart: each axis's own columns, ending at its own arrival (7.68 s and 8.08 s).
    for (name, arrival) in [("independent_x.csv", 7.68), ("independent_y.csv", 8.08)] {
        let (header, rows) = read(name);
        assert_eq!(header, ["t", "x", "v", "theta", "omega", "a"]);
        assert!((rows.last().unwrap()[0] - arrival).abs() < 1e-9, "{name}");
    }
    // Together: both axes' columns; the largest total swing in the file is compare's.
    for (i, name) in ["per_axis", "total", "straight"].iter().enumerate() {
        let (header, rows) = read(&format!("{name}.csv"));
        let column = |c: &str| header.iter().position(|h| h == c).unwrap();
        let (tx, ty) = (column("theta"), column("theta_y"));
        let largest = rows.iter().map(|r| r[tx].hypot(r[ty])).fold(0.0, f64::max);
        let reported = doc["methods"][i + 1]["max_total_swing"].as_f64().unwrap();
        assert!(
            (largest - reported).abs() < 1e-12,
            "{name}: {largest} against {reported}"
        );
        let arrival = doc["methods"][i + 1]["arrival_time"].as_f64().unwrap();
        assert!((rows.last().unwrap()[0] - arrival).abs() < 1e-9, "{name}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 5);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_under_a_controller_refuses_a_two_axis_file() {
    let file = example_path("two-axis-diagonal");
    let file = file.to_str().unwrap();
    // simulate runs two axes open loop only.
    let run = craneplan(["simulate", file, "--controller", "pd"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("open-loop only"), "{}", run.stderr);
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 8,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Random diagonal moves from rest: per-axis limits arrive at the larger one-axis minimum;
    /// the total limit holds on an independent re-simulation, costs at most what per-axis
    /// limits of `θ_max/√2` do (which hold it too), and its certificate is proven.
    #[test]
    fn random_two_axis_moves_hold_the_total_swing(
        tx in -3.0f64..3.0,
        ty in -3.0f64..3.0,
        vx in 0.5f64..2.0,
        vy in 0.5f64..2.0,
        ax in 0.3f64..1.5,
        ay in 0.3f64..1.5,
        rope in 0.8f64..2.0,
    ) {
        prop_assume!(tx.abs() > 0.2 && ty.abs() > 0.2);
        let axis = |target: f64, v: f64, a: f64| {
            Problem::new(Crane::new(rope, 9.81), target, Limits::new(0.1, v, a), 0.05)
        };
        let mut problem = TwoAxisProblem::new(axis(tx, vx, ax), axis(ty, vy, ay));
        problem.swing_limit = SwingLimit::PerAxis;
        let own = alone(&problem);
        let per_axis = optimal_of(&problem, Method::Fast);
        prop_assert_eq!(per_axis.samples, own[0].max(own[1]));
        problem.swing_limit = SwingLimit::Total;
        let total = optimal_of(&problem, Method::Fast);
        let runs = both_axes(&problem, &total);
        let swing = max_total_swing(&runs);
        prop_assert!(swing <= 0.1 * (1.0 + 1e-6), "{}", swing);
        prop_assert!(total.samples >= per_axis.samples);
        let mut inner = problem.clone();
        for a in &mut inner.axes {
            a.limits.swing_angle = 0.1 / 2f64.sqrt();
        }
        inner.swing_limit = SwingLimit::PerAxis;
        prop_assert!(total.samples <= optimal_of(&inner, Method::Fast).samples);
        let cert = &total.certificate;
        if let Some(i) = &cert.infeasibility {
            prop_assert!(i.farkas.proven, "{:?}", i.farkas);
        }
        prop_assert_eq!(cert.infeasible_samples, Some(total.samples - 1));
    }
}

/// A two-axis problem from `text`, which must have two axes.
fn two_axis_text(text: &str) -> TwoAxisProblem {
    match problem_file::parse_axes(text).expect("valid") {
        Axes::Two(problem) => *problem,
        Axes::One(_) => panic!("one axis"),
    }
}

#[test]
fn the_jerk_model_and_the_double_pendulum_hold_the_total_swing_on_two_axes() {
    let base = std::fs::read_to_string(example_path("two-axis-diagonal")).unwrap();
    let jerk = base.replace("[planner]", "jerk = [2.0, 1.0]\n[planner]");
    let double = base.replace(
        "rope_length = 1.2              # m",
        "rope_length = 1.2\nrigging_length = 0.5\nhook_mass = 2.0\npayload_mass = 1.0",
    );
    for (what, text) in [("jerk", jerk), ("double", double)] {
        let problem = two_axis_text(&text);
        let plan = optimal_of(&problem, Method::Fast);
        let own = alone(&problem);
        assert!(plan.samples > own[0].max(own[1]), "{what}");
        assert_eq!(plan.certificate.infeasible_samples, Some(plan.samples - 1));
        assert!(proven(&plan));
        // Every pendulum block's total angle, from the verified trajectories.
        let [x, y] = [&plan.axes[0].trajectory, &plan.axes[1].trajectory];
        let mut blocks = vec![(&x.theta, &y.theta)];
        if let (Some(x2), Some(y2)) = (&x.theta2, &y.theta2) {
            blocks.push((x2, y2));
        }
        assert_eq!(blocks.len(), if what == "double" { 2 } else { 1 });
        for (tx, ty) in blocks {
            let worst = tx
                .iter()
                .zip(ty)
                .map(|(a, b)| a.hypot(*b))
                .fold(0.0, f64::max);
            assert!(worst <= 0.1 * (1.0 + 1e-6), "{what}: {worst}");
        }
        if what == "jerk" {
            let jerk_y = plan.axes[1].trajectory.jerk.as_ref().unwrap();
            assert!(jerk_y.iter().all(|j| j.abs() <= 1.0 * (1.0 + 1e-6)));
        }
    }
}

#[test]
fn a_velocity_target_on_two_axes_ends_moving_with_no_swing() {
    // The joystick of the README (l = 5 m, a <= 0.5 m/s^2, 0 to 1 m/s: 3.20 s) on x, and
    // half that speed on y, together.
    let problem = two_axis_text(
        "[crane]\nrope_length = 5.0\n[target]\nvelocity = [1.0, 0.5]\n[limits]\n\
         swing_angle = 0.1\nvelocity = 1.0\nacceleration = 0.5\n[planner]\nsample_period = 0.05\n",
    );
    let plan = optimal_of(&problem, Method::Fast);
    assert_eq!(plan.samples, 64);
    for (a, v) in [(0, 1.0), (1, 0.5)] {
        let tr = &plan.axes[a].trajectory;
        assert!((tr.v.last().unwrap() - v).abs() < 1e-6, "{a}");
        assert!(tr.theta.last().unwrap().abs() < 1e-6, "{a}");
    }
    assert!(plan.max_total_swing <= 0.1 * (1.0 + 1e-6));
}

#[test]
fn plot_draws_the_top_view_and_the_total_swing() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("diagonal.svg");
    let file = example_path("two-axis-diagonal");
    let run = craneplan([
        "plan",
        file.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in [
        "x [m]",
        "y [m]",
        "total swing [deg]",
        "v [m/s]",
        "arrive at 8.24 s",
    ] {
        assert!(text.contains(label), "{label}");
    }
    let bad = dir.path().join("diagonal.txt");
    let run = craneplan([
        "plan",
        file.to_str().unwrap(),
        "--plot",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(!bad.exists());
}

#[test]
fn compare_plot_draws_every_method_s_path_and_total_swing() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("compare.svg");
    let file = example_path("two-axis-diagonal");
    let run = craneplan([
        "compare",
        file.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.trim_end().ends_with("</svg>"));
    for label in [
        "independent",
        "per_axis",
        "total",
        "straight",
        "x [m]",
        "y [m]",
        "total swing [deg]",
        "every method",
    ] {
        assert!(text.contains(label), "{label}");
    }
    // One path and one total swing per method, each a polyline.
    assert!(text.matches("<polyline").count() >= 8);
}

#[test]
fn between_samples_the_total_swing_holds_at_every_instant() {
    let base = std::fs::read_to_string(example_path("two-axis-diagonal")).unwrap();
    let text = base.replace("[planner]", "[planner]\nbetween_samples = true");
    let problem = two_axis_text(&text);
    let plan = optimal_of(&problem, Method::Fast);
    assert_eq!(plan.certificate.infeasible_samples, Some(plan.samples - 1));
    assert!(proven(&plan));
    // The tests' own RK4 at 64 steps per sample, every step checked.
    let (l, g, t) = (1.2, 9.8, 0.02);
    let steps = 64;
    let runs = [0, 1].map(|a| {
        let mut y = [0.0; 4];
        let mut angles = vec![0.0];
        for &u in &plan.axes[a].inputs {
            let f = |_t: f64, q: [f64; 4]| [q[1], u, q[3], -(g * q[2] + u) / l];
            for _ in 0..steps {
                y = rk4_step(f, 0.0, y, t / steps as f64);
                angles.push(y[2]);
            }
        }
        angles
    });
    let worst = runs[0]
        .iter()
        .zip(&runs[1])
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    assert!(worst <= 0.1 * (1.0 + 1e-6), "{worst}");
    let reported = plan.max_total_swing_continuous.unwrap();
    assert!(reported <= 0.1 * (1.0 + 1e-6) && (reported - worst).abs() < 1e-4);
    let reference = optimal_of(&problem, Method::Reference);
    assert_eq!(reference.samples, plan.samples);
}

#[test]
fn the_fast_method_finds_the_total_swing_minimum_in_four_cone_programs() {
    // The README's figure: a secant on the margins, 404 (the lower bound), 405, 412, 411;
    // the reference method's gallop and bisection take 8.
    let problem = diagonal(SwingLimit::Total, PathShape::Free);
    let probed = |method| {
        let plan = plan_two_axes(&problem, &PlanSettings::with_method(method)).unwrap();
        let samples: Vec<usize> = plan.stats.solves.iter().map(|s| s.samples).collect();
        samples
    };
    assert_eq!(probed(Method::Fast), [404, 405, 412, 411]);
    assert_eq!(probed(Method::Reference).len(), 8);
}

#[test]
fn the_spherical_pendulum_of_a_move_on_one_axis_is_the_planar_one() {
    // A move of x alone on two axes: the spherical pendulum (this module's 3-D integrator)
    // must swing as eq. (1) does in `simulate`'s planar integrator, which shares no code.
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(example_path("two-axis-diagonal")).unwrap();
    let file = dir.path().join("x-only.toml");
    std::fs::write(
        &file,
        base.replace("position = [10.0, 6.0]", "position = [10.0, 0.0]"),
    )
    .unwrap();
    let spherical = craneplan(["simulate", file.to_str().unwrap(), "--format", "json"]);
    let planar = craneplan([
        "simulate",
        example_path("paper-simulation").to_str().unwrap(),
        "--format",
        "json",
    ]);
    let (s, p) = (json(&spherical.stdout), json(&planar.stdout));
    let p = if p["simulation"].is_object() {
        &p["simulation"]
    } else {
        &p
    };
    assert_eq!(s["pendulum"], "spherical");
    let close = |a: &serde_json::Value, b: &serde_json::Value| {
        (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9
    };
    assert!(close(&s["max_total_swing"], &p["max_swing"]), "{s} {p}");
    assert!(close(&s["residual_swing"], &p["residual_swing"]), "{s} {p}");
    assert_eq!(s["max_swing"][1], 0.0);
    assert!(s["constraint_drift"].as_f64().unwrap() < 1e-12);
    // The diagonal: the small-angle plan on the 3-D pendulum, close to its limit.
    let diagonal = craneplan([
        "simulate",
        example_path("two-axis-diagonal").to_str().unwrap(),
        "--format",
        "json",
    ]);
    let d = json(&diagonal.stdout);
    let total = d["max_total_swing"].as_f64().unwrap();
    assert!((0.0999..0.1005).contains(&total), "{d}");
    assert!(d["residual_swing"].as_f64().unwrap() < 2e-3, "{d}");
    // The verdict is the exit code: the 0.08 % over the limit fails the 1e-6 tolerance.
    assert_eq!(
        diagonal.code,
        Some(if total <= 0.1 * (1.0 + 1e-6) { 0 } else { 1 })
    );
}

#[test]
fn a_tiny_move_beside_a_large_one_plans_with_the_total_swing() {
    // Soak seed 4, case 199: y moves 0.29 µm beside x's 6.3 mm. With each axis's variables
    // scaled by its own move, Clarabel made no progress on the cone program at N = 7; the
    // axes now share every scale but the position's.
    let problem = two_axis_text(
        "[crane]\nrope_length = 2.0525047645781185\n\
         [start]\nposition = [3.016513225047138, 3.137806672458048]\n\
         [target]\nposition = [3.022852813719555, 3.1378069625667253]\n\
         [limits]\nswing_angle = 0.16506384862485213\n\
         velocity = [0.13053157493426729, 0.1374369127025796]\n\
         acceleration = [1.807751146562475, 1.5851270272873295]\n\
         [planner]\nsample_period = 0.12215768969734915\n",
    );
    let plan = optimal_of(&problem, Method::Fast);
    assert_eq!(plan.samples, 7);
    assert_eq!(plan.certificate.infeasible_samples, Some(6));
    let runs = both_axes(&problem, &plan);
    assert!(max_total_swing(&runs) <= 0.16506384862485213 * (1.0 + 1e-6));
}

#[test]
fn robust_per_axis_limits_hold_each_axis_over_the_range_and_arrive_together() {
    let problem = two_axis_example("two-axis-robust");
    let plan = optimal_of(&problem, Method::Fast);
    // Each axis alone, robust: the slower sets N*, the faster waits at rest.
    let alone = [0, 1].map(|a| {
        let (_, own) = common::optimal(&problem.axes[a]);
        let bound = own.robust.as_ref().unwrap().lower_bound_samples.unwrap();
        (own.certificate.samples, bound)
    });
    assert_eq!(plan.samples, alone[0].0.max(alone[1].0));
    assert_eq!(
        plan.robust_lower_bound().map(|(n, _)| n),
        Some(alone[0].1.max(alone[1].1))
    );
    both_axes(&problem, &plan);
    // Every length of the range, re-simulated apart from the planner: the swing within its
    // limit at every sample, the residual amplitude `√(θ_N² + ω_N²/w²)` within its own.
    let robust = problem.axes[0].robust.clone().unwrap();
    let (limit, rho, g) = (0.1, robust.residual_swing, 9.8);
    for i in 0..=40 {
        let l = robust.rope_length_min
            + (robust.rope_length_max - robust.rope_length_min) * i as f64 / 40.0;
        for a in 0..2 {
            let mut axis = problem.axes[a].clone();
            axis.crane.rope_length = l;
            let run = resimulate(&axis, &plan.axes[a].inputs);
            let swing = run.iter().map(|s| s[2].abs()).fold(0.0, f64::max);
            let end = run.last().unwrap();
            let residual = end[2].hypot(end[3] / (g / l).sqrt());
            assert!(swing <= limit * (1.0 + 1e-6), "axis {a}, l = {l}: {swing}");
            assert!(
                residual <= rho * (1.0 + 1e-6),
                "axis {a}, l = {l}: {residual}"
            );
        }
    }
    // The report says so, per axis, and the total swing is the check's, not the limit's.
    let out = craneplan([
        "plan",
        example_path("two-axis-robust").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.code, Some(0));
    let doc = json(&out.stdout);
    assert_eq!(doc["robust"]["x"]["rope_length_min"], 0.96);
    assert_eq!(
        doc["robust"]["lower_bound_samples"],
        alone[0].1.max(alone[1].1)
    );
    assert!(doc["robust"]["y"]["max_residual_swing"].as_f64().unwrap() <= rho);
}

/// Both axes of `plan` re-simulated at 41 lengths across `problem`'s range: the largest
/// swing `(total, x, y)` at the samples and the residual amplitudes `(total, x, y)` at arrival,
/// over the range.
fn over_the_range(problem: &TwoAxisProblem, plan: &TwoAxisOptimal) -> ([f64; 3], [f64; 3]) {
    let robust = problem.axes[0].robust.clone().unwrap();
    let (mut swing, mut residual) = ([0.0f64; 3], [0.0f64; 3]);
    for i in 0..=40 {
        let l = robust.rope_length_min
            + (robust.rope_length_max - robust.rope_length_min) * i as f64 / 40.0;
        let w = (problem.axes[0].crane.gravity / l).sqrt();
        let runs = [0, 1].map(|a| {
            let mut axis = problem.axes[a].clone();
            axis.crane.rope_length = l;
            resimulate(&axis, &plan.axes[a].inputs)
        });
        for (x, y) in runs[0].iter().zip(&runs[1]) {
            for (s, v) in swing
                .iter_mut()
                .zip([x[2].hypot(y[2]), x[2].abs(), y[2].abs()])
            {
                *s = s.max(v);
            }
        }
        let [ax, ay] = [0, 1].map(|a| {
            let end = runs[a].last().unwrap();
            end[2].hypot(end[3] / w)
        });
        for (r, v) in residual.iter_mut().zip([ax.hypot(ay), ax, ay]) {
            *r = r.max(v);
        }
    }
    (swing, residual)
}

#[test]
fn robust_on_a_straight_path_holds_the_total_swing_over_the_range() {
    let mut problem = two_axis_example("two-axis-robust");
    problem.swing_limit = SwingLimit::Total;
    problem.path = PathShape::Straight;
    let plan = optimal_of(&problem, Method::Fast);
    assert_eq!(plan.certificate.proven_by, ProvenBy::Line);
    let (swing, residual) = over_the_range(&problem, &plan);
    let rho = problem.axes[0].robust.as_ref().unwrap().residual_swing;
    // The line's swing is the total one at every length (no swing across the line).
    assert!(swing[0] <= 0.1 * (1.0 + 1e-6), "{swing:?}");
    assert!(residual[0] <= rho * (1.0 + 1e-6), "{residual:?}");
    // Each axis's report is the line's share: its bound covers what the range re-simulates.
    for a in 0..2 {
        let r = plan.axes[a].robust.as_ref().unwrap();
        assert!(swing[a + 1] <= r.max_swing * (1.0 + 1e-6), "axis {a}");
        assert!(
            residual[a + 1] <= r.max_residual_swing * (1.0 + 1e-6),
            "axis {a}"
        );
    }
    let (bound, by) = plan.robust_lower_bound().unwrap();
    assert_eq!(by, ProvenBy::Line);
    assert!(bound <= plan.samples);
    // Held per axis, the line may swing more in total: each component within the limit.
    problem.swing_limit = SwingLimit::PerAxis;
    let per_axis = optimal_of(&problem, Method::Fast);
    let (swing, residual) = over_the_range(&problem, &per_axis);
    assert!(per_axis.samples <= plan.samples);
    assert!(swing[1].max(swing[2]) <= 0.1 * (1.0 + 1e-6), "{swing:?}");
    assert!(
        residual[1].max(residual[2]) <= rho * (1.0 + 1e-6),
        "{residual:?}"
    );
}

#[test]
fn robust_with_the_total_swing_holds_the_total_swing_and_residual_over_the_range() {
    let mut problem = two_axis_example("two-axis-robust");
    problem.swing_limit = SwingLimit::Total;
    let plan = optimal_of(&problem, Method::Fast);
    let (swing, residual) = over_the_range(&problem, &plan);
    let rho = problem.axes[0].robust.as_ref().unwrap().residual_swing;
    assert!(swing[0] <= 0.1 * (1.0 + 1e-6), "{swing:?}");
    assert!(residual[0] <= rho * (1.0 + 1e-6), "{residual:?}");
    // The proof's bounds cover what the range re-simulates, and hold the limits.
    let total = plan.robust_total.unwrap();
    assert!(swing[0] <= total.max_total_swing * (1.0 + 1e-6));
    assert!(residual[0] <= total.max_total_residual_swing * (1.0 + 1e-6));
    assert!(total.max_total_swing <= 0.1 && total.max_total_residual_swing <= rho);
    // Held together the axes cannot arrive sooner than each holding its own component.
    let mut per_axis = problem.clone();
    per_axis.swing_limit = SwingLimit::PerAxis;
    let per_axis = optimal_of(&per_axis, Method::Fast);
    assert!(plan.samples >= per_axis.samples);
    let (bound, _) = plan.robust_lower_bound().unwrap();
    assert!(bound <= plan.samples);
    both_axes(&problem, &plan);
}

#[test]
fn robust_with_the_total_swing_between_samples_is_refused_with_its_reason() {
    let text = std::fs::read_to_string(example_path("two-axis-robust")).unwrap();
    let file = std::env::temp_dir().join("craneplan-two-axis-robust-total.toml");
    let text = text.replace(
        "swing_limit = \"per_axis\"",
        "swing_limit = \"total\"\nbetween_samples = true",
    );
    std::fs::write(&file, text).unwrap();
    let out = craneplan(["plan", file.to_str().unwrap()]);
    assert_eq!(out.code, Some(2));
    let err = &out.stderr;
    assert!(
        err.contains("robust") && err.contains("between_samples"),
        "{err}"
    );
}

/// Between samples the total swing holds on the double pendulum and on a hoisting rope too:
/// both axes re-simulated by the tests' own RK4 (64 steps per sample, on the linearized
/// equations written here), every block's total angle checked at every step.
#[test]
fn between_samples_the_total_swing_holds_on_the_double_pendulum_and_a_hoisting_rope() {
    // Short pendulums at coarse sample periods, where the check points bind: each plans a
    // sample later than at the samples alone.
    let double = "[crane]\nrope_length = 1.0\nrigging_length = 1.0\nhook_mass = 1.0\n\
                  payload_mass = 4.0\ngravity = 9.81\n[target]\nposition = [5.0, 5.0]\n\
                  [limits]\nswing_angle = 0.1\nvelocity = [1.0, 1.0]\nacceleration = [1.0, 1.0]\n\
                  [planner]\nsample_period = 0.16\nbetween_samples = true\n";
    let hoisting = "[crane]\nrope_length = 0.8\ngravity = 9.8\n[target]\nposition = [5.0, 5.0]\n\
                    [limits]\nswing_angle = 0.1\nvelocity = [1.5, 1.5]\nacceleration = [1.0, 1.0]\n\
                    [planner]\nsample_period = 0.1\nbetween_samples = true\n\
                    [[hoist]]\nrope_length = 0.4\nvelocity = 0.5\nacceleration = 0.5\n";
    for (what, text) in [("double", double), ("hoisting", hoisting)] {
        let at_samples = two_axis_text(&text.replace("between_samples = true", ""));
        let at_samples = optimal_of(&at_samples, Method::Fast).samples;
        let problem = two_axis_text(text);
        let plan = optimal_of(&problem, Method::Fast);
        assert_eq!(plan.certificate.infeasible_samples, Some(plan.samples - 1));
        assert!(proven(&plan), "{what}");
        assert_eq!(
            plan.samples,
            at_samples + 1,
            "{what}: the check points bind"
        );
        let axis = &problem.axes[0];
        let c = &axis.crane;
        let (l1, g, t) = (c.rope_length, c.gravity, axis.planner.sample_period);
        let profile = axis.rope_profile();
        let steps = 64;
        let h = t / steps as f64;
        // (x, v, θ1, ω1, θ2, ω2): θ2 the payload's on the double pendulum, else unused.
        let runs = [0, 1].map(|a| {
            let mut y = [0.0; 6];
            let mut angles = Vec::new();
            for (k, &u) in plan.axes[a].inputs.iter().enumerate() {
                let f =
                    |tau: f64, q: [f64; 6]| match (c.rigging_length, c.hook_mass, c.payload_mass) {
                        (Some(l2), Some(m1), Some(m2)) => {
                            // (m1+m2) l1 θ1'' + m2 l2 θ2'' = −(m1+m2)(u + g θ1),
                            // l1 θ1'' + l2 θ2'' = −(u + g θ2).
                            let r1 = -(m1 + m2) * (u + g * q[2]);
                            let r2 = -(u + g * q[4]);
                            let det = (m1 + m2) * l1 * l2 - m2 * l2 * l1;
                            let a1 = (r1 * l2 - m2 * l2 * r2) / det;
                            let a2 = ((m1 + m2) * l1 * r2 - l1 * r1) / det;
                            [q[1], u, q[3], a1, q[5], a2]
                        }
                        _ => {
                            // l θ'' + 2 l' θ' + g θ = −u on the hoist moves' rope.
                            let (l, rate, _) = profile.at(tau);
                            [
                                q[1],
                                u,
                                q[3],
                                -(g * q[2] + u + 2.0 * rate * q[3]) / l,
                                0.0,
                                0.0,
                            ]
                        }
                    };
                for i in 0..steps {
                    y = rk4_step(f, k as f64 * t + i as f64 * h, y, h);
                    angles.push([y[2], y[4]]);
                }
            }
            angles
        });
        let worst = runs[0]
            .iter()
            .zip(&runs[1])
            .map(|(x, y)| x[0].hypot(y[0]).max(x[1].hypot(y[1])))
            .fold(0.0, f64::max);
        assert!(worst <= 0.1 * (1.0 + 1e-5), "{what}: {worst}");
        let reported = plan.max_total_swing_continuous.expect("between samples");
        assert!(
            (reported - worst).abs() < 1e-4,
            "{what}: {reported} against {worst}"
        );
        let reference = optimal_of(&problem, Method::Reference);
        assert_eq!(reference.samples, plan.samples, "{what}");
    }
}

/// `[requirement]` on two axes: not met in 8 s (the diagonal needs 8.24 s with the total
/// swing, 8.08 s with each component), short by the shortfall of the program of both at the
/// required 400 samples, which is exact: every limit that much looser and a hair arrives in
/// time, a hair less does not. With each component limited the axes are independent and the
/// shortfall is axis y's. In 8.5 s it is met with the time to spare.
#[test]
fn a_requirement_on_two_axes_is_short_by_exactly_its_shortfall_or_met() {
    use craneplan::analysis::requirement::check_two_axes;
    use craneplan::problem::Requirement;
    let settings = PlanSettings::default();
    for (limit, blamed) in [(SwingLimit::Total, None), (SwingLimit::PerAxis, Some("y"))] {
        let mut p = diagonal(limit, PathShape::Free);
        for a in &mut p.axes {
            a.requirement = Some(Requirement::new(8.0));
        }
        let plan = plan_two_axes(&p, &settings).unwrap();
        let check = check_two_axes(&p, &settings, &plan).unwrap().unwrap();
        assert!(!check.met && check.samples == 400, "{check:?}");
        assert_eq!((check.proven, check.axis), (Some(true), blamed));
        let shortfall = check.shortfall.flatten().expect("a shortfall");
        let looser = |factor: f64| {
            let mut q = p.clone();
            for a in &mut q.axes {
                a.requirement = None;
                a.limits.swing_angle *= factor;
                a.limits.velocity *= factor;
                a.limits.acceleration *= factor;
            }
            optimal_of(&q, Method::Fast).samples
        };
        assert!(looser(1.0 + shortfall * 1.01) <= 400, "{limit:?}");
        assert!(looser(1.0 + shortfall * 0.99) > 400, "{limit:?}");
        let shares: f64 = check
            .binding
            .expect("binding")
            .shares()
            .map(|s| s.share)
            .sum();
        assert!((shares - 1.0).abs() < 1e-9);
        let keys: Vec<String> = check
            .sensitivity
            .expect("sensitivities")
            .savings
            .iter()
            .map(|s| s.key())
            .collect();
        assert_eq!(
            keys,
            [
                "swing",
                "velocity_x",
                "acceleration_x",
                "velocity_y",
                "acceleration_y"
            ]
        );
    }
    let text = std::fs::read_to_string(example_path("two-axis-diagonal")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (time, code) in [("8.0", 1), ("8.5", 0)] {
        let path = dir.path().join(format!("{time}.toml"));
        let with = text.replace(
            "[planner]",
            &format!("[requirement]\narrival_time = {time}\n\n[planner]"),
        );
        std::fs::write(&path, with).unwrap();
        let run = craneplan(["plan", path.to_str().unwrap(), "--format", "json"]);
        assert_eq!(run.code, Some(code), "{time} s: {}", run.stderr);
        let doc = json(&run.stdout);
        let r = &doc["requirement"];
        assert_eq!(r["met"], code == 0, "{r}");
        if code == 0 {
            assert!(
                (r["spare_time"].as_f64().unwrap() - 0.26).abs() < 1e-9,
                "{r}"
            );
        } else {
            assert!(run
                .stderr
                .contains("cannot arrive within requirement.arrival_time = 8 s"));
        }
    }
    // Not yet with [robust]: refused, naming the table.
    let robust = std::fs::read_to_string(example_path("two-axis-robust")).unwrap();
    let path = dir.path().join("robust.toml");
    std::fs::write(
        &path,
        format!("{robust}\n[requirement]\narrival_time = 8.0\n"),
    )
    .unwrap();
    let run = craneplan(["plan", path.to_str().unwrap()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("[requirement]") && run.stderr.contains("[robust]"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_straight_path_from_a_state_on_its_line_takes_the_rest_of_the_plan() {
    // The plan from rest is the fastest, so from its state k samples in nothing is faster
    // than its remaining N* − k samples, and those are a plan: N* − k exactly.
    let problem = two_axis_example("two-axis-straight");
    let plan = optimal_of(&problem, Method::Fast);
    let k = 150;
    let mut later = problem.clone();
    for (a, axis) in later.axes.iter_mut().enumerate() {
        let tr = &plan.axes[a].trajectory;
        axis.start.position = tr.x[k];
        axis.start.velocity = tr.v[k];
        axis.start.swing_angle = tr.theta[k];
        axis.start.swing_rate = tr.omega[k];
    }
    assert!(!later.axes[0].start.is_at_rest() && !later.axes[1].start.is_at_rest());
    for method in [Method::Fast, Method::Reference] {
        let rest = optimal_of(&later, method);
        assert_eq!(rest.samples, plan.samples - k, "{method:?}");
        assert!(proven(&rest), "{method:?}");
        // On the line of the whole move, from (0, 0) to (10, 6), re-simulated.
        let runs = both_axes(&later, &rest);
        let l = problem.axes[0].crane.rope_length;
        let off = runs[0]
            .iter()
            .zip(&runs[1])
            .map(|(x, y)| {
                (6.0 * (x[0] + l * x[2]) - 10.0 * (y[0] + l * y[2])).abs() / 136f64.sqrt()
            })
            .fold(0.0, f64::max);
        assert!(off <= 1e-6, "{method:?}: {off}");
        assert!(max_total_swing(&runs) <= 0.1 * (1.0 + 1e-6), "{method:?}");
    }
}

#[test]
fn a_joystick_command_on_a_straight_path_is_the_binding_axis_s_own_move() {
    // To [1.0, 0.6] m/s along its own direction ĉ = (5, 3)/√34: y's 0.5 m/s^2 over its share
    // 3/√34 is the line's binding acceleration (x's allows more), so the move is y's alone
    // to 0.6 m/s with the swing within 3/√34 of 0.1 rad.
    let text = "[crane]\nrope_length = 1.2\ngravity = 9.8\n[target]\nvelocity = [1.0, 0.6]\n\
                [limits]\nswing_angle = 0.1\nvelocity = [2.0, 1.0]\nacceleration = [1.0, 0.5]\n\
                [planner]\nsample_period = 0.02\npath = \"straight\"\n";
    let problem = two_axis_text(text);
    let plan = optimal_of(&problem, Method::Fast);
    assert!(proven(&plan));
    let share = 3.0 / 34f64.sqrt();
    let mut y = Problem::new(
        Crane::new(1.2, 9.8),
        0.0,
        Limits::new(0.1 * share, 1.0, 0.5),
        0.02,
    );
    y.target = craneplan::problem::Target::moving_at(0.6);
    assert_eq!(plan.samples, plan_samples(&y));
    let l = 1.2;
    for (a, v) in [(0, 1.0), (1, 0.6)] {
        let tr = &plan.axes[a].trajectory;
        assert!((tr.v.last().unwrap() - v).abs() < 1e-6, "{a}");
        assert!(tr.theta.last().unwrap().abs() < 1e-6, "{a}");
    }
    // The payload on the line through the origin along (5, 3), at every sample.
    let (x, yy) = (&plan.axes[0].trajectory, &plan.axes[1].trajectory);
    let off = (0..x.t.len())
        .map(|k| (3.0 * (x.x[k] + l * x.theta[k]) - 5.0 * (yy.x[k] + l * yy.theta[k])).abs())
        .fold(0.0, f64::max)
        / 34f64.sqrt();
    assert!(off <= 1e-6, "{off}");
    // A free path with the total swing limited is no slower.
    let mut free = problem.clone();
    free.path = PathShape::Free;
    assert!(optimal_of(&free, Method::Fast).samples <= plan.samples);
    // Full speed on both drives: the line's speed is its limit exactly (here rounding once
    // put it 2e-16 above), and plans.
    let full = two_axis_text(
        &text
            .replace("velocity = [1.0, 0.6]", "velocity = [0.1, 1.0]")
            .replace("velocity = [2.0, 1.0]", "velocity = [0.1, 1.0]"),
    );
    let plan = optimal_of(&full, Method::Fast);
    for (a, v) in [(0, 0.1), (1, 1.0)] {
        let tr = &plan.axes[a].trajectory;
        assert!((tr.v.last().unwrap() - v).abs() < 1e-6, "{a}");
    }
}

#[test]
fn a_start_across_a_straight_path_s_line_is_refused_with_the_component() {
    let straight = |extra: &str| {
        let text = std::fs::read_to_string(example_path("two-axis-straight")).unwrap();
        let text = text.replace("[target]", &format!("[start]\n{extra}\n\n[target]"));
        problem_file::parse_axes(&text).map(|_| ())
    };
    // Along the line to (10, 6): accepted.
    straight("velocity = [0.5, 0.3]\nswing_angle = [-0.05, -0.03]").unwrap();
    let e = straight("velocity = [0.5, 0.0]").unwrap_err().to_string();
    assert!(
        e.contains("line 9: start.velocity = [0.5, 0.0]")
            && e.contains("-0.257")
            && e.contains("across the line"),
        "{e}"
    );
    let e = straight("swing_rate = [0.0, 0.01]")
        .unwrap_err()
        .to_string();
    assert!(e.contains("start.swing_rate") && e.contains("rad/s"), "{e}");
    // A velocity target sets the line; at rest, to a stop, there is none.
    let text = "[crane]\nrope_length = 1.2\n[target]\nvelocity = [0.0, 0.0]\n[limits]\n\
                swing_angle = 0.1\nvelocity = 1.0\nacceleration = 0.5\n[planner]\n\
                sample_period = 0.02\npath = \"straight\"\n";
    let e = problem_file::parse_axes(text).unwrap_err().to_string();
    assert!(
        e.contains("planner.path") && e.contains("needs a direction"),
        "{e}"
    );
}

/// `(header, rows)` of a CSV file of numbers.
fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `craneplan evaluate FILE --trajectory RUN --format json`, with its exit code.
fn evaluated(file: &str, run: &std::path::Path) -> (Option<i32>, serde_json::Value) {
    let file = example_path(file);
    let out = craneplan([
        "evaluate",
        file.to_str().unwrap(),
        "--trajectory",
        run.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(out.code == Some(0) || out.code == Some(1), "{}", out.stderr);
    (out.code, json(&out.stdout))
}

#[test]
fn evaluate_judges_both_axes_of_a_recording_on_the_total_swing_and_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = example_path("two-axis-diagonal");
    let run = craneplan([
        "compare",
        file.to_str().unwrap(),
        "--trajectories",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    // The total-swing plan itself: passed, at the minimum, its total swing as in the file.
    let (code, doc) = evaluated("two-axis-diagonal", &dir.path().join("total.csv"));
    assert_eq!(code, Some(0), "{doc}");
    assert_eq!(doc["efficiency"], 1.0, "{doc}");
    assert_eq!(doc["violations"].as_array().unwrap().len(), 0, "{doc}");
    let total = |name: &str| {
        let (header, rows) = read_csv(&dir.path().join(name));
        let column = |c: &str| header.iter().position(|h| h == c).unwrap();
        let (tx, ty) = (column("theta"), column("theta_y"));
        rows.iter().map(|r| r[tx].hypot(r[ty])).fold(0.0, f64::max)
    };
    let reported = doc["max_total_swing"].as_f64().unwrap();
    assert!((reported - total("total.csv")).abs() < 1e-12, "{doc}");
    // Each axis held to 0.1 rad on its own: each axis passes, the total breaks the limit.
    let (code, doc) = evaluated("two-axis-diagonal", &dir.path().join("per_axis.csv"));
    assert_eq!(code, Some(1), "{doc}");
    let violations = doc["violations"].as_array().unwrap();
    assert_eq!(violations.len(), 1, "{doc}");
    assert_eq!(violations[0]["limit"], "total_swing");
    assert!(violations[0]["axis"].is_null());
    let value = violations[0]["value"].as_f64().unwrap();
    assert!(
        value > 0.13 && (value - total("per_axis.csv")).abs() < 1e-12,
        "{doc}"
    );
    for axis in ["x", "y"] {
        assert_eq!(doc["axes"][axis]["passed"], true, "{axis}: {doc}");
    }
    // On the straight path's problem: the straight plan keeps to the line, the per-axis one
    // leaves it; the distance checked here from the file's own columns.
    let (code, doc) = evaluated("two-axis-straight", &dir.path().join("straight.csv"));
    assert_eq!(code, Some(0), "{doc}");
    assert!(doc["max_path_deviation"].as_f64().unwrap() <= 1e-6, "{doc}");
    let (code, doc) = evaluated("two-axis-straight", &dir.path().join("per_axis.csv"));
    assert_eq!(code, Some(1), "{doc}");
    let path = doc["violations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["limit"] == "path")
        .expect("a path violation");
    let (header, rows) = read_csv(&dir.path().join("per_axis.csv"));
    let column = |c: &str| header.iter().position(|h| h == c).unwrap();
    let l = 1.2;
    let off = rows
        .iter()
        .map(|r| {
            let p = [
                r[column("x")] + l * r[column("theta")],
                r[column("y")] + l * r[column("theta_y")],
            ];
            (6.0 * p[0] - 10.0 * p[1]).abs() / 136f64.sqrt()
        })
        .fold(0.0, f64::max);
    assert!(off > 0.1, "{off}");
    assert!(
        (path["value"].as_f64().unwrap() - off).abs() < 1e-9,
        "{doc}"
    );
    // The trolley's columns alone: both swings simulated from them, as the plan's.
    let (header, rows) = read_csv(&dir.path().join("total.csv"));
    let keep: Vec<usize> = ["t", "x", "v", "a", "y", "v_y", "a_y"]
        .iter()
        .map(|c| header.iter().position(|h| h == c).unwrap())
        .collect();
    let mut text = "t,x,v,a,y,v_y,a_y\n".to_string();
    for r in &rows {
        let cells: Vec<String> = keep.iter().map(|&i| r[i].to_string()).collect();
        text += &(cells.join(",") + "\n");
    }
    let trolley = dir.path().join("trolley.csv");
    std::fs::write(&trolley, text).unwrap();
    let (code, doc) = evaluated("two-axis-diagonal", &trolley);
    assert_eq!(code, Some(0), "{doc}");
    assert!(
        (doc["max_total_swing"].as_f64().unwrap() - reported).abs() < 1e-6,
        "{doc}"
    );
    assert_eq!(
        doc["axes"]["y"]["derived_columns"],
        serde_json::json!(["theta", "omega"])
    );
}

#[test]
fn a_two_axis_recording_names_its_bad_columns() {
    let dir = tempfile::tempdir().unwrap();
    let file = example_path("two-axis-diagonal");
    let cases = [
        ("t,x,v\n0,0,0\n1,0,0\n", "no column y"),
        (
            "t,x,y,omega_y\n0,0,0,0\n1,0,0,0\n",
            "column omega_y without column theta_y",
        ),
        (
            "t,x,y,theta_yy\n0,0,0,0\n1,0,0,0\n",
            "unknown column theta_yy, did you mean theta_y?",
        ),
        (
            "t,x,y,v_y\n0,0,0,0\n1,0,0,abc\n",
            "line 3: column v_y = \"abc\": not a number",
        ),
    ];
    for (text, message) in cases {
        let run = dir.path().join("run.csv");
        std::fs::write(&run, text).unwrap();
        let out = craneplan([
            "evaluate",
            file.to_str().unwrap(),
            "--trajectory",
            run.to_str().unwrap(),
        ]);
        assert_eq!(out.code, Some(2), "{text}: {}", out.stderr);
        assert!(out.stderr.contains(message), "{text}: {}", out.stderr);
    }
}
