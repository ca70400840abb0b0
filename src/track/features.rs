//! Features of a track receptance used to check it against published track data: the
//! pinned-pinned frequency, resonance peaks and the decay rate along the rail.

use super::beam::{ContactPosition, Direction, FeResponse, RailFe};
use super::receptance::{decay_rate, log_grid, Receptance};
use super::TrackError;
use crate::problem::track::TrackInput;

/// The pinned-pinned frequency from the FE, Hz: the frequency in `search_hz` where the
/// mid-span point receptance exceeds the one above a sleeper the most (at the pinned-pinned
/// resonance the rail vibrates with nodes at the sleepers; Thompson 2009, Sec 3.4).
pub fn pinned_pinned_from_fe(
    input: &TrackInput,
    direction: Direction,
    search_hz: [f64; 2],
    points: usize,
) -> Result<f64, TrackError> {
    let grid = log_grid(search_hz[0], search_hz[1], points);
    let mut fe = RailFe::from_input(input, direction, search_hz[1])?;
    fe.contact = ContactPosition::Midspan;
    let mid = fe.solve(&grid)?.point();
    fe.contact = ContactPosition::AboveSleeper;
    let above = fe.solve(&grid)?.point();
    let mut best = (0.0, f64::NEG_INFINITY);
    for ((f, m), a) in grid.iter().zip(&mid).zip(&above) {
        let ratio = m.norm() / a.norm();
        if ratio > best.1 {
            best = (*f, ratio);
        }
    }
    Ok(best.0)
}

/// Local maxima of |H| within `range_hz`: (frequency Hz, |H| m/N), highest first.
pub fn magnitude_peaks(r: &Receptance, range_hz: [f64; 2]) -> Vec<(f64, f64)> {
    let mut peaks = Vec::new();
    let v: Vec<f64> = r.values.iter().map(|h| h.norm()).collect();
    for i in 1..v.len().saturating_sub(1) {
        let f = r.frequencies[i];
        if f >= range_hz[0] && f <= range_hz[1] && v[i] > v[i - 1] && v[i] >= v[i + 1] {
            peaks.push((f, v[i]));
        }
    }
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    peaks
}

/// Decay rate along the rail at each frequency of an FE response, dB/m (EN 15461 sum over
/// the key nodes; see [`decay_rate`]).
pub fn decay_rates(fe: &FeResponse) -> Vec<f64> {
    fe.values
        .iter()
        .map(|row| decay_rate(&fe.distances, row))
        .collect()
}
