//! The exact lines of a sine dither, fitted and taken out of the signal.
//!
//! A sine drive at f0 into a structure that does not change in time (a rail stack, a stack
//! row, patches frozen at t = 0) makes a forced response at f0 and, through the friction's
//! nonlinearity, at its harmonics k f0, and at no other frequency: those lines are the
//! dither's tone, and their frequencies are known exactly. Fitting them by least squares and
//! subtracting them leaves the squeal's own spectrum, even where one of its harmonics lies a
//! few bins from a line, which no band left out of a spectrum can do: a Hann window's side
//! lobes are still −63 dB at 10 bins (Harris 1978, Proc. IEEE 66(1), Table I), so a tone
//! 80 dB above a squeal harmonic buries it that far off.
//!
//! **The model of line k** over the analysed window of length T, with τ = (t − t_mid)/T in
//! [−½, ½] and ω_k = 2π k f0:
//!
//! ```text
//! (a0 + a1 τ) cos(ω_k t) + (b0 + b1 τ) sin(ω_k t)
//! ```
//!
//! The drift terms a1, b1 are there because the tone is not yet steady in every run: a
//! wheel mode with ζ = 1e-4 near f0 builds its forced response up over 1/(ζ ω) ≈ 0.9 s at
//! 1.7 kHz, as long as the run, so its amplitude changes across the window; a constant-
//! amplitude fit would leave that change beside the line, in the bins next to it.
//!
//! The four coefficients of each line solve the Hann-weighted normal equations (weights
//! w = ½ − ½ cos 2πn/N, never negative, whatever window the spectrum uses). Lines are fitted
//! one at a time: two lines are at least f0 ≥ 1 kHz apart, 180 bins of the case study's
//! 5.6 Hz, where the weighted basis functions of one are orthogonal to the other's to far
//! below round-off of the levels that matter.

use std::f64::consts::PI;

use nalgebra::{Matrix4, Vector4};

use super::Window;

/// Samples between exact resets of the phasor recurrence (it loses about two ulps a step).
const RESYNC_SAMPLES: usize = 1024;

/// One fitted line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedLine {
    /// Frequency, Hz (k f0, exact).
    pub frequency_hz: f64,
    /// RMS of the fitted line over the window, Pa.
    pub rms: f64,
}

/// Fits the lines k f0 (k = 1, 2, ... while k f0 ≤ `top_hz` and below the Nyquist
/// frequency) to `signal` (sampled at `sample_rate`, Hz) and subtracts them in place.
/// Returns the lines fitted. Nothing is fitted if f0 is not positive and finite or the
/// signal is shorter than 8 samples.
pub fn subtract_harmonics(
    signal: &mut [f64],
    sample_rate: f64,
    fundamental_hz: f64,
    top_hz: f64,
) -> Vec<FittedLine> {
    let n = signal.len();
    if !(fundamental_hz.is_finite() && fundamental_hz > 0.0) || n < 8 {
        return Vec::new();
    }
    let nyquist = 0.5 * sample_rate;
    let weights = Window::Hann.coefficients(n);
    let drift: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64 - 0.5).collect();
    let mut lines = Vec::new();
    let mut basis = vec![[0.0; 4]; n];
    for k in 1.. {
        let frequency_hz = k as f64 * fundamental_hz;
        if frequency_hz > top_hz || frequency_hz >= nyquist {
            break;
        }
        let omega = 2.0 * PI * frequency_hz / sample_rate;
        let (step_sin, step_cos) = omega.sin_cos();
        let (mut s, mut c) = (0.0, 1.0);
        let mut gram = Matrix4::<f64>::zeros();
        let mut rhs = Vector4::<f64>::zeros();
        for (i, row) in basis.iter_mut().enumerate() {
            // The phasor advances by one complex product a sample and is reset to its exact
            // value every RESYNC_SAMPLES: within about 1e-13 of sin_cos at every sample,
            // at a fifth of its cost.
            if i % RESYNC_SAMPLES == 0 {
                (s, c) = (omega * i as f64).sin_cos();
            }
            *row = [c, drift[i] * c, s, drift[i] * s];
            (s, c) = (s * step_cos + c * step_sin, c * step_cos - s * step_sin);
            let w = weights[i];
            for a in 0..4 {
                rhs[a] += w * row[a] * signal[i];
                for b in a..4 {
                    gram[(a, b)] += w * row[a] * row[b];
                }
            }
        }
        gram.fill_lower_triangle_with_upper_triangle();
        let Some(coefficients) = gram.cholesky().map(|c| c.solve(&rhs)) else {
            continue;
        };
        let mut mean_square = 0.0;
        for (x, row) in signal.iter_mut().zip(&basis) {
            let fitted: f64 = row
                .iter()
                .zip(coefficients.iter())
                .map(|(b, c)| b * c)
                .sum();
            *x -= fitted;
            mean_square += fitted * fitted;
        }
        lines.push(FittedLine {
            frequency_hz,
            rms: (mean_square / n as f64).sqrt(),
        });
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(rms: f64, growth: f64, frequency: f64, phase: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let tau = (i as f64 + 0.5) / n as f64 - 0.5;
                let t = i as f64 / fs;
                rms * 2f64.sqrt() * (1.0 + growth * tau) * (2.0 * PI * frequency * t + phase).sin()
            })
            .collect()
    }

    /// Lines of the model (a steady one, a growing one) are taken out to round-off, and a
    /// line the model does not hold (36 Hz off, 6.4 bins) is left: its mean square after
    /// the subtraction is within 0.1 % of its own (its projection on the fitted basis is the
    /// Hann transform 6.4 bins off, about −50 dB in amplitude).
    #[test]
    fn the_lines_go_and_what_is_beside_them_stays() {
        let (fs, n) = (200_000.0, 35_600); // 0.178 s: the case study's window, 5.6 Hz bins
        let f0 = 1716.0;
        let tone = line(1.0, 0.0, f0, 0.3, fs, n);
        let second = line(0.1, 0.8, 2.0 * f0, 1.1, fs, n);
        let beside = line(1e-3, 0.0, f0 + 36.0, 0.7, fs, n);
        let mut p: Vec<f64> = (0..n).map(|i| tone[i] + second[i] + beside[i]).collect();
        let lines = subtract_harmonics(&mut p, fs, f0, 20_000.0);
        assert_eq!(lines.len(), 11);
        // 305.4 periods in the window: the fitted line's RMS over it differs from the
        // sinusoid's by up to 1 / (4 pi 305) = 2.6e-4 (the part period).
        assert!((lines[0].rms - 1.0).abs() < 3e-4, "{:?}", lines[0]);
        let residual: f64 = p
            .iter()
            .zip(&beside)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>();
        let own: f64 = beside.iter().map(|y| y * y).sum();
        assert!(residual < 1e-3 * own, "residual {residual:e} of {own:e}");
    }
}
