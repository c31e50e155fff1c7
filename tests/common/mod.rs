//! What the test files share: the example problems, the command-line runner, JSON reading,
//! and a checked optimal plan. Each test file uses what it needs (`mod common;`).

#![allow(dead_code)]

use assert_cmd::Command;
use craneplan::io::problem_file;
use craneplan::{Optimal, Plan, Problem};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Every `*.rs` file under the crate's `src/`, for the tests that read the source as text.
pub fn source_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
    files.sort();
    files
}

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

/// One classical RK4 step of `y' = f(t, y)` from `(t, y)` over `h`: the tests' own
/// integrator, sharing nothing with the planner's.
pub fn rk4_step<const N: usize>(
    f: impl Fn(f64, [f64; N]) -> [f64; N],
    t: f64,
    y: [f64; N],
    h: f64,
) -> [f64; N] {
    let add = |y: [f64; N], d: [f64; N], c: f64| std::array::from_fn(|i| y[i] + c * d[i]);
    let k1 = f(t, y);
    let k2 = f(t + h / 2.0, add(y, k1, h / 2.0));
    let k3 = f(t + h / 2.0, add(y, k2, h / 2.0));
    let k4 = f(t + h, add(y, k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// `problem` (which must be valid) planned on both methods, which must both find a plan with
/// the same `N*`; for property tests.
pub fn on_both_methods(
    problem: &Problem,
) -> Result<(Optimal, Optimal), proptest::test_runner::TestCaseError> {
    use craneplan::{plan_by, Method, Status};
    use proptest::{prop_assert, prop_assert_eq};
    prop_assert!(problem.validate().is_ok(), "{:?}", problem.validate());
    let fast = plan_by(problem, Method::Fast).unwrap();
    let reference = plan_by(problem, Method::Reference).unwrap();
    prop_assert_eq!(fast.status(), Status::Optimal, "{:?}", fast.message());
    prop_assert_eq!(
        reference.status(),
        Status::Optimal,
        "{:?}",
        reference.message()
    );
    let (f, r) = (fast.optimal().unwrap(), reference.optimal().unwrap());
    prop_assert_eq!(f.certificate.samples, r.certificate.samples);
    Ok((f.clone(), r.clone()))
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

/// `craneplan evaluate PROBLEM --trajectory RECORDING --format json`: its exit code and its
/// report.
pub fn evaluate_json(
    problem: &std::path::Path,
    recording: &std::path::Path,
) -> (Option<i32>, Value) {
    let run = craneplan([
        "evaluate".as_ref(),
        problem.as_os_str(),
        "--trajectory".as_ref(),
        recording.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ] as [&std::ffi::OsStr; 6]);
    (run.code, json(&run.stdout))
}

/// The seed of every property test's random cases: the same cases on every run, so CI is
/// reproducible; `PROPTEST_RNG_SEED=<n>` explores others.
pub fn proptest_seed() -> proptest::test_runner::RngSeed {
    match std::env::var("PROPTEST_RNG_SEED") {
        Ok(_) => proptest::test_runner::Config::default().rng_seed,
        Err(_) => proptest::test_runner::RngSeed::Fixed(20_261_217),
    }
}
