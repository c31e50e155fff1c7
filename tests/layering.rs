//! The one-way layering the README's *How it works* describes: the foundation (`problem`,
//! `schema`, `numbers`, `error`), then `crane`, `planner`, `analysis` and `io`, each using
//! only what comes before it (and itself). Doc links (`//!`, `///`) may point anywhere; code
//! may not. Reads the source as text.

mod common;

use std::path::Path;

/// The layers in order; a file may use its own layer and those before it.
const LAYERS: [&str; 5] = ["foundation", "crane", "planner", "analysis", "io"];
const FOUNDATION: [&str; 4] = ["problem", "schema", "numbers", "error"];

fn rank(module: &str) -> Option<usize> {
    if FOUNDATION.contains(&module) {
        return Some(0);
    }
    LAYERS.iter().position(|l| *l == module)
}

/// The top modules `code` names as `crate::name`, `crate::{name, ...}` included.
fn used_modules(code: &str) -> Vec<String> {
    let mut used = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        let names = match rest.strip_prefix('{') {
            Some(group) => group.split('}').next().unwrap_or(""),
            None => rest,
        };
        for name in names.split(',') {
            let name: String = name
                .trim()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                used.push(name);
            }
        }
    }
    used
}

#[test]
fn every_import_runs_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = common::source_files();
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in &files {
        let relative = file.strip_prefix(&src).unwrap();
        let top = relative.iter().next().and_then(|c| c.to_str()).unwrap();
        let Some(own) = rank(top.trim_end_matches(".rs")) else {
            continue; // lib.rs, main.rs and the command line come after every layer.
        };
        checked += 1;
        let text = std::fs::read_to_string(file).unwrap();
        for (number, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for module in used_modules(code) {
                match rank(&module) {
                    Some(r) if r > own => broken.push(format!(
                        "{}:{}: {} uses crate::{module}",
                        relative.display(),
                        number + 1,
                        LAYERS[own]
                    )),
                    _ => {}
                }
            }
        }
    }
    assert!(checked > 40, "only {checked} files read");
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_rule_sees_a_wrong_way_import() {
    assert_eq!(
        used_modules("use crate::{analysis::metrics, crane::model};"),
        ["analysis", "crane"]
    );
    assert_eq!(used_modules("let x = crate::io::write::x();"), ["io"]);
    assert!(rank("io") > rank("planner"));
    assert!(rank("problem") < rank("crane"));
}
