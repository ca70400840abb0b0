//! The fixed-step integrator of the coupled wheel/track/contact system.
//!
//! Scheme. Every oscillator is advanced exactly over the step for a force that varies linearly
//! between samples ([`ExactBlock`](super::ExactBlock)). The contact forces at the end of the step are solved
//! consistently with the state they produce (implicit in the forces): the end-of-step contact
//! displacements and velocities are affine in (F2, dF3) with coefficients fixed for the run,
//! so the normal force follows in closed form (linear law) or by a scalar Newton iteration
//! (Hertz), and the lateral force from the scalar equation `F2 = mu(gamma_2(F2)) F3(F2)`,
//! solved by a safeguarded Newton iteration to a residual of 1e-12 N per N of static normal
//! force (bounded, else the run ends as [`RunState::ContactSolveFailed`]; `contact_solve.rs`). No explicit stability limit applies: the only
//! approximation is the linear interpolation of the forces over a step.
//!
//! Cost. The oscillators are kept as "free" states (the part not yet forced by the unknown
//! end-of-step force), so one sweep per step advances every block and accumulates the
//! contact sums (vectorised, `blocks.rs`); the cost is linear in the number of modes, like
//! `shared/bench/sol.c`. The contact solve starts from a predictor that makes it converge in
//! about two friction-law evaluations per step, and the dither drive comes from a rotation
//! recurrence (`drive.rs`).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr_free::standard_normal;

use super::blocks::{Body, Sensitivities};
use super::contact_solve::{ContactEquations, ContactFailure, FoldedNormal, LawHistory, StepLaw};
use super::drive::DriveSamples;
use super::outcome::{ContactSeries, RunState, SimOutput};
use super::replay::{Rotating, WindowReplay};
use super::settings::SimSettings;
use super::steady::{is_steady, CHUNK};
use super::system::CoupledSystem;
use crate::actuator::{OrderSums, PatchRotation, RotationStepper};
use crate::contact::{FrictionLaw, FrictionMemory};

/// The rotating patch inputs as the wheel's blocks take them: the stepper's entries that
/// are blocks of the wheel, their blocks, and the dither sensitivities' sums over them by
/// order (their factors are constant over the run, so the sums are prepared once).
struct RotatingInputs {
    stepper: RotationStepper,
    /// Entry indices into the stepper and their blocks.
    entries: Vec<usize>,
    blocks: Vec<usize>,
    sensitivities: OrderSums,
}

impl RotatingInputs {
    fn new(stepper: RotationStepper, wheel: &Body) -> Self {
        let mut entries = Vec::new();
        let mut blocks = Vec::new();
        let mut factors = Vec::new();
        for (e, &j) in stepper.entry_modes().iter().enumerate() {
            if let Some(f) = wheel.dither_factors(j) {
                entries.push(e);
                blocks.push(j);
                factors.push(f);
            }
        }
        let sensitivities = stepper.order_sums(&entries, &factors);
        Self {
            stepper,
            entries,
            blocks,
            sensitivities,
        }
    }
}

/// Moves the rotating patch inputs one step on: each listed wheel block's input per volt and
/// the dither sensitivities (`fixed`: the sums over the blocks not listed).
#[inline]
fn rotate_patches(
    r: &mut RotatingInputs,
    wheel: &mut Body,
    s: &mut Sensitivities,
    fixed: [f64; 3],
) {
    r.stepper.step();
    let (stepper, entries) = (&r.stepper, &r.entries);
    wheel.set_dither_inputs_with(&r.blocks, |i| stepper.gain(entries[i]));
    let [vel_lat, disp_vert, disp_lat] = r.stepper.weighted_sums(&r.sensitivities, fixed);
    s.vel_lat_dither = vel_lat;
    s.disp_vert_dither = disp_vert;
    s.disp_lat_dither = disp_lat;
}

/// Least radius of the predictor's correction, relative to the static normal force.
const FORCE_RESOLUTION: f64 = 1e-9;

/// Runs the coupled system from the static state with the settings' disturbance.
pub fn simulate<F: FrictionLaw>(
    system: &CoupledSystem,
    friction: &F,
    settings: &SimSettings,
) -> SimOutput {
    simulate_with(system, friction, settings, None)
}

// Patch rotation (src/actuator/rotation.rs).
/// [`simulate`] with wheel patches that turn with the wheel: the modes listed in `rotation`
/// take its time-varying inputs per volt instead of their `dither_input` (the others keep
/// theirs; indices past the wheel's modes are ignored). `None` is [`simulate`].
pub fn simulate_with<F: FrictionLaw>(
    system: &CoupledSystem,
    friction: &F,
    settings: &SimSettings,
    rotation: Option<&PatchRotation>,
) -> SimOutput {
    let h = settings.time_step();
    let mut wheel = Body::new(&system.wheel, h);
    let mut track = Body::new(&system.track, h);
    let mut rotation = rotation.map(|r| RotatingInputs::new(r.stepper(h), &wheel));
    let mut fixed_dither = [0.0; 3];
    if let Some(r) = rotation.as_ref() {
        r.stepper.modes(|j| {
            wheel.set_dither(j, 0.0);
        });
        fixed_dither = wheel.dither_sensitivities();
        r.stepper.current(|j, g| {
            wheel.set_dither(j, g);
        });
        wheel.refresh_dither_sensitivities();
    }
    let mut sw = wheel.sensitivities;
    let sr = track.sensitivities;

    let c = system.contact;
    let v = c.speed;
    let static_mu = friction.coefficient(c.creepage);
    let static_lateral = static_mu * c.normal_force;

    // Forces on the bodies: wheel lateral +F2_dyn, vertical -dF3; rail lateral -F2_dyn,
    // vertical +dF3. With these, the end-of-step sums are affine in (F2_dyn, dF3):
    //   v2w = fw.v + sw.vel_lat_lat F2 - sw.vel_lat_vert dF3 + sw.vel_lat_dither u
    //   v2r = fr.v - sr.vel_lat_lat F2 + sr.vel_lat_vert dF3 + sr.vel_lat_dither u
    //   w3w = fw.w - sw.disp_vert_vert dF3 + sw.disp_vert_lat F2 + ...
    //   w3r = fr.w + sr.disp_vert_vert dF3 - sr.disp_vert_lat F2 + ...
    // Tangential compliance: the patch's shift u = F2 / k_t advanced by the trapezoidal
    // rule, u_end = u_start + h (u'_start + u'_end) / 2, so that the law's creepage is
    // gamma_s = gamma_k - u'_end / V with u'_end = 2 (F2_end - F2_start) / (k_t h) - u'_start:
    // affine in F2_end like the rest (second order, no damping of its own).
    let compliance_per_lateral = c.tangential_stiffness.map_or(0.0, |k| 2.0 / (k * h));
    let mut shift_rate = 0.0; // u' at the start of the step, m/s
    let creepage_per_lateral = (-sr.vel_lat_lat - sw.vel_lat_lat) / v - compliance_per_lateral / v;
    let creepage_per_normal = (sr.vel_lat_vert + sw.vel_lat_vert) / v;
    let compression_per_lateral = sw.disp_vert_lat + sr.disp_vert_lat;
    let compression_per_normal = -sw.disp_vert_vert - sr.disp_vert_vert;
    let normal_law = FoldedNormal::new(c.normal, compression_per_lateral, compression_per_normal);

    // Initial impulse: equal and opposite lateral velocity kicks.
    let impulse = settings.initial_impulse;
    wheel.kick_lateral(impulse);
    track.kick_lateral(-impulse);
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let (random_rms, random_until) = settings.random_force.unwrap_or((0.0, 0.0));

    let max_steps = (settings.duration * settings.sample_rate).round() as usize;
    let window_len = ((settings.analysis_window * settings.sample_rate).round() as usize)
        .clamp(1, max_steps.max(1));
    let chunk_len = ((CHUNK * settings.sample_rate).round() as usize).max(1);
    let decimation = (max_steps / settings.history_points.max(1)).max(1);

    let mut ring = ContactSeries::zeros(window_len);
    let n_modes = wheel.len();
    let mut history = ContactSeries::with_capacity(max_steps / decimation + 1);
    let mut envelope = Vec::with_capacity(max_steps / chunk_len + 1);
    let mut chunk_max: f64 = 0.0;
    let mut zero_crossings = 0usize;
    // Zero crossings up to the end of each chunk (the steady test's frequency).
    let mut crossings = Vec::with_capacity(max_steps / chunk_len + 1);
    let mut last_velocity = 0.0f64;
    let mut max_iterations = 0;
    let mut law_history = LawHistory::default();
    // Friction memory: the remembered slip speed s_m and the slip speed |gamma V| at the
    // start of the step, both from steady sliding at the operating point.
    let memory = c.friction_memory.map(|tau| FrictionMemory::new(tau, v, h));
    let mut remembered_slip = (c.creepage * v).abs();
    let mut slip_start = remembered_slip;

    // Dynamic forces over the step just finished (start of the next step).
    let mut lateral_dyn = 0.0;
    let mut normal_dyn = 0.0;
    let mut extra_lateral = 0.0; // random disturbance
    let mut drive_samples = DriveSamples::new(&system.dither, h);
    let mut drive = drive_samples.at(0);
    let mut lateral_total = static_lateral;
    let mut lateral_previous = static_lateral;
    let mut state = RunState::Completed;
    let mut steps = 0;
    // The modal accelerations of the window are replayed at the end (`replay.rs`): the
    // run keeps the wheel's forces (those of the step's end, which the next sweep takes).
    let mut replay = settings.record_modal_accelerations.then(|| {
        WindowReplay::new(
            window_len,
            &wheel,
            [lateral_dyn + extra_lateral, -normal_dyn, drive],
            rotation.as_ref().map(|r| &r.stepper),
        )
    });

    // Contact quantities at t = 0 from the initial velocities.
    let mut write_index = 0usize;
    // Counters instead of `%` per step: step % decimation and (step + 1) % chunk_len.
    let mut decimation_count = 0usize;
    let mut chunk_count = 0usize;
    for step in 0..max_steps {
        let t_end = (step + 1) as f64 * h;
        let drive_end = drive_samples.at(step + 1);
        let row_end = system.dither.prescribed_rail_motion(t_end); // stack rows
        let extra_end = if t_end < random_until {
            random_rms * standard_normal(&mut rng)
        } else {
            0.0
        };
        let fw = wheel.sweep(lateral_dyn + extra_lateral, -normal_dyn, drive);
        let fr = track.sweep(-(lateral_dyn + extra_lateral), normal_dyn, drive);
        // Patch rotation: the inputs at the end of the step.
        if let Some(r) = rotation.as_mut() {
            rotate_patches(r, &mut wheel, &mut sw, fixed_dither);
        }
        // Known parts of the end-of-step contact quantities.
        let lat_ext = extra_end;
        let v2w0 = fw.lateral_velocity + sw.vel_lat_lat * lat_ext + sw.vel_lat_dither * drive_end;
        let v2r0 = fr.lateral_velocity - sr.vel_lat_lat * lat_ext
            + sr.vel_lat_dither * drive_end
            + system.dither.rail_velocity_per_volt * drive_end
            + row_end.1;
        let w3w0 =
            fw.vertical_displacement + sw.disp_vert_lat * lat_ext + sw.disp_vert_dither * drive_end;
        let w3r0 =
            fr.vertical_displacement - sr.disp_vert_lat * lat_ext + sr.disp_vert_dither * drive_end;
        let step_law = match &memory {
            None => StepLaw::Instantaneous(friction),
            Some(m) => StepLaw::Remembered(m.step_law(friction, remembered_slip, slip_start)),
        };
        let eq = ContactEquations {
            friction: &step_law,
            normal: normal_law,
            normal_force: c.normal_force,
            creepage_free: c.creepage
                + (v2r0 - v2w0) / v
                + (compliance_per_lateral * (lateral_total - static_lateral) + shift_rate) / v,
            creepage_per_lateral,
            creepage_per_normal,
            compression_free: w3w0 - w3r0,
            compression_per_lateral,
            compression_per_normal,
            static_lateral,
        };
        // Linear extrapolation of the last two steps, corrected by the predictor (the
        // Newton iteration then usually converges in one or two evaluations).
        let guess = eq.predict(
            2.0 * lateral_total - lateral_previous,
            4.0 * (lateral_total - lateral_previous).abs() + FORCE_RESOLUTION * c.normal_force,
            &law_history,
        );
        let solution = match eq.solve(guess) {
            Ok(s) => s,
            Err(ContactFailure::Lost(f3)) => {
                state = RunState::LossOfContact {
                    time: t_end,
                    normal_force: f3,
                };
                break;
            }
            Err(ContactFailure::NoConvergence(r)) => {
                state = RunState::ContactSolveFailed {
                    time: t_end,
                    residual: r,
                };
                break;
            }
        };
        max_iterations = max_iterations.max(solution.iterations);
        law_history.push(solution.law);
        if let StepLaw::Remembered(law) = &step_law {
            remembered_slip = law.remembered(solution.creepage);
            slip_start = (solution.creepage * v).abs();
        }
        if compliance_per_lateral != 0.0 {
            shift_rate =
                compliance_per_lateral * (solution.lateral_force - lateral_total) - shift_rate;
        }
        lateral_previous = lateral_total;
        lateral_total = solution.lateral_force;
        lateral_dyn = lateral_total - static_lateral;
        normal_dyn = solution.normal_force - c.normal_force;
        extra_lateral = extra_end;
        drive = drive_end;
        steps = step + 1;

        let fl = lateral_dyn + extra_lateral;
        let v2w = v2w0 + sw.vel_lat_lat * lateral_dyn - sw.vel_lat_vert * normal_dyn;
        let v2r = v2r0 - sr.vel_lat_lat * lateral_dyn + sr.vel_lat_vert * normal_dyn;
        let y2r = fr.lateral_displacement - sr.disp_lat_lat * fl
            + sr.disp_lat_vert * normal_dyn
            + sr.disp_lat_dither * drive
            + row_end.0;

        if !(v2w.is_finite() && lateral_total.is_finite() && solution.normal_force.is_finite()) {
            state = RunState::NonFinite { time: t_end };
            break;
        }
        if v2w.abs() > settings.divergence_velocity {
            state = RunState::Diverged {
                time: t_end,
                velocity: v2w,
            };
            break;
        }

        // Records: ring buffer of the analysis window, decimated history, envelope.
        let values = [
            t_end,
            v2w,
            solution.creepage,
            lateral_total,
            solution.normal_force,
            y2r,
            v2r,
            drive,
        ];
        for (column, value) in ring.columns_mut().into_iter().zip(values) {
            column[write_index] = value;
        }
        if let Some(r) = replay.as_mut() {
            r.push(
                steps,
                [fl, -normal_dyn, drive],
                &wheel,
                rotation.as_ref().map(|r| &r.stepper),
            );
        }
        write_index += 1;
        if write_index == window_len {
            write_index = 0;
        }
        if decimation_count == 0 {
            for (column, value) in history.columns_mut().into_iter().zip(values) {
                column.push(value);
            }
        }
        decimation_count += 1;
        if decimation_count == decimation {
            decimation_count = 0;
        }
        chunk_max = chunk_max.max(v2w.abs());
        if (v2w > 0.0) != (last_velocity > 0.0) {
            zero_crossings += 1;
        }
        last_velocity = v2w;
        chunk_count += 1;
        if chunk_count == chunk_len {
            chunk_count = 0;
            envelope.push((t_end, chunk_max));
            crossings.push(zero_crossings);
            chunk_max = 0.0;
            if settings.stop_when_steady
                && t_end > settings.analysis_window + 0.05
                && is_steady(&envelope, &crossings, settings)
            {
                state = RunState::Steady { time: t_end };
                break;
            }
        }
    }

    // Unroll the ring buffer into time order.
    let filled = steps.min(window_len);
    ring.truncate(filled);
    let start = if filled == window_len { write_index } else { 0 };
    let window = unroll(&ring, start);
    let modal_accelerations = match replay {
        Some(r) => r.accelerations(
            &mut wheel,
            rotation.as_ref().map(|r| Rotating {
                entries: &r.entries,
                blocks: &r.blocks,
            }),
            n_modes,
            steps,
            filled,
        ),
        None => Vec::new(),
    };
    SimOutput {
        state,
        end_time: steps as f64 * h,
        steps,
        sample_rate: settings.sample_rate,
        envelope,
        window,
        modal_accelerations,
        history,
        max_contact_iterations: max_iterations,
    }
}

fn unroll(ring: &ContactSeries, start: usize) -> ContactSeries {
    let rot = |v: &Vec<f64>| -> Vec<f64> {
        let mut out = Vec::with_capacity(v.len());
        out.extend_from_slice(&v[start.min(v.len())..]);
        out.extend_from_slice(&v[..start.min(v.len())]);
        out
    };
    ContactSeries {
        time: rot(&ring.time),
        wheel_lateral_velocity: rot(&ring.wheel_lateral_velocity),
        creepage: rot(&ring.creepage),
        lateral_force: rot(&ring.lateral_force),
        normal_force: rot(&ring.normal_force),
        rail_lateral_displacement: rot(&ring.rail_lateral_displacement),
        rail_lateral_velocity: rot(&ring.rail_lateral_velocity),
        voltage: rot(&ring.voltage),
    }
}

/// A tiny dependency-free standard normal sampler (Box-Muller on the seeded stream).
mod rand_distr_free {
    use rand::Rng;

    /// One standard normal sample.
    pub fn standard_normal<R: Rng>(rng: &mut R) -> f64 {
        let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}
