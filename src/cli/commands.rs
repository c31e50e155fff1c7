//! What each command does: read, plan, write the report (and the plot), and the exit code.
//!
//! Exit codes: 0 success; 1 no plan, a failed operation, or (evaluate, simulate) a motion
//! that breaks a limit or does not arrive; 2 invalid usage or input.

use super::args::{
    Controller, Controllers, Format, MethodArg, OutputArgs, PlanningArgs, ReportFormat,
};
use super::progress;
use craneplan::analysis::compare::{compare, label};
use craneplan::analysis::compare_axes::compare_axes;
use craneplan::analysis::evaluate::{self, EvaluateOptions, Recording};
use craneplan::analysis::requirement::{self, RequirementCheck};
use craneplan::analysis::sensitivity;
use craneplan::analysis::simulate::{self, SimulationOptions};
use craneplan::crane::double_pendulum::DoublePendulum;
use craneplan::io::plot::two_axes::{
    plot_comparison, plot_two_axes, ComparisonFigure, TwoAxisFigure,
};
use craneplan::io::plot::{self, Figure, Sensitivity, Series, Stroke};
use craneplan::io::report::plan_json::Answers;
use craneplan::io::report::{
    comparison, csv, evaluation, plan_json, plan_table, simulation, two_axes,
};
use craneplan::io::{batch as batch_io, problem_file, recording_file, write};
use craneplan::numbers::approx;
use craneplan::problem::{PathShape, SwingLimit};
use craneplan::{Error, Method, PlanSettings, Problem, Trajectory, TwoAxisProblem};
use rayon::prelude::*;
use std::path::Path;
use std::process::ExitCode;
use std::time::Duration;

/// An error with the exit code it earns: 2 for bad input, 1 for a failed operation.
pub struct Failure(pub Error);

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure(e)
    }
}

impl Failure {
    /// 2 for bad input, 1 for a failed write.
    pub fn code(&self) -> u8 {
        if self.0.is_invalid_input() {
            2
        } else {
            1
        }
    }
}

type Outcome = Result<ExitCode, Failure>;

fn exit(ok: bool) -> ExitCode {
    ExitCode::from(if ok { 0 } else { 1 })
}

/// The planning settings of the command's options.
fn settings(args: &PlanningArgs) -> Result<PlanSettings, Error> {
    let time_limit = match args.time_limit {
        None => None,
        Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => {
            return Err(Error::invalid_option(
                "--time-limit",
                approx(s),
                "must be a finite number of seconds > 0",
            ))
        }
    };
    let mut settings = PlanSettings::with_method(match args.method {
        MethodArg::Fast => Method::Fast,
        MethodArg::Reference => Method::Reference,
    });
    settings.time_limit = time_limit;
    settings.observer = progress::observer(args.verbose);
    Ok(settings)
}

/// Refuses a plot path with an unknown extension, or the same path for the plot and the
/// report, before any work is done.
fn check_outputs(output: &OutputArgs) -> Result<(), Error> {
    if let Some(p) = &output.plot {
        plot::check_path(p)?;
        if let Some(o) = &output.output {
            if write::same_destination(p, o) {
                return Err(Error::invalid_option(
                    "--plot",
                    p.display(),
                    format!("names the same file as --output {}", o.display()),
                ));
            }
        }
    }
    Ok(())
}

/// Prints `text`, or writes it to `--output`. A reader that closes standard output early
/// (`craneplan plan ... | head`) has read what it wanted: that is not an error.
fn emit(text: &str, output: &OutputArgs) -> Result<(), Failure> {
    let path = output.output.as_deref().unwrap_or(Path::new("-"));
    match write::write_atomic(path, text) {
        Err(Error::Output { source, .. })
            if source.kind() == std::io::ErrorKind::BrokenPipe && output.output.is_none() =>
        {
            Ok(())
        }
        result => Ok(result?),
    }
}

/// Draws `figure` to `--plot`, or says on standard error that nothing was drawn.
fn draw(output: &OutputArgs, figure: Option<Figure>) -> Result<(), Failure> {
    match (&output.plot, figure) {
        (Some(path), Some(figure)) => Ok(plot::plot(path, &figure)?),
        (Some(path), None) => {
            eprintln!(
                "craneplan: --plot {}: nothing written (there is no plan to draw)",
                path.display()
            );
            Ok(())
        }
        (None, _) => Ok(()),
    }
}

/// Writes a plan's report `text`, or, without a plan (`message` says why), says why on
/// standard error and writes the report only as JSON (which says it too). Whether there was a
/// plan.
fn emit_plan(
    file: &Path,
    format: Format,
    output: &OutputArgs,
    text: &str,
    message: Option<String>,
) -> Result<bool, Failure> {
    let planned = message.is_none();
    if !planned {
        no_plan(file, message);
    }
    if planned || format == Format::Json {
        emit(text, output)?;
    }
    Ok(planned)
}

fn no_plan(file: &Path, message: Option<String>) {
    let msg = message.unwrap_or_else(|| "no plan".into());
    eprintln!("craneplan: {}: {msg}", file.display());
}

/// `craneplan plan`.
pub fn plan(
    file: &Path,
    format: Format,
    with_sensitivity: bool,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    let problem = match problem_file::load_axes(file)? {
        problem_file::Axes::One(file) => file.problem,
        problem_file::Axes::Two(problem) => {
            return plan_two_axes(file, &problem, format, with_sensitivity, output, args)
        }
    };
    check_outputs(output)?;
    let settings = settings(args)?;
    let plan = craneplan::plan_with(&problem, &settings)?;
    let requirement = requirement::check(&problem, &settings, &plan)?;
    let sensitivity = match with_sensitivity {
        true => Some(sensitivity::sensitivity(&problem, &settings, &plan)?),
        false => None,
    };
    drop(settings);
    let answers = Answers {
        requirement: requirement.as_ref(),
        sensitivity: sensitivity.as_ref(),
    };
    let title = match plan.arrival_time() {
        Some(t) => format!(
            "{}: minimum-time plan, arrives at {} s",
            file.display(),
            approx(t)
        ),
        None => String::new(),
    };
    let series: Vec<Series> = plan
        .trajectory()
        .map(|tr| Series::solid(label("mttp"), tr))
        .into_iter()
        .collect();
    let robust = plan.optimal().and_then(|o| o.robust.as_ref());
    let mut curves = Vec::new();
    if let Some(r) = robust {
        curves.push((label("mttp"), &r.lengths[..], &r.residual[..]));
        if let Some(nominal) = &r.nominal_residual {
            curves.push((label("nominal"), &r.lengths[..], &nominal[..]));
        }
    }
    let sensitivity = robust.map(|r| Sensitivity {
        curves: &curves,
        limit: r.residual_swing_limit,
    });
    let figure = plan.trajectory().map(|_| Figure {
        title: &title,
        series: &series,
        limits: &problem.limits,
        target: problem.target.position,
        sensitivity: sensitivity.as_ref(),
    });
    draw(output, figure)?;
    let text = match (format, plan.trajectory()) {
        (Format::Json, _) => plan_json::plan_json_with(&plan, &problem.limits, answers),
        (Format::Csv, Some(tr)) => csv::trajectory_csv(tr),
        (Format::Table, _) | (Format::Csv, None) => {
            plan_table::plan_table(&plan, &problem, answers)
        }
    };
    let optimal = emit_plan(file, format, output, &text, plan.message())?;
    if !optimal && format != Format::Json {
        return Ok(exit(false));
    }
    Ok(exit(optimal && requirement_met(file, requirement.as_ref())))
}

/// `craneplan plan` on a two-axis problem.
fn plan_two_axes(
    file: &Path,
    problem: &TwoAxisProblem,
    format: Format,
    with_sensitivity: bool,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    check_outputs(output)?;
    let settings = settings(args)?;
    let plan = craneplan::plan_two_axes(problem, &settings)?;
    let requirement = requirement::check_two_axes(problem, &settings, &plan)?;
    let sensitivity = match with_sensitivity {
        true => Some(sensitivity::sensitivity_two_axes(
            problem, &settings, &plan,
        )?),
        false => None,
    };
    let answers = Answers {
        requirement: requirement.as_ref(),
        sensitivity: sensitivity.as_ref(),
    };
    match (&output.plot, plan.optimal(), plan.arrival_time()) {
        (Some(path), Some(optimal), Some(t)) => {
            let [x, y] = &problem.axes;
            let title = format!(
                "{}: both axes arrive at {} s (swing limit {}, path {})",
                file.display(),
                approx(t),
                problem.swing_limit.name(),
                problem.path.name()
            );
            let figure = TwoAxisFigure {
                title: &title,
                trajectories: [&optimal.axes[0].trajectory, &optimal.axes[1].trajectory],
                rope_length: x.crane.rope_length,
                swing_limit: x.limits.swing_angle,
                velocity_limits: [x.limits.velocity, y.limits.velocity],
                acceleration_limits: [x.limits.acceleration, y.limits.acceleration],
                target: x.target.position.zip(y.target.position),
            };
            plot_two_axes(path, &figure)?;
        }
        (Some(_), _, _) => draw(output, None)?,
        (None, _, _) => {}
    }
    let text = match (format, plan.optimal()) {
        (Format::Json, _) => two_axes::two_axis_json(&plan, problem, answers),
        (Format::Csv, Some(optimal)) => two_axes::two_axis_csv(optimal),
        (Format::Table, _) | (Format::Csv, None) => {
            two_axes::two_axis_table(&plan, problem, answers)
        }
    };
    let optimal = emit_plan(file, format, output, &text, plan.message())?;
    if !optimal && format != Format::Json {
        return Ok(exit(false));
    }
    Ok(exit(optimal && requirement_met(file, requirement.as_ref())))
}

/// Whether `requirement` is met (or there is none); says why not on standard error.
fn requirement_met(file: &Path, requirement: Option<&RequirementCheck>) -> bool {
    let Some(r) = requirement.filter(|r| !r.met) else {
        return true;
    };
    let verdict = match r.proven {
        Some(false) => "no plan was found that arrives",
        _ => "the move cannot arrive",
    };
    eprintln!(
        "craneplan: {}: {verdict} within requirement.arrival_time = {} s",
        file.display(),
        approx(r.arrival_time)
    );
    false
}

/// `craneplan compare` on a two-axis problem.
fn compare_two_axes(
    file: &Path,
    problem: &TwoAxisProblem,
    format: Format,
    trajectories: Option<&Path>,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    check_outputs(output)?;
    let methods = compare_axes(problem, &settings(args)?)?;
    if let Some(path) = &output.plot {
        let x = &problem.axes[0];
        let title = format!("{}: both axes, every method", file.display());
        let figure = ComparisonFigure {
            title: &title,
            methods: methods
                .iter()
                .filter_map(|m| Some((m.name, m.trajectories.as_ref()?.axes())))
                .collect(),
            rope_length: x.crane.rope_length,
            swing_limit: x.limits.swing_angle,
            target: x.target.position.zip(problem.axes[1].target.position),
        };
        plot_comparison(path, &figure)?;
    }
    if let Some(dir) = trajectories {
        write::write_set(dir, &two_axes::comparison_files(&methods))?;
    }
    let text = match format {
        Format::Json => two_axes::comparison_json(&methods),
        Format::Csv => two_axes::comparison_csv(&methods),
        Format::Table => two_axes::comparison_table(&methods, problem),
    };
    emit(&text, output)?;
    // The exit code is the problem's own mode's: whether it has a plan.
    let own = match (problem.swing_limit, problem.path) {
        (_, PathShape::Straight) => "straight",
        (SwingLimit::PerAxis, _) => "per_axis",
        _ => "total",
    };
    let planned = methods
        .iter()
        .any(|m| m.name == own && m.arrival_time.is_some());
    Ok(exit(planned))
}

/// `craneplan compare`.
pub fn compare_methods(
    file: &Path,
    format: Format,
    trajectories: Option<&Path>,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    let problem = match problem_file::load_axes(file)? {
        problem_file::Axes::One(file) => file.problem,
        problem_file::Axes::Two(problem) => {
            return compare_two_axes(file, &problem, format, trajectories, output, args)
        }
    };
    check_outputs(output)?;
    let result = {
        let settings = settings(args)?;
        compare(&problem, &settings)?
    };
    let sampled = result.trajectories(&problem);
    if let Some(dir) = trajectories {
        let files: Vec<(String, String)> = sampled
            .iter()
            .map(|(name, tr)| (format!("{name}.csv"), csv::trajectory_csv(tr)))
            .collect();
        write::write_set(dir, &files)?;
    }
    let series: Vec<Series> = sampled
        .iter()
        .map(|(name, tr)| Series::solid(label(name), tr))
        .collect();
    let mttp = result.methods.iter().find(|m| m.name == "mttp");
    let title = match mttp {
        Some(m) => format!(
            "{}: every method; the minimum-time plan arrives at {} s",
            file.display(),
            approx(m.metrics.arrival_time)
        ),
        None => format!("{}: every method; no minimum-time plan", file.display()),
    };
    let curves: Vec<(&str, &[f64], &[f64])> = result
        .methods
        .iter()
        .filter_map(|m| {
            let r = m.range.as_ref()?;
            Some((label(m.name), &r.lengths[..], &r.residual[..]))
        })
        .collect();
    let sensitivity = problem.robust.as_ref().map(|r| Sensitivity {
        curves: &curves,
        limit: r.residual_swing,
    });
    let figure = (!series.is_empty()).then(|| Figure {
        title: &title,
        series: &series,
        limits: &problem.limits,
        target: problem.target.position,
        sensitivity: sensitivity.as_ref().filter(|_| !curves.is_empty()),
    });
    draw(output, figure)?;
    let text = match format {
        Format::Table => comparison::comparison_table(&result),
        Format::Json => comparison::comparison_json(&result),
        Format::Csv => comparison::comparison_csv(&result),
    };
    emit(&text, output)?;
    if mttp.is_none() {
        eprintln!(
            "craneplan: {}: no minimum-time plan (see the notes)",
            file.display()
        );
    }
    Ok(exit(mttp.is_some()))
}

/// `craneplan evaluate`.
pub fn evaluate_recording(
    file: &Path,
    run: &Path,
    format: ReportFormat,
    options: &EvaluateOptions,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    let problem = match problem_file::load_axes(file)? {
        problem_file::Axes::One(loaded) => loaded.problem,
        problem_file::Axes::Two(problem) => {
            return evaluate_two_axes(&problem, run, format, options, output, args)
        }
    };
    options.validate()?;
    check_outputs(output)?;
    let recording = recording_file::load(run)?;
    let plan = {
        let settings = settings(args)?;
        craneplan::plan_with(&problem, &settings)?
    };
    let verdict = evaluate::evaluate_with_plan(&problem, &recording, options, &plan)?;
    let recorded = recorded_trajectory(&recording, &problem);
    let mut series = vec![Series::solid("recording", &recorded)];
    if let Some(tr) = plan.trajectory() {
        series.push(Series {
            name: label("mttp"),
            trajectory: tr,
            stroke: Stroke::Dashed,
        });
    }
    let arrival = match verdict.arrival_time {
        Some(t) => format!("arrives at {} s", approx(t)),
        None => "never arrives".to_string(),
    };
    let minimum = match verdict.minimum_time {
        Some(t) => format!(" (minimum {} s)", approx(t)),
        None => String::new(),
    };
    let title = format!(
        "{} against {}: {arrival}{minimum}, {}",
        run.display(),
        file.display(),
        if verdict.passed { "passed" } else { "failed" }
    );
    let figure = Figure {
        title: &title,
        series: &series,
        limits: &problem.limits,
        target: problem.target.position,
        sensitivity: None,
    };
    draw(output, Some(figure))?;
    let report = match format {
        ReportFormat::Table => evaluation::evaluation_table(&verdict),
        ReportFormat::Json => evaluation::evaluation_json(&verdict),
    };
    emit(&report, output)?;
    Ok(exit(verdict.passed))
}

/// `craneplan evaluate` on a two-axis problem: both axes' columns of one recording, against
/// the minimum time of both.
fn evaluate_two_axes(
    problem: &TwoAxisProblem,
    run: &Path,
    format: ReportFormat,
    options: &EvaluateOptions,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    options.validate()?;
    check_outputs(output)?;
    if output.plot.is_some() {
        return Err(Error::invalid_option(
            "--plot",
            "(two axes)",
            "evaluate does not draw two axes yet: leave out --plot (plan --plot draws a \
             two-axis plan)",
        )
        .into());
    }
    let recordings = recording_file::load_two_axes(run)?;
    let plan = craneplan::plan_two_axes(problem, &settings(args)?)?;
    let verdict =
        evaluate::two_axes::evaluate_two_axes_with_plan(problem, &recordings, options, &plan)?;
    let report = match format {
        ReportFormat::Table => evaluation::two_axis_evaluation_table(&verdict),
        ReportFormat::Json => evaluation::two_axis_evaluation_json(&verdict),
    };
    emit(&report, output)?;
    Ok(exit(verdict.passed))
}

/// The recording as a trajectory to draw, its swing simulated when it was not recorded (both
/// angles on the double pendulum).
fn recorded_trajectory(recording: &Recording, problem: &Problem) -> Trajectory {
    let mut r = recording.clone();
    let (theta2, omega2) = match DoublePendulum::of(&problem.crane) {
        Some(_) if r.payload.is_some() => {
            let (theta2, omega2) = r.payload.clone().unzip();
            (theta2, omega2)
        }
        Some(double) => {
            let [theta, omega, theta2, omega2] =
                evaluate::derive::double_pendulum_swing(&r, problem, &double);
            (r.theta, r.omega) = (theta, omega);
            (Some(theta2), Some(omega2))
        }
        None => {
            r.simulate_swing(problem);
            (None, None)
        }
    };
    Trajectory {
        t: r.t,
        x: r.x,
        v: r.v,
        theta: r.theta,
        omega: r.omega,
        theta2,
        omega2,
        a: r.a,
        rope_length: None,
        rope_rate: None,
        jerk: r.jerk,
    }
}

/// `craneplan simulate` on a two-axis problem: the plan, then the spherical pendulum open
/// loop.
fn simulate_two_axes(
    file: &Path,
    problem: &TwoAxisProblem,
    controllers: Controllers,
    format: Format,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    let refused = [
        (
            controllers.controller != Controller::OpenLoop,
            "--controller",
            "open-loop only",
        ),
        (controllers.versus.is_some(), "--versus", "not yet"),
        (
            controllers.replan_period.is_some(),
            "--replan-period",
            "not yet",
        ),
        (output.plot.is_some(), "--plot", "not yet"),
    ];
    if let Some((_, what, rule)) = refused.iter().find(|r| r.0) {
        return Err(Error::invalid_option(
            what,
            file.display(),
            format!("simulate on two axes: {rule} (the spherical pendulum, open loop)"),
        )
        .into());
    }
    craneplan::analysis::simulate::spherical::check_model(problem, &file.display().to_string())?;
    let plan = craneplan::plan_two_axes(problem, &settings(args)?)?;
    let Some(optimal) = plan.optimal() else {
        no_plan(file, plan.message());
        if format == Format::Json {
            emit(
                &two_axes::two_axis_json(&plan, problem, Answers::default()),
                output,
            )?;
        }
        return Ok(exit(false));
    };
    let trajectories = [&optimal.axes[0].trajectory, &optimal.axes[1].trajectory];
    let run = craneplan::analysis::simulate::spherical::run_spherical(problem, trajectories);
    let text = match format {
        Format::Json => two_axes::simulation_json(&run),
        Format::Table | Format::Csv => two_axes::simulation_table(&run, problem),
    };
    emit(&text, output)?;
    Ok(exit(run.limits_kept))
}

/// `craneplan simulate`: the plan run under `--controller`, and under `--versus` too.
pub fn simulate_plan(
    file: &Path,
    controllers: Controllers,
    format: Format,
    output: &OutputArgs,
    args: &PlanningArgs,
) -> Outcome {
    let loaded = match problem_file::load_axes(file)? {
        problem_file::Axes::One(loaded) => loaded,
        problem_file::Axes::Two(problem) => {
            return simulate_two_axes(file, &problem, controllers, format, output, args)
        }
    };
    check_outputs(output)?;
    let Controllers {
        controller,
        versus,
        replan_period,
    } = controllers;
    if versus == Some(controller) {
        return Err(Error::invalid_option(
            "--versus",
            controller.kind().name(),
            "is the --controller already: name another one",
        )
        .into());
    }
    // The period goes to the replanning run; without one, to --controller, which refuses it.
    let options = |c: Controller| SimulationOptions {
        controller: c.kind(),
        replan_period: replan_period.filter(|_| {
            c == Controller::Replan || (c == controller && versus != Some(Controller::Replan))
        }),
        ..SimulationOptions::default()
    };
    let settings = settings(args)?;
    let (problem, setup) = (&loaded.problem, &loaded.setup);
    let outcome = simulate::simulate(problem, setup, &options(controller), &settings)?;
    let Some(sim) = &outcome.simulation else {
        no_plan(file, outcome.plan.message());
        draw(output, None)?;
        if format == Format::Json {
            emit(&simulation::no_plan_json(&outcome.plan), output)?;
        }
        return Ok(exit(false));
    };
    let other = match versus {
        Some(v) => simulate::simulate_plan(problem, setup, &outcome.plan, &options(v), &settings)?,
        None => None,
    };
    // One run is "simulated"; two are named by their controllers.
    let names = [controller, versus.unwrap_or(controller)].map(|c| match other {
        Some(_) => format!("simulated ({})", c.kind().name()),
        None => "simulated".to_string(),
    });
    let mut series = vec![
        Series::solid("plan", &sim.planned),
        Series {
            name: &names[0],
            trajectory: sim.simulated(),
            stroke: Stroke::Dashed,
        },
    ];
    if let Some(other) = &other {
        series.push(Series {
            name: &names[1],
            trajectory: other.simulated(),
            stroke: Stroke::Dashed,
        });
    }
    let arrival = outcome
        .plan
        .arrival_time()
        .map_or_else(String::new, |t| format!(" arriving at {} s", approx(t)));
    let verdict = |passed: bool| if passed { "passed" } else { "failed" };
    let runs = match (versus, &other) {
        (Some(v), Some(other)) => format!(
            "{} pendulum: {} {}, {} {}",
            sim.pendulum.name(),
            controller.kind().name(),
            verdict(sim.passed),
            v.kind().name(),
            verdict(other.passed)
        ),
        _ => format!(
            "simulated run ({} pendulum, {}), {}",
            sim.pendulum.name(),
            controller.title(),
            verdict(sim.passed)
        ),
    };
    let title = match other {
        Some(_) => format!("{}: plan{arrival}; {runs}", file.display()),
        None => format!("{}: plan{arrival} and {runs}", file.display()),
    };
    let figure = Figure {
        title: &title,
        series: &series,
        limits: &problem.limits,
        target: problem.target.position,
        sensitivity: None,
    };
    draw(output, Some(figure))?;
    let text = match format {
        Format::Table => simulation::simulation_table(sim, other.as_ref()),
        Format::Json => simulation::simulation_json(sim, other.as_ref()),
        Format::Csv => simulation::simulation_csv(sim),
    };
    emit(&text, output)?;
    Ok(exit(sim.passed))
}

/// `craneplan batch`: the answers are planned `jobs` at a time, in chunks, and written in the
/// source's order as each chunk ends, so memory stays bounded by a chunk whatever the size
/// of the batch.
pub fn batch(
    source: &Path,
    jobs: Option<usize>,
    output: Option<&Path>,
    args: &PlanningArgs,
) -> Outcome {
    let jobs = match jobs {
        Some(0) => {
            return Err(Error::invalid_option("--jobs", 0, "must be at least 1").into());
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let mut settings = settings(args)?;
    if !args.verbose {
        settings.observer = None;
    }
    let items = batch_io::read(source)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::invalid_option("--jobs", jobs, format!("no threads: {e}")))?;
    let bar = progress::batch_bar(items.len());
    let mut all_planned = true;
    let mut write_all = |out: &mut dyn std::io::Write| -> std::io::Result<()> {
        for chunk in items.chunks(4 * jobs) {
            let answers: Vec<batch_io::Answer> = pool.install(|| {
                chunk
                    .par_iter()
                    .map(|item| {
                        let answer = batch_io::answer(item, &settings);
                        bar.inc(1);
                        answer
                    })
                    .collect()
            });
            for answer in answers {
                all_planned &= answer.exit_code == 0;
                writeln!(out, "{}", answer.line)?;
            }
        }
        out.flush()
    };
    let path = output.unwrap_or(Path::new("-"));
    let failed = |source| Error::Output {
        path: path.to_path_buf(),
        source,
    };
    let written = if path == Path::new("-") {
        match write_all(&mut std::io::stdout().lock()) {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            result => result.map_err(failed),
        }
    } else {
        write::write_atomic_with(path, ".jsonl", |tmp| {
            let file = std::fs::File::create(tmp).map_err(failed)?;
            let mut out = std::io::BufWriter::new(file);
            write_all(&mut out).map_err(failed)
        })
    };
    bar.finish_and_clear();
    written?;
    Ok(exit(all_planned))
}
