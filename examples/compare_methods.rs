//! Compare methods: the minimum-time plan against bang-bang control and ZV/ZVD input
//! shaping on the paper's case, every figure measured on the motion in continuous time.
//!
//! Run: `cargo run --release --example compare_methods [FILE.toml]`
//! (default `examples/paper-simulation.toml`)

use craneplan::analysis::compare::compare;
use craneplan::io::problem_file;
use craneplan::PlanSettings;

fn main() -> Result<(), craneplan::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "examples/paper-simulation.toml".to_string());
    let problem = problem_file::load(path.as_ref())?;
    let comparison = compare(&problem, &PlanSettings::default())?;
    println!(
        "{:<18} {:>8} {:>10}  keeps every limit",
        "method", "time [s]", "max θ [°]"
    );
    for m in &comparison.methods {
        println!(
            "{:<18} {:>8.2} {:>10.3}  {}",
            m.label,
            m.metrics.arrival_time,
            m.metrics.max_swing.to_degrees(),
            if m.satisfies.all() { "yes" } else { "no" }
        );
    }
    for note in &comparison.notes {
        println!("note: {note}");
    }
    Ok(())
}
