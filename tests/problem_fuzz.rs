//! The problem loader on mutated case-study text: lines deleted, duplicated and swapped,
//! numbers made extreme, values of another type, keys and bytes inserted, the text cut
//! short. Whatever the text, loading returns (no panic, within 10 s) and an error names the
//! file and a line; a text that loads also passes what `dither-opt check` does with it.
//!
//! 64 cases by default; `PROPTEST_CASES` sets another count for a long run.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use dither_opt::problem::{LoadedProblem, ProblemError, SourceText, CASE_STUDY_TOML};
use proptest::prelude::*;
use proptest::sample::{select, Index};
use proptest::test_runner::Config;

/// Numbers that break naive arithmetic or parsing.
const EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "1.7976931348623157e308",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "\"NaN\"",
    "\"inf\"",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999999999",
    "4294967296",
    "0x7fffffff",
    "1_000_000",
];

/// Values of every TOML type.
const VALUES: &[&str] = &[
    "\"x\"",
    "\"\"",
    "true",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "[\"a\", 1]",
    "[[1.0, 2.0]]",
    "{}",
    "{ kind = \"random\" }",
    "{ count = 0 }",
    "1979-05-27T07:32:00Z",
    "'''\nmulti\n'''",
];

/// Lines to insert: keys of the schema, unknown keys, table headers.
const LINES: &[&str] = &[
    "kind = \"rail_stack\"",
    "kind = \"wheel_patches\"",
    "name = \"rail-stack\"",
    "modal_file = \"wheel-modes-example.csv\"",
    "receptance_file = \"missing.csv\"",
    "count = 1000000000",
    "scenarios = 64",
    "blocks = [{ r_min = 0.0, r_max = 0.1, z_min = 0.0, z_max = 0.1 }]",
    "angles = []",
    "angles = { count = 0 }",
    "polarities = [1.0]",
    "bands_hz = [50.0]",
    "levels_db = [1e300]",
    "statistic = \"quantile\"",
    "quantile = 0.5",
    "conditions = [{ name = \"c\", speed_kmh = 1e300 }]",
    "unknown_key = 1",
    "[[actuators.entry]]",
    "[actuators.entry.material]",
    "[wheel.geometry]",
    "[robust.uncertain]",
    "[listener.background]",
    "[track.lateral]",
    "[simulation.disturbance]",
    "[design.amplitude_v_by_actuator]",
    "[[robust.conditions]]",
    "[",
    "]]",
    "a.b.c = 1",
    "\"quoted key\" = 1",
];

/// One change to the text.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
    Number(Index, &'static str),
    Value(Index, &'static str),
    InsertLine(Index, &'static str),
    InsertBytes(Index, Vec<u8>),
    Truncate(Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        3 => (any::<Index>(), select(EXTREMES)).prop_map(|(i, v)| Mutation::Number(i, v)),
        2 => (any::<Index>(), select(VALUES)).prop_map(|(i, v)| Mutation::Value(i, v)),
        2 => (any::<Index>(), select(LINES)).prop_map(|(i, l)| Mutation::InsertLine(i, l)),
        1 => (any::<Index>(), prop::collection::vec(any::<u8>(), 1..6))
            .prop_map(|(i, b)| Mutation::InsertBytes(i, b)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ]
}

/// Byte ranges of the lines (without their newline).
fn lines(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, b) in text.iter().enumerate() {
        if *b == b'\n' {
            out.push(start..i);
            start = i + 1;
        }
    }
    out.push(start..text.len());
    out
}

/// Byte ranges of the number literals of the text (digits not inside a word).
fn numbers(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    let word = |b: u8| b.is_ascii_alphanumeric() || b == b'_' || b == b'.';
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (text[i] == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !word(text[i - 1])) {
            let mut end = i + 1;
            while end < text.len() && (word(text[end]) || matches!(text[end], b'+' | b'-')) {
                end += 1;
            }
            out.push(i..end);
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the values of `key = value` lines (up to a comment).
fn values(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    lines(text)
        .into_iter()
        .filter_map(|line| {
            let l = &text[line.clone()];
            let eq = l.windows(3).position(|w| w == b" = ")? + 3;
            let end = l
                .iter()
                .position(|b| *b == b'#')
                .filter(|&h| h > eq)
                .unwrap_or(l.len());
            Some(line.start + eq..line.start + end)
        })
        .collect()
}

fn splice(text: &mut Vec<u8>, range: std::ops::Range<usize>, with: &[u8]) {
    text.splice(range, with.iter().copied());
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let lines = lines(text);
    match m {
        Mutation::DeleteLine(i) => {
            let l = i.get(&lines).clone();
            let end = (l.end + 1).min(text.len());
            splice(text, l.start..end, b"");
        }
        Mutation::DuplicateLine(i) => {
            let l = i.get(&lines).clone();
            let mut copy = text[l.clone()].to_vec();
            copy.push(b'\n');
            splice(text, l.start..l.start, &copy);
        }
        Mutation::SwapLines(a, b) => {
            let (a, b) = (a.get(&lines).clone(), b.get(&lines).clone());
            let (first, second) = if a.start <= b.start { (a, b) } else { (b, a) };
            if first.end <= second.start {
                let (x, y) = (text[first.clone()].to_vec(), text[second.clone()].to_vec());
                splice(text, second, &x);
                splice(text, first, &y);
            }
        }
        Mutation::Number(i, v) => {
            let found = numbers(text);
            if !found.is_empty() {
                splice(text, i.get(&found).clone(), v.as_bytes());
            }
        }
        Mutation::Value(i, v) => {
            let found = values(text);
            if !found.is_empty() {
                splice(text, i.get(&found).clone(), v.as_bytes());
            }
        }
        Mutation::InsertLine(i, l) => {
            let at = i.get(&lines).start;
            splice(text, at..at, format!("{l}\n").as_bytes());
        }
        Mutation::InsertBytes(i, b) => {
            let at = i.index(text.len() + 1);
            splice(text, at..at, b);
        }
        Mutation::Truncate(i) => {
            let at = i.index(text.len() + 1);
            text.truncate(at);
        }
    }
}

/// Loads a text as `fuzz.toml`; bytes that are not UTF-8 go through a file, as the CLI
/// reads them.
fn load(bytes: Vec<u8>) -> Result<LoadedProblem, ProblemError> {
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    match String::from_utf8(bytes) {
        Ok(text) => LoadedProblem::from_source(SourceText::new("fuzz.toml", text), base),
        Err(err) => {
            let dir = tempfile::tempdir().expect("temp dir");
            let path = dir.path().join("fuzz.toml");
            std::fs::write(&path, err.as_bytes()).expect("write");
            LoadedProblem::load(Some(&path))
        }
    }
}

/// Whether a message starts with `fuzz.toml:<line>:`.
fn names_file_and_line(message: &str) -> bool {
    let Some(at) = message.find("fuzz.toml:") else {
        return false;
    };
    let rest = &message[at + "fuzz.toml:".len()..];
    let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
    digits > 0 && rest[digits..].starts_with(':')
}

static CASES: AtomicUsize = AtomicUsize::new(0);

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(64)
}

proptest! {
    #![proptest_config(Config { cases: cases(), ..Config::default() })]

    #[test]
    fn a_mutated_case_study_loads_or_names_file_and_line(
        mutations in prop::collection::vec(mutation(), 1..5)
    ) {
        let mut text = CASE_STUDY_TOML.as_bytes().to_vec();
        for m in &mutations {
            apply(&mut text, m);
        }
        let start = Instant::now();
        let result = load(text);
        let elapsed = start.elapsed();
        let n = CASES.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(10_000) {
            eprintln!("problem_fuzz: {n} cases");
        }
        prop_assert!(elapsed < Duration::from_secs(10), "took {elapsed:?}");
        match result {
            Ok(loaded) => {
                // What `check` does with a problem that loads.
                let p = &loaded.problem;
                let _ = (p.operating.speed(), p.operating.slip_velocity(), p.minimum_sample_rate());
                let printed = toml::to_string_pretty(p);
                prop_assert!(printed.is_ok(), "{printed:?}");
            }
            Err(err) => {
                let message = err.to_string();
                prop_assert!(names_file_and_line(&message), "{message}");
                prop_assert!(message.len() < 4000, "{} bytes", message.len());
            }
        }
    }
}
