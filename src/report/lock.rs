//! One writer per output dir: the lock file `DIR/.lock`.
//!
//! A command that writes a result set takes the lock before any work
//! ([`OutputLock::acquire`]): the file is created with `create_new` (atomic: of two
//! processes, one gets it) and holds the owner's pid. A lock whose pid no longer runs was
//! left by a killed process and is taken over; on platforms where that cannot be told
//! (anything but Linux, where `/proc/<pid>` tells) a lock is always respected and the
//! message says how to remove it. Acquiring also checks the location: `DIR` must be a
//! directory or creatable as one, and writable.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::output::registry;
use super::ReportError;

/// Name of the lock file in an output dir.
pub const LOCK_FILE: &str = ".lock";

/// Whether process `pid` runs: `Some` on Linux (`/proc/<pid>` exists), `None` where the
/// platform gives no cheap answer. This process always runs.
pub fn process_alive(pid: u32) -> Option<bool> {
    if pid == std::process::id() {
        return Some(true);
    }
    if cfg!(target_os = "linux") {
        Some(Path::new("/proc").join(pid.to_string()).exists())
    } else {
        None
    }
}

/// The held lock of an output dir; dropping it releases the lock (and removes the dir
/// again if acquiring created it and nothing was written into it).
#[derive(Debug)]
pub struct OutputLock {
    dir: PathBuf,
    path: PathBuf,
    created_dir: bool,
}

impl OutputLock {
    /// Checks that `dir` is (or can be created as) a writable directory, creates it, and
    /// takes its lock. Errors: [`ReportError::OutputLocation`] naming the offending path,
    /// [`ReportError::Locked`] naming the dir and the owner's pid.
    pub fn acquire(dir: &Path) -> Result<Self, ReportError> {
        let created_dir = prepare_location(dir)?;
        let path = dir.join(LOCK_FILE);
        // Twice at most: once more after removing a stale lock. Only a lock taken is an
        // `OutputLock`: dropping one releases the file, which a refusal must not.
        for _ in 0..2 {
            match create_lock_file(&path) {
                Ok(()) => {
                    registry().locks.push(path.clone());
                    return Ok(Self {
                        dir: dir.to_path_buf(),
                        path,
                        created_dir,
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => {
                    return Err(ReportError::OutputLocation {
                        path: dir.to_path_buf(),
                        reason: format!("cannot write in it: {e}"),
                    })
                }
            }
            let owner = fs::read_to_string(&path)
                .ok()
                .and_then(|t| t.trim().parse::<u32>().ok());
            match owner.map(|pid| (pid, process_alive(pid))) {
                Some((_, Some(false))) => {
                    // Left by a process that no longer runs: stale, taken over.
                    let _ = fs::remove_file(&path);
                }
                Some((pid, alive)) => {
                    return Err(ReportError::Locked {
                        dir: dir.to_path_buf(),
                        owner: Some(pid),
                        unknown_liveness: alive.is_none(),
                    })
                }
                None => {
                    return Err(ReportError::Locked {
                        dir: dir.to_path_buf(),
                        owner: None,
                        unknown_liveness: true,
                    })
                }
            }
        }
        Err(ReportError::Locked {
            dir: dir.to_path_buf(),
            owner: None,
            unknown_liveness: false,
        })
    }

    /// The locked dir.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let mut r = registry();
        let _ = fs::remove_file(&self.path);
        r.locks.retain(|l| *l != self.path);
        if self.created_dir {
            // Only an empty dir goes: a run refused after the lock leaves no trace.
            let _ = fs::remove_dir(&self.dir);
        }
    }
}

/// Creates the lock file, failing if it exists, with this process's pid in it.
fn create_lock_file(path: &Path) -> std::io::Result<()> {
    let mut f = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    writeln!(f, "{}", std::process::id())
}

/// Checks the location and creates `dir` if needed; returns whether it was created.
fn prepare_location(dir: &Path) -> Result<bool, ReportError> {
    let bad = |path: &Path, reason: &str| ReportError::OutputLocation {
        path: path.to_path_buf(),
        reason: reason.to_string(),
    };
    if dir.is_dir() {
        return Ok(false);
    }
    if dir.exists() {
        return Err(bad(dir, "is a file, not a directory"));
    }
    // The nearest existing ancestor must be a directory.
    if let Some(file) = dir
        .ancestors()
        .skip(1)
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .filter(|a| !a.is_dir())
    {
        return Err(ReportError::OutputLocation {
            path: dir.to_path_buf(),
            reason: format!(
                "cannot be created: {} is a file, not a directory",
                file.display()
            ),
        });
    }
    fs::create_dir_all(dir).map_err(|e| ReportError::OutputLocation {
        path: dir.to_path_buf(),
        reason: format!("cannot be created: {e}"),
    })?;
    Ok(true)
}
