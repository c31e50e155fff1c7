//! Every key an invalid-parameter error names is one a problem file has (`schema.rs`): a
//! value only code sets (a library field, a command's argument) is an invalid option, named
//! as such. Reads the source as text: the key is the first argument of each
//! `Error::invalid(` written as a literal.

mod common;

use craneplan::schema;

/// The literal first arguments of `Error::invalid(` in `code`, with the index of a repeated
/// table (`hoist[{}]`) dropped.
fn literal_keys(code: &str) -> Vec<String> {
    code.match_indices("Error::invalid(")
        .filter_map(|(at, call)| {
            let rest = code[at + call.len()..].trim_start();
            let literal = rest.strip_prefix('"')?;
            let key = &literal[..literal.find('"')?];
            Some(key.replace("[{}]", ""))
        })
        .collect()
}

/// A dotted key of the file, or a table's name (a rule about the table as a whole).
fn is_file_key(key: &str) -> bool {
    schema::key(key).is_some() || schema::table(key).is_some()
}

#[test]
fn every_invalid_parameter_names_a_key_of_the_problem_file() {
    let files = common::source_files();
    let mut seen = 0;
    let mut strays = Vec::new();
    for file in &files {
        let code = std::fs::read_to_string(file).unwrap();
        for key in literal_keys(&code) {
            seen += 1;
            if !is_file_key(&key) {
                strays.push(format!("{}: {key}", file.display()));
            }
        }
    }
    assert!(seen > 20, "only {seen} keys found: the scan is broken");
    assert!(strays.is_empty(), "keys in no problem file: {strays:#?}");
}

#[test]
fn the_scan_sees_a_key_in_no_file() {
    let code = r#"Err(Error::invalid(
        "Problem::hoist_clock", 1, "rule")); Error::invalid("hoist[{}].start_time", 2, "r")"#;
    let keys = literal_keys(code);
    assert_eq!(keys, ["Problem::hoist_clock", "hoist.start_time"]);
    assert!(!is_file_key(&keys[0]));
    assert!(is_file_key(&keys[1]));
    assert!(is_file_key("target") && !is_file_key("targets"));
}
