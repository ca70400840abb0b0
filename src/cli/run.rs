//! `dither-opt run`: the main job on the command line. The study itself is the library's
//! [`dither_opt::run`]; this module reads the arguments, checks and locks the output dir
//! and a checkpoint to resume from before any work, shows progress on a terminal, handles
//! Ctrl-C and writes the result set, which replaces the dir's previous one whole, in one
//! commit. The first Ctrl-C stops the run at the next safe point of its phase: the
//! completed phases are written, and the exit code is 130. A second Ctrl-C aborts at once:
//! [`abort`] removes whatever this process has half-written and exits with 130.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use dither_opt::interrupt::Interrupt;
use dither_opt::optimise::checkpoint::{self, CheckpointError};
use dither_opt::optimise::{self, OptimiseError};
use dither_opt::problem::LoadedProblem;
use dither_opt::report::output::{default_output_dir, OutputDir, PhaseState, RunRecord};
use dither_opt::report::OutputLock;
use dither_opt::run::{Phase, Phases, RunError, RunObserver, RunOutput, RunSettings};

use super::{failure, load, report_error, CliError};

/// The exit code of a run ended by Ctrl-C (128 + SIGINT, the shells' convention).
pub const INTERRUPTED_EXIT: u8 = 130;

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Output directory (default: results/<problem name>/). Locked while the run goes on;
    /// its previous result set is replaced whole.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Evaluation budget of the optimiser (designs simulated; cache hits are free), at
    /// least 1; default `[design.optimiser] max_evaluations`.
    #[arg(long, value_parser = evaluation_budget)]
    pub budget: Option<usize>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Skip the one-parameter sweeps (Figs 15, 16, 21, 22).
    #[arg(long)]
    pub no_sweeps: bool,
    /// Continue from the checkpoint of an earlier, interrupted run of the same problem and
    /// search settings (kept in `<out>/.checkpoint/`; a changed problem never resumes).
    #[arg(long)]
    pub resume: bool,
    /// The sensitivity study of the recommended designs.
    #[command(flatten)]
    pub sensitivity: super::sensitivity::RunArgs,
    /// Act as if Ctrl-C came at the start of this phase (tests of the interrupt).
    #[arg(long, value_parser = phase, hide = true)]
    pub interrupt_at: Option<Phase>,
    /// Act as if Ctrl-C came twice at the start of this phase (tests of the abort).
    #[arg(long, value_parser = phase, hide = true)]
    pub abort_at: Option<Phase>,
}

/// `--budget`: a count of at least one evaluation, as `max_evaluations` in the file.
fn evaluation_budget(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("expected a count of at least 1 evaluation, found 0".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("expected a count of evaluations: {e}")),
    }
}

/// `--interrupt-at`, `--abort-at`: a phase by its name.
fn phase(text: &str) -> Result<Phase, String> {
    Phase::from_name(text).ok_or_else(|| {
        let names: Vec<_> = Phase::ALL.iter().map(|p| p.name()).collect();
        format!("expected a phase, one of {}", names.join(", "))
    })
}

/// A checkpoint that cannot be resumed from: bad input, with what to do about it.
fn checkpoint_error(e: CheckpointError) -> CliError {
    match e {
        CheckpointError::Corrupt { .. } => CliError::BadInput(format!(
            "{e}; remove the file to start the search afresh, or run without --resume"
        )),
        other => failure(other),
    }
}

/// Runs `run`.
pub fn run(args: &Args, quiet: bool, verbose: u8) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    // Checked when the command line is read, before any work.
    let sensitivity = if args.sensitivity.no_sensitivity {
        None
    } else {
        Some(super::sensitivity::settings(
            args.sensitivity.sensitivity_factors.as_deref(),
            "--sensitivity-factors",
        )?)
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_output_dir(&loaded.problem.name));
    let checkpoint_dir = dir.join(".checkpoint");
    let interrupt = Interrupt::new();
    install_ctrl_c(&interrupt, &checkpoint_dir);
    // Before any work: the output location, its lock, and the checkpoint to resume from.
    let _lock = OutputLock::acquire(&dir).map_err(report_error)?;
    if args.resume {
        checkpoint::verify_directory(&checkpoint_dir).map_err(checkpoint_error)?;
    } else {
        // A fresh run starts fresh: an old checkpoint of this problem is removed.
        let _ = std::fs::remove_dir_all(&checkpoint_dir);
    }
    let (mut record, started) = RunRecord::start(&loaded.hash, loaded.problem.seed);
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = args.threads {
            b = b.num_threads(t);
        }
        b.build().map_err(failure)?
    };
    // The pool's own count: the process default may differ from `--threads`.
    record.threads = pool.current_num_threads();
    let settings = RunSettings {
        budget: args.budget,
        sweeps: !args.no_sweeps,
        sensitivity,
        margins: !args.sensitivity.no_margins,
        checkpoint: Some(optimise::CheckpointOptions {
            directory: checkpoint_dir.clone(),
            problem_hash: loaded.hash.clone(),
        }),
    };
    let terminal = Arc::new(Terminal {
        quiet,
        verbose,
        labels: dither_opt::report::data::headline_labels(&loaded.problem),
        interrupt: interrupt.clone(),
        interrupt_at: args.interrupt_at,
        abort_at: args.abort_at,
        checkpoint_dir,
        bar: super::WorkBar::new(quiet),
    });
    let mut phases = Phases::new(interrupt);
    let (cache, _) = super::model_cache();
    let outcome = pool
        .install(|| dither_opt::run::run(&loaded, cache, &settings, &mut phases, terminal.clone()));
    let output = match outcome {
        Ok(output) => output,
        Err(RunError::NothingCompleted) => {
            let (during, _) = phases.summary();
            return Err(CliError::Interrupted(format!(
                "interrupted (Ctrl-C) in phase {during}, before any result: nothing written, \
                 {} is as it was",
                dir.display()
            )));
        }
        Err(RunError::Model(dither_opt::model::ModelError::Problem(p))) => {
            return Err(CliError::Input(p))
        }
        Err(RunError::Search(OptimiseError::Checkpoint(c))) => return Err(checkpoint_error(c)),
        Err(other) => return Err(failure(other)),
    };
    write_results(
        &loaded,
        &dir,
        output,
        &mut phases,
        &terminal,
        record,
        started,
    )
}

/// Writes the result set of a run (every phase but the report's ended) and says where.
fn write_results(
    loaded: &LoadedProblem,
    dir: &Path,
    mut output: RunOutput,
    phases: &mut Phases,
    terminal: &Terminal,
    mut record: RunRecord,
    started: std::time::Instant,
) -> Result<(), CliError> {
    let quiet = terminal.quiet;
    let mut out = OutputDir::create_replacing(dir).map_err(report_error)?;
    for left in out.stale_staging_left() {
        terminal.message(&format!(
            "note: {} left in place: this platform cannot tell whether its process still runs",
            left.display()
        ));
    }
    // Writing is never skipped: it writes what the other phases completed.
    phases.begin(terminal, Phase::Report, "writing the results...");
    phases.end(Phase::Report, PhaseState::Done);
    output.close(phases, &mut record, started);
    dither_opt::report::write_run_into(&mut out, loaded, &output.result, &output.data)
        .map_err(report_error)?;
    let files = out.commit().map_err(report_error)?;
    let search_cut_short = output.search_cut_short();
    if !search_cut_short {
        // A finished search needs no checkpoint once its results are written; until then
        // it is kept, so that a run that fails or is aborted later resumes without
        // searching again. One cut short is kept for --resume.
        let _ = std::fs::remove_dir_all(&terminal.checkpoint_dir);
    }
    let (data, result) = (&output.data, &output.result);
    if !quiet {
        if let Some(b) = &data.baseline {
            say!(
                "baseline: peak {:.1} dB at {:.0} Hz, total {:.1} dB",
                b.peak_spl_db,
                b.frequency_hz,
                b.total_spl_db
            );
        }
        for d in &data.designs {
            say!(
                "{}: peak {:.1} dB, total {:.1} dB, feasible {}",
                d.name,
                d.peak_spl_db,
                d.total_spl_db,
                d.feasible
            );
        }
        say!(
            "{} evaluations, {} on the front; {} files in {}",
            result.evaluations.len(),
            result.front.len(),
            files.len(),
            dir.display()
        );
        if let Some(answer) = dither_opt::report::first_screen::answer_sentence(data) {
            say!("answer: {answer}");
        }
        say!("report: {}", dir.join("report.html").display());
    }
    if record.interrupted {
        let (during, skipped) = phases.summary();
        return Err(CliError::Interrupted(format!(
            "interrupted (Ctrl-C) in phase {during}; skipped: {}; the completed phases were \
             written to {}{}",
            if skipped.is_empty() {
                "none".to_string()
            } else {
                skipped.join(", ")
            },
            dir.display(),
            if search_cut_short {
                " (run again with --resume to continue the search)"
            } else {
                ""
            }
        )));
    }
    Ok(())
}

/// The run as the terminal shows it: messages on stderr unless quiet, a progress bar where
/// stderr is a terminal, and the hidden test hooks that act as Ctrl-C at a phase.
struct Terminal {
    quiet: bool,
    verbose: u8,
    /// The two headline levels' names, for the bar's best design so far.
    labels: [String; 2],
    interrupt: Interrupt,
    interrupt_at: Option<Phase>,
    abort_at: Option<Phase>,
    checkpoint_dir: PathBuf,
    /// The bar of the counted work under way.
    bar: super::WorkBar,
}

impl RunObserver for Terminal {
    fn phase_begins(&self, phase: Phase) {
        if self.abort_at == Some(phase) {
            self.interrupt.request();
            abort(&self.checkpoint_dir);
        }
        if self.interrupt_at == Some(phase) {
            self.interrupt.request();
        }
    }

    fn message(&self, text: &str) {
        if !self.quiet {
            match self.bar.current() {
                Some(bar) => bar.bar().suspend(|| eprintln!("{text}")),
                None => eprintln!("{text}"),
            }
        }
    }

    fn work_started(&self, total: u64, unit: &str) {
        self.bar.work_started(total, unit);
    }

    fn work_step(&self) {
        self.bar.work_step();
    }

    fn search_progress(&self, p: &optimise::Progress) {
        let Some(bar) = self.bar.current() else {
            return;
        };
        bar.bar().set_position(p.evaluations);
        if let Some(levels) = p.best_objectives {
            bar.set_best(&self.labels, levels);
        }
        if self.verbose > 0 {
            bar.bar().suspend(|| {
                eprintln!(
                    "batch {}: {} evaluations, {} on the front, hypervolume {:.4e}",
                    p.batch, p.evaluations, p.front_size, p.hypervolume
                )
            });
        }
    }

    fn work_finished(&self, message: &str) {
        self.bar.work_finished(message);
    }
}

/// Installs the Ctrl-C handler: the first request stops the run at the next safe point,
/// the second aborts ([`abort`]).
pub fn install_ctrl_c(interrupt: &Interrupt, checkpoint_dir: &Path) {
    let interrupt = interrupt.clone();
    let checkpoint_dir = checkpoint_dir.to_path_buf();
    // A second handler cannot be installed in one process; then Ctrl-C ends the process
    // as the default handler does (a staging dir it leaves is removed by a later run).
    let _ = ctrlc::set_handler(move || {
        if interrupt.request() == 1 {
            eprintln!(
                "\ninterrupt: stopping at the next safe point and writing what is complete \
                 (Ctrl-C again aborts at once and writes nothing)"
            );
        } else {
            abort(&checkpoint_dir);
        }
    });
}

/// Aborts the process at once: waits for a commit in progress, removes every staging dir,
/// lock and unfinished checkpoint write of this process, and exits with 130.
pub fn abort(checkpoint_dir: &Path) -> ! {
    dither_opt::report::output::abandon_all();
    checkpoint::remove_partials(checkpoint_dir);
    eprintln!("aborted: nothing half-written is left in the output dir");
    std::process::exit(i32::from(INTERRUPTED_EXIT))
}
