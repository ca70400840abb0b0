//! The plots. Each function takes report data and returns a [`Figure`] (SVG and PNG of the
//! same drawing); axis labels carry units. Text uses the embedded DejaVu Sans
//! ([`crate::report::font`]).

pub mod common;
pub mod convergence;
pub mod panel;
pub mod pareto;
pub mod spectrum;
pub mod study;
pub mod sweep;
pub mod time;

pub use common::Figure;
pub use convergence::convergence;
pub use pareto::{pareto_compare, pareto_front, FrontRun};
pub use spectrum::spectra;
pub use study::study_designs;
pub use sweep::{sweep, tornado, tornado_panels};
pub use time::{elongation, time_histories};
