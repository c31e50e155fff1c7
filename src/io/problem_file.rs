//! Reading a problem from a TOML file, with errors that name the file, line, key and rule.
//!
//! Reading goes in four passes: TOML syntax; the schema (every table and key known, suggesting
//! the nearest one for a typo; required keys present; numbers where numbers belong); serde
//! into [`Problem`]; and [`Problem::validate`] for ranges and the start state.

use crate::error::Error;
use crate::problem::Problem;
use std::collections::HashMap;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// The kind of value a key takes, with its unit for messages.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Number(&'static str),
    Bool,
    Choice(&'static [&'static str]),
}

/// One key of the file format: name, whether it is required, and its kind.
type KeySpec = (&'static str, bool, Kind);

/// The file format: each table with its keys. Keep in step with [`crate::problem`].
const SCHEMA: &[(&str, bool, &[KeySpec])] = &[
    (
        "crane",
        true,
        &[
            ("rope_length", true, Kind::Number("m")),
            ("gravity", false, Kind::Number("m/s^2")),
            ("trolley_mass", false, Kind::Number("kg")),
            ("payload_mass", false, Kind::Number("kg")),
            ("friction", false, Kind::Number("N s/m")),
        ],
    ),
    (
        "start",
        false,
        &[
            ("position", false, Kind::Number("m")),
            ("velocity", false, Kind::Number("m/s")),
            ("swing_angle", false, Kind::Number("rad")),
            ("swing_rate", false, Kind::Number("rad/s")),
            ("acceleration", false, Kind::Number("m/s^2")),
        ],
    ),
    ("target", true, &[("position", true, Kind::Number("m"))]),
    (
        "limits",
        true,
        &[
            ("swing_angle", true, Kind::Number("rad")),
            ("velocity", true, Kind::Number("m/s")),
            ("acceleration", true, Kind::Number("m/s^2")),
            ("jerk", false, Kind::Number("m/s^3")),
        ],
    ),
    (
        "planner",
        true,
        &[
            ("sample_period", true, Kind::Number("s")),
            ("no_overshoot", false, Kind::Bool),
            ("max_duration", false, Kind::Number("s")),
            ("between_samples", false, Kind::Bool),
            ("model", false, Kind::Choice(&["linear", "nonlinear"])),
        ],
    ),
    (
        "controller",
        false,
        &[
            ("kp", true, Kind::Number("N/m")),
            ("kd", true, Kind::Number("N s/m")),
        ],
    ),
    (
        "disturbance",
        false,
        &[
            ("kind", true, Kind::Choice(&["impulse", "step"])),
            ("time", true, Kind::Number("s")),
            ("force", true, Kind::Number("N")),
            ("duration", false, Kind::Number("s")),
        ],
    ),
];

/// Reads and validates the problem in `path`.
pub fn load(path: &Path) -> Result<Problem, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::ProblemFile {
        path: path.to_path_buf(),
        message: format!("cannot read the problem file: {e}"),
    })?;
    parse(&text).map_err(|message| Error::ProblemFile {
        path: path.to_path_buf(),
        message,
    })
}

/// Parses and validates problem-file text; the error is a message without the file name.
pub fn parse(text: &str) -> Result<Problem, String> {
    let root = DeTable::parse(text).map_err(|e| syntax_error(text, &e))?;
    let lines = check_schema(text, root.get_ref())?;
    let problem: Problem =
        toml::from_str(text).map_err(|e| located(text, e.span(), e.message().trim()))?;
    problem.validate().map_err(|e| match &e {
        Error::InvalidParameter { key, .. } => match lines.get(key.as_str()) {
            Some(line) => format!("line {line}: {e}"),
            None => e.to_string(),
        },
        _ => e.to_string(),
    })?;
    Ok(problem)
}

/// A TOML syntax error with its place and the offending line quoted.
fn syntax_error(text: &str, e: &toml::de::Error) -> String {
    let quoted = e
        .span()
        .map(|span| line_col(text, span.start).0)
        .and_then(|line| text.lines().nth(line - 1))
        .map(|line| format!(": `{}`", line.trim()))
        .unwrap_or_default();
    let msg = format!("TOML syntax: {}{quoted}", e.message().trim());
    located(text, e.span(), &msg)
}

/// Checks tables, keys and kinds; returns the line of every key present (`table.key` → line).
fn check_schema(text: &str, root: &DeTable) -> Result<HashMap<String, usize>, String> {
    let mut lines = HashMap::new();
    for (name_spanned, value) in root {
        let name = name_spanned.get_ref().as_ref();
        let at_name = Some(name_spanned.span());
        let Some(table) = value.get_ref().as_table() else {
            let msg = match tables_with(name).as_str() {
                "" if SCHEMA.iter().any(|(t, _, _)| *t == name) => {
                    format!("{name} must be a table ([{name}])")
                }
                "" => format!("unknown top-level key {name}: every key belongs in a table"),
                tables => format!("{name} must be inside a table: it is a key of {tables}"),
            };
            return Err(located(text, at_name, &msg));
        };
        let Some((_, _, keys)) = SCHEMA.iter().find(|(t, _, _)| *t == name) else {
            let known: Vec<&str> = SCHEMA.iter().map(|(t, _, _)| *t).collect();
            let msg = format!("unknown table [{name}]{}", suggestion(name, &known, ""));
            return Err(located(text, Some(value.span()), &msg));
        };
        for (key_spanned, value) in table {
            let key = key_spanned.get_ref().as_ref();
            let dotted = format!("{name}.{key}");
            let Some((_, _, kind)) = keys.iter().find(|(k, _, _)| *k == key) else {
                let known: Vec<&str> = keys.iter().map(|(k, _, _)| *k).collect();
                let mut hint = suggestion(key, &known, &format!("{name}."));
                let elsewhere = tables_with(key);
                if !elsewhere.is_empty() {
                    hint += &format!("; {key} is a key of {elsewhere}");
                }
                let msg = format!("unknown key {dotted}{hint}");
                return Err(located(text, Some(key_spanned.span()), &msg));
            };
            check_kind(text, &dotted, value.get_ref(), *kind, value.span())?;
            lines.insert(dotted, line_col(text, value.span().start).0);
        }
    }
    check_required(root)?;
    Ok(lines)
}

fn check_kind(
    text: &str,
    dotted: &str,
    value: &DeValue,
    kind: Kind,
    span: std::ops::Range<usize>,
) -> Result<(), String> {
    let shown = text.get(span.clone()).unwrap_or("?").trim();
    let rule = match (kind, value) {
        (Kind::Number(_), DeValue::Float(_)) | (Kind::Bool, DeValue::Boolean(_)) => return Ok(()),
        (Kind::Choice(options), DeValue::String(v)) if options.contains(&v.as_ref()) => {
            return Ok(())
        }
        (Kind::Choice(options), _) => {
            let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
            format!("must be one of {}", quoted.join(", "))
        }
        (Kind::Number(unit), DeValue::Integer(i)) => {
            let digits = i.as_str().replace('_', "");
            if i64::from_str_radix(&digits, i.radix()).is_ok() {
                return Ok(());
            }
            format!("must be a number ({unit}); an integer this large does not fit in 64 bits, write it as a float")
        }
        (Kind::Number(unit), _) => format!(
            "must be a number ({unit}), not {}",
            with_article(value.type_str())
        ),
        (Kind::Bool, _) => format!(
            "must be true or false, not {}",
            with_article(value.type_str())
        ),
    };
    Err(located(
        text,
        Some(span),
        &format!("{dotted} = {shown}: {rule}"),
    ))
}

/// `"a string"`, `"an integer"`.
fn with_article(noun: &str) -> String {
    let vowel = noun.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {noun}", if vowel { "an" } else { "a" })
}

fn check_required(root: &DeTable) -> Result<(), String> {
    for (name, required, keys) in SCHEMA {
        let table = root
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == *name)
            .and_then(|(_, v)| v.get_ref().as_table());
        let Some(table) = table else {
            if *required {
                return Err(format!("missing table [{name}]"));
            }
            continue;
        };
        for (key, key_required, kind) in keys.iter() {
            let present = table.iter().any(|(k, _)| k.get_ref().as_ref() == *key);
            if *key_required && !present {
                let unit = match kind {
                    Kind::Number(u) => format!(" ({u})"),
                    Kind::Bool | Kind::Choice(_) => String::new(),
                };
                return Err(format!("missing key {name}.{key}{unit} in [{name}]"));
            }
        }
    }
    Ok(())
}

/// `", did you mean prefix.best?"` when a known name is close to `name`.
fn suggestion(name: &str, known: &[&str], prefix: &str) -> String {
    let best = known
        .iter()
        .map(|k| (strsim::damerau_levenshtein(name, k), *k))
        .min();
    match best {
        Some((d, k)) if d <= (name.len() / 3).max(2) => format!(", did you mean {prefix}{k}?"),
        _ => {
            let list: Vec<String> = known.iter().map(|k| format!("{prefix}{k}")).collect();
            format!(" (known: {})", list.join(", "))
        }
    }
}

/// The tables that have `key`, as `[start] and [limits]`; empty when none does.
fn tables_with(key: &str) -> String {
    let tables: Vec<String> = SCHEMA
        .iter()
        .filter(|(_, _, keys)| keys.iter().any(|(k, _, _)| *k == key))
        .map(|(t, _, _)| format!("[{t}]"))
        .collect();
    tables.join(" and ")
}

/// Prefixes `msg` with `line L, column C` of the span's start, when known.
fn located(text: &str, span: Option<std::ops::Range<usize>>, msg: &str) -> String {
    match span {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            format!("line {line}, column {col}: {msg}")
        }
        None => msg.to_string(),
    }
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: &str = r#"
[crane]
rope_length = 1.2
gravity = 9.8
trolley_mass = 7.0
payload_mass = 1.0
friction = 5.0
[start]
position = 0.0
velocity = 0.0
swing_angle = 0.0
swing_rate = 0.0
acceleration = 0.0
[target]
position = 10
[limits]
swing_angle = 0.1
velocity = 2.0
acceleration = 1.0
jerk = 2.0
[planner]
sample_period = 0.02
no_overshoot = false
max_duration = 600.0
between_samples = false
model = "linear"
[controller]
kp = 100.0
kd = 20.0
[disturbance]
kind = "impulse"
time = 2.0
force = 5.0
duration = 0.05
"#;

    #[test]
    fn every_schema_key_is_accepted() {
        // Guards the schema against drifting from the serde structs.
        let p = parse(FULL).unwrap();
        assert_eq!(p.limits.jerk, Some(2.0));
        assert_eq!(p.target.position, 10.0);
        let keys: usize = SCHEMA.iter().map(|(_, _, k)| k.len()).sum();
        assert_eq!(FULL.matches(" = ").count(), keys);
    }

    #[test]
    fn a_typo_gets_the_nearest_key_and_its_line() {
        let text = FULL.replace("rope_length", "rope_lenght");
        let msg = parse(&text).unwrap_err();
        assert_eq!(
            msg,
            "line 3, column 1: unknown key crane.rope_lenght, did you mean crane.rope_length?"
        );
    }

    #[test]
    fn a_choice_names_its_options() {
        let text = FULL.replace("model = \"linear\"", "model = \"quadratic\"");
        let msg = parse(&text).unwrap_err();
        assert!(
            msg.ends_with(
                "planner.model = \"quadratic\": must be one of \"linear\", \"nonlinear\""
            ),
            "{msg}"
        );
    }

    #[test]
    fn a_range_error_names_its_line() {
        let text = FULL.replace("swing_angle = 0.1", "swing_angle = -0.1");
        let msg = parse(&text).unwrap_err();
        assert_eq!(msg, "line 17: limits.swing_angle = -0.1: must be > 0 (rad)");
    }
}
