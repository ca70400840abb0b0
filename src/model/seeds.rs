//! Where the dither frequency has its narrow valleys: the seed frequencies of the global
//! start.
//!
//! A lightly damped mode of the coupled system (wheel and track through the contact,
//! linearised about the curving state, [`crate::sim::stability`]) responds to a dither at
//! its frequency over a band of only 2 |sigma| / (2 pi) Hz (0.4 Hz for sigma = -1.1 1/s, the
//! case study's (2,1) mode at 1.7 kHz), far narrower than a space-filling design's spacing.
//! The coupled modes, not the free wheel's, are the ones to aim at: the contact moves a mode
//! with a large share at the contact by a few hertz (the patched wheel's (4,0), free at
//! 1793.37 Hz, is at 1791.53 Hz coupled), more than the valley is wide.
//!
//! **Which modes.** Those the contact takes part in (a wheel mode whose lateral shape at the
//! contact is at least [`CONTACT_SHARE`] of the largest, or a track term: every track term
//! is at the contact), least stable first: the modes the falling friction has made unstable,
//! then the most lightly damped. That order is the valleys' narrowness, the thing a
//! space-filling design misses.
//!
//! **Turning patches.** A patch set turning with the wheel drives a mode of order n at
//! f0 ± n Omega / (2 pi) ([`crate::actuator::rotation`]), so its valleys sit that far from
//! the coupled frequencies: the seeds are f_e - n Omega / (2 pi) and f_e + n Omega / (2 pi),
//! n the order whose driven modes move the contact most (the sum over them of |input per
//! volt| times |lateral shape at the contact|). In the case study that is n = 2, and the
//! patches quench the squeal at f0 = 1783 Hz = 1791.53 - 2 x 4.32 Hz (12.5 dB at 61.1 V),
//! partly at 1782 and 1784 Hz and not at all at 1780 or 1786 Hz.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use super::{DesignPoint, Model};

/// Share of the largest lateral shape at the contact below which a wheel mode does not take
/// part in the contact (a sin partner has none; a mode with a nodal line near the contact
/// has a few per cent).
pub const CONTACT_SHARE: f64 = 1e-2;

/// Seed frequencies closer than this are one seed, Hz (the valleys are 0.4 Hz and wider).
const DISTINCT_HZ: f64 = 0.25;

/// Up to `count` dither frequencies in `band` (Hz) where catalogue entry `entry` meets a
/// narrow valley of the coupled system, narrowest first (module doc). Empty if the entry
/// does not exist.
pub fn resonance_frequencies(
    model: &Model,
    entry: usize,
    band: [f64; 2],
    count: usize,
) -> Vec<f64> {
    if entry >= model.actuators.len() || count == 0 {
        return Vec::new();
    }
    let design = DesignPoint {
        actuator: Some(entry),
        amplitude: 1.0,
        frequency: 0.5 * (band[0] + band[1]),
        relative_bandwidth: None,
    };
    let system = model.system(&design);
    let report = crate::sim::stability::analyse(&system, &model.contact.friction);
    let largest = system
        .wheel
        .iter()
        .map(|o| o.lateral.abs())
        .fold(0.0, f64::max);
    let at_contact = |share: f64, mode: Option<usize>| {
        share < 0.5
            || mode
                .and_then(|k| system.wheel.get(k))
                .is_some_and(|o| o.lateral.abs() >= CONTACT_SHARE * largest)
    };
    let offsets = match model.patch_rotation(&design) {
        Some(rotation) => {
            let mut by_order: BTreeMap<u32, f64> = BTreeMap::new();
            for input in &rotation.inputs {
                let lateral = system
                    .wheel
                    .get(input.mode)
                    .map_or(0.0, |o| o.lateral.abs());
                *by_order.entry(input.nodal_diameters).or_default() +=
                    input.cos.hypot(input.sin) * lateral;
            }
            let order = by_order
                .iter()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map_or(0, |(&n, _)| n);
            let shift = f64::from(order) * rotation.angular_speed / TAU;
            vec![-shift, shift]
        }
        None => vec![0.0],
    };
    // Least stable first; `analyse` sorts by growth rate already, ties keep its order.
    let mut seeds: Vec<f64> = Vec::with_capacity(count);
    for e in &report.eigenvalues {
        if !at_contact(e.wheel_share, e.wheel_mode) {
            continue;
        }
        for offset in &offsets {
            let f = e.frequency + offset;
            let fresh = seeds.iter().all(|s| (s - f).abs() > DISTINCT_HZ);
            if (band[0]..=band[1]).contains(&f) && fresh && seeds.len() < count {
                seeds.push(f);
            }
        }
        if seeds.len() >= count {
            break;
        }
    }
    seeds
}
