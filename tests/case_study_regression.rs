//! The case study's recorded figures (`results/paper-r220-freight/known-optima.json`,
//! written by `dither-opt validate`) are reproduced. A changed figure must be a deliberate,
//! reviewed update of that file: rerun `dither-opt validate` and commit its output.

use dither_opt::model::DesignPoint;
use dither_opt::problem::LoadedProblem;
use rayon::prelude::*;
use serde_json::Value;

/// Level tolerance, dB: the run is deterministic (same binary, same inputs), so any drift
/// above round-off is a change of the model; 0.5 dB is far below what a listener notices and
/// far above round-off.
const LEVEL_TOLERANCE_DB: f64 = 0.5;

#[test]
fn case_study_figures_match_known_optima() {
    let text = include_str!("../results/paper-r220-freight/known-optima.json");
    let known: Value = serde_json::from_str(text).expect("known-optima.json parses");
    let loaded = LoadedProblem::case_study().expect("case study loads");
    assert_eq!(
        known["problem_sha256"].as_str(),
        Some(loaded.hash.as_str()),
        "the case study changed since known-optima.json was written: rerun `dither-opt validate`"
    );
    let model = &*crate::shared::CASE_STUDY;
    let two_zero = model
        .wheel
        .modes
        .iter()
        .find(|m| m.nodal_diameters == 2 && m.nodal_circles == 0)
        .map(|m| m.natural_frequency)
        .expect("a (2,0) mode");
    let recorded = known["wheel_2_0_hz"].as_f64().expect("recorded (2,0)");
    assert!(
        (two_zero - recorded).abs() < 1e-6 * recorded,
        "{two_zero} vs {recorded}"
    );

    let designs = known["designs"].as_array().expect("designs");
    let checks: Vec<String> = designs
        .par_iter()
        .filter_map(|d| {
            let design: DesignPoint = serde_json::from_value(d["design"].clone()).expect("design");
            let outcome = model.evaluate(&design);
            let label = d["label"].as_str().unwrap_or("?");
            let now = outcome
                .metrics
                .as_ref()
                .map(|m| (m.peak_spl_db, m.total(loaded.problem.radiation.weighting)));
            let then = d["peak_spl_db"].as_f64().zip(d["total_spl_db"].as_f64());
            // What the listener hears over the pass-by, where recorded.
            let heard_now = outcome
                .listener
                .as_ref()
                .map(|l| (l.passby.l_pafmax_db, l.passby.l_paeq_tp_db));
            let heard_then = d["l_pafmax_db"].as_f64().zip(d["l_paeq_tp_db"].as_f64());
            let mut problems = Vec::new();
            match (now, then) {
                (Some((p, t)), Some((p0, t0))) => {
                    if (p - p0).abs() > LEVEL_TOLERANCE_DB || (t - t0).abs() > LEVEL_TOLERANCE_DB {
                        problems.push(format!(
                            "{label}: peak {p:.2} vs {p0:.2} dB, total {t:.2} vs {t0:.2} dB"
                        ));
                    }
                }
                (None, None) => {}
                (now, then) => problems.push(format!(
                    "{label}: figures {now:?} vs recorded {then:?} ({})",
                    outcome.state.describe()
                )),
            }
            if let (Some((m, e)), Some((m0, e0))) = (heard_now, heard_then) {
                if (m - m0).abs() > LEVEL_TOLERANCE_DB || (e - e0).abs() > LEVEL_TOLERANCE_DB {
                    problems.push(format!(
                        "{label}: pass-by L_pAFmax {m:.2} vs {m0:.2} dB, L_pAeq,Tp {e:.2} vs {e0:.2} dB"
                    ));
                }
            } else if heard_then.is_some() {
                problems.push(format!("{label}: no pass-by figures ({})", outcome.state.describe()));
            }
            (!problems.is_empty()).then(|| problems.join("; "))
        })
        .collect();
    assert!(
        checks.is_empty(),
        "drift from known-optima.json: {checks:#?}"
    );
}
