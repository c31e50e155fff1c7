//! One replan of the paper's simulation case (T = 0.02 s, N* = 384), warm-started by the plan
//! it replaces and its certificate, against a cold plan from the same state and a plan told
//! only the remaining horizon (`hint-only`: no plan or certificate moved on), in the same run: from the
//! state the old plan predicted 10 samples in, and from that state with the swing pushed
//! 0.005 rad off.
//! Run: `cargo bench --bench replan`.

#[path = "../tests/common/mod.rs"]
mod common;

use craneplan::planner::replan::{Measured, Replanner};
use craneplan::{plan_with, PlanSettings, Problem};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::time::Duration;

/// A replanner that has planned `problem` and handed out 10 samples, and the state of the
/// plan there.
fn ten_samples_in(problem: &Problem) -> (Replanner, Measured) {
    let mut r = Replanner::new(problem, &PlanSettings::default()).expect("valid");
    r.replan(&Measured::default());
    for _ in 0..9 {
        r.follow();
    }
    let tr = r.plan().expect("a plan").clone();
    let k = r.progress();
    let there = Measured::at_sample(&tr, k);
    (r, there)
}

fn replan(c: &mut Criterion) {
    let mut group = c.benchmark_group("replan");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let problem = common::example("paper-simulation");
    let (replanner, there) = ten_samples_in(&problem);
    let pushed = Measured {
        swing_angle: there.swing_angle + 0.005,
        ..there
    };
    for (name, state) in [("on-plan", there), ("pushed", pushed)] {
        group.bench_function(format!("paper-simulation/{name}/warm"), |b| {
            b.iter_batched(
                || replanner.clone(),
                |mut r| r.replan(&state),
                BatchSize::SmallInput,
            )
        });
        let mut cold = problem.clone();
        cold.start.position = state.position;
        cold.start.velocity = state.velocity;
        cold.start.swing_angle = state.swing_angle;
        cold.start.swing_rate = state.swing_rate;
        group.bench_function(format!("paper-simulation/{name}/cold"), |b| {
            b.iter(|| plan_with(&cold, &PlanSettings::default()).expect("valid"))
        });
        // The search told only the remaining horizon, which it decides first with the one
        // below, with no plan or certificate to try.
        let mut hinted = PlanSettings::default();
        let remaining = replanner.plan().expect("a plan").samples() - replanner.progress();
        hinted.horizon_hint = Some(remaining);
        group.bench_function(format!("paper-simulation/{name}/hint-only"), |b| {
            b.iter(|| plan_with(&cold, &hinted).expect("valid"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = replan
}
criterion_main!(benches);
