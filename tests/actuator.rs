//! Dither actuators (paper Sec 4, Eqs 15-22, Tables 7-9): hand calculations with the
//! paper's tables, closed-form circumferential sums, limit detection, drive range, reactive
//! power of a known capacitor.

use std::f64::consts::{PI, TAU};

use dither_opt::actuator::drive::reactive_power;
use dither_opt::actuator::limits::{evaluate, linear_constraints, max_amplitude};
use dither_opt::actuator::material::EPSILON_0;
use dither_opt::actuator::patch::{angular_speed, modulation_frequency};
use dither_opt::actuator::{
    build_catalogue, Actuator, ActuatorError, Drive, DriveSignal, LimitInputs, PatchSet, StackSet,
};
use dither_opt::problem::actuators::DriveInput;
use dither_opt::problem::LoadedProblem;

fn case_study_actuator(name: &str) -> Actuator {
    let loaded = LoadedProblem::case_study().expect("the case study loads");
    Actuator::by_name(&loaded.problem.actuators, name).expect("entry builds")
}

fn case_patches() -> PatchSet {
    match case_study_actuator("wheel-patches") {
        Actuator::WheelPatches(p) => p,
        other => panic!("wheel-patches is {other:?}"),
    }
}

fn case_stack() -> StackSet {
    match case_study_actuator("rail-stack") {
        Actuator::RailStack(s) => s,
        other => panic!("rail-stack is {other:?}"),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn catalogue_names_in_file_order_and_unknown_name_is_an_error() {
    let loaded = LoadedProblem::case_study().unwrap();
    let cat = &loaded.problem.actuators;
    assert_eq!(
        cat.names(),
        vec![
            "rail-stack",
            "wheel-patches",
            "wheel-patches-tracked",
            "wheel-patches-random"
        ]
    );
    assert!(cat.contains("rail-stack") && !cat.contains("none"));
    assert_eq!(build_catalogue(cat).unwrap().len(), 4);
    assert!(matches!(
        Actuator::by_name(cat, "nope"),
        Err(ActuatorError::Unknown { .. })
    ));
}

/// Eq 17 by hand with Tables 8, 9 and the case-study web thickness t_w = 0.025 m:
/// b_p = (0.058 + 0.040) / 2 = 0.049 m, E_p = 1 / 16.4e-12 = 60.98 GPa,
/// K_a = 0.049 * 190e-12 * (1 / 16.4e-12) * (0.02 + 0.025) = 0.025546 N m/V.
#[test]
fn eq17_patch_moment_per_volt_by_hand() {
    let p = case_patches();
    let hand = 0.049 * 190e-12 * (1.0 / 16.4e-12) * (0.02 + 0.025);
    assert!(
        rel(p.moment_per_volt(), hand) < 1e-12,
        "{}",
        p.moment_per_volt()
    );
    // The rounded hand figure of the comment, to its 5 digits.
    assert!(rel(p.moment_per_volt(), 0.025546) < 2e-5);
}

/// Eq 20 by hand with Table 7: A_p = pi 0.025^2 / 4 = 4.909e-4 m^2,
/// K_A = A_p / (S33 L) = 4.909e-4 / (19e-12 * 0.244) = 105.9e6 N/m, against the datasheet
/// 54.0e6 N/m: Eq 20 is 1.96 times stiffer (the datasheet includes end pieces and preload).
/// The case study uses the datasheet value.
#[test]
fn eq20_stack_stiffness_by_hand_and_against_the_datasheet() {
    let s = case_stack();
    let hand = PI * 0.025_f64.powi(2) / 4.0 / (19e-12 * 0.244);
    assert!(rel(s.material_stiffness, hand) < 1e-12);
    assert!(rel(hand, 105.88e6) < 1e-4, "{hand}");
    assert_eq!(s.stiffness(), 54.0e6);
    let ratio = s.material_stiffness / s.stiffness();
    assert!((ratio - 1.9607).abs() < 1e-3, "{ratio}");
}

/// The stroke from the layers: n_p = 0.244 m / 0.1 mm = 2440, n_p d33 = 2440 * 500e-12 =
/// 1.22e-6 m/V (0.122 mm at 100 V); blocked force at 10 V: 54e6 * 1.22e-6 * 10 = 658.8 N.
#[test]
fn stack_stroke_and_sign_convention() {
    let s = case_stack();
    assert!(rel(s.free_stroke_per_volt(), 1.22e-6) < 1e-12);
    assert!(rel(s.implied_layers(), 2440.0) < 1e-9);
    assert!(rel(s.blocked_force(10.0), 54e6 * 1.22e-6 * 10.0) < 1e-12);
    // A grounded stack is a restoring spring: pushing the rail +2 gives a force -2.
    assert!(rel(s.force_on_rail(1e-6, 0.0), -54.0) < 1e-12);
    // A rail that follows the free stroke exactly feels no force.
    let v = 37.0;
    assert!(s.force_on_rail(s.free_stroke_per_volt() * v, v).abs() < 1e-9);
    assert_eq!(s.elongation(2e-4, v), 2e-4);
    assert_eq!(s.lateral_spring_at_contact(), 54.0e6);
    assert_eq!(s.positions(), vec![0.0]);
}

/// Node line: a single patch at theta = 45 deg does not excite the cos(2 theta) member of an
/// n = 2 pair (cos(90 deg) = 0) and drives its sin(2 theta) partner fully.
#[test]
fn patch_on_a_node_line_does_not_excite_the_mode() {
    let mut p = case_patches();
    p.patches.truncate(1);
    p.patches[0].angle = 45f64.to_radians();
    p.patches[0].polarity = 1.0;
    let slope = |r: f64| 3.0 * r * r; // W = r^3: slopes differ at the two ends
    let at_antinode = p.radial_factor(slope);
    assert!(at_antinode.abs() > 1e-3);
    assert!(p.modal_force_per_volt(2, slope).abs() < 1e-15 * at_antinode.abs().max(1.0));
    assert!(rel(p.modal_force_per_volt_partner(2, slope), at_antinode) < 1e-12);
}

/// A face profile of constant slope (a rigid tilt W = a r + b) is not excited: the patch's
/// moment pair is self-equilibrated and does no work on a rigid motion (Eq 16).
#[test]
fn equal_slope_at_both_ends_is_not_excited() {
    let p = case_patches();
    for n in 0..6 {
        assert_eq!(p.modal_force_per_volt(n, |_| 0.7), 0.0);
    }
}

/// Discrete orthogonality: sum_k cos(2 pi n k / N) = N if N divides n, else 0. Four evenly
/// spaced patches of one polarity give nothing to n = 2 and 4x to n = 4; wired +,-,+,- (the
/// case study) they give 4x to n = 2.
#[test]
fn evenly_spaced_patches_follow_discrete_orthogonality() {
    let mut p = case_patches();
    let slope = |r: f64| r * r;
    let one = p.radial_factor(slope);
    assert!(rel(p.modal_force_per_volt(2, slope), 4.0 * one) < 1e-12);
    for patch in &mut p.patches {
        patch.polarity = 1.0;
    }
    assert!(p.modal_force_per_volt(2, slope).abs() < 1e-12 * one.abs());
    assert!(rel(p.modal_force_per_volt(4, slope), 4.0 * one) < 1e-12);
    assert!(rel(p.modal_force_per_volt(0, slope), 4.0 * one) < 1e-12);
}

/// Rotation: Omega = (45 / 3.6) / 0.46 = 27.17 rad/s, n Omega / 2 pi = 43.2 Hz for n = 10;
/// the alternating set gives 4 cos(2 Omega t) to the cos member and 4 sin(2 Omega t) to the
/// partner (angle-sum identity), so the pair's total input is constant.
#[test]
fn rotation_modulates_the_patch_input_slowly() {
    let omega = angular_speed(45.0 / 3.6, 0.46);
    assert!(rel(omega, 27.174) < 1e-4);
    assert!(modulation_frequency(10, omega) < 43.3);
    let p = case_patches();
    for t in [0.0, 0.01, 0.037] {
        let phi = omega * t;
        assert!((p.circumferential_factor(2, phi) - 4.0 * (2.0 * phi).cos()).abs() < 1e-12);
        assert!((p.circumferential_factor_partner(2, phi) - 4.0 * (2.0 * phi).sin()).abs() < 1e-12);
    }
}

/// Patch capacitance eps33 A / t_p = 1700 * 8.854e-12 * (0.163 * 0.049) / 0.02 = 6.01 nF;
/// mass 7800 * 0.163 * 0.049 * 0.02 = 1.246 kg per patch.
#[test]
fn patch_capacitance_and_added_mass_by_hand() {
    let p = case_patches();
    let area = 0.163 * 0.049;
    assert!(rel(p.patch_capacitance(), 1700.0 * EPSILON_0 * area / 0.02) < 1e-9);
    assert!(rel(p.capacitance(), 4.0 * p.patch_capacitance()) < 1e-12);
    let m = p.added_mass();
    assert!(rel(m.mass, 4.0 * 7800.0 * area * 0.02) < 1e-9);
    let annulus = PI * (0.385_f64.powi(2) - 0.222_f64.powi(2));
    assert!(rel(m.areal_density, m.mass / annulus) < 1e-12);
}

fn no_rail<'a>(voltage: &'a [f64]) -> LimitInputs<'a> {
    LimitInputs {
        voltage,
        rail_displacement: &[],
        static_rail_displacement: 0.0,
        dither_velocity_amplitude: 0.05,
        sliding_velocity: 0.1388,
    }
}

/// Over-elongation: a rail excursion of 3.3 mm against Table 7's 3 mm is reported infeasible
/// with g = 3.3 / 3 - 1 = 0.1; 2.7 mm is feasible with margin 0.1. The drive, 10 V at 1 kHz,
/// heats the stack by 5.9 K, far inside its 40 K.
#[test]
fn limits_detect_an_over_elongation() {
    let a = case_study_actuator("rail-stack");
    let drive = a.drive(10.0, 1e3);
    let voltage: Vec<f64> = (0..100).map(|k| drive.voltage(k as f64 * 1e-6)).collect();
    for (peak, feasible) in [(3.3e-3, false), (2.7e-3, true)] {
        let rail: Vec<f64> = (0..100)
            .map(|k| peak * (TAU * k as f64 / 100.0).cos())
            .collect();
        let inputs = LimitInputs {
            rail_displacement: &rail,
            ..no_rail(&voltage)
        };
        let r = evaluate(&a, &drive, &inputs);
        let g = r
            .constraints
            .iter()
            .find(|c| c.name == "stack_elongation")
            .unwrap();
        assert!((g.value - (peak / 3e-3 - 1.0)).abs() < 1e-12);
        assert_eq!(r.feasible, feasible);
        assert!((r.worst_margin + g.value).abs() < 1e-12);
    }
    // The static offset of the bias counts: 2.7 mm dynamic + 0.5 mm static exceeds 3 mm.
    let rail = [2.7e-3];
    let inputs = LimitInputs {
        rail_displacement: &rail,
        static_rail_displacement: 0.5e-3,
        ..no_rail(&voltage)
    };
    assert!(!evaluate(&a, &drive, &inputs).feasible);
}

/// The default (mid-range) bias keeps a 50 V sine within 0-100 V; 51 V breaks the range, is
/// reported infeasible (not clipped) and violates the linear rows bias +- V0.
#[test]
fn drive_with_default_bias_stays_within_range() {
    let a = case_study_actuator("rail-stack");
    assert_eq!(a.bias(), 50.0);
    assert_eq!(max_amplitude(&a, 50.0), 50.0);
    let d = DriveSignal::mid_range([0.0, 100.0], 50.0, 10e3);
    let v: Vec<f64> = (0..1000).map(|k| d.voltage(k as f64 * 1e-7)).collect();
    assert!(v.iter().all(|x| (-1e-9..=100.0 + 1e-9).contains(x)));
    assert!((d.dither_part(0.25e-4) - 50.0).abs() < 1e-9);
    let over = a.drive(51.0, 10e3);
    let v: Vec<f64> = (0..1000).map(|k| over.voltage(k as f64 * 1e-7)).collect();
    let r = evaluate(&a, &over, &no_rail(&v));
    assert!(!r.feasible && r.voltage_peak > 100.0 && r.voltage_min < 0.0);
    let rows = linear_constraints(&a);
    let x = [over.bias(), over.amplitude()];
    assert!(rows
        .iter()
        .all(|row| row.coefficients[0] * x[0] + row.coefficients[1] * x[1] > row.upper));
}

/// Reactive power of a known capacitor: C = 1 uF at 10 V, 1 kHz:
/// Q = V_rms^2 / X_C = (10 / sqrt 2)^2 * (2 pi 1000 * 1e-6) = 0.31416 var.
#[test]
fn reactive_power_of_a_known_capacitor() {
    let x_c = 1.0 / (TAU * 1000.0 * 1e-6);
    let v_rms = 10.0 / 2f64.sqrt();
    let q = reactive_power(1e-6, 10.0, 1000.0);
    assert!(rel(q, v_rms * v_rms / x_c) < 1e-12);
    assert!(rel(q, 0.314159) < 1e-5);
    let d = Drive::new(&DriveInput::Sine, 0.0, 10.0, 1000.0);
    assert!(rel(d.reactive_power(1e-6), q) < 1e-12);
    assert!(rel(d.peak_current(1e-6), 10.0 / x_c) < 1e-12);
}

/// Patch fields: -10 V over t_p = 0.02 m is 500 V/m opposite to poling, far inside 0.3 kV/mm.
#[test]
fn patch_field_limits() {
    let a = case_study_actuator("wheel-patches");
    let d = a.drive(10.0, 10e3);
    let r = evaluate(&a, &d, &no_rail(&[]));
    assert!((r.field_opposite_poling.unwrap() - 500.0).abs() < 1e-9);
    assert!((r.field_along_poling.unwrap() - 500.0).abs() < 1e-9);
    assert!(r.feasible);
    assert!(rel(r.dither_velocity_ratio, 0.05 / 0.1388) < 1e-12);
    // The field rows of the QP: V0 <= E_depol t_p = 0.3e6 * 0.02 = 6 kV at zero bias, but the
    // amplifier range (200 V) binds first.
    assert_eq!(max_amplitude(&a, 0.0), 200.0);
}

/// Random dither: seeded (the same seed gives the same signal), bounded by V0 (triangle
/// inequality on equal tone amplitudes V0 / N).
#[test]
fn random_dither_is_seeded_and_bounded() {
    let kind = DriveInput::Random {
        relative_bandwidth: 0.2,
        bandwidth_range: None,
        components: 16,
        seed: 7,
    };
    let a = Drive::new(&kind, 50.0, 20.0, 10e3);
    let b = Drive::new(&kind, 50.0, 20.0, 10e3);
    assert_eq!(a, b);
    let peak = (0..20000)
        .map(|k| a.dither_part(k as f64 * 5e-6).abs())
        .fold(0.0, f64::max);
    assert!(peak <= 20.0 && peak > 2.0, "{peak}");
}

/// The case-study text with one substitution, loaded and checked.
fn load_edited(from: &str, to: &str) -> Result<LoadedProblem, dither_opt::problem::ProblemError> {
    let text = dither_opt::problem::CASE_STUDY_TOML;
    assert!(text.contains(from), "the case study contains {from:?}");
    let source = dither_opt::problem::SourceText::new("edited.toml", text.replacen(from, to, 1));
    LoadedProblem::from_source(source, std::path::PathBuf::from("."))
}

#[test]
fn bad_entries_are_reported_at_their_key() {
    let cases = [
        (
            "polarities = [1.0, -1.0, 1.0, -1.0]",
            "polarities = [1.0, -1.0, 1.0]",
            "actuators.entry[1].polarities",
        ),
        (
            "name = \"wheel-patches\"",
            "name = \"rail-stack\"",
            "actuators.entry[1].name",
        ),
        (
            "distance_from_contact = 0.0",
            "distance_from_contact = 0.0\nbias = 120.0",
            "actuators.entry[0].bias",
        ),
        (
            "inner_radius = 0.222",
            "inner_radius = 0.4",
            "actuators.entry[1].outer_radius",
        ),
    ];
    for (from, to, field) in cases {
        let err = load_edited(from, to).expect_err(to);
        assert_eq!(err.field(), Some(field), "{err}");
    }
    assert!(load_edited("count = 1 ", "count = 1\nbogus = 2 ").is_err());
    // Without the datasheet stiffness, Eq 20 is used.
    let loaded = load_edited("stiffness = 54.0e6", "").unwrap();
    match Actuator::by_name(&loaded.problem.actuators, "rail-stack").unwrap() {
        Actuator::RailStack(s) => assert_eq!(s.stiffness(), s.material_stiffness),
        other => panic!("{other:?}"),
    }
}

/// Placement scan on a cantilever web (clamped at the hub x = 0, tip load at the rim x = l):
/// W' = x l - x^2 / 2 (beam theory), so the slope difference over a patch of length L placed
/// at x is L (l - x) - L^2 / 2, decreasing in x: the best patch starts at the hub.
/// With l = 0.27 m (web 0.12-0.39 m) and L = 0.163 m the hub placement gives
/// 0.163 * 0.27 - 0.163^2 / 2 = 0.0307255 against 0.0132845 at the rim (m^2 per unit load).
#[test]
fn best_placement_on_a_cantilever_web_is_at_the_hub() {
    use dither_opt::actuator::patch::best_inner_radius;
    let (a, l, len) = (0.12, 0.27, 0.163);
    let slope = |r: f64| {
        let x = r - a;
        x * l - x * x / 2.0
    };
    let best = best_inner_radius(slope, len, a, a + l, 201);
    assert!((best - a).abs() < 1e-12, "{best}");
    let hub = slope(a + len) - slope(a);
    let rim = slope(a + l) - slope(a + l - len);
    assert!(
        (hub - 0.0307255).abs() < 1e-9 && (rim - 0.0132845).abs() < 1e-9,
        "{hub} {rim}"
    );
}

#[test]
fn limit_report_round_trips_through_json() {
    let a = case_study_actuator("rail-stack");
    let d = a.drive(10.0, 10e3);
    let rail = [1e-5, -2e-5];
    let volts = [50.0, 60.0];
    let r = evaluate(
        &a,
        &d,
        &LimitInputs {
            rail_displacement: &rail,
            ..no_rail(&volts)
        },
    );
    let json = serde_json::to_string(&r).unwrap();
    let back: dither_opt::actuator::LimitReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
    // Force of the stack at (y, V) = (-2e-5 m, 60 V): -54e6 (-2e-5 - 1.22e-6 * 60) = 5.03 kN.
    assert!(rel(r.stack_force_peak.unwrap(), 54e6 * (2e-5 + 1.22e-6 * 60.0)) < 1e-12);
    // Stack capacitance from 0.1 mm layers: 2440 layers of eps33 A / 0.1 mm = 180.4 uF.
    let c = 2440.0 * 1700.0 * EPSILON_0 * PI * 0.025f64.powi(2) / 4.0 / 1e-4;
    assert!(rel(r.capacitance, c) < 1e-9, "{}", r.capacitance);
}

proptest::proptest! {
    /// The linear rows and the evaluated voltage/field constraints agree: a drive inside the
    /// rows (by a small margin) is feasible, one outside is not (the AC part's bound is V0).
    #[test]
    fn linear_rows_agree_with_the_evaluated_limits(
        bias_frac in 0.0f64..1.0,
        amp_frac in 0.0f64..1.2,
        which in 0usize..2,
    ) {
        let a = case_study_actuator(["rail-stack", "wheel-patches"][which]);
        let [lo, hi] = a.voltage_range();
        let bias = lo + bias_frac * (hi - lo);
        let room = max_amplitude(&a, bias);
        let amplitude = amp_frac * room;
        proptest::prop_assume!((amp_frac - 1.0).abs() > 1e-6);
        let d = Drive::new(&DriveInput::Sine, bias, amplitude, 10e3);
        let r = evaluate(&a, &d, &no_rail(&[]));
        let voltage_ok = r
            .constraints
            .iter()
            .filter(|c| c.name.starts_with("voltage") || c.name.starts_with("field"))
            .all(|c| c.satisfied());
        proptest::prop_assert_eq!(voltage_ok, amp_frac < 1.0);
    }
}

/// A band-limited random drive is what the simulation steps: the drive the integrator
/// records is the actuator's multisine (src/actuator/drive.rs, `RandomDither::dither_part`,
/// the closed form) at every sample of the analysis window, and a sine drive is not.
#[test]
fn the_simulation_steps_the_random_drive() {
    let random = load_edited(
        "[actuators.entry.material]",
        "[actuators.entry.drive]\nkind = \"random\"\nrelative_bandwidth = 0.2\ncomponents = 8\n\n[actuators.entry.material]",
    )
    .expect("a random stack drive loads");
    let model = crate::shared::case_study_variant(&random);
    let (index, actuator) = model.actuator("rail-stack").expect("the stack");
    let drive = actuator.actuator.drive(10.0, 10_000.0);
    assert!(matches!(drive, Drive::Random(_)));
    let design = dither_opt::model::DesignPoint {
        actuator: Some(index),
        amplitude: 10.0,
        frequency: 10_000.0,
        relative_bandwidth: None,
    };
    let (system, _) = model.system_at(&design, 0);
    let mut settings = model.settings.clone();
    settings.duration = 0.01;
    settings.analysis_window = 0.01;
    let out = dither_opt::sim::simulate(&system, &model.contact.friction, &settings);
    let w = &out.window;
    assert!(w.time.len() > 1000);
    let worst = w
        .time
        .iter()
        .zip(&w.voltage)
        .map(|(&t, &u)| (u - drive.dither_part(t)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9,
        "recorded drive off the multisine by {worst} V"
    );
    let sine = (0..w.time.len())
        .map(|i| (w.voltage[i] - 10.0 * (TAU * 10_000.0 * w.time[i]).sin()).abs())
        .fold(0.0, f64::max);
    assert!(
        sine > 1.0,
        "the random drive is not the sine ({sine} V apart)"
    );
    // A row of stacks keeps the sine: its rail motion is computed at f0.
    let text = dither_opt::problem::CASE_STUDY_TOML
        .replacen("count = 1 ", "count = 3 ", 1)
        .replacen(
            "[actuators.entry.material]",
            "[actuators.entry.drive]\nkind = \"random\"\nrelative_bandwidth = 0.2\n\n[actuators.entry.material]",
            1,
        );
    let source = dither_opt::problem::SourceText::new("row.toml", text);
    let err = LoadedProblem::from_source(source, std::path::PathBuf::from("."))
        .expect_err("a random drive on a row is refused");
    let message = err.to_string();
    assert!(
        message.contains("drive") && message.contains("sine"),
        "{message}"
    );
}
