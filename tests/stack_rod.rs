//! The case study's rail stack as a distributed rod, against closed forms: its first
//! quarter-wave resonance c/4L and effective mass m/3, Table 7's free stroke and blocked force
//! at low frequency, the self-heating at f0, and the rod in the track: at its quarter-wave
//! resonance the stack adds (nearly) nothing to the rail's receptance, at low frequency it
//! adds the spring K_A of Eq 21.

use dither_opt::actuator::{build_catalogue, Actuator};
use dither_opt::problem::LoadedProblem;
use dither_opt::track::TrackModel;

fn case_stack() -> dither_opt::actuator::stack::StackSet {
    let loaded = LoadedProblem::case_study().expect("case study");
    build_catalogue(&loaded.problem.actuators)
        .expect("catalogue")
        .into_iter()
        .find_map(|a| match a {
            Actuator::RailStack(s) => Some(s),
            _ => None,
        })
        .expect("a rail stack")
}

/// Table 7: L = 244 mm, D = 25 mm, K_A = 54 MN/m, rho = 7800 kg/m^3. With the effective
/// modulus E = K_A L / A the wave speed is sqrt(E / rho) and the fixed-free rod's first
/// resonance c / 4L (Graff, Wave Motion in Elastic Solids, 1975, Sec 2.1); its low-frequency
/// dynamic stiffness K_A - omega^2 m / 3 (Rayleigh's quasi-static mode shape x / L).
#[test]
fn quarter_wave_resonance_and_effective_mass_of_table_7() {
    let stack = case_stack();
    let rod = stack.rod.expect("the case study's stack is a rod");
    let area = std::f64::consts::PI * 0.025f64.powi(2) / 4.0;
    let c = (54e6 * 0.244 / area / 7800.0).sqrt();
    let quarter = c / (4.0 * 0.244);
    assert!((rod.quarter_wave_frequency() / quarter - 1.0).abs() < 1e-12);
    assert!((stack.first_resonance() / quarter - 1.0).abs() < 1e-12);
    assert!((quarter - 1901.0).abs() < 1.0, "{quarter}");
    // The real part of the head's stiffness crosses zero at c / 4L (loss 0.02 shifts it by
    // far less than 0.1 %).
    let re = |f: f64| rod.head_dynamic_stiffness(f).re;
    assert!(re(0.999 * quarter) > 0.0 && re(1.001 * quarter) < 0.0);
    let mass = 7800.0 * area * 0.244;
    let f = quarter / 100.0;
    let omega = std::f64::consts::TAU * f;
    let effective = (54e6 - re(f)) / (omega * omega);
    assert!((effective / (mass / 3.0) - 1.0).abs() < 1e-3, "{effective}");
}

/// At low frequency the rod is Eq 21's stack: free stroke n_p d33 V (from the layers:
/// 2440 x 500 pm/V x 100 V = 0.122 mm), blocked force K_A n_p d33 V.
#[test]
fn free_stroke_and_blocked_force_at_low_frequency() {
    let stack = case_stack();
    let rod = stack.rod.expect("rod");
    let per_volt = stack.free_stroke_per_volt();
    assert!((per_volt * 100.0 - 0.122e-3).abs() < 1e-9, "{per_volt}");
    let free = rod.free_head_displacement_per_volt(1.0, per_volt).norm() * 100.0;
    assert!((free / 0.122e-3 - 1.0).abs() < 1e-6, "{free}");
    let blocked = stack.blocked_force(100.0) * stack.drive_gain(1.0);
    assert!(
        (blocked / (54e6 * 0.122e-3) - 1.0).abs() < 2.1e-4,
        "{blocked}"
    );
}

/// Dielectric heating P = omega C V0^2 tan(delta) / 2 over h pi D L, with C = eps33 A n_p / t
/// (a stack of n_p plate capacitors in parallel): at 10 V and 10 kHz, 59 K.
#[test]
fn self_heating_at_the_papers_drive() {
    let stack = case_stack();
    let area = std::f64::consts::PI * 0.025f64.powi(2) / 4.0;
    let capacitance = 1700.0 * 8.8541878128e-12 * area * 2440.0 / 1e-4;
    assert!((stack.capacitance / capacitance - 1.0).abs() < 1e-6);
    let power = std::f64::consts::TAU * 1e4 * capacitance * 100.0 * 0.02 / 2.0;
    let rise = power / (10.0 * std::f64::consts::PI * 0.025 * 0.244);
    assert!((stack.temperature_rise(10.0, 1e4) / rise - 1.0).abs() < 1e-9);
    assert!((rise - 59.0).abs() < 1.0, "{rise}");
}

/// In the track: far below the resonance the rod loads the rail like the spring K_A (with
/// the rod's loss, K_A (1 + i eta)); at the
/// quarter-wave resonance its head stiffness vanishes and the rail's receptance is the bare
/// one (within the loss, |K_h| = eta K_A pi / 4 of the rod there against the rail's own
/// dynamic stiffness).
#[test]
fn the_rod_in_the_track_is_a_spring_below_and_nothing_at_its_resonance() {
    let loaded = LoadedProblem::case_study().expect("case study");
    let track =
        TrackModel::build(&loaded.problem.track, None, [50.0, 20_000.0], None).expect("track");
    let bare = &track.lateral_receptance_without_spring;
    let rod = case_stack().rod.expect("rod");
    let with_rod = bare.with_grounded_impedance(|f| rod.head_dynamic_stiffness(f));
    let with_spring = bare.with_grounded_spring(54e6);
    // The rod's static stiffness carries its loss: K_A (1 + i eta).
    let with_lossy_spring =
        bare.with_grounded_impedance(|_| num_complex::Complex64::new(54e6, 54e6 * 0.02));
    let at = |r: &dither_opt::track::Receptance, f: f64| {
        let k = r
            .frequencies
            .iter()
            .position(|&x| x >= f)
            .expect("in the band");
        (r.frequencies[k], r.values[k])
    };
    // At 60 Hz the rod's mass term omega^2 m / 3 is 8e-4 of K_A.
    let (f_low, h_rod) = at(&with_rod, 60.0);
    let (_, h_spring) = at(&with_lossy_spring, 60.0);
    assert!(f_low < 100.0);
    assert!((h_rod / h_spring - 1.0).norm() < 2e-3, "{h_rod} {h_spring}");
    // At the grid point nearest the resonance the rod's head stiffness is a few per cent of
    // K_A at most (the grid is 400 points over 2.6 decades: 1.5 % apart).
    let quarter = rod.quarter_wave_frequency();
    let k = bare
        .frequencies
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - quarter).abs().total_cmp(&(b.1 - quarter).abs()))
        .map(|(k, _)| k)
        .expect("grid");
    let (f, h0) = (bare.frequencies[k], bare.values[k]);
    let stiffness = rod.head_dynamic_stiffness(f);
    assert!(stiffness.norm() < 0.05 * 54e6, "{stiffness} at {f} Hz");
    let h = with_rod.values[k];
    assert!((h / h0 - 1.0).norm() < 0.25, "{h} against {h0} at {f} Hz");
    assert!((with_spring.values[k] / h0 - 1.0).norm() > (h / h0 - 1.0).norm());
}
