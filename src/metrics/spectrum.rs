//! Windowed narrow-band spectra of a pressure signal, calibrated for tones and for bands.
//!
//! Scaling. With window w[n] of length N, coherent gain CG = Σw/N and the discrete spectrum
//! X_k = Σ w[n] p[n] e^{−2πikn/N}, each bin holds the mean-square pressure
//!
//! ```text
//! P_k = 2 |X_k|² / (N · CG)²      (0 < k < N/2;  no factor 2 at DC and Nyquist)
//! ```
//!
//! so a tone of RMS p_rms centred on a bin gives P_k = p_rms² (level 20 log₁₀(p_rms/p_ref)):
//! tone levels are amplitude-correct (Hann: up to 1.42 dB low for a tone midway between
//! bins; flat-top: within 0.02 dB). A band total is Σ P_k / ENBW over the bins of the band,
//! with the noise-equivalent bandwidth ENBW = N Σw² / (Σw)² in bins (Hann 1.5, flat-top
//! 3.77, rectangular 1): for a broadband signal the total over all bins equals the time-domain
//! mean square (Parseval), and a tone's power is counted once, whatever the window.

use std::f64::consts::PI;
use std::ops::Range;
use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};

use super::levels::power_to_db;
use super::thirds::bins_between;
use super::{MetricsError, Weighting};

/// The window applied before the FFT (periodic, "DFT-even" forms).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Window {
    /// Hann, w = ½ − ½ cos(2πn/N): coherent gain 0.5, ENBW 1.5 bins. Default.
    #[default]
    Hann,
    /// Five-term flat-top (the coefficients of Matlab's `flattopwin`, close to the FTSRS
    /// window of Heinzel, Rüdiger and Schilling 2002, "Spectrum and spectral density
    /// estimation by the DFT"): tone levels within 0.02 dB anywhere between bins; ENBW 3.77
    /// bins.
    FlatTop,
    /// Rectangular (no window): ENBW 1 bin, strong leakage.
    Rectangular,
}

impl From<crate::problem::simulation::SpectralWindow> for Window {
    fn from(w: crate::problem::simulation::SpectralWindow) -> Self {
        use crate::problem::simulation::SpectralWindow as S;
        match w {
            S::Hann => Window::Hann,
            S::FlatTop => Window::FlatTop,
            S::Rectangular => Window::Rectangular,
        }
    }
}

/// Flat-top coefficients a₀..a₄ (Matlab `flattopwin`).
const FLAT_TOP: [f64; 5] = [
    0.215_578_95,
    0.416_631_58,
    0.277_263_158,
    0.083_578_947,
    0.006_947_368,
];

impl Window {
    /// The N window coefficients.
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        let step = 2.0 * PI / n.max(1) as f64;
        (0..n)
            .map(|i| {
                let x = step * i as f64;
                match self {
                    Window::Hann => 0.5 - 0.5 * x.cos(),
                    Window::FlatTop => FLAT_TOP
                        .iter()
                        .enumerate()
                        .map(|(k, a)| {
                            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                            sign * a * (k as f64 * x).cos()
                        })
                        .sum(),
                    Window::Rectangular => 1.0,
                }
            })
            .collect()
    }

    /// Half-width of the main lobe, bins (rounded up): bins this close to a peak belong to
    /// the peak.
    pub fn main_lobe_bins(self) -> usize {
        match self {
            Window::Hann => 2,
            Window::FlatTop => 5,
            Window::Rectangular => 1,
        }
    }
}

/// A one-sided narrow-band spectrum.
///
/// Scaling: with window `w[n]` of length N and `X_k = Σ w[n] p[n] e^{−2πikn/N}`, bin k holds
/// P_k = 2|X_k|²/(Σw)² Pa² (no factor 2 at DC and Nyquist): a tone of RMS p_rms on a bin
/// reads P_k = p_rms² (coherent-gain correction). A band's mean square is Σ P_k / ENBW over
/// its bins, ENBW = N Σw²/(Σw)² bins (noise-equivalent bandwidth), which equals the
/// time-domain mean square for broadband signals and counts a tone once.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin spacing fs/N, Hz; bin k is at k · step.
    pub frequency_step_hz: f64,
    /// Tone-calibrated mean-square pressure per bin P_k, Pa², bins 0 ..= N/2.
    pub power: Vec<f64>,
    /// Noise-equivalent bandwidth of the window, bins.
    pub enbw_bins: f64,
    /// The window used.
    pub window: Window,
}

impl Spectrum {
    /// Frequency of bin `k`, Hz.
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.frequency_step_hz
    }

    /// The window's main lobe and one bin, Hz: bins this close to a line belong to it.
    pub fn line_guard_hz(&self) -> f64 {
        (self.window.main_lobe_bins() + 1) as f64 * self.frequency_step_hz
    }

    /// Level of bin `k`, dB re 20 µPa.
    pub fn level_db(&self, k: usize) -> f64 {
        power_to_db(self.power.get(k).copied().unwrap_or(0.0))
    }

    /// Levels of all bins, dB re 20 µPa.
    pub fn levels_db(&self) -> Vec<f64> {
        self.power.iter().map(|&p| power_to_db(p)).collect()
    }

    /// Bins with `low ≤ f ≤ high` (Hz).
    pub fn bins_in(&self, low: f64, high: f64) -> Range<usize> {
        bins_between(
            low,
            high * (1.0 + 1e-12),
            self.frequency_step_hz,
            self.power.len(),
        )
    }

    /// Mean-square pressure in the bins `bins` under `weighting`: Σ g(f_k) P_k / ENBW, Pa².
    pub fn band_power(&self, bins: impl Iterator<Item = usize>, weighting: Weighting) -> f64 {
        let sum: f64 = bins
            .filter_map(|k| {
                self.power
                    .get(k)
                    .map(|p| p * weighting.power_gain(self.frequency(k)))
            })
            .sum();
        sum / self.enbw_bins
    }
}

/// Computes spectra, keeping the FFT plans and window of the last length used (one analyser
/// per thread; it is cheap to create).
pub struct SpectrumAnalyzer {
    planner: RealFftPlanner<f64>,
    plan: Option<Arc<dyn RealToComplex<f64>>>,
    window: Option<(Window, Vec<f64>)>,
}

impl std::fmt::Debug for SpectrumAnalyzer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectrumAnalyzer")
            .field("length", &self.plan.as_ref().map(|p| p.len()))
            .finish_non_exhaustive()
    }
}

impl Default for SpectrumAnalyzer {
    fn default() -> Self {
        Self::new()
    }
}

impl SpectrumAnalyzer {
    /// An analyser with no plan yet.
    pub fn new() -> Self {
        Self {
            planner: RealFftPlanner::new(),
            plan: None,
            window: None,
        }
    }

    /// The spectrum of the whole of `signal` (Pa) sampled at `sample_rate` (Hz), one FFT of
    /// its length, windowed with `window`.
    pub fn spectrum(
        &mut self,
        signal: &[f64],
        sample_rate: f64,
        window: Window,
    ) -> Result<Spectrum, MetricsError> {
        let n = signal.len();
        if n < 2 {
            return Err(MetricsError::TooShort {
                samples: n,
                needed: 2,
            });
        }
        if !(sample_rate.is_finite() && sample_rate > 0.0) {
            return Err(MetricsError::input(
                "sample rate",
                "positive, Hz",
                sample_rate,
            ));
        }
        if !signal.iter().all(|x| x.is_finite()) {
            return Err(MetricsError::input(
                "pressure signal",
                "finite samples, Pa",
                "a non-finite sample",
            ));
        }
        let plan = match &self.plan {
            Some(p) if p.len() == n => Arc::clone(p),
            _ => {
                let p = self.planner.plan_fft_forward(n);
                self.plan = Some(Arc::clone(&p));
                p
            }
        };
        let w = match &self.window {
            Some((kind, w)) if *kind == window && w.len() == n => w,
            _ => &self.window.insert((window, window.coefficients(n))).1,
        };
        let sum: f64 = w.iter().sum();
        let sum_sq: f64 = w.iter().map(|x| x * x).sum();
        // realfft overwrites its input: window into a fresh buffer.
        let mut input: Vec<f64> = signal.iter().zip(w).map(|(x, w)| x * w).collect();
        let mut output = plan.make_output_vec();
        plan.process(&mut input, &mut output)
            .map_err(|e| MetricsError::Fft(e.to_string()))?;
        let last = output.len() - 1;
        let even = n.is_multiple_of(2);
        let power = output
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let one_sided = if k == 0 || (even && k == last) {
                    1.0
                } else {
                    2.0
                };
                one_sided * c.norm_sqr() / (sum * sum)
            })
            .collect();
        Ok(Spectrum {
            frequency_step_hz: sample_rate / n as f64,
            power,
            enbw_bins: n as f64 * sum_sq / (sum * sum),
            window,
        })
    }
}
