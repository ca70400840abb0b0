//! `[radiation]`: receiver, air, face mesh, analysis band and weighting (Eq 14, MODEL.md
//! Sec 8).
//!
//! The receiver is given as an engineer measures it (ISO 3095:2013 pass-by position): lateral
//! distance from the track centre line and height above the rail head;
//! `radiation::Receiver::from_input` turns it into the wheel-centre coordinates of
//! `radiation`. Schema only: the radiation components build themselves from it.

use serde::{Deserialize, Serialize};

use super::Validator;

/// The weighting of a total level.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Weighting {
    /// A-weighting (IEC 61672-1), the usual weighting of environmental railway noise
    /// (ISO 3095 reports L_pAeq). Default.
    #[default]
    A,
    /// Z (zero) weighting: flat, the unweighted level.
    Z,
}

/// Whether the headline figures (peak and total SPL, the optimiser's objectives) count the
/// dither's own tone (`[radiation] dither_tone`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DitherTone {
    /// The tone counts: the figures are what the receiver hears (default).
    #[default]
    Counted,
    /// The tone and its harmonics are left out: the figures are the squeal's alone, as the
    /// paper compares them.
    Excluded,
}

/// Default margin of a squeal peak over the median of its neighbourhood, dB. A periodogram
/// of broadband noise has its largest bin of an octave only ≈ 8 dB above the median
/// (exponentially distributed bin powers: ln(50)/ln 2 for 50 bins), so 20 dB does not
/// mistake noise for a tone; squeal peaks stand 30–60 dB out (paper Fig 2).
pub const DEFAULT_SQUEAL_PROMINENCE_DB: f64 = 20.0;

/// The radiation section of the problem file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadiationInput {
    /// Analysis band [low, high], Hz. Default [50, 12500] Hz (the one-third-octave bands
    /// 50 Hz – 12.5 kHz).
    #[serde(default = "default_band", deserialize_with = "super::pair::exact")]
    pub band_hz: [f64; 2],
    /// Lateral distance of the receiver from the track centre line, m. Default 7.5 m
    /// (ISO 3095:2013 pass-by position; the paper's microphones, Sec 2 / Fig 1).
    #[serde(default = "default_lateral_distance")]
    pub lateral_distance: f64,
    /// Height of the receiver above the rail head, m. Default 1.2 m (ISO 3095:2013).
    #[serde(default = "default_receiver_height")]
    pub receiver_height: f64,
    /// Lateral position of the radiating wheel face: its distance from the track centre line
    /// (on the receiver's side), m. Default 0.75 m: half the rail-centre spacing,
    /// (1.435 m gauge + 0.072 m head width)/2 = 0.754 m, where the web of a curved-web
    /// wheel sits near the contact plane.
    #[serde(default = "default_wheel_lateral_position")]
    pub wheel_lateral_position: f64,
    /// Along-track position of the receiver relative to the wheel centre, m (positive in the
    /// rolling direction). Default 0 (receiver abreast of the wheel). Abreast of the wheel
    /// the receiver is near the wheel axis, where modes with nodal diameters radiate least
    /// (see `radiation`); a pass-by sees the wheel at every offset.
    #[serde(default)]
    pub along_track_offset: f64,
    /// Air density ρ₀, kg/m³. Default 1.21 kg/m³ (MODEL.md Sec 8).
    #[serde(default = "default_air_density")]
    pub air_density: f64,
    /// Speed of sound c₀, m/s. Default 343 m/s (MODEL.md Sec 8).
    #[serde(default = "default_speed_of_sound")]
    pub speed_of_sound: f64,
    /// Rings of the face mesh. Default: automatic, every element below a sixth of the
    /// wavelength at the band top (see `radiation::FaceMesh::automatic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rings: Option<usize>,
    /// Angular segments of the face mesh. Default: automatic, as `rings`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<usize>,
    /// Weighting of the total SPL used as an objective: "A" (default, IEC 61672-1) or "Z"
    /// (unweighted). Both totals are always reported.
    #[serde(default)]
    pub weighting: Weighting,
    /// Margin of a spectral peak over the median of its one-octave neighbourhood that counts
    /// as squeal, dB. Default 20 dB.
    #[serde(default = "default_squeal_prominence")]
    pub squeal_prominence_db: f64,
    /// Whether the peak and total SPL (the optimiser's objectives) count the dither's own
    /// tone at f0 and its harmonics: "counted" (default: what the receiver hears) or
    /// "excluded" (the squeal alone, as the paper compares; the tone's level is still
    /// reported). Squeal yes/no never counts the tone. See [`DitherTone`].
    #[serde(default)]
    pub dither_tone: DitherTone,
}

fn default_band() -> [f64; 2] {
    [50.0, 12_500.0]
}
fn default_lateral_distance() -> f64 {
    7.5
}
fn default_receiver_height() -> f64 {
    1.2
}
fn default_wheel_lateral_position() -> f64 {
    0.75
}
fn default_air_density() -> f64 {
    1.21
}
fn default_speed_of_sound() -> f64 {
    343.0
}
fn default_squeal_prominence() -> f64 {
    DEFAULT_SQUEAL_PROMINENCE_DB
}

impl Default for RadiationInput {
    fn default() -> Self {
        Self {
            band_hz: default_band(),
            lateral_distance: default_lateral_distance(),
            receiver_height: default_receiver_height(),
            wheel_lateral_position: default_wheel_lateral_position(),
            along_track_offset: 0.0,
            air_density: default_air_density(),
            speed_of_sound: default_speed_of_sound(),
            rings: None,
            segments: None,
            weighting: Weighting::default(),
            squeal_prominence_db: default_squeal_prominence(),
            dither_tone: DitherTone::Counted,
        }
    }
}

impl RadiationInput {
    pub(super) fn validate(&self, v: &mut Validator) {
        v.increasing_range("band_hz", self.band_hz[0], self.band_hz[1], "Hz");
        if self.band_hz[0].is_finite() && self.band_hz[0] <= 0.0 {
            v.fail(
                "band_hz",
                "a band with a positive lower edge, Hz",
                self.band_hz[0],
            );
        }
        v.positive("lateral_distance", self.lateral_distance, "m");
        v.non_negative("receiver_height", self.receiver_height, "m");
        v.non_negative("wheel_lateral_position", self.wheel_lateral_position, "m");
        if self.lateral_distance.is_finite()
            && self.wheel_lateral_position.is_finite()
            && self.lateral_distance <= self.wheel_lateral_position
        {
            v.fail(
                "lateral_distance",
                format!(
                    "a receiver beyond the radiating face (more than wheel_lateral_position = \
                     {} m from the track centre)",
                    self.wheel_lateral_position
                ),
                format!("{} m", self.lateral_distance),
            );
        }
        v.finite("along_track_offset", self.along_track_offset, "m");
        v.positive("air_density", self.air_density, "kg/m3");
        v.positive("speed_of_sound", self.speed_of_sound, "m/s");
        if self.rings == Some(0) {
            v.fail(
                "rings",
                "at least 1 ring (or the key left out: automatic)",
                0,
            );
        }
        if self.segments == Some(0) {
            v.fail(
                "segments",
                "at least 1 segment (or the key left out: automatic)",
                0,
            );
        }
        v.positive("squeal_prominence_db", self.squeal_prominence_db, "dB");
    }
}
