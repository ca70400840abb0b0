//! A rail stack set at its true positions along the rail: a row of `count` stacks at
//! x_k = d + k s from the contact, and the wheel passing it.
//!
//! Each stack is a grounded spring K_A and a force K_A n_p d33 V(t) on the rail (Eq 21, signs
//! in [`super::stack`]). In the rail FE ([`crate::track::transfer`]) the springs sit at
//! their nodes, so the contact's lateral receptance H_cc that the passive fit sees includes
//! them where they really are. All stacks share one voltage, so their forces are one scalar
//! drive u(t) = K_A n_p d33 V(t) with a spatial pattern (a unit force at every x_k). The rail
//! is linear, so at the contact
//!
//! ```text
//! y_c = H_cc * F_c + H_c,row * u,        H_c,row = sum_k H(x_c, x_k)
//! y_k = H_k,c * F_c + H_k,row * u,       H_k,row = sum_j H(x_k, x_j)
//! ```
//!
//! (F_c the rail's contact force). The second term at the contact is a known motion: for the
//! sine drive u = U sin(w0 t) its steady state is U Im(H_c,row(w0) e^{i w0 t}), computed
//! at exactly w0 by the FE and applied through the fitted contact receptance as the row's
//! equivalent contact force ([`RowPosition::drive`]). The simulation takes it as a prescribed rail motion at the contact
//! ([`crate::sim::DitherDrive::rail_displacement_per_volt`]), ramped in over
//! [`RAMP_PERIODS`] dither periods (a raised cosine) instead of the free transient of the
//! fitted track modes that a sudden sine excites in the at-contact model. The analysis window
//! starts long after either has gone.
//!
//! The elongation of stack k is computed after the run from the recorded contact force, in
//! the frequency domain over the analysis window (the FE transfer receptance on the fit grid;
//! below the band, including the mean shift of the creep force under dither, between it and
//! the static FE value; above the band, where the track model is not fitted, nothing), plus the steady drive term and the static offset
//! of the bias, H_k,row(0) K_A n_p d33 V_bias ([`RowPosition::stack_displacements`]).
//!
//! **Passing.** A row is run at `passing_positions` contact positions over one spacing:
//! the contact moves by delta along the rail while the sleepers and the stacks stay, each
//! position with its own lateral FE and fit. Only the lateral track changes (the stacks act
//! laterally); the vertical track is kept at the nominal contact position.

use nalgebra::Complex;
use realfft::RealFftPlanner;

use super::StackSet;
use crate::problem::actuators::PassingStatistic;
use crate::problem::track::TrackInput;
use crate::track::{
    Direction, RailFe, RailPoint, Receptance, TrackError, TrackModel, TransferMatrix,
};

/// Start-up of the row's known contact motion: a raised-cosine ramp over this many dither
/// periods (10 periods: 1 ms at 10 kHz, a few per cent of a squeal growth time).
pub const RAMP_PERIODS: f64 = 10.0;

/// One contact position of a row: the wheel at one place along it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RowPosition {
    /// Offset of the contact along the rail from its nominal position, m.
    pub contact_offset: f64,
    /// Positions of the stacks from the contact, m.
    pub stack_positions: Vec<f64>,
    /// The track with the lateral model refitted to the FE with the stack springs in place
    /// and the contact at this position (its vertical model and its FE key-node responses
    /// `lateral_fe` / `vertical_fe` are those of the nominal contact, without springs).
    pub track: TrackModel,
    /// Receptances among [contact, stack 0, .., stack count-1] on the fit grid, springs in
    /// place, m/N.
    pub transfer: TransferMatrix,
    /// The same at 0 Hz (static), m/N.
    pub static_transfer: TransferMatrix,
    fe: RailFe,
    force_per_volt: f64,
}

/// The row's drive at one frequency: the displacement per volt of AC drive at the contact
/// and at every stack, m/V (complex: response to V0 e^{i w0 t}).
#[derive(Debug, Clone, PartialEq)]
pub struct RowDrive {
    /// Dither frequency, Hz.
    pub frequency: f64,
    /// The known contact motion per volt the simulation applies, m/V:
    /// H_fit(f0) T(f0) K_A n_p d33, with T = H_c,row / H_cc the FE transmissibility of the
    /// row to the contact (see [`RowPosition::drive`]).
    pub contact: Complex<f64>,
    /// H_c,row(f0) K_A n_p d33 straight from the FE, m/V (for the record).
    pub contact_fe: Complex<f64>,
    /// H_k,row K_A n_p d33 per stack, m/V.
    pub stacks: Vec<Complex<f64>>,
}

/// A built stack row with every passing position.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct StackRow {
    /// The positions; the first is the nominal one (offset 0).
    pub positions: Vec<RowPosition>,
    /// How the positions are combined.
    pub statistic: PassingStatistic,
    /// Stacks per metre of track, 1/m (0 for a single stack).
    pub stacks_per_metre: f64,
}

fn points(stack: &StackSet, offset: f64) -> Vec<RailPoint> {
    let mut p = vec![RailPoint::free(offset)];
    p.extend(stack.positions().into_iter().map(|x| RailPoint {
        position: x,
        grounded_stiffness: stack.stiffness(),
    }));
    p
}

impl StackRow {
    /// Builds the row on the FE lateral track of `input` (fit grid and band of `base`, the
    /// track without actuators). `None` when the lateral receptance is imported (no FE to put
    /// the stacks in).
    pub fn build(
        input: &TrackInput,
        base: &TrackModel,
        stack: &StackSet,
    ) -> Result<Option<StackRow>, TrackError> {
        if base.lateral_fe.is_none() {
            return Ok(None);
        }
        let fe = RailFe::from_input(input, Direction::Lateral(input.lateral), base.band_hz[1])?;
        let grid = base.lateral_receptance_without_spring.frequencies.clone();
        let positions = stack
            .passing_offsets()
            .into_iter()
            .map(|offset| {
                let pts = points(stack, offset);
                let transfer = fe.transfer_matrix(&grid, &pts)?;
                let static_transfer = fe.transfer_matrix(&[0.0], &pts)?;
                let bare = if offset == 0.0 {
                    base.lateral_receptance_without_spring.clone()
                } else {
                    fe.transfer_matrix(&grid, &pts[..1])?.receptance(0, 0)
                };
                let track = base.with_lateral_receptance(input, transfer.receptance(0, 0), bare)?;
                Ok(RowPosition {
                    contact_offset: offset,
                    stack_positions: pts[1..].iter().map(|p| p.position - offset).collect(),
                    track,
                    transfer,
                    static_transfer,
                    fe: fe.clone(),
                    force_per_volt: stack.stiffness() * stack.free_stroke_per_volt(),
                })
            })
            .collect::<Result<Vec<_>, TrackError>>()?;
        Ok(Some(StackRow {
            positions,
            statistic: stack.passing_statistic,
            stacks_per_metre: stack.stacks_per_metre(),
        }))
    }
}

impl RowPosition {
    fn stack_indices(&self) -> Vec<usize> {
        (1..self.transfer.len()).collect()
    }

    /// Contact receptance with the springs in place, m/N.
    pub fn contact_receptance(&self) -> Receptance {
        self.transfer.receptance(0, 0)
    }

    /// H_c,row: contact displacement per unit drive u (a unit force at every stack), m/N.
    pub fn contact_per_unit_drive(&self) -> Receptance {
        self.transfer.pattern_receptance(0, &self.stack_indices())
    }

    /// The row's drive at `frequency` (Hz), from the FE at exactly that frequency (the fit
    /// grid, interpolated, if the FE solve fails there).
    ///
    /// The contact motion is applied as the row's equivalent force at the contact,
    /// T u with T = H_c,row / H_cc (exact in the FE: y_c = H_cc (F_c + T u)), through the
    /// same fitted receptance H_fit that the contact force sees: y_row = H_fit T u. The rail
    /// then responds to both with one model, and a row at the contact (T = 1) is exactly the
    /// lumped stack of the paper's case in the steady state. The FE's own H_c,row differs
    /// from it by the fit's error at f0 (`contact_fe`).
    pub fn drive(&self, frequency: f64) -> RowDrive {
        let pattern = self.stack_indices();
        let n = self.transfer.len();
        let exact = self
            .fe
            .transfer_matrix(&[frequency], &self.transfer.points)
            .ok();
        let at = |i: usize, pattern: &[usize]| match &exact {
            Some(t) => t.pattern_at(0, i, pattern),
            None => interpolate(&self.transfer.pattern_receptance(i, pattern), frequency),
        };
        let contact_fe = at(0, &pattern) * self.force_per_volt;
        let transmissibility = at(0, &pattern) / at(0, &[0]);
        let fitted = self.track.lateral.receptance(frequency);
        RowDrive {
            frequency,
            contact: fitted * transmissibility * self.force_per_volt,
            contact_fe,
            stacks: (1..n)
                .map(|i| at(i, &pattern) * self.force_per_volt)
                .collect(),
        }
    }

    /// Static displacement of every stack under the bias `bias` (V) on all stacks, m:
    /// H_k,row(0) K_A n_p d33 V_bias.
    pub fn static_offsets(&self, bias: f64) -> Vec<f64> {
        let pattern = self.stack_indices();
        (1..self.static_transfer.len())
            .map(|i| {
                self.static_transfer.pattern_at(0, i, &pattern).re * self.force_per_volt * bias
            })
            .collect()
    }

    /// Static contact displacement under the bias (V), m.
    pub fn static_contact_offset(&self, bias: f64) -> f64 {
        let pattern = self.stack_indices();
        self.static_transfer.pattern_at(0, 0, &pattern).re * self.force_per_volt * bias
    }

    /// Lateral displacement of every stack over the analysis window, m: the response to the
    /// dynamic force on the rail `rail_force` (N, +2, sampled at `sample_rate` Hz; bins up to
    /// the top of the fit band), plus the steady drive term of `drive` at amplitude `amplitude`
    /// (V) at the window's `time` (s), plus the static `offsets` (m).
    pub fn stack_displacements(
        &self,
        rail_force: &[f64],
        sample_rate: f64,
        time: &[f64],
        drive: &RowDrive,
        amplitude: f64,
        offsets: &[f64],
    ) -> Vec<Vec<f64>> {
        let n = rail_force.len();
        let stacks = self.transfer.len() - 1;
        if n < 2 {
            return Vec::new();
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(n);
        let mut input = rail_force.to_vec();
        let mut spectrum = forward.make_output_vec();
        if forward.process(&mut input, &mut spectrum).is_err() {
            return Vec::new();
        }
        let band = [
            self.transfer.frequencies[0],
            *self.transfer.frequencies.last().unwrap_or(&0.0),
        ];
        let w = std::f64::consts::TAU * drive.frequency;
        let mut bins = spectrum.clone();
        let mut out = Vec::with_capacity(stacks);
        for k in 0..stacks {
            let receptance = self.transfer.receptance(k + 1, 0);
            let h_static = self.static_transfer.at(0, k + 1, 0);
            let h_low = receptance.values.first().copied().unwrap_or(h_static);
            for (b, (x, y)) in spectrum.iter().zip(bins.iter_mut()).enumerate() {
                let f = b as f64 * sample_rate / n as f64;
                let h = if f < band[0] {
                    // Below the band (the mean shift of the creep force under dither, slow
                    // drifts): between the static FE value and the band's first point.
                    h_static + (h_low - h_static) * (f / band[0])
                } else if f <= band[1] {
                    interpolate(&receptance, f)
                } else {
                    Complex::new(0.0, 0.0)
                };
                *y = h * x / n as f64;
            }
            // realfft needs a real DC bin (and Nyquist bin, zero here).
            bins[0].im = 0.0;
            let mut series = inverse.make_output_vec();
            if inverse.process(&mut bins, &mut series).is_err() {
                return Vec::new();
            }
            let h = drive.stacks[k];
            let offset = offsets.get(k).copied().unwrap_or(0.0);
            for (y, t) in series.iter_mut().zip(time) {
                let (s, c) = (w * t).sin_cos();
                *y += amplitude * (h.re * s + h.im * c) + offset;
            }
            out.push(series);
        }
        out
    }
}

/// Linear interpolation of a receptance in log frequency (clamped at the ends).
fn interpolate(r: &Receptance, frequency: f64) -> Complex<f64> {
    let f = &r.frequencies;
    if f.is_empty() {
        return Complex::new(0.0, 0.0);
    }
    let i = f.partition_point(|&x| x < frequency);
    if i == 0 {
        return r.values[0];
    }
    if i >= f.len() {
        return r.values[f.len() - 1];
    }
    let t = (frequency.ln() - f[i - 1].ln()) / (f[i].ln() - f[i - 1].ln());
    r.values[i - 1] * (1.0 - t) + r.values[i] * t
}

/// What a run of a stack row reports beyond the common figures (the installation's view).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RowFigures {
    /// Number of stacks.
    pub count: u32,
    /// Spacing of the row, m.
    pub spacing: f64,
    /// Stacks per metre of track, 1 / spacing, 1/m (0 for a single stack).
    pub stacks_per_metre: f64,
    /// Contact offset along the rail of the run whose details the outcome carries, m.
    pub contact_offset: f64,
    /// Index (0-based, along +x) of the stack of largest |elongation| in that run.
    pub worst_stack: usize,
    /// Its position from the contact, m.
    pub worst_stack_position: f64,
    /// Its peak |elongation|, static offset included, m.
    pub worst_stack_elongation: f64,
    /// Each passing position's figures (empty when only the nominal position is run).
    pub passing: Vec<PassingFigures>,
    /// How they were combined, in words (absent without passing positions).
    pub passing_statistic: Option<String>,
    /// The combined peak SPL, dB re 20 uPa: the design's first objective when present.
    pub passing_peak_spl_db: Option<f64>,
    /// The combined total SPL, dB re 20 uPa: the second objective when present.
    pub passing_total_spl_db: Option<f64>,
}

/// One passing position's figures.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PassingFigures {
    /// Contact offset along the rail from the nominal position, m.
    pub contact_offset: f64,
    /// How the run ended, in words.
    pub state: String,
    /// Peak SPL, dB re 20 uPa (absent if the run was not physical).
    pub peak_spl_db: Option<f64>,
    /// Total SPL in the analysis band, dB re 20 uPa (absent if not physical).
    pub total_spl_db: Option<f64>,
    /// Frequency of the peak, Hz.
    pub peak_frequency_hz: Option<f64>,
    /// Peak |elongation| of the worst stack, m.
    pub worst_stack_elongation: f64,
    /// Physical and within every actuator limit.
    pub feasible: bool,
}

/// Combines levels (dB) over the passing positions: the largest (`Worst`) or the mean of
/// the levels in dB (`Mean`); NaN if any is missing.
pub fn combine_levels(statistic: PassingStatistic, levels: &[Option<f64>]) -> f64 {
    if levels.is_empty() || levels.iter().any(|l| l.is_none()) {
        return f64::NAN;
    }
    let values = levels.iter().flatten().copied();
    match statistic {
        PassingStatistic::Worst => values.fold(f64::NEG_INFINITY, f64::max),
        PassingStatistic::Mean => values.sum::<f64>() / levels.len() as f64,
    }
}

/// The statistic in words, for the report.
pub fn describe(statistic: PassingStatistic, positions: usize) -> String {
    match statistic {
        PassingStatistic::Worst => format!("worst of {positions} passing positions"),
        PassingStatistic::Mean => format!("mean level (dB) of {positions} passing positions"),
    }
}
