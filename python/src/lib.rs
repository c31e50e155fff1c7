//! `craneplan._native`: craneplan for Python (PyO3).
//!
//! Every answer crosses into Python as the JSON text the command line writes
//! (`craneplan plan --format json`, and likewise `compare`, `evaluate`, `simulate`), so a
//! report's `to_dict()` equals the command line's number for number by construction; the
//! package around this module (`python/craneplan/`) turns that text into objects and numpy
//! arrays. Planning runs with the interpreter released (`Python::detach`), so a thread pool
//! plans several moves at once. Bad input raises `ProblemError` (a `ValueError`) with the
//! command line's message; "no plan" is an answer, not an exception.

use craneplan::analysis::compare_axes::compare_axes;
use craneplan::analysis::evaluate::{self as judge, Columns, EvaluateOptions, Recording};
use craneplan::analysis::simulate::{
    self as simulation_run, spherical, ControllerKind, SimulationOptions,
};
use craneplan::analysis::{requirement, sensitivity as limit_costs};
use craneplan::io::problem_file::{self, Axes, ProblemFile};
use craneplan::io::recording_file;
use craneplan::io::report::plan_json::Answers;
use craneplan::io::report::{comparison, evaluation, plan_json, simulation, two_axes};
use craneplan::{Error, Method, PlanSettings};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Duration;

create_exception!(
    craneplan,
    ProblemError,
    PyValueError,
    "A problem, an option or a recording craneplan cannot use; the message is the command line's."
);

/// craneplan's error as a Python exception: bad input is a `ProblemError`, a failed write an
/// `OSError`.
fn raised(e: Error) -> PyErr {
    if e.is_invalid_input() {
        ProblemError::new_err(e.to_string())
    } else {
        PyOSError::new_err(e.to_string())
    }
}

/// A planning problem: the crane, the start, the target, the limits, the planner's settings
/// and what only simulation reads (masses, friction, gains, a disturbance); of one axis or
/// two (a file with values written `[x, y]`).
#[pyclass(frozen, module = "craneplan._native")]
struct Problem {
    axes: Axes,
}

impl Problem {
    /// The problem of one axis, for what two axes do not have in Python yet (`what`).
    fn one_axis(&self, what: &str) -> PyResult<&ProblemFile> {
        match &self.axes {
            Axes::One(file) => Ok(file),
            Axes::Two(_) => Err(ProblemError::new_err(format!(
                "{what} is not available for two-axis problems in Python yet (plan, \
                 compare, evaluate, simulate open loop, from_dict and to_dict are)"
            ))),
        }
    }
}

#[pymethods]
impl Problem {
    /// Reads and validates the problem file (TOML) at `path`.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let axes = problem_file::load_axes(&path).map_err(raised)?;
        Ok(Problem { axes })
    }

    /// Reads and validates a problem given as JSON text: the file's tables and keys, nested.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let in_tree = |error| {
            raised(Error::ProblemFile {
                path: PathBuf::from("problem"),
                error: Box::new(error),
            })
        };
        let tree: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            ProblemError::new_err(format!("problem: not a JSON table of tables: {e}"))
        })?;
        let axes = problem_file::from_tree_axes(&tree).map_err(in_tree)?;
        Ok(Problem { axes })
    }

    /// The problem's tables and keys as JSON text, defaults included; a two-axis problem's
    /// values of each axis written `[x, y]`.
    fn to_json(&self) -> String {
        match &self.axes {
            Axes::One(file) => problem_file::to_tree(file).to_string(),
            Axes::Two(two) => problem_file::to_tree_two_axes(two).to_string(),
        }
    }

    fn __repr__(&self) -> String {
        let file = match &self.axes {
            Axes::One(file) => file,
            Axes::Two(two) => {
                let [x, y] = &two.axes;
                let to = |a: &craneplan::Problem| match a.target.position {
                    Some(x_f) => format!("{x_f} m"),
                    None => format!("{} m/s", a.target.end_velocity()),
                };
                return format!(
                    "Problem(two axes, rope_length={} m, from ({} m, {} m) to ({}, {}), \
                     sample_period={} s)",
                    x.crane.rope_length,
                    x.start.position,
                    y.start.position,
                    to(x),
                    to(y),
                    x.planner.sample_period
                );
            }
        };
        let p = &file.problem;
        let target = match (p.target.position, p.target.velocity) {
            (Some(x_f), _) => format!("from {} m to {} m", p.start.position, x_f),
            (None, v_f) => format!(
                "from {} m/s to {} m/s",
                p.start.velocity,
                v_f.unwrap_or(0.0)
            ),
        };
        format!(
            "Problem(rope_length={} m, {target}, sample_period={} s)",
            p.crane.rope_length, p.planner.sample_period
        )
    }
}

/// The planning settings of `method` ("fast" or "reference") and an optional time limit (s).
fn settings(method: &str, time_limit: Option<f64>) -> PyResult<PlanSettings> {
    let method = match method {
        "fast" => Method::Fast,
        "reference" => Method::Reference,
        other => {
            return Err(ProblemError::new_err(format!(
                "method = \"{other}\": must be \"fast\" or \"reference\""
            )))
        }
    };
    let mut settings = PlanSettings::with_method(method);
    settings.time_limit = match time_limit {
        None => None,
        Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => {
            return Err(ProblemError::new_err(format!(
                "time_limit = {s}: must be a finite number of seconds > 0"
            )))
        }
    };
    Ok(settings)
}

/// Plans `problem`; returns the JSON of `craneplan plan --format json` (with
/// `--sensitivity` when `sensitivity`), the requirement check included.
#[pyfunction]
#[pyo3(signature = (problem, method = "fast", time_limit = None, sensitivity = false))]
fn plan(
    py: Python<'_>,
    problem: &Problem,
    method: &str,
    time_limit: Option<f64>,
    sensitivity: bool,
) -> PyResult<String> {
    let settings = settings(method, time_limit)?;
    let p = match &problem.axes {
        Axes::One(file) => &file.problem,
        Axes::Two(two) => {
            return py
                .detach(|| {
                    let plan = craneplan::plan_two_axes(two, &settings)?;
                    let checked = requirement::check_two_axes(two, &settings, &plan)?;
                    let savings = match sensitivity {
                        true => Some(limit_costs::sensitivity_two_axes(two, &settings, &plan)?),
                        false => None,
                    };
                    let answers = Answers {
                        requirement: checked.as_ref(),
                        sensitivity: savings.as_ref(),
                    };
                    Ok(two_axes::two_axis_json(&plan, two, answers))
                })
                .map_err(raised)
        }
    };
    py.detach(|| {
        let plan = craneplan::plan_with(p, &settings)?;
        let checked = requirement::check(p, &settings, &plan)?;
        let savings = match sensitivity {
            true => Some(limit_costs::sensitivity(p, &settings, &plan)?),
            false => None,
        };
        let answers = Answers {
            requirement: checked.as_ref(),
            sensitivity: savings.as_ref(),
        };
        Ok(plan_json::plan_json_with(&plan, &p.limits, answers))
    })
    .map_err(raised)
}

/// Compares the plan with the baselines; returns the JSON of `craneplan compare --format json`.
#[pyfunction]
#[pyo3(signature = (problem, method = "fast", time_limit = None))]
fn compare(
    py: Python<'_>,
    problem: &Problem,
    method: &str,
    time_limit: Option<f64>,
) -> PyResult<String> {
    let settings = settings(method, time_limit)?;
    let p = match &problem.axes {
        Axes::One(file) => &file.problem,
        Axes::Two(two) => {
            let methods = py.detach(|| compare_axes(two, &settings)).map_err(raised)?;
            return Ok(two_axes::comparison_json(&methods));
        }
    };
    let result = py
        .detach(|| craneplan::analysis::compare::compare(p, &settings))
        .map_err(raised)?;
    Ok(comparison::comparison_json(&result))
}

/// The recording of a CSV file or of columns (name to values, the CSV's column names).
fn recording(
    csv: Option<PathBuf>,
    columns: Option<HashMap<String, Vec<f64>>>,
) -> PyResult<Recording> {
    match (csv, columns) {
        (Some(path), None) => recording_file::load(&path).map_err(raised),
        (None, Some(mut named)) => {
            let mut take = |name: &str| named.remove(name);
            let missing = |name: &str| {
                ProblemError::new_err(format!("trajectory: the column {name} is required"))
            };
            let columns = Columns {
                t: take("t").ok_or_else(|| missing("t"))?,
                x: take("x").ok_or_else(|| missing("x"))?,
                v: take("v"),
                theta: take("theta"),
                omega: take("omega"),
                theta2: take("theta2"),
                omega2: take("omega2"),
                a: take("a"),
                jerk: take("jerk"),
                rope_length: take("rope_length"),
                rope_rate: take("rope_rate"),
            };
            if let Some(unknown) = named.keys().min() {
                return Err(ProblemError::new_err(format!(
                    "trajectory: unknown column {unknown}: the columns are t, x, v, theta, \
                     omega, theta2, omega2, a, jerk, rope_length, rope_rate"
                )));
            }
            Recording::new(columns).map_err(raised)
        }
        _ => Err(ProblemError::new_err(
            "trajectory: give either a CSV path or columns, not both",
        )),
    }
}

/// Judges a recorded motion against the problem; returns the JSON of
/// `craneplan evaluate --format json`.
#[pyfunction]
#[pyo3(signature = (problem, csv = None, columns = None, position_tolerance = judge::DEFAULT_POSITION_TOLERANCE, velocity_tolerance = judge::DEFAULT_VELOCITY_TOLERANCE, method = "fast", time_limit = None))]
#[allow(clippy::too_many_arguments)]
fn evaluate(
    py: Python<'_>,
    problem: &Problem,
    csv: Option<PathBuf>,
    columns: Option<HashMap<String, Vec<f64>>>,
    position_tolerance: f64,
    velocity_tolerance: f64,
    method: &str,
    time_limit: Option<f64>,
) -> PyResult<String> {
    let settings = settings(method, time_limit)?;
    let options = EvaluateOptions {
        position_tolerance,
        velocity_tolerance,
    };
    if let Axes::Two(two) = &problem.axes {
        let recordings = match (csv, columns) {
            (Some(path), None) => recording_file::load_two_axes(&path).map_err(raised)?,
            (None, Some(named)) => {
                // The second axis's columns are `y` and the `_y` ones; `t` and the rope's
                // are both axes'.
                let mut axes: [HashMap<String, Vec<f64>>; 2] = Default::default();
                for (name, values) in named {
                    let (axis, own) = match name.as_str() {
                        "y" => (1, "x".to_string()),
                        "t" | "rope_length" | "rope_rate" => {
                            axes[1].insert(name.clone(), values.clone());
                            (0, name)
                        }
                        other => match other.strip_suffix("_y") {
                            Some(base) => (1, base.to_string()),
                            None => (0, name),
                        },
                    };
                    axes[axis].insert(own, values);
                }
                let [x, y] = axes;
                [recording(None, Some(x))?, recording(None, Some(y))?]
            }
            _ => {
                return Err(ProblemError::new_err(
                    "trajectory: give either a CSV path or columns, not both",
                ))
            }
        };
        let verdict = py
            .detach(|| {
                let plan = craneplan::plan_two_axes(two, &settings)?;
                judge::two_axes::evaluate_two_axes_with_plan(two, &recordings, &options, &plan)
            })
            .map_err(raised)?;
        return Ok(evaluation::two_axis_evaluation_json(&verdict));
    }
    let recording = recording(csv, columns)?;
    let p = &problem.one_axis("evaluate")?.problem;
    let verdict = py
        .detach(|| judge::evaluate(p, &recording, &options, &settings))
        .map_err(raised)?;
    Ok(evaluation::evaluation_json(&verdict))
}

/// Plans, then simulates the plan on the nonlinear crane; returns the JSON of
/// `craneplan simulate --format json`.
#[pyfunction]
#[pyo3(signature = (problem, controller = "open_loop", method = "fast", time_limit = None, replan_period = None))]
fn simulate(
    py: Python<'_>,
    problem: &Problem,
    controller: &str,
    method: &str,
    time_limit: Option<f64>,
    replan_period: Option<f64>,
) -> PyResult<String> {
    let settings = settings(method, time_limit)?;
    let controller = match controller {
        "open_loop" => ControllerKind::OpenLoop,
        "pd" => ControllerKind::Pd,
        "replan" => ControllerKind::Replan,
        other => {
            return Err(ProblemError::new_err(format!(
                "controller = \"{other}\": must be \"open_loop\", \"pd\" or \"replan\""
            )))
        }
    };
    if let Axes::Two(two) = &problem.axes {
        if controller != ControllerKind::OpenLoop || replan_period.is_some() {
            return Err(ProblemError::new_err(
                "simulate on two axes: the spherical pendulum, open loop only \
                 (controller = \"open_loop\", no replan_period)",
            ));
        }
        spherical::check_model(two, "problem").map_err(raised)?;
        return py.detach(|| {
            let plan = craneplan::plan_two_axes(two, &settings).map_err(raised)?;
            Ok(match plan.optimal() {
                Some(optimal) => {
                    let [x, y] = &optimal.axes;
                    let run = spherical::run_spherical(two, [&x.trajectory, &y.trajectory]);
                    two_axes::simulation_json(&run)
                }
                None => two_axes::two_axis_json(&plan, two, Answers::default()),
            })
        });
    }
    let options = SimulationOptions {
        controller,
        replan_period,
        ..SimulationOptions::default()
    };
    let file = problem.one_axis("simulate")?;
    let outcome = py
        .detach(|| simulation_run::simulate(&file.problem, &file.setup, &options, &settings))
        .map_err(raised)?;
    Ok(match &outcome.simulation {
        Some(sim) => simulation::simulation_json(sim, None),
        None => simulation::no_plan_json(&outcome.plan),
    })
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ProblemError", m.py().get_type::<ProblemError>())?;
    m.add("__version__", craneplan::VERSION)?;
    m.add_class::<Problem>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    Ok(())
}
