//! Dither actuators (paper Sec 4, Eqs 15-22, Tables 7-9; MODEL.md Sec 7).
//!
//! Two kinds, each built from its `[[actuators.entry]]` of the problem file:
//!
//! - [`PatchSet`]: piezo patches on the wheel web. Each applies opposite end moments
//!   K_a V (Eq 17), so its generalised force per volt on a mode is
//!   K_a [W'(r_outer) - W'(r_inner)] sum_i p_i cos(n theta_i) (Eq 16): an input column of the
//!   wheel's state space (Eq 15) built from the mode's face slope.
//! - [`StackSet`]: a grounded stack on the rail. It adds a lateral spring K_A at the rail and
//!   an equivalent force K_A n_p d33 V(t) (Eqs 19-22).
//!
//! The drive is V(t) = V_bias + V0 sin(2 pi f0 t) (Eq 18, [`DriveSignal`]); only its AC part
//! enters the dynamics. After a run, [`limits::evaluate`] gives the [`LimitReport`] (stack
//! elongation, voltage range, patch field, reactive power, dither-to-sliding velocity ratio)
//! with normalised constraints g <= 0, and [`limits::linear_constraints`] the exactly linear
//! ones as rows for the optimiser's QP.
//!
//! This module is plain data and functions: the integrator couples the inputs; nothing here
//! reads files or steps time.
//!
//! # Coupling recipe (for the integrator)
//!
//! ```text
//! let a = Actuator::by_name(&problem.actuators, name)?;      // or build_catalogue
//! let drive = a.drive(v0, f0);                               // bias and form from the entry
//! u(t) = drive.dither_part(t)                                // the bias is a static preload
//!
//! wheel patches, per mode j (n_j nodal diameters, face slope W'_j(r)):
//!   b_j = p.modal_force_per_volt(n_j, W'_j)                  // cos member (antinode at contact)
//!   b_j = p.modal_force_per_volt_partner(n_j, W'_j)          // sin partner, if kept
//!   modal force_j(t) = b_j u(t)                              // column of B_actuator (Eq 15)
//!   rotating (optional): p.radial_factor(W'_j) * p.circumferential_factor(n_j, Omega t)
//!   all of it at once: PatchedWheel::new(p, &wheel, Some(Omega)) -> modes with the excited
//!   sin partners, inputs at t = 0, PatchRotation for sim::simulate_with (rotation.rs)
//!
//! rail stack rows (FE lateral track): row::StackRow::build puts the springs in the FE;
//!   per passing position its track, and the known contact motion V0 Im(H_c,row K_A n_p d33
//!   e^{i w0 t}) as sim::DitherDrive::rail_displacement_per_volt (row::RowPosition::drive)
//!
//! rail stack (at the contact, imported lateral receptance):
//!   track lateral_spring_at_contact = s.lateral_spring_at_contact()      // K_A, N/m
//!   lateral force on the rail, +2:   s.stiffness() * s.free_stroke_per_volt() * u(t)
//!   (= -K_A (y2 - n_p d33 V) of Eq 21 with the spring moved into the track)
//!
//! after the run: limits::evaluate(&a, &drive, &LimitInputs { .. }) -> LimitReport
//! optimiser QP rows: limits::linear_constraints(&a), over (bias, V0)
//! ```

pub mod drive;
pub mod limits;
pub mod material;
pub mod patch;
pub mod rotation;
pub mod row; // stack rows away from the contact
pub mod stack;
pub mod stack_rod;

pub use drive::{Drive, DriveSignal, RandomDither};
pub use limits::{Constraint, LimitInputs, LimitReport, LinearConstraint};
pub use patch::{AddedMass, Patch, PatchSet};
pub use rotation::{OrderSums, PatchRotation, PatchedWheel, RotationStepper};
pub use row::{RowDrive, RowPosition, StackRow};
pub use stack::StackSet;

use crate::problem::actuators::{ActuatorCatalogue, ActuatorInput, DriveInput};

/// Errors of the actuator module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActuatorError {
    /// A name that is not in the catalogue.
    #[error("no actuator named {name:?} in the catalogue (known: {known:?})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The catalogue's names.
        known: Vec<String>,
    },
    /// An entry whose data do not make a buildable actuator.
    #[error("actuator {name:?}: {reason}")]
    Inconsistent {
        /// The entry's name.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// A built actuator of either kind.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Actuator {
    /// Patches on the wheel web.
    WheelPatches(PatchSet),
    /// Stacks on the rail.
    RailStack(StackSet),
}

impl Actuator {
    /// Builds one catalogue entry.
    pub fn from_input(input: &ActuatorInput) -> Result<Self, ActuatorError> {
        Ok(match input {
            ActuatorInput::WheelPatches(p) => Actuator::WheelPatches(PatchSet::from_input(p)?),
            ActuatorInput::RailStack(s) => Actuator::RailStack(StackSet::from_input(s)?),
        })
    }

    /// Builds the entry named `name` of a catalogue.
    pub fn by_name(catalogue: &ActuatorCatalogue, name: &str) -> Result<Self, ActuatorError> {
        let input = catalogue.get(name).ok_or_else(|| ActuatorError::Unknown {
            name: name.to_string(),
            known: catalogue.names(),
        })?;
        Self::from_input(input)
    }

    /// Catalogue name.
    pub fn name(&self) -> &str {
        match self {
            Actuator::WheelPatches(p) => &p.name,
            Actuator::RailStack(s) => &s.name,
        }
    }

    /// Allowed voltage range [min, max], V.
    pub fn voltage_range(&self) -> [f64; 2] {
        match self {
            Actuator::WheelPatches(p) => p.voltage_range,
            Actuator::RailStack(s) => s.voltage_range,
        }
    }

    /// DC bias of the drive, V (the entry's, or mid-range).
    pub fn bias(&self) -> f64 {
        match self {
            Actuator::WheelPatches(p) => p.bias,
            Actuator::RailStack(s) => s.bias,
        }
    }

    /// Capacitance the amplifier drives (all patches or stacks of the set in parallel), F.
    pub fn capacitance(&self) -> f64 {
        match self {
            Actuator::WheelPatches(p) => p.capacitance(),
            Actuator::RailStack(s) => s.capacitance * f64::from(s.count),
        }
    }

    /// The entry's drive form as the catalogue gives it.
    fn drive_input(&self) -> &DriveInput {
        match self {
            Actuator::WheelPatches(p) => &p.drive,
            Actuator::RailStack(s) => &s.drive,
        }
    }

    /// The kind of hardware, as the report names it: `rail stacks` or `wheel patches`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Actuator::WheelPatches(_) => "wheel patches",
            Actuator::RailStack(_) => "rail stacks",
        }
    }

    /// The drive's signal form, as the report names it: `fixed sine` (Eq 18), `tracking
    /// sine` or `band-limited random`.
    pub fn drive_kind_name(&self) -> &'static str {
        match self.drive_input() {
            DriveInput::Sine => "fixed sine",
            DriveInput::TrackingSine { .. } => "tracking sine",
            DriveInput::Random { .. } => "band-limited random",
        }
    }

    /// Whether the entry's drive follows the wheel's frequencies (a tracking sine).
    pub fn tracks_wheel(&self) -> bool {
        matches!(self.drive_input(), DriveInput::TrackingSine { .. })
    }

    /// The drive for amplitude V0 (V) and frequency f0 (Hz), at the entry's bias and in its
    /// signal form.
    pub fn drive(&self, amplitude: f64, frequency: f64) -> Drive {
        self.drive_with(amplitude, frequency, None)
    }

    /// The drive as [`Actuator::drive`], a band-limited random drive with the relative
    /// band width `relative_bandwidth` where it is given (a design variable).
    pub fn drive_with(
        &self,
        amplitude: f64,
        frequency: f64,
        relative_bandwidth: Option<f64>,
    ) -> Drive {
        let kind = self.drive_input();
        match (kind, relative_bandwidth) {
            (
                DriveInput::Random {
                    components, seed, ..
                },
                Some(width),
            ) => Drive::new(
                &DriveInput::Random {
                    relative_bandwidth: width,
                    bandwidth_range: None,
                    components: *components,
                    seed: *seed,
                },
                self.bias(),
                amplitude,
                frequency,
            ),
            _ => Drive::new(kind, self.bias(), amplitude, frequency),
        }
    }

    /// The range of the random drive's relative band width searched, where the entry makes
    /// it a design variable (`drive.bandwidth_range`).
    pub fn bandwidth_range(&self) -> Option<[f64; 2]> {
        match self.drive_input() {
            DriveInput::Random {
                bandwidth_range, ..
            } => *bandwidth_range,
            _ => None,
        }
    }
}

/// Builds every entry of a catalogue, in file order.
pub fn build_catalogue(catalogue: &ActuatorCatalogue) -> Result<Vec<Actuator>, ActuatorError> {
    catalogue.entry.iter().map(Actuator::from_input).collect()
}
