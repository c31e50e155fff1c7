//! Whole-plan time (search, every LP, verification) on the paper's cases, the fast path
//! against the straightforward one (Clarabel on every LP, plain bisection) in the same run.
//! Also the double pendulum against the single pendulum of the same rope, and hoisting
//! against the same move on a fixed rope, and robust plans (`[robust]`) against the nominal
//! plan, with the exchange method's own lengths and with 5 and 9 model lengths given; and the
//! two-axis diagonal (`examples/two-axis-diagonal.toml`) in each mode, the total swing on
//! both methods (the secant on the cone program's margins against gallop and bisection).
//! Run: `cargo bench --bench plan` (`-- double-pendulum`, `-- hoisting`, `-- robust` or
//! `-- two-axes` for that group alone).

#[path = "../tests/common/mod.rs"]
mod common;

use craneplan::{plan_by, Method};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn paper_cases(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for name in ["paper-simulation", "paper-simulation-jerk"] {
        for t in [0.1, 0.02, 0.01, 0.005] {
            let problem = common::example_at(name, t);
            for method in [Method::Fast, Method::Reference] {
                let id = format!("{name}/T={t}/{}", method.name());
                group.bench_function(id, |b| b.iter(|| plan_by(&problem, method).expect("valid")));
            }
        }
    }
    group.finish();
}

/// The double pendulum (`examples/double-pendulum.toml`) against the same move on one rope of
/// the hook's length (the budget: within 2x), both on the fast path.
fn double_pendulum(c: &mut Criterion) {
    let mut group = c.benchmark_group("double-pendulum");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let double = common::example("double-pendulum");
    let mut single = double.clone();
    single.crane = craneplan::problem::Crane::new(double.crane.rope_length, double.crane.gravity);
    for (name, problem) in [("double", &double), ("single", &single)] {
        group.bench_function(name, |b| {
            b.iter(|| plan_by(problem, Method::Fast).expect("valid"))
        });
    }
    group.finish();
}

/// The lift during the paper's move (`examples/hoisting-lift.toml`) against the same move on
/// a fixed rope of the starting length (the budget: within 2x), both on the fast path.
fn hoisting(c: &mut Criterion) {
    let mut group = c.benchmark_group("hoisting");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let lift = common::example("hoisting-lift");
    let mut fixed = lift.clone();
    fixed.hoist.clear();
    for (name, problem) in [("lift", &lift), ("fixed", &fixed)] {
        group.bench_function(name, |b| {
            b.iter(|| plan_by(problem, Method::Fast).expect("valid"))
        });
    }
    group.finish();
}

/// The robust example (`examples/robust-rope.toml`, the whole plan: the exchange method, the
/// proof, the lower bound's search and the nominal plan for the sensitivity curve) against
/// the nominal plan of the same move, and with `m` model lengths given evenly across the
/// range (the exchange then starts from them), all on the fast path.
fn robust(c: &mut Criterion) {
    let mut group = c.benchmark_group("robust");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let robust = common::example("robust-rope");
    let mut nominal = robust.clone();
    nominal.robust = None;
    let mut problems = vec![
        ("nominal".to_string(), nominal),
        ("exchange".to_string(), robust.clone()),
    ];
    for m in [5, 9] {
        let mut given = robust.clone();
        let range = given.robust.as_mut().expect("robust");
        let (lo, hi) = (range.rope_length_min, range.rope_length_max);
        range.model_lengths = (0..m - 1)
            .map(|i| lo + (hi - lo) * i as f64 / (m - 2) as f64)
            .collect();
        problems.push((format!("given-{m}"), given));
    }
    for (name, problem) in &problems {
        group.bench_function(name.as_str(), |b| {
            b.iter(|| plan_by(problem, Method::Fast).expect("valid"))
        });
    }
    group.finish();
}

/// The two-axis diagonal: the total swing on both methods, and per-axis limits and the
/// straight path on the fast one (`craneplan::plan_two_axes`).
fn two_axes(c: &mut Criterion) {
    use craneplan::io::problem_file::{load_axes, Axes};
    use craneplan::problem::{PathShape, SwingLimit};
    use craneplan::{plan_two_axes, PlanSettings};
    let mut group = c.benchmark_group("two-axes");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let Ok(Axes::Two(diagonal)) = load_axes(&common::example_path("two-axis-diagonal")) else {
        panic!("the diagonal example has two axes");
    };
    let cases = [
        ("total", SwingLimit::Total, PathShape::Free, Method::Fast),
        (
            "total",
            SwingLimit::Total,
            PathShape::Free,
            Method::Reference,
        ),
        (
            "per_axis",
            SwingLimit::PerAxis,
            PathShape::Free,
            Method::Fast,
        ),
        (
            "straight",
            SwingLimit::Total,
            PathShape::Straight,
            Method::Fast,
        ),
    ];
    for (name, swing_limit, path, method) in cases {
        let mut problem = (*diagonal).clone();
        problem.swing_limit = swing_limit;
        problem.path = path;
        let settings = PlanSettings::with_method(method);
        group.bench_function(format!("{name}/{}", method.name()), |b| {
            b.iter(|| plan_two_axes(&problem, &settings).expect("valid"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion draws them with plotters, whose text here is the embedded font
    // that only craneplan's plot module registers.
    config = Criterion::default().without_plots();
    targets = paper_cases, double_pendulum, hoisting, robust, two_axes
}
criterion_main!(benches);
