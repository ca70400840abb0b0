//! One-at-a-time sensitivity of the no-control squeal and of the recommended designs to the
//! inputs the paper does not pin down: friction level, shear strengths, creepage,
//! speed, normal force, wheel damping and the receiver position.
//!
//! For each factor ([`FactorKind`], with its range and the range's source) the model is
//! rebuilt at the low and at the high value ([`Model::varied`](crate::model::Model::varied):
//! only the contact, the radiator or the modal damping change) and every subject (the
//! baseline and the designs) is evaluated there. The cost is
//! `subjects x (1 + 2 factors)` evaluations ([`evaluation_count`]), run in parallel and
//! collected in job order: the study is deterministic and independent of the thread count.
//!
//! A recommendation *flips* at a factor value when another design subject beats the design
//! recommended for an objective there by more than [`Settings::flip_tolerance_db`] (default
//! 1 dB: the order of the level scatter between repeated pass-bys, below which a ranking of
//! designs means little), or when the recommended one becomes infeasible there.
//!
//! ```text
//! Model ─► varied(low), varied(high) per factor ─► evaluate every subject ─► FactorRow
//!                                                        └► flips against the recommended
//! ```

mod factors;
mod margin;
mod study;

pub use factors::{Factor, FactorKind, Side};
pub use margin::{quench_margins, quench_margins_interruptible, scan_values, QuenchMargin};
pub use study::{
    best_at_nominal, evaluation_count, flips, run, run_interruptible, FactorRow, Flip, Objective,
    Outcome, Recommended, SensitivityStudy, Subject,
};

use serde::{Deserialize, Serialize};

use crate::model::ModelError;

/// Errors of the study: bad settings, or a varied model that cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum SensitivityError {
    /// A setting out of range.
    #[error("sensitivity settings: {field}: expected {expected}, found {found}")]
    Settings {
        /// The setting.
        field: String,
        /// What was expected.
        expected: String,
        /// What was found.
        found: String,
    },
    /// The model at a factor's value could not be built.
    #[error("sensitivity: the model at {factor} = {value}: {source}")]
    Model {
        /// Factor key.
        factor: String,
        /// The value.
        value: f64,
        /// Why.
        source: Box<ModelError>,
    },
    /// The stop flag was set ([`crate::interrupt::Interrupt`]): the study stopped between
    /// evaluations and its results were dropped.
    #[error("sensitivity: interrupted")]
    Interrupted,
}

/// Settings of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Factors studied, in table order. Default: all of [`FactorKind::ALL`].
    pub factors: Vec<FactorKind>,
    /// A recommendation flips when another design is better by more than this, dB.
    /// Default 1 dB.
    pub flip_tolerance_db: f64,
    /// Whether `dither-opt run` computes the study of its recommended designs after the
    /// search. Default true (`run --no-sensitivity` turns it off).
    pub in_run: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            factors: FactorKind::ALL.to_vec(),
            flip_tolerance_db: 1.0,
            in_run: true,
        }
    }
}

impl Settings {
    /// Checks the settings; names the bad field.
    pub fn validate(&self) -> Result<(), SensitivityError> {
        if !(self.flip_tolerance_db.is_finite() && self.flip_tolerance_db >= 0.0) {
            return Err(SensitivityError::Settings {
                field: "flip_tolerance_db".into(),
                expected: "a finite tolerance >= 0 dB".into(),
                found: self.flip_tolerance_db.to_string(),
            });
        }
        for (i, f) in self.factors.iter().enumerate() {
            if self.factors[..i].contains(f) {
                return Err(SensitivityError::Settings {
                    field: "factors".into(),
                    expected: "each factor once".into(),
                    found: format!("{} twice", f.key()),
                });
            }
        }
        Ok(())
    }

    /// Settings with the factors named by their keys (comma-separated, e.g.
    /// `mu_static,speed_kmh`).
    pub fn with_factor_keys(mut self, keys: &str) -> Result<Settings, SensitivityError> {
        self.factors = keys
            .split(',')
            .map(str::trim)
            .filter(|k| !k.is_empty())
            .map(|k| {
                FactorKind::parse(k).ok_or_else(|| SensitivityError::Settings {
                    field: "factors".into(),
                    expected: format!(
                        "factor keys among {}",
                        FactorKind::ALL.map(FactorKind::key).join(", ")
                    ),
                    found: k.to_string(),
                })
            })
            .collect::<Result<_, _>>()?;
        self.validate()?;
        Ok(self)
    }
}
