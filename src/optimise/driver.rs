//! The run: settings, stopping rules, progress, checkpoints, and the result handed to the
//! report layer. The optimiser never writes result files; with checkpointing on, the
//! checkpoint file ([`super::checkpoint`], one file in the directory the caller names) is
//! the only thing written.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{Error, Executor, KV};
use serde::{Deserialize, Serialize};

use super::checkpoint::{self, CheckpointFile, SearchCheckpoint};
use super::evaluation::{Category, Design, Evaluation, Evaluator};
use super::trust_region::{MultiObjectiveTrustRegion, SearchState};
use super::OptimiseError;
use crate::interrupt::Interrupt;
use crate::pareto::{as_good_within_resolution, knee_index, resolved_front, Resolution};
use crate::problem::design::OptimiserInput;

/// Settings that shape the search (part of the checkpoint key).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSettings {
    /// Seed of every random draw. Default 1.
    pub seed: u64,
    /// Latin-hypercube points per continuous variable in each category's start (at least
    /// `2n + 2` are used). Default 10.
    pub initial_samples_per_variable: usize,
    /// Trust-region subproblems kept active per category (one candidate each per batch).
    /// Default 6.
    pub subproblems_per_category: usize,
    /// Diverse starts of each anchor subproblem (an objective minimised alone). Default 5.
    pub anchor_starts: usize,
    /// Initial trust-region radius, as a fraction of each variable's range (infinity
    /// norm). Default 0.1.
    pub initial_radius: f64,
    /// A subproblem converges when its radius falls below this fraction. Default 5e-3.
    pub min_radius: f64,
    /// Exact-penalty weight `μ` of the merit (scaled units). Default 100.
    pub penalty: f64,
    /// Gaps of the normalised front shorter than this get no new subproblem. Default 1e-3.
    pub min_gap: f64,
    /// Hypervolume reference point (raw objective units); `None`: the nadir of the first
    /// feasible front plus a tenth of its range.
    pub reference_point: Option<Vec<f64>>,
    /// A subproblem converges when its model predicts a smaller decrease of its merit
    /// than this, in units of the front's range of the objective it minimises: a step
    /// that moves its front point by less than the shortest gap worth filling
    /// (`min_gap`) is not worth an evaluation. Default 1e-3.
    #[serde(default = "default_min_decrease")]
    pub min_decrease: f64,
    /// Basin restarts kept active per category (multi-level single linkage over the
    /// space-filling designs, with exploration designs where no start qualifies;
    /// [`super::trust_region`]): once a category's anchors have converged, up to this many
    /// subproblems at a time start outside every basin searched so far; 0 disables them.
    /// Default 2.
    #[serde(default = "default_restart_subproblems")]
    pub restart_subproblems: usize,
}

fn default_min_decrease() -> f64 {
    OptimiserInput::default().min_decrease
}

fn default_restart_subproblems() -> usize {
    OptimiserInput::default().restart_subproblems
}

impl Default for SearchSettings {
    /// `[design.optimiser]`'s defaults ([`OptimiserInput`]), seed 1.
    fn default() -> Self {
        Settings::from_input(&OptimiserInput::default(), 1).search
    }
}

/// When to stop (not part of the checkpoint key: a resumed run may get a larger budget).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopLimits {
    /// Evaluation budget (designs actually evaluated; cache hits are free). Default 500.
    pub max_evaluations: usize,
    /// Wall-time budget of this invocation, s; `None`: unlimited. A resumed run starts a
    /// fresh budget.
    pub max_wall_time_s: Option<f64>,
    /// Evaluations over which the hypervolume must change for the run to go on; 0
    /// disables. Default 100.
    pub convergence_window: usize,
    /// Relative hypervolume change over the window below which the run has converged.
    /// Default 1e-6.
    pub convergence_tolerance: f64,
}

impl Default for StopLimits {
    /// `[design.optimiser]`'s defaults ([`OptimiserInput`]).
    fn default() -> Self {
        Settings::from_input(&OptimiserInput::default(), 1).limits
    }
}

/// All settings of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// How to search.
    pub search: SearchSettings,
    /// When to stop.
    pub limits: StopLimits,
}

impl Settings {
    /// The settings of `[design.optimiser]`, with the problem's `seed`.
    pub fn from_input(input: &OptimiserInput, seed: u64) -> Settings {
        Settings {
            search: SearchSettings {
                seed,
                initial_samples_per_variable: input.initial_samples_per_variable,
                subproblems_per_category: input.subproblems_per_category,
                anchor_starts: input.anchor_starts,
                initial_radius: input.initial_radius,
                min_radius: input.min_radius,
                penalty: input.penalty,
                min_gap: input.min_gap,
                reference_point: None,
                min_decrease: input.min_decrease,
                restart_subproblems: input.restart_subproblems,
            },
            limits: StopLimits {
                max_evaluations: input.max_evaluations,
                max_wall_time_s: (input.max_wall_time_s > 0.0).then_some(input.max_wall_time_s),
                convergence_window: input.convergence_window,
                convergence_tolerance: input.convergence_tolerance,
            },
        }
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// The evaluation budget is spent.
    EvaluationBudget,
    /// The wall-time budget is spent.
    WallTime,
    /// The hypervolume changed less than the tolerance over the window.
    Converged,
    /// Every subproblem converged and no gap of the front is left to fill.
    Exhausted,
    /// The stop flag was set (Ctrl-C): the evaluations under way were completed, the
    /// rest of their batch was not started.
    Interrupted,
}

impl StopReason {
    /// What stopped the run, for reports ("the evaluation budget", ...).
    pub fn describe(self) -> &'static str {
        match self {
            Self::EvaluationBudget => "the evaluation budget",
            Self::WallTime => "the wall-time budget",
            Self::Converged => {
                "convergence: the hypervolume changed less than the tolerance over the window"
            }
            Self::Exhausted => "exhaustion: every subproblem converged and no front gap is left",
            Self::Interrupted => "an interruption (Ctrl-C), after the running evaluations",
        }
    }
}

/// The hypervolume of the merged feasible front after a batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HypervolumeRecord {
    /// Batch number (0: the global start).
    pub batch: u64,
    /// Evaluations made so far.
    pub evaluations: usize,
    /// Hypervolume against [`RunResult::reference_point`].
    pub hypervolume: f64,
    /// Number of front members.
    pub front_size: usize,
}

/// What the argmin problem carries: the evaluator and the (unserialised) limits.
pub struct EvaluationContext<'a, E> {
    /// The evaluator.
    pub evaluator: &'a E,
    /// Stopping rules.
    pub limits: StopLimits,
    /// Set by the CLI's Ctrl-C handler; checked before every evaluation.
    pub stop: Option<Interrupt>,
    /// Start of this invocation.
    pub started: Instant,
}

impl<E> EvaluationContext<'_, E> {
    /// The first stopping rule that holds after `evaluations` evaluations.
    pub fn limit_reached(&self, evaluations: usize) -> Option<StopReason> {
        if self.interrupted() {
            return Some(StopReason::Interrupted);
        }
        if evaluations >= self.limits.max_evaluations {
            return Some(StopReason::EvaluationBudget);
        }
        if let Some(t) = self.limits.max_wall_time_s {
            if self.started.elapsed() >= Duration::from_secs_f64(t.max(0.0)) {
                return Some(StopReason::WallTime);
            }
        }
        None
    }

    /// Whether the stop flag is set.
    pub fn interrupted(&self) -> bool {
        self.stop.as_ref().is_some_and(Interrupt::is_requested)
    }
}

/// Progress after a batch, for a progress bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Batches done.
    pub batch: u64,
    /// Evaluations made.
    pub evaluations: u64,
    /// Members of the merged front.
    pub front_size: u64,
    /// Hypervolume of the merged front.
    pub hypervolume: f64,
    /// The best feasible design so far: the lowest first objective on the front, with its
    /// second objective; `None` before any feasible evaluation.
    pub best_objectives: Option<[f64; 2]>,
}

/// Boxed progress callback (e.g. one that moves an indicatif bar).
pub type ProgressCallback = Box<dyn FnMut(&Progress) + Send>;

/// An argmin observer that hands each batch's [`Progress`] to a callback.
pub struct ProgressObserver {
    callback: ProgressCallback,
}

impl ProgressObserver {
    /// Wraps a callback.
    pub fn new(callback: ProgressCallback) -> Self {
        Self { callback }
    }

    fn report(&mut self, kv: &KV) {
        let uint = |k: &str| kv.get(k).and_then(|v| v.get_uint()).unwrap_or(0);
        let float = |k: &str| kv.get(k).and_then(|v| v.get_float());
        let progress = Progress {
            batch: uint("batch"),
            evaluations: uint("evaluations"),
            front_size: uint("front_size"),
            hypervolume: kv
                .get("hypervolume")
                .and_then(|v| v.get_float())
                .unwrap_or(0.0),
            best_objectives: float("best_objective_1")
                .zip(float("best_objective_2"))
                .map(|(a, b)| [a, b]),
        };
        (self.callback)(&progress);
    }
}

impl<I> Observe<I> for ProgressObserver {
    fn observe_init(&mut self, _name: &str, _state: &I, _kv: &KV) -> Result<(), Error> {
        // Nothing evaluated yet: the start is the first iteration.
        Ok(())
    }

    fn observe_iter(&mut self, _state: &I, kv: &KV) -> Result<(), Error> {
        self.report(kv);
        Ok(())
    }
}

/// Where to keep the checkpoint, and what identifies the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointOptions {
    /// Directory of the checkpoint file (created if needed).
    pub directory: PathBuf,
    /// Hash of the problem definition (e.g. the problem file's SHA-256): a changed
    /// problem never resumes from an old checkpoint.
    pub problem_hash: String,
}

/// Everything a run needs besides the evaluator.
#[derive(Default)]
pub struct RunOptions {
    /// Settings.
    pub settings: Settings,
    /// Stop flag (Ctrl-C): the run stops cleanly once the evaluations under way are done.
    pub stop: Option<Interrupt>,
    /// Checkpoint after every batch and resume from it if present.
    pub checkpoint: Option<CheckpointOptions>,
    /// Progress callback.
    pub progress: Option<ProgressCallback>,
}

/// How an evaluation ended up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PointLabel {
    /// Feasible and on the merged front.
    Front,
    /// Feasible, dominated.
    Feasible,
    /// Evaluated, violates a constraint.
    Infeasible,
    /// The evaluation failed.
    Failed,
}

/// The outcome of a run, for the report layer.
#[derive(Debug, Clone, Serialize)]
pub struct RunResult<D> {
    /// The categories searched (index = `Design::category`).
    pub categories: Vec<Category>,
    /// Every evaluation, in the order made, with its full details.
    pub evaluations: Vec<(Design, Evaluation<D>)>,
    /// Label of every evaluation.
    pub labels: Vec<PointLabel>,
    /// Indices of the merged feasible front at the evaluator's objective resolutions
    /// ([`Evaluator::objective_resolutions`]), ordered by the first objective.
    pub front: Vec<usize>,
    /// Per category, the indices of its own feasible front (at the same resolutions).
    pub category_fronts: Vec<Vec<usize>>,
    /// Index (into `evaluations`) of the knee of the merged front ([`crate::pareto::knee`]).
    pub knee: Option<usize>,
    /// The hypervolume reference point.
    pub reference_point: Option<Vec<f64>>,
    /// Hypervolume after each batch.
    pub hypervolume_history: Vec<HypervolumeRecord>,
    /// Why the run stopped.
    pub stop_reason: StopReason,
    /// Batches run (including those before a resume).
    pub batches: u64,
    /// The checkpoint key (hex), when checkpointing.
    pub checkpoint_key: Option<String>,
}

impl<D> RunResult<D> {
    /// Drops from the merged front (and from the category fronts) every design that doing
    /// nothing is as good as: `reference` (the objectives of no control, which has zero
    /// effort and is always available) is no worse in every objective, by more than its
    /// resolution in the levels (`resolutions`, [`Resolution::Absolute`] objectives: a
    /// design within the resolution of no control gains nothing a meter can show). Their
    /// labels become [`PointLabel::Feasible`] and the knee is taken again over what remains.
    /// Returns how many were dropped.
    pub fn drop_dominated_by_reference(
        &mut self,
        reference: &[f64],
        resolutions: &[Resolution],
    ) -> usize {
        let dropped: Vec<usize> = self
            .front
            .iter()
            .copied()
            .filter(|&i| {
                as_good_within_resolution(reference, &self.evaluations[i].1.objectives, resolutions)
            })
            .collect();
        for &i in &dropped {
            self.labels[i] = PointLabel::Feasible;
        }
        self.front.retain(|i| !dropped.contains(i));
        for f in &mut self.category_fronts {
            f.retain(|i| !dropped.contains(i));
        }
        let points: Vec<Vec<f64>> = self
            .front
            .iter()
            .map(|&i| self.evaluations[i].1.objectives.clone())
            .collect();
        self.knee = knee_index(&points).map(|k| self.front[k]);
        dropped.len()
    }
}

/// The checkpoint key: SHA-256 of the problem hash, the search settings and the
/// evaluator's categories and sizes.
pub fn checkpoint_key<E: Evaluator>(
    evaluator: &E,
    problem_hash: &str,
    search: &SearchSettings,
) -> Result<String, OptimiseError> {
    let identity = serde_json::json!({
        "problem": problem_hash,
        "search": search,
        "categories": evaluator.categories(),
        "objectives": evaluator.n_objectives(),
        "constraints": evaluator.n_constraints(),
        "resolutions": evaluator.objective_resolutions(),
        "format": 1,
    });
    let text = serde_json::to_string(&identity).map_err(|e| OptimiseError::Setup(e.to_string()))?;
    Ok(crate::problem::sha256_hex(text.as_bytes()))
}

/// Runs the optimiser on `evaluator` (MODEL.md Sec 10).
///
/// Evaluations run on the current rayon pool; install a pool to choose the thread count
/// (results do not depend on it).
pub fn optimise<E: Evaluator>(
    evaluator: &E,
    options: RunOptions,
) -> Result<RunResult<E::Details>, OptimiseError> {
    let RunOptions {
        settings,
        stop,
        checkpoint,
        progress,
    } = options;
    validate_settings(&settings)?;
    let ctx = EvaluationContext {
        evaluator,
        limits: settings.limits.clone(),
        stop,
        started: Instant::now(),
    };
    let mut solver = MultiObjectiveTrustRegion::<E::Details>::new(settings.search.clone());
    let mut resumed: Option<SearchState> = None;
    let mut key = None;
    let mut file = None;
    if let Some(ck) = &checkpoint {
        let k = checkpoint_key(evaluator, &ck.problem_hash, &settings.search)?;
        let f = CheckpointFile::new(&ck.directory, &format!("optimiser-{}", &k[..16]));
        checkpoint::remove_partials(&ck.directory);
        if let Some((s, state)) = checkpoint::load(&f)? {
            solver = s;
            resumed = Some(state);
        }
        file = Some(f);
        key = Some(k);
    }
    let mut executor = Executor::new(ctx, solver).ctrlc(false);
    if let Some(state) = resumed {
        executor = executor.configure(|_| state);
    }
    if let Some(callback) = progress {
        executor = executor.add_observer(ProgressObserver::new(callback), ObserverMode::Always);
    }
    if let Some(file) = file {
        executor = executor.checkpointing(SearchCheckpoint { file });
    }
    let result = executor
        .run()
        .map_err(|e| OptimiseError::Run(e.to_string()))?;
    let _: &SearchState = &result.state;
    Ok(collect(result.solver, key))
}

fn validate_settings(settings: &Settings) -> Result<(), OptimiseError> {
    let s = &settings.search;
    let bad = |field: &str, expected: &str, found: String| {
        Err(OptimiseError::Setup(format!(
            "{field}: expected {expected}, found {found}"
        )))
    };
    if s.subproblems_per_category == 0 {
        return bad("subproblems_per_category", "at least 1", "0".into());
    }
    if !(s.initial_radius > 0.0 && s.initial_radius <= 1.0) {
        return bad(
            "initial_radius",
            "a fraction in (0, 1]",
            s.initial_radius.to_string(),
        );
    }
    if !(s.min_radius > 0.0 && s.min_radius < s.initial_radius) {
        return bad(
            "min_radius",
            "a fraction in (0, initial_radius)",
            s.min_radius.to_string(),
        );
    }
    if !(s.penalty > 0.0 && s.penalty.is_finite()) {
        return bad("penalty", "a positive finite weight", s.penalty.to_string());
    }
    if s.min_gap.is_nan() || s.min_gap < 0.0 {
        return bad("min_gap", "a non-negative fraction", s.min_gap.to_string());
    }
    if s.min_decrease.is_nan() || s.min_decrease < 0.0 {
        return bad(
            "min_decrease",
            "a non-negative fraction",
            s.min_decrease.to_string(),
        );
    }
    let tol = settings.limits.convergence_tolerance;
    if tol.is_nan() || tol < 0.0 {
        return bad(
            "convergence_tolerance",
            "a non-negative fraction",
            settings.limits.convergence_tolerance.to_string(),
        );
    }
    Ok(())
}

fn collect<D: Clone + Send + Sync + Serialize + serde::de::DeserializeOwned>(
    solver: MultiObjectiveTrustRegion<D>,
    checkpoint_key: Option<String>,
) -> RunResult<D> {
    let log = &solver.log;
    let feasible: Vec<usize> = (0..log.len()).filter(|i| log[*i].1.is_feasible()).collect();
    let front_of = |set: &[usize]| -> Vec<usize> {
        let pts: Vec<Vec<f64>> = set.iter().map(|i| log[*i].1.objectives.clone()).collect();
        let mut f: Vec<usize> = resolved_front(&pts, &solver.resolutions)
            .into_iter()
            .map(|k| set[k])
            .collect();
        f.sort_by(|a, b| log[*a].1.objectives[0].total_cmp(&log[*b].1.objectives[0]));
        f
    };
    let front = front_of(&feasible);
    let category_fronts = (0..solver.categories().len())
        .map(|c| {
            let set: Vec<usize> = feasible
                .iter()
                .copied()
                .filter(|i| log[*i].0.category == c)
                .collect();
            front_of(&set)
        })
        .collect();
    let mut labels: Vec<PointLabel> = log
        .iter()
        .map(|(_, e)| {
            if !e.is_ok() {
                PointLabel::Failed
            } else if e.is_feasible() {
                PointLabel::Feasible
            } else {
                PointLabel::Infeasible
            }
        })
        .collect();
    for i in &front {
        labels[*i] = PointLabel::Front;
    }
    let front_points: Vec<Vec<f64>> = front.iter().map(|i| log[*i].1.objectives.clone()).collect();
    let knee = knee_index(&front_points).map(|k| front[k]);
    RunResult {
        categories: solver.categories().to_vec(),
        labels,
        front,
        category_fronts,
        knee,
        reference_point: solver.reference.clone(),
        hypervolume_history: solver.history.clone(),
        stop_reason: solver.stop.unwrap_or(StopReason::Interrupted),
        batches: solver.batches,
        checkpoint_key,
        evaluations: solver.log,
    }
}
