//! The track: vertical and lateral rail receptance at the contact and its passive modal
//! state-space form (paper Eqs 5-6, Tables 5-6; MODEL.md Sec 5).
//!
//! Pipeline: `[track]` ([`crate::problem::track::TrackInput`]) → rail FE on discrete
//! supports ([`beam::RailFe`]) or an imported receptance → passive rational fit
//! ([`fit::fit_passive`]) → [`TrackModel`], whose [`PassiveModel`]s are sums of
//! mass-normalised modal oscillators `q'' + 2ζω q' + ω² q = √r F`, `x = √r q` — the form the
//! simulation discretises exactly (Eq 5: `ẏ = A y + B f`, Eq 6: `v = C y`).
//!
//! Vertical and lateral are independent unless the contact is off the head's centreline
//! (`[track] contact_offset`): then the 2x2 point receptance ([`cross`]) is fitted as one
//! passive matrix model ([`fit::matrix`]) and replaces the two scalar models at the contact.

pub mod bay;
pub mod beam;
pub mod blocks;
pub mod cross;
pub mod features;
pub mod fit;
pub mod receptance;
pub mod section;
pub mod supports;
pub mod transfer;

pub use beam::{ContactPosition, Direction, FeResponse, MeshSettings, RailFe};
pub use cross::ReceptanceMatrix;
pub use fit::{
    fit_passive, fit_passive_matrix, DecadeError, DirectionFitReport, FitError, FitSettings,
    MatrixFitReport, MatrixModel, MatrixTerm, ModalTerm, PassiveModel, FIT_ACCURACY_DB,
};
pub use receptance::{decay_rate, log_grid, Receptance};
pub use section::{RailMaterial, RailSection};
pub use supports::{LateralSupport, SupportDamping, VerticalSupport};
pub use transfer::{RailPoint, TransferMatrix};

use crate::problem::receptance_file::ImportedReceptance;
use crate::problem::track::TrackInput;
use crate::problem::Problem;

/// Errors of the track model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// The FE system could not be solved (an undamped resonance of the chain).
    #[error("the rail FE system is singular at {frequency_hz} Hz")]
    Singular {
        /// Frequency, Hz.
        frequency_hz: f64,
    },
    /// The rail section named is not built in and no custom section was given.
    #[error("unknown rail section {name:?} (built in: {known:?}); give [track.section]")]
    UnknownSection {
        /// The name given.
        name: String,
        /// The built-in names.
        known: Vec<String>,
    },
    /// The band is not a positive increasing range.
    #[error("the fit band [{0}, {1}] Hz is not a positive increasing range")]
    Band(f64, f64),
    /// The vertical-lateral coupling cannot be built as asked.
    #[error("vertical-lateral coupling: {0}")]
    Coupling(&'static str),
    /// The passive fit failed.
    #[error("{direction} fit: {source}")]
    Fit {
        /// "vertical" or "lateral".
        direction: &'static str,
        /// Why.
        #[source]
        source: FitError,
    },
}

/// Fit reports of both directions.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FitReport {
    /// Vertical fit.
    pub vertical: DirectionFitReport,
    /// Lateral fit.
    pub lateral: DirectionFitReport,
}

/// The built track: fitted passive models and the receptances they fit.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TrackModel {
    /// Vertical receptance model at the contact (direction 3).
    pub vertical: PassiveModel,
    /// Lateral receptance model at the contact (direction 2), including the grounded stack
    /// spring if one was given.
    pub lateral: PassiveModel,
    /// The vertical receptance fitted (FE or imported), m/N.
    pub vertical_receptance: Receptance,
    /// The lateral receptance fitted (FE or imported, with the stack spring), m/N.
    pub lateral_receptance: Receptance,
    /// The lateral receptance without the stack spring (FE or imported), m/N.
    pub lateral_receptance_without_spring: Receptance,
    /// Fit error per decade and order.
    pub report: FitReport,
    /// The vertical FE response at the key nodes (None when imported).
    pub vertical_fe: Option<FeResponse>,
    /// The lateral FE response at the key nodes, without the stack spring (None when
    /// imported).
    pub lateral_fe: Option<FeResponse>,
    /// The frequency band fitted, Hz.
    pub band_hz: [f64; 2],
    /// The vertical-lateral coupled model at an off-centre contact; `None` when the contact
    /// is centred (the scalar models act).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupled: Option<CoupledTrack>,
}

/// The 2x2 point receptance at an off-centre contact and its passive matrix model.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct CoupledTrack {
    /// Contact offset from the head's centreline, m, positive to the field side.
    pub offset: f64,
    /// The matrix fitted (with the stack's grounded lateral impedance, if any), m/N.
    pub receptance: ReceptanceMatrix,
    /// The matrix without the stack, m/N.
    pub receptance_without_spring: ReceptanceMatrix,
    /// The passive matrix model.
    pub model: MatrixModel,
    /// How good it is.
    pub report: MatrixFitReport,
}

impl CoupledTrack {
    /// Builds and fits the matrix at `offset` (m) for the FE of `input` over `band_hz`, with
    /// a grounded lateral stiffness `impedance(f)` (N/m) at the contact if given, on the poles
    /// of the scalar fits `lateral` and `vertical`.
    fn build(
        input: &TrackInput,
        bare: ReceptanceMatrix,
        impedance: Option<&dyn Fn(f64) -> nalgebra::Complex<f64>>,
        scalar: (&PassiveModel, &PassiveModel),
        band_hz: [f64; 2],
    ) -> Result<CoupledTrack, TrackError> {
        let receptance = match impedance {
            Some(k) => bare.with_grounded_lateral_impedance(k),
            None => bare.clone(),
        };
        let (model, report) =
            fit_passive_matrix(&receptance, scalar.0, scalar.1, band_hz, &input.fit).map_err(
                |source| TrackError::Fit {
                    direction: "vertical-lateral",
                    source,
                },
            )?;
        Ok(CoupledTrack {
            offset: input.contact_offset,
            receptance,
            receptance_without_spring: bare,
            model,
            report,
        })
    }
}

/// The band the track must be fitted over for a problem, Hz: from the analysis band's lower
/// edge to the larger of its top and the highest dither frequency searched.
pub fn fit_band(problem: &Problem) -> [f64; 2] {
    [problem.radiation.band_hz[0], problem.highest_frequency()]
}

impl TrackModel {
    /// Builds the track for `band_hz` (Hz). `imported` replaces the FE for the directions it
    /// holds. `lateral_spring_at_contact` (N/m) adds a grounded spring at the contact in the
    /// lateral direction (a piezo stack fixed at one end, Eq 21) before fitting.
    pub fn build(
        input: &TrackInput,
        imported: Option<&ImportedReceptance>,
        band_hz: [f64; 2],
        lateral_spring_at_contact: Option<f64>,
    ) -> Result<TrackModel, TrackError> {
        if !(band_hz[0] > 0.0 && band_hz[1] > band_hz[0] && band_hz[1].is_finite()) {
            return Err(TrackError::Band(band_hz[0], band_hz[1]));
        }
        let grid = log_grid(band_hz[0], band_hz[1], input.model.frequency_points);
        // The point receptance at the contact and the key-node responses of one direction.
        let fe = |direction: Direction| -> Result<(Receptance, FeResponse), TrackError> {
            let rail = RailFe::from_input(input, direction, band_hz[1])?;
            let resp = rail.solve(&grid)?;
            let point = match rail.contact {
                ContactPosition::BayAverage => {
                    rail.bay_average_receptance(&grid, bay::bay_intervals(&rail))?
                }
                ContactPosition::Midspan | ContactPosition::AboveSleeper => Receptance {
                    frequencies: grid.clone(),
                    values: resp.point(),
                },
            };
            Ok((point, resp))
        };
        let (vertical_receptance, vertical_fe) = match imported.and_then(|i| i.vertical.clone()) {
            Some(r) => (r, None),
            None => {
                let (point, resp) = fe(Direction::Vertical(input.vertical))?;
                (point, Some(resp))
            }
        };
        let (lateral_bare, lateral_fe) = match imported.and_then(|i| i.lateral.clone()) {
            Some(r) => (r, None),
            None => {
                let (point, resp) = fe(Direction::Lateral(input.lateral))?;
                (point, Some(resp))
            }
        };
        let lateral_receptance = match lateral_spring_at_contact {
            Some(k) => lateral_bare.with_grounded_spring(k),
            None => lateral_bare.clone(),
        };
        let (vertical, vreport) =
            fit_passive(&vertical_receptance, band_hz, &input.fit).map_err(|source| {
                TrackError::Fit {
                    direction: "vertical",
                    source,
                }
            })?;
        let (lateral, lreport) =
            fit_passive(&lateral_receptance, band_hz, &input.fit).map_err(|source| {
                TrackError::Fit {
                    direction: "lateral",
                    source,
                }
            })?;
        let coupled = if input.contact_offset != 0.0 {
            if vertical_fe.is_none() || lateral_fe.is_none() {
                return Err(TrackError::Coupling(
                    "a contact offset needs the FE track (the receptance is imported)",
                ));
            }
            let rail = RailFe::from_input(input, Direction::Lateral(input.lateral), band_hz[1])?;
            let bare = rail.receptance_matrix(&vertical_receptance, input.contact_offset)?;
            let spring =
                lateral_spring_at_contact.map(|k| move |_: f64| nalgebra::Complex::new(k, 0.0));
            Some(CoupledTrack::build(
                input,
                bare,
                spring
                    .as_ref()
                    .map(|k| k as &dyn Fn(f64) -> nalgebra::Complex<f64>),
                (&lateral, &vertical),
                band_hz,
            )?)
        } else {
            None
        };
        Ok(TrackModel {
            vertical,
            lateral,
            vertical_receptance,
            lateral_receptance,
            lateral_receptance_without_spring: lateral_bare,
            report: FitReport {
                vertical: vreport,
                lateral: lreport,
            },
            vertical_fe,
            lateral_fe,
            band_hz,
            coupled,
        })
    }

    /// The same track with a different grounded lateral spring at the contact (N/m; `None`
    /// for none): reuses the FE (or imported) receptance and refits only the lateral model,
    /// so a stack-stiffness sweep costs one fit per stiffness.
    pub fn with_lateral_spring(
        &self,
        input: &TrackInput,
        lateral_spring_at_contact: Option<f64>,
    ) -> Result<TrackModel, TrackError> {
        let bare = &self.lateral_receptance_without_spring;
        let lateral_receptance = match lateral_spring_at_contact {
            Some(k) => bare.with_grounded_spring(k),
            None => bare.clone(),
        };
        self.with_lateral_receptance(input, lateral_receptance, bare.clone())
    }

    // Stack rows: a lateral receptance computed elsewhere.
    /// The same track with the lateral model refitted to `lateral_receptance` (m/N, on any
    /// grid inside the band; e.g. the FE with a row of stack springs at their positions,
    /// [`transfer`]), whose receptance without the springs is `without_spring`. The vertical
    /// model and the FE key-node responses are kept.
    pub fn with_lateral_receptance(
        &self,
        input: &TrackInput,
        lateral_receptance: Receptance,
        without_spring: Receptance,
    ) -> Result<TrackModel, TrackError> {
        let (lateral, lreport) = fit_passive(&lateral_receptance, self.band_hz, &input.fit)
            .map_err(|source| TrackError::Fit {
                direction: "lateral",
                source,
            })?;
        let coupled = match &self.coupled {
            Some(c) => {
                let bare = c.receptance_without_spring.clone();
                let impedance = bare
                    .grounded_impedance_between(&without_spring, &lateral_receptance)
                    .ok_or(TrackError::Coupling(
                        "a lateral receptance on another grid than the coupled matrix's \
                         (a stack row away from the contact)",
                    ))?;
                let k = |f: f64| {
                    let i = crate::numerics::nearest_index(&bare.frequencies, f);
                    impedance[i]
                };
                Some(CoupledTrack::build(
                    input,
                    bare.clone(),
                    Some(&k),
                    (&lateral, &self.vertical),
                    self.band_hz,
                )?)
            }
            None => None,
        };
        let mut model = self.clone();
        model.lateral = lateral;
        model.lateral_receptance = lateral_receptance;
        model.lateral_receptance_without_spring = without_spring;
        model.report.lateral = lreport;
        model.coupled = coupled;
        Ok(model)
    }

    /// The same track with both directions refitted to other point receptances at the
    /// contact (m/N, on any grids inside the band, without a stack spring): the track with
    /// the contact frozen at another place in the bay ([`bay`]). The FE key-node responses
    /// are kept.
    pub fn with_point_receptances(
        &self,
        input: &TrackInput,
        vertical_receptance: Receptance,
        lateral_receptance: Receptance,
    ) -> Result<TrackModel, TrackError> {
        if self.coupled.is_some() {
            return Err(TrackError::Coupling(
                "the contact frozen elsewhere in the bay is not modelled with an offset",
            ));
        }
        let (vertical, vreport) = fit_passive(&vertical_receptance, self.band_hz, &input.fit)
            .map_err(|source| TrackError::Fit {
                direction: "vertical",
                source,
            })?;
        let mut model =
            self.with_lateral_receptance(input, lateral_receptance.clone(), lateral_receptance)?;
        model.vertical = vertical;
        model.vertical_receptance = vertical_receptance;
        model.report.vertical = vreport;
        Ok(model)
    }

    /// Transfer receptance from the contact to the key node (whole or half bay) nearest
    /// `distance` along the rail (m), with the distance used; `None` for an imported
    /// direction. `lateral` selects the direction.
    pub fn transfer_receptance(&self, lateral: bool, distance: f64) -> Option<(f64, Receptance)> {
        let fe = if lateral {
            self.lateral_fe.as_ref()
        } else {
            self.vertical_fe.as_ref()
        }?;
        let (d, values) = fe.transfer(distance);
        Some((
            d,
            Receptance {
                frequencies: fe.frequencies.clone(),
                values,
            },
        ))
    }
}
