//! Plan a two-axis move from code: the bridge 10 m and the trolley 6 m at once, the rope's
//! total swing within 0.1 rad, then the same move with each component limited on its own.
//!
//! Run: `cargo run --release --example plan_two_axes`

use craneplan::problem::{Crane, Limits, Problem, SwingLimit, TwoAxisProblem};
use craneplan::{plan_two_axes, PlanSettings};

fn main() -> Result<(), craneplan::Error> {
    // One crane (a 1.2 m rope, sampled every 20 ms), a drive per axis.
    let axis = |target: f64, velocity: f64, acceleration: f64| {
        let limits = Limits::new(0.1, velocity, acceleration);
        Problem::new(Crane::new(1.2, 9.8), target, limits, 0.02)
    };
    let mut problem = TwoAxisProblem::new(axis(10.0, 2.0, 1.0), axis(6.0, 1.0, 0.5));
    for swing_limit in [SwingLimit::Total, SwingLimit::PerAxis] {
        problem.swing_limit = swing_limit;
        let plan = plan_two_axes(&problem, &PlanSettings::default())?;
        match plan.optimal() {
            Some(optimal) => println!(
                "{:<8} both axes arrive in {} s ({} samples; each alone {} and {}), largest \
                 total swing {:.4} rad",
                swing_limit.name(),
                plan.arrival_time().unwrap_or_default(),
                optimal.samples,
                optimal.axes[0].alone_samples,
                optimal.axes[1].alone_samples,
                optimal.max_total_swing
            ),
            None => println!("no plan: {}", plan.message().unwrap_or_default()),
        }
    }
    Ok(())
}
