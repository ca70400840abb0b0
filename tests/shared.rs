//! The built-in case study's model and the cut-down case study's, each built once for every
//! test module that reads it or builds a variant of it (`Model::build_reusing` takes the
//! components a variant leaves unchanged from these). A full case-study build is the wheel
//! FE, the boundary elements, the track FE and fits: about 26 s of CPU.

use std::path::PathBuf;
use std::sync::LazyLock;

use dither_opt::model::Model;
use dither_opt::problem::{LoadedProblem, SourceText};

/// The built-in case study, built.
pub static CASE_STUDY: LazyLock<Model> = LazyLock::new(|| {
    let loaded = LoadedProblem::load(None).expect("the built-in case study loads");
    Model::build(&loaded).expect("the case study builds")
});

/// The cut-down case study of tests/run_reliability.rs, built.
pub static CUT_DOWN: LazyLock<Model> = LazyLock::new(|| {
    let text = crate::run_reliability::fixture::PROBLEM.as_str();
    Model::build(&load("cut-down.toml", text)).expect("the cut-down case study builds")
});

/// A problem text, loaded as a file `name` in `problems/` (where its data files are).
pub fn load(name: &str, text: &str) -> LoadedProblem {
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    LoadedProblem::from_source(SourceText::new(name, text), base).expect("the problem loads")
}

/// A variant of the case study, built beside it.
pub fn case_study_variant(loaded: &LoadedProblem) -> Model {
    Model::build_reusing(loaded, &CASE_STUDY).expect("the case-study variant builds")
}
