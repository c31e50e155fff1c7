//! Robust plans (`[robust]`): the example on both methods, the range checked by an independent
//! integration at many more lengths than the proof evaluates, the nominal plan's fragility that
//! motivates it, the jerk model, the refusals, and random problems.

mod common;

use common::{craneplan, example, example_path, json, rk4_step};
use craneplan::planner::robust::interval;
use craneplan::problem::{Crane, Limits, Robust};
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

/// The largest swing at the samples and the residual amplitude at arrival of the linearized
/// pendulum of length `l` under the trolley acceleration `a(t)`, piecewise linear between the
/// samples `t_k = k T` with values `acc[k]` at their start and slopes `jerk[k]` (0 in the
/// acceleration model), from the swing `start`: RK4 with 64 steps per sample, in this test,
/// sharing nothing with the planner or its proof.
fn integrate(acc: &[f64], jerk: &[f64], t: f64, l: f64, start: (f64, f64)) -> (f64, f64) {
    let (largest, residual, _) = integrate_everywhere(acc, jerk, t, l, start);
    (largest, residual)
}

/// [`integrate`], and the largest swing at every one of its RK4 steps too (64 per sample).
fn integrate_everywhere(
    acc: &[f64],
    jerk: &[f64],
    t: f64,
    l: f64,
    start: (f64, f64),
) -> (f64, f64, f64) {
    let g = 9.8;
    let mut y = [start.0, start.1];
    let mut largest = y[0].abs();
    let mut everywhere = largest;
    let h = t / 64.0;
    for k in 0..acc.len() - 1 {
        // τ from the start of sample k.
        let f = |tau: f64, [th, om]: [f64; 2]| [om, -(g / l) * th - (acc[k] + jerk[k] * tau) / l];
        for s in 0..64 {
            y = rk4_step(f, s as f64 * h, y, h);
            everywhere = everywhere.max(y[0].abs());
        }
        largest = largest.max(y[0].abs());
    }
    (largest, y[0].hypot(y[1] * (l / g).sqrt()), everywhere)
}

/// The JSON plan's acceleration and jerk columns as `integrate` reads them: in the
/// acceleration model `a[k]` is held over sample `k`; in the jerk model `a` is the state and
/// `jerk[k]` is held.
fn drive(doc: &Value) -> (Vec<f64>, Vec<f64>) {
    let acc = column(doc, "a");
    let jerk = match doc["trajectory"].get("jerk") {
        Some(_) => column(doc, "jerk"),
        None => vec![0.0; acc.len()],
    };
    (acc, jerk)
}

/// `craneplan plan FILE --method METHOD --format json`, which must exit 0.
fn plan_json(path: &std::path::Path, method: &str) -> Value {
    let file = path.to_str().unwrap();
    let run = craneplan(["plan", file, "--method", method, "--format", "json"]);
    assert_eq!(run.code, Some(0), "{file} {method}: {}", run.stderr);
    json(&run.stdout)
}

#[test]
fn the_papers_move_holds_every_rope_length_from_0_96_to_1_44_m_in_8_20_s() {
    let path = example_path("robust-rope");
    let (fast, reference) = (plan_json(&path, "fast"), plan_json(&path, "reference"));
    for doc in [&fast, &reference] {
        assert_eq!(doc["samples"], 410);
        assert!((doc["arrival_time"].as_f64().unwrap() - 8.2).abs() < 1e-9);
        assert_eq!(doc["certificate"]["farkas"]["proven"], true);
        assert_eq!(doc["infeasible_samples"], 409);
        let r = &doc["robust"];
        assert_eq!(r["rope_length_min"], 0.96);
        assert_eq!(r["rope_length_max"], 1.44);
        assert_eq!(r["residual_swing_limit"], 0.004);
        assert_eq!(r["lower_bound_samples"], 408);
        assert_eq!(r["lower_bound_proven"], true);
        assert!(r["max_residual_swing"].as_f64().unwrap() <= 0.004);
        assert!(r["max_swing"].as_f64().unwrap() <= 0.1);
        let lengths = r["model_lengths"].as_array().unwrap();
        assert_eq!(lengths[0], 1.2);
        assert_eq!(lengths.len(), 4, "{lengths:?}");
        assert_eq!(r["lengths"].as_array().unwrap().len(), 101);
        assert_eq!(r["residual"].as_array().unwrap().len(), 101);
        // Within 2 % of the lower bound, as the issue asks.
        let bound = r["lower_bound_samples"].as_f64().unwrap();
        assert!(doc["samples"].as_f64().unwrap() <= 1.02 * bound);
        // The nominal length arrives at rest.
        let theta = column(doc, "theta");
        assert!(theta.last().unwrap().abs() < 1e-9);
    }
    // 1001 lengths across the range, integrated independently: every one within both limits.
    let (acc, jerk) = drive(&fast);
    for i in 0..=1000 {
        let l = 0.96 + 0.48 * i as f64 / 1000.0;
        let (swing, residual) = integrate(&acc, &jerk, 0.02, l, (0.0, 0.0));
        assert!(swing <= 0.1 * (1.0 + 1e-9), "l = {l}: swing {swing}");
        assert!(
            residual <= 0.004 * (1.0 + 1e-6),
            "l = {l}: residual {residual}"
        );
    }
    // The report's curve is what the integration finds.
    let curve = &fast["robust"];
    for i in [0, 17, 50, 83, 100] {
        let l = curve["lengths"][i].as_f64().unwrap();
        let reported = curve["residual"][i].as_f64().unwrap();
        let (_, residual) = integrate(&acc, &jerk, 0.02, l, (0.0, 0.0));
        assert!(
            (reported - residual).abs() < 1e-9,
            "l = {l}: {reported} vs {residual}"
        );
    }
}

#[test]
fn between_samples_every_length_of_the_range_holds_the_swing_at_every_instant() {
    // The example with planner.between_samples, on both methods and both input models.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("robust-rope")).unwrap();
    let between = text.replace(
        "sample_period = 0.02     # s",
        "sample_period = 0.02\nbetween_samples = true",
    );
    assert_ne!(between, text);
    let jerk = between.replace(
        "acceleration = 1.0       # m/s^2",
        "acceleration = 1.0\njerk = 2.0",
    );
    assert_ne!(jerk, between);
    for (name, text, samples) in [("acceleration", &between, 410), ("jerk", &jerk, 434)] {
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let mut plans = Vec::new();
        for method in ["fast", "reference"] {
            let doc = plan_json(&path, method);
            assert_eq!(doc["samples"], samples, "{name} {method}");
            assert_eq!(doc["certificate"]["farkas"]["proven"], true);
            let r = &doc["robust"];
            assert!(r["max_swing"].as_f64().unwrap() <= 0.1, "{name} {method}");
            assert!(r["max_residual_swing"].as_f64().unwrap() <= 0.004);
            // The relaxation holds the limits at the samples: its bound is that one's.
            assert!(r["lower_bound_samples"].as_u64().unwrap() <= samples);
            plans.push(doc);
        }
        // 401 lengths across the range, integrated independently with 64 steps per sample:
        // the swing stays within its limit at every step, not only at the samples.
        let (acc, jerk) = drive(&plans[0]);
        for i in 0..=400 {
            let l = 0.96 + 0.48 * i as f64 / 400.0;
            let (_, residual, swing) = integrate_everywhere(&acc, &jerk, 0.02, l, (0.0, 0.0));
            assert!(
                swing <= 0.1 * (1.0 + 1e-9),
                "{name}, l = {l}: swing {swing}"
            );
            assert!(
                residual <= 0.004 * (1.0 + 1e-6),
                "{name}, l = {l}: {residual}"
            );
        }
    }
}

#[test]
fn the_nominal_plan_leaves_more_than_the_swing_limit_on_a_rope_20_percent_shorter() {
    // The motivation: the minimum-time plan for 1.2 m exactly leaves a residual swing
    // amplitude of 0.115 rad on a rope 20 % shorter (more than the 0.1 rad swing limit) and
    // 0.043 rad on one 20 % longer (the issue quotes about 0.12 rad for both).
    let mut p = example("robust-rope");
    p.robust = None;
    let plan = plan_by(&p, Method::Fast).unwrap();
    let inputs = &plan.optimal().unwrap().inputs;
    let mut robust = example("robust-rope");
    robust.robust.as_mut().unwrap().residual_swing = 0.1;
    let ends = interval::residuals(&robust, inputs, &[0.96, 1.44]);
    assert!((ends[0] - 0.115).abs() < 5e-4, "{ends:?}");
    assert!((ends[1] - 0.043).abs() < 5e-4, "{ends:?}");
    // And the proof refuses it: the check finds a length breaking the residual limit.
    let problem = example("robust-rope");
    let range = problem.robust.as_ref().unwrap();
    let check = interval::check(&problem, range, inputs);
    assert!(!check.proven);
    assert!(check.grid_max.1 > 0.1, "{check:?}");
    assert!(check.worst_length.is_some());
}

#[test]
fn the_jerk_model_holds_the_range_too() {
    let mut p = example("robust-rope");
    p.limits.jerk = Some(2.0);
    let fast = plan_by(&p, Method::Fast).unwrap();
    let reference = plan_by(&p, Method::Reference).unwrap();
    let (f, r) = (fast.optimal().unwrap(), reference.optimal().unwrap());
    assert_eq!(f.certificate.samples, r.certificate.samples);
    for o in [f, r] {
        let report = o.robust.as_ref().unwrap();
        assert!(report.max_residual_swing <= 0.004 && report.max_swing <= 0.1);
        assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
        let bound = report.lower_bound_samples.unwrap();
        assert!(
            bound <= o.certificate.samples && o.certificate.samples as f64 <= 1.02 * bound as f64
        );
    }
}

#[test]
fn a_swinging_start_swings_every_model_length() {
    // The measured angle and rate are the rope's, whatever its length: every model block
    // starts with them (a plan that started the others at rest fails the proof).
    let mut p = example("robust-rope");
    p.start.swing_angle = 0.05;
    p.start.swing_rate = -0.1;
    let plan = plan_by(&p, Method::Fast).unwrap();
    assert_eq!(plan.status(), Status::Optimal, "{:?}", plan.message());
    let o = plan.optimal().unwrap();
    let report = o.robust.as_ref().unwrap();
    assert!(report.max_residual_swing <= 0.004);
    let tr = &o.trajectory;
    let acc = &tr.a;
    let jerk = vec![0.0; acc.len()];
    for l in [0.96, 1.1, 1.3, 1.44] {
        let (swing, residual) = integrate(acc, &jerk, 0.02, l, (0.05, -0.1));
        assert!(
            swing <= 0.1 * (1.0 + 1e-9) && residual <= 0.004 * (1.0 + 1e-6),
            "l = {l}"
        );
    }
}

#[test]
fn bad_ranges_and_unsupported_combinations_are_refused_with_the_key() {
    type Change = Box<dyn Fn(&mut Problem)>;
    let cases: Vec<(&str, Change)> = vec![
        (
            "robust.rope_length_min = 1.3: must be at most crane.rope_length = 1.2 m",
            Box::new(|p| p.robust.as_mut().unwrap().rope_length_min = 1.3),
        ),
        (
            "robust.rope_length_max = 1.1: must be at least crane.rope_length = 1.2 m",
            Box::new(|p| p.robust.as_mut().unwrap().rope_length_max = 1.1),
        ),
        (
            "robust.residual_swing = 0.2: must be at most limits.swing_angle = 0.1 rad",
            Box::new(|p| p.robust.as_mut().unwrap().residual_swing = 0.2),
        ),
        (
            "planner.model = \"nonlinear\": is not supported with [robust] yet",
            Box::new(|p| p.planner.model = craneplan::problem::SwingModel::Nonlinear),
        ),
        (
            "hoist[1].rope_length = 1: is not supported with [robust] yet",
            Box::new(|p| p.hoist = vec![craneplan::problem::HoistMove::new(1.0, 0.5, 0.5)]),
        ),
        (
            "planner.sample_period = 0.5: must be at most a quarter of the pendulum period",
            Box::new(|p| p.planner.sample_period = 0.5),
        ),
    ];
    for (expected, change) in cases {
        let mut p = example("robust-rope");
        change(&mut p);
        let message = p.validate().unwrap_err().to_string();
        assert!(
            message.contains(expected),
            "{message}\n  expected: {expected}"
        );
    }
    let mut p = example("double-pendulum");
    p.robust = Some(Robust::new(4.0, 6.0, 0.01));
    let message = p.validate().unwrap_err().to_string();
    assert!(
        message.contains("crane.rigging_length = 1.5: is not supported with [robust] yet"),
        "{message}"
    );
    // The sample period's rule names the shortest rope of the range.
    let mut p = example("robust-rope");
    p.planner.sample_period = 0.5;
    let message = p.validate().unwrap_err().to_string();
    assert!(
        message.contains("robust.rope_length_min = 0.96 m"),
        "{message}"
    );
    // In a file: the line and the exit code 2.
    let text = std::fs::read_to_string(example_path("robust-rope"))
        .unwrap()
        .replace("rope_length_min = 0.96", "rope_length_min = 1.5");
    let file = std::env::temp_dir().join(format!("craneplan-robust-{}.toml", std::process::id()));
    std::fs::write(&file, text).unwrap();
    let run = craneplan(["plan", file.to_str().unwrap()]);
    std::fs::remove_file(&file).ok();
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr
            .contains("robust.rope_length_min = 1.5: must be at most crane.rope_length"),
        "{}",
        run.stderr
    );
}

fn any_robust_problem() -> impl Strategy<Value = Problem> {
    (
        0.5f64..3.0,
        0.5f64..6.0,
        0.05f64..0.25,
        0.05f64..0.25,
        0.003f64..0.03,
        any::<bool>(),
        -0.02f64..0.02,
    )
        .prop_map(|(l, distance, below, above, residual, jerk, swing)| {
            let mut p = Problem::new(
                Crane::new(l, 9.8),
                distance,
                Limits::new(0.1, 1.5, 1.0),
                0.05,
            );
            let shortest = l * (1.0 - below);
            // A quarter of the shortest rope's period, at most.
            let quarter = 0.25 * 2.0 * std::f64::consts::PI * (shortest / 9.8).sqrt();
            p.planner.sample_period = p.planner.sample_period.min(0.9 * quarter);
            if jerk {
                p.limits.jerk = Some(2.0);
            }
            p.start.swing_angle = swing;
            p.robust = Some(Robust::new(shortest, l * (1.0 + above), residual));
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, rng_seed: common::proptest_seed(), ..ProptestConfig::default() })]

    #[test]
    fn random_robust_problems_get_the_same_proven_minimum_on_both_methods(p in any_robust_problem()) {
        let (f, r) = common::on_both_methods(&p)?;
        let (f, r) = (&f, &r);
        let range = p.robust.as_ref().unwrap();
        let t = p.planner.sample_period;
        for o in [f, r] {
            prop_assert!(o.certificate.infeasibility.as_ref().unwrap().farkas.proven);
            let report = o.robust.as_ref().unwrap();
            prop_assert!(report.max_residual_swing <= range.residual_swing);
            prop_assert!(report.max_swing <= p.limits.swing_angle);
            let bound = report.lower_bound_samples.unwrap();
            prop_assert!(bound <= o.certificate.samples);
            // The independent integration at the range's ends and middle.
            let tr = &o.trajectory;
            let jerk = tr.jerk.clone().unwrap_or_else(|| vec![0.0; tr.a.len()]);
            for l in [range.rope_length_min, p.crane.rope_length, range.rope_length_max] {
                let (swing, residual) = integrate(&tr.a, &jerk, t, l, (p.start.swing_angle, 0.0));
                prop_assert!(swing <= p.limits.swing_angle * (1.0 + 1e-9), "l = {}: {}", l, swing);
                prop_assert!(residual <= range.residual_swing * (1.0 + 1e-6), "l = {}: {}", l, residual);
            }
        }
    }
}

#[test]
fn compare_measures_every_method_across_the_range_with_the_ei_shaper() {
    use craneplan::analysis::baselines::rigid_body::rigid_body_motion;
    use craneplan::analysis::baselines::shaping::{shaped_motion, Shaper};
    use craneplan::analysis::compare::compare;
    use craneplan::analysis::metrics::measure;
    let p = example("robust-rope");
    let c = compare(&p, &Default::default()).unwrap();
    let names: Vec<&str> = c.methods.iter().map(|m| m.name).collect();
    assert_eq!(names, ["mttp", "nominal", "bang-bang", "zv", "zvd", "ei"]);
    let worst = |name: &str| {
        let m = c.methods.iter().find(|m| m.name == name).unwrap();
        let r = m.range.as_ref().unwrap();
        assert_eq!(r.lengths.len(), 101);
        (m.metrics.arrival_time, r.worst_residual_swing)
    };
    // The robust plan holds the residual on this grid too (measured in closed form by the
    // metrics, not by the planner); the nominal plan does not, by far.
    let (robust_time, robust_worst) = worst("mttp");
    assert!((robust_time - 8.2).abs() < 1e-9);
    assert!(robust_worst <= 0.004 * (1.0 + 1e-9), "{robust_worst}");
    let (nominal_time, nominal_worst) = worst("nominal");
    assert!((nominal_time - 7.68).abs() < 1e-9);
    assert!(nominal_worst > 0.1, "{nominal_worst}");
    // ZVD: 9.20 s, as the issue quotes.
    let (zvd_time, _) = worst("zvd");
    assert!((zvd_time - 9.1987).abs() < 1e-3, "{zvd_time}");
    // EI with V = residual_swing / (a_max / g) leaves V of the unshaped residual at the
    // nominal length.
    let v = 0.004 / (1.0 / 9.8);
    let unshaped = measure(&rigid_body_motion(&p).unwrap(), &p.crane).residual_swing;
    let ei = measure(&shaped_motion(&p, Shaper::Ei(v)).unwrap(), &p.crane).residual_swing;
    assert!(unshaped > 1e-3, "{unshaped}");
    assert!(
        (ei - v * unshaped).abs() < 1e-9 * unshaped,
        "{ei} vs {}",
        v * unshaped
    );
    let (_, ei_worst) = worst("ei");
    let ei_run = c.methods.iter().find(|m| m.name == "ei").unwrap();
    assert!((ei_run.metrics.residual_swing - ei).abs() < 1e-12);
    assert!(ei_worst >= ei);
    // The README's table: arrival, worst residual and worst swing over the range (rad).
    let table = [
        ("mttp", 8.2, 0.0040, 0.099),
        ("nominal", 7.68, 0.115, 0.214),
        ("zv", 8.10, 0.0074, 0.116),
        ("zvd", 9.20, 0.00091, 0.103),
        ("ei", 9.20, 0.0035, 0.099),
    ];
    for (name, arrival, residual, swing) in table {
        let m = c.methods.iter().find(|m| m.name == name).unwrap();
        let r = m.range.as_ref().unwrap();
        let near = |value: f64, quoted: f64| {
            (value - quoted).abs() <= 0.5 * 10f64.powi(quoted.log10().floor() as i32 - 1)
        };
        assert!(
            near(m.metrics.arrival_time, arrival),
            "{name}: {}",
            m.metrics.arrival_time
        );
        assert!(
            near(r.worst_residual_swing, residual),
            "{name}: {}",
            r.worst_residual_swing
        );
        assert!(near(r.worst_swing, swing), "{name}: {}", r.worst_swing);
    }
    // The JSON and the CSV carry it.
    let path = example_path("robust-rope");
    let run = craneplan(["compare", path.to_str().unwrap(), "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(
        doc["methods"][0]["range"]["residual"]
            .as_array()
            .unwrap()
            .len(),
        101
    );
    let run = craneplan(["compare", path.to_str().unwrap(), "--format", "csv"]);
    assert!(run
        .stdout
        .lines()
        .next()
        .unwrap()
        .ends_with(",worst_residual_swing,worst_swing"));
}

#[test]
fn the_plot_draws_the_sensitivity_curve_of_both_plans() {
    let path = example_path("robust-rope");
    let out = std::env::temp_dir().join(format!("craneplan-robust-{}.svg", std::process::id()));
    let run = craneplan([
        "plan",
        path.to_str().unwrap(),
        "--plot",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(&out).ok();
    for text in [
        "rope length [m]",
        "residual [deg]",
        "nominal plan",
        "minimum-time plan",
    ] {
        assert!(svg.contains(text), "no {text}");
    }
}

#[test]
fn a_range_the_bounds_cannot_prove_is_a_solver_failure_that_says_so() {
    // A case of the soak (seed 41, case 17): a residual of 1.3 % of the swing limit over
    // +-20 % at a coarse sample period. The exchange reaches its 12 lengths without a proof;
    // the plan ends (in seconds) with a solver failure naming the lengths and the bounds, exit 1.
    let text = "[crane]
rope_length = 0.4668221970715561
gravity = 9.81
[start]
position = -6.59767115863223
velocity = -0.10692819295309285
swing_angle = 0.002263835605870565
swing_rate = 0.013950539980424372
[target]
position = -10.613417883899816
[limits]
swing_angle = 0.016700026257390976
velocity = 0.28865337472696334
acceleration = 0.1364877365554955
[planner]
sample_period = 0.0960478678848511
max_duration = 1602.6870123409492
[robust]
rope_length_min = 0.37632823983711233
rope_length_max = 0.5604317091118947
residual_swing = 0.00021631861041347187
";
    let file = std::env::temp_dir().join(format!("craneplan-unproven-{}.toml", std::process::id()));
    std::fs::write(&file, text).unwrap();
    let run = craneplan(["plan", file.to_str().unwrap()]);
    let p = craneplan::io::problem_file::load(&file).unwrap();
    std::fs::remove_file(&file).ok();
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("the range of rope lengths is not proven with 12 model lengths"),
        "{}",
        run.stderr
    );
    let plan = plan_by(&p, Method::Fast).unwrap();
    assert_eq!(plan.status(), Status::SolverFailure);
    match &plan.outcome {
        craneplan::Outcome::SolverFailure(f) => assert!(matches!(
            f.cause,
            craneplan::planner::search::FailureCause::RobustUnproven {
                model_lengths: 12,
                ..
            }
        )),
        other => panic!("{other:?}"),
    }
}
