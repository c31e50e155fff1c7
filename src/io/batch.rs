//! Many problems at once (`craneplan batch`): what to plan, and one JSON line per answer.
//!
//! A batch is a folder, whose `*.toml` files (of one axis or two) are planned in name order
//! (not its subfolders), or a JSON-lines file, each non-blank line one problem as a tree of tables
//! ([`problem_file::from_tree`]) named `FILE:LINE`. A problem that cannot be read is an
//! answer too, an error line, and does not stop the others. Each answer is one line:
//!
//! ```text
//! {"name":"examples/paper-simulation.toml","exit_code":0,"plan":{...the plan's JSON...}}
//! {"name":"moves.jsonl:3","exit_code":2,"error":"moves.jsonl:3: limits.velocity = -1: ..."}
//! ```
//!
//! `exit_code` is what `craneplan plan` exits with on that problem alone: 0 a plan, 1 no plan
//! (`plan.status` says which) or a `[requirement]` not met, 2 a problem that cannot be read.

use crate::analysis::requirement::{self, RequirementCheck};
use crate::error::{shortened, Error, ProblemFileError};
use crate::io::problem_file::{self, Axes, ProblemFile, SHOWN_CHARACTERS};
use crate::io::report::plan_json::{plan_json_line, Answers};
use crate::io::report::two_axes::two_axis_json_line;
use crate::planner::settings::PlanSettings;
use std::path::{Path, PathBuf};

/// One problem of a batch: its name, and the problem or why it cannot be read.
#[derive(Debug)]
pub struct Item {
    /// The file's path, or `FILE:LINE` for a line of a JSON-lines file.
    pub name: String,
    /// The problem, of one axis or two, validated.
    pub problem: Result<Axes, Error>,
}

/// The problems of `source`: a folder of `*.toml` files or a JSON-lines file (module docs).
/// Fails only when `source` itself cannot be read.
pub fn read(source: &Path) -> Result<Vec<Item>, Error> {
    let unreadable = |rule: String| Error::invalid_option("batch SOURCE", source.display(), rule);
    let meta = std::fs::metadata(source).map_err(|e| unreadable(format!("cannot be read: {e}")))?;
    if meta.is_dir() {
        let entries =
            std::fs::read_dir(source).map_err(|e| unreadable(format!("cannot be listed: {e}")))?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
            .collect();
        files.sort();
        return Ok(files
            .into_iter()
            .map(|file| Item {
                name: file.display().to_string(),
                problem: problem_file::load_axes(&file),
            })
            .collect());
    }
    let text = std::fs::read_to_string(source)
        .map_err(|e| unreadable(format!("cannot be read as text: {e}")))?;
    Ok(text
        .lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(i, line)| {
            let name = format!("{}:{}", source.display(), i + 1);
            let problem = tree_problem(line)
                .map(|problem| Axes::One(Box::new(problem)))
                .map_err(|error| Error::ProblemFile {
                    path: PathBuf::from(&name),
                    error: Box::new(error),
                });
            Item { name, problem }
        })
        .collect())
}

/// The problem on one JSON line (one axis).
fn tree_problem(line: &str) -> Result<ProblemFile, ProblemFileError> {
    let tree: serde_json::Value =
        serde_json::from_str(line).map_err(|e| ProblemFileError::Schema {
            location: None,
            message: format!(
                "JSON syntax: {e}: `{}`",
                shortened(line.trim(), SHOWN_CHARACTERS)
            ),
        })?;
    problem_file::from_tree(&tree)
}

/// One problem's answer: the exit code `craneplan plan` would give, and the line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Answer {
    /// 0 a plan, 1 no plan or a failure, 2 a problem that cannot be read.
    pub exit_code: u8,
    /// The JSON line (module docs), without a newline.
    pub line: String,
}

/// Plans `item` and writes its answer (module docs).
pub fn answer(item: &Item, settings: &PlanSettings) -> Answer {
    let name = serde_json::to_string(&item.name).expect("a string serializes");
    let error = |e: &Error, exit_code: u8| {
        let message = serde_json::to_string(&e.to_string()).expect("a string serializes");
        Answer {
            exit_code,
            line: format!("{{\"name\":{name},\"exit_code\":{exit_code},\"error\":{message}}}"),
        }
    };
    let failed = |e: Error| error(&e, if e.is_invalid_input() { 2 } else { 1 });
    match &item.problem {
        Ok(Axes::One(file)) => {
            let problem = &file.problem;
            let planned = crate::plan_with(problem, settings).and_then(|plan| {
                let requirement = requirement::check(problem, settings, &plan)?;
                Ok((plan, requirement))
            });
            match planned {
                Ok((plan, requirement)) => {
                    line(&name, plan.optimal().is_some(), requirement, |a| {
                        plan_json_line(&plan, &problem.limits, a)
                    })
                }
                Err(e) => failed(e),
            }
        }
        Ok(Axes::Two(problem)) => {
            let planned = crate::plan_two_axes(problem, settings).and_then(|plan| {
                let requirement = requirement::check_two_axes(problem, settings, &plan)?;
                Ok((plan, requirement))
            });
            match planned {
                Ok((plan, requirement)) => {
                    line(&name, plan.optimal().is_some(), requirement, |a| {
                        two_axis_json_line(&plan, problem, a)
                    })
                }
                Err(e) => failed(e),
            }
        }
        Err(e) => error(e, 2),
    }
}

/// The answer line of a plan (`name` already JSON): exit 0 with a plan that meets its
/// requirement (if any), else 1; `json` writes the plan with the requirement's answer.
fn line(
    name: &str,
    planned: bool,
    requirement: Option<RequirementCheck>,
    json: impl FnOnce(Answers) -> String,
) -> Answer {
    let met = requirement.as_ref().is_none_or(|r| r.met);
    let exit_code = if planned && met { 0 } else { 1 };
    let json = json(Answers {
        requirement: requirement.as_ref(),
        sensitivity: None,
    });
    Answer {
        exit_code,
        line: format!("{{\"name\":{name},\"exit_code\":{exit_code},\"plan\":{json}}}"),
    }
}
