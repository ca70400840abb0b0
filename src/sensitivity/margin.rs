//! Quench margins: over how wide a range of one input a design still quenches.
//!
//! The one-at-a-time table ([`super::study`]) sets each input to its low and its high value;
//! a quench valley a few hertz wide can lie between them, quenched at both ends and not in
//! the middle, or be left by a shift smaller than either. The margin scans the input over
//! its whole range on an even grid (the nominal value added) and reports the contiguous
//! interval around the nominal in which the design quenches the squeal
//! ([`crate::model::DesignOutcome::squeals_against`] no control at the same value), e.g. "quenches for wheel frequency shifts
//! within -1.2 % ... +0.6 %". The interval is as fine as the grid: its edges lie within one
//! grid step outside the reported ends.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{FactorKind, SensitivityError};
use crate::interrupt::Interrupt;
use crate::model::{DesignPoint, Model};

/// The quench margin of one design along one input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuenchMargin {
    /// The design's label.
    pub design: String,
    /// The input ([`FactorKind::key`]).
    pub factor: String,
    /// Unit of the values (empty: dimensionless).
    pub unit: String,
    /// The problem's value.
    pub nominal: f64,
    /// The values scanned, increasing.
    pub values: Vec<f64>,
    /// Whether the design squeals at each value (`None`: the run was not physical).
    pub squeals: Vec<Option<bool>>,
    /// The contiguous range of scanned values around the nominal in which it quenches;
    /// `None` when it squeals at the nominal.
    pub quenched_within: Option<[f64; 2]>,
}

impl QuenchMargin {
    /// The margin in one sentence, with the scanned range.
    pub fn sentence(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let first = self.values.first().copied().unwrap_or(f64::NAN);
        let last = self.values.last().copied().unwrap_or(f64::NAN);
        let scanned = format!(
            "scanned {} ... {}{unit}, {} points",
            fmt(first),
            fmt(last),
            self.values.len()
        );
        match self.quenched_within {
            None => format!(
                "{} squeals at the nominal {} = {}{unit} ({scanned})",
                self.design,
                self.factor,
                fmt(self.nominal)
            ),
            Some([lo, hi]) if lo <= first && hi >= last => format!(
                "{} quenches at every {} scanned ({scanned})",
                self.design, self.factor
            ),
            Some([lo, hi]) => format!(
                "{} quenches for {} within {} ... {}{unit} ({scanned})",
                self.design,
                self.factor,
                fmt(lo),
                fmt(hi)
            ),
        }
    }
}

fn fmt(x: f64) -> String {
    if x != 0.0 && x.abs() < 0.1 {
        format!("{x:+.4}")
    } else {
        format!("{x:.4}")
    }
}

/// The values scanned over `[low, high]`: `points` evenly spaced, the nominal added where
/// it lies inside and is not already one of them.
pub fn scan_values(low: f64, high: f64, nominal: f64, points: usize) -> Vec<f64> {
    let n = points.max(2);
    // Ends exact; a grid point within round-off of the nominal is the nominal.
    let close = 1e-9 * (high - low).abs();
    let mut values: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64;
            let v = low * (1.0 - t) + high * t;
            if (v - nominal).abs() < close {
                nominal
            } else {
                v
            }
        })
        .collect();
    if nominal > low && nominal < high && !values.contains(&nominal) {
        values.push(nominal);
        values.sort_by(f64::total_cmp);
    }
    values
}

/// The contiguous run of quenched values that contains the nominal.
fn interval(values: &[f64], squeals: &[Option<bool>], nominal: f64) -> Option<[f64; 2]> {
    let centre = values
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - nominal).abs().total_cmp(&(b.1 - nominal).abs()))?
        .0;
    let quenched = |k: usize| squeals[k] == Some(false);
    if !quenched(centre) {
        return None;
    }
    let mut lo = centre;
    while lo > 0 && quenched(lo - 1) {
        lo -= 1;
    }
    let mut hi = centre;
    while hi + 1 < values.len() && quenched(hi + 1) {
        hi += 1;
    }
    Some([values[lo], values[hi]])
}

/// The quench margins of `designs` along each of `factors` ((input, low, high)), scanning
/// `points` values of each. The varied models are built once per value and shared by the
/// designs; the results are in (design, factor) order whatever the thread count.
pub fn quench_margins(
    model: &Model,
    designs: &[(String, DesignPoint)],
    factors: &[(FactorKind, f64, f64)],
    points: usize,
) -> Result<Vec<QuenchMargin>, SensitivityError> {
    quench_margins_interruptible(model, designs, factors, points, &Interrupt::new())
}

/// [`quench_margins`], stopping between evaluations once `interrupt` is requested: then
/// [`SensitivityError::Interrupted`], and the scans made are dropped.
pub fn quench_margins_interruptible(
    model: &Model,
    designs: &[(String, DesignPoint)],
    factors: &[(FactorKind, f64, f64)],
    points: usize,
    interrupt: &Interrupt,
) -> Result<Vec<QuenchMargin>, SensitivityError> {
    let stopped = || {
        interrupt
            .is_requested()
            .then_some(SensitivityError::Interrupted)
    };
    let mut margins = Vec::new();
    for &(kind, low, high) in factors {
        let nominal = kind.nominal(model);
        let values = scan_values(low, high, nominal, points);
        let models: Vec<Model> = values
            .par_iter()
            .map(|&value| kind.varied(model, value))
            .collect::<Result<_, _>>()?;
        let runs: Vec<(usize, usize)> = (0..designs.len())
            .flat_map(|d| (0..values.len()).map(move |v| (d, v)))
            .collect();
        let no_control: Vec<_> = models
            .par_iter()
            .map(|m| match stopped() {
                Some(e) => Err(e),
                None => Ok(m.evaluate(&DesignPoint::BASELINE)),
            })
            .collect::<Result<_, _>>()?;
        let margin = model.metrics.squeal_prominence_db;
        let squeals: Vec<Option<bool>> = runs
            .par_iter()
            .map(|&(d, v)| match stopped() {
                Some(e) => Err(e),
                None => Ok(models[v]
                    .evaluate(&designs[d].1)
                    .squeals_against(&no_control[v], margin)),
            })
            .collect::<Result<_, _>>()?;
        for (d, (label, _)) in designs.iter().enumerate() {
            let own = squeals[d * values.len()..(d + 1) * values.len()].to_vec();
            margins.push(QuenchMargin {
                design: label.clone(),
                factor: kind.key().to_string(),
                unit: kind.unit().to_string(),
                nominal,
                quenched_within: interval(&values, &own, nominal),
                values: values.clone(),
                squeals: own,
            });
        }
    }
    Ok(margins)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nominal_joins_the_grid_and_the_interval_is_the_run_around_it() {
        let values = scan_values(-0.02, 0.01, 0.0, 4);
        let expected = [-0.02, -0.01, 0.0, 0.01];
        assert_eq!(values.len(), 4);
        assert!(values
            .iter()
            .zip(expected)
            .all(|(v, e)| (v - e).abs() < 1e-15));
        assert_eq!((values[0], values[2], values[3]), (-0.02, 0.0, 0.01));
        let values = scan_values(30.0, 60.0, 45.0, 4);
        assert_eq!(values, vec![30.0, 40.0, 45.0, 50.0, 60.0]);
        let s = [
            Some(true),
            Some(false),
            Some(false),
            Some(false),
            Some(true),
        ];
        assert_eq!(interval(&values, &s, 45.0), Some([40.0, 50.0]));
        let s = [
            Some(false),
            Some(false),
            Some(true),
            Some(false),
            Some(false),
        ];
        assert_eq!(interval(&values, &s, 45.0), None);
        let s = [None, Some(false), Some(false), Some(false), Some(false)];
        assert_eq!(interval(&values, &s, 45.0), Some([40.0, 60.0]));
    }
}
