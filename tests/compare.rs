//! The comparison against today's methods: the paper's Tables I and II, and properties over
//! random problems.

mod common;

use common::example;
use craneplan::analysis::compare::{compare, label, Comparison, MethodRun};
use craneplan::io::report::comparison::{comparison_csv, comparison_json, comparison_table};
use craneplan::problem::{Crane, Limits, SwingModel};
use craneplan::{PlanSettings, Problem};
use proptest::prelude::*;
use std::time::{Duration, Instant};

/// The comparison with the default settings.
fn compared(p: &Problem) -> Comparison {
    compare(p, &PlanSettings::default()).expect("a valid problem")
}

fn method<'a>(c: &'a Comparison, name: &str) -> &'a MethodRun {
    c.methods
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("{name}: {:?}", c.notes))
}

#[test]
fn table_1_mttp_keeps_every_limit_and_bang_bang_breaks_c1_and_c2() {
    let c = compared(&example("paper-simulation"));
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
    let c = compared(&example("paper-simulation-jerk"));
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
    let c = compared(&example("paper-moving-start"));
    assert_eq!(c.methods.len(), 2);
    assert!(c
        .notes
        .iter()
        .any(|n| n.starts_with("zv left out: needs a start at rest")));
}

#[test]
fn each_method_has_its_name_and_label_and_the_table_shows_the_labels() {
    let c = compared(&example("paper-simulation"));
    let pairs: Vec<(&str, &str)> = c.methods.iter().map(|m| (m.name, m.label)).collect();
    assert_eq!(
        pairs,
        vec![
            ("mttp", "minimum-time plan"),
            ("bang-bang", "bang-bang"),
            ("zv", "ZV shaper"),
            ("zvd", "ZVD shaper"),
        ]
    );
    for m in &c.methods {
        assert_eq!(label(m.name), m.label);
    }
    let table = comparison_table(&c);
    let rows: Vec<&str> = table.lines().skip(1).collect();
    for (row, m) in rows.iter().zip(&c.methods) {
        assert!(
            row.starts_with(m.label),
            "{row:?} should start with {}",
            m.label
        );
    }
    // The acceleration model's plan holds its acceleration per sample: unbounded jerk.
    assert!(rows[0].contains("unbounded"), "{table}");
    // JSON: the name for programs, the label beside it; max_jerk null when unbounded.
    let json = common::json(&comparison_json(&c));
    assert_eq!(json["craneplan_version"], craneplan::VERSION);
    let methods = json["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 4);
    for (doc, m) in methods.iter().zip(&c.methods) {
        assert_eq!(doc["name"], m.name);
        assert_eq!(doc["label"], m.label);
    }
    assert!(methods[0]["max_jerk"].is_null(), "{}", methods[0]);
    // CSV: names (they are file names too), an empty cell for an unbounded jerk.
    let csv = comparison_csv(&c);
    let mttp_row = csv.lines().nth(1).unwrap();
    assert!(mttp_row.starts_with("mttp,"), "{csv}");
    assert_eq!(mttp_row.split(',').nth(5), Some(""), "{csv}");
}

#[test]
fn a_nonlinear_problem_compares_in_bounded_time_with_bang_bang_on_the_linear_model() {
    // The paper's case at T = 0.1 s, planned for eq. (1).
    let mut p = common::example_at("paper-simulation", 0.1);
    p.planner.model = SwingModel::Nonlinear;
    let started = Instant::now();
    let c = compared(&p);
    let took = started.elapsed();
    eprintln!("nonlinear comparison at T = 0.1 s: {took:?}");
    assert!(took < Duration::from_secs(60), "took {took:?}");
    let names: Vec<&str> = c.methods.iter().map(|m| m.name).collect();
    assert_eq!(names, ["mttp", "bang-bang", "zv", "zvd"], "{:?}", c.notes);
    assert!(
        c.notes
            .iter()
            .any(|n| n.contains("bang-bang is planned on eq. (2)")),
        "{:?}",
        c.notes
    );

    // Bang-bang ignores the pendulum model: the same motion as for the small-angle problem,
    // whose minimum-time plan differs.
    let mut linear = p.clone();
    linear.planner.model = SwingModel::Linear;
    let l = compared(&linear);
    assert_eq!(
        method(&c, "bang-bang").motion,
        method(&l, "bang-bang").motion
    );
    assert_eq!(
        method(&c, "bang-bang").metrics,
        method(&l, "bang-bang").metrics
    );
    assert!(
        !l.notes.iter().any(|n| n.contains("eq. (2)")),
        "{:?}",
        l.notes
    );
    let (_, nonlinear_plan) = common::optimal(&p);
    assert_eq!(
        method(&c, "mttp").motion,
        craneplan::analysis::motion::Motion::from_trajectory(&nonlinear_plan.trajectory)
    );
    // And without between_samples: asking for it changes the plan, not bang-bang.
    let mut between = linear.clone();
    between.planner.between_samples = true;
    let b = compared(&between);
    assert_eq!(
        method(&b, "bang-bang").motion,
        method(&l, "bang-bang").motion
    );
}

#[test]
fn cli_compare_of_a_nonlinear_problem_finishes_and_shows_the_labels() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::example_path("paper-simulation")).unwrap();
    let text =
        text.replace("sample_period = 0.02", "sample_period = 0.1") + "model = \"nonlinear\"\n";
    let file = dir.path().join("nonlinear.toml");
    std::fs::write(&file, text).unwrap();
    let run = common::craneplan(["compare".as_ref(), file.as_os_str()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    for label in ["minimum-time plan", "bang-bang", "ZV shaper", "ZVD shaper"] {
        assert!(run.stdout.contains(label), "{label}: {}", run.stdout);
    }
    assert!(
        run.stdout
            .contains("note: every method is measured on the small-angle model"),
        "{}",
        run.stdout
    );
}

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(12);
    ProptestConfig {
        cases,
        rng_seed: common::proptest_seed(),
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
            let mut limits = Limits::new(swing, v, a);
            limits.jerk = jerk;
            let mut p = Problem::new(Crane::new(l, 9.81), d, limits, t.min(quarter));
            p.planner.max_duration = Some(300.0);
            p
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mttp_is_never_slower_than_a_baseline_that_keeps_every_limit(p in rest_to_rest()) {
        let c = compared(&p);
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
