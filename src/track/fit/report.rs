//! How good a fit is: error per decade, largest error above 100 Hz, passivity margin.

use nalgebra::Complex;
use serde::Serialize;

use super::PassiveModel;
use crate::track::receptance::Receptance;

/// Fit error in one decade of frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct DecadeError {
    /// Lower edge, Hz.
    pub low_hz: f64,
    /// Upper edge, Hz.
    pub high_hz: f64,
    /// Largest |20 log10 |H_fit / H||, dB.
    pub max_error_db: f64,
    /// RMS of 20 log10 |H_fit / H|, dB.
    pub rms_error_db: f64,
    /// Largest relative complex error |H_fit − H| / |H|.
    pub max_relative_error: f64,
}

/// How good one direction's fit is.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct DirectionFitReport {
    /// Modal terms kept.
    pub order: usize,
    /// Candidate poles offered.
    pub candidates: usize,
    /// Error per decade over the fitted points.
    pub decades: Vec<DecadeError>,
    /// Largest magnitude error from 100 Hz (or the band's lower edge if higher) to the top,
    /// dB.
    pub max_error_db_above_100_hz: f64,
    /// Lowest Re(iωH_fit) / |ωH_fit| on the fitted grid (>= 0: passive).
    pub min_normalised_mobility_real: f64,
}

/// The report of `model` against `data` with `candidates` poles offered.
pub(super) fn report(
    model: &PassiveModel,
    data: &Receptance,
    candidates: usize,
) -> DirectionFitReport {
    let lo = data.frequencies[0];
    let hi = data.frequencies[data.frequencies.len() - 1];
    let mut decades = Vec::new();
    let mut edge = 10f64.powf(lo.log10().floor());
    while edge < hi {
        let next = edge * 10.0;
        let mut max_db: f64 = 0.0;
        let mut sum = 0.0;
        let mut count = 0;
        let mut max_rel: f64 = 0.0;
        for (&f, h) in data.frequencies.iter().zip(&data.values) {
            if f >= edge && f < next {
                let g = model.receptance(f);
                let db = 20.0 * (g.norm() / h.norm()).log10();
                max_db = max_db.max(db.abs());
                sum += db * db;
                count += 1;
                max_rel = max_rel.max((g - h).norm() / h.norm());
            }
        }
        if count > 0 {
            decades.push(DecadeError {
                low_hz: edge.max(lo),
                high_hz: next.min(hi),
                max_error_db: max_db,
                rms_error_db: (sum / count as f64).sqrt(),
                max_relative_error: max_rel,
            });
        }
        edge = next;
    }
    let mut max_above = 0.0f64;
    let mut min_mob = f64::INFINITY;
    for (&f, h) in data.frequencies.iter().zip(&data.values) {
        let g = model.receptance(f);
        if f >= 100.0 {
            max_above = max_above.max((20.0 * (g.norm() / h.norm()).log10()).abs());
        }
        let mobility = Complex::new(0.0, 2.0 * std::f64::consts::PI * f) * g;
        min_mob = min_mob.min(mobility.re / mobility.norm());
    }
    DirectionFitReport {
        order: model.terms.len(),
        candidates,
        decades,
        max_error_db_above_100_hz: max_above,
        min_normalised_mobility_real: min_mob,
    }
}
