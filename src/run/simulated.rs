//! The designs a run re-simulates for the report, and what the report takes from them and
//! from the optimiser result: spectra, histories, summaries, as the report's plain data.

use crate::metrics::{AcousticMetrics, SpectrumAnalyzer};
use crate::model::{DesignOutcome, DesignPoint, Model};
use crate::optimise::{Evaluation, PointLabel, RunResult};
use crate::sim::stability::StabilityReport;
use crate::sim::SimOutput;

use crate::report::data::{
    BandLevel, Convergence, DesignSummary, Eigenvalue, HardwareFigures, LimitKind, LimitMargin,
    ModeId, ParetoPoint, PressureSignal, Quantity, QuenchRank, SpectrumSeries, SquealPrediction,
    TimeHistory,
};

/// Largest number of points of a stored spectrum or time history.
const MAX_POINTS: usize = 4000;

/// A design re-simulated for the report, with its records.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// Label (`baseline` for no control).
    pub label: String,
    /// The run.
    pub output: SimOutput,
    /// Pressure at the receiver over the analysis window once the whole wheel face is heard
    /// (the start-up of the retarded-time sum left out: [`Model::run`]), Pa.
    pub pressure: Vec<f64>,
    /// The outcome.
    pub outcome: DesignOutcome,
}

impl Simulated {
    /// Runs a design of the model and keeps its records under a label.
    pub fn of(model: &Model, label: &str, design: &crate::model::DesignPoint) -> Self {
        let (output, pressure, outcome) = model.run(design);
        Self {
            label: label.to_string(),
            output,
            pressure,
            outcome,
        }
    }
}

/// Keeps every `step`-th sample so that at most `MAX_POINTS` remain.
fn thin(values: &[f64]) -> Vec<f64> {
    let step = values.len().div_ceil(MAX_POINTS).max(1);
    values.iter().step_by(step).copied().collect()
}

/// The narrow-band and one-third-octave spectrum of a design's pressure, thinned to the
/// analysis band.
pub fn spectrum_series(model: &Model, sim: &Simulated) -> Option<SpectrumSeries> {
    let metrics = sim.outcome.metrics.as_ref()?;
    let mut analyzer = SpectrumAnalyzer::new();
    let spectrum = analyzer
        .spectrum(&sim.pressure, sim.output.sample_rate, model.metrics.window)
        .ok()?;
    let bins = spectrum.bins_in(model.metrics.band_hz[0], model.metrics.band_hz[1]);
    let step = bins.len().div_ceil(MAX_POINTS).max(1);
    let levels = spectrum.levels_db();
    // Keep the loudest bin of each group so that tones survive the thinning.
    let (mut f, mut l) = (Vec::new(), Vec::new());
    let idx: Vec<usize> = bins.collect();
    for chunk in idx.chunks(step) {
        if let Some(&k) = chunk
            .iter()
            .max_by(|a, b| levels[**a].total_cmp(&levels[**b]))
        {
            f.push(spectrum.frequency(k));
            l.push(levels[k]);
        }
    }
    let tone_bands_hz = model
        .dither_band(&model.driven(&sim.outcome.design))
        .map(|d| d.bands_in(model.metrics.band_hz, spectrum.line_guard_hz()))
        .unwrap_or_default();
    Some(SpectrumSeries {
        label: sim.label.clone(),
        frequency_hz: f,
        spl_db: l,
        third_octave: thirds(metrics),
        tone_bands_hz,
    })
}

/// What the spectra of [`spectrum_series`] are: the fixed receiver's pressure, unweighted,
/// the dither tone included (for [`crate::report::data::ReportData::spectrum_receiver`]).
pub fn spectrum_receiver(model: &Model) -> String {
    let r = &model.loaded.problem.radiation;
    format!(
        "fixed receiver {} m from the track centre line, {} m above the rail head, {} m \
         along the track from the wheel; unweighted; dither tone included",
        r.lateral_distance, r.receiver_height, r.along_track_offset
    )
}

fn thirds(m: &AcousticMetrics) -> Vec<BandLevel> {
    m.thirds
        .iter()
        .map(|&(centre_hz, spl_db)| BandLevel { centre_hz, spl_db })
        .collect()
}

/// Time histories at the contact over the analysis window, thinned to at most 4000 points.
pub fn time_history(sim: &Simulated) -> TimeHistory {
    let h = &sim.output.window;
    TimeHistory {
        label: sim.label.clone(),
        time_s: thin(&h.time),
        lateral_velocity_m_per_s: thin(&h.wheel_lateral_velocity),
        lateral_creepage: thin(&h.creepage),
        lateral_force_n: thin(&h.lateral_force),
    }
}

/// The pressure for the WAV files.
pub fn pressure_signal(sim: &Simulated) -> PressureSignal {
    PressureSignal {
        label: sim.label.clone(),
        sample_rate_hz: sim.output.sample_rate,
        pressure_pa: sim.pressure.clone(),
        passby_time_s: sim
            .outcome
            .listener
            .as_ref()
            .map(|l| l.passby.passby_time_s),
    }
}

/// The squeal prediction without control.
pub fn squeal_prediction(
    model: &Model,
    sim: &Simulated,
    stability: &StabilityReport,
) -> Option<SquealPrediction> {
    let m = sim.outcome.metrics.as_ref()?;
    let unstable = stability
        .unstable()
        .map(|e| Eigenvalue {
            mode: e
                .wheel_mode
                .and_then(|i| model.wheel.modes.get(i))
                .map(|w| ModeId {
                    n: w.nodal_diameters,
                    m: w.nodal_circles,
                }),
            real_per_s: e.growth_rate,
            frequency_hz: e.frequency,
            wheel_share: e.wheel_share,
        })
        .collect();
    Some(SquealPrediction {
        frequency_hz: m.peak_frequency_hz,
        mode: sim.outcome.peak_mode.map(|(n, m)| ModeId { n, m }),
        peak_spl_db: sim.outcome.first_level().unwrap_or(m.peak_spl_db),
        total_spl_db: sim
            .outcome
            .second_level()
            .unwrap_or(m.total(model.loaded.problem.radiation.weighting)),
        listener: sim.outcome.listener.clone(),
        unstable_eigenvalues: unstable,
    })
}

/// A design's summary with its margins to every limit.
pub fn design_summary(model: &Model, name: &str, o: &DesignOutcome) -> DesignSummary {
    let (peak, total) = o.headline.map_or((f64::NAN, f64::NAN), |h| (h[0], h[1]));
    let margins = o
        .limits
        .iter()
        .flat_map(|l| l.constraints.iter())
        .map(|c| LimitMargin {
            limit: c.name.clone(),
            unit: c.unit.clone(),
            value: c.actual,
            limit_value: c.limit,
            kind: if c.name.ends_with("_min") {
                LimitKind::Lower
            } else {
                LimitKind::Upper
            },
        })
        .collect();
    DesignSummary {
        name: name.to_string(),
        actuator: o.actuator.clone(),
        variables: design_variables(&o.design),
        peak_spl_db: peak,
        total_spl_db: total,
        listener: o.listener.clone(),
        effort: o.limits.as_ref().map(|l| Quantity {
            name: "reactive power".into(),
            value: l.reactive_power,
            unit: "var".into(),
        }),
        margins,
        feasible: o.feasible(),
        robust: None,
        dither_tone: o.metrics.as_ref().and_then(|m| m.dither_tone),
        row: o.row.clone(),
        hardware: hardware_figures(model, o),
    }
}

/// The hardware figures of a design with an actuator (none for no control).
fn hardware_figures(model: &Model, o: &DesignOutcome) -> Option<HardwareFigures> {
    let entry = model.actuators.get(o.design.actuator?)?;
    let l = o.limits.as_ref()?;
    let stack = match &entry.actuator {
        crate::actuator::Actuator::RailStack(s) => Some(s),
        crate::actuator::Actuator::WheelPatches(_) => None,
    };
    Some(HardwareFigures {
        actuator_kind: entry.actuator.kind_name().into(),
        drive_kind: entry.actuator.drive_kind_name().into(),
        voltage_peak_v: l.voltage_peak,
        voltage_min_v: l.voltage_min,
        voltage_range_v: l.voltage_range,
        peak_current_a: l.peak_current,
        current_limit_a: stack.and_then(|s| s.max_current),
        reactive_power_va: l.reactive_power,
        capacitance_f: l.capacitance,
        elongation_peak_m: l.elongation_peak,
        elongation_limit_m: l.elongation_limit,
        temperature_rise_k: l.temperature_rise,
        temperature_rise_limit_k: stack.map(|s| s.max_temperature_rise),
    })
}

/// A design's summary as the search judged it: with `[robust]`, the peak and total SPL are
/// the combined values over the conditions and each condition's figures are attached.
pub fn judged_summary(
    model: &Model,
    name: &str,
    o: &DesignOutcome,
    judged: &DesignOutcome,
) -> DesignSummary {
    let mut summary = design_summary(model, name, o);
    if let Some(r) = &judged.robust {
        summary.peak_spl_db = r.peak_spl_db;
        summary.total_spl_db = r.total_spl_db;
        summary.feasible = r.conditions.iter().all(|c| c.feasible);
        summary.robust = Some(r.clone());
    }
    summary
}

/// The design variables of a design: V0, f0 and, where it is searched, the random drive's
/// relative band width.
pub fn design_variables(d: &DesignPoint) -> Vec<Quantity> {
    let mut v = vec![
        Quantity {
            name: "V0".into(),
            value: d.amplitude,
            unit: "V".into(),
        },
        Quantity {
            name: "f0".into(),
            value: d.frequency,
            unit: "Hz".into(),
        },
    ];
    if let Some(w) = d.relative_bandwidth {
        v.push(Quantity {
            name: "band width".into(),
            value: w,
            unit: "(relative)".into(),
        });
    }
    v
}

/// Number of designs [`quench_ranking`] lists.
pub const QUENCH_RANKING_LENGTH: usize = 8;

/// The evaluated designs that quench the squeal in the most conditions of a robust design
/// (then the lowest combined first level), front or not: where no design is quieter than
/// no control over every condition, these say how far any came. Only designs judged at
/// every condition are ranked (`[robust] stop_once_no_better` leaves some counts
/// incomplete). Empty without `[robust]`.
pub fn quench_ranking(result: &RunResult<DesignOutcome>) -> Vec<QuenchRank> {
    let mut ranked: Vec<QuenchRank> = result
        .evaluations
        .iter()
        .enumerate()
        .filter(|(_, (_, e))| e.is_ok())
        .filter_map(|(i, (_, e))| {
            let r = e.details.robust.as_ref().filter(|r| r.complete())?;
            let quenched = r.quenched_count();
            Some(QuenchRank {
                index: i,
                design: design_name(i, e),
                variables: design_variables(&e.details.design),
                quenched,
                conditions: r.conditions.len(),
                combined: [e.objectives[0], e.objectives[1]],
                nominal: e.details.headline,
                feasible: r.conditions.iter().all(|c| c.feasible),
            })
        })
        .filter(|q| q.quenched > 0)
        .collect();
    ranked.sort_by(|a, b| {
        b.quenched
            .cmp(&a.quenched)
            .then(a.combined[0].total_cmp(&b.combined[0]))
    });
    ranked.truncate(QUENCH_RANKING_LENGTH);
    ranked
}

/// Name of an evaluation in tables and files.
pub fn design_name(index: usize, e: &Evaluation<DesignOutcome>) -> String {
    format!(
        "{}-{:.1}V-{:.0}Hz-e{index}",
        e.details.actuator, e.details.design.amplitude, e.details.design.frequency
    )
}

/// Every evaluation as a point of the objective plane.
pub fn pareto_points(result: &RunResult<DesignOutcome>) -> Vec<ParetoPoint> {
    result
        .evaluations
        .iter()
        .zip(&result.labels)
        .enumerate()
        .filter(|(_, ((_, e), _))| e.is_ok())
        .map(|(i, ((_, e), label))| ParetoPoint {
            design: design_name(i, e),
            actuator: e.details.actuator.clone(),
            variables: design_variables(&e.details.design),
            peak_spl_db: e.objectives[0],
            total_spl_db: e.objectives[1],
            effort: e.details.limits.as_ref().map(|l| l.reactive_power),
            dither_tone_spl_db: tone(e).map(|t| t.tone_spl_db),
            peak_spl_without_tone_db: tone(e).map(|t| t.without_tone.peak_spl_db),
            feasible: !matches!(label, PointLabel::Infeasible | PointLabel::Failed),
            on_front: matches!(label, PointLabel::Front),
            lower_bound: e.details.robust.as_ref().is_some_and(|r| !r.complete()),
        })
        .collect()
}

fn tone(e: &Evaluation<DesignOutcome>) -> Option<crate::metrics::DitherToneFigures> {
    e.details.metrics.as_ref().and_then(|m| m.dither_tone)
}

/// Hypervolume over evaluations.
pub fn convergence(
    result: &RunResult<DesignOutcome>,
    headline_labels: &[String; 2],
) -> Option<Convergence> {
    let reference = result.reference_point.as_ref()?;
    // The objectives in the search's order: the two headline levels, then the effort.
    let named = [
        (format!("{} (dB)", headline_labels[0]), "dB"),
        (format!("{} (dB)", headline_labels[1]), "dB"),
        ("reactive power (VA)".to_string(), "VA"),
    ];
    let used = &named[..reference.len().min(named.len())];
    let mut unit = match used.iter().filter(|(_, u)| *u == "dB").count() {
        0 => String::new(),
        1 => "dB".to_string(),
        _ => "dB²".to_string(),
    };
    if used.iter().any(|(_, u)| *u == "VA") {
        unit.push_str(" VA");
    }
    Some(Convergence {
        evaluations: result
            .hypervolume_history
            .iter()
            .map(|h| h.evaluations as u64)
            .collect(),
        hypervolume: result
            .hypervolume_history
            .iter()
            .map(|h| h.hypervolume)
            .collect(),
        reference_point: reference.clone(),
        objectives: used.iter().map(|(n, _)| n.clone()).collect(),
        unit: unit.trim().to_string(),
    })
}
