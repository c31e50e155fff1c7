//! The README's figures, checked: every block between `<!-- figures: NAME -->` and
//! `<!-- end -->` is regenerated here from the code and must match the README exactly, and
//! the problem-file reference must be the schema's. When a figure moves, the test fails and
//! prints the block as it is now, to paste into the README.
//!
//! `README_BLESS=1 cargo test --release --test readme` writes the blocks as they are now into
//! the README instead (after a change that moves a figure on purpose).
//!
//! Timings are not figures of this kind (they depend on the machine): the README quotes them
//! from `cargo bench --bench plan` with the date of the run.

mod common;

use common::{craneplan, example, example_at, example_path, json};
use craneplan::analysis::compare::compare;
use craneplan::analysis::simulate::{simulate, ControllerKind, SimulationOptions};
use craneplan::io::problem_file;
use craneplan::numbers::{fixed, sci, significant};
use craneplan::planner::search::Infeasibility;
use craneplan::problem::SwingModel;
use craneplan::{plan_by, Method, Plan, PlanSettings, Problem};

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

fn percent(value: f64) -> String {
    format!("{} %", significant(100.0 * value, 2))
}

fn certificate(plan: &Plan) -> (usize, Option<Infeasibility>, f64) {
    let o = plan.optimal().expect("optimal");
    let c = &o.certificate;
    (c.samples, c.infeasibility, c.limit_slack)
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
    for (name, t, paper) in cases {
        let p = example_at(name, t);
        let (fast, reference) = (
            plan_by(&p, Method::Fast).unwrap(),
            plan_by(&p, Method::Reference).unwrap(),
        );
        let (n_fast, below_fast, slack_fast) = certificate(&fast);
        let (n_ref, below_ref, slack_ref) = certificate(&reference);
        assert_eq!(n_fast, n_ref, "{name} at T = {t}: the methods disagree");
        for below in [below_fast, below_ref] {
            assert!(
                below.expect("N* − 1 has evidence").farkas.proven,
                "{name} {t}"
            );
        }
        let shortfall = |b: Option<Infeasibility>| {
            b.and_then(|b| b.limit_shortfall)
                .map_or("none".into(), percent)
        };
        let arrival = fast.arrival_time().unwrap();
        let bold = if paper.contains('.') && !paper.contains('(') {
            "**"
        } else {
            ""
        };
        now += &format!(
            "| {name} | {t} | {n_fast} | {bold}{}{bold} | {paper} | {} / {} | {} / {} | {} / {} |\n",
            fixed(arrival, 2),
            reference.stats.lp_solves,
            fast.stats.lp_solves,
            shortfall(below_ref),
            shortfall(below_fast),
            percent(slack_ref),
            percent(slack_fast),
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
        let p = example(name);
        let c = compare(&p, &PlanSettings::default()).unwrap();
        let mark = |ok: bool| if ok { "yes" } else { "**no**" };
        for m in &c.methods {
            let x = &m.metrics;
            let jerk = x.max_jerk.map_or("unbounded".into(), |j| fixed(j, 3));
            let c4 = if p.limits.jerk.is_none() {
                "(no limit)".to_string()
            } else {
                mark(m.satisfies.jerk).to_string()
            };
            let label = match (m.name, p.limits.jerk) {
                ("mttp", Some(_)) => "minimum-time plan, jerk ≤ 2".to_string(),
                _ => m.label.to_string(),
            };
            now += &format!(
                "| {label} | {} | {} | {} | {} | {jerk} | {} | {} | {} | {c4} |\n",
                fixed(x.arrival_time, 2),
                fixed(x.max_swing.to_degrees(), 3),
                fixed(x.max_velocity, 3),
                fixed(x.max_acceleration, 3),
                mark(m.satisfies.swing),
                mark(m.satisfies.velocity),
                mark(m.satisfies.acceleration),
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

/// The simulation of `name` at `t` (`None`: the file's), with `controller`, `nonlinear`
/// plans refined for eq. (1).
fn simulated(name: &str, t: Option<f64>, controller: ControllerKind, nonlinear: bool) -> String {
    let loaded = problem_file::load_with_setup(&example_path(name)).unwrap();
    let mut p: Problem = loaded.problem;
    if let Some(t) = t {
        p.planner.sample_period = t;
    }
    if nonlinear {
        p.planner.model = SwingModel::Nonlinear;
    }
    let options = SimulationOptions {
        controller,
        ..SimulationOptions::default()
    };
    let outcome = simulate(&p, &loaded.setup, &options, &PlanSettings::default()).unwrap();
    let sim = outcome.simulation.expect("a plan to simulate");
    let case = if nonlinear {
        format!("{name}, `planner.model = \"nonlinear\"`")
    } else {
        name.to_string()
    };
    let controller = controller.name();
    let arrival = sim.arrival_time.map_or("never".into(), |a| fixed(a, 3));
    format!(
        "| {case} | {controller} | {} | {} | {arrival} | {} | {} | {} |\n",
        p.planner.sample_period,
        fixed(sim.planned_arrival_time, 2),
        fixed(sim.max_swing, 6),
        sci(sim.residual_swing, 3),
        if sim.passed { "0" } else { "1" }
    )
}

#[test]
fn the_simulation_table_is_the_code_s() {
    let mut now = String::from(
        "| case | controller | T (s) | planned (s) | arrival (s) | max \\|θ\\| (rad) | residual swing (rad) | exit code |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let open = ControllerKind::OpenLoop;
    now += &simulated("paper-simulation", None, open, false);
    now += &simulated("paper-simulation", Some(0.1), open, false);
    now += &simulated("paper-simulation-jerk", None, open, false);
    now += &simulated("paper-simulation", Some(0.1), open, true);
    now += &simulated("paper-simulation", None, open, true);
    now += &simulated("paper-experiment", None, ControllerKind::Pd, false);
    now += &simulated("paper-experiment-jerk", None, ControllerKind::Pd, false);
    check("simulate", now);
}

#[test]
fn the_nonlinear_table_is_the_code_s() {
    let mut now = String::from(
        "| case (nonlinear) | T (s) | small-angle arrival | nonlinear arrival | linearizations | LPs |\n\
         | --- | --- | --- | --- | --- | --- |\n",
    );
    for (name, t) in [
        ("paper-simulation", 0.1),
        ("paper-simulation", 0.02),
        ("paper-simulation-jerk", 0.02),
        ("paper-experiment", 0.02),
        ("paper-moving-start", 0.02),
    ] {
        let mut p = example_at(name, t);
        p.planner.model = SwingModel::Nonlinear;
        let plan = craneplan::plan(&p).unwrap();
        let o = plan.optimal().expect("a nonlinear plan");
        let report = o.nonlinear.expect("refined");
        let linear = craneplan::numbers::grid_time(report.linear_samples, t);
        now += &format!(
            "| {name} | {t} | {} | {} | {} | {} |\n",
            fixed(linear, 2),
            fixed(plan.arrival_time().unwrap(), 2),
            report.iterations,
            plan.stats.lp_solves
        );
    }
    check("nonlinear", now);
}
