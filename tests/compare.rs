//! The comparison against today's methods: the paper's Tables I and II, and properties over
//! random problems.

use craneplan::analysis::compare::{compare, Comparison, MethodRun};
use craneplan::io::problem_file;
use craneplan::problem::{Crane, Limits, Planner, Start, Target};
use craneplan::Problem;
use proptest::prelude::*;

fn example(name: &str) -> Problem {
    let path = format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    problem_file::load(path.as_ref()).expect("example loads")
}

fn method<'a>(c: &'a Comparison, name: &str) -> &'a MethodRun {
    c.methods
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("{name}: {:?}", c.notes))
}

#[test]
fn table_1_mttp_keeps_every_limit_and_bang_bang_breaks_c1_and_c2() {
    let c = compare(&example("paper-simulation")).unwrap();
    let mttp = method(&c, "mttp");
    assert!((mttp.metrics.arrival_time - 7.68).abs() < 1e-9);
    // Measured between samples too: the plan's slack covers the inter-sample swing.
    let s = mttp.satisfies;
    assert!(
        s.swing && s.velocity && s.acceleration,
        "{:?}",
        mttp.metrics
    );
    let bb = method(&c, "bang-bang");
    // Paper: 6.51 s in continuous time; on the 0.02 s grid 6.52 s.
    assert!(
        (bb.metrics.arrival_time - 6.51).abs() <= 0.02,
        "{}",
        bb.metrics.arrival_time
    );
    assert!(!bb.satisfies.swing && !bb.satisfies.velocity && bb.satisfies.acceleration);
    assert!(bb.metrics.residual_swing < 1e-9);
    for shaped in ["zv", "zvd"] {
        let m = method(&c, shaped);
        assert!(m.metrics.residual_swing < 1e-12);
        assert!(m.metrics.arrival_time > mttp.metrics.arrival_time);
    }
}

#[test]
fn table_2_mttp_with_jerk_keeps_c1_to_c4() {
    let c = compare(&example("paper-simulation-jerk")).unwrap();
    let mttp = method(&c, "mttp");
    assert!((mttp.metrics.arrival_time - 8.20).abs() < 1e-9);
    assert!(mttp.satisfies.all(), "{:?}", mttp.metrics);
    // Bang-bang jumps in acceleration: unbounded jerk, C4 broken.
    let bb = method(&c, "bang-bang");
    assert_eq!(bb.metrics.max_jerk, None);
    assert!(!bb.satisfies.jerk);
    // The S-curve shapers keep the jerk limit by construction.
    assert!(method(&c, "zv").satisfies.jerk && method(&c, "zvd").satisfies.jerk);
}

#[test]
fn a_moving_start_leaves_out_the_shapers_with_a_note() {
    let c = compare(&example("paper-moving-start")).unwrap();
    assert_eq!(c.methods.len(), 2);
    assert!(c
        .notes
        .iter()
        .any(|n| n.starts_with("zv left out: needs a start at rest")));
}

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(12);
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

fn rest_to_rest() -> impl Strategy<Value = Problem> {
    (
        0.3f64..4.0,
        (-6.0f64..6.0).prop_filter("a move", |d: &f64| d.abs() > 0.05),
        (
            0.02f64..0.2,
            0.2f64..3.0,
            0.1f64..2.0,
            prop::option::of(0.5f64..5.0),
        ),
        0.05f64..0.15,
    )
        .prop_map(|(l, d, (swing, v, a, jerk), t)| {
            let quarter = std::f64::consts::FRAC_PI_2 * (l / 9.81f64).sqrt();
            Problem {
                crane: Crane::new(l, 9.81),
                start: Start::default(),
                target: Target { position: d },
                limits: Limits {
                    swing_angle: swing,
                    velocity: v,
                    acceleration: a,
                    jerk,
                },
                planner: Planner {
                    sample_period: t.min(quarter),
                    no_overshoot: false,
                    max_duration: 300.0,
                    between_samples: false,
                    model: craneplan::problem::SwingModel::Linear,
                },
                controller: None,
                disturbance: None,
            }
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mttp_is_never_slower_than_a_baseline_that_keeps_every_limit(p in rest_to_rest()) {
        let c = compare(&p).unwrap();
        prop_assert!(c.notes.is_empty(), "{:?}", c.notes);
        let mttp = method(&c, "mttp");
        // The plan keeps its limits at the samples. Between samples the acceleration is held
        // (or linear), so C3 and C4 hold throughout; so does C2 in the acceleration model,
        // where v is linear. (In the jerk model v is quadratic between samples and may pass
        // v_max by up to j_max T²/8; the swing may pass between samples in both models.)
        prop_assert!(mttp.satisfies.acceleration && mttp.satisfies.jerk);
        if p.limits.jerk.is_none() {
            prop_assert!(mttp.satisfies.velocity);
        } else {
            let j = p.limits.jerk.unwrap();
            let t = p.planner.sample_period;
            prop_assert!(mttp.metrics.max_velocity <= p.limits.velocity * (1.0 + 1e-6) + j * t * t / 8.0);
        }
        let t = p.planner.sample_period;
        for m in &c.methods {
            // Limits each baseline keeps by construction.
            let s = m.satisfies;
            match m.name {
                "bang-bang" => prop_assert!(s.acceleration),
                "zv" | "zvd" => prop_assert!(s.velocity && s.acceleration && s.jerk, "{}: {:?}", m.name, m.metrics),
                _ => {}
            }
            prop_assert!(m.metrics.residual_swing < 1e-6, "{}: {}", m.name, m.metrics.residual_swing);
            // The minimum on the sample grid: no method that keeps every limit is faster by
            // more than the grid's resolution (a continuous-time method may end between samples).
            if m.satisfies.all() {
                prop_assert!(mttp.metrics.arrival_time <= m.metrics.arrival_time + t,
                    "{} arrives in {} s, mttp in {} s", m.name, m.metrics.arrival_time, mttp.metrics.arrival_time);
            }
        }
        // And the bang-bang move, which ignores swing and velocity, is never slower than MTTP.
        prop_assert!(method(&c, "bang-bang").metrics.arrival_time <= mttp.metrics.arrival_time + 1e-9);
    }
}
