//! The `compare` and `evaluate` commands end to end, `--plot` on `plan` and `compare`, and
//! `plan --method`.

mod common;

use common::{example_path as example, json};

/// Runs `craneplan args`: its exit code, standard output and standard error.
fn run(args: &[&str]) -> (i32, String, String) {
    let run = common::craneplan(args);
    (run.code.expect("an exit code"), run.stdout, run.stderr)
}

#[test]
fn compare_json_has_the_interface_fields_and_the_paper_verdicts() {
    let file = example("paper-simulation");
    let (code, stdout, stderr) = run(&["compare", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    let doc = json(&stdout);
    assert_eq!(doc["craneplan_version"], env!("CARGO_PKG_VERSION"));
    let methods = doc["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["mttp", "bang-bang", "zv", "zvd"]);
    let labels: Vec<&str> = methods
        .iter()
        .map(|m| m["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        ["minimum-time plan", "bang-bang", "ZV shaper", "ZVD shaper"]
    );
    assert!(doc["notes"].is_array(), "{doc}");
    for m in methods {
        for key in [
            "arrival_time",
            "max_swing",
            "max_velocity",
            "max_acceleration",
            "residual_swing",
        ] {
            assert!(m[key].is_f64(), "{key} in {m}");
        }
        assert!(m["max_jerk"].is_null() || m["max_jerk"].is_f64());
        for c in ["swing", "velocity", "acceleration", "jerk"] {
            assert!(m["satisfies"][c].is_boolean());
        }
    }
    let mttp = &methods[0];
    assert_eq!(mttp["arrival_time"].as_f64().unwrap(), 7.68);
    assert_eq!(mttp["satisfies"]["swing"], true);
    let bb = &methods[1];
    assert_eq!(
        (
            bb["satisfies"]["swing"].clone(),
            bb["satisfies"]["velocity"].clone()
        ),
        (false.into(), false.into())
    );
}

#[test]
fn evaluate_on_the_zv_trajectory_compare_writes_gives_its_own_arrival_time() {
    let file = example("paper-simulation");
    let dir = tempfile::tempdir().unwrap();
    let dir_arg = dir.path().to_str().unwrap();
    let (code, stdout, stderr) = run(&[
        "compare",
        file.to_str().unwrap(),
        "--format",
        "json",
        "--trajectories",
        dir_arg,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let doc = json(&stdout);
    for (i, name) in ["mttp", "bang-bang", "zv", "zvd"].iter().enumerate() {
        let own = doc["methods"][i]["arrival_time"].as_f64().unwrap();
        let csv = dir.path().join(format!("{name}.csv"));
        let (code, stdout, stderr) = run(&[
            "evaluate",
            file.to_str().unwrap(),
            "--trajectory",
            csv.to_str().unwrap(),
            "--format",
            "json",
        ]);
        let ev = json(&stdout);
        // Exit 0 when the recording arrives and keeps every limit, 1 otherwise.
        let passed = ev["passed"].as_bool().expect("passed");
        assert_eq!(code, if passed { 0 } else { 1 }, "{name}: {stderr}");
        assert_eq!(
            passed,
            ev["violations"].as_array().unwrap().is_empty() && ev["arrival_time"].is_f64(),
            "{name}: {ev}"
        );
        match *name {
            // The plan keeps every limit at the samples; bang-bang breaks C1 and C2.
            "mttp" => assert!(passed, "{ev}"),
            "bang-bang" => assert!(!passed, "{ev}"),
            _ => {}
        }
        let arrival = ev["arrival_time"].as_f64().unwrap();
        // The recording is sampled every 0.02 s: a motion that ends between samples is seen
        // arriving at the next one.
        assert!(
            arrival >= own - 1e-9 && arrival < own + 0.02 + 1e-9,
            "{name}: {arrival} vs {own}"
        );
        assert_eq!(ev["minimum_time"].as_f64().unwrap(), 7.68);
        let swing_broken = ev["violations"]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| v["limit"] == "swing");
        let c1 = doc["methods"][i]["satisfies"]["swing"].as_bool().unwrap();
        // Judged at the samples only, evaluate can miss a breach between samples, never
        // report one that the continuous measurement does not see.
        assert!(!swing_broken || !c1, "{name}");
    }
}

#[test]
fn plot_writes_svg_and_png_for_plan_and_compare() {
    let dir = tempfile::tempdir().unwrap();
    for (command, name) in [
        ("plan", "paper-simulation-jerk"),
        ("compare", "paper-simulation"),
    ] {
        for ext in ["svg", "png"] {
            let path = dir.path().join(format!("{command}.{ext}"));
            let file = example(name);
            let (code, _, stderr) = run(&[
                command,
                file.to_str().unwrap(),
                "--plot",
                path.to_str().unwrap(),
            ]);
            assert_eq!(code, 0, "{stderr}");
            let bytes = std::fs::read(&path).unwrap();
            match ext {
                "svg" => assert!(String::from_utf8(bytes).unwrap().contains("theta [deg]")),
                _ => assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n"),
            }
        }
    }
}

#[test]
fn a_plot_path_with_an_unknown_extension_is_refused_before_planning() {
    let file = example("paper-simulation");
    let (code, stdout, stderr) = run(&["plan", file.to_str().unwrap(), "--plot", "out.pdf"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("--plot = out.pdf: must end in .svg or .png"),
        "{stderr}"
    );
}

#[test]
fn evaluate_names_the_csv_and_the_line_of_a_bad_cell() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    std::fs::write(&csv, "t,x\n0,0\n0.1,abc\n").unwrap();
    let file = example("paper-simulation");
    let (code, _, stderr) = run(&[
        "evaluate",
        file.to_str().unwrap(),
        "--trajectory",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("run.csv: line 3: column x = \"abc\": not a number"),
        "{stderr}"
    );
}

#[test]
fn plan_reports_its_method_and_both_methods_agree() {
    let file = example("paper-simulation");
    let plan = |method: &str| {
        let args = [
            "plan",
            file.to_str().unwrap(),
            "--format",
            "json",
            "--method",
            method,
        ];
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 0, "{stderr}");
        json(&stdout)
    };
    let (fast, reference) = (plan("fast"), plan("reference"));
    assert_eq!(fast["lp_backend"], "structured-ipm");
    assert_eq!(fast["search"], "secant");
    assert_eq!(reference["lp_backend"], "clarabel");
    assert_eq!(reference["search"], "bisection");
    assert_eq!(fast["samples"], 384);
    assert_eq!(fast["samples"], reference["samples"]);
    for doc in [&fast, &reference] {
        assert!(doc["solve_time_ms"].as_f64().unwrap() > 0.0);
        assert!(doc["lp_solves"].as_u64().unwrap() >= 2);
        assert_eq!(doc["certificate"]["farkas"]["proven"], true);
    }
    // The straightforward path bisects: more LPs than the secant search.
    assert!(reference["lp_solves"].as_u64() > fast["lp_solves"].as_u64());
    let (code, _, stderr) = run(&["plan", file.to_str().unwrap(), "--method", "fastest"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("fastest"), "{stderr}");
}
