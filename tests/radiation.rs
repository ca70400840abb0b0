//! Radiation (Eq 14) against closed forms of the baffled-plane Rayleigh integral.
//!
//! References:
//! - Kinsler, Frey, Coppens & Sanders, "Fundamentals of Acoustics", 4th ed. (2000), Sec 7.4:
//!   on-axis pressure of a baffled circular piston, P(z) = ρ₀c₀U₀ [e^{−ikz} − e^{−ik√(z²+a²)}],
//!   |P| = 2ρ₀c₀U₀ |sin(½k(√(z²+a²) − z))|, and its far-field directivity 2J₁(ka sinφ)/(ka sinφ).
//!   The annulus b ≤ r ≤ a follows from the same integral (∫ e^{−ikR}/R dS = 2π∫e^{−ikR}dR on
//!   axis): P = ρ₀ A (e^{−ikR_b} − e^{−ikR_a})/(ik) for a face acceleration amplitude A.
//! - Far field of a face moving as W(r) cos(nθ): the Jacobi–Anger expansion gives
//!   p = ρ₀ A e^{−ikR₀}/R₀ · iⁿ cos(nψ) ∫ W(r) Jₙ(k r sinφ) r dr (Pierce, "Acoustics" (1989),
//!   Sec 5.8, for n = 0; Jₙ from Bessel's integral, Abramowitz & Stegun 9.1.21).

use std::f64::consts::PI;

use dither_opt::radiation::{Air, Complex, FaceMesh, ModeFace, RadiationError, Radiator, Receiver};

fn rigid(inner: f64, outer: f64, n: u32) -> ModeFace {
    ModeFace {
        nodal_diameters: n,
        radii: vec![inner, outer],
        axial: vec![1.0, 1.0],
    }
}

fn on_axis(z: f64) -> Receiver {
    Receiver {
        position: [0.0, z, 0.0],
    }
}

/// Exact on-axis pressure per unit acceleration of a baffled annulus b ≤ r ≤ a (Kinsler
/// Sec 7.4; b = 0 is the piston).
fn annulus_on_axis(air: &Air, b: f64, a: f64, z: f64, f: f64) -> Complex<f64> {
    let k = 2.0 * PI * f / air.speed_of_sound;
    let e = |r: f64| Complex::new(0.0, -k * r).exp();
    let rb = (z * z + b * b).sqrt();
    let ra = (z * z + a * a).sqrt();
    (e(rb) - e(ra)) * air.density / Complex::new(0.0, k)
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

#[test]
fn piston_on_axis_matches_closed_form_near_and_far() {
    let air = Air::default();
    let a = 0.3;
    let mut checked = 0;
    for &f in &[500.0, 2000.0, 5000.0] {
        let k = 2.0 * PI * f / air.speed_of_sound;
        for &z in &[0.05, 0.15, 0.4, 1.0, 3.0, 7.5] {
            let rad =
                Radiator::new(&[rigid(0.0, a, 0)], 0.0, a, &on_axis(z), &air, 48e3, f).unwrap();
            assert!(rad.mesh().largest_element_size() < air.speed_of_sound / (6.0 * f));
            let h = rad.transfer(0, f).unwrap();
            let exact = annulus_on_axis(&air, 0.0, a, z, f);
            // The textbook modulus form, as a check of the complex form.
            let modulus = 2.0 * air.density * air.speed_of_sound / (2.0 * PI * f)
                * (0.5 * k * ((z * z + a * a).sqrt() - z)).sin().abs();
            assert!((exact.norm() - modulus).abs() < 1e-9 * modulus.max(1e-12));
            // Near an on-axis null (½k(R_a − z) = mπ, m ≥ 1) the level is ill-conditioned:
            // compare only more than 0.3 rad away from one.
            let x = 0.5 * k * ((z * z + a * a).sqrt() - z);
            let m = (x / PI).round();
            if m >= 1.0 && (x - m * PI).abs() < 0.3 {
                continue;
            }
            let err = (db(h.norm()) - db(modulus)).abs();
            println!(
                "f {f} z {z}: {:.4} vs {:.4} dB, err {err:.4} dB",
                db(h.norm()),
                db(modulus)
            );
            assert!(err < 1.0, "f = {f} Hz, z = {z} m: {err} dB");
            checked += 1;
        }
    }
    assert!(checked >= 12, "only {checked} points away from nulls");
}

#[test]
fn annulus_on_axis_matches_closed_form_to_a_fraction_of_a_db() {
    // A wheel-like face: web from 0.1 m to the rim at 0.46 m.
    let air = Air::default();
    let (b, a) = (0.1, 0.46);
    let mut worst: f64 = 0.0;
    for &f in &[365.0, 1000.0, 3000.0] {
        for &z in &[0.2, 1.0, 6.75] {
            let rad = Radiator::new(&[rigid(b, a, 0)], b, a, &on_axis(z), &air, 48e3, f).unwrap();
            let h = rad.transfer(0, f).unwrap();
            let exact = annulus_on_axis(&air, b, a, z, f);
            // Relative to the largest on-axis pressure of the face (2ρ₀/k), so that nulls
            // do not blow the error up.
            let scale = 2.0 * air.density * air.speed_of_sound / (2.0 * PI * f);
            let rel = (h - exact).norm() / scale;
            worst = worst.max(rel);
            // Midpoint rule on elements below λ/6: the phase kR changes by up to kh < π/3
            // across an element, and the midpoint value misses the element's integral of
            // e^{−ikR} by up to (kh)²/24 ≈ 4.6 % (about 0.4 dB).
            assert!(rel < 0.046, "f = {f} Hz, z = {z} m: relative error {rel}");
        }
    }
    println!("worst relative complex error {worst:.2e}");
}

/// Jₙ(x) from Bessel's integral (Abramowitz & Stegun 9.1.21), trapezoid rule over a full
/// period (exponentially convergent for this periodic integrand).
fn bessel_j(n: u32, x: f64) -> f64 {
    let m = 256;
    let h = 2.0 * PI / m as f64;
    (0..m)
        .map(|j| {
            let t = j as f64 * h;
            (n as f64 * t - x * t.sin()).cos()
        })
        .sum::<f64>()
        * h
        / (2.0 * PI)
}

/// Far-field pressure per unit acceleration of a face W = 1 on b ≤ r ≤ a moving as cos(nθ).
fn far_field(air: &Air, b: f64, a: f64, n: u32, position: [f64; 3], f: f64) -> Complex<f64> {
    let k = 2.0 * PI * f / air.speed_of_sound;
    let r0 = (position.iter().map(|x| x * x).sum::<f64>()).sqrt();
    let u = [position[0] / r0, position[1] / r0, position[2] / r0];
    let s = (u[0] * u[0] + u[2] * u[2]).sqrt();
    // Element at (r sin θ, 0, −r cos θ): u·e = r s cos(θ − ψ) with s sin ψ = uₓ, s cos ψ = −u_z.
    let psi = u[0].atan2(-u[2]);
    let steps = 2000;
    let h = (a - b) / steps as f64;
    let integrand = |r: f64| bessel_j(n, k * r * s) * r;
    let mut integral = integrand(b) + integrand(a);
    for i in 1..steps {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        integral += w * integrand(b + i as f64 * h);
    }
    integral *= h / 3.0;
    Complex::new(0.0, -k * r0).exp()
        * Complex::new(0.0, 1.0).powu(n)
        * (air.density / r0)
        * (n as f64 * psi).cos()
        * integral
}

/// The far-field test direction, off-axis in both x and z so that ψ and the sign of θ
/// matter: its unit vector, the point 2 km out along it, and that point as a receiver.
fn far_receiver() -> ([f64; 3], [f64; 3], Receiver) {
    let dir = [0.35, 0.8, -0.48];
    let norm = dir.iter().map(|x| x * x).sum::<f64>().sqrt();
    let unit = dir.map(|x| x / norm);
    let position = unit.map(|x| x * 2000.0);
    (unit, position, Receiver { position })
}

#[test]
fn far_field_matches_bessel_directivity_with_nodal_diameters() {
    let air = Air::default();
    let (b, a) = (0.1, 0.46);
    let (_, position, receiver) = far_receiver();
    for &(n, inner, f) in &[
        (0, 0.0, 1500.0),
        (2, b, 1500.0),
        (3, b, 800.0),
        (1, b, 2500.0),
    ] {
        let rad = Radiator::new(&[rigid(inner, a, n)], inner, a, &receiver, &air, 48e3, f).unwrap();
        let h = rad.transfer(0, f).unwrap();
        let exact = far_field(&air, inner, a, n, position, f);
        let err_db = (db(h.norm()) - db(exact.norm())).abs();
        let phase = (h / exact).arg().abs();
        println!(
            "n {n} f {f}: {:.3e} vs {:.3e}, {err_db:.4} dB, phase {phase:.4}",
            h.norm(),
            exact.norm()
        );
        // Far-field (Fraunhofer) approximation error at R₀ = 2 km: phase k a²/(2R₀) < 2e-3
        // rad (it is amplified where the face's contributions cancel, as for n = 2 here:
        // 0.1 rad at R₀ = 200 m, 0.01 rad at 2 km); the 1/R spread across the face
        // a/R₀ = 0.02 %. The mesh (elements < λ/6) misses
        // each element's integral by up to (kh)²/24 ≈ 4.6 %; in a side lobe, where the
        // face's contributions largely cancel, that grows: 1 dB is the brief's bound for
        // λ/6 elements.
        assert!(err_db < 1.0, "n = {n}: {err_db} dB");
        assert!(phase < 0.2, "n = {n}: phase {phase} rad");
        // Four times finer in both directions: the mesh error falls 16-fold, and what is
        // left is the far-field approximation itself.
        let m = rad.mesh();
        let fine = FaceMesh::new(inner, a, 4 * m.rings(), 4 * m.segments()).unwrap();
        let rad = Radiator::with_mesh(&[rigid(inner, a, n)], fine, &receiver, &air, 48e3).unwrap();
        let h = rad.transfer(0, f).unwrap();
        let err_fine = (db(h.norm()) - db(exact.norm())).abs();
        let phase_fine = (h / exact).arg().abs();
        println!("  fine mesh: {err_fine:.4} dB, phase {phase_fine:.4}");
        assert!(err_fine < 0.05, "n = {n}: fine mesh {err_fine} dB");
        assert!(
            phase_fine < 0.03,
            "n = {n}: fine mesh phase {phase_fine} rad"
        );
    }
}

/// The pass-by's far field of the baffled face (`BaffledFarField`, tables in u = k sin θ by
/// Miller's recurrence) against the closed form above (Bessel's integral, Simpson in r) and
/// against the discretised Rayleigh integral at 2 km on a fine mesh, cos and sin members.
/// Tolerance 0.05 dB and 0.01 rad: the table's cubic interpolation in u errs by O((Δu a)⁴)
/// = 1e-4 relative (Δu a = 0.1), the closed form's quadrature far less.
#[test]
fn pass_by_far_field_matches_the_bessel_closed_form_and_the_rayleigh_sum() {
    use dither_opt::radiation::{BaffledFarField, ModalFarField};
    use dither_opt::wheel::PairMember;
    let air = Air::default();
    let (b, a) = (0.1, 0.46);
    let (unit, position, receiver) = far_receiver();
    let r0 = 2000.0;
    for &(n, inner, f) in &[
        (0, 0.0, 1500.0),
        (2, b, 1500.0),
        (3, b, 800.0),
        (1, b, 2500.0),
    ] {
        let field =
            BaffledFarField::new(&[rigid(inner, a, n)], &[], inner, a, &air, 5000.0).unwrap();
        let k = 2.0 * PI * f / air.speed_of_sound;
        let c = field.coefficient(0, f, unit) * Complex::new(0.0, -k * r0).exp() / r0;
        let exact = far_field(&air, inner, a, n, position, f);
        let err_db = (db(c.norm()) - db(exact.norm())).abs();
        let phase = (c / exact).arg().abs();
        assert!(
            err_db < 0.05 && phase < 0.01,
            "n = {n}: {err_db} dB, {phase} rad"
        );
        let fine = FaceMesh::automatic(inner, a, &air, 4.0 * f, n).unwrap();
        let rad = Radiator::with_mesh(&[rigid(inner, a, n)], fine, &receiver, &air, 48e3).unwrap();
        let h = rad.transfer(0, f).unwrap();
        let err_sum = (db(c.norm()) - db(h.norm())).abs();
        assert!(err_sum < 0.1, "n = {n}: {err_sum} dB from the Rayleigh sum");
        // The sin partner: W(r) sin(n θ') with θ' = −θ, i.e. −sin(n ψ) in place of cos(n ψ).
        if n >= 1 {
            let partner = BaffledFarField::new(
                &[rigid(inner, a, n)],
                &[PairMember::Sin],
                inner,
                a,
                &air,
                5000.0,
            )
            .unwrap();
            let psi = unit[0].atan2(-unit[2]);
            let ratio = partner.coefficient(0, f, unit) / field.coefficient(0, f, unit);
            let expected = -(n as f64 * psi).sin() / (n as f64 * psi).cos();
            assert!((ratio.re - expected).abs() < 1e-9 * expected.abs().max(1.0));
        }
    }
    // Behind the baffle the model radiates nothing.
    let field = BaffledFarField::new(&[rigid(0.0, a, 0)], &[], 0.0, a, &air, 5000.0).unwrap();
    assert_eq!(field.coefficient(0, 1000.0, [0.0, -1.0, 0.0]).norm(), 0.0);
}

#[test]
fn two_nodal_diameter_mode_is_silent_on_axis() {
    let air = Air::default();
    let face = ModeFace {
        nodal_diameters: 2,
        radii: vec![0.1, 0.3, 0.46],
        axial: vec![0.0, 0.5, 1.0],
    };
    let axisymmetric = ModeFace {
        nodal_diameters: 0,
        ..face.clone()
    };
    let rad = Radiator::new(
        &[face, axisymmetric],
        0.1,
        0.46,
        &on_axis(6.75),
        &air,
        48e3,
        2000.0,
    )
    .unwrap();
    for &f in &[365.0, 1200.0, 2000.0] {
        let h2 = rad.transfer(0, f).unwrap().norm();
        let h0 = rad.transfer(1, f).unwrap().norm();
        assert!(
            h2 < 1e-9 * h0,
            "f = {f}: n = 2 gives {h2}, n = 0 gives {h0}"
        );
    }
    // And in the time domain.
    let fs = 48e3;
    let n = 4800;
    let mut acc = vec![0.0; 2 * n];
    for i in 0..n {
        let s = (2.0 * PI * 365.0 * i as f64 / fs).sin();
        acc[i] = s;
        acc[n + i] = 0.0;
    }
    let p = rad.pressure(&acc, n).unwrap();
    let peak = p.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let h0 = rad.transfer(1, 365.0).unwrap().norm();
    assert!(peak < 1e-9 * h0, "n = 2 on axis: {peak} Pa");
}

/// Steady amplitude and phase (complex amplitude of e^{iωt}) of `p` over `range` by least
/// squares on cos and sin.
fn complex_amplitude(p: &[f64], fs: f64, f: f64, range: std::ops::Range<usize>) -> Complex<f64> {
    let (mut cc, mut ss, mut cs, mut pc, mut ps) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in range {
        let (s, c) = (2.0 * PI * f * i as f64 / fs).sin_cos();
        cc += c * c;
        ss += s * s;
        cs += c * s;
        pc += p[i] * c;
        ps += p[i] * s;
    }
    let det = cc * ss - cs * cs;
    let a = (pc * ss - ps * cs) / det; // cos coefficient
    let b = (ps * cc - pc * cs) / det; // sin coefficient
                                       // a cos + b sin = Re{(a − ib) e^{iωt}}
    Complex::new(a, -b)
}

#[test]
fn sine_acceleration_of_a_piston_gives_the_closed_form_steady_pressure() {
    let air = Air::default();
    let a = 0.3;
    let fs = 100e3;
    let n = 20_000;
    for &(f, z) in &[(1000.0, 0.5), (3000.0, 7.5), (6000.0, 0.2)] {
        let rad = Radiator::new(&[rigid(0.0, a, 0)], 0.0, a, &on_axis(z), &air, fs, f).unwrap();
        let acc: Vec<f64> = (0..n)
            .map(|i| (2.0 * PI * f * i as f64 / fs).sin())
            .collect();
        let p = rad.pressure(&acc, n).unwrap();
        // Steady once the farthest element (the rim) has arrived.
        let rim = ((z * z + a * a).sqrt() / air.speed_of_sound * fs).ceil() as usize + 10;
        let measured = complex_amplitude(&p, fs, f, rim..n);
        // q̈ = sin ωt = Re{−i e^{iωt}}.
        let exact = annulus_on_axis(&air, 0.0, a, z, f) * Complex::new(0.0, -1.0);
        let err_db = (db(measured.norm()) - db(exact.norm())).abs();
        // Against the mesh's own exact transfer: isolates the fractional-delay error.
        let own = rad.transfer(0, f).unwrap() * Complex::new(0.0, -1.0);
        let interp = (measured - own).norm() / own.norm();
        println!("f {f} z {z}: {err_db:.4} dB vs closed form; {interp:.2e} vs own transfer");
        assert!(err_db < 1.0, "f = {f}, z = {z}: {err_db} dB");
        // 6-point Lagrange at f/fs <= 0.06: complex error < 2e-5 per element delay (it grows
        // as (ωΔt)⁶); 1e-3 leaves room for the sine fit over a non-integer number of periods.
        assert!(interp < 1e-3, "f = {f}, z = {z}: {interp}");
        // Nothing before the first arrival.
        let first = rad.first_arrival_sample();
        assert!(p[..first].iter().all(|&x| x == 0.0));
        assert!(first as f64 <= z / air.speed_of_sound * fs);
    }
}

#[test]
fn retardation_is_exact_to_a_fraction_of_a_sample() {
    // A small piston far away is a point source: p(t) = ρ₀ S a(t − z/c₀)/(2π z). The delay is
    // 100.37 samples, so the fractional part is exercised.
    let air = Air::default();
    let fs = 10e3;
    let z = 100.37 * air.speed_of_sound / fs;
    let a = 0.005;
    let rad = Radiator::new(&[rigid(0.0, a, 0)], 0.0, a, &on_axis(z), &air, fs, 2000.0).unwrap();
    // A smooth pulse: one period of a raised cosine, 2 ms long, centred at 5 ms.
    let pulse = |t: f64| {
        let x = (t - 5e-3) / 2e-3;
        if x.abs() < 0.5 {
            0.5 * (1.0 + (2.0 * PI * x).cos())
        } else {
            0.0
        }
    };
    let n = 400;
    let acc: Vec<f64> = (0..n).map(|i| pulse(i as f64 / fs)).collect();
    let p = rad.pressure(&acc, n).unwrap();
    let area = PI * a * a;
    let peak = air.density * area / (2.0 * PI * z);
    let mut worst: f64 = 0.0;
    for (i, &pi) in p.iter().enumerate() {
        let t = i as f64 / fs;
        let exact = peak * pulse(t - z / air.speed_of_sound);
        worst = worst.max((pi - exact).abs() / peak);
    }
    println!("worst pulse error {worst:.2e} of the peak");
    // A 2 ms pulse at 10 kHz has most energy below 1 kHz (f/fs = 0.1): 6-point Lagrange
    // errors are < 1e-3 there; a whole-sample error in the delay would give ~ 0.15.
    assert!(worst < 2e-3, "{worst}");
}

#[test]
fn steady_time_domain_agrees_with_transfer_for_a_wheel_receiver() {
    // Several modes at the case-study receiver: the superposition is linear and each mode's
    // filter reproduces its exact transfer.
    let air = Air::default();
    let receiver = Receiver {
        position: [0.0, 6.75, 1.04],
    };
    let faces = [
        ModeFace {
            nodal_diameters: 2,
            radii: vec![0.1, 0.46],
            axial: vec![0.0, 0.2],
        },
        ModeFace {
            nodal_diameters: 0,
            radii: vec![0.1, 0.3, 0.46],
            axial: vec![0.05, -0.1, 0.15],
        },
        ModeFace {
            nodal_diameters: 5,
            radii: vec![0.1, 0.46],
            axial: vec![0.0, 0.3],
        },
    ];
    let fs = 50e3;
    let n = 25_000;
    let rad = Radiator::new(&faces, 0.1, 0.46, &receiver, &air, fs, 5000.0).unwrap();
    let freqs = [365.0, 1100.0, 4200.0];
    let mut acc = vec![0.0; 3 * n];
    for (m, &f) in freqs.iter().enumerate() {
        for i in 0..n {
            acc[m * n + i] = (2.0 * PI * f * i as f64 / fs).cos();
        }
    }
    let p = rad.pressure(&acc, n).unwrap();
    for (m, &f) in freqs.iter().enumerate() {
        let measured = complex_amplitude(&p, fs, f, 2000..n);
        let own = rad.transfer(m, f).unwrap(); // q̈ = cos ωt = Re{e^{iωt}}
        let rel = (measured - own).norm() / own.norm();
        println!("mode {m} f {f}: |H| {:.3e}, rel {rel:.2e}", own.norm());
        assert!(rel < 2e-3, "mode {m}: {rel}");
    }
}

/// A record that starts in the middle of a steady vibration (the analysis window of a run):
/// from [`Radiator::settled_sample`] on, its pressure is that of the same vibration with its
/// history (the retarded sum is linear and causal: every element's delay is inside the
/// record from there on), to FFT rounding; before it, the nearest elements are heard
/// without the rest of the face, and for a (2,0) face abreast of the wheel, where the
/// steady field nearly cancels, that start-up is several times the steady pressure.
#[test]
fn settled_sample_is_where_the_cut_record_agrees_with_its_history() {
    let air = Air::default();
    let receiver = Receiver {
        position: [0.0, 6.75, 1.04],
    };
    let face = ModeFace {
        nodal_diameters: 2,
        radii: vec![0.1, 0.46],
        axial: vec![0.0, 0.2],
    };
    let fs = 50e3;
    let f = 350.0;
    let rad = Radiator::new(&[face], 0.1, 0.46, &receiver, &air, fs, 5000.0).unwrap();
    let settled = rad.settled_sample();
    assert_eq!(settled, rad.first_arrival_sample() + rad.filter_taps() - 1);
    let (n, history) = (5000, 2000);
    let tone = |i: usize| (2.0 * PI * f * i as f64 / fs).cos();
    let long: Vec<f64> = (0..n + history).map(tone).collect();
    let with_history = rad.pressure(&long, n + history).unwrap();
    let cut = rad.pressure(&long[history..], n).unwrap();
    let steady = rad.transfer(0, f).unwrap().norm();
    let worst_settled = (settled..n)
        .map(|i| (cut[i] - with_history[history + i]).abs())
        .fold(0.0, f64::max);
    println!(
        "settled at {settled}: worst difference {:.1e} of |H|",
        worst_settled / steady
    );
    assert!(worst_settled < 1e-9 * steady, "{worst_settled}");
    let burst = cut[..settled].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("start-up peak {:.2} x the steady amplitude", burst / steady);
    assert!(burst > 1.5 * steady, "start-up {burst} vs steady {steady}");
}

#[test]
fn bad_inputs_are_errors() {
    let air = Air::default();
    let face = rigid(0.1, 0.46, 0);
    let behind = Receiver {
        position: [0.0, -1.0, 0.0],
    };
    assert!(matches!(
        Radiator::new(
            std::slice::from_ref(&face),
            0.1,
            0.46,
            &behind,
            &air,
            48e3,
            1000.0
        ),
        Err(RadiationError::Input { .. })
    ));
    // The face reaches beyond the profile.
    assert!(matches!(
        Radiator::new(
            std::slice::from_ref(&face),
            0.05,
            0.46,
            &on_axis(1.0),
            &air,
            48e3,
            1000.0
        ),
        Err(RadiationError::Profile { mode: 0, .. })
    ));
    let rad = Radiator::new(&[face], 0.1, 0.46, &on_axis(1.0), &air, 48e3, 1000.0).unwrap();
    assert!(matches!(
        rad.pressure(&[0.0; 10], 11),
        Err(RadiationError::Length { .. })
    ));
    assert!(FaceMesh::new(0.3, 0.2, 4, 8).is_err());
}

#[test]
#[ignore = "timing: run alone with --ignored --nocapture"]
fn forty_modes_hundred_thousand_samples_timing() {
    let air = Air::default();
    let faces: Vec<ModeFace> = (0..40)
        .map(|m| ModeFace {
            nodal_diameters: (m % 8) as u32,
            radii: vec![0.1, 0.46],
            axial: vec![0.0, 0.1],
        })
        .collect();
    let receiver = Receiver {
        position: [0.0, 6.75, 1.04],
    };
    let fs = 200e3;
    let t0 = std::time::Instant::now();
    let rad = Radiator::new(&faces, 0.1, 0.46, &receiver, &air, fs, 12_500.0).unwrap();
    let build = t0.elapsed();
    let n = 100_000;
    let acc: Vec<f64> = (0..40 * n)
        .map(|i| ((i % 977) as f64 * 0.01).sin())
        .collect();
    // The least of five runs: the machine is shared.
    let mut run = std::time::Duration::MAX;
    let mut p = Vec::new();
    for _ in 0..5 {
        let t1 = std::time::Instant::now();
        p = rad.pressure(&acc, n).unwrap();
        run = run.min(t1.elapsed());
    }
    println!(
        "mesh {} x {}, {} taps, build {build:?}, pressure {run:?}, p[n-1] = {}",
        rad.mesh().rings(),
        rad.mesh().segments(),
        rad.filter_taps(),
        p[n - 1]
    );
}

#[test]
fn case_study_receiver_in_wheel_coordinates() {
    use dither_opt::problem::{radiation::RadiationInput, LoadedProblem, Problem};
    let loaded = LoadedProblem::case_study().unwrap();
    let input = &loaded.problem.radiation;
    let rolling_radius = loaded.problem.wheel.rolling_radius;
    let r = dither_opt::radiation::Receiver::from_input(input, rolling_radius);
    // Paper Sec 2: 7.5 m from the track centre, 1.5 m above the rail head; face 0.75 m
    // out; wheel centre one rolling radius (0.46 m) above the rail head.
    let expected = [0.0, 7.5 - 0.75, 1.5 - 0.46];
    for (a, b) in r.position.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{:?}", r.position);
    }
    assert_eq!(Air::from_input(input), Air::default());
    // ISO 3095 default height when the key is left out.
    let default = RadiationInput::default();
    assert_eq!(default.receiver_height, 1.2);
    assert_eq!(default.band_hz, [50.0, 12_500.0]);
    // A receiver inside the face position is refused by validation.
    let mut bad: Problem = loaded.problem.clone();
    bad.radiation.lateral_distance = 0.5;
    let violations = bad.validate();
    assert!(
        violations
            .iter()
            .any(|v| v.field == "radiation.lateral_distance"),
        "{violations:?}"
    );
    // The receiver radiator builds at the case-study position.
    let rad = Radiator::new(
        &[rigid(0.1, 0.46, 2)],
        0.1,
        0.46,
        &r,
        &Air::from_input(input),
        200e3,
        5000.0,
    )
    .unwrap();
    assert!(rad.nearest_distance() > 6.7);
}

#[test]
fn radiation_section_parses_weighting_and_mesh() {
    use dither_opt::metrics::Weighting;
    use dither_opt::problem::radiation::RadiationInput;
    let input: RadiationInput =
        toml::from_str("weighting = \"Z\"\nrings = 40\nsegments = 300\n").unwrap();
    assert_eq!(input.weighting, Weighting::Z);
    assert_eq!((input.rings, input.segments), (Some(40), Some(300)));
    assert_eq!(input.lateral_distance, 7.5);
    // The file's mesh is used where given; the band top sets the rest.
    let mesh = FaceMesh::from_input(&input, 0.1, 0.46, 2).unwrap();
    assert_eq!((mesh.rings(), mesh.segments()), (40, 300));
    let auto = FaceMesh::from_input(&RadiationInput::default(), 0.1, 0.46, 2).unwrap();
    assert!(auto.largest_element_size() < 343.0 / (6.0 * 12_500.0));
    let rad =
        Radiator::from_input(&input, &[rigid(0.1, 0.46, 2)], &[], [0.1, 0.46], 0.46, 48e3).unwrap();
    assert_eq!(rad.mesh(), &mesh);
    assert!(toml::from_str::<RadiationInput>("weighting = \"C\"").is_err());
    assert!(toml::from_str::<RadiationInput>("distance = 7.5").is_err());
}

#[test]
fn radiator_can_be_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    fn sent<T: Send>() {}
    shared::<Radiator>();
    sent::<dither_opt::metrics::SpectrumAnalyzer>();
    // And it gives the same pressure from another thread.
    let air = Air::default();
    let rad = Radiator::new(
        &[rigid(0.0, 0.3, 0)],
        0.0,
        0.3,
        &on_axis(2.0),
        &air,
        48e3,
        2000.0,
    )
    .unwrap();
    let acc: Vec<f64> = (0..2000).map(|i| (i as f64 * 0.1).sin()).collect();
    let here = rad.pressure(&acc, 2000).unwrap();
    let there = std::thread::scope(|s| s.spawn(|| rad.pressure(&acc, 2000).unwrap()).join());
    assert_eq!(there.unwrap(), here);
}
