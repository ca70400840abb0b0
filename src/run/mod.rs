//! The main study, `run`: the model, the baseline and its linear stability, the optimiser's
//! search over voltage amplitude, dither frequency and actuator, the re-simulation of the
//! designs the report shows, the sweeps of the paper's Figs 15, 16, 21 and 22, the
//! sensitivity study and the quench margins, returned as the report's plain data
//! ([`ReportData`]) with the search result. The caller writes them ([`crate::report`]).
//!
//! Every phase ([`phases`]) checks one [`crate::interrupt::Interrupt`] at its safe points; once it is
//! requested the phase under way stops, the later ones are skipped, and the run returns
//! what is complete. What the run says as it goes (messages, progress) goes to a
//! [`RunObserver`]: the library prints nothing.

pub mod choice;
pub mod phases;
pub mod sensitivity;
pub mod simulated;
mod studies;
pub mod sweep_plan;

use std::sync::Arc;

use rayon::prelude::*;

use crate::model::{BuildCache, DesignOutcome, DesignPoint, DesignProblem, Model, ModelError};
use crate::optimise::{
    self, CheckpointOptions, Evaluator, OptimiseError, RunOptions, RunResult, StopReason,
};
use crate::problem::LoadedProblem;
use crate::report::data::{
    Decision, ElongationHistory, Provenance, Recommendation, ReportData, Warning, WarningKind,
};
use crate::report::output::{PhaseState, RunRecord};
use crate::sensitivity::SensitivityError;

pub use phases::{Phase, Phases};
pub use simulated::Simulated;

/// What a run does besides the search, and where it keeps its checkpoint.
#[derive(Debug, Clone, Default)]
pub struct RunSettings {
    /// Evaluation budget of the search; `None`: `[design.optimiser] max_evaluations`.
    pub budget: Option<usize>,
    /// Whether the one-parameter sweeps run.
    pub sweeps: bool,
    /// The sensitivity study of the recommended designs, and with it the quench margins;
    /// `None`: neither.
    pub sensitivity: Option<crate::sensitivity::Settings>,
    /// Whether the quench margins run (with the sensitivity study only).
    pub margins: bool,
    /// The search's checkpoint (resumed from where one of the same problem is found).
    pub checkpoint: Option<CheckpointOptions>,
}

/// What a run tells its caller as it goes. Every method does nothing by default: a run
/// with the default observer is silent.
pub trait RunObserver: Send + Sync {
    /// A phase starts. The caller may request the run's interrupt here (a test acting as
    /// if Ctrl-C came at this phase).
    fn phase_begins(&self, _phase: Phase) {}
    /// A line for the user.
    fn message(&self, _text: &str) {}
    /// Counted work starts: `total` things named `unit`.
    fn work_started(&self, _total: u64, _unit: &str) {}
    /// One more thing of the counted work is done.
    fn work_step(&self) {}
    /// The search after a batch.
    fn search_progress(&self, _progress: &optimise::Progress) {}
    /// The counted work ended, with a closing word.
    fn work_finished(&self, _message: &str) {}
}

/// The observer of a silent run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl RunObserver for Silent {}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The model could not be built (a bad problem or data file among them).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The search failed, or its checkpoint cannot be resumed from.
    #[error(transparent)]
    Search(#[from] OptimiseError),
    /// The sensitivity study or the quench margins failed.
    #[error(transparent)]
    Sensitivity(SensitivityError),
    /// The interrupt came before any phase with results completed: nothing to write.
    #[error("interrupted before any result")]
    NothingCompleted,
}

/// The result of a run: the report's data and the search's result.
#[derive(Debug)]
pub struct RunOutput {
    /// Everything the report shows (its provenance is set by [`RunOutput::close`]).
    pub data: ReportData,
    /// Every evaluated design, the front and how the search stopped.
    pub result: RunResult<DesignOutcome>,
    /// The search's evaluation budget.
    pub budget: usize,
}

impl RunOutput {
    /// Whether the interrupt cut the search short (a checkpoint to resume from is kept).
    pub fn search_cut_short(&self) -> bool {
        self.result.stop_reason == StopReason::Interrupted
    }

    /// Closes the run's record once every phase ended (the report's included): the
    /// phases, whether the run was cut short, a warning saying what was skipped, and the
    /// provenance of the report's data.
    pub fn close(&mut self, phases: &Phases, record: &mut RunRecord, started: std::time::Instant) {
        record.phases = phases.records();
        record.interrupted = phases.cut_short();
        if record.interrupted {
            let (during, skipped) = phases.summary();
            self.data.warnings.push(Warning {
                kind: WarningKind::Interrupted,
                message: format!(
                    "the run was interrupted (Ctrl-C) in phase {during}; skipped: {}. This \
                     report holds the completed phases only (run.json lists them).",
                    if skipped.is_empty() {
                        "none".to_string()
                    } else {
                        skipped.join(", ")
                    }
                ),
            });
        }
        record.finish(started);
        self.data.provenance = Some(Provenance {
            run: record.clone(),
            evaluation_budget: Some(self.budget as u64),
            evaluations: Some(self.result.evaluations.len() as u64),
            stop_reason: Some(self.result.stop_reason.describe().to_string()),
        });
    }
}

/// Runs the study on the caller's thread pool: every phase but the report's, recorded in
/// `phases` (whose interrupt every phase checks). The model comes from `cache` where an
/// entry of this problem is found.
pub fn run(
    loaded: &LoadedProblem,
    cache: &BuildCache,
    settings: &RunSettings,
    phases: &mut Phases,
    observer: Arc<dyn RunObserver>,
) -> Result<RunOutput, RunError> {
    let interrupt = phases.interrupt().clone();
    let say = |m: &str| observer.message(m);
    if !phases.begin(
        &*observer,
        Phase::Model,
        "building the model (wheel modes, track fits, contact, radiator)...",
    ) {
        return Err(RunError::NothingCompleted);
    }
    let (model, outcome) = Model::build_cached(loaded, cache)?;
    if let Some(line) = outcome.describe() {
        say(&line);
    }
    phases.end(Phase::Model, PhaseState::Done);
    if !phases.begin(
        &*observer,
        Phase::Baseline,
        "baseline and linear stability...",
    ) {
        return Err(RunError::NothingCompleted);
    }
    let baseline = Simulated::of(&model, "baseline", &DesignPoint::BASELINE);
    let stability = model.stability();
    phases.end(Phase::Baseline, PhaseState::Done);
    let problem = DesignProblem::robust(&model)?;
    if loaded.problem.robust.is_active() {
        say(&format!(
            "robust design: every design at {} conditions ({})",
            problem.condition_names().len(),
            loaded.problem.robust.describe()
        ));
    }
    let mut search_settings =
        optimise::Settings::from_input(&loaded.problem.design.optimiser, loaded.problem.seed);
    if let Some(budget) = settings.budget {
        search_settings.limits.max_evaluations = budget;
    }
    let budget = search_settings.limits.max_evaluations;
    if !phases.begin(&*observer, Phase::Search, "") {
        return Err(RunError::NothingCompleted);
    }
    observer.work_started(budget as u64, "evaluations");
    let shown = observer.clone();
    let options = RunOptions {
        settings: search_settings,
        stop: Some(interrupt.clone()),
        checkpoint: settings.checkpoint.clone(),
        progress: Some(Box::new(move |p: &optimise::Progress| {
            shown.search_progress(p)
        })),
    };
    let mut result = optimise::optimise(&problem, options)?;
    let search_cut_short = result.stop_reason == StopReason::Interrupted;
    observer.work_finished(if search_cut_short {
        "search interrupted"
    } else {
        "search done"
    });
    if search_cut_short {
        phases.end(Phase::Search, PhaseState::Partial);
        if result.evaluations.is_empty() {
            return Err(RunError::NothingCompleted);
        }
    } else {
        phases.end(Phase::Search, PhaseState::Done);
    }
    // No control is always a choice, at zero effort: what it is as good as leaves the
    // front (judged as the search judged every design, over the conditions of a robust
    // design).
    let no_control = problem.judge(&DesignPoint::BASELINE);
    let dropped = result
        .drop_dominated_by_reference(&no_control.objectives, &problem.objective_resolutions());
    if dropped > 0 {
        say(&format!(
            "{dropped} front designs left out: no control is as good in every objective"
        ));
    }
    // Recommended designs: knee, lowest peak, lowest total, lowest effort (on the front);
    // the first screen's answer beside them.
    let eval = |i: usize| &result.evaluations[i].1;
    let roles = choice::roles(&result);
    let answer = choice::answer(&model, &result);
    let mut selected: Vec<(usize, Simulated)> = Vec::new();
    if phases.begin(
        &*observer,
        Phase::Designs,
        "re-simulating the recommended designs...",
    ) {
        let mut chosen: Vec<usize> = roles.iter().map(|r| r.1).collect();
        chosen.extend(answer.indices());
        chosen.sort_unstable();
        chosen.dedup();
        let simulated: Option<Vec<(usize, Simulated)>> = chosen
            .par_iter()
            .map(|&i| {
                // The safe point: between simulations.
                (!interrupt.is_requested()).then(|| {
                    let name = simulated::design_name(i, eval(i));
                    (i, Simulated::of(&model, &name, &eval(i).details.design))
                })
            })
            .collect();
        match simulated {
            Some(s) => {
                selected = s;
                phases.end(Phase::Designs, PhaseState::Done);
            }
            None => phases.end(Phase::Designs, PhaseState::Skipped),
        }
    }

    let headline_labels = crate::report::data::headline_labels(&loaded.problem);
    let mut data = ReportData {
        problem_name: loaded.problem.name.clone(),
        headline_labels: headline_labels.clone(),
        inputs: studies::inputs(&model),
        baseline: simulated::squeal_prediction(&model, &baseline, &stability),
        pareto: simulated::pareto_points(&result),
        convergence: simulated::convergence(&result, &headline_labels),
        spectrum_receiver: simulated::spectrum_receiver(&model),
        // Present only for a robust design (the plain judgement attaches none).
        robust_baseline: no_control.details.robust.clone(),
        ..Default::default()
    };
    for sim in std::iter::once(&baseline).chain(selected.iter().map(|(_, s)| s)) {
        if let Some(s) = simulated::spectrum_series(&model, sim) {
            data.spectra.push(s);
        }
        data.time_histories.push(simulated::time_history(sim));
        data.audio.push(simulated::pressure_signal(sim));
    }
    for (_, sim) in &selected {
        if let Some(e) = elongation(&model, sim) {
            data.elongation.push(e);
        }
    }
    for (i, sim) in &selected {
        data.designs.push(simulated::judged_summary(
            &model,
            &sim.label,
            &sim.outcome,
            &eval(*i).details,
        ));
        for (role, j) in &roles {
            if j == i {
                data.recommended.push(Recommendation {
                    role: *role,
                    design: sim.label.clone(),
                });
            }
        }
    }
    data.decision = decision(&answer, &selected);
    data.limitations = studies::limitations(&model);
    data.limitations.extend(studies::judged_in_part(&result));
    let studied: Vec<_> = selected
        .iter()
        .map(|(_, s)| (s.label.clone(), s.outcome.design))
        .collect();
    data.quench_ranking = simulated::quench_ranking(&result);
    // The sweeps go through the designs chosen above (or the ranking's best).
    if !settings.sweeps {
        phases.not_requested(Phase::Sweeps);
    } else if phases.begin(&*observer, Phase::Sweeps, "the sweeps...") {
        match studies::sweeps(&model, &data, &interrupt) {
            Ok(s) => {
                data.sweeps = s;
                phases.end(Phase::Sweeps, PhaseState::Done);
            }
            Err(_) => phases.end(Phase::Sweeps, PhaseState::Skipped),
        }
    }
    match &settings.sensitivity {
        None => {
            phases.not_requested(Phase::Sensitivity);
            phases.not_requested(Phase::Margins);
        }
        Some(sensitivity_settings) => {
            if phases.begin(&*observer, Phase::Sensitivity, "") {
                match sensitivity::of_run(
                    &model,
                    &studied,
                    &data.recommended,
                    sensitivity_settings,
                    &*observer,
                    &interrupt,
                ) {
                    Ok(study) => {
                        data.sensitivity_study = study;
                        phases.end(Phase::Sensitivity, PhaseState::Done);
                    }
                    Err(SensitivityError::Interrupted) => {
                        phases.end(Phase::Sensitivity, PhaseState::Skipped)
                    }
                    Err(e) => return Err(RunError::Sensitivity(e)),
                }
            }
            if !settings.margins {
                phases.not_requested(Phase::Margins);
            } else if phases.begin(&*observer, Phase::Margins, "") {
                let designs = margin_designs(&data, &studied, &result);
                match studies::quench_margins(&model, &designs, &*observer, &interrupt) {
                    Ok(m) => {
                        data.quench_margins = m;
                        phases.end(Phase::Margins, PhaseState::Done);
                    }
                    Err(SensitivityError::Interrupted) => {
                        phases.end(Phase::Margins, PhaseState::Skipped)
                    }
                    Err(e) => return Err(RunError::Sensitivity(e)),
                }
            }
        }
    }
    data.warnings.extend(studies::louder_than_no_control(&data));
    data.warnings.extend(model_warnings(&model, loaded));
    Ok(RunOutput {
        data,
        result,
        budget,
    })
}

/// The first screen's answer by design name; `None` where a design it names was not
/// simulated (the run was cut short before).
fn decision(answer: &choice::Answer, selected: &[(usize, Simulated)]) -> Option<Decision> {
    let name = |i: usize| {
        selected
            .iter()
            .find(|(j, _)| *j == i)
            .map(|(_, s)| s.label.clone())
    };
    if answer.indices().iter().any(|&i| name(i).is_none()) {
        return None;
    }
    Some(Decision {
        recommended: answer.recommended.and_then(|(i, _)| name(i)),
        basis: answer
            .recommended
            .map_or("nothing found is quieter than no control", |(_, b)| b)
            .to_string(),
        runner_up: answer.runner_up.and_then(name),
        candidates: answer.candidates.iter().filter_map(|&i| name(i)).collect(),
    })
}

/// The elongation history of a design with rail stacks, against its limit.
fn elongation(model: &Model, sim: &Simulated) -> Option<ElongationHistory> {
    let limit_m = sim.outcome.limits.as_ref()?.elongation_limit?;
    // The bias's static offset, as in the limit check.
    let offset = sim
        .outcome
        .design
        .actuator
        .and_then(|i| model.actuators.get(i))
        .map_or(0.0, |a| a.static_rail_offset());
    let w = &sim.output.window;
    let step = w.len().div_ceil(4000).max(1);
    Some(ElongationHistory {
        label: sim.label.clone(),
        time_s: w.time.iter().step_by(step).copied().collect(),
        elongation_m: w
            .rail_lateral_displacement
            .iter()
            .step_by(step)
            .map(|y| y + offset)
            .collect(),
        limit_m,
    })
}

/// The designs whose quench margins are scanned: the recommended ones; without any, the
/// designs that quench in the most conditions.
fn margin_designs(
    data: &ReportData,
    studied: &[(String, DesignPoint)],
    result: &RunResult<DesignOutcome>,
) -> Vec<(String, DesignPoint)> {
    let mut designs: Vec<(String, DesignPoint)> = Vec::new();
    for r in &data.recommended {
        if let Some((label, design)) = studied.iter().find(|(l, _)| *l == r.design) {
            if !designs.iter().any(|(_, d)| d == design) {
                designs.push((label.clone(), *design));
            }
        }
    }
    if designs.is_empty() {
        for q in data.quench_ranking.iter().take(studies::MARGIN_RANKED) {
            let design = result.evaluations[q.index].1.details.design;
            designs.push((q.design.clone(), design));
        }
    }
    designs
}

/// The warning for one direction's track fit (`direction`: "vertical" or "lateral") when it
/// is further off its receptance than [`crate::track::FIT_ACCURACY_DB`] above 100 Hz: the
/// rail's motion at the contact, and so the squeal's and the rail dither's levels, are
/// uncertain by as much at those frequencies. `None` for a fit within the target.
pub fn track_fit_warning(
    direction: &str,
    report: &crate::track::DirectionFitReport,
) -> Option<Warning> {
    let target = crate::track::FIT_ACCURACY_DB;
    if report.max_error_db_above_100_hz <= target {
        return None;
    }
    let worst = report
        .decades
        .iter()
        .max_by(|a, b| a.max_error_db.total_cmp(&b.max_error_db));
    let place = worst.map_or(String::new(), |d| {
        format!(
            ", at {:.0}-{:.0} Hz (RMS there {:.2} dB)",
            d.low_hz, d.high_hz, d.rms_error_db
        )
    });
    Some(Warning {
        kind: WarningKind::Accuracy,
        message: format!(
            "track: the {direction} receptance's fit ({} terms) is up to {:.2} dB off the \
             receptance above 100 Hz{place}, against the fit's {target} dB target: the rail's \
             motion at the contact is uncertain by as much there ([track.fit]: more terms \
             with max_order; a stiff, nearly real receptance needs highest_pole_multiple = 4)",
            report.order, report.max_error_db_above_100_hz
        ),
    })
}

/// The track's fit warnings ([`track_fit_warning`] per direction, and the coupled
/// vertical-lateral fit's diagonal against the same target).
fn track_fit_warnings(track: &crate::track::TrackModel) -> Vec<Warning> {
    let target = crate::track::FIT_ACCURACY_DB;
    let mut out: Vec<Warning> = [
        ("vertical", &track.report.vertical),
        ("lateral", &track.report.lateral),
    ]
    .into_iter()
    .filter_map(|(direction, r)| track_fit_warning(direction, r))
    .collect();
    if let Some(c) = &track.coupled {
        let worst = c.report.max_error_db[0].max(c.report.max_error_db[1]);
        if worst > target {
            out.push(Warning {
                kind: WarningKind::Accuracy,
                message: format!(
                    "track: the coupled vertical-lateral fit is up to {worst:.2} dB off the \
                     receptance matrix's diagonal in the emphasis band, against the fit's \
                     {target} dB target"
                ),
            });
        }
    }
    out
}

/// The model's own warnings: the wheel's, the contact's, and the stacks whose data
/// contradict each other (located at their catalogue entry).
fn model_warnings(model: &Model, loaded: &LoadedProblem) -> Vec<Warning> {
    let mut out = Vec::new();
    for w in &model.wheel.warnings {
        out.push(Warning {
            kind: WarningKind::Other,
            message: format!("wheel: {w}"),
        });
    }
    out.extend(track_fit_warnings(&model.track));
    for w in &model.contact.warnings {
        out.push(Warning {
            kind: WarningKind::Extrapolated,
            message: format!("contact: {w:?}"),
        });
    }
    for (i, a) in model.actuators.iter().enumerate() {
        if let crate::actuator::Actuator::RailStack(stack) = &a.actuator {
            for finding in &stack.findings {
                out.push(Warning {
                    kind: WarningKind::InputData,
                    message: format!(
                        "{}: actuators.entry[{i}] \"{}\": {finding}",
                        loaded.source.name.display(),
                        stack.name
                    ),
                });
            }
        }
    }
    out
}
