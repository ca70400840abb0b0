//! The studies of `run` besides the search: the sweeps through the recommended designs, the quench margins, the problem
//! summary and the warnings about the recommended designs.

use rayon::prelude::*;

use crate::interrupt::{Interrupt, Interrupted};
use crate::model::{DesignOutcome, DesignPoint, Model};
use crate::optimise::RunResult;
use crate::report::data::{
    InputRow, Quantity, ReportData, Role, Sweep, SweepThrough, Warning, WarningKind,
};
use crate::sensitivity::{Factor, FactorKind, QuenchMargin, SensitivityError};

use super::sweep_plan::{sweep_origins, sweep_values, SweepOrigin, SWEEP_POINTS};
use super::RunObserver;

/// One point of a sweep: the sweep's index in the plan and the design evaluated.
type SweepJob = (usize, DesignPoint);

/// One planned sweep: the design it goes through and its point, the swept parameter (f0 or
/// V0) and its values.
struct PlannedSweep {
    origin: SweepOrigin,
    point: DesignPoint,
    frequency: bool,
    values: Vec<f64>,
}

/// The paper's design (10 V, 10 kHz, each clamped into the problem's range), swept through
/// where the run evaluated no design worth it: one per catalogue entry.
fn paper_origins(model: &Model) -> Vec<SweepOrigin> {
    let d = &model.loaded.problem.design;
    model
        .actuators
        .iter()
        .map(|entry| {
            let name = entry.actuator.name();
            let amplitude = d.amplitude_range(name);
            let v0 = 10f64.clamp(amplitude[0], amplitude[1]);
            let f0 = 10_000f64.clamp(d.frequency_hz[0], d.frequency_hz[1]);
            SweepOrigin {
                design: format!("{name} at the paper's design, {v0} V, {f0} Hz"),
                reason: "nothing recommended or ranked".into(),
                actuator: name.to_string(),
                variables: vec![
                    Quantity {
                        name: "V0".into(),
                        value: v0,
                        unit: "V".into(),
                    },
                    Quantity {
                        name: "f0".into(),
                        value: f0,
                        unit: "Hz".into(),
                    },
                ],
            }
        })
        .collect()
}

/// The V0 and f0 sweeps through each design of [`sweep_origins`] (else the paper's design
/// on each catalogue entry), [`SWEEP_POINTS`] each over the actuator's own V0 range and
/// the problem's f0 range; [`Interrupted`] (and no sweep) once `interrupt` is requested.
pub(super) fn sweeps(
    model: &Model,
    data: &ReportData,
    interrupt: &Interrupt,
) -> Result<Vec<Sweep>, Interrupted> {
    let d = &model.loaded.problem.design;
    let mut origins = sweep_origins(data);
    if origins.is_empty() {
        origins = paper_origins(model);
    }
    let mut plan: Vec<PlannedSweep> = Vec::new();
    for origin in origins {
        let Some(a) = model
            .actuators
            .iter()
            .position(|e| e.actuator.name() == origin.actuator)
        else {
            continue;
        };
        let entry = &model.actuators[a].actuator;
        let amplitude = d.amplitude_range(entry.name());
        let vmax = amplitude[1].min(crate::actuator::limits::max_amplitude(entry, entry.bias()));
        let (Some(v0), Some(f0)) = (origin.variable("V0"), origin.variable("f0")) else {
            continue;
        };
        let point = DesignPoint {
            actuator: Some(a),
            amplitude: v0,
            frequency: f0,
            relative_bandwidth: origin.variable("band width"),
        };
        for frequency in [false, true] {
            let values = if frequency {
                sweep_values(d.frequency_hz, f0, SWEEP_POINTS)
            } else {
                sweep_values([amplitude[0], vmax], v0, SWEEP_POINTS)
            };
            plan.push(PlannedSweep {
                origin: origin.clone(),
                point,
                frequency,
                values,
            });
        }
    }
    let jobs: Vec<SweepJob> = plan
        .iter()
        .enumerate()
        .flat_map(|(i, s)| {
            s.values.iter().map(move |&v| {
                let point = if s.frequency {
                    DesignPoint {
                        frequency: v,
                        ..s.point
                    }
                } else {
                    DesignPoint {
                        amplitude: v,
                        ..s.point
                    }
                };
                (i, point)
            })
        })
        .collect();
    let outcomes: Vec<DesignOutcome> = jobs
        .par_iter()
        .map(|(_, point)| {
            // The safe point: between evaluations.
            (!interrupt.is_requested()).then(|| model.evaluate(point))
        })
        .collect::<Option<_>>()
        .ok_or(Interrupted)?;
    let level = |o: &DesignOutcome, total: bool| {
        let level = if total {
            o.second_level()
        } else {
            o.first_level()
        };
        level.unwrap_or(f64::NAN)
    };
    Ok(plan
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let picked: Vec<&DesignOutcome> = jobs
                .iter()
                .zip(&outcomes)
                .filter(|(j, _)| j.0 == i)
                .map(|(_, o)| o)
                .collect();
            let (parameter, unit, value, other) = if s.frequency {
                (
                    "f0",
                    "Hz",
                    s.point.frequency,
                    format!("V0 = {:.3} V", s.point.amplitude),
                )
            } else {
                (
                    "V0",
                    "V",
                    s.point.amplitude,
                    format!("f0 = {:.0} Hz", s.point.frequency),
                )
            };
            Sweep {
                title: format!("{parameter} through {} at {other}", s.origin.design),
                parameter: parameter.into(),
                unit: unit.into(),
                values: s.values.clone(),
                peak_spl_db: picked.iter().map(|o| level(o, false)).collect(),
                total_spl_db: picked.iter().map(|o| level(o, true)).collect(),
                log_axis: s.values.first().is_some_and(|v| *v > 0.0),
                through: Some(SweepThrough {
                    design: s.origin.design.clone(),
                    reason: s.origin.reason.clone(),
                    value,
                }),
            }
        })
        .collect())
}

/// The problem summary table: the resolved inputs and what the model built from them.
pub(super) fn inputs(model: &Model) -> Vec<InputRow> {
    let p = &model.loaded.problem;
    let c = &model.contact;
    let row = |key: &str, value: String, unit: &str, source: &str| InputRow {
        key: key.into(),
        value,
        unit: unit.into(),
        source: source.into(),
    };
    vec![
        row(
            "operating.speed_kmh",
            format!("{}", p.operating.speed_kmh),
            "km/h",
            "problem file",
        ),
        row(
            "operating.normal_force",
            format!("{}", p.operating.normal_force),
            "N",
            "problem file",
        ),
        row(
            "operating.lateral_creepage",
            format!("{}", p.operating.lateral_creepage),
            "-",
            "problem file",
        ),
        row(
            "contact a x b",
            format!("{:.2} x {:.2}", c.patch.a * 1e3, c.patch.b * 1e3),
            "mm",
            "Hertz (built)",
        ),
        row(
            "contact k_H",
            format!("{:.3e}", c.patch.stiffness),
            "N/m",
            "Hertz (built)",
        ),
        row(
            "contact mu_stat",
            format!("{:.3}", c.mu_static),
            "-",
            "Eq 13 (built)",
        ),
        row(
            "wheel modes",
            format!("{}", model.wheel.modes.len()),
            "-",
            "built-in FE or import",
        ),
        row(
            "track terms (lateral, vertical)",
            format!(
                "{}, {}",
                model.track.lateral.terms.len(),
                model.track.vertical.terms.len()
            ),
            "-",
            "passive fit",
        ),
        row(
            "simulation.sample_rate_hz",
            format!("{}", p.simulation.sample_rate_hz),
            "Hz",
            "problem file",
        ),
        row(
            "radiation.band_hz",
            format!("{:?}", p.radiation.band_hz),
            "Hz",
            "problem file",
        ),
    ]
}

/// A warning for every recommended design that is not quieter than no control in the
/// objective it is recommended for: the search found nothing better there, and the report
/// must not read as if it had.
pub(super) fn louder_than_no_control(data: &ReportData) -> Vec<Warning> {
    // A robust design is compared with no control judged the same way.
    let base = match (&data.robust_baseline, &data.baseline) {
        (Some(r), _) => (r.peak_spl_db, r.total_spl_db),
        (None, Some(b)) => (b.peak_spl_db, b.total_spl_db),
        (None, None) => return Vec::new(),
    };
    data.recommended_designs()
        .into_iter()
        .filter_map(|(role, d)| {
            let (level, reference, what) = match role {
                Role::LowestTotal => (d.total_spl_db, base.1, "total"),
                _ => (d.peak_spl_db, base.0, "peak"),
            };
            (level >= reference).then(|| Warning {
                kind: WarningKind::NoGain,
                message: format!(
                    "{} ({}) is not quieter than no control: {what} SPL {level:.1} dB against \
                     {reference:.1} dB without control",
                    d.name,
                    role.title()
                ),
            })
        })
        .collect()
}

/// Points of the quench-margin scan of each input.
const MARGIN_POINTS: usize = 9;

/// Designs of the quench ranking whose margins are scanned when nothing is recommended.
pub(super) const MARGIN_RANKED: usize = 3;

/// The quench margins of `designs` along the wheel's frequency shift and the speed: over
/// the problem's `[robust.uncertain]` ranges where it gives them, else over the sensitivity
/// study's default ranges. [`SensitivityError::Interrupted`] once `interrupt` is requested.
pub(super) fn quench_margins(
    model: &Model,
    designs: &[(String, DesignPoint)],
    observer: &dyn RunObserver,
    interrupt: &Interrupt,
) -> Result<Vec<QuenchMargin>, SensitivityError> {
    let uncertain = model.loaded.problem.robust.uncertain.as_ref();
    let factors: Vec<(FactorKind, f64, f64)> =
        [FactorKind::WheelFrequencyShift, FactorKind::SpeedKmh]
            .into_iter()
            .map(|kind| {
                let given = uncertain
                    .and_then(|u| u.ranges().into_iter().find(|r| r.key == kind.key()))
                    .map(|r| (r.min, r.max));
                let (low, high) = given.unwrap_or_else(|| {
                    let f = Factor::with_default_range(kind, model);
                    (f.low, f.high)
                });
                (kind, low, high)
            })
            .collect();
    observer.message(&format!(
        "quench margins of {} design(s) along {} input(s)...",
        designs.len(),
        factors.len()
    ));
    crate::sensitivity::quench_margins_interruptible(
        model,
        designs,
        &factors,
        MARGIN_POINTS,
        interrupt,
    )
}

/// How many designs of a robust search were judged at the first conditions only
/// (`[robust] stop_once_no_better`), in words; `None` when every design was judged at every
/// condition.
pub(super) fn judged_in_part(result: &RunResult<DesignOutcome>) -> Option<String> {
    let partial: Vec<&crate::model::RobustFigures> = result
        .evaluations
        .iter()
        .filter_map(|(_, e)| e.details.robust.as_ref().filter(|r| !r.complete()))
        .collect();
    let first = partial.first()?;
    Some(format!(
        "{} of the {} designs evaluated were judged at {} of the {} conditions only \
         ([robust] stop_once_no_better): already no better than no control there and quenching \
         neither, they could not become quieter than it at the others. Their levels are lower bounds of their worst \
         case, and the ranking by conditions quenched leaves them out.",
        partial.len(),
        result.evaluations.len(),
        first.conditions.len(),
        first.condition_count()
    ))
}

/// What the model leaves out or fixes by choice, for the first screen: the choices this
/// problem makes (each stated in its file), the values it marks as calibrated, and what the
/// model never includes (`docs/MODEL.md`).
pub(super) fn limitations(model: &Model) -> Vec<String> {
    use crate::problem::contact::MemoryTime;
    use crate::track::ContactPosition;
    let p = &model.loaded.problem;
    let mut out = Vec::new();
    let lowest = p.wheel.lowest_nodal_diameters;
    if let Some(axle) = p.wheel.axle.as_ref().filter(|_| lowest < 2) {
        out.push(format!(
            "The n = 0, 1 modes are the wheelset's (wheel.axle): the outer wheel's contact \
             only, the axle's torsion{} left out, each harmonic damped as Eq 1 gives.",
            if axle.keep_rigid_body_modes {
                ""
            } else {
                " and the wheelset's rigid-body motion"
            }
        ));
    }
    if lowest > 0 {
        out.push(format!(
            "Wheel modes with fewer than {lowest} nodal diameters are left out \
             (wheel.lowest_nodal_diameters): on the fixed hub the n = 0, 1 modes are not the \
             wheelset's, and the wheelset (axle, second wheel) is not modelled."
        ));
    }
    if let Some(memory) = p.contact.friction.memory_time {
        let lag = match memory {
            MemoryTime::Seconds(tau) => format!("{:.2} ms", tau * 1e3),
            MemoryTime::Rule(_) => format!(
                "the contact transit time 2a/V = {:.2} ms",
                model.contact.friction_memory.unwrap_or(f64::NAN) * 1e3
            ),
        };
        out.push(format!(
            "The falling friction follows the slip speed with a lag of {lag} \
             (contact.friction.memory_time), standing in for the contact's tangential \
             compliance and transient rolling, which the model does not include."
        ));
    }
    out.push(match p.track.contact_position {
        ContactPosition::AboveSleeper => "The contact stays above a sleeper \
             (track.contact_position): the wheel rolling over the sleeper bays is not \
             modelled."
            .to_string(),
        ContactPosition::Midspan => "The contact stays at mid-span (track.contact_position): \
             the wheel rolling over the sleeper bays is not modelled."
            .to_string(),
        ContactPosition::BayAverage => "The rail's receptance is averaged over the sleeper bay \
             (track.contact_position): the wheel rolling over the sleepers is taken as \
             quasi-static; the parametric excitation at the sleeper-passing frequency is not \
             modelled."
            .to_string(),
    });
    for c in crate::problem::calibration::calibrated_values(&model.loaded.source.text) {
        out.push(format!(
            "Calibrated in the problem file: {} = {} (line {}: {}).",
            c.key, c.value, c.line, c.note
        ));
    }
    if p.track.contact_offset == 0.0 && p.contact.contact_angle_deg == 0.0 {
        out.push(
            "Lateral dynamics only: the rail's vertical-lateral cross receptance and the \
             contact angle (mode coupling) are not modelled."
                .to_string(),
        );
    } else {
        out.push(format!(
            "Vertical-lateral coupling at the contact: {:.1} mm from the rail head's \
             centreline (track.contact_offset), the normal tilted {:.2} deg \
             (contact.contact_angle_deg); spin creepage, warping torsion and the rail's cross \
             radiation are not modelled.",
            p.track.contact_offset * 1e3,
            p.contact.contact_angle_deg
        ));
    }
    if p.listener.pass_by() {
        out.push(
            "The squeal is taken as steady along the curve: the pass-by moves the \
             microphone, not the squeal."
                .to_string(),
        );
    }
    out
}
