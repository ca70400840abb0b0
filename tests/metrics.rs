//! Acoustic metrics against their definitions and published tables.
//!
//! References:
//! - IEC 61672-1:2013, Table 3: A-weighting at the base-10 mid-band frequencies (0.1 dB
//!   resolution).
//! - IEC 61260-1:2014: one-third-octave mid-band frequencies 1000·10^(x/10) Hz, edges
//!   f_m·10^(±1/20), nominal labels (Annex E).
//! - Harris, "On the use of windows for harmonic analysis with the discrete Fourier
//!   transform", Proc. IEEE 66 (1978) 51–83, Table 1: Hann window coherent gain 0.50,
//!   ENBW 1.50 bins, scalloping loss 1.42 dB.

use std::f64::consts::PI;

use dither_opt::metrics::{
    a_weighting_db, bands_in, envelope_growth_rate, rms_to_db, total_db, AcousticMetrics,
    DitherBand, MetricsSettings, SpectrumAnalyzer, ThirdOctaveBand, Weighting, Window,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn tone(rms: f64, f: f64, fs: f64, n: usize) -> Vec<f64> {
    let amp = rms * 2f64.sqrt();
    (0..n)
        .map(|i| amp * (2.0 * PI * f * i as f64 / fs + 0.3).sin())
        .collect()
}

fn white(rms: f64, n: usize, seed: u64) -> Vec<f64> {
    // Uniform on [−√3, √3] has unit variance.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| rms * 3f64.sqrt() * rng.random_range(-1.0..1.0))
        .collect()
}

const WINDOWS: [Window; 3] = [Window::Hann, Window::FlatTop, Window::Rectangular];

#[test]
fn tone_on_a_bin_reads_its_rms_level_with_every_window() {
    let (fs, n) = (48_000.0, 9600); // 5 Hz bins
    let p = tone(1.0, 1000.0, fs, n); // 1 Pa RMS: 93.98 dB
    let mut analyser = SpectrumAnalyzer::new();
    for w in WINDOWS {
        let s = analyser.spectrum(&p, fs, w).unwrap();
        let k = 200;
        assert!((s.frequency(k) - 1000.0).abs() < 1e-9);
        assert!(
            (s.level_db(k) - rms_to_db(1.0)).abs() < 1e-6,
            "{w:?}: {}",
            s.level_db(k)
        );
    }
}

#[test]
fn hann_window_constants_and_scalloping_match_harris() {
    let (fs, n) = (48_000.0, 9600);
    let mut analyser = SpectrumAnalyzer::new();
    let s = analyser
        .spectrum(&tone(1.0, 1002.5, fs, n), fs, Window::Hann)
        .unwrap();
    assert!((s.enbw_bins - 1.5).abs() < 1e-9, "ENBW {}", s.enbw_bins);
    let peak = s.level_db(200).max(s.level_db(201));
    // Harris Table 1: a tone midway between bins reads 1.42 dB low.
    let loss = rms_to_db(1.0) - peak;
    assert!((loss - 1.42).abs() < 0.01, "scalloping loss {loss} dB");
    // The flat-top window keeps the tone level (Matlab flattopwin: < 0.02 dB).
    let s = analyser
        .spectrum(&tone(1.0, 1002.5, fs, n), fs, Window::FlatTop)
        .unwrap();
    let peak = (195..206).map(|k| s.level_db(k)).fold(f64::MIN, f64::max);
    assert!((peak - rms_to_db(1.0)).abs() < 0.02, "flat-top peak {peak}");
}

#[test]
fn band_total_equals_time_domain_rms_for_noise_and_tones() {
    let (fs, n) = (48_000.0, 1 << 16);
    let mut analyser = SpectrumAnalyzer::new();
    let noise = white(0.5, n, 7);
    let ms = noise.iter().map(|x| x * x).sum::<f64>() / n as f64;
    for w in WINDOWS {
        let s = analyser.spectrum(&noise, fs, w).unwrap();
        let total = total_db(&s, 0.0, fs / 2.0, Weighting::Z);
        let err = total - 10.0 * (ms / 4e-10).log10();
        // Rectangular: Parseval, exact. Windowed: the windowed mean square is an estimate
        // of the variance with relative standard deviation √(2 Σw⁴)/Σw² ≈ 0.8 % for Hann
        // (0.03 dB) at N = 65536; 0.15 dB is 4.5 standard deviations.
        let tol = if w == Window::Rectangular { 1e-9 } else { 0.15 };
        assert!(err.abs() < tol, "{w:?}: {err} dB");
    }
    // A tone between bins: its power is counted once whatever the window.
    let p = tone(2.0, 1234.56, fs, n);
    for w in WINDOWS {
        let s = analyser.spectrum(&p, fs, w).unwrap();
        let total = total_db(&s, 1000.0, 1500.0, Weighting::Z);
        let tol = if w == Window::Rectangular { 0.1 } else { 0.01 };
        // Rectangular leakage spreads power far outside 1000–1500 Hz: looser.
        assert!((total - rms_to_db(2.0)).abs() < tol, "{w:?}: {total}");
    }
}

#[test]
fn a_weighting_matches_iec_61672_table() {
    // IEC 61672-1:2013 Table 3, at the exact base-10 frequencies 1000·10^(x/10).
    let table: [(i32, f64); 34] = [
        (-20, -70.4),
        (-19, -63.4),
        (-18, -56.7),
        (-17, -50.5),
        (-16, -44.7),
        (-15, -39.4),
        (-14, -34.6),
        (-13, -30.2),
        (-12, -26.2),
        (-11, -22.5),
        (-10, -19.1),
        (-9, -16.1),
        (-8, -13.4),
        (-7, -10.9),
        (-6, -8.6),
        (-5, -6.6),
        (-4, -4.8),
        (-3, -3.2),
        (-2, -1.9),
        (-1, -0.8),
        (0, 0.0),
        (1, 0.6),
        (2, 1.0),
        (3, 1.2),
        (4, 1.3),
        (5, 1.2),
        (6, 1.0),
        (7, 0.5),
        (8, -0.1),
        (9, -1.1),
        (10, -2.5),
        (11, -4.3),
        (12, -6.6),
        (13, -9.3),
    ];
    for (x, expected) in table {
        let f = 1000.0 * 10f64.powf(x as f64 / 10.0);
        let a = a_weighting_db(f);
        // The table is rounded to 0.1 dB.
        assert!(
            (a - expected).abs() <= 0.05 + 1e-9,
            "{f} Hz: {a} vs {expected}"
        );
        assert!((Weighting::A.power_gain(f) - 10f64.powf(a / 10.0)).abs() < 1e-12);
        assert_eq!(Weighting::Z.gain_db(f), 0.0);
    }
    assert!(a_weighting_db(1000.0).abs() < 1e-12);
}

#[test]
fn a_weighted_total_of_a_tone_is_its_level_plus_the_weighting() {
    let (fs, n) = (48_000.0, 9600);
    let f = 1000.0 * 10f64.powf(-1.0); // 100 Hz band centre, on a bin (5 Hz bins)
    let p = tone(1.0, f.round(), fs, n);
    let s = SpectrumAnalyzer::new()
        .spectrum(&p, fs, Window::Hann)
        .unwrap();
    let z = total_db(&s, 50.0, 12_500.0, Weighting::Z);
    let a = total_db(&s, 50.0, 12_500.0, Weighting::A);
    // IEC 61672-1 Table 3: −19.1 dB at 100 Hz; the tone's lobe spans ±10 Hz, where the
    // weighting changes by about ±1.5 dB, which averages to within 0.1 dB.
    assert!((a - z + 19.1).abs() < 0.1, "A {a}, Z {z}");
}

#[test]
fn third_octave_bands_follow_iec_61260() {
    let b = ThirdOctaveBand::new(0);
    assert_eq!(b.nominal_hz, 1000.0);
    assert!((b.lower_hz - 891.2509).abs() < 1e-3 && (b.upper_hz - 1122.0185).abs() < 1e-3);
    let labels: Vec<f64> = bands_in(50.0, 12_500.0)
        .iter()
        .map(|b| b.nominal_hz)
        .collect();
    assert_eq!(labels.len(), 25);
    assert_eq!(labels[0], 50.0);
    assert_eq!(labels[5], 160.0);
    assert_eq!(labels[10], 500.0);
    assert_eq!(labels[24], 12_500.0);
    // The paper's squeal tones (Sec 2: 350 Hz measured; Sec 5: 365 Hz model) straddle an
    // edge: 365 Hz is in the 400 Hz band (355–447 Hz), 350 Hz in the 315 Hz band
    // (282–355 Hz).
    assert_eq!(ThirdOctaveBand::containing(365.0).nominal_hz, 400.0);
    assert_eq!(ThirdOctaveBand::containing(350.0).nominal_hz, 315.0);
}

#[test]
fn a_tone_lands_in_its_third_with_its_level() {
    let (fs, n) = (48_000.0, 9600);
    let p = tone(0.2, 365.0, fs, n); // 80.0 dB
    let settings = MetricsSettings::default();
    let m = SpectrumAnalyzer::new().metrics(&p, fs, &settings).unwrap();
    let (label, level) = m
        .thirds
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert_eq!(label, 400.0);
    assert!((level - rms_to_db(0.2)).abs() < 0.01, "{level}");
    // Its neighbours hold only leakage.
    let next = m.thirds.iter().find(|t| t.0 == 500.0).unwrap().1;
    assert!(next < level - 60.0, "500 Hz band {next}");
}

#[test]
fn peak_total_and_squeal_of_a_tone_in_noise() {
    let (fs, n) = (48_000.0, 9600);
    let settings = MetricsSettings::default();
    let mut analyser = SpectrumAnalyzer::new();
    // 365.3 Hz, 1 Pa RMS, over noise 40 dB lower overall.
    let mut p = tone(1.0, 365.3, fs, n);
    for (x, w) in p.iter_mut().zip(white(0.01, n, 3)) {
        *x += w;
    }
    let m = analyser.metrics(&p, fs, &settings).unwrap();
    assert!(m.squeal, "prominence {}", m.peak_prominence_db);
    assert!(
        (m.peak_frequency_hz - 365.3).abs() < 0.5,
        "{}",
        m.peak_frequency_hz
    );
    // Hann, 0.06 bins off centre: scalloping loss < 0.02 dB.
    assert!(
        (m.peak_spl_db - rms_to_db(1.0)).abs() < 0.05,
        "{}",
        m.peak_spl_db
    );
    assert!(
        (m.total_spl_db - rms_to_db(1.0)).abs() < 0.05,
        "{}",
        m.total_spl_db
    );
    // A-weighting at 365 Hz: −5.6 dB (IEC 61672-1 formula, between −6.6 at 315 and −4.8
    // at 400 Hz in Table 3).
    assert!((m.total_spl_dba - m.total_spl_db - a_weighting_db(365.3)).abs() < 0.1);
    assert!((m.total(Weighting::A) - m.total_spl_dba).abs() < 1e-12);
    // Noise alone is not squeal: its largest bin stands ~8 dB over the median.
    let m = analyser.metrics(&white(1.0, n, 11), fs, &settings).unwrap();
    assert!(!m.squeal, "noise prominence {}", m.peak_prominence_db);
    assert!(m.peak_prominence_db < 15.0);
    // Serialises and reads back.
    let json = serde_json::to_string(&m).unwrap();
    let back: AcousticMetrics = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
}

#[test]
fn growth_rate_of_an_exponential_sine() {
    let (fs, f) = (50_000.0, 365.0);
    for &sigma in &[12.3, -30.0, 0.0] {
        let p: Vec<f64> = (0..30_000)
            .map(|i| {
                let t = i as f64 / fs;
                1e-3 * (sigma * t).exp() * (2.0 * PI * f * t + 1.0).sin()
            })
            .collect();
        let fit = envelope_growth_rate(&p, fs, 0.05, 0.55, f).unwrap();
        println!(
            "sigma {sigma}: fit {} ({} maxima, residual {:.1e})",
            fit.rate, fit.maxima, fit.residual
        );
        // The maxima of |x| lie on the envelope; the parabolic refinement leaves errors
        // of order (2π f/fs)² ≈ 2e-3 relative per maximum, nearly the same on each: the
        // slope is far better than the 1 % asked of it: 0.1 %, or 0.01 1/s for σ = 0.
        assert!(
            (fit.rate - sigma).abs() < 1e-3 * sigma.abs().max(10.0),
            "{fit:?}"
        );
        assert!(fit.maxima > 300);
    }
    assert!(envelope_growth_rate(&[0.0; 100], 1000.0, 0.0, 0.05, 50.0).is_err());
}

/// The dither's own tone told apart from the squeal (src/metrics/tone.rs). References: a
/// sinusoid of RMS p reads 20 log10(p / 20 µPa) on its bin and a band of incoherent tones
/// sums their mean squares (definitions of SPL, IEC 61672-1); Hann side lobes fall 18 dB
/// per octave (Harris 1978, Table 1), so a tone 60 dB above the squeal leaks nothing
/// measurable 1/24 octave away.
#[test]
fn the_dither_tone_is_told_apart_from_the_squeal() {
    let (fs, n) = (48_000.0, 9600); // 5 Hz bins: 365 Hz, 10 kHz and 20 kHz on bins
    let (squeal, dither, second) = (
        tone(0.2, 365.0, fs, n),
        tone(200.0, 10_000.0, fs, n),
        tone(2.0, 20_000.0, fs, n),
    );
    let noise = white(1e-4, n, 5);
    let p: Vec<f64> = (0..n)
        .map(|i| squeal[i] + dither[i] + second[i] + noise[i])
        .collect();
    let mut settings = MetricsSettings {
        band_hz: [50.0, 20_000.0],
        ..MetricsSettings::default()
    };
    let mut analyser = SpectrumAnalyzer::new();
    let counted = analyser
        .metrics_with_dither(&p, fs, &settings, Some(DitherBand::tone(10_000.0)))
        .unwrap();
    let t = counted.dither_tone.expect("tone figures under dither");
    assert!(t.counted);
    // The tone: 200 Pa RMS = 140.0 dB; with it the peak is the tone and the total is the
    // tone's and its harmonic's and the squeal's mean squares summed.
    assert!(
        (t.tone_spl_db - rms_to_db(200.0)).abs() < 0.01,
        "{}",
        t.tone_spl_db
    );
    assert!((t.tone_peak_frequency_hz - 10_000.0).abs() < 0.5);
    assert!((counted.peak_spl_db - rms_to_db(200.0)).abs() < 0.01);
    let all = (200.0f64.powi(2) + 2.0f64.powi(2) + 0.2f64.powi(2)).sqrt();
    assert!(
        (counted.total_spl_db - rms_to_db(all)).abs() < 0.01,
        "{}",
        counted.total_spl_db
    );
    // Without it (and its harmonic at 20 kHz): the squeal alone, 80.0 dB, at 365 Hz.
    let sq = t.without_tone;
    assert!(
        (sq.peak_spl_db - rms_to_db(0.2)).abs() < 0.01,
        "{}",
        sq.peak_spl_db
    );
    assert!((sq.peak_frequency_hz - 365.0).abs() < 0.5);
    assert!(
        (sq.total_spl_db - rms_to_db(0.2)).abs() < 0.05,
        "{}",
        sq.total_spl_db
    );
    // Squeal is judged without the tone: the 365 Hz tone is squeal...
    assert!(counted.squeal);
    // ...and the dither tone over noise alone is not.
    let quiet: Vec<f64> = (0..n).map(|i| dither[i] + noise[i]).collect();
    let m = analyser
        .metrics_with_dither(&quiet, fs, &settings, Some(DitherBand::tone(10_000.0)))
        .unwrap();
    assert!(!m.squeal, "prominence {}", m.peak_prominence_db);
    assert!((m.peak_spl_db - rms_to_db(200.0)).abs() < 0.01);
    // "excluded": the headline figures are the squeal's, the tone is still reported.
    settings.dither_tone = dither_opt::metrics::DitherTone::Excluded;
    let excluded = analyser
        .metrics_with_dither(&p, fs, &settings, Some(DitherBand::tone(10_000.0)))
        .unwrap();
    assert_eq!(excluded.peak_spl_db, sq.peak_spl_db);
    assert_eq!(excluded.total_spl_db, sq.total_spl_db);
    assert!((excluded.dither_tone.unwrap().tone_spl_db - t.tone_spl_db).abs() < 1e-12);
    // Without dither nothing changes.
    let plain = analyser.metrics(&p, fs, &settings).unwrap();
    assert!(plain.dither_tone.is_none());
    assert_eq!(plain.peak_spl_db, counted.peak_spl_db);
}

/// A band-limited random dither's band (f0 (1 +- w/2), src/actuator/drive.rs) is its tone:
/// every one of its lines is left out of the squeal figures, not just those within 1/24
/// octave of f0. Reference: the squeal tone's own level (80.0 dB, its RMS) as above.
#[test]
fn a_random_dither_band_is_told_apart_as_a_whole() {
    let (fs, n) = (48_000.0, 9600); // 5 Hz bins
    let drive = dither_opt::actuator::Drive::new(
        &dither_opt::problem::actuators::DriveInput::Random {
            relative_bandwidth: 0.2,
            bandwidth_range: None,
            components: 9,
            seed: 1,
        },
        0.0,
        10.0,
        10_000.0,
    );
    assert!((drive.relative_bandwidth() - 0.2).abs() < 1e-12);
    // Nine lines from 9 to 11 kHz, 250 Hz apart, each 120 dB, over an 80 dB squeal.
    let mut p = tone(0.2, 365.0, fs, n);
    for k in 0..9 {
        for (x, y) in p
            .iter_mut()
            .zip(tone(20.0, 9_000.0 + 250.0 * k as f64, fs, n))
        {
            *x += y;
        }
    }
    // The squeal margin out of reach: no harmonic of the squeal is put back into the band
    // (24 x 365 Hz to 30 x 365 Hz lie in it; a_squeal_harmonic_beside_the_dither_counts
    // tests that rule), this test is of the band alone.
    let settings = MetricsSettings {
        band_hz: [50.0, 20_000.0],
        squeal_prominence_db: f64::INFINITY,
        ..MetricsSettings::default()
    };
    let band = DitherBand {
        frequency_hz: 10_000.0,
        relative_bandwidth: drive.relative_bandwidth(),
        exact_lines: false,
    };
    let m = SpectrumAnalyzer::new()
        .metrics_with_dither(&p, fs, &settings, Some(band))
        .unwrap();
    let t = m.dither_tone.unwrap();
    assert!(
        (t.without_tone.peak_spl_db - rms_to_db(0.2)).abs() < 0.01,
        "{:?}",
        t.without_tone
    );
    assert!(
        (t.tone_spl_db - rms_to_db(20.0)).abs() < 0.01,
        "{}",
        t.tone_spl_db
    );
    // As a sine at f0, the outer lines would count as squeal.
    let as_sine = SpectrumAnalyzer::new()
        .metrics_with_dither(&p, fs, &settings, Some(DitherBand::tone(10_000.0)))
        .unwrap();
    assert!(as_sine.dither_tone.unwrap().without_tone.peak_spl_db > 110.0);
}

/// A squeal harmonic 35 Hz (7 bins) from a sine dither 26 dB louder lies in the band left
/// out around the dither (1/24 octave, 50 Hz). While the squeal sounds, the harmonic's bins
/// (+-3 bins) are put back, so the squeal's total is the mean squares of fundamental and
/// harmonic summed (definition of a band level, IEC 61672-1). With the exact line
/// subtracted first the bins are clean of it (0.005 dB); unsubtracted (a drive that is not
/// exact lines) they hold its Hann leakage from 3.5 bins off and more, below -40 dB (Harris
/// 1978 Table I), between 0.01 and 0.1 dB here. Without squeal the band stays out.
#[test]
fn a_squeal_harmonic_beside_the_dither_counts() {
    // 5 Hz bins: 350 and 1750 Hz on bins, the dither midway between two (its leakage worst).
    let (fs, n) = (48_000.0, 9600);
    let (fundamental, fifth, dither) = (
        tone(0.2, 350.0, fs, n),
        tone(0.1, 1750.0, fs, n),
        tone(2.0, 1717.5, fs, n),
    );
    let noise = white(1e-4, n, 9);
    let p: Vec<f64> = (0..n)
        .map(|i| fundamental[i] + fifth[i] + dither[i] + noise[i])
        .collect();
    let settings = MetricsSettings {
        band_hz: [50.0, 5_000.0],
        dither_tone: dither_opt::metrics::DitherTone::Excluded,
        ..MetricsSettings::default()
    };
    let mut analyser = SpectrumAnalyzer::new();
    let squeal_alone = rms_to_db((0.2f64.powi(2) + 0.1f64.powi(2)).sqrt());
    // Exact lines: subtracted; the fifth harmonic counts, the tone does not. The bands of
    // 1717.5 Hz (+-50 Hz) and 2 x 1717.5 Hz (+-100 Hz) hold 5 x and 10 x 350 Hz: two put
    // back.
    let sine = analyser
        .metrics_with_dither(&p, fs, &settings, Some(DitherBand::tone(1717.5)))
        .unwrap();
    let t = sine.dither_tone.unwrap();
    assert!(sine.squeal && t.harmonics_put_back == 2, "{t:?}");
    assert!(
        (sine.total_spl_db - squeal_alone).abs() < 0.005,
        "{} against {squeal_alone}",
        sine.total_spl_db
    );
    assert!((sine.peak_spl_db - rms_to_db(0.2)).abs() < 0.01);
    // Midway between bins a Hann window reads a tone 1.42 dB low (Harris 1978 Table I).
    let scalloped = t.tone_spl_db - rms_to_db(2.0);
    assert!((scalloped + 1.42).abs() < 0.01, "{scalloped}");
    // Not exact lines: the same bins put back, with the tone's leakage in them (3.5 bins
    // off and more: -40 dB and less, some 0.04 dB on the total).
    let turning = DitherBand {
        exact_lines: false,
        ..DitherBand::tone(1717.5)
    };
    let m = analyser
        .metrics_with_dither(&p, fs, &settings, Some(turning))
        .unwrap();
    let t = m.dither_tone.unwrap();
    assert_eq!(t.harmonics_put_back, 2);
    let leaked = m.total_spl_db - squeal_alone;
    assert!(leaked > 0.01 && leaked < 0.1, "{leaked}");
    // No squeal: the band stays out, the figures are the noise's. (Unsubtracted, the
    // tone's leakage just outside the band, 10.5 bins off at -71 dB, would read as a
    // prominent 29 dB peak here.)
    let quiet: Vec<f64> = (0..n).map(|i| dither[i] + noise[i]).collect();
    let m = analyser
        .metrics_with_dither(&quiet, fs, &settings, Some(DitherBand::tone(1717.5)))
        .unwrap();
    let t = m.dither_tone.unwrap();
    assert!(!m.squeal && t.harmonics_put_back == 0, "{t:?}");
    assert!(m.peak_spl_db < 30.0, "{}", m.peak_spl_db);
}
