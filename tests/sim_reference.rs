//! The integrator against models with analytic answers: the one-mode wheel on a rigid rail.

use dither_opt::sim::reference::OneModeWheel;
use dither_opt::sim::stability;
use dither_opt::sim::{simulate, SimOutput, SimSettings};

/// Amplitude of the component at `frequency` (Hz) of the wheel's lateral contact velocity
/// over [t0, t0 + span] (a lock-in over whole periods), m/s.
fn lock_in(out: &SimOutput, frequency: f64, t0: f64, span: f64) -> f64 {
    let h = &out.history;
    let periods = (span * frequency).floor().max(1.0);
    let t1 = t0 + periods / frequency;
    let (mut re, mut im, mut n) = (0.0, 0.0, 0usize);
    for (t, v) in h.time.iter().zip(&h.wheel_lateral_velocity) {
        if *t >= t0 && *t < t1 {
            let phase = std::f64::consts::TAU * frequency * t;
            re += v * phase.cos();
            im += v * phase.sin();
            n += 1;
        }
    }
    2.0 * (re * re + im * im).sqrt() / n as f64
}

fn settings(duration: f64, impulse: f64) -> SimSettings {
    SimSettings {
        duration,
        analysis_window: 0.01,
        initial_impulse: impulse,
        stop_when_steady: false,
        record_modal_accelerations: false,
        history_points: usize::MAX,
        ..SimSettings::default()
    }
}

/// The analytic threshold: squeal exactly when the negative friction damping exceeds the
/// modal damping (linearisation of Eqs 8-9; e.g. Thompson, "Railway Noise and Vibration",
/// 2009, Sec 13.4). Tested 10 % either side of it.
#[test]
fn squeals_exactly_when_friction_damping_exceeds_modal_damping() {
    let model = OneModeWheel::default();
    let threshold = model.friction_damping_ratio();
    assert!(
        threshold > 0.0,
        "the reference law must fall at the operating point"
    );
    squeals_exactly_below(&model, threshold, None, 0.08);
}

/// 10 % below `threshold` (a damping ratio) the one-mode wheel's lock-in amplitude grows
/// over a run of `duration` s and the eigenvalues say squeal; 10 % above it decays and they
/// do not. `memory`: the friction memory's time constant, s.
fn squeals_exactly_below(model: &OneModeWheel, threshold: f64, memory: Option<f64>, duration: f64) {
    let f = model.natural_frequency;
    for (factor, should_grow) in [(0.9, true), (1.1, false)] {
        let mut system = model.system(factor * threshold, 0.0, 1.0);
        system.contact.friction_memory = memory;
        let out = simulate(&system, &model.friction, &settings(duration, 1e-5));
        assert!(out.state.is_physical(), "{}", out.state.describe());
        let early = lock_in(&out, f, 0.005, 0.01);
        let late = lock_in(&out, f, duration - 0.015, 0.01);
        assert_eq!(
            late > early,
            should_grow,
            "memory {memory:?}, damping {factor} x threshold: {early:e} -> {late:e}"
        );
        let report = stability::analyse(&system, &model.friction);
        assert_eq!(report.squeals(), should_grow);
    }
}

/// The envelope's growth rate in the time domain equals the real part of the unstable
/// eigenvalue (to within 5 %, the product's acceptance tolerance; the exact discretisation leaves only
/// the force interpolation error, O((omega h)^2) ~ 1e-4 here).
#[test]
fn growth_rate_matches_unstable_eigenvalue() {
    let model = OneModeWheel::default();
    let zeta = 0.5 * model.friction_damping_ratio();
    let system = model.system(zeta, 0.0, 1.0);
    let report = stability::analyse(&system, &model.friction);
    let sigma = report.eigenvalues[0].growth_rate;
    assert!(sigma > 0.0);
    let out = simulate(&system, &model.friction, &settings(0.04, 1e-6));
    let (t_a, t_b) = (0.005, 0.03);
    let a = lock_in(&out, model.natural_frequency, t_a, 0.005);
    let b = lock_in(&out, model.natural_frequency, t_b, 0.005);
    let measured = (b / a).ln() / (t_b - t_a);
    assert!(
        (measured - sigma).abs() < 0.05 * sigma,
        "time-domain growth {measured:.2} 1/s vs eigenvalue {sigma:.2} 1/s"
    );
}

/// Fast dither quenches the squeal above the velocity amplitude the averaged friction law
/// predicts (Thomsen 1999, J. Sound Vib. 228(5), 1079-1102, Eq for the averaged friction
/// mu_eff = <mu(gamma + (v_d/V) sin phi)>): 10 % below it the wheel still squeals, 10 %
/// above it does not.
#[test]
fn fast_dither_quenches_above_the_averaged_friction_threshold() {
    let model = OneModeWheel::default();
    let zeta = 0.3 * model.friction_damping_ratio();
    let threshold = model.quenching_velocity(zeta);
    let slip = model.creepage * model.speed;
    assert!(
        threshold > 0.1 * slip && threshold < 2.0 * slip,
        "threshold {threshold} m/s"
    );
    let f = model.natural_frequency;
    for (factor, should_grow) in [(0.9, true), (1.1, false)] {
        let system = model.system(zeta, factor * threshold, 10_000.0);
        let out = simulate(&system, &model.friction, &settings(0.1, 1e-4));
        assert!(out.state.is_physical(), "{}", out.state.describe());
        let early = lock_in(&out, f, 0.01, 0.01);
        let late = lock_in(&out, f, 0.085, 0.01);
        assert_eq!(
            late > early,
            should_grow,
            "dither {factor} x {threshold:.4} m/s: {early:e} -> {late:e}"
        );
    }
}

/// Roots of the characteristic polynomial `c[0] s^n + ... + c[n]` (eigenvalues of its
/// companion matrix).
fn polynomial_roots(c: &[f64]) -> Vec<nalgebra::Complex<f64>> {
    let n = c.len() - 1;
    let mut companion = nalgebra::DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        companion[(0, j)] = -c[j + 1] / c[0];
    }
    for i in 1..n {
        companion[(i, i - 1)] = 1.0;
    }
    companion.complex_eigenvalues().iter().copied().collect()
}

/// `a * b` for polynomials in descending powers.
fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The track's share in the instability. A wheel mode and one lateral rail mode joined by
/// the linearised friction force `F = c_f (v_rail - v_wheel)`, `c_f = N mu'(gamma) / V`
/// (Eqs 8-9): the characteristic equation is `1 + c_f (Y_w(s) + Y_r(s)) = 0` with
/// `Y(s) = phi^2 s / (s^2 + 2 zeta omega s + omega^2)`, a quartic; its roots (closed form
/// up to the quartic's solution) must be the stability module's eigenvalues. The rail below
/// is made as mobile as the case study's FE track is at the (2,0) mode (|c_f| Re Y_r about
/// 1.2): then `c_f / (1 + c_f Y_r)` has a positive real part, the wheel mode that squeals on
/// a rigid rail is stable, and the rail mode grows instead: the mechanism that the case
/// study's note describes.
#[test]
fn rail_mobility_enters_as_in_the_characteristic_equation() {
    use dither_opt::contact::FrictionLaw;
    use dither_opt::sim::Oscillator;
    let model = OneModeWheel::default();
    let wheel_damping = 1e-4;
    let rigid = model.system(wheel_damping, 0.0, 1.0);
    let rigid_growth = stability::analyse(&rigid, &model.friction).eigenvalues[0].growth_rate;
    assert!(
        rigid_growth > 0.0,
        "the reference must squeal on a rigid rail"
    );

    let c_f = model.normal_force * model.friction.slope(model.creepage) / model.speed;
    let omega_w = std::f64::consts::TAU * model.natural_frequency;
    // A rail mode tuned just below the wheel mode, heavily damped like a pad-damped rail,
    // with its mobility's real part at omega_w set to 1.2 / |c_f|.
    let (omega_r, zeta_r) = (0.8 * omega_w, 0.3);
    let shape_sq =
        |s: nalgebra::Complex<f64>| s / (s * s + 2.0 * zeta_r * omega_r * s + omega_r * omega_r);
    let unit = shape_sq(nalgebra::Complex::new(0.0, omega_w)).re;
    let phi_r_sq = 1.2 / c_f.abs() / unit;
    let mut coupled = rigid.clone();
    coupled.track = vec![Oscillator {
        natural_frequency: omega_r / std::f64::consts::TAU,
        damping_ratio: zeta_r,
        lateral: phi_r_sq.sqrt(),
        vertical: 0.0,
        dither_input: 0.0,
    }];
    let report = stability::analyse(&coupled, &model.friction);

    let phi_w_sq = 1.0 / model.modal_mass;
    let d_w = [1.0, 2.0 * wheel_damping * omega_w, omega_w * omega_w];
    let d_r = [1.0, 2.0 * zeta_r * omega_r, omega_r * omega_r];
    // D_w D_r + c_f s (phi_w^2 D_r + phi_r^2 D_w) = 0.
    let mut quartic = poly_mul(&d_w, &d_r);
    let coupling = poly_mul(&[c_f, 0.0], &{
        let mut sum = [0.0; 3];
        for k in 0..3 {
            sum[k] = phi_w_sq * d_r[k] + phi_r_sq * d_w[k];
        }
        sum
    });
    for (k, c) in coupling.iter().enumerate() {
        quartic[k + 1] += c;
    }
    let roots = polynomial_roots(&quartic);
    for root in roots.iter().filter(|r| r.im > 0.0) {
        let nearest = report
            .eigenvalues
            .iter()
            .map(|e| {
                let lambda =
                    nalgebra::Complex::new(e.growth_rate, std::f64::consts::TAU * e.frequency);
                (lambda - root).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6 * root.norm(),
            "root {root} of the quartic is not an eigenvalue (nearest {nearest})"
        );
    }
    // The wheel branch (the root nearest i omega_w) is stabilised; the instability moves to
    // the rail branch, which grows because |c_f| Re Y_r > 1 there: the rail-dominated
    // eigenvalues of the case study.
    let wheel_branch = roots
        .iter()
        .filter(|r| r.im > 0.0)
        .min_by(|a, b| {
            let d = |r: &nalgebra::Complex<f64>| (r - nalgebra::Complex::new(0.0, omega_w)).norm();
            d(a).total_cmp(&d(b))
        })
        .expect("a complex pair");
    assert!(
        wheel_branch.re < 0.0,
        "wheel branch {wheel_branch} should be stable (rigid rail: +{rigid_growth:.1} 1/s)"
    );
    let rail_branch = roots
        .iter()
        .find(|r| r.im > 0.0 && *r != wheel_branch)
        .expect("two complex pairs");
    assert!(
        rail_branch.re > 0.0,
        "rail branch {rail_branch} should grow"
    );
}

// Friction memory (src/contact/memory.rs).

/// The damping ratio at which the one-mode wheel on a rigid rail is neutrally stable when
/// the friction lags by `tau`: with `g = 2 omega zeta_f` (zeta_f the friction's negative
/// damping ratio) the characteristic polynomial is
/// `tau s^3 + (1 + 2 zeta omega tau) s^2 + (2 zeta omega + omega^2 tau - g) s + omega^2`,
/// and the Routh-Hurwitz condition `a2 a1 > a3 a0` gives neutral stability at
/// `g = 2 zeta omega [1 + omega^2 tau^2 / (1 + 2 zeta omega tau)]`, solved for zeta by
/// fixed-point iteration (a contraction: the bracket is ~1 + (omega tau)^2).
fn lagged_threshold(model: &OneModeWheel, tau: f64) -> f64 {
    let omega = std::f64::consts::TAU * model.natural_frequency;
    let zeta_f = model.friction_damping_ratio();
    let mut zeta = zeta_f;
    for _ in 0..200 {
        zeta = zeta_f / (1.0 + (omega * tau).powi(2) / (1.0 + 2.0 * zeta * omega * tau));
    }
    zeta
}

/// With friction memory the one-mode wheel squeals exactly below the Routh-Hurwitz
/// threshold of the lagged law (see [`lagged_threshold`]), tested 10 % either side in the
/// time domain and by the eigenvalues. tau = 1/omega halves the threshold, so the memory's
/// effect is far larger than the tolerance.
#[test]
fn memory_squeals_exactly_below_the_routh_hurwitz_threshold() {
    let model = OneModeWheel::default();
    let omega = std::f64::consts::TAU * model.natural_frequency;
    let tau = 1.0 / omega;
    let threshold = lagged_threshold(&model, tau);
    let ratio = threshold / model.friction_damping_ratio();
    assert!((0.45..0.55).contains(&ratio), "threshold ratio {ratio}");
    squeals_exactly_below(&model, threshold, Some(tau), 0.12);
    // Between the two: the eigenvalue's real part crosses zero at the threshold.
    let mut system = model.system(threshold, 0.0, 1.0);
    system.contact.friction_memory = Some(tau);
    let sigma = stability::analyse(&system, &model.friction).eigenvalues[0].growth_rate;
    assert!(
        sigma.abs() < 1e-6 * omega,
        "growth at the threshold {sigma} 1/s"
    );
}

/// With memory, the time-domain growth rate still equals the unstable eigenvalue's real
/// part (5 %, the product's acceptance tolerance), and a memory far shorter than the period gives back
/// the instantaneous law's eigenvalue.
#[test]
fn memory_growth_rate_matches_eigenvalue_and_vanishing_memory_is_instantaneous() {
    let model = OneModeWheel::default();
    let omega = std::f64::consts::TAU * model.natural_frequency;
    let zeta = 0.5 * lagged_threshold(&model, 0.5 / omega);
    let mut system = model.system(zeta, 0.0, 1.0);
    let instantaneous = stability::analyse(&system, &model.friction).eigenvalues[0].clone();
    system.contact.friction_memory = Some(1e-4 / omega);
    let short = stability::analyse(&system, &model.friction).eigenvalues[0].clone();
    assert!(
        (short.growth_rate - instantaneous.growth_rate).abs() < 1e-3 * instantaneous.growth_rate,
        "{} vs {} 1/s",
        short.growth_rate,
        instantaneous.growth_rate
    );
    system.contact.friction_memory = Some(0.5 / omega);
    let report = stability::analyse(&system, &model.friction);
    let sigma = report.eigenvalues[0].growth_rate;
    assert!(sigma > 0.0 && sigma < 0.9 * instantaneous.growth_rate);
    let out = simulate(&system, &model.friction, &settings(0.06, 1e-6));
    let (t_a, t_b) = (0.01, 0.045);
    let a = lock_in(&out, model.natural_frequency, t_a, 0.005);
    let b = lock_in(&out, model.natural_frequency, t_b, 0.005);
    let measured = (b / a).ln() / (t_b - t_a);
    assert!(
        (measured - sigma).abs() < 0.05 * sigma,
        "memory: time-domain growth {measured:.2} 1/s vs eigenvalue {sigma:.2} 1/s"
    );
}
