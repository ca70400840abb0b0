//! The squeal's growth as the wheel rolls over a sleeper bay: the linearised system
//! ([`crate::sim::stability`]) with the track frozen at each of a set of contact positions,
//! against the same system with the bay-averaged receptance
//! (`[track] contact_position = "bay_average"`, [`crate::track::bay`]).
//!
//! The variation is quasi-static (the bay passes in many squeal periods) but fast against
//! the growth (many bays per growth time), so over a bay the amplitude grows by the bay
//! average of the frozen growth rates. The model instead takes the growth rate of the
//! averaged receptance; their difference is the error of the average, which
//! [`BaySqueal::averaging_error`] gives.

use rayon::prelude::*;

use super::{track_oscillators, Model, ModelError};
use crate::problem::track::TrackInput;
use crate::sim::stability::{analyse, Eigenvalue, StabilityReport};
use crate::track::bay::half_bay_rule;
use crate::track::{ContactPosition, Direction, RailFe, TrackModel};

/// The linearised system with the track of one contact position (or the bay average).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PositionStability {
    /// Contact position x/L from a sleeper (NaN for the bay average).
    pub fraction: f64,
    /// The eigenvalue of the followed wheel mode: of those with that mode's largest wheel
    /// share and at least half the motion in the wheel, the one nearest its natural
    /// frequency. `None` if there is none.
    pub squeal: Option<Eigenvalue>,
    /// The followed track mode: of the eigenvalues with most of their motion in the track
    /// (wheel share below one half) within ±[`TRACK_MODE_WINDOW`] of the frequency of the
    /// fastest-growing such eigenvalue over all positions and the average (near mid-span
    /// for the case study: the rail's 140 Hz lateral mode), the fastest-growing one; `None`
    /// if there is none.
    pub track_mode: Option<Eigenvalue>,
    /// Unstable eigenvalues, count.
    pub unstable: usize,
    /// Largest magnitude error of the lateral fit above 100 Hz, dB.
    pub lateral_fit_error_db: f64,
    /// The same for the vertical fit, dB.
    pub vertical_fit_error_db: f64,
}

/// Relative frequency window in which the track mode is followed from position to
/// position: ±15 %. Near the case study's 140 Hz rail mode a second, heavily damped
/// track-owned eigenvalue lies within 3 %, so the nearest one in frequency is not always the
/// same mode; the least stable one in the window is.
pub const TRACK_MODE_WINDOW: f64 = 0.15;

/// The followed mode's growth over the bay.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BaySqueal {
    /// Index of the followed wheel mode in the model's wheel.
    pub mode: usize,
    /// Each frozen position over the half bay x/L ∈ [0, 1/2] (the rail is symmetric about
    /// mid-span), in order.
    pub frozen: Vec<PositionStability>,
    /// Simpson weights of the positions (sum one): the bay average of a smooth function of
    /// the position.
    pub weights: Vec<f64>,
    /// The system with the bay-averaged receptance (as `"bay_average"` builds it).
    pub averaged: PositionStability,
    /// The ends of the half bay, x/L = 0 and 1/2, as `"above_sleeper"` and `"midspan"`
    /// build them (each from its own FE layout, whose receptance differs from the frozen
    /// one's at the discretisation level, about 1e-4): against the first and last of
    /// `frozen`, the scatter of the fitted growth rates.
    pub layouts: Vec<PositionStability>,
}

impl BaySqueal {
    /// Bay average of the followed mode's frozen growth rates, 1/s (`None` if the mode was
    /// not found at every position).
    pub fn mean_growth(&self) -> Option<f64> {
        self.frozen
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| p.squeal.as_ref().map(|e| e.growth_rate * w))
            .sum()
    }

    /// Bay average of the followed mode's frozen frequencies, Hz.
    pub fn mean_frequency(&self) -> Option<f64> {
        self.frozen
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| p.squeal.as_ref().map(|e| e.frequency * w))
            .sum()
    }

    /// Least and largest frozen growth rate of the followed mode, 1/s, with their positions
    /// x/L: ((min, x), (max, x)).
    pub fn growth_range(&self) -> Option<((f64, f64), (f64, f64))> {
        let rates: Vec<(f64, f64)> = self
            .frozen
            .iter()
            .filter_map(|p| p.squeal.as_ref().map(|e| (e.growth_rate, p.fraction)))
            .collect();
        let min = rates.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0))?;
        let max = rates.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0))?;
        Some((min, max))
    }

    /// Growth rate of the average minus the average of the growth rates, 1/s: the error of
    /// taking the averaged receptance for the rolling wheel.
    pub fn averaging_error(&self) -> Option<f64> {
        Some(self.averaged.squeal.as_ref()?.growth_rate - self.mean_growth()?)
    }

    /// Bay average of the followed track mode's frozen growth rates, 1/s (a position
    /// where it is stable counts at its negative rate).
    pub fn mean_track_growth(&self) -> Option<f64> {
        self.frozen
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| p.track_mode.as_ref().map(|e| e.growth_rate * w))
            .sum()
    }

    /// Least and largest frozen growth rate of the followed track mode, 1/s.
    pub fn track_growth_range(&self) -> Option<(f64, f64)> {
        let rates = self
            .frozen
            .iter()
            .map(|p| p.track_mode.as_ref().map(|e| e.growth_rate))
            .collect::<Option<Vec<f64>>>()?;
        let min = rates.iter().copied().fold(f64::INFINITY, f64::min);
        let max = rates.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Some((min, max))
    }
}

/// The baseline's stability with `track` in place of the model's track.
fn stability_with(model: &Model, track: &TrackModel) -> StabilityReport {
    let mut system = model.baseline_system();
    system.track = track_oscillators(track, 0.0);
    super::to_contact_frame(&mut system.track, model.contact.contact_angle);
    analyse(&system, &model.contact.friction)
}

/// The followed wheel mode's eigenvalue in `report`: of those with `mode`'s largest wheel
/// share and at least half the motion in the wheel, the one nearest its natural frequency.
fn squeal_eigenvalue(model: &Model, mode: usize, report: &StabilityReport) -> Option<Eigenvalue> {
    let natural = model.wheel.modes[mode].natural_frequency;
    report
        .eigenvalues
        .iter()
        .filter(|e| e.wheel_mode == Some(mode) && e.wheel_share >= 0.5)
        .min_by(|a, b| {
            (a.frequency - natural)
                .abs()
                .total_cmp(&(b.frequency - natural).abs())
        })
        .cloned()
}

/// Each position's figures, the track mode followed at the frequency of the fastest-growing
/// track-owned eigenvalue of them all.
fn summarise(
    model: &Model,
    mode: usize,
    systems: &[(f64, StabilityReport, &TrackModel)],
) -> Vec<PositionStability> {
    let track_owned = |r: &StabilityReport| {
        r.eigenvalues
            .iter()
            .filter(|e| e.wheel_share < 0.5)
            .cloned()
            .collect::<Vec<_>>()
    };
    let reference = systems
        .iter()
        .flat_map(|(_, r, _)| track_owned(r))
        .max_by(|a, b| a.growth_rate.total_cmp(&b.growth_rate))
        .map(|e| e.frequency);
    systems
        .iter()
        .map(|(fraction, report, track)| PositionStability {
            fraction: *fraction,
            squeal: squeal_eigenvalue(model, mode, report),
            track_mode: reference.and_then(|f| {
                track_owned(report)
                    .into_iter()
                    .filter(|e| (e.frequency / f - 1.0).abs() <= TRACK_MODE_WINDOW)
                    .max_by(|a, b| a.growth_rate.total_cmp(&b.growth_rate))
            }),
            unstable: report.unstable().count(),
            lateral_fit_error_db: track.report.lateral.max_error_db_above_100_hz,
            vertical_fit_error_db: track.report.vertical.max_error_db_above_100_hz,
        })
        .collect()
}

/// The followed wheel mode `mode`'s eigenvalue with the track frozen at the positions of the
/// composite Simpson rule with `intervals` intervals over the half bay (each position one
/// passive fit per direction, on the model's FE grid and fit settings), and with the
/// bay-averaged track. `None` when a direction of the track is imported (no FE to move the
/// contact in).
pub fn squeal_over_bay(
    model: &Model,
    mode: usize,
    intervals: usize,
) -> Result<Option<BaySqueal>, ModelError> {
    let input: &TrackInput = &model.loaded.problem.track;
    let base = &model.track;
    let (Some(_), Some(_)) = (&base.vertical_fe, &base.lateral_fe) else {
        return Ok(None);
    };
    let band = base.band_hz;
    let grid = base.vertical_receptance.frequencies.clone();
    let rule = half_bay_rule(intervals);
    let fractions: Vec<f64> = rule.iter().map(|r| r.0).collect();
    let weights: Vec<f64> = rule.iter().map(|r| r.1).collect();
    let vertical = RailFe::from_input(input, Direction::Vertical(input.vertical), band[1])?
        .point_receptances_at(&grid, &fractions)?;
    let lateral = RailFe::from_input(input, Direction::Lateral(input.lateral), band[1])?
        .point_receptances_at(&grid, &fractions)?;
    let built = [
        ContactPosition::BayAverage,
        ContactPosition::AboveSleeper,
        ContactPosition::Midspan,
    ]
    .par_iter()
    .map(|&position| {
        if position == input.contact_position {
            return Ok(base.clone());
        }
        let mut other = input.clone();
        other.contact_position = position;
        TrackModel::build(&other, None, band, None)
    })
    .collect::<Result<Vec<_>, _>>()?;
    let tracks = vertical
        .par_iter()
        .zip(&lateral)
        .map(|(v, l)| base.with_point_receptances(input, v.clone(), l.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    let positions = fractions.iter().copied().chain([f64::NAN, 0.0, 0.5]);
    let systems: Vec<(f64, StabilityReport, &TrackModel)> = positions
        .zip(tracks.iter().chain(&built))
        .map(|(x, t)| (x, stability_with(model, t), t))
        .collect();
    let mut all = summarise(model, mode, &systems);
    let layouts = all.split_off(fractions.len() + 1);
    let averaged = all
        .pop()
        .expect("the averaged system follows the frozen ones");
    Ok(Some(BaySqueal {
        mode,
        frozen: all,
        weights,
        averaged,
        layouts,
    }))
}
