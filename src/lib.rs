//! # dither-opt
//!
//! Design of piezoelectric dither control against railway curve squeal, after the dither
//! squeal paper (equation numbers in the documentation are the paper's).
//!
//! The data flow is the module order:
//!
//! ```text
//! problem ──► model ──► sim ──► metrics ──► optimise / pareto ──► sensitivity ──► studies ──► report
//! (file,      (wheel,   (time    (spectra,   (argmin search,      (one at a time   (run,        (plots, HTML,
//!  checks)     track,    domain,  SPL,        clarabel QPs,        around the       validate,    JSON/CSV, WAV:
//!              contact,  stab-    limits)     Pareto front;       recommended      study: each  the only layer
//!              actuator, ility)               robust: several     designs)         returns the  that writes
//!              radiation)                     conditions)                          report data) files)
//! ```
//!
//! Physical components (`wheel`, `track`, `contact`, `actuator`, `radiation`) each turn their
//! section of the problem file into a built component; the integrator in `sim` couples them.
//! `problem` is the schema and the parsers only and imports nothing from the physics (only
//! the leaf `numerics`): an input type a component also computes with (the rail section, the
//! supports, a weighting) is defined in `problem`, and the component re-exports it and adds
//! its physics in its own `impl` blocks.
//! The studies (`run`, `validate`, `study`) are library functions over a problem or a built
//! model; they print nothing and write nothing, and `report` renders and writes what they
//! return. The binary's `cli` only parses arguments, shows progress and prints. Units are SI
//! everywhere inside.

#![warn(missing_docs)]

// problem -> model (physical components) -> sim -> metrics -> optimise -> report
pub mod problem;

pub mod actuator;
pub mod contact;
pub mod radiation;
pub mod track;
pub mod wheel;

pub mod model;

pub mod sim;

pub mod metrics;

pub mod optimise;
pub mod pareto;

pub mod sensitivity;

// The studies: each returns the report's data.
pub mod run;
pub mod study;
pub mod validate;

pub mod report;

// Shared by every phase of a run: the stop request of Ctrl-C, and files that are written
// whole or not at all (checkpoints, the model-build cache).
pub mod interrupt;
pub mod numerics;
pub mod sealed;
