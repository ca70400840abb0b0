//! `[track]`: rail, supports, FE settings, passive fit, or an imported receptance (paper
//! Tables 5, 6; MODEL.md Sec 5). Defaults are the paper's case study (UIC60 on concrete
//! sleepers every 0.6 m, Table 6 per rail seat).
//!
//! Schema only: the rail FE and the passive fit build themselves from it in the track.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

mod fit;
mod rail;
mod supports;

pub use fit::FitSettings;
pub use rail::{RailMaterial, RailSection};
pub use supports::{LateralSupport, SupportDamping, VerticalSupport};

use super::Validator;

/// Where the wheel contacts the rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPosition {
    /// Mid-way between two sleepers (the default).
    Midspan,
    /// Directly above a sleeper.
    AboveSleeper,
    /// Rolling over the sleeper bay: the point receptance averaged over the contact's
    /// positions in one bay (MODEL.md Sec 5). The key-node responses (transfer receptances
    /// along the rail, the decay rate) are those of the contact above a sleeper.
    BayAverage,
}

/// The track section of the problem file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackInput {
    /// Sleeper spacing L, m (paper Sec 5.2: 0.6 m).
    pub sleeper_spacing: f64,
    /// Contact position: `"midspan"` (default), `"above_sleeper"`, or `"bay_average"`: the
    /// point receptance averaged over the contact's positions in one sleeper bay (the wheel
    /// rolling over the sleepers, quasi-static: MODEL.md Sec 5, `src/track/bay.rs`), fitted
    /// as one passive model (an imported direction is used as given); transfer receptances
    /// along the rail are then those above a sleeper. Not with rail stacks away from the
    /// contact (their rows run the contact at their own passing positions).
    #[serde(default = "default_contact")]
    pub contact_position: ContactPosition,
    /// Built-in rail section by name (`"UIC60"` = `"60E1"`). Default `"UIC60"`. Ignored when
    /// `[track.section]` is given.
    #[serde(default = "default_rail")]
    pub rail: String,
    /// A rail section given in full (all fields, SI), instead of a built-in one.
    #[serde(default)]
    pub section: Option<RailSection>,
    /// Rail steel (paper Table 5). Defaults E = 210 GPa, rho = 7850 kg/m³, nu = 0.3,
    /// loss factor 0.02.
    #[serde(default)]
    pub material: RailMaterial,
    /// Vertical support per rail seat (paper Table 6 row 2). Default: Table 6.
    #[serde(default = "VerticalSupport::paper_table6")]
    pub vertical: VerticalSupport,
    /// Lateral support per rail seat (paper Table 6 row 1). Default: Table 6.
    #[serde(default = "LateralSupport::paper_table6")]
    pub lateral: LateralSupport,
    /// How the pad and ballast damping values act: `"viscous"` (default, the paper's
    /// dashpots) or `{ hysteretic = { reference_angular_frequency = 1000.0 } }` (constant loss
    /// factor η = c ω_ref / k, the Vincent & Thompson 1995 form Table 6 was converted from).
    #[serde(default)]
    pub support_damping: SupportDamping,
    /// CSV of a measured or computed receptance (columns in
    /// [`super::receptance_file`]), relative to the problem file; its directions replace the
    /// FE. Default: none (built-in FE).
    #[serde(default)]
    pub receptance_file: Option<PathBuf>,
    /// FE settings.
    #[serde(default)]
    pub model: TrackFeSettings,
    /// Passive fit settings.
    #[serde(default)]
    pub fit: FitSettings,
    /// Lateral offset of the contact from the rail head's centreline, m, positive towards the
    /// field side (direction 2; a curve's low rail runs on the field side of its head, the
    /// high rail's flange root on the gauge side, negative). Non-zero couples the rail's
    /// vertical bending and lateral-torsional motion at the contact: the point receptance
    /// becomes a 2x2 matrix, fitted as one passive model (MODEL.md Sec 5, `src/track/cross.rs`).
    /// Default 0: centred, the directions independent. Not with `"bay_average"`, an imported
    /// receptance or rail stacks away from the contact.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub contact_offset: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// FE settings (`[track.model]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackFeSettings {
    /// Log-spaced frequencies of the FE solve over the fitted band, count. Default 400.
    #[serde(default = "default_points")]
    pub frequency_points: usize,
    /// Least number of elements per shortest free wavelength at the top frequency.
    /// Default 40. The elements' dispersion error falls as h²: against 80 per wavelength
    /// the case study's point receptance is 1.7-2.0 % off (complex, at 20 kHz) with 40,
    /// 7.9-9.1 % with 20, seen as the periodic-support features shifted up in frequency;
    /// the FE solve takes well under a second either way, the fit after it about 5 s.
    #[serde(default = "default_epw")]
    pub elements_per_wavelength: f64,
    /// Bays kept explicitly either side of the contact (output positions for the decay
    /// rate), count. Default 20.
    #[serde(default = "default_near")]
    pub near_bays: usize,
    /// Each side continues with 2^doublings bays and a free end, count. Default 8 (256 bays,
    /// 154 m at 0.6 m).
    #[serde(default = "default_doublings")]
    pub doublings: usize,
}

fn default_contact() -> ContactPosition {
    ContactPosition::Midspan
}
fn default_rail() -> String {
    "UIC60".to_string()
}
fn default_points() -> usize {
    400
}
fn default_epw() -> f64 {
    40.0
}
fn default_near() -> usize {
    20
}
fn default_doublings() -> usize {
    8
}

impl Default for TrackFeSettings {
    fn default() -> Self {
        Self {
            frequency_points: default_points(),
            elements_per_wavelength: default_epw(),
            near_bays: default_near(),
            doublings: default_doublings(),
        }
    }
}

impl TrackInput {
    /// The paper's case-study track (UIC60, 0.6 m, Tables 5-6) with default settings.
    pub fn paper_case_study() -> Self {
        Self {
            sleeper_spacing: 0.6,
            contact_position: default_contact(),
            rail: default_rail(),
            section: None,
            material: RailMaterial::default(),
            vertical: VerticalSupport::paper_table6(),
            lateral: LateralSupport::paper_table6(),
            support_damping: SupportDamping::Viscous,
            receptance_file: None,
            model: TrackFeSettings::default(),
            fit: FitSettings::default(),
            contact_offset: 0.0,
        }
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        v.positive("sleeper_spacing", self.sleeper_spacing, "m");
        // Half a rail head's width (UIC60: 72 mm) either side.
        v.in_range("contact_offset", self.contact_offset, -0.04, 0.04, "m");
        if self.contact_offset != 0.0 {
            if self.contact_position == ContactPosition::BayAverage {
                v.fail(
                    "contact_offset",
                    "0 with contact_position = \"bay_average\" (the average is of the scalar \
                     receptances)",
                    self.contact_offset,
                );
            }
            if let Some(file) = &self.receptance_file {
                v.fail(
                    "contact_offset",
                    format!(
                        "0 with an imported receptance ({}: it holds no cross receptance)",
                        file.display()
                    ),
                    self.contact_offset,
                );
            }
        }
        if self.section.is_none() && RailSection::builtin(&self.rail).is_none() {
            v.fail(
                "rail",
                format!(
                    "a built-in rail section ({:?}) or a [track.section] table",
                    RailSection::BUILTIN_NAMES
                ),
                format!("{:?}", self.rail),
            );
        }
        if let Some(s) = &self.section {
            v.section("section", |v| {
                for (key, value, unit) in s.positive_fields() {
                    v.positive(key, value, unit);
                }
                v.in_range(
                    "shear_centre_height",
                    s.shear_centre_height,
                    0.0,
                    s.height,
                    "m",
                );
                v.in_range("centroid_height", s.centroid_height, 0.0, s.height, "m");
            });
        }
        v.section("material", |v| {
            v.positive("young_modulus", self.material.young_modulus, "Pa");
            v.positive("density", self.material.density, "kg/m^3");
            v.in_range("poisson_ratio", self.material.poisson_ratio, 0.0, 0.5, "1");
            v.in_range("loss_factor", self.material.loss_factor, 0.0, 1.0, "1");
        });
        v.section("vertical", |v| {
            let s = &self.vertical;
            v.positive("pad_stiffness", s.pad_stiffness, "N/m");
            v.non_negative("pad_damping", s.pad_damping, "N s/m");
            v.positive("sleeper_mass", s.sleeper_mass, "kg");
            v.positive("ballast_stiffness", s.ballast_stiffness, "N/m");
            v.non_negative("ballast_damping", s.ballast_damping, "N s/m");
            undamped_support(v, s.pad_damping + s.ballast_damping);
        });
        v.section("lateral", |v| {
            let s = &self.lateral;
            v.positive("pad_stiffness", s.pad_stiffness, "N/m");
            v.non_negative("pad_damping", s.pad_damping, "N s/m");
            v.non_negative(
                "pad_rotational_stiffness",
                s.pad_rotational_stiffness,
                "N m/rad",
            );
            v.non_negative(
                "pad_rotational_damping",
                s.pad_rotational_damping,
                "N m s/rad",
            );
            v.positive("sleeper_mass", s.sleeper_mass, "kg");
            v.positive("ballast_stiffness", s.ballast_stiffness, "N/m");
            v.non_negative("ballast_damping", s.ballast_damping, "N s/m");
            undamped_support(v, s.pad_damping + s.ballast_damping);
        });
        if let SupportDamping::Hysteretic {
            reference_angular_frequency,
        } = self.support_damping
        {
            v.section("support_damping.hysteretic", |v| {
                v.positive(
                    "reference_angular_frequency",
                    reference_angular_frequency,
                    "rad/s",
                )
            });
        }
        v.section("model", |v| {
            let m = &self.model;
            if !(16..=10_000).contains(&m.frequency_points) {
                v.fail("frequency_points", "16 to 10000 points", m.frequency_points);
            }
            v.in_range(
                "elements_per_wavelength",
                m.elements_per_wavelength,
                4.0,
                200.0,
                "1",
            );
            if !(1..=200).contains(&m.near_bays) {
                v.fail("near_bays", "1 to 200 bays", m.near_bays);
            }
            if !(1..=16).contains(&m.doublings) {
                v.fail("doublings", "1 to 16 doublings", m.doublings);
            }
        });
        v.section("fit", |v| {
            let f = &self.fit;
            v.positive("poles_per_decade", f.poles_per_decade, "1/decade");
            for (i, z) in f.damping_ratios.iter().enumerate() {
                v.item("damping_ratios", i, |v| v.positive("", *z, "1"));
            }
            if f.damping_ratios.is_empty() {
                v.fail("damping_ratios", "at least one damping ratio", "[]");
            }
            v.in_range(
                "lowest_pole_fraction",
                f.lowest_pole_fraction,
                1e-3,
                1.0,
                "1",
            );
            v.in_range(
                "highest_pole_multiple",
                f.highest_pole_multiple,
                1.0,
                100.0,
                "1",
            );
            v.increasing_range("emphasis_hz", f.emphasis_hz[0], f.emphasis_hz[1], "Hz");
            v.in_range("outside_weight", f.outside_weight, 0.0, 1.0, "1");
            if !(1..=1000).contains(&f.max_order) {
                v.fail("max_order", "1 to 1000 terms", f.max_order);
            }
            if f.relocation_passes > 1000 {
                v.fail("relocation_passes", "0 to 1000 passes", f.relocation_passes);
            }
            if !(1..=1000).contains(&f.relocation_iterations) {
                v.fail(
                    "relocation_iterations",
                    "1 to 1000 iterations",
                    f.relocation_iterations,
                );
            }
            v.in_range("min_damping_ratio", f.min_damping_ratio, 1e-6, 0.5, "1");
            v.in_range(
                "target_max_error_db",
                f.target_max_error_db,
                0.01,
                20.0,
                "dB",
            );
        });
    }
}

/// `"bay_average"` with rail stacks away from the contact is refused: a stack row runs the
/// contact at its own passing positions in the FE, frozen ones, which the bay-averaged track
/// without the row would not match.
pub(super) fn validate_contact_against_stacks(
    track: &TrackInput,
    actuators: &super::actuators::ActuatorCatalogue,
    v: &mut Validator,
) {
    if track.contact_position != ContactPosition::BayAverage {
        return;
    }
    let away = stack_away_from_contact(actuators);
    if let Some(name) = away {
        v.section("track", |v| {
            v.fail(
                "contact_position",
                format!(
                    "\"above_sleeper\" or \"midspan\" with rail stacks away from the contact \
                     (entry {name:?}: a stack row runs the contact at its own passing positions)"
                ),
                "\"bay_average\"",
            )
        });
    }
}

/// The name of the first rail stack entry with a stack away from the contact (a row).
fn stack_away_from_contact(actuators: &super::actuators::ActuatorCatalogue) -> Option<&str> {
    actuators.entry.iter().find_map(|entry| match entry {
        super::actuators::ActuatorInput::RailStack(s) => (0..s.count)
            .map(|k| s.distance_from_contact + f64::from(k) * s.spacing)
            .any(|x| x.abs() >= 1e-9)
            .then_some(s.name.as_str()),
        super::actuators::ActuatorInput::WheelPatches(_) => None,
    })
}

/// Vertical-lateral coupling (a contact offset on the rail head or a tilted contact normal)
/// with rail stacks away from the contact is refused: a stack row's tracks are fitted per
/// direction and its drive is a prescribed lateral rail motion, neither of which holds the
/// coupling.
pub(super) fn validate_coupling_against_stacks(
    track: &TrackInput,
    contact_angle_deg: f64,
    actuators: &super::actuators::ActuatorCatalogue,
    v: &mut Validator,
) {
    if track.contact_offset == 0.0 && contact_angle_deg == 0.0 {
        return;
    }
    let away = stack_away_from_contact(actuators);
    if let Some(name) = away {
        let (section, key, found) = if track.contact_offset != 0.0 {
            ("track", "contact_offset", track.contact_offset)
        } else {
            ("contact", "contact_angle_deg", contact_angle_deg)
        };
        v.section(section, |v| {
            v.fail(
                key,
                format!(
                    "0 with rail stacks away from the contact (entry {name:?}: a stack row \
                     is modelled per direction)"
                ),
                found,
            )
        });
    }
}

/// A support (pad and ballast) without any damping: its rail-on-pad and sleeper resonances
/// would be undamped, which no track is and the passive fit cannot represent. Reported at
/// the pad's damping, the usual one to give.
fn undamped_support(v: &mut Validator, total_damping: f64) {
    if total_damping == 0.0 {
        v.fail(
            "pad_damping",
            "some damping in the support (pad_damping or ballast_damping > 0, N s/m)",
            "0 for both",
        );
    }
}
