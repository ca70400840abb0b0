//! The output directory writer.
//!
//! Every command that writes results writes into one output dir (default
//! `results/<problem-name>/`, see [`default_output_dir`]) through an [`OutputDir`]:
//!
//! * files are first written into a private staging subdir `DIR/.staging-<pid>-<n>/`;
//! * [`OutputDir::commit`] renames each staged file into `DIR` (a rename within one file
//!   system is atomic, so every file in `DIR` is either the old one or the whole new one) and
//!   removes the staging dir;
//! * if the run fails before `commit` (an error, a panic), dropping the `OutputDir` removes
//!   the staging dir: `DIR` is left exactly as it was, with no half-written file;
//! * a staging dir left by a process that was killed (its pid no longer runs) is removed by
//!   the next [`OutputDir::create`] in `DIR` (on Linux, where `/proc` tells; elsewhere it
//!   is left and reported, [`OutputDir::stale_staging_left`]).
//!
//! The files of one result set are listed in `DIR/.manifest.json`. An output dir made with
//! [`OutputDir::create_replacing`] (`dither-opt run`) replaces the previous set whole: the
//! files of the previous manifest that the new set does not hold are removed at the commit.
//! One made with [`OutputDir::create`] adds to the set (`dither-opt report DIR` rebuilds the
//! report and keeps the WAV files and raw tables of the run). Files no manifest lists are
//! never touched. During the commit the manifest lists the old and the new files together,
//! so that a commit killed half-way leaves nothing the next run does not know of.
//!
//! [`abandon_all`] is for an abort that exits the process at once: it waits for a commit in
//! progress, then removes every staging dir and lock of the process.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use serde::{Deserialize, Serialize};

use super::lock::process_alive;
use super::ReportError;

pub use super::record::{
    civil_from_days, iso8601_from_unix_seconds, iso8601_utc, sha256_hex, PhaseRecord, PhaseState,
    RunRecord,
};

/// Prefix of staging subdirs (hidden, never a result file name).
pub const STAGING_PREFIX: &str = ".staging-";

/// Name of the list of the result set's files in an output dir.
pub const MANIFEST_FILE: &str = ".manifest.json";

static STAGING_COUNTER: AtomicU64 = AtomicU64::new(0);

/// What this process holds in output dirs, for [`abandon_all`].
#[derive(Debug, Default)]
pub(super) struct Registry {
    /// Staging dirs not yet committed or dropped.
    staging: Vec<PathBuf>,
    /// Lock files held ([`super::lock::OutputLock`]).
    pub(super) locks: Vec<PathBuf>,
    /// Set by [`abandon_all`]: no write or commit starts any more.
    abandoned: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    staging: Vec::new(),
    locks: Vec::new(),
    abandoned: false,
});

/// The registry, locked (a panic while it was held leaves it usable: it is plain lists).
pub(super) fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// For an abort that exits the process right after: waits for a commit or a file write in
/// progress to end, then removes every staging dir and lock file this process holds and
/// makes every later write or commit fail. Output dirs are left as they were before the
/// abandoned writers (or with a whole committed set).
pub fn abandon_all() {
    let mut r = registry();
    r.abandoned = true;
    for dir in r.staging.drain(..) {
        let _ = fs::remove_dir_all(&dir);
    }
    for lock in r.locks.drain(..) {
        let _ = fs::remove_file(&lock);
    }
}

/// The default output dir of a problem: `results/<problem-name>/` (relative to the working
/// directory), with the name reduced to a safe file name.
pub fn default_output_dir(problem_name: &str) -> PathBuf {
    Path::new("results").join(safe_file_stem(problem_name))
}

/// Reduce a label to a safe file stem: ASCII letters, digits, `-`, `_` and `.` are kept,
/// everything else becomes `-`; leading dots are dropped; an empty result becomes `unnamed`.
pub fn safe_file_stem(label: &str) -> String {
    let mapped: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '-'
            }
        })
        .collect();
    let trimmed = mapped.trim_start_matches('.');
    if trimmed.is_empty() {
        "unnamed".to_string()
    } else {
        trimmed.to_string()
    }
}

/// Whether `name` is a plain, visible file name (no separators, no leading dot): the only
/// names staged, listed in a manifest or removed through one.
fn is_plain_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && !name.contains(['/', '\\'])
        && Path::new(name).file_name().is_some_and(|f| f == name)
}

/// The manifest's content.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Manifest {
    /// The result set's file names.
    files: BTreeSet<String>,
}

/// The files of the result set in `root` (none without a readable manifest; names that are
/// not plain file names are ignored, so that a manifest never reaches outside `root`).
fn read_manifest(root: &Path) -> BTreeSet<String> {
    fs::read_to_string(root.join(MANIFEST_FILE))
        .ok()
        .and_then(|text| serde_json::from_str::<Manifest>(&text).ok())
        .map(|m| m.files.into_iter().filter(|n| is_plain_name(n)).collect())
        .unwrap_or_default()
}

/// How a commit treats the previous result set of the dir.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// The new files join the set (rewritten ones replace their namesakes).
    Add,
    /// The new set replaces the previous one whole.
    Replace,
}

/// An output dir being written; see the module documentation for the atomicity rule.
#[derive(Debug)]
pub struct OutputDir {
    root: PathBuf,
    staging: PathBuf,
    staged: Vec<String>,
    committed: bool,
    mode: Mode,
    stale_left: Vec<PathBuf>,
}

impl OutputDir {
    /// Create (if needed) the output dir `root` and a fresh staging subdir in it; the files
    /// committed join the dir's result set.
    pub fn create(root: &Path) -> Result<Self, ReportError> {
        Self::with_mode(root, Mode::Add)
    }

    /// As [`OutputDir::create`], but the files committed replace the dir's previous result
    /// set whole (the files of its manifest that are not written again are removed).
    pub fn create_replacing(root: &Path) -> Result<Self, ReportError> {
        Self::with_mode(root, Mode::Replace)
    }

    fn with_mode(root: &Path, mode: Mode) -> Result<Self, ReportError> {
        fs::create_dir_all(root).map_err(|e| ReportError::io(root, e))?;
        let stale_left = remove_stale_staging(root);
        let n = STAGING_COUNTER.fetch_add(1, Ordering::Relaxed);
        let staging = root.join(format!("{STAGING_PREFIX}{}-{n}", std::process::id()));
        {
            let mut r = registry();
            if r.abandoned {
                return Err(ReportError::Abandoned);
            }
            fs::create_dir(&staging).map_err(|e| ReportError::io(&staging, e))?;
            r.staging.push(staging.clone());
        }
        Ok(Self {
            root: root.to_path_buf(),
            staging,
            staged: Vec::new(),
            committed: false,
            mode,
            stale_left,
        })
    }

    /// The final output dir.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Staging dirs of other processes found in the dir that were left in place because
    /// this platform cannot tell whether their process still runs.
    pub fn stale_staging_left(&self) -> &[PathBuf] {
        &self.stale_left
    }

    /// Stage a file `name` (a plain file name, no separators) with these bytes; returns the
    /// path it will have after [`OutputDir::commit`]. Writing a name twice keeps the last.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<PathBuf, ReportError> {
        if !is_plain_name(name) {
            return Err(ReportError::BadFileName {
                name: name.to_string(),
            });
        }
        let staged = self.staging.join(name);
        {
            // Held during the write, so that an abort never removes a dir being written.
            let r = registry();
            if r.abandoned {
                return Err(ReportError::Abandoned);
            }
            fs::write(&staged, bytes).map_err(|e| ReportError::io(&staged, e))?;
        }
        if !self.staged.iter().any(|s| s == name) {
            self.staged.push(name.to_string());
        }
        Ok(self.root.join(name))
    }

    /// Stage `value` as pretty-printed JSON.
    pub fn write_json<T: Serialize>(
        &mut self,
        name: &str,
        value: &T,
    ) -> Result<PathBuf, ReportError> {
        let text = serde_json::to_string_pretty(value).map_err(|e| ReportError::Json {
            path: self.root.join(name),
            source: e,
        })?;
        self.write(name, text.as_bytes())
    }

    /// Move every staged file into the output dir (one atomic rename each), remove the
    /// files of the previous result set a replacing dir does not write again, and remove
    /// the staging dir. Returns the final paths in the order they were first written.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, ReportError> {
        let mut r = registry();
        if r.abandoned {
            return Err(ReportError::Abandoned);
        }
        let previous = read_manifest(&self.root);
        let new: BTreeSet<String> = self.staged.iter().cloned().collect();
        let both: BTreeSet<String> = previous.union(&new).cloned().collect();
        // First the list of both sets: a commit killed from here on leaves no file that
        // the next run's commit would not know of.
        self.write_manifest(&both)?;
        let mut paths = Vec::with_capacity(self.staged.len());
        for name in &self.staged {
            let from = self.staging.join(name);
            let to = self.root.join(name);
            fs::rename(&from, &to).map_err(|e| ReportError::io(&to, e))?;
            paths.push(to);
        }
        let kept = match self.mode {
            Mode::Add => both,
            Mode::Replace => {
                for stale in previous.difference(&new) {
                    let path = self.root.join(stale);
                    match fs::remove_file(&path) {
                        Ok(()) => {}
                        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                        Err(e) => return Err(ReportError::io(&path, e)),
                    }
                }
                new
            }
        };
        self.write_manifest(&kept)?;
        fs::remove_dir(&self.staging).map_err(|e| ReportError::io(&self.staging, e))?;
        r.staging.retain(|s| *s != self.staging);
        self.committed = true;
        Ok(paths)
    }

    /// Writes the manifest through the staging dir (one rename).
    fn write_manifest(&self, files: &BTreeSet<String>) -> Result<(), ReportError> {
        let target = self.root.join(MANIFEST_FILE);
        let text = serde_json::to_string_pretty(&Manifest {
            files: files.clone(),
        })
        .map_err(|source| ReportError::Json {
            path: target.clone(),
            source,
        })?;
        let staged = self.staging.join(MANIFEST_FILE);
        fs::write(&staged, text).map_err(|e| ReportError::io(&staged, e))?;
        fs::rename(&staged, &target).map_err(|e| ReportError::io(&target, e))
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: a failed run must not leave partial files behind.
            let mut r = registry();
            let _ = fs::remove_dir_all(&self.staging);
            r.staging.retain(|s| *s != self.staging);
        }
    }
}

/// Removes the staging dirs in `root` whose process no longer runs; returns those left
/// because the platform cannot tell.
fn remove_stale_staging(root: &Path) -> Vec<PathBuf> {
    let mut left = Vec::new();
    let Ok(entries) = fs::read_dir(root) else {
        return left;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = name
            .strip_prefix(STAGING_PREFIX)
            .and_then(|rest| rest.split('-').next())
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        match process_alive(pid) {
            Some(true) => {}
            Some(false) => {
                let _ = fs::remove_dir_all(entry.path());
            }
            None => left.push(entry.path()),
        }
    }
    left
}
