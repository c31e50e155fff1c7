//! The paper's published numbers (Zhang, Fang, Sun, IEEE TIE 2014, Tables I-IV, Fig. 5),
//! planned from the problem files in `examples/`, and the moves at the far ends of the
//! ranges (tiny moves, loose limits) on both methods.

mod common;

use common::{example, example_at};
use craneplan::planner::search::bounds::rigid_body_time;
use craneplan::{plan_by, Method, ModelKind, Optimal, Plan, Problem, Status};

/// Checks what every optimal plan must show, whatever the problem: `N* − 1` proven
/// infeasible, the trajectory at rest at the target and every limit kept.
fn check_optimal<'a>(p: &Problem, result: &'a Plan) -> &'a Optimal {
    assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
    let optimal = result.optimal().expect("an optimal plan");
    let cert = &optimal.certificate;
    assert_eq!(cert.infeasible_samples, Some(cert.samples - 1));
    let check = cert
        .infeasibility
        .as_ref()
        .expect("N*-1 >= 1 has an LP certificate");
    assert!(check.farkas.proven, "Farkas check of N*-1: {check:?}");
    // Below as many samples as the model has states no limit matters (the dynamics alone
    // cannot arrive): no shortfall then, a positive one otherwise.
    let states = result.stats.model.state_dim();
    match check.limit_shortfall {
        Some(shortfall) => assert!(shortfall > 0.0, "{check:?}"),
        None => assert!(cert.samples - 1 < states, "{check:?}"),
    }
    let tr = &optimal.trajectory;
    assert_eq!(tr.samples(), cert.samples);
    let last = tr.samples();
    let d = (p.target.position.unwrap() - p.start.position).abs();
    let miss = (tr.x[last] - p.target.position.unwrap()).abs();
    assert!(miss < 1e-6, "{miss}");
    // The arrival error is small relative to the move too, however small the move.
    assert!(miss <= 1e-6 * d, "missed a {d} m move by {miss} m");
    assert!(tr.v[last].abs() < 1e-6 && tr.theta[last].abs() < 1e-6 && tr.omega[last].abs() < 1e-6);
    let slack = 1.0 + 1e-6;
    let ver = &optimal.verification;
    assert!(ver.max_swing <= p.limits.swing_angle * slack);
    assert!(ver.max_velocity <= p.limits.velocity * slack);
    assert!(ver.max_acceleration <= p.limits.acceleration * slack);
    if let Some(j) = p.limits.jerk {
        assert!(ver.max_jerk.unwrap() <= j * slack);
    }
    optimal
}

/// Plans `p` with the default method and checks it ([`check_optimal`]).
fn optimal(p: &Problem) -> (Plan, Optimal) {
    let (result, optimal) = common::optimal(p);
    check_optimal(p, &result);
    (result, optimal)
}

fn samples(o: &Optimal) -> usize {
    o.certificate.samples
}

/// `N*` of `p` on both methods, checked, which must agree.
fn samples_on_both_methods(p: &Problem) -> usize {
    let mut found = Vec::new();
    for method in [Method::Fast, Method::Reference] {
        let result = plan_by(p, method).expect("a valid problem");
        let optimal = check_optimal(p, &result);
        assert_eq!(result.stats.method, method);
        found.push(samples(optimal));
    }
    assert_eq!(found[0], found[1], "fast vs reference");
    found[0]
}

#[test]
fn table_1_acceleration_model_arrives_in_7_68_s() {
    let (plan, o) = optimal(&example("paper-simulation"));
    assert_eq!(plan.stats.model, ModelKind::Acceleration);
    assert_eq!(samples(&o), 384);
    assert!((plan.arrival_time().unwrap() - 7.68).abs() < 1e-9);
    // The swing limit is what costs time: it is active during the move.
    assert!(o.verification.max_swing > 0.1 * (1.0 - 1e-4));
}

#[test]
fn table_2_jerk_model_arrives_in_8_20_s() {
    let (plan, o) = optimal(&example("paper-simulation-jerk"));
    assert_eq!(plan.stats.model, ModelKind::Jerk);
    assert_eq!(samples(&o), 410);
    assert!((plan.arrival_time().unwrap() - 8.20).abs() < 1e-9);
}

#[test]
fn coarse_sampling_gives_the_same_arrival_to_within_a_sample() {
    // T = 0.1 s: 77 samples (7.7 s) and 82 samples (8.2 s).
    let (_, acc) = optimal(&example_at("paper-simulation", 0.1));
    assert_eq!(samples(&acc), 77);
    let (_, jerk) = optimal(&example_at("paper-simulation-jerk", 0.1));
    assert_eq!(samples(&jerk), 82);
}

#[test]
fn experimental_case_plans_within_a_third_of_a_percent_of_table_3() {
    // Paper: 6.900 s computed (acceleration model). Here 346 samples, 6.92 s at T = 0.02 s and
    // 6.92 s again at 0.01 s; 6.90 s (345 samples) is proven infeasible. See the README.
    let (plan, o) = optimal(&example("paper-experiment"));
    assert_eq!(samples(&o), 346);
    let t = plan.arrival_time().unwrap();
    assert!((t - 6.900).abs() / 6.900 < 0.005, "{t}");
    // With the swing well inside 3 deg, the binding limits are v and a with zero residual
    // swing: slower than the rigid-body move (6.5 s), never faster.
    assert!(t > rigid_body_time(0.6, 0.0, 0.1, 0.2));
}

#[test]
fn experimental_case_with_jerk_limit_plans_within_one_percent_of_table_4() {
    // Paper: 6.980 s computed. Here 352 samples, 7.04 s at T = 0.02 s.
    let (plan, o) = optimal(&example("paper-experiment-jerk"));
    assert_eq!(samples(&o), 352);
    let t = plan.arrival_time().unwrap();
    assert!((t - 6.980).abs() / 6.980 < 0.01, "{t}");
}

#[test]
fn figure_5_moving_and_swinging_start_plans_and_is_faster_than_from_rest() {
    let (from_rest, _) = optimal(&example("paper-simulation"));
    let (moving, o) = optimal(&example("paper-moving-start"));
    let start = &example("paper-moving-start").start;
    assert_eq!((start.velocity, start.swing_angle), (1.0, 0.1));
    assert!(moving.arrival_time() < from_rest.arrival_time());
    let tr = &o.trajectory;
    assert_eq!((tr.v[0], tr.theta[0]), (1.0, 0.1));
}

#[test]
fn no_overshoot_and_negative_moves() {
    // The same move mirrored arrives in the same time; with no overshoot it never passes x_f.
    let (_, forward) = optimal(&example_at("paper-simulation", 0.1));
    let mut mirrored = example_at("paper-simulation", 0.1);
    mirrored.start.position = 10.0;
    mirrored.target.position = Some(0.0);
    let (_, back) = optimal(&mirrored);
    assert_eq!(samples(&back), samples(&forward));
    let mut fenced = mirrored.clone();
    fenced.planner.no_overshoot = true;
    let (_, fenced_plan) = optimal(&fenced);
    assert!(fenced_plan.trajectory.x.iter().all(|&x| x >= -1e-6));
    assert!(samples(&fenced_plan) >= samples(&back));
}

#[test]
fn between_samples_keeps_every_limit_in_continuous_time_at_no_cost_in_samples() {
    // Issue: max_swing_continuous <= theta_max on the paper's cases at T = 0.1 s and 0.02 s.
    for name in ["paper-simulation", "paper-simulation-jerk"] {
        for t in [0.1, 0.02] {
            let (_, sampled) = optimal(&example_at(name, t));
            let mut p = example_at(name, t);
            p.planner.between_samples = true;
            let (_, held) = optimal(&p);
            let ver = held.verification;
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
    let (_, o) = optimal(&example_at("paper-simulation-jerk", 0.1));
    let ver = o.verification;
    assert!(
        ver.max_swing_continuous > 0.1 && ver.max_velocity_continuous > 2.0,
        "{ver:?}"
    );
}

#[test]
fn a_nanometre_move_in_the_acceleration_model_takes_the_4_samples_exact_arithmetic_needs() {
    // Four states to steer from rest to rest: no fewer than 4 samples, whatever the move.
    let mut p = example_at("paper-simulation", 0.1);
    p.target.position = Some(1e-9);
    assert_eq!(samples_on_both_methods(&p), 4);
}

#[test]
fn a_tenth_of_a_micrometre_move_in_the_jerk_model_takes_the_5_samples_exact_arithmetic_needs() {
    // Five states (the acceleration is one): no fewer than 5 samples, whatever the move.
    let mut p = example_at("paper-simulation-jerk", 0.1);
    p.target.position = Some(1e-7);
    assert_eq!(samples_on_both_methods(&p), 5);
}

#[test]
fn a_velocity_limit_far_above_reach_plans_the_same_horizon_on_both_methods() {
    // 1e4 m/s is never reached on a 10 m move: the swing and acceleration limits decide, and
    // the move cannot be slower than with the paper's 2 m/s.
    let mut p = example("paper-simulation");
    p.limits.velocity = 1e4;
    let n = samples_on_both_methods(&p);
    assert!(n <= 384, "{n}");
}
