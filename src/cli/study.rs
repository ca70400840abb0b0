//! `dither-opt study STUDY.toml`: the variants of a network study run on this machine or
//! submitted to Slurm; `study status DIR` and `study merge DIR` on its output dir.

use std::path::{Path, PathBuf};

use dither_opt::interrupt::Interrupt;
use dither_opt::problem::study::Study;
use dither_opt::problem::LoadedProblem;
use dither_opt::report::output::default_output_dir;
use dither_opt::report::study as files;
use dither_opt::report::{OutputLock, Progress};
use dither_opt::study::local::{self, Outcome};
use dither_opt::study::slurm::{self, SlurmOptions, SubmittedJobs};
use dither_opt::study::summary::{self, MissingVariant};
use dither_opt::study::{Plan, StudyRecord, VariantState};

use super::{failure, report_error, CliError};

/// Arguments of `study`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<StudyCommand>,
    /// The study file: a base problem and its variants.
    #[arg(required = true)]
    study: Option<PathBuf>,
    /// Output directory (default: results/<study name>/): one result folder per variant.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Variants run at once on this machine, each on one thread (default: the cores).
    #[arg(long, conflicts_with = "slurm")]
    jobs: Option<usize>,
    /// Submit the unfinished variants to Slurm as one job array instead.
    #[arg(long)]
    slurm: bool,
    /// Slurm partition, or a comma-separated list (default: the cluster's).
    #[arg(long, requires = "slurm", value_parser = partition_name)]
    partition: Option<String>,
    /// Slurm time limit of each variant (`90`, `2:00:00`, `1-12:00:00`; default the
    /// partition's).
    #[arg(long, requires = "slurm", value_parser = time_limit)]
    time: Option<String>,
    /// CPUs of each variant's task (its run's threads).
    #[arg(long, requires = "slurm", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..))]
    cpus_per_task: u32,
    /// At most this many variants at once on the cluster (the `%N` of `--array`).
    #[arg(long, requires = "slurm", default_value_t = DEFAULT_MAX_CONCURRENT,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_concurrent: u32,
    /// Write the files and print the sbatch command instead of submitting.
    #[arg(long, requires = "slurm")]
    dry_run: bool,
}

/// The default `--max-concurrent`: a share of a cluster, not the whole queue at once.
const DEFAULT_MAX_CONCURRENT: u32 = 16;

/// A Slurm partition name or list, as `--partition` takes it: it is written into the job
/// script, so only the characters of partition names.
fn partition_name(text: &str) -> Result<String, String> {
    let plain = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | ','));
    if plain {
        Ok(text.to_string())
    } else {
        Err(
            "expected a partition name (letters, digits, `-`, `_`, `.`; `,` between \
             several)"
                .into(),
        )
    }
}

/// A Slurm time limit as `--time` takes it: minutes, `MM:SS`, `HH:MM:SS`, `D-HH`,
/// `D-HH:MM` or `D-HH:MM:SS`.
fn time_limit(text: &str) -> Result<String, String> {
    let number = |p: &str| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit());
    let (days, clock) = match text.split_once('-') {
        Some((days, clock)) => (Some(days), clock),
        None => (None, text),
    };
    let parts: Vec<&str> = clock.split(':').collect();
    if days.is_none_or(number) && parts.len() <= 3 && parts.iter().all(|p| number(p)) {
        Ok(text.to_string())
    } else {
        Err(
            "expected a Slurm time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or \
             D-HH:MM:SS"
                .into(),
        )
    }
}

#[derive(Debug, clap::Subcommand)]
enum StudyCommand {
    /// List the variants of a study's output dir and where each stands.
    Status(StatusArgs),
    /// Gather the finished variants' results into one table and summary report.
    Merge(MergeArgs),
}

/// Arguments of `study status`.
#[derive(Debug, clap::Args)]
struct StatusArgs {
    /// A study's output dir.
    dir: PathBuf,
    /// Submit again the variants that are neither finished nor queued.
    #[arg(long)]
    resubmit_failed: bool,
    /// With --resubmit-failed: print the sbatch command instead of submitting.
    #[arg(long, requires = "resubmit_failed")]
    dry_run: bool,
}

/// Arguments of `study merge`.
#[derive(Debug, clap::Args)]
struct MergeArgs {
    /// A study's output dir.
    dir: PathBuf,
}

/// Runs `study`.
pub fn run(args: &Args, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        Some(StudyCommand::Status(s)) => status(s, quiet),
        Some(StudyCommand::Merge(m)) => merge(&m.dir, quiet).map(drop),
        None => {
            let path = args
                .study
                .as_ref()
                .ok_or_else(|| CliError::BadInput("expected a study file".into()))?;
            start(args, path, quiet)
        }
    }
}

/// Loads the study, writes its files and runs or submits the unfinished variants.
fn start(args: &Args, path: &Path, quiet: bool) -> Result<(), CliError> {
    // Every variant is checked before anything is written.
    let study = Study::load(path)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_output_dir(&study.name));
    let lock = OutputLock::acquire(&dir).map_err(report_error)?;
    let record = StudyRecord::of(&study);
    let problems: Vec<(String, String)> = study
        .variants
        .iter()
        .map(|v| (v.name.clone(), v.text.clone()))
        .collect();
    files::write_study_files(&dir, &record, &problems).map_err(report_error)?;
    let plan = Plan::new(&record, &dir);
    let states = states(&plan);
    let note = |m: &str| {
        if !quiet {
            eprintln!("{m}");
        }
    };
    let exe = std::env::current_exe().map_err(failure)?;
    if args.slurm {
        let options = SlurmOptions {
            partition: args.partition.clone(),
            time: args.time.clone(),
            cpus_per_task: args.cpus_per_task,
            max_concurrent: Some(args.max_concurrent),
        };
        let script = slurm::script(&plan, &study.name, &exe, &options);
        files::write_slurm_files(&dir, &script, &slurm::list(&plan)).map_err(report_error)?;
        drop(lock);
        return submit_unfinished(&plan, &states, options.max_concurrent, args.dry_run, quiet);
    }
    let to_run: Vec<usize> = (0..plan.variants.len())
        .filter(|&i| states[i] != VariantState::Finished)
        .collect();
    note(&format!(
        "study {}: {} variants, {} finished, {} to run, in {}",
        study.name,
        plan.variants.len(),
        plan.variants.len() - to_run.len(),
        to_run.len(),
        dir.display()
    ));
    let interrupt = Interrupt::new();
    {
        let interrupt = interrupt.clone();
        // A second handler cannot be set in one process; the first is this one.
        let _ = ctrlc::set_handler(move || {
            interrupt.request();
        });
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let progress = Progress::counting(to_run.len() as u64, "variants", quiet);
    let bar = progress.bar().clone();
    let outcomes = local::run_variants(&exe, &plan, &to_run, jobs, &interrupt, |i, o| {
        bar.inc(1);
        if let Outcome::Failed { code, stderr } = o {
            bar.suspend(|| {
                eprintln!(
                    "variant {} failed (exit {}):\n{stderr}",
                    plan.variants[i].name,
                    code.map_or("by a signal".into(), |c| c.to_string())
                )
            });
        }
    })
    .map_err(failure)?;
    progress.finish("variants done");
    drop(lock);
    if interrupt.is_requested() {
        let done = outcomes
            .iter()
            .filter(|(_, o)| *o == Outcome::Finished)
            .count();
        return Err(CliError::Interrupted(format!(
            "interrupted (Ctrl-C): {} of {} variants finished before it are kept in {}; run \
             the same command again to run the others",
            plan.variants.len() - to_run.len() + done,
            plan.variants.len(),
            dir.display()
        )));
    }
    let missing = merge(&dir, quiet)?;
    if missing > 0 {
        return Err(CliError::Failure(format!(
            "{missing} of {} variants failed (`dither-opt study status {}` lists them)",
            plan.variants.len(),
            dir.display()
        )));
    }
    Ok(())
}

/// Every variant's state from its result folder.
fn states(plan: &Plan) -> Vec<VariantState> {
    plan.variants
        .iter()
        .map(|v| VariantState::of(v, files::read_run_outcome(&v.out).as_ref()))
        .collect()
}

/// Submits the variants that are neither finished nor queued in a job of this study.
fn submit_unfinished(
    plan: &Plan,
    states: &[VariantState],
    max_concurrent: Option<u32>,
    dry_run: bool,
    quiet: bool,
) -> Result<(), CliError> {
    let mut jobs: SubmittedJobs = files::read_submitted_jobs(&plan.dir);
    let queued = slurm::queued_tasks(&jobs);
    let indices: Vec<usize> = (0..plan.variants.len())
        .filter(|i| states[*i] != VariantState::Finished && !queued.contains(i))
        .collect();
    if indices.is_empty() {
        if !quiet {
            eprintln!(
                "nothing to submit: every variant is finished or queued ({} queued)",
                queued.len()
            );
        }
        return Ok(());
    }
    let array = slurm::array_spec(&indices, max_concurrent);
    if dry_run {
        say!("sbatch {}", slurm::sbatch_arguments(plan, &array).join(" "));
        return Ok(());
    }
    let submission = slurm::submit(plan, &array).map_err(failure)?;
    if !quiet {
        eprintln!(
            "submitted job {} ({} variants, --array={array}); `dither-opt study status {}` \
             follows it",
            submission.job_id,
            indices.len(),
            plan.dir.display()
        );
    }
    say!("{}", submission.job_id);
    jobs.jobs.push(submission);
    files::write_submitted_jobs(&plan.dir, &jobs).map_err(report_error)
}

/// The record and plan of a study's output dir.
fn recorded(dir: &Path) -> Result<(StudyRecord, Plan), CliError> {
    let record = files::read_study_record(dir).map_err(report_error)?;
    let plan = Plan::new(&record, dir);
    Ok((record, plan))
}

/// Runs `study status`.
fn status(args: &StatusArgs, quiet: bool) -> Result<(), CliError> {
    let (record, plan) = recorded(&args.dir)?;
    let states = states(&plan);
    let jobs = files::read_submitted_jobs(&plan.dir);
    let queued = slurm::queued_tasks(&jobs);
    let mut finished = 0;
    for (i, (v, state)) in plan.variants.iter().zip(&states).enumerate() {
        let text = match state {
            VariantState::Finished => {
                finished += 1;
                state.describe()
            }
            _ if queued.contains(&i) => "queued (Slurm)".to_string(),
            _ if !jobs.jobs.is_empty() => format!("failed: {}", state.describe()),
            _ => state.describe(),
        };
        say!("{}\t{text}", v.name);
    }
    say!(
        "{finished} of {} variants of study {} finished",
        plan.variants.len(),
        record.name
    );
    if args.resubmit_failed {
        return submit_unfinished(
            &plan,
            &states,
            jobs.jobs
                .last()
                .and_then(|j| j.array.split_once('%'))
                .and_then(|(_, n)| n.parse().ok()),
            args.dry_run,
            quiet,
        );
    }
    Ok(())
}

/// Runs `study merge`: returns how many variants are not in the table.
fn merge(dir: &Path, quiet: bool) -> Result<usize, CliError> {
    let (record, plan) = recorded(dir)?;
    let _lock = OutputLock::acquire(dir).map_err(report_error)?;
    let mut results = Vec::new();
    let mut missing = Vec::new();
    for v in &plan.variants {
        let state = VariantState::of(v, files::read_run_outcome(&v.out).as_ref());
        if state != VariantState::Finished {
            missing.push(MissingVariant {
                variant: v.name.clone(),
                state: state.describe(),
            });
            continue;
        }
        let read = LoadedProblem::load(Some(&v.problem))
            .map_err(|e| e.to_string())
            .and_then(|p| files::read_variant_result(v, &p.problem).map_err(|e| e.to_string()));
        match read {
            Ok(r) => results.push(r),
            Err(reason) => missing.push(MissingVariant {
                variant: v.name.clone(),
                state: format!("results unreadable: {reason}"),
            }),
        }
    }
    let s = summary::summarise(&record.name, &results, missing);
    let written = files::write_summary(dir, &s).map_err(report_error)?;
    if !quiet {
        for m in &s.missing {
            eprintln!("not merged: {}: {}", m.variant, m.state);
        }
    }
    say!(
        "{} of {} variants merged ({} rows); {}",
        results.len(),
        plan.variants.len(),
        s.rows.len(),
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(s.missing.len())
}
