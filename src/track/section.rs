//! Section properties of the rail the beam models need (paper Table 5), and the rail section
//! a `[track]` input names.
//!
//! The section and steel are input data ([`RailSection`], [`RailMaterial`], with the built-in
//! UIC60 and where its values come from); here are the quantities derived from them.

use crate::problem::track::TrackInput;
pub use crate::problem::track::{RailMaterial, RailSection};

use super::TrackError;

impl RailMaterial {
    /// Shear modulus G = E / (2 (1 + nu)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

impl RailSection {
    /// The rail section of `input`: `[track.section]` if given, else the built-in `rail`.
    pub fn from_input(input: &TrackInput) -> Result<RailSection, TrackError> {
        match &input.section {
            Some(s) => Ok(s.clone()),
            None => RailSection::builtin(&input.rail).ok_or_else(|| TrackError::UnknownSection {
                name: input.rail.clone(),
                known: RailSection::BUILTIN_NAMES
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
            }),
        }
    }

    /// Mass per unit length rho A, kg/m.
    pub fn mass_per_length(&self, material: &RailMaterial) -> f64 {
        material.density * self.area
    }

    /// Polar second moment of area about the shear centre, I_y + I_z + A d², m⁴, with d the
    /// centroid's height above the shear centre (rotary inertia of torsion).
    pub fn polar_moment_about_shear_centre(&self) -> f64 {
        let d = self.centroid_height - self.shear_centre_height;
        self.second_moment_vertical + self.second_moment_lateral + self.area * d * d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// EN 13674-1 gives 60.21 kg/m for 60E1; rho A with rho = 7850 must reproduce it.
    #[test]
    fn uic60_mass_per_metre_matches_en13674() {
        let m = RailSection::uic60().mass_per_length(&RailMaterial::default());
        assert!((m - 60.21).abs() < 0.01, "{m}");
    }
}
