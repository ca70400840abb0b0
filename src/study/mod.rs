//! Network studies: the variants of a study file (`problem::study`) run as ordinary
//! `dither-opt run`s, on this machine ([`local`]) or as a Slurm job array ([`slurm`]), and
//! their results summed up in one table ([`summary`]).
//!
//! A study's output dir holds one result folder per variant, `DIR/<variant>/`, written by
//! that variant's run, and the study's own files: `DIR/problems/<variant>.toml` (the
//! variant problem files the runs read), `DIR/variants.json` (the [`StudyRecord`]: the
//! variants in study order with their problem hashes), `DIR/slurm/` (the job-array script,
//! its list of variants, the jobs submitted and the tasks' logs) and the merged summary
//! (`study.csv`, `study.json`, `study.html`). The report layer writes them all.
//!
//! A variant is finished when its `run.json` records the problem hash of its variant file,
//! this tool version and every phase finished ([`VariantState::of`]); a finished variant
//! is never run again.

pub mod local;
pub mod slurm;
pub mod summary;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::problem::study::{RunSettings, Study};

/// The folder of the variant problem files in a study's output dir.
pub const PROBLEMS_DIR: &str = "problems";
/// The folder of the Slurm files in a study's output dir.
pub const SLURM_DIR: &str = "slurm";

/// Errors of running a study: starting processes, talking to Slurm.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A program could not be started.
    #[error("cannot start {program}: {source}")]
    Spawn {
        /// The program.
        program: String,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A Slurm command failed.
    #[error("{command}: {message}")]
    Slurm {
        /// The command line.
        command: String,
        /// What it said.
        message: String,
    },
}

/// What a study's output dir records of the study: written at every `study` command, read
/// by `study status` and `study merge`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRecord {
    /// The study's name.
    pub name: String,
    /// What it is.
    #[serde(default)]
    pub description: String,
    /// The study file, as given.
    pub study_file: String,
    /// The base problem file.
    pub base: String,
    /// What every variant's run does.
    pub run: RunSettings,
    /// The variants in study order.
    pub variants: Vec<VariantRecord>,
}

/// One variant of a [`StudyRecord`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantRecord {
    /// The variant's name (its result folder).
    pub name: String,
    /// SHA-256 of its problem file.
    pub problem_sha256: String,
    /// Where its row is (`study.toml:12:1`, `curves.csv:4`).
    pub origin: String,
    /// The values it sets (`operating.speed_kmh = 60`).
    pub overrides: Vec<String>,
}

impl StudyRecord {
    /// The record of a loaded study.
    pub fn of(study: &Study) -> Self {
        Self {
            name: study.name.clone(),
            description: study.description.clone(),
            study_file: study.source.name.display().to_string(),
            base: study.base.display().to_string(),
            run: study.run.clone(),
            variants: study
                .variants
                .iter()
                .map(|v| VariantRecord {
                    name: v.name.clone(),
                    problem_sha256: v.hash.clone(),
                    origin: v.origin.to_string(),
                    overrides: v
                        .overrides
                        .iter()
                        .map(|o| format!("{} = {}", o.key, o.value))
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Where a study's variants are: their problem files and result folders in the output dir.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The study's output dir, absolute (Slurm tasks run in other working directories).
    pub dir: PathBuf,
    /// What every variant's run does.
    pub run: RunSettings,
    /// The variants in study order.
    pub variants: Vec<Planned>,
}

/// One variant of a [`Plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// The variant's name.
    pub name: String,
    /// SHA-256 of its problem file.
    pub problem_sha256: String,
    /// Its problem file, `DIR/problems/<name>.toml`.
    pub problem: PathBuf,
    /// Its result folder, `DIR/<name>/`.
    pub out: PathBuf,
}

impl Plan {
    /// The plan of a recorded study in `dir`.
    pub fn new(record: &StudyRecord, dir: &Path) -> Self {
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let variants = record
            .variants
            .iter()
            .map(|v| Planned {
                name: v.name.clone(),
                problem_sha256: v.problem_sha256.clone(),
                problem: dir.join(PROBLEMS_DIR).join(format!("{}.toml", v.name)),
                out: dir.join(&v.name),
            })
            .collect();
        Self {
            dir,
            run: record.run.clone(),
            variants,
        }
    }

    /// The arguments of `dither-opt` that run variant `index` on `threads` threads (the
    /// result does not depend on the count).
    pub fn run_arguments(&self, index: usize, threads: &str) -> Vec<String> {
        let v = &self.variants[index];
        let mut args = vec![
            "-q".to_string(),
            "run".to_string(),
            v.problem.display().to_string(),
            "--out".to_string(),
            v.out.display().to_string(),
            "--threads".to_string(),
            threads.to_string(),
        ];
        args.extend(run_options(&self.run));
        args
    }
}

/// The `run` options of a study's `[run]` table.
fn run_options(run: &RunSettings) -> Vec<String> {
    let mut args = Vec::new();
    if let Some(budget) = run.budget {
        args.extend(["--budget".to_string(), budget.to_string()]);
    }
    if !run.sweeps {
        args.push("--no-sweeps".to_string());
    }
    if !run.sensitivity {
        args.push("--no-sensitivity".to_string());
    } else if !run.margins {
        args.push("--no-margins".to_string());
    }
    args
}

/// What a variant's `run.json` says (the report layer reads it).
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The tool version that ran it.
    pub tool_version: String,
    /// SHA-256 of the problem file it ran.
    pub problem_sha256: String,
    /// Every phase done or not requested, and no interrupt.
    pub complete: bool,
}

/// Where a variant stands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VariantState {
    /// Its result folder holds a finished run of its problem by this version.
    Finished,
    /// Its result folder holds a run, but not a finished one of this problem and version:
    /// the reason.
    Unfinished(String),
    /// No run has written its result folder.
    NotRun,
}

impl VariantState {
    /// The state of a variant whose folder holds `outcome` (`None`: no `run.json`).
    pub fn of(variant: &Planned, outcome: Option<&RunOutcome>) -> Self {
        let Some(o) = outcome else {
            return Self::NotRun;
        };
        let version = env!("CARGO_PKG_VERSION");
        if o.problem_sha256 != variant.problem_sha256 {
            Self::Unfinished("its run.json is of another problem (the variant changed)".into())
        } else if o.tool_version != version {
            Self::Unfinished(format!(
                "its run.json is of dither-opt {}, not {version}",
                o.tool_version
            ))
        } else if !o.complete {
            Self::Unfinished("its run did not finish every phase (run.json)".into())
        } else {
            Self::Finished
        }
    }

    /// How the state reads in a listing.
    pub fn describe(&self) -> String {
        match self {
            Self::Finished => "finished".into(),
            Self::Unfinished(reason) => format!("unfinished: {reason}"),
            Self::NotRun => "not run".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planned() -> Planned {
        Planned {
            name: "a".into(),
            problem_sha256: "abc".into(),
            problem: "p/a.toml".into(),
            out: "a".into(),
        }
    }

    #[test]
    fn only_a_complete_run_of_the_same_problem_and_version_is_finished() {
        let done = RunOutcome {
            tool_version: env!("CARGO_PKG_VERSION").into(),
            problem_sha256: "abc".into(),
            complete: true,
        };
        assert_eq!(
            VariantState::of(&planned(), Some(&done)),
            VariantState::Finished
        );
        assert_eq!(VariantState::of(&planned(), None), VariantState::NotRun);
        for changed in [
            RunOutcome {
                problem_sha256: "abd".into(),
                ..done.clone()
            },
            RunOutcome {
                tool_version: "0.0.0-other".into(),
                ..done.clone()
            },
            RunOutcome {
                complete: false,
                ..done.clone()
            },
        ] {
            assert!(matches!(
                VariantState::of(&planned(), Some(&changed)),
                VariantState::Unfinished(_)
            ));
        }
    }
}
