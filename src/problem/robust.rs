//! `[robust]`: design for several operating conditions at once.
//!
//! A squealing curve is passed at different speeds, with different creepages (wear, bogie
//! steering) and frictions (weather). With `[robust]` the optimiser evaluates each design at
//! every listed condition and minimises the worst case (or a stated quantile) of each
//! objective; the limits must hold at every condition.
//!
//! ```toml
//! [robust]
//! statistic = "worst"          # or "quantile" with quantile = 0.8
//! [[robust.conditions]]
//! name = "30 km/h"
//! inputs = { speed_kmh = 30.0 }
//! ```

use serde::{Deserialize, Serialize};

use super::uncertain::UncertainInput;
use super::Validator;

/// Inputs to change from the problem's own values, each `None` to keep the problem's value.
/// The keys are those of the problem file, with its units.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variation {
    /// Vehicle speed, km/h (`operating.speed_kmh`).
    pub speed_kmh: Option<f64>,
    /// Static normal force at the contact, N (`operating.normal_force`, Eq 7).
    pub normal_force: Option<f64>,
    /// Stationary lateral creepage gamma_2, dimensionless (`operating.lateral_creepage`, Eq 9).
    pub lateral_creepage: Option<f64>,
    /// Static friction coefficient mu_stat, dimensionless (`contact.friction.mu_static`,
    /// Eq 11); replaces the one from the shear strengths (Eq 13).
    pub mu_static: Option<f64>,
    /// Factor on the rail's and the wheel's shear strengths tau_R, tau_W (Eq 13),
    /// dimensionless; ignored when mu_static is given directly.
    pub shear_strength_factor: Option<f64>,
    /// Factor on every wheel mode's damping (Eq 1), dimensionless.
    pub wheel_damping_factor: Option<f64>,
    /// Receiver's lateral distance from the wheel, m (`radiation.lateral_distance`).
    pub receiver_distance: Option<f64>,
    /// Receiver's height above the rail head, m (`radiation.receiver_height`).
    pub receiver_height: Option<f64>,
    /// Relative shift of every wheel mode's natural frequency, dimensionless (-0.01: 1 %
    /// lower), above -1: the next wheel, a hot rim, a worn one. The mode shapes are kept
    /// (a uniform shift is what a change of Young's modulus gives, as temperature does).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_frequency_shift: Option<f64>,
    /// Factor on the friction memory's time constant (`contact.friction.memory_time`),
    /// dimensionless; no effect on the instantaneous law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_time_factor: Option<f64>,
    /// Relative error of a tracking drive's frequency, dimensionless, above -1: the
    /// tracked f0 is f0 (1 + wheel_frequency_shift) (1 + tracking_error); no effect on
    /// other drives.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracking_error: Option<f64>,
}

impl Variation {
    /// Whether nothing is changed.
    pub fn is_empty(&self) -> bool {
        self == &Variation::default()
    }

    /// Sets the input of `key` (a field name) to `value`; unknown keys are ignored.
    pub fn set(&mut self, key: &str, value: f64) {
        let slot = match key {
            "speed_kmh" => &mut self.speed_kmh,
            "normal_force" => &mut self.normal_force,
            "lateral_creepage" => &mut self.lateral_creepage,
            "mu_static" => &mut self.mu_static,
            "shear_strength_factor" => &mut self.shear_strength_factor,
            "wheel_damping_factor" => &mut self.wheel_damping_factor,
            "receiver_distance" => &mut self.receiver_distance,
            "receiver_height" => &mut self.receiver_height,
            "wheel_frequency_shift" => &mut self.wheel_frequency_shift,
            "memory_time_factor" => &mut self.memory_time_factor,
            "tracking_error" => &mut self.tracking_error,
            _ => return,
        };
        *slot = Some(value);
    }

    /// The changed inputs in words, for tables ("speed_kmh 52.1, wheel_frequency_shift
    /// -0.0081").
    pub fn describe(&self) -> String {
        let given = [
            ("speed_kmh", self.speed_kmh),
            ("normal_force", self.normal_force),
            ("lateral_creepage", self.lateral_creepage),
            ("mu_static", self.mu_static),
            ("shear_strength_factor", self.shear_strength_factor),
            ("wheel_damping_factor", self.wheel_damping_factor),
            ("receiver_distance", self.receiver_distance),
            ("receiver_height", self.receiver_height),
            ("wheel_frequency_shift", self.wheel_frequency_shift),
            ("memory_time_factor", self.memory_time_factor),
            ("tracking_error", self.tracking_error),
        ];
        given
            .iter()
            .filter_map(|(k, x)| x.map(|x| format!("{k} {x:.4}")))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Checks the given values: positive and finite where a physical quantity must be.
    pub fn validate(&self, v: &mut Validator) {
        use super::operating::{NORMAL_FORCE_RANGE_N, SPEED_RANGE_KMH};
        for (key, value, [lo, hi], unit) in [
            ("speed_kmh", self.speed_kmh, SPEED_RANGE_KMH, "km/h"),
            ("normal_force", self.normal_force, NORMAL_FORCE_RANGE_N, "N"),
        ] {
            if let Some(x) = value {
                v.in_range(key, x, lo, hi, unit);
            }
        }
        let positive = [
            ("lateral_creepage", self.lateral_creepage, "(dimensionless)"),
            ("mu_static", self.mu_static, "(dimensionless)"),
            (
                "shear_strength_factor",
                self.shear_strength_factor,
                "(factor)",
            ),
            (
                "wheel_damping_factor",
                self.wheel_damping_factor,
                "(factor)",
            ),
            ("receiver_distance", self.receiver_distance, "m"),
        ];
        for (key, value, unit) in positive {
            if let Some(x) = value {
                v.positive(key, x, unit);
            }
        }
        if let Some(h) = self.receiver_height {
            v.finite("receiver_height", h, "m");
        }
        if let Some(f) = self.memory_time_factor {
            v.positive("memory_time_factor", f, "(factor)");
        }
        // A shift of -1 or below would make a frequency zero or negative.
        for (key, value) in [
            ("wheel_frequency_shift", self.wheel_frequency_shift),
            ("tracking_error", self.tracking_error),
        ] {
            if let Some(x) = value {
                if v.finite(key, x, "(relative)") && x <= -1.0 {
                    v.fail(
                        key,
                        "a relative shift above -1 (a frequency stays positive)",
                        x,
                    );
                }
            }
        }
    }
}

/// One operating condition of a robust design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionInput {
    /// Name in tables and the report (unique).
    pub name: String,
    /// What differs from the problem's own values.
    pub inputs: Variation,
}

/// How the per-condition values of an objective are combined.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobustStatistic {
    /// The largest value over the conditions (default): the design is judged by its worst
    /// condition.
    #[default]
    Worst,
    /// The `quantile` of the values (linear interpolation between order statistics,
    /// Hyndman & Fan 1996 definition 7, as numpy's default).
    Quantile,
}

/// The `[robust]` section; absent means a design for the problem's own condition only.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustInput {
    /// How each objective is combined over the conditions. Default "worst".
    #[serde(default)]
    pub statistic: RobustStatistic,
    /// The quantile for `statistic = "quantile"`, in (0, 1].
    pub quantile: Option<f64>,
    /// Whether the problem's own operating point counts as the first condition. Default true.
    #[serde(default = "default_true")]
    pub include_nominal: bool,
    /// The further conditions.
    #[serde(default)]
    pub conditions: Vec<ConditionInput>,
    /// Ranges of uncertain inputs and the scenario set drawn from them (`[robust.uncertain]`,
    /// [`super::uncertain`]); the scenarios follow the listed conditions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertain: Option<UncertainInput>,
    /// Whether a design stops being judged once it is no better than no control at the
    /// first conditions judged (the nominal and the condition where no control is loudest)
    /// and quenches neither: the worst case can only rise with the other conditions, so
    /// such a design can never be quieter than no control, and its objectives are reported
    /// as the lower bounds they then are. Only with `statistic = "worst"`. Default false:
    /// every design is judged at every condition, so that the ranking by conditions
    /// quenched covers every design.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stop_once_no_better: bool,
}

fn default_true() -> bool {
    true
}

/// Name of the problem's own condition in tables.
pub const NOMINAL: &str = "nominal";

impl RobustInput {
    /// Whether a robust design is asked for (at least one condition beyond the nominal).
    pub fn is_active(&self) -> bool {
        !self.conditions.is_empty() || self.uncertain.as_ref().is_some_and(|u| u.scenarios > 0)
    }

    /// Every condition beyond the nominal: the listed ones, then the scenarios drawn from
    /// `[robust.uncertain]` with `problem_seed` (unless the section gives its own seed).
    pub fn all_conditions(&self, problem_seed: u64) -> Vec<ConditionInput> {
        let mut all = self.conditions.clone();
        if let Some(u) = &self.uncertain {
            all.extend(u.draw(problem_seed));
        }
        all
    }

    /// Combines per-condition values of one objective (all finite) by the statistic.
    pub fn combine(&self, values: &[f64]) -> f64 {
        match self.statistic {
            RobustStatistic::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            RobustStatistic::Quantile => quantile(values, self.quantile.unwrap_or(1.0)),
        }
    }

    /// The statistic in words, for reports.
    pub fn describe(&self) -> String {
        match self.statistic {
            RobustStatistic::Worst => "worst case".to_string(),
            RobustStatistic::Quantile => {
                format!("{:.0} % quantile", 100.0 * self.quantile.unwrap_or(1.0))
            }
        }
    }

    pub(super) fn validate(&self, v: &mut Validator) {
        match (self.statistic, self.quantile) {
            (RobustStatistic::Quantile, None) => v.fail(
                "quantile",
                "a quantile in (0, 1] with statistic = \"quantile\"",
                "nothing",
            ),
            (RobustStatistic::Quantile, Some(q)) if !(q > 0.0 && q <= 1.0) => {
                v.fail("quantile", "a quantile in (0, 1]", q)
            }
            (RobustStatistic::Worst, Some(q)) => v.fail(
                "quantile",
                "no quantile with statistic = \"worst\" (or statistic = \"quantile\")",
                q,
            ),
            // A quantile of some conditions bounds nothing of the quantile of all.
            (RobustStatistic::Quantile, _) if self.stop_once_no_better => v.fail(
                "stop_once_no_better",
                "false with statistic = \"quantile\" (true needs statistic = \"worst\")",
                true,
            ),
            _ => {}
        }
        if let Some(u) = &self.uncertain {
            v.section("uncertain", |v| u.validate(v));
        }
        for (i, c) in self.conditions.iter().enumerate() {
            v.item("conditions", i, |v| {
                if c.name.trim().is_empty() {
                    v.fail("name", "a non-empty condition name", "\"\"");
                } else if c.name == NOMINAL && self.include_nominal
                    || c.name.starts_with("scenario ") && self.uncertain.is_some()
                    || self.conditions[..i].iter().any(|o| o.name == c.name)
                {
                    v.fail("name", "a name used by no other condition", &c.name);
                }
                if c.inputs.is_empty() {
                    v.fail(
                        "inputs",
                        "at least one input that differs (e.g. inputs = { speed_kmh = 30.0 })",
                        "{}",
                    );
                }
                v.section("inputs", |v| c.inputs.validate(v));
            });
        }
    }
}

/// The `q` quantile of `values` by linear interpolation between order statistics (Hyndman &
/// Fan 1996, definition 7): position `q (n - 1)` in the sorted values.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let position = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let below = position.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    let fraction = position - below as f64;
    sorted[below] + fraction * (sorted[above] - sorted[below])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numpy.quantile([1, 2, 3, 4], q) with the default (linear) method: 0.5 -> 2.5,
    /// 0.8 -> 3.4, 1.0 -> 4.0, 0.0 -> 1.0.
    #[test]
    fn quantile_matches_definition_7() {
        let v = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert!((quantile(&v, 0.8) - 3.4).abs() < 1e-12);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
    }

    #[test]
    fn worst_is_the_largest() {
        let r = RobustInput::default();
        assert_eq!(r.combine(&[80.0, 92.5, 85.0]), 92.5);
    }
}
