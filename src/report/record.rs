//! The run record (`run.json`): what was run, when, on how many threads, and which of its
//! phases completed; with the time and hash helpers it needs.

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// What was run, written as `run.json` in every output dir.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Version of dither-opt (`CARGO_PKG_VERSION`).
    pub tool_version: String,
    /// SHA-256 of the problem file, lower-case hex (see [`sha256_hex`]).
    pub problem_sha256: String,
    /// Random seed of the run.
    pub seed: u64,
    /// Start time, UTC, ISO-8601 (`2026-12-14T00:07:10Z`).
    pub start_time_utc: String,
    /// Wall-clock duration (s).
    pub wall_time_s: f64,
    /// Worker threads: those of the pool the run computed on (set it from the pool, e.g.
    /// `ThreadPool::current_num_threads`, when the run builds its own).
    pub threads: usize,
    /// The command line, one argument per element.
    pub command_line: Vec<String>,
    /// The run's phases in order and how each ended (empty for a command without phases).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub phases: Vec<PhaseRecord>,
    /// Whether an interrupt (Ctrl-C) cut the run short: some phase is
    /// [`PhaseState::Partial`] or [`PhaseState::Skipped`].
    #[serde(default)]
    pub interrupted: bool,
}

/// One phase of a run and how it ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseRecord {
    /// The phase's name (`search`, `sweeps`, ...).
    pub phase: String,
    /// How it ended.
    pub state: PhaseState,
    /// Wall-clock time from the phase's start to its end, s; absent for a phase that did not
    /// run and for the report, which writes this record while it runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_time_s: Option<f64>,
}

/// How a phase of a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseState {
    /// Ran to its end.
    Done,
    /// Cut short by an interrupt; what it completed is reported.
    Partial,
    /// Not run, or cut short and its partial results dropped, because of an interrupt.
    Skipped,
    /// Not asked for (`--no-sweeps`, `--no-sensitivity`, `--no-margins`).
    NotRequested,
}

impl PhaseState {
    /// How the state reads in a report.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Done => "done",
            Self::Partial => "cut short by an interrupt (what it completed is reported)",
            Self::Skipped => "skipped: interrupted",
            Self::NotRequested => "not requested",
        }
    }
}

impl RunRecord {
    /// Record the start of a run now: version, threads and command line are taken from the
    /// process; call [`RunRecord::finish`] at the end to set the wall time.
    pub fn start(problem_sha256: &str, seed: u64) -> (Self, std::time::Instant) {
        let record = Self {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            problem_sha256: problem_sha256.to_string(),
            seed,
            start_time_utc: iso8601_utc(SystemTime::now()),
            wall_time_s: 0.0,
            threads: rayon::current_num_threads(),
            command_line: std::env::args().collect(),
            phases: Vec::new(),
            interrupted: false,
        };
        (record, std::time::Instant::now())
    }

    /// Set the wall time from the instant returned by [`RunRecord::start`].
    pub fn finish(&mut self, started: std::time::Instant) {
        self.wall_time_s = started.elapsed().as_secs_f64();
    }

    /// The phases and how each ended, in one line (`-` when none are recorded).
    pub fn phases_summary(&self) -> String {
        if self.phases.is_empty() {
            return "-".to_string();
        }
        self.phases
            .iter()
            .map(|p| match p.wall_time_s {
                Some(t) => format!("{}: {} ({t:.1} s)", p.phase, p.state.describe()),
                None => format!("{}: {}", p.phase, p.state.describe()),
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// SHA-256 of some bytes as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// Format a time as UTC ISO-8601 with whole seconds, e.g. `2000-02-29T00:00:00Z`.
/// Times before 1970 are clamped to the epoch.
pub fn iso8601_utc(time: SystemTime) -> String {
    let secs = time
        .duration_since(UNIX_EPOCH)
        .unwrap_or(Duration::ZERO)
        .as_secs();
    iso8601_from_unix_seconds(secs)
}

/// Format seconds since 1970-01-01T00:00:00Z as UTC ISO-8601.
pub fn iso8601_from_unix_seconds(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

/// Proleptic Gregorian date (year, month 1-12, day 1-31) of a day count since 1970-01-01.
///
/// H. Hinnant's `civil_from_days` (chrono-compatible date algorithms,
/// <http://howardhinnant.github.io/date_algorithms.html>): shift the epoch to 0000-03-01 so
/// that leap days fall at the end of a 400-year era, then split era, year of era and day of
/// year with integer arithmetic.
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097); // [0, 146096]
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365; // [0, 399]
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100); // [0, 365]
    let mp = (5 * doy + 2) / 153; // [0, 11], March = 0
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}
