//! The README's figures, checked: every block between `<!-- figures: NAME -->` and
//! `<!-- end -->` is regenerated here from the code and must match the README exactly, and
//! the problem-file reference must be the schema's. When a figure moves, the test fails and
//! prints the block as it is now, to paste into the README.
//!
//! `README_BLESS=1 cargo test --release --test readme` writes the blocks as they are now into
//! the README instead (after a change that moves a figure on purpose).
//!
//! Every block comes from the command line the README quotes (`craneplan plan`, `compare`,
//! `evaluate`, `simulate` with `--format json`), run on the example files, with the sample
//! period or the swing model changed in a copy of the file where a row says so.
//!
//! Timings are not figures of this kind (they depend on the machine): the README quotes them
//! from `cargo bench --bench plan` with the date of the run.

mod common;

use common::{craneplan, example_path, json};
use craneplan::numbers::{fixed, sci, significant};
use serde_json::Value;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The README's block `name`.
fn block(name: &str) -> String {
    let text = readme();
    let start = format!("<!-- figures: {name} -->\n");
    let from = text
        .find(&start)
        .unwrap_or_else(|| panic!("README has no block {name}"))
        + start.len();
    let to = from + text[from..].find("<!-- end -->").expect("the block ends");
    text[from..to].to_string()
}

/// Serializes the bless mode's read-modify-write of the README.
static README: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn check(name: &str, now: String) {
    if std::env::var("README_BLESS").is_ok() {
        let _lock = README.lock().unwrap_or_else(|p| p.into_inner());
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
        let text = std::fs::read_to_string(path).unwrap();
        let start = format!("<!-- figures: {name} -->\n");
        let from = text.find(&start).expect("the block starts") + start.len();
        let to = from + text[from..].find("<!-- end -->").expect("the block ends");
        let updated = format!("{}{now}{}", &text[..from], &text[to..]);
        std::fs::write(path, updated).unwrap();
        return;
    }
    let written = block(name);
    assert!(
        written == now,
        "README block {name} differs from the code. Now:\n{now}\nREADME:\n{written}"
    );
}

/// The lines of `text` that start with one of `prefixes`, each with its newline.
fn lines_starting(text: &str, prefixes: &[&str]) -> String {
    text.lines()
        .filter(|l| prefixes.iter().any(|p| l.starts_with(p)))
        .map(|l| format!("{l}\n"))
        .collect()
}

fn percent(value: f64) -> String {
    format!("{} %", significant(100.0 * value, 2))
}

/// `examples/<name>.toml`, with `sample_period = t` when given and
/// `model = "nonlinear"` when `nonlinear`, written into `dir`; its path.
fn example_file(dir: &std::path::Path, name: &str, t: Option<f64>, nonlinear: bool) -> String {
    let text = std::fs::read_to_string(example_path(name)).unwrap();
    let mut lines: Vec<String> = Vec::new();
    for line in text.lines() {
        if line.starts_with("sample_period") {
            lines.push(match t {
                Some(t) => format!("sample_period = {t}"),
                None => line.to_string(),
            });
            if nonlinear {
                lines.push("model = \"nonlinear\"".to_string());
            }
        } else {
            lines.push(line.to_string());
        }
    }
    let suffix = format!(
        "{}{}",
        t.map_or(String::new(), |t| format!("-{t}")),
        if nonlinear { "-nonlinear" } else { "" }
    );
    let path = dir.join(format!("{name}{suffix}.toml"));
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path.to_str().unwrap().to_string()
}

/// `craneplan <args> --format json`: the document and the exit code.
fn cli_json(args: &[&str]) -> (Value, i32) {
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--format", "json"]);
    let run = craneplan(&all);
    let code = run.code.expect("exits");
    assert!(code <= 1, "{args:?}: {}", run.stderr);
    (json(&run.stdout), code)
}

fn number(doc: &Value, path: &[&str]) -> f64 {
    let mut v = doc;
    for key in path {
        v = &v[*key];
    }
    v.as_f64()
        .unwrap_or_else(|| panic!("{path:?} is not a number in {doc}"))
}

#[test]
fn the_problem_file_reference_is_the_schema() {
    let now = format!("```toml\n{}```\n", craneplan::schema::reference_toml());
    check("problem-file", now);
}

#[test]
fn the_quick_start_plans_the_paper_case_in_7_68_s() {
    let run = craneplan([
        "plan",
        example_path("paper-simulation").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(run.code, Some(0));
    let doc = json(&run.stdout);
    assert_eq!(doc["arrival_time"], 7.68);
    assert!(readme().contains("# plan the paper's 10 m move: 7.68 s"));
}

#[test]
fn the_paper_results_are_the_code_s() {
    let cases = [
        ("paper-simulation", 0.1, ""),
        ("paper-simulation", 0.02, "7.68"),
        ("paper-simulation", 0.01, ""),
        ("paper-simulation-jerk", 0.1, ""),
        ("paper-simulation-jerk", 0.02, "8.20"),
        ("paper-simulation-jerk", 0.01, ""),
        ("paper-moving-start", 0.02, "(Fig. 5)"),
        ("paper-experiment", 0.02, "6.900"),
        ("paper-experiment", 0.01, ""),
        ("paper-experiment-jerk", 0.02, "6.980"),
        ("paper-experiment-jerk", 0.01, ""),
    ];
    let mut now = String::from(
        "| case | T (s) | N* | arrival (s) | paper (s) | LPs reference / fast | shortfall at N*−1, reference / fast | slack at N*, reference / fast |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let dir = tempfile::tempdir().unwrap();
    for (name, t, paper) in cases {
        let file = example_file(dir.path(), name, Some(t), false);
        let (fast, _) = cli_json(&["plan", &file, "--method", "fast"]);
        let (reference, _) = cli_json(&["plan", &file, "--method", "reference"]);
        let n_fast = fast["samples"].as_u64().unwrap();
        assert_eq!(
            n_fast,
            reference["samples"].as_u64().unwrap(),
            "{name} at T = {t}: the methods disagree"
        );
        for doc in [&fast, &reference] {
            assert_eq!(doc["certificate"]["farkas"]["proven"], true, "{name} {t}");
        }
        let shortfall = |doc: &Value| {
            doc["certificate"]["limit_shortfall"]
                .as_f64()
                .map_or("none".into(), percent)
        };
        let slack = |doc: &Value| percent(number(doc, &["certificate", "limit_slack"]));
        let arrival = number(&fast, &["arrival_time"]);
        let bold = if paper.contains('.') && !paper.contains('(') {
            "**"
        } else {
            ""
        };
        now += &format!(
            "| {name} | {t} | {n_fast} | {bold}{}{bold} | {paper} | {} / {} | {} / {} | {} / {} |\n",
            fixed(arrival, 2),
            reference["lp_solves"],
            fast["lp_solves"],
            shortfall(&reference),
            shortfall(&fast),
            slack(&reference),
            slack(&fast),
        );
    }
    check("paper-results", now);
}

#[test]
fn the_comparison_tables_are_the_code_s() {
    let mut now = String::from(
        "| method | arrival (s) | max \\|θ\\| (deg) | max \\|v\\| (m/s) | max \\|a\\| (m/s²) | max \\|j\\| (m/s³) | C1 | C2 | C3 | C4 |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for name in ["paper-simulation", "paper-simulation-jerk"] {
        let file = example_path(name);
        let (doc, _) = cli_json(&["compare", file.to_str().unwrap()]);
        let jerk_limit = name.ends_with("jerk");
        let mark = |ok: bool| if ok { "yes" } else { "**no**" };
        for m in doc["methods"].as_array().unwrap() {
            let ok = |limit: &str| m["satisfies"][limit].as_bool().unwrap();
            let jerk = m["max_jerk"]
                .as_f64()
                .map_or("unbounded".into(), |j| fixed(j, 3));
            let c4 = if jerk_limit {
                mark(ok("jerk")).to_string()
            } else {
                "(no limit)".to_string()
            };
            let label = match (m["name"].as_str().unwrap(), jerk_limit) {
                ("mttp", true) => "minimum-time plan, jerk ≤ 2".to_string(),
                _ => m["label"].as_str().unwrap().to_string(),
            };
            now += &format!(
                "| {label} | {} | {} | {} | {} | {jerk} | {} | {} | {} | {c4} |\n",
                fixed(number(m, &["arrival_time"]), 2),
                fixed(number(m, &["max_swing"]).to_degrees(), 3),
                fixed(number(m, &["max_velocity"]), 3),
                fixed(number(m, &["max_acceleration"]), 3),
                mark(ok("swing")),
                mark(ok("velocity")),
                mark(ok("acceleration")),
            );
        }
    }
    check("compare", now);
}

#[test]
fn the_evaluation_table_is_the_code_s() {
    let dir = tempfile::tempdir().unwrap();
    let file = example_path("paper-simulation");
    let run = craneplan([
        "compare",
        file.to_str().unwrap(),
        "--trajectories",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut now = String::from(
        "| method | arrival (s) | efficiency | limits broken | exit code |\n| --- | --- | --- | --- | --- |\n",
    );
    for name in ["mttp", "zv", "zvd", "bang-bang"] {
        let csv = dir.path().join(format!("{name}.csv"));
        let run = craneplan([
            "evaluate",
            file.to_str().unwrap(),
            "--trajectory",
            csv.to_str().unwrap(),
            "--format",
            "json",
        ]);
        let doc = json(&run.stdout);
        let broken: Vec<String> = doc["violations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| {
                let limit = v["limit"].as_str().unwrap();
                let unit = match limit {
                    "swing" => "rad",
                    "velocity" => "m/s",
                    "acceleration" => "m/s²",
                    "jerk" => "m/s³",
                    _ => "m",
                };
                let value = v["value"].as_f64().map_or("unbounded".into(), |x| {
                    format!("{} {unit}", fixed(x.abs(), 3))
                });
                format!(
                    "{limit} {value} at {} s",
                    fixed(v["time"].as_f64().unwrap(), 2)
                )
            })
            .collect();
        let broken = if broken.is_empty() {
            "none".to_string()
        } else {
            broken.join(", ")
        };
        now += &format!(
            "| {name} | {} | {} | {broken} | {} |\n",
            fixed(doc["arrival_time"].as_f64().unwrap(), 2),
            fixed(doc["efficiency"].as_f64().unwrap(), 3),
            run.code.unwrap()
        );
    }
    check("evaluate", now);
}

/// `craneplan simulate` of `name` at `t` (`None`: the file's), with `controller`,
/// `nonlinear` plans refined for eq. (1): its row.
fn simulated(
    dir: &std::path::Path,
    name: &str,
    t: Option<f64>,
    controller: &str,
    nonlinear: bool,
) -> String {
    let file = example_file(dir, name, t, nonlinear);
    let (doc, code) = cli_json(&["simulate", &file, "--controller", controller]);
    let case = if nonlinear {
        format!("{name}, `planner.model = \"nonlinear\"`")
    } else {
        name.to_string()
    };
    let arrival = doc["arrival_time"]
        .as_f64()
        .map_or("never".into(), |a| fixed(a, 3));
    assert_eq!(
        code == 0,
        doc["passed"].as_bool().unwrap(),
        "{name}: the exit code is the verdict"
    );
    format!(
        "| {case} | {} | {} | {} | {arrival} | {} | {} | {code} |\n",
        doc["controller"].as_str().unwrap(),
        number(&doc, &["sample_period"]),
        fixed(number(&doc, &["planned_arrival_time"]), 2),
        fixed(number(&doc, &["max_swing"]), 6),
        sci(number(&doc, &["residual_swing"]), 3),
    )
}

#[test]
fn the_simulation_table_is_the_code_s() {
    let mut now = String::from(
        "| case | controller | T (s) | planned (s) | arrival (s) | max \\|θ\\| (rad) | residual swing (rad) | exit code |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let open = "open-loop";
    now += &simulated(d, "paper-simulation", None, open, false);
    now += &simulated(d, "paper-simulation", Some(0.1), open, false);
    now += &simulated(d, "paper-simulation-jerk", None, open, false);
    now += &simulated(d, "paper-simulation", Some(0.1), open, true);
    now += &simulated(d, "paper-simulation", None, open, true);
    now += &simulated(d, "paper-experiment", None, "pd", false);
    now += &simulated(d, "paper-experiment-jerk", None, "pd", false);
    check("simulate", now);
}

#[test]
fn the_nonlinear_table_is_the_code_s() {
    let mut now = String::from(
        "| case (nonlinear) | T (s) | small-angle arrival | nonlinear arrival | linearizations | LPs |\n\
         | --- | --- | --- | --- | --- | --- |\n",
    );
    let dir = tempfile::tempdir().unwrap();
    for (name, t) in [
        ("paper-simulation", 0.1),
        ("paper-simulation", 0.02),
        ("paper-simulation-jerk", 0.02),
        ("paper-experiment", 0.02),
        ("paper-moving-start", 0.02),
    ] {
        let file = example_file(dir.path(), name, Some(t), true);
        let (doc, _) = cli_json(&["plan", &file]);
        let report = &doc["nonlinear"];
        let linear =
            craneplan::numbers::grid_time(report["linear_samples"].as_u64().unwrap() as usize, t);
        now += &format!(
            "| {name} | {t} | {} | {} | {} | {} |\n",
            fixed(linear, 2),
            fixed(number(&doc, &["arrival_time"]), 2),
            report["iterations"],
            doc["lp_solves"]
        );
    }
    check("nonlinear", now);
}

#[test]
fn the_why_not_faster_lines_are_the_code_s() {
    // The paper's case with `[requirement] arrival_time = 7.5`, and its `--sensitivity`.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("paper-simulation")).unwrap();
    let path = dir.path().join("paper-simulation-in-7.5s.toml");
    let required = "[requirement]\narrival_time = 7.5\n\n[planner]";
    std::fs::write(&path, text.replacen("[planner]", required, 1)).unwrap();
    let run = craneplan(["plan", path.to_str().unwrap()]);
    assert_eq!(
        run.code,
        Some(1),
        "the requirement is missed: {}",
        run.stderr
    );
    let mut now = String::from("```text\n");
    now += &lines_starting(
        &run.stdout,
        &[
            "  arrival time",
            "  certificate",
            "  set by",
            "  requirement",
            "  shortfall",
            "  1 % looser",
        ],
    );
    now += "```\n";
    check("why-not-faster", now);
}

#[test]
fn the_joystick_lines_and_comparison_are_the_code_s() {
    let file = example_path("joystick");
    let file = file.to_str().unwrap();
    let plan = craneplan(["plan", file]);
    assert_eq!(plan.code, Some(0), "{}", plan.stderr);
    let compare = craneplan(["compare", file]);
    assert_eq!(compare.code, Some(0), "{}", compare.stderr);
    let mut now = String::from("```text\n");
    now += &lines_starting(
        &plan.stdout,
        &["  arrival time", "  certificate", "  set by"],
    );
    now += "\n";
    now += &compare.stdout;
    now += "```\n";
    check("joystick", now);
}

#[test]
fn the_robust_joystick_lines_are_the_code_s() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("joystick")).unwrap();
    let path = dir.path().join("joystick-robust.toml");
    let robust =
        "\n[robust]\nrope_length_min = 4.0\nrope_length_max = 6.0\nresidual_swing = 0.004\n";
    std::fs::write(&path, text + robust).unwrap();
    let file = path.to_str().unwrap();
    let plan = craneplan(["plan", file]);
    assert_eq!(plan.code, Some(0), "{}", plan.stderr);
    let compare = craneplan(["compare", file]);
    assert_eq!(compare.code, Some(0), "{}", compare.stderr);
    let mut now = String::from("```text\n");
    now += &lines_starting(&plan.stdout, &["  arrival time", "  rope lengths"]);
    now += "\n";
    now += &lines_starting(
        &compare.stdout,
        &["method", "minimum-time plan", "ZVD shaper"],
    );
    now += "```\n";
    check("joystick-robust", now);
}

#[test]
fn the_replanning_table_is_the_code_s() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_path("paper-simulation")).unwrap();
    let mut now = String::from(
        "| disturbance | controller | arrival (s) | max \\|θ\\| (rad) | residual swing (rad) | replans | relaxed |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for (name, table) in [
        (
            "impulse on the trolley, 20 N for 0.05 s",
            "kind = \"impulse\"\ntime = 2.0\nforce = 20.0\nduration = 0.05\n",
        ),
        (
            "gust on the payload, 0.5 N for 0.5 s",
            "kind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n",
        ),
        (
            "the gust, the swing measured to 0.5 mrad (seed 1)",
            "kind = \"gust\"\ntime = 2.0\nforce = 0.5\nduration = 0.5\n\n[noise]\nswing_angle = 0.0005\nseed = 1\n",
        ),
        (
            "wind on the payload, 0.3 N ± 0.2 N (τ 0.5 s, seed 1), 5 s from t = 1 s",
            "kind = \"wind\"\ntime = 1.0\nduration = 5.0\nforce = 0.3\nturbulence = 0.2\ncorrelation_time = 0.5\nseed = 1\n",
        ),
    ] {
        let path = dir.path().join("disturbed.toml");
        std::fs::write(&path, format!("{text}\n[disturbance]\n{table}")).unwrap();
        for controller in ["pd", "replan"] {
            let file = path.to_str().unwrap();
            let run = craneplan([
                "simulate",
                file,
                "--controller",
                controller,
                "--format",
                "json",
            ]);
            let sim = json(&run.stdout);
            let relaxed = sim["notes"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(|n| {
                    n.as_str()?
                        .split(" replans were made within")
                        .next()?
                        .parse::<usize>()
                        .ok()
                })
                .next();
            now += &format!(
                "| {name} | {controller} | {} | {} | {} | {} | {} |\n",
                fixed(number(&sim, &["arrival_time"]), 3),
                fixed(number(&sim, &["max_swing"]), 6),
                sci(number(&sim, &["residual_swing"]), 2),
                sim["replans"]
                    .as_u64()
                    .map_or("-".to_string(), |n| n.to_string()),
                match controller {
                    "pd" => "-".to_string(),
                    _ => relaxed.unwrap_or(0).to_string(),
                },
            );
        }
    }
    check("replan", now);
}

/// The README's replanning figure: the command it quotes draws exactly the picture it shows.
#[test]
fn the_replanning_figure_is_the_code_s() {
    let command = "craneplan simulate examples/paper-simulation-gust.toml --controller replan \
                   --versus pd --plot docs/replan-gust.png";
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(readme.contains(command), "the README quotes: {command}");
    assert!(readme.contains("![") && readme.contains("(docs/replan-gust.png)"));
    let dir = tempfile::tempdir().unwrap();
    let drawn = dir.path().join("replan-gust.png");
    let run = craneplan([
        "simulate",
        // Relative, as the README has it: the title names the file as given (the tests run
        // in the package's folder).
        "examples/paper-simulation-gust.toml",
        "--controller",
        "replan",
        "--versus",
        "pd",
        "--plot",
        drawn.to_str().unwrap(),
    ]);
    assert!(
        run.code == Some(1),
        "the gust pushes the swing past its limit: {}",
        run.stderr
    );
    let committed = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/replan-gust.png");
    let now = std::fs::read(&drawn).unwrap();
    if std::env::var("README_BLESS").is_ok() {
        std::fs::write(committed, &now).unwrap();
        return;
    }
    let before = std::fs::read(committed).unwrap();
    assert!(
        before == now,
        "docs/replan-gust.png differs from what the command draws now: bless it with \
         README_BLESS=1"
    );
}

#[test]
fn the_two_axis_figures_are_the_code_s() {
    let mut now = String::from(
        "| method | x arrives (s) | y arrives (s) | both done (s) | largest total swing (rad) |\n\
         | --- | --- | --- | --- | --- |\n",
    );
    let diagonal = example_path("two-axis-diagonal");
    let (doc, code) = cli_json(&["compare", diagonal.to_str().unwrap()]);
    assert_eq!(code, 0);
    for m in doc["methods"].as_array().unwrap() {
        let times = &m["arrival_times"];
        now += &format!(
            "| {} | {} | {} | {} | {} |\n",
            m["name"].as_str().unwrap(),
            fixed(times[0].as_f64().unwrap(), 2),
            fixed(times[1].as_f64().unwrap(), 2),
            fixed(number(m, &["arrival_time"]), 2),
            fixed(number(m, &["max_total_swing"]), 4),
        );
    }
    let cases = [
        ("two-axis-diagonal", "diagonal, total swing"),
        ("two-axis-straight", "straight path"),
        (
            "two-axis-hoisting",
            "lowering 2.0 m to 1.2 m while travelling",
        ),
    ];
    now += "\n| example | samples | proven infeasible | proven by |\n| --- | --- | --- | --- |\n";
    for (name, what) in cases {
        let file = example_path(name);
        let (fast, _) = cli_json(&["plan", file.to_str().unwrap(), "--method", "fast"]);
        let (reference, _) = cli_json(&["plan", file.to_str().unwrap(), "--method", "reference"]);
        assert_eq!(
            fast["samples"], reference["samples"],
            "{name}: the methods disagree"
        );
        assert_eq!(fast["certificate"]["farkas"]["proven"], true, "{name}");
        now += &format!(
            "| `{name}` ({what}) | {} | {} | {} |\n",
            fast["samples"],
            fast["infeasible_samples"],
            fast["proven_by"].as_str().unwrap_or("an axis alone"),
        );
    }
    check("two-axes", now);
}

#[test]
fn the_robust_two_axis_figures_are_the_code_s() {
    let file = example_path("two-axis-robust");
    let (doc, code) = cli_json(&["plan", file.to_str().unwrap()]);
    assert_eq!(code, 0);
    let robust = &doc["robust"];
    let by = |doc: &Value| match doc["robust"]["lower_bound_by"].as_str().unwrap() {
        "line" => "the line".to_string(),
        axis => format!("axis {axis}"),
    };
    let mut now = format!(
        "Both axes arrive at sample {} ({} s); no plan holding the range on both axes arrives \
         in fewer than {} samples ({}'s relaxation, proven).\n\n\
         | axis | alone (samples) | its lower bound (samples) | model lengths | swing over the range (rad) | residual swing over the range (rad) |\n\
         | --- | --- | --- | --- | --- | --- |\n",
        doc["samples"],
        fixed(number(&doc, &["arrival_time"]), 2),
        robust["lower_bound_samples"],
        by(&doc),
    );
    for (a, name) in ["x", "y"].iter().enumerate() {
        let r = &robust[name];
        assert_eq!(r["lower_bound_proven"], true, "{name}");
        now += &format!(
            "| {name} | {} | {} | {} | {} | {} |\n",
            doc["alone_samples"][a],
            r["lower_bound_samples"],
            r["model_lengths"].as_array().unwrap().len(),
            fixed(number(r, &["max_swing"]), 4),
            fixed(number(r, &["max_residual_swing"]), 5),
        );
    }
    // The same file with the total swing, and on a straight path.
    now += "\n| the same with | samples | lower bound (samples) | total swing over the range (rad) | total residual over the range (rad) |\n\
            | --- | --- | --- | --- | --- |\n";
    let text = std::fs::read_to_string(&file).unwrap();
    for (limit, path) in [
        ("total", "free"),
        ("per_axis", "straight"),
        ("total", "straight"),
    ] {
        let changed = text.replace(
            "swing_limit = \"per_axis\"",
            &format!("swing_limit = \"{limit}\"\npath = \"{path}\""),
        );
        let file =
            std::env::temp_dir().join(format!("craneplan-readme-robust-{limit}-{path}.toml"));
        std::fs::write(&file, changed).unwrap();
        let (doc, code) = cli_json(&["plan", file.to_str().unwrap()]);
        assert_eq!((code, &doc["path"]), (0, &Value::from(path)));
        let r = &doc["robust"];
        // The total over the range: the proof of both axes together, or on the line the
        // line's (each axis's report is its share `|c_a|` of it, so the two in quadrature).
        let (swing, residual) = match path {
            "free" => (
                number(r, &["max_total_swing"]),
                number(r, &["max_total_residual_swing"]),
            ),
            _ => (
                number(r, &["x", "max_swing"]).hypot(number(r, &["y", "max_swing"])),
                number(r, &["x", "max_residual_swing"])
                    .hypot(number(r, &["y", "max_residual_swing"])),
            ),
        };
        now += &format!(
            "| `swing_limit = \"{limit}\"`, `path = \"{path}\"` | {} | {} ({}) | {} | {} |\n",
            doc["samples"],
            r["lower_bound_samples"],
            by(&doc),
            fixed(swing, 4),
            fixed(residual, 5),
        );
    }
    check("two-axes-robust", now);
}
