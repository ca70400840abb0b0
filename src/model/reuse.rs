//! What each component of a model was built from, so that a model built again with some
//! inputs changed ([`super::Model::build_reusing`]: a validation row, a study's variant, a
//! test's edit of the case study) takes the components whose inputs did not change from
//! the model before instead of solving them again.
//!
//! A component's key is the SHA-256 of exactly what its build reads: the input sections
//! (CBOR of the parsed values, defaults included), the derived values it is given (band
//! limits, sample rate) and the bytes of the data files. A component is reused only when
//! both models carry a key for it and the keys are equal; a component changed after its
//! build (a model at a sensitivity factor's value or a robust condition,
//! [`super::Model::varied`]) carries none.

use serde::Serialize;
use sha2::{Digest, Sha256};

use super::ModelError;
use crate::actuator::Actuator;
use crate::problem::LoadedProblem;

/// A component's key.
pub type BuildKey = [u8; 32];

/// The keys of a model's components; `None` where a component was changed after its build.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BuildKeys {
    /// The wheel's modes: `[wheel]`, the modal file, the band top.
    pub wheel: Option<BuildKey>,
    /// The track's fitted models: `[track]`, the receptance file, the fitted band.
    pub track: Option<BuildKey>,
    /// The plain wheel's radiator: the wheel, `[radiation]`, the sample rate.
    pub radiator: Option<BuildKey>,
    /// The plain wheel's far field: the wheel, `[radiation]`, the listener's wheel
    /// radiation.
    pub far_field: Option<BuildKey>,
    /// Each catalogue entry's bodies, in file order: the entry, the wheel (and for a rail
    /// stack the track) it acts on, and what its radiator, row and rotating inputs read.
    pub actuators: Vec<Option<BuildKey>>,
}

impl BuildKeys {
    /// The keys of the components `loaded` builds with `sample_rate_hz`, its catalogue
    /// `catalogue` (the entries of `[actuators]`, built).
    pub fn of(
        loaded: &LoadedProblem,
        sample_rate_hz: f64,
        catalogue: &[Actuator],
    ) -> Result<Self, ModelError> {
        let p = &loaded.problem;
        let modal = data_file(loaded, p.wheel.modal_file.as_deref(), "wheel.modal_file")?;
        let receptance = data_file(
            loaded,
            p.track.receptance_file.as_deref(),
            "track.receptance_file",
        )?;
        let band_top = p.highest_frequency();
        let fit_band = crate::track::fit_band(p);
        let wheel = key("wheel", &(&p.wheel, &modal, band_top));
        let track = key("track", &(&p.track, &receptance, fit_band));
        let radiator =
            wheel.and_then(|wheel| key("radiator", &(wheel, &p.radiation, sample_rate_hz)));
        let far_field = wheel.and_then(|wheel| {
            key(
                "far field",
                &(wheel, &p.radiation, &p.listener.wheel_radiation),
            )
        });
        let actuators = catalogue
            .iter()
            .map(|actuator| {
                let (wheel, track) = wheel.zip(track)?;
                let acoustics = (&p.radiation, &p.listener.wheel_radiation, sample_rate_hz);
                let rotation = (p.operating.speed(), p.wheel.rolling_radius);
                match actuator {
                    // Patches change the wheel only; the entry carries the plain track,
                    // which the build puts in ([`super::Model::build_reusing`]).
                    Actuator::WheelPatches(_) => key(
                        "wheel patches",
                        &(
                            (actuator, wheel, &modal, band_top),
                            acoustics,
                            (rotation, p.simulation.patch_rotation),
                        ),
                    ),
                    Actuator::RailStack(_) => key(
                        "rail stack",
                        &(
                            (actuator, wheel, track, &p.track, &receptance),
                            acoustics,
                            (band_top, fit_band),
                        ),
                    ),
                }
            })
            .collect();
        Ok(Self {
            wheel,
            track,
            radiator,
            far_field,
            actuators,
        })
    }
}

/// Whether a component with key `mine` may be taken from a model whose key is `theirs`.
pub fn same(mine: Option<BuildKey>, theirs: Option<BuildKey>) -> bool {
    mine.is_some() && mine == theirs
}

/// The path and text of a data file, if the problem names one.
fn data_file(
    loaded: &LoadedProblem,
    path: Option<&std::path::Path>,
    field: &str,
) -> Result<Option<String>, ModelError> {
    Ok(match path {
        Some(path) => Some(loaded.read_data_file(path, field)?.text),
        None => None,
    })
}

/// The key of `component` built from `inputs`; `None` (never reused) should the inputs
/// not encode, which parsed values always do.
fn key(component: &str, inputs: &impl Serialize) -> Option<BuildKey> {
    let mut bytes = Vec::new();
    ciborium::into_writer(inputs, &mut bytes).ok()?;
    let mut hash = Sha256::new();
    hash.update(component.as_bytes());
    hash.update([0]);
    hash.update(bytes);
    Some(hash.finalize().into())
}
