//! The plain data the report is built from.
//!
//! Everything here is filled by the caller (the run driver) from the problem, the simulations
//! and the optimiser; the report layer computes nothing physical from it. All structs are
//! `Serialize + Deserialize` so that a run stores [`ReportData`] as `report-data.json` and
//! `dither-opt report DIR` can rebuild the report without re-simulating. Most fields are
//! optional or may be empty: a partial run still renders, with the missing sections saying so.
//!
//! Units: SI, except sound pressure levels in dB re 20 µPa (keys end in `_db`) and
//! frequencies named `_hz`.

use serde::{Deserialize, Serialize};

pub use super::decision::{Decision, HardwareFigures};
use super::output::RunRecord;

/// Everything a report shows. Build it field by field; `Default` gives an empty report.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ReportData {
    /// Name of the problem (the case study's name, used in titles and the default output dir).
    pub problem_name: String,
    /// Names of the two headline levels held in every `peak_spl_db` and `total_spl_db` of
    /// the report (the optimiser's objectives), e.g. "pass-by L_pAFmax" and "pass-by
    /// L_pAeq,Tp".
    #[serde(default = "default_headline_labels")]
    pub headline_labels: [String; 2],
    /// Resolved inputs, one row per key (problem summary table).
    pub inputs: Vec<InputRow>,
    /// Squeal prediction without control (the baseline).
    pub baseline: Option<SquealPrediction>,
    /// Designs with their full evaluation: at least the recommended ones.
    pub designs: Vec<DesignSummary>,
    /// Which design is recommended for which purpose (names refer to `designs`).
    pub recommended: Vec<Recommendation>,
    /// The answer of the run for the first screen: the design to build (or none), the
    /// runner-up of the other kind of actuator.
    #[serde(default)]
    pub decision: Option<Decision>,
    /// What the model leaves out or fixes by choice, in the words of the first screen.
    #[serde(default)]
    pub limitations: Vec<String>,
    /// Every evaluated design as a point of the objective plane (front and dominated ones).
    pub pareto: Vec<ParetoPoint>,
    /// SPL spectra: the baseline (label `baseline`) and selected designs.
    pub spectra: Vec<SpectrumSeries>,
    /// Where and how the spectra are taken (receiver, weighting, tone), e.g. "fixed
    /// receiver 7.5 m from the track centre line, 1.2 m above the rail head; unweighted;
    /// dither tone included": the spectrum plot says it, since the headline levels may be
    /// another receiver's (the pass-by).
    #[serde(default)]
    pub spectrum_receiver: String,
    /// Time histories at the contact: the baseline and selected designs.
    pub time_histories: Vec<TimeHistory>,
    /// Rail stack elongation over time, against its limit (designs with stacks only).
    pub elongation: Vec<ElongationHistory>,
    /// One-parameter sweeps (peak and total SPL against V0 or f0).
    pub sweeps: Vec<Sweep>,
    /// Optimiser convergence (hypervolume over evaluations).
    pub convergence: Option<Convergence>,
    /// One-at-a-time sensitivity table (tornado plot).
    pub sensitivity: Option<Sensitivity>,
    /// No control at every operating condition of a robust design (`[robust]`).
    #[serde(default)]
    pub robust_baseline: Option<crate::model::RobustFigures>,
    /// The one-at-a-time study of the baseline and the recommended designs; when
    /// present the report shows it (tables, flags, tornado) instead of `sensitivity`.
    pub sensitivity_study: Option<SensitivityRecord>,
    /// Quench margins of the recommended designs along the inputs that move a quench valley
    /// ([`crate::sensitivity::QuenchMargin`]).
    #[serde(default)]
    pub quench_margins: Vec<crate::sensitivity::QuenchMargin>,
    /// The evaluated designs that quench in the most conditions of a robust design
    /// ([`crate::run::simulated::quench_ranking`]).
    #[serde(default)]
    pub quench_ranking: Vec<QuenchRank>,
    /// Radiated pressure time series to write as WAV files. Not stored in
    /// `report-data.json` (too large); a rebuilt report keeps the WAV files and the
    /// [`ReportData::audio_summary`] of the run that wrote them.
    #[serde(skip)]
    pub audio: Vec<PressureSignal>,
    /// What was written as audio and with which gain; filled by `write_report` when
    /// `audio` is non-empty, kept from the stored data otherwise.
    pub audio_summary: Option<AudioSummary>,
    /// Provenance of the run.
    pub provenance: Option<Provenance>,
    /// Warnings raised by the run (calibrated values, extrapolated tables, ...). Designs near
    /// a limit are added by the report itself from their margins.
    pub warnings: Vec<Warning>,
}

/// One resolved input of the problem summary table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputRow {
    /// Key in the problem file, e.g. `operating.speed_kmh`.
    pub key: String,
    /// Value as text (the caller formats it; numbers keep their precision).
    pub value: String,
    /// Unit, e.g. `km/h`; empty for dimensionless values.
    pub unit: String,
    /// Where the value comes from: `paper Table 2`, `default`, `calibrated`, a reference.
    pub source: String,
}

/// Identifier of a wheel mode: `n` nodal diameters and `m` nodal circles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModeId {
    /// Number of nodal diameters n.
    pub n: u32,
    /// Number of nodal circles m.
    pub m: u32,
}

/// One eigenvalue λ = σ ± iω of the linearised coupled system.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Eigenvalue {
    /// Wheel mode it belongs to, when identified.
    pub mode: Option<ModeId>,
    /// Real part σ (1/s); positive means growing (unstable).
    pub real_per_s: f64,
    /// Damped natural frequency ω/2π (Hz).
    pub frequency_hz: f64,
    /// Share of the motion in the wheel's modes, 0..=1; below one half the eigenvalue is the
    /// track's (see `sim::stability::Eigenvalue::wheel_share`).
    #[serde(default = "one")]
    pub wheel_share: f64,
}

fn one() -> f64 {
    1.0
}

/// The squeal prediction without control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SquealPrediction {
    /// Squeal (dominant) frequency (Hz).
    pub frequency_hz: f64,
    /// The squealing wheel mode.
    pub mode: Option<ModeId>,
    /// The first headline level ([`ReportData::headline_labels`]: pass-by L_pAFmax, or the
    /// fixed receiver's peak SPL), dB re 20 µPa.
    pub peak_spl_db: f64,
    /// The second headline level (pass-by L_pAeq,Tp, or the fixed receiver's total SPL), dB
    /// re 20 µPa.
    pub total_spl_db: f64,
    /// What the listener hears over a pass-by: every source's share.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub listener: Option<crate::model::listen::ListenerFigures>,
    /// Unstable eigenvalues (σ > 0) of the linearised system.
    pub unstable_eigenvalues: Vec<Eigenvalue>,
}

/// A named quantity with its unit (a design variable, an effort measure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantity {
    /// Name, e.g. `V0` or `dither_frequency_hz`.
    pub name: String,
    /// Value in `unit`.
    pub value: f64,
    /// Unit, e.g. `V`, `Hz`; empty if dimensionless.
    pub unit: String,
}

/// Whether a limit bounds a quantity from above or below.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// The value must stay at or below the limit.
    Upper,
    /// The value must stay at or above the limit.
    Lower,
}

/// A design's value of a limited quantity and the limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitMargin {
    /// Name of the limit, e.g. `stack elongation`.
    pub limit: String,
    /// Unit of `value` and `limit_value`.
    pub unit: String,
    /// The design's value (worst case over the run).
    pub value: f64,
    /// The limit.
    pub limit_value: f64,
    /// Upper or lower limit.
    pub kind: LimitKind,
}

impl LimitMargin {
    /// Margin to the limit in `unit`: positive inside, zero on the limit, negative when
    /// violated.
    pub fn margin(&self) -> f64 {
        match self.kind {
            LimitKind::Upper => self.limit_value - self.value,
            LimitKind::Lower => self.value - self.limit_value,
        }
    }

    /// The margin in the unit the report shows it in: lengths in metres (a stack's
    /// elongation, some micrometres) as millimetres, everything else as it is.
    pub fn for_display(&self) -> LimitMargin {
        if self.unit == "m" {
            LimitMargin {
                unit: "mm".into(),
                value: self.value * 1e3,
                limit_value: self.limit_value * 1e3,
                ..self.clone()
            }
        } else {
            self.clone()
        }
    }

    /// Margin as a fraction of the limit's magnitude; `None` for a zero limit (no scale).
    pub fn relative_margin(&self) -> Option<f64> {
        (self.limit_value != 0.0).then(|| self.margin() / self.limit_value.abs())
    }
}

/// A design with its full evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSummary {
    /// Unique name, used in tables, legends and file names (e.g. `rail-10V-10kHz`).
    pub name: String,
    /// Actuator set used (`none` for the baseline).
    pub actuator: String,
    /// Design variables (V0, f0, ...).
    pub variables: Vec<Quantity>,
    /// The first headline level ([`ReportData::headline_labels`]), dB re 20 µPa.
    pub peak_spl_db: f64,
    /// The second headline level, dB re 20 µPa.
    pub total_spl_db: f64,
    /// What the listener hears over a pass-by: every source's share (nominal condition).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub listener: Option<crate::model::listen::ListenerFigures>,
    /// Control effort, when it is an objective or reported.
    pub effort: Option<Quantity>,
    /// Margins to every limit.
    pub margins: Vec<LimitMargin>,
    /// True if all constraints hold.
    pub feasible: bool,
    /// A robust design's figures at every operating condition (`[robust]`); the peak and
    /// total SPL above are then the combined (worst-case or quantile) values.
    #[serde(default)]
    pub robust: Option<crate::model::RobustFigures>,
    /// Under dither: the dither's own tone and the figures with and without it (at the
    /// nominal condition); whether the peak and total above count it is its `counted`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dither_tone: Option<crate::metrics::DitherToneFigures>,
    /// A row of rail stacks: count, spacing, stacks per metre, the worst stack and each
    /// passing position's figures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub row: Option<crate::actuator::row::RowFigures>,
    /// What the design asks of its hardware and amplifier, against the limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hardware: Option<HardwareFigures>,
}

/// The purpose a design is recommended for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Knee of the Pareto front (best compromise).
    Knee,
    /// Lowest peak SPL.
    LowestPeak,
    /// Lowest total SPL.
    LowestTotal,
    /// Lowest control effort.
    LowestEffort,
}

impl Role {
    /// Human-readable title.
    pub fn title(self) -> &'static str {
        match self {
            Role::Knee => "knee of the front",
            Role::LowestPeak => "lowest peak SPL",
            Role::LowestTotal => "lowest total SPL",
            Role::LowestEffort => "lowest effort",
        }
    }
}

/// A recommended design: the role and the name of a design in [`ReportData::designs`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recommendation {
    /// What it is recommended for.
    pub role: Role,
    /// Name of the design.
    pub design: String,
}

/// One evaluated design in the objective plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// Design name.
    pub design: String,
    /// Actuator set (points are coloured by it).
    pub actuator: String,
    /// Design variables.
    pub variables: Vec<Quantity>,
    /// Peak SPL (dB re 20 µPa).
    pub peak_spl_db: f64,
    /// Total SPL (dB re 20 µPa).
    pub total_spl_db: f64,
    /// Control effort, if computed.
    pub effort: Option<f64>,
    /// Level of the dither's own tone at f0 (dB re 20 µPa), under dither.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dither_tone_spl_db: Option<f64>,
    /// Peak SPL without the dither tone: the squeal's (dB re 20 µPa), under dither.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_spl_without_tone_db: Option<f64>,
    /// True if all constraints hold (infeasible points are drawn faint).
    pub feasible: bool,
    /// True if non-dominated among the feasible points (listed in the Pareto table).
    pub on_front: bool,
    /// True if the levels are lower bounds: a robust design stopped once no better than no
    /// control at the conditions judged (`[robust] stop_once_no_better`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub lower_bound: bool,
}

/// One-third-octave band level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandLevel {
    /// Nominal (exact base-2) centre frequency (Hz).
    pub centre_hz: f64,
    /// Band level (dB re 20 µPa).
    pub spl_db: f64,
}

/// An SPL spectrum of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumSeries {
    /// `baseline` or the design name.
    pub label: String,
    /// Narrow-band frequencies (Hz), increasing.
    pub frequency_hz: Vec<f64>,
    /// Narrow-band levels (dB re 20 µPa), same length as `frequency_hz`.
    pub spl_db: Vec<f64>,
    /// One-third-octave band levels (may be empty).
    pub third_octave: Vec<BandLevel>,
    /// The bands of the dither's own tone (f0 and its harmonics) as the metrics leave them
    /// out (`metrics::DitherBand::bands_in`): (lower, upper) edge in Hz; empty without dither.
    #[serde(default)]
    pub tone_bands_hz: Vec<[f64; 2]>,
}

/// Contact time histories of one run (as in the paper's Figs 17, 19, 20, 23).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistory {
    /// `baseline` or the design name.
    pub label: String,
    /// Time (s).
    pub time_s: Vec<f64>,
    /// Wheel lateral velocity at the contact (m/s).
    pub lateral_velocity_m_per_s: Vec<f64>,
    /// Lateral creepage (dimensionless).
    pub lateral_creepage: Vec<f64>,
    /// Lateral contact force (N).
    pub lateral_force_n: Vec<f64>,
}

/// Rail stack elongation over time and its limit (the paper's Fig 25).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ElongationHistory {
    /// Design name.
    pub label: String,
    /// Time (s).
    pub time_s: Vec<f64>,
    /// Stack elongation (m).
    pub elongation_m: Vec<f64>,
    /// Allowed elongation magnitude (m), from the stack datasheet.
    pub limit_m: f64,
}

/// A one-parameter sweep (the paper's Figs 15, 16, 21, 22).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// Title, e.g. `rail stacks, f0 = 10 kHz`.
    pub title: String,
    /// Swept parameter, e.g. `V0`.
    pub parameter: String,
    /// Its unit, e.g. `V`.
    pub unit: String,
    /// Parameter values, increasing.
    pub values: Vec<f64>,
    /// Peak SPL at each value (dB re 20 µPa); NaN where the evaluation failed (`null` in
    /// JSON).
    #[serde(with = "levels_or_null")]
    pub peak_spl_db: Vec<f64>,
    /// Total SPL at each value (dB re 20 µPa); NaN where the evaluation failed (`null` in
    /// JSON).
    #[serde(with = "levels_or_null")]
    pub total_spl_db: Vec<f64>,
    /// Plot the parameter on a log axis (useful for f0).
    pub log_axis: bool,
    /// The design the sweep goes through: its name and its value of the swept parameter
    /// (one of `values`); `None` for a sweep through no evaluated design.
    #[serde(default)]
    pub through: Option<SweepThrough>,
}

/// The design a [`Sweep`] goes through.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepThrough {
    /// Name of the design (as in the tables).
    pub design: String,
    /// Why this design: `recommended (knee of the front)`, `best of rail-stack`, ...
    pub reason: String,
    /// The design's value of the swept parameter, in the sweep's unit.
    pub value: f64,
}

/// Levels where a failed evaluation has none: stored as `null` (JSON has no NaN), read
/// back as NaN.
mod levels_or_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(levels: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let cells: Vec<Option<f64>> = levels.iter().map(|v| v.is_finite().then_some(*v)).collect();
        cells.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let cells = Vec::<Option<f64>>::deserialize(d)?;
        Ok(cells.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    }
}

/// Hypervolume of the optimiser's front after each batch of evaluations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Convergence {
    /// Evaluations done (increasing).
    pub evaluations: Vec<u64>,
    /// Hypervolume of the feasible front against `reference_point`, in `unit`.
    pub hypervolume: Vec<f64>,
    /// The whole reference point, one value per objective, in the objectives' units.
    pub reference_point: Vec<f64>,
    /// The objectives with their units, e.g. `pass-by L_pAFmax (dB)`, in order.
    #[serde(default)]
    pub objectives: Vec<String>,
    /// Unit of the hypervolume: the product of the objectives' units, e.g. `dB² VA`.
    #[serde(default)]
    pub unit: String,
}

/// A one-at-a-time sensitivity table for one objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// The objective, e.g. `peak SPL`.
    pub objective: String,
    /// Its unit, e.g. `dB`.
    pub unit: String,
    /// Objective at the nominal point.
    pub nominal: f64,
    /// One row per parameter.
    pub rows: Vec<SensitivityRow>,
}

/// One parameter varied alone from its nominal value to a low and a high value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityRow {
    /// Parameter key.
    pub parameter: String,
    /// Parameter unit.
    pub unit: String,
    /// Low value of the parameter.
    pub low_value: f64,
    /// High value of the parameter.
    pub high_value: f64,
    /// Objective with the parameter at its low value.
    pub objective_at_low: f64,
    /// Objective with the parameter at its high value.
    pub objective_at_high: f64,
}

/// A sensitivity study as a run computed it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityRecord {
    /// The study (deterministic: the same for any thread count).
    pub study: crate::sensitivity::SensitivityStudy,
    /// Wall-clock time it took, s.
    pub wall_time_s: f64,
}

/// Radiated sound pressure at the receiver, to be written as a WAV file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PressureSignal {
    /// `baseline` or the design name (the file is `<label>.wav`, sanitised).
    pub label: String,
    /// Sample rate of `pressure_pa` (Hz): the simulation's output rate.
    pub sample_rate_hz: f64,
    /// Sound pressure (Pa): the steady part of the run, once the whole wheel face is heard.
    pub pressure_pa: Vec<f64>,
    /// The listener's pass-by time T_p (s), where the run has one: the file lasts as long
    /// (at least [`crate::report::wav::MIN_DURATION_S`]).
    #[serde(default)]
    pub passby_time_s: Option<f64>,
}

/// What the audio writer did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AudioSummary {
    /// WAV sample rate (Hz).
    pub sample_rate_hz: u32,
    /// Common gain (full scale per pascal): sample = gain × pressure; set so that the
    /// loudest steady signal peaks at [`crate::report::wav::TARGET_PEAK`].
    pub gain_per_pa: f64,
    /// The longest crossfade at a seam of the steady loops (s): [`crate::report::wav::CROSSFADE_S`]
    /// or a third of the steady signal if that is shorter (per file in
    /// [`AudioFile::crossfade_s`]).
    #[serde(default)]
    pub crossfade_s: f64,
    /// File names written, with the label they belong to and their peak pressure (Pa).
    pub files: Vec<AudioFile>,
}

/// One written WAV file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AudioFile {
    /// Label of the signal.
    pub label: String,
    /// File name in the output dir.
    pub file: String,
    /// Peak |pressure| of the steady loop written (Pa): the file's peak over the gain.
    pub peak_pa: f64,
    /// RMS pressure of the steady loop (Pa).
    #[serde(default)]
    pub rms_pa: f64,
    /// Duration of the file (s).
    #[serde(default)]
    pub duration_s: f64,
    /// Length of the steady signal the loop is made of (s).
    #[serde(default)]
    pub steady_s: f64,
    /// Period of the loop (s): the steady signal repeats every `loop_s`; zero when the
    /// steady signal is as long as the file (no loop).
    #[serde(default)]
    pub loop_s: f64,
    /// Crossfade at each seam (s).
    #[serde(default)]
    pub crossfade_s: f64,
    /// Correlation coefficient of the two stretches crossfaded at the seam (1: the loop
    /// points are at the same phase).
    #[serde(default)]
    pub seam_correlation: f64,
}

/// Provenance of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The run record (version, hash, seed, times, threads, command line).
    pub run: RunRecord,
    /// Evaluation budget of the optimiser.
    pub evaluation_budget: Option<u64>,
    /// Evaluations done.
    pub evaluations: Option<u64>,
    /// What stopped the search ([`crate::optimise::StopReason::describe`]).
    #[serde(default)]
    pub stop_reason: Option<String>,
}

/// Kind of warning, for grouping; each has a [`Severity`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// A value calibrated rather than taken from a source.
    Calibrated,
    /// A table was evaluated outside its range.
    Extrapolated,
    /// A design is close to a limit.
    NearLimit,
    /// A design is beyond a limit.
    LimitViolated,
    /// A recommendation changes within an input's plausible range (the sensitivity study).
    Flip,
    /// A recommended design is not quieter than no control.
    NoGain,
    /// Input data that contradict each other (a datasheet figure the device cannot reach).
    InputData,
    /// A component of the model misses its own accuracy target (a track fit further off its
    /// receptance than the fit aims at).
    Accuracy,
    /// The run was cut short: the report holds the completed phases only.
    Interrupted,
    /// A choice of the model stated for the reader (modes left out, ...).
    Other,
}

/// How much a warning matters to the decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// A figure of the answer is wrong or incomplete as it stands: a limit violated, a run
    /// cut short.
    Serious,
    /// The answer may not hold: near a limit, a recommendation that flips, a table
    /// extrapolated, contradictory data, a design that gains nothing.
    Caution,
    /// A stated choice or calibration, for the reader to know.
    Note,
}

impl Severity {
    /// The word the report prints.
    pub fn word(self) -> &'static str {
        match self {
            Severity::Serious => "serious",
            Severity::Caution => "caution",
            Severity::Note => "note",
        }
    }
}

impl WarningKind {
    /// The severity of a warning of this kind.
    pub fn severity(self) -> Severity {
        match self {
            WarningKind::LimitViolated | WarningKind::Interrupted => Severity::Serious,
            WarningKind::NearLimit
            | WarningKind::Flip
            | WarningKind::Extrapolated
            | WarningKind::NoGain
            | WarningKind::InputData
            | WarningKind::Accuracy => Severity::Caution,
            WarningKind::Calibrated | WarningKind::Other => Severity::Note,
        }
    }

    /// The kind as the report prints it.
    pub fn word(self) -> &'static str {
        match self {
            WarningKind::Calibrated => "calibrated",
            WarningKind::Extrapolated => "extrapolated",
            WarningKind::NearLimit => "near a limit",
            WarningKind::LimitViolated => "limit violated",
            WarningKind::Flip => "recommendation flips",
            WarningKind::NoGain => "no gain",
            WarningKind::InputData => "input data",
            WarningKind::Accuracy => "accuracy",
            WarningKind::Interrupted => "run cut short",
            WarningKind::Other => "model",
        }
    }
}

/// A warning shown in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// Kind of warning.
    pub kind: WarningKind,
    /// The message (plain text).
    pub message: String,
}

fn default_headline_labels() -> [String; 2] {
    ["peak SPL".to_string(), "total SPL".to_string()]
}

/// An axis label for a headline level: its name with its weighting and unit, e.g.
/// "pass-by L_pAFmax, dB(A) re 20 µPa" or "peak SPL, unweighted, dB re 20 µPa".
pub fn headline_axis(label: &str) -> String {
    let a_weighted = label.contains("L_pA") || label.ends_with("(A)");
    let name = label
        .trim_end_matches(" (A)")
        .trim_end_matches(" (Z)")
        .to_string();
    if a_weighted {
        let how = if name.contains("L_pA") {
            ""
        } else {
            ", A-weighted"
        };
        format!("{name}{how}, dB(A) re 20 µPa")
    } else {
        format!("{name}, unweighted, dB re 20 µPa")
    }
}

/// The names of the headline levels of a problem (`[listener] headline`).
pub fn headline_labels(problem: &crate::problem::Problem) -> [String; 2] {
    if problem.listener.pass_by() {
        [
            "pass-by L_pAFmax".to_string(),
            "pass-by L_pAeq,Tp".to_string(),
        ]
    } else {
        let total = match problem.radiation.weighting {
            crate::metrics::Weighting::A => "total SPL (A)",
            crate::metrics::Weighting::Z => "total SPL (Z)",
        };
        ["peak SPL".to_string(), total.to_string()]
    }
}

impl ReportData {
    /// The design with this name, if any.
    pub fn design(&self, name: &str) -> Option<&DesignSummary> {
        self.designs.iter().find(|d| d.name == name)
    }

    /// The recommended designs in role order, with their summaries (missing names skipped).
    pub fn recommended_designs(&self) -> Vec<(Role, &DesignSummary)> {
        self.recommended
            .iter()
            .filter_map(|r| self.design(&r.design).map(|d| (r.role, d)))
            .collect()
    }
}

/// One design of [`ReportData::quench_ranking`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuenchRank {
    /// Index of the evaluation in the run.
    pub index: usize,
    /// The design's name.
    pub design: String,
    /// Its variables.
    pub variables: Vec<Quantity>,
    /// Conditions in which it quenches the squeal.
    pub quenched: usize,
    /// Conditions judged.
    pub conditions: usize,
    /// The two headline levels combined over the conditions (the search's objectives), dB.
    pub combined: [f64; 2],
    /// The two headline levels at the first condition (the nominal), dB.
    pub nominal: Option<[f64; 2]>,
    /// Within every limit at every condition.
    pub feasible: bool,
}
