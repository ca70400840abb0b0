//! A model built beside another (`Model::build_reusing`) is the model a full build gives,
//! field by field and bit for bit, whichever inputs changed: the components whose inputs
//! are the same are taken over, the others built. On the cut-down case study of
//! tests/run_reliability.rs.

use dither_opt::model::Model;
use dither_opt::problem::{LoadedProblem, SourceText};

use crate::run_reliability::fixture::{edit, PROBLEM};

/// The cut-down case study with the case study's fixed-drive patch set added to its
/// catalogue.
fn with_patches() -> String {
    let case = dither_opt::problem::CASE_STUDY_TOML;
    let entries: Vec<usize> = case
        .match_indices("[[actuators.entry]]")
        .map(|(i, _)| i)
        .collect();
    let patches = &case[entries[1]..entries[2]];
    let radiation = PROBLEM
        .find("# ---------------------------------------------------------------- radiation")
        .expect("a radiation section");
    let mut text = PROBLEM.clone();
    text.insert_str(radiation, patches);
    edit(
        &text,
        "# wheel-patches = [1.0, 200.0]",
        "wheel-patches = [1.0, 200.0]",
    )
}

fn load(text: &str) -> LoadedProblem {
    let base = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    LoadedProblem::from_source(SourceText::new("cut-down.toml", text), base).expect("loads")
}

/// Debug prints every float exactly: equal prints are equal models.
fn assert_same(reused: &Model, built: &Model, what: &str) {
    assert!(
        format!("{reused:?}") == format!("{built:?}"),
        "{what}: the model built beside the base differs from the one built in full"
    );
}

#[test]
fn a_model_built_beside_another_is_the_full_build() {
    let base = &*crate::shared::CUT_DOWN;
    // Contact and operating inputs only: every component is taken over.
    let contact = load(&edit(
        &edit(
            &PROBLEM,
            "rail_shear_strength = 508e6",
            "rail_shear_strength = 480e6",
        ),
        "lateral_creepage = ",
        "lateral_creepage = 0.012 #",
    ));
    // The track's pads: the track and the catalogue's bodies are built again, the wheel's
    // modes and radiators taken over.
    let track = load(&edit(
        &PROBLEM,
        "pad_stiffness = 350e6",
        "pad_stiffness = 500e6",
    ));
    // The sample rate: the radiators (their delays) and the catalogue are built again.
    let rate = load(&edit(
        &PROBLEM,
        "sample_rate_hz = 50e3",
        "sample_rate_hz = 60e3",
    ));
    let c = (
        Model::build_reusing(&rate, base).expect("builds beside"),
        Model::build(&rate).expect("builds"),
    );
    assert_same(&c.0, &c.1, "a sample-rate change");
    let (a, b) = rayon::join(
        || {
            let reused = Model::build_reusing(&contact, base).expect("builds beside");
            (reused, Model::build(&contact).expect("builds"))
        },
        || {
            let reused = Model::build_reusing(&track, base).expect("builds beside");
            (reused, Model::build(&track).expect("builds"))
        },
    );
    // A track change beside a model with patches: the patched wheel's bodies are taken
    // over, on the new track.
    let patched = Model::build(&load(&with_patches())).expect("builds with patches");
    let track_patched = load(&edit(
        &with_patches(),
        "pad_stiffness = 350e6",
        "pad_stiffness = 500e6",
    ));
    assert_same(
        &Model::build_reusing(&track_patched, &patched).expect("builds beside"),
        &Model::build(&track_patched).expect("builds"),
        "a track change with patches",
    );
    assert_same(&a.0, &a.1, "a contact change");
    assert_same(&b.0, &b.1, "a track change");
    // Different inputs did give a different model (the comparison can fail).
    assert!(format!("{:?}", b.1.track) != format!("{:?}", base.track));
}
