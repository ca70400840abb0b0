//! `[operating]`: the steady curving state the squeal grows from (MODEL.md Sec 3, paper
//! Tables 1, 2). The paper took it from multibody software; here it is an input.

use serde::{Deserialize, Serialize};

use super::Validator;

/// The steady curving state at the squealing wheel's contact.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingPoint {
    /// Vehicle speed, km/h (engineers quote speeds in km/h; converted to m/s inside).
    pub speed_kmh: f64,
    /// Static normal force N at the contact, N (Eq 7).
    pub normal_force: f64,
    /// Stationary lateral creepage gamma_2, dimensionless (Eq 9).
    pub lateral_creepage: f64,
    /// The curve the operating point came from; for the record and the report only.
    #[serde(default)]
    pub curve: Option<Curve>,
}

/// The curve, as described by the infrastructure manager (paper Table 1). Not used by the
/// physics: the operating point already carries its effect.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Curve {
    /// Curve radius, m.
    pub radius: f64,
    /// Cant (superelevation), m.
    #[serde(default)]
    pub cant: f64,
    /// Axle load, t (tonnes, as quoted by operators).
    #[serde(default)]
    pub axle_load_t: Option<f64>,
    /// Curve length, m.
    #[serde(default)]
    pub length: Option<f64>,
}

/// Speeds the model is for, km/h: from walking pace (below it the pass-by and the contact
/// transit time 2a/V grow without bound) to the top of high-speed running; curve squeal is
/// heard at 5-150 km/h.
pub const SPEED_RANGE_KMH: [f64; 2] = [1.0, 400.0];

/// Wheel loads the contact model is for, N: 1 kN (well below an empty light-rail wheel's
/// 15 kN; the Hertz patch is then a few mm across) to 500 kN (twice the wheel load of a
/// 50 t axle).
pub const NORMAL_FORCE_RANGE_N: [f64; 2] = [1e3, 5e5];

impl OperatingPoint {
    /// Vehicle speed V, m/s.
    pub fn speed(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Steady lateral slip velocity |gamma_2 V|, m/s: the argument of the falling friction
    /// law (Eq 11).
    pub fn slip_velocity(&self) -> f64 {
        (self.lateral_creepage * self.speed()).abs()
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        let [lo, hi] = SPEED_RANGE_KMH;
        v.in_range("speed_kmh", self.speed_kmh, lo, hi, "km/h");
        let [lo, hi] = NORMAL_FORCE_RANGE_N;
        v.in_range("normal_force", self.normal_force, lo, hi, "N");
        if v.finite("lateral_creepage", self.lateral_creepage, "(dimensionless)")
            && !(self.lateral_creepage.abs() > 0.0 && self.lateral_creepage.abs() < 0.5)
        {
            v.fail(
                "lateral_creepage",
                "a creepage with 0 < |gamma_2| < 0.5 (dimensionless)",
                self.lateral_creepage,
            );
        }
        if let Some(curve) = &self.curve {
            v.section("curve", |v| {
                v.positive("radius", curve.radius, "m");
                v.non_negative("cant", curve.cant, "m");
                if let Some(load) = curve.axle_load_t {
                    v.positive("axle_load_t", load, "t");
                }
                if let Some(length) = curve.length {
                    v.positive("length", length, "m");
                }
            });
        }
    }
}
