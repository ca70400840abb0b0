//! The drive voltage (paper Eq 18, with a bias).
//!
//! ```text
//! V(t) = V_bias + V0 sin(2 pi f0 t)                                    (Eq 18)
//! ```
//!
//! A stack may only see 0-100 V (Table 7), so a sine needs a bias: by default the middle of
//! the allowed range, so that bias + V0 <= V_max and bias - V0 >= V_min allow the largest V0
//! (50 V for 0-100 V). Only the AC part drives the dither; the bias gives a constant force
//! (a stack) or a constant moment (a patch) whose static response a linear structure
//! superposes without changing velocities, so the simulation uses [`Drive::dither_part`]
//! and the limit check adds the static part back.
//!
//! A second kind, band-limited random dither, is a multisine: `components` tones evenly spread
//! over f0 (1 +- relative_bandwidth / 2), each of amplitude V0 / components, with phases drawn
//! from a seeded ChaCha8 generator. Its peak can never exceed V0 (so the same linear voltage
//! constraints hold) but its RMS is only V0 / sqrt(2 components), against V0 / sqrt(2) for the
//! sine: compare the two at equal effort, not at equal V0.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::problem::actuators::DriveInput;

/// A sinusoidal drive with a bias (Eq 18).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriveSignal {
    /// DC bias V_bias, V.
    pub bias: f64,
    /// Amplitude V0 of the AC part, V.
    pub amplitude: f64,
    /// Dither frequency f0, Hz.
    pub frequency: f64,
}

impl DriveSignal {
    /// A sine biased at the middle of `voltage_range` ([min, max], V).
    pub fn mid_range(voltage_range: [f64; 2], amplitude: f64, frequency: f64) -> Self {
        Self {
            bias: 0.5 * (voltage_range[0] + voltage_range[1]),
            amplitude,
            frequency,
        }
    }

    /// V(t) = V_bias + V0 sin(2 pi f0 t), V.
    pub fn voltage(&self, t: f64) -> f64 {
        self.bias + self.dither_part(t)
    }

    /// The AC part V0 sin(2 pi f0 t), V: what drives the dither.
    pub fn dither_part(&self, t: f64) -> f64 {
        self.amplitude * (std::f64::consts::TAU * self.frequency * t).sin()
    }

    /// Angular frequency omega0 = 2 pi f0, rad/s.
    pub fn angular_frequency(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }
}

/// Band-limited random dither: a multisine of equal-amplitude tones with seeded phases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RandomDither {
    /// DC bias, V.
    pub bias: f64,
    /// Bound of the AC part, V: the sum of the tone amplitudes.
    pub amplitude: f64,
    /// Tone frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// Tone phases, rad.
    pub phases: Vec<f64>,
}

impl RandomDither {
    /// `components` tones over f0 (1 +- relative_bandwidth / 2), phases from `seed`.
    pub fn new(
        bias: f64,
        amplitude: f64,
        centre_frequency: f64,
        relative_bandwidth: f64,
        components: u32,
        seed: u64,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = components.max(1);
        let frequencies: Vec<f64> = (0..n)
            .map(|k| {
                let x = if n == 1 {
                    0.0
                } else {
                    f64::from(k) / f64::from(n - 1) - 0.5
                };
                centre_frequency * (1.0 + relative_bandwidth * x)
            })
            .collect();
        let phases = (0..n)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        Self {
            bias,
            amplitude,
            frequencies,
            phases,
        }
    }

    /// The AC part, V; |value| <= amplitude always.
    pub fn dither_part(&self, t: f64) -> f64 {
        let a = self.amplitude / self.frequencies.len() as f64;
        self.frequencies
            .iter()
            .zip(&self.phases)
            .map(|(f, phi)| a * (std::f64::consts::TAU * f * t + phi).sin())
            .sum()
    }

    /// V(t) = bias + AC part, V.
    pub fn voltage(&self, t: f64) -> f64 {
        self.bias + self.dither_part(t)
    }
}

/// A drive of either kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Drive {
    /// The paper's sine (Eq 18).
    Sine(DriveSignal),
    /// Band-limited random dither.
    Random(RandomDither),
}

impl Drive {
    /// Width of the band the drive's tones span, relative to its (centre) frequency,
    /// dimensionless: 0 for the sine.
    pub fn relative_bandwidth(&self) -> f64 {
        match self {
            Drive::Sine(_) => 0.0,
            Drive::Random(r) => {
                let (low, high) = r
                    .frequencies
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(l, h), &f| (l.min(f), h.max(f)));
                let centre = 0.5 * (low + high);
                if centre > 0.0 {
                    (high - low) / centre
                } else {
                    0.0
                }
            }
        }
    }

    /// The drive of the given form for bias, amplitude V0 (V) and (centre) frequency f0 (Hz).
    pub fn new(kind: &DriveInput, bias: f64, amplitude: f64, frequency: f64) -> Self {
        match kind {
            // A tracking sine is a sine at the frequency it tracks ([`crate::model`] sets it).
            DriveInput::Sine | DriveInput::TrackingSine { .. } => Drive::Sine(DriveSignal {
                bias,
                amplitude,
                frequency,
            }),
            DriveInput::Random {
                relative_bandwidth,
                components,
                seed,
                ..
            } => Drive::Random(RandomDither::new(
                bias,
                amplitude,
                frequency,
                *relative_bandwidth,
                *components,
                *seed,
            )),
        }
    }

    /// V(t), V.
    pub fn voltage(&self, t: f64) -> f64 {
        match self {
            Drive::Sine(s) => s.voltage(t),
            Drive::Random(r) => r.voltage(t),
        }
    }

    /// The AC part, V: the input the simulation applies.
    pub fn dither_part(&self, t: f64) -> f64 {
        match self {
            Drive::Sine(s) => s.dither_part(t),
            Drive::Random(r) => r.dither_part(t),
        }
    }

    /// DC bias, V.
    pub fn bias(&self) -> f64 {
        match self {
            Drive::Sine(s) => s.bias,
            Drive::Random(r) => r.bias,
        }
    }

    /// Bound of the AC part V0, V.
    pub fn amplitude(&self) -> f64 {
        match self {
            Drive::Sine(s) => s.amplitude,
            Drive::Random(r) => r.amplitude,
        }
    }

    /// Reactive power drawn by a capacitance `capacitance` (F), var: sum over tones of
    /// (1/2) C a_k^2 omega_k, i.e. V_rms^2 omega C for a sine (a_k tone amplitudes).
    pub fn reactive_power(&self, capacitance: f64) -> f64 {
        match self {
            Drive::Sine(s) => reactive_power(capacitance, s.amplitude, s.frequency),
            Drive::Random(r) => {
                let a = r.amplitude / r.frequencies.len() as f64;
                r.frequencies
                    .iter()
                    .map(|f| reactive_power(capacitance, a, *f))
                    .sum()
            }
        }
    }

    /// Bound of the current into a capacitance `capacitance` (F), A: sum of C a_k omega_k
    /// (C V0 omega0 for a sine), for sizing the amplifier.
    pub fn peak_current(&self, capacitance: f64) -> f64 {
        match self {
            Drive::Sine(s) => capacitance * s.amplitude * s.angular_frequency(),
            Drive::Random(r) => {
                let a = r.amplitude / r.frequencies.len() as f64;
                r.frequencies
                    .iter()
                    .map(|f| capacitance * a * std::f64::consts::TAU * f)
                    .sum()
            }
        }
    }
}

/// Reactive power of a capacitor under a sine of amplitude `amplitude` (V) at `frequency`
/// (Hz), var: Q = V_rms^2 / X_C = (1/2) C V0^2 omega0. (The instantaneous power
/// V i = (1/2) C V0^2 omega0 sin(2 omega0 t) has the same amplitude; C V0^2 omega0 is twice
/// it, the product of peak voltage and peak current.)
pub fn reactive_power(capacitance: f64, amplitude: f64, frequency: f64) -> f64 {
    0.5 * capacitance * amplitude * amplitude * std::f64::consts::TAU * frequency
}
