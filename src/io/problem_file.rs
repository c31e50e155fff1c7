//! Reading a problem from a TOML file, with errors that name the file, line, key and rule.
//!
//! Reading goes in four passes: TOML syntax; the schema ([`crate::schema`]: every table and key
//! known, suggesting the nearest one for a typo; required keys present; numbers where numbers
//! belong); serde into [`Problem`] and the simulation [`Setup`]; and their validation, which
//! applies the range rule to every value and the rules that relate values. An error of the
//! last pass names the line of its key and the value as the file writes it. Long text in a
//! message (a value, a line) is shortened to [`SHOWN_CHARACTERS`] characters.

use crate::analysis::simulate::Setup;
use crate::error::{shortened, Error, Location, ProblemFileError};
use crate::problem::{Problem, TwoAxisProblem};
use crate::schema::{self, Kind, SCHEMA};
use std::collections::HashMap;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// Longest text of the file a message quotes, in characters.
pub const SHOWN_CHARACTERS: usize = 80;

/// A problem file's content: the planning problem and what only simulation reads.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemFile {
    /// The planning problem.
    pub problem: Problem,
    /// Masses, friction, gains and disturbance (defaults where the file has none).
    pub setup: Setup,
}

/// Reads and validates the problem in `path`.
pub fn load(path: &Path) -> Result<Problem, Error> {
    load_with_setup(path).map(|file| file.problem)
}

/// Reads and validates the problem in `path` and its simulation setup.
pub fn load_with_setup(path: &Path) -> Result<ProblemFile, Error> {
    let in_file = |error| Error::ProblemFile {
        path: path.to_path_buf(),
        error: Box::new(error),
    };
    let text = std::fs::read_to_string(path).map_err(|e| in_file(ProblemFileError::Read(e)))?;
    parse(&text).map_err(in_file)
}

/// A problem file of one axis or two.
#[derive(Debug, Clone, PartialEq)]
pub enum Axes {
    /// One axis (every [`schema::AXIS_KEYS`] value a number): today's problem.
    One(Box<ProblemFile>),
    /// Two axes (some value written `[x, y]`).
    Two(Box<TwoAxisProblem>),
}

/// Reads and validates the problem in `path`, of one axis or two.
pub fn load_axes(path: &Path) -> Result<Axes, Error> {
    let in_file = |error| Error::ProblemFile {
        path: path.to_path_buf(),
        error: Box::new(error),
    };
    let text = std::fs::read_to_string(path).map_err(|e| in_file(ProblemFileError::Read(e)))?;
    parse_axes(&text).map_err(in_file)
}

/// Parses and validates problem-file text of one axis. A file of two axes is refused: read
/// it with [`parse_axes`].
pub fn parse(text: &str) -> Result<ProblemFile, ProblemFileError> {
    let root = DeTable::parse(text).map_err(|e| syntax_error(text, &e))?;
    let written = check_schema(text, root.get_ref())?;
    if let Some(key) = written.arrays.first() {
        let (at, shown) = &written.at[key];
        return Err(ProblemFileError::Value {
            location: Some(*at),
            key: key.clone(),
            value: shown.clone(),
            rule: "makes a two-axis problem, which `craneplan plan`, `compare`, `simulate` \
                   and `batch` read; this reads one axis: write one number"
                .into(),
        });
    }
    let problem: Problem = toml::from_str(text).map_err(|e| located(text, e))?;
    let setup: Setup = toml::from_str(text).map_err(|e| located(text, e))?;
    problem.validate().map_err(|e| in_place(e, &written))?;
    setup.validate().map_err(|e| in_place(e, &written))?;
    Ok(ProblemFile { problem, setup })
}

/// Parses and validates problem-file text of one axis or two. With two, each axis is the file
/// with every `[x, y]` value replaced by its component, read as a one-axis file; a message
/// about a component names it `key[1]` (x) or `key[2]` (y), with the line of the key.
pub fn parse_axes(text: &str) -> Result<Axes, ProblemFileError> {
    let root = DeTable::parse(text).map_err(|e| syntax_error(text, &e))?;
    let written = check_schema(text, root.get_ref())?;
    if written.arrays.is_empty() {
        return parse(text).map(|file| Axes::One(Box::new(file)));
    }
    let document: toml::Table = toml::from_str(text).map_err(|e| located(text, e))?;
    let mut axes = Vec::with_capacity(2);
    for axis in 0..2 {
        let mut component = document.clone();
        for key in &written.arrays {
            let (table, name) = key.split_once('.').expect("dotted");
            if let Some(toml::Value::Table(values)) = component.get_mut(table) {
                if let Some(toml::Value::Array(items)) = values.get(name) {
                    let item = items[axis].clone();
                    values.insert(name.to_string(), item);
                }
            }
        }
        let axis_text = toml::to_string(&component).map_err(|e| ProblemFileError::Schema {
            location: None,
            message: e.to_string(),
        })?;
        let file = parse(&axis_text).map_err(|e| component_in_place(e, axis, &written))?;
        axes.push(file.problem);
    }
    let planner = document.get("planner").and_then(|p| p.as_table());
    let choice = |name: &str| {
        planner
            .and_then(|p| p.get(name))
            .and_then(|v| v.as_str())
            .map(|v| serde_json::Value::String(v.to_string()))
    };
    let mut problem = TwoAxisProblem::new(axes.remove(0), axes.remove(0));
    if let Some(v) = choice("swing_limit") {
        problem.swing_limit = serde_json::from_value(v).expect("a schema choice");
    }
    if let Some(v) = choice("path") {
        problem.path = serde_json::from_value(v).expect("a schema choice");
    }
    problem.validate().map_err(|e| in_place(e, &written))?;
    Ok(Axes::Two(Box::new(problem)))
}

/// A serde error of `text` with its place.
fn located(text: &str, e: toml::de::Error) -> ProblemFileError {
    ProblemFileError::Schema {
        location: e.span().map(|s| location(text, s.start)),
        message: e.message().trim().to_string(),
    }
}

/// A validation error with the line of its key (`key[i]` is written at `key`) and the value
/// as the file writes it (a component's own value for `key[i]`).
fn in_place(e: Error, written: &Written) -> ProblemFileError {
    match e {
        Error::InvalidParameter { key, value, rule } => {
            // `key[i]`: component i (1 for x, 2 for y) of a key written `[x, y]`.
            let (name, component) = match key.split_once('[') {
                Some((name, index)) if written.arrays.iter().any(|k| k == name) => {
                    let i = index.trim_end_matches(']').parse::<usize>().ok();
                    (name, Some(i.and_then(|i| i.checked_sub(1))))
                }
                _ => (key.as_str(), None),
            };
            let (location, value) = match (written.at.get(name), component) {
                (Some((at, as_written)), Some(axis)) => (
                    Some(*at),
                    axis.and_then(|a| component_as_written(as_written, a))
                        .unwrap_or(value),
                ),
                (Some((at, as_written)), None) => (Some(*at), as_written.clone()),
                (None, _) => (None, value),
            };
            ProblemFileError::Value {
                location,
                key,
                value,
                rule,
            }
        }
        other => ProblemFileError::Schema {
            location: None,
            message: other.to_string(),
        },
    }
}

/// An error of axis `axis`'s one-axis file, placed in the two-axis file: a key written
/// `[x, y]` named `key[axis + 1]`, with the line of the key.
fn component_in_place(e: ProblemFileError, axis: usize, written: &Written) -> ProblemFileError {
    match e {
        ProblemFileError::Value {
            key, value, rule, ..
        } => {
            let array = written.arrays.contains(&key);
            let location = written.at.get(&key).map(|(at, _)| *at);
            let value = match (written.at.get(&key), array) {
                (Some((_, v)), true) => component_as_written(v, axis).unwrap_or(value),
                (Some((_, v)), false) => v.clone(),
                (None, _) => value,
            };
            ProblemFileError::Value {
                location,
                key: match array {
                    true => format!("{key}[{}]", axis + 1),
                    false => key,
                },
                value,
                rule,
            }
        }
        other => other.without_location(),
    }
}

/// Component `axis` (0 for x, 1 for y) of a value written `[x, y]`, as the file writes it;
/// `None` when `as_written` is not such a pair.
fn component_as_written(as_written: &str, axis: usize) -> Option<String> {
    let inner = as_written.trim().strip_prefix('[')?.strip_suffix(']')?;
    let items: Vec<&str> = inner.split(',').map(str::trim).collect();
    match items.as_slice() {
        [x, y] | [x, y, ""] => Some([x, y][axis].to_string()),
        _ => None,
    }
}

/// Reads and validates a problem given as a tree of tables: a JSON object whose members are
/// the file's tables (objects; `hoist` an array of objects) and keys, as Python hands over a
/// nested dict or a JSON-lines batch holds one. The tree is written as TOML text and read as
/// a file is, so the schema, the rules and the messages are the file's, without the line
/// numbers a tree does not have.
pub fn from_tree(tree: &serde_json::Value) -> Result<ProblemFile, ProblemFileError> {
    parse(&tree_text(tree)?).map_err(ProblemFileError::without_location)
}

/// A tree of tables as TOML text, or why it is none.
fn tree_text(tree: &serde_json::Value) -> Result<String, ProblemFileError> {
    let schema_error = |message: String| ProblemFileError::Schema {
        location: None,
        message,
    };
    if !tree.is_object() {
        return Err(schema_error(format!(
            "a problem must be a table of tables ({{\"crane\": {{...}}, ...}}), not {}",
            json_kind(tree)
        )));
    }
    if let Some(key) = null_key(tree, "") {
        return Err(schema_error(format!(
            "{key} is null: leave a key out to take its default"
        )));
    }
    toml::to_string(tree).map_err(|e| schema_error(e.to_string()))
}

/// The tables and keys of `file` as a tree ([`from_tree`] reads it back to the same plan):
/// every value the planner and the simulation read, defaults included.
pub fn to_tree(file: &ProblemFile) -> serde_json::Value {
    let mut tree = serde_json::to_value(&file.problem).unwrap_or_default();
    let setup = serde_json::to_value(file.setup).unwrap_or_default();
    merge(&mut tree, setup);
    tree
}

/// [`from_tree`] for one axis or two: a tree with values written `[x, y]` is a two-axis
/// problem, read as [`parse_axes`] reads its file.
pub fn from_tree_axes(tree: &serde_json::Value) -> Result<Axes, ProblemFileError> {
    parse_axes(&tree_text(tree)?).map_err(ProblemFileError::without_location)
}

/// The tables and keys of a two-axis `problem` as a tree ([`from_tree_axes`] reads it back
/// to the same problem): each axis's values, every key of
/// [`schema::AXIS_KEYS`] that either axis has written `[x, y]`, and the planner's
/// `swing_limit` and `path`.
pub fn to_tree_two_axes(problem: &TwoAxisProblem) -> serde_json::Value {
    let [x, y] = problem
        .axes
        .each_ref()
        .map(|a| serde_json::to_value(a).unwrap_or_default());
    let mut tree = x.clone();
    for dotted in schema::AXIS_KEYS {
        let (table, key) = dotted.split_once('.').expect("dotted");
        let pair = [&x, &y].map(|t| t.get(table).and_then(|t| t.get(key)).cloned());
        if let ([Some(vx), Some(vy)], Some(serde_json::Value::Object(members))) =
            (pair, tree.get_mut(table))
        {
            if !vx.is_null() || !vy.is_null() {
                members.insert(key.to_string(), serde_json::Value::Array(vec![vx, vy]));
            }
        }
    }
    if let Some(serde_json::Value::Object(planner)) = tree.get_mut("planner") {
        let swing_limit = serde_json::to_value(problem.swing_limit).unwrap_or_default();
        planner.insert("swing_limit".to_string(), swing_limit);
        let path = serde_json::to_value(problem.path).unwrap_or_default();
        planner.insert("path".to_string(), path);
    }
    tree
}

/// Adds the members of `from` to `into`, table by table; a key both have keeps `into`'s.
fn merge(into: &mut serde_json::Value, from: serde_json::Value) {
    if let (serde_json::Value::Object(into), serde_json::Value::Object(from)) = (into, from) {
        for (key, value) in from {
            match into.get_mut(&key) {
                Some(existing) => merge(existing, value),
                None => {
                    into.insert(key, value);
                }
            }
        }
    }
}

/// The dotted name of the first null in `tree`, which TOML cannot write.
fn null_key(tree: &serde_json::Value, prefix: &str) -> Option<String> {
    match tree {
        serde_json::Value::Null => Some(prefix.to_string()),
        serde_json::Value::Object(members) => members.iter().find_map(|(key, value)| {
            let dotted = match prefix {
                "" => key.clone(),
                _ => format!("{prefix}.{key}"),
            };
            null_key(value, &dotted)
        }),
        serde_json::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, item)| null_key(item, &format!("{prefix}[{}]", i + 1))),
        _ => None,
    }
}

/// `"a string"`, `"an array"`: what a JSON value is, for messages.
fn json_kind(value: &serde_json::Value) -> &'static str {
    match value {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "a table",
    }
}

/// A TOML syntax error with its place and the offending line quoted (shortened).
fn syntax_error(text: &str, e: &toml::de::Error) -> ProblemFileError {
    let at = e.span().map(|span| location(text, span.start));
    let line_text = at.and_then(|l| text.lines().nth(l.line - 1));
    ProblemFileError::Syntax {
        location: at,
        message: e.message().trim().to_string(),
        excerpt: line_text.map(|l| shortened(l.trim(), SHOWN_CHARACTERS)),
    }
}

/// Whether a TOML float written as `text` is too large for an `f64` (`1e309`); `inf` and
/// `nan` are written as such and are not overflows (the range rule refuses them).
fn overflows(text: &str) -> bool {
    let digits = text.replace('_', "");
    let lowered = digits.to_ascii_lowercase();
    !lowered.contains("inf")
        && !lowered.contains("nan")
        && digits.parse::<f64>().is_ok_and(f64::is_infinite)
}

fn overflow_rule(unit: &str) -> String {
    format!(
        "the number overflows: must be a finite number of at most {:e} in magnitude ({unit})",
        schema::MAX_MAGNITUDE
    )
}

/// Where each key's value is written (`table.key`: its line and its text, shortened), and
/// the keys written as two numbers, `[x, y]` ([`schema::AXIS_KEYS`]).
#[derive(Debug, Default)]
struct Written {
    at: HashMap<String, (Location, String)>,
    arrays: Vec<String>,
}

/// Checks tables, keys and kinds; returns where every key present is written.
fn check_schema(text: &str, root: &DeTable) -> Result<Written, ProblemFileError> {
    let schema_error =
        |span: Option<std::ops::Range<usize>>, message: String| ProblemFileError::Schema {
            location: span.map(|s| location(text, s.start)),
            message,
        };
    let mut written = Written::default();
    for (name_spanned, value) in root {
        let name = name_spanned.get_ref().as_ref();
        let spec = schema::table(name);
        if let (Some(spec), Some(items)) = (spec, value.get_ref().as_array()) {
            if !spec.repeated {
                let msg = format!("{name} must be a table ([{name}]), not an array of tables");
                return Err(schema_error(Some(value.span()), msg));
            }
            for (i, item) in items.iter().enumerate() {
                let Some(table) = item.get_ref().as_table() else {
                    let msg = format!("{name} must be an array of tables ([[{name}]])");
                    return Err(schema_error(Some(item.span()), msg));
                };
                let shown = schema::repeated_name(name, i);
                check_table(text, &shown, spec, table, &mut written)?;
                check_required_keys(&shown, spec, table)?;
            }
            continue;
        }
        let Some(table) = value.get_ref().as_table() else {
            let msg = match tables_with(name).as_str() {
                "" if spec.is_some() => format!("{name} must be a table ([{name}])"),
                "" => format!("unknown top-level key {name}: every key belongs in a table"),
                tables => format!("{name} must be inside a table: it is a key of {tables}"),
            };
            return Err(schema_error(Some(name_spanned.span()), msg));
        };
        let Some(spec) = spec else {
            let known: Vec<&str> = SCHEMA.iter().map(|t| t.name).collect();
            let msg = format!("unknown table [{name}]{}", suggestion(name, &known, ""));
            return Err(schema_error(Some(value.span()), msg));
        };
        if spec.repeated {
            let msg = format!("{name} must be an array of tables ([[{name}]]), one per move");
            return Err(schema_error(Some(name_spanned.span()), msg));
        }
        check_table(text, name, spec, table, &mut written)?;
    }
    check_required(root)?;
    Ok(written)
}

/// Checks the keys and kinds of one table, `shown_name` in messages (`hoist[2]` for the second
/// of a repeated table), and records where each value is written.
fn check_table(
    text: &str,
    shown_name: &str,
    spec: &schema::Table,
    table: &DeTable,
    written: &mut Written,
) -> Result<(), ProblemFileError> {
    let schema_error =
        |span: Option<std::ops::Range<usize>>, message: String| ProblemFileError::Schema {
            location: span.map(|s| location(text, s.start)),
            message,
        };
    for (key_spanned, value) in table {
        let key = key_spanned.get_ref().as_ref();
        let dotted = format!("{shown_name}.{key}");
        let Some(key_spec) = spec.keys.iter().find(|k| k.name == key) else {
            let known: Vec<&str> = spec.keys.iter().map(|k| k.name).collect();
            let mut hint = suggestion(key, &known, &format!("{shown_name}."));
            let elsewhere = tables_with(key);
            if !elsewhere.is_empty() {
                hint += &format!("; {key} is a key of {elsewhere}");
            }
            let msg = format!("unknown key {dotted}{hint}");
            return Err(schema_error(Some(key_spanned.span()), msg));
        };
        let span = value.span();
        let as_written = text.get(span.clone()).unwrap_or("?").trim();
        let shown = shortened(as_written, SHOWN_CHARACTERS);
        let at = Location {
            line: location(text, span.start).line,
            column: None,
        };
        if let (Some(items), true) = (
            value.get_ref().as_array(),
            schema::AXIS_KEYS.contains(&dotted.as_str()),
        ) {
            let Kind::Number { unit, .. } = key_spec.kind else {
                unreachable!("axis keys are numbers")
            };
            let rule = match items.len() {
                2 => items.iter().find_map(|item| {
                    let item_text = text.get(item.span()).unwrap_or("?").trim();
                    match (kind_error(item.get_ref(), key_spec.kind), item.get_ref()) {
                        (Some(rule), _) => Some(rule),
                        (None, DeValue::Float(_)) if overflows(item_text) => {
                            Some(overflow_rule(unit))
                        }
                        _ => None,
                    }
                }),
                n => Some(format!(
                    "must be a number ({unit}), or two for two axes ([x, y]), not {n}"
                )),
            };
            if let Some(rule) = rule {
                return Err(ProblemFileError::Value {
                    location: Some(at),
                    key: dotted,
                    value: shown,
                    rule,
                });
            }
            written.arrays.push(dotted.clone());
            written.at.insert(dotted, (at, shown));
            continue;
        }
        if let Some(rule) = kind_error(value.get_ref(), key_spec.kind) {
            return Err(schema_error(
                Some(span),
                format!("{dotted} = {shown}: {rule}"),
            ));
        }
        if let (DeValue::Float(_), Kind::Number { unit, .. }) = (value.get_ref(), key_spec.kind) {
            if overflows(as_written) {
                return Err(ProblemFileError::Value {
                    location: Some(at),
                    key: dotted,
                    value: shown,
                    rule: overflow_rule(unit),
                });
            }
        }
        written.at.insert(dotted, (at, shown));
    }
    Ok(())
}

/// The rule `value` breaks for a key of `kind`, if any.
fn kind_error(value: &DeValue, kind: Kind) -> Option<String> {
    let rule = match (kind, value) {
        (Kind::Number { .. }, DeValue::Float(_)) | (Kind::Bool, DeValue::Boolean(_)) => {
            return None
        }
        (Kind::Choice(options), DeValue::String(v)) if options.contains(&v.as_ref()) => {
            return None
        }
        (Kind::Choice(options), _) => {
            let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
            format!("must be one of {}", quoted.join(", "))
        }
        (Kind::Number { unit, .. }, DeValue::Integer(i)) => {
            let digits = i.as_str().replace('_', "");
            if i64::from_str_radix(&digits, i.radix()).is_ok() {
                return None;
            }
            format!("must be a number ({unit}); an integer this large does not fit in 64 bits, write it as a float")
        }
        (Kind::Number { unit, .. }, _) => format!(
            "must be a number ({unit}), not {}",
            with_article(value.type_str())
        ),
        (Kind::Bool, _) => format!(
            "must be true or false, not {}",
            with_article(value.type_str())
        ),
    };
    Some(rule)
}

/// `"a string"`, `"an integer"`.
fn with_article(noun: &str) -> String {
    let vowel = noun.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {noun}", if vowel { "an" } else { "a" })
}

fn check_required(root: &DeTable) -> Result<(), ProblemFileError> {
    for spec in SCHEMA.iter().filter(|t| !t.repeated) {
        let name = spec.name;
        let table = root
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == name)
            .and_then(|(_, v)| v.get_ref().as_table());
        match table {
            Some(table) => check_required_keys(name, spec, table)?,
            None if spec.required => {
                return Err(ProblemFileError::Schema {
                    location: None,
                    message: format!("missing table [{name}]"),
                })
            }
            None => {}
        }
    }
    Ok(())
}

/// The required keys of `spec` in `table` (`shown_name` in messages).
fn check_required_keys(
    shown_name: &str,
    spec: &schema::Table,
    table: &DeTable,
) -> Result<(), ProblemFileError> {
    for key in spec.keys.iter().filter(|k| k.required) {
        let present = table.iter().any(|(k, _)| k.get_ref().as_ref() == key.name);
        if !present {
            let unit = match key.kind {
                Kind::Number { unit, .. } => format!(" ({unit})"),
                Kind::Bool | Kind::Choice(_) => String::new(),
            };
            let header = match spec.repeated {
                true => format!("[[{}]] (the {})", spec.name, ordinal(shown_name)),
                false => format!("[{shown_name}]"),
            };
            return Err(ProblemFileError::Schema {
                location: None,
                message: format!("missing key {shown_name}.{}{unit} in {header}", key.name),
            });
        }
    }
    let has = |name: &str| table.iter().any(|(k, _)| k.get_ref().as_ref() == name);
    let unit = |name: &str| match spec.keys.iter().find(|k| k.name == name).map(|k| k.kind) {
        Some(Kind::Number { unit, .. }) => format!(" ({unit})"),
        _ => String::new(),
    };
    for &(_, key, instead) in schema::ALTERNATIVE_KEYS
        .iter()
        .filter(|(table, ..)| *table == spec.name)
    {
        if !has(key) && !has(instead) {
            return Err(ProblemFileError::Schema {
                location: None,
                message: format!(
                    "missing key {shown_name}.{instead}{} or {shown_name}.{key}{} in \
                     [{shown_name}]: give exactly one",
                    unit(instead),
                    unit(key)
                ),
            });
        }
    }
    Ok(())
}

/// `hoist[2]` as `2nd`.
fn ordinal(shown_name: &str) -> String {
    let n: usize = shown_name
        .rsplit_once('[')
        .and_then(|(_, i)| i.trim_end_matches(']').parse().ok())
        .unwrap_or(0);
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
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
        .filter(|t| t.keys.iter().any(|k| k.name == key))
        .map(|t| format!("[{}]", t.name))
        .collect();
    tables.join(" and ")
}

/// 1-based line and column (in characters) of byte offset `at`.
fn location(text: &str, at: usize) -> Location {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    Location {
        line,
        column: Some(column),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_two_axis_problem_reads_back_from_its_tree() {
        let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        for name in ["diagonal", "straight", "hoisting", "robust"] {
            let path = examples.join(format!("two-axis-{name}.toml"));
            let Ok(Axes::Two(problem)) = load_axes(&path) else {
                panic!("{name}: not two axes");
            };
            let tree = to_tree_two_axes(&problem);
            assert!(tree["target"]["position"].is_array(), "{name}: {tree}");
            match from_tree_axes(&tree) {
                Ok(Axes::Two(back)) => assert_eq!(back, problem, "{name}"),
                Ok(Axes::One(_)) => panic!("{name}: read back as one axis"),
                Err(e) => panic!("{name}: {e}\n{tree}"),
            }
        }
        // Equal components stay two axes: the target's position is always written [x, y].
        let mut same = load_axes(&examples.join("two-axis-diagonal.toml")).unwrap();
        if let Axes::Two(p) = &mut same {
            let [x, y] = &mut p.axes;
            y.target.position = x.target.position;
            y.limits = x.limits;
            let tree = to_tree_two_axes(p);
            assert!(matches!(from_tree_axes(&tree), Ok(Axes::Two(_))), "{tree}");
        }
        // One axis reads as one.
        let text = std::fs::read_to_string(examples.join("paper-simulation.toml")).unwrap();
        let one = to_tree(&parse(&text).unwrap());
        assert!(matches!(from_tree_axes(&one), Ok(Axes::One(_))));
    }

    const FULL: &str = r#"
[crane]
rope_length = 1.2
gravity = 9.8
rigging_length = 0.5
hook_mass = 2.0
trolley_mass = 7.0
payload_mass = 1.0
friction = 5.0
[start]
position = 0.0
velocity = 0.0
swing_angle = 0.0
swing_rate = 0.0
swing_angle2 = 0.0
swing_rate2 = 0.0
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
swing_limit = "total"
path = "free"
[controller]
kp = 100.0
kd = 20.0
[disturbance]
kind = "impulse"
time = 2.0
force = 5.0
duration = 0.05
[noise]
swing_angle = 0.0005
swing_rate = 0.0
seed = 1
[requirement]
arrival_time = 20.0
"#;

    /// Every key of `[[hoist]]`, twice (hoisting does not combine with the double pendulum
    /// of [`FULL`], see [`hoisting_full`]).
    const HOIST: &str = "[[hoist]]
rope_length = 1.0
velocity = 0.5
acceleration = 0.5
start_time = 0.5
[[hoist]]
rope_length = 1.1
velocity = 0.5
acceleration = 0.5
";

    /// Every key of `[robust]` (a robust plan holds a single pendulum, unlike [`FULL`]'s).
    const ROBUST: &str = "[robust]
rope_length_min = 1.0
rope_length_max = 1.4
residual_swing = 0.004
";

    /// [`FULL`] on a single pendulum.
    fn single_full() -> String {
        let single: Vec<&str> = FULL
            .lines()
            .filter(|l| !l.starts_with("rigging_length") && !l.starts_with("hook_mass"))
            .collect();
        single.join("\n") + "\n"
    }

    /// [`FULL`] on a single pendulum with [`HOIST`].
    fn hoisting_full() -> String {
        single_full() + HOIST
    }

    /// [`FULL`] on a single pendulum with [`ROBUST`] (and no `[requirement]`, which a robust
    /// plan does not answer yet).
    fn robust_full() -> String {
        let text = single_full();
        let without = text.split("[requirement]").next().unwrap_or_default();
        without.to_string() + ROBUST
    }

    /// [`FULL`] with a velocity target instead of a position (and no `[requirement]`, which a
    /// velocity target does not answer yet).
    fn velocity_full() -> String {
        let text = FULL.replace("[target]\nposition = 10\n", "[target]\nvelocity = 1.5\n");
        text.split("[requirement]")
            .next()
            .unwrap_or_default()
            .to_string()
    }

    /// [`FULL`] with the wind, and every key of it, as its disturbance.
    fn wind_full() -> String {
        FULL.replace(
            "kind = \"impulse\"\n",
            "kind = \"wind\"\nturbulence = 0.2\ncorrelation_time = 0.5\nseed = 3\n",
        )
    }

    #[test]
    fn every_schema_key_is_accepted() {
        // Guards the schema against drifting from the serde structs.
        let file = parse(FULL).unwrap();
        assert_eq!(file.problem.limits.jerk, Some(2.0));
        assert_eq!(file.problem.target.position, Some(10.0));
        assert_eq!(file.setup.controller.map(|c| c.kp), Some(100.0));
        let keys: usize = SCHEMA
            .iter()
            .filter(|t| !t.repeated && t.name != "robust")
            .map(|t| t.keys.len())
            .sum();
        // One of target.position and target.velocity, and not the wind's keys.
        assert_eq!(
            FULL.matches(" = ").count(),
            keys - 1 - schema::WIND_KEYS.len()
        );
        let wind = parse(&wind_full()).unwrap().setup.disturbance.unwrap();
        assert_eq!(
            (wind.turbulence, wind.correlation_time, wind.seed),
            (Some(0.2), Some(0.5), Some(3.0))
        );
        let joystick = parse(&velocity_full()).unwrap().problem;
        assert_eq!(joystick.target, crate::problem::Target::moving_at(1.5));
        let robust = parse(&robust_full()).unwrap().problem.robust.unwrap();
        assert_eq!(robust.rope_length_max, 1.4);
        assert_eq!(
            ROBUST.matches(" = ").count(),
            schema::table("robust").unwrap().keys.len()
        );
        let hoisting = parse(&hoisting_full()).unwrap().problem;
        assert_eq!(hoisting.hoist.len(), 2);
        assert_eq!(hoisting.hoist[0].start_time, Some(0.5));
        assert_eq!(hoisting.hoist[1].rope_length, 1.1);
        let hoist_keys = schema::table("hoist").unwrap().keys.len();
        assert_eq!(
            HOIST
                .split("[[hoist]]")
                .nth(1)
                .unwrap()
                .matches(" = ")
                .count(),
            hoist_keys
        );
    }

    #[test]
    fn every_field_of_the_types_is_a_schema_key() {
        // The other direction of `every_schema_key_is_accepted`: nothing the types hold is
        // missing from the schema (and so from the README's reference).
        let file = parse(FULL).unwrap();
        let problem = toml::Table::try_from(&file.problem).unwrap();
        let setup = toml::Table::try_from(parse(&wind_full()).unwrap().setup).unwrap();
        let hoisting = parse(&hoisting_full()).unwrap().problem;
        let hoisting = toml::Table::try_from(&hoisting).unwrap();
        let toml::Value::Array(moves) = &hoisting["hoist"] else {
            panic!("hoist is not an array of tables");
        };
        let robust = parse(&robust_full()).unwrap().problem;
        let robust = toml::Table::try_from(&robust).unwrap();
        let more = [
            ("hoist".to_string(), moves[0].clone()),
            ("robust".to_string(), robust["robust"].clone()),
        ];
        let mut fields = 0;
        for (table, values) in problem
            .iter()
            .chain(&setup)
            .chain(more.iter().map(|(k, v)| (k, v)))
        {
            let toml::Value::Table(values) = values else {
                panic!("{table} is not a table");
            };
            let t = SCHEMA.iter().find(|t| t.name == table.as_str());
            let t = t.unwrap_or_else(|| panic!("[{table}] is not in the schema"));
            for key in values.keys() {
                assert!(
                    t.keys.iter().any(|k| k.name == key.as_str()),
                    "{table}.{key} is not in the schema"
                );
                fields += 1;
            }
        }
        assert!(fields >= 20, "{fields}");
    }

    #[test]
    fn every_number_key_of_every_table_is_range_checked_by_its_name() {
        // 2e6 is beyond the magnitude rule (1e6) for every number key.
        let mut checked = 0;
        for t in SCHEMA {
            for k in t
                .keys
                .iter()
                .filter(|k| matches!(k.kind, Kind::Number { .. }))
            {
                let mut table = "";
                let mut line_number = 0;
                // The first [[hoist]] table's keys, as hoist[1].
                let source = match (t.repeated, t.name, k.name) {
                    (true, ..) => hoisting_full(),
                    (false, "robust", _) => robust_full(),
                    (false, "target", "velocity") => velocity_full(),
                    (false, "disturbance", key) if schema::WIND_KEYS.contains(&key) => wind_full(),
                    (false, ..) => FULL.to_string(),
                };
                let mut seen = 0;
                let text: Vec<String> = source
                    .lines()
                    .enumerate()
                    .map(|(i, line)| {
                        if let Some(name) = line.strip_prefix('[') {
                            table = name.trim_start_matches('[').trim_end_matches(']');
                            seen += usize::from(table == t.name);
                        }
                        let first = !t.repeated || seen == 1;
                        if table == t.name && first && line.starts_with(&format!("{} = ", k.name)) {
                            line_number = i + 1;
                            format!("{} = 2e6", k.name)
                        } else {
                            line.to_string()
                        }
                    })
                    .collect();
                assert!(line_number > 0, "{}.{} is not in FULL", t.name, k.name);
                let msg = parse(&text.join("\n")).unwrap_err().to_string();
                let name = match t.repeated {
                    true => schema::repeated_name(t.name, 0),
                    false => t.name.to_string(),
                };
                let expected = format!("line {line_number}: {name}.{} = 2e6: ", k.name);
                assert!(msg.starts_with(&expected), "{msg}");
                assert!(msg.contains("at most 1e6"), "{msg}");
                checked += 1;
            }
        }
        assert!(checked >= 20, "{checked}");
    }

    #[test]
    fn a_typo_gets_the_nearest_key_and_its_line() {
        let text = FULL.replace("rope_length", "rope_lenght");
        let msg = parse(&text).unwrap_err().to_string();
        assert_eq!(
            msg,
            "line 3, column 1: unknown key crane.rope_lenght, did you mean crane.rope_length?"
        );
    }

    #[test]
    fn a_choice_names_its_options() {
        let text = FULL.replace("model = \"linear\"", "model = \"quadratic\"");
        let msg = parse(&text).unwrap_err().to_string();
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
        let msg = parse(&text).unwrap_err().to_string();
        assert_eq!(msg, "line 21: limits.swing_angle = -0.1: must be > 0 (rad)");
    }
}

#[cfg(test)]
mod range_tests {
    use super::*;

    fn base() -> String {
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/paper-simulation.toml"
        ))
        .unwrap()
    }

    #[test]
    fn a_value_out_of_range_is_shown_as_written() {
        let text = base().replace("position = 10.0 ", "position = 5e6 ");
        let msg = parse(&text).unwrap_err().to_string();
        assert_eq!(
            msg,
            "line 9: target.position = 5e6: must be at most 1e6 in magnitude (m)"
        );
    }

    #[test]
    fn an_overflowing_number_names_its_key() {
        let text = base().replace("position = 10.0 ", "position = 1e309 ");
        let msg = parse(&text).unwrap_err().to_string();
        assert!(
            msg.starts_with("line 9: target.position = 1e309: the number overflows"),
            "{msg}"
        );
    }

    #[test]
    fn a_long_value_is_shortened() {
        let long = format!("\"{}\"", "a".repeat(10_000));
        let text = base().replace("position = 10.0 ", &format!("position = {long} "));
        let msg = parse(&text).unwrap_err().to_string();
        assert!(msg.len() < 300, "{msg}");
        assert!(msg.contains("(10002 characters)"), "{msg}");
    }
}
