//! `[simulation]`: the time integration of the coupled wheel/track/contact system.

use serde::{Deserialize, Serialize};

use super::Validator;

/// Samples per period required at the highest frequency the step must resolve. The dither
/// voltage enters as an exact function of time; ten samples per period keep the linear (first-order
/// hold) interpolation of the contact forces within 2 % in amplitude at that frequency.
pub const SAMPLES_PER_PERIOD: usize = 10;

/// Settings of one time-domain simulation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationInput {
    /// Longest simulated time, s. Default 0.6 s. The run stops earlier when the envelope is
    /// steady or has decayed.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Sample rate of the integrator, Hz. Default 200 kHz. Must be at least
    /// [`SAMPLES_PER_PERIOD`] times the highest dither frequency and band top.
    #[serde(default = "default_sample_rate")]
    pub sample_rate_hz: f64,
    /// Length of the steady part analysed for spectra and levels, at the end of the run, s.
    /// Default 0.2 s (5 Hz resolution).
    #[serde(default = "default_analysis_window")]
    pub analysis_window: f64,
    /// The disturbance that starts the growth.
    #[serde(default)]
    pub disturbance: Disturbance,
    /// Window applied before the FFT. Default Hann.
    #[serde(default)]
    pub window: SpectralWindow,
    /// Number of squeal periods over which the envelope must stay within
    /// `steady_tolerance` for the run to stop early (the span compared is at least the
    /// analysis window as well). Default 100.
    #[serde(default = "default_steady_cycles")]
    pub steady_cycles: usize,
    /// Relative change of the envelope over `steady_cycles` below which it counts as
    /// steady. Default 0.01.
    #[serde(default = "default_steady_tolerance")]
    pub steady_tolerance: f64,
    /// Whether wheel patches turn with the wheel (`src/actuator/rotation.rs`): their
    /// input to a mode with n nodal diameters is modulated at n Omega (Omega = V / r0) and
    /// drives the sin(n theta) partner, which is then kept. Default true: it is the physics,
    /// it costs little (case study: 63 partner modes, about 15 % more run time), and from n
    /// of about 10 up the modulation (43 Hz at 45 km/h) is several periods of the 0.2 s
    /// analysis window and moves the dither tone off the lightly damped resonances. `false` freezes the patches
    /// at their angles at t = 0 (the paper's model), for comparison.
    #[serde(default = "default_patch_rotation")]
    pub patch_rotation: bool,
}

/// The initial disturbance at the contact.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Disturbance {
    /// A lateral impulse at the contact at t = 0 (N s), applied equal and opposite to wheel
    /// and rail.
    Impulse {
        /// Lateral impulse, N s. Default 0.01 N s.
        #[serde(default = "default_impulse")]
        lateral_impulse: f64,
    },
    /// A seeded white lateral force at the contact over the first `duration` seconds.
    Random {
        /// RMS force, N.
        rms_force: f64,
        /// How long the force acts, s.
        duration: f64,
    },
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance::Impulse {
            lateral_impulse: default_impulse(),
        }
    }
}

/// The window of the spectral analysis.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectralWindow {
    /// Hann window (default): sidelobes fall fast, a tone's level is corrected by the
    /// window's coherent gain.
    #[default]
    Hann,
    /// Flat-top window: tone levels within 0.01 dB wherever the tone falls between bins.
    FlatTop,
    /// No window.
    Rectangular,
}

fn default_duration() -> f64 {
    0.6
}
fn default_sample_rate() -> f64 {
    200e3
}
fn default_analysis_window() -> f64 {
    0.2
}
fn default_steady_cycles() -> usize {
    100
}
fn default_steady_tolerance() -> f64 {
    0.01
}
fn default_patch_rotation() -> bool {
    true
}
fn default_impulse() -> f64 {
    0.01
}

impl Default for SimulationInput {
    fn default() -> Self {
        Self {
            duration: default_duration(),
            sample_rate_hz: default_sample_rate(),
            analysis_window: default_analysis_window(),
            disturbance: Disturbance::default(),
            window: SpectralWindow::default(),
            steady_cycles: default_steady_cycles(),
            steady_tolerance: default_steady_tolerance(),
            patch_rotation: default_patch_rotation(),
        }
    }
}

impl SimulationInput {
    /// The integrator's sample rate, Hz.
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate_hz
    }

    /// The time step, s.
    pub fn time_step(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        v.positive("duration", self.duration, "s");
        v.positive("sample_rate_hz", self.sample_rate_hz, "Hz");
        v.positive("analysis_window", self.analysis_window, "s");
        if self.analysis_window.is_finite()
            && self.duration.is_finite()
            && self.analysis_window >= self.duration
        {
            v.fail(
                "analysis_window",
                format!(
                    "an analysis window shorter than the duration ({} s)",
                    self.duration
                ),
                format!("{} s", self.analysis_window),
            );
        }
        if self.steady_cycles == 0 {
            v.fail("steady_cycles", "a positive number of cycles", 0);
        }
        v.in_range(
            "steady_tolerance",
            self.steady_tolerance,
            1e-6,
            0.5,
            "(relative)",
        );
        match &self.disturbance {
            Disturbance::Impulse { lateral_impulse } => v.section("disturbance", |v| {
                v.positive("lateral_impulse", *lateral_impulse, "N s")
            }),
            Disturbance::Random {
                rms_force,
                duration,
            } => v.section("disturbance", |v| {
                v.positive("rms_force", *rms_force, "N");
                v.positive("duration", *duration, "s");
            }),
        }
    }
}
