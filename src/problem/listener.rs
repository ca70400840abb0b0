//! `[listener]`: what the figures of merit are. By default they are what a listener at the
//! track side hears as the vehicle passes (MODEL.md Sec 8): the squealing wheel and the rail
//! radiating to a microphone at the `[radiation]` receiver's distance and height, over a
//! pass-by, with the dither's tone and the vehicle's rolling noise (the background) counted.
//!
//! Schema only: the pass-by itself is `radiation::passby` and `model` (listen).

use serde::{Deserialize, Serialize};

use super::Validator;

/// Nominal one-third-octave mid-band frequencies from 25 Hz to 20 kHz, Hz (IEC 61260-1:2014,
/// Table E.1, base 10).
pub const NOMINAL_THIRDS_HZ: [f64; 30] = [
    25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0,
    630.0, 800.0, 1000.0, 1250.0, 1600.0, 2000.0, 2500.0, 3150.0, 4000.0, 5000.0, 6300.0, 8000.0,
    10000.0, 12500.0, 16000.0, 20000.0,
];

/// Which figures are the headline (the optimiser's objectives and the report's first
/// figures).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeadlineFigures {
    /// Pass-by L_pAFmax and L_pAeq,Tp at the microphone: wheel, rail, dither tone and
    /// background counted (default).
    #[default]
    PassBy,
    /// Peak and total SPL at the fixed `[radiation]` receiver from the wheel alone (Eq 14),
    /// with the dither tone as `[radiation] dither_tone` says: the paper's comparison.
    FixedReceiver,
}

/// How the wheel radiates to the pass-by microphone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WheelRadiation {
    /// The real, unbaffled wheel, both faces and the tread, by axisymmetric boundary
    /// elements per mode (`radiation::wheel_bem`) up to 5 kHz, the baffled face
    /// above (default; imported modal files, which carry one face only, use the baffled
    /// face throughout).
    #[default]
    Bem,
    /// The field-side face in a rigid baffle, in closed form (Eq 14's far field).
    Baffled,
}

/// The ground between the track and the microphone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroundKind {
    /// A rigid reflecting plane (default: the upper bound of the reflection).
    #[default]
    Rigid,
    /// A porous ground of `ground_flow_resistivity` (Delany–Bazley).
    Porous,
    /// No ground (free field).
    None,
}

/// The background under everything: the vehicle's own rolling noise at the microphone.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundInput {
    /// One-third-octave mid-band frequencies, Hz (IEC 61260-1 nominal values, 25 Hz – 20
    /// kHz). Empty (default): the built-in estimate for a freight wagon
    /// (`metrics::background`), scaled to `level_dba`.
    #[serde(default)]
    pub bands_hz: Vec<f64>,
    /// Unweighted level in each band, dB re 20 µPa (same length as `bands_hz`).
    #[serde(default)]
    pub levels_db: Vec<f64>,
    /// The A-weighted level the spectrum is scaled to, dB(A) re 20 µPa; absent: the given
    /// levels as they are (or the built-in estimate's own level).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_dba: Option<f64>,
    /// No background at all (the squeal and tone alone; an analysis option).
    #[serde(default)]
    pub off: bool,
}

/// The listener section of the problem file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListenerInput {
    /// The headline figures: "pass-by" (default) or "fixed-receiver".
    #[serde(default)]
    pub headline: HeadlineFigures,
    /// How the wheel radiates: "bem" (default) or "baffled".
    #[serde(default)]
    pub wheel_radiation: WheelRadiation,
    /// Whether the rail radiates (its vibration from the contact force and the stacks, a
    /// line source). Default true.
    #[serde(default = "yes")]
    pub rail_radiation: bool,
    /// The ground: "rigid" (default), "porous" or "none".
    #[serde(default)]
    pub ground: GroundKind,
    /// Flow resistivity of a porous ground, Pa s/m². Default 3e4 (ballast and coarse gravel,
    /// Attenborough et al., Predicting Outdoor Sound, 2007, Table 5.2: 1e4 – 3e4; grass
    /// 1e5 – 3e5).
    #[serde(default = "default_flow_resistivity")]
    pub ground_flow_resistivity: f64,
    /// Height of the rail head above the ground plane at the microphone, m. Default 0.5 m
    /// (rail 172 mm, pad and sleeper about 0.25 m above the ballast shoulder, which falls
    /// to the formation; an estimate).
    #[serde(default = "default_rail_head_above_ground")]
    pub rail_head_above_ground: f64,
    /// Length of the vehicle, m: its passage time T_p = length / V (ISO 3095:2013). Default
    /// 18 m (a four-axle bogie freight wagon over buffers, 14 – 20 m).
    #[serde(default = "default_vehicle_length")]
    pub vehicle_length: f64,
    /// Distance of the squealing wheel behind the vehicle's front, m. Default 2.5 m (the
    /// leading wheelset of the leading bogie: overhang plus half the bogie wheelbase).
    #[serde(default = "default_wheel_from_front")]
    pub wheel_from_front: f64,
    /// The wheel is followed from this far before the microphone to this far after, m.
    /// Default 60 m (the steady squeal's level has fallen by about 18 dB there, so the
    /// exposure misses less than 0.1 dB).
    #[serde(default = "default_span")]
    pub span: f64,
    /// Step between the pass-by's reception times, s. Default 0.04 s (a third of the time
    /// constant of time weighting F; the weighting is integrated exactly for an input linear
    /// between the instants).
    #[serde(default = "default_time_step")]
    pub time_step: f64,
    /// The background (the vehicle's rolling noise).
    #[serde(default)]
    pub background: BackgroundInput,
    /// The largest tonal audibility ΔL_ta (ISO 1996-2:2017 Annex K) of the dither tone a
    /// design may have at the pass-by maximum, dB; absent (default): no limit, the
    /// audibility is reported only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tone_audibility_db: Option<f64>,
}

fn yes() -> bool {
    true
}
fn default_flow_resistivity() -> f64 {
    3e4
}
fn default_rail_head_above_ground() -> f64 {
    0.5
}
fn default_vehicle_length() -> f64 {
    18.0
}
fn default_wheel_from_front() -> f64 {
    2.5
}
fn default_span() -> f64 {
    60.0
}
fn default_time_step() -> f64 {
    0.04
}

impl Default for ListenerInput {
    fn default() -> Self {
        Self {
            headline: HeadlineFigures::default(),
            wheel_radiation: WheelRadiation::default(),
            rail_radiation: true,
            ground: GroundKind::default(),
            ground_flow_resistivity: default_flow_resistivity(),
            rail_head_above_ground: default_rail_head_above_ground(),
            vehicle_length: default_vehicle_length(),
            wheel_from_front: default_wheel_from_front(),
            span: default_span(),
            time_step: default_time_step(),
            background: BackgroundInput::default(),
            max_tone_audibility_db: None,
        }
    }
}

/// Most pass-by instants a problem may ask for (span / (V time step) × 2): beyond it the
/// pass-by would cost more than the simulation.
pub const MAX_PASSBY_INSTANTS: f64 = 20_000.0;

impl ListenerInput {
    /// Whether the pass-by figures are the headline.
    pub fn pass_by(&self) -> bool {
        self.headline == HeadlineFigures::PassBy
    }

    pub(super) fn validate(&self, v: &mut Validator, speed: f64, band_hz: [f64; 2]) {
        v.positive(
            "ground_flow_resistivity",
            self.ground_flow_resistivity,
            "Pa s/m2",
        );
        v.non_negative("rail_head_above_ground", self.rail_head_above_ground, "m");
        v.positive("vehicle_length", self.vehicle_length, "m");
        v.non_negative("wheel_from_front", self.wheel_from_front, "m");
        if self.wheel_from_front.is_finite()
            && self.vehicle_length.is_finite()
            && self.wheel_from_front > self.vehicle_length
        {
            v.fail(
                "wheel_from_front",
                format!(
                    "a wheel on the vehicle (at most vehicle_length = {} m behind its front), m",
                    self.vehicle_length
                ),
                format!("{} m", self.wheel_from_front),
            );
        }
        v.positive("span", self.span, "m");
        v.positive("time_step", self.time_step, "s");
        if self.time_step.is_finite() && self.time_step > 0.125 {
            v.fail(
                "time_step",
                "at most 0.125 s (the time constant of time weighting F), s",
                format!("{} s", self.time_step),
            );
        }
        if speed > 0.0 && self.span > 0.0 && self.time_step > 0.0 {
            let instants = 2.0 * self.span / (speed * self.time_step);
            if instants > MAX_PASSBY_INSTANTS {
                v.fail(
                    "span",
                    format!(
                        "a pass-by of at most {MAX_PASSBY_INSTANTS:.0} instants (2 span / (V \
                         time_step)), m"
                    ),
                    format!("{} m ({instants:.0} instants)", self.span),
                );
            }
        }
        if let Some(limit) = self.max_tone_audibility_db {
            v.finite("max_tone_audibility_db", limit, "dB");
        }
        if self.span.is_finite()
            && self.vehicle_length.is_finite()
            && self.span <= self.vehicle_length
        {
            v.fail(
                "span",
                format!(
                    "longer than vehicle_length = {} m (the pass-by time must lie inside the \
                     record), m",
                    self.vehicle_length
                ),
                format!("{} m", self.span),
            );
        }
        v.section("background", |v| self.background.validate(v, band_hz));
    }
}

impl BackgroundInput {
    fn validate(&self, v: &mut Validator, band_hz: [f64; 2]) {
        if self.bands_hz.len() != self.levels_db.len() {
            v.fail(
                "levels_db",
                format!(
                    "one level per band of bands_hz ({} bands), dB",
                    self.bands_hz.len()
                ),
                format!("{} levels", self.levels_db.len()),
            );
        }
        for (i, &f) in self.bands_hz.iter().enumerate() {
            if !is_nominal_third(f) {
                v.fail(
                    "bands_hz",
                    "IEC 61260-1 nominal one-third-octave mid-band frequencies from 25 Hz to \
                     20000 Hz, each once, Hz",
                    format!("{f} (item {})", i + 1),
                );
            }
            if self.bands_hz[..i].contains(&f) {
                v.fail(
                    "bands_hz",
                    "each band once",
                    format!("{f} Hz repeated (item {})", i + 1),
                );
            }
        }
        // A band level below 1 dB is no rolling noise: it is a pressure in Pa (or a Pa²)
        // written where a level belongs.
        for (i, &l) in self.levels_db.iter().enumerate() {
            if !(l.is_finite() && (1.0..=160.0).contains(&l)) {
                v.fail(
                    "levels_db",
                    "band levels in dB re 20 uPa, 1 - 160 (a value below 1 reads as a pressure \
                     in Pa, not a level)",
                    format!("{l} (item {})", i + 1),
                );
            }
        }
        if !self.bands_hz.is_empty() && band_hz[0].is_finite() && band_hz[1].is_finite() {
            // Every band the analysis band reaches must be given: a missing band would be
            // silence under the squeal.
            let missing: Vec<f64> = NOMINAL_THIRDS_HZ
                .iter()
                .copied()
                .filter(|&f| {
                    f * 10f64.powf(0.05) > band_hz[0] && f * 10f64.powf(-0.05) < band_hz[1]
                })
                .filter(|f| !self.bands_hz.contains(f))
                .collect();
            if !missing.is_empty() {
                v.fail(
                    "bands_hz",
                    format!(
                        "every one-third-octave band the analysis band [{}, {}] Hz reaches, Hz",
                        band_hz[0], band_hz[1]
                    ),
                    format!("no level for {missing:?}"),
                );
            }
        }
        if let Some(l) = self.level_dba {
            if !(l.is_finite() && (1.0..=160.0).contains(&l)) {
                v.fail(
                    "level_dba",
                    "a level in dB(A) re 20 uPa, 1 - 160 (not a pressure in Pa)",
                    l,
                );
            }
        }
    }
}

/// Whether `f` (Hz) is a nominal one-third-octave mid-band frequency of
/// [`NOMINAL_THIRDS_HZ`].
pub fn is_nominal_third(f: f64) -> bool {
    NOMINAL_THIRDS_HZ.contains(&f)
}
