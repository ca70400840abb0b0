//! The variants of a study run on this machine: each is an ordinary `dither-opt run` in a
//! process of its own, at most `jobs` at a time.
//!
//! A process per variant, not a run in this process: a run owns its output dir's lock, its
//! atomic commit and its Ctrl-C handling (what it completed is written, exit 130), and a
//! run that fails or is killed cannot take the other variants with it. Each child is in a
//! process group of its own, so that a Ctrl-C at the terminal reaches this process only:
//! it forwards one interrupt per Ctrl-C to the runs under way and starts no more, so that
//! the first Ctrl-C lets each run write what it completed and a second aborts them, as
//! for a single run.

use std::io::Read;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::thread::JoinHandle;
use std::time::Duration;

use super::{Plan, StudyError};
use crate::interrupt::Interrupt;

/// How often the running processes are looked at.
const POLL: Duration = Duration::from_millis(50);

/// Longest tail of a failed run's stderr that is kept (characters).
const STDERR_TAIL_CHARS: usize = 2000;

/// The exit code of a run cut short by Ctrl-C.
pub const INTERRUPTED_EXIT: i32 = 130;

/// How one variant's run ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Exit code 0.
    Finished,
    /// Cut short by Ctrl-C (exit code 130): what it completed is written.
    Interrupted,
    /// Any other end: the exit code (none: killed by a signal) and the end of its stderr.
    Failed {
        /// The exit code.
        code: Option<i32>,
        /// The last lines of its stderr.
        stderr: String,
    },
}

/// A run under way.
struct Running {
    index: usize,
    child: Child,
    stderr: Option<JoinHandle<String>>,
    interrupts_sent: usize,
}

/// Runs the variants `indices` of `plan` with the binary `exe`, at most `jobs` at a time,
/// each on one thread; calls `on_end` as each ends (in the order they end). When
/// `interrupt` is requested no further run starts and each request is passed on to the
/// runs under way. Returns every run's outcome in the order of `indices` (runs never
/// started are left out).
pub fn run_variants(
    exe: &Path,
    plan: &Plan,
    indices: &[usize],
    jobs: usize,
    interrupt: &Interrupt,
    mut on_end: impl FnMut(usize, &Outcome),
) -> Result<Vec<(usize, Outcome)>, StudyError> {
    let jobs = jobs.max(1);
    let mut pending = indices.iter().copied();
    let mut running: Vec<Running> = Vec::new();
    let mut ended: Vec<(usize, Outcome)> = Vec::new();
    loop {
        while running.len() < jobs && !interrupt.is_requested() {
            let Some(index) = pending.next() else { break };
            running.push(start(exe, plan, index)?);
        }
        if running.is_empty() {
            break;
        }
        let requests = interrupt.requests();
        let mut i = 0;
        while i < running.len() {
            let r = &mut running[i];
            while r.interrupts_sent < requests {
                send_interrupt(&mut r.child);
                r.interrupts_sent += 1;
            }
            match r.child.try_wait() {
                Ok(Some(status)) => {
                    let mut r = running.swap_remove(i);
                    let stderr = r.stderr.take().and_then(|h| h.join().ok());
                    let outcome = match status.code() {
                        Some(0) => Outcome::Finished,
                        Some(INTERRUPTED_EXIT) => Outcome::Interrupted,
                        code => Outcome::Failed {
                            code,
                            stderr: tail(&stderr.unwrap_or_default()),
                        },
                    };
                    on_end(r.index, &outcome);
                    ended.push((r.index, outcome));
                }
                Ok(None) => i += 1,
                Err(source) => {
                    return Err(StudyError::Spawn {
                        program: exe.display().to_string(),
                        source,
                    })
                }
            }
        }
        std::thread::sleep(POLL);
    }
    ended.sort_by_key(|(index, _)| indices.iter().position(|i| i == index));
    Ok(ended)
}

/// Starts variant `index`'s run, its stderr read into memory by a thread of its own (a
/// full pipe would stall the run).
fn start(exe: &Path, plan: &Plan, index: usize) -> Result<Running, StudyError> {
    let mut command = Command::new(exe);
    command
        .args(plan.run_arguments(index, "1"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        command.process_group(0);
    }
    let mut child = command.spawn().map_err(|source| StudyError::Spawn {
        program: exe.display().to_string(),
        source,
    })?;
    let stderr = child.stderr.take().map(|mut pipe| {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = pipe.read_to_string(&mut text);
            text
        })
    });
    Ok(Running {
        index,
        child,
        stderr,
        interrupts_sent: 0,
    })
}

/// Passes a Ctrl-C on to a run: SIGINT on Unix (through `kill`, the standard tool, as the
/// library has no signal binding of its own), a kill elsewhere.
fn send_interrupt(child: &mut Child) {
    #[cfg(unix)]
    {
        let sent = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if sent {
            return;
        }
    }
    let _ = child.kill();
}

/// The end of a text, at most [`STDERR_TAIL_CHARS`] characters, from a line start.
fn tail(text: &str) -> String {
    let text = text.trim_end();
    let count = text.chars().count();
    if count <= STDERR_TAIL_CHARS {
        return text.to_string();
    }
    let cut: String = text.chars().skip(count - STDERR_TAIL_CHARS).collect();
    match cut.find('\n') {
        Some(nl) => cut[nl + 1..].to_string(),
        None => cut,
    }
}
