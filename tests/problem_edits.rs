//! Edits of the built-in case study for the tests of bad input: a line replaced or inserted,
//! and the check that the error names the edited key at its line.

use std::path::PathBuf;

use dither_opt::problem::{LoadedProblem, ProblemError, SourceText, CASE_STUDY_TOML};

/// Loads the case study with one line replaced (or inserted after a header).
pub fn load_edited(edit: impl Fn(&str) -> String) -> Result<LoadedProblem, ProblemError> {
    let text = edit(CASE_STUDY_TOML);
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    LoadedProblem::from_source(SourceText::new("edited.toml", text), base)
}

/// Replaces the first line starting with `key_prefix` by `new_line` (which may be several).
pub fn replace_line<'a>(key_prefix: &'a str, new_line: &'a str) -> impl Fn(&str) -> String + 'a {
    let owned = new_line.to_string();
    move |text: &str| {
        let mut found = false;
        let out: Vec<String> = text
            .lines()
            .map(|l| {
                if !found && l.trim_start().starts_with(key_prefix) {
                    found = true;
                    owned.clone()
                } else {
                    l.to_string()
                }
            })
            .collect();
        assert!(found, "no line starting with {key_prefix}");
        out.join("\n")
    }
}

/// The 1-based line of the first line that contains `needle`.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

/// The error as the CLI prints it.
pub fn message(err: &ProblemError) -> String {
    err.to_string()
}

/// Inserts `lines` after the line `header` of the case study.
pub fn insert_after<'a>(header: &'a str, lines: &'a str) -> impl Fn(&str) -> String + 'a {
    move |text: &str| {
        let mut out = Vec::new();
        let mut found = false;
        for l in text.lines() {
            out.push(l.to_string());
            if !found && l.trim_start().starts_with(header) {
                found = true;
                out.push(lines.to_string());
            }
        }
        assert!(found, "no line starting with {header}");
        out.join("\n")
    }
}

/// Replaces the first line starting with `key_prefix` after the `entry`-th (0-based)
/// `[[actuators.entry]]` header.
pub fn replace_in_entry<'a>(
    entry: usize,
    key_prefix: &'a str,
    new_line: &'a str,
) -> impl Fn(&str) -> String + 'a {
    move |text: &str| {
        let mut headers = 0;
        let mut done = false;
        let out: Vec<String> = text
            .lines()
            .map(|l| {
                if l.starts_with("[[actuators.entry]]") {
                    headers += 1;
                }
                if !done && headers == entry + 1 && l.trim_start().starts_with(key_prefix) {
                    done = true;
                    new_line.to_string()
                } else {
                    l.to_string()
                }
            })
            .collect();
        assert!(done, "no {key_prefix} in entry {entry}");
        out.join("\n")
    }
}

/// Loads an edited case study and checks the error's field, its line (that of `needle`,
/// the edited line) and a part of its message.
pub fn assert_error_at(edit: impl Fn(&str) -> String, needle: &str, field: &str, says: &str) {
    let text = edit(CASE_STUDY_TOML);
    let line = line_of(&text, needle);
    let err = load_edited(edit).expect_err(field);
    let msg = message(&err);
    assert_eq!(err.field(), Some(field), "{msg}");
    assert!(
        msg.starts_with(&format!("edited.toml:{line}:")),
        "line {line}: {msg}"
    );
    assert!(msg.contains(says), "{says}: {msg}");
}
