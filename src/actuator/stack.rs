//! Rail stack sets (paper Eqs 19-22, Table 7).
//!
//! A multilayer stack of n_p layers, free stroke n_p d33 V, stiffness K_A, has its base fixed
//! to the ground and its head on the rail, acting laterally. With the head moving with the
//! rail, the stack's length change is the rail's lateral displacement, Delta L = y2_rail, and
//! (Eqs 19, 21)
//!
//! ```text
//! F_p = K_A (y2_rail - n_p d33 V)      K_A = A_p E_p / L_p, E_p = 1 / S33   (Eq 20)
//! ```
//!
//! **Sign convention.** Direction 2 is lateral (MODEL.md Sec 3). The stack's axis is along 2,
//! oriented so that a positive rail displacement y2 lengthens it (Delta L = +y2; base fixed),
//! and a positive voltage lengthens it freely by n_p d33 V. F_p of Eq 21 is then the force the
//! rail exerts on the stack head; the force of the stack **on the rail**, in +2, is
//!
//! ```text
//! f_stack = -F_p = -K_A y2_rail + K_A n_p d33 V(t)
//! ```
//!
//! i.e. a lateral spring K_A at the rail (the track model takes `lateral_spring_at_contact =
//! K_A`) plus an equivalent force K_A n_p d33 V(t). (Eq 22 as printed adds +F_p to the rail,
//! which with Eq 21 would be a negative stiffness; a grounded stack can only stiffen the rail,
//! so the sign above is the physical one.)
//!
//! **Bias.** The DC bias adds a constant force K_A n_p d33 V_bias: on a linear track it is a
//! static preload whose static rail offset does not change velocities or creepage, so the
//! dynamics use only the AC part ([`crate::actuator::drive::DriveSignal::dither_part`]). The
//! static offset still lengthens the stack and is added back in the elongation check
//! ([`StackSet::static_rail_displacement`]).
//!
//! **Stroke.** The paper does not give n_p. Table 7's 3 mm maximum elongation at 0-100 V would
//! need n_p d33 = 3e-5 m/V, i.e. n_p = 60000 layers of 4 um in 244 mm; real multilayer stacks
//! have ~0.1 mm layers and reach 0.1-0.15 % strain (~0.3 mm for 244 mm), and (244 mm / 0.1 mm)
//! d33 100 V = 0.122 mm. The stroke per volt is therefore an input (`free_stroke` at V_max, or
//! from `layer_thickness`); the limit check uses the datasheet maximum elongation.
//!
//! **Mass and resonance.** Eq 21 treats the stack as a massless spring. Its first axial
//! resonance (base fixed, head free) is c / (4 L) with c = sqrt(E / rho) and the effective
//! modulus E = K_A L_p / A_p of the stiffness used: 1.9 kHz for Table 7, inside the dither
//! band. With `mechanics = "rod"` (the default) the stack at the contact is a distributed rod
//! ([`super::stack_rod`], [`StackSet::rod`]) whose dynamic stiffness loads the rail; the
//! limit report gives f0 over the resonance either way ([`StackSet::first_resonance`]).

use serde::{Deserialize, Serialize};

use super::material::{modulus_from_compliance, plate_capacitance};
use super::stack_rod::{self, MaterialLimits, StackDatasheet, StackRod};
use super::ActuatorError;
use crate::problem::actuators::{DriveInput, PassingStatistic, StackMechanics, StackSetInput};

/// A built rail stack set (one stack, or a row of identical stacks on one voltage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StackSet {
    /// Catalogue name.
    pub name: String,
    /// Active length L_p, m.
    pub length: f64,
    /// Cross-section A_p, m^2.
    pub area: f64,
    /// K_A of one stack as used: the datasheet value if given, else Eq 20, N/m.
    pub stiffness: f64,
    /// A_p E_p / L_p (Eq 20), N/m, for the record even when the datasheet value is used.
    pub material_stiffness: f64,
    /// Free stroke per volt n_p d33, m/V.
    pub stroke_per_volt: f64,
    /// d33, m/V.
    pub d33: f64,
    /// Layer thickness, m.
    pub layer_thickness: f64,
    /// Capacitance of one stack, F.
    pub capacitance: f64,
    /// Largest allowed elongation, m.
    pub max_elongation: f64,
    /// Allowed voltage range [min, max], V.
    pub voltage_range: [f64; 2],
    /// DC bias, V.
    pub bias: f64,
    /// E_p = 1 / S33, Pa.
    pub modulus: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Distance along the rail from the contact to the first stack, m.
    pub distance_from_contact: f64,
    /// Number of stacks in the row.
    pub count: u32,
    /// Spacing of the row, m.
    pub spacing: f64,
    /// Contact positions over one spacing at which a row is run as the wheel passes it.
    pub passing_positions: u32,
    /// How the passing positions are combined.
    pub passing_statistic: PassingStatistic,
    /// Form of the dither signal.
    pub drive: DriveInput,
    /// The stack as a distributed rod (`mechanics = "rod"`, a stack at the contact); `None`:
    /// the massless spring of Eq 21.
    pub rod: Option<StackRod>,
    /// Dielectric loss tangent, dimensionless.
    pub loss_tangent: f64,
    /// Heat-transfer coefficient of the side surface, W/(m^2 K).
    pub heat_transfer_coefficient: f64,
    /// Largest steady temperature rise, K.
    pub max_temperature_rise: f64,
    /// Largest current amplitude of the amplifier, A (`None`: no limit).
    pub max_current: Option<f64>,
    /// Where the stack's data contradict each other or the material's limits (free strain,
    /// blocked stress, stroke against the layers, an unreachable maximum elongation), each
    /// with its numbers ([`stack_rod::consistency_findings`]).
    pub findings: Vec<String>,
}

impl StackSet {
    /// Builds a stack set from its catalogue entry.
    pub fn from_input(input: &StackSetInput) -> Result<Self, ActuatorError> {
        let area = std::f64::consts::PI * input.diameter.powi(2) / 4.0;
        let modulus = modulus_from_compliance(input.material.s33);
        let material_stiffness = area * modulus / input.length;
        let layers = input.length / input.layer_thickness;
        let [v_min, v_max] = input.voltage_range;
        if v_max <= 0.0 {
            return Err(ActuatorError::Inconsistent {
                name: input.name.clone(),
                reason: format!(
                    "voltage range {:?} has no positive top",
                    input.voltage_range
                ),
            });
        }
        let stroke_per_volt = match input.free_stroke {
            Some(stroke) => stroke / v_max,
            None => layers * input.material.d33,
        };
        let capacitance = input.capacitance.unwrap_or_else(|| {
            layers
                * plate_capacitance(
                    input.material.relative_permittivity,
                    area,
                    input.layer_thickness,
                )
        });
        let stiffness = input.stiffness.unwrap_or(material_stiffness);
        let findings = stack_rod::consistency_findings(
            &StackDatasheet {
                stroke_per_volt,
                max_voltage: v_max,
                length: input.length,
                area,
                stiffness,
                d33: input.material.d33,
                layer_thickness: Some(input.layer_thickness),
                max_elongation: Some(input.max_elongation),
            },
            &MaterialLimits {
                max_strain: input.max_strain,
                max_blocked_stress: input.max_blocked_stress,
            },
        )
        .into_iter()
        .map(|f| f.message)
        .collect();
        let mut set = Self {
            name: input.name.clone(),
            length: input.length,
            area,
            stiffness,
            material_stiffness,
            stroke_per_volt,
            d33: input.material.d33,
            layer_thickness: input.layer_thickness,
            capacitance,
            max_elongation: input.max_elongation,
            voltage_range: input.voltage_range,
            bias: input.bias.unwrap_or(0.5 * (v_min + v_max)),
            modulus,
            density: input.material.density,
            distance_from_contact: input.distance_from_contact,
            count: input.count,
            spacing: input.spacing,
            passing_positions: input.passing_positions,
            passing_statistic: input.passing_statistic,
            drive: input.drive.clone(),
            rod: None,
            loss_tangent: input.loss_tangent,
            heat_transfer_coefficient: input.heat_transfer_coefficient,
            max_temperature_rise: input.max_temperature_rise,
            max_current: input.max_current,
            findings,
        };
        // A rod where the model lumps the stack at the contact; a row in the rail FE stays
        // the spring.
        if input.mechanics == StackMechanics::Rod && set.at_contact() {
            set.rod = Some(set.rod_of(input.loss_factor, input.mount_stiffness));
        }
        Ok(set)
    }

    /// This stack as a distributed rod with the effective modulus of the stiffness used
    /// ([`StackRod::from_datasheet_stiffness`]), loss factor and mount stiffness as given.
    fn rod_of(&self, loss_factor: f64, mount_stiffness: Option<f64>) -> StackRod {
        StackRod::from_datasheet_stiffness(
            self.length,
            self.area,
            self.stiffness,
            self.density,
            loss_factor,
            mount_stiffness,
        )
    }

    /// K_A of one stack, N/m (Eq 20 or the datasheet).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// n_p d33, the free stroke per volt, m/V (Eq 21).
    pub fn free_stroke_per_volt(&self) -> f64 {
        self.stroke_per_volt
    }

    /// Number of layers from the layer thickness, L_p / t_layer (sets the capacitance).
    pub fn layers(&self) -> f64 {
        self.length / self.layer_thickness
    }

    /// Number of layers the stroke per volt implies, n_p = (n_p d33) / d33. It differs from
    /// [`StackSet::layers`] when `free_stroke` is given (Table 7's 3 mm implies 60000).
    pub fn implied_layers(&self) -> f64 {
        self.stroke_per_volt / self.d33
    }

    /// Blocked force K_A n_p d33 V, N: the force on a rail held at y2 = 0, in +2 (the
    /// equivalent force of the stack on the rail).
    pub fn blocked_force(&self, voltage: f64) -> f64 {
        self.stiffness * self.stroke_per_volt * voltage
    }

    /// Force of the stack on the rail in +2, N: -K_A (y2_rail - n_p d33 V) (Eq 21, sign as
    /// in the module docs).
    pub fn force_on_rail(&self, rail_displacement: f64, voltage: f64) -> f64 {
        -self.stiffness * (rail_displacement - self.stroke_per_volt * voltage)
    }

    /// Stack elongation Delta L, m (Eq 19): with the base fixed and the head on the rail,
    /// Delta L = y2_rail (`rail_displacement`, total, static offset included). The voltage
    /// does not change the length of a stack held by the rail, only its force; it enters
    /// [`StackSet::elastic_deformation`] and [`StackSet::force_on_rail`]. It is taken here so
    /// that the call reads like Eq 19.
    pub fn elongation(&self, rail_displacement: f64, voltage: f64) -> f64 {
        let _ = voltage;
        rail_displacement
    }

    /// Elastic part of the length change, Delta L - n_p d33 V, m (the bracket of Eq 21;
    /// negative when the rail holds the stack shorter than its free length: compression).
    pub fn elastic_deformation(&self, rail_displacement: f64, voltage: f64) -> f64 {
        rail_displacement - self.stroke_per_volt * voltage
    }

    /// Lateral stiffness the row adds at the contact if all its stacks were at the contact
    /// cross-section, N/m: count K_A. For a single stack at the contact (the paper's case) it
    /// is K_A, the track model's `lateral_spring_at_contact`; a row elsewhere is resolved in
    /// the FE instead ([`super::row`]).
    pub fn lateral_spring_at_contact(&self) -> f64 {
        self.stiffness * f64::from(self.count)
    }

    /// Positions of the stacks along the rail from the nominal contact, m: distance + k
    /// spacing, k = 0..count. Unless all are at the contact ([`StackSet::at_contact`], the
    /// paper's case), [`super::row::StackRow`] attaches a spring K_A and a force
    /// K_A n_p d33 V(t) at each in the rail FE.
    pub fn positions(&self) -> Vec<f64> {
        (0..self.count)
            .map(|k| self.distance_from_contact + f64::from(k) * self.spacing)
            .collect()
    }

    /// Whether every stack sits at the contact cross-section (the paper's case): then the
    /// row is the lumped spring count K_A and force at the contact.
    pub fn at_contact(&self) -> bool {
        self.positions().iter().all(|x| x.abs() < 1e-9)
    }

    /// Contact offsets along the rail of the passing positions, m: `passing_positions`
    /// offsets k s / n over one spacing for a row (`count > 1`), else only 0.
    pub fn passing_offsets(&self) -> Vec<f64> {
        if self.count < 2 {
            return vec![0.0];
        }
        let n = self.passing_positions.max(1);
        (0..n)
            .map(|k| self.spacing * f64::from(k) / f64::from(n))
            .collect()
    }

    /// Stacks per metre of track along the row, 1/m: 1 / spacing for a row, 0 for a single
    /// stack (which is not a row).
    pub fn stacks_per_metre(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            1.0 / self.spacing
        }
    }

    /// Static rail displacement from the bias, m: the bias force K_A n_p d33 V_bias on a rail
    /// of static lateral stiffness `track_static_stiffness` (N/m) with the stack's spring in
    /// parallel: K_A n_p d33 V_bias / (K_A + k_track).
    pub fn static_rail_displacement(&self, track_static_stiffness: f64) -> f64 {
        self.blocked_force(self.bias) / (self.stiffness + track_static_stiffness)
    }

    /// Mass of one stack, kg.
    pub fn mass(&self) -> f64 {
        self.density * self.area * self.length
    }

    /// Mass moving with the rail, kg: one third of the stack (fixed-free rod, Rayleigh's
    /// quasi-static estimate); data for a track model that adds it.
    pub fn moving_mass(&self) -> f64 {
        self.mass() / 3.0
    }

    /// First axial resonance of a stack with its base fixed and its head free, Hz:
    /// sqrt(E / rho) / (4 L_p) with the effective modulus E = K_A L_p / A_p of the
    /// stiffness used (the datasheet's includes glue and end pieces, and the stack's mass
    /// moves with it).
    pub fn first_resonance(&self) -> f64 {
        self.rod_of(0.0, None).quarter_wave_frequency()
    }

    /// |G(f0)| of the rod ([`StackRod::drive_factor`]): the drive force on a blocked rail
    /// at f0 over its static value K_A n_p d33 V, dimensionless; 1 for the massless spring.
    pub fn drive_gain(&self, frequency_hz: f64) -> f64 {
        self.rod
            .map_or(1.0, |rod| rod.drive_factor(frequency_hz).norm())
    }

    /// Steady temperature rise from dielectric loss at amplitude V0 (V) and f0 (Hz), K:
    /// omega C V0^2 tan delta / 2 over h pi D L (the side surface).
    pub fn temperature_rise(&self, amplitude: f64, frequency_hz: f64) -> f64 {
        let power = stack_rod::dielectric_loss_power(
            frequency_hz,
            self.capacitance,
            amplitude,
            self.loss_tangent,
        );
        let diameter = (4.0 * self.area / std::f64::consts::PI).sqrt();
        stack_rod::temperature_rise(
            power,
            self.heat_transfer_coefficient,
            stack_rod::lateral_surface(diameter, self.length),
        )
    }
}
