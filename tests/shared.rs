//! The built-in case study's model, built once for every test module that reads it as it
//! is (each build is the wheel FE, the boundary elements, the track FE and fits: about 26 s
//! of CPU).

use std::sync::LazyLock;

use dither_opt::model::Model;
use dither_opt::problem::LoadedProblem;

/// The built-in case study, built.
pub static CASE_STUDY: LazyLock<Model> = LazyLock::new(|| {
    let loaded = LoadedProblem::load(None).expect("the built-in case study loads");
    Model::build(&loaded).expect("the case study builds")
});
