//! (c) The passive fit: stable and passive on a dense grid, close to the FE receptance.

use dither_opt::problem::track::TrackInput;
use dither_opt::track::{log_grid, PassiveModel, Receptance, TrackModel};
use nalgebra::Complex;

/// Re(iωH) >= 0 (passivity: the track can only absorb power) and ζ > 0, r >= 0 (stability).
fn assert_passive(model: &PassiveModel, name: &str) {
    assert!(model.is_passive(), "{name}: a term with r < 0 or ζ <= 0");
    for f in log_grid(1.0, 200_000.0, 20_000) {
        let mobility = Complex::new(0.0, 2.0 * std::f64::consts::PI * f) * model.receptance(f);
        assert!(
            mobility.re >= 0.0,
            "{name}: Re(iωH) = {} at {f} Hz",
            mobility.re
        );
    }
}

/// Largest |20 log10 |fit/target|| over [low, high] Hz.
fn max_db(model: &PassiveModel, target: &Receptance, low: f64, high: f64) -> f64 {
    target
        .frequencies
        .iter()
        .zip(&target.values)
        .filter(|(f, _)| **f >= low && **f <= high)
        .map(|(f, h)| (20.0 * (model.receptance(*f).norm() / h.norm()).log10()).abs())
        .fold(0.0, f64::max)
}

/// Largest |arg(fit/target)| over [low, high] Hz, degrees.
fn max_phase_deg(model: &PassiveModel, target: &Receptance, low: f64, high: f64) -> f64 {
    target
        .frequencies
        .iter()
        .zip(&target.values)
        .filter(|(f, _)| **f >= low && **f <= high)
        .map(|(f, h)| (model.receptance(*f) / h).arg().to_degrees().abs())
        .fold(0.0, f64::max)
}

/// The case-study fit (50 Hz - 20 kHz, the FE receptance of UIC60 on discrete
/// supports) is passive, within 1 dB of the FE receptance from 100 Hz to the band top in
/// both directions, with its order reported (at most `max_order`, 80). The FE receptance is
/// the reference: the fit is a reduction of it, and 1 dB is the fit's accuracy target
/// (`FIT_ACCURACY_DB`). Every
/// term must also keep the construction's guarantees: ζ_k at or above the damping floor,
/// no natural frequency above `highest_pole_multiple` times the band top.
#[test]
fn case_study_fit_is_passive_and_within_1_db() {
    // The case study's track with the code's default fit settings (its problem file keeps
    // a coarser fit; see the comment of its [track.fit]).
    let input = TrackInput::paper_case_study();
    let start = std::time::Instant::now();
    let model = TrackModel::build(&input, None, [50.0, 20_000.0], None).expect("builds");
    // Reported, not asserted: speed is measured in benches/, not in timed tests.
    let seconds = start.elapsed().as_secs_f64();
    assert_passive(&model.vertical, "vertical");
    assert_passive(&model.lateral, "lateral");
    let top = 20_000.0 * input.fit.highest_pole_multiple;
    for (name, fit, target, report) in [
        (
            "vertical",
            &model.vertical,
            &model.vertical_receptance,
            &model.report.vertical,
        ),
        (
            "lateral",
            &model.lateral,
            &model.lateral_receptance,
            &model.report.lateral,
        ),
    ] {
        assert_eq!(report.order, fit.terms.len(), "{name}: order reported");
        assert!(
            (15..=input.fit.max_order).contains(&report.order),
            "{name} order {}",
            report.order
        );
        for t in &fit.terms {
            assert!(
                t.damping_ratio >= input.fit.min_damping_ratio,
                "{name} {t:?}"
            );
            assert!(t.natural_frequency <= top * (1.0 + 1e-9), "{name} {t:?}");
        }
        let db = max_db(fit, target, 100.0, 20_000.0);
        let phase = max_phase_deg(fit, target, 100.0, 20_000.0);
        eprintln!(
            "{name}: {} terms, max error 100 Hz-20 kHz {db:.2} dB, phase {phase:.1} deg \
             ({seconds:.2} s)",
            report.order
        );
        assert!(db < 1.0, "{name}: {db} dB");
        assert!((report.max_error_db_above_100_hz - db).abs() < 1e-9);
    }
}

/// The case study with 2 relocation passes (of 20): the stack-spring tests check
/// passivity and the refit, not accuracy, and the stiffened lateral fit runs every pass.
fn few_passes() -> TrackInput {
    let mut input = TrackInput::paper_case_study();
    input.fit.relocation_passes = 2;
    input
}

/// With a stiff grounded spring at the contact (a piezo stack, Eq 21, paper Table 7:
/// 54 MN/m) the fitted lateral model is still passive and its static compliance is below
/// 1/k (springs in parallel).
#[test]
fn stack_spring_fit_is_passive() {
    let input = few_passes();
    let k = 54e6;
    let model = TrackModel::build(&input, None, [50.0, 20_000.0], Some(k)).expect("builds");
    assert_passive(&model.lateral, "lateral with stack");
    let h50 = model.lateral_receptance.values[0];
    assert!(h50.norm() < 1.0 / k);
}

/// Refitting with a spring (`with_lateral_spring`) gives the same model as building with it.
#[test]
fn refit_with_spring_equals_build_with_spring() {
    let input = few_passes();
    let k = 54e6;
    let bare = TrackModel::build(&input, None, [50.0, 20_000.0], None).expect("builds");
    let direct = TrackModel::build(&input, None, [50.0, 20_000.0], Some(k)).expect("builds");
    let refit = bare.with_lateral_spring(&input, Some(k)).expect("refits");
    assert_eq!(refit.lateral_receptance, direct.lateral_receptance);
    for f in [100.0, 1000.0, 10_000.0] {
        let (a, b) = (refit.lateral.receptance(f), direct.lateral.receptance(f));
        assert!((a - b).norm() <= 1e-9 * b.norm(), "{f} Hz: {a} vs {b}");
    }
}
