//! `[design] effort_objective = true` makes the control effort a third objective (MODEL.md
//! Sec 10): the drive's reactive power (1/2) C V0^2 omega0 of a sine (the power an amplifier
//! must circulate through a capacitive load), zero without control.

use std::path::PathBuf;

use dither_opt::model::{DesignPoint, DesignProblem};
use dither_opt::optimise::Evaluator;
use dither_opt::pareto::Resolution;
use dither_opt::problem::{LoadedProblem, SourceText, CASE_STUDY_TOML};

#[test]
fn effort_is_the_third_objective_and_is_the_drives_reactive_power() {
    // Shortened runs: the objective's bookkeeping does not depend on the duration.
    let text = CASE_STUDY_TOML
        .replacen("\nduration = ", "\n# shipped: duration = ", 1)
        .replacen(
            "[simulation]",
            "[simulation]\nduration = 0.12\nanalysis_window = 0.05",
            1,
        )
        // Whatever the shipped case study says, the key is set here.
        .replacen(
            "\neffort_objective = ",
            "\n# shipped: effort_objective = ",
            1,
        )
        .replacen("\n[design]\n", "\n[design]\neffort_objective = true\n", 1);
    let loaded = LoadedProblem::from_source(
        SourceText::new("effort.toml", text),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems"),
    )
    .expect("the case study with the effort objective loads");
    assert!(loaded.problem.design.effort_objective);
    let model = crate::shared::case_study_variant(&loaded);
    let problem = DesignProblem::new(&model);
    assert_eq!(problem.n_objectives(), 3);
    // The shipped 0.1 dB front resolution on both levels, and on the effort as a level.
    assert_eq!(
        problem.objective_resolutions(),
        vec![
            Resolution::Absolute(0.1),
            Resolution::Absolute(0.1),
            Resolution::Decibel(0.1)
        ]
    );

    let baseline = problem.judge(&DesignPoint::BASELINE);
    assert_eq!(baseline.objectives.len(), 3);
    assert_eq!(baseline.objectives[2], 0.0);

    let (stack, _) = model
        .actuator("rail-stack")
        .expect("the case study's stack");
    let (v0, f0) = (10.0, 10_000.0);
    let judged = problem.judge(&DesignPoint {
        actuator: Some(stack),
        amplitude: v0,
        frequency: f0,
        relative_bandwidth: None,
    });
    let limits = judged
        .details
        .limits
        .as_ref()
        .expect("limits of a stack design");
    let closed_form = 0.5 * limits.capacitance * v0 * v0 * std::f64::consts::TAU * f0;
    assert!(
        (judged.objectives[2] - closed_form).abs() <= 1e-12 * closed_form,
        "effort {} VA vs (1/2) C V0^2 omega0 = {closed_form} VA",
        judged.objectives[2]
    );
    // The two level objectives are the design's headline levels (the pass-by's by default).
    assert_eq!(
        judged.objectives[..2],
        judged
            .details
            .headline
            .expect("a physical run has its headline levels")[..]
    );
    let heard = judged.details.listener.as_ref().expect("pass-by figures");
    assert_eq!(judged.objectives[0], heard.passby.l_pafmax_db);
    assert_eq!(judged.objectives[1], heard.passby.l_paeq_tp_db);
}
