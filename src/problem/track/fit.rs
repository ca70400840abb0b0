//! `[track.fit]`: the settings of the passive rational fit of the track receptance
//! (MODEL.md Sec 5).
//!
//! Schema only: the fit itself is the track's.

use serde::{Deserialize, Serialize};

/// Settings of the passive fit (the `[track.fit]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitSettings {
    /// Candidate natural frequencies per decade of the fixed-pole start, 1/decade. Default 16.
    #[serde(default = "default_ppd")]
    pub poles_per_decade: f64,
    /// Damping ratios tried at each candidate frequency, dimensionless. Default
    /// [0.01, 0.003, 0.03, 0.1, 0.3, 1.0], in any order (sharp pinned-pinned and periodic-support peaks
    /// below the rail's loss ~0.01; pad-damped rail-on-pad resonance ~0.3-0.5; overdamped
    /// terms for the smooth stiffness of the modes above the band).
    #[serde(default = "default_zetas")]
    pub damping_ratios: Vec<f64>,
    /// Lowest candidate frequency as a fraction of the band's lower edge. Default 0.25.
    #[serde(default = "default_low")]
    pub lowest_pole_fraction: f64,
    /// Highest natural frequency of any term (candidate or relocated) as a multiple of the
    /// band top, >= 1. Default 1.25: a few terms just above the band carry the residual
    /// stiffness of the modes above it (with every pole at or below the top, the fit cannot
    /// get within 2-4 dB near the top, even with 200 terms), while terms far above the band
    /// are not constrained by the receptance and, with a falling friction law, gave spurious
    /// fast-growing eigenvalues (27-60 kHz with a multiple of 3). A stiff, nearly real
    /// receptance (a near-rigid support, an imported measurement of one) needs about 4: with
    /// 1.25 its fit stays about 2.7 dB off at the band top, with 4 within 0.4 dB (its stiffness
    /// lives in poles far above the band).
    #[serde(default = "default_high")]
    pub highest_pole_multiple: f64,
    /// Band of full weight [low, high], Hz (wheel modes and dither); the top is raised to the
    /// fitted band's top. Default [100, 20000] Hz (the fit's accuracy band).
    #[serde(default = "default_emphasis")]
    pub emphasis_hz: [f64; 2],
    /// Relative weight outside the emphasis band. Default 0.3.
    #[serde(default = "default_outside")]
    pub outside_weight: f64,
    /// Most modal terms kept per direction (the simulation cost is linear in it), count.
    /// Default 80. With relocation the fixed-pole start keeps two thirds of it and the
    /// relocation inserts the rest where the fit falls short. The rail FE at 40 elements per
    /// wavelength resolves the periodic-support features sharply enough that 60 terms leave
    /// the case study's lateral fit at 1.01 dB above a sleeper and 2.09 dB at mid-span (10-20
    /// kHz); 80 bring both directions within 0.94 dB (the case study uses 71 and 72).
    #[serde(default = "default_max_order")]
    pub max_order: usize,
    /// Pole-relocation passes, count: each a Levenberg-Marquardt refinement of all
    /// frequencies, damping ratios and residues, then a reweighting of the points above the
    /// target and new terms at the deepest deficits. 0 keeps the fixed-pole
    /// fit. Default 20 (the case study reaches the target in 5-20).
    #[serde(default = "default_relocation_passes")]
    pub relocation_passes: usize,
    /// Levenberg-Marquardt iterations per relocation pass at most, count. Default 30.
    #[serde(default = "default_relocation_iterations")]
    pub relocation_iterations: usize,
    /// Least damping ratio a relocated term may take, dimensionless, > 0 (keeps every term
    /// stable). Default 1e-3.
    #[serde(default = "default_min_zeta")]
    pub min_damping_ratio: f64,
    /// Magnitude error the relocation aims at, dB: points above it (times their emphasis
    /// weight) gain weight between passes, and the passes stop once every point is below it.
    /// Default 0.8 dB (a margin under the fit's 1 dB accuracy target).
    #[serde(default = "default_target_db")]
    pub target_max_error_db: f64,
}

fn default_relocation_passes() -> usize {
    20
}
fn default_relocation_iterations() -> usize {
    30
}
fn default_target_db() -> f64 {
    0.8
}
fn default_min_zeta() -> f64 {
    1e-3
}

fn default_ppd() -> f64 {
    16.0
}
fn default_zetas() -> Vec<f64> {
    vec![0.01, 0.003, 0.03, 0.1, 0.3, 1.0]
}
fn default_low() -> f64 {
    0.25
}
fn default_high() -> f64 {
    1.25
}
fn default_emphasis() -> [f64; 2] {
    [100.0, 20_000.0]
}
fn default_outside() -> f64 {
    0.3
}
fn default_max_order() -> usize {
    80
}

impl Default for FitSettings {
    fn default() -> Self {
        Self {
            poles_per_decade: default_ppd(),
            damping_ratios: default_zetas(),
            lowest_pole_fraction: default_low(),
            highest_pole_multiple: default_high(),
            emphasis_hz: default_emphasis(),
            outside_weight: default_outside(),
            max_order: default_max_order(),
            relocation_passes: default_relocation_passes(),
            relocation_iterations: default_relocation_iterations(),
            min_damping_ratio: default_min_zeta(),
            target_max_error_db: default_target_db(),
        }
    }
}
