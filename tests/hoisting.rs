//! Hoisting while travelling (`[[hoist]]`) planned end to end: the examples on both methods
//! against the sequential way, the rule that the move ends after the hoist, the stage maps
//! against the independent re-simulation, the refusals, and random problems.

mod common;

use common::{craneplan, example, example_path, json};
use craneplan::crane::hoisting::StageMaps;
use craneplan::problem::{Crane, HoistMove, Limits};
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

/// `craneplan plan <file> --method <method> --format json`, which must succeed.
fn plan_json(file: &std::path::Path, method: &str) -> Value {
    let run = craneplan([
        "plan",
        file.to_str().unwrap(),
        "--method",
        method,
        "--format",
        "json",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    json(&run.stdout)
}

/// The minimum time (s) of `problem` on the fast path.
fn arrival(problem: &Problem) -> f64 {
    let plan = plan_by(problem, Method::Fast).unwrap();
    assert_eq!(plan.status(), Status::Optimal, "{:?}", plan.message());
    plan.arrival_time().unwrap()
}

/// The sequential way: the hoist moves done alone before and after the travel, the travel
/// planned on the rope length between them (the README's comparison).
fn sequential(problem: &Problem, before: usize) -> (f64, f64) {
    let mut length = problem.crane.rope_length;
    let mut hoisting = 0.0;
    let mut travel_length = length;
    for (i, m) in problem.hoist.iter().enumerate() {
        hoisting += m.duration(length);
        length = m.rope_length;
        if i + 1 == before {
            travel_length = length;
        }
    }
    let mut travel = problem.clone();
    travel.hoist.clear();
    travel.crane.rope_length = travel_length;
    let travel = arrival(&travel);
    (hoisting + travel, travel)
}

#[test]
fn the_lift_during_the_papers_move_takes_7_84_s_against_12_60_s_one_after_the_other() {
    let path = example_path("hoisting-lift");
    let fast = plan_json(&path, "fast");
    let reference = plan_json(&path, "reference");
    for doc in [&fast, &reference] {
        assert_eq!(doc["samples"], 392);
        assert!((doc["arrival_time"].as_f64().unwrap() - 7.84).abs() < 1e-9);
        let cert = &doc["certificate"];
        assert_eq!(cert["farkas"]["proven"], true);
        assert_eq!(cert["hoist_end_samples"], 250);
        assert_eq!(doc["infeasible_samples"], 391);
        let length = column(doc, "rope_length");
        let rate = column(doc, "rope_rate");
        assert_eq!(length.len(), 393);
        assert_eq!((length[0], *length.last().unwrap()), (3.0, 1.0));
        assert!((rate[100] + 0.5).abs() < 1e-12, "{}", rate[100]);
        assert!(rate.iter().all(|r| (-0.5 - 1e-12..=0.0).contains(r)));
    }
    // On a fixed rope of 3 m the move takes 8.12 s, on 1 m 7.60 s; lifting first (5 s) and
    // travelling on 1 m takes 12.60 s.
    let p = example("hoisting-lift");
    let (total, travel) = sequential(&p, 1);
    assert!((travel - 7.60).abs() < 1e-9, "{travel}");
    assert!((total - 12.60).abs() < 1e-9, "{total}");
    let mut fixed = p.clone();
    fixed.hoist.clear();
    assert!((arrival(&fixed) - 8.12).abs() < 1e-9);
}

#[test]
fn lift_travel_and_lower_take_7_98_s_against_13_60_s_one_after_the_other() {
    let path = example_path("hoisting-lift-travel-lower");
    for method in ["fast", "reference"] {
        let doc = plan_json(&path, method);
        assert_eq!(doc["samples"], 399, "{method}");
        assert_eq!(doc["certificate"]["farkas"]["proven"], true);
        assert_eq!(doc["certificate"]["hoist_end_samples"], 350);
        let length = column(&doc, "rope_length");
        let shortest = length.iter().fold(f64::INFINITY, |m, l| m.min(*l));
        assert_eq!((shortest, *length.last().unwrap()), (1.0, 3.0));
    }
    let p = example("hoisting-lift-travel-lower");
    let (total, travel) = sequential(&p, 1);
    assert!((travel - 7.60).abs() < 1e-9, "{travel}");
    assert!((total - 13.60).abs() < 1e-9, "{total}");
}

#[test]
fn the_readme_quotes_these_figures() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for figure in [
        "**7.84 s (392 samples)**",
        "**12.60 s**",
        "the move on the 1 m rope, 7.60 s",
        "the move alone takes 8.12 s",
        "**7.98 s (399 samples)**",
        "**13.60 s**",
    ] {
        assert!(readme.contains(figure), "{figure}");
    }
}

#[test]
fn a_short_move_arrives_when_the_hoist_ends_with_no_lp_below_it() {
    // 1 m of travel under a lift of 10.4 s: the arrival is the hoist's end, N* − 1 ruled out
    // by the rule (no Farkas certificate needed), on both methods.
    let mut p = example("hoisting-lift");
    p.target.position = Some(1.0);
    p.hoist[0].velocity = 0.2;
    let end = p.hoist[0].duration(3.0);
    assert!((end - 10.4).abs() < 1e-12);
    for method in [Method::Fast, Method::Reference] {
        let plan = plan_by(&p, method).unwrap();
        let o = plan.optimal().expect("a plan");
        assert_eq!(o.certificate.samples, 520);
        assert_eq!(o.certificate.hoist_end_samples, Some(520));
        assert!(o.certificate.infeasibility.is_none());
        assert!(o.certificate.limit_slack > 0.5);
    }
}

#[test]
fn a_hoist_that_keeps_the_length_gives_the_fixed_ropes_answer() {
    // A "move" to the length the rope has runs the hoisting path (stage maps, landing,
    // verification, and between samples the hoisting check points and margin) on a rope that
    // never moves: the fixed rope's N* and certificate.
    for between in [false, true] {
        let mut p = example("hoisting-lift");
        p.hoist = vec![HoistMove::new(3.0, 0.5, 0.5)];
        p.planner.between_samples = between;
        let mut fixed = p.clone();
        fixed.hoist.clear();
        for method in [Method::Fast, Method::Reference] {
            let (a, b) = (
                plan_by(&p, method).unwrap(),
                plan_by(&fixed, method).unwrap(),
            );
            let (a, b) = (a.optimal().unwrap(), b.optimal().unwrap());
            if !between {
                assert_eq!(a.certificate.samples, 406);
            }
            assert_eq!(a.certificate.samples, b.certificate.samples, "{between}");
            assert!(a.certificate.infeasibility.as_ref().unwrap().farkas.proven);
            assert!(a.trajectory.rope_length.is_some() && b.trajectory.rope_length.is_none());
        }
    }
}

#[test]
fn the_planners_stage_maps_and_the_independent_re_simulation_agree_on_the_plan() {
    // The plan's inputs stepped through the planner's maps (collocation) land where the
    // verification's own integrator (3/8 rule on the varying-rope ODE) says, sample by sample.
    for jerk in [None, Some(2.0)] {
        let mut p = example("hoisting-lift-travel-lower");
        p.limits.jerk = jerk;
        let plan = plan_by(&p, Method::Fast).unwrap();
        let o = plan.optimal().expect("a plan");
        let maps = StageMaps::of(&p);
        let n = maps.after.g.nrows();
        let mut q = nalgebra::DVector::zeros(n);
        let tr = &o.trajectory;
        let mut worst = 0.0f64;
        for (k, &u) in o.inputs.iter().enumerate() {
            q = maps.g(k) * &q + maps.h(k) * u;
            worst = worst
                .max((q[0] - tr.x[k + 1]).abs() / 10.0)
                .max((q[1] - tr.v[k + 1]).abs() / 2.0)
                .max((q[2] - tr.theta[k + 1]).abs() / 0.1);
        }
        assert!(worst < 1e-8, "{jerk:?}: {worst}");
    }
}

#[test]
fn bad_hoisting_is_refused_with_its_key() {
    let dir = std::env::temp_dir().join(format!("craneplan-hoist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(example_path("hoisting-lift-travel-lower")).unwrap();
    let cases = [
        (
            base.replace("start_time = 4.0", "start_time = 2.5"),
            "line 27: hoist[2].start_time = 2.5: must be at least 3 s, when hoist[1] ends",
        ),
        (
            base.replace(
                "[[hoist]]\nrope_length = 1.0",
                "[[hoist]]\nrope_length = 0.001",
            ),
            "must be at most a quarter of the pendulum period 2 pi sqrt(l/g) = 0.06347 s of the \
             shortest rope, hoist[1].rope_length = 0.001 m",
        ),
        (
            base.replace("[planner]", "[planner]\nbetween_samples = true")
                .replace("sample_period = 0.02", "sample_period = 0.4")
                .replace("velocity = 1.0\nacceleration = 1.0", "velocity = 3.0\nacceleration = 10.0"),
            "planner.between_samples = true: with [[hoist]] needs the rope to move less per sample \
             than the shortest rope 1 m less g T^2/8: hoist speed 3 m/s times \
             planner.sample_period = 0.4 s must stay below 0.804 m",
        ),

        (
            base.replace(
                "gravity = 9.8",
                "gravity = 9.8\nrigging_length = 1.0\nhook_mass = 1.0\npayload_mass = 2.0",
            ),
            "crane.rigging_length = 1.0: is not supported with [[hoist]] yet",
        ),
        (
            base.replace(
                "velocity = 1.0\nacceleration = 1.0\nstart_time",
                "velocity = 1.0\nstart_time",
            ),
            "missing key hoist[2].acceleration (m/s^2) in [[hoist]] (the 2nd)",
        ),
        (
            std::fs::read_to_string(example_path("hoisting-lift"))
                .unwrap()
                .replace("[[hoist]]", "[hoist]"),
            "hoist must be an array of tables ([[hoist]]), one per move",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("case{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let run = craneplan(["plan", path.to_str().unwrap()]);
        assert_eq!(run.code, Some(2), "case {i}: {}", run.stderr);
        assert!(run.stderr.contains(expected), "case {i}: {}", run.stderr);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn between_samples_the_limits_hold_on_the_varying_rope_on_both_methods() {
    // The lift-travel-lower move in the jerk model with the limits held for all t: both
    // methods agree and prove N*, and this test's own fine RK4 on the varying-rope equation
    // finds the swing and the velocity within their limits between samples too.
    let mut p = example("hoisting-lift-travel-lower");
    p.limits.jerk = Some(2.0);
    p.planner.between_samples = true;
    let profile = p.rope_profile();
    let mut samples = Vec::new();
    for method in [Method::Fast, Method::Reference] {
        let plan = plan_by(&p, method).unwrap();
        let o = plan.optimal().expect("a plan");
        samples.push(o.certificate.samples);
        assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
        let (t, steps) = (p.planner.sample_period, 400);
        let h = t / steps as f64;
        // [v, θ, ω, a] under the held jerk.
        let mut y = [0.0f64; 4];
        let (mut swing, mut speed) = (0.0f64, 0.0f64);
        for (k, &jerk) in o.inputs.iter().enumerate() {
            let f = |tau: f64, y: [f64; 4]| {
                let (l, rate, _) = profile.at(tau);
                [
                    y[3],
                    y[2],
                    -(9.8 * y[1] + y[3] + 2.0 * rate * y[2]) / l,
                    jerk,
                ]
            };
            for i in 0..steps {
                let tau = k as f64 * t + i as f64 * h;
                y = common::rk4_step(f, tau, y, h);
                swing = swing.max(y[1].abs());
                speed = speed.max(y[0].abs());
            }
        }
        assert!(swing <= 0.1 * (1.0 + 1e-6), "{method:?}: {swing}");
        assert!(speed <= 2.0 * (1.0 + 1e-6), "{method:?}: {speed}");
        assert!(
            y.iter().all(|v| v.abs() < 1e-6),
            "{method:?}: ends at {y:?}"
        );
    }
    assert_eq!(samples[0], samples[1]);
}

fn any_hoisting_problem() -> impl Strategy<Value = Problem> {
    (
        (
            0.5f64..6.0,
            0.5f64..6.0,
            0.2f64..1.5,
            0.2f64..1.5,
            0.0f64..3.0,
        ),
        (0.5f64..12.0, 0.05f64..0.2, 0.5f64..2.0, 0.3f64..1.5),
        (
            any::<bool>(),
            any::<bool>(),
            0.5f64..3.0,
            0.02f64..0.08,
            0.0f64..1.0,
        ),
    )
        .prop_map(
            |(
                (l0, l1, hv, ha, start),
                (target, swing, velocity, acceleration),
                (jerk, overshoot, j, t, between),
            )| {
                let mut p = Problem::new(
                    Crane::new(l0, 9.81),
                    target,
                    Limits::new(swing, velocity, acceleration),
                    t,
                );
                p.hoist = vec![HoistMove::new(l1, hv, ha).starting_at(start)];
                p.limits.jerk = jerk.then_some(j);
                p.planner.no_overshoot = overshoot;
                p.planner.between_samples = between < 0.3;
                p
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: common::proptest_seed(), ..ProptestConfig::default() })]

    #[test]
    fn random_hoisting_problems_get_the_same_proven_minimum_on_both_methods(p in any_hoisting_problem()) {
        let (f, r) = common::on_both_methods(&p)?;
        let (f, r) = (&f, &r);
        let end = p.rope_profile().end_time();
        for o in [f, r] {
            let n = o.certificate.samples;
            prop_assert!(n as f64 * p.planner.sample_period >= end * (1.0 - 1e-12));
            match &o.certificate.infeasibility {
                Some(evidence) => prop_assert!(evidence.farkas.proven),
                None => prop_assert_eq!(o.certificate.hoist_end_samples, Some(n)),
            }
            let tr = &o.trajectory;
            let swing = tr.theta.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            prop_assert!(swing <= p.limits.swing_angle * (1.0 + 1e-6));
            let last = *tr.rope_length.as_ref().unwrap().last().unwrap();
            prop_assert_eq!(last, p.rope_profile().final_length());
        }
    }
}

#[test]
fn simulated_on_the_hoisting_crane_the_plan_holds_on_its_own_model_and_nearly_on_eq_1() {
    use craneplan::analysis::simulate::{simulate, ControllerKind, SimulationOptions};
    use craneplan::problem::SwingModel;
    let file =
        craneplan::io::problem_file::load_with_setup(&example_path("hoisting-lift-travel-lower"))
            .unwrap();
    for controller in [ControllerKind::OpenLoop, ControllerKind::Pd] {
        // On the linearized varying-rope pendulum the plan keeps the limit and leaves
        // (almost) no swing: the simulator's RK4 against the planner's collocation maps.
        let linear = SimulationOptions {
            controller,
            pendulum: SwingModel::Linear,
            ..Default::default()
        };
        let outcome = simulate(&file.problem, &file.setup, &linear, &Default::default()).unwrap();
        let sim = outcome.simulation.expect("a plan");
        assert!(sim.passed, "{controller:?}: {sim:?}");
        assert!(
            sim.residual_swing < 1e-6,
            "{controller:?}: {}",
            sim.residual_swing
        );
        let rope = sim
            .trajectory
            .run
            .rope_length
            .as_ref()
            .expect("the rope's column");
        assert_eq!(*rope.last().unwrap(), 3.0);
        // On eq. (1) with the rope's l' and l'' terms the swing stays within 1 % of the
        // limit and the residual is small, as on the fixed rope.
        let nonlinear = SimulationOptions {
            controller,
            ..Default::default()
        };
        let outcome =
            simulate(&file.problem, &file.setup, &nonlinear, &Default::default()).unwrap();
        let sim = outcome.simulation.expect("a plan");
        assert!(sim.max_swing < 0.101, "{controller:?}: {}", sim.max_swing);
        assert!(
            sim.residual_swing < 5e-3,
            "{controller:?}: {}",
            sim.residual_swing
        );
        assert!(sim.arrival_time.is_some());
    }
}

#[test]
fn compare_measures_every_method_on_the_varying_rope_with_the_sequential_way() {
    for (name, mttp, sequential) in [
        ("hoisting-lift", 7.84, 12.60),
        ("hoisting-lift-travel-lower", 7.98, 13.60),
    ] {
        let run = craneplan([
            "compare",
            example_path(name).to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        let doc = json(&run.stdout);
        let method = |id: &str| {
            doc["methods"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["name"] == id)
                .unwrap_or_else(|| panic!("{name}: no {id}"))
                .clone()
        };
        let names: Vec<&str> = doc["methods"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["mttp", "bang-bang", "sequential"], "{name}");
        // The plan, integrated on the varying rope by compare's own RK4, keeps the limit and
        // arrives at rest: the planner's maps and the measurement agree.
        let m = method("mttp");
        assert!(
            (m["arrival_time"].as_f64().unwrap() - mttp).abs() < 1e-9,
            "{name}"
        );
        assert!(m["residual_swing"].as_f64().unwrap() < 1e-6, "{name}");
        assert!(
            m["max_swing"].as_f64().unwrap() <= 0.1 * (1.0 + 1e-6),
            "{name}"
        );
        let s = method("sequential");
        assert!(
            (s["arrival_time"].as_f64().unwrap() - sequential).abs() < 1e-9,
            "{name}"
        );
        assert_eq!(s["satisfies"]["swing"], true);
        assert!(s["residual_swing"].as_f64().unwrap() < 1e-6, "{name}");
    }
}

#[test]
fn evaluate_judges_the_plans_own_csv_on_the_varying_rope() {
    // The plan's CSV read back (rope columns included): it passes at full efficiency, with
    // the swing simulated on the varying rope when the recording leaves it out.
    let dir = std::env::temp_dir().join(format!("craneplan-hoist-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let problem = example_path("hoisting-lift-travel-lower");
    let csv = craneplan(["plan", problem.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(csv.code, Some(0), "{}", csv.stderr);
    let trolley_only: String = csv
        .stdout
        .lines()
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            [cells[0], cells[1], cells[2], cells[5]].join(",") + "\n"
        })
        .collect();
    // `craneplan evaluate` on `text` written as `name`: its exit code and JSON report.
    let evaluate = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        common::evaluate_json(&problem, &path)
    };
    for (name, text, derived) in [
        ("full.csv", csv.stdout.clone(), false),
        ("trolley.csv", trolley_only, true),
    ] {
        let (code, doc) = evaluate(name, &text);
        assert_eq!(code, Some(0), "{name}");
        assert_eq!(doc["passed"], true, "{name}");
        assert_eq!(doc["efficiency"], 1.0, "{name}");
        assert!(doc["residual_swing"].as_f64().unwrap() < 1e-6, "{name}");
        assert!(
            doc["max_swing"].as_f64().unwrap() <= 0.1 * (1.0 + 1e-6),
            "{name}"
        );
        assert_eq!(
            doc["notes"].as_array().unwrap().len(),
            0,
            "{name}: {}",
            doc["notes"]
        );
        let derived_columns = doc["derived_columns"].to_string();
        assert_eq!(derived_columns.contains("theta"), derived, "{name}");
    }
    // A rope column that is not the problem's rope is noted, not used.
    let (_, doc) = evaluate("other-rope.csv", &csv.stdout.replace(",3,0\n", ",3.5,0\n"));
    assert!(
        doc["notes"][0].as_str().unwrap().starts_with(
            "the recorded rope_length differs from the problem's rope by up to 5.00e-1 m"
        ),
        "{}",
        doc["notes"]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_moving_and_swinging_start_plans_with_hoisting_on_both_methods() {
    // Moving at 0.5 m/s with the payload swinging when the lift starts.
    let mut p = example("hoisting-lift");
    p.start.velocity = 0.5;
    p.start.swing_angle = 0.03;
    p.start.swing_rate = -0.05;
    let mut samples = Vec::new();
    for method in [Method::Fast, Method::Reference] {
        let plan = plan_by(&p, method).unwrap();
        let o = plan.optimal().expect("a plan");
        assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
        assert_eq!(o.trajectory.theta[0], 0.03);
        samples.push(o.certificate.samples);
    }
    assert_eq!(samples, [373, 373]);
}

#[test]
fn on_the_nonlinear_crane_the_hoisting_plans_hold_and_leave_no_swing() {
    // planner.model = "nonlinear": refined on eq. (1) with the rope's 2 l' omega term, the same
    // N* on both methods, and the simulator (its own RK4 on eq. 1 with the varying rope) finds
    // the limits kept and no swing left.
    use craneplan::analysis::simulate::{simulate, SimulationOptions};
    use craneplan::problem::SwingModel;
    for (name, samples) in [("hoisting-lift", 392), ("hoisting-lift-travel-lower", 399)] {
        let mut file = craneplan::io::problem_file::load_with_setup(&example_path(name)).unwrap();
        file.problem.planner.model = SwingModel::Nonlinear;
        for method in [Method::Fast, Method::Reference] {
            let plan = plan_by(&file.problem, method).unwrap();
            let o = plan.optimal().expect("a plan");
            assert_eq!(o.certificate.samples, samples, "{name} {method:?}");
            assert!(o.nonlinear.is_some());
            assert!(o.trajectory.rope_length.is_some());
        }
        let outcome = simulate(
            &file.problem,
            &file.setup,
            &SimulationOptions::default(),
            &Default::default(),
        )
        .unwrap();
        let sim = outcome.simulation.expect("a plan");
        assert!(sim.passed, "{name}: {sim:?}");
        assert!(sim.residual_swing < 1e-8, "{name}: {}", sim.residual_swing);
    }
    // Where the hoist's end binds, the refinement stops there too.
    let mut p = example("hoisting-lift");
    p.target.position = Some(1.0);
    p.hoist[0].velocity = 0.2;
    p.planner.model = SwingModel::Nonlinear;
    let plan = plan_by(&p, Method::Fast).unwrap();
    let o = plan.optimal().expect("a plan");
    assert_eq!(o.certificate.samples, 520);
    assert_eq!(o.certificate.hoist_end_samples, Some(520));
}
