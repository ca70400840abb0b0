//! Time-step convergence on the case study (halving the time step changes the peak
//! SPL by less than 0.5 dB and the squeal frequency by less than 0.5 %). The tolerances are
//! the product's acceptance figures; the integrator is exact per block, so what converges here is the linear
//! interpolation of the contact forces over a step and the radiation's fractional delays.

use dither_opt::model::DesignPoint;
use dither_opt::problem::{LoadedProblem, SourceText, CASE_STUDY_TOML};

fn baseline_at(sample_rate_hz: f64) -> (f64, f64) {
    let text = CASE_STUDY_TOML.replace(
        "[simulation]",
        &format!("[simulation]\nsample_rate_hz = {sample_rate_hz:.1}"),
    );
    let base = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    let loaded = LoadedProblem::from_source(SourceText::new("case-study.toml", text), base)
        .expect("case study with another sample rate");
    let model = crate::shared::case_study_variant(&loaded);
    let outcome = model.evaluate(&DesignPoint::BASELINE);
    assert!(outcome.state.is_physical(), "{}", outcome.state.describe());
    let m = outcome.metrics.expect("metrics");
    (m.peak_spl_db, m.peak_frequency_hz)
}

#[test]
fn halving_the_time_step_changes_peak_level_and_frequency_little() {
    let ((peak_a, f_a), (peak_b, f_b)) = rayon::join(|| baseline_at(200e3), || baseline_at(400e3));
    assert!(
        (peak_a - peak_b).abs() < 0.5,
        "peak {peak_a:.2} dB at 200 kHz vs {peak_b:.2} dB at 400 kHz"
    );
    assert!(
        (f_a - f_b).abs() < 0.005 * f_a,
        "frequency {f_a:.2} Hz vs {f_b:.2} Hz"
    );
}
