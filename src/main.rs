//! The `craneplan` command line. Exit codes: 0 a plan, 1 no plan or failure, 2 bad usage or input.

use clap::{Parser, Subcommand, ValueEnum};
use craneplan::output::{csv, json, table, write};
use craneplan::{problem_file, Error, Status};
use std::path::PathBuf;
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
    },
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Plan {
            file,
            format,
            output,
        } => run_plan(&file, format, output.as_deref()),
    }
}

fn run_plan(file: &std::path::Path, format: Format, output: Option<&std::path::Path>) -> ExitCode {
    let problem = match problem_file::load(file) {
        Ok(p) => p,
        Err(e) => return fail(&e, 2),
    };
    let plan = match craneplan::plan(&problem) {
        Ok(p) => p,
        Err(e) => return fail(&e, 2),
    };
    let text = match (format, &plan.trajectory) {
        (Format::Json, _) => json::plan_json(&plan, &problem.limits),
        (Format::Csv, Some(tr)) => csv::trajectory_csv(tr),
        (Format::Table, _) | (Format::Csv, None) => table::plan_table(&plan, &problem),
    };
    let optimal = plan.status == Status::Optimal;
    if !optimal {
        eprintln!(
            "craneplan: {}: {}",
            file.display(),
            plan.message.as_deref().unwrap_or("no plan")
        );
        if !matches!(format, Format::Json) {
            return ExitCode::from(1);
        }
    }
    match output {
        Some(path) => {
            if let Err(e) = write::write_atomic(path, &text) {
                return fail(&e, 1);
            }
        }
        None => print!("{text}"),
    }
    ExitCode::from(if optimal { 0 } else { 1 })
}

fn fail(e: &Error, code: u8) -> ExitCode {
    eprintln!("craneplan: {e}");
    ExitCode::from(code)
}
