//! Nonlinear plans: the plan holds on the nonlinear crane (eq. 1), checked here with an
//! integrator of the test's own.

mod common;

use common::example_at as example;
use craneplan::problem::{Crane, Limits, SwingModel};
use craneplan::{plan, Problem, Status, Trajectory};
use proptest::prelude::*;

/// `l θ'' + cos θ a + g sin θ = 0` under the plan's held input (acceleration, or jerk on top of
/// the sampled acceleration), RK4 with 100 steps per sample. Returns max |θ| and the final
/// `(θ, ω)`.
fn integrate(p: &Problem, tr: &Trajectory) -> (f64, f64, f64) {
    let (l, g) = (p.crane.rope_length, p.crane.gravity);
    let dt = p.planner.sample_period;
    let steps = 100;
    let h = dt / steps as f64;
    let (mut th, mut om) = (p.start.swing_angle, p.start.swing_rate);
    let mut max = th.abs();
    for k in 0..tr.samples() {
        let (a0, j) = (tr.a[k], tr.jerk.as_ref().map_or(0.0, |j| j[k]));
        for i in 0..steps {
            let acc = |tau: f64| a0 + j * (i as f64 * h + tau);
            let f = |th: f64, om: f64, tau: f64| (om, -(g * th.sin() + th.cos() * acc(tau)) / l);
            let (k1t, k1o) = f(th, om, 0.0);
            let (k2t, k2o) = f(th + h / 2.0 * k1t, om + h / 2.0 * k1o, h / 2.0);
            let (k3t, k3o) = f(th + h / 2.0 * k2t, om + h / 2.0 * k2o, h / 2.0);
            let (k4t, k4o) = f(th + h * k3t, om + h * k3o, h);
            th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
            om += h / 6.0 * (k1o + 2.0 * k2o + 2.0 * k3o + k4o);
            max = max.max(th.abs());
        }
    }
    (max, th, om)
}

#[test]
fn the_nonlinear_plan_keeps_the_swing_limit_and_stops_the_swing() {
    for (name, t) in [("paper-simulation", 0.02), ("paper-simulation-jerk", 0.1)] {
        let linear = plan(&example(name, t)).unwrap();
        let mut p = example(name, t);
        p.planner.model = SwingModel::Nonlinear;
        let result = plan(&p).unwrap();
        assert_eq!(
            result.status(),
            Status::Optimal,
            "{name}: {:?}",
            result.message()
        );
        let (arrival, small_angle) = (
            result.arrival_time().unwrap(),
            linear.arrival_time().unwrap(),
        );
        assert!(
            (arrival - small_angle).abs() <= 0.01 * small_angle,
            "{name}: {arrival}"
        );
        let report = result.optimal().unwrap().nonlinear.clone().unwrap();
        assert_eq!(
            report.linear_samples,
            linear.optimal().unwrap().certificate.samples
        );
        let (max, th, om) = integrate(&p, result.trajectory().unwrap());
        assert!(
            max <= p.limits.swing_angle * (1.0 + 1e-6),
            "{name}: max |θ| = {max}"
        );
        let w = (p.crane.gravity / p.crane.rope_length).sqrt();
        let residual = th.hypot(om / w);
        assert!(residual < 1e-5, "{name}: residual swing {residual}");
    }
}

#[test]
fn the_small_angle_plan_breaks_the_limit_on_the_nonlinear_crane() {
    // What the nonlinear plan fixes: the small-angle plan's own inputs swing past 0.1 rad.
    let p = example("paper-simulation", 0.02);
    let linear = plan(&p).unwrap();
    let (max, th, om) = integrate(&p, linear.trajectory().unwrap());
    // 0.10024 rad here (the issue measured 0.1003 on another small-angle plan).
    assert!(max > 0.1002 && max < 0.1004, "{max}");
    let w = (p.crane.gravity / p.crane.rope_length).sqrt();
    // 7.8e-4 rad here.
    assert!(th.hypot(om / w) > 7e-4);
}

fn config() -> ProptestConfig {
    // About a second a case: a sixth of PROPTEST_CASES, at least 4.
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse::<u32>().ok())
        .map_or(4, |c| (c / 6).max(4));
    ProptestConfig {
        cases,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_nonlinear_plans_hold_on_the_nonlinear_crane(
        l in 0.3f64..4.0,
        d in 0.2f64..6.0,
        (swing, v, a) in (0.02f64..0.2, 0.2f64..3.0, 0.1f64..2.0),
        jerk in prop::option::of(0.5f64..5.0),
        t in 0.04f64..0.15,
    ) {
        // Coarse samples on short ropes are where the swing between samples matters most.
        let quarter = std::f64::consts::FRAC_PI_2 * (l / 9.81f64).sqrt();
        let mut limits = Limits::new(swing, v, a);
        limits.jerk = jerk;
        let mut p = Problem::new(Crane::new(l, 9.81), d, limits, t.min(quarter));
        p.planner.max_duration = Some(300.0);
        p.planner.model = SwingModel::Nonlinear;
        let result = plan(&p).unwrap();
        prop_assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
        let (max, th, om) = integrate(&p, result.trajectory().unwrap());
        prop_assert!(max <= swing * (1.0 + 1e-6), "max |θ| = {} over {}", max, swing);
        let w = (9.81 / l).sqrt();
        prop_assert!(th.hypot(om / w) < 1e-5);
    }
}

#[test]
fn a_plan_stands_when_one_sample_less_does_not_settle_and_the_report_says_so() {
    // A case a random seed of the property test above met: 56 samples settle and verify,
    // 55 do not settle. The plan at 56 is kept, and N - 1 is reported undecided.
    let mut limits = Limits::new(0.08171469760252077, 1.2683554472884992, 0.9293841713031271);
    limits.jerk = Some(3.574160166276554);
    let crane = Crane::new(3.4227399567326344, 9.81);
    let mut p = Problem::new(crane, 3.645101761705573, limits, 0.10312263860593954);
    p.planner.max_duration = Some(300.0);
    p.planner.model = SwingModel::Nonlinear;
    let result = plan(&p).unwrap();
    assert_eq!(result.status(), Status::Optimal, "{:?}", result.message());
    let optimal = result.optimal().unwrap();
    assert_eq!(optimal.certificate.samples, 56);
    assert!(optimal.certificate.infeasibility.is_none());
    let undecided = optimal
        .nonlinear
        .as_ref()
        .unwrap()
        .below_undecided
        .as_deref();
    assert!(
        undecided.is_some_and(|why| why.contains("N = 55 did not settle")),
        "{undecided:?}"
    );
    // Checked on the nonlinear crane by this file's own integration.
    let (max, th, om) = integrate(&p, result.trajectory().unwrap());
    assert!(
        max <= p.limits.swing_angle * (1.0 + 1e-6),
        "max |θ| = {max}"
    );
    let w = (9.81 / p.crane.rope_length).sqrt();
    assert!(th.hypot(om / w) < 1e-5);
}
