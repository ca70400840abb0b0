//! The case study squeals in the paper's mode: the time-domain baseline's peak is
//! the wheel's (2,0) mode within 5 % of the paper's 365 Hz, and the linearised system agrees
//! (its fastest-growing eigenvalue is (2,0), at the frequency the time domain gives).
//!
//! References: paper Sec 6 and Figs 13-14 (the model's main peak in (2,0) at 365 Hz) and
//! Sec 5 (the squeal measured at 350 Hz). The 5 % is the product's acceptance tolerance for the squeal frequency (the paper's own model is 4 % from its measurement, 365 against 350 Hz); the 1 % between
//! eigenvalue and time domain allows for the amplitude dependence of a limit cycle (the
//! eigenvalue is the small-amplitude frequency, the FFT peak the limit cycle's).

use dither_opt::metrics::ThirdOctaveBand;
use dither_opt::model::{DesignPoint, Model};

use crate::shared::CASE_STUDY as MODEL;

#[test]
fn case_study_squeals_in_the_2_0_mode_near_365_hz() {
    let model = &*MODEL;

    let report = model.stability();
    let fastest = report
        .eigenvalues
        .first()
        .expect("the linearised system has eigenvalues");
    assert!(fastest.growth_rate > 0.0, "the case study must be unstable");
    let mode = fastest
        .wheel_mode
        .map(|i| &model.wheel.modes[i])
        .expect("a wheel mode");
    assert_eq!(
        (mode.nodal_diameters, mode.nodal_circles),
        (2, 0),
        "fastest eigenvalue at {:.1} Hz belongs to ({}, {})",
        fastest.frequency,
        mode.nodal_diameters,
        mode.nodal_circles
    );
    assert!(
        fastest.wheel_share > 0.5,
        "wheel share {}",
        fastest.wheel_share
    );

    let outcome = model.evaluate(&DesignPoint::BASELINE);
    assert!(outcome.state.is_physical(), "{}", outcome.state.describe());
    let metrics = outcome.metrics.expect("baseline metrics");
    assert!(metrics.squeal, "the baseline must squeal");
    assert_eq!(
        outcome.peak_mode,
        Some((2, 0)),
        "peak at {} Hz",
        metrics.peak_frequency_hz
    );
    let f = metrics.peak_frequency_hz;
    assert!((f - 365.0).abs() < 0.05 * 365.0, "squeal at {f:.1} Hz");
    assert!(
        (f - fastest.frequency).abs() < 0.01 * f,
        "time domain {f:.1} Hz vs eigenvalue {:.1} Hz",
        fastest.frequency
    );
}

/// The paper's rail dither (V0 = 10 V, f0 = 10 kHz; paper Sec 7, Fig 21: the (2,0) peak from
/// 118 to 85 dB, 33 dB down) quenches the squeal with the paper's stroke, Table 7's 3 mm read
/// as the free stroke at 100 V: the one-third-octave band of the baseline's squeal frequency
/// falls by at least the paper's 33 dB less 10 dB (the margin `dither-opt validate` calls
/// agreement). The tool gives about 50 dB. With the layers' stroke the case study uses,
/// 0.122 mm (25 times less force), it does not: the band falls by less than 3 dB.
#[test]
fn the_papers_rail_dither_quenches_the_squeal_band_with_the_papers_stroke() {
    let literal = {
        let mut m = MODEL.clone();
        let (i, _) = m.actuator("rail-stack").expect("rail stack");
        let a = &mut m.actuators[i];
        if let dither_opt::actuator::Actuator::RailStack(stack) = &mut a.actuator {
            stack.stroke_per_volt = 3.0e-3 / 100.0;
            a.rail_force_per_volt = stack.stiffness() * stack.stroke_per_volt;
        }
        m
    };
    let reduction = |model: &Model| band_reduction(model);
    let paper = reduction(&literal);
    assert!(
        paper >= 23.0,
        "squeal band down {paper:.1} dB under the paper's rail dither, literal stroke"
    );
    let layers = reduction(&MODEL);
    assert!(
        layers < 3.0,
        "squeal band down {layers:.1} dB under the paper's rail dither, the layers' stroke"
    );
}

/// The fall of the squeal's one-third-octave band under the paper's rail dither, dB.
fn band_reduction(model: &Model) -> f64 {
    let band = |design: &DesignPoint, frequency: f64| -> f64 {
        let outcome = model.evaluate(design);
        assert!(outcome.state.is_physical(), "{}", outcome.state.describe());
        let metrics = outcome.metrics.expect("metrics");
        let nominal = ThirdOctaveBand::containing(frequency).nominal_hz;
        metrics
            .thirds
            .iter()
            .find(|b| b.0 == nominal)
            .expect("the band of the squeal among the levels")
            .1
    };
    let base = model.evaluate(&DesignPoint::BASELINE);
    let squeal = base.metrics.expect("baseline metrics").peak_frequency_hz;
    let before = band(&DesignPoint::BASELINE, squeal);
    let rail = model
        .actuator("rail-stack")
        .map(|(i, _)| i)
        .expect("rail stack");
    let after = band(
        &DesignPoint {
            actuator: Some(rail),
            amplitude: 10.0,
            frequency: 10_000.0,
            relative_bandwidth: None,
        },
        squeal,
    );
    before - after
}

/// The global start aims at the coupled system's narrow valleys (src/model/seeds.rs): for
/// the turning patches, the patched wheel's coupled (4,0) mode, unstable at 1791.53 Hz, is
/// driven through the n = 2 sideband, so a seed lies at 1791.53 - 2 Omega / 2 pi = 1782.9 Hz
/// (Omega = V / r0 = 12.5 / 0.46 rad/s). The patches quench the squeal there at a seed
/// amplitude (0.75 of the log range, 53.2 V): a known quench of the shipped problem, the
/// squeal's peak (without the dither tone) below 30 dB against the baseline's 60.7 dB, within
/// 3 Hz of where 3 Hz off gives nothing (1780 and 1786 Hz squeal at 60.5 dB).
#[test]
fn a_patch_seed_lands_in_the_sideband_valley_of_the_unstable_4_0_mode() {
    use dither_opt::model::{resonance_frequencies, SEED_AMPLITUDE_FRACTIONS};
    let model = &*MODEL;
    let (patches, _) = model.actuator("wheel-patches").expect("patches");
    let seeds = resonance_frequencies(model, patches, [1000.0, 20_000.0], 8);
    let sideband = 2.0 * (12.5 / 0.46) / std::f64::consts::TAU;
    let seed = seeds
        .iter()
        .copied()
        .find(|f| (f + sideband - 1791.5).abs() < 0.1)
        .unwrap_or_else(|| panic!("no seed at the (4,0) sideband among {seeds:?}"));
    let [low, high] = model.loaded.problem.design.amplitude_range("wheel-patches");
    let amplitude = low * (high / low).powf(SEED_AMPLITUDE_FRACTIONS[5]);
    let outcome = model.evaluate(&DesignPoint {
        actuator: Some(patches),
        amplitude,
        frequency: seed,
        relative_bandwidth: None,
    });
    assert!(outcome.state.is_physical(), "{}", outcome.state.describe());
    // The squeal's peak at the fixed receiver: without the dither's own tone, which the case
    // study counts in its figures (what the receiver hears) but which is not squeal.
    let metrics = outcome.metrics.expect("metrics");
    let peak = metrics
        .dither_tone
        .map_or(metrics.peak_spl_db, |t| t.without_tone.peak_spl_db);
    assert!(
        peak < 30.0,
        "{amplitude:.1} V at {seed:.2} Hz: peak {peak:.1} dB"
    );
}

/// `[listener] max_tone_audibility_db` is a constraint of the search: the paper's rail dither
/// (10 V / 10 kHz) has a tone about 70 dB above its masked threshold at the pass-by maximum
/// (ISO/PAS 20065), so a 10 dB limit makes it infeasible with the constraint slot at
/// (ΔL_ta − 10)/10 > 0, and a 100 dB limit leaves it feasible with the slot negative.
#[test]
fn the_tone_audibility_limit_is_a_constraint_of_the_search() {
    use dither_opt::model::listen::Listener;
    use dither_opt::model::{DesignProblem, CONSTRAINTS};
    use dither_opt::optimise::Evaluator;
    let slot = CONSTRAINTS
        .iter()
        .position(|c| *c == "tone_audibility")
        .expect("a tone_audibility slot");
    let (stack, _) = MODEL.actuator("rail-stack").expect("the stack");
    let design = DesignPoint {
        actuator: Some(stack),
        amplitude: 5.0, // 10 V at 10 kHz heats the stack past its 40 K (59 K)
        frequency: 10_000.0,
        relative_bandwidth: None,
    };
    for (limit, feasible) in [(10.0, false), (100.0, true)] {
        let mut model = MODEL.clone();
        model.loaded.problem.listener.max_tone_audibility_db = Some(limit);
        model.listener = Listener::build(
            &model.loaded.problem,
            Some(&model.track),
            model.wheel.rolling_radius,
        )
        .expect("listener");
        let problem = DesignProblem::new(&model);
        let judged = problem.judge(&design);
        let audibility = judged
            .details
            .listener
            .as_ref()
            .and_then(|l| l.tone.as_ref())
            .and_then(|t| t.audibility.as_ref())
            .map(|a| a.audibility_db)
            .expect("the tone's audibility");
        // Far above the 10 dB limit (44.5 dB at 10 V with the layers' stroke), so that it
        // binds.
        assert!(audibility > 20.0, "audibility {audibility} dB");
        let g = judged.constraints[slot];
        assert!(
            (g - (audibility - limit) / 10.0).abs() < 1e-12,
            "{g} vs ({audibility} - {limit}) / 10"
        );
        assert_eq!(judged.details.feasible(), feasible, "limit {limit} dB");
        assert_eq!(problem.n_constraints(), CONSTRAINTS.len());
    }
}
