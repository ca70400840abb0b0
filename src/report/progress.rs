//! A progress bar for the optimiser: evaluations done out of the budget, the best design so
//! far, elapsed time and ETA, on stderr. Hidden when stderr is not a terminal or when the
//! user asked for quiet output, so logs and pipes stay clean.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

const TEMPLATE: &str =
    "{spinner} [{elapsed_precise}] {bar:32} {pos}/{len} evaluations, ETA {eta}  {msg}";

/// Progress of a run, in evaluations.
#[derive(Debug, Clone)]
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    /// A bar for `total_evaluations`; hidden if `quiet` or stderr is not a terminal.
    pub fn new(total_evaluations: u64, quiet: bool) -> Self {
        Self::counting(total_evaluations, "evaluations", quiet)
    }

    /// A bar for `total` things named `unit` (`variants`); hidden if `quiet` or stderr is
    /// not a terminal.
    pub fn counting(total: u64, unit: &str, quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self::hidden();
        }
        let bar = ProgressBar::new(total);
        let template = TEMPLATE.replace("evaluations", unit);
        let style = ProgressStyle::with_template(&template)
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        Self { bar }
    }

    /// A bar that draws nothing (for tests and `--quiet`).
    pub fn hidden() -> Self {
        Self {
            bar: ProgressBar::hidden(),
        }
    }

    /// True if nothing is drawn.
    pub fn is_hidden(&self) -> bool {
        self.bar.is_hidden()
    }

    /// Count `evaluations` more as done.
    pub fn inc(&self, evaluations: u64) {
        self.bar.inc(evaluations);
    }

    /// Evaluations done so far.
    pub fn position(&self) -> u64 {
        self.bar.position()
    }

    /// Show the best feasible design so far: its two headline levels, dB, under `labels`.
    pub fn set_best(&self, labels: &[String; 2], levels_db: [f64; 2]) {
        self.bar.set_message(format!(
            "best so far: {} {:.1} dB, {} {:.1} dB",
            labels[0], levels_db[0], labels[1], levels_db[1]
        ));
    }

    /// Finish the bar, leaving `message` on screen.
    pub fn finish(&self, message: &str) {
        self.bar.finish_with_message(message.to_string());
    }

    /// The underlying bar (e.g. for `par_iter().progress_with(progress.bar().clone())`).
    pub fn bar(&self) -> &ProgressBar {
        &self.bar
    }
}
