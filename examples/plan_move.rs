//! Plan a move from code: the paper's simulation case, built without a file.
//!
//! Run: `cargo run --release --example plan_move`

use craneplan::problem::{Crane, Limits, Problem};
use craneplan::Outcome;

fn main() -> Result<(), craneplan::Error> {
    // A 1.2 m rope, 10 m to go, |θ| ≤ 0.1 rad, |v| ≤ 2 m/s, |a| ≤ 1 m/s², sampled every 20 ms.
    let problem = Problem::new(Crane::new(1.2, 9.8), 10.0, Limits::new(0.1, 2.0, 1.0), 0.02);
    let plan = craneplan::plan(&problem)?;
    match &plan.outcome {
        Outcome::Optimal(optimal) => {
            let cert = &optimal.certificate;
            println!(
                "arrives in {} s ({} samples); {} samples are proven too few",
                plan.arrival_time().unwrap_or_default(),
                cert.samples,
                cert.infeasible_samples.unwrap_or_default()
            );
            println!(
                "max swing {:.5} rad, max velocity {:.4} m/s, {} LPs in {:.1} ms",
                optimal.verification.max_swing,
                optimal.verification.max_velocity,
                plan.stats.lp_solves,
                plan.stats.solve_time.as_secs_f64() * 1e3
            );
        }
        _ => println!("no plan: {}", plan.message().unwrap_or_default()),
    }
    Ok(())
}
