//! When a run may stop early: its envelope is that of a steady limit cycle.
//!
//! The run keeps the largest |v2| of the wheel's contact velocity over every [`CHUNK`] (the
//! chunk envelope). A chunk shorter than a period of the vibration is no envelope: over
//! 1 ms of a 350 Hz squeal (0.35 periods) the largest |v2| swings with the phase between
//! 0.89 and 1 times the amplitude (0.95 - 1 on the phases the 1 ms grid meets), so a limit
//! cycle of constant amplitude spreads by several times the 1 % tolerance and never counts
//! as steady: every run that squeals below 1 kHz would run its whole duration. So the chunks are taken in blocks of at least one period of the dominant
//! vibration (from the zero-crossing rate over the last analysis window: over the whole run
//! the start-up's ringing of higher modes would count too): the largest |v2| over a whole period is the
//! amplitude of that period, and a periodic signal gives the same value in every block.
//!
//! **Steady** when these period amplitudes spread by less than `steady_tolerance` (relative
//! to the largest) over the last `steady_cycles` periods and over at least the analysis
//! window. The second condition is what makes the stop leave the figures unchanged: the
//! figures are those of the last analysis window, and over that whole window the amplitude
//! of every period is within the tolerance (1 %: 0.09 dB) of every other, so the window is
//! one of the limit cycle's, as a later one would be. A run whose envelope still grows,
//! decays or wanders by more than the tolerance (a beating or irregular vibration) is not
//! steady and runs on; a wrong frequency estimate only makes the test stricter (too high:
//! blocks shorter than a period spread more; too low: more periods are asked for).

/// Envelope chunk length, s.
pub(super) const CHUNK: f64 = 1e-3;

/// Least number of period blocks compared.
const MIN_BLOCKS: usize = 10;

/// Whether the chunk envelope `envelope` (time, largest |v2| of each chunk) is that of a
/// steady limit cycle (see the module doc); `crossings[i]` is the number of zero crossings of
/// v2 up to the end of chunk i.
pub(super) fn is_steady(
    envelope: &[(f64, f64)],
    crossings: &[usize],
    s: &super::SimSettings,
) -> bool {
    let recent = ((s.analysis_window / CHUNK).round() as usize).max(1);
    let n = crossings.len();
    if n <= recent {
        return false;
    }
    let frequency =
        (crossings[n - 1] - crossings[n - 1 - recent]) as f64 / (2.0 * recent as f64 * CHUNK);
    if frequency <= 0.0 {
        return false;
    }
    // Chunks per block: a whole period at least.
    let per_block = ((1.0 / (frequency * CHUNK)).ceil() as usize).max(1);
    let span = (s.steady_cycles as f64 / frequency).max(s.analysis_window);
    let blocks = ((span / (CHUNK * per_block as f64)).ceil() as usize).max(MIN_BLOCKS);
    let chunks = blocks * per_block;
    if envelope.len() < chunks + 1 {
        return false;
    }
    let tail = &envelope[envelope.len() - chunks..];
    let (lo, hi) = tail
        .chunks_exact(per_block)
        .map(|block| block.iter().fold(0.0f64, |m, &(_, e)| m.max(e)))
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), e| {
            (lo.min(e), hi.max(e))
        });
    hi > 0.0 && (hi - lo) / hi < s.steady_tolerance
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SimSettings;

    const SAMPLE_RATE: f64 = 200e3;

    /// The chunk envelope and zero-crossing count of `v(t)` as the integrator keeps them,
    /// over `duration` s.
    fn envelope_of(v: impl Fn(f64) -> f64, duration: f64) -> (Vec<(f64, f64)>, Vec<usize>) {
        let chunk_len = (CHUNK * SAMPLE_RATE).round() as usize;
        let steps = (duration * SAMPLE_RATE).round() as usize;
        let (mut envelope, mut chunk_max, mut crossings, mut last) = (Vec::new(), 0.0f64, 0, 0.0);
        let mut counts = Vec::new();
        for k in 1..=steps {
            let t = k as f64 / SAMPLE_RATE;
            let x: f64 = v(t);
            chunk_max = chunk_max.max(x.abs());
            if (x > 0.0) != (last > 0.0) {
                crossings += 1;
            }
            last = x;
            if k % chunk_len == 0 {
                envelope.push((t, chunk_max));
                counts.push(crossings);
                chunk_max = 0.0;
            }
        }
        (envelope, counts)
    }

    fn steady(v: impl Fn(f64) -> f64, duration: f64) -> bool {
        let (envelope, crossings) = envelope_of(v, duration);
        is_steady(&envelope, &crossings, &SimSettings::default())
    }

    /// A limit cycle of constant amplitude at 350 Hz (the case study's squeal) is steady,
    /// although its 1 ms chunk maxima spread by 5 %, five times the tolerance (checked here:
    /// the case the chunk envelope alone missed).
    #[test]
    fn constant_low_frequency_cycle_is_steady() {
        let v = |t: f64| 0.1 * (std::f64::consts::TAU * 350.0 * t).sin();
        let (envelope, _) = envelope_of(v, 0.6);
        let tail = &envelope[envelope.len() - 300..];
        let lo = tail.iter().map(|e| e.1).fold(f64::INFINITY, f64::min);
        assert!(lo < 0.96 * 0.1, "chunk maxima down to {lo}");
        assert!(steady(v, 0.6));
    }

    /// An envelope growing as exp(sigma t) changes over the compared span T by
    /// 1 - exp(-sigma T) relative to its largest value: steady exactly when that is below
    /// the tolerance. T is the larger of 100 periods (0.286 s at 350 Hz, rounded up to whole
    /// blocks of 3 chunks: 0.288 s) and the window (0.2 s). Growth rates 10 % either side of
    /// the threshold are told apart (the sampled maxima sit within 1e-4 of the closed form).
    #[test]
    fn growing_cycle_is_steady_only_below_the_tolerance() {
        let tolerance = SimSettings::default().steady_tolerance;
        let span = 96.0 * 3.0 * CHUNK;
        let threshold = -(1.0 - tolerance).ln() / span;
        for (factor, expected) in [(0.9, true), (1.1, false), (5.0, false)] {
            let sigma = factor * threshold;
            let v = |t: f64| 0.1 * (sigma * t).exp() * (std::f64::consts::TAU * 350.0 * t).sin();
            assert_eq!(steady(v, 0.8), expected, "sigma = {factor} x threshold");
        }
    }

    /// A decaying cycle (a quenched squeal ringing down) is not steady, however slowly it
    /// decays above the tolerance; a beat (two close tones) is not steady either.
    #[test]
    fn decaying_and_beating_cycles_run_on() {
        let decaying = |t: f64| 0.1 * (-0.5 * t).exp() * (std::f64::consts::TAU * 350.0 * t).sin();
        assert!(!steady(decaying, 0.8));
        let beat = |t: f64| {
            let w = std::f64::consts::TAU * t;
            0.1 * (350.0 * w).sin() + 0.01 * (356.0 * w).sin()
        };
        assert!(!steady(beat, 0.8));
    }

    /// The compared span is at least the analysis window, even where 100 periods are
    /// shorter: a 5 kHz cycle that was still growing 0.1 s ago is not steady, although its
    /// last 100 periods (20 ms) are flat.
    #[test]
    fn span_covers_the_analysis_window() {
        let v = |t: f64| {
            let amplitude = if t < 0.5 { 0.05 + 0.1 * t } else { 0.1 };
            amplitude * (std::f64::consts::TAU * 5000.0 * t).sin()
        };
        assert!(!steady(v, 0.6));
        assert!(steady(v, 0.75));
    }
}
