//! The `craneplan` command line. Exit codes: 0 success; 1 no plan, a failed operation, or a
//! judged motion that breaks a limit or does not arrive; 2 invalid usage or input.

mod cli;

use clap::Parser;
use cli::args::{Cli, Command, Controllers};
use cli::commands;
use craneplan::analysis::evaluate::EvaluateOptions;
use std::process::ExitCode;

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Plan {
            file,
            format,
            sensitivity,
            output,
            planning,
        } => commands::plan(&file, format, sensitivity, &output, &planning),
        Command::Compare {
            file,
            format,
            trajectories,
            output,
            planning,
        } => commands::compare_methods(&file, format, trajectories.as_deref(), &output, &planning),
        Command::Evaluate {
            file,
            trajectory,
            format,
            position_tolerance,
            velocity_tolerance,
            output,
            planning,
        } => {
            let options = EvaluateOptions {
                position_tolerance,
                velocity_tolerance,
            };
            commands::evaluate_recording(&file, &trajectory, format, &options, &output, &planning)
        }
        Command::Simulate {
            file,
            controller,
            replan_period,
            versus,
            format,
            output,
            planning,
        } => commands::simulate_plan(
            &file,
            Controllers {
                controller,
                versus,
                replan_period,
            },
            format,
            &output,
            &planning,
        ),
        Command::Batch {
            source,
            jobs,
            output,
            planning,
        } => commands::batch(&source, jobs, output.as_deref(), &planning),
    };
    match result {
        Ok(code) => code,
        Err(failure) => {
            eprintln!("craneplan: {}", failure.0);
            ExitCode::from(failure.code())
        }
    }
}
