//! Wheel patches turning with the wheel: the rotating modal inputs the integrator
//! applies, the sin(n theta) partners they excite, and the unchanged model without patches.
//!
//! The modal forces are read back from the simulation through modes of zero stiffness,
//! damping and contact shape: for them the recorded modal acceleration is exactly the modal
//! force per unit modal mass, q'' = f(t) (Newton's second law; the integrator's first-order
//! hold is exact for the force samples it records).

use std::f64::consts::{PI, TAU};

use dither_opt::actuator::{Actuator, Patch, PatchSet, PatchedWheel};
use dither_opt::model::wheel_oscillators;
use dither_opt::problem::LoadedProblem;
use dither_opt::radiation::{Air, FaceMesh, ModeFace, Radiator, Receiver};
use dither_opt::sim::reference::OneModeWheel;
use dither_opt::sim::{simulate, simulate_with, CoupledSystem, DitherDrive, SimSettings};
use dither_opt::wheel::{FaceProfile, ModeFamily, PairMember, WheelMode, WheelModel};

/// Face slope jump of the test profile: W' = 0 below r = 0.3 m, 0.1 /(m sqrt(kg)) above.
const SLOPE_JUMP: f64 = 0.1;

/// The case study's patch set with other patches.
fn patch_set(patches: Vec<Patch>) -> PatchSet {
    let loaded = LoadedProblem::case_study().expect("case study loads");
    match Actuator::by_name(&loaded.problem.actuators, "wheel-patches") {
        Ok(Actuator::WheelPatches(mut set)) => {
            set.patches = patches;
            set
        }
        other => panic!("no patch set in the case study: {other:?}"),
    }
}

/// K_a [W'(r_o) - W'(r_i)] by hand from the case study's Table 8, 9 numbers (Eq 17):
/// b_p = (0.058 + 0.040)/2 m, d31 = 190 pm/V, E_p = 1/16.4e-12 Pa, t_p + t_w = 0.045 m.
fn radial_factor_by_hand() -> f64 {
    0.049 * 190e-12 / 16.4e-12 * (0.02 + 0.025) * SLOPE_JUMP
}

/// A one-mode wheel (cos member of an n-nodal-diameter pair) with a face slope that jumps
/// by [`SLOPE_JUMP`] between the patch ends (the case study's patches span r = 0.222 to
/// 0.385 m).
fn one_pair_wheel(n: u32) -> WheelModel {
    WheelModel {
        modes: vec![WheelMode {
            natural_frequency: 0.0,
            nodal_diameters: n,
            nodal_circles: 0,
            family: ModeFamily::Axial,
            damping_ratio: 0.0,
            contact_lateral: 0.0,
            contact_vertical: 0.0,
            face: FaceProfile {
                radii: vec![0.15, 0.3, 0.45],
                axial: vec![0.0, 0.0, 0.15 * SLOPE_JUMP],
            },
            member: PairMember::Cos,
        }],
        rolling_radius: 0.46,
        boundary: None,
        face_inner_radius: 0.15,
        face_outer_radius: 0.45,
        warnings: Vec::new(),
    }
}

fn evenly_spaced(count: usize, alternating: bool) -> Vec<Patch> {
    (0..count)
        .map(|i| Patch {
            angle: TAU * i as f64 / count as f64,
            polarity: if alternating && i % 2 == 1 { -1.0 } else { 1.0 },
        })
        .collect()
}

/// The patched pair ahead of the reference one-mode wheel (a stable squeal mode on a rigid
/// rail that keeps the contact busy), driven at `amplitude` V and `frequency` Hz.
fn system_with(patched: &PatchedWheel, amplitude: f64, frequency: f64) -> CoupledSystem {
    let reference = OneModeWheel::default();
    let mut system = reference.system(2.0 * reference.friction_damping_ratio(), 0.0, 1.0);
    let mut wheel = wheel_oscillators(&patched.wheel, &patched.input_per_volt);
    wheel.append(&mut system.wheel);
    system.wheel = wheel;
    system.dither = DitherDrive {
        amplitude,
        frequency,
        rail_velocity_per_volt: 0.0,
        ..DitherDrive::default()
    };
    system
}

fn settings(duration: f64) -> SimSettings {
    SimSettings {
        duration,
        analysis_window: duration,
        initial_impulse: 1e-5,
        stop_when_steady: false,
        ..SimSettings::default()
    }
}

/// Angle-sum identity: N evenly spaced patches of alternating polarity on an n = N/2 mode have
/// sum p_i cos(n (theta_i + Omega t)) = N cos(n Omega t) and sum p_i sin(..) = N sin(n Omega t)
/// (n theta_i = i pi), so the cos member's input swings at n Omega, the partner's in
/// quadrature, and their sum of squares (the pair's input power) is N^2 R^2 at all times.
/// Checked on the simulated modal forces to 1e-9 of the peak.
#[test]
fn pair_input_power_is_constant_while_each_member_swings_at_n_omega() {
    let (count, n) = (8, 4);
    let set = patch_set(evenly_spaced(count, true));
    let omega = dither_opt::actuator::patch::angular_speed(12.5, 0.46);
    let wheel = one_pair_wheel(n);
    let frozen = PatchedWheel::new(&set, &wheel, None);
    assert_eq!(frozen.wheel.partner_count(), 0, "frozen: b = 0, no partner");
    let patched = PatchedWheel::new(&set, &wheel, Some(omega));
    assert_eq!(
        patched.wheel.modes.len(),
        2,
        "rotating: the partner is kept"
    );
    assert_eq!(patched.wheel.modes[1].member, PairMember::Sin);

    let (amplitude, frequency) = (10.0, 1234.5);
    let system = system_with(&patched, amplitude, frequency);
    // One modulation period 2 pi / (n Omega) = 58 ms.
    let out = simulate_with(
        &system,
        &OneModeWheel::default().friction,
        &settings(0.06),
        patched.rotation.as_ref(),
    );
    assert!(out.state.is_physical(), "{}", out.state.describe());
    let samples = out.window.len();
    let (cos_member, partner) = (
        &out.modal_accelerations[..samples],
        &out.modal_accelerations[samples..2 * samples],
    );
    let peak = count as f64 * radial_factor_by_hand() * amplitude;
    let mut worst = [0.0f64; 3];
    for (k, &t) in out.window.time.iter().enumerate() {
        let u = amplitude * (TAU * frequency * t).sin();
        let g = count as f64 * radial_factor_by_hand();
        let phi = f64::from(n) * omega * t;
        worst[0] = worst[0].max((cos_member[k] - g * phi.cos() * u).abs() / peak);
        worst[1] = worst[1].max((partner[k] - g * phi.sin() * u).abs() / peak);
        let power = cos_member[k].powi(2) + partner[k].powi(2);
        worst[2] = worst[2].max((power - (g * u).powi(2)).abs() / peak.powi(2));
    }
    assert!(
        worst.iter().all(|&e| e < 1e-9),
        "relative errors (cos, sin, power) {worst:?}"
    );
}

/// One patch at theta_1 = 30 deg: the inputs are R cos(n (theta_1 + Omega t)) and
/// R sin(n (theta_1 + Omega t)) (the patch advances in the direction of rotation, as theta
/// does), which fixes the signs of both the frozen partner gain b and the rotation.
#[test]
fn a_single_patch_drives_the_pair_at_its_turning_angle() {
    let (n, theta) = (3, PI / 6.0);
    let set = patch_set(vec![Patch {
        angle: theta,
        polarity: 1.0,
    }]);
    let omega = 40.0;
    let patched = PatchedWheel::new(&set, &one_pair_wheel(n), Some(omega));
    let rotation = patched.rotation.as_ref().expect("rotating");
    let r = radial_factor_by_hand();
    let mut stepper = rotation.stepper(5e-6);
    let mut worst = 0.0f64;
    // 3 s: 600 000 steps, 586 phasor resets; the phasor recurrence must not drift.
    for step in 0..600_000u32 {
        if step > 0 {
            stepper.advance(|_, _| ());
        }
        let t = stepper.time();
        let phase = f64::from(n) * (theta + omega * t);
        stepper.current(|mode, g| {
            let exact = if mode == 0 { phase.cos() } else { phase.sin() } * r;
            worst = worst.max((g - exact).abs() / r);
        });
    }
    assert!(worst < 1e-11, "largest relative error {worst:e}");
    // Frozen inputs: a = R cos(n theta_1) on the cos member, b = R sin(n theta_1) on the partner.
    let frozen = [(f64::from(n) * theta).cos(), (f64::from(n) * theta).sin()];
    for (g, e) in patched.input_per_volt.iter().zip(frozen) {
        assert!((g - e * r).abs() < 1e-12 * r, "{g} vs {}", e * r);
    }
}

/// An n = 12 mode driven by 4 evenly spaced patches of one polarity: frozen, the input is the
/// peak 4 R (12 theta_i = 6 i pi); turning, it is 4 R cos(12 Omega t), whose mean square over
/// a modulation period is half the frozen peak squared (mean of cos^2 = 1/2). The simulated
/// force is sampled every second step (drive at a quarter of the sample rate, where
/// sin = +-1 exactly); the mean of a periodic function over samples spaced d within one
/// period T differs from its integral mean by at most 2 d / T of its range (end effects).
#[test]
fn rotation_halves_the_mean_square_input_of_a_high_order_mode() {
    let n = 12;
    let set = patch_set(evenly_spaced(4, false));
    let omega = dither_opt::actuator::patch::angular_speed(12.5, 0.46);
    let wheel = one_pair_wheel(n);
    let s = settings(0.025);
    let (amplitude, frequency) = (10.0, 0.25 * s.sample_rate);
    let peak = 4.0 * radial_factor_by_hand();
    let period = TAU / (f64::from(n) * omega);
    let mut means = Vec::new();
    for rotating in [false, true] {
        let patched = PatchedWheel::new(&set, &wheel, rotating.then_some(omega));
        let system = system_with(&patched, amplitude, frequency);
        let out = simulate_with(
            &system,
            &OneModeWheel::default().friction,
            &s,
            patched.rotation.as_ref(),
        );
        assert!(out.state.is_physical(), "{}", out.state.describe());
        let (mut sum, mut count) = (0.0, 0usize);
        for (k, &t) in out.window.time.iter().enumerate() {
            let u = amplitude * (TAU * frequency * t).sin();
            if t <= period && u.abs() > 0.5 * amplitude {
                sum += (out.modal_accelerations[k] / u).powi(2);
                count += 1;
            }
        }
        means.push(sum / count as f64 / peak.powi(2));
    }
    let tolerance = 2.0 * (2.0 * s.time_step()) / period;
    assert!((means[0] - 1.0).abs() < 1e-9, "frozen: {}", means[0]);
    assert!(
        (means[1] - 0.5).abs() < tolerance,
        "rotating: {} (tolerance {tolerance:e})",
        means[1]
    );
}

/// Without patches nothing changes: selecting no partner returns the modal set bit for bit,
/// so does a patch set that drives none of its orders, an all-cos radiator is the plain one bit for bit, and a run with rotating inputs that do
/// not turn (Omega = 0, gains equal to the frozen inputs) is the frozen run to round-off
/// (1e-12 of each record's range: only the order of the dither sums differs).
#[test]
fn without_patches_the_modal_set_and_the_run_are_unchanged() {
    let mut wheel = one_pair_wheel(2);
    let mut second = wheel.modes[0].clone();
    second.natural_frequency = 700.0;
    second.nodal_diameters = 3;
    wheel.modes.push(second);
    let same = wheel.with_partners(|_, _| false);
    assert_eq!(same, wheel);
    assert_eq!(same.partner_count(), 0);

    let faces: Vec<ModeFace> = wheel
        .modes
        .iter()
        .map(|m| ModeFace {
            nodal_diameters: m.nodal_diameters,
            radii: m.face.radii.clone(),
            axial: m.face.axial.clone(),
        })
        .collect();
    let mesh = || FaceMesh::new(0.15, 0.45, 8, 32).expect("mesh");
    let receiver = Receiver {
        position: [2.5, 7.0, 1.0],
    };
    let air = Air::default();
    let plain = Radiator::with_mesh(&faces, mesh(), &receiver, &air, 50e3).expect("radiator");
    let members = [PairMember::Cos, PairMember::Cos];
    let listed = Radiator::with_mesh_members(&faces, &members, mesh(), &receiver, &air, 50e3)
        .expect("radiator");
    let accelerations: Vec<f64> = (0..2000).map(|k| (0.01 * k as f64).sin()).collect();
    assert_eq!(
        plain.pressure(&accelerations, 1000),
        listed.pressure(&accelerations, 1000)
    );

    // 4 evenly spaced patches of one polarity cancel on n = 2 (sum cos(i pi) = 0, the sines
    // are round-off): no partner, nothing rotated, the frozen inputs are the plain ones.
    let cancelling = patch_set(evenly_spaced(4, false));
    let idle = PatchedWheel::new(&cancelling, &one_pair_wheel(2), Some(27.0));
    assert_eq!(idle.wheel, one_pair_wheel(2));
    assert_eq!(idle.rotation.map(|r| r.inputs.len()), Some(0));
    let plain = cancelling.modal_force_per_volt(2, |r| one_pair_wheel(2).modes[0].face.slope_at(r));
    assert_eq!(idle.input_per_volt, vec![plain]);

    let set = patch_set(evenly_spaced(4, true));
    let patched = PatchedWheel::new(&set, &one_pair_wheel(2), Some(0.0));
    let mut system = system_with(&patched, 10.0, 10_000.0);
    for o in system.wheel.iter_mut().take(2) {
        o.natural_frequency = 365.0;
        o.damping_ratio = 1e-3;
        o.lateral = 0.05;
    }
    let friction = OneModeWheel::default().friction;
    let s = settings(0.02);
    let frozen = simulate(&system, &friction, &s);
    let turning = simulate_with(&system, &friction, &s, patched.rotation.as_ref());
    assert_eq!(frozen.steps, turning.steps);
    let pairs = [
        (
            &frozen.window.wheel_lateral_velocity,
            &turning.window.wheel_lateral_velocity,
        ),
        (&frozen.window.lateral_force, &turning.window.lateral_force),
        (&frozen.window.creepage, &turning.window.creepage),
        (&frozen.modal_accelerations, &turning.modal_accelerations),
    ];
    for (a, b) in pairs {
        let range = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let diff = a
            .iter()
            .zip(b.iter())
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(diff <= 1e-12 * range, "{diff:e} of {range:e}");
    }
}

/// A partner radiates as its cos member turned by a quarter of its angular period: the face
/// sin(n theta') (theta' = -theta of the mesh, the direction of rotation) is
/// cos(n (theta + pi / 2n)), and the Rayleigh integral over an axisymmetric face is
/// invariant under turning face and receiver together (Eq 14), so the partner's transfer at P
/// is the cos member's at P turned by +pi / 2n about the axis. Exact on a mesh whose segment
/// angle divides pi / 2n (n = 2, 32 segments: 4 segments).
#[test]
fn a_partner_radiates_as_its_cos_member_turned_by_a_quarter_period() {
    let n = 2;
    let mode = &one_pair_wheel(n).modes[0];
    let face = ModeFace {
        nodal_diameters: n,
        radii: mode.face.radii.clone(),
        axial: vec![0.01, 0.02, 0.05],
    };
    let air = Air::default();
    let mesh = || FaceMesh::new(0.15, 0.45, 8, 32).expect("mesh");
    // Receiver at mesh angle theta_p (x = rho sin theta_p, z = -rho cos theta_p), 2 m out.
    let (rho, theta_p, y) = (3.0, 0.7, 2.0);
    let at = |theta: f64| Receiver {
        position: [rho * theta.sin(), y, -rho * theta.cos()],
    };
    let faces = [face];
    let partner =
        Radiator::with_mesh_members(&faces, &[PairMember::Sin], mesh(), &at(theta_p), &air, 50e3)
            .expect("radiator");
    let turned = Radiator::with_mesh(
        &faces,
        mesh(),
        &at(theta_p + PI / (2.0 * f64::from(n))),
        &air,
        50e3,
    )
    .expect("radiator");
    for frequency in [365.0, 2000.0, 9000.0] {
        let (a, b) = (
            partner.transfer(0, frequency).expect("mode"),
            turned.transfer(0, frequency).expect("mode"),
        );
        assert!(
            (a - b).norm() < 1e-12 * b.norm(),
            "{frequency} Hz: {a} vs {b}"
        );
    }
}

/// The dither sensitivities' sums taken order by order (`OrderSums`) equal the sums entry by
/// entry, `Σ_e w_e g_e(t)`, at every step of a 0.1 s run: modes of orders 2, 3 and 5 (two of
/// order 2, with different face slopes, and the partners three irregularly placed patches
/// excite), each with its own weights. The two sums differ only in the order of the additions:
/// 1e-12 of the sum of the terms' magnitudes is allowed (about 50 ulps).
#[test]
fn order_sums_equal_the_entry_sums() {
    let mode = |n: u32, slope: f64| {
        let mut m = one_pair_wheel(n).modes[0].clone();
        m.face.axial[2] = 0.15 * slope;
        m
    };
    let mut wheel = one_pair_wheel(2);
    wheel.modes = vec![mode(2, 0.1), mode(3, 0.07), mode(2, -0.04), mode(5, 0.12)];
    let set = patch_set(
        [0.3, 1.9, 4.1]
            .iter()
            .map(|&angle| Patch {
                angle,
                polarity: 1.0,
            })
            .collect(),
    );
    let patched = PatchedWheel::new(&set, &wheel, Some(40.0));
    let rotation = patched.rotation.as_ref().expect("rotating");
    let mut stepper = rotation.stepper(5e-6);
    let entries: Vec<usize> = (0..stepper.entry_modes().len()).collect();
    assert!(entries.len() >= 6, "{} entries", entries.len());
    let weights: Vec<[f64; 3]> = entries
        .iter()
        .map(|&e| {
            let x = e as f64 + 1.0;
            [x.sin(), 1.0 / x, -0.3 * x]
        })
        .collect();
    let sums = stepper.order_sums(&entries, &weights);
    assert_eq!(sums.len(), 3, "orders 2, 3 and 5");
    let base = [0.25, -1.5, 3.0];
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        stepper.step();
        let by_order = stepper.weighted_sums(&sums, base);
        for c in 0..3 {
            let (mut direct, mut scale) = (base[c], base[c].abs());
            for (e, w) in weights.iter().enumerate() {
                let g = stepper.gain(e);
                direct += w[c] * g;
                scale += (w[c] * g).abs();
            }
            worst = worst.max((by_order[c] - direct).abs() / scale);
        }
    }
    assert!(worst < 1e-12, "largest relative difference {worst:e}");
}
