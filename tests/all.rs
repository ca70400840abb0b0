//! The integration tests, one module per file of `tests/`, built into one test binary.
//!
//! One binary instead of one per file: each integration-test crate links the whole library
//! and its dependencies again, and with 33 of them the links were about half of a cold
//! `cargo test --release` (`autotests = false` in `Cargo.toml`). The files are unchanged
//! otherwise; `cargo test --release <module>::` runs one of them.

mod actuator;
mod audio;
mod case_study_front;
mod case_study_regression;
mod case_study_squeal;
mod contact;
mod effort_objective;
mod input_refusals;
mod listener;
mod metrics;
mod model_cache;
mod model_reuse;
mod optimiser_fronts;
mod optimiser_resolution;
mod optimiser_run;
mod patch_rotation;
mod problem_edits;
mod problem_errors;
mod problem_fuzz;
mod radiation;
mod report;
mod report_first_screen;
mod report_plots;
mod robust_design;
mod run_outputs;
mod run_reliability;
mod sensitivity;
mod shared;
mod sim_convergence;
mod sim_reference;
mod stack_rod;
mod stack_row;
mod study;
mod tangential_compliance;
mod track_bay;
mod track_case_study;
mod track_fit;
mod track_fit_stiff;
mod track_problem;
mod track_receptance_file;
mod track_winkler;
mod uncertain_inputs;
mod vertical_lateral;
mod wheel_case_study;
mod wheel_cli;
mod wheel_input;
mod wheel_plate;
mod wheel_ring;
mod wheel_round_trip;
mod wheelset;
