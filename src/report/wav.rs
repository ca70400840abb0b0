//! Audio: radiated pressure time series as WAV files, so designs can be compared by ear.
//!
//! * Signal: the pressure at the receiver over the steady part of the run, once the sound of
//!   the whole wheel face has arrived ([`crate::radiation::Radiator::settled_sample`]): the
//!   start-up of the retarded-time sum, the nearest elements heard before the rest of the face
//!   cancels them, is not in it (it is not sound, and would set the gain).
//! * Rate: every file is written at [`WAV_RATE_HZ`] (48 kHz), whatever the simulation rate.
//!   Resampling is band-limited interpolation with a Blackman-windowed sinc kernel (the
//!   anti-alias low-pass and the interpolation in one step): cut-off
//!   f_c = [`CUTOFF_FRACTION`] · min(f_in, f_out) (0.45 of the lower rate: 21.6 kHz when
//!   decimating to 48 kHz), [`ZERO_CROSSINGS`] zero crossings either side of the kernel centre.
//!   Measured from 100 kHz to 48 kHz (tests/report.rs): flat within 0.002 dB up to 19 kHz,
//!   −0.2 dB at 20 kHz, −27 dB at 23 kHz, −75 dB at 24.1 kHz and below −77 dB above 25 kHz,
//!   so content above the output Nyquist frequency (24 kHz) is removed before it could
//!   alias. An input already at 48 kHz is copied unchanged. The first and last
//!   [`resampler_reach`] output samples, whose kernel reaches past the ends of the input,
//!   are dropped.
//! * Length: the listener's pass-by time T_p, at least [`MIN_DURATION_S`] (3 s): the steady
//!   signal (0.2 s or less) is looped. The loop period P is chosen where the stretch that
//!   follows it best matches the signal's start (largest correlation coefficient over the
//!   crossfade, P searched over the last [`LOOP_SEARCH_S`] of the admissible periods, the
//!   longest on a tie): the loop points are at matching phase. At each seam the signal's
//!   start is crossfaded with the stretch after P over [`CROSSFADE_S`] (75 ms; at most a
//!   third of a short steady signal) with raised-cosine windows of equal gain (w + (1 − w) = 1,
//!   not equal power: the two stretches are in phase, and equal-power windows would raise an
//!   in-phase crossfade by up to 3 dB at its centre). The loop is sample-continuous at the
//!   seam by construction (the stretch after P continues the signal before it), and a
//!   convex blend never exceeds the larger of its two samples.
//! * Edges: the first and last [`FADE_S`] (10 ms) of every file are faded in and out with a
//!   raised cosine, so the start and end of the file do not click.
//! * Level: one common gain for all files of a run (so levels compare by ear): the loudest
//!   steady loop peaks at [`TARGET_PEAK`] of full scale (−6 dBFS); the gain (full scale per
//!   pascal) and each file's duration, RMS and peak pressure are recorded in the report.
//!   Non-finite samples are written as silence.
//! * Format: 32-bit float mono (hound), finalised.

use std::f64::consts::PI;
use std::io::Cursor;

use super::data::{AudioFile, AudioSummary, PressureSignal};
use super::output::safe_file_stem;
use super::ReportError;

/// Sample rate of every WAV file (Hz).
pub const WAV_RATE_HZ: u32 = 48_000;
/// Peak of the loudest file, as a fraction of full scale (−6 dBFS).
pub const TARGET_PEAK: f64 = 0.5;
/// Resampling cut-off as a fraction of the lower of the two rates.
pub const CUTOFF_FRACTION: f64 = 0.45;
/// Fade-in and fade-out duration (s).
pub const FADE_S: f64 = 0.01;
/// Zero crossings of the windowed-sinc kernel on each side of its centre.
pub const ZERO_CROSSINGS: f64 = 24.0;
/// Shortest file (s): long enough to judge by ear.
pub const MIN_DURATION_S: f64 = 3.0;
/// Crossfade at each seam of the steady loop (s).
pub const CROSSFADE_S: f64 = 0.075;
/// Span of loop periods searched for the best seam (s): a period of 20 Hz.
pub const LOOP_SEARCH_S: f64 = 0.05;

/// Output samples at each end of [`resample`]'s result whose kernel reaches past the ends
/// of the input (their level is not the signal's); zero when the rates are equal.
pub fn resampler_reach(from_hz: f64, to_hz: f64) -> usize {
    if from_hz == to_hz || !(from_hz > 0.0 && to_hz > 0.0) {
        return 0;
    }
    let wc = 2.0 * CUTOFF_FRACTION * from_hz.min(to_hz) / from_hz;
    let half_width = ZERO_CROSSINGS / wc; // input samples
    (half_width * to_hz / from_hz).ceil() as usize + 1
}

/// Resample `x` from `from_hz` to `to_hz` by band-limited (windowed-sinc) interpolation:
/// y(t_k) = Σ_n x\[n\] h(t_k − n/f_in) / f_in with h the Blackman-windowed ideal low-pass of
/// cut-off f_c (unit gain at DC). Output length is ⌊len · to/from⌋.
pub fn resample(x: &[f64], from_hz: f64, to_hz: f64) -> Vec<f64> {
    let positive = |r: f64| r.is_finite() && r > 0.0;
    if x.is_empty() || !positive(from_hz) || !positive(to_hz) {
        return Vec::new();
    }
    if from_hz == to_hz {
        return x.to_vec();
    }
    let fc = CUTOFF_FRACTION * from_hz.min(to_hz);
    // Kernel in units of input samples: normalised cut-off and half-width.
    let wc = 2.0 * fc / from_hz; // 2 fc / f_in, ≤ 0.9
    let half_width = ZERO_CROSSINGS / wc;
    let n_out = ((x.len() as f64) * to_hz / from_hz).floor() as usize;
    let ratio = from_hz / to_hz;
    let mut y = Vec::with_capacity(n_out);
    for k in 0..n_out {
        let centre = k as f64 * ratio;
        let first = ((centre - half_width).ceil().max(0.0)) as usize;
        let last = ((centre + half_width).floor() as usize).min(x.len() - 1);
        let mut acc = 0.0;
        if first <= last {
            for (j, &xn) in x[first..=last].iter().enumerate() {
                let d = centre - (first + j) as f64;
                let arg = wc * d;
                let sinc = if arg.abs() < 1e-12 {
                    1.0
                } else {
                    (PI * arg).sin() / (PI * arg)
                };
                // Blackman window over [−half_width, half_width].
                let u = d / half_width;
                let window = 0.42 + 0.5 * (PI * u).cos() + 0.08 * (2.0 * PI * u).cos();
                let sample = if xn.is_finite() { xn } else { 0.0 };
                acc += sample * wc * sinc * window;
            }
        }
        y.push(acc);
    }
    y
}

/// Encoded WAV files of one run and what was done.
#[derive(Debug, Clone)]
pub struct EncodedAudio {
    /// Gain, rate and files.
    pub summary: AudioSummary,
    /// (file name, WAV bytes), in the order of the input signals.
    pub files: Vec<(String, Vec<u8>)>,
}

/// A steady signal looped to a file's length.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyLoop {
    /// The looped pressure (Pa), before the edge fades.
    pub pressure_pa: Vec<f64>,
    /// Loop period, samples (0: no loop, the steady signal was long enough).
    pub period: usize,
    /// Crossfade at each seam, samples.
    pub crossfade: usize,
    /// Correlation coefficient of the two stretches crossfaded.
    pub correlation: f64,
}

/// Loops `steady` to `length` samples with a crossfade of (at most) `crossfade` samples at
/// each seam (module doc): the period P maximises the correlation coefficient between
/// `steady[..X]` and `steady[P..P + X]`; the loop unit is `steady[..P]` with its first X
/// samples blended from `steady[P..P + X]` into `steady[..X]`. A steady signal of
/// `length` samples or more is cut, not looped; one of fewer than 4 samples is kept as it
/// is.
pub fn loop_steady(steady: &[f64], length: usize, crossfade: usize) -> SteadyLoop {
    let n = steady.len();
    // Long enough, or too short to loop (a run that was not physical has no signal).
    if n >= length || n < 4 {
        return SteadyLoop {
            pressure_pa: steady[..n.min(length)].to_vec(),
            period: 0,
            crossfade: 0,
            correlation: 1.0,
        };
    }
    let x = crossfade.min(n / 3).max(1);
    let longest = n - x;
    let search = ((LOOP_SEARCH_S * WAV_RATE_HZ as f64) as usize).max(1);
    let shortest = longest.saturating_sub(search).max(x);
    let head = &steady[..x];
    let head_energy: f64 = head.iter().map(|v| v * v).sum();
    let (mut period, mut best) = (longest, f64::NEG_INFINITY);
    for p in (shortest..=longest).rev() {
        let tail = &steady[p..p + x];
        let (dot, energy) = head
            .iter()
            .zip(tail)
            .fold((0.0, 0.0), |(d, e), (a, b)| (d + a * b, e + b * b));
        let norm = (head_energy * energy).sqrt();
        let rho = if norm > 0.0 { dot / norm } else { 0.0 };
        if rho > best {
            (period, best) = (p, rho);
        }
    }
    let mut unit = steady[..period].to_vec();
    for (k, u) in unit[..x].iter_mut().enumerate() {
        let w = 0.5 - 0.5 * (PI * (k as f64 + 0.5) / x as f64).cos();
        *u = w * *u + (1.0 - w) * steady[period + k];
    }
    let pressure_pa = unit.iter().copied().cycle().take(length).collect();
    SteadyLoop {
        pressure_pa,
        period,
        crossfade: x,
        correlation: best,
    }
}

/// The file's length for a signal, samples at [`WAV_RATE_HZ`]: T_p, at least
/// [`MIN_DURATION_S`].
fn file_length(signal: &PressureSignal) -> usize {
    let duration = signal
        .passby_time_s
        .filter(|t| t.is_finite())
        .map_or(MIN_DURATION_S, |t| t.max(MIN_DURATION_S));
    (duration * WAV_RATE_HZ as f64).round() as usize
}

/// The steady signal at [`WAV_RATE_HZ`], without the resampler's edges.
fn steady_at_wav_rate(signal: &PressureSignal) -> Vec<f64> {
    let rate = WAV_RATE_HZ as f64;
    let mut y = resample(&signal.pressure_pa, signal.sample_rate_hz, rate);
    let reach = resampler_reach(signal.sample_rate_hz, rate);
    if y.len() > 2 * reach {
        y.truncate(y.len() - reach);
        y.drain(..reach);
    } else {
        y.clear();
    }
    y.iter_mut()
        .filter(|v| !v.is_finite())
        .for_each(|v| *v = 0.0);
    y
}

/// Resample all signals to [`WAV_RATE_HZ`], loop each to its file's length (module doc),
/// apply one common gain and encode each as a WAV file named `<label>.wav` (label made
/// file-safe; repeated names get `-2`, `-3`, ...).
pub fn encode_wavs(signals: &[PressureSignal]) -> Result<EncodedAudio, ReportError> {
    let rate = WAV_RATE_HZ as f64;
    let crossfade = (CROSSFADE_S * rate).round() as usize;
    let loops: Vec<(usize, SteadyLoop)> = signals
        .iter()
        .map(|s| {
            let steady = steady_at_wav_rate(s);
            (
                steady.len(),
                loop_steady(&steady, file_length(s), crossfade),
            )
        })
        .collect();
    let peak_of = |y: &[f64]| y.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let peaks: Vec<f64> = loops.iter().map(|(_, l)| peak_of(&l.pressure_pa)).collect();
    let loudest = peaks.iter().copied().fold(0.0, f64::max);
    let gain = if loudest > 0.0 {
        TARGET_PEAK / loudest
    } else {
        1.0
    };

    let mut names: Vec<String> = Vec::new();
    let mut files = Vec::with_capacity(signals.len());
    let mut entries = Vec::with_capacity(signals.len());
    for ((signal, (steady_len, looped)), peak) in signals.iter().zip(&loops).zip(&peaks) {
        let stem = safe_file_stem(&signal.label);
        let mut name = format!("{stem}.wav");
        let mut k = 2;
        while names.contains(&name) {
            name = format!("{stem}-{k}.wav");
            k += 1;
        }
        names.push(name.clone());
        let y = &looped.pressure_pa;
        let rms_pa = if y.is_empty() {
            0.0
        } else {
            (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
        };
        let mut faded = y.clone();
        fade_edges(&mut faded, (FADE_S * rate) as usize);
        let bytes = encode_one(&faded, gain).map_err(|source| ReportError::Wav {
            path: name.clone().into(),
            source,
        })?;
        files.push((name.clone(), bytes));
        entries.push(AudioFile {
            label: signal.label.clone(),
            file: name,
            peak_pa: *peak,
            rms_pa,
            duration_s: y.len() as f64 / rate,
            steady_s: *steady_len as f64 / rate,
            loop_s: looped.period as f64 / rate,
            crossfade_s: looped.crossfade as f64 / rate,
            seam_correlation: looped.correlation,
        });
    }
    Ok(EncodedAudio {
        summary: AudioSummary {
            sample_rate_hz: WAV_RATE_HZ,
            gain_per_pa: gain,
            crossfade_s: loops.iter().map(|(_, l)| l.crossfade).max().unwrap_or(0) as f64 / rate,
            files: entries,
        },
        files,
    })
}

/// Raised-cosine fade over the first and last `n` samples (shortened for short signals).
fn fade_edges(y: &mut [f64], n: usize) {
    let n = n.min(y.len() / 2);
    let len = y.len();
    for i in 0..n {
        let w = 0.5 - 0.5 * (PI * (i as f64 + 0.5) / n as f64).cos();
        y[i] *= w;
        y[len - 1 - i] *= w;
    }
}

fn encode_one(y: &[f64], gain: f64) -> Result<Vec<u8>, hound::Error> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: WAV_RATE_HZ,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut bytes = Vec::new();
    {
        let mut writer = hound::WavWriter::new(Cursor::new(&mut bytes), spec)?;
        for &v in y {
            let s = if v.is_finite() {
                (v * gain) as f32
            } else {
                0.0
            };
            writer.write_sample(s)?;
        }
        writer.finalize()?;
    }
    Ok(bytes)
}
