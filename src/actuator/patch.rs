//! Wheel patch sets (paper Eqs 15-17, Tables 8, 9).
//!
//! A patch bonded on the web and driven through its thickness strains in-plane (d31 mode);
//! bonded off the web's mid-plane, it bends the web. In the pin-force / uniform-strain model
//! (Crawley and de Luis 1987, as used by Kouroussis et al. 2014, the paper's source) the patch
//! is equivalent to a pair of opposite line moments at its two radial ends, of resultant
//!
//! ```text
//! M = K_a V,   K_a = b_p d31 E_p (t_p + t_w)                      (Eq 17, N m/V)
//! ```
//!
//! with b_p the patch width, E_p = 1/S11^E, t_p the patch and t_w the web thickness. The
//! work of the moment pair on a mode whose face displacement is W(r) cos(n theta) is
//! integral M W'' dr = M [W'(r_outer) - W'(r_inner)] at the patch's angle, so the generalised
//! force per volt on that mode is (Eq 16)
//!
//! ```text
//! Q / V = K_a [W'(r_outer) - W'(r_inner)] sum_i p_i cos(n theta_i)
//! ```
//!
//! **Sign convention.** W is the face's lateral displacement (direction 2), W' = dW/dr its
//! radial slope; theta is measured from the contact in the direction of rotation; p_i = +-1 is
//! the wiring polarity of patch i. A positive voltage produces the moment pair that does
//! positive work on a mode whose slope grows outwards (W'(r_outer) > W'(r_inner)). The real
//! sign of d31 (negative for PZT) and the face the patches are on only flip the sign of every
//! input together, i.e. the phase of the dither: K_a is taken positive.
//!
//! **Eq 17 as printed.** For one patch on one face, the blocked in-plane force
//! F = b_p d31 E_p V acts (t_p + t_w) / 2 from the web's mid-plane, so its moment is
//! F (t_p + t_w) / 2; Eq 17's b_p d31 E_p (t_p + t_w) is twice that: it is the moment of a pair
//! of patches on both faces driven in antiphase. It also takes the blocked force, neglecting
//! the web's stiffness against the patch's (the uniform-strain models of Crawley and de Luis
//! reduce the moment by a stiffness-ratio factor). Eq 17 is used as printed, to follow the
//! paper. A single-faced patch also loads the web in-plane (force pair F at its ends), which
//! drives radial modes; that input is not modelled here, as in the paper.
//!
//! **Assumptions.** The patch is narrow against the circumferential wavelength 2 pi r / n
//! (b_p = 0.049 m against 1.2 m at r = 0.385 m for n = 2), so cos(n theta) is taken at its
//! centre. The trapezoid (Table 8: front 0.058 m, back 0.04 m) is used with its mean width in
//! Eq 17, which is also the width that gives its exact area (capacitance, mass); the moment of
//! a tapered patch really varies along its edges, which this single-K_a model ignores, as does
//! the paper.
//!
//! **What the patches change in the wheel** (the paper: the modal matrices "must be
//! reconstructed" after attaching them). Mass: modelled where the built-in wheel solver is
//! used: [`PatchSet::added_mass`] is smeared axisymmetrically over the patches' annulus as
//! lumped ring masses on the field-side face nodes of the FE mesh (`src/wheel/model.rs`),
//! and each patch set's wheel is solved again with it (`src/model/mod.rs`). In the case
//! study (4 patches of 0.02 m as printed, 4.98 kg) (2,0) falls from 348.16 to 347.33 Hz.
//! Imported modes cannot be corrected (a warning says so: export them with the patches
//! attached). Stiffness: not modelled (the patches' bending stiffness on the web is left
//! out, in both paths).
//!
//! **Rotation: modelled** (`[simulation] patch_rotation`, default true; [`super::rotation`]).
//! Patches turn with the wheel while the squealing standing wave stays fixed at the contact,
//! so patch i sits at theta_i + Omega t (Omega = V / r0, [`angular_speed`]) and its input to
//! the cos(n theta) member of a pair is modulated by cos(n (theta_i + Omega t))
//! ([`PatchSet::modal_force_per_volt_rotating`]); to the sin(n theta) partner by
//! sin(n (theta_i + Omega t)). The simulation applies both at every time step
//! (a cos(n Omega t) + b sin(n Omega t) per mode, phasor recurrence, exact to ~1e-13), and the
//! partners the patches excite are added to the wheel's modal set (rule:
//! [`super::rotation::partners_excited`]). In the case study (45 km/h, r0 = 0.46 m,
//! Omega = 27.2 rad/s) the modulation frequency n Omega / 2 pi is 8.7 Hz for the squealing
//! n = 2 and 43 Hz at n = 10, several periods of the 0.2 s analysis window from n of about 5
//! up. `patch_rotation = false` freezes the patches at t = 0 ([`PatchSet::modal_force_per_volt`],
//! the paper's model); then a partner is kept only if its frozen input b is not negligible.

use serde::{Deserialize, Serialize};

use super::material::{modulus_from_compliance, plate_capacitance, FieldLimits};
use super::ActuatorError;
use crate::problem::actuators::{DriveInput, PatchSetInput};

/// One patch of a set: its angular position and wiring polarity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Patch {
    /// Angle of the patch centre from the contact, in the direction of rotation, rad.
    pub angle: f64,
    /// Wiring polarity, +1 or -1.
    pub polarity: f64,
}

/// The mass the patches add to the wheel, smeared over the annulus they occupy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AddedMass {
    /// Total mass of the set's patches, kg.
    pub mass: f64,
    /// Inner radius of the annulus, m.
    pub inner_radius: f64,
    /// Outer radius of the annulus, m.
    pub outer_radius: f64,
    /// Mass per unit face area if smeared over the whole annulus, kg/m^2. Smearing is
    /// axisymmetric: it keeps the total mass and its radial position but not the patches'
    /// angular distribution (which splits degenerate pairs slightly; neglected).
    pub areal_density: f64,
}

/// A built wheel patch set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PatchSet {
    /// Catalogue name.
    pub name: String,
    /// Radius of the inner (hub) end, m.
    pub inner_radius: f64,
    /// Radius of the outer (rim) end, m.
    pub outer_radius: f64,
    /// Mean width b_p of the trapezoid, m (Eq 17).
    pub width: f64,
    /// Patch thickness t_p, m.
    pub thickness: f64,
    /// Web thickness t_w under the patch, m.
    pub web_thickness: f64,
    /// The patches.
    pub patches: Vec<Patch>,
    /// |d31|, m/V.
    pub d31: f64,
    /// E_p = 1 / S11^E, Pa.
    pub modulus: f64,
    /// eps33^T / eps0, dimensionless.
    pub relative_permittivity: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Field limits, V/m.
    pub field_limits: FieldLimits,
    /// Allowed voltage range [min, max], V.
    pub voltage_range: [f64; 2],
    /// DC bias of the drive, V.
    pub bias: f64,
    /// Form of the dither signal.
    pub drive: DriveInput,
    /// Share of the perfectly bonded moment the adhesive passes on, dimensionless
    /// ([`shear_lag_factor`]; 1 for a perfect bond).
    #[serde(default = "perfect_bond")]
    pub bond_factor: f64,
}

fn perfect_bond() -> f64 {
    1.0
}

/// The shear lag of a bonded patch (Crawley and de Luis 1987, AIAA J 25(10), Eqs 9-14): a
/// bond of thickness t_b and shear modulus G_b passes the patch's strain to the web over
/// a length 1/Gamma at each end,
///
/// ```text
/// Gamma^2 = G_b / (t_b E_p t_p) (psi + alpha) / psi,   psi = E_w t_w / (E_p t_p), alpha = 6
/// ```
///
/// (alpha = 6 for bending), and the force the patch exerts at its centre, which is the end
/// force of the pin-force model, is the perfect bond's times 1 - 1 / cosh(Gamma l / 2) for a
/// patch of length l. A bond of 0.1 mm of a 1 GPa epoxy under the case study's patches
/// passes all of it (Gamma l / 2 > 10); a soft or thick bond does not.
pub fn shear_lag_factor(
    bond_thickness: f64,
    bond_shear_modulus: f64,
    patch_modulus: f64,
    patch_thickness: f64,
    web_modulus: f64,
    web_thickness: f64,
    length: f64,
) -> f64 {
    let psi = web_modulus * web_thickness / (patch_modulus * patch_thickness);
    let gamma = (bond_shear_modulus / (bond_thickness * patch_modulus * patch_thickness)
        * (psi + 6.0)
        / psi)
        .sqrt();
    let half = 0.5 * gamma * length;
    // 1 / cosh overflows to 0 gracefully for long patches.
    1.0 - 1.0 / half.cosh()
}

/// Young's modulus of the wheel steel under the patches for the shear lag, Pa (the paper's
/// Table 3 wheel material).
pub const WEB_MODULUS: f64 = 200e9;

impl PatchSet {
    /// Builds a patch set from its catalogue entry.
    pub fn from_input(input: &PatchSetInput) -> Result<Self, ActuatorError> {
        let angles = input.angles.radians();
        let polarities = match &input.polarities {
            Some(p) if p.len() == angles.len() => p.clone(),
            Some(p) => {
                return Err(ActuatorError::Inconsistent {
                    name: input.name.clone(),
                    reason: format!("{} polarities for {} patches", p.len(), angles.len()),
                })
            }
            None => vec![1.0; angles.len()],
        };
        if angles.is_empty() {
            return Err(ActuatorError::Inconsistent {
                name: input.name.clone(),
                reason: "a patch set without patches".to_string(),
            });
        }
        let patches = angles
            .into_iter()
            .zip(polarities)
            .map(|(angle, polarity)| Patch { angle, polarity })
            .collect();
        let [v_min, v_max] = input.voltage_range;
        let modulus = modulus_from_compliance(input.material.s11);
        let bond_factor = match (input.bond_thickness, input.bond_shear_modulus) {
            (Some(t), Some(g)) => shear_lag_factor(
                t,
                g,
                modulus,
                input.thickness,
                WEB_MODULUS,
                input.web_thickness,
                input.outer_radius - input.inner_radius,
            ),
            _ => 1.0,
        };
        Ok(Self {
            name: input.name.clone(),
            inner_radius: input.inner_radius,
            outer_radius: input.outer_radius,
            width: 0.5 * (input.width_front + input.width_back),
            thickness: input.thickness,
            web_thickness: input.web_thickness,
            patches,
            d31: input.material.d31,
            modulus,
            relative_permittivity: input.material.relative_permittivity,
            density: input.material.density,
            field_limits: FieldLimits {
                max_field: input.material.max_field,
                depolarisation_field: input.material.depolarisation_field,
            },
            voltage_range: input.voltage_range,
            bias: input.bias.unwrap_or(0.5 * (v_min + v_max)),
            drive: input.drive.clone(),
            bond_factor,
        })
    }

    /// Radial length of a patch, m.
    pub fn length(&self) -> f64 {
        self.outer_radius - self.inner_radius
    }

    /// Face area of one patch (trapezoid), m^2.
    pub fn area(&self) -> f64 {
        self.width * self.length()
    }

    /// K_a = b_p d31 E_p (t_p + t_w), the end moment per volt of one patch, N m/V (Eq 17),
    /// times the bond's shear-lag factor (1 for a perfect bond, as in the paper).
    pub fn moment_per_volt(&self) -> f64 {
        self.bond_factor
            * self.width
            * self.d31
            * self.modulus
            * (self.thickness + self.web_thickness)
    }

    /// sum_i p_i cos(n (theta_i + rotation_angle)): the circumferential factor of Eq 16 for
    /// the cos(n theta) member of a mode pair, with the wheel turned by `rotation_angle` rad.
    pub fn circumferential_factor(&self, nodal_diameters: u32, rotation_angle: f64) -> f64 {
        let n = f64::from(nodal_diameters);
        self.patches
            .iter()
            .map(|p| p.polarity * (n * (p.angle + rotation_angle)).cos())
            .sum()
    }

    /// sum_i p_i sin(n (theta_i + rotation_angle)): the same for the sin(n theta) partner
    /// (zero for n = 0, which has no partner).
    pub fn circumferential_factor_partner(&self, nodal_diameters: u32, rotation_angle: f64) -> f64 {
        let n = f64::from(nodal_diameters);
        self.patches
            .iter()
            .map(|p| p.polarity * (n * (p.angle + rotation_angle)).sin())
            .sum()
    }

    /// K_a [W'(r_outer) - W'(r_inner)]: one patch's generalised force per volt on a mode at an
    /// antinode (Eq 16), in the modal force unit of `slope_at` times N m/V.
    pub fn radial_factor(&self, slope_at: impl Fn(f64) -> f64) -> f64 {
        self.moment_per_volt() * (slope_at(self.outer_radius) - slope_at(self.inner_radius))
    }

    /// Generalised force per volt of the whole set on the cos(n theta) member of a mode with
    /// `nodal_diameters` = n and face slope profile `slope_at(r)` = W'(r) (1/m, in the mode's
    /// normalisation), wheel frozen at t = 0 (Eq 16).
    pub fn modal_force_per_volt(&self, nodal_diameters: u32, slope_at: impl Fn(f64) -> f64) -> f64 {
        self.radial_factor(slope_at) * self.circumferential_factor(nodal_diameters, 0.0)
    }

    /// The same for the sin(n theta) partner of the pair.
    pub fn modal_force_per_volt_partner(
        &self,
        nodal_diameters: u32,
        slope_at: impl Fn(f64) -> f64,
    ) -> f64 {
        self.radial_factor(slope_at) * self.circumferential_factor_partner(nodal_diameters, 0.0)
    }

    /// Generalised force per volt on the cos(n theta) member at time t with the patches
    /// rotating: `rotation_angle` = Omega t, rad (see [`angular_speed`]). The radial factor does
    /// not depend on time: compute it once with [`PatchSet::radial_factor`] and multiply by
    /// [`PatchSet::circumferential_factor`] inside a time loop.
    pub fn modal_force_per_volt_rotating(
        &self,
        nodal_diameters: u32,
        slope_at: impl Fn(f64) -> f64,
        rotation_angle: f64,
    ) -> f64 {
        self.radial_factor(slope_at) * self.circumferential_factor(nodal_diameters, rotation_angle)
    }

    /// Capacitance of one patch, F: eps33 A / t_p.
    pub fn patch_capacitance(&self) -> f64 {
        plate_capacitance(self.relative_permittivity, self.area(), self.thickness)
    }

    /// Capacitance of the set (patches in parallel on one amplifier), F.
    pub fn capacitance(&self) -> f64 {
        self.patch_capacitance() * self.patches.len() as f64
    }

    /// Electric field in a patch at `voltage`, V/m: V / t_p (positive along the poling).
    pub fn field(&self, voltage: f64) -> f64 {
        voltage / self.thickness
    }

    /// The patches' mass, smeared over the annulus they occupy.
    pub fn added_mass(&self) -> AddedMass {
        let mass = self.density * self.area() * self.thickness * self.patches.len() as f64;
        let annulus =
            std::f64::consts::PI * (self.outer_radius.powi(2) - self.inner_radius.powi(2));
        AddedMass {
            mass,
            inner_radius: self.inner_radius,
            outer_radius: self.outer_radius,
            areal_density: mass / annulus,
        }
    }
}

/// The inner radius r_i in [web_inner, web_outer - length] that maximises the slope
/// difference |W'(r_i + length) - W'(r_i)| of a mode (Eq 16), scanned at `samples` points, m.
///
/// What a patch does to a mode is the slope *difference* across it (its integrated curvature),
/// not the slope itself: on a web clamped at the hub and loaded by the rim, the curvature is
/// largest at the hub, so the best place can be the hub end even where the slope is largest at
/// the rim. Returns `web_inner` if the patch is longer than the web.
pub fn best_inner_radius(
    slope_at: impl Fn(f64) -> f64,
    length: f64,
    web_inner: f64,
    web_outer: f64,
    samples: usize,
) -> f64 {
    let span = web_outer - length - web_inner;
    if span <= 0.0 || samples < 2 {
        return web_inner;
    }
    let mut best = (web_inner, f64::NEG_INFINITY);
    for k in 0..samples {
        let r = web_inner + span * k as f64 / (samples - 1) as f64;
        let gain = (slope_at(r + length) - slope_at(r)).abs();
        if gain > best.1 {
            best = (r, gain);
        }
    }
    best.0
}

/// Angular speed of a wheel rolling without slip, rad/s: Omega = V / r0.
pub fn angular_speed(speed: f64, rolling_radius: f64) -> f64 {
    speed / rolling_radius
}

/// Frequency at which rotation modulates a patch's input to an n-nodal-diameter mode, Hz:
/// n Omega / (2 pi).
pub fn modulation_frequency(nodal_diameters: u32, angular_speed: f64) -> f64 {
    f64::from(nodal_diameters) * angular_speed / std::f64::consts::TAU
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Crawley and de Luis 1987: a perfect bond (G_b / t_b large) passes the whole moment,
    /// a vanishing one nothing; for Gamma l / 2 = 1, 1 - 1/cosh(1) = 0.3519.
    #[test]
    fn shear_lag_limits_and_a_closed_form_point() {
        let (ep, tp, ew, tw, l) = (61e9, 5e-4, 200e9, 0.025, 0.163);
        assert!((shear_lag_factor(1e-4, 1e9, ep, tp, ew, tw, l) - 1.0).abs() < 1e-12);
        assert!(shear_lag_factor(1e-4, 1e-3, ep, tp, ew, tw, l) < 1e-6);
        let psi = ew * tw / (ep * tp);
        // G_b chosen so that Gamma l / 2 = 1.
        let g = (2.0 / l).powi(2) * 1e-4 * ep * tp * psi / (psi + 6.0);
        let f = shear_lag_factor(1e-4, g, ep, tp, ew, tw, l);
        assert!((f - (1.0 - 1.0 / 1f64.cosh())).abs() < 1e-12, "{f}");
    }
}
