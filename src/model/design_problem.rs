//! The squeal design problem as the optimiser sees it (MODEL.md Sec 10): per catalogue entry
//! a category with the voltage amplitude V0 (V) and the dither frequency f0 (Hz); objectives
//! peak SPL and total SPL; constraints the actuator limits (normalised, g <= 0).
//!
//! With `[robust]` each design is evaluated at every condition; the objectives are the
//! worst case (or the stated quantile) over them and each constraint is the worst over them,
//! so a feasible robust design keeps every limit at every condition, and a design that does
//! not run physically at one condition fails.

use std::sync::OnceLock;

use rayon::prelude::*;

use super::seeds::resonance_frequencies;
use super::{ConditionFigures, DesignOutcome, DesignPoint, Model, ModelError, RobustFigures};
use crate::actuator::limits;
use crate::optimise::{Category, Design, EvalState, Evaluation, Evaluator, LinearConstraint};
use crate::pareto::Resolution;
use crate::problem::robust::RobustStatistic;

/// Names of the constraint slots, fixed for every category so that the optimiser sees one
/// constraint vector; a limit an actuator does not have reads -1 (satisfied by a margin).
pub const CONSTRAINTS: [&str; 8] = [
    "stack_elongation",
    "stack_temperature_rise",
    "stack_current",
    "voltage_max",
    "voltage_min",
    "field_along_poling",
    "field_opposite_poling",
    "tone_audibility",
];

/// Scale of the tone-audibility constraint, dB: the constraint is (ΔL_ta − limit) / this,
/// so that 10 dB over `[listener] max_tone_audibility_db` weighs as much as a limit of the
/// actuator exceeded by its own size.
const TONE_AUDIBILITY_SCALE_DB: f64 = 10.0;

/// Seed frequencies per catalogue entry of the global start ([`resonance_frequencies`]).
pub const SEED_FREQUENCIES: usize = 8;

/// Fractions of the amplitude range, on a log scale, at which each seed frequency is tried
/// (k/8, k = 1..7: for the case study's patches 1.9 to 103 V, a factor 1.9 apart). A valley
/// a few hertz wide in f0 is broad in V0, and along V0 its levels trade against the effort
/// (the case study's patches at 1782.9 Hz: 23.6 dB at 26 V, 17.6 dB at 41 V, 13.6 dB at
/// 53 V, 12.2 dB at 75 V); the trust region cannot walk along it, its steps in f0 being no
/// finer than `min_radius` of the range (95 Hz there). So the start tries each seed
/// frequency along V0.
pub const SEED_AMPLITUDE_FRACTIONS: [f64; 7] = [0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875];

/// The seed points (V0, f0) of a category with amplitude range `amplitude` (V): each seed
/// frequency at the amplitudes of [`SEED_AMPLITUDE_FRACTIONS`].
fn seed_points(amplitude: [f64; 2], frequencies: &[f64]) -> Vec<Vec<f64>> {
    let [low, high] = amplitude;
    let at = |fraction: f64| {
        if low > 0.0 {
            low * (high / low).powf(fraction)
        } else {
            low + fraction * (high - low)
        }
    };
    frequencies
        .iter()
        .flat_map(|&f| {
            SEED_AMPLITUDE_FRACTIONS
                .iter()
                .map(move |&q| vec![at(q), f])
        })
        .collect()
}

/// The design problem of a model.
#[derive(Debug)]
pub struct DesignProblem<'a> {
    model: &'a Model,
    /// Catalogue indices searched, in category order.
    pub entries: Vec<usize>,
    /// The robust conditions beyond the nominal (name, model), in problem order; empty when
    /// the design is for the nominal condition only.
    conditions: Vec<(String, Model)>,
    /// What each condition changes, in words, in the order of `conditions`.
    descriptions: Vec<String>,
    /// Seed frequencies per entry (Hz, [`resonance_frequencies`]), found once: an
    /// eigen-analysis of the coupled system per entry.
    seed_frequencies: OnceLock<Vec<Vec<f64>>>,
    /// No control at every condition, in condition order, run once and scored: what
    /// "quenched" at a condition is judged against.
    no_control: OnceLock<Vec<Evaluation<DesignOutcome>>>,
}

impl<'a> DesignProblem<'a> {
    /// The problem over the `[design] actuators` of the problem file (all when empty).
    pub fn new(model: &'a Model) -> Self {
        let wanted = &model.loaded.problem.design.actuators;
        let entries = model
            .actuators
            .iter()
            .enumerate()
            .filter(|(_, a)| wanted.is_empty() || wanted.iter().any(|w| w == a.actuator.name()))
            .map(|(i, _)| i)
            .collect();
        Self {
            model,
            entries,
            conditions: Vec::new(),
            descriptions: Vec::new(),
            seed_frequencies: OnceLock::new(),
            no_control: OnceLock::new(),
        }
    }

    /// The problem over the conditions of `[robust]` (the nominal one only when the section
    /// lists none): one model per condition, sharing the wheel and track FE.
    pub fn robust(model: &'a Model) -> Result<Self, ModelError> {
        let mut problem = Self::new(model);
        let p = &model.loaded.problem;
        let all = p.robust.all_conditions(p.seed);
        problem.descriptions = all.iter().map(|c| c.inputs.describe()).collect();
        // The scenarios' models are built side by side; collected in order.
        problem.conditions = all
            .par_iter()
            .map(|c| Ok((c.name.clone(), model.varied(&c.inputs)?)))
            .collect::<Result<_, ModelError>>()?;
        Ok(problem)
    }

    /// A catalogue design judged as the search judges it: at the nominal condition, or
    /// over the conditions of `[robust]` (with `stop_once_no_better`, over the first ones
    /// only when those already show it no better than no control).
    pub fn judge(&self, point: &DesignPoint) -> Evaluation<DesignOutcome> {
        self.judge_with(point, true)
    }

    /// [`Self::judge`] at every condition of `[robust]`, whatever `stop_once_no_better`
    /// says: for a look at each condition.
    pub fn judge_at_every_condition(&self, point: &DesignPoint) -> Evaluation<DesignOutcome> {
        self.judge_with(point, false)
    }

    fn judge_with(&self, point: &DesignPoint, may_stop: bool) -> Evaluation<DesignOutcome> {
        let mut evaluation = if self.conditions.is_empty() {
            self.scored(self.model.evaluate(point))
        } else {
            self.robust_evaluation(point, may_stop)
        };
        if self.effort_objective() {
            // The same under every condition: it depends on V0, f0 and the actuator only.
            let effort = match evaluation.state {
                EvalState::Ok => evaluation
                    .details
                    .limits
                    .as_ref()
                    .map_or(0.0, |l| l.reactive_power),
                EvalState::Failed(_) => f64::NAN,
            };
            evaluation.objectives.push(effort);
        }
        evaluation
    }

    /// Whether control effort is the third objective (`[design] effort_objective`).
    pub fn effort_objective(&self) -> bool {
        self.model.loaded.problem.design.effort_objective
    }

    /// Names of the conditions a design is judged over, in order.
    pub fn condition_names(&self) -> Vec<String> {
        self.models().iter().map(|(n, _)| n.to_string()).collect()
    }

    fn models(&self) -> Vec<(&str, &Model)> {
        self.described_models()
            .into_iter()
            .map(|(n, _, m)| (n, m))
            .collect()
    }

    /// (name, what it changes, model) of each condition, in order.
    fn described_models(&self) -> Vec<(&str, &str, &Model)> {
        let robust = &self.model.loaded.problem.robust;
        let mut models = Vec::new();
        if self.conditions.is_empty() || robust.include_nominal {
            models.push((crate::problem::robust::NOMINAL, "", self.model));
        }
        models.extend(
            self.conditions
                .iter()
                .zip(&self.descriptions)
                .map(|((n, m), d)| (n.as_str(), d.as_str(), m)),
        );
        models
    }

    /// Objectives, constraints and state of one outcome.
    fn scored(&self, outcome: DesignOutcome) -> Evaluation<DesignOutcome> {
        let mut constraints = vec![-1.0; CONSTRAINTS.len()];
        if let Some(l) = &outcome.limits {
            for c in &l.constraints {
                if let Some(slot) = CONSTRAINTS.iter().position(|n| *n == c.name) {
                    constraints[slot] = c.value;
                }
            }
        }
        // The dither tone's audibility at the pass-by maximum, where the problem limits it.
        if let (Some(limit), Some(slot)) = (
            self.model.loaded.problem.listener.max_tone_audibility_db,
            CONSTRAINTS.iter().position(|n| *n == "tone_audibility"),
        ) {
            let audibility = outcome
                .listener
                .as_ref()
                .and_then(|l| l.tone.as_ref())
                .and_then(|t| t.audibility.as_ref())
                .map(|a| a.audibility_db);
            if let Some(a) = audibility {
                constraints[slot] = (a - limit) / TONE_AUDIBILITY_SCALE_DB;
            }
        }
        // A stack row run at its passing positions: its combined levels.
        let passing = outcome.row.as_ref().and_then(|r| {
            Some(vec![r.passing_peak_spl_db?, r.passing_total_spl_db?])
                .filter(|o| o.iter().all(|x| x.is_finite()))
        });
        let (objectives, state) = match (outcome.headline, outcome.state.is_physical()) {
            (Some(h), true) => (passing.unwrap_or_else(|| h.to_vec()), EvalState::Ok),
            _ => (
                vec![f64::NAN, f64::NAN],
                EvalState::Failed(outcome.state.describe()),
            ),
        };
        Evaluation {
            objectives,
            constraints,
            state,
            details: outcome,
        }
    }

    /// One design over every condition, combined by the robust statistic; with `[robust]
    /// stop_once_no_better`, over the first conditions only when those already show it no
    /// better than no control ([`Self::first_judged`], [`Self::no_better`]).
    fn robust_evaluation(&self, point: &DesignPoint, may_stop: bool) -> Evaluation<DesignOutcome> {
        let robust = &self.model.loaded.problem.robust;
        let models = self.described_models();
        let no_control = self.no_control.get_or_init(|| {
            models
                .par_iter()
                .map(|(_, _, m)| self.scored(m.evaluate(&DesignPoint::BASELINE)))
                .collect()
        });
        // Each condition's run, in condition order whatever the thread count. No control is
        // the run already made for `no_control`.
        let run = |indices: &[usize]| -> Vec<(usize, Evaluation<DesignOutcome>)> {
            indices
                .par_iter()
                .map(|&c| {
                    let e = if *point == DesignPoint::BASELINE {
                        no_control[c].clone()
                    } else {
                        self.scored(models[c].2.evaluate(point))
                    };
                    (c, e)
                })
                .collect()
        };
        let staged = may_stop
            && robust.stop_once_no_better
            && robust.statistic == RobustStatistic::Worst
            && *point != DesignPoint::BASELINE;
        let all: Vec<usize> = (0..models.len()).collect();
        let mut scored = if staged {
            let first = Self::first_judged(robust.include_nominal, no_control);
            let mut scored = run(&first);
            if !self.no_better(&scored, no_control) {
                let rest: Vec<usize> = all.iter().copied().filter(|c| !first.contains(c)).collect();
                scored.extend(run(&rest));
            }
            scored
        } else {
            run(&all)
        };
        scored.sort_by_key(|(c, _)| *c);
        let not_judged: Vec<String> = all
            .iter()
            .filter(|c| !scored.iter().any(|(j, _)| j == *c))
            .map(|&c| models[c].0.to_string())
            .collect();
        let margin = self.model.metrics.squeal_prominence_db;
        let figures: Vec<ConditionFigures> = scored
            .iter()
            .map(|(c, e)| {
                let (name, inputs, _) = models[*c];
                ConditionFigures {
                    name: name.to_string(),
                    inputs: inputs.to_string(),
                    squeals: e.details.squeals_against(&no_control[*c].details, margin),
                    state: e.details.state.describe(),
                    peak_spl_db: e.details.first_level(),
                    total_spl_db: e.details.second_level(),
                    peak_frequency_hz: e.details.metrics.as_ref().map(|m| m.peak_frequency_hz),
                    feasible: e.details.feasible(),
                }
            })
            .collect();
        let failed = scored.iter().find_map(|(c, e)| match &e.state {
            EvalState::Failed(why) => Some(format!("at condition \"{}\": {why}", models[*c].0)),
            EvalState::Ok => None,
        });
        let combine = |k: usize| -> f64 {
            let values: Vec<f64> = scored.iter().map(|(_, e)| e.objectives[k]).collect();
            robust.combine(&values)
        };
        let (objectives, state) = match failed {
            Some(why) => (vec![f64::NAN, f64::NAN], EvalState::Failed(why)),
            None => (vec![combine(0), combine(1)], EvalState::Ok),
        };
        let constraints = (0..CONSTRAINTS.len())
            .map(|k| {
                scored
                    .iter()
                    .map(|(_, e)| e.constraints[k])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let mut details = scored
            .into_iter()
            .next()
            .map(|(_, e)| e.details)
            .expect("a robust problem has at least one condition");
        details.robust = Some(RobustFigures {
            statistic: robust.describe(),
            peak_spl_db: objectives[0],
            total_spl_db: objectives[1],
            conditions: figures,
            not_judged,
        });
        Evaluation {
            objectives,
            constraints,
            state,
            details,
        }
    }

    /// The conditions a design is judged at first when it may stop there: the nominal
    /// (when it is a condition, so that a design's own figures stay the nominal's) and the
    /// condition where no control is loudest (first headline level, then second; the first
    /// such in problem order), where a design that does not quench is surest to be no
    /// better than no control.
    fn first_judged(include_nominal: bool, no_control: &[Evaluation<DesignOutcome>]) -> Vec<usize> {
        let level = |c: usize, k: usize| {
            let o = &no_control[c].objectives;
            if no_control[c].is_ok() {
                o[k]
            } else {
                f64::NEG_INFINITY
            }
        };
        let loudest = (0..no_control.len())
            .max_by(|&a, &b| {
                level(a, 0)
                    .total_cmp(&level(b, 0))
                    .then(level(a, 1).total_cmp(&level(b, 1)))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        let mut first = Vec::new();
        if include_nominal {
            first.push(0);
        }
        if !first.contains(&loudest) {
            first.push(loudest);
        }
        first
    }

    /// Whether the conditions judged so far already make a design no better than no
    /// control over every condition, and it quenches none of them: no control's worst
    /// case is within the front resolution of (or below) the design's worst case so far in
    /// both levels. The other conditions can only raise the design's worst case, so the
    /// run's end would drop it from the front by the same rule (no control is as good in
    /// every objective, its effort being zero). A design that quenches a judged condition
    /// goes on to the others: its count of conditions quenched is what ranks the designs
    /// when none is quieter than no control. A failed condition decides nothing here.
    fn no_better(
        &self,
        scored: &[(usize, Evaluation<DesignOutcome>)],
        no_control: &[Evaluation<DesignOutcome>],
    ) -> bool {
        if scored.iter().any(|(_, e)| !e.is_ok()) || no_control.iter().any(|e| !e.is_ok()) {
            return false;
        }
        let margin = self.model.metrics.squeal_prominence_db;
        let quenches = scored.iter().any(|(c, e)| {
            e.details.squeals_against(&no_control[*c].details, margin) == Some(false)
        });
        if quenches {
            return false;
        }
        // The two levels, combined over the judged conditions and over all of no control's.
        let robust = &self.model.loaded.problem.robust;
        let combined = |objectives: Vec<&[f64]>| -> Vec<f64> {
            (0..2)
                .map(|k| robust.combine(&objectives.iter().map(|o| o[k]).collect::<Vec<_>>()))
                .collect()
        };
        let design = combined(
            scored
                .iter()
                .map(|(_, e)| e.objectives.as_slice())
                .collect(),
        );
        let reference = combined(no_control.iter().map(|e| e.objectives.as_slice()).collect());
        crate::pareto::as_good_within_resolution(&reference, &design, &self.objective_resolutions())
    }

    /// The catalogue design of an optimiser design.
    pub fn design_point(&self, design: &Design) -> DesignPoint {
        DesignPoint {
            actuator: self.entries.get(design.category).copied(),
            amplitude: design.x[0],
            frequency: design.x[1],
            relative_bandwidth: design.x.get(2).copied(),
        }
    }
}

impl Evaluator for DesignProblem<'_> {
    type Details = DesignOutcome;

    fn categories(&self) -> Vec<Category> {
        let d = &self.model.loaded.problem.design;
        let seeds = self.seed_frequencies.get_or_init(|| {
            self.entries
                .iter()
                .map(|&i| resonance_frequencies(self.model, i, d.frequency_hz, SEED_FREQUENCIES))
                .collect()
        });
        self.entries
            .iter()
            .enumerate()
            .map(|(c, &i)| {
                let a = &self.model.actuators[i];
                let bias = a.actuator.bias();
                // The exactly linear voltage rows over (bias, V0) become rows over (V0, f0)
                // with the bias fixed.
                let linear: Vec<LinearConstraint> = limits::linear_constraints(&a.actuator)
                    .into_iter()
                    .map(|row| LinearConstraint {
                        name: row.name.clone(),
                        coefficients: vec![row.coefficients[1], 0.0],
                        bound: row.upper - row.coefficients[0] * bias,
                    })
                    .collect();
                let amplitude = d.amplitude_range(a.actuator.name());
                let mut bounds = vec![
                    ("amplitude_v", amplitude[0], amplitude[1]),
                    ("frequency_hz", d.frequency_hz[0], d.frequency_hz[1]),
                ];
                let bandwidth = a.actuator.bandwidth_range();
                if let Some([low, high]) = bandwidth {
                    bounds.push(("relative_bandwidth", low, high));
                }
                let mut category = Category::with_bounds(a.actuator.name(), &bounds);
                let zero = vec![0.0; bounds.len() - 2];
                category.linear_constraints = linear
                    .into_iter()
                    .map(|mut row| {
                        row.coefficients.extend_from_slice(&zero);
                        row
                    })
                    .collect();
                category.seed_points = seed_points(amplitude, &seeds[c]);
                if let Some([low, high]) = bandwidth {
                    // Each seed at the geometric middle of the band widths.
                    let middle = (low * high).sqrt();
                    for point in &mut category.seed_points {
                        point.push(middle);
                    }
                }
                category
            })
            .collect()
    }

    fn n_objectives(&self) -> usize {
        2 + usize::from(self.effort_objective())
    }

    fn n_constraints(&self) -> usize {
        CONSTRAINTS.len()
    }

    fn evaluate(&self, design: &Design) -> Evaluation<DesignOutcome> {
        self.judge(&self.design_point(design))
    }

    /// `[design] front_resolution_db` on both levels, and on the effort as a level
    /// (10 log10 of the VA).
    fn objective_resolutions(&self) -> Vec<Resolution> {
        let db = self.model.loaded.problem.design.front_resolution_db;
        let mut resolutions = vec![Resolution::Absolute(db); 2];
        if self.effort_objective() {
            resolutions.push(Resolution::Decibel(db));
        }
        resolutions
    }
}
