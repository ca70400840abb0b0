//! The phases of `run`, the interrupt that ends them early, and Ctrl-C.
//!
//! Every phase checks one [`Interrupt`] at its safe points (between evaluations). The first
//! Ctrl-C makes the request: the phase under way stops at its next safe point, the phases
//! after it are skipped, and the run writes what is complete. A second Ctrl-C aborts at
//! once: [`abort`] removes whatever this process has half-written and exits with 130.

use std::path::{Path, PathBuf};

use dither_opt::interrupt::Interrupt;
use dither_opt::report::output::{self, PhaseRecord, PhaseState};

/// The exit code of a run ended by Ctrl-C (128 + SIGINT, the shells' convention).
pub const INTERRUPTED_EXIT: u8 = 130;

/// A phase of `run`, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Phase {
    /// Wheel modes, track fits, contact, radiator.
    Model,
    /// The no-control simulation and the linear stability.
    Baseline,
    /// The optimiser's search.
    Search,
    /// The re-simulation of the recommended designs.
    Designs,
    /// The one-parameter sweeps.
    Sweeps,
    /// The sensitivity study.
    Sensitivity,
    /// The quench margins.
    Margins,
    /// Writing the result set (never skipped: it writes what the others completed).
    Report,
}

impl Phase {
    /// The phase's name in messages and `run.json`.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Model => "model",
            Phase::Baseline => "baseline",
            Phase::Search => "search",
            Phase::Designs => "designs",
            Phase::Sweeps => "sweeps",
            Phase::Sensitivity => "sensitivity",
            Phase::Margins => "margins",
            Phase::Report => "report",
        }
    }
}

/// The run's phases as they go: how each ended, and the hooks that make an interrupt at
/// the start of a chosen phase (as if Ctrl-C came then: deterministic, for tests).
pub struct Phases {
    interrupt: Interrupt,
    interrupt_at: Option<Phase>,
    abort_at: Option<Phase>,
    checkpoint_dir: PathBuf,
    states: Vec<(Phase, PhaseState)>,
    quiet: bool,
}

impl Phases {
    /// The phases of a run stopped by `interrupt`; `interrupt_at` / `abort_at` act as a
    /// first / second Ctrl-C at the start of that phase.
    pub fn new(
        interrupt: Interrupt,
        interrupt_at: Option<Phase>,
        abort_at: Option<Phase>,
        checkpoint_dir: PathBuf,
        quiet: bool,
    ) -> Self {
        Self {
            interrupt,
            interrupt_at,
            abort_at,
            checkpoint_dir,
            states: Vec::new(),
            quiet,
        }
    }

    /// The run's interrupt (handed to the phases that check it between evaluations).
    pub fn interrupt(&self) -> &Interrupt {
        &self.interrupt
    }

    /// Starts `phase` and says `message` (unless quiet or empty); `false` (the phase is
    /// recorded as skipped) once an interrupt was requested. The report phase always runs.
    pub fn begin(&mut self, phase: Phase, message: &str) -> bool {
        if self.abort_at == Some(phase) {
            self.interrupt.request();
            abort(&self.checkpoint_dir);
        }
        if self.interrupt_at == Some(phase) {
            self.interrupt.request();
        }
        if phase != Phase::Report && self.interrupt.is_requested() {
            self.states.push((phase, PhaseState::Skipped));
            return false;
        }
        if !self.quiet && !message.is_empty() {
            eprintln!("{message}");
        }
        true
    }

    /// Records how a phase that began ended.
    pub fn end(&mut self, phase: Phase, state: PhaseState) {
        self.states.push((phase, state));
    }

    /// Records a phase the command line did not ask for.
    pub fn not_requested(&mut self, phase: Phase) {
        self.states.push((phase, PhaseState::NotRequested));
    }

    /// Whether the interrupt cut the run short (a phase partial or skipped).
    pub fn cut_short(&self) -> bool {
        self.states
            .iter()
            .any(|(_, s)| matches!(s, PhaseState::Partial | PhaseState::Skipped))
    }

    /// The phases and their states, for `run.json`.
    pub fn records(&self) -> Vec<PhaseRecord> {
        self.states
            .iter()
            .map(|(p, s)| PhaseRecord {
                phase: p.name().to_string(),
                state: *s,
            })
            .collect()
    }

    /// The phase the interrupt came in (the first partial or skipped one) and the phases
    /// skipped, for messages.
    pub fn summary(&self) -> (String, Vec<&'static str>) {
        let first = self
            .states
            .iter()
            .find(|(_, s)| matches!(s, PhaseState::Partial | PhaseState::Skipped))
            .map_or("-", |(p, _)| p.name());
        let skipped = self
            .states
            .iter()
            .filter(|(_, s)| *s == PhaseState::Skipped)
            .map(|(p, _)| p.name())
            .collect();
        (first.to_string(), skipped)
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
    output::abandon_all();
    dither_opt::optimise::checkpoint::remove_partials(checkpoint_dir);
    eprintln!("aborted: nothing half-written is left in the output dir");
    std::process::exit(i32::from(INTERRUPTED_EXIT))
}
