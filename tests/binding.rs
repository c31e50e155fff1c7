//! Why a move cannot be faster: the certificate's binding shares, the sensitivities and the
//! requirement check.

mod common;

use common::{craneplan, example, example_path, json};
use craneplan::analysis::requirement;
use craneplan::analysis::sensitivity::sensitivity;
use craneplan::problem::Limit;
use craneplan::problem::Requirement;
use craneplan::{decide_horizon, plan_with, HorizonAnswer, Method, PlanSettings};
use tempfile::TempDir;

#[test]
fn the_shares_of_every_examples_certificate_sum_to_one_on_both_methods() {
    for name in [
        "paper-simulation",
        "paper-simulation-jerk",
        "paper-moving-start",
        "double-pendulum",
        "hoisting-lift",
        "robust-rope",
    ] {
        for method in [Method::Fast, Method::Reference] {
            let problem = example(name);
            let plan = plan_with(&problem, &PlanSettings::with_method(method)).unwrap();
            let optimal = plan.optimal().expect("a plan");
            let evidence = optimal.certificate.infeasibility.as_ref().expect("N* - 1");
            let binding = evidence.binding.as_ref().expect("limits bind");
            let sum: f64 = binding.shares().map(|s| s.share).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{name} {method:?}: {sum}");
            let end = plan.arrival_time().unwrap();
            let mut last = f64::INFINITY;
            for s in binding.shares() {
                assert!(s.share > 0.0 && s.share <= last, "{name}: largest first");
                last = s.share;
                assert!(
                    0.0 <= s.first_time && s.first_time <= s.peak_time,
                    "{name}: {s:?}"
                );
                assert!(
                    s.peak_time <= s.last_time && s.last_time <= end,
                    "{name}: {s:?}"
                );
            }
            if name == "paper-simulation-jerk" {
                assert!(binding.shares().any(|s| s.limit == Limit::Jerk), "{name}");
            }
            if name == "robust-rope" {
                assert!(binding.shares().any(|s| s.limit == Limit::ResidualSwing));
            }
        }
    }
}

/// The margin LP's shortfall at `samples` on the reference path (its optimum).
fn shortfall(
    problem: &craneplan::Problem,
    samples: usize,
) -> (f64, craneplan::planner::search::Infeasibility) {
    let settings = PlanSettings::with_method(Method::Reference);
    match decide_horizon(problem, &settings, samples)
        .unwrap()
        .unwrap()
    {
        HorizonAnswer::Infeasible(e) => (e.limit_shortfall.unwrap(), e),
        other => panic!("{samples} samples are infeasible, not {other:?}"),
    }
}

#[test]
fn a_limits_share_is_how_fast_loosening_it_lowers_the_shortfall() {
    // Paper case at 383 samples, one less than N*: t* ≈ 0.46 %, velocity and swing share it.
    let problem = example("paper-simulation");
    let (t0, evidence) = shortfall(&problem, 383);
    assert!(evidence.farkas.proven && !evidence.sign_only);
    let binding = evidence.binding.unwrap();
    // The README's figures: 0.46 % is needed, the velocity's share would give 0.45 %.
    assert!((0.0045..0.0047).contains(&t0), "{t0}");
    let velocity = binding
        .shares()
        .find(|s| s.limit == Limit::Velocity)
        .unwrap();
    assert!((0.445..0.455).contains(&velocity.share), "{velocity:?}");
    for (limit, loosen) in [
        (
            Limit::Velocity,
            Box::new(|p: &mut craneplan::Problem| p.limits.velocity *= 1.001)
                as Box<dyn Fn(&mut craneplan::Problem)>,
        ),
        (
            Limit::Swing,
            Box::new(|p: &mut craneplan::Problem| p.limits.swing_angle *= 1.001),
        ),
        (
            Limit::Acceleration,
            Box::new(|p: &mut craneplan::Problem| p.limits.acceleration *= 1.001),
        ),
    ] {
        let share = binding.shares().find(|s| s.limit == limit).unwrap().share;
        let mut looser = problem.clone();
        loosen(&mut looser);
        let (t1, _) = shortfall(&looser, 383);
        // First order: ∂t*/∂(fraction) = −share (the module's argument), within 20 %.
        let predicted = share * 0.001;
        assert!(
            ((t0 - t1) - predicted).abs() <= 0.2 * predicted,
            "{limit:?}: share {share}, t* {t0} -> {t1}, predicted drop {predicted}"
        );
    }
}

#[test]
fn loosening_a_limit_never_costs_time_and_an_untouched_one_saves_nothing() {
    let settings = PlanSettings::default();
    let problem = example("paper-simulation");
    let plan = plan_with(&problem, &settings).unwrap();
    let saved = sensitivity(&problem, &settings, &plan).unwrap();
    let limits: Vec<Limit> = saved.savings.iter().map(|s| s.limit).collect();
    assert_eq!(limits, [Limit::Swing, Limit::Velocity, Limit::Acceleration]);
    for s in &saved.savings {
        assert!(s.change.unwrap() <= 0.0, "{s:?}");
    }
    assert_eq!(saved.savings[0].change, Some(-0.02));
    // A velocity limit the move never reaches costs nothing.
    let mut fast = problem.clone();
    fast.limits.velocity = 50.0;
    let plan = plan_with(&fast, &settings).unwrap();
    let saved = sensitivity(&fast, &settings, &plan).unwrap();
    assert_eq!(saved.savings[1].limit, Limit::Velocity);
    assert_eq!(saved.savings[1].change, Some(0.0));
    // The jerk model has a jerk limit to loosen.
    let jerk = example("paper-simulation-jerk");
    let plan = plan_with(&jerk, &settings).unwrap();
    let saved = sensitivity(&jerk, &settings, &plan).unwrap();
    assert!(saved.savings.iter().any(|s| s.limit == Limit::Jerk));
}

#[test]
fn a_requirement_the_move_meets_has_time_to_spare_and_one_it_misses_says_why() {
    let settings = PlanSettings::default();
    let mut problem = example("paper-simulation");
    problem.requirement = Some(Requirement::new(8.0));
    let plan = plan_with(&problem, &settings).unwrap();
    let met = requirement::check(&problem, &settings, &plan)
        .unwrap()
        .unwrap();
    assert!(met.met);
    assert_eq!(met.samples, 400);
    assert!((met.spare_time.unwrap() - 0.32).abs() < 1e-12);
    assert!(met.shortfall.is_none() && met.sensitivity.is_none());
    // Exactly the plan's time is met: 7.68 s of 0.02 s is 384 samples, not 383.
    problem.requirement = Some(Requirement::new(7.68));
    let exact = requirement::check(&problem, &settings, &plan)
        .unwrap()
        .unwrap();
    assert!(exact.met && exact.samples == 384);

    problem.requirement = Some(Requirement::new(7.5));
    let missed = requirement::check(&problem, &settings, &plan)
        .unwrap()
        .unwrap();
    assert!(!missed.met);
    assert_eq!(missed.samples, 375);
    let t = missed.shortfall.unwrap().unwrap();
    assert!(t > 0.03 && t < 0.06, "{t}");
    assert_eq!(missed.proven, Some(true));
    let sum: f64 = missed.binding.unwrap().shares().map(|s| s.share).sum();
    assert!((sum - 1.0).abs() < 1e-12);
    assert!(missed.sensitivity.is_some());
}

#[test]
fn the_command_line_answers_a_requirement_and_exits_1_when_it_is_missed() {
    let dir = TempDir::new().unwrap();
    let text = std::fs::read_to_string(example_path("paper-simulation")).unwrap();
    let with = |time: &str| {
        let path = dir.path().join(format!("req-{time}.toml"));
        let req = format!("[requirement]\narrival_time = {time}\n\n[planner]");
        std::fs::write(&path, text.replacen("[planner]", &req, 1)).unwrap();
        path
    };
    let missed = with("7.5");
    let run = craneplan(["plan".as_ref(), missed.as_os_str()]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run
        .stdout
        .contains("requirement       arrive within 7.5 s (375 samples): NOT met"));
    assert!(run
        .stdout
        .contains("shortfall         every limit would have to be 4."));
    assert!(run
        .stderr
        .contains("cannot arrive within requirement.arrival_time = 7.5 s"));
    let run = craneplan([
        "plan".as_ref(),
        missed.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(run.code, Some(1));
    let doc = json(&run.stdout);
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["requirement"]["met"], false);
    assert_eq!(doc["requirement"]["sensitivity"]["swing"], -0.02);
    let met = with("8");
    let run = craneplan(["plan".as_ref(), met.as_os_str(), "--sensitivity".as_ref()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run
        .stdout
        .contains("requirement       arrive within 8 s (400 samples): met, 0.32 s to spare"));
    assert!(run
        .stdout
        .contains("1 % looser saves  swing -0.02 s, velocity 0 s, acceleration 0 s"));
    assert!(run
        .stdout
        .contains("set by            swing 45 %, velocity 45 %, acceleration 10 %"));
    let bad = with("-1.0");
    let run = craneplan(["plan".as_ref(), bad.as_os_str()]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr
            .contains("requirement.arrival_time = -1.0: must be > 0 (s)"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_robust_requirement_is_answered_by_the_relaxation_on_the_model_lengths() {
    // The robust example needs 410 samples (8.20 s), its relaxation 408.
    let dir = tempfile::tempdir().unwrap();
    let robust = std::fs::read_to_string(example_path("robust-rope")).unwrap();
    let with = |time: &str| {
        let path = dir.path().join(format!("robust-{time}.toml"));
        std::fs::write(
            &path,
            format!("{robust}\n[requirement]\narrival_time = {time}\n"),
        )
        .unwrap();
        path
    };
    let run = |time: &str| {
        let path = with(time);
        let run = craneplan([
            "plan".as_ref(),
            path.as_os_str(),
            "--format".as_ref(),
            "json".as_ref(),
        ]);
        (
            run.code,
            json(&run.stdout)["requirement"].clone(),
            run.stderr,
        )
    };
    let (code, met, _) = run("8.3");
    assert_eq!(code, Some(0));
    assert_eq!(met["met"], true);
    assert!((met["spare_time"].as_f64().unwrap() - 0.1).abs() < 1e-9);
    // 8 s: proven impossible, and every limit must loosen at least the relaxation's shortfall.
    let (code, short, stderr) = run("8");
    assert_eq!(code, Some(1));
    assert_eq!(short["met"], false);
    assert_eq!(short["proven"], true);
    assert_eq!(short["lower_bound"], true);
    assert!(stderr.contains("the move cannot arrive within requirement.arrival_time = 8 s"));
    let shortfall = short["shortfall"].as_f64().unwrap();
    assert!(shortfall > 0.01 && shortfall < 0.1, "{shortfall}");
    assert!(short["binding"].as_array().is_some_and(|b| !b.is_empty()));
    // Checked by planning: with every limit 90 % of that looser, the range still needs more
    // than the 400 samples of 8 s.
    let mut p = common::example("robust-rope");
    let scale = 1.0 + 0.9 * shortfall;
    p.limits.swing_angle *= scale;
    p.limits.velocity *= scale;
    p.limits.acceleration *= scale;
    p.robust.as_mut().unwrap().residual_swing *= scale;
    let looser = craneplan::plan(&p).unwrap();
    assert!(looser.optimal().unwrap().certificate.samples > 400);
    // 8.17 s is 408 samples, what the relaxation does: nothing is proven either way.
    let (code, open, stderr) = run("8.17");
    assert_eq!(code, Some(1));
    assert_eq!(open["met"], false);
    assert_eq!(open["proven"], false);
    assert!(open["failure"]
        .as_str()
        .unwrap()
        .contains("none is proven impossible"));
    assert!(
        stderr.contains("no plan was found that arrives within"),
        "{stderr}"
    );
    let table = craneplan(["plan".as_ref(), with("8").as_os_str()]);
    assert!(table
        .stdout
        .contains("shortfall         every limit would have to be at least "));
}
