//! Model assembly: the problem's sections turned into built components (wheel modes, track
//! state space, contact, actuators, radiator) and the coupled systems the integrator runs.
//!
//! ```text
//! LoadedProblem ─► Model::build ─► { WheelModel, TrackModel, Contact, Actuator, Radiator }
//!                                   └► CoupledSystem per design ─► sim::simulate ─► evaluate
//! ```
//!
//! A piezo stack changes the track (it adds a grounded spring K_A at the contact, Eq 21; a
//! stack or a row of stacks away from the contact is put in the rail FE at its positions and
//! run at its passing positions, [`crate::actuator::row`]), and
//! a patch set changes the wheel (its mass, reconstructed by the built-in solver as the paper
//! asks after Eq 15, and the sin(n theta) partners its patches excite), so each
//! catalogue entry carries its own built body.

pub mod bay;
mod cache;
mod coupling;
mod design_problem;
mod evaluate;
pub mod listen;
mod reuse;
mod seeds;
mod vary;

pub use cache::{cache_key, BuildCache, CacheOutcome, CACHE_DIR_VARIABLE, KEPT_ENTRIES};
pub use coupling::{to_contact_frame, track_oscillators, wheel_oscillators};
pub use design_problem::{DesignProblem, CONSTRAINTS, SEED_AMPLITUDE_FRACTIONS, SEED_FREQUENCIES};
pub use evaluate::{
    steady_figures, ConditionFigures, DesignOutcome, DesignPoint, RobustFigures, SteadyFigures,
};
use reuse::BuildKeys;
pub use seeds::{resonance_frequencies, CONTACT_SHARE};
pub use vary::Variation;

use crate::actuator::{Actuator, ActuatorError};
use crate::contact::{Contact, ContactError};
use crate::metrics::MetricsSettings;
use crate::problem::{LoadedProblem, ProblemError};
use std::sync::Arc;

use crate::radiation::{BaffledFarField, ModeFace, RadiationError, Radiator, WheelFarField};
use crate::sim::stability::StabilityReport;
use crate::sim::SimSettings;
use crate::track::{TrackError, TrackModel};
use crate::wheel::{WheelError, WheelModel};

/// Errors of model assembly: a component that cannot be built from valid input.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A data file referenced by the problem is missing or malformed.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// The wheel model.
    #[error("wheel: {0}")]
    Wheel(#[from] WheelError),
    /// The track model.
    #[error("track: {0}")]
    Track(#[from] TrackError),
    /// The contact.
    #[error("contact: {0}")]
    Contact(#[from] ContactError),
    /// An actuator.
    #[error("actuator: {0}")]
    Actuator(#[from] ActuatorError),
    /// The radiator.
    #[error("radiation: {0}")]
    Radiation(#[from] RadiationError),
}

/// One catalogue entry with the bodies it modifies.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct ActuatorModel {
    /// The built actuator.
    pub actuator: Actuator,
    /// The wheel with the patches' mass (patch sets), else the plain wheel.
    pub wheel: WheelModel,
    /// The track with the stack's spring (stack sets), else the plain track.
    pub track: TrackModel,
    /// The radiator for this wheel's modes.
    pub radiator: Radiator,
    /// The far field of this wheel's modes (the pass-by's wheel source).
    pub far_field: Arc<WheelFarField>,
    /// Generalised force per volt on each wheel mode (patches, Eq 16), 1/sqrt(kg) N/V.
    pub wheel_input_per_volt: Vec<f64>,
    /// Lateral force on the rail per volt of AC drive applied at the contact through the
    /// track oscillators (a stack lumped at the contact: K_A n_p d33, Eq 21), N/V; 0 for a
    /// stack row in the FE (its drive is `row`'s known contact motion).
    pub rail_force_per_volt: f64,
    /// The rotating patch inputs (patch sets with `[simulation] patch_rotation`);
    /// `None`: inputs frozen at `wheel_input_per_volt`.
    pub patch_rotation: Option<crate::actuator::PatchRotation>,
    /// A stack set in the rail FE at its true positions, with its passing positions; `None`
    /// for patches and for a stack lumped at the contact.
    pub row: Option<crate::actuator::StackRow>,
}

impl ActuatorModel {
    /// Lateral force on the rail per volt of AC drive at f0 (Hz), N/V:
    /// [`ActuatorModel::rail_force_per_volt`] times the stack rod's |G(f0)|.
    pub fn rail_force_per_volt_at(&self, frequency_hz: f64) -> f64 {
        match &self.actuator {
            Actuator::RailStack(stack) => self.rail_force_per_volt * stack.drive_gain(frequency_hz),
            Actuator::WheelPatches(_) => self.rail_force_per_volt,
        }
    }

    /// Static lateral rail displacement under the drive's bias, m: the stack's bias pushes
    /// the rail against the track's static stiffness (Eq 21); zero for wheel patches. The
    /// elongation limit is checked on the dynamic displacement plus this offset.
    pub fn static_rail_offset(&self) -> f64 {
        match &self.actuator {
            Actuator::RailStack(stack) => match &self.row {
                // The largest static offset over the stacks at the nominal position.
                Some(row) => row.positions[0]
                    .static_offsets(stack.bias)
                    .into_iter()
                    .fold(0.0, |m: f64, y| if y.abs() > m.abs() { y } else { m }),
                // The fitted lateral model already holds the stack's spring: the rail alone
                // is its static stiffness less K_A (passing the whole of it counted K_A twice).
                None => stack.static_rail_displacement(
                    1.0 / self.track.lateral.static_compliance() - stack.stiffness(),
                ),
            },
            Actuator::WheelPatches(_) => 0.0,
        }
    }
}

/// The assembled model of a problem.
#[derive(Debug, Clone)]
pub struct Model {
    /// The problem it was built from.
    pub loaded: LoadedProblem,
    /// The wheel without actuators.
    pub wheel: WheelModel,
    /// The track without actuators.
    pub track: TrackModel,
    /// The contact at the operating point.
    pub contact: Contact,
    /// The radiator of the plain wheel.
    pub radiator: Radiator,
    /// The far field of the plain wheel's modes.
    pub far_field: Arc<WheelFarField>,
    /// The pass-by listener (`[listener]`).
    pub listener: listen::Listener,
    /// The catalogue, in file order.
    pub actuators: Vec<ActuatorModel>,
    /// Integrator settings from `[simulation]`.
    pub settings: SimSettings,
    /// Acoustic metrics settings from `[radiation]`.
    pub metrics: MetricsSettings,
    /// Factor a tracking drive's frequency is multiplied by on this model against the
    /// design variable f0: (1 + wheel_frequency_shift) (1 + tracking_error) of a scenario
    /// ([`Variation`]), 1 for the problem's own wheel.
    pub tracking_factor: f64,
    /// What each component was built from, for [`Model::build_reusing`].
    keys: BuildKeys,
}

impl Model {
    /// Builds every component of a loaded problem.
    pub fn build(loaded: &LoadedProblem) -> Result<Model, ModelError> {
        Self::build_beside(loaded, None)
    }

    /// Builds a loaded problem that differs from `base`'s in some inputs: the components
    /// whose inputs are the same (wheel modes, track fits, radiators, the catalogue's
    /// bodies; `src/model/reuse.rs`) are taken from `base`, the others built. The result
    /// is the model [`Model::build`] gives, at the cost of what changed.
    pub fn build_reusing(loaded: &LoadedProblem, base: &Model) -> Result<Model, ModelError> {
        Self::build_beside(loaded, Some(base))
    }

    fn build_beside(loaded: &LoadedProblem, base: Option<&Model>) -> Result<Model, ModelError> {
        let p = &loaded.problem;
        let band_top = p.highest_frequency();
        let files = loaded.data_files()?;
        let (modal_text, imported) = (files.modal_text, files.receptance);
        let settings = sim_settings(loaded);
        let catalogue = crate::actuator::build_catalogue(&p.actuators)?;
        let keys = BuildKeys::of(loaded, settings.sample_rate, &catalogue)?;
        // The component of `base` built from the same inputs, if any.
        let reusable = |key: fn(&BuildKeys) -> Option<reuse::BuildKey>| {
            base.filter(|b| reuse::same(key(&keys), key(&b.keys)))
        };
        // The wheel's finite elements and the track's fit are independent: side by side (the
        // fit runs on one thread while the wheel's harmonics take the others).
        let band = crate::track::fit_band(p);
        let (wheel, track) = rayon::join(
            || match reusable(|k| k.wheel) {
                Some(b) => Ok(b.wheel.clone()),
                None => build_wheel(loaded, modal_text.as_deref(), band_top, &[]),
            },
            || match reusable(|k| k.track) {
                Some(b) => Ok(b.track.clone()),
                None => TrackModel::build(&p.track, imported.as_ref(), band, None),
            },
        );
        let (wheel, track) = (wheel?, track?);
        let contact = Contact::build(
            &p.contact,
            p.operating.normal_force,
            p.operating.speed(),
            p.wheel.rolling_radius,
        )?;
        let (radiator, (far_field, listener)) = rayon::join(
            || match reusable(|k| k.radiator) {
                Some(b) => Ok(b.radiator.clone()),
                None => radiator_for(loaded, &wheel, settings.sample_rate),
            },
            || {
                rayon::join(
                    || match reusable(|k| k.far_field) {
                        Some(b) => Ok(Arc::clone(&b.far_field)),
                        None => far_field_for(loaded, &wheel),
                    },
                    || listen::Listener::build(p, Some(&track), wheel.rolling_radius),
                )
            },
        );
        let (radiator, far_field, listener) = (radiator?, far_field?, listener?);
        let mut actuators = Vec::new();
        let mut patched = PatchedBodies::default();
        for (actuator, key) in catalogue.into_iter().zip(&keys.actuators) {
            let same = base.and_then(|b| {
                b.keys
                    .actuators
                    .iter()
                    .position(|theirs| reuse::same(*key, *theirs))
                    .map(|j| {
                        let mut built = b.actuators[j].clone();
                        // A patch set's bodies are the wheel's; it runs on this track.
                        if let Actuator::WheelPatches(_) = built.actuator {
                            built.track = track.clone();
                        }
                        built
                    })
            });
            actuators.push(match same {
                Some(built) => built,
                None => build_actuator(
                    loaded,
                    actuator,
                    &wheel,
                    &far_field,
                    &track,
                    modal_text.as_deref(),
                    imported.as_ref(),
                    settings.sample_rate,
                    &mut patched,
                )?,
            });
        }
        Ok(Model {
            loaded: loaded.clone(),
            wheel,
            track,
            contact,
            radiator,
            far_field,
            listener,
            actuators,
            settings,
            metrics: MetricsSettings::from_input(&p.radiation, p.simulation.window),
            tracking_factor: 1.0,
            keys,
        })
    }

    /// The catalogue entry of a name.
    pub fn actuator(&self, name: &str) -> Option<(usize, &ActuatorModel)> {
        self.actuators
            .iter()
            .enumerate()
            .find(|(_, a)| a.actuator.name() == name)
    }

    /// The rotating patch inputs of a design (none for the baseline, stacks and frozen
    /// patches), at the problem's wheel speed Omega = V / r0.
    pub fn patch_rotation(&self, design: &DesignPoint) -> Option<crate::actuator::PatchRotation> {
        let a = design.actuator.and_then(|i| self.actuators.get(i))?;
        let p = &self.loaded.problem;
        let omega =
            crate::actuator::patch::angular_speed(p.operating.speed(), p.wheel.rolling_radius);
        a.patch_rotation
            .as_ref()
            .map(|r| crate::actuator::PatchRotation {
                angular_speed: omega,
                inputs: r.inputs.clone(),
            })
    }

    /// Linear stability of the baseline (no control).
    pub fn stability(&self) -> StabilityReport {
        let system = self.baseline_system();
        crate::sim::stability::analyse(&system, &self.contact.friction)
    }
}

/// The wheel model; a malformed modal file is reported as bad input at its line and column.
fn build_wheel(
    loaded: &LoadedProblem,
    modal_text: Option<&str>,
    band_top_hz: f64,
    added_face_mass: &[crate::wheel::AddedMass],
) -> Result<WheelModel, ModelError> {
    WheelModel::from_input(
        &loaded.problem.wheel,
        modal_text,
        band_top_hz,
        added_face_mass,
    )
    .map_err(|e| match e {
        WheelError::File(file) => ModelError::Problem(file.locate(loaded)),
        other => ModelError::Wheel(other),
    })
    .and_then(|wheel| {
        if wheel.modes.is_empty() {
            let lowest = loaded.problem.wheel.lowest_nodal_diameters;
            let violation = crate::problem::no_mode_in_band(lowest, band_top_hz);
            Err(ModelError::Problem(loaded.invalid(violation)))
        } else {
            Ok(wheel)
        }
    })
}

/// Integrator settings from the problem's `[simulation]` and seed.
pub fn sim_settings(loaded: &LoadedProblem) -> SimSettings {
    use crate::problem::simulation::Disturbance;
    let s = &loaded.problem.simulation;
    let (initial_impulse, random_force) = match s.disturbance {
        Disturbance::Impulse { lateral_impulse } => (lateral_impulse, None),
        Disturbance::Random {
            rms_force,
            duration,
        } => (0.0, Some((rms_force, duration))),
    };
    SimSettings {
        sample_rate: s.sample_rate_hz,
        duration: s.duration,
        analysis_window: s.analysis_window,
        initial_impulse,
        random_force,
        seed: loaded.problem.seed,
        steady_cycles: s.steady_cycles,
        steady_tolerance: s.steady_tolerance,
        ..SimSettings::default()
    }
}

fn radiator_for(
    loaded: &LoadedProblem,
    wheel: &WheelModel,
    sample_rate: f64,
) -> Result<Radiator, RadiationError> {
    let p = &loaded.problem;
    let faces: Vec<ModeFace> = wheel.modes.iter().map(mode_face).collect();
    // sin(n theta) partners radiate with their own angular shape.
    let members: Vec<_> = wheel.modes.iter().map(|m| m.member).collect();
    Radiator::from_input(
        &p.radiation,
        &faces,
        &members,
        [wheel.face_inner_radius, wheel.face_outer_radius],
        wheel.rolling_radius,
        sample_rate,
    )
}

/// The far field of a wheel's modes for the pass-by (`[listener] wheel_radiation`): the
/// unbaffled wheel by boundary elements where the wheel has its FE boundary, the baffled
/// face in closed form otherwise and above the boundary elements' top frequency.
fn far_field_for(
    loaded: &LoadedProblem,
    wheel: &WheelModel,
) -> Result<Arc<WheelFarField>, RadiationError> {
    let p = &loaded.problem;
    let faces: Vec<ModeFace> = wheel.modes.iter().map(mode_face).collect();
    let members: Vec<_> = wheel.modes.iter().map(|m| m.member).collect();
    let baffled = BaffledFarField::new(
        &faces,
        &members,
        wheel.face_inner_radius,
        wheel.face_outer_radius,
        &crate::radiation::Air::from_input(&p.radiation),
        p.radiation.band_hz[1],
    )?;
    match (&wheel.boundary, p.listener.wheel_radiation) {
        (Some(boundary), crate::problem::listener::WheelRadiation::Bem) => Ok(Arc::new(
            WheelFarField::Bem(crate::radiation::wheel_bem::WheelBemFarField::new(
                boundary,
                &wheel.modes,
                &crate::radiation::Air::from_input(&p.radiation),
                &crate::radiation::wheel_bem::WheelBemSettings::default(),
                baffled,
            )?),
        )),
        _ => Ok(Arc::new(WheelFarField::Baffled(baffled))),
    }
}

fn mode_face(m: &crate::wheel::WheelMode) -> ModeFace {
    ModeFace {
        nodal_diameters: m.nodal_diameters,
        radii: m.face.radii.clone(),
        axial: m.face.axial.clone(),
    }
}

/// The wheels already built for patch sets, so that entries with the same patches (one
/// set driven in different ways) share one FE solution and one far field.
#[derive(Default)]
struct PatchedBodies {
    /// (added mass, the wheel solved with it).
    wheels: Vec<(crate::wheel::AddedMass, WheelModel)>,
    /// (patched wheel with its partners, its radiator, its far field).
    radiating: Vec<(WheelModel, Radiator, Arc<WheelFarField>)>,
}

/// One catalogue entry with its bodies; `far_field` is the plain wheel's (a stack leaves the
/// wheel as it is).
#[allow(clippy::too_many_arguments)]
fn build_actuator(
    loaded: &LoadedProblem,
    actuator: Actuator,
    wheel: &WheelModel,
    far_field: &Arc<WheelFarField>,
    track: &TrackModel,
    modal_text: Option<&str>,
    imported: Option<&crate::problem::receptance_file::ImportedReceptance>,
    sample_rate: f64,
    built: &mut PatchedBodies,
) -> Result<ActuatorModel, ModelError> {
    let p = &loaded.problem;
    match &actuator {
        Actuator::WheelPatches(set) => {
            let added = set.added_mass();
            let mass = crate::wheel::AddedMass {
                mass: added.mass,
                inner_radius: added.inner_radius,
                outer_radius: added.outer_radius,
            };
            let wheel = match built.wheels.iter().find(|(m, _)| *m == mass) {
                Some((_, w)) => w.clone(),
                None => {
                    let w = build_wheel(loaded, modal_text, p.highest_frequency(), &[mass])?;
                    built.wheels.push((mass, w.clone()));
                    w
                }
            };
            // Excited sin partners and rotating inputs (src/actuator/rotation.rs).
            let omega =
                crate::actuator::patch::angular_speed(p.operating.speed(), p.wheel.rolling_radius);
            let patched = crate::actuator::PatchedWheel::new(
                set,
                &wheel,
                p.simulation.patch_rotation.then_some(omega),
            );
            let (radiator, far_field) =
                match built.radiating.iter().find(|(w, _, _)| *w == patched.wheel) {
                    Some((_, r, f)) => (r.clone(), Arc::clone(f)),
                    None => {
                        let (r, f) = rayon::join(
                            || radiator_for(loaded, &patched.wheel, sample_rate),
                            || far_field_for(loaded, &patched.wheel),
                        );
                        let (r, f) = (r?, f?);
                        built
                            .radiating
                            .push((patched.wheel.clone(), r.clone(), Arc::clone(&f)));
                        (r, f)
                    }
                };
            Ok(ActuatorModel {
                actuator: actuator.clone(),
                wheel: patched.wheel,
                track: track.clone(),
                radiator,
                far_field,
                wheel_input_per_volt: patched.input_per_volt,
                rail_force_per_volt: 0.0,
                patch_rotation: patched.rotation,
                row: None,
            })
        }
        // Stack rows: the stacks in the FE at their positions.
        // A stack at the contact (the paper's case) stays the lumped spring and force below.
        Actuator::RailStack(stack) if !stack.at_contact() => {
            let row =
                crate::actuator::StackRow::build(&p.track, track, stack)?.ok_or_else(|| {
                    ModelError::Actuator(ActuatorError::Inconsistent {
                        name: stack.name.clone(),
                        reason: "stacks away from the contact need the FE lateral track \
                             (the lateral receptance is imported)"
                            .into(),
                    })
                })?;
            Ok(row_actuator(
                actuator.clone(),
                row,
                wheel,
                radiator_for(loaded, wheel, sample_rate)?,
                Arc::clone(far_field),
            ))
        }
        Actuator::RailStack(stack) => {
            let track = match &stack.rod {
                // The rod's dynamic stiffness at the contact, its resonances and its mass
                // included, on the plain track's receptance (FE or imported).
                Some(rod) => {
                    let bare = &track.lateral_receptance_without_spring;
                    let loaded = bare.with_grounded_impedance(|f| rod.head_dynamic_stiffness(f));
                    track.with_lateral_receptance(&p.track, loaded, bare.clone())?
                }
                None => TrackModel::build(
                    &p.track,
                    imported,
                    crate::track::fit_band(p),
                    Some(stack.lateral_spring_at_contact()),
                )?,
            };
            Ok(ActuatorModel {
                actuator: actuator.clone(),
                wheel: wheel.clone(),
                track,
                radiator: radiator_for(loaded, wheel, sample_rate)?,
                far_field: Arc::clone(far_field),
                wheel_input_per_volt: vec![0.0; wheel.modes.len()],
                rail_force_per_volt: stack.stiffness() * stack.free_stroke_per_volt(),
                patch_rotation: None,
                row: None,
            })
        }
    }
}

/// The catalogue entry of a stack row built in the rail FE (its nominal position's track is
/// the entry's track). Public so that a study can put a row at the contact on this path too.
pub fn row_actuator(
    actuator: Actuator,
    row: crate::actuator::StackRow,
    wheel: &WheelModel,
    radiator: Radiator,
    far_field: Arc<WheelFarField>,
) -> ActuatorModel {
    ActuatorModel {
        actuator,
        wheel: wheel.clone(),
        track: row.positions[0].track.clone(),
        radiator,
        far_field,
        wheel_input_per_volt: vec![0.0; wheel.modes.len()],
        rail_force_per_volt: 0.0,
        patch_rotation: None,
        row: Some(row),
    }
}
