//! `[design]`: design space and optimiser settings (MODEL.md Sec 10).
//!
//! The design variables are the voltage amplitude V0 and the dither frequency f0 of
//! Eq 18, searched within the ranges given here, for each catalogue entry named in
//! `actuators` (the categorical choice). `[design.optimiser]` holds the search and
//! stopping settings of `optimise`.

use serde::{Deserialize, Serialize};

use super::actuators::ActuatorCatalogue;
use super::Validator;

/// The design problem.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignInput {
    /// Range of the voltage amplitude V0 searched, V. Default [1, 50] V.
    #[serde(default = "default_amplitude", deserialize_with = "super::pair::exact")]
    pub amplitude_v: [f64; 2],
    /// Ranges of V0 for particular catalogue entries (by name), V, in place of
    /// `amplitude_v`: actuators differ in authority by orders of magnitude (the case
    /// study's rail stack blocks 1.6 kN per volt, a web patch pushes 23 N per volt), so one
    /// range is too wide for one and too narrow for the other. Default: none.
    #[serde(default, deserialize_with = "super::pair::by_name")]
    pub amplitude_v_by_actuator: std::collections::BTreeMap<String, [f64; 2]>,
    /// Range of the dither frequency f0 searched, Hz. Default [1, 20] kHz.
    #[serde(default = "default_frequency", deserialize_with = "super::pair::exact")]
    pub frequency_hz: [f64; 2],
    /// Catalogue entries to consider; empty means all.
    #[serde(default)]
    pub actuators: Vec<String>,
    /// Whether control effort is a third objective beside peak and total SPL (MODEL.md
    /// Sec 10): the drive's reactive power V0^2 omega C / 2 (VA) at the actuator's
    /// capacitance, the size of the amplifier it needs. Default false (two objectives).
    #[serde(default)]
    pub effort_objective: bool,
    /// The smallest level difference that counts on the front, dB: designs whose peak and
    /// total SPL (and effort, compared as 10 log10 of the VA) all lie within it share one
    /// front place (epsilon-box dominance, `pareto::resolution`); 0 = every
    /// difference counts. Default 0.1 dB, the display resolution of a sound level meter
    /// (IEC 61672-1). Without it, designs that leave the squeal as it is, and so differ
    /// only in the fourth decimal of a dB, each take a front place.
    #[serde(default = "default_front_resolution")]
    pub front_resolution_db: f64,
    /// Optimiser settings (defaults: see [`OptimiserInput`]).
    #[serde(default)]
    pub optimiser: OptimiserInput,
}

/// `[design.optimiser]`: budget, stopping rules and search settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimiserInput {
    /// Evaluation budget (simulations actually run), count. Default 500.
    pub max_evaluations: usize,
    /// Wall-time budget of one invocation, s; 0 means unlimited. Default 0.
    pub max_wall_time_s: f64,
    /// Evaluations over which the hypervolume must still change, count; 0 disables the
    /// convergence stop. Default 100.
    pub convergence_window: usize,
    /// Relative hypervolume change over the window below which the run has converged,
    /// dimensionless. Default 1e-6.
    pub convergence_tolerance: f64,
    /// Latin-hypercube points per design variable in each actuator's start, count.
    /// Default 10.
    pub initial_samples_per_variable: usize,
    /// Trust-region subproblems run side by side per actuator (candidates per batch),
    /// count. Default 6.
    pub subproblems_per_category: usize,
    /// Starts of each single-objective anchor search, count. Default 5.
    pub anchor_starts: usize,
    /// Initial trust-region radius, fraction of each variable's range. Default 0.1.
    pub initial_radius: f64,
    /// Trust-region radius at which a subproblem has converged, fraction of each
    /// variable's range. Default 5e-3.
    pub min_radius: f64,
    /// Exact-penalty weight on constraint violation (scaled units), dimensionless.
    /// Default 100.
    pub penalty: f64,
    /// Shortest gap of the normalised front that gets a new subproblem, fraction.
    /// Default 1e-3.
    pub min_gap: f64,
    /// Smallest decrease of its merit a subproblem's model must predict for a further
    /// step, fraction of the front's range of the objective it minimises. Default 1e-3.
    pub min_decrease: f64,
    /// Basin restarts run side by side per actuator, count: once an actuator's anchors
    /// have converged, up to this many subproblems at a time start outside every basin
    /// searched so far (multi-level single linkage, with space-filling exploration designs
    /// where no start qualifies); 0 disables them. Default 2.
    pub restart_subproblems: usize,
}

impl Default for OptimiserInput {
    /// The documented defaults; the optimiser's own defaults
    /// (`optimise::Settings::from_input`) are these.
    fn default() -> Self {
        Self {
            max_evaluations: 500,
            max_wall_time_s: 0.0,
            convergence_window: 100,
            convergence_tolerance: 1e-6,
            initial_samples_per_variable: 10,
            subproblems_per_category: 6,
            anchor_starts: 5,
            initial_radius: 0.1,
            min_radius: 5e-3,
            penalty: 100.0,
            min_gap: 1e-3,
            min_decrease: 1e-3,
            restart_subproblems: 2,
        }
    }
}

impl OptimiserInput {
    fn validate(&self, v: &mut Validator) {
        let at_least = |v: &mut Validator, key: &str, value: usize, min: usize| {
            if value < min {
                v.fail(key, format!("a count of at least {min}"), value);
            }
        };
        at_least(v, "max_evaluations", self.max_evaluations, 1);
        // The start designs are drawn and held at once: bounded by what a search can use.
        for (key, value) in [
            (
                "initial_samples_per_variable",
                self.initial_samples_per_variable,
            ),
            ("subproblems_per_category", self.subproblems_per_category),
            ("anchor_starts", self.anchor_starts),
        ] {
            if !(1..=1000).contains(&value) {
                v.fail(key, "a count of 1 to 1000", value);
            }
        }
        if self.restart_subproblems > 1000 {
            v.fail(
                "restart_subproblems",
                "a count of 0 to 1000",
                self.restart_subproblems,
            );
        }
        v.non_negative("max_wall_time_s", self.max_wall_time_s, "s");
        v.non_negative(
            "convergence_tolerance",
            self.convergence_tolerance,
            "(fraction)",
        );
        v.in_range(
            "initial_radius",
            self.initial_radius,
            1e-6,
            1.0,
            "(fraction of range)",
        );
        if v.finite("min_radius", self.min_radius, "(fraction of range)")
            && !(self.min_radius > 0.0 && self.min_radius < self.initial_radius)
        {
            v.fail(
                "min_radius",
                "a fraction of the range in (0, initial_radius)",
                self.min_radius,
            );
        }
        v.positive("penalty", self.penalty, "(dimensionless)");
        v.in_range("min_gap", self.min_gap, 0.0, 1.0, "(fraction)");
        v.in_range("min_decrease", self.min_decrease, 0.0, 1.0, "(fraction)");
    }
}

fn default_amplitude() -> [f64; 2] {
    [1.0, 50.0]
}
fn default_frequency() -> [f64; 2] {
    [1000.0, 20000.0]
}
fn default_front_resolution() -> f64 {
    0.1
}

impl Default for DesignInput {
    fn default() -> Self {
        Self {
            amplitude_v: default_amplitude(),
            amplitude_v_by_actuator: Default::default(),
            frequency_hz: default_frequency(),
            actuators: Vec::new(),
            effort_objective: false,
            front_resolution_db: default_front_resolution(),
            optimiser: OptimiserInput::default(),
        }
    }
}

impl DesignInput {
    /// The V0 range searched for the catalogue entry `actuator`, V.
    pub fn amplitude_range(&self, actuator: &str) -> [f64; 2] {
        self.amplitude_v_by_actuator
            .get(actuator)
            .copied()
            .unwrap_or(self.amplitude_v)
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        let amplitude = |v: &mut Validator, key: &str, range: [f64; 2]| {
            v.increasing_range(key, range[0], range[1], "V");
            if range[0] < 0.0 {
                v.fail(
                    key,
                    "a non-negative amplitude range in V",
                    format!("[{}, {}]", range[0], range[1]),
                );
            }
        };
        amplitude(v, "amplitude_v", self.amplitude_v);
        v.section("amplitude_v_by_actuator", |v| {
            for (name, range) in &self.amplitude_v_by_actuator {
                amplitude(v, name, *range);
            }
        });
        v.increasing_range(
            "frequency_hz",
            self.frequency_hz[0],
            self.frequency_hz[1],
            "Hz",
        );
        if self.frequency_hz[0] <= 0.0 {
            v.fail(
                "frequency_hz",
                "a positive frequency range in Hz",
                format!("[{}, {}]", self.frequency_hz[0], self.frequency_hz[1]),
            );
        }
        v.non_negative("front_resolution_db", self.front_resolution_db, "dB");
        v.section("optimiser", |v| self.optimiser.validate(v));
    }

    /// Checks against the catalogue (names exist).
    pub(super) fn validate_against(&self, catalogue: &ActuatorCatalogue, v: &mut Validator) {
        let known = |v: &mut Validator, key: &str, name: &str| {
            if !catalogue.contains(name) {
                v.fail(
                    key,
                    format!("the name of a catalogue entry ({:?})", catalogue.names()),
                    format!("{name:?}"),
                );
            }
        };
        v.section("design", |v| {
            for (i, name) in self.actuators.iter().enumerate() {
                known(v, &format!("actuators[{i}]"), name);
            }
            v.section("amplitude_v_by_actuator", |v| {
                for name in self.amplitude_v_by_actuator.keys() {
                    known(v, name, name);
                }
            });
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        let d = DesignInput::default();
        let mut v = Validator::default();
        d.validate(&mut v);
        assert!(v.violations().is_empty(), "{:?}", v.violations());
    }

    #[test]
    fn bad_radius_is_named() {
        let text = "[optimiser]\nmin_radius = 0.5\n";
        let d: DesignInput = toml::from_str(text).unwrap_or_default();
        let mut v = Validator::default();
        v.section("design", |v| d.validate(v));
        assert_eq!(v.violations()[0].field, "design.optimiser.min_radius");
    }
}
