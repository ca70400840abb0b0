//! `[actuators]`: the catalogue of dither actuators (paper Sec 4, Eqs 15-22, Tables 7-9).
//!
//! Each entry is one `[[actuators.entry]]` table with a `kind`:
//!
//! - `kind = "wheel_patches"`: a set of piezoelectric patches bonded on the wheel web, all
//!   driven by one voltage (Eqs 15-17). Geometry: the radii of the patch ends, the widths of
//!   the trapezoid, the thickness, the web thickness under the patch, the angular positions
//!   (measured from the contact, in the direction of rotation) and an optional polarity per
//!   patch (the wiring sign, +1 or -1).
//! - `kind = "rail_stack"`: a multilayer piezo stack (or a row of identical stacks) with one
//!   end fixed to the ground and the other on the rail, acting laterally (Eqs 19-22).
//!
//! Both carry their material constants (paper Tables 7, 9), the allowed voltage range, the DC
//! bias of the drive (Eq 18; default mid-range) and the kind of dither signal (`sine`, the
//! paper's, or `random`, band-limited). The voltage amplitude V0 and the dither frequency f0
//! are design variables (`[design]`), not catalogue data.

use serde::{Deserialize, Serialize};

use super::Validator;

/// The actuator catalogue: named wheel patch sets and rail stack sets, in file order.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorCatalogue {
    /// The entries, in file order (`[[actuators.entry]]`). Default: none (only the
    /// uncontrolled baseline can be run).
    #[serde(default)]
    pub entry: Vec<ActuatorInput>,
}

/// One catalogue entry.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ActuatorInput {
    /// A set of piezo patches on the wheel web (Eqs 15-17, Tables 8, 9).
    WheelPatches(PatchSetInput),
    /// A rail stack set (Eqs 19-22, Table 7).
    RailStack(StackSetInput),
}

impl ActuatorInput {
    /// The entry's name (unique in the catalogue).
    pub fn name(&self) -> &str {
        match self {
            ActuatorInput::WheelPatches(p) => &p.name,
            ActuatorInput::RailStack(s) => &s.name,
        }
    }
}

/// A wheel patch set: `n` identical patches on one face of the web, driven by one voltage.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchSetInput {
    /// Name of the entry (referenced by `[design] actuators`).
    pub name: String,
    /// Radius of the patch end nearer the hub, r_inner, m (Eq 16: slope taken here).
    pub inner_radius: f64,
    /// Radius of the patch end nearer the rim, r_outer, m (Eq 16). The patch length
    /// (paper Table 8: L_p = 0.163 m) is `outer_radius - inner_radius`.
    pub outer_radius: f64,
    /// Width of the trapezoidal patch at its outer (rim) end, m (Table 8: front 0.058 m).
    pub width_front: f64,
    /// Width at its inner (hub) end, m (Table 8: back 0.04 m). Eq 17 is used with the mean
    /// width b_p = (front + back) / 2, which also gives the exact area of the trapezoid.
    pub width_back: f64,
    /// Patch thickness t_p, m (Table 8: 0.02 m). The electrodes are on the large faces, so the
    /// field is V / t_p.
    pub thickness: f64,
    /// Wheel web thickness t_w under the patch, m (Eq 17).
    pub web_thickness: f64,
    /// Thickness of the adhesive layer, m. With `bond_shear_modulus`, the moment of Eq 17 is
    /// reduced by the bond's shear lag (`actuator::patch::shear_lag_factor`).
    /// Default: a perfect bond (the paper's pin-force model).
    #[serde(default)]
    pub bond_thickness: Option<f64>,
    /// Shear modulus of the adhesive, Pa (structural epoxies 0.5-2 GPa).
    #[serde(default)]
    pub bond_shear_modulus: Option<f64>,
    /// Angular positions of the patch centres, degrees, measured from the contact in the
    /// direction of rotation.
    pub angles: PatchAngles,
    /// Wiring polarity of each patch, +1 or -1, in the order of the angles. Default: all +1.
    /// Evenly spaced patches of equal polarity cancel for every n that is not a multiple of
    /// their count; alternating polarity is how 4 patches drive an n = 2 mode.
    #[serde(default)]
    pub polarities: Option<Vec<f64>>,
    /// Allowed voltage range [min, max], V (the amplifier's or the supplier's range).
    #[serde(deserialize_with = "super::pair::exact")]
    pub voltage_range: [f64; 2],
    /// DC bias of the drive, V (Eq 18 extended). Default: the middle of `voltage_range`.
    #[serde(default)]
    pub bias: Option<f64>,
    /// The dither signal's form. Default: `kind = "sine"` (Eq 18).
    #[serde(default)]
    pub drive: DriveInput,
    /// Material constants (paper Table 9).
    pub material: PatchMaterialInput,
}

/// Largest number of evenly spaced patches of a set (one a degree).
pub const MAX_PATCHES: u32 = 360;

/// Angular positions of the patches of a set.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a list of angles in degrees ([0.0, 90.0]) or an even spacing \
                 ({ count = 4, first_deg = 0.0 }, count at most 360)"
)]
pub enum PatchAngles {
    /// An explicit list, degrees (`angles = [0.0, 90.0]`).
    List(Vec<f64>),
    /// `count` patches evenly spaced, the first at `first_deg` degrees
    /// (`angles = { count = 4, first_deg = 0.0 }`).
    Even(EvenAngles),
}

/// Evenly spaced patch positions.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvenAngles {
    /// Number of patches, at most [`MAX_PATCHES`].
    #[serde(deserialize_with = "super::bounded::at_most::<_, MAX_PATCHES>")]
    pub count: u32,
    /// Angle of the first patch from the contact, degrees. Default 0.
    #[serde(default)]
    pub first_deg: f64,
}

impl PatchAngles {
    /// The number of patches.
    pub fn count(&self) -> usize {
        match self {
            PatchAngles::List(list) => list.len(),
            PatchAngles::Even(even) => even.count as usize,
        }
    }

    /// Whether every angle is finite, checked without listing them (the count is held to
    /// `[limits] patches_per_set` only after the sections are checked).
    fn all_finite(&self) -> bool {
        match self {
            PatchAngles::List(list) => list.iter().all(|a| a.is_finite()),
            PatchAngles::Even(even) => even.first_deg.is_finite(),
        }
    }

    /// The angles in radians, in file order.
    pub fn radians(&self) -> Vec<f64> {
        match self {
            PatchAngles::List(list) => list.iter().map(|d| d.to_radians()).collect(),
            PatchAngles::Even(even) => (0..even.count)
                .map(|k| {
                    even.first_deg.to_radians()
                        + std::f64::consts::TAU * f64::from(k) / f64::from(even.count)
                })
                .collect(),
        }
    }
}

/// Material of a wheel patch (paper Table 9; the d31 mode is used).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchMaterialInput {
    /// Piezoelectric constant d31 (magnitude), m/V (Table 9: 190e-12 m/V).
    pub d31: f64,
    /// Compliance S11^E, m^2/N; the patch modulus is E_p = 1 / S11^E (Table 9: 16.4e-12).
    pub s11: f64,
    /// Relative permittivity eps33^T / eps0, dimensionless (Table 9: 1700).
    pub relative_permittivity: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Largest field opposite to the poling direction before depolarisation, V/m.
    pub depolarisation_field: f64,
    /// Largest field along the poling direction, V/m.
    pub max_field: f64,
}

/// A rail stack set: one stack (or a row of identical stacks), base fixed, head on the rail.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackSetInput {
    /// Name of the entry (referenced by `[design] actuators`).
    pub name: String,
    /// Active length L_p, m (Table 7: 244 mm).
    pub length: f64,
    /// Diameter of the circular cross-section, m (Table 7: 25 mm); A_p = pi d^2 / 4.
    pub diameter: f64,
    /// Datasheet stiffness K_A, N/m (Table 7: 54000 kN/m). Default: A_p E_p / L_p with
    /// E_p = 1 / S33 (Eq 20).
    #[serde(default)]
    pub stiffness: Option<f64>,
    /// Free stroke n_p d33 V_max at the top of `voltage_range`, m. Default: from the layers,
    /// (length / layer_thickness) d33 V_max.
    #[serde(default)]
    pub free_stroke: Option<f64>,
    /// Thickness of one ceramic layer, m. Default 1e-4 m (0.1 mm, typical of multilayer
    /// stacks); sets n_p = length / layer_thickness and, where `capacitance` is absent, the
    /// capacitance eps33 A_p n_p / layer_thickness.
    #[serde(default = "default_layer_thickness")]
    pub layer_thickness: f64,
    /// Capacitance of one stack, F. Default: eps33 A_p n_p / layer_thickness.
    #[serde(default)]
    pub capacitance: Option<f64>,
    /// Largest allowed elongation (length change) of the stack, m (Table 7: 3 mm).
    pub max_elongation: f64,
    /// Allowed voltage range [min, max], V (Table 7: 0-100 V).
    #[serde(deserialize_with = "super::pair::exact")]
    pub voltage_range: [f64; 2],
    /// DC bias of the drive, V. Default: the middle of `voltage_range` (50 V for 0-100 V).
    #[serde(default)]
    pub bias: Option<f64>,
    /// Signed distance along the rail from the contact cross-section to the first stack, m
    /// (the row continues in +x at `spacing`; the sleepers are at x = (j + 1/2) L for a
    /// mid-span contact, x = j L above a sleeper). Default 0 (at the contact, as in the
    /// paper). Away from the contact, the stacks are springs and forces at their positions
    /// in the rail FE (needs the FE lateral track model, not an imported receptance).
    #[serde(default)]
    pub distance_from_contact: f64,
    /// Number of identical stacks in a row along the rail, all driven by one voltage.
    /// Default 1.
    #[serde(default = "default_count")]
    pub count: u32,
    /// Spacing of the stacks of a row along the rail, m. Default 0.6 m (one per sleeper bay,
    /// paper Sec 5.2); used only when `count > 1`.
    #[serde(default = "default_spacing")]
    pub spacing: f64,
    /// For a row (`count > 1`): number of contact positions, evenly spread over one
    /// `spacing` (offsets 0, s/n, .., (n-1) s/n along the rail), at which a design is run as
    /// the wheel passes the row; each has its own lateral track model (FE + fit). Default 5.
    /// 1 runs the nominal position only. Ignored for a single stack.
    #[serde(default = "default_passing_positions")]
    pub passing_positions: u32,
    /// How the passing positions are combined into the design's objectives: `"worst"` (the
    /// highest level over the positions, conservative; default) or `"mean"` (the mean of the
    /// levels in dB). The limits must hold at every position either way.
    #[serde(default)]
    pub passing_statistic: PassingStatistic,
    /// The dither signal's form. Default: `kind = "sine"` (Eq 18).
    #[serde(default)]
    pub drive: DriveInput,
    /// Mechanical model of the stack: `"rod"` (default), a distributed rod whose first
    /// quarter-wave resonance and mass load the rail (`actuator::stack_rod`), or
    /// `"massless"`, the spring of Eq 21 as the paper has it. A stack away from the contact
    /// (a row in the rail FE) is always the spring.
    #[serde(default)]
    pub mechanics: StackMechanics,
    /// Structural loss factor of the stack's modulus, dimensionless. Default 0.02 (a
    /// mechanical quality factor of 50; soft PZT datasheets give Q_m 50-100).
    #[serde(default = "default_stack_loss_factor")]
    pub loss_factor: f64,
    /// Stiffness of the mount the stack's base sits on, N/m (the bracket to the sleeper or
    /// the slab). Default: rigid.
    #[serde(default)]
    pub mount_stiffness: Option<f64>,
    /// Dielectric loss tangent tan delta at the drive, dimensionless: the stack heats by
    /// omega C V0^2 tan delta / 2. Default 0.02 (soft PZT at low field; it rises with the
    /// field).
    #[serde(default = "default_loss_tangent")]
    pub loss_tangent: f64,
    /// Heat-transfer coefficient from the stack's side surface to the air, W/(m^2 K).
    /// Default 10 (free convection in air, 2-25 W/(m^2 K)); the end faces are not counted.
    #[serde(default = "default_heat_transfer")]
    pub heat_transfer_coefficient: f64,
    /// Largest steady temperature rise from self-heating at f0, K. Default 40 K (a stack at
    /// a 40 C trackside ambient stays at 80 C, well below the depolarisation of soft PZT;
    /// an assumption).
    #[serde(default = "default_temperature_rise")]
    pub max_temperature_rise: f64,
    /// Largest current the amplifier delivers (amplitude), A. Default: no limit.
    #[serde(default)]
    pub max_current: Option<f64>,
    /// Largest free strain of the material, dimensionless: a stroke per volt that exceeds
    /// it at V_max contradicts itself (a warning). Default 1.5e-3 (PZT multilayer stacks
    /// reach 0.10-0.15 %).
    #[serde(default = "default_max_strain")]
    pub max_strain: f64,
    /// Largest blocked stress K_A stroke / A, Pa (a warning above it). Default 30 MPa (a
    /// typical stack datasheet value).
    #[serde(default = "default_max_blocked_stress")]
    pub max_blocked_stress: f64,
    /// Material constants (paper Table 7).
    pub material: StackMaterialInput,
}

/// Mechanical model of a rail stack (`mechanics`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StackMechanics {
    /// A distributed rod (default).
    #[default]
    Rod,
    /// The massless spring of Eq 21.
    Massless,
}

fn default_stack_loss_factor() -> f64 {
    0.02
}
fn default_loss_tangent() -> f64 {
    0.02
}
fn default_heat_transfer() -> f64 {
    10.0
}
fn default_temperature_rise() -> f64 {
    40.0
}
fn default_max_strain() -> f64 {
    1.5e-3
}
fn default_max_blocked_stress() -> f64 {
    30e6
}

/// How the passing positions of a stack row are combined (`passing_statistic`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassingStatistic {
    /// The highest level over the positions (default).
    #[default]
    Worst,
    /// The mean of the levels in dB over the positions.
    Mean,
}

fn default_passing_positions() -> u32 {
    5
}
fn default_layer_thickness() -> f64 {
    1e-4
}
fn default_count() -> u32 {
    1
}
fn default_spacing() -> f64 {
    0.6
}

/// Material of a rail stack (paper Table 7; the d33 mode is used).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackMaterialInput {
    /// Piezoelectric constant d33, m/V (Table 7: 500e-12 m/V).
    pub d33: f64,
    /// Compliance S33, m^2/N; E_p = 1 / S33 (Table 7: 19e-12 m^2/N).
    pub s33: f64,
    /// Relative permittivity eps33^T / eps0, dimensionless (for the capacitance).
    pub relative_permittivity: f64,
    /// Density, kg/m^3 (Table 7: 7800).
    pub density: f64,
}

/// The form of the dither part of the drive voltage.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveInput {
    /// V0 sin(2 pi f0 t) (Eq 18), the paper's.
    #[default]
    Sine,
    /// A sine whose frequency follows the wheel (MODEL.md Sec 6): a phase-locked loop on the
    /// measured wheel response holds f0 at a fixed ratio to the wheel's modal frequencies,
    /// so on a wheel whose modes lie a relative `s` higher the drive runs at f0 (1 + s),
    /// with the loop's relative `tracking_error` (`[robust.uncertain]`). f0, the design
    /// variable, is the frequency on the problem's own wheel.
    TrackingSine {
        /// Bandwidth of the tracking loop, Hz. Default 2 Hz. The loop settles in about
        /// 1 / (2 pi bandwidth) and follows frequency drifts much slower than that (a rim
        /// heating by 1 K/s moves a 1.8 kHz mode by 0.23 Hz/s); a simulation starts locked.
        #[serde(default = "default_loop_bandwidth")]
        loop_bandwidth_hz: f64,
    },
    /// Band-limited random dither: a multisine of `components` equal-amplitude tones evenly
    /// spread over f0 (1 +- relative_bandwidth / 2), with seeded random phases; its peak never
    /// exceeds V0.
    Random {
        /// Band width relative to f0, dimensionless (e.g. 0.2 for +-10 %).
        relative_bandwidth: f64,
        /// Range [min, max] of the relative band width searched: the band width becomes a
        /// design variable beside V0 and f0 (`relative_bandwidth` is then only the start's
        /// seed value). Default: none, the band width fixed.
        #[serde(
            default,
            skip_serializing_if = "Option::is_none",
            deserialize_with = "super::pair::optional"
        )]
        bandwidth_range: Option<[f64; 2]>,
        /// Number of tones. Default 32.
        #[serde(default = "default_components")]
        components: u32,
        /// Seed of the phases. Default 1.
        #[serde(default = "default_drive_seed")]
        seed: u64,
    },
}

fn default_loop_bandwidth() -> f64 {
    2.0
}
fn default_components() -> u32 {
    32
}
fn default_drive_seed() -> u64 {
    1
}

impl ActuatorCatalogue {
    /// Whether the catalogue has an entry of this name.
    pub fn contains(&self, name: &str) -> bool {
        self.entry.iter().any(|e| e.name() == name)
    }

    /// Names of the catalogue entries, in file order.
    pub fn names(&self) -> Vec<String> {
        self.entry.iter().map(|e| e.name().to_string()).collect()
    }

    /// The entry of this name.
    pub fn get(&self, name: &str) -> Option<&ActuatorInput> {
        self.entry.iter().find(|e| e.name() == name)
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        if self.entry.is_empty() {
            // Every study chooses among the catalogue's entries; without one there is
            // nothing to design (the no-control baseline is part of every study).
            v.fail(
                "entry",
                "at least one [[actuators.entry]] (a wheel_patches or rail_stack set)",
                "an empty catalogue",
            );
        }
        for (i, entry) in self.entry.iter().enumerate() {
            v.item("entry", i, |v| {
                let name = entry.name();
                if name.trim().is_empty() || name == "none" {
                    v.fail(
                        "name",
                        "a non-empty name other than \"none\"",
                        format!("{name:?}"),
                    );
                }
                if self.entry[..i].iter().any(|e| e.name() == name) {
                    v.fail(
                        "name",
                        "a name not used by an earlier entry",
                        format!("{name:?}"),
                    );
                }
                match entry {
                    ActuatorInput::WheelPatches(p) => p.validate(v),
                    ActuatorInput::RailStack(s) => s.validate(v),
                }
            });
        }
    }
}

/// Checks a voltage range and the bias within it, common to both kinds.
fn validate_voltages(v: &mut Validator, range: [f64; 2], bias: Option<f64>) {
    v.increasing_range("voltage_range", range[0], range[1], "V");
    if let Some(b) = bias {
        v.in_range("bias", b, range[0], range[1], "V (inside voltage_range)");
    }
}

fn validate_drive(v: &mut Validator, drive: &DriveInput) {
    if let DriveInput::TrackingSine { loop_bandwidth_hz } = drive {
        v.section("drive", |v| {
            v.positive("loop_bandwidth_hz", *loop_bandwidth_hz, "Hz")
        });
    }
    if let DriveInput::Random {
        relative_bandwidth,
        components,
        bandwidth_range,
        ..
    } = drive
    {
        v.section("drive", |v| {
            if let Some([low, high]) = bandwidth_range {
                v.increasing_range("bandwidth_range", *low, *high, "(relative)");
                if !(*low > 0.0 && *high < 2.0) {
                    v.fail(
                        "bandwidth_range",
                        "relative band widths within (0, 2)",
                        format!("[{low}, {high}]"),
                    );
                }
            }
            if v.finite("relative_bandwidth", *relative_bandwidth, "(dimensionless)")
                && !(*relative_bandwidth > 0.0 && *relative_bandwidth < 2.0)
            {
                v.fail(
                    "relative_bandwidth",
                    "a relative bandwidth in (0, 2) (dimensionless)",
                    relative_bandwidth,
                );
            }
            // Each tone is evaluated at every integrator step: the count sets the run's cost.
            if !(1..=1024).contains(components) {
                v.fail("components", "1 to 1024 tones", components);
            }
        });
    }
}

impl PatchSetInput {
    fn validate(&self, v: &mut Validator) {
        v.positive("inner_radius", self.inner_radius, "m");
        v.positive("outer_radius", self.outer_radius, "m");
        if self.outer_radius <= self.inner_radius {
            v.fail(
                "outer_radius",
                format!(
                    "an outer radius above inner_radius = {} m",
                    self.inner_radius
                ),
                self.outer_radius,
            );
        }
        v.positive("width_front", self.width_front, "m");
        v.positive("width_back", self.width_back, "m");
        v.positive("thickness", self.thickness, "m");
        v.positive("web_thickness", self.web_thickness, "m");
        let count = self.angles.count();
        if count == 0 {
            v.fail("angles", "at least one patch", "none");
        }
        if !self.angles.all_finite() {
            v.fail("angles", "finite angles in degrees", "a non-finite angle");
        }
        if let Some(pol) = &self.polarities {
            if pol.len() != count {
                v.fail(
                    "polarities",
                    format!("one polarity per patch ({count} patches)"),
                    format!("{} values", pol.len()),
                );
            }
            if let Some(bad) = pol.iter().find(|p| **p != 1.0 && **p != -1.0) {
                v.fail("polarities", "+1 or -1 for every patch", bad);
            }
        }
        match (self.bond_thickness, self.bond_shear_modulus) {
            (Some(t), Some(g)) => {
                v.positive("bond_thickness", t, "m");
                v.positive("bond_shear_modulus", g, "Pa");
            }
            (Some(_), None) => v.fail(
                "bond_shear_modulus",
                "the adhesive's shear modulus in Pa with bond_thickness",
                "nothing",
            ),
            (None, Some(_)) => v.fail(
                "bond_thickness",
                "the adhesive's thickness in m with bond_shear_modulus",
                "nothing",
            ),
            (None, None) => {}
        }
        validate_voltages(v, self.voltage_range, self.bias);
        validate_drive(v, &self.drive);
        v.section("material", |v| {
            let m = &self.material;
            v.positive("d31", m.d31, "m/V");
            v.positive("s11", m.s11, "m^2/N");
            v.positive(
                "relative_permittivity",
                m.relative_permittivity,
                "(dimensionless)",
            );
            v.positive("density", m.density, "kg/m^3");
            v.positive("depolarisation_field", m.depolarisation_field, "V/m");
            v.positive("max_field", m.max_field, "V/m");
        });
    }
}

impl StackSetInput {
    fn validate(&self, v: &mut Validator) {
        v.positive("length", self.length, "m");
        v.positive("diameter", self.diameter, "m");
        if let Some(k) = self.stiffness {
            v.positive("stiffness", k, "N/m");
        }
        if let Some(s) = self.free_stroke {
            v.positive("free_stroke", s, "m");
        }
        v.positive("layer_thickness", self.layer_thickness, "m");
        if self.layer_thickness > self.length {
            v.fail(
                "layer_thickness",
                format!("a layer no thicker than the stack ({} m)", self.length),
                self.layer_thickness,
            );
        }
        if let Some(c) = self.capacitance {
            v.positive("capacitance", c, "F");
        }
        v.positive("max_elongation", self.max_elongation, "m");
        validate_voltages(v, self.voltage_range, self.bias);
        if self.voltage_range[1] <= 0.0 {
            v.fail(
                "voltage_range",
                "a range whose top is positive (the free stroke is given at the top), V",
                format!("{:?}", self.voltage_range),
            );
        }
        v.finite("distance_from_contact", self.distance_from_contact, "m");
        // Every design is simulated once per position.
        if !(1..=64).contains(&self.passing_positions) {
            v.fail(
                "passing_positions",
                "1 to 64 positions",
                self.passing_positions,
            );
        }
        if self.count == 0 {
            v.fail("count", "at least one stack", self.count);
        }
        v.positive("spacing", self.spacing, "m");
        v.non_negative("loss_factor", self.loss_factor, "(dimensionless)");
        if let Some(k) = self.mount_stiffness {
            v.positive("mount_stiffness", k, "N/m");
        }
        v.non_negative("loss_tangent", self.loss_tangent, "(dimensionless)");
        v.positive(
            "heat_transfer_coefficient",
            self.heat_transfer_coefficient,
            "W/(m^2 K)",
        );
        v.positive("max_temperature_rise", self.max_temperature_rise, "K");
        if let Some(i) = self.max_current {
            v.positive("max_current", i, "A");
        }
        v.positive("max_strain", self.max_strain, "(dimensionless)");
        v.positive("max_blocked_stress", self.max_blocked_stress, "Pa");
        validate_drive(v, &self.drive);
        let at_contact = self.count == 1 && self.distance_from_contact == 0.0;
        if !at_contact && matches!(self.drive, DriveInput::Random { .. }) {
            // The row's rail motion at the contact is its steady response at f0 alone.
            v.fail(
                "drive",
                "kind = \"sine\" for a stack away from the contact or a row of stacks (their rail motion is computed at f0)",
                "kind = \"random\"",
            );
        }
        v.section("material", |v| {
            let m = &self.material;
            v.positive("d33", m.d33, "m/V");
            v.positive("s33", m.s33, "m^2/N");
            v.positive(
                "relative_permittivity",
                m.relative_permittivity,
                "(dimensionless)",
            );
            v.positive("density", m.density, "kg/m^3");
        });
    }
}
