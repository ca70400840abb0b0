//! The phases of a run and the interrupt that ends them early.
//!
//! Every phase checks one [`Interrupt`] at its safe points (between evaluations). Once it
//! is requested, the phase under way stops at its next safe point, the phases after it are
//! skipped, and the run returns what is complete.

use std::time::Instant;

use crate::interrupt::Interrupt;
use crate::report::output::{PhaseRecord, PhaseState};

use super::RunObserver;

/// A phase of a run, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Every phase, in the order they run.
    pub const ALL: [Phase; 8] = [
        Phase::Model,
        Phase::Baseline,
        Phase::Search,
        Phase::Designs,
        Phase::Sweeps,
        Phase::Sensitivity,
        Phase::Margins,
        Phase::Report,
    ];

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

    /// The phase of a name of [`Phase::name`].
    pub fn from_name(name: &str) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// The run's phases as they go: how each ended and how long it took.
pub struct Phases {
    interrupt: Interrupt,
    /// How each phase ended and its wall time, s (none for a phase that did not run).
    states: Vec<(Phase, PhaseState, Option<f64>)>,
    /// The phase under way and when it began.
    running: Option<(Phase, Instant)>,
}

impl Phases {
    /// The phases of a run stopped by `interrupt`.
    pub fn new(interrupt: Interrupt) -> Self {
        Self {
            interrupt,
            states: Vec::new(),
            running: None,
        }
    }

    /// The run's interrupt (handed to the phases that check it between evaluations).
    pub fn interrupt(&self) -> &Interrupt {
        &self.interrupt
    }

    /// Starts `phase`: tells `observer` (which may request the interrupt) and, unless
    /// `message` is empty, says it; `false` (the phase is recorded as skipped) once an
    /// interrupt was requested. The report phase always runs.
    pub fn begin(&mut self, observer: &dyn RunObserver, phase: Phase, message: &str) -> bool {
        observer.phase_begins(phase);
        if phase != Phase::Report && self.interrupt.is_requested() {
            self.states.push((phase, PhaseState::Skipped, None));
            return false;
        }
        self.running = Some((phase, Instant::now()));
        if !message.is_empty() {
            observer.message(message);
        }
        true
    }

    /// Records how a phase that began ended.
    pub fn end(&mut self, phase: Phase, state: PhaseState) {
        // The report writes the record while it runs: its time is not known yet.
        let wall_time_s = match self.running.take() {
            Some((running, since)) if running == phase && phase != Phase::Report => {
                Some(since.elapsed().as_secs_f64())
            }
            _ => None,
        };
        self.states.push((phase, state, wall_time_s));
    }

    /// Records a phase the caller did not ask for.
    pub fn not_requested(&mut self, phase: Phase) {
        self.states.push((phase, PhaseState::NotRequested, None));
    }

    /// Whether the interrupt cut the run short (a phase partial or skipped).
    pub fn cut_short(&self) -> bool {
        self.states
            .iter()
            .any(|(_, s, _)| matches!(s, PhaseState::Partial | PhaseState::Skipped))
    }

    /// The phases and their states, for `run.json`.
    pub fn records(&self) -> Vec<PhaseRecord> {
        self.states
            .iter()
            .map(|(p, s, t)| PhaseRecord {
                phase: p.name().to_string(),
                state: *s,
                wall_time_s: *t,
            })
            .collect()
    }

    /// The phase the interrupt came in (the first partial or skipped one) and the phases
    /// skipped, for messages.
    pub fn summary(&self) -> (String, Vec<&'static str>) {
        let first = self
            .states
            .iter()
            .find(|(_, s, _)| matches!(s, PhaseState::Partial | PhaseState::Skipped))
            .map_or("-", |(p, _, _)| p.name());
        let skipped = self
            .states
            .iter()
            .filter(|(_, s, _)| *s == PhaseState::Skipped)
            .map(|(p, _, _)| p.name())
            .collect();
        (first.to_string(), skipped)
    }
}
