//! The dither's own tone, told apart from the squeal.
//!
//! A dither drive at f0 makes the wheel (and so the receiver) vibrate at f0 whether or not
//! it quenches the squeal, and the friction force, which reverses with the slip, adds the
//! harmonics k f0. That tone is a forced response, not a self-excited one: it is never
//! squeal, but it is noise at the receiver. [`split`] computes the headline figures both
//! with and without it, so a report can say "the squeal is quenched, and the dither itself
//! is this loud" — the paper's comparisons (Figs 17-20, 23-24) are of the squeal, its
//! microphones stop at 4 kHz (Sec 2).
//!
//! **Which bins are the tone.** Those within ±1/24 octave (±2.9 %) of f0 and of each
//! harmonic k f0 in the band (of the band k f0 (1 ± w/2) for a random drive of relative
//! width w, [`DitherBand`]), and at least the window's main lobe + 1 bins either side. The
//! dither's frequency is exact (the drive is a known function of time), so its bins are
//! known; what has to be excluded is the leakage. A Hann window's side lobes fall 18 dB per
//! octave of bin distance from −31.5 dB at 2.5 bins (Harris 1978, Proc. IEEE 66(1), Table
//! I); at 1/24 octave of 10 kHz, 290 Hz or 52 bins at the case study's 5.5 Hz resolution,
//! the leakage is about −110 dB below the tone, below any squeal level of interest.

use serde::{Deserialize, Serialize};

use super::levels::{peak_among, power_to_db, prominence_db};
use super::spectrum::Spectrum;
use super::Weighting;

/// Half-width of the band excluded around the dither tone and each harmonic, octaves.
pub const TONE_HALF_WIDTH_OCTAVES: f64 = 1.0 / 24.0;

/// Whether the headline figures (peak and total SPL, the optimiser's objectives) count the
/// dither's own tone (`[radiation] dither_tone`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DitherTone {
    /// The tone counts: the figures are what the receiver hears (default).
    #[default]
    Counted,
    /// The tone and its harmonics are left out: the figures are the squeal's alone, as the
    /// paper compares them.
    Excluded,
}

/// Peak and total figures of a spectrum under one treatment of the tone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Headline {
    /// Largest narrow-band level, dB re 20 µPa.
    pub peak_spl_db: f64,
    /// Its frequency, Hz.
    pub peak_frequency_hz: f64,
    /// Total over the band, unweighted, dB re 20 µPa.
    pub total_spl_db: f64,
    /// Total over the band, A-weighted, dB(A).
    pub total_spl_dba: f64,
}

impl Headline {
    /// The total SPL under `weighting`, dB.
    pub fn total(&self, weighting: Weighting) -> f64 {
        match weighting {
            Weighting::A => self.total_spl_dba,
            Weighting::Z => self.total_spl_db,
        }
    }
}

/// The dither tone and the figures with and without it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DitherToneFigures {
    /// Dither frequency f0, Hz.
    pub frequency_hz: f64,
    /// Level of the tone: the largest bin of the excluded bands around f0 and its
    /// harmonics, dB re 20 µPa (a harmonic can be louder than f0 where it meets a wheel mode).
    pub tone_spl_db: f64,
    /// Frequency of that bin, Hz.
    pub tone_peak_frequency_hz: f64,
    /// Whether the headline figures of the metrics count the tone.
    pub counted: bool,
    /// Figures over the whole band, tone included.
    pub with_tone: Headline,
    /// Figures with the tone and its harmonics left out: the squeal's.
    pub without_tone: Headline,
    /// Prominence of the peak without the tone over its octave neighbourhood, dB: what
    /// decides whether there is squeal under dither.
    pub squeal_prominence_db: f64,
}

/// Where the dither drives the structure: its (centre) frequency f0 and the width of its
/// band relative to f0 (0 for the sine of Eq 18; a band-limited random drive spreads its
/// tones over f0 (1 +- relative_bandwidth / 2)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DitherBand {
    /// (Centre) frequency f0, Hz.
    pub frequency_hz: f64,
    /// Band width relative to f0, dimensionless.
    pub relative_bandwidth: f64,
}

impl DitherBand {
    /// The sine at `frequency_hz`.
    pub fn tone(frequency_hz: f64) -> Self {
        Self {
            frequency_hz,
            relative_bandwidth: 0.0,
        }
    }

    /// Whether bin `k` belongs to the dither or one of its harmonics: within the band
    /// k f0 (1 +- relative_bandwidth / 2) widened by 1/24 octave of leakage either side.
    fn holds(&self, spectrum: &Spectrum, k: usize) -> bool {
        let guard = (spectrum.window.main_lobe_bins() + 1) as f64 * spectrum.frequency_step_hz;
        self.covers(spectrum.frequency(k), guard)
    }

    /// Whether the frequency `frequency_hz` falls in the band left out around f0 or one of
    /// its harmonics, the band being at least `guard_hz` either side (the window's main
    /// lobe and one bin).
    pub fn covers(&self, frequency_hz: f64, guard_hz: f64) -> bool {
        let harmonic = (frequency_hz / self.frequency_hz).round().max(1.0);
        let centre = harmonic * self.frequency_hz;
        let spread = 0.5 * self.relative_bandwidth + (2f64.powf(TONE_HALF_WIDTH_OCTAVES) - 1.0);
        (frequency_hz - centre).abs() <= (centre * spread).max(guard_hz)
    }
}

/// The figures of `spectrum` over `[low, high]` Hz with and without the dither `dither`
/// (f0 > 0). `None` if the band holds no bin of the tone or none outside it.
pub fn split(
    spectrum: &Spectrum,
    low: f64,
    high: f64,
    dither: DitherBand,
    counted: bool,
) -> Option<DitherToneFigures> {
    let band = spectrum.bins_in(low, high);
    let outside = || band.clone().filter(|&k| !dither.holds(spectrum, k));
    let all = peak_among(spectrum, band.clone())?;
    let rest = peak_among(spectrum, outside())?;
    let tone = peak_among(
        spectrum,
        band.clone().filter(|&k| dither.holds(spectrum, k)),
    )?;
    let total =
        |bins: &mut dyn Iterator<Item = usize>, w| power_to_db(spectrum.band_power(bins, w));
    Some(DitherToneFigures {
        frequency_hz: dither.frequency_hz,
        tone_spl_db: tone.level_db,
        tone_peak_frequency_hz: tone.frequency_hz,
        counted,
        with_tone: Headline {
            peak_spl_db: all.level_db,
            peak_frequency_hz: all.frequency_hz,
            total_spl_db: total(&mut band.clone(), Weighting::Z),
            total_spl_dba: total(&mut band.clone(), Weighting::A),
        },
        without_tone: Headline {
            peak_spl_db: rest.level_db,
            peak_frequency_hz: rest.frequency_hz,
            total_spl_db: total(&mut outside(), Weighting::Z),
            total_spl_dba: total(&mut outside(), Weighting::A),
        },
        squeal_prominence_db: prominence_db(spectrum, rest.bin),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_band_covers_f0_and_its_harmonics_within_a_24th_of_an_octave() {
        // 2^(1/24) - 1 = 2.93 %: the case study's squeal harmonic at 1747 Hz is in the band
        // of f0 = 1716 Hz (1.8 % away) and of its harmonic 2 f0 = 3432 Hz only near 3494 Hz.
        let sine = DitherBand::tone(1716.0);
        assert!(sine.covers(1747.0, 16.6));
        assert!(sine.covers(1716.0 * 1.029, 16.6));
        assert!(!sine.covers(1716.0 * 1.030, 16.6));
        assert!(sine.covers(3494.0, 16.6));
        assert!(!sine.covers(1000.0, 16.6));
        // Below 1/24 octave the guard decides: 16.6 Hz is 3 bins of 5.5 Hz at 100 Hz.
        let low = DitherBand::tone(100.0);
        assert!(low.covers(116.0, 16.6) && !low.covers(117.0, 16.6));
    }
}
