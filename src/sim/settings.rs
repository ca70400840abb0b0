//! Settings of one time-domain run, with documented defaults.

/// How a run is integrated, started and stopped.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimSettings {
    /// Sample rate of the integrator, Hz. Default 200 kHz.
    pub sample_rate: f64,
    /// Longest simulated time, s. Default 0.6 s.
    pub duration: f64,
    /// Length of the steady part kept at full rate for spectra, s. Default 0.2 s.
    pub analysis_window: f64,
    /// Lateral impulse at the contact at t = 0, N s (equal and opposite on wheel and rail).
    /// Default 0.01 N s.
    pub initial_impulse: f64,
    /// Seeded random lateral force at the contact: (RMS force N, duration s). Default none.
    pub random_force: Option<(f64, f64)>,
    /// Seed of the random force.
    pub seed: u64,
    /// Periods of the dominant vibration over which the envelope (the amplitude of each
    /// period) must stay within `steady_tolerance` for an early stop; the span is at least
    /// the analysis window (`steady.rs`). Default 100.
    pub steady_cycles: usize,
    /// Relative spread of the envelope that counts as steady. Default 0.01.
    pub steady_tolerance: f64,
    /// Whether to stop early when the envelope is steady. Default true.
    pub stop_when_steady: bool,
    /// Record the wheel's modal accelerations over the analysis window (for radiation).
    /// Default true.
    pub record_modal_accelerations: bool,
    /// Largest number of points of the decimated whole-run history. Default 20 000.
    pub history_points: usize,
    /// Wheel lateral contact velocity beyond which the run counts as diverged, m/s.
    /// Default 50 m/s (no wheel vibrates like that).
    pub divergence_velocity: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            sample_rate: 200e3,
            duration: 0.6,
            analysis_window: 0.2,
            initial_impulse: 0.01,
            random_force: None,
            seed: 1,
            steady_cycles: 100,
            steady_tolerance: 0.01,
            stop_when_steady: true,
            record_modal_accelerations: true,
            history_points: 20_000,
            divergence_velocity: 50.0,
        }
    }
}

impl SimSettings {
    /// The time step, s.
    pub fn time_step(&self) -> f64 {
        1.0 / self.sample_rate
    }
}
