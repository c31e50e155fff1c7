//! Velocity targets (the joystick): the move ends at a commanded speed with the swing at rest,
//! anywhere. Checked against the tests' own truth: a dense LP on a closed-form discretization
//! solved by Clarabel directly, an RK4 re-simulation, and the ZV ramp's closed form.

mod common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use common::{craneplan, example, example_path, json, on_both_methods, optimal, rk4_step};
use craneplan::problem::{Crane, Limits, Target};
use craneplan::Problem;
use proptest::prelude::*;

/// An affine function of the inputs: `c[0] + Σ_k c[k + 1] u_k`.
type Affine = Vec<f64>;

/// Whether some inputs bring `p` (single pendulum, acceleration model, linear, limits at the
/// samples) from its start to its velocity target in `n` samples, by the tests' own LP:
/// every state an affine function of the inputs from the pendulum's closed form under a
/// held acceleration, `θ(t) = (θ_k + a/g) cos wt + (ω_k/w) sin wt − a/g`,
/// `ω(t) = −w (θ_k + a/g) sin wt + ω_k cos wt`, `v(t) = v_k + a t`; rows `|u_k| ≤ a_max`,
/// `|v_k| ≤ v_max` and `|θ_k| ≤ θ_max` for `k = 1 … N`, and `v_N = v_f`, `θ_N = ω_N = 0`.
fn dense_lp_feasible(p: &Problem, n: usize) -> bool {
    let (g, l, t) = (
        p.crane.gravity,
        p.crane.rope_length,
        p.planner.sample_period,
    );
    let w = (g / l).sqrt();
    let (c, s) = ((w * t).cos(), (w * t).sin());
    let lim = &p.limits;
    let constant = |value: f64| {
        let mut f = vec![0.0; n + 1];
        f[0] = value;
        f
    };
    let (mut v, mut theta, mut omega) = (
        constant(p.start.velocity),
        constant(p.start.swing_angle),
        constant(p.start.swing_rate),
    );
    // Rows `A u ≤ b` (inequalities) and `A u = b` (equalities), as affine functions `f` with
    // `f(u) ≤ bound` / `f(u) = value`.
    let mut less: Vec<(Affine, f64)> = Vec::new();
    for k in 0..n {
        let mut input = vec![0.0; n + 1];
        input[k + 1] = 1.0;
        less.push((input.clone(), lim.acceleration));
        less.push((input.iter().map(|x| -x).collect(), lim.acceleration));
        let shifted: Affine = (0..=n).map(|i| theta[i] + input[i] / g).collect();
        let next_theta: Affine = (0..=n)
            .map(|i| shifted[i] * c + omega[i] / w * s - input[i] / g)
            .collect();
        let next_omega: Affine = (0..=n)
            .map(|i| -w * shifted[i] * s + omega[i] * c)
            .collect();
        v = (0..=n).map(|i| v[i] + input[i] * t).collect();
        (theta, omega) = (next_theta, next_omega);
        for (f, bound) in [(&v, lim.velocity), (&theta, lim.swing_angle)] {
            less.push((f.clone(), bound));
            less.push((f.iter().map(|x| -x).collect(), bound));
        }
    }
    let equal = [(v, p.target.end_velocity()), (theta, 0.0), (omega, 0.0)];
    // Clarabel's `A x + s = b`: equalities in the zero cone first, then `s ≥ 0`.
    let (mut rows, mut cols, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (r, (f, value)) in equal.iter().chain(less.iter()).enumerate() {
        for (j, &coef) in f.iter().enumerate().skip(1) {
            if coef != 0.0 {
                rows.push(r);
                cols.push(j - 1);
                vals.push(coef);
            }
        }
        b.push(value - f[0]);
    }
    let a = CscMatrix::new_from_triplets(b.len(), n, rows, cols, vals);
    let cones = [
        SupportedConeT::ZeroConeT(equal.len()),
        SupportedConeT::NonnegativeConeT(less.len()),
    ];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let zero = CscMatrix::zeros((n, n));
    let mut solver = DefaultSolver::new(&zero, &vec![0.0; n], &a, &b, &cones, settings)
        .expect("the dense LP is well formed");
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => true,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => false,
        other => panic!("the dense LP at N = {n}: {other:?}"),
    }
}

/// The plan's inputs re-simulated with RK4 on `θ'' = −(g θ + a)/l` (100 steps a sample):
/// the largest `|θ|`, `|v|` at the samples and the final `(v, θ, ω)`.
fn resimulate(p: &Problem, inputs: &[f64]) -> (f64, f64, [f64; 3]) {
    resimulate_on(p, inputs, |theta, a, g| g * theta + a)
}

/// [`resimulate`] on `l θ'' = −pull(θ, a, g)`.
fn resimulate_on(
    p: &Problem,
    inputs: &[f64],
    pull: impl Fn(f64, f64, f64) -> f64,
) -> (f64, f64, [f64; 3]) {
    let (g, l, t) = (
        p.crane.gravity,
        p.crane.rope_length,
        p.planner.sample_period,
    );
    let s = &p.start;
    let mut y = [s.velocity, s.swing_angle, s.swing_rate];
    let (mut swing, mut speed) = (y[1].abs(), y[0].abs());
    const STEPS: usize = 100;
    for &a in inputs {
        for step in 0..STEPS {
            let f = |_: f64, y: [f64; 3]| [a, y[2], -pull(y[1], a, g) / l];
            y = rk4_step(f, step as f64, y, t / STEPS as f64);
        }
        swing = swing.max(y[1].abs());
        speed = speed.max(y[0].abs());
    }
    (swing, speed, y)
}

#[test]
fn full_speed_on_a_five_metre_rope_takes_3_20_s_and_3_15_s_is_proven_impossible() {
    let p = example("joystick");
    assert_eq!(p.target, Target::moving_at(1.0));
    assert_eq!(p.target.end_velocity(), p.limits.velocity, "full speed");
    let (fast, reference) = on_both_methods(&p).unwrap();
    assert_eq!(fast.certificate.samples, 64, "3.20 s at T = 0.05 s");
    assert_eq!(reference.certificate.samples, 64);
    for plan in [&fast, &reference] {
        let proof = plan.certificate.infeasibility.as_ref().expect("N* − 1 > 0");
        assert!(proof.farkas.proven, "63 samples proven infeasible");
    }
    // The tests' own LP agrees on both sides of N*.
    assert!(dense_lp_feasible(&p, 64));
    assert!(!dense_lp_feasible(&p, 63));
    // And the plan's inputs, re-simulated, end at 1 m/s with the swing at rest.
    let (swing, speed, end) = resimulate(&p, &fast.inputs);
    assert!(swing <= 0.1 * (1.0 + 1e-6), "{swing}");
    assert!(speed <= 1.0 + 1e-9, "{speed}");
    assert!((end[0] - 1.0).abs() < 1e-9, "v = {}", end[0]);
    assert!(end[1].abs() < 1e-7 && end[2].abs() < 1e-7, "{end:?}");
    assert!(fast.inputs.iter().all(|a| a.abs() <= 0.5 * (1.0 + 1e-9)));
}

#[test]
fn the_zv_ramp_is_the_rigid_ramp_plus_half_a_period_and_slower_than_the_plan() {
    let run = craneplan([
        "compare",
        example_path("joystick").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let report = json(&run.stdout);
    let time = |name: &str| {
        report["methods"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("no {name} in {report}"))["arrival_time"]
            .as_f64()
            .unwrap()
    };
    // 1 m/s at 0.5 m/s² takes 2 s; ZV adds π √(l/g) = 2.2429 s: "accelerate, coast at half
    // speed, accelerate", each half at a_max / 2.
    let zv = 2.0 + std::f64::consts::PI * (5.0f64 / 9.81).sqrt();
    assert!((time("zv") - zv).abs() < 1e-9, "{} vs {zv}", time("zv"));
    assert!((zv - 4.2429).abs() < 1e-4);
    assert!((time("mttp") - 3.2).abs() < 1e-9);
}

#[test]
fn the_jerk_model_ends_at_the_speed_with_no_acceleration_and_no_swing_between_samples() {
    let mut p = example("joystick");
    p.limits.jerk = Some(1.0);
    p.planner.between_samples = true;
    let (_, plan) = optimal(&p);
    let tr = &plan.trajectory;
    let last = tr.samples();
    assert!((tr.v[last] - 1.0).abs() < 1e-9);
    assert!(tr.a[last].abs() < 1e-9, "a = {}", tr.a[last]);
    assert!(plan.verification.max_swing_continuous <= 0.1 * (1.0 + 1e-6));
    // The S-curve ramp alone takes 1/0.5 + 0.5/1 = 2.5 s: the swing costs more.
    assert!(plan.certificate.samples as f64 * 0.05 > 2.5);
    assert!(plan.certificate.infeasibility.unwrap().farkas.proven);
}

#[test]
fn stopping_a_swinging_load_anywhere_and_reversing_plan_and_verify() {
    let mut stop = example("joystick");
    stop.start.velocity = 1.0;
    stop.start.swing_angle = 0.05;
    stop.target = Target::moving_at(0.0);
    let mut reverse = example("joystick");
    reverse.start.velocity = 1.0;
    reverse.target = Target::moving_at(-1.0);
    for p in [stop, reverse] {
        let (fast, _) = on_both_methods(&p).unwrap();
        let n = fast.certificate.samples;
        assert!(
            dense_lp_feasible(&p, n) && !dense_lp_feasible(&p, n - 1),
            "N* = {n}"
        );
        let (_, _, end) = resimulate(&p, &fast.inputs);
        assert!((end[0] - p.target.end_velocity()).abs() < 1e-9, "{end:?}");
    }
}

#[test]
fn a_double_pendulum_and_a_hoisting_rope_reach_the_speed_with_every_block_at_rest() {
    let mut double = example("double-pendulum");
    double.target = Target::moving_at(0.5);
    let mut hoisting = example("hoisting-lift");
    hoisting.target = Target::moving_at(0.5);
    hoisting.planner.no_overshoot = false;
    for p in [double, hoisting] {
        let (_, plan) = optimal(&p);
        let tr = &plan.trajectory;
        let last = tr.samples();
        assert!((tr.v[last] - 0.5).abs() < 1e-9, "v = {}", tr.v[last]);
        assert!(tr.theta[last].abs() < 1e-9 && tr.omega[last].abs() < 1e-9);
        if let (Some(theta2), Some(omega2)) = (&tr.theta2, &tr.omega2) {
            assert!(theta2[last].abs() < 1e-9 && omega2[last].abs() < 1e-9);
        }
    }
}

#[test]
fn a_target_is_a_position_or_a_velocity_and_a_velocity_refuses_what_needs_a_position() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("joystick")).unwrap();
    let cases = [
        (
            text.replace("velocity = 1.0           # m/s (instead", "position = 1.0 #"),
            None,
            "",
        ),
        (
            text.replace("[target]\n", "[target]\nposition = 3.0\n"),
            Some("line"),
            "target.velocity = 1.0: cannot be given with target.position",
        ),
        (
            text.replace("velocity = 1.0           # m/s (instead", "# (instead"),
            None,
            "missing key target.position (m) or target.velocity (m/s) in [target]",
        ),
        (
            text.replace("velocity = 1.0           # m/s (instead", "velocity = 1.5 #"),
            Some("line"),
            "target.velocity = 1.5: must be within limits.velocity = 1: |target.velocity| <= 1 (m/s)",
        ),
        (
            text.replace("[planner]\n", "[planner]\nno_overshoot = true\n"),
            Some("line"),
            "target.velocity = 1.0: is not supported with planner.no_overshoot",
        ),
    ];
    for (i, (file, _, message)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("case-{i}.toml"));
        std::fs::write(&path, file).unwrap();
        let run = craneplan(["plan", path.to_str().unwrap()]);
        if message.is_empty() {
            assert_eq!(run.code, Some(0), "a position target plans: {}", run.stderr);
            continue;
        }
        assert_eq!(run.code, Some(2), "{file}\n{}", run.stderr);
        assert!(run.stderr.contains(message), "{}", run.stderr);
    }
}

#[test]
fn simulated_and_recorded_joystick_moves_arrive_when_they_hold_the_speed() {
    let file = example_path("joystick");
    let file = file.to_str().unwrap();
    // The PD-tracked plan on the force-driven nonlinear crane reaches 1 m/s and holds it.
    let run = craneplan(["simulate", file, "--controller", "pd", "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let sim = json(&run.stdout);
    assert_eq!(sim["target"], serde_json::Value::Null);
    assert_eq!(sim["target_velocity"], 1.0);
    assert_eq!(sim["final_position_error"], serde_json::Value::Null);
    assert!((sim["final_velocity"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    let arrival = sim["arrival_time"].as_f64().unwrap();
    assert!((arrival - 3.2).abs() < 0.05, "{arrival}");
    // The plan's own CSV, evaluated, arrives at 3.20 s: 100 % of the minimum.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("plan.csv");
    let plan = craneplan(["plan", file, "--format", "csv"]);
    std::fs::write(&csv, &plan.stdout).unwrap();
    let evaluate = |csv: &std::path::Path| {
        craneplan([
            "evaluate",
            file,
            "--trajectory",
            csv.to_str().unwrap(),
            "--format",
            "json",
        ])
    };
    let run = evaluate(&csv);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let ev = json(&run.stdout);
    assert!(
        (ev["arrival_time"].as_f64().unwrap() - 3.2).abs() < 1e-9,
        "{ev}"
    );
    // The same motion at half the speed (t, x, v only) never arrives at 1 m/s.
    let mut half = String::from("t,x,v\n");
    for line in plan.stdout.lines().skip(1) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        half += &format!("{},{},{}\n", cells[0], cells[1] / 2.0, cells[2] / 2.0);
    }
    std::fs::write(&csv, half).unwrap();
    let run = evaluate(&csv);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert_eq!(json(&run.stdout)["arrival_time"], serde_json::Value::Null);
}

#[test]
fn on_the_nonlinear_pendulum_a_hard_command_ends_at_the_speed_with_no_swing() {
    // 3 m/s at 3 m/s² on a 2 m rope with 0.3 rad allowed: angles where sin θ ≠ θ.
    let mut p = example("joystick");
    p.crane.rope_length = 2.0;
    p.limits = Limits::new(0.3, 3.0, 3.0);
    p.target = Target::moving_at(3.0);
    p.planner.sample_period = 0.02;
    p.planner.model = craneplan::problem::SwingModel::Nonlinear;
    let (_, plan) = optimal(&p);
    // Re-simulated on eq. (1), θ'' = −(g sin θ + a cos θ)/l.
    let (swing, speed, end) = resimulate_on(&p, &plan.inputs, |theta, a, g| {
        g * theta.sin() + a * theta.cos()
    });
    assert!(swing <= 0.3 * (1.0 + 1e-6), "{swing}");
    assert!(speed <= 3.0 * (1.0 + 1e-9), "{speed}");
    assert!((end[0] - 3.0).abs() < 1e-9, "{end:?}");
    let residual = (end[1].powi(2) + 2.0 / 9.81 * end[2].powi(2)).sqrt();
    assert!(residual < 1e-5, "residual swing {residual} rad");
    // The small-angle plan, re-simulated on eq. (1), leaves a swing.
    let mut linear = p.clone();
    linear.planner.model = craneplan::problem::SwingModel::Linear;
    let (_, small) = optimal(&linear);
    let (_, _, end) = resimulate_on(&linear, &small.inputs, |theta, a, g| {
        g * theta.sin() + a * theta.cos()
    });
    let left = (end[1].powi(2) + 2.0 / 9.81 * end[2].powi(2)).sqrt();
    assert!(
        left > 100.0 * residual.max(1e-7),
        "the small-angle plan leaves {left} rad"
    );
}

#[test]
fn a_required_time_is_answered_with_the_shortfall_of_the_speed_change() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("joystick")).unwrap();
    for (required, code, expected) in [(3.0, 1, "NOT met"), (3.5, 0, "met, 0.3 s to spare")] {
        let path = dir.path().join(format!("in-{required}.toml"));
        let with = format!("[requirement]\narrival_time = {required}\n[planner]\n");
        std::fs::write(&path, text.replace("[planner]\n", &with)).unwrap();
        let run = craneplan(["plan", path.to_str().unwrap()]);
        assert_eq!(run.code, Some(code), "{}", run.stderr);
        assert!(run.stdout.contains(expected), "{}", run.stdout);
    }
}

#[test]
fn a_rope_known_to_20_percent_reaches_full_speed_with_little_swing_on_every_length() {
    let mut p = example("joystick");
    p.robust = Some(craneplan::problem::Robust::new(4.0, 6.0, 0.004));
    let (_, plan) = optimal(&p);
    assert!(
        plan.certificate
            .infeasibility
            .as_ref()
            .unwrap()
            .farkas
            .proven
    );
    let seconds = plan.certificate.samples as f64 * 0.05;
    // Slower than the nominal plan's 3.20 s, faster than the ZVD ramp's 2 + 2π √(l/g).
    let zvd = 2.0 + std::f64::consts::TAU * (5.0f64 / 9.81).sqrt();
    assert!(seconds > 3.2 && seconds < zvd, "{seconds} s");
    // On every true length of the range the inputs, re-simulated, end at 1 m/s with at most
    // the residual swing amplitude √(θ² + (l/g) ω²) and within the swing limit.
    for i in 0..=20 {
        let mut true_rope = example("joystick");
        true_rope.crane.rope_length = 4.0 + 2.0 * i as f64 / 20.0;
        let (swing, _, end) = resimulate(&true_rope, &plan.inputs);
        let l = true_rope.crane.rope_length;
        let residual = (end[1].powi(2) + l / 9.81 * end[2].powi(2)).sqrt();
        assert!(
            residual <= 0.004 * (1.0 + 1e-4),
            "l = {l}: residual {residual}"
        );
        assert!(swing <= 0.1 * (1.0 + 1e-6), "l = {l}: swing {swing}");
        assert!((end[0] - 1.0).abs() < 1e-9);
    }
}

/// Random velocity targets on the paper's kind of crane: rope, limits, a start moving and
/// swinging, and a commanded speed anywhere in the limit, a third of them at full speed.
fn velocity_problem() -> impl Strategy<Value = Problem> {
    (
        0.5f64..8.0,
        0.03f64..0.2,
        0.3f64..3.0,
        0.2f64..2.0,
        prop_oneof![Just(None), (-1.0f64..1.0).prop_map(Some)],
        -0.8f64..0.8,
        -0.8f64..0.8,
        prop_oneof![Just(0.02), Just(0.05)],
    )
        .prop_map(|(l, swing, v_max, a_max, v_f, v0, theta0, t)| {
            let limits = Limits::new(swing, v_max, a_max);
            let mut p = Problem::new(Crane::new(l, 9.81), 0.0, limits, t);
            p.target = Target::moving_at(v_f.map_or(v_max, |f| f * v_max));
            p.start.velocity = v0 * v_max;
            p.start.swing_angle = theta0 * swing;
            p.planner.max_duration = Some(120.0);
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_planners_horizon_is_the_dense_lps_and_its_plan_resimulates(p in velocity_problem()) {
        let (fast, _) = on_both_methods(&p)?;
        let n = fast.certificate.samples;
        prop_assert!(dense_lp_feasible(&p, n), "N* = {} feasible", n);
        if n > 1 {
            prop_assert!(!dense_lp_feasible(&p, n - 1), "N* − 1 = {} infeasible", n - 1);
        }
        let (swing, speed, end) = resimulate(&p, &fast.inputs);
        let lim = &p.limits;
        prop_assert!(swing <= lim.swing_angle * (1.0 + 1e-5) + 1e-9, "swing {}", swing);
        prop_assert!(speed <= lim.velocity * (1.0 + 1e-9), "speed {}", speed);
        let v_f = p.target.end_velocity();
        prop_assert!((end[0] - v_f).abs() <= 1e-6 * lim.velocity, "v {} vs {}", end[0], v_f);
        prop_assert!(end[1].abs() <= 1e-6 * lim.swing_angle, "theta {}", end[1]);
    }
}
