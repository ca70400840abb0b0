//! From receptance to a passive modal model (MODEL.md Sec 5, for Eqs 5-6).
//!
//! The model is a sum of mass-normalised modal oscillators at the contact,
//!
//! ```text
//! H(ω) = Σ_k r_k / (ω_k² − ω² + 2 i ζ_k ω_k ω),   r_k ≥ 0, ζ_k > 0,
//! ```
//!
//! each one `q'' + 2ζω_k q' + ω_k² q = √r_k F`, `x = √r_k q`. With r_k ≥ 0 and ζ_k > 0 the
//! mobility's real part `Re(iωH) = Σ r_k 2ζ_k ω_k ω² / |…|²` is non-negative at every
//! frequency: the model is passive and stable by construction, so it cannot pump energy into
//! the wheel and invent squeal.
//!
//! The fit runs in two stages.
//!
//! 1. Fixed poles (`nnls.rs`): log-spaced natural frequencies from below the band to just
//!    above its top, each with a few damping ratios (light for the pinned-pinned and
//!    periodic-support peaks, heavy for the pad-damped rail-on-pad resonance, overdamped for
//!    the smooth stiffness of the modes above the band), plus poles at the peaks of −Im H;
//!    the residues solve a non-negative weighted least-squares problem in relative error
//!    (weights 1/|H|, more weight in the emphasis band) with clarabel. The terms that
//!    contribute most are kept (two thirds of `max_order` when relocation follows).
//! 2. Pole relocation (`refine.rs`): Levenberg-Marquardt on all frequencies, damping ratios
//!    and residues at once, minimising the weighted complex log error `ln(H_fit/H)`
//!    (magnitude in neper and phase in radians); between passes the points still above
//!    `target_max_error_db` gain weight (Lawson 1961) and new lightly damped terms are
//!    inserted at the deepest deficits, up to `max_order`. Relocation keeps the guarantee:
//!    the parameters are `ln r_k`, `ln ω_k`, `ln ζ_k`, so r_k > 0 at every iterate, and ζ_k
//!    is projected onto `[min_damping_ratio, 2]`, ω_k onto the candidate range (at most
//!    `highest_pole_multiple` times the band top). Each term's peak mobility
//!    `r_k / (2ζ_kω_k)` is also capped at twice the target's largest mobility (over the top
//!    octave for terms above the band top): terms beyond the data would otherwise become
//!    large unphysical resonances. A result with a term inside the band whose peak
//!    `−Im H`, `r_k / (2ζ_kω_k²)`, exceeds twice the data's over the term's half-power band
//!    (every term adds to −Im H, so the fit's −Im H exceeds the data's there: a resonance
//!    the data does not have) is relocated again with that dissipation held under the cap.
//!    A stiff, nearly real receptance (a near-rigid support) needs it: its flat compliance
//!    up to the band top needs a pole far above the top, and within
//!    `highest_pole_multiple` the fit otherwise offsets the rise towards the terms above
//!    the top with lightly damped terms just below it. Such data is fitted within 1 dB only
//!    with a larger `highest_pole_multiple` (4: within 0.4 dB).
//!
//! For the case study (UIC60 on 0.6 m sleepers above a sleeper, 50 Hz-20 kHz) this gives
//! at most 0.79 dB error from 100 Hz to 20 kHz vertically (71 terms) and 0.94 dB laterally
//! (72 terms; 0.81 dB below 10 kHz), where the fixed-pole fit alone stays 3-4 dB off at the
//! narrow periodic-support peaks and antiresonances.

use nalgebra::Complex;
use serde::Serialize;

/// The fit's accuracy target, dB: the largest magnitude error above 100 Hz a fit should
/// reach (the relocation aims at [`FitSettings::target_max_error_db`], a margin under it).
/// A fit further off is reported (the run's warnings).
pub const FIT_ACCURACY_DB: f64 = 1.0;

use super::receptance::Receptance;

pub mod matrix;
mod nnls;
mod refine;
mod report;

pub use matrix::{fit_passive_matrix, MatrixFitReport, MatrixModel, MatrixTerm};
use nnls::nnls_fit;
use refine::{PoleBounds, RefineEffort};
use report::report;
pub use report::{DecadeError, DirectionFitReport};

pub use crate::problem::track::FitSettings;

/// One modal oscillator at the contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ModalTerm {
    /// Natural frequency f_k = ω_k / 2π, Hz.
    pub natural_frequency: f64,
    /// Damping ratio ζ_k, dimensionless, > 0.
    pub damping_ratio: f64,
    /// Residue r_k (inverse modal mass at the contact), 1/kg, >= 0.
    pub residue: f64,
}

/// `H(ω) = Σ_k r_k / (ω_k² − ω² + 2iζ_kω_kω)`: passive and stable by construction.
#[derive(Debug, Clone, PartialEq, Serialize, Default, serde::Deserialize)]
pub struct PassiveModel {
    /// The modal terms.
    pub terms: Vec<ModalTerm>,
}

impl PassiveModel {
    /// Receptance at `frequency_hz`, m/N.
    pub fn receptance(&self, frequency_hz: f64) -> Complex<f64> {
        let w = 2.0 * std::f64::consts::PI * frequency_hz;
        self.terms.iter().map(|t| t.residue * basis(t, w)).sum()
    }

    /// Static compliance H(0) = Σ r_k / ω_k², m/N.
    pub fn static_compliance(&self) -> f64 {
        self.terms
            .iter()
            .map(|t| t.residue / (2.0 * std::f64::consts::PI * t.natural_frequency).powi(2))
            .sum()
    }

    /// True when every term has r_k >= 0, ζ_k > 0 and f_k > 0 (then passive at every
    /// frequency).
    pub fn is_passive(&self) -> bool {
        self.terms.iter().all(|t| {
            t.residue >= 0.0
                && t.damping_ratio > 0.0
                && t.natural_frequency > 0.0
                && t.residue.is_finite()
        })
    }
}

fn basis(t: &ModalTerm, w: f64) -> Complex<f64> {
    let wk = 2.0 * std::f64::consts::PI * t.natural_frequency;
    Complex::new(1.0, 0.0) / Complex::new(wk * wk - w * w, 2.0 * t.damping_ratio * wk * w)
}

/// Largest peak mobility of one relocated term over the largest mobility |ωH| of the target.
const PEAK_MOBILITY_FACTOR: f64 = 2.0;

/// Largest |ωH| of `data` from `from_hz` up, s/kg (above the band top: over its top octave).
fn peak_mobility(data: &Receptance, from_hz: f64) -> f64 {
    data.frequencies
        .iter()
        .zip(&data.values)
        .filter(|(f, _)| **f >= from_hz)
        .map(|(f, h)| 2.0 * std::f64::consts::PI * f * h.norm())
        .fold(0.0, f64::max)
}

/// Largest damping ratio a relocated term may take (overdamped terms are still passive; the
/// cap only keeps the parameters bounded).
const MAX_DAMPING_RATIO: f64 = 2.0;

/// Errors of the fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Not enough valid points to fit.
    #[error("the receptance has {0} usable points in the band; at least 8 are needed")]
    TooFewPoints(usize),
    /// The settings are not usable.
    #[error("fit settings: {0}")]
    Settings(String),
    /// Clarabel did not solve the least-squares problem.
    #[error("the passive fit's least-squares problem was not solved (clarabel: {0})")]
    Solver(String),
}

/// Fits a passive modal model to `target` over `band_hz` (Hz).
pub fn fit_passive(
    target: &Receptance,
    band_hz: [f64; 2],
    settings: &FitSettings,
) -> Result<(PassiveModel, DirectionFitReport), FitError> {
    let data = target.restricted(band_hz[0], band_hz[1]);
    let usable = data
        .values
        .iter()
        .filter(|h| h.norm() > 0.0 && h.re.is_finite() && h.im.is_finite())
        .count();
    if usable < 8 || usable != data.values.len() {
        return Err(FitError::TooFewPoints(usable));
    }
    if settings.damping_ratios.is_empty()
        || settings
            .damping_ratios
            .iter()
            .any(|z| z.is_nan() || *z <= 0.0)
        || settings.poles_per_decade.is_nan()
        || settings.poles_per_decade <= 0.0
        || settings.min_damping_ratio.is_nan()
        || settings.min_damping_ratio <= 0.0
        || settings.min_damping_ratio >= MAX_DAMPING_RATIO
        || settings.highest_pole_multiple.is_nan()
        || settings.highest_pole_multiple < 1.0
        || settings.target_max_error_db.is_nan()
        || settings.target_max_error_db <= 0.0
    {
        return Err(FitError::Settings(
            "damping ratios and min_damping_ratio must be > 0 (min below 2), poles_per_decade > 0, \
             highest_pole_multiple >= 1 and target_max_error_db > 0"
                .into(),
        ));
    }
    let low = band_hz[0] * settings.lowest_pole_fraction;
    let high = band_hz[1] * settings.highest_pole_multiple;
    let decades = (high / low).log10();
    let count = ((decades * settings.poles_per_decade).ceil() as usize).max(2);
    let frequencies = super::receptance::log_grid(low, high, count);
    let mut candidates = Vec::with_capacity(count * settings.damping_ratios.len());
    for &f in &frequencies {
        for &z in &settings.damping_ratios {
            candidates.push(ModalTerm {
                natural_frequency: f,
                damping_ratio: z,
                residue: 0.0,
            });
        }
    }
    // Poles at the peaks of -Im H (the oscillators' spectral density), with the damping
    // ratio of the peak's half-power width, so that sharp resonances (pinned-pinned) are
    // offered a matching pole.
    for (f0, zeta) in spectral_peaks(&data) {
        for factor in [0.6, 1.0, 1.6] {
            candidates.push(ModalTerm {
                natural_frequency: f0,
                damping_ratio: (zeta * factor).clamp(1e-3, 0.9),
                residue: 0.0,
            });
        }
    }
    let top = band_hz[1].max(settings.emphasis_hz[1]);
    let weights: Vec<f64> = data
        .frequencies
        .iter()
        .zip(&data.values)
        .map(|(&f, h)| {
            let w = if f >= settings.emphasis_hz[0] && f <= top {
                1.0
            } else {
                settings.outside_weight
            };
            w / h.norm()
        })
        .collect();
    // With relocation, the fixed-pole fit leaves room for the terms relocation inserts.
    let fixed_order = if settings.relocation_passes > 0 {
        (2 * settings.max_order).div_ceil(3).max(1)
    } else {
        settings.max_order
    };
    let first = nnls_fit(&data, &weights, &candidates)?;
    let mut kept = prune(&first, &data, fixed_order);
    let mut terms = nnls_fit(&data, &weights, &kept)?;
    let mut best = weighted_error(&terms, &data, &weights);
    let mut offered = candidates.len();
    // Refinement: narrow pinned-pinned and band-edge peaks fall between the fixed poles.
    // Offer sharper, shifted poles at the worst-fitted frequencies, refit and re-prune to
    // max_order; keep the result only if the weighted error falls.
    for _ in 0..REFINEMENT_PASSES {
        let model = PassiveModel {
            terms: terms.clone(),
        };
        let mut errors: Vec<(f64, f64)> = data
            .frequencies
            .iter()
            .zip(&data.values)
            .zip(&weights)
            .map(|((&f, h), w)| ((model.receptance(f) - h).norm() * w, f))
            .collect();
        errors.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut centres: Vec<f64> = Vec::new();
        for &(_, f) in &errors {
            if centres.len() == REFINEMENT_POINTS {
                break;
            }
            if centres.iter().all(|c| (f / c).ln().abs() > 0.03) {
                centres.push(f);
            }
        }
        let mut extended = kept.clone();
        for &f0 in &centres {
            for shift in [0.98, 0.99, 1.0, 1.01, 1.02] {
                for zeta in [0.003, 0.006, 0.012, 0.025, 0.05] {
                    extended.push(ModalTerm {
                        natural_frequency: f0 * shift,
                        damping_ratio: zeta,
                        residue: 0.0,
                    });
                }
            }
        }
        offered += extended.len() - kept.len();
        let trial_kept = prune(&nnls_fit(&data, &weights, &extended)?, &data, fixed_order);
        let trial = nnls_fit(&data, &weights, &trial_kept)?;
        let error = weighted_error(&trial, &data, &weights);
        if error < best {
            best = error;
            kept = trial_kept;
            terms = trial;
        }
    }
    let emphasis: Vec<f64> = data
        .frequencies
        .iter()
        .map(|&f| {
            if f >= settings.emphasis_hz[0] && f <= top {
                1.0
            } else {
                settings.outside_weight
            }
        })
        .collect();
    let terms: Vec<ModalTerm> = terms.into_iter().filter(|t| t.residue > 0.0).collect();
    let terms = if settings.relocation_passes > 0 && !terms.is_empty() {
        let bounds = PoleBounds {
            frequency_hz: [low, high],
            damping_ratio: [settings.min_damping_ratio, MAX_DAMPING_RATIO],
            peak_mobility: [
                PEAK_MOBILITY_FACTOR * peak_mobility(&data, 0.0),
                PEAK_MOBILITY_FACTOR * peak_mobility(&data, 0.5 * band_hz[1]),
            ],
            band_top_hz: band_hz[1],
            cap_dissipation: false,
        };
        let effort = RefineEffort {
            passes: settings.relocation_passes,
            iterations: settings.relocation_iterations,
        };
        let target = settings.target_max_error_db / (20.0 / std::f64::consts::LN_10);
        let refined = refine::refine(
            &terms,
            &data,
            &emphasis,
            bounds,
            effort,
            target,
            settings.max_order,
        );
        // A relocated term that dissipates more than the data within its half-power band is
        // a resonance the data does not have (a stiff, nearly real receptance whose flat
        // compliance needs a pole far above the band gets lightly damped terms just below
        // its top): relocate again from the start with every term inside the band held
        // under the dissipation cap. A result that needs no cap is kept as it is.
        if refine::invents_resonance(&refined, &data, bounds) {
            let capped = PoleBounds {
                cap_dissipation: true,
                ..bounds
            };
            refine::refine(
                &terms,
                &data,
                &emphasis,
                capped,
                effort,
                target,
                settings.max_order,
            )
        } else {
            refined
        }
    } else {
        terms
    };
    // Relocation can drive a residue to nothing (r = e^{ln r} -> 0): drop such terms.
    let terms = negligible_dropped(terms, &data);
    let model = PassiveModel { terms };
    let report = report(&model, &data, offered);
    Ok((model, report))
}

/// `terms` without those whose largest contribution relative to |H| stays below
/// [`NEGLIGIBLE`] at every point (a change of at most ~1e-5 dB each).
fn negligible_dropped(terms: Vec<ModalTerm>, data: &Receptance) -> Vec<ModalTerm> {
    terms
        .into_iter()
        .filter(|t| {
            data.frequencies.iter().zip(&data.values).any(|(&f, h)| {
                (t.residue * basis(t, 2.0 * std::f64::consts::PI * f)).norm()
                    > NEGLIGIBLE * h.norm()
            })
        })
        .collect()
}

/// Relative contribution below which a term is dropped.
const NEGLIGIBLE: f64 = 1e-6;

/// Refinement passes of the pole set.
const REFINEMENT_PASSES: usize = 4;
/// Worst-fitted frequencies that get extra candidate poles per pass.
const REFINEMENT_POINTS: usize = 4;

/// The terms whose largest relative contribution exceeds 1e-3, at most `max_order` of them
/// (largest first), without their residues, sorted by frequency.
fn prune(terms: &[ModalTerm], data: &Receptance, max_order: usize) -> Vec<ModalTerm> {
    let mut contribution: Vec<(f64, ModalTerm)> = terms
        .iter()
        .map(|t| {
            let c = data
                .frequencies
                .iter()
                .zip(&data.values)
                .map(|(&f, h)| {
                    (t.residue * basis(t, 2.0 * std::f64::consts::PI * f)).norm() / h.norm()
                })
                .fold(0.0, f64::max);
            (c, ModalTerm { residue: 0.0, ..*t })
        })
        .filter(|(c, _)| *c > 1e-3)
        .collect();
    contribution.sort_by(|a, b| b.0.total_cmp(&a.0));
    contribution.truncate(max_order.max(1));
    let mut kept: Vec<ModalTerm> = contribution.into_iter().map(|(_, t)| t).collect();
    kept.sort_by(|a, b| a.natural_frequency.total_cmp(&b.natural_frequency));
    kept
}

/// Sum of squared weighted errors of a model.
fn weighted_error(terms: &[ModalTerm], data: &Receptance, weights: &[f64]) -> f64 {
    let model = PassiveModel {
        terms: terms.to_vec(),
    };
    data.frequencies
        .iter()
        .zip(&data.values)
        .zip(weights)
        .map(|((&f, h), w)| ((model.receptance(f) - h).norm() * w).powi(2))
        .sum()
}

/// Local maxima of -Im H with their half-power damping ratio estimate `(f2 - f1) / (2 f0)`.
fn spectral_peaks(data: &Receptance) -> Vec<(f64, f64)> {
    let g: Vec<f64> = data.values.iter().map(|h| -h.im).collect();
    let f = &data.frequencies;
    let mut peaks = Vec::new();
    for i in 1..g.len().saturating_sub(1) {
        if g[i] > g[i - 1] && g[i] >= g[i + 1] && g[i] > 0.0 {
            let half = 0.5 * g[i];
            let mut lo = i;
            while lo > 0 && g[lo] > half {
                lo -= 1;
            }
            let mut hi = i;
            while hi + 1 < g.len() && g[hi] > half {
                hi += 1;
            }
            let zeta = (f[hi] - f[lo]) / (2.0 * f[i]);
            peaks.push((f[i], zeta.max(1e-3)));
        }
    }
    peaks
}
