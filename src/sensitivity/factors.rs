//! The inputs the paper does not pin down, each with a plausible low and high value around
//! the problem's nominal and the source of that range.

use serde::{Deserialize, Serialize};

use crate::model::{Model, Variation};
use crate::problem::contact::StaticFriction;

/// One input varied by the study. The names are those of [`Variation`] (and so of the
/// problem file's keys, with their units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FactorKind {
    /// Static friction coefficient mu_stat (Eq 11-13), dimensionless. Range 0.25-0.45: the
    /// dry wheel/rail adhesion range (about 0.2-0.5 for clean dry rail, lower when damp or
    /// contaminated; Thompson, Railway Noise and Vibration, 2009, Ch. 13, and Hanson et al.
    /// 2014 use 0.3-0.5 for squeal). Where the problem derives mu_stat from the shear
    /// strengths (Eq 13, as the case study does), the value is reached through a common
    /// factor on both strengths: Eq 13 is linear in it, so this is exact.
    MuStatic,
    /// Factor on both shear strengths tau_R, tau_W of Eq 13, dimensionless. Range 0.9-1.15:
    /// the high side is the grades' upper tensile strength (R260 rail 880-1030 MPa, EN
    /// 13674-1, +17 %; ER7 wheel 820-940 MPa, EN 13262, +15 %); the low side (-10 %, a
    /// softened or contaminated surface layer) is assumed.
    ShearStrengthFactor,
    /// Stationary lateral creepage gamma_2 (Eq 9), dimensionless. Range x0.5-x1.5 of the
    /// nominal: assumed (the multibody value moves with the angle of attack, wear and cant
    /// deficiency; the paper gives one value, Table 2).
    LateralCreepage,
    /// Vehicle speed, km/h. Range 30-60 km/h: the paper's curve carries freight at 45 km/h
    /// and passenger trains at 60 km/h (Sec 2); the low side is assumed.
    SpeedKmh,
    /// Static normal force N (Eq 7), N. Range x0.8-x1.2: assumed (quasi-static load
    /// transfer in the curve and the load state of the wagon; the paper gives one
    /// multibody value, Table 2).
    NormalForce,
    /// Factor on every wheel mode's damping (Eq 1), dimensionless. Range x0.5-x2: assumed
    /// (measured modal damping of railway wheels scatters by about a factor of two around
    /// the values of Eq 1; Thompson 2009, Ch. 5).
    WheelDampingFactor,
    /// Receiver's lateral distance from the track centre line, m. Range 5-10 m: assumed
    /// around the 7.5 m of ISO 3095 (the paper's Fig. 1 distances are not readable in the
    /// text).
    ReceiverDistance,
    /// Receiver's height above the rail head, m. Range 0.5-1.5 m: the paper's microphones
    /// (Sec 2: microphone 2 at 0.5 m, microphones 1, 3 and 4 at 1.5 m).
    ReceiverHeight,
    /// Relative shift of every wheel mode's frequency, dimensionless. Range -2 % to +1 %:
    /// wheel-to-wheel scatter of about 1 % and the rim's temperature (-0.013 %/K, half the
    /// fall of steel's Young's modulus: -1 % at 80 K of braking heat); assumed.
    WheelFrequencyShift,
    /// Factor on the friction memory's time constant, dimensionless. Range x0.5-x2:
    /// assumed (the flash temperature's time scale is known to about a factor of two).
    MemoryTimeFactor,
    /// Relative frequency error of a tracking drive, dimensionless. Range -0.1 % to
    /// +0.1 %: assumed (twice the case study's scenario range); no effect on fixed drives.
    TrackingError,
}

impl FactorKind {
    /// Every factor, in the order of the table (friction first, the receiver last).
    pub const ALL: [FactorKind; 11] = [
        FactorKind::MuStatic,
        FactorKind::ShearStrengthFactor,
        FactorKind::LateralCreepage,
        FactorKind::SpeedKmh,
        FactorKind::NormalForce,
        FactorKind::WheelDampingFactor,
        FactorKind::ReceiverDistance,
        FactorKind::ReceiverHeight,
        FactorKind::WheelFrequencyShift,
        FactorKind::MemoryTimeFactor,
        FactorKind::TrackingError,
    ];

    /// The key, as in [`Variation`] (`mu_static`, `speed_kmh`, ...).
    pub fn key(self) -> &'static str {
        match self {
            FactorKind::MuStatic => "mu_static",
            FactorKind::ShearStrengthFactor => "shear_strength_factor",
            FactorKind::LateralCreepage => "lateral_creepage",
            FactorKind::SpeedKmh => "speed_kmh",
            FactorKind::NormalForce => "normal_force",
            FactorKind::WheelDampingFactor => "wheel_damping_factor",
            FactorKind::ReceiverDistance => "receiver_distance",
            FactorKind::ReceiverHeight => "receiver_height",
            FactorKind::WheelFrequencyShift => "wheel_frequency_shift",
            FactorKind::MemoryTimeFactor => "memory_time_factor",
            FactorKind::TrackingError => "tracking_error",
        }
    }

    /// The factor of a key (see [`FactorKind::key`]).
    pub fn parse(key: &str) -> Option<FactorKind> {
        FactorKind::ALL.into_iter().find(|f| f.key() == key)
    }

    /// Unit of the values (empty: dimensionless).
    pub fn unit(self) -> &'static str {
        match self {
            FactorKind::SpeedKmh => "km/h",
            FactorKind::NormalForce => "N",
            FactorKind::ReceiverDistance | FactorKind::ReceiverHeight => "m",
            _ => "",
        }
    }

    /// Where the range comes from (one line; the variant's documentation has the detail).
    pub fn source(self) -> &'static str {
        match self {
            FactorKind::MuStatic => "dry rail friction range (Thompson 2009 Ch. 13)",
            FactorKind::ShearStrengthFactor => {
                "R260/ER7 tensile strength ranges (EN 13674-1, EN 13262); low side assumed"
            }
            FactorKind::LateralCreepage => "assumed (x0.5-x1.5)",
            FactorKind::SpeedKmh => "paper Sec 2 (freight 45, passenger 60 km/h); low assumed",
            FactorKind::NormalForce => "assumed (+-20 %)",
            FactorKind::WheelDampingFactor => "assumed (x0.5-x2)",
            FactorKind::ReceiverDistance => "assumed around ISO 3095's 7.5 m",
            FactorKind::ReceiverHeight => "paper Sec 2 microphones (0.5 m and 1.5 m)",
            FactorKind::WheelFrequencyShift => {
                "wheel scatter (about 1 %) and rim temperature (-0.013 %/K); assumed"
            }
            FactorKind::MemoryTimeFactor => "assumed (x0.5-x2)",
            FactorKind::TrackingError => "assumed (+-0.1 %)",
        }
    }

    /// The problem's (built) value of this input.
    pub fn nominal(self, model: &Model) -> f64 {
        let p = &model.loaded.problem;
        match self {
            FactorKind::MuStatic => model.contact.mu_static,
            FactorKind::ShearStrengthFactor
            | FactorKind::WheelDampingFactor
            | FactorKind::MemoryTimeFactor => 1.0,
            FactorKind::WheelFrequencyShift | FactorKind::TrackingError => 0.0,
            FactorKind::LateralCreepage => p.operating.lateral_creepage,
            FactorKind::SpeedKmh => p.operating.speed_kmh,
            FactorKind::NormalForce => p.operating.normal_force,
            FactorKind::ReceiverDistance => p.radiation.lateral_distance,
            FactorKind::ReceiverHeight => p.radiation.receiver_height,
        }
    }

    /// The default (low, high) values around `nominal` (see each variant's documentation).
    pub fn default_range(self, nominal: f64) -> (f64, f64) {
        match self {
            FactorKind::MuStatic => (0.25, 0.45),
            FactorKind::ShearStrengthFactor => (0.9, 1.15),
            FactorKind::LateralCreepage => (0.5 * nominal, 1.5 * nominal),
            FactorKind::SpeedKmh => (30.0, 60.0),
            FactorKind::NormalForce => (0.8 * nominal, 1.2 * nominal),
            FactorKind::WheelDampingFactor => (0.5, 2.0),
            FactorKind::ReceiverDistance => (5.0, 10.0),
            FactorKind::ReceiverHeight => (0.5, 1.5),
            FactorKind::WheelFrequencyShift => (-0.02, 0.01),
            FactorKind::MemoryTimeFactor => (0.5, 2.0),
            FactorKind::TrackingError => (-1e-3, 1e-3),
        }
    }

    /// `model` with this input at `value` ([`Model::varied`]); a model that cannot be built
    /// there is an error naming the factor and the value.
    pub fn varied(self, model: &Model, value: f64) -> Result<Model, super::SensitivityError> {
        model
            .varied(&self.variation(model, value))
            .map_err(|source| super::SensitivityError::Model {
                factor: self.key().to_string(),
                value,
                source: Box::new(source),
            })
    }

    /// The variation that sets this input to `value` on `model`.
    pub fn variation(self, model: &Model, value: f64) -> Variation {
        let mut v = Variation::default();
        match self {
            FactorKind::MuStatic => {
                // Eq 13 is linear in a common factor on tau_R and tau_W, and `Variation`
                // cannot give mu_stat where the problem gives shear strengths.
                match model.loaded.problem.contact.friction.static_friction() {
                    StaticFriction::Given(_) => v.mu_static = Some(value),
                    StaticFriction::ShearStrengths { .. } => {
                        v.shear_strength_factor = Some(value / model.contact.mu_static)
                    }
                }
            }
            FactorKind::ShearStrengthFactor => v.shear_strength_factor = Some(value),
            FactorKind::LateralCreepage => v.lateral_creepage = Some(value),
            FactorKind::SpeedKmh => v.speed_kmh = Some(value),
            FactorKind::NormalForce => v.normal_force = Some(value),
            FactorKind::WheelDampingFactor => v.wheel_damping_factor = Some(value),
            FactorKind::ReceiverDistance => v.receiver_distance = Some(value),
            FactorKind::ReceiverHeight => v.receiver_height = Some(value),
            FactorKind::WheelFrequencyShift => v.wheel_frequency_shift = Some(value),
            FactorKind::MemoryTimeFactor => v.memory_time_factor = Some(value),
            FactorKind::TrackingError => v.tracking_error = Some(value),
        }
        v
    }
}

/// One input with its nominal value and the low and high values it is set to, one at a
/// time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Factor {
    /// Which input.
    pub kind: FactorKind,
    /// Its key ([`FactorKind::key`]), for readers of the JSON.
    pub key: String,
    /// Unit of the values (empty: dimensionless).
    pub unit: String,
    /// The problem's value.
    pub nominal: f64,
    /// Low value.
    pub low: f64,
    /// High value.
    pub high: f64,
    /// Where the range comes from.
    pub source: String,
}

impl Factor {
    /// The factor with its default range around the model's nominal value.
    pub fn with_default_range(kind: FactorKind, model: &Model) -> Factor {
        let nominal = kind.nominal(model);
        let (low, high) = kind.default_range(nominal);
        Factor::new(kind, nominal, low, high)
    }

    /// A factor with a given range.
    pub fn new(kind: FactorKind, nominal: f64, low: f64, high: f64) -> Factor {
        Factor {
            kind,
            key: kind.key().to_string(),
            unit: kind.unit().to_string(),
            nominal,
            low,
            high,
            source: kind.source().to_string(),
        }
    }

    /// The value of a side.
    pub fn value(&self, side: Side) -> f64 {
        match side {
            Side::Low => self.low,
            Side::High => self.high,
        }
    }
}

/// The low or the high value of a factor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The low value.
    Low,
    /// The high value.
    High,
}

impl Side {
    /// Both sides, low first.
    pub const BOTH: [Side; 2] = [Side::Low, Side::High];

    /// `low` or `high`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Low => "low",
            Side::High => "high",
        }
    }
}
