//! Whole-plan time (search, every LP, verification) on the paper's cases, the fast path
//! against the straightforward one (Clarabel on every LP, plain bisection) in the same run.
//! Also the double pendulum against the single pendulum of the same rope, and hoisting
//! against the same move on a fixed rope.
//! Run: `cargo bench --bench plan` (`-- double-pendulum` or `-- hoisting` for that group alone).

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

criterion_group! {
    name = benches;
    // No HTML plots: criterion draws them with plotters, whose text here is the embedded font
    // that only craneplan's plot module registers.
    config = Criterion::default().without_plots();
    targets = paper_cases, double_pendulum, hoisting
}
criterion_main!(benches);
