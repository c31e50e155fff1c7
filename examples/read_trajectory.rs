//! Read a plan's trajectory: load a problem file, plan it, and print the set-points a drive
//! would follow, every tenth sample.
//!
//! Run: `cargo run --release --example read_trajectory [FILE.toml]`
//! (default `examples/paper-simulation-jerk.toml`)

use craneplan::io::problem_file;
use craneplan::numbers::fixed;

fn main() -> Result<(), craneplan::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "examples/paper-simulation-jerk.toml".to_string());
    let problem = problem_file::load(path.as_ref())?;
    let plan = craneplan::plan(&problem)?;
    let Some(tr) = plan.trajectory() else {
        println!("no plan: {}", plan.message().unwrap_or_default());
        return Ok(());
    };
    println!(
        "{:>7} {:>9} {:>8} {:>10} {:>9}",
        "t [s]", "x [m]", "v [m/s]", "θ [rad]", "a [m/s²]"
    );
    for k in (0..tr.t.len()).step_by(10) {
        println!(
            "{:>7} {:>9} {:>8} {:>10} {:>9}",
            fixed(tr.t[k], 2),
            fixed(tr.x[k], 4),
            fixed(tr.v[k], 4),
            fixed(tr.theta[k], 5),
            fixed(tr.a[k], 4)
        );
    }
    if let Some(jerk) = &tr.jerk {
        let peak = jerk.iter().fold(0.0f64, |m, j| m.max(j.abs()));
        println!("jerk-limited plan: max |jerk| {} m/s³", fixed(peak, 4));
    }
    Ok(())
}
