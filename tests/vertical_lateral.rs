//! Vertical-lateral coupling at the contact (MODEL.md Secs 5, 6): the rail's cross
//! receptance at an off-centre contact, its passive 2x2 fit, the tilted contact normal, and
//! mode coupling under constant friction against its closed-form flutter threshold.

use dither_opt::contact::ConstantVermeulenJohnson;
use dither_opt::model::to_contact_frame;
use dither_opt::problem::track::TrackInput;
use dither_opt::sim::stability::analyse;
use dither_opt::sim::{ContactState, CoupledSystem, DitherDrive, NormalContact, Oscillator};
use dither_opt::track::{log_grid, Direction, RailFe, RailSection, TrackModel};
use nalgebra::Complex;

/// The FE's two cross terms come from separate solves (a roll moment's head displacement,
/// a head force's roll); the lateral model's dynamic stiffness is complex symmetric, so they
/// must agree to round-off (Maxwell-Betti reciprocity; e.g. Thompson, *Railway Noise and
/// Vibration*, 2009, Sec 3.7, on the rail's cross receptances). 1e-9 of the diagonal scale
/// is far above the solver's round-off (1e-15 found) and far below any assembly error.
/// With the contact centred the cross term is zero.
#[test]
fn cross_receptance_is_reciprocal_and_vanishes_centred() {
    let input = TrackInput::paper_case_study();
    let lateral = RailFe::from_input(&input, Direction::Lateral(input.lateral), 5000.0)
        .expect("UIC60 is built in");
    let vertical = RailFe::from_input(&input, Direction::Vertical(input.vertical), 5000.0)
        .expect("UIC60 is built in");
    let grid = log_grid(50.0, 5000.0, 40);
    let hv = dither_opt::track::Receptance {
        frequencies: grid.clone(),
        values: vertical.solve(&grid).expect("solves").point(),
    };
    let off = lateral.receptance_matrix(&hv, 0.02).expect("solves");
    assert!(
        off.reciprocity_defect() < 1e-9,
        "{}",
        off.reciprocity_defect()
    );
    // The lateral term is the scalar lateral receptance, unchanged by the offset.
    let scalar = lateral.solve(&grid).expect("solves").point();
    for (a, b) in off.lateral.iter().zip(&scalar) {
        assert!((a - b).norm() <= 1e-12 * b.norm());
    }
    // The coupling is not small at 20 mm (a check that the test exercises something).
    let coupling = (0..grid.len())
        .map(|i| off.cross()[i].norm() / (off.lateral[i].norm() * off.vertical[i].norm()).sqrt())
        .fold(0.0, f64::max);
    assert!(coupling > 0.1, "coupling {coupling}");
    let centred = lateral.receptance_matrix(&hv, 0.0).expect("solves");
    assert!(centred.cross().iter().all(|h| h.norm() == 0.0));
    assert_eq!(centred.vertical, hv.values);
}

/// A section whose shear centre and centroid sit at the foot (h_sc = d = 0) decouples the
/// lateral bending from the torsion; smeared onto a continuous roll foundation k_r/L the
/// torsion is St Venant's shaft on an elastic foundation,
/// `GJ φ'' − (k_r*/L − ρI_p ω²) φ = −T δ(x)`, whose point receptance is
/// `φ/T = 1/(2 GJ κ)`, `κ² = (k_r*/L − ρ I_p ω²)/GJ`, Re κ > 0 (Hetényi 1946, the shaft
/// analogue of the beam on a Winkler foundation). Then the FE's cross term per unit offset is
/// `h φ/T` (the head h above the roll axis) and the vertical term's increase is `e² φ/T`.
/// Tolerance 1 %: the linear torsion elements at 20 per wavelength and the 154 m free ends
/// (the smeared Winkler test of the bending model holds 3 % with the same mesh).
#[test]
fn cross_receptance_matches_torsion_on_elastic_foundation() {
    let mut input = TrackInput::paper_case_study();
    input.material.loss_factor = 0.0;
    let mut section = RailSection::uic60();
    section.shear_centre_height = 0.0;
    section.centroid_height = 0.0;
    input.section = Some(section.clone());
    let support = input.lateral;
    let mut fe =
        RailFe::from_input(&input, Direction::Lateral(support), 2000.0).expect("section given");
    fe.smeared = true;
    let grid = log_grid(20.0, 1000.0, 30);
    let offset = 0.015;
    let zero = dither_opt::track::Receptance {
        frequencies: grid.clone(),
        values: vec![Complex::new(0.0, 0.0); grid.len()],
    };
    let matrix = fe.receptance_matrix(&zero, offset).expect("solves");
    let g = input.material.young_modulus / (2.0 * (1.0 + input.material.poisson_ratio));
    let gj = g * section.torsion_constant;
    let rho_ip = input.material.density * section.polar_moment_about_shear_centre();
    let mut worst: f64 = 0.0;
    for (i, &f) in grid.iter().enumerate() {
        let omega = std::f64::consts::TAU * f;
        let kr = support.rotational_stiffness(omega) / input.sleeper_spacing;
        let kappa2 = (kr - Complex::new(rho_ip * omega * omega, 0.0)) / gj;
        let mut kappa = kappa2.sqrt();
        if kappa.re < 0.0 {
            kappa = -kappa;
        }
        let exact = Complex::new(1.0, 0.0) / (2.0 * gj * kappa);
        let cross = matrix.cross()[i] / (offset * section.height);
        let vertical = matrix.vertical[i] / (offset * offset);
        worst = worst
            .max((cross - exact).norm() / exact.norm())
            .max((vertical - exact).norm() / exact.norm());
    }
    assert!(worst < 0.01, "largest relative error {worst:.4}");
}

/// The case-study track at a 15 mm offset on a cut-down band (100 Hz - 5 kHz, 160 points, 2
/// relocation passes): every residue PSD and `Re(iωH)` PSD on the grid (passive), and the
/// matrix within 2.5 dB of the FE on its diagonal (found 1.6 and 2.05 dB; the lateral term
/// within 1 dB of the scalar lateral fit whose poles it shares, itself 1-2 dB after 2
/// passes) and the cross term within 0.08 of the coupling scale `√(|H22||H33|)` (found
/// 0.059; the case study's full fit: 1.33 dB, 1.05 dB, 0.052).
#[test]
fn matrix_fit_is_passive_and_close() {
    let mut input = TrackInput::paper_case_study();
    input.contact_position = dither_opt::track::ContactPosition::AboveSleeper;
    input.model.frequency_points = 160;
    input.fit.relocation_passes = 2;
    input.contact_offset = 0.015;
    let band = [100.0, 5000.0];
    let model = TrackModel::build(&input, None, band, None).expect("builds");
    let coupled = model.coupled.as_ref().expect("an offset couples");
    assert!(coupled.model.is_passive());
    let r = &coupled.report;
    eprintln!("{r:?}");
    assert!(r.min_normalised_mobility_eigenvalue >= -1e-9, "{r:?}");
    assert!(r.max_error_db[0] < 2.5 && r.max_error_db[1] < 2.5, "{r:?}");
    // Against the scalar fits on the same poles (2 passes: 1-2 dB here).
    assert!(r.max_error_db[0] < model.report.lateral.max_error_db_above_100_hz + 1.0);
    assert!(r.max_coupling_error < 0.08, "{r:?}");
    assert!(r.max_coupling > 0.1, "{r:?}");
    // The oscillators reproduce the matrix: Σ φ φᵀ / (ω_k² − ω² + 2iζω_kω).
    let oscillators = dither_opt::model::track_oscillators(&model, 0.0);
    assert_eq!(oscillators.len(), r.oscillators);
    for f in [200.0, 1000.0, 4000.0] {
        let w = std::f64::consts::TAU * f;
        let mut sum = [Complex::new(0.0, 0.0); 3];
        for o in &oscillators {
            let wk = std::f64::consts::TAU * o.natural_frequency;
            let b = Complex::new(1.0, 0.0)
                / Complex::new(wk * wk - w * w, 2.0 * o.damping_ratio * wk * w);
            sum[0] += o.lateral * o.lateral * b;
            sum[1] += o.lateral * o.vertical * b;
            sum[2] += o.vertical * o.vertical * b;
        }
        let fit = coupled.model.receptance(f);
        for k in 0..3 {
            assert!((sum[k] - fit[k]).norm() <= 1e-9 * fit[0].norm().max(fit[2].norm()));
        }
    }
    // A stack's grounded spring at the contact keeps the matrix fit passive.
    let stiff = TrackModel::build(&input, None, band, Some(54e6)).expect("builds");
    assert!(stiff.coupled.as_ref().expect("coupled").model.is_passive());
}

/// Without the keys the track carries no coupled model, and a zero angle leaves the shapes
/// bit for bit as they were: the default model is the uncoupled one.
#[test]
fn coupling_is_off_by_default() {
    let input = TrackInput::paper_case_study();
    assert_eq!(input.contact_offset, 0.0);
    let toml = toml::to_string(&input).expect("serialises");
    assert!(!toml.contains("contact_offset"), "{toml}");
    let mut oscillators = vec![oscillator(1.0, 0.3, -0.7)];
    let before = oscillators.clone();
    to_contact_frame(&mut oscillators, 0.0);
    assert_eq!(oscillators, before);
}

fn oscillator(frequency: f64, lateral: f64, vertical: f64) -> Oscillator {
    Oscillator {
        natural_frequency: frequency,
        damping_ratio: 0.0,
        lateral,
        vertical,
        dither_input: 0.0,
    }
}

/// Mass-proportional damping α, 1/s (ζ_i = α/2ω_i): it keeps the eigenvalue solver's QR
/// iteration off the exactly undamped case, on which it need not converge, and moves the
/// flutter threshold only by O(α²/ω²) (1e-17 here). Damping of any other shape (equal
/// modal ratios, say) moves it by a finite amount however small it is, the destabilisation
/// paradox of circulatory systems (Hoffmann & Gaul, ZAMM 83 (2003), "Effects of damping on
/// mode-coupling instability in friction induced oscillations"): 1 % here.
const DAMPING: f64 = 1e-3;

/// A mass m with two lightly damped modes `(ω², shape)` on a rigid rail through the contact
/// spring k_H, sliding at a saturated creepage (the constant law then has no slope).
fn sliding_mass(modes: &[(f64, [f64; 2])], hertz: f64, angle: f64) -> CoupledSystem {
    let mut wheel: Vec<Oscillator> = modes
        .iter()
        .map(|&(w2, s)| Oscillator {
            damping_ratio: DAMPING / (2.0 * w2.sqrt()),
            ..oscillator(w2.sqrt() / std::f64::consts::TAU, s[0], s[1])
        })
        .collect();
    to_contact_frame(&mut wheel, angle);
    CoupledSystem {
        wheel,
        track: Vec::new(),
        contact: ContactState {
            normal_force: 1e4,
            speed: 10.0,
            creepage: 0.2,
            normal: NormalContact::Linear {
                hertz_stiffness: hertz,
            },
            friction_memory: None,
            tangential_stiffness: None,
        },
        dither: DitherDrive::default(),
    }
}

/// Largest growth rate over the frequency of its eigenvalue.
fn growth(system: &CoupledSystem, mu: f64) -> f64 {
    let law = ConstantVermeulenJohnson {
        initial_slope: 100.0,
        mu,
    };
    let report = analyse(system, &law);
    report
        .eigenvalues
        .iter()
        .map(|e| e.growth_rate / (std::f64::consts::TAU * e.frequency.max(1.0)))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The friction coefficient at which the system first flutters, by bisection on [0, 3].
fn flutter_threshold(system: &CoupledSystem) -> f64 {
    let (mut lo, mut hi) = (0.0, 3.0);
    if growth(system, hi) <= 0.0 {
        return f64::INFINITY;
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if growth(system, mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Modes of a mass m on the symmetric stiffness [[k11, k12], [k12, k22]] (lateral,
/// vertical): `(ω², mass-normalised shape)`.
fn modes(m: f64, k11: f64, k12: f64, k22: f64) -> Vec<(f64, [f64; 2])> {
    let k = nalgebra::Matrix2::new(k11, k12, k12, k22) / m;
    let eig = k.symmetric_eigen();
    (0..2)
        .map(|i| {
            let v = eig.eigenvectors.column(i);
            (eig.eigenvalues[i], [v[0] / m.sqrt(), v[1] / m.sqrt()])
        })
        .collect()
}

/// Hoffmann, Fischer & Gaul's minimal model (Mech. Res. Commun. 29 (2002)): a mass
/// with tangential x and normal y on a structural stiffness [[k11, k12], [k12, k22]] and a
/// contact spring k3 on a belt, friction μ k3 y on x. Undamped, the eigenvalues are those
/// of `[[k11, k12 − μ k3], [k12, k22 + k3]]/m`, which coalesce into a flutter pair at
/// `μ_c = ((k11 − k22 − k3)² + 4 k12²) / (4 k12 k3)` (k12 μ > 0). The tool's linearised
/// system (modes, contact spring, `dF2 = μ dF3`) must find the same threshold: bisection
/// to 1e-15 relative, the damping shifts it by about 1e-17; 1e-6 leaves room for the
/// eigenvalue solver's split of the nearly defective pair near coalescence.
#[test]
fn mode_coupling_threshold_matches_hoffmann() {
    let (m, k11, k12, k22, k3): (f64, f64, f64, f64, f64) = (50.0, 1.6e8, 0.6e8, 0.8e8, 1.0e8);
    let exact = ((k11 - k22 - k3).powi(2) + 4.0 * k12 * k12) / (4.0 * k12 * k3);
    let system = sliding_mass(&modes(m, k11, k12, k22), k3, 0.0);
    let found = flutter_threshold(&system);
    assert!(
        (found / exact - 1.0).abs() < 1e-6,
        "threshold {found} vs {exact}"
    );
    // The other sign of the coupling never flutters under this sliding direction.
    let mirrored = sliding_mass(&modes(m, k11, -k12, k22), k3, 0.0);
    assert!(flutter_threshold(&mirrored).is_infinite());
}

/// A contact angle alone creates the mode coupling (Glocker, Cataldi-Spinola & Leine, "Curve squealing of
/// trains: measurement, modelling and simulation", JSV 324 (2009): a tilted normal): a mass on uncoupled lateral and
/// vertical springs (k_l, k_v) has, in the frame of a normal tilted by δ, the structural
/// coupling `k12 = (k_l − k_v) sin δ cos δ`, `k11 = k_l cos²δ + k_v sin²δ`,
/// `k22 = k_l sin²δ + k_v cos²δ`, and so Hoffmann's threshold; at δ = 0 it never flutters,
/// at −δ not either. Same tolerance as above.
#[test]
fn contact_angle_couples_modes_at_hoffmann_threshold() {
    let (m, kl, kv, k3): (f64, f64, f64, f64) = (50.0, 2.0e8, 0.5e8, 1.0e8);
    let delta = 30f64.to_radians();
    let (s, c) = delta.sin_cos();
    let (k11, k12, k22) = (
        kl * c * c + kv * s * s,
        (kl - kv) * s * c,
        kl * s * s + kv * c * c,
    );
    let exact = ((k11 - k22 - k3).powi(2) + 4.0 * k12 * k12) / (4.0 * k12 * k3);
    let global = modes(m, kl, 0.0, kv);
    let found = flutter_threshold(&sliding_mass(&global, k3, delta));
    assert!(
        (found / exact - 1.0).abs() < 1e-6,
        "threshold {found} vs {exact}"
    );
    assert!(flutter_threshold(&sliding_mass(&global, k3, 0.0)).is_infinite());
    assert!(flutter_threshold(&sliding_mass(&global, k3, -delta)).is_infinite());
}

/// The keys' ranges and the combinations without a coupled model are refused at the key's
/// line, like every other input (MODEL.md Secs 5, 6).
#[test]
fn coupling_keys_are_checked_at_their_lines() {
    use crate::problem_edits::{assert_error_at, insert_after, replace_line};
    assert_error_at(
        insert_after("[track]", "contact_offset = 0.1"),
        "contact_offset = 0.1",
        "track.contact_offset",
        "within [-0.04, 0.04]",
    );
    assert_error_at(
        insert_after("[contact]", "contact_angle_deg = 80.0"),
        "contact_angle_deg = 80.0",
        "contact.contact_angle_deg",
        "within [-75, 75]",
    );
    let bay = |text: &str| {
        let text = replace_line("contact_position", "contact_position = \"bay_average\"")(text);
        insert_after("[track]", "contact_offset = 0.01")(&text)
    };
    assert_error_at(
        bay,
        "contact_offset = 0.01",
        "track.contact_offset",
        "bay_average",
    );
}
