//! The `craneplan` command line. Exit codes: 0 success, 1 no plan or failure, 2 bad usage or
//! input.

use clap::{Parser, Subcommand, ValueEnum};
use craneplan::analysis::compare::compare;
use craneplan::analysis::evaluate::{self, EvaluateOptions};
use craneplan::analysis::simulate::{self, ControllerKind, SimulationOptions};
use craneplan::io::plot::{self, Series};
use craneplan::io::report::{
    comparison, csv, evaluation, plan_json as json, plan_table as table, simulation,
};
use craneplan::io::write;
use craneplan::{io::problem_file, Error, Method, Problem, Status};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Minimum-time trajectory planning for overhead cranes.
#[derive(Parser)]
#[command(name = "craneplan", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan the minimum-time move described in a problem file (TOML).
    Plan {
        /// The problem file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Write the output to this file (atomically) instead of standard output.
        #[arg(long)]
        output: Option<PathBuf>,
        /// Draw x, v, a, theta [deg] (and jerk) over time to this .svg or .png file.
        #[arg(long, value_name = "PATH")]
        plot: Option<PathBuf>,
        /// How to solve: `fast` (structured interior point, secant search) or `reference`
        /// (Clarabel on every LP, plain bisection; slower, the cross-check).
        #[arg(long, value_enum, default_value_t = MethodArg::Fast)]
        method: MethodArg,
    },
    /// Compare the minimum-time plan with bang-bang control and ZV/ZVD input shaping.
    Compare {
        /// The problem file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        /// Also write each method's trajectory as DIR/<method>.csv (on the plan's time grid).
        #[arg(long, value_name = "DIR")]
        trajectories: Option<PathBuf>,
        /// Draw every method over time to this .svg or .png file.
        #[arg(long, value_name = "PATH")]
        plot: Option<PathBuf>,
    },
    /// Judge a recorded motion (CSV with columns t,x and optionally v,a,theta,omega,jerk)
    /// against the problem's limits and its minimum time.
    Evaluate {
        /// The problem file.
        file: PathBuf,
        /// The recorded motion (CSV, SI units, radians).
        #[arg(long, value_name = "RUN.csv")]
        trajectory: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        /// Arrived means |x - x_f| at most this from then on (m).
        #[arg(long, value_name = "M", default_value_t = evaluate::DEFAULT_POSITION_TOLERANCE)]
        position_tolerance: f64,
        /// Arrived means |v| at most this from then on (m/s).
        #[arg(long, value_name = "M/S", default_value_t = evaluate::DEFAULT_VELOCITY_TOLERANCE)]
        velocity_tolerance: f64,
    },
    /// Plan, then simulate the plan on the nonlinear crane (eq. 1) with RK4: open loop, or a
    /// force-driven trolley under PD control with feedforward.
    Simulate {
        /// The problem file.
        file: PathBuf,
        /// How the trolley follows the plan.
        #[arg(long, value_enum, default_value_t = Controller::OpenLoop)]
        controller: Controller,
        /// Output format.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        /// Draw the plan and the simulated run over time to this .svg or .png file.
        #[arg(long, value_name = "PATH")]
        plot: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Controller {
    /// The trolley moves exactly as planned; only the swing is simulated.
    OpenLoop,
    /// PD tracking of the planned position and velocity, with computed-torque feedforward.
    Pd,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    /// A summary and a trajectory table, for a person.
    Table,
    /// Every sample and the certificate, for programs.
    Json,
    /// The trajectory columns with a header row.
    Csv,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    /// Structured interior-point method and secant search.
    Fast,
    /// Clarabel and plain bisection.
    Reference,
}

#[derive(Clone, Copy, ValueEnum)]
enum ReportFormat {
    /// For a person.
    Table,
    /// For programs.
    Json,
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Plan {
            file,
            format,
            output,
            plot,
            method,
        } => {
            let method = match method {
                MethodArg::Fast => Method::Fast,
                MethodArg::Reference => Method::Reference,
            };
            run_plan(&file, format, output.as_deref(), plot.as_deref(), method)
        }
        Command::Compare {
            file,
            format,
            trajectories,
            plot,
        } => run_compare(&file, format, trajectories.as_deref(), plot.as_deref()),
        Command::Evaluate {
            file,
            trajectory,
            format,
            position_tolerance,
            velocity_tolerance,
        } => {
            let options = EvaluateOptions {
                position_tolerance,
                velocity_tolerance,
            };
            run_evaluate(&file, &trajectory, format, &options)
        }
        Command::Simulate {
            file,
            controller,
            format,
            plot,
        } => run_simulate(&file, controller, format, plot.as_deref()),
    };
    match result {
        Ok(code) => code,
        Err((e, code)) => {
            eprintln!("craneplan: {e}");
            ExitCode::from(code)
        }
    }
}

/// An error with the exit code it earns: 2 for bad input, 1 for a failed operation.
type Failure = (Error, u8);

fn load(file: &Path) -> Result<Problem, Failure> {
    problem_file::load(file).map_err(|e| (e, 2))
}

fn run_plan(
    file: &Path,
    format: Format,
    output: Option<&Path>,
    plot_path: Option<&Path>,
    method: Method,
) -> Result<ExitCode, Failure> {
    let problem = load(file)?;
    check_plot_path(plot_path)?;
    let plan = craneplan::plan_by(&problem, method).map_err(|e| (e, 2))?;
    if let (Some(path), Some(tr)) = (plot_path, &plan.trajectory) {
        let series = [Series {
            name: "mttp",
            trajectory: tr,
        }];
        plot::plot(path, &series, &problem.limits).map_err(|e| (e, 1))?;
    }
    let text = match (format, &plan.trajectory) {
        (Format::Json, _) => json::plan_json(&plan, &problem.limits),
        (Format::Csv, Some(tr)) => csv::trajectory_csv(tr),
        (Format::Table, _) | (Format::Csv, None) => table::plan_table(&plan, &problem),
    };
    let optimal = plan.status == Status::Optimal;
    if !optimal {
        let msg = plan.message.as_deref().unwrap_or("no plan");
        eprintln!("craneplan: {}: {msg}", file.display());
        if !matches!(format, Format::Json) {
            return Ok(ExitCode::from(1));
        }
    }
    emit(&text, output)?;
    Ok(ExitCode::from(if optimal { 0 } else { 1 }))
}

fn run_compare(
    file: &Path,
    format: ReportFormat,
    trajectories: Option<&Path>,
    plot_path: Option<&Path>,
) -> Result<ExitCode, Failure> {
    let problem = load(file)?;
    check_plot_path(plot_path)?;
    let result = compare(&problem).map_err(|e| (e, 2))?;
    let sampled = result.trajectories(&problem);
    if let Some(dir) = trajectories {
        for (name, tr) in &sampled {
            let path = dir.join(format!("{name}.csv"));
            write::write_atomic(&path, &csv::trajectory_csv(tr)).map_err(|e| (e, 1))?;
        }
    }
    if let Some(path) = plot_path {
        let series: Vec<Series> = sampled
            .iter()
            .map(|(name, tr)| Series {
                name,
                trajectory: tr,
            })
            .collect();
        plot::plot(path, &series, &problem.limits).map_err(|e| (e, 1))?;
    }
    let text = match format {
        ReportFormat::Table => comparison::comparison_table(&result),
        ReportFormat::Json => comparison::comparison_json(&result),
    };
    emit(&text, None)?;
    let has_mttp = result.methods.iter().any(|m| m.name == "mttp");
    Ok(ExitCode::from(if has_mttp { 0 } else { 1 }))
}

fn run_evaluate(
    file: &Path,
    run: &Path,
    format: ReportFormat,
    options: &EvaluateOptions,
) -> Result<ExitCode, Failure> {
    let problem = load(file)?;
    let in_run = |message: String| {
        let path = run.to_path_buf();
        (Error::ProblemFile { path, message }, 2)
    };
    let text = std::fs::read_to_string(run)
        .map_err(|e| in_run(format!("cannot read the trajectory: {e}")))?;
    let recording = evaluate::read_csv(&text).map_err(in_run)?;
    let evaluation = evaluate::evaluate(&problem, &recording, options).map_err(|e| (e, 2))?;
    let report = match format {
        ReportFormat::Table => evaluation::evaluation_table(&evaluation),
        ReportFormat::Json => evaluation::evaluation_json(&evaluation),
    };
    emit(&report, None)?;
    Ok(ExitCode::SUCCESS)
}

fn run_simulate(
    file: &Path,
    controller: Controller,
    format: ReportFormat,
    plot_path: Option<&Path>,
) -> Result<ExitCode, Failure> {
    check_plot_path(plot_path)?;
    let problem = load(file)?;
    let options = SimulationOptions {
        controller: match controller {
            Controller::OpenLoop => ControllerKind::OpenLoop,
            Controller::Pd => ControllerKind::Pd,
        },
        ..SimulationOptions::default()
    };
    let outcome = simulate::simulate(&problem, &options).map_err(|e| (e, 2))?;
    let Some(sim) = &outcome.simulation else {
        let msg = outcome.plan.message.as_deref().unwrap_or("no plan");
        eprintln!("craneplan: {}: {msg}", file.display());
        if let ReportFormat::Json = format {
            emit(&simulation::no_plan_json(&outcome.plan), None)?;
        }
        return Ok(ExitCode::from(1));
    };
    if let Some(path) = plot_path {
        let simulated = sim.simulated();
        let series = [
            Series {
                name: "plan",
                trajectory: &sim.planned,
            },
            Series {
                name: "simulated",
                trajectory: simulated,
            },
        ];
        plot::plot(path, &series, &problem.limits).map_err(|e| (e, 1))?;
    }
    let text = match format {
        ReportFormat::Table => simulation::simulation_table(sim),
        ReportFormat::Json => simulation::simulation_json(sim),
    };
    emit(&text, None)?;
    Ok(ExitCode::SUCCESS)
}

/// Refuses a plot path with an unknown extension before any work is done.
fn check_plot_path(path: Option<&Path>) -> Result<(), Failure> {
    match path {
        Some(p) => plot::check_path(p).map_err(|e| (e, 2)),
        None => Ok(()),
    }
}

/// Prints `text`, or writes it atomically to `output`.
fn emit(text: &str, output: Option<&Path>) -> Result<(), Failure> {
    match output {
        Some(path) => write::write_atomic(path, text).map_err(|e| (e, 1)),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
