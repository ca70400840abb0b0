//! (a) The FE with the supports smeared into a continuous foundation against the closed-form
//! point receptance of an infinite Euler-Bernoulli beam on a damped Winkler foundation.
//!
//! Reference (Hetényi, *Beams on Elastic Foundation*, 1946; Thompson, *Railway Noise and
//! Vibration*, 2009, Sec 3.3): with foundation dynamic stiffness per length s(ω),
//! β⁴ = (s − ρAω²) / (4EI), arg β in (−π/4, π/4], the point receptance is
//! H = 1 / (8 EI β³).

use dither_opt::problem::track::TrackInput;
use dither_opt::track::{log_grid, Direction, RailFe, RailSection};
use nalgebra::Complex;

#[test]
fn smeared_fe_matches_euler_bernoulli_winkler_beam() {
    let mut input = TrackInput::paper_case_study();
    // The closed form has no rail damping: switch the rail loss factor off.
    input.material.loss_factor = 0.0;
    // Euler-Bernoulli limit of the Timoshenko element: shear rigidity κGA → ∞ (rotary
    // inertia ρIω² is negligible below 150 Hz). With the real κ = 0.4 the FE (Timoshenko) lies
    // up to ~6 % above the Euler-Bernoulli value even statically: the deflection length
    // 1/β ≈ 0.8 m is short enough for shear deformation to count.
    let mut section = RailSection::uic60();
    section.shear_coefficient_vertical = 1e4;
    input.section = Some(section);
    let support = input.vertical;
    let mut fe = RailFe::from_input(&input, Direction::Vertical(support), 2000.0)
        .expect("UIC60 is built in");
    fe.smeared = true;
    let grid = log_grid(10.0, 150.0, 60);
    let response = fe.solve(&grid).expect("solves");
    let s = RailSection::uic60();
    let ei = input.material.young_modulus * s.second_moment_vertical;
    let rho_a = input.material.density * s.area;
    let mut worst: (f64, f64) = (0.0, 0.0);
    for (f, h) in grid.iter().zip(response.point()) {
        let omega = 2.0 * std::f64::consts::PI * f;
        let per_length = support.dynamic_stiffness(omega, omega) / input.sleeper_spacing;
        let beta4 = (per_length - Complex::new(rho_a * omega * omega, 0.0)) / (4.0 * ei);
        let beta = beta4.powf(0.25);
        let exact = Complex::new(1.0, 0.0) / (8.0 * ei * beta.powi(3));
        let err = (h.norm() / exact.norm() - 1.0).abs();
        if err > worst.0 {
            worst = (err, *f);
        }
    }
    eprintln!("worst {:.5} at {:.1} Hz", worst.0, worst.1);
    assert!(
        worst.0 < 0.03,
        "largest magnitude error {:.4} at {:.1} Hz",
        worst.0,
        worst.1
    );
}

/// Transfer receptance of the same smeared model against the closed form
/// w(x) = F / (8 EI β³) e^{-βx} (cos βx + sin βx) (Hetényi 1946), at 0.6 m and 1.2 m, within
/// 3 % of the point receptance's magnitude.
#[test]
fn smeared_transfer_matches_winkler_closed_form() {
    let mut input = TrackInput::paper_case_study();
    input.material.loss_factor = 0.0;
    let mut section = RailSection::uic60();
    section.shear_coefficient_vertical = 1e4;
    input.section = Some(section);
    let support = input.vertical;
    let mut fe = RailFe::from_input(&input, Direction::Vertical(support), 2000.0)
        .expect("UIC60 is built in");
    fe.smeared = true;
    let grid = log_grid(10.0, 150.0, 30);
    let s = RailSection::uic60();
    let ei = input.material.young_modulus * s.second_moment_vertical;
    let rho_a = input.material.density * s.area;
    let mut worst: f64 = 0.0;
    for distance in [0.6, 1.2] {
        let (used, transfer) = fe.transfer_receptance(&grid, distance).expect("solves");
        assert!((used - distance).abs() < 1e-12);
        for (f, h) in grid.iter().zip(&transfer.values) {
            let omega = 2.0 * std::f64::consts::PI * f;
            let per_length = support.dynamic_stiffness(omega, omega) / input.sleeper_spacing;
            let beta =
                ((per_length - Complex::new(rho_a * omega * omega, 0.0)) / (4.0 * ei)).powf(0.25);
            let point = Complex::new(1.0, 0.0) / (8.0 * ei * beta.powi(3));
            let bx = beta * used;
            let exact = point * (-bx).exp() * (bx.cos() + bx.sin());
            let err = (h - exact).norm() / point.norm();
            assert!(err < 0.03, "{distance} m, {f:.1} Hz: error {err:.4}");
            worst = worst.max(err);
        }
    }
    eprintln!("transfer worst {worst:.5}");
}
