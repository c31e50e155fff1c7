//! The runnable examples the README shows (`cargo run --release --example NAME`) run, say
//! what the planner answers, and print no negative zero. `cargo test` builds them beside the
//! test binaries; each runs from the repository root, where its default problem file is.

use std::path::PathBuf;
use std::process::Command;

/// Runs example `name` and returns its standard output; fails unless it exits 0.
fn run(name: &str) -> String {
    let deps = std::env::current_exe().unwrap();
    let binary: PathBuf = deps
        .parent()
        .and_then(|d| d.parent())
        .unwrap()
        .join("examples")
        .join(name);
    let out = Command::new(&binary)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", binary.display()));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{name}: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    let negative_zero = stdout.split_whitespace().find(|word| {
        let digits = word.trim_end_matches([',', ';', ')']);
        digits.starts_with('-') && digits[1..].chars().all(|c| c == '0' || c == '.')
    });
    assert_eq!(negative_zero, None, "{name}:\n{stdout}");
    stdout
}

#[test]
fn plan_move_plans_the_paper_move_with_its_certificate() {
    let out = run("plan_move");
    assert!(
        out.contains("arrives in 7.68 s (384 samples); 383 samples are proven too few"),
        "{out}"
    );
}

#[test]
fn read_trajectory_prints_set_points_to_the_target() {
    let out = run("read_trajectory");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .collect();
    assert!(rows.len() > 10, "{out}");
    assert_eq!(rows[0], [0.0; 5]);
    // Every tenth sample: the last row printed is within ten samples of the arrival.
    let last = rows.last().unwrap();
    assert!(last[1] > 9.9 && last[1] <= 10.0, "{out}");
    assert!(out.contains("jerk-limited plan: max |jerk|"), "{out}");
}

/// The words after `name` on the line that starts with it.
fn row<'a>(out: &'a str, name: &str) -> Vec<&'a str> {
    let line = out.lines().find(|l| l.starts_with(name));
    let line = line.unwrap_or_else(|| panic!("no {name}:\n{out}"));
    line[name.len()..].split_whitespace().collect()
}

#[test]
fn compare_methods_ranks_the_minimum_time_plan_first_of_those_that_keep_the_limits() {
    let out = run("compare_methods");
    assert_eq!(row(&out, "minimum-time plan"), ["7.68", "5.729", "yes"]);
    assert_eq!(row(&out, "bang-bang")[2], "no");
    assert_eq!(row(&out, "ZVD shaper"), ["9.20", "5.730", "yes"]);
}

#[test]
fn plan_two_axes_arrives_together_in_both_modes() {
    let out = run("plan_two_axes");
    assert!(
        out.contains("total    both axes arrive in 8.24 s (412 samples"),
        "{out}"
    );
    assert!(
        out.contains("per_axis both axes arrive in 8.08 s (404 samples"),
        "{out}"
    );
}
