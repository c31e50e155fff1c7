//! End-to-end tests of the `craneplan` binary: exit codes (0 a plan, 1 no plan or a failed
//! operation, 2 invalid usage or input) and the messages on standard error, which must name
//! the file, the key, the value and the rule.
//!
//! Every test writes its problem file into its own temporary directory, built from [`BASE`]
//! with one change.

mod common;

use common::{craneplan, example_path, json, Run};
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
    refused("plan", text, &[], fragments)
}

/// Asserts that `craneplan <command> FILE <extra>` refuses `text` as invalid input (exit 2)
/// with one line on standard error that starts with the file name and contains every
/// fragment, and nothing on standard output; returns the message. With `--verbose` among
/// `extra`, the one line also shows that nothing was planned (planning prints its steps).
fn refused(command: &str, text: &str, extra: &[&str], fragments: &[&str]) -> String {
    let (_dir, path) = problem_file(text);
    let mut args = vec![command.as_ref(), path.as_os_str()];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    let run = craneplan(args);
    let shown = if text.len() > 2000 {
        format!("({} bytes)", text.len())
    } else {
        text.to_string()
    };
    assert_eq!(
        run.code,
        Some(2),
        "expected exit 2 for invalid input\n--- file\n{shown}--- stderr\n{}",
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
            "missing key target.position (m) or target.velocity (m/s) in [target]",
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
        // The value is shown as the file writes it (`+inf`, not Rust's `inf`).
        assert_invalid(
            &base_with(line, &format!("{short} = {value}")),
            &[&format!("{key} = {value}: must be a finite number {unit}")],
        );
    }
    for (line, key) in [
        ("swing_rate = inf", "start.swing_rate"),
        ("position = nan", "start.position"),
    ] {
        let value = line.split(" = ").nth(1).unwrap();
        assert_invalid(
            &base_with_start(line),
            &[&format!(
                "line 6: {key} = {value}: must be a finite number ("
            )],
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
            "line 15: planner.max_duration = 0.05: must be at least one sample period \
             (planner.sample_period = 0.1 s)",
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
            "quarter of the pendulum period 2 pi sqrt(l/g) = 2.199 s",
            "of crane.rope_length = 1.2 m and crane.gravity = 9.8 m/s^2, i.e. <= 0.5496 s",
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
    // MAX_HORIZON_SAMPLES = 50000: 600 s at 1 ms is 600000 samples. The refusal names the
    // key that sets the horizon, planner.max_duration, on its line.
    assert_invalid(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.001\nmax_duration = 600",
        ),
        &[
            "line 15: planner.max_duration = 600: ",
            "with planner.sample_period = 0.001 s",
            "600000 samples, more than the 50000 allowed",
            "lower planner.max_duration to at most 50 s",
        ],
    );
    assert_invalid(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 501",
        ),
        &[
            "line 15: planner.max_duration = 501: ",
            "with planner.sample_period = 0.01 s",
            "50100 samples, more than the 50000 allowed",
        ],
    );
    // Exactly at the maximum it plans.
    let (_dir, _path, run) = plan_text(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 500",
        ),
        &[],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn the_default_max_duration_shrinks_to_the_horizon_cap() {
    // Without planner.max_duration, 1 ms sampling searches min(600 s, 50000 T) = 50 s: not
    // refused, and the paper's 7.68 s plan is found (7680 samples).
    let (_dir, _path, run) = plan_text(
        &base_with("sample_period = 0.1", "sample_period = 0.001"),
        &["--format", "json"],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["samples"], 7680);
    assert_eq!(doc["arrival_time"], 7.68);
}

#[test]
fn a_horizon_refusal_reports_a_count_above_the_maximum() {
    // 500.004 s at 0.01 s: max_duration / T = 50000.4, and the horizon searched is
    // floor(...) = 50000. Either it is accepted, or the count given exceeds the maximum.
    let (_dir, _path, run) = plan_text(
        &base_with(
            "sample_period = 0.1",
            "sample_period = 0.01\nmax_duration = 500.004",
        ),
        &[],
    );
    if run.code == Some(2) {
        let count = number_after(&run.stderr, "the horizon reaches ");
        assert!(
            count > 50000.0,
            "refused for a horizon of {count} samples, which is not more than the 50000 \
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
        assert_eq!(doc["craneplan_version"], env!("CARGO_PKG_VERSION"));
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
        let cap: f64 = cap.parse().unwrap();
        assert_eq!(doc["no_plan"]["max_duration"], cap, "{doc}");
        assert_eq!(
            doc["no_plan"]["max_samples"],
            (cap * 10.0).round() as u64,
            "{doc}"
        );
        assert!(doc["no_plan"]["evidence"].is_object(), "{doc}");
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
        example_path(name).as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{name}: {}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    json(&run.stdout)
}

/// `k / per_second` (s), the double nearest to the decimal (sample `k` of a grid of
/// `1 / per_second` s).
fn grid(k: u64, per_second: u64) -> f64 {
    k as f64 / per_second as f64
}

/// Checks the interface fields and the trajectory columns of an optimal plan.
fn check_optimal(doc: &Value, model: &str, samples: u64, columns: &[&str]) {
    assert_eq!(doc["craneplan_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["model"], model);
    assert_eq!(doc["swing_model"], "linear");
    assert_eq!(doc["method"], "fast");
    assert_eq!(doc["sample_period"], 0.02);
    assert_eq!(doc["samples"], samples, "N* (documented in the example)");
    let arrival = doc["arrival_time"].as_f64().expect("arrival_time");
    // Grid times are the decimals people write: N* T is 7.68, not 7.680000000000001.
    assert_eq!(arrival, grid(samples, 50), "{arrival}");
    assert_eq!(doc["infeasible_samples"], samples - 1);
    let lp_solves = doc["lp_solves"].as_u64().expect("lp_solves");
    assert!(lp_solves >= 1);
    assert!(doc["fallback_solves"].as_u64().expect("fallback_solves") <= lp_solves);
    let solves = doc["solves"].as_array().expect("solves");
    assert_eq!(solves.len() as u64, lp_solves, "one entry per LP solved");
    for s in solves {
        assert!(s["samples"].is_u64(), "{s}");
        assert!(s["backend"].is_string(), "{s}");
        assert!(s["feasible"].is_boolean() || s["feasible"].is_null(), "{s}");
    }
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
    for (k, tk) in t.iter().enumerate() {
        assert_eq!(tk.as_f64().unwrap(), grid(k as u64, 50), "t[{k}]");
    }
    assert_eq!(t.last().unwrap().as_f64().unwrap(), arrival);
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
    let doc = plan_example_json("paper-simulation");
    check_optimal(
        &doc,
        "acceleration",
        384,
        &["t", "x", "v", "theta", "omega", "a"],
    );
}

#[test]
fn the_paper_jerk_example_plans_in_json() {
    let doc = plan_example_json("paper-simulation-jerk");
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
        example_path("paper-simulation").as_os_str(),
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
    assert_eq!(rows[384][0], 7.68);
    assert_eq!(rows[384][5], 0.0);
    assert!(run.stdout.ends_with('\n'));
}

#[test]
fn the_paper_jerk_example_plans_in_csv() {
    let run = craneplan([
        "plan".as_ref(),
        example_path("paper-simulation-jerk").as_os_str(),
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
        example_path("paper-simulation").as_os_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert!(
        run.stdout
            .contains("minimum-time plan (acceleration model, linear pendulum)"),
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
    assert!(
        run.stdout
            .contains("(structured-ipm, secant search, fast method)"),
        "{}",
        run.stdout
    );
}

// ---------------------------------------------------------------------------------------------
// The range rule: every number finite and at most 1e6 in magnitude, positive ones at least
// 1e-6, checked against the file before anything is planned.

/// `path` as text (temporary paths are UTF-8).
fn text_of(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// [`BASE`] with `lines` as an extra table at its end.
fn base_with_table(lines: &str) -> String {
    format!("{BASE}\n{lines}\n")
}

#[test]
fn every_value_out_of_the_documented_range_is_refused_before_planning() {
    // (the file, the message fragment naming line, key, value as written, rule and unit).
    let cases = [
        (
            base_with("position = 10.0", "position = 5e6"),
            "line 6: target.position = 5e6: must be at most 1e6 in magnitude (m)",
        ),
        (
            base_with("rope_length = 1.2", "rope_length = 1e7"),
            "line 2: crane.rope_length = 1e7: must be at most 1e6 in magnitude (m)",
        ),
        (
            base_with("velocity = 2.0", "velocity = 1e300"),
            "line 10: limits.velocity = 1e300: must be at most 1e6 in magnitude (m/s)",
        ),
        (
            base_with("acceleration = 1.0", "acceleration = 1.0\njerk = 1e-7"),
            "line 12: limits.jerk = 1e-7: must be at least 1e-6 (m/s^3)",
        ),
        (
            base_with("swing_angle = 0.1", "swing_angle = 5e-7"),
            "line 9: limits.swing_angle = 5e-7: must be at least 1e-6 (rad)",
        ),
        (
            base_with("sample_period = 0.1", "sample_period = 1e-7"),
            "line 14: planner.sample_period = 1e-7: must be at least 1e-6 (s)",
        ),
        (
            base_with_start("position = -2e6"),
            "line 6: start.position = -2e6: must be at most 1e6 in magnitude (m)",
        ),
        (
            base_with("gravity = 9.8", "gravity = 9.8\ntrolley_mass = 2e6"),
            "line 4: crane.trolley_mass = 2e6: must be at most 1e6 in magnitude (kg)",
        ),
        (
            base_with_table("[controller]\nkp = 1e-7\nkd = 289.0"),
            "line 17: controller.kp = 1e-7: must be at least 1e-6 (N/m)",
        ),
        (
            base_with_table("[disturbance]\nkind = \"impulse\"\ntime = 2.0\nforce = 1e7"),
            "line 19: disturbance.force = 1e7: must be at most 1e6 in magnitude (N)",
        ),
    ];
    for (text, message) in &cases {
        // --verbose prints every planning step: the one line of the refusal shows that
        // nothing was planned.
        let msg = refused("plan", text, &["--verbose"], &[message]);
        assert!(!msg.contains("N = "), "planned before refusing: {msg}");
    }
    // simulate, which reads the controller and the disturbance, refuses them the same way.
    for (text, message) in &cases[8..] {
        refused(
            "simulate",
            text,
            &["--controller", "pd", "--verbose"],
            &[message],
        );
    }
}

#[test]
fn values_at_the_edges_of_the_range_are_accepted() {
    // 1e6 m in magnitude is allowed: the file is valid, there is just no plan within the
    // default 600 s (exit 1, not 2).
    let (_dir, _path, run) = plan_text(&base_with("position = 10.0", "position = -1e6"), &[]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("no plan arrives within planner.max_duration"),
        "{}",
        run.stderr
    );
    // 1e-6 is the least positive value allowed.
    let (_dir, _path, run) = plan_text(
        &base_with("acceleration = 1.0", "acceleration = 1.0\njerk = 1e-6"),
        &[],
    );
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(!run.stderr.contains("limits.jerk = "), "{}", run.stderr);
}

#[test]
fn a_float_that_overflows_is_refused_naming_its_key() {
    for (from, to, message) in [
        (
            "position = 10.0",
            "position = 1e309",
            "line 6: target.position = 1e309: the number overflows",
        ),
        (
            "position = 10.0",
            "position = -1e309",
            "line 6: target.position = -1e309: the number overflows",
        ),
        (
            "gravity = 9.8",
            "gravity = 1e400",
            "line 3: crane.gravity = 1e400: the number overflows",
        ),
    ] {
        refused(
            "plan",
            &base_with(from, to),
            &["--verbose"],
            &[message, "at most 1e6 in magnitude ("],
        );
    }
}

#[test]
fn an_over_long_value_gives_a_short_message_that_says_how_long_it_was() {
    const LENGTH: usize = 10 * 1024 * 1024;
    // A string of 10 MiB, quotes included, where a number belongs ...
    let string = format!("\"{}\"", "a".repeat(LENGTH - 2));
    // ... and a float of 10 MiB of digits, which overflows.
    let float = format!("1{}.0", "0".repeat(LENGTH - 3));
    for (value, rule) in [
        (string, "must be a number (m), not a string"),
        (float, "the number overflows"),
    ] {
        assert_eq!(value.len(), LENGTH);
        let msg = refused(
            "plan",
            &base_with("position = 10.0", &format!("position = {value}")),
            &[],
            &[
                "line 6",
                "target.position = ",
                &format!("({LENGTH} characters)"),
                rule,
            ],
        );
        assert!(msg.len() < 500, "{} bytes: {msg}", msg.len());
    }
}

#[test]
fn a_rope_length_below_the_minimum_is_refused_naming_it() {
    assert_invalid(
        &base_with("rope_length = 1.2", "rope_length = 1e-7"),
        &["line 2: crane.rope_length = 1e-7: must be at least 1e-6 (m)"],
    );
}

#[test]
fn a_tiny_rope_names_the_sample_period_and_the_rope_with_a_bound_that_is_not_zero() {
    let tiny = base_with("rope_length = 1.2", "rope_length = 1e-6");
    let msg = assert_invalid(
        &tiny,
        &[
            "line 14: planner.sample_period = 0.1: ",
            "2 pi sqrt(l/g) = 0.002007 s",
            "crane.rope_length = 1e-6 m",
            "crane.gravity = 9.8 m/s^2",
        ],
    );
    let bound = number_after(&msg, "i.e. <= ");
    assert!(bound > 0.0 && bound < 0.1, "bound {bound}: {msg}");
    // The bound shown is itself accepted (a 1 mm move plans at it).
    let at_bound = edit(
        &edit(&tiny, "position = 10.0", "position = 0.001"),
        "sample_period = 0.1",
        &format!("sample_period = {bound}"),
    );
    let (_dir, _path, run) = plan_text(&at_bound, &[]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn a_move_that_starts_at_the_target_plans_no_samples() {
    // Starting at rest at the target (5 m), the plan is empty: N* = 0.
    let text = base_with_start("position = 5.0");
    let (_dir, _path, run) = plan_text(
        &edit(&text, "position = 10.0", "position = 5.0"),
        &["--format", "json"],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["samples"], 0, "{doc}");
    assert_eq!(doc["arrival_time"], 0.0, "{doc}");
}

#[test]
fn a_move_of_zero_length_at_the_origin_plans_no_samples() {
    let (_dir, _path, run) = plan_text(
        &base_with("position = 10.0", "position = 0.0"),
        &["--format", "json"],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["samples"], 0, "{doc}");
}

// ---------------------------------------------------------------------------------------------
// Where --output goes.

#[test]
fn output_dash_writes_the_report_to_standard_output() {
    let (_dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let printed = craneplan(["plan", file, "--format", "csv"]);
    assert_eq!(printed.code, Some(0), "{}", printed.stderr);
    let run = craneplan(["plan", file, "--format", "csv", "--output", "-"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert_eq!(run.stdout, printed.stdout);
    // The same for a command with another report.
    let run = craneplan(["compare", file, "--format", "json", "--output", "-"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(json(&run.stdout)["methods"][0]["name"], "mttp");
    // No file named `-` was made where the tests run.
    assert!(!Path::new("-").exists());
}

/// Runs `craneplan args` with its standard output on `stdout`; returns the exit code and
/// standard error.
fn craneplan_onto(stdout: std::fs::File, args: &[&str]) -> (Option<i32>, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_craneplan"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(stdout)
        .output()
        .expect("craneplan runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !stderr.contains("panicked"),
        "craneplan panicked:\n{stderr}"
    );
    (out.status.code(), stderr)
}

#[cfg(unix)]
fn assert_char_device(path: &str) {
    use std::os::unix::fs::FileTypeExt;
    let kind = std::fs::symlink_metadata(path).unwrap().file_type();
    assert!(!kind.is_file(), "{path} became a regular file");
    assert!(
        kind.is_char_device(),
        "{path} is no longer a character device"
    );
}

#[cfg(unix)]
#[test]
fn output_to_dev_stdout_is_written_through_and_stays_a_character_device() {
    // The process's standard output is /dev/null, a character device: /dev/stdout leads
    // there, and writing must go through it, not replace it.
    let (_dir, path) = problem_file(BASE);
    for command in ["plan", "compare", "simulate"] {
        let null = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/null")
            .unwrap();
        let (code, stderr) =
            craneplan_onto(null, &[command, text_of(&path), "--output", "/dev/stdout"]);
        assert_eq!(code, Some(0), "{command}: {stderr}");
        assert!(stderr.is_empty(), "{command}: {stderr}");
        assert_char_device("/dev/null");
    }
}

#[cfg(unix)]
#[test]
fn output_to_a_special_file_writes_through_and_leaves_it_special() {
    let (dir, path) = problem_file(BASE);
    for command in ["plan", "compare", "simulate"] {
        let run = craneplan([command, text_of(&path), "--output", "/dev/null"]);
        assert_eq!(run.code, Some(0), "{command}: {}", run.stderr);
        assert!(run.stdout.is_empty(), "{command}: {}", run.stdout);
        assert!(run.stderr.is_empty(), "{command}: {}", run.stderr);
        assert_char_device("/dev/null");
    }
    assert_eq!(names_in(dir.path()), ["problem.toml"]);
}

#[cfg(unix)]
#[test]
fn output_to_dev_stdout_reaches_a_pipe() {
    let (_dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let printed = craneplan(["plan", file, "--format", "csv"]);
    // The runner's standard output is a pipe.
    let run = craneplan(["plan", file, "--format", "csv", "--output", "/dev/stdout"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert_eq!(run.stdout, printed.stdout);
}

#[cfg(unix)]
#[test]
fn output_to_dev_stdout_appends_to_a_file_opened_for_appending() {
    let (dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let printed = craneplan(["plan", file, "--format", "csv"]);
    let log = dir.path().join("log.txt");
    std::fs::write(&log, "earlier output\n").unwrap();
    let appending = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let (code, stderr) = craneplan_onto(
        appending,
        &["plan", file, "--format", "csv", "--output", "/dev/stdout"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(
        text.starts_with("earlier output\n"),
        "what was in the file is gone; it starts {:?}",
        text.lines().next()
    );
    assert_eq!(text, format!("earlier output\n{}", printed.stdout));
}

#[cfg(unix)]
#[test]
fn output_through_a_symlink_writes_its_target_and_keeps_the_link() {
    let (dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let printed = craneplan(["plan", file, "--format", "csv"]);
    let real = dir.path().join("real");
    std::fs::create_dir(&real).unwrap();
    std::fs::write(real.join("plan.csv"), "old\n").unwrap();
    let link = dir.path().join("plan.csv");
    // A relative link, resolved from the link's directory.
    std::os::unix::fs::symlink("real/plan.csv", &link).unwrap();
    let run = craneplan(["plan", file, "--format", "csv", "--output", text_of(&link)]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    let kind = std::fs::symlink_metadata(&link).unwrap().file_type();
    assert!(kind.is_symlink(), "the link was replaced");
    assert_eq!(
        std::fs::read_link(&link).unwrap(),
        Path::new("real/plan.csv")
    );
    assert_eq!(
        std::fs::read_to_string(real.join("plan.csv")).unwrap(),
        printed.stdout
    );
    assert_eq!(names_in(&real), ["plan.csv"]);
    assert_no_temporary(dir.path());
    // A link to a file not there yet creates the file.
    let dangling = dir.path().join("new.csv");
    std::os::unix::fs::symlink("real/new.csv", &dangling).unwrap();
    let run = craneplan([
        "plan",
        file,
        "--format",
        "csv",
        "--output",
        text_of(&dangling),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(std::fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_to_string(real.join("new.csv")).unwrap(),
        printed.stdout
    );
}

#[cfg(unix)]
#[test]
fn replacing_an_output_file_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let (dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let printed = craneplan(["plan", file, "--format", "csv"]);
    for mode in [0o640, 0o604] {
        let out = dir.path().join(format!("plan-{mode:o}.csv"));
        std::fs::write(&out, "old contents\n").unwrap();
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(mode)).unwrap();
        let run = craneplan(["plan", file, "--format", "csv", "--output", text_of(&out)]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        assert_eq!(std::fs::read_to_string(&out).unwrap(), printed.stdout);
        let now = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(format!("{now:o}"), format!("{mode:o}"));
    }
    assert_no_temporary(dir.path());
}

#[test]
fn the_same_path_for_plot_and_output_is_refused_naming_both() {
    let (dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let svg = dir.path().join("x.svg");
    let same_file = dir.path().join(".").join("x.svg");
    for (command, plot) in [("plan", &svg), ("compare", &svg), ("plan", &same_file)] {
        let run = craneplan([
            command,
            file,
            "--plot",
            text_of(plot),
            "--output",
            text_of(&svg),
            "--verbose",
        ]);
        assert_eq!(run.code, Some(2), "{command}: {}", run.stderr);
        assert!(run.stdout.is_empty(), "{}", run.stdout);
        for fragment in ["--plot", "--output", "x.svg", "names the same file"] {
            assert!(
                run.stderr.contains(fragment),
                "{fragment:?} not in {}",
                run.stderr
            );
        }
        assert_eq!(run.stderr.lines().count(), 1, "planned: {}", run.stderr);
        assert_eq!(names_in(dir.path()), ["problem.toml"]);
    }
}

// ---------------------------------------------------------------------------------------------
// compare, evaluate and simulate.

#[test]
fn compare_trajectories_creates_a_missing_directory_and_writes_every_method() {
    let (dir, path) = problem_file(BASE);
    let set = dir.path().join("new").join("sub").join("runs");
    let run = craneplan(["compare", text_of(&path), "--trajectories", text_of(&set)]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(
        names_in(&set),
        ["bang-bang.csv", "mttp.csv", "zv.csv", "zvd.csv"]
    );
    let rows: Vec<usize> = names_in(&set)
        .iter()
        .map(|name| {
            let text = std::fs::read_to_string(set.join(name)).unwrap();
            assert!(text.starts_with("t,x,v,theta,omega,a\n"), "{name}");
            text.lines().count()
        })
        .collect();
    // On the plan's time grid, all to the same end.
    assert!(rows.iter().all(|r| *r == rows[0] && *r > 2), "{rows:?}");
}

/// Writes the plan of `problem` as CSV next to it (`plan --format csv --output`).
fn plan_csv_beside(problem: &Path) -> PathBuf {
    let csv = problem.with_file_name("own.csv");
    let run = craneplan([
        "plan",
        text_of(problem),
        "--format",
        "csv",
        "--output",
        text_of(&csv),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    csv
}

#[test]
fn evaluate_passes_the_plans_own_csv_and_exits_0() {
    let (_dir, path) = problem_file(BASE);
    let csv = plan_csv_beside(&path);
    let args = ["evaluate", text_of(&path), "--trajectory", text_of(&csv)];
    let run = craneplan(args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout
            .contains("verdict           passed: arrives and keeps every limit"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("violations        none"),
        "{}",
        run.stdout
    );
    let run = craneplan([&args[..], &["--format", "json"]].concat());
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["passed"], true, "{doc}");
    assert_eq!(doc["violations"], Value::Array(vec![]), "{doc}");
    assert_eq!(doc["arrival_time"], 7.7, "{doc}");
    assert_eq!(doc["minimum_time"], 7.7, "{doc}");
    // Its plot's title names both files, the arrival and the minimum time, and the verdict.
    let svg = path.with_file_name("run.svg");
    let run = craneplan([&args[..], &["--plot", text_of(&svg)]].concat());
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let title = format!(
        "{} against {}: arrives at 7.7 s (minimum 7.7 s), passed",
        text_of(&csv),
        text_of(&path)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains(&title), "no title {title:?}");
    // `--output` writes the report the command prints, and prints nothing.
    let printed = craneplan([&args[..], &["--format", "json"]].concat()).stdout;
    let report = path.with_file_name("evaluation.json");
    let run = craneplan(
        [
            &args[..],
            &["--format", "json", "--output", text_of(&report)],
        ]
        .concat(),
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(run.stdout, "");
    let written = std::fs::read_to_string(&report).unwrap();
    let without_time = |doc: &str| {
        let mut doc = json(doc);
        doc.as_object_mut().unwrap().remove("solve_time_ms");
        doc
    };
    assert_eq!(without_time(&written), without_time(&printed));
}

#[test]
fn evaluate_fails_a_recording_that_breaks_a_limit_and_exits_1() {
    let (dir, path) = problem_file(BASE);
    let run = craneplan([
        "compare",
        text_of(&path),
        "--trajectories",
        text_of(dir.path()),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let bang_bang = dir.path().join("bang-bang.csv");
    let args = [
        "evaluate",
        text_of(&path),
        "--trajectory",
        text_of(&bang_bang),
    ];
    let run = craneplan(args);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    for fragment in [
        "verdict           failed",
        "violation         swing ",
        "(limit 5.7296 deg, ",
        "violation         velocity ",
        "(limit 2 m/s, ",
    ] {
        assert!(
            run.stdout.contains(fragment),
            "{fragment:?} not in {}",
            run.stdout
        );
    }
    let run = craneplan([&args[..], &["--format", "json"]].concat());
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["passed"], false, "{doc}");
    let broken: Vec<&str> = doc["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["limit"].as_str().unwrap())
        .collect();
    assert_eq!(broken, ["swing", "velocity"], "{doc}");
    assert!(doc["max_swing"].as_f64().unwrap() > 0.1, "{doc}");
}

#[test]
fn simulate_open_loop_on_the_paper_case_swings_past_the_limit_and_exits_1() {
    // The plan keeps 0.1 rad on the linear model; on the nonlinear crane it swings to
    // 0.10024 rad.
    let file = example_path("paper-simulation");
    let run = craneplan(["simulate".as_ref(), file.as_os_str()]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    for fragment in [
        "simulation of the plan (nonlinear pendulum, eq. 1)",
        "verdict           failed: breaks the swing limit",
        "= 0.100240 rad  (limit 5.7296 deg)",
    ] {
        assert!(
            run.stdout.contains(fragment),
            "{fragment:?} not in {}",
            run.stdout
        );
    }
    let run = craneplan([
        "simulate".as_ref(),
        file.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["passed"], false);
    assert_eq!(doc["controller"], "open-loop");
    assert_eq!(doc["limits_kept"]["swing"], false);
    assert_eq!(doc["limits_kept"]["velocity"], true);
    let swing = doc["max_swing"].as_f64().unwrap();
    assert!((swing - 0.10024).abs() < 5e-6, "{swing}");
}

#[test]
fn simulate_with_pd_control_on_the_experiment_keeps_every_limit_and_exits_0() {
    let file = example_path("paper-experiment");
    let args = [
        "simulate".as_ref(),
        file.as_os_str(),
        "--controller".as_ref(),
        "pd".as_ref(),
    ];
    let run = craneplan(args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout
            .contains("verdict           passed: keeps every limit and arrives"),
        "{}",
        run.stdout
    );
    let run = craneplan([&args[..], &["--format".as_ref(), "json".as_ref()]].concat());
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let doc = json(&run.stdout);
    assert_eq!(doc["passed"], true, "{}", run.stdout);
    assert_eq!(doc["controller"], "pd");
    for limit in ["swing", "velocity", "acceleration"] {
        assert_eq!(doc["limits_kept"][limit], true, "{limit}");
    }
    assert!(doc["arrival_time"].is_f64());
}

#[test]
fn compare_and_simulate_write_csv() {
    let (_dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let run = craneplan(["compare", file, "--format", "csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("name,arrival_time,"), "{header}");
    let columns = header.split(',').count();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let names: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(names, ["mttp", "bang-bang", "zv", "zvd"]);
    assert!(rows.iter().all(|r| r.len() == columns));
    assert_eq!(rows[0][1], "7.7");

    let run = craneplan(["simulate", file, "--format", "csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(lines.next(), Some("t,x,v,theta,omega,a,x_ref"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert!(
        rows.len() > 77,
        "the run and its settling: {} rows",
        rows.len()
    );
    assert!(rows.iter().all(|r| r.len() == 7));
    assert_eq!(rows[0][0], 0.0);
    let last = rows.last().unwrap();
    assert!(
        (last[1] - 10.0).abs() < 1e-3 && (last[6] - 10.0).abs() < 1e-9,
        "{last:?}"
    );
}

/// Each command on `problem`, `evaluate` judging the recording `csv`.
fn every_command<'a>(problem: &'a str, csv: &'a str) -> [Vec<&'a str>; 4] {
    [
        vec!["plan", problem],
        vec!["compare", problem],
        vec!["evaluate", problem, "--trajectory", csv],
        vec!["simulate", problem],
    ]
}

#[test]
fn every_command_accepts_the_reference_method() {
    let (_dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let csv = plan_csv_beside(&path);
    for command in every_command(file, text_of(&csv)) {
        let run =
            craneplan([&command[..], &["--method", "reference", "--format", "json"]].concat());
        assert_eq!(run.code, Some(0), "{command:?}: {}", run.stderr);
        let doc = json(&run.stdout);
        if command[0] == "plan" {
            assert_eq!(doc["method"], "reference");
            assert_eq!(doc["lp_backend"], "clarabel");
            assert_eq!(doc["search"], "bisection");
        }
        let run = craneplan([&command[..], &["--method", "fastest"]].concat());
        assert_eq!(run.code, Some(2), "{command:?}: {}", run.stderr);
        assert!(run.stderr.contains("'fastest'"), "{}", run.stderr);
    }
    // The reference path finds the same minimum time.
    let run = craneplan(["compare", file, "--method", "reference", "--format", "json"]);
    assert_eq!(json(&run.stdout)["methods"][0]["arrival_time"], 7.7);
    let run = craneplan([
        "evaluate",
        file,
        "--trajectory",
        text_of(&csv),
        "--method",
        "reference",
        "--format",
        "json",
    ]);
    assert_eq!(json(&run.stdout)["minimum_time"], 7.7);
}

// ---------------------------------------------------------------------------------------------
// What the command line shows.

#[test]
fn plan_help_ends_with_the_problem_file_reference() {
    let run = craneplan(["plan", "--help"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let help = &run.stdout;
    let reference = help
        .find("The problem file (TOML")
        .unwrap_or_else(|| panic!("no problem-file reference in:\n{help}"));
    assert!(
        reference > help.find("--output").unwrap(),
        "after the options"
    );
    for fragment in [
        "[crane]\nrope_length = 1.2 ",
        "[start]",
        "[limits]",
        "jerk = 2.0 ",
        "sample_period = 0.02 ",
        "[controller]",
        "[disturbance]",
        "kind = \"impulse\"",
    ] {
        assert!(
            help[reference..].contains(fragment),
            "{fragment:?} not in:\n{help}"
        );
    }
    assert!(
        help.trim_end().ends_with(
            "Every number must be finite and at most 1e6 in magnitude; positive quantities at \
             least 1e-6."
        ),
        "{help}"
    );
    // The short help points there.
    let run = craneplan(["plan", "-h"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout.contains("craneplan plan --help"),
        "{}",
        run.stdout
    );
}

#[test]
fn every_json_report_names_the_crate_version() {
    let (_dir, path) = problem_file(BASE);
    let file = text_of(&path);
    let csv = plan_csv_beside(&path);
    for command in every_command(file, text_of(&csv)) {
        let run = craneplan([&command[..], &["--format", "json"]].concat());
        assert_eq!(run.code, Some(0), "{command:?}: {}", run.stderr);
        assert_eq!(
            json(&run.stdout)["craneplan_version"],
            env!("CARGO_PKG_VERSION"),
            "{command:?}"
        );
    }
}

#[test]
fn verbose_prints_every_step_with_its_horizon_on_stderr() {
    let (_dir, _path, run) = plan_text(BASE, &["--verbose"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("minimum-time plan"), "{}", run.stdout);
    let lines: Vec<&str> = run.stderr.lines().collect();
    assert!(
        lines.iter().filter(|l| l.starts_with("N = ")).count() >= 2,
        "{}",
        run.stderr
    );
    assert!(
        lines.iter().any(|l| l.starts_with("N = 77: ")),
        "the horizon of the plan, N* = 77:\n{}",
        run.stderr
    );
    for line in &lines {
        assert!(
            line.contains("N = ") || line.contains("N >= "),
            "a line without its horizon: {line:?}"
        );
    }
    // Without --verbose (and not on a terminal) nothing is shown.
    let (_dir, _path, quiet) = plan_text(BASE, &[]);
    assert!(quiet.stderr.is_empty(), "{}", quiet.stderr);
}

#[test]
fn without_a_plan_plot_writes_nothing_and_says_so() {
    // The rigid-body bound alone is 7 s.
    let (dir, path) = problem_file(&base_with_planner("max_duration = 5"));
    let svg = dir.path().join("motion.svg");
    for command in ["plan", "simulate"] {
        for format in ["table", "json"] {
            let run = craneplan([
                command,
                text_of(&path),
                "--format",
                format,
                "--plot",
                text_of(&svg),
            ]);
            assert_eq!(run.code, Some(1), "{command} {format}: {}", run.stderr);
            let said = format!(
                "craneplan: --plot {}: nothing written (there is no plan to draw)",
                svg.display()
            );
            assert!(run.stderr.contains(&said), "{}", run.stderr);
            assert!(run.stderr.contains("max_duration = 5 s"), "{}", run.stderr);
            assert!(!svg.exists(), "{command} {format} drew {}", svg.display());
        }
    }
    assert_eq!(names_in(dir.path()), ["problem.toml"]);
}

#[test]
fn compare_without_a_minimum_time_plan_exits_1() {
    let (_dir, path) = problem_file(&base_with_planner("max_duration = 5"));
    let run = craneplan(["compare", text_of(&path), "--format", "json"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains("no minimum-time plan"),
        "{}",
        run.stderr
    );
    let doc = json(&run.stdout);
    let names: Vec<&str> = doc["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert!(!names.contains(&"mttp"), "{names:?}");
}

#[test]
fn an_invalid_time_limit_is_a_usage_error() {
    let (_dir, path) = problem_file(BASE);
    for value in ["0", "-1", "inf"] {
        let option = format!("--time-limit={value}");
        let run = craneplan(["plan", text_of(&path), &option]);
        assert_eq!(run.code, Some(2), "{value}: {}", run.stderr);
        assert!(run.stdout.is_empty(), "{}", run.stdout);
        assert!(
            run.stderr.contains("--time-limit = ")
                && run
                    .stderr
                    .contains("must be a finite number of seconds > 0"),
            "{}",
            run.stderr
        );
    }
}

/// The five paper examples.
const EXAMPLES: [&str; 5] = [
    "paper-simulation",
    "paper-simulation-jerk",
    "paper-moving-start",
    "paper-experiment",
    "paper-experiment-jerk",
];

/// Every report of `example` as `format` with its exit code: plan, compare, simulate open loop
/// and under PD control, and evaluate on the plan's own CSV when `format` is not csv.
fn reports(example: &str, format: &str) -> Vec<(String, Run)> {
    let file = example_path(example);
    let file = file.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let own = dir.path().join("own.csv");
    let mut commands: Vec<Vec<&str>> = vec![
        vec!["plan", file],
        vec!["compare", file],
        vec!["simulate", file],
        vec!["simulate", file, "--controller", "pd"],
    ];
    if format != "csv" {
        let run = craneplan(["plan", file, "--format", "csv", "--output", text_of(&own)]);
        assert_eq!(run.code, Some(0), "{example}: {}", run.stderr);
        commands.push(vec!["evaluate", file, "--trajectory", text_of(&own)]);
    }
    commands
        .into_iter()
        .map(|args| {
            let run = craneplan([&args[..], &["--format", format]].concat());
            let shown = format!("{example}: {}", args.join(" "));
            assert!(
                matches!(run.code, Some(0 | 1)) && !run.stdout.is_empty(),
                "{shown}: {:?}\n{}",
                run.code,
                run.stderr
            );
            (shown, run)
        })
        .collect()
}

#[test]
fn tables_of_the_paper_examples_print_no_negative_zero() {
    for example in EXAMPLES {
        for (shown, run) in reports(example, "table") {
            assert!(!run.stdout.contains("-0.0000"), "{shown}:\n{}", run.stdout);
            // Nor a negative zero at any other precision (`-0.00`, `-0`, `-0e0`).
            for word in run.stdout.split_whitespace() {
                let number = word.trim_end_matches([',', ')', '%']);
                if let Ok(v) = number.parse::<f64>() {
                    assert!(
                        !(v == 0.0 && number.starts_with('-')),
                        "{shown}: {word:?} in\n{}",
                        run.stdout
                    );
                }
            }
        }
    }
}

#[test]
fn csv_cells_are_short_and_tiny_numbers_print_in_exponent_form() {
    let mut exponents = 0;
    let mut check = |shown: &str, text: &str| {
        for (i, line) in text.lines().enumerate().skip(1) {
            for cell in line.split(',') {
                assert!(
                    cell.len() <= 25,
                    "{shown}, line {}: a cell of {} characters: {cell}",
                    i + 1,
                    cell.len()
                );
                if let Ok(v) = cell.parse::<f64>() {
                    assert!(
                        cell != "-0" && !(v == 0.0 && cell.starts_with('-')),
                        "{cell}"
                    );
                    if v != 0.0 && v.abs() < 1e-5 {
                        assert!(
                            cell.contains('e'),
                            "{shown}: {cell} is not in exponent form"
                        );
                        exponents += 1;
                    }
                }
            }
        }
    };
    for example in EXAMPLES {
        for (shown, run) in reports(example, "csv") {
            check(&shown, &run.stdout);
        }
        let dir = tempfile::tempdir().unwrap();
        let file = example_path(example);
        let run = craneplan([
            "compare",
            file.to_str().unwrap(),
            "--trajectories",
            text_of(dir.path()),
        ]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        for name in names_in(dir.path()) {
            let text = std::fs::read_to_string(dir.path().join(&name)).unwrap();
            check(&format!("{example}: compare --trajectories {name}"), &text);
        }
    }
    assert!(exponents > 0, "no tiny number seen");
}

#[test]
fn the_comparison_table_names_the_methods_by_their_labels() {
    let file = example_path("paper-simulation");
    let run = craneplan(["compare".as_ref(), file.as_os_str()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let methods: Vec<&str> = run
        .stdout
        .lines()
        .skip(1)
        .take(4)
        .map(|l| l.split("  ").next().unwrap())
        .collect();
    assert_eq!(
        methods,
        ["minimum-time plan", "bang-bang", "ZV shaper", "ZVD shaper"],
        "{}",
        run.stdout
    );
    assert!(run.stdout.starts_with("method "), "{}", run.stdout);
}

#[test]
fn the_certificate_line_says_at_least_exactly_when_the_margin_is_a_bound() {
    // The fast path decides N* − 1 by its sign only (a bound on the shortfall); the
    // reference path solves it to the optimum (the shortfall itself).
    for (method, sign_only) in [("fast", true), ("reference", false)] {
        let (_dir, path, run) = plan_text(BASE, &["--method", method]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        let line = run
            .stdout
            .lines()
            .find(|l| l.trim_start().starts_with("certificate"))
            .unwrap()
            .to_string();
        let doc = json(
            &craneplan([
                "plan",
                path.to_str().unwrap(),
                "--format",
                "json",
                "--method",
                method,
            ])
            .stdout,
        );
        assert_eq!(doc["certificate"]["sign_only"], sign_only, "{method}");
        assert_eq!(line.contains("at least"), sign_only, "{method}: {line}");
    }
}

#[test]
fn the_table_says_when_a_plan_was_refined_on_the_nonlinear_crane() {
    let (_dir, _path, linear) = plan_text(BASE, &[]);
    assert!(!linear.stdout.contains("nonlinear "), "{}", linear.stdout);
    let (_dir, _path, run) = plan_text(&base_with_planner("model = \"nonlinear\""), &[]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout.contains("nonlinear pendulum)")
            && run.stdout.contains("refined for eq. (1) in "),
        "{}",
        run.stdout
    );
}

#[test]
fn an_over_long_line_with_a_syntax_error_is_shortened_in_the_message() {
    const LENGTH: usize = 10 * 1024 * 1024;
    let line = format!("position = 1.0 {}", "x".repeat(LENGTH));
    let msg = refused(
        "plan",
        &base_with("position = 10.0", &line),
        &[],
        &["line 6", "TOML syntax", "characters)"],
    );
    assert!(msg.len() < 500, "{} bytes: {msg}", msg.len());
}

#[cfg(unix)]
#[test]
fn output_to_a_fifo_is_written_through_and_leaves_it_a_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let (dir, path) = problem_file(BASE);
    let fifo = dir.path().join("report.fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let printed = craneplan(["plan", text_of(&path), "--format", "csv"]);
    // The reader opens the FIFO, which lets the writer's open return.
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let run = craneplan([
        "plan",
        text_of(&path),
        "--format",
        "csv",
        "--output",
        text_of(&fifo),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(reader.join().unwrap(), printed.stdout);
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced");
    assert_eq!(names_in(dir.path()), ["problem.toml", "report.fifo"]);
}

#[cfg(unix)]
#[test]
fn output_through_a_symlink_loop_is_refused_naming_it_and_leaves_the_links() {
    let (dir, path) = problem_file(BASE);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let run = craneplan(["plan", text_of(&path), "--output", text_of(&a)]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains(text_of(&a)) && run.stderr.contains("symbolic links"),
        "{}",
        run.stderr
    );
    assert_eq!(std::fs::read_link(&a).unwrap(), b);
    assert_eq!(std::fs::read_link(&b).unwrap(), a);
    assert_eq!(names_in(dir.path()), ["a", "b", "problem.toml"]);
}
