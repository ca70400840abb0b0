//! What a listener at the track side hears as the vehicle passes (MODEL.md Sec 8): the
//! squealing wheel's far field and the rail's line-source radiation, heard over a pass-by
//! with the ground's reflection, Doppler shift and the wheel's directivity at each instant,
//! on top of the vehicle's rolling noise.
//!
//! From the steady part of a run (the analysis window) the sources are spectra: the wheel's
//! modal accelerations, the rail's lateral velocity at the contact and its vertical velocity
//! `iω α₃₃(f) F₃(f)` from the normal force and the track's vertical receptance (one Hann
//! FFT each, calibrated so that a bin holds a tone's complex amplitude). The squeal is taken
//! as steady along the curve: the pass-by moves the microphone relative to the source, not
//! the source's strength. At each reception instant ([`PassByGeometry::instants`]):
//!
//! ```text
//! p̄²_w(f) = Σ_m |q̈_m(f)|²/2 (|C_m(f, ê_d)|² D_d⁴/R_d² + |r_g|² |C_m(f, ê_i)|² D_i⁴/R_i²)
//! p̄²_rail(f) = (1 + |r_g|²) Σ_j T_j(f, x_r) |V_j(f)|²           (j = lateral, vertical)
//! p̄²_A(t) = Σ_f A(D f) p̄²_w / ENBW + Σ_f A(f) p̄²_rail / ENBW + p̄²_A,background (t in T_p)
//! ```
//!
//! (C_m the far field per unit modal acceleration, D the Doppler factor, r_g the ground's
//! reflection coefficient at the ray's grazing angle, T_j the rail's line-source transfer;
//! the rail's vibration moves with the contact but the rail itself is at rest, so its sound
//! has no Doppler shift). The figures
//! (L_pAFmax, L_pAeq,Tp, TEL) are [`crate::metrics::passby`]'s, each source's share is kept,
//! and the dither's tone (the bins of its bands, [`DitherBand`]) is told from the rest and
//! judged for audibility at the maximum ([`crate::metrics::audibility`], ISO/PAS 20065).
//!
//! The sweep over the instants adds energies per 1/24-octave cell and mode ([`sources`]: the
//! modes' cross terms and the ground's fringes average out over the pass-by); the instant of
//! the maximum is also summed coherently, bin by bin, for the tone's level and audibility.
//! What cannot be heard is skipped: modes 50 dB below the loudest, bins holding less than
//! 1e-7 of the whole, modes 70 dB below a bin's bound (together below 0.01 dB).

mod rail;
mod sources;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::metrics::audibility::{tonal_audibility_over_thirds, Audibility};
use crate::metrics::background::BackgroundSpectrum;
use crate::metrics::background::NOMINAL_THIRDS_HZ;
use crate::metrics::passby::{passby_figures, PassByFigures};
use crate::metrics::{DitherBand, Weighting, Window, REFERENCE_PRESSURE};
use crate::problem::listener::{GroundKind, ListenerInput};
use crate::problem::Problem;
use crate::radiation::passby::{Ground, Instant, PassByGeometry};
use crate::radiation::{ModalFarField, RadiationError};
use crate::sim::SimOutput;
use crate::track::TrackModel;

use rail::{rail_tables, RailTables};
use sources::SourceSpectra;

/// The rail's axis (mid-height of the 172 mm UIC60 section) below its head, m.
const RAIL_AXIS_BELOW_HEAD: f64 = 0.086;

/// Index into [`NOMINAL_THIRDS_HZ`] of the one-third-octave band holding `f` (Hz).
fn third_index(f: f64) -> Option<usize> {
    if f <= 0.0 {
        return None;
    }
    let index = (10.0 * (f / 1000.0).log10()).round() as i64 + 16;
    (0..30).contains(&index).then_some(index as usize)
}

/// A-weighted levels of each source, dB(A) re 20 µPa (`None`: the source is silent).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SourceLevels {
    /// The wheel, everything but the dither's tone (the squeal, its harmonics, the rest).
    pub wheel_dba: Option<f64>,
    /// The wheel's share of the dither's tone (the bins of its bands).
    pub wheel_tone_dba: Option<f64>,
    /// The rail, everything but the dither's tone.
    pub rail_dba: Option<f64>,
    /// The rail's share of the dither's tone (a rail stack shakes the rail at f0).
    pub rail_tone_dba: Option<f64>,
    /// The background (the vehicle's rolling noise).
    pub background_dba: Option<f64>,
}

/// The dither tone as the listener hears it at the pass-by maximum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeardTone {
    /// Frequency of the strongest tone line at the microphone (Doppler-shifted for the
    /// wheel's share), Hz.
    pub frequency_hz: f64,
    /// Its level (the line's main lobe), unweighted, dB re 20 µPa.
    pub level_db: f64,
    /// Its audibility over the masking noise in its critical band (ISO/PAS 20065; the
    /// adjustment K_t of ISO 1996-2): `None` when no noise lies in the band.
    pub audibility: Option<Audibility>,
}

/// What the listener hears of one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ListenerFigures {
    /// The pass-by figures of everything counted: L_pAFmax, L_pAeq,Tp, TEL, SEL.
    pub passby: PassByFigures,
    /// Each source's A-weighted level at the time of L_pAFmax (not time-weighted).
    pub at_max: SourceLevels,
    /// Each source's L_pAeq,Tp.
    pub over_passby: SourceLevels,
    /// One-third-octave levels of everything at the time of L_pAFmax, (nominal Hz, dB).
    pub thirds_at_max: Vec<(f64, f64)>,
    /// The dither tone at the maximum (absent without dither or when it is silent).
    pub tone: Option<HeardTone>,
    /// The wheel's and rail's L_pAeq,Tp without the tone over the background's, dB
    /// (negative: the squeal is below the rolling noise); absent without background.
    pub squeal_over_background_db: Option<f64>,
    /// Whether the tone's audibility is within `[listener] max_tone_audibility_db` (true
    /// when no limit is set).
    pub tone_within_limit: bool,
}

/// The built listener of a problem: the pass-by, the rail's transfer, the background.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Listener {
    geometry: PassByGeometry,
    instants: Vec<Instant>,
    passby_interval: [f64; 2],
    band_hz: [f64; 2],
    window: Window,
    background: Option<BackgroundSpectrum>,
    background_ms_a: f64,
    rail: Option<Arc<RailTables>>,
    max_tone_audibility_db: Option<f64>,
}

fn ground_of(input: &ListenerInput) -> Ground {
    match input.ground {
        GroundKind::Rigid => Ground::Rigid,
        GroundKind::None => Ground::None,
        GroundKind::Porous => Ground::Porous {
            flow_resistivity: input.ground_flow_resistivity,
        },
    }
}

/// The background spectrum of `[listener.background]`.
pub fn background_of(input: &ListenerInput) -> Result<Option<BackgroundSpectrum>, RadiationError> {
    let b = &input.background;
    if b.off {
        return Ok(None);
    }
    let spectrum = if b.bands_hz.is_empty() {
        BackgroundSpectrum::case_study_default()
    } else {
        BackgroundSpectrum::new(
            b.bands_hz
                .iter()
                .copied()
                .zip(b.levels_db.iter().copied())
                .collect(),
            crate::metrics::background::BandWeighting::Z,
        )
        .map_err(|e| RadiationError::input("background spectrum", "valid bands", e))?
    };
    Ok(Some(match b.level_dba {
        Some(level) => spectrum.scaled_to_dba(level),
        None => spectrum,
    }))
}

impl Listener {
    /// Builds the listener of `problem` with the plain `track` (its FE along the rail gives
    /// the rail's vibration away from the contact; `None`: the rail is silent, whatever
    /// `[listener] rail_radiation` says) for a wheel of `rolling_radius` (m).
    pub fn build(
        problem: &Problem,
        track: Option<&TrackModel>,
        rolling_radius: f64,
    ) -> Result<Self, RadiationError> {
        let l = &problem.listener;
        let r = &problem.radiation;
        let air = crate::radiation::Air::from_input(r);
        let geometry = PassByGeometry {
            speed: problem.operating.speed(),
            air,
            receiver_lateral: r.lateral_distance - r.wheel_lateral_position,
            receiver_height: r.receiver_height - rolling_radius,
            ground_below_centre: rolling_radius + l.rail_head_above_ground,
            ground: ground_of(l),
            rail_lateral: r.lateral_distance - r.wheel_lateral_position,
            rail_height: r.receiver_height + RAIL_AXIS_BELOW_HEAD,
            span: l.span,
            time_step: l.time_step,
        };
        geometry.check()?;
        let instants = geometry.instants();
        let reception = |x: f64| {
            let d = [-x, geometry.receiver_lateral, geometry.receiver_height];
            x / geometry.speed
                + (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / air.speed_of_sound
        };
        let passby_interval = [
            reception(-l.wheel_from_front),
            reception(l.vehicle_length - l.wheel_from_front),
        ];
        let (first, last) = (
            instants.first().map_or(0.0, |i| i.time),
            instants.last().map_or(0.0, |i| i.time),
        );
        if !(passby_interval[0] > first && passby_interval[1] < last) {
            return Err(RadiationError::input(
                "[listener] span",
                "longer than the vehicle (the pass-by time must lie inside the record), m",
                l.span,
            ));
        }
        let background = background_of(l)?;
        let background_ms_a = background.as_ref().map_or(0.0, |b| {
            REFERENCE_PRESSURE.powi(2) * 10f64.powf(b.level_dba() / 10.0)
        });
        let rail = match track.filter(|_| l.rail_radiation) {
            Some(track) => Some(Arc::new(rail_tables(
                &geometry, &instants, track, r.band_hz,
            )?)),
            None => None,
        };
        Ok(Self {
            geometry,
            instants,
            passby_interval,
            band_hz: r.band_hz,
            window: problem.simulation.window.into(),
            background,
            background_ms_a,
            rail,
            max_tone_audibility_db: l.max_tone_audibility_db,
        })
    }

    /// The pass-by's reception instants.
    pub fn instants(&self) -> &[Instant] {
        &self.instants
    }

    /// The pass-by time T_p (reception times of the vehicle's front and rear abreast of the
    /// microphone), s.
    pub fn passby_interval(&self) -> [f64; 2] {
        self.passby_interval
    }

    /// The background, if any.
    pub fn background(&self) -> Option<&BackgroundSpectrum> {
        self.background.as_ref()
    }

    /// What the listener hears of a run whose wheel radiates through `far_field`, under the
    /// dither `dither` (`None`: no control). `None` if the run recorded nothing to analyse.
    pub fn hear(
        &self,
        far_field: &dyn ModalFarField,
        out: &SimOutput,
        dither: Option<DitherBand>,
    ) -> Option<ListenerFigures> {
        let n = out.window.len();
        if n < 16 || !out.state.is_physical() {
            return None;
        }
        let main_lobe = (self.window.main_lobe_bins() + 1) as f64;
        // The dither tone's bins, by source frequency, with the window's main lobe as guard.
        let is_tone = |f: f64, step: f64| {
            dither.is_some_and(|d| d.harmonic_holding(f, main_lobe * step).is_some())
        };
        let spectra = SourceSpectra::of(self, far_field, out, &is_tone)?;
        let guard = main_lobe * spectra.step;
        let count = self.instants.len();
        let mut parts = vec![[0.0f64; 4]; count];
        let mut thirds = vec![[0.0f64; 30]; count];
        for (i, instant) in self.instants.iter().enumerate() {
            spectra.sweep(self, far_field, i, instant, |f_heard, ms, rail, tone| {
                let slot = match (rail, tone) {
                    (false, false) => 0,
                    (false, true) => 1,
                    (true, false) => 2,
                    (true, true) => 3,
                };
                parts[i][slot] += ms * Weighting::A.power_gain(f_heard);
                if let Some(b) = third_index(f_heard) {
                    thirds[i][b] += ms;
                }
            });
        }
        let [t1, t2] = self.passby_interval;
        let in_passby = |t: f64| t >= t1 && t <= t2;
        let times: Vec<f64> = self.instants.iter().map(|i| i.time).collect();
        let background: Vec<f64> = times
            .iter()
            .map(|&t| {
                if in_passby(t) {
                    self.background_ms_a
                } else {
                    0.0
                }
            })
            .collect();
        let totals: Vec<f64> = parts
            .iter()
            .zip(&background)
            .map(|(p, b)| p.iter().sum::<f64>() + b)
            .collect();
        let passby = passby_figures(&times, &totals, self.passby_interval, None).ok()?;
        let at = times
            .iter()
            .position(|&t| t >= passby.time_of_max_s)
            .unwrap_or(0);
        let level = |ms: f64| (ms > 0.0).then(|| 10.0 * (ms / REFERENCE_PRESSURE.powi(2)).log10());
        let at_max = SourceLevels {
            wheel_dba: level(parts[at][0]),
            wheel_tone_dba: level(parts[at][1]),
            rail_dba: level(parts[at][2]),
            rail_tone_dba: level(parts[at][3]),
            background_dba: level(background[at]),
        };
        let mean_over_passby = |slot: Option<usize>| {
            let (sum, k) = times
                .iter()
                .enumerate()
                .filter(|(_, &t)| in_passby(t))
                .fold((0.0, 0usize), |(s, k), (i, _)| {
                    let v = match slot {
                        Some(j) => parts[i][j],
                        None => background[i],
                    };
                    (s + v, k + 1)
                });
            sum / k.max(1) as f64
        };
        let over_passby = SourceLevels {
            wheel_dba: level(mean_over_passby(Some(0))),
            wheel_tone_dba: level(mean_over_passby(Some(1))),
            rail_dba: level(mean_over_passby(Some(2))),
            rail_tone_dba: level(mean_over_passby(Some(3))),
            background_dba: level(mean_over_passby(None)),
        };
        let background_at_max = self
            .background
            .as_ref()
            .filter(|_| in_passby(times[at]))
            .map(|b| b.bands().to_vec())
            .unwrap_or_default();
        let thirds_at_max: Vec<(f64, f64)> = NOMINAL_THIRDS_HZ
            .iter()
            .enumerate()
            .filter(|(_, &f)| f >= self.band_hz[0] / 1.13 && f <= self.band_hz[1] * 1.13)
            .map(|(b, &f)| {
                let bg = background_at_max
                    .iter()
                    .find(|(g, _)| *g == f)
                    .map_or(0.0, |(_, l)| {
                        REFERENCE_PRESSURE.powi(2) * 10f64.powf(l / 10.0)
                    });
                (f, level(thirds[at][b] + bg).unwrap_or(f64::NAN))
            })
            .filter(|(_, l)| l.is_finite())
            .collect();
        let tone = dither.and_then(|_| {
            self.tone_at(
                &spectra,
                far_field,
                at,
                &|f| is_tone(f, spectra.step),
                guard,
                &background_at_max,
            )
        });
        let squeal_over_background_db = over_passby.background_dba.map(|b| {
            let squeal = mean_over_passby(Some(0)) + mean_over_passby(Some(2));
            level(squeal).unwrap_or(-200.0) - b
        });
        let tone_within_limit = match (self.max_tone_audibility_db, &tone) {
            (
                Some(limit),
                Some(HeardTone {
                    audibility: Some(a),
                    ..
                }),
            ) => a.audibility_db <= limit,
            _ => true,
        };
        Some(ListenerFigures {
            passby,
            at_max,
            over_passby,
            thirds_at_max,
            tone,
            squeal_over_background_db,
            tone_within_limit,
        })
    }

    /// The strongest tone line at instant `at`, summed coherently bin by bin, and its
    /// audibility over the rest and the background (`background`: its one-third-octave
    /// bands, empty outside T_p).
    fn tone_at(
        &self,
        spectra: &SourceSpectra,
        far_field: &dyn ModalFarField,
        at: usize,
        is_tone: &dyn Fn(f64) -> bool,
        guard: f64,
        background: &[(f64, f64)],
    ) -> Option<HeardTone> {
        let mut lines: Vec<(f64, f64, bool)> = Vec::new();
        spectra.lines(
            self,
            far_field,
            at,
            &self.instants[at],
            |heard, source, ms| {
                lines.push((heard, ms, is_tone(source)));
            },
        );
        let (peak_f, _) = lines
            .iter()
            .filter(|l| l.2)
            .map(|l| (l.0, l.1))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        // The line's main lobe: its bins within the guard (each bin holds the tone's power
        // spread over the window's noise bandwidth, already divided out).
        let in_lobe = |l: &(f64, f64, bool)| l.2 && (l.0 - peak_f).abs() <= guard;
        let tone_ms: f64 = lines.iter().filter(|l| in_lobe(l)).map(|l| l.1).sum();
        if tone_ms <= 0.0 {
            return None;
        }
        let level_db = 10.0 * (tone_ms / REFERENCE_PRESSURE.powi(2)).log10();
        let noise: Vec<(f64, f64)> = lines
            .iter()
            .filter(|l| !in_lobe(l))
            .map(|l| (l.0, l.1))
            .collect();
        let audibility =
            tonal_audibility_over_thirds(peak_f, level_db, background, &noise, spectra.step).ok();
        Some(HeardTone {
            frequency_hz: peak_f,
            level_db,
            audibility,
        })
    }
}
