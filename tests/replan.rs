//! Replanning from the measured state: the replanner's join, and `simulate --controller
//! replan` against PD tracking of the one plan, on the paper's case disturbed on the trolley
//! and on the payload.

mod common;

use common::{craneplan, example, example_path, json};
use craneplan::planner::replan::{KeptReason, Measured, ReplanStatus, Replanner};
use craneplan::PlanSettings;
use serde_json::Value;

/// The paper's simulation case with `disturbance` (a `[disturbance]` table's lines) in a
/// file of `dir`.
fn disturbed(dir: &std::path::Path, name: &str, disturbance: &str) -> String {
    let text = std::fs::read_to_string(example_path("paper-simulation")).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, format!("{text}\n[disturbance]\n{disturbance}")).unwrap();
    path.to_str().unwrap().to_string()
}

fn simulated(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["simulate", file, "--format", "json"];
    args.extend_from_slice(extra);
    let run = craneplan(args);
    assert!(run.code == Some(0) || run.code == Some(1), "{}", run.stderr);
    json(&run.stdout)
}

/// `p` starting from the measured state, planned cold: the acceleration is the start's in the
/// jerk model only (the acceleration model has none).
fn cold_from(p: &craneplan::Problem, measured: &Measured) -> craneplan::Problem {
    let mut cold = p.clone();
    cold.start.position = measured.position;
    cold.start.velocity = measured.velocity;
    cold.start.swing_angle = measured.swing_angle;
    cold.start.swing_rate = measured.swing_rate;
    cold.start.acceleration = match p.limits.jerk {
        Some(_) => measured.acceleration,
        None => 0.0,
    };
    cold
}

fn number(doc: &Value, key: &str) -> f64 {
    doc[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no {key} in {doc}"))
}

#[test]
fn replanning_ends_a_trolley_impulse_and_a_payload_gust_with_no_residual_swing() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "impulse",
            "kind = \"impulse\"\ntime = 2.0\nforce = 20.0\nduration = 0.05\n",
        ),
        (
            "gust",
            "kind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n",
        ),
    ];
    for (name, table) in cases {
        let file = disturbed(dir.path(), name, table);
        let pd = simulated(&file, &["--controller", "pd"]);
        let replan = simulated(&file, &["--controller", "replan"]);
        let (pd_left, left) = (
            number(&pd, "residual_swing"),
            number(&replan, "residual_swing"),
        );
        match name {
            // PD does not look at the swing: the impulse's swing stays (the 6.1e-4).
            "impulse" => assert!((pd_left - 6.1e-4).abs() < 0.2e-4, "{pd_left}"),
            // A gust swings the payload itself: far more is left.
            _ => assert!(pd_left > 1e-2, "{pd_left}"),
        }
        assert!(left < 1e-4, "{name}: replanning leaves {left} rad");
        // It arrives, a little later than planned.
        let late = number(&replan, "arrival_time") - number(&replan, "planned_arrival_time");
        assert!(late > 0.0 && late < 0.2, "{name}: {late} s later");
        // Every sample of the 14.28 s run, the first plan included.
        assert_eq!(replan["replans"], 714);
        let spread = &replan["replan_time_ms"];
        assert!(number(spread, "median") <= number(spread, "p99"));
        assert!(number(spread, "p99") <= number(spread, "max"));
        assert!(pd.get("replans").is_none(), "PD does not replan");
    }
}

#[test]
fn replanning_ends_a_seeded_random_wind_with_no_residual_swing_and_the_seed_fixes_the_wind() {
    let dir = tempfile::tempdir().unwrap();
    let wind = |seed: u32| {
        format!(
            "kind = \"wind\"\ntime = 1.0\nduration = 5.0\nforce = 0.3\nturbulence = 0.2\n\
             correlation_time = 0.5\nseed = {seed}\n"
        )
    };
    let file = disturbed(dir.path(), "wind", &wind(1));
    let pd = simulated(&file, &["--controller", "pd"]);
    let replan = simulated(&file, &["--controller", "replan"]);
    let pd_left = number(&pd, "residual_swing");
    let left = number(&replan, "residual_swing");
    assert!(pd_left > 1e-2, "PD leaves the wind's swing: {pd_left}");
    assert!(left < 1e-4, "replanning leaves {left} rad");
    assert!(replan["arrival_time"].is_number(), "it arrives");
    assert_eq!(replan["disturbance"]["kind"], "wind");
    assert_eq!(replan["disturbance"]["seed"], 1.0);
    // The same seed blows the same wind; another seed another.
    let again = simulated(&file, &["--controller", "pd"]);
    assert_eq!(number(&again, "max_swing"), number(&pd, "max_swing"));
    let other = disturbed(dir.path(), "other", &wind(2));
    let other = simulated(&other, &["--controller", "pd"]);
    assert_ne!(number(&other, "max_swing"), number(&pd, "max_swing"));
}

#[test]
fn versus_runs_the_same_plan_under_a_second_controller_and_reports_it() {
    let file = example_path("paper-simulation-gust");
    let file = file.to_str().unwrap();
    let both = simulated(file, &["--controller", "replan", "--versus", "pd"]);
    let pd = simulated(file, &["--controller", "pd"]);
    let versus = &both["versus"];
    assert_eq!(versus["controller"], "pd");
    for key in ["max_swing", "residual_swing", "arrival_time"] {
        assert_eq!(
            versus[key], pd[key],
            "{key}: the same run as --controller pd's"
        );
    }
    assert_eq!(versus["passed"], pd["passed"]);
    assert!(versus.get("replans").is_none());
    assert_eq!(both["controller"], "replan");
    // The period goes to the replanning run, whichever flag names it.
    let reversed = simulated(
        file,
        &[
            "--controller",
            "pd",
            "--versus",
            "replan",
            "--replan-period",
            "0.1",
        ],
    );
    assert_eq!(reversed["versus"]["replans"], 143);
    assert!(reversed.get("replans").is_none());
    let table = craneplan(["simulate", file, "--controller", "replan", "--versus", "pd"]);
    assert!(
        table
            .stdout
            .contains("  versus pd         failed, arrival 7.6790 s"),
        "{}",
        table.stdout
    );
    let same = craneplan(["simulate", file, "--controller", "pd", "--versus", "pd"]);
    assert_eq!(same.code, Some(2));
    assert!(
        same.stderr
            .contains("--versus = pd: is the --controller already"),
        "{}",
        same.stderr
    );
}

#[test]
fn a_wind_without_turbulence_is_a_gust() {
    // The same force over the same time, integrated with the wind's cells as extra cuts.
    let dir = tempfile::tempdir().unwrap();
    let gust = disturbed(
        dir.path(),
        "gust",
        "kind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n",
    );
    let wind = disturbed(
        dir.path(),
        "wind",
        "kind = \"wind\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\ncorrelation_time = 0.3\n",
    );
    let (gust, wind) = (
        simulated(&gust, &["--controller", "pd"]),
        simulated(&wind, &["--controller", "pd"]),
    );
    for key in ["max_swing", "residual_swing", "max_tracking_error"] {
        let (g, w) = (number(&gust, key), number(&wind, key));
        assert!((g - w).abs() <= 1e-9 * g.abs(), "{key}: gust {g}, wind {w}");
    }
}

#[test]
fn the_wind_keys_belong_to_the_wind_and_an_endless_wind_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = disturbed(
        dir.path(),
        "impulse",
        "kind = \"impulse\"\ntime = 2.0\nforce = 20.0\nturbulence = 0.2\n",
    );
    let run = craneplan(["simulate", &file, "--controller", "pd"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("disturbance.turbulence = 0.2: is a key of the wind only"),
        "{}",
        run.stderr
    );
    let file = disturbed(
        dir.path(),
        "endless",
        "kind = \"wind\"\ntime = 0.0\nforce = 0.1\nduration = 1e6\ncorrelation_time = 0.01\n",
    );
    let run = craneplan(["simulate", &file, "--controller", "pd"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("disturbance.correlation_time = 0.01: the wind would have"),
        "{}",
        run.stderr
    );
}

#[test]
fn the_replan_period_is_a_whole_number_of_samples_and_only_for_replanning() {
    let dir = tempfile::tempdir().unwrap();
    let file = disturbed(
        dir.path(),
        "impulse",
        "kind = \"impulse\"\ntime = 2.0\nforce = 20.0\n",
    );
    let every = simulated(&file, &["--controller", "replan", "--replan-period", "0.1"]);
    assert_eq!(every["replans"], 143, "every 5 samples of 714");
    assert!(number(&every, "residual_swing") < 1e-4);
    for (args, message) in [
        (
            vec!["--controller", "replan", "--replan-period", "0.03"],
            "--replan-period = 0.03 s: must be a whole number of sample periods",
        ),
        (
            vec!["--controller", "pd", "--replan-period", "0.1"],
            "--replan-period = 0.1 s: needs --controller replan",
        ),
    ] {
        let mut all = vec!["simulate", file.as_str()];
        all.extend(args);
        let run = craneplan(all);
        assert_eq!(run.code, Some(2), "{}", run.stderr);
        assert!(run.stderr.contains(message), "{}", run.stderr);
    }
}

#[test]
fn a_new_plan_starts_where_the_trolley_is_and_keeps_the_jerk_limit_across_the_join() {
    let p = example("paper-simulation-jerk");
    let j_max = p.limits.jerk.unwrap();
    let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
    r.replan(&Measured::default());
    for _ in 0..49 {
        r.follow();
    }
    let old = r.plan().unwrap().clone();
    let k = r.progress();
    // Off the plan: the swing pushed, mid-acceleration.
    let measured = Measured {
        swing_angle: old.theta[k] + 0.01,
        ..Measured::at_sample(&old, k)
    };
    assert!(measured.acceleration.abs() > 0.1, "mid-acceleration");
    let answer = r.replan(&measured);
    assert_eq!(answer.status, ReplanStatus::Planned);
    let new = r.plan().unwrap();
    // The join: the new plan begins at the measured state, its acceleration included.
    assert_eq!(new.x[0], measured.position);
    assert_eq!(new.v[0], measured.velocity);
    assert_eq!(new.a[0], measured.acceleration);
    assert_eq!(new.theta[0], measured.swing_angle);
    // The jerk across the join is the new plan's first input, within the limit.
    let first = answer.setpoint.unwrap().input;
    assert!(first.abs() <= j_max * (1.0 + 1e-9), "{first}");
    let jerks = new.jerk.as_ref().unwrap();
    assert!(jerks.iter().all(|j| j.abs() <= j_max * (1.0 + 1e-6)));
}

#[test]
fn a_velocity_command_is_replanned_too() {
    // The joystick: the speed is reached and held while the crane replans every sample.
    let run = craneplan([
        "simulate",
        example_path("joystick").to_str().unwrap(),
        "--controller",
        "replan",
        "--format",
        "json",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let sim = json(&run.stdout);
    assert!((number(&sim, "final_velocity") - 1.0).abs() < 1e-6);
    assert!(number(&sim, "residual_swing") < 1e-4);
}

#[test]
fn a_noisy_swing_is_replanned_only_off_the_plan_and_the_run_still_arrives_nearly_at_rest() {
    let dir = tempfile::tempdir().unwrap();
    let gust = "kind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n";
    let file = disturbed(
        dir.path(),
        "noisy",
        &format!("{gust}\n[noise]\nswing_angle = 0.0005\nseed = 1\n"),
    );
    let replan = simulated(&file, &["--controller", "replan"]);
    let pd = simulated(&file, &["--controller", "pd"]);
    // The swing is measured to 0.5 mrad: what is left is of that size, a hundredth of PD's.
    let left = number(&replan, "residual_swing");
    assert!(left < 4.0 * 0.0005, "{left}");
    assert!(left * 50.0 < number(&pd, "residual_swing"));
    assert!(replan["arrival_time"].is_number(), "it arrives");
    // Most instants follow the plan: the noise alone is within 3 standard deviations.
    let replans = replan["replans"].as_u64().unwrap();
    assert!(replans < 100, "{replans} replans of 714 instants");
    let notes = replan["notes"].to_string();
    assert!(
        notes.contains("replanning instants followed the plan"),
        "{notes}"
    );
    assert!(pd["notes"].to_string().contains("[noise] is ignored"));
    // The same seed, the same run; another seed, another.
    let again = simulated(&file, &["--controller", "replan"]);
    assert_eq!(again["trajectory"], replan["trajectory"]);
    let other = disturbed(
        dir.path(),
        "other",
        &format!("{gust}\n[noise]\nswing_angle = 0.0005\nseed = 2\n"),
    );
    assert_ne!(
        simulated(&other, &["--controller", "replan"])["trajectory"],
        replan["trajectory"]
    );
    // A seed is a whole number.
    let bad = disturbed(dir.path(), "bad", &format!("{gust}\n[noise]\nseed = 1.5\n"));
    let run = craneplan(["simulate", bad.as_str(), "--controller", "replan"]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr
            .contains("noise.seed = 1.5: must be a whole number from 0 to 1e6"),
        "{}",
        run.stderr
    );
}

#[test]
fn within_its_thresholds_the_replanner_follows_the_plan_and_beyond_them_it_replans() {
    let p = example("paper-simulation");
    let thresholds = craneplan::planner::replan::Thresholds {
        position: f64::INFINITY,
        velocity: f64::INFINITY,
        swing_angle: 1e-3,
        swing_rate: 1e-2,
    };
    let mut r = Replanner::new(&p, &PlanSettings::default())
        .unwrap()
        .with_thresholds(thresholds);
    assert_eq!(r.replan(&Measured::default()).status, ReplanStatus::Planned);
    let tr = r.plan().unwrap().clone();
    let at = |k: usize, extra: f64| Measured {
        swing_angle: tr.theta[k] + extra,
        ..Measured::at_sample(&tr, k)
    };
    let near = r.replan(&at(1, 0.9e-3));
    assert_eq!(near.status, ReplanStatus::Followed);
    assert_eq!(
        near.setpoint.unwrap().position,
        tr.x[2],
        "the plan's next set-point"
    );
    let far = r.replan(&at(2, 1.1e-3));
    assert_eq!(far.status, ReplanStatus::Planned);
    assert_eq!(r.plan().unwrap().theta[0], tr.theta[2] + 1.1e-3);
}

#[test]
fn with_hoisting_the_replanner_plans_on_the_hoist_moves_clock() {
    // Lift, travel, lower: 10 samples in, exactly where the plan said, the rest of the plan
    // is the minimum from there (on the rope as the hoist has it then): the two LPs of the
    // hint decide it.
    let p = example("hoisting-lift-travel-lower");
    let profile = p.rope_profile();
    let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
    let first = r.replan(&Measured {
        rope_length: Some(profile.length(0.0)),
        ..Measured::default()
    });
    assert_eq!(first.status, ReplanStatus::Planned);
    let samples = first.remaining_samples + 1;
    for _ in 0..9 {
        r.follow();
    }
    let tr = r.plan().unwrap().clone();
    let k = r.progress();
    let t = k as f64 * p.planner.sample_period;
    let there = Measured {
        rope_length: Some(profile.length(t)),
        ..Measured::at_sample(&tr, k)
    };
    assert!(profile.at(t).1.abs() > 0.1, "the rope is moving at {t} s");
    let again = r.replan(&there);
    assert_eq!(again.status, ReplanStatus::Planned);
    assert_eq!(again.remaining_samples + 1, samples - 10);
    assert_eq!(again.lp_solves, 2, "the hint and the one below it");
    // The new plan's rope is the hoist's from then on.
    let new = r.plan().unwrap();
    let lengths = new.rope_length.as_ref().unwrap();
    let period = p.planner.sample_period;
    for (i, l) in lengths.iter().enumerate().step_by(25) {
        let on_clock = profile.length(t + i as f64 * period);
        assert!((l - on_clock).abs() < 1e-9, "sample {i}: {l} vs {on_clock}");
    }
    // A rope more than 0.1 % from where the hoist's moves say (one sample on, now) keeps the
    // plan and says why; within it, the replan is made.
    let rope_now = |m: usize| Some(profile.length((k + m) as f64 * period));
    let off = Measured {
        rope_length: rope_now(1).map(|l| l * 1.002),
        ..there
    };
    match r.replan(&off).status {
        ReplanStatus::Kept {
            reason:
                reason @ KeptReason::RopeOffProfile {
                    measured,
                    profile: length,
                    time,
                },
        } => {
            let planned = rope_now(1).unwrap();
            assert_eq!(measured, planned * 1.002);
            assert!((length - planned).abs() < 1e-12 * planned, "{reason}");
            assert!((time - (k + 1) as f64 * period).abs() < 1e-12, "{reason}");
            assert!(reason.to_string().contains("is off the hoist moves'"));
        }
        other => panic!("{other:?}"),
    }
    let close = Measured {
        rope_length: rope_now(2).map(|l| l * 1.0005),
        ..there
    };
    assert_eq!(r.replan(&close).status, ReplanStatus::Planned);
}

#[test]
fn replanning_while_hoisting_ends_a_gust_with_no_residual_swing() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("hoisting-lift-travel-lower")).unwrap();
    let path = dir.path().join("gust.toml");
    std::fs::write(
        &path,
        format!(
            "{text}\n[disturbance]\nkind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n"
        ),
    )
    .unwrap();
    let file = path.to_str().unwrap();
    let pd = simulated(file, &["--controller", "pd"]);
    let replan = simulated(file, &["--controller", "replan"]);
    let pd_left = number(&pd, "residual_swing");
    let left = number(&replan, "residual_swing");
    assert!(pd_left > 1e-2, "PD leaves the gust's swing: {pd_left}");
    assert!(left < 1e-4, "replanning leaves {left} rad");
    let late = number(&replan, "arrival_time") - number(&replan, "planned_arrival_time");
    assert!(late > 0.0 && late < 0.2, "{late} s later");
    // The run records the rope as the hoist moves it.
    assert!(replan["trajectory"]["rope_length"].is_array());
}

#[test]
fn the_double_pendulum_is_replanned_from_both_measured_angles() {
    // 10 samples in, exactly where the plan said (both angles): the two LPs of the hint.
    let p = example("double-pendulum");
    let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
    let samples = r.replan(&Measured::default()).remaining_samples + 1;
    for _ in 0..9 {
        r.follow();
    }
    let tr = r.plan().unwrap().clone();
    let k = r.progress();
    let there = Measured::at_sample(&tr, k);
    assert_eq!(there.swing_angle2, tr.theta2.as_ref().unwrap()[k]);
    assert!(
        there.swing_angle2.abs() > 1e-3,
        "the payload swings at sample {k}"
    );
    let again = r.replan(&there);
    assert_eq!(again.status, ReplanStatus::Planned);
    assert_eq!(again.remaining_samples + 1, samples - 10);
    assert_eq!(again.lp_solves, 2);
    let new = r.plan().unwrap();
    assert_eq!(new.theta2.as_ref().unwrap()[0], there.swing_angle2);
    // Measured without the payload's angle, the crane is elsewhere: a longer plan.
    let hook_only = Measured {
        swing_angle2: 0.0,
        swing_rate2: 0.0,
        ..there
    };
    let other = r.replan(&hook_only);
    assert_ne!(other.remaining_samples + 1, samples - 12);
}

#[test]
fn replanning_ends_an_impulse_on_the_double_pendulum_with_no_residual_swing() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("double-pendulum")).unwrap();
    let path = dir.path().join("impulse.toml");
    std::fs::write(
        &path,
        format!("{text}\n[disturbance]\nkind = \"impulse\"\ntime = 2.0\nforce = 20.0\nduration = 0.05\n"),
    )
    .unwrap();
    let file = path.to_str().unwrap();
    let pd = simulated(file, &["--controller", "pd"]);
    let replan = simulated(file, &["--controller", "replan"]);
    // PD does not look at either swing: the impulse's stays (1.30e-3 rad, stop 20's figure).
    let pd_left = number(&pd, "residual_swing");
    assert!((pd_left - 1.30e-3).abs() < 0.01e-3, "{pd_left}");
    let left = number(&replan, "residual_swing");
    assert!(left < 1e-4, "replanning leaves {left} rad");
    assert!(replan["arrival_time"].is_number(), "it arrives");
    assert!(replan["trajectory"]["theta2"].is_array());
}

/// `inputs` (accelerations, or jerks with `jerk`) held over `t` each, re-simulated on eq. (2)
/// with the tests' own RK4 (64 steps per sample) from `(x, v, θ, ω, a)`: the largest `|θ|`
/// and `|v|` at the samples and the final state.
fn resimulated(
    start: [f64; 5],
    inputs: &[f64],
    t: f64,
    l: f64,
    g: f64,
    jerk: bool,
) -> (f64, f64, [f64; 5]) {
    let steps = 64;
    let h = t / steps as f64;
    let (mut swing, mut speed) = (start[2].abs(), start[1].abs());
    let mut y = start;
    for &u in inputs {
        let f = |_: f64, s: [f64; 5]| {
            let a = if jerk { s[4] } else { u };
            let da = if jerk { u } else { 0.0 };
            [s[1], a, s[3], -(g * s[2] + a) / l, da]
        };
        for i in 0..steps {
            y = common::rk4_step(f, i as f64 * h, y, h);
        }
        swing = swing.max(y[2].abs());
        speed = speed.max(y[1].abs());
    }
    (swing, speed, y)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: common::proptest_seed(),
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// A replan from near where the plan said, `m` samples in, finds the cold plan's `N*`
    /// from the same state, and its plan (the moved plan landed, when the warm start
    /// answered) re-simulates within the limits to rest at the target.
    #[test]
    fn a_warm_started_replan_finds_the_cold_minimum_and_its_plan_resimulates(
        target in 2.0..14.0f64,
        jerk in proptest::bool::ANY,
        m in 1usize..200,
        off in -1.0..1.0f64,
        swing_off in -1.0..1.0f64,
    ) {
        let mut p = example(if jerk { "paper-simulation-jerk" } else { "paper-simulation" });
        p.target.position = Some(target);
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        r.replan(&Measured { position: p.start.position, ..Measured::default() });
        let tr = r.plan().unwrap().clone();
        proptest::prop_assume!(m + 2 < tr.samples());
        for _ in 1..m {
            r.follow();
        }
        let k = r.progress();
        // Off the plan by up to 1 mm and 0.1 mrad: a measurement's errors.
        let measured = Measured {
            position: tr.x[k] + 1e-3 * off,
            swing_angle: tr.theta[k] + 1e-4 * swing_off,
            ..Measured::at_sample(&tr, k)
        };
        let warm = r.replan(&measured);
        proptest::prop_assume!(warm.status == ReplanStatus::Planned);
        let (_, cold) = common::optimal(&cold_from(&p, &measured));
        let plan = r.plan().unwrap();
        proptest::prop_assert_eq!(plan.samples(), cold.certificate.samples);
        let lim = &p.limits;
        let inputs: Vec<f64> = match &plan.jerk {
            Some(j) => j[..plan.samples()].to_vec(),
            None => plan.a[..plan.samples()].to_vec(),
        };
        let start = [
            measured.position,
            measured.velocity,
            measured.swing_angle,
            measured.swing_rate,
            if jerk { measured.acceleration } else { 0.0 },
        ];
        let (swing, speed, end) = resimulated(
            start,
            &inputs,
            p.planner.sample_period,
            p.crane.rope_length,
            p.crane.gravity,
            jerk,
        );
        proptest::prop_assert!(swing <= lim.swing_angle * (1.0 + 1e-5), "swing {}", swing);
        proptest::prop_assert!(speed <= lim.velocity * (1.0 + 1e-6), "speed {}", speed);
        proptest::prop_assert!((end[0] - target).abs() <= 1e-6 * target, "x {}", end[0]);
        proptest::prop_assert!(end[1].abs() <= 1e-6 * lim.velocity, "v {}", end[1]);
        proptest::prop_assert!(end[2].abs() <= 1e-6 * lim.swing_angle, "theta {}", end[2]);
    }
}

/// Near the end of a plan fewer samples remain than the state has components, and they
/// reach only a lower-dimensional set of states: a replan from a state a little off that set
/// cannot keep the plan's horizon, however close it arrives. A soak case (seed 4, case 216):
/// four samples of 0.164 s for 0.157 m under limits millions of times loose. Replanned one
/// sample in, three samples once "arrived" from a start pushed 1 µm (1e-6 m short, within
/// the arrival tolerance of the plan's 2.2 m travel) while a cold plan proved three
/// unreachable; from a swing pushed 1.4e-8 rad both accepted three. The dynamics alone now
/// prove both, so the warm replan and the cold plan agree on the exact minimum, four.
#[test]
fn a_replan_off_the_set_its_remaining_samples_reach_takes_one_more_as_a_cold_plan_does() {
    let mut p = example("paper-simulation");
    p.crane.rope_length = 7.531040283366482;
    p.crane.gravity = 9.81;
    p.start.position = 7.41635940099707;
    p.target.position = Some(7.57319548964756);
    p.limits.swing_angle = 1.3717703447170009;
    p.limits.velocity = 1e6;
    p.limits.acceleration = 6087.901551612124;
    p.planner.sample_period = 0.16426021223848383;
    let (_, plan) = common::optimal(&p);
    assert_eq!(plan.trajectory.samples(), 4);
    let pushes = [
        (0.0, 0.0, 3),
        (1e-6, 0.0, 4),
        (0.0, 1e-8 * p.limits.swing_angle, 4),
    ];
    for (position, swing, expected) in pushes {
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        r.replan(&Measured {
            position: p.start.position,
            ..Measured::default()
        });
        let tr = r.plan().unwrap().clone();
        let mut measured = Measured::at_sample(&tr, r.progress());
        measured.position += position;
        measured.swing_angle += swing;
        let warm = r.replan(&measured);
        assert_eq!(warm.status, ReplanStatus::Planned);
        let (_, cold) = common::optimal(&cold_from(&p, &measured));
        let what = format!("pushed {position:e} m, {swing:e} rad");
        assert_eq!(cold.trajectory.samples(), expected, "{what}");
        assert_eq!(r.plan().unwrap().samples(), expected, "{what}");
        // Three samples from off their set: no limit is to blame.
        if expected == 4 {
            let proof = cold.certificate.infeasibility.as_ref().unwrap();
            assert!(proof.farkas.proven, "{what}");
            assert!(proof.limit_shortfall.is_none(), "{what}");
        }
    }
}

/// With `planner.between_samples` the LP holds each limit tightened by up to 1e-4 of it at
/// its check points, so a plan can keep every limit exactly and still not be one of the LP's.
/// A soak case (seed 7, case 204: jerk model, 55 m at the velocity limit) replanned 245
/// samples in, a little off the plan: the moved plan kept every limit, but broke the tightened
/// rows, and was taken for a plan at 758 samples, where a cold plan from the same state
/// proves the LP infeasible (short by 1.5e-5 of the limits) and answers 759. The warm start
/// now holds the moved plan to the LP's rows, as a solver's plan is; on the plan itself it
/// still decides both horizons.
#[test]
fn a_moved_plan_is_held_to_the_lp_s_rows_and_the_replan_agrees_with_a_cold_plan() {
    let mut p = example("paper-simulation-jerk");
    p.crane.rope_length = 2.648355682889726;
    p.crane.gravity = 9.81;
    p.start.position = 5.5814477002802505;
    p.target.position = Some(-49.49021494914159);
    p.limits.swing_angle = 0.24319339834576154;
    p.limits.velocity = 0.2413895935061567;
    p.limits.acceleration = 0.27696209331250177;
    p.limits.jerk = Some(0.56439958317059);
    p.planner.sample_period = 0.2290158734945464;
    p.planner.max_duration = Some(9160.634939781856);
    p.planner.between_samples = true;
    let measured = Measured {
        position: -7.785028859414167,
        velocity: -0.24137622202234635,
        swing_angle: -0.002305695030156372,
        swing_rate: 0.07626578384173475,
        acceleration: 9.796236506596943e-8,
        ..Measured::default()
    };
    let replanner = || {
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        r.replan(&Measured {
            position: p.start.position,
            ..Measured::default()
        });
        assert_eq!(r.plan().unwrap().samples(), 1003);
        for _ in 1..245 {
            r.follow();
        }
        r
    };
    let mut r = replanner();
    let warm = r.replan(&measured);
    assert_eq!(warm.status, ReplanStatus::Planned);
    let (_, cold) = common::optimal(&cold_from(&p, &measured));
    assert_eq!(cold.trajectory.samples(), 759);
    assert!(
        cold.certificate
            .infeasibility
            .as_ref()
            .unwrap()
            .farkas
            .proven
    );
    assert_eq!(r.plan().unwrap().samples(), 759);
    // On the plan, the moved plan is the LP's, and the moved certificate proves one less.
    let mut r = replanner();
    let k = r.progress();
    let tr = r.plan().unwrap().clone();
    let on = r.replan(&Measured::at_sample(&tr, k));
    assert_eq!(r.plan().unwrap().samples(), 1003 - k);
    assert!(on.warm_started >= 1, "{on:?}");
}

/// On the paper's plan, the moved plan and the moved certificate decide both horizons, with
/// no LP solved.
#[test]
fn on_the_plan_the_warm_start_decides_both_horizons() {
    for name in [
        "paper-simulation",
        "paper-simulation-jerk",
        "paper-moving-start",
    ] {
        let p = example(name);
        let s = &p.start;
        let planned = || {
            let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
            r.replan(&Measured {
                position: s.position,
                velocity: s.velocity,
                swing_angle: s.swing_angle,
                swing_rate: s.swing_rate,
                acceleration: s.acceleration,
                ..Measured::default()
            });
            r
        };
        let n = planned().plan().unwrap().samples();
        for m in [1, 50, 200] {
            let mut r = planned();
            for _ in 1..m {
                r.follow();
            }
            let tr = r.plan().unwrap().clone();
            let replan = r.replan(&Measured::at_sample(&tr, r.progress()));
            assert_eq!(replan.warm_started, 2, "{name}, {m} samples in: {replan:?}");
            assert_eq!(r.plan().unwrap().samples(), n - m, "{name}, {m} samples in");
        }
    }
}
