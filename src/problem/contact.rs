//! `[contact]`: profiles, materials and friction law at the wheel/rail contact (Eqs 7-13).
//!
//! ```toml
//! [contact]
//! rail_head_radius = 0.3          # m
//! wheel_profile_radius = inf      # m, conical tread (default)
//! normal_law = "linear"           # Eq 7 (default)
//! [contact.friction]
//! law = "falling-vermeulen-johnson"   # Eqs 10-12 (default)
//! rail_shear_strength = 508e6         # Pa (Eq 13), or give mu_static directly
//! wheel_shear_strength = 473e6        # Pa
//! ```
//!
//! The wheel's rolling radius comes from `[wheel]`, the normal force, speed and creepage
//! from `[operating]`.

use serde::{Deserialize, Serialize};

use super::Validator;

/// The contact section of the problem file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactInput {
    /// Transverse radius of the rail head R_r2, m (the rail is straight along the track).
    pub rail_head_radius: f64,
    /// Transverse radius of the wheel tread profile R_w2, m: positive convex, negative concave
    /// (a hollow-worn tread; then |R_w2| must exceed the rail head radius), `inf` for a
    /// conical tread. Default `inf`.
    #[serde(default = "infinite")]
    pub wheel_profile_radius: f64,
    /// Young's modulus of the wheel, Pa. Default 200e9 (paper Table 3).
    #[serde(default = "default_wheel_young_modulus")]
    pub wheel_young_modulus: f64,
    /// Poisson's ratio of the wheel, dimensionless, 0..0.5. Default 0.3 (paper Table 3).
    #[serde(default = "default_poisson_ratio")]
    pub wheel_poisson_ratio: f64,
    /// Young's modulus of the rail, Pa. Default 210e9 (paper Table 5).
    #[serde(default = "default_rail_young_modulus")]
    pub rail_young_modulus: f64,
    /// Poisson's ratio of the rail, dimensionless, 0..0.5. Default 0.3 (paper Table 5).
    #[serde(default = "default_poisson_ratio")]
    pub rail_poisson_ratio: f64,
    /// Normal contact law: `"linear"` (Eq 7, default) or `"hertz"` (F3 ~ delta^{3/2}).
    #[serde(default)]
    pub normal_law: NormalLawName,
    /// The lateral friction law (Eqs 10-13). Default: the paper's falling law with static
    /// friction from the default shear strengths.
    #[serde(default)]
    pub friction: FrictionInput,
    /// Tangential stiffness of the patch in series with the creep law
    /// (`contact::tangential`): a stiffness in N/m, `"mindlin"` (the elastic
    /// patch's no-slip stiffness) or `"simplified-theory"` (Kalker's simplified theory).
    /// Default: none, the creep law acts on the rigid-body slip (the paper's Eq 9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangential_stiffness: Option<TangentialStiffness>,
    /// Contact angle, degrees: the tilt of the contact normal from the vertical in the
    /// wheel's cross-section, positive when the normal into the rail leans towards the field
    /// side (direction 2), as on a coned tread (1:40 gives 1.4°, worn treads a few degrees,
    /// the flange root 20-40°, the flange 60-70°). The normal force and the creep force
    /// then act along the tilted normal and tangent, and both project on the bodies' lateral
    /// and vertical motion (MODEL.md Sec 6). Default 0: the normal vertical.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub contact_angle_deg: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// `[contact] tangential_stiffness`: a stiffness or a named rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a stiffness in N/m (a number), \"mindlin\" or \"simplified-theory\""
)]
pub enum TangentialStiffness {
    /// The stiffness, N/m.
    NewtonsPerMetre(f64),
    /// A rule that derives it from the patch.
    Rule(TangentialRule),
}

/// Rules for the patch's tangential stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TangentialRule {
    /// No-slip stiffness of the elliptical patch on two half-spaces (Mindlin 1949).
    Mindlin,
    /// `3 pi G C22 b / 8`, Kalker's simplified theory (1982).
    SimplifiedTheory,
}

/// Name of the normal contact law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalLawName {
    /// F3 = N + k_H dw (Eq 7).
    #[default]
    Linear,
    /// F3 = N ((delta0 + dw)/delta0)^{3/2}.
    Hertz,
}

/// Name of the friction-creepage law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionLawName {
    /// Vermeulen-Johnson (Eq 10) with the paper's falling mu_0(|gamma_2 V|) (Eq 11).
    #[default]
    FallingVermeulenJohnson,
    /// Vermeulen-Johnson with Huang's mu_s [(1 - lambda) exp(-kappa |v|) + lambda].
    HuangVermeulenJohnson,
    /// Vermeulen-Johnson with a constant mu_0 = mu_static (comparison, no falling friction).
    ConstantVermeulenJohnson,
}

/// `[contact.friction]`: the friction law and its static friction.
///
/// Static friction mu_stat is `mu_static` if given; otherwise Eq 13 from the two shear
/// strengths (each with its default). Giving both `mu_static` and a shear strength is an
/// error.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionInput {
    /// The law. Default `"falling-vermeulen-johnson"` (the paper's).
    #[serde(default)]
    pub law: FrictionLawName,
    /// Static friction coefficient mu_stat, dimensionless, given directly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_static: Option<f64>,
    /// Shear strength tau_R of the rail steel, Pa (Eq 13). Default 508e6: R260 rail (EN
    /// 13674-1, tensile strength >= 880 MPa) with the distortion-energy shear strength
    /// R_m/sqrt(3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_shear_strength: Option<f64>,
    /// Shear strength tau_W of the wheel steel, Pa (Eq 13). Default 473e6: ER7 wheel (EN
    /// 13262, tensile strength 820-940 MPa, lower bound) with R_m/sqrt(3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_shear_strength: Option<f64>,
    /// Decay velocities (v_1, v_2) of Eq 11, m/s; falling law only. Default [0.138, 6.9]
    /// (the paper's Eq 11).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "super::pair::optional"
    )]
    pub decay_velocities: Option<[f64; 2]>,
    /// Friction memory (`contact::memory`): the time constant of the first-order lag
    /// of the slip speed that sets mu_0, in s, or `"contact-transit"` for the contact
    /// transit time 2a/V. Default: none (the instantaneous law, as in the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_time: Option<MemoryTime>,
    /// Huang's lambda: friction at high slip speed over mu_s, dimensionless, 0..1; Huang
    /// law only (required there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kinetic_ratio: Option<f64>,
    /// Huang's kappa: decay coefficient of friction with slip speed, s/m; Huang law only
    /// (required there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decay_coefficient: Option<f64>,
}

/// Default rail shear strength, Pa: 880 MPa / sqrt(3) (R260, EN 13674-1).
pub const DEFAULT_RAIL_SHEAR_STRENGTH: f64 = 508.0e6;
/// Default wheel shear strength, Pa: 820 MPa / sqrt(3) (ER7, EN 13262).
pub const DEFAULT_WHEEL_SHEAR_STRENGTH: f64 = 473.0e6;
/// Default decay velocities of Eq 11, m/s.
pub const DEFAULT_DECAY_VELOCITIES: [f64; 2] = [0.138, 6.9];

/// `[contact.friction] memory_time`: a time constant or a named rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a time constant in s (a number) or \"contact-transit\""
)]
pub enum MemoryTime {
    /// The time constant, s.
    Seconds(f64),
    /// A rule that derives it from the contact.
    Rule(MemoryRule),
}

/// Rules for the friction memory's time constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MemoryRule {
    /// 2a/V: the time a surface point takes to cross the patch (a the semi-axis along the
    /// rolling direction, V the speed).
    ContactTransit,
}

/// Where the static friction comes from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum StaticFriction {
    /// Given directly, dimensionless.
    Given(f64),
    /// From the shear strengths by Eq 13: (tau_R, tau_W), Pa.
    ShearStrengths {
        /// Rail shear strength tau_R, Pa.
        rail: f64,
        /// Wheel shear strength tau_W, Pa.
        wheel: f64,
    },
}

impl FrictionInput {
    /// The static friction specification, defaults resolved.
    pub fn static_friction(&self) -> StaticFriction {
        match self.mu_static {
            Some(mu) => StaticFriction::Given(mu),
            None => StaticFriction::ShearStrengths {
                rail: self
                    .rail_shear_strength
                    .unwrap_or(DEFAULT_RAIL_SHEAR_STRENGTH),
                wheel: self
                    .wheel_shear_strength
                    .unwrap_or(DEFAULT_WHEEL_SHEAR_STRENGTH),
            },
        }
    }

    /// Decay velocities of Eq 11, m/s, default resolved.
    pub fn decay_velocities(&self) -> [f64; 2] {
        self.decay_velocities.unwrap_or(DEFAULT_DECAY_VELOCITIES)
    }

    fn validate(&self, v: &mut Validator) {
        if let Some(mu) = self.mu_static {
            if v.finite("mu_static", mu, "(dimensionless)") && !(mu > 0.0 && mu <= 2.0) {
                v.fail("mu_static", "a static friction coefficient in (0, 2]", mu);
            }
            for (key, value) in [
                ("rail_shear_strength", self.rail_shear_strength),
                ("wheel_shear_strength", self.wheel_shear_strength),
            ] {
                if let Some(value) = value {
                    v.fail(
                        key,
                        "no shear strength when mu_static is given (Eq 13 or mu_static, not both)",
                        value,
                    );
                }
            }
        }
        if let Some(tau) = self.rail_shear_strength {
            v.positive("rail_shear_strength", tau, "Pa");
        }
        if let Some(tau) = self.wheel_shear_strength {
            v.positive("wheel_shear_strength", tau, "Pa");
        }
        let huang = self.law == FrictionLawName::HuangVermeulenJohnson;
        match self.decay_velocities {
            Some(_) if self.law != FrictionLawName::FallingVermeulenJohnson => v.fail(
                "decay_velocities",
                "no decay_velocities (used by law \"falling-vermeulen-johnson\" only)",
                "a value",
            ),
            Some([v1, v2]) => {
                v.positive("decay_velocities[0]", v1, "m/s");
                v.positive("decay_velocities[1]", v2, "m/s");
            }
            None => {}
        }
        for (key, value) in [
            ("kinetic_ratio", self.kinetic_ratio),
            ("decay_coefficient", self.decay_coefficient),
        ] {
            match (huang, value) {
                (true, None) => v.fail(
                    key,
                    "a value (required by law \"huang-vermeulen-johnson\")",
                    "nothing",
                ),
                (false, Some(x)) => v.fail(
                    key,
                    "no value (used by law \"huang-vermeulen-johnson\" only)",
                    x,
                ),
                _ => {}
            }
        }
        if let Some(MemoryTime::Seconds(tau)) = self.memory_time {
            v.positive("memory_time", tau, "s");
        }
        if let Some(lambda) = self.kinetic_ratio {
            v.in_range("kinetic_ratio", lambda, 0.0, 1.0, "(dimensionless)");
        }
        if let Some(kappa) = self.decay_coefficient {
            v.non_negative("decay_coefficient", kappa, "s/m");
        }
    }
}

fn infinite() -> f64 {
    f64::INFINITY
}
fn default_wheel_young_modulus() -> f64 {
    200.0e9
}
fn default_rail_young_modulus() -> f64 {
    210.0e9
}
fn default_poisson_ratio() -> f64 {
    0.3
}

impl ContactInput {
    pub(super) fn validate(&self, v: &mut Validator) {
        v.positive("rail_head_radius", self.rail_head_radius, "m");
        v.in_range(
            "contact_angle_deg",
            self.contact_angle_deg,
            -75.0,
            75.0,
            "deg",
        );
        let r = self.wheel_profile_radius;
        if r.is_nan() || r == 0.0 {
            v.fail(
                "wheel_profile_radius",
                "a non-zero radius in m (positive convex, negative concave, inf for a cone)",
                r,
            );
        } else if r < 0.0
            && self.rail_head_radius > 0.0
            && 1.0 / r + 1.0 / self.rail_head_radius <= 0.0
        {
            v.fail(
                "wheel_profile_radius",
                format!(
                    "a concave radius larger in magnitude than the rail head radius ({} m), \
                     else wheel and rail conform and Hertz does not apply",
                    self.rail_head_radius
                ),
                r,
            );
        }
        v.positive("wheel_young_modulus", self.wheel_young_modulus, "Pa");
        v.positive("rail_young_modulus", self.rail_young_modulus, "Pa");
        v.in_range(
            "wheel_poisson_ratio",
            self.wheel_poisson_ratio,
            0.0,
            0.5,
            "(dimensionless)",
        );
        v.in_range(
            "rail_poisson_ratio",
            self.rail_poisson_ratio,
            0.0,
            0.5,
            "(dimensionless)",
        );
        if let Some(TangentialStiffness::NewtonsPerMetre(k)) = self.tangential_stiffness {
            v.positive("tangential_stiffness", k, "N/m");
        }
        v.section("friction", |v| self.friction.validate(v));
    }
}
