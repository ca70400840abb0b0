//! The WAV files of a run: the steady pressure at the receiver, free of the retarded-time
//! sum's start-up, looped to the pass-by time (at least 3 s) without a click at the seams,
//! all with one gain set by the steady signals.
//!
//! The seam criterion is the signal's own: a step across a seam no larger than the largest
//! step inside the steady signal (times 1.05, room for the crossfade's slope on two stretches
//! at nearly the same phase). A loop cut at an arbitrary sample steps by up to twice the
//! amplitude, about 14 times a 350 Hz tone's largest step at 48 kHz.

use std::f64::consts::PI;

use dither_opt::model::DesignPoint;
use dither_opt::report::data::PressureSignal;
use dither_opt::report::wav::{encode_wavs, loop_steady, MIN_DURATION_S, TARGET_PEAK, WAV_RATE_HZ};
use dither_opt::run::simulated::{pressure_signal, Simulated};

const RATE: f64 = WAV_RATE_HZ as f64;

/// Largest |x[k + 1] − x[k]|.
fn largest_step(x: &[f64]) -> f64 {
    x.windows(2).fold(0.0, |m, w| m.max((w[1] - w[0]).abs()))
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// The samples of a WAV file over the gain (Pa).
fn pascals(bytes: &[u8], gain: f64) -> Vec<f64> {
    let mut r = hound::WavReader::new(std::io::Cursor::new(bytes)).expect("wav");
    assert_eq!(r.spec().sample_rate, WAV_RATE_HZ);
    r.samples::<f32>()
        .map(|v| f64::from(v.expect("sample")) / gain)
        .collect()
}

/// Two tones that share no period (350 Hz and 1043 Hz), 0.18 s at 48 kHz.
fn two_tones(amplitude: f64) -> Vec<f64> {
    (0..8640)
        .map(|k| {
            let t = k as f64 / RATE;
            amplitude * ((2.0 * PI * 350.0 * t).sin() + 0.3 * (2.0 * PI * 1043.0 * t + 1.0).sin())
        })
        .collect()
}

#[test]
fn the_loop_is_long_and_has_no_step_at_its_seams() {
    let steady = two_tones(1.0);
    let length = (MIN_DURATION_S * RATE) as usize;
    let looped = loop_steady(&steady, length, 3600);
    let y = &looped.pressure_pa;
    assert_eq!(y.len(), length);
    assert!(looped.period > 0 && looped.period + looped.crossfade <= steady.len());
    println!(
        "period {} samples, crossfade {}, correlation {:.4}",
        looped.period, looped.crossfade, looped.correlation
    );
    // The 350 Hz tone dominates: a seam at its phase correlates nearly fully.
    assert!(looped.correlation > 0.95, "{}", looped.correlation);
    let own = largest_step(&steady);
    let p = looped.period;
    let seams: Vec<usize> = (1..length / p).map(|m| m * p).collect();
    assert!(seams.len() >= 5);
    for &s in &seams {
        // Across the seam and through the crossfade after it.
        let around = &y[s - 2..(s + looped.crossfade + 2).min(length)];
        let step = largest_step(around);
        assert!(step <= 1.05 * own, "seam at {s}: step {step} vs {own}");
    }
    // A convex blend: never above the steady signal's peak; the level stays (equal gain on
    // in-phase stretches): RMS within 0.1 dB over each crossfade.
    assert!(peak(y) <= peak(&steady) * (1.0 + 1e-12));
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let x = looped.crossfade;
    for &s in &seams {
        let db = 20.0 * (rms(&y[s..s + x]) / rms(&steady[..x])).log10();
        assert!(db.abs() < 0.1, "seam at {s}: {db} dB");
    }
    // The criterion catches a plain repetition of the steady signal.
    let plain: Vec<f64> = steady.iter().copied().cycle().take(length).collect();
    let seam = steady.len();
    let plain_step = largest_step(&plain[seam - 2..seam + 2]);
    assert!(plain_step > 1.05 * own, "{plain_step} vs {own}");
}

#[test]
fn one_gain_set_by_the_steady_signals_and_files_as_long_as_the_passby() {
    // Different rates and pass-by times: the louder sets the gain, each lasts T_p or 3 s.
    let tone = |rate: f64, amplitude: f64| -> Vec<f64> {
        (0..(0.18 * rate) as usize)
            .map(|k| amplitude * (2.0 * PI * 350.0 * k as f64 / rate).sin())
            .collect()
    };
    let signals = [
        PressureSignal {
            label: "quiet".into(),
            sample_rate_hz: 100e3,
            pressure_pa: tone(100e3, 0.05),
            passby_time_s: Some(4.2),
        },
        PressureSignal {
            label: "loud".into(),
            sample_rate_hz: 50e3,
            pressure_pa: tone(50e3, 0.5),
            passby_time_s: None,
        },
        PressureSignal {
            label: "short pass-by".into(),
            sample_rate_hz: 48e3,
            pressure_pa: tone(48e3, 0.2),
            passby_time_s: Some(1.5),
        },
    ];
    let audio = encode_wavs(&signals).expect("encoded");
    let gain = audio.summary.gain_per_pa;
    let loudest = audio
        .summary
        .files
        .iter()
        .fold(0.0f64, |m, f| m.max(f.peak_pa));
    assert!((gain * loudest - TARGET_PEAK).abs() < 1e-12);
    for (((name, bytes), file), (amplitude, duration)) in audio
        .files
        .iter()
        .zip(&audio.summary.files)
        .zip([(0.05, 4.2), (0.5, 3.0), (0.2, 3.0)])
    {
        let p = pascals(bytes, gain);
        assert_eq!(p.len(), (duration * RATE).round() as usize, "{name}");
        assert!((file.duration_s - duration).abs() < 1e-9, "{name}");
        // The file's peak is the steady loop's (the 10 ms fades only lower the ends), and
        // the steady signal's: the resampler keeps a 350 Hz tone within 1e-3.
        assert!(
            (peak(&p) - file.peak_pa).abs() < 1e-6 * file.peak_pa,
            "{name}"
        );
        assert!((file.peak_pa / amplitude - 1.0).abs() < 1e-3, "{name}");
        let rms_ratio = file.rms_pa * 2f64.sqrt() / amplitude;
        assert!(
            (rms_ratio - 1.0).abs() < 2e-3,
            "{name}: rms {}",
            file.rms_pa
        );
    }
}

/// The peak of the first 50 ms of a signal's WAV file over `steady_peak` (the file at least
/// 3 s long).
fn start_over_steady(signal: PressureSignal, steady_peak: f64) -> f64 {
    let audio = encode_wavs(&[signal]).expect("encoded");
    let p = pascals(&audio.files[0].1, audio.summary.gain_per_pa);
    assert!(p.len() as f64 >= MIN_DURATION_S * RATE);
    peak(&p[..(0.05 * RATE) as usize]) / steady_peak
}

/// The cut-down case study's radiator (its wheel, mesh and receiver) and its baseline.
/// Driven in its (2,0) mode by a 350 Hz tone that starts with the record (as the analysis
/// window does), the retarded sum starts with a burst several times the steady pressure
/// (tests/radiation.rs): from the settled sample on, the WAV's first 50 ms stay within 1.5
/// times the steady peak (the seam and the resampler add a few per cent), where the sum from
/// the first arrival does not. The real run's pressure passes the same check.
#[test]
fn a_wav_starts_without_the_retarded_sums_startup() {
    let model = &*crate::shared::CUT_DOWN;
    let radiator = &model.radiator;
    let (first, settled) = (radiator.first_arrival_sample(), radiator.settled_sample());

    let modes = &model.wheel.modes;
    let squeal = modes
        .iter()
        .position(|m| m.nodal_diameters == 2 && m.nodal_circles == 0)
        .expect("a (2,0) mode");
    let rate = radiator.sample_rate();
    let n = (0.05 * rate) as usize;
    let mut accelerations = vec![0.0; modes.len() * n];
    for (k, a) in accelerations[squeal * n..][..n].iter_mut().enumerate() {
        *a = (2.0 * PI * 350.0 * k as f64 / rate).cos();
    }
    let raw = radiator.pressure(&accelerations, n).expect("pressure");
    let steady_peak = peak(&raw[settled..]);
    let burst = peak(&raw[first..settled]);
    println!(
        "(2,0) at 350 Hz: start-up {:.2} x the steady peak",
        burst / steady_peak
    );
    let signal = |from: usize| PressureSignal {
        label: "tone".into(),
        sample_rate_hz: rate,
        pressure_pa: raw[from..].to_vec(),
        passby_time_s: None,
    };
    let settled_start = start_over_steady(signal(settled), steady_peak);
    println!("from the settled sample: {settled_start:.3}");
    assert!(settled_start <= 1.5, "{settled_start}");
    // The check can fail: the sum from the first arrival (what the files were cut from
    // when only the silence before it was left out) is far above it in its first 50 ms.
    let raw_start = peak(&raw[first..(first + (0.05 * rate) as usize).min(n)]) / steady_peak;
    assert!(raw_start > 1.5, "{raw_start}");

    let sim = Simulated::of(model, "baseline", &DesignPoint::BASELINE);
    assert_eq!(
        sim.pressure.len(),
        sim.output.window.len() - settled,
        "the run's pressure starts at the settled sample"
    );
    let steady_peak = peak(&sim.pressure);
    assert!(steady_peak > 0.0, "the baseline radiates");
    let run_start = start_over_steady(pressure_signal(&sim), steady_peak);
    println!("the baseline's WAV: {run_start:.3}");
    assert!(run_start <= 1.5, "{run_start}");
}
