//! A study on a Slurm cluster: one job array, one array task per variant.
//!
//! The script (`DIR/slurm/study.sbatch`) reads its variant's name from the list file
//! (`DIR/slurm/variants.txt`, line = array task id + 1, in study order) and runs
//! `dither-opt run` on the variant's problem file with the absolute path of the binary that
//! wrote it. The first submission asks for the whole array (`--array=0-(n-1)%N`); a later
//! one asks only for the variants that are not finished and not queued (`--array=3,7%N`),
//! which overrides the script's own `--array`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde::{Deserialize, Serialize};

use super::{run_options, Plan, StudyError, SLURM_DIR};

/// The job-array script's file name in `DIR/slurm/`.
pub const SCRIPT_FILE: &str = "study.sbatch";
/// The list of variants' file name in `DIR/slurm/`.
pub const LIST_FILE: &str = "variants.txt";
/// The record of submitted jobs' file name in `DIR/slurm/`.
pub const JOBS_FILE: &str = "jobs.json";

/// The resources asked of Slurm.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlurmOptions {
    /// The partition (`--partition`); default the cluster's.
    pub partition: Option<String>,
    /// The time limit of each task (`--time`, Slurm's format: `2:00:00`).
    pub time: Option<String>,
    /// CPUs of each task (`--cpus-per-task`); the run uses as many threads.
    pub cpus_per_task: u32,
    /// At most this many tasks at once (`%N` of `--array`).
    pub max_concurrent: Option<u32>,
}

/// The job arrays submitted for a study, oldest first.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SubmittedJobs {
    /// Each submission: the job id and the array it asked for.
    pub jobs: Vec<Submission>,
}

/// One submission.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Submission {
    /// The job id `sbatch --parsable` printed.
    pub job_id: String,
    /// The `--array` it asked for.
    pub array: String,
}

/// `text` quoted for a POSIX shell.
fn shell_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// The list file: one variant name per line, in study order.
pub fn list(plan: &Plan) -> String {
    plan.variants
        .iter()
        .map(|v| format!("{}\n", v.name))
        .collect()
}

/// The folder of the Slurm files.
pub fn slurm_dir(plan: &Plan) -> PathBuf {
    plan.dir.join(SLURM_DIR)
}

/// Where the task of array index `%a` of job `%A` writes its output.
fn log_pattern(plan: &Plan) -> String {
    slurm_dir(plan).join("task-%a-%A.out").display().to_string()
}

/// The job-array script of a study for the binary `exe`.
pub fn script(plan: &Plan, study_name: &str, exe: &Path, options: &SlurmOptions) -> String {
    let n = plan.variants.len();
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "# dither-opt study `{study_name}`: one array task per variant of {LIST_FILE} (task id \
         = line - 1).\n"
    ));
    let job_name: String = study_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    s.push_str(&format!("#SBATCH --job-name=dither-opt-{job_name}\n"));
    s.push_str(&format!(
        "#SBATCH --array={}\n",
        array_spec(&(0..n).collect::<Vec<_>>(), options.max_concurrent)
    ));
    s.push_str(&format!(
        "#SBATCH --cpus-per-task={}\n",
        options.cpus_per_task.max(1)
    ));
    if let Some(p) = &options.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &options.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    let log = log_pattern(plan);
    // A directive cannot quote; `submit` passes the same on the command line anyway.
    if !log.contains(char::is_whitespace) {
        s.push_str(&format!("#SBATCH --output={log}\n"));
    }
    let dir = plan.dir.display().to_string();
    let list = slurm_dir(plan).join(LIST_FILE).display().to_string();
    let options: String = run_options(&plan.run)
        .iter()
        .map(|o| format!(" {o}"))
        .collect();
    s.push_str(&format!(
        "set -eu\n\
         name=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {list})\n\
         if [ -z \"$name\" ]; then\n    \
             echo \"no variant for array task $SLURM_ARRAY_TASK_ID in {LIST_FILE}\" >&2\n    \
             exit 2\n\
         fi\n\
         dir={dir}\n\
         exec {exe} -q run \"$dir/problems/$name.toml\" --out \"$dir/$name\" \\\n    \
             --threads \"${{SLURM_CPUS_PER_TASK:-1}}\"{options}\n",
        list = shell_quote(&list),
        dir = shell_quote(&dir),
        exe = shell_quote(&exe.display().to_string()),
    ));
    s
}

/// The `--array` of these indices: a range where they are contiguous (`0-3`), a list
/// otherwise (`3,7`), with `%N` for at most N tasks at once.
pub fn array_spec(indices: &[usize], max_concurrent: Option<u32>) -> String {
    let contiguous = indices.windows(2).all(|w| w[1] == w[0] + 1);
    let mut spec = match (indices.first(), indices.last()) {
        (Some(first), Some(last)) if contiguous && indices.len() > 1 => format!("{first}-{last}"),
        _ => indices
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(","),
    };
    if let Some(n) = max_concurrent {
        spec.push_str(&format!("%{n}"));
    }
    spec
}

/// The `sbatch` command line that submits `array` of the study's script.
pub fn sbatch_arguments(plan: &Plan, array: &str) -> Vec<String> {
    vec![
        "--parsable".to_string(),
        format!("--array={array}"),
        format!("--output={}", log_pattern(plan)),
        slurm_dir(plan).join(SCRIPT_FILE).display().to_string(),
    ]
}

/// Submits `array` of the study's script with `sbatch --parsable`; returns the job id.
pub fn submit(plan: &Plan, array: &str) -> Result<Submission, StudyError> {
    let args = sbatch_arguments(plan, array);
    let command = format!("sbatch {}", args.join(" "));
    let out = Command::new("sbatch")
        .args(&args)
        .output()
        .map_err(|source| StudyError::Spawn {
            program: "sbatch".into(),
            source,
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(StudyError::Slurm {
            command,
            message: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    // `--parsable` prints `jobid` or `jobid;cluster`.
    let job_id = stdout
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if job_id.is_empty() || !job_id.chars().all(|c| c.is_ascii_digit()) {
        return Err(StudyError::Slurm {
            command,
            message: format!("expected a job id, found {:?}", stdout.trim()),
        });
    }
    Ok(Submission {
        job_id,
        array: array.to_string(),
    })
}

/// The array task ids of these jobs that Slurm still holds (pending or running). Jobs
/// Slurm no longer knows, or no Slurm at all, hold none.
pub fn queued_tasks(jobs: &SubmittedJobs) -> BTreeSet<usize> {
    let ids: Vec<&str> = jobs.jobs.iter().map(|j| j.job_id.as_str()).collect();
    if ids.is_empty() {
        return BTreeSet::new();
    }
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%K", "-j", &ids.join(",")])
        .output();
    let Ok(out) = out else {
        return BTreeSet::new();
    };
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.trim().parse().ok())
        .collect()
}

/// Whether any of these jobs is still in Slurm's queue.
pub fn any_queued(jobs: &SubmittedJobs) -> bool {
    !queued_tasks(jobs).is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_array_is_a_range_or_a_list() {
        assert_eq!(array_spec(&[0, 1, 2, 3], Some(2)), "0-3%2");
        assert_eq!(array_spec(&[3, 7], None), "3,7");
        assert_eq!(array_spec(&[5], Some(1)), "5%1");
    }

    #[test]
    fn a_path_is_quoted_for_the_shell() {
        assert_eq!(shell_quote("/a b/it's"), r"'/a b/it'\''s'");
    }
}
