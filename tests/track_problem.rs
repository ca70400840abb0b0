//! The `[track]` section: the case study parses with the paper's Table 6 values, and bad
//! values are reported at their key.

use dither_opt::problem::{LoadedProblem, SourceText, CASE_STUDY_TOML};
use dither_opt::track::{LateralSupport, RailSection, VerticalSupport};

#[test]
fn case_study_track_is_table6() {
    let loaded = LoadedProblem::case_study().expect("case study loads");
    let t = &loaded.problem.track;
    assert_eq!(t.vertical, VerticalSupport::paper_table6());
    assert_eq!(t.lateral, LateralSupport::paper_table6());
    assert_eq!(t.sleeper_spacing, 0.6);
    assert_eq!(RailSection::from_input(t).expect("built in").area, 76.70e-4);
}

#[test]
fn bad_track_values_name_their_key() {
    let text = CASE_STUDY_TOML.replace("pad_stiffness = 350e6", "pad_stiffness = -350e6");
    let err = LoadedProblem::from_source(SourceText::new("t.toml", text), ".".into())
        .expect_err("negative stiffness");
    assert_eq!(err.field(), Some("track.vertical.pad_stiffness"), "{err}");

    let text = CASE_STUDY_TOML.replace("rail = \"UIC60\"", "rail = \"UIC54\"");
    let err = LoadedProblem::from_source(SourceText::new("t.toml", text), ".".into())
        .expect_err("unknown rail");
    assert_eq!(err.field(), Some("track.rail"), "{err}");

    let text = CASE_STUDY_TOML
        .lines()
        .map(|l| {
            if l.starts_with("[track.fit]") {
                "[track.fit]\ndamping_ratios = [-0.01, 0.1]".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let err = LoadedProblem::from_source(SourceText::new("t.toml", text), ".".into())
        .expect_err("negative damping ratio");
    assert_eq!(err.field(), Some("track.fit.damping_ratios[0]"), "{err}");
}
