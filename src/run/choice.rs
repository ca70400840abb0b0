//! Which designs of a search the report shows: the recommended ones by role, and the answer
//! of the first screen (the design to build, the runner-up of the other kind of actuator,
//! or, where nothing beats no control, the best candidate of each kind).

use crate::model::{DesignOutcome, Model};
use crate::optimise::{PointLabel, RunResult};
use crate::report::data::Role;

/// The first screen's designs, as evaluation indices.
#[derive(Debug, Default)]
pub(super) struct Answer {
    /// The design to build and how it was chosen; `None`: no control.
    pub recommended: Option<(usize, &'static str)>,
    /// The best design of the other kind of actuator.
    pub runner_up: Option<usize>,
    /// Without a recommendation: the best design of each kind of actuator.
    pub candidates: Vec<usize>,
}

impl Answer {
    /// Every index named: the recommended design, the runner-up, the candidates.
    pub fn indices(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self.recommended.map(|r| r.0).into_iter().collect();
        out.extend(self.runner_up);
        out.extend(self.candidates.iter().copied());
        out
    }
}

/// The recommended designs on the front by role: knee, lowest first and second headline
/// level, lowest effort.
pub(super) fn roles(result: &RunResult<DesignOutcome>) -> Vec<(Role, usize)> {
    let eval = |i: usize| &result.evaluations[i].1;
    let pick = |key: &dyn Fn(usize) -> f64| -> Option<usize> {
        result
            .front
            .iter()
            .copied()
            .min_by(|a, b| key(*a).total_cmp(&key(*b)))
    };
    let mut roles: Vec<(Role, usize)> = Vec::new();
    if let Some(k) = result.knee {
        roles.push((Role::Knee, k));
    }
    for (role, idx) in [
        (Role::LowestPeak, pick(&|i| eval(i).objectives[0])),
        (Role::LowestTotal, pick(&|i| eval(i).objectives[1])),
        (
            Role::LowestEffort,
            pick(&|i| {
                eval(i)
                    .details
                    .limits
                    .as_ref()
                    .map_or(f64::INFINITY, |l| l.reactive_power)
            }),
        ),
    ] {
        if let Some(i) = idx {
            roles.push((role, i));
        }
    }
    roles
}

/// The kind of actuator of an evaluation (`rail stacks`, `wheel patches`); `None` for no
/// control.
fn kind<'a>(model: &'a Model, result: &RunResult<DesignOutcome>, i: usize) -> Option<&'a str> {
    let a = result.evaluations[i].1.details.design.actuator?;
    model.actuators.get(a).map(|e| e.actuator.kind_name())
}

/// The answer of the first screen. The design to build is the front's knee (the best
/// compromise of every objective), else the front's lowest first headline level; the
/// runner-up is the best design of the other kind of actuator, on the front or not (lowest
/// first headline level among the feasible ones). With an empty front (nothing is quieter
/// than no control), the candidates are the best design of each kind: the most conditions
/// quenched, then the lowest first headline level, among the designs judged at every
/// condition (a design stopped once no better than no control has an incomplete count).
pub(super) fn answer(model: &Model, result: &RunResult<DesignOutcome>) -> Answer {
    let eval = |i: usize| &result.evaluations[i].1;
    let usable: Vec<usize> = (0..result.evaluations.len())
        .filter(|&i| {
            eval(i).is_ok()
                && matches!(result.labels[i], PointLabel::Front | PointLabel::Feasible)
                && kind(model, result, i).is_some()
        })
        .collect();
    let quenched = |i: usize| {
        eval(i)
            .details
            .robust
            .as_ref()
            .map_or(0, |r| r.quenched_count())
    };
    let complete = |i: usize| eval(i).details.robust.as_ref().is_none_or(|r| r.complete());
    let best_of = |k: &str, by_quench: bool| -> Option<usize> {
        usable
            .iter()
            .copied()
            .filter(|&i| kind(model, result, i) == Some(k) && complete(i))
            .min_by(|&a, &b| {
                let q = if by_quench {
                    quenched(b).cmp(&quenched(a))
                } else {
                    std::cmp::Ordering::Equal
                };
                q.then(eval(a).objectives[0].total_cmp(&eval(b).objectives[0]))
                    .then(a.cmp(&b))
            })
    };
    let mut kinds: Vec<&str> = usable
        .iter()
        .filter_map(|&i| kind(model, result, i))
        .collect();
    kinds.sort_unstable();
    kinds.dedup();

    // The knee's role comes first where there is one, else the lowest first level's.
    let recommended = roles(result).into_iter().find_map(|(role, i)| match role {
        Role::Knee => Some((
            i,
            "the knee of the front: the best compromise of the objectives",
        )),
        Role::LowestPeak => Some((i, "the front's lowest first headline level")),
        _ => None,
    });
    match recommended {
        Some((r, basis)) => {
            let own = kind(model, result, r);
            let runner_up = kinds
                .iter()
                .filter(|k| Some(**k) != own)
                .filter_map(|k| best_of(k, false))
                .min_by(|a, b| eval(*a).objectives[0].total_cmp(&eval(*b).objectives[0]));
            Answer {
                recommended: Some((r, basis)),
                runner_up,
                candidates: Vec::new(),
            }
        }
        None => Answer {
            recommended: None,
            runner_up: None,
            candidates: kinds.iter().filter_map(|k| best_of(k, true)).collect(),
        },
    }
}
