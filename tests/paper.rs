//! The paper's published numbers (Zhang, Fang, Sun, IEEE TIE 2014, Tables I-IV, Fig. 5),
//! planned from the problem files in `examples/`.

use craneplan::io::problem_file;
use craneplan::planner::search::bounds::rigid_body_time;
use craneplan::{plan, ModelKind, Plan, Problem, Status};

fn example(name: &str) -> Problem {
    let path = format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    problem_file::load(path.as_ref()).expect("example loads")
}

fn at_period(mut p: Problem, t: f64) -> Problem {
    p.planner.sample_period = t;
    p
}

/// Plans and checks what every optimal plan must show, whatever the problem.
fn optimal(p: &Problem) -> Plan {
    let result = plan(p).expect("valid problem");
    assert_eq!(result.status, Status::Optimal, "{:?}", result.message);
    let cert = result.certificate.expect("certificate");
    assert_eq!(cert.infeasible_samples, Some(cert.samples - 1));
    let check = cert.infeasibility.expect("N*-1 >= 1 has an LP certificate");
    assert!(check.farkas.proven, "Farkas check of N*-1: {check:?}");
    assert!(check.limit_shortfall.unwrap() > 0.0);
    let tr = result.trajectory.as_ref().expect("trajectory");
    assert_eq!(tr.samples(), cert.samples);
    let last = tr.samples();
    assert!((tr.x[last] - p.target.position).abs() < 1e-6);
    assert!(tr.v[last].abs() < 1e-6 && tr.theta[last].abs() < 1e-6 && tr.omega[last].abs() < 1e-6);
    let slack = 1.0 + 1e-6;
    let ver = result.verification.expect("verification");
    assert!(ver.max_swing <= p.limits.swing_angle * slack);
    assert!(ver.max_velocity <= p.limits.velocity * slack);
    assert!(ver.max_acceleration <= p.limits.acceleration * slack);
    if let Some(j) = p.limits.jerk {
        assert!(ver.max_jerk.unwrap() <= j * slack);
    }
    result
}

fn samples(p: &Plan) -> usize {
    p.certificate.unwrap().samples
}

#[test]
fn table_1_acceleration_model_arrives_in_7_68_s() {
    let p = optimal(&example("paper-simulation"));
    assert_eq!(p.model, ModelKind::Acceleration);
    assert_eq!(samples(&p), 384);
    assert!((p.arrival_time().unwrap() - 7.68).abs() < 1e-9);
    // The swing limit is what costs time: it is active during the move.
    let ver = p.verification.unwrap();
    assert!(ver.max_swing > 0.1 * (1.0 - 1e-4));
}

#[test]
fn table_2_jerk_model_arrives_in_8_20_s() {
    let p = optimal(&example("paper-simulation-jerk"));
    assert_eq!(p.model, ModelKind::Jerk);
    assert_eq!(samples(&p), 410);
    assert!((p.arrival_time().unwrap() - 8.20).abs() < 1e-9);
}

#[test]
fn coarse_sampling_gives_the_same_arrival_to_within_a_sample() {
    // T = 0.1 s: 77 samples (7.7 s) and 82 samples (8.2 s).
    let acc = optimal(&at_period(example("paper-simulation"), 0.1));
    assert_eq!(samples(&acc), 77);
    let jerk = optimal(&at_period(example("paper-simulation-jerk"), 0.1));
    assert_eq!(samples(&jerk), 82);
}

#[test]
fn experimental_case_plans_within_a_third_of_a_percent_of_table_3() {
    // Paper: 6.900 s computed (acceleration model). Here 346 samples, 6.92 s at T = 0.02 s and
    // 6.92 s again at 0.01 s; 6.90 s (345 samples) is proven infeasible. See the README.
    let p = optimal(&example("paper-experiment"));
    assert_eq!(samples(&p), 346);
    let t = p.arrival_time().unwrap();
    assert!((t - 6.900).abs() / 6.900 < 0.005, "{t}");
    // With the swing well inside 3 deg, the binding limits are v and a with zero residual
    // swing: slower than the rigid-body move (6.5 s), never faster.
    assert!(t > rigid_body_time(0.6, 0.0, 0.1, 0.2));
}

#[test]
fn experimental_case_with_jerk_limit_plans_within_one_percent_of_table_4() {
    // Paper: 6.980 s computed. Here 352 samples, 7.04 s at T = 0.02 s.
    let p = optimal(&example("paper-experiment-jerk"));
    assert_eq!(samples(&p), 352);
    let t = p.arrival_time().unwrap();
    assert!((t - 6.980).abs() / 6.980 < 0.01, "{t}");
}

#[test]
fn figure_5_moving_and_swinging_start_plans_and_is_faster_than_from_rest() {
    let from_rest = optimal(&example("paper-simulation"));
    let moving = optimal(&example("paper-moving-start"));
    let start = &example("paper-moving-start").start;
    assert_eq!((start.velocity, start.swing_angle), (1.0, 0.1));
    assert!(moving.arrival_time() < from_rest.arrival_time());
    let tr = moving.trajectory.unwrap();
    assert_eq!((tr.v[0], tr.theta[0]), (1.0, 0.1));
}

#[test]
fn no_overshoot_and_negative_moves() {
    // The same move mirrored arrives in the same time; with no overshoot it never passes x_f.
    let forward = optimal(&at_period(example("paper-simulation"), 0.1));
    let mut mirrored = at_period(example("paper-simulation"), 0.1);
    mirrored.start.position = 10.0;
    mirrored.target.position = 0.0;
    let back = optimal(&mirrored);
    assert_eq!(samples(&back), samples(&forward));
    let mut fenced = mirrored.clone();
    fenced.planner.no_overshoot = true;
    let fenced_plan = optimal(&fenced);
    assert!(fenced_plan
        .trajectory
        .as_ref()
        .unwrap()
        .x
        .iter()
        .all(|&x| x >= -1e-6));
    assert!(samples(&fenced_plan) >= samples(&back));
}

#[test]
fn between_samples_keeps_every_limit_in_continuous_time_at_no_cost_in_samples() {
    // Issue: max_swing_continuous <= theta_max on the paper's cases at T = 0.1 s and 0.02 s.
    for name in ["paper-simulation", "paper-simulation-jerk"] {
        for t in [0.1, 0.02] {
            let sampled = optimal(&at_period(example(name), t));
            let mut p = at_period(example(name), t);
            p.planner.between_samples = true;
            let held = optimal(&p);
            let ver = held.verification.unwrap();
            assert!(
                ver.max_swing_continuous <= p.limits.swing_angle,
                "{name} {t}: {ver:?}"
            );
            assert!(
                ver.max_velocity_continuous <= p.limits.velocity,
                "{name} {t}: {ver:?}"
            );
            assert_eq!(samples(&held), samples(&sampled), "{name} {t}");
        }
    }
    // Without the option the jerk model at T = 0.1 s passes both limits between samples.
    let ver = optimal(&at_period(example("paper-simulation-jerk"), 0.1))
        .verification
        .unwrap();
    assert!(
        ver.max_swing_continuous > 0.1 && ver.max_velocity_continuous > 2.0,
        "{ver:?}"
    );
}
