//! What the test files share: the example problems, the command-line runner, JSON reading,
//! and a checked optimal plan. Each test file uses what it needs (`mod common;`).

#![allow(dead_code)]

use assert_cmd::Command;
use craneplan::io::problem_file;
use craneplan::{Optimal, Plan, Problem};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The path of `examples/<name>.toml`.
pub fn example_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(format!("{name}.toml"))
}

/// The problem of `examples/<name>.toml`.
pub fn example(name: &str) -> Problem {
    problem_file::load(&example_path(name)).expect("the example loads")
}

/// The problem of `examples/<name>.toml` at the sample period `t` (s).
pub fn example_at(name: &str, t: f64) -> Problem {
    let mut p = example(name);
    p.planner.sample_period = t;
    p
}

/// The plan of `problem`, which must be optimal; returns it with its optimal part.
pub fn optimal(problem: &Problem) -> (Plan, Optimal) {
    let plan = craneplan::plan(problem).expect("a valid problem");
    let optimal = plan
        .optimal()
        .unwrap_or_else(|| panic!("not optimal: {:?}", plan.message()))
        .clone();
    (plan, optimal)
}

/// One run of the binary.
pub struct Run {
    /// Its exit code (`None` when killed).
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs `craneplan` with `args` (at most 120 s); asserts that it did not panic.
pub fn craneplan<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let out = Command::cargo_bin("craneplan")
        .expect("the craneplan binary is built")
        .args(args)
        .timeout(std::time::Duration::from_secs(120))
        .output()
        .expect("craneplan runs");
    let run = Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "craneplan panicked:\n{}",
        run.stderr
    );
    run
}

/// `text` as JSON, or a panic that shows it.
pub fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("invalid JSON ({e}):\n{text}"))
}
