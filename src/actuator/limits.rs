//! Actuator limits, evaluated after every run (paper Sec 6 "within the saturating threshold",
//! Fig 25; MODEL.md Sec 10 constraints).
//!
//! From the simulated time series (the voltage applied, the rail's lateral displacement at the
//! stack) and the contact's dither velocity amplitude, [`evaluate`] reports each limit, its
//! margin and the run's feasibility. Nothing is clipped: a run beyond a limit is reported
//! infeasible with its (negative) margin, and the optimiser decides.
//!
//! Constraints are given normalised as g <= 0 (feasible), g = actual / limit - 1 for
//! magnitudes, g = (V_peak - V_max) / (V_max - V_min) and g = (V_min - V_low) / (V_max - V_min)
//! for the voltage range (normalised by its width so that a range ending at 0 V works). The
//! voltage and field limits are exactly linear in (bias, V0) because the AC part never exceeds
//! V0: they are also given as rows a . (bias, V0) <= b ([`linear_constraints`]) for the QP.

use serde::{Deserialize, Serialize};

use super::drive::Drive;
use super::Actuator;

/// Time series and scalars from one simulation that the limits need.
#[derive(Debug, Clone, Copy)]
pub struct LimitInputs<'a> {
    /// Applied voltage V(t) including the bias, V. Empty: the drive's bounds
    /// bias +- V0 are used.
    pub voltage: &'a [f64],
    /// Lateral rail displacement at the stack, m, as simulated (dynamic part; empty for patch
    /// sets or when not available).
    pub rail_displacement: &'a [f64],
    /// Static rail displacement at the stack from the bias, m (see
    /// [`super::stack::StackSet::static_rail_displacement`]); 0 if the simulated displacement
    /// already contains it.
    pub static_rail_displacement: f64,
    /// Amplitude of the dither part of the lateral sliding velocity at the contact, m/s.
    pub dither_velocity_amplitude: f64,
    /// Steady lateral sliding velocity |gamma_2 V|, m/s.
    pub sliding_velocity: f64,
}

/// One constraint g <= 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// What is limited (`stack_elongation`, `voltage_max`, `voltage_min`,
    /// `field_along_poling`, `field_opposite_poling`).
    pub name: String,
    /// Normalised value g; feasible when g <= 0. The margin is -g.
    pub value: f64,
    /// The quantity reached, in `unit`.
    pub actual: f64,
    /// Its limit, in `unit`.
    pub limit: f64,
    /// Unit of `actual` and `limit`.
    pub unit: String,
}

impl Constraint {
    /// Whether the constraint holds.
    pub fn satisfied(&self) -> bool {
        self.value <= 0.0
    }
}

/// A linear constraint on the drive: coefficients . (bias, V0) <= upper, V.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearConstraint {
    /// What is limited (same names as [`Constraint::name`]).
    pub name: String,
    /// Coefficients of (bias in V, amplitude V0 in V).
    pub coefficients: [f64; 2],
    /// Right-hand side, V.
    pub upper: f64,
}

/// The limits of one run, for the report and the optimiser.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitReport {
    /// Catalogue name of the actuator.
    pub actuator: String,
    /// Highest applied voltage, V.
    pub voltage_peak: f64,
    /// Lowest applied voltage, V.
    pub voltage_min: f64,
    /// Allowed voltage range [min, max], V.
    pub voltage_range: [f64; 2],
    /// Peak |elongation| of the stack, static offset included, m (stacks only).
    pub elongation_peak: Option<f64>,
    /// Allowed elongation, m (stacks only; Table 7).
    pub elongation_limit: Option<f64>,
    /// Peak |force| of one stack on the rail, N (stacks only).
    pub stack_force_peak: Option<f64>,
    /// Blocked force at the top of the voltage range, K_A n_p d33 V_max, N (stacks only).
    pub blocked_force_max: Option<f64>,
    /// Highest field along the poling direction, V/m (patches only).
    pub field_along_poling: Option<f64>,
    /// Highest field (magnitude) opposite to the poling direction, V/m (patches only).
    pub field_opposite_poling: Option<f64>,
    /// Capacitance driven (whole set), F.
    pub capacitance: f64,
    /// Reactive power, var: (1/2) C V0^2 omega0 for a sine (the control effort).
    pub reactive_power: f64,
    /// Peak current bound C V0 omega0, A.
    pub peak_current: f64,
    /// Dither velocity amplitude at the contact over the steady sliding velocity |gamma_2 V|,
    /// dimensionless: dither averages the falling friction when it nears or exceeds 1
    /// (infinite for a zero sliding velocity). An indicator, not a constraint.
    pub dither_velocity_ratio: f64,
    /// Dither frequency over the stack's first axial resonance, dimensionless (stacks only):
    /// above ~0.3 the massless-spring model of Eq 21 is stretched (`mechanics = "rod"`
    /// models the resonance).
    pub frequency_over_resonance: Option<f64>,
    /// Steady temperature rise of a stack from dielectric loss at f0, K (stacks only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_rise: Option<f64>,
    /// The constraints, g <= 0 feasible.
    pub constraints: Vec<Constraint>,
    /// All constraints hold.
    pub feasible: bool,
    /// The smallest margin -g over the constraints (negative when infeasible).
    pub worst_margin: f64,
}

fn extremes(values: &[f64]) -> Option<(f64, f64)> {
    values.iter().fold(None, |acc, &x| match acc {
        None => Some((x, x)),
        Some((lo, hi)) => Some((lo.min(x), hi.max(x))),
    })
}

fn ratio_constraint(name: &str, actual: f64, limit: f64, unit: &str) -> Constraint {
    Constraint {
        name: name.to_string(),
        value: actual / limit - 1.0,
        actual,
        limit,
        unit: unit.to_string(),
    }
}

/// Evaluates every limit of `actuator` driven by `drive` over one run.
pub fn evaluate(actuator: &Actuator, drive: &Drive, inputs: &LimitInputs<'_>) -> LimitReport {
    let range = actuator.voltage_range();
    let (v_lo, v_hi) = extremes(inputs.voltage).unwrap_or((
        drive.bias() - drive.amplitude(),
        drive.bias() + drive.amplitude(),
    ));
    let width = range[1] - range[0];
    let mut constraints = vec![
        Constraint {
            name: "voltage_max".to_string(),
            value: (v_hi - range[1]) / width,
            actual: v_hi,
            limit: range[1],
            unit: "V".to_string(),
        },
        Constraint {
            name: "voltage_min".to_string(),
            value: (range[0] - v_lo) / width,
            actual: v_lo,
            limit: range[0],
            unit: "V".to_string(),
        },
    ];
    let capacitance = actuator.capacitance();
    let mut report = LimitReport {
        actuator: actuator.name().to_string(),
        voltage_peak: v_hi,
        voltage_min: v_lo,
        voltage_range: range,
        elongation_peak: None,
        elongation_limit: None,
        stack_force_peak: None,
        blocked_force_max: None,
        field_along_poling: None,
        field_opposite_poling: None,
        capacitance,
        reactive_power: drive.reactive_power(capacitance),
        peak_current: drive.peak_current(capacitance),
        dither_velocity_ratio: inputs.dither_velocity_amplitude / inputs.sliding_velocity,
        frequency_over_resonance: None,
        temperature_rise: None,
        constraints: Vec::new(),
        feasible: true,
        worst_margin: 0.0,
    };
    match actuator {
        Actuator::RailStack(stack) => {
            let offset = inputs.static_rail_displacement;
            let peak = inputs
                .rail_displacement
                .iter()
                .map(|y| stack.elongation(y + offset, 0.0).abs())
                .fold(offset.abs(), f64::max);
            // The force peak pairs each displacement with the voltage of the same sample;
            // without a voltage series, the static offset at the bias is the estimate.
            let force_peak = if inputs.voltage.len() == inputs.rail_displacement.len() {
                inputs
                    .rail_displacement
                    .iter()
                    .zip(inputs.voltage)
                    .map(|(y, v)| stack.force_on_rail(y + offset, *v).abs())
                    .fold(0.0, f64::max)
            } else {
                stack.force_on_rail(offset, drive.bias()).abs()
            };
            report.elongation_peak = Some(peak);
            report.elongation_limit = Some(stack.max_elongation);
            report.stack_force_peak = Some(force_peak);
            report.blocked_force_max = Some(stack.blocked_force(range[1]));
            report.frequency_over_resonance =
                Some(drive_frequency(drive) / stack.first_resonance());
            constraints.push(ratio_constraint(
                "stack_elongation",
                peak,
                stack.max_elongation,
                "m",
            ));
            // Self-heating and the amplifier's current at f0 (per stack of the set).
            let f0 = drive_frequency(drive);
            let rise = stack.temperature_rise(drive.amplitude(), f0);
            report.temperature_rise = Some(rise);
            constraints.push(ratio_constraint(
                "stack_temperature_rise",
                rise,
                stack.max_temperature_rise,
                "K",
            ));
            if let Some(limit) = stack.max_current {
                constraints.push(ratio_constraint(
                    "stack_current",
                    report.peak_current,
                    limit,
                    "A",
                ));
            }
        }
        Actuator::WheelPatches(patches) => {
            let along = patches.field(v_hi).max(0.0);
            let opposite = (-patches.field(v_lo)).max(0.0);
            report.field_along_poling = Some(along);
            report.field_opposite_poling = Some(opposite);
            constraints.push(ratio_constraint(
                "field_along_poling",
                along,
                patches.field_limits.max_field,
                "V/m",
            ));
            constraints.push(ratio_constraint(
                "field_opposite_poling",
                opposite,
                patches.field_limits.depolarisation_field,
                "V/m",
            ));
        }
    }
    report.worst_margin = constraints
        .iter()
        .map(|c| -c.value)
        .fold(f64::INFINITY, f64::min);
    report.feasible = constraints.iter().all(Constraint::satisfied);
    report.constraints = constraints;
    report
}

fn drive_frequency(drive: &Drive) -> f64 {
    match drive {
        Drive::Sine(s) => s.frequency,
        Drive::Random(r) => r.frequencies.iter().copied().fold(0.0, f64::max),
    }
}

/// The limits that are exactly linear in (bias, V0), as rows a . (bias, V0) <= b:
/// bias + V0 <= V_max, -bias + V0 <= -V_min, and for patches (bias + V0) <= E_max t_p and
/// -bias + V0 <= E_depol t_p.
pub fn linear_constraints(actuator: &Actuator) -> Vec<LinearConstraint> {
    let [v_min, v_max] = actuator.voltage_range();
    let mut rows = vec![
        LinearConstraint {
            name: "voltage_max".to_string(),
            coefficients: [1.0, 1.0],
            upper: v_max,
        },
        LinearConstraint {
            name: "voltage_min".to_string(),
            coefficients: [-1.0, 1.0],
            upper: -v_min,
        },
    ];
    if let Actuator::WheelPatches(p) = actuator {
        rows.push(LinearConstraint {
            name: "field_along_poling".to_string(),
            coefficients: [1.0, 1.0],
            upper: p.field_limits.max_field * p.thickness,
        });
        rows.push(LinearConstraint {
            name: "field_opposite_poling".to_string(),
            coefficients: [-1.0, 1.0],
            upper: p.field_limits.depolarisation_field * p.thickness,
        });
    }
    rows
}

/// The largest V0 the linear constraints allow at a given bias, V (negative if the bias
/// itself is outside them).
pub fn max_amplitude(actuator: &Actuator, bias: f64) -> f64 {
    linear_constraints(actuator)
        .iter()
        .map(|row| (row.upper - row.coefficients[0] * bias) / row.coefficients[1])
        .fold(f64::INFINITY, f64::min)
}
