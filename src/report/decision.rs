//! The plain data of the report's first screen: the answer of a run (what to build, or that
//! nothing beats no control) and the hardware figures of a design against its limits.
//!
//! Filled by the run driver, like the rest of [`super::data`]; the first screen
//! ([`super::first_screen`]) only formats it.

use serde::{Deserialize, Serialize};

/// The answer of a run. Names refer to [`super::data::ReportData::designs`].
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Decision {
    /// The design to build; `None`: no control, nothing the search found is quieter than no
    /// control (within the front resolution) in the headline levels.
    pub recommended: Option<String>,
    /// How the recommended design was chosen from the front, e.g. "the knee of the front".
    pub basis: String,
    /// The best design of the other kind of actuator (rail stacks against wheel patches),
    /// so that the hardware choice is seen side by side.
    pub runner_up: Option<String>,
    /// Where the recommended design is `None`: the best design of each kind of actuator
    /// that the search found, to show how far any came.
    pub candidates: Vec<String>,
}

/// What a design asks of its hardware and amplifier, against the limits (SI units; the
/// report converts elongation to mm). Peaks are over the nominal run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HardwareFigures {
    /// Kind of actuator: `rail stacks` or `wheel patches`.
    pub actuator_kind: String,
    /// The drive's signal form: `fixed sine`, `tracking sine` or `band-limited random`.
    pub drive_kind: String,
    /// Highest drive voltage, V.
    pub voltage_peak_v: f64,
    /// Lowest drive voltage, V.
    pub voltage_min_v: f64,
    /// Allowed voltage range [min, max], V.
    pub voltage_range_v: [f64; 2],
    /// Peak amplifier current, A (C dV/dt of the whole set).
    pub peak_current_a: f64,
    /// Amplifier current limit, A, where the datasheet gives one.
    #[serde(default)]
    pub current_limit_a: Option<f64>,
    /// Reactive power 1/2 C V0^2 omega0 of the whole set, VA (the effort).
    pub reactive_power_va: f64,
    /// Capacitance of the whole set, F.
    pub capacitance_f: f64,
    /// Peak stack elongation (with the bias's static offset, as the limit check takes it),
    /// m; stacks only.
    #[serde(default)]
    pub elongation_peak_m: Option<f64>,
    /// The datasheet's maximum elongation, m; stacks only.
    #[serde(default)]
    pub elongation_limit_m: Option<f64>,
    /// Self-heating of a stack at f0, K; stacks only.
    #[serde(default)]
    pub temperature_rise_k: Option<f64>,
    /// Allowed self-heating, K; stacks only.
    #[serde(default)]
    pub temperature_rise_limit_k: Option<f64>,
}
