//! One replan of the paper's simulation case (T = 0.02 s, N* = 384), warm-started by the plan
//! it replaces and its certificate, against a cold plan from the same state and a plan told
//! only the remaining horizon (`hint-only`: no plan or certificate moved on), in the same run: from the
//! state the old plan predicted 10 samples in, and from that state with the swing pushed
//! 0.005 rad off.
//!
//! With hoisting (`examples/hoisting-lift-travel-lower.toml`, 10 samples in, on the plan, the
//! rope moving): the replan, and the search it makes from the plan's remaining inputs on the
//! rope's stage maps taken from the replanner's (`maps-moved-on`) against the same search
//! discretizing the rope again (`maps-rebuilt`), in the same run.
//! Run: `cargo bench --bench replan`.

#[path = "../tests/common/mod.rs"]
mod common;

use craneplan::crane::hoisting::StageMaps;
use craneplan::planner::lp::warm_start::WarmStart;
use craneplan::planner::plan::plan_warm;
use craneplan::planner::replan::{Measured, Replanner};
use craneplan::problem::HoistClock;
use craneplan::{plan_with, PlanSettings, Problem};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::time::Duration;

/// A replanner that has planned `problem` and handed out 10 samples, and the state of the
/// plan there.
fn ten_samples_in(problem: &Problem) -> (Replanner, Measured) {
    let mut r = Replanner::new(problem, &PlanSettings::default()).expect("valid");
    let profile = problem.rope_profile();
    let rope = |k: usize| {
        let t = k as f64 * problem.planner.sample_period;
        problem.hoists().then(|| profile.length(t))
    };
    r.replan(&Measured {
        rope_length: rope(0),
        ..Measured::default()
    });
    for _ in 0..9 {
        r.follow();
    }
    let tr = r.plan().expect("a plan").clone();
    let k = r.progress();
    let there = Measured {
        rope_length: rope(k),
        ..Measured::at_sample(&tr, k)
    };
    (r, there)
}

/// The hoisting case (module docs).
fn hoisting(c: &mut Criterion) {
    let mut group = c.benchmark_group("replan");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let problem = common::example("hoisting-lift-travel-lower");
    let (replanner, there) = ten_samples_in(&problem);
    group.bench_function("hoisting-lift-travel-lower/on-plan/warm", |b| {
        b.iter_batched(
            || replanner.clone(),
            |mut r| r.replan(&there),
            BatchSize::SmallInput,
        )
    });
    // The replan's problem: the measured state, on the hoist moves' clock k T later.
    let k = replanner.progress();
    let plan = replanner.plan().expect("a plan");
    let t = k as f64 * problem.planner.sample_period;
    let mut now = problem.clone();
    now.start.position = there.position;
    now.start.velocity = there.velocity;
    now.start.swing_angle = there.swing_angle;
    now.start.swing_rate = there.swing_rate;
    now.crane.rope_length = problem.rope_profile().length(t);
    now.hoist_clock = Some(HoistClock {
        initial_length: problem.crane.rope_length,
        time: t,
    });
    let inputs: Vec<f64> = (k..plan.samples()).map(|i| plan.a[i]).collect();
    let mut settings = PlanSettings::default();
    settings.horizon_hint = Some(inputs.len());
    let maps = StageMaps::of(&problem);
    let warm = |stages: Option<StageMaps>| WarmStart {
        inputs: inputs.clone(),
        multipliers: None,
        stages,
    };
    let moved = warm(Some(maps.from_sample(k)));
    let rebuilt = warm(None);
    let samples = |warm: &WarmStart| {
        let plan = plan_warm(&now, &settings, warm).expect("valid");
        plan.optimal().map(|o| o.certificate.samples)
    };
    assert_eq!(samples(&moved), samples(&rebuilt));
    assert!(samples(&moved).is_some());
    for (name, warm) in [("maps-moved-on", &moved), ("maps-rebuilt", &rebuilt)] {
        group.bench_function(format!("hoisting-lift-travel-lower/on-plan/{name}"), |b| {
            b.iter(|| plan_warm(&now, &settings, warm).expect("valid"))
        });
    }
    group.finish();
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
    targets = replan, hoisting
}
criterion_main!(benches);
