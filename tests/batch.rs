//! `craneplan batch`: one JSON line per problem, each the answer `craneplan plan` gives it
//! alone, in the source's order; a bad problem does not stop the others.

mod common;

use common::{craneplan, example_path, json};
use serde_json::Value;
use tempfile::TempDir;

/// The plan's JSON without what the clock decides: `solve_time_ms`, and the order of
/// `solves` (the last two LPs run on two threads, and are listed as they end).
fn without_timing(mut plan: Value) -> Value {
    let doc = plan.as_object_mut().expect("a plan is an object");
    doc.remove("solve_time_ms");
    if let Some(Value::Array(solves)) = doc.get_mut("solves") {
        solves.sort_by_key(|s| s.to_string());
    }
    plan
}

fn lines(text: &str) -> Vec<Value> {
    text.lines().map(json).collect()
}

#[test]
fn a_folder_plans_every_example_as_plan_does_in_name_order() {
    let examples = example_path("paper-simulation")
        .parent()
        .unwrap()
        .to_path_buf();
    let mut files: Vec<_> = std::fs::read_dir(&examples)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 9, "{files:?}");
    let run = craneplan([
        "batch".as_ref(),
        examples.as_os_str(),
        "--jobs".as_ref(),
        "2".as_ref(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let answers = lines(&run.stdout);
    assert_eq!(answers.len(), files.len());
    for (answer, file) in answers.iter().zip(&files) {
        assert_eq!(answer["name"], file.display().to_string());
        assert_eq!(answer["exit_code"], 0);
        let alone = craneplan([
            "plan".as_ref(),
            file.as_os_str(),
            "--format".as_ref(),
            "json".as_ref(),
        ]);
        assert_eq!(
            without_timing(answer["plan"].clone()),
            without_timing(json(&alone.stdout)),
            "{}",
            file.display()
        );
    }
}

#[test]
fn a_json_lines_file_answers_every_line_and_a_bad_one_does_not_stop_the_others() {
    let dir = TempDir::new().unwrap();
    let good = r#"{"crane": {"rope_length": 1.2}, "target": {"position": 3}, "limits": {"swing_angle": 0.1, "velocity": 2, "acceleration": 1}, "planner": {"sample_period": 0.02}}"#;
    let source = [
        good.to_string(),
        good.replace("1.2}", "-1.2}"),
        String::new(),
        "not json".to_string(),
        good.replace("\"gravity\"", "x")
            .replace("1.2}", "1.2, \"gravity\": null}"),
        good.replace("0.02}", "0.02, \"max_duration\": 0.5}"),
        good.replace("\"position\": 3", "\"position\": 4"),
    ]
    .join("\n");
    let path = dir.path().join("moves.jsonl");
    std::fs::write(&path, source).unwrap();
    let out = dir.path().join("answers.jsonl");
    let run = craneplan([
        "batch".as_ref(),
        path.as_os_str(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(
        run.code,
        Some(1),
        "not every problem has a plan: {}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
    let answers = lines(&std::fs::read_to_string(&out).unwrap());
    let at = |line: usize| format!("{}:{line}", path.display());
    let summary: Vec<(String, i64)> = answers
        .iter()
        .map(|a| {
            (
                a["name"].as_str().unwrap().to_string(),
                a["exit_code"].as_i64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        summary,
        vec![
            (at(1), 0),
            (at(2), 2),
            (at(4), 2),
            (at(5), 2),
            (at(6), 1),
            (at(7), 0)
        ]
    );
    let error = |i: usize| answers[i]["error"].as_str().unwrap().to_string();
    assert_eq!(
        error(1),
        format!("{}: crane.rope_length = -1.2: must be > 0 (m)", at(2))
    );
    assert!(
        error(2).contains("JSON syntax") && error(2).contains("`not json`"),
        "{}",
        error(2)
    );
    assert!(error(3).contains("crane.gravity is null"), "{}", error(3));
    assert_eq!(answers[4]["plan"]["status"], "infeasible");
    assert_eq!(answers[0]["plan"]["arrival_time"], 4.22);
    assert!(answers[5]["plan"]["arrival_time"].as_f64().unwrap() > 4.22);
}

#[test]
fn bad_usage_is_refused_before_any_planning() {
    let dir = TempDir::new().unwrap();
    let missing = dir.path().join("nowhere");
    let run = craneplan(["batch".as_ref(), missing.as_os_str()]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr.contains("nowhere") && run.stderr.contains("cannot be read"),
        "{}",
        run.stderr
    );
    let run = craneplan([
        "batch".as_ref(),
        dir.path().as_os_str(),
        "--jobs".as_ref(),
        "0".as_ref(),
    ]);
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr.contains("--jobs = 0: must be at least 1"),
        "{}",
        run.stderr
    );
    // An empty folder is an empty batch, every problem of which has a plan.
    let run = craneplan(["batch".as_ref(), dir.path().as_os_str()]);
    assert_eq!((run.code, run.stdout.as_str()), (Some(0), ""));
}

#[test]
fn every_example_read_as_a_tree_is_the_same_problem_and_writes_the_same_tree() {
    use craneplan::io::problem_file::{from_tree, load_with_setup, to_tree};
    for name in [
        "paper-simulation",
        "paper-experiment-jerk",
        "hoisting-lift-travel-lower",
        "double-pendulum",
        "robust-rope",
    ] {
        let file = load_with_setup(&example_path(name)).unwrap();
        let tree = to_tree(&file);
        let again = from_tree(&tree).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(again.setup, file.setup, "{name}");
        assert_eq!(again.problem.limits, file.problem.limits, "{name}");
        assert_eq!(again.problem.hoist, file.problem.hoist, "{name}");
        assert_eq!(again.problem.robust, file.problem.robust, "{name}");
        assert_eq!(to_tree(&again), tree, "{name}");
    }
    // A tree's errors are the file's, without line numbers.
    let mut tree = to_tree(&load_with_setup(&example_path("paper-simulation")).unwrap());
    tree["limits"]["velocity"] = serde_json::json!(-2.0);
    let error = from_tree(&tree).unwrap_err().to_string();
    assert!(
        error.starts_with("limits.velocity = -2.0: must be > 0"),
        "{error}"
    );
    tree["limits"]["velocity"] = serde_json::json!("fast");
    let error = from_tree(&tree).unwrap_err().to_string();
    assert!(
        error.starts_with("limits.velocity = \"fast\": must be a number"),
        "{error}"
    );
}
