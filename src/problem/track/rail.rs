//! `[track] rail`, `[track.section]`, `[track.material]`: rail cross-sections and rail steel
//! (paper Table 5).
//!
//! The built-in section is UIC60 (60E1). Its area, mass and second moments of area are the
//! EN 13674-1 profile data (60E1: A = 76.70 cm², 60.21 kg/m, I_y = 3038.3 cm⁴,
//! I_z = 512.3 cm⁴, height 172 mm, foot width 150 mm, neutral axis 80.9 mm above the foot,
//! i.e. I_y / W_foot = 3038.3 / 375.5 cm), as used by Vincent & Thompson (1995) and Thompson,
//! *Railway Noise and Vibration* (2009), Ch. 3, which the paper cites for Table 5.
//! The quantities EN 13674-1 does not list are estimates, said so where they are defined.
//!
//! Schema only: the beam models take their section properties from these in the track.

use serde::{Deserialize, Serialize};

/// Elastic rail steel (paper Table 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailMaterial {
    /// Young's modulus E, Pa. Default 210 GPa (paper Table 5).
    #[serde(default = "default_young")]
    pub young_modulus: f64,
    /// Density rho, kg/m³. Default 7850 kg/m³ (paper Table 5).
    #[serde(default = "default_density")]
    pub density: f64,
    /// Poisson's ratio nu, dimensionless. Default 0.3 (paper Table 5).
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Structural loss factor of the rail (K becomes K (1 + i eta)), dimensionless. Default
    /// 0.02, an assumed value of the order used for rails in TWINS-type track models; the
    /// paper gives none.
    #[serde(default = "default_loss")]
    pub loss_factor: f64,
}

fn default_young() -> f64 {
    210e9
}
fn default_density() -> f64 {
    7850.0
}
fn default_poisson() -> f64 {
    0.3
}
fn default_loss() -> f64 {
    0.02
}

impl Default for RailMaterial {
    fn default() -> Self {
        Self {
            young_modulus: default_young(),
            density: default_density(),
            poisson_ratio: default_poisson(),
            loss_factor: default_loss(),
        }
    }
}

/// A rail cross-section: what the vertical and lateral beam models need.
///
/// Heights are measured from the underside of the rail foot. Vertical bending is about the
/// horizontal principal axis (I_y), lateral bending about the vertical axis (I_z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailSection {
    /// Name of the profile, for reports.
    pub name: String,
    /// Cross-section area A, m².
    pub area: f64,
    /// Second moment of area for vertical bending I_y, m⁴.
    pub second_moment_vertical: f64,
    /// Second moment of area for lateral bending I_z, m⁴.
    pub second_moment_lateral: f64,
    /// Timoshenko shear coefficient for vertical bending kappa_y, dimensionless.
    pub shear_coefficient_vertical: f64,
    /// Timoshenko shear coefficient for lateral bending kappa_z, dimensionless.
    pub shear_coefficient_lateral: f64,
    /// St Venant torsion constant J, m⁴.
    pub torsion_constant: f64,
    /// Rail height (foot underside to running surface), m.
    pub height: f64,
    /// Height of the centroid above the foot underside, m.
    pub centroid_height: f64,
    /// Height of the shear centre above the foot underside, m.
    pub shear_centre_height: f64,
}

impl RailSection {
    /// UIC60 (60E1).
    ///
    /// EN 13674-1 data: A = 76.70 cm², I_y = 3038.3 cm⁴, I_z = 512.3 cm⁴, height 172 mm,
    /// centroid 80.9 mm above the foot. With rho = 7850 kg/m³ this is 60.21 kg/m.
    /// Shear coefficients 0.4 (vertical) and 0.5 (lateral): typical values for a rail section
    /// in Timoshenko rail models (order of those in Thompson 2009, Ch. 3; not EN 13674-1 data). Torsion constant 2.1e-6 m⁴ and shear-centre height
    /// 45 mm: estimates (the shear centre from a two-flange idealisation, head I_z ≈ 140 cm⁴,
    /// foot I_z ≈ 420 cm⁴, flange centroids 142 mm apart; J from the thick-rectangle sums of
    /// head, web and foot plus fillets), not standard data.
    pub fn uic60() -> Self {
        Self {
            name: "UIC60 (60E1)".to_string(),
            area: 76.70e-4,
            second_moment_vertical: 3038.3e-8,
            second_moment_lateral: 512.3e-8,
            shear_coefficient_vertical: 0.4,
            shear_coefficient_lateral: 0.5,
            torsion_constant: 2.1e-6,
            height: 0.172,
            centroid_height: 0.0809,
            shear_centre_height: 0.045,
        }
    }

    /// A built-in section by name (`UIC60` or `60E1`, case-insensitive).
    pub fn builtin(name: &str) -> Option<Self> {
        match name.to_ascii_uppercase().as_str() {
            "UIC60" | "60E1" | "UIC 60" => Some(Self::uic60()),
            _ => None,
        }
    }

    /// Names accepted by [`RailSection::builtin`].
    pub const BUILTIN_NAMES: [&'static str; 2] = ["UIC60", "60E1"];

    /// The fields that must be positive, with their names and units (for input checks).
    pub fn positive_fields(&self) -> [(&'static str, f64, &'static str); 8] {
        [
            ("area", self.area, "m^2"),
            ("second_moment_vertical", self.second_moment_vertical, "m^4"),
            ("second_moment_lateral", self.second_moment_lateral, "m^4"),
            (
                "shear_coefficient_vertical",
                self.shear_coefficient_vertical,
                "1",
            ),
            (
                "shear_coefficient_lateral",
                self.shear_coefficient_lateral,
                "1",
            ),
            ("torsion_constant", self.torsion_constant, "m^4"),
            ("height", self.height, "m"),
            ("centroid_height", self.centroid_height, "m"),
        ]
    }
}
