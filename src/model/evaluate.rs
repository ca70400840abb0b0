//! One design evaluation: the coupled system for a design, the run, the radiated pressure,
//! the acoustic metrics and the actuator limits.

use serde::{Deserialize, Serialize};

use super::coupling::{to_contact_frame, track_oscillators, wheel_oscillators};
use super::Model;
use crate::actuator::limits::{self, LimitInputs, LimitReport};
use crate::actuator::Actuator;
use crate::metrics::{AcousticMetrics, DitherBand, SpectrumAnalyzer};
use crate::sim::{
    simulate_with, ContactState, CoupledSystem, DitherDrive, DriveTone, RunState, SimOutput,
};

/// A design: which catalogue entry (none: the baseline), the AC voltage amplitude V0 (V) and
/// the dither frequency f0 (Hz) of Eq 18.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignPoint {
    /// Index into the catalogue; `None` is no control.
    pub actuator: Option<usize>,
    /// Voltage amplitude V0, V.
    pub amplitude: f64,
    /// Dither frequency f0, Hz.
    pub frequency: f64,
    /// Band width of a band-limited random drive relative to f0, dimensionless, where it is
    /// a design variable (the entry's `bandwidth_range`); `None`: the entry's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_bandwidth: Option<f64>,
}

impl DesignPoint {
    /// No control.
    pub const BASELINE: DesignPoint = DesignPoint {
        actuator: None,
        amplitude: 0.0,
        frequency: 0.0,
        relative_bandwidth: None,
    };
}

/// Figures of the steady part of a run (the analysis window).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SteadyFigures {
    /// Amplitude (half the peak-to-peak) of the wheel's lateral contact velocity, m/s.
    pub wheel_velocity_amplitude: f64,
    /// Range [min, max] of the creepage gamma_2.
    pub creepage_range: [f64; 2],
    /// Range of the lateral force F2, N.
    pub lateral_force_range: [f64; 2],
    /// Range of the normal force F3, N.
    pub normal_force_range: [f64; 2],
    /// Amplitude of the relative lateral slip velocity at the dither frequency (a lock-in
    /// at f0 over the window), m/s.
    pub dither_velocity_amplitude: f64,
}

/// Everything one design evaluation produced, compact enough to keep for every design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignOutcome {
    /// The design.
    pub design: DesignPoint,
    /// Catalogue name of the actuator, or "none".
    pub actuator: String,
    /// How the run ended.
    pub state: RunState,
    /// Acoustic metrics at the receiver (absent if the run was not physical).
    pub metrics: Option<AcousticMetrics>,
    /// Nodal diameters and circles (n, m) of the wheel mode nearest the peak frequency.
    pub peak_mode: Option<(u32, u32)>,
    /// Steady figures at the contact.
    pub steady: SteadyFigures,
    /// Actuator limits (absent for the baseline).
    pub limits: Option<LimitReport>,
    /// What the listener hears over a pass-by (`[listener]`; absent if the run was not
    /// physical).
    #[serde(default)]
    pub listener: Option<super::listen::ListenerFigures>,
    /// The two headline levels, dB, the optimiser's objectives (`[listener] headline`): the
    /// pass-by L_pAFmax and L_pAeq,Tp (default), or the fixed receiver's peak SPL and total
    /// SPL in `[radiation] weighting`. Absent if the run was not physical.
    #[serde(default)]
    pub headline: Option<[f64; 2]>,
    /// Simulated time, s.
    pub simulated_time: f64,
    /// The design at every condition of a robust design (`[robust]`); absent otherwise.
    /// The fields above are then those of the first condition (the nominal when included).
    #[serde(default)]
    pub robust: Option<RobustFigures>,
    /// A stack row's figures (stacks per metre, worst stack, passing positions); absent for
    /// other actuators. With passing positions the fields above are those of the position
    /// of highest peak SPL and `limits` that of the smallest margin.
    #[serde(default)]
    pub row: Option<crate::actuator::row::RowFigures>,
}

/// A design judged over several operating conditions (`[robust]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustFigures {
    /// How the conditions were combined ("worst case", "80 % quantile").
    pub statistic: String,
    /// The combined peak SPL, dB re 20 uPa (the optimiser's first objective).
    pub peak_spl_db: f64,
    /// The combined total SPL, dB re 20 uPa (the second objective).
    pub total_spl_db: f64,
    /// Each judged condition's figures, in problem order.
    pub conditions: Vec<ConditionFigures>,
    /// The conditions not judged, in problem order: the design was already no better than
    /// no control at the ones judged (`[robust] stop_once_no_better`), so the combined
    /// levels above are lower bounds of its worst case. Empty when every condition was
    /// judged.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_judged: Vec<String>,
}

impl RobustFigures {
    /// Number of conditions in which the design quenches the squeal
    /// ([`ConditionFigures::squeals`] is `Some(false)`).
    pub fn quenched_count(&self) -> usize {
        self.conditions
            .iter()
            .filter(|c| c.squeals == Some(false))
            .count()
    }

    /// Whether every condition was judged (the combined levels are the statistic's, not
    /// lower bounds of it).
    pub fn complete(&self) -> bool {
        self.not_judged.is_empty()
    }

    /// Number of conditions of the design problem, judged or not.
    pub fn condition_count(&self) -> usize {
        self.conditions.len() + self.not_judged.len()
    }

    /// "q of n" conditions quenched, with how many were judged when not all were.
    pub fn quenched_share(&self) -> String {
        let (q, n) = (self.quenched_count(), self.condition_count());
        if self.complete() {
            format!("{q} of {n}")
        } else {
            format!("{q} of {n} ({} judged)", self.conditions.len())
        }
    }
}

/// One condition's figures of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionFigures {
    /// Condition name from the problem file ("scenario k" for a drawn scenario).
    pub name: String,
    /// What the condition changes, in words (empty for the nominal).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub inputs: String,
    /// Whether the run still squeals against no control at this condition
    /// ([`DesignOutcome::squeals_against`]); absent if a run was not physical.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub squeals: Option<bool>,
    /// How the run ended, in words.
    pub state: String,
    /// Peak SPL, dB re 20 uPa (absent if the run was not physical).
    pub peak_spl_db: Option<f64>,
    /// Total SPL in the analysis band, dB re 20 uPa (absent if the run was not physical).
    pub total_spl_db: Option<f64>,
    /// Frequency of the peak, Hz.
    pub peak_frequency_hz: Option<f64>,
    /// Physical and within every actuator limit.
    pub feasible: bool,
}

impl DesignOutcome {
    /// The squeal's own peak at the fixed receiver, dB re 20 uPa: the peak without the
    /// dither's tone (a forced response is not squeal); absent if the run was not physical.
    pub fn squeal_peak_db(&self) -> Option<f64> {
        let m = self.metrics.as_ref()?;
        Some(
            m.dither_tone
                .as_ref()
                .map_or(m.peak_spl_db, |t| t.without_tone.peak_spl_db),
        )
    }

    /// Whether the run still squeals against no control at the same condition: a tonal
    /// peak stands out of the spectrum (the squeal detector) and the squeal's own peak has
    /// not fallen by `margin_db` (the detector's prominence margin, `[radiation]
    /// squeal_prominence_db`) below no control's. `None` if either run was not physical.
    pub fn squeals_against(&self, no_control: &DesignOutcome, margin_db: f64) -> Option<bool> {
        let m = self.metrics.as_ref()?;
        let (own, base) = (self.squeal_peak_db()?, no_control.squeal_peak_db()?);
        Some(m.squeal && own > base - margin_db)
    }

    /// Whether the run is physical, within every actuator limit and, where
    /// `[listener] max_tone_audibility_db` is set, with a tone no more audible than that.
    pub fn feasible(&self) -> bool {
        self.state.is_physical()
            && self.headline.is_some()
            && self.limits.as_ref().is_none_or(|l| l.feasible)
            && self.listener.as_ref().is_none_or(|l| l.tone_within_limit)
    }

    /// The first headline level (L_pAFmax, or the fixed receiver's peak SPL), dB.
    pub fn first_level(&self) -> Option<f64> {
        self.headline.map(|h| h[0])
    }

    /// The second headline level (L_pAeq,Tp, or the fixed receiver's total SPL), dB.
    pub fn second_level(&self) -> Option<f64> {
        self.headline.map(|h| h[1])
    }
}

fn range(values: &[f64]) -> [f64; 2] {
    values
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], &x| {
            [lo.min(x), hi.max(x)]
        })
}

/// Amplitude of the component at `frequency` of a signal sampled at `sample_rate` (a
/// single-bin DFT over the whole signal).
fn lock_in(signal: &[f64], sample_rate: f64, frequency: f64) -> f64 {
    if signal.is_empty() || frequency <= 0.0 {
        return 0.0;
    }
    let w = std::f64::consts::TAU * frequency / sample_rate;
    let (re, im) = signal
        .iter()
        .enumerate()
        .fold((0.0, 0.0), |(re, im), (k, x)| {
            let phase = w * k as f64;
            (re + x * phase.cos(), im + x * phase.sin())
        });
    2.0 * (re * re + im * im).sqrt() / signal.len() as f64
}

/// Figures of the steady part (the analysis window) of a run of `design`.
pub fn steady_figures(design: &DesignPoint, out: &SimOutput) -> SteadyFigures {
    let w = &out.window;
    let slip: Vec<f64> = w
        .rail_lateral_velocity
        .iter()
        .zip(&w.wheel_lateral_velocity)
        .map(|(r, v)| r - v)
        .collect();
    let v = range(&w.wheel_lateral_velocity);
    SteadyFigures {
        wheel_velocity_amplitude: 0.5 * (v[1] - v[0]),
        creepage_range: range(&w.creepage),
        lateral_force_range: range(&w.lateral_force),
        normal_force_range: range(&w.normal_force),
        dither_velocity_amplitude: lock_in(&slip, out.sample_rate, design.frequency),
    }
}

impl Model {
    /// The coupled system of the baseline (no actuator fitted).
    pub fn baseline_system(&self) -> CoupledSystem {
        self.system(&DesignPoint::BASELINE)
    }

    /// The coupled system of a design (a stack row at its nominal position).
    pub fn system(&self, design: &DesignPoint) -> CoupledSystem {
        self.system_at(design, 0).0
    }

    /// The coupled system of a design with a stack row's contact at passing position
    /// `position` (ignored for other actuators), and the row's drive at f0.
    pub fn system_at(
        &self,
        design: &DesignPoint,
        position: usize,
    ) -> (CoupledSystem, Option<crate::actuator::RowDrive>) {
        let op = &self.loaded.problem.operating;
        let contact = ContactState {
            normal_force: op.normal_force,
            speed: op.speed(),
            creepage: op.lateral_creepage,
            normal: self.contact.normal,
            friction_memory: self.contact.friction_memory,
            tangential_stiffness: self.contact.tangential_stiffness,
        };
        let mut row_drive = None;
        let (mut wheel, mut track, amplitude, tones) =
            match design.actuator.and_then(|i| self.actuators.get(i)) {
                Some(a) => {
                    let track = match &a.row {
                        Some(row) => {
                            let p = &row.positions[position.min(row.positions.len() - 1)];
                            row_drive = Some(p.drive(design.frequency));
                            &p.track
                        }
                        None => &a.track,
                    };
                    (
                        wheel_oscillators(&a.wheel, &a.wheel_input_per_volt),
                        track_oscillators(track, a.rail_force_per_volt_at(design.frequency)),
                        design.amplitude,
                        drive_tones(&a.actuator.drive_with(
                            design.amplitude,
                            design.frequency,
                            design.relative_bandwidth,
                        )),
                    )
                }
                None => (
                    wheel_oscillators(&self.wheel, &[]),
                    track_oscillators(&self.track, 0.0),
                    0.0,
                    None,
                ),
            };
        to_contact_frame(&mut wheel, self.contact.contact_angle);
        to_contact_frame(&mut track, self.contact.contact_angle);
        let system = CoupledSystem {
            wheel,
            track,
            contact,
            dither: DitherDrive {
                amplitude,
                frequency: design.frequency,
                rail_velocity_per_volt: 0.0,
                rail_displacement_per_volt: row_drive
                    .as_ref()
                    .map_or([0.0; 2], |d| [d.contact.re, d.contact.im]),
                rail_ramp_time: if design.frequency > 0.0 {
                    crate::actuator::row::RAMP_PERIODS / design.frequency
                } else {
                    0.0
                },
                tones,
            },
        };
        (system, row_drive)
    }

    /// Where the design's dither drives the structure, for telling its tone apart from the
    /// squeal ([`DitherBand`]); `None` without control or at zero amplitude. A sine is exact
    /// lines unless the patches turn with the wheel, which modulates their input at n Omega.
    pub fn dither_band(&self, design: &DesignPoint) -> Option<DitherBand> {
        let entry = design.actuator.and_then(|i| self.actuators.get(i))?;
        if design.amplitude <= 0.0 {
            return None;
        }
        let relative_bandwidth = entry
            .actuator
            .drive_with(
                design.amplitude,
                design.frequency,
                design.relative_bandwidth,
            )
            .relative_bandwidth();
        Some(DitherBand {
            frequency_hz: design.frequency,
            relative_bandwidth,
            exact_lines: relative_bandwidth == 0.0 && entry.patch_rotation.is_none(),
        })
    }

    /// Runs a design and returns the raw run, the pressure at the receiver over the analysis
    /// window once the sound of the whole wheel face has arrived (Pa, at the integrator's
    /// rate, from [`crate::radiation::Radiator::settled_sample`] of the window on; empty if
    /// the run was not physical) and the outcome.
    pub fn run(&self, design: &DesignPoint) -> (SimOutput, Vec<f64>, DesignOutcome) {
        let driven = self.driven(design);
        let row = driven
            .actuator
            .and_then(|i| self.actuators.get(i))
            .and_then(|a| a.row.as_ref());
        let (out, pressure, mut outcome) = match row {
            Some(row) if row.positions.len() > 1 => self.run_passing(&driven, row),
            _ => self.run_at(&driven, 0),
        };
        // The design is the search's (f0 on the problem's own wheel).
        outcome.design = *design;
        (out, pressure, outcome)
    }

    /// The design as it drives this model: a tracking drive's f0 times
    /// [`Model::tracking_factor`] (it follows a shifted wheel), any other as it is.
    pub fn driven(&self, design: &DesignPoint) -> DesignPoint {
        let tracks = design
            .actuator
            .and_then(|i| self.actuators.get(i))
            .is_some_and(|a| a.actuator.tracks_wheel());
        if tracks {
            DesignPoint {
                frequency: design.frequency * self.tracking_factor,
                ..*design
            }
        } else {
            *design
        }
    }

    /// Runs a design with a stack row's contact at passing position `position` (ignored
    /// for other actuators).
    pub fn run_at(
        &self,
        design: &DesignPoint,
        position: usize,
    ) -> (SimOutput, Vec<f64>, DesignOutcome) {
        let (system, row_drive) = self.system_at(design, position);
        let rotation = self.patch_rotation(design); // patches turning with the wheel
        let out = simulate_with(
            &system,
            &self.contact.friction,
            &self.settings,
            rotation.as_ref(),
        );
        let model = design.actuator.and_then(|i| self.actuators.get(i));
        let (wheel, radiator, far_field) = match model {
            Some(a) => (&a.wheel, &a.radiator, &a.far_field),
            None => (&self.wheel, &self.radiator, &self.far_field),
        };
        let w = &out.window;
        let steady = steady_figures(design, &out);
        let mut pressure = Vec::new();
        let mut metrics = None;
        if out.state.is_physical() && !w.is_empty() {
            if let Ok(mut p) = radiator.pressure(&out.modal_accelerations, w.len()) {
                // Only the sound of the whole face: before the settled sample the retarded
                // sum still lacks the far elements (the accelerations count as zero before
                // the window) and its start-up burst would count as sound.
                p.drain(..radiator.settled_sample().min(p.len()));
                let mut analyzer = SpectrumAnalyzer::new();
                let dither = self.dither_band(design);
                metrics = analyzer
                    .metrics_with_dither(&p, out.sample_rate, &self.metrics, dither)
                    .ok();
                pressure = p;
            }
        }
        let listener = if metrics.is_some() {
            self.listener
                .hear(far_field.as_ref(), &out, self.dither_band(design))
        } else {
            None
        };
        let headline = self.headline_of(metrics.as_ref(), listener.as_ref());
        let peak_mode = metrics.as_ref().and_then(|m| {
            wheel
                .modes
                .iter()
                .min_by(|a, b| {
                    (a.natural_frequency - m.peak_frequency_hz)
                        .abs()
                        .total_cmp(&(b.natural_frequency - m.peak_frequency_hz).abs())
                })
                .filter(|mode| {
                    (mode.natural_frequency - m.peak_frequency_hz).abs()
                        < 0.05 * mode.natural_frequency
                })
                .map(|mode| (mode.nodal_diameters, mode.nodal_circles))
        });
        let (limits, row) = match model {
            Some(a) => match (&a.row, &row_drive) {
                (Some(_), Some(drive)) => {
                    let (l, r) = self.row_limit_report(a, design, &out, &steady, position, drive);
                    (Some(l), r)
                }
                _ => (Some(self.limit_report(a, design, &out, &steady)), None),
            },
            None => (None, None),
        };
        let outcome = DesignOutcome {
            design: *design,
            actuator: model.map_or("none".to_string(), |a| a.actuator.name().to_string()),
            state: out.state.clone(),
            metrics,
            peak_mode,
            steady,
            limits,
            listener,
            headline,
            simulated_time: out.end_time,
            robust: None,
            row,
        };
        (out, pressure, outcome)
    }

    /// The headline levels of a run's figures (`[listener] headline`); `None` where the
    /// figures it needs are missing.
    pub fn headline_of(
        &self,
        metrics: Option<&AcousticMetrics>,
        listener: Option<&super::listen::ListenerFigures>,
    ) -> Option<[f64; 2]> {
        let p = &self.loaded.problem;
        if p.listener.pass_by() {
            listener.map(|l| [l.passby.l_pafmax_db, l.passby.l_paeq_tp_db])
        } else {
            metrics.map(|m| [m.peak_spl_db, m.total(p.radiation.weighting)])
        }
    }

    /// The actuator limits of a run of `design` with catalogue entry `actuator`: voltage,
    /// field, stack elongation (dynamic rail displacement plus the bias's static offset),
    /// effort and the dither slip velocity against the sliding velocity.
    pub fn limit_report(
        &self,
        actuator: &super::ActuatorModel,
        design: &DesignPoint,
        out: &SimOutput,
        steady: &SteadyFigures,
    ) -> LimitReport {
        if let (Some(row), Actuator::RailStack(_)) = (&actuator.row, &actuator.actuator) {
            let drive = row.positions[0].drive(design.frequency);
            return self
                .row_limit_report(actuator, design, out, steady, 0, &drive)
                .0;
        }
        let rail = match &actuator.actuator {
            Actuator::RailStack(_) => out.window.rail_lateral_displacement.as_slice(),
            Actuator::WheelPatches(_) => &[][..],
        };
        self.limits_of(
            actuator,
            design,
            out,
            steady,
            rail,
            actuator.static_rail_offset(),
        )
    }

    /// The limits of a run given the stack's dynamic elongation history (m, empty for
    /// patches) and its static offset (m): the drive voltage over the analysis window is
    /// rebuilt from the design.
    fn limits_of(
        &self,
        actuator: &super::ActuatorModel,
        design: &DesignPoint,
        out: &SimOutput,
        steady: &SteadyFigures,
        rail_displacement: &[f64],
        static_rail_displacement: f64,
    ) -> LimitReport {
        let drive = actuator.actuator.drive_with(
            design.amplitude,
            design.frequency,
            design.relative_bandwidth,
        );
        let voltage: Vec<f64> = out.window.time.iter().map(|&t| drive.voltage(t)).collect();
        limits::evaluate(
            &actuator.actuator,
            &drive,
            &LimitInputs {
                voltage: &voltage,
                rail_displacement,
                static_rail_displacement,
                dither_velocity_amplitude: steady.dither_velocity_amplitude,
                sliding_velocity: self.loaded.problem.operating.slip_velocity(),
            },
        )
    }

    /// Evaluates a design (the run's records are dropped, their largest buffer kept for
    /// the thread's next run).
    pub fn evaluate(&self, design: &DesignPoint) -> DesignOutcome {
        let (out, _, outcome) = self.run(design);
        crate::sim::recycle(out);
        outcome
    }
}

// Stack rows: per-stack elongation and the wheel passing the row.
impl Model {
    /// The limits of a run of a stack row at passing position `position`, with the
    /// elongation of the worst stack (computed after the run from the recorded contact
    /// force, [`crate::actuator::RowPosition::stack_displacements`]), and the row's figures.
    pub fn row_limit_report(
        &self,
        actuator: &super::ActuatorModel,
        design: &DesignPoint,
        out: &SimOutput,
        steady: &SteadyFigures,
        position: usize,
        row_drive: &crate::actuator::RowDrive,
    ) -> (LimitReport, Option<crate::actuator::row::RowFigures>) {
        use crate::contact::FrictionLaw;
        let (Actuator::RailStack(stack), Some(row)) = (&actuator.actuator, &actuator.row) else {
            return (self.limit_report(actuator, design, out, steady), None);
        };
        let p = &row.positions[position.min(row.positions.len() - 1)];
        let w = &out.window;
        let op = &self.loaded.problem.operating;
        let static_lateral =
            self.contact.friction.coefficient(op.lateral_creepage) * op.normal_force;
        // The rail carries -F2 (sim::system); its dynamic part drives the stacks.
        let rail_force: Vec<f64> = w.lateral_force.iter().map(|f| static_lateral - f).collect();
        let offsets = p.static_offsets(stack.bias);
        let series = p.stack_displacements(
            &rail_force,
            out.sample_rate,
            &w.time,
            row_drive,
            design.amplitude,
            &offsets,
        );
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, y| m.max(y.abs()));
        let worst = (0..series.len())
            .max_by(|&a, &b| peak(&series[a]).total_cmp(&peak(&series[b])))
            .unwrap_or(0);
        let (worst_series, worst_offset) = match series.get(worst) {
            Some(s) => (s.as_slice(), 0.0),
            None => (&[][..], offsets.get(worst).copied().unwrap_or(0.0)),
        };
        let report = self.limits_of(actuator, design, out, steady, worst_series, worst_offset);
        let figures = crate::actuator::row::RowFigures {
            count: stack.count,
            spacing: stack.spacing,
            stacks_per_metre: row.stacks_per_metre,
            contact_offset: p.contact_offset,
            worst_stack: worst,
            worst_stack_position: p.stack_positions.get(worst).copied().unwrap_or(0.0),
            worst_stack_elongation: report.elongation_peak.unwrap_or(0.0),
            passing: Vec::new(),
            passing_statistic: None,
            passing_peak_spl_db: None,
            passing_total_spl_db: None,
        };
        (report, Some(figures))
    }

    /// A design of a stack row run at every passing position (in parallel; collected in
    /// position order): the raw run and pressure of the position of highest peak SPL (or the
    /// first that failed), its outcome with the limits of the smallest margin, and the
    /// combined levels as the row's objectives.
    fn run_passing(
        &self,
        design: &DesignPoint,
        row: &crate::actuator::StackRow,
    ) -> (SimOutput, Vec<f64>, DesignOutcome) {
        use crate::actuator::row::{combine_levels, describe, PassingFigures};
        use rayon::prelude::*;
        let mut runs: Vec<(SimOutput, Vec<f64>, DesignOutcome)> = (0..row.positions.len())
            .into_par_iter()
            .map(|i| self.run_at(design, i))
            .collect();
        let figures: Vec<PassingFigures> = runs
            .iter()
            .zip(&row.positions)
            .map(|((_, _, o), p)| PassingFigures {
                contact_offset: p.contact_offset,
                state: o.state.describe(),
                peak_spl_db: o.first_level(),
                total_spl_db: o.second_level(),
                peak_frequency_hz: o.metrics.as_ref().map(|m| m.peak_frequency_hz),
                worst_stack_elongation: o.row.as_ref().map_or(0.0, |r| r.worst_stack_elongation),
                feasible: o.feasible(),
            })
            .collect();
        let peaks: Vec<Option<f64>> = figures.iter().map(|f| f.peak_spl_db).collect();
        let totals: Vec<Option<f64>> = figures.iter().map(|f| f.total_spl_db).collect();
        let key = |o: &DesignOutcome| {
            if o.state.is_physical() && o.headline.is_some() {
                o.first_level().unwrap_or(f64::NAN)
            } else {
                f64::INFINITY
            }
        };
        let base = (0..runs.len())
            .max_by(|&a, &b| key(&runs[a].2).total_cmp(&key(&runs[b].2)))
            .unwrap_or(0);
        let tightest = (0..runs.len())
            .min_by(|&a, &b| {
                let m = |i: usize| runs[i].2.limits.as_ref().map_or(0.0, |l| l.worst_margin);
                m(a).total_cmp(&m(b))
            })
            .unwrap_or(0);
        let limits = runs[tightest].2.limits.clone();
        let (out, pressure, mut outcome) = runs.swap_remove(base);
        outcome.limits = limits;
        if let Some(r) = outcome.row.as_mut() {
            r.passing_statistic = Some(describe(row.statistic, figures.len()));
            r.passing_peak_spl_db = Some(combine_levels(row.statistic, &peaks));
            r.passing_total_spl_db = Some(combine_levels(row.statistic, &totals));
            r.passing = figures;
        }
        (out, pressure, outcome)
    }
}

/// The tones of a band-limited random drive, as the simulation steps them; `None` for the
/// sine of Eq 18.
fn drive_tones(drive: &crate::actuator::drive::Drive) -> Option<std::sync::Arc<[DriveTone]>> {
    match drive {
        crate::actuator::drive::Drive::Sine(_) => None,
        crate::actuator::drive::Drive::Random(r) => {
            let share = 1.0 / r.frequencies.len() as f64;
            Some(
                r.frequencies
                    .iter()
                    .zip(&r.phases)
                    .map(|(&frequency, &phase)| DriveTone {
                        relative_amplitude: share,
                        frequency,
                        phase,
                    })
                    .collect(),
            )
        }
    }
}
