//! The studies of `run` besides the search: the sweeps, the quench margins, the problem
//! summary and the warnings about the recommended designs.

use rayon::prelude::*;

use dither_opt::interrupt::{Interrupt, Interrupted};
use dither_opt::model::{DesignOutcome, DesignPoint, Model};
use dither_opt::report::data::{InputRow, ReportData, Role, Sweep, Warning, WarningKind};

use crate::cli::{failure, CliError};

/// One point of a sweep: catalogue index, kind (0: V0, 1: f0), V0 (V), f0 (Hz).
type SweepJob = (usize, usize, f64, f64);

/// The V0 and f0 sweeps of each catalogue entry around the paper's design (10 V, 10 kHz);
/// [`Interrupted`] (and no sweep) once `interrupt` is requested.
pub(super) fn sweeps(model: &Model, interrupt: &Interrupt) -> Result<Vec<Sweep>, Interrupted> {
    let d = &model.loaded.problem.design;
    let lerp = |r: [f64; 2], i: usize| r[0] + (r[1] - r[0]) * i as f64 / 4.0;
    // (catalogue index, sweep kind 0 = V0 / 1 = f0, V0, f0)
    let mut jobs: Vec<SweepJob> = Vec::new();
    for (a, entry) in model.actuators.iter().enumerate() {
        let amplitude = d.amplitude_range(entry.actuator.name());
        let vmax = amplitude[1].min(dither_opt::actuator::limits::max_amplitude(
            &entry.actuator,
            entry.actuator.bias(),
        ));
        for i in 0..5 {
            jobs.push((
                a,
                0,
                lerp([amplitude[0], vmax], i),
                10_000f64.clamp(d.frequency_hz[0], d.frequency_hz[1]),
            ));
            jobs.push((
                a,
                1,
                10f64.clamp(amplitude[0], vmax),
                lerp(d.frequency_hz, i),
            ));
        }
    }
    let outcomes: Vec<DesignOutcome> = jobs
        .par_iter()
        .map(|&(a, _, v, f)| {
            // The safe point: between evaluations.
            (!interrupt.is_requested()).then(|| {
                model.evaluate(&DesignPoint {
                    actuator: Some(a),
                    amplitude: v,
                    frequency: f,
                    relative_bandwidth: None,
                })
            })
        })
        .collect::<Option<_>>()
        .ok_or(Interrupted)?;
    let mut out = Vec::new();
    for (a, entry) in model.actuators.iter().enumerate() {
        for kind in 0..2 {
            let picked: Vec<(&SweepJob, &DesignOutcome)> = jobs
                .iter()
                .zip(&outcomes)
                .filter(|(j, _)| j.0 == a && j.1 == kind)
                .collect();
            let level = |o: &DesignOutcome, total: bool| {
                let level = if total {
                    o.second_level()
                } else {
                    o.first_level()
                };
                level.unwrap_or(f64::NAN)
            };
            out.push(Sweep {
                title: format!(
                    "{}: {}",
                    entry.actuator.name(),
                    if kind == 0 {
                        "voltage amplitude at f0 = 10 kHz"
                    } else {
                        "dither frequency at V0 = 10 V"
                    }
                ),
                parameter: if kind == 0 { "V0".into() } else { "f0".into() },
                unit: if kind == 0 { "V".into() } else { "Hz".into() },
                values: picked
                    .iter()
                    .map(|(j, _)| if kind == 0 { j.2 } else { j.3 })
                    .collect(),
                peak_spl_db: picked.iter().map(|(_, o)| level(o, false)).collect(),
                total_spl_db: picked.iter().map(|(_, o)| level(o, true)).collect(),
                log_axis: false,
            });
        }
    }
    Ok(out)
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
            format!("{:.3e}", c.normal.stiffness),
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
/// study's default ranges. [`CliError::Interrupted`] once `interrupt` is requested.
pub(super) fn quench_margins(
    model: &Model,
    designs: &[(String, DesignPoint)],
    quiet: bool,
    interrupt: &Interrupt,
) -> Result<Vec<dither_opt::sensitivity::QuenchMargin>, CliError> {
    use dither_opt::sensitivity::{Factor, FactorKind};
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
    if !quiet {
        eprintln!(
            "quench margins of {} design(s) along {} input(s)...",
            designs.len(),
            factors.len()
        );
    }
    dither_opt::sensitivity::quench_margins_interruptible(
        model,
        designs,
        &factors,
        MARGIN_POINTS,
        interrupt,
    )
    .map_err(|e| match e {
        dither_opt::sensitivity::SensitivityError::Interrupted => {
            CliError::Interrupted("margins".into())
        }
        other => failure(other),
    })
}

/// What the model leaves out or fixes by choice, for the first screen: the choices this
/// problem makes (each stated in its file), the values it marks as calibrated, and what the
/// model never includes (`docs/MODEL.md`).
pub(super) fn limitations(model: &Model) -> Vec<String> {
    use dither_opt::problem::contact::MemoryTime;
    use dither_opt::track::ContactPosition;
    let p = &model.loaded.problem;
    let mut out = Vec::new();
    let lowest = p.wheel.lowest_nodal_diameters;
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
    });
    for c in dither_opt::problem::calibration::calibrated_values(&model.loaded.source.text) {
        out.push(format!(
            "Calibrated in the problem file: {} = {} (line {}: {}).",
            c.key, c.value, c.line, c.note
        ));
    }
    out.push(
        "Lateral dynamics only: the rail's vertical-lateral cross receptance and the contact \
         angle (mode coupling) are not modelled."
            .to_string(),
    );
    if p.listener.pass_by() {
        out.push(
            "The squeal is taken as steady along the curve: the pass-by moves the \
             microphone, not the squeal."
                .to_string(),
        );
    }
    out
}
