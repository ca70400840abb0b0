//! Running the one-at-a-time study: the varied models, the evaluations in parallel (collected
//! in job order, so the result does not depend on the thread count) and the flips.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::factors::{Factor, Side};
use super::{SensitivityError, Settings};
use crate::interrupt::Interrupt;
use crate::model::{DesignOutcome, DesignPoint, Model};

/// A design the study evaluates (the baseline is always subject 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Name (`baseline`, or the design's name in the run).
    pub label: String,
    /// The design.
    pub design: DesignPoint,
}

impl Subject {
    /// The no-control baseline.
    pub fn baseline() -> Subject {
        Subject {
            label: "baseline".into(),
            design: DesignPoint::BASELINE,
        }
    }
}

/// An objective of the design problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Peak SPL (narrow-band maximum), dB re 20 µPa.
    PeakSpl,
    /// Total SPL in the analysis band, weighted as `radiation.weighting`, dB re 20 µPa.
    TotalSpl,
}

impl Objective {
    /// Human-readable name.
    pub fn title(self) -> &'static str {
        match self {
            Objective::PeakSpl => "peak SPL",
            Objective::TotalSpl => "total SPL",
        }
    }

    /// This objective of an outcome (`None` if the run was not physical).
    pub fn of(self, outcome: &Outcome) -> Option<f64> {
        match self {
            Objective::PeakSpl => outcome.peak_spl_db,
            Objective::TotalSpl => outcome.total_spl_db,
        }
    }
}

/// The design recommended for an objective: a subject index (never the baseline).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Recommended {
    /// The objective.
    pub objective: Objective,
    /// Index into [`SensitivityStudy::subjects`].
    pub subject: usize,
}

/// What one evaluation gave, compact. Levels are `None` when the run was not physical.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The first headline level (`[listener] headline`: pass-by L_pAFmax by default, or
    /// the fixed receiver's peak SPL), dB re 20 µPa.
    pub peak_spl_db: Option<f64>,
    /// The second headline level (pass-by L_pAeq,Tp, or the fixed receiver's total SPL in
    /// `radiation.weighting`), dB re 20 µPa.
    pub total_spl_db: Option<f64>,
    /// Frequency of the peak at the fixed receiver, Hz.
    pub frequency_hz: Option<f64>,
    /// Whether it squeals: for no control, whether the peak stands out as squeal (the
    /// detector, `radiation.squeal_prominence_db`); for a design, the quench criterion as
    /// well: the detector, and the squeal's own peak within that margin of no control's at
    /// the same input value ([`crate::model::DesignOutcome::squeals_against`]).
    pub squeal: Option<bool>,
    /// Physical and within every actuator limit.
    pub feasible: bool,
    /// How the run ended.
    pub state: String,
}

/// The outcomes of each input value (chunks of `subjects` outcomes, no control first) with a
/// design's `squeal` as the quench criterion judges it: the squeal detector, and the squeal's
/// own peak (the second of each pair) no more than `margin_db` below no control's at the
/// same input value ([`crate::model::DesignOutcome::squeals_against`]). No control keeps the
/// detector's verdict.
fn judged_against_no_control(
    outcomes: Vec<(Outcome, Option<f64>)>,
    subjects: usize,
    margin_db: f64,
) -> Vec<Outcome> {
    let mut out = Vec::with_capacity(outcomes.len());
    for chunk in outcomes.chunks(subjects.max(1)) {
        let no_control = chunk.first().and_then(|(_, peak)| *peak);
        for (s, (outcome, own)) in chunk.iter().enumerate() {
            let mut outcome = outcome.clone();
            if s > 0 {
                outcome.squeal = match (outcome.squeal, own, no_control) {
                    (Some(detected), Some(own), Some(base)) => {
                        Some(detected && *own > base - margin_db)
                    }
                    _ => None,
                };
            }
            out.push(outcome);
        }
    }
    out
}

impl Outcome {
    /// The compact outcome of a full evaluation.
    pub fn of(_model: &Model, outcome: &DesignOutcome) -> Outcome {
        let m = outcome
            .metrics
            .as_ref()
            .filter(|_| outcome.state.is_physical());
        let headline = outcome.headline.filter(|_| outcome.state.is_physical());
        Outcome {
            peak_spl_db: headline.map(|h| h[0]),
            total_spl_db: headline.map(|h| h[1]),
            frequency_hz: m.map(|m| m.peak_frequency_hz),
            squeal: m.map(|m| m.squeal),
            feasible: outcome.feasible(),
            state: outcome.state.describe(),
        }
    }
}

/// One factor at its low and its high value: the outcome of every subject.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorRow {
    /// The factor.
    pub factor: Factor,
    /// Outcomes at the low value, one per subject.
    pub low: Vec<Outcome>,
    /// Outcomes at the high value, one per subject.
    pub high: Vec<Outcome>,
}

impl FactorRow {
    /// The outcomes of a side.
    pub fn side(&self, side: Side) -> &[Outcome] {
        match side {
            Side::Low => &self.low,
            Side::High => &self.high,
        }
    }
}

/// A recommendation that does not hold at a factor's low or high value: another design
/// beats the recommended one there by more than [`Settings::flip_tolerance_db`], or the
/// recommended one is infeasible there while another is feasible, or (`no_control_wins`) the
/// recommended design, no louder than no control at nominal, is louder than no control
/// there by more than the tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Flip {
    /// Factor key.
    pub factor: String,
    /// Which side.
    pub side: Side,
    /// The factor's value there.
    pub value: f64,
    /// The objective.
    pub objective: Objective,
    /// The recommended subject's label.
    pub recommended: String,
    /// The subject that is best there.
    pub winner: String,
    /// By how much the winner is better, dB (`None`: the recommended one is infeasible there).
    pub margin_db: Option<f64>,
    /// The winner is no control (the design makes it worse there).
    pub no_control_wins: bool,
}

impl Flip {
    /// One line for the report.
    pub fn message(&self, unit: &str) -> String {
        let by = match self.margin_db {
            Some(m) if self.no_control_wins => format!("is {m:.1} dB louder than no control"),
            Some(m) => format!("is beaten by {} by {m:.1} dB", self.winner),
            None => format!("is infeasible; {} is best", self.winner),
        };
        let value = if unit.is_empty() {
            format!("{}", self.value)
        } else {
            format!("{} {unit}", self.value)
        };
        format!(
            "recommendation flips: at {} = {value} ({}), {}, recommended for {}, {by}",
            self.factor,
            self.side.name(),
            self.recommended,
            self.objective.title(),
        )
    }
}

/// The one-at-a-time study: for each factor, each subject at the low and the high value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityStudy {
    /// The subjects: the baseline first, then the designs.
    pub subjects: Vec<Subject>,
    /// Outcome of each subject at the nominal inputs.
    pub nominal: Vec<Outcome>,
    /// One row per factor, in [`Settings::factors`] order.
    pub rows: Vec<FactorRow>,
    /// The design recommended for each objective (checked for flips).
    pub recommended: Vec<Recommended>,
    /// The recommendations that flip.
    pub flips: Vec<Flip>,
    /// Tolerance of the flip check, dB.
    pub flip_tolerance_db: f64,
    /// Evaluations done (subjects x (1 + 2 factors)).
    pub evaluations: usize,
}

/// The number of evaluations a study of these subjects costs (the baseline counted once,
/// whether given or added).
pub fn evaluation_count(settings: &Settings, subjects: &[Subject]) -> usize {
    let n = subjects.len() + usize::from(!starts_with_baseline(subjects));
    n * (1 + 2 * settings.factors.len())
}

fn starts_with_baseline(subjects: &[Subject]) -> bool {
    subjects
        .first()
        .is_some_and(|s| s.design == DesignPoint::BASELINE)
}

/// The design recommended for each objective among the design subjects: the lowest
/// feasible value at the nominal inputs (ties: the first).
pub fn best_at_nominal(subjects: &[Subject], nominal: &[Outcome]) -> Vec<Recommended> {
    [Objective::PeakSpl, Objective::TotalSpl]
        .into_iter()
        .filter_map(|objective| {
            best(subjects, nominal, objective)
                .map(|(subject, _)| Recommended { objective, subject })
        })
        .collect()
}

/// The best feasible design subject for an objective, with its value.
fn best(subjects: &[Subject], outcomes: &[Outcome], objective: Objective) -> Option<(usize, f64)> {
    subjects
        .iter()
        .zip(outcomes)
        .enumerate()
        .filter(|(_, (s, o))| s.design.actuator.is_some() && o.feasible)
        .filter_map(|(i, (_, o))| objective.of(o).map(|v| (i, v)))
        .fold(None, |acc: Option<(usize, f64)>, (i, v)| match acc {
            Some((_, b)) if b <= v => acc,
            _ => Some((i, v)),
        })
}

/// Runs the study on the rayon pool in use: `subjects[0]` should be the baseline (it is
/// added if missing); `recommended` names the design kept for each objective (empty: the
/// best at nominal, [`best_at_nominal`]). `on_evaluation` is called after each evaluation
/// (for a progress bar). Deterministic and independent of the thread count.
pub fn run(
    model: &Model,
    settings: &Settings,
    subjects: &[Subject],
    recommended: &[Recommended],
    on_evaluation: &(dyn Fn() + Sync),
) -> Result<SensitivityStudy, SensitivityError> {
    run_interruptible(
        model,
        settings,
        subjects,
        recommended,
        on_evaluation,
        &Interrupt::new(),
    )
}

/// [`run`], stopping between evaluations once `interrupt` is requested: then
/// [`SensitivityError::Interrupted`], and the evaluations made are dropped.
pub fn run_interruptible(
    model: &Model,
    settings: &Settings,
    subjects: &[Subject],
    recommended: &[Recommended],
    on_evaluation: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Result<SensitivityStudy, SensitivityError> {
    settings.validate()?;
    let mut subjects = subjects.to_vec();
    if !starts_with_baseline(&subjects) {
        subjects.insert(0, Subject::baseline());
    }
    let factors: Vec<Factor> = settings
        .factors
        .iter()
        .map(|&kind| Factor::with_default_range(kind, model))
        .collect();
    // Variant 0 is the model itself (the nominal row is the plain evaluation), then each
    // factor's low and high value.
    let mut variants: Vec<Model> = Vec::with_capacity(1 + 2 * factors.len());
    for f in &factors {
        for side in Side::BOTH {
            variants.push(f.kind.varied(model, f.value(side))?);
        }
    }
    let n = subjects.len();
    let jobs: Vec<(usize, usize)> = (0..=variants.len())
        .flat_map(|v| (0..n).map(move |s| (v, s)))
        .collect();
    let outcomes: Vec<(Outcome, Option<f64>)> = jobs
        .par_iter()
        .map(|&(v, s)| {
            if interrupt.is_requested() {
                return Err(SensitivityError::Interrupted);
            }
            let m = if v == 0 { model } else { &variants[v - 1] };
            let full = m.evaluate(&subjects[s].design);
            on_evaluation();
            Ok((Outcome::of(m, &full), full.squeal_peak_db()))
        })
        .collect::<Result<_, _>>()?;
    let outcomes = judged_against_no_control(outcomes, n, model.metrics.squeal_prominence_db);
    let mut chunks = outcomes.chunks(n).map(<[Outcome]>::to_vec);
    let nominal = chunks.next().unwrap_or_default();
    let rows: Vec<FactorRow> = factors
        .into_iter()
        .map(|factor| FactorRow {
            factor,
            low: chunks.next().unwrap_or_default(),
            high: chunks.next().unwrap_or_default(),
        })
        .collect();
    let recommended = if recommended.is_empty() {
        best_at_nominal(&subjects, &nominal)
    } else {
        recommended.to_vec()
    };
    let flips = flips(
        &subjects,
        &nominal,
        &rows,
        &recommended,
        settings.flip_tolerance_db,
    );
    Ok(SensitivityStudy {
        subjects,
        nominal,
        rows,
        recommended,
        flips,
        flip_tolerance_db: settings.flip_tolerance_db,
        evaluations: jobs.len(),
    })
}

/// The recommendations that do not hold at some factor's low or high value (see [`Flip`]);
/// subject 0 is the baseline.
pub fn flips(
    subjects: &[Subject],
    nominal: &[Outcome],
    rows: &[FactorRow],
    recommended: &[Recommended],
    tolerance_db: f64,
) -> Vec<Flip> {
    let value = |outcomes: &[Outcome], i: usize, objective: Objective| {
        outcomes
            .get(i)
            .filter(|o| i == 0 || o.feasible)
            .and_then(|o| objective.of(o))
    };
    let mut out = Vec::new();
    for row in rows {
        for side in Side::BOTH {
            let outcomes = row.side(side);
            for r in recommended {
                let flip = |winner: usize, margin_db: Option<f64>| Flip {
                    factor: row.factor.key.clone(),
                    side,
                    value: row.factor.value(side),
                    objective: r.objective,
                    recommended: subjects[r.subject].label.clone(),
                    winner: subjects[winner].label.clone(),
                    margin_db,
                    no_control_wins: winner == 0,
                };
                let quieter_at_nominal = match (
                    value(nominal, r.subject, r.objective),
                    value(nominal, 0, r.objective),
                ) {
                    (Some(d), Some(b)) => d <= b + tolerance_db,
                    _ => false,
                };
                if let (true, Some(d), Some(b)) = (
                    quieter_at_nominal,
                    value(outcomes, r.subject, r.objective),
                    value(outcomes, 0, r.objective),
                ) {
                    if d > b + tolerance_db {
                        out.push(flip(0, Some(d - b)));
                    }
                }
                let Some((winner, best_value)) = best(subjects, outcomes, r.objective) else {
                    continue;
                };
                if winner == r.subject {
                    continue;
                }
                let margin = value(outcomes, r.subject, r.objective).map(|m| m - best_value);
                if margin.is_none_or(|m| m > tolerance_db) {
                    out.push(flip(winner, margin));
                }
            }
        }
    }
    out
}

impl SensitivityStudy {
    /// Every flag in words: the flips, the subjects that become infeasible or non-physical,
    /// and the factor values at which the baseline no longer squeals.
    pub fn flags(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .flips
            .iter()
            .map(|f| {
                let unit = self
                    .rows
                    .iter()
                    .find(|r| r.factor.key == f.factor)
                    .map_or("", |r| r.factor.unit.as_str());
                f.message(unit)
            })
            .collect();
        for row in &self.rows {
            for side in Side::BOTH {
                let at = format!(
                    "{} = {} {}",
                    row.factor.key,
                    row.factor.value(side),
                    row.factor.unit
                );
                for (i, o) in row.side(side).iter().enumerate() {
                    let nominal_ok = self.nominal.get(i).is_some_and(|n| n.feasible);
                    let label = &self.subjects[i].label;
                    if i == 0 {
                        if o.squeal == Some(false) && self.nominal[0].squeal == Some(true) {
                            out.push(format!("no squeal without control at {}", at.trim_end()));
                        }
                    } else if nominal_ok && !o.feasible {
                        out.push(format!(
                            "{label} is infeasible at {} ({})",
                            at.trim_end(),
                            o.state
                        ));
                    }
                }
            }
        }
        out
    }

    /// Index of a subject by label.
    pub fn subject(&self, label: &str) -> Option<usize> {
        self.subjects.iter().position(|s| s.label == label)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(squeal: bool) -> Outcome {
        Outcome {
            peak_spl_db: Some(80.0),
            total_spl_db: Some(79.0),
            frequency_hz: Some(350.0),
            squeal: Some(squeal),
            feasible: true,
            state: "completed".into(),
        }
    }

    #[test]
    fn a_design_squeals_only_within_the_margin_of_no_control() {
        // One input value, three subjects: no control (squeal peak 60 dB), a design whose
        // residual tone is prominent but 45 dB down (quenched), and one 5 dB down (squeals).
        let outcomes = vec![
            (outcome(true), Some(60.0)),
            (outcome(true), Some(15.0)),
            (outcome(true), Some(55.0)),
        ];
        let judged = judged_against_no_control(outcomes, 3, 20.0);
        let squeal: Vec<Option<bool>> = judged.iter().map(|o| o.squeal).collect();
        assert_eq!(squeal, [Some(true), Some(false), Some(true)]);
    }
}
