//! The command line's grammar: commands, their arguments and the options they share.

use clap::{Args, Parser, Subcommand, ValueEnum};
use craneplan::analysis::evaluate;
use craneplan::analysis::simulate::ControllerKind;
use std::path::PathBuf;

/// Minimum-time trajectory planning for overhead cranes.
#[derive(Parser)]
#[command(name = "craneplan", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand)]
pub enum Command {
    /// Plan the minimum-time move described in a problem file (TOML).
    #[command(
        after_help = "The problem file's format: craneplan plan --help.",
        after_long_help = problem_file_help()
    )]
    Plan {
        /// The problem file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Also plan with each limit 1 % looser, and report the time each would save
        /// (`sensitivity` in the JSON, in s).
        #[arg(long)]
        sensitivity: bool,
        #[command(flatten)]
        output: OutputArgs,
        #[command(flatten)]
        planning: PlanningArgs,
    },
    /// Compare the minimum-time plan with bang-bang control and ZV/ZVD input shaping.
    Compare {
        /// The problem file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Also write each method's trajectory as DIR/<method>.csv (on the plan's time grid);
        /// DIR is created when missing, and the files are written as a set or not at all.
        #[arg(long, value_name = "DIR")]
        trajectories: Option<PathBuf>,
        #[command(flatten)]
        output: OutputArgs,
        #[command(flatten)]
        planning: PlanningArgs,
    },
    /// Judge a recorded motion (CSV with columns t,x and optionally v,a,theta,omega,jerk, and
    /// theta2,omega2 on the double pendulum)
    /// against the problem's limits and its minimum time. Exits 0 when the recording arrives
    /// and keeps every limit, 1 otherwise.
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
        #[command(flatten)]
        output: OutputArgs,
        #[command(flatten)]
        planning: PlanningArgs,
    },
    /// Plan, then simulate the plan on the nonlinear crane (eq. 1) with RK4: open loop, a
    /// force-driven trolley under PD control with feedforward, or that trolley tracking a plan
    /// made again from the simulated state every --replan-period. Exits 0 when the simulated
    /// crane arrives and keeps every limit, 1 otherwise.
    Simulate {
        /// The problem file.
        file: PathBuf,
        /// How the trolley follows the plan.
        #[arg(long, value_enum, default_value_t = Controller::OpenLoop)]
        controller: Controller,
        /// With --controller replan (or --versus replan): replan every this many seconds, a
        /// whole number of sample periods (default: every sample).
        #[arg(long, value_name = "S")]
        replan_period: Option<f64>,
        /// Also run the plan under this controller: the report adds its summary as
        /// `versus`, and --plot draws both runs.
        #[arg(long, value_enum, value_name = "CONTROLLER")]
        versus: Option<Controller>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        #[command(flatten)]
        output: OutputArgs,
        #[command(flatten)]
        planning: PlanningArgs,
    },
    /// Plan every problem of a folder (its *.toml files, in name order) or of a JSON-lines
    /// file (one problem per line, its tables and keys as a JSON object), several at once,
    /// and write one JSON line per problem: {"name", "exit_code", "plan"} or {"name",
    /// "exit_code", "error"}. A problem that cannot be read or planned does not stop the
    /// others. Exits 0 when every problem has a plan, 1 otherwise.
    Batch {
        /// A folder of problem files, or a JSON-lines file.
        source: PathBuf,
        /// How many problems to plan at once (default: one per core).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Write the lines to this file instead of standard output (`-` is standard output);
        /// a file is replaced whole or not at all.
        #[arg(long, value_name = "PATH")]
        output: Option<PathBuf>,
        #[command(flatten)]
        planning: PlanningArgs,
    },
}

fn problem_file_help() -> String {
    format!(
        "The problem file (TOML, SI units, angles in radians), every table and key:\n\n{}\n\
         Every number must be finite and at most {:e} in magnitude; positive quantities at \
         least {:e}.",
        craneplan::schema::reference_toml(),
        craneplan::schema::MAX_MAGNITUDE,
        craneplan::schema::MIN_POSITIVE
    )
}

/// Where the report and the plot go.
#[derive(Args)]
pub struct OutputArgs {
    /// Write the report to this file instead of standard output (`-` is standard output).
    /// A regular file is replaced whole or not at all, keeping its permissions; a special
    /// file (a terminal, a FIFO) is written through; a symbolic link is followed.
    #[arg(long, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// Draw the motion over time (x, v, a, theta [deg], and jerk) to this .svg or .png file.
    #[arg(long, value_name = "PATH")]
    pub plot: Option<PathBuf>,
}

/// How the plan is made, and what is shown while it is.
#[derive(Args)]
pub struct PlanningArgs {
    /// How to solve: `fast` (structured interior point, secant search) or `reference`
    /// (Clarabel on every LP, plain bisection; slower, the cross-check).
    #[arg(long, value_enum, default_value_t = MethodArg::Fast)]
    pub method: MethodArg,
    /// Give up planning after this many seconds (a solver failure, exit 1).
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Print every LP solved, every interior-point iteration and every linearization, with
    /// its horizon N, to standard error.
    #[arg(long)]
    pub verbose: bool,
}

/// `craneplan simulate`'s controllers: the one reported, the one it is run against, and the
/// replanning period of either.
#[derive(Clone, Copy)]
pub struct Controllers {
    /// --controller.
    pub controller: Controller,
    /// --versus.
    pub versus: Option<Controller>,
    /// --replan-period.
    pub replan_period: Option<f64>,
}

/// How the trolley follows the plan in simulation.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Controller {
    /// The trolley moves exactly as planned; only the swing is simulated.
    OpenLoop,
    /// PD tracking of the planned position and velocity, with computed-torque feedforward.
    Pd,
    /// PD tracking of a plan made again from the simulated (measured) state every
    /// --replan-period.
    Replan,
}

impl Controller {
    /// The simulation's controller.
    pub fn kind(self) -> ControllerKind {
        match self {
            Controller::OpenLoop => ControllerKind::OpenLoop,
            Controller::Pd => ControllerKind::Pd,
            Controller::Replan => ControllerKind::Replan,
        }
    }

    /// How a title names it.
    pub fn title(self) -> &'static str {
        match self {
            Controller::OpenLoop => "open loop",
            Controller::Pd => "PD control",
            Controller::Replan => "PD control, replanning",
        }
    }
}

/// Output format of a report that holds a table of numbers.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A summary and a table, for a person.
    Table,
    /// Everything, for programs.
    Json,
    /// The table's numbers with a header row.
    Csv,
}

/// Output format of a report without a table of numbers.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// For a person.
    Table,
    /// For programs.
    Json,
}

/// The planning method.
#[derive(Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Structured interior-point method and secant search.
    Fast,
    /// Clarabel and plain bisection.
    Reference,
}
