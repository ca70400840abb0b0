//! `[robust.uncertain]`: the scenario set a recommendation is judged over. Bad ranges are
//! refused with the file, line and key; the set is the same for the same seed; each
//! scenario's model is the case study with exactly the drawn inputs changed, and a tracking
//! drive follows the shifted wheel while a fixed drive does not.

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use dither_opt::model::{DesignPoint, Model, Variation};
use dither_opt::problem::{LoadedProblem, ProblemError, SourceText, CASE_STUDY_TOML};

fn load(text: &str) -> Result<LoadedProblem, ProblemError> {
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    LoadedProblem::from_source(SourceText::new("uncertain-edited.toml", text), base)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle present")
        + 1
}

#[test]
fn bad_uncertain_inputs_name_the_file_line_and_key() {
    let cases = [
        (
            "speed_kmh = [30.0, 60.0]",
            "speed_kmh = [60.0, 30.0]",
            "robust.uncertain.speed_kmh",
            "min <= max",
        ),
        (
            "scenarios = 8",
            "scenarios = 0",
            "robust.uncertain.scenarios",
            "from 1 to 64",
        ),
        (
            "wheel_frequency_shift = [-0.02, 0.01]",
            "wheel_frequency_shift = [-1.5, 0.01]",
            "robust.uncertain.wheel_frequency_shift",
            "above -1",
        ),
        (
            "wheel_damping_factor = [0.5, 2.0]",
            "wheel_damping_factor = [0.5, 2.0, 4.0]",
            "robust.uncertain.wheel_damping_factor",
            "expected 2 values [min, max] (factor), found 3",
        ),
        (
            "statistic = \"worst\"             # worst case over the nominal and the scenarios",
            "statistic = \"quantile\"\nquantile = 1.5",
            "robust.quantile",
            "(0, 1]",
        ),
    ];
    for (from, to, field, expected) in cases {
        assert!(CASE_STUDY_TOML.contains(from), "{from}");
        let text = CASE_STUDY_TOML.replacen(from, to, 1);
        let message = load(&text).expect_err(field).to_string();
        let line = line_of(&text, to.lines().last().unwrap_or(to));
        assert!(message.contains(field), "{field}: {message}");
        assert!(message.contains(expected), "{expected}: {message}");
        assert!(
            message.contains(&format!("uncertain-edited.toml:{line}")),
            "line {line}: {message}"
        );
    }
}

#[test]
fn run_refuses_a_bad_range_with_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.toml");
    let text = CASE_STUDY_TOML.replacen(
        "memory_time_factor = [0.5, 2.0]",
        "memory_time_factor = [-0.5, 2.0]",
        1,
    );
    std::fs::write(&bad, text).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .args(["run", "--quiet"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("robust.uncertain.memory_time_factor"),
        "{stderr}"
    );
    assert!(!dir.path().join("out").exists(), "nothing written");
}

#[test]
fn the_case_study_draws_eight_scenarios_within_their_ranges_reproducibly() {
    let loaded = LoadedProblem::case_study().expect("case study");
    let robust = &loaded.problem.robust;
    let set = robust.all_conditions(loaded.problem.seed);
    assert_eq!(set.len(), 8);
    assert_eq!(set, robust.all_conditions(loaded.problem.seed));
    for c in &set {
        let v = &c.inputs;
        let shift = v.wheel_frequency_shift.expect("shift drawn");
        assert!((-0.02..=0.01).contains(&shift), "{shift}");
        let speed = v.speed_kmh.expect("speed drawn");
        assert!((30.0..=60.0).contains(&speed), "{speed}");
        let memory = v.memory_time_factor.expect("memory drawn");
        assert!((0.5..=2.0).contains(&memory), "{memory}");
    }
}

/// The case study with the baffled wheel and a coarse wheel mesh (the radiation and the
/// modes' accuracy do not enter what is checked here), built once.
fn model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let text = CASE_STUDY_TOML
            .replacen(
                "wheel_radiation = \"bem\"",
                "wheel_radiation = \"baffled\"",
                1,
            )
            .replacen("element_size = 0.010", "element_size = 0.02", 1)
            .replacen("max_nodal_diameters = 40", "max_nodal_diameters = 6", 1);
        crate::shared::case_study_variant(&load(&text).expect("loads"))
    })
}

#[test]
fn a_scenario_shifts_the_wheel_and_a_tracking_drive_follows_it() {
    let model = model();
    let varied = model
        .varied(&Variation {
            wheel_frequency_shift: Some(-0.01),
            tracking_error: Some(2e-4),
            memory_time_factor: Some(2.0),
            ..Variation::default()
        })
        .expect("varied");
    for (a, b) in model.wheel.modes.iter().zip(&varied.wheel.modes) {
        assert_eq!(b.natural_frequency, a.natural_frequency * 0.99);
        assert_eq!(b.damping_ratio, a.damping_ratio);
    }
    for (a, b) in model.actuators.iter().zip(&varied.actuators) {
        for (m, n) in a.wheel.modes.iter().zip(&b.wheel.modes) {
            assert_eq!(n.natural_frequency, m.natural_frequency * 0.99);
        }
    }
    assert_eq!(
        varied.contact.friction_memory,
        model.contact.friction_memory.map(|t| 2.0 * t)
    );
    let entry = |name: &str| model.actuator(name).expect(name).0;
    let design = |name: &str| DesignPoint {
        actuator: Some(entry(name)),
        amplitude: 50.0,
        frequency: 1783.0,
        relative_bandwidth: None,
    };
    let tracked = varied.driven(&design("wheel-patches-tracked"));
    assert!((tracked.frequency - 1783.0 * 0.99 * (1.0 + 2e-4)).abs() < 1e-9);
    assert_eq!(varied.driven(&design("wheel-patches")).frequency, 1783.0);
    // On the problem's own wheel the tracking drive is at f0.
    assert_eq!(
        model.driven(&design("wheel-patches-tracked")).frequency,
        1783.0
    );
}
