//! The passive fit of a stiff, nearly real receptance (a near-rigid support: a rail seat of
//! 5e10 N/m, no resonance in the band) invents no resonance: no term inside the band
//! dissipates more than the data does around its natural frequency.

use dither_opt::report::data::WarningKind;
use dither_opt::run::track_fit_warning;
use dither_opt::track::{fit_passive, log_grid, FitSettings, PassiveModel, Receptance};
use nalgebra::Complex;

const TAU: f64 = 2.0 * std::f64::consts::PI;
const BAND: [f64; 2] = [50.0, 20_000.0];

/// `1 / (k (1 + iη) − ω² m)` on the case study's grid (400 log-spaced points over the band).
fn stiff_support(stiffness: f64, loss_factor: f64, mass: f64) -> Receptance {
    let frequencies = log_grid(BAND[0], BAND[1], 400);
    let values = frequencies
        .iter()
        .map(|&f| {
            let w = TAU * f;
            1.0 / Complex::new(stiffness - w * w * mass, loss_factor * stiffness)
        })
        .collect();
    Receptance {
        frequencies,
        values,
    }
}

/// Largest ratio, over the terms resonating inside the band, of a term's peak `−Im H`,
/// `r / (2ζω_k²)`, to the data's largest `−Im H` over the term's half-power band
/// `f_k (1 ± ζ)` (and the grid points either side of f_k). Every term adds a non-negative
/// `−Im H`, so above 1 the fit dissipates more than the data there: a resonance the data
/// lacks. Returns the ratio with the term's frequency and damping ratio.
fn worst_invented_dissipation(model: &PassiveModel, data: &Receptance) -> (f64, f64, f64) {
    let f = &data.frequencies;
    let mut worst = (0.0, 0.0, 0.0);
    for t in &model.terms {
        let fk = t.natural_frequency;
        if fk < f[0] || fk > f[f.len() - 1] {
            continue;
        }
        let above = f.partition_point(|&x| x < fk).clamp(1, f.len() - 1);
        let largest = (0..f.len())
            .filter(|&j| (f[j] / fk).ln().abs() <= t.damping_ratio || j + 1 == above || j == above)
            .map(|j| -data.values[j].im)
            .fold(0.0, f64::max);
        let wk = TAU * fk;
        let ratio = t.residue / (2.0 * t.damping_ratio * wk * wk) / largest;
        if ratio > worst.0 {
            worst = (ratio, fk, t.damping_ratio);
        }
    }
    worst
}

/// A hysteretic rail seat of 5e10 N/m (loss factor 0.02) with the default settings: no
/// term inside the band has a peak `−Im H` above 2.0 (plus 1e-6 for round-off) times the
/// data's (the fit's own cap; without it 37 terms exceed it, up to 48 times, 14 of them of
/// ζ = 1e-3 at 16-19 kHz). The compliance cannot be fitted within 1 dB with every pole below 1.25
/// times the band top (a flat compliance up to the top needs a pole far above it; terms
/// near the top rise towards their resonance), so only passivity and an error no worse
/// than the uncapped fit's 3.07 dB are asserted here.
#[test]
fn stiff_support_gets_no_invented_resonance() {
    let data = stiff_support(5e10, 0.02, 0.0);
    let (model, report) = fit_passive(&data, BAND, &FitSettings::default()).expect("fits");
    assert!(model.is_passive());
    let (ratio, fk, zeta) = worst_invented_dissipation(&model, &data);
    eprintln!(
        "default: {} terms, {:.2} dB, worst term {ratio:.2} x data at {fk:.0} Hz (ζ {zeta:.4})",
        report.order, report.max_error_db_above_100_hz
    );
    assert!(
        ratio <= 2.0 * (1.0 + 1e-6),
        "a term at {fk:.0} Hz (ζ = {zeta:.4}) dissipates {ratio:.1} times the data"
    );
    assert!(
        report.max_error_db_above_100_hz < 3.07,
        "{}",
        report.max_error_db_above_100_hz
    );
    // A fit that misses the 1 dB target is reported, with its error and the remedy.
    let warning = track_fit_warning("vertical", &report).expect("a fit over 1 dB is reported");
    assert_eq!(warning.kind, WarningKind::Accuracy);
    let error = format!("{:.2} dB", report.max_error_db_above_100_hz);
    assert!(warning.message.contains(&error), "{}", warning.message);
    assert!(
        warning.message.contains("highest_pole_multiple = 4"),
        "{}",
        warning.message
    );
}

/// With poles allowed up to 4 times the band top, the stiff support (a 5e10 N/m seat on a
/// mass resonating at 100 kHz, loss factor 0.1) is fitted within the fit's 1 dB accuracy
/// from 100 Hz, with no invented resonance, and every term above the band top keeps the
/// peak-mobility cap (twice the data's largest mobility over its top octave; without the
/// projection of the fixed-pole start, kept when no relocation improves on it, a term at
/// 33 kHz with ζ = 0.003 reached 45 times the data's mobility).
#[test]
fn stiff_support_is_fitted_with_poles_far_above_the_band() {
    let stiffness = 5e10;
    let mass = stiffness / (TAU * 100e3).powi(2);
    let data = stiff_support(stiffness, 0.1, mass);
    let settings = FitSettings {
        highest_pole_multiple: 4.0,
        ..FitSettings::default()
    };
    let (model, report) = fit_passive(&data, BAND, &settings).expect("fits");
    assert!(model.is_passive());
    eprintln!(
        "poles to 4 x top: {} terms, {:.2} dB",
        report.order, report.max_error_db_above_100_hz
    );
    assert!(
        report.max_error_db_above_100_hz < 1.0,
        "{}",
        report.max_error_db_above_100_hz
    );
    assert!(track_fit_warning("vertical", &report).is_none());
    let (ratio, fk, zeta) = worst_invented_dissipation(&model, &data);
    assert!(
        ratio <= 2.0 * (1.0 + 1e-6),
        "a term at {fk:.0} Hz (ζ = {zeta:.4}) dissipates {ratio:.1} times the data"
    );
    let top_mobility = data
        .frequencies
        .iter()
        .zip(&data.values)
        .filter(|(f, _)| **f >= 0.5 * BAND[1])
        .map(|(f, h)| TAU * f * h.norm())
        .fold(0.0, f64::max);
    for t in model.terms.iter().filter(|t| t.natural_frequency > BAND[1]) {
        let peak = t.residue / (2.0 * t.damping_ratio * TAU * t.natural_frequency);
        assert!(
            peak <= 2.0 * top_mobility * (1.0 + 1e-6),
            "{t:?}: peak mobility {:.1} times the data's",
            peak / top_mobility
        );
    }
}
