//! End-to-end tests of the `craneplan` binary: exit codes (0 a plan, 1 no plan or a failed
//! operation, 2 invalid usage or input) and the messages on standard error, which must name
//! the file, the key, the value and the rule.
//!
//! Every test writes its problem file into its own temporary directory, built from [`BASE`]
//! with one change.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

/// A valid acceleration-model problem (the paper's simulation case at a coarse T = 0.1 s,
/// which plans in a few milliseconds). Line numbers below refer to this text.
const BASE: &str = "\
[crane]
rope_length = 1.2
gravity = 9.8

[target]
position = 10.0

[limits]
swing_angle = 0.1
velocity = 2.0
acceleration = 1.0

[planner]
sample_period = 0.1
";

/// The result of one run of the binary.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn craneplan<I, S>(args: I) -> Run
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

/// `text` with `from` replaced by `to`; `from` must occur exactly once.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1)
}

/// [`BASE`] with `from` replaced by `to`.
fn base_with(from: &str, to: &str) -> String {
    edit(BASE, from, to)
}

/// [`BASE`] with a `[start]` table holding `lines`.
fn base_with_start(lines: &str) -> String {
    base_with("[target]", &format!("[start]\n{lines}\n\n[target]"))
}

/// [`BASE`] with `line` appended to `[planner]`.
fn base_with_planner(line: &str) -> String {
    format!("{BASE}{line}\n")
}

/// Writes `text` to `problem.toml` in a new temporary directory.
fn problem_file(text: &str) -> (TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("problem.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// Plans `text` with the default (table) format.
fn plan_text(text: &str, extra: &[&str]) -> (TempDir, PathBuf, Run) {
    let (dir, path) = problem_file(text);
    let mut args = vec!["plan".as_ref(), path.as_os_str()];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    let run = craneplan(args);
    (dir, path, run)
}

/// Asserts that `text` is refused as invalid input (exit 2) with a message that starts with
/// the file name and contains every fragment; returns the message.
fn assert_invalid(text: &str, fragments: &[&str]) -> String {
    let (_dir, path, run) = plan_text(text, &[]);
    assert_eq!(
        run.code,
        Some(2),
        "expected exit 2 for invalid input\n--- file\n{text}--- stderr\n{}",
        run.stderr
    );
    assert!(run.stdout.is_empty(), "no output on stdout: {}", run.stdout);
    let prefix = format!("craneplan: {}: ", path.display());
    assert!(
        run.stderr.starts_with(&prefix),
        "message must name the file ({prefix:?}):\n{}",
        run.stderr
    );
    for f in fragments {
        assert!(
            run.stderr.contains(f),
            "message must contain {f:?}:\n{}",
            run.stderr
        );
    }
    assert_eq!(run.stderr.lines().count(), 1, "one line: {}", run.stderr);
    run.stderr
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("invalid JSON ({e}):\n{text}"))
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn assert_no_temporary(dir: &Path) {
    let names = names_in(dir);
    assert!(
        !names.iter().any(|n| n.starts_with(".craneplan-")),
        "a temporary file was left behind in {}: {names:?}",
        dir.display()
    );
}

/// The number after `marker` in `text`, up to the next space.
fn number_after(text: &str, marker: &str) -> f64 {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("{marker:?} not in {text:?}"))
        + marker.len();
    let word = text[at..].split(' ').next().unwrap();
    word.parse()
        .unwrap_or_else(|_| panic!("not a number after {marker:?}: {word:?}"))
}

// ---------------------------------------------------------------------------------------------
// A valid base, so that every refusal below is due to its one change.

#[test]
fn the_base_problem_plans() {
    let (_dir, _path, run) = plan_text(BASE, &[]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("minimum-time plan"), "{}", run.stdout);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
}

// ---------------------------------------------------------------------------------------------
// The file itself.

#[test]
fn a_missing_file_is_invalid_input_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no-such-problem.toml");
    let run = craneplan(["plan".as_ref(), path.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: {}: ", path.display())),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("cannot read the problem file"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("No such file"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
}

#[test]
fn a_directory_given_as_the_file_is_invalid_input_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let run = craneplan(["plan".as_ref(), dir.path().as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: {}: ", dir.path().display())),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("cannot read the problem file"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
}

#[test]
fn a_file_that_is_not_utf8_is_invalid_input() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("problem.toml");
    std::fs::write(&path, b"\xff\xfe[crane]\n").unwrap();
    let run = craneplan(["plan".as_ref(), path.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: {}: ", path.display())),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("UTF-8"), "{}", run.stderr);
}

// ---------------------------------------------------------------------------------------------
// TOML syntax.

#[test]
fn a_toml_syntax_error_gives_line_and_column() {
    assert_invalid(
        &base_with("gravity = 9.8", "gravity = = 9.8"),
        &["line 3, column 11: ", "TOML syntax"],
    );
    // An unterminated string on line 6.
    assert_invalid(
        &base_with("position = 10.0", "position = \"10.0"),
        &["line 6, column ", "TOML syntax"],
    );
    // A table header that never closes, on line 8.
    assert_invalid(
        &base_with("[limits]", "[limits"),
        &["line 8, column ", "TOML syntax"],
    );
}

#[test]
fn a_duplicate_key_names_the_key_and_its_line() {
    // The syntax error is located; it must also say which key is repeated.
    assert_invalid(
        &base_with("gravity = 9.8", "gravity = 9.8\ngravity = 9.7"),
        &["line 4, column ", "duplicate key", "gravity"],
    );
}

// ---------------------------------------------------------------------------------------------
// Schema: tables and keys.

#[test]
fn an_unknown_key_suggests_the_nearest_key() {
    assert_invalid(
        &base_with("rope_length", "rope_lenght"),
        &[
            "line 2, column 1: ",
            "unknown key crane.rope_lenght, did you mean crane.rope_length?",
        ],
    );
    assert_invalid(
        &base_with("sample_period", "sample_periode"),
        &["unknown key planner.sample_periode, did you mean planner.sample_period?"],
    );
    // Nothing close: the known keys are listed.
    assert_invalid(
        &base_with("gravity = 9.8", "gravity = 9.8\ncolour = 1"),
        &[
            "line 4, column 1: ",
            "unknown key crane.colour",
            "known: crane.rope_length, crane.gravity",
        ],
    );
}

#[test]
fn an_unknown_table_suggests_the_nearest_table() {
    assert_invalid(
        &base_with("[planner]", "[planer]"),
        &[
            "line 13, column 1: ",
            "unknown table [planer]",
            "did you mean planner?",
        ],
    );
    assert_invalid(
        &format!("{BASE}\n[output]\nformat = 1\n"),
        &[
            "unknown table [output]",
            "known: crane, start, target, limits, planner",
        ],
    );
}

#[test]
fn a_table_given_as_a_value_is_refused() {
    assert_invalid(
        &format!(
            "crane = 5\n{}",
            base_with("[crane]\nrope_length = 1.2\ngravity = 9.8\n", "")
        ),
        &["line 1, column 1: ", "crane must be a table ([crane])"],
    );
    assert_invalid(
        &format!(
            "target = 10.0\n{}",
            base_with("[target]\nposition = 10.0\n", "")
        ),
        &["line 1, column 1: ", "target must be a table ([target])"],
    );
}

#[test]
fn a_key_in_the_wrong_table_names_the_table_it_belongs_to() {
    assert_invalid(
        &base_with("gravity = 9.8", "gravity = 9.8\nsample_period = 0.1"),
        &[
            "line 4, column 1: ",
            "unknown key crane.sample_period",
            "sample_period is a key of [planner]",
        ],
    );
    assert_invalid(
        &base_with_planner("jerk = 2.0"),
        &["unknown key planner.jerk", "jerk is a key of [limits]"],
    );
}

#[test]
fn a_key_of_two_tables_in_the_wrong_table_names_both() {
    // `velocity` is a key of [start] and of [limits]; moved into [planner] it is most likely
    // the limit, so the hint must not point at [start] alone.
    assert_invalid(
        &base_with_planner("velocity = 2.0"),
        &[
            "line 15, column 1: ",
            "unknown key planner.velocity",
            "[start]",
            "[limits]",
        ],
    );
}

#[test]
fn a_key_at_the_top_level_names_the_table_it_belongs_to() {
    // `sample_period = 0.1` before any table is a key, not a table: the message must say where
    // it belongs rather than call it an unknown table.
    let msg = assert_invalid(
        &format!("sample_period = 0.1\n{BASE}"),
        &["line 1, column ", "sample_period", "[planner]"],
    );
    assert!(
        !msg.contains("unknown table [sample_period]"),
        "a top-level key is reported as an unknown table: {msg}"
    );
}

#[test]
fn a_missing_required_key_is_named_with_its_table_and_unit() {
    let cases = [
        (
            "rope_length = 1.2\n",
            "missing key crane.rope_length (m) in [crane]",
        ),
        (
            "position = 10.0\n",
            "missing key target.position (m) in [target]",
        ),
        (
            "swing_angle = 0.1\n",
            "missing key limits.swing_angle (rad) in [limits]",
        ),
        (
            "velocity = 2.0\n",
            "missing key limits.velocity (m/s) in [limits]",
        ),
        (
            "acceleration = 1.0\n",
            "missing key limits.acceleration (m/s^2) in [limits]",
        ),
        (
            "sample_period = 0.1\n",
            "missing key planner.sample_period (s) in [planner]",
        ),
    ];
    for (line, message) in cases {
        assert_invalid(&base_with(line, ""), &[message]);
    }
}

#[test]
fn a_missing_required_table_is_named() {
    let cases = [
        (
            "[crane]\nrope_length = 1.2\ngravity = 9.8\n",
            "missing table [crane]",
        ),
        ("[target]\nposition = 10.0\n", "missing table [target]"),
        (
            "[limits]\nswing_angle = 0.1\nvelocity = 2.0\nacceleration = 1.0\n",
            "missing table [limits]",
        ),
        (
            "[planner]\nsample_period = 0.1\n",
            "missing table [planner]",
        ),
    ];
    for (table, message) in cases {
        assert_invalid(&base_with(table, ""), &[message]);
    }
    assert_invalid("", &["missing table [crane]"]);
}

// ---------------------------------------------------------------------------------------------
// Kinds of values.

#[test]
fn a_string_where_a_number_belongs_is_refused() {
    assert_invalid(
        &base_with("gravity = 9.8", "gravity = \"9.8\""),
        &[
            "line 3, column 11: ",
            "crane.gravity = \"9.8\": must be a number (m/s^2), not a string",
        ],
    );
    assert_invalid(
        &base_with("position = 10.0", "position = true"),
        &["target.position = true: must be a number (m)"],
    );
    assert_invalid(
        &base_with("velocity = 2.0", "velocity = [2.0]"),
        &["limits.velocity = [2.0]: must be a number (m/s)"],
    );
}

#[test]
fn a_number_where_a_bool_belongs_is_refused() {
    assert_invalid(
        &base_with_planner("no_overshoot = 1"),
        &[
            "line 15, column 16: ",
            "planner.no_overshoot = 1: must be true or false",
        ],
    );
    assert_invalid(
        &base_with_planner("no_overshoot = \"yes\""),
        &["planner.no_overshoot = \"yes\": must be true or false, not a string"],
    );
}

#[test]
fn an_integer_too_large_names_the_key_and_value() {
    // TOML integers are 64-bit; a larger one must be reported against its key, like any
    // other bad value, not as a bare serde message.
    assert_invalid(
        &base_with("position = 10.0", "position = 99999999999999999999"),
        &["line 6", "target.position", "99999999999999999999"],
    );
}

// ---------------------------------------------------------------------------------------------
// Ranges.

#[test]
fn non_finite_values_are_refused() {
    let cases = [
        ("rope_length = 1.2", "crane.rope_length", "nan", "(m)"),
        ("gravity = 9.8", "crane.gravity", "inf", "(m/s^2)"),
        ("position = 10.0", "target.position", "-inf", "(m)"),
        ("swing_angle = 0.1", "limits.swing_angle", "+inf", "(rad)"),
        ("velocity = 2.0", "limits.velocity", "inf", "(m/s)"),
        (
            "acceleration = 1.0",
            "limits.acceleration",
            "nan",
            "(m/s^2)",
        ),
        ("sample_period = 0.1", "planner.sample_period", "nan", "(s)"),
    ];
    for (line, key, value, unit) in cases {
        let short = key.split('.').nth(1).unwrap();
        let msg = assert_invalid(
            &base_with(line, &format!("{short} = {value}")),
            &["must be a finite number", unit],
        );
        // NaN and +inf may be shown in Rust's spelling; the key and value must be there.
        let shown = value.trim_start_matches('+');
        assert!(
            msg.to_lowercase().contains(&format!("{key} = {shown}")),
            "message must name {key} = {value}: {msg}"
        );
    }
    for (line, key) in [
        ("swing_rate = inf", "start.swing_rate"),
        ("position = nan", "start.position"),
    ] {
        let msg = assert_invalid(
            &base_with_start(line),
            &["line 6: ", key, "must be a finite number"],
        );
        assert!(
            msg.to_lowercase()
                .contains(line.split(" = ").nth(1).unwrap()),
            "{msg}"
        );
    }
    assert_invalid(
        &base_with_planner("max_duration = inf"),
        &[
            "line 15: ",
            "planner.max_duration = inf: must be a finite number (s)",
        ],
    );
}

#[test]
fn out_of_range_values_are_refused_with_key_value_and_rule() {
    let cases = [
        (
            "rope_length = 1.2",
            "rope_length = 0",
            "line 2: crane.rope_length = 0: must be > 0 (m)",
        ),
        (
            "rope_length = 1.2",
            "rope_length = -1.2",
            "line 2: crane.rope_length = -1.2: must be > 0 (m)",
        ),
        (
            "gravity = 9.8",
            "gravity = 0",
            "line 3: crane.gravity = 0: must be > 0 (m/s^2)",
        ),
        (
            "gravity = 9.8",
            "gravity = -9.8",
            "line 3: crane.gravity = -9.8: must be > 0 (m/s^2)",
        ),
        (
            "swing_angle = 0.1",
            "swing_angle = 0",
            "line 9: limits.swing_angle = 0: must be > 0 (rad)",
        ),
        (
            "swing_angle = 0.1",
            "swing_angle = -0.1",
            "line 9: limits.swing_angle = -0.1: must be > 0 (rad)",
        ),
        (
            "swing_angle = 0.1",
            "swing_angle = 1.6",
            "line 9: limits.swing_angle = 1.6: must be < pi/2 rad",
        ),
        (
            "velocity = 2.0",
            "velocity = 0",
            "line 10: limits.velocity = 0: must be > 0 (m/s)",
        ),
        (
            "velocity = 2.0",
            "velocity = -2",
            "line 10: limits.velocity = -2: must be > 0 (m/s)",
        ),
        (
            "acceleration = 1.0",
            "acceleration = 0",
            "line 11: limits.acceleration = 0: must be > 0 (m/s^2)",
        ),
        (
            "acceleration = 1.0",
            "acceleration = -1",
            "line 11: limits.acceleration = -1: must be > 0 (m/s^2)",
        ),
        (
            "acceleration = 1.0",
            "acceleration = 1.0\njerk = 0",
            "line 12: limits.jerk = 0: must be > 0 (m/s^3)",
        ),
        (
            "acceleration = 1.0",
            "acceleration = 1.0\njerk = -2",
            "line 12: limits.jerk = -2: must be > 0 (m/s^3)",
        ),
        (
            "sample_period = 0.1",
            "sample_period = 0",
            "line 14: planner.sample_period = 0: must be > 0 (s)",
        ),
        (
            "sample_period = 0.1",
            "sample_period = -0.1",
            "line 14: planner.sample_period = -0.1: must be > 0 (s)",
        ),
        (
            "sample_period = 0.1",
            "sample_period = 0.1\nmax_duration = 0",
            "line 15: planner.max_duration = 0: must be > 0 (s)",
        ),
        (
            "sample_period = 0.1",
            "sample_period = 0.1\nmax_duration = -5",
            "line 15: planner.max_duration = -5: must be > 0 (s)",
        ),
        (
            "sample_period = 0.1",
            "sample_period = 0.1\nmax_duration = 0.05",
            "line 15: planner.max_duration = 0.05: must be at least one sample period (0.1 s)",
        ),
    ];
    for (from, to, message) in cases {
        assert_invalid(&base_with(from, to), &[message]);
    }
}

// ---------------------------------------------------------------------------------------------
// The start state.

#[test]
fn a_start_velocity_above_the_limit_is_refused() {
    assert_invalid(
        &base_with_start("velocity = 2.5"),
        &[
            "line 6: start.velocity = 2.5: ",
            "limits.velocity = 2",
            "|start.velocity| must be <= 2 (m/s)",
        ],
    );
    assert_invalid(
        &base_with_start("velocity = -2.5"),
        &[
            "start.velocity = -2.5: ",
            "|start.velocity| must be <= 2 (m/s)",
        ],
    );
}

#[test]
fn a_start_swing_angle_above_the_limit_is_refused() {
    assert_invalid(
        &base_with_start("swing_angle = 0.2"),
        &[
            "line 6: start.swing_angle = 0.2: ",
            "limits.swing_angle = 0.1",
            "|start.swing_angle| must be <= 0.1 (rad)",
        ],
    );
    assert_invalid(
        &base_with_start("swing_angle = -0.15"),
        &["start.swing_angle = -0.15: ", "must be <= 0.1 (rad)"],
    );
}

#[test]
fn a_start_acceleration_needs_a_jerk_limit() {
    assert_invalid(
        &base_with_start("acceleration = 0.5"),
        &[
            "line 6: start.acceleration = 0.5: ",
            "must be 0 unless limits.jerk is set",
            "(m/s^2)",
        ],
    );
    // With a jerk limit it must still lie within limits.acceleration ...
    let jerk = base_with("acceleration = 1.0", "acceleration = 1.0\njerk = 2.0");
    assert_invalid(
        &edit(&jerk, "[target]", "[start]\nacceleration = 1.5\n\n[target]"),
        &[
            "line 6: start.acceleration = 1.5: ",
            "limits.acceleration = 1",
            "|start.acceleration| must be <= 1 (m/s^2)",
        ],
    );
    // ... and then it plans.
    let (_dir, _path, run) = plan_text(
        &edit(&jerk, "[target]", "[start]\nacceleration = 0.5\n\n[target]"),
        &[],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("jerk model"), "{}", run.stdout);
}

// ---------------------------------------------------------------------------------------------
// Sampling.

#[test]
fn a_sample_period_above_a_quarter_of_the_pendulum_period_is_refused() {
    // 2 pi sqrt(1.2 / 9.8) = 2.19866 s, a quarter of it 0.54966 s.
    assert_invalid(
        &base_with("sample_period = 0.1", "sample_period = 0.6"),
        &[
            "line 14: planner.sample_period = 0.6: ",
            "quarter of the pendulum period 2 pi sqrt(l/g) = 2.1987 s",
        ],
    );
    // Just inside the rule it plans.
    let (_dir, _path, run) = plan_text(
        &base_with("sample_period = 0.1", "sample_period = 0.5496"),
        &[],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn the_coarsest_sample_period_shown_is_itself_accepted() {
    // The message states the coarsest period allowed; a value it allows must not be refused.
    let (_dir, _path, run) = plan_text(
        &base_with("sample_period = 0.1", "sample_period = 0.5497"),
        &[],
    );
    if run.code == Some(2) {
        let bound = number_after(&run.stderr, "i.e. <= ");
        assert!(
            bound < 0.5497,
            "0.5497 s is refused, yet the message says the period may be <= {bound} s:\n{}",
            run.stderr
        );
    } else {
        assert_eq!(run.code, Some(0), "{}", run.stderr);
    }
}

#[test]
fn a_horizon_beyond_the_maximum_is_refused() {
    // MAX_HORIZON_SAMPLES = 200000: 600 s (the default cap) at 1 ms is 600000 samples.
    assert_invalid(
        &base_with("sample_period = 0.1", "sample_period = 0.001"),
        &[
            "line 14: planner.sample_period = 0.001: ",
            "planner.max_duration = 600 s",
            "600000 samples, more than the 200000 allowed",
        ],
    );
    assert_invalid(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 2001",
        ),
        &[
            "planner.sample_period = 0.01: ",
            "planner.max_duration = 2001 s",
            "200100 samples, more than the 200000 allowed",
        ],
    );
    // Exactly at the maximum it plans.
    let (_dir, _path, run) = plan_text(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 2000",
        ),
        &[],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn a_horizon_refusal_reports_a_count_above_the_maximum() {
    // 2000.004 s at 0.01 s: max_duration / T = 200000.4, and the horizon searched is
    // floor(...) = 200000. Either it is accepted, or the count given exceeds the maximum.
    let (_dir, _path, run) = plan_text(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 2000.004",
        ),
        &[],
    );
    if run.code == Some(2) {
        let count = number_after(&run.stderr, "the horizon reaches ");
        assert!(
            count > 200000.0,
            "refused for a horizon of {count} samples, which is not more than the 200000 \
             allowed:\n{}",
            run.stderr
        );
    } else {
        assert_eq!(run.code, Some(0), "{}", run.stderr);
    }
}

// ---------------------------------------------------------------------------------------------
// Command-line usage.

#[test]
fn an_unknown_format_is_a_usage_error() {
    let (dir, path) = problem_file(BASE);
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "xml".as_ref(),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("'xml'"), "{}", run.stderr);
    assert!(run.stderr.contains("--format"), "{}", run.stderr);
    assert!(run.stderr.contains("table, json, csv"), "{}", run.stderr);
    assert!(run.stdout.is_empty());
    assert_eq!(names_in(dir.path()), ["problem.toml"]);
}

#[test]
fn a_missing_argument_is_a_usage_error() {
    let run = craneplan(["plan"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("<FILE>"), "{}", run.stderr);

    let run = craneplan(Vec::<&str>::new());
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("Usage"), "{}", run.stderr);

    let (_dir, path) = problem_file(BASE);
    let run = craneplan(["plan".as_ref(), path.as_os_str(), "--output".as_ref()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("--output"), "{}", run.stderr);

    let run = craneplan(["plan".as_ref(), path.as_os_str(), "extra".as_ref()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("'extra'"), "{}", run.stderr);

    let run = craneplan(["frobnicate"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
}

// ---------------------------------------------------------------------------------------------
// No plan.

#[test]
fn no_plan_within_max_duration_exits_1_and_says_why() {
    // The rigid-body bound alone is 7 s.
    let (_dir, path, run) = plan_text(&base_with_planner("max_duration = 5"), &[]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: {}: ", path.display())),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("planner.max_duration = 5 s"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("no plan"), "{}", run.stderr);

    // The bound allows 7.6 s, the swing limit does not (N* = 77 at 0.1 s).
    let (_dir, _path, run) = plan_text(&base_with_planner("max_duration = 7.6"), &[]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains("planner.max_duration = 7.6 s"),
        "{}",
        run.stderr
    );
    // csv has nothing to print either.
    let (_dir, _path, run) =
        plan_text(&base_with_planner("max_duration = 5"), &["--format", "csv"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("max_duration"), "{}", run.stderr);
}

#[test]
fn no_plan_in_json_is_an_infeasible_document() {
    for cap in ["5", "7.6"] {
        let (_dir, _path, run) = plan_text(
            &base_with_planner(&format!("max_duration = {cap}")),
            &["--format", "json"],
        );
        assert_eq!(run.code, Some(1), "{}", run.stderr);
        assert!(run.stderr.contains("max_duration"), "{}", run.stderr);
        let doc = json(&run.stdout);
        assert_eq!(doc["status"], "infeasible", "{doc}");
        assert_eq!(doc["model"], "acceleration");
        assert_eq!(doc["sample_period"], 0.1);
        assert!(doc["lp_solves"].is_u64(), "{doc}");
        assert!(doc["solve_time_ms"].is_f64(), "{doc}");
        let message = doc["message"].as_str().expect("a message");
        assert!(
            message.contains(&format!("planner.max_duration = {cap} s")),
            "{message}"
        );
        assert!(doc.get("trajectory").is_none(), "{doc}");
        assert!(doc.get("arrival_time").is_none(), "{doc}");
    }
}

#[test]
fn no_plan_in_json_is_written_to_the_output_file() {
    let (dir, path) = problem_file(&base_with_planner("max_duration = 5"));
    let out = dir.path().join("plan.json");
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    let doc = json(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(doc["status"], "infeasible");
    assert_no_temporary(dir.path());
}

// ---------------------------------------------------------------------------------------------
// --output.

#[test]
fn output_into_a_missing_directory_fails_naming_the_file() {
    let (dir, path) = problem_file(BASE);
    let out = dir.path().join("no").join("such").join("plan.json");
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: cannot write {}: ", out.display())),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert!(!out.exists());
    assert!(!dir.path().join("no").exists());
    assert_eq!(names_in(dir.path()), ["problem.toml"]);
}

#[test]
fn output_onto_a_directory_fails_naming_it_and_leaves_nothing() {
    let (dir, path) = problem_file(BASE);
    let out = dir.path().join("sub");
    std::fs::create_dir(&out).unwrap();
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("craneplan: cannot write {}: ", out.display())),
        "{}",
        run.stderr
    );
    assert!(out.is_dir());
    assert!(names_in(&out).is_empty());
    assert_eq!(names_in(dir.path()), ["problem.toml", "sub"]);
}

#[test]
fn output_writes_the_whole_file_and_no_temporary() {
    let (dir, path) = problem_file(BASE);
    let printed = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(printed.code, Some(0), "{}", printed.stderr);

    let out = dir.path().join("plan.csv");
    // An existing file is replaced whole.
    std::fs::write(
        &out,
        "old contents, much longer than nothing\n".repeat(1000),
    )
    .unwrap();
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.is_empty(), "nothing on stdout: {}", run.stdout);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), printed.stdout);
    assert_eq!(names_in(dir.path()), ["plan.csv", "problem.toml"]);
    assert_no_temporary(dir.path());

    // JSON too.
    let out = dir.path().join("plan.json");
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(doc["status"], "optimal");
    assert_no_temporary(dir.path());
}

#[cfg(unix)]
#[test]
fn output_file_permissions_follow_the_umask() {
    // The output is an ordinary file: it must get the permissions any new file gets (the
    // umask applied to 0666), like one the test creates itself, not a private 0600.
    use std::os::unix::fs::PermissionsExt;
    let (dir, path) = problem_file(BASE);
    let reference = dir.path().join("reference.txt");
    std::fs::write(&reference, "x").unwrap();
    let out = dir.path().join("plan.txt");
    let run = craneplan([
        "plan".as_ref(),
        path.as_os_str(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(
        format!("{:o}", mode(&out)),
        format!("{:o}", mode(&reference)),
        "--output file mode differs from a newly created file's"
    );
}

// ---------------------------------------------------------------------------------------------
// The examples in all three formats.

fn plan_example_json(name: &str) -> Value {
    let run = craneplan([
        "plan".as_ref(),
        example(name).as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{name}: {}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    json(&run.stdout)
}

/// Checks the interface fields and the trajectory columns of an optimal plan.
fn check_optimal(doc: &Value, model: &str, samples: u64, columns: &[&str]) {
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["model"], model);
    assert_eq!(doc["sample_period"], 0.02);
    assert_eq!(doc["samples"], samples, "N* (documented in the example)");
    let arrival = doc["arrival_time"].as_f64().expect("arrival_time");
    assert!((arrival - samples as f64 * 0.02).abs() < 1e-9, "{arrival}");
    assert_eq!(doc["infeasible_samples"], samples - 1);
    assert!(doc["lp_solves"].as_u64().expect("lp_solves") >= 1);
    assert!(doc["solve_time_ms"].as_f64().expect("solve_time_ms") >= 0.0);
    assert!(doc.get("message").is_none(), "{}", doc["message"]);
    let tr = doc["trajectory"].as_object().expect("trajectory");
    let mut keys: Vec<&str> = tr.keys().map(String::as_str).collect();
    keys.sort();
    let mut expected = columns.to_vec();
    expected.sort();
    assert_eq!(keys, expected);
    for c in columns {
        let col = tr[*c].as_array().unwrap();
        assert_eq!(col.len() as u64, samples + 1, "column {c}");
        assert!(col.iter().all(Value::is_f64), "column {c} holds numbers");
    }
    let t = tr["t"].as_array().unwrap();
    assert_eq!(t[0], 0.0);
    assert!((t.last().unwrap().as_f64().unwrap() - arrival).abs() < 1e-9);
    // The held input's last entry is 0.
    let input = if model == "jerk" { "jerk" } else { "a" };
    assert_eq!(tr[input].as_array().unwrap().last().unwrap(), 0.0);
    // It arrives at the target.
    let x = tr["x"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .as_f64()
        .unwrap();
    assert!((x - 10.0).abs() <= 1e-6, "{x}");
}

#[test]
fn the_paper_example_plans_in_json() {
    let doc = plan_example_json("paper-simulation.toml");
    check_optimal(
        &doc,
        "acceleration",
        384,
        &["t", "x", "v", "theta", "omega", "a"],
    );
}

#[test]
fn the_paper_jerk_example_plans_in_json() {
    let doc = plan_example_json("paper-simulation-jerk.toml");
    check_optimal(
        &doc,
        "jerk",
        410,
        &["t", "x", "v", "theta", "omega", "a", "jerk"],
    );
    // In the jerk model the acceleration is a state: it too ends at rest.
    let a = doc["trajectory"]["a"].as_array().unwrap();
    assert!(a.last().unwrap().as_f64().unwrap().abs() <= 1e-6);
}

#[test]
fn the_paper_example_plans_in_csv() {
    let run = craneplan([
        "plan".as_ref(),
        example("paper-simulation.toml").as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(lines.next(), Some("t,x,v,theta,omega,a"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 384 + 1, "N* + 1 data rows");
    assert!(rows.iter().all(|r| r.len() == 6));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[384][0] - 7.68).abs() < 1e-9);
    assert_eq!(rows[384][5], 0.0);
    assert!(run.stdout.ends_with('\n'));
}

#[test]
fn the_paper_jerk_example_plans_in_csv() {
    let run = craneplan([
        "plan".as_ref(),
        example("paper-simulation-jerk.toml").as_os_str(),
        "--format".as_ref(),
        "csv".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(lines.next(), Some("t,x,v,theta,omega,a,jerk"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 410 + 1);
    assert!(rows.last().unwrap().ends_with(",0"));
}

#[test]
fn the_paper_example_plans_as_a_table() {
    let run = craneplan([
        "plan".as_ref(),
        example("paper-simulation.toml").as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert!(
        run.stdout
            .contains("minimum-time plan (acceleration model)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout
            .contains("arrival time      7.6800 s  (384 samples of 0.02 s)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout
            .contains("certificate       383 samples infeasible"),
        "{}",
        run.stdout
    );
}
