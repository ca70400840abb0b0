//! A row of rail stacks away from the contact: the rail FE's transfer
//! receptances between arbitrary points with grounded stack springs (`track::transfer`), and
//! the row in the simulation (`actuator::row`).

use dither_opt::problem::track::TrackInput;
use dither_opt::track::{decay_rate, log_grid, Direction, RailFe, RailPoint, Receptance};

fn lateral_fe(top_hz: f64) -> RailFe {
    let input = TrackInput::paper_case_study();
    RailFe::from_input(&input, Direction::Lateral(input.lateral), top_hz).expect("builds")
}

fn vertical_fe(top_hz: f64) -> RailFe {
    let input = TrackInput::paper_case_study();
    RailFe::from_input(&input, Direction::Vertical(input.vertical), top_hz).expect("builds")
}

fn relative(a: nalgebra::Complex<f64>, b: nalgebra::Complex<f64>) -> f64 {
    (a - b).norm() / a.norm().max(b.norm())
}

/// (a) Reciprocity: the assembled dynamic stiffness is complex symmetric, so the transfer
/// receptance from x1 to x2 equals the one from x2 to x1 (Maxwell-Betti reciprocal theorem;
/// Thompson 2009, *Railway Noise and Vibration*, Sec 3.5). Points off the key nodes, with
/// springs, both directions; the tolerance 1e-9 is round-off of a condensed chain of a few
/// thousand elements (the symmetric error of each condensation is ~1e-15).
#[test]
fn transfer_receptance_is_reciprocal() {
    let freqs = log_grid(100.0, 10e3, 12);
    let points = [
        RailPoint::free(0.0),
        RailPoint {
            position: -0.47,
            grounded_stiffness: 54e6,
        },
        RailPoint {
            position: 1.13,
            grounded_stiffness: 54e6,
        },
        RailPoint::free(2.9),
    ];
    for fe in [lateral_fe(10e3), vertical_fe(10e3)] {
        let t = fe.transfer_matrix(&freqs, &points).expect("solves");
        let mut worst: f64 = 0.0;
        for f in 0..freqs.len() {
            for i in 0..points.len() {
                for j in 0..i {
                    worst = worst.max(relative(t.at(f, i, j), t.at(f, j, i)));
                }
            }
        }
        eprintln!("reciprocity: worst relative asymmetry {worst:.2e}");
        assert!(worst < 1e-9, "{worst}");
    }
}

/// (d) A grounded spring K at the loaded point: the FE with the spring in the mesh against
/// the closed form `H / (1 + K H)` the at-contact model uses (Sherman-Morrison, exact for a
/// rank-one change at the loaded degree of freedom); 1e-6 leaves room only for round-off.
/// Also: without a spring, the layout solver reproduces `RailFe::solve` at the contact (the
/// same mesh, so round-off again).
#[test]
fn grounded_spring_in_the_fe_equals_the_closed_form() {
    let freqs = log_grid(50.0, 12e3, 40);
    let fe = lateral_fe(12e3);
    let bare = fe.solve(&freqs).expect("solves");
    let closed = Receptance {
        frequencies: freqs.clone(),
        values: bare.point(),
    }
    .with_grounded_spring(54e6);
    let free = fe
        .transfer_matrix(&freqs, &[RailPoint::free(0.0)])
        .expect("solves");
    let sprung = fe
        .transfer_matrix(
            &freqs,
            &[RailPoint {
                position: 0.0,
                grounded_stiffness: 54e6,
            }],
        )
        .expect("solves");
    let mut worst_spring: f64 = 0.0;
    let mut worst_free: f64 = 0.0;
    for f in 0..freqs.len() {
        worst_spring = worst_spring.max(relative(sprung.at(f, 0, 0), closed.values[f]));
        worst_free = worst_free.max(relative(free.at(f, 0, 0), bare.values[f][0]));
    }
    eprintln!("spring in FE vs H/(1+KH): {worst_spring:.2e}; layout vs solve: {worst_free:.2e}");
    assert!(worst_spring < 1e-6, "{worst_spring}");
    assert!(worst_free < 1e-6, "{worst_free}");
}

/// (c) A stack 20 bays (12 m) from the contact. Far from a force only the least attenuated
/// free wave of the periodic track remains, so from 12 m to 24 m (20 bays, the same place in
/// the bay) the transfer receptance must fall at that wave's decay rate from the Floquet
/// multipliers of one bay (Mead 1996, J Sound Vib 190; `RailFe::bloch_decay_rates`), within
/// 1.5 dB over the 12 m (what the faster waves can still add at 12 m; measured <= 0.9 dB), and
/// from the contact to 12 m by at least that rate times 12 m less 3 dB (the point receptance
/// carries the near field and the faster waves, so the full attenuation is larger).
///
/// The EN 15461 decay rate the project computes (`decay_rate`, printed) is *not* a bound
/// here, so it is not the reference: it weights |H(x)|^2 along the rail, where the fast
/// lateral-bending wave dominates near the contact; the slow wave that remains at 12 m
/// carries little of that energy, and Delta x overestimates the attenuation at 12 m by up to
/// 75 dB in this band (e.g. 8.4 dB/m x 12 m = 101 dB at 3.8 kHz against 42 dB in the FE).
#[test]
fn far_stack_decays_at_the_least_attenuated_wave_rate() {
    let freqs = log_grid(200.0, 8e3, 16);
    let fe = lateral_fe(8e3);
    let along = fe.solve(&freqs).expect("solves");
    let t = fe
        .transfer_matrix(
            &freqs,
            &[
                RailPoint::free(0.0),
                RailPoint::free(12.0),
                RailPoint::free(24.0),
            ],
        )
        .expect("solves");
    let (used, key) = along.transfer(12.0);
    assert!((used - 12.0).abs() < 1e-9);
    for (f, row) in along.values.iter().enumerate() {
        let rates = fe.bloch_decay_rates(freqs[f]).expect("solves");
        let slowest = rates[0];
        let db = |i: usize| 20.0 * t.at(f, i, 0).norm().log10();
        let far = db(1) - db(2);
        let whole = db(0) - db(1);
        eprintln!(
            "{:6.0} Hz: slowest wave {slowest:5.2} dB/m (next {:5.2}); 12->24 m {far:6.1} dB vs {:6.1}; \
             0->12 m {whole:6.1} dB; EN decay {:5.2} dB/m x 12 m = {:6.1} dB",
            freqs[f],
            rates.get(1).copied().unwrap_or(f64::NAN),
            slowest * 12.0,
            decay_rate(&along.distances, row),
            12.0 * decay_rate(&along.distances, row)
        );
        assert!((far - slowest * 12.0).abs() < 1.5, "{} Hz", freqs[f]);
        assert!(whole >= slowest * 12.0 - 3.0, "{} Hz", freqs[f]);
        assert!(relative(t.at(f, 1, 0), key[f]) < 1e-6);
    }
}

mod common_row {
    use dither_opt::model::Model;
    use dither_opt::problem::{LoadedProblem, SourceText};
    use std::path::PathBuf;
    use std::sync::LazyLock;

    /// The case study with the text edits `edits` and a coarser wheel mesh (n <= 6, 20 mm
    /// elements: the build takes ~2 s instead of ~20 s; the comparisons below are between
    /// two models of the same wheel), runs shortened to `duration` s (window `window` s) at
    /// `sample_rate` Hz.
    fn load(edits: &[(&str, &str)], duration: f64, window: f64, sample_rate: f64) -> LoadedProblem {
        let mut text = dither_opt::problem::CASE_STUDY_TOML.to_string();
        let coarse = [
            ("element_size = 0.010", "element_size = 0.02"),
            ("max_nodal_diameters = 40", "max_nodal_diameters = 6"),
        ];
        for (from, to) in coarse.iter().chain(edits) {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        let text = text.replacen("\nduration = ", "\n# shipped: duration = ", 1);
        let text = text.replacen(
            "[simulation]",
            &format!(
                "[simulation]\nduration = {duration}\nanalysis_window = {window}\nsample_rate_hz = {sample_rate}"
            ),
            1,
        );
        LoadedProblem::from_source(
            SourceText::new("row.toml", &text),
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems"),
        )
        .expect("loads")
    }

    /// The coarse case study without edits, which every model below is built beside (its
    /// wheel modes, and its track where the edits leave the track alone, are taken over).
    static COARSE: LazyLock<Model> =
        LazyLock::new(|| Model::build(&load(&[], 0.1, 0.05, 200e3)).expect("builds"));

    /// The coarse case study with the text edits `edits` (e.g. the stack entry made a row),
    /// built (see [`load`]).
    pub fn case_study_with(
        edits: &[(&str, &str)],
        duration: f64,
        window: f64,
        sample_rate: f64,
    ) -> Model {
        Model::build_reusing(&load(edits, duration, window, sample_rate), &COARSE).expect("builds")
    }
}

/// (b) A row of one stack at the contact, built on the row path (spring in the FE, the drive
/// as the known contact motion H_fit T u with T = 1), against today's lumped path (closed-form
/// spring, drive through the track oscillators). The steady dither motion at the contact is
/// the same by construction; what differs is (i) the lumped path applies u as a force linear
/// between samples, whose response at f0 is off by O((pi f0 / fs)^2) (sinc^2 = 0.992 at
/// 10 kHz / 200 kHz), the prescribed motion is exact at the samples, and (ii) the start-up
/// (ramp against the free transient). At 400 kHz the measured differences were 0.05 dB (peak)
/// and 0.04 dB (total) at 10 V / 10 kHz with an earlier, coarser track fit, five times less than at
/// 200 kHz (0.28 dB), as an O(h^2) error should (0.03 / 0.04 dB with the current fit); 0.1
/// dB is asked. At 0 V the two tracks must give the same levels
/// (the FE spring equals H/(1+KH), test (d)): 1e-4 dB is asked, measured 3.5e-6 dB (the
/// two receptances agree to 1.8e-11 relative, and the pole-relocating fit of the case
/// study's track amplifies that round-off; the fixed-pole fit gave below 1e-6 dB). The elongation estimates differ by design:
/// the static part of the bias is the FE at 0 Hz on the row path and the fit's static
/// compliance (extrapolated below the band) on the lumped one, 1.093 against 1.053 mm (3.9 %);
/// the dynamic part is from the recorded contact force through the FE transfer receptance
/// against the simulated contact displacement (0.115 against 0.109 mm at 10 V); 6 % is asked
/// of the total (measured 4.0 %). The sign of the drive: the two contact displacements over the
/// window must correlate (> 0.99; measured 0.9988).
#[test]
fn row_of_one_at_the_contact_equals_the_lumped_stack() {
    use dither_opt::actuator::{Actuator, StackRow};
    use dither_opt::model::{row_actuator, DesignPoint};
    // Compared with the tone counted and a 1 N s kick, the settings the figures
    // above were measured with. With the shipped tone-free levels and 0.1 N s the two paths
    // give 66.04 / 64.33 dB peak (the dither-driven residual near f0, far more sensitive
    // than the 107.8 dB tone) and a correlation of 0.932 (without the kick's ring-down,
    // common to both, the start-up difference (ii) weighs more).
    // The row is Eq 21's spring, so the lumped stack is too; the figures above were measured
    // with Table 7's 3 mm read as the free stroke.
    let model = common_row::case_study_with(
        &[
            ("lateral_impulse = 0.1 ", "lateral_impulse = 1.0 "),
            ("mechanics = \"rod\" ", "mechanics = \"massless\" "),
            (
                "layer_thickness = 1.0e-4    #",
                "free_stroke = 3.0e-3\nlayer_thickness = 1.0e-4    #",
            ),
        ],
        0.3,
        0.1,
        400e3,
    );
    let (i, a) = model
        .actuator("rail-stack")
        .expect("the case study's stack");
    let Actuator::RailStack(stack) = &a.actuator else {
        panic!("a stack")
    };
    assert!(a.row.is_none(), "the paper's stack stays lumped");
    let row = StackRow::build(&model.loaded.problem.track, &model.track, stack)
        .expect("builds")
        .expect("FE lateral track");
    eprintln!(
        "static offset: lumped (fit) {:.4e} m, row (FE at 0 Hz) {:.4e} m",
        a.static_rail_offset(),
        row.positions[0].static_offsets(stack.bias)[0]
    );
    let mut on_row = model.clone();
    on_row.actuators[i] = row_actuator(
        a.actuator.clone(),
        row,
        &a.wheel,
        a.radiator.clone(),
        a.far_field.clone(),
    );
    for (amplitude, frequency, tolerance) in [(10.0, 10e3, 0.1), (0.0, 10e3, 1e-4)] {
        let design = DesignPoint {
            actuator: Some(i),
            amplitude,
            frequency,
            relative_bandwidth: None,
        };
        let (lumped_run, _, lumped) = model.run(&design);
        let (row_run, _, rowed) = on_row.run(&design);
        // The same rail motion at the contact (the sign of the drive included): the
        // correlation of the two contact displacements over the window.
        let (y1, y2) = (
            &lumped_run.window.rail_lateral_displacement,
            &row_run.window.rail_lateral_displacement,
        );
        let mean = |y: &[f64]| y.iter().sum::<f64>() / y.len() as f64;
        let (m1, m2) = (mean(y1), mean(y2));
        let dot = |a: &[f64], ma: f64, b: &[f64], mb: f64| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - ma) * (y - mb))
                .sum::<f64>()
        };
        let correlation = dot(y1, m1, y2, m2) / (dot(y1, m1, y1, m1) * dot(y2, m2, y2, m2)).sqrt();
        let (l, r) = (
            lumped.metrics.expect("physical"),
            rowed.metrics.expect("physical"),
        );
        let (el, er) = (
            lumped
                .limits
                .and_then(|l| l.elongation_peak)
                .expect("stack"),
            rowed.limits.and_then(|l| l.elongation_peak).expect("stack"),
        );
        eprintln!(
            "{amplitude} V {frequency} Hz: peak {:.7} / {:.7} dB, total {:.7} / {:.7} dB, elongation {el:.3e} / {er:.3e} m, correlation {correlation:.6}",
            l.peak_spl_db, r.peak_spl_db, l.total_spl_db, r.total_spl_db
        );
        assert!((l.peak_spl_db - r.peak_spl_db).abs() < tolerance);
        assert!((l.total_spl_db - r.total_spl_db).abs() < tolerance);
        assert!((el / er - 1.0).abs() < 0.06);
        assert!(correlation > 0.99, "{correlation}");
    }
}

/// The shipped example row (`problems/paper-r220-stack-row.toml`) is a valid problem whose
/// stack entry is a row of three at -0.6, 0, +0.6 m run at five passing positions.
#[test]
fn example_row_problem_loads() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("problems/paper-r220-stack-row.toml");
    let loaded = dither_opt::problem::LoadedProblem::load(Some(&path)).expect("loads");
    let entry = loaded
        .problem
        .actuators
        .get("rail-stack-row")
        .expect("the row entry");
    let dither_opt::problem::actuators::ActuatorInput::RailStack(input) = entry else {
        panic!("a stack entry")
    };
    let stack = dither_opt::actuator::StackSet::from_input(input).expect("builds");
    assert_eq!(stack.positions(), vec![-0.6, 0.0, 0.6]);
    assert_eq!(stack.passing_offsets().len(), 5);
    assert!((stack.stacks_per_metre() - 1.0 / 0.6).abs() < 1e-12);
}

/// The wheel passing a row of two stacks at two contact positions: each position's figures
/// are those of a plain run at that position (same numbers, bit for bit), the design's
/// objectives are their worst (or, with `passing_statistic = "mean"`, the mean of the levels
/// in dB), the limits those of the tightest position, the row reports 1/spacing stacks per
/// metre and its worst stack is the one of largest elongation. Moving the contact changes the
/// contact receptance (the springs and sleepers are elsewhere relative to it), so the two
/// positions' tracks must differ.
#[test]
fn wheel_passing_a_row_is_judged_over_its_positions() {
    use dither_opt::model::{DesignPoint, DesignProblem};
    use dither_opt::problem::actuators::PassingStatistic;
    let model = common_row::case_study_with(
        &[(
            "count = 1                   # one stack (paper Fig 9)",
            "count = 2\nspacing = 0.6\npassing_positions = 2",
        )],
        0.15,
        0.05,
        200e3,
    );
    let (i, a) = model.actuator("rail-stack").expect("the stack row");
    let row = a.row.as_ref().expect("built as a row");
    assert_eq!(row.positions.len(), 2);
    assert_eq!(row.positions[1].contact_offset, 0.3);
    assert_eq!(row.positions[1].stack_positions, vec![-0.3, 0.3]);
    let h = |k: usize| row.positions[k].contact_receptance().values[100];
    assert!((h(0) - h(1)).norm() > 1e-3 * h(0).norm());
    let design = DesignPoint {
        actuator: Some(i),
        amplitude: 10.0,
        frequency: 10e3,
        relative_bandwidth: None,
    };
    let judged = DesignProblem::new(&model).judge(&design);
    let outcome = &judged.details;
    let figures = outcome.row.as_ref().expect("row figures");
    assert_eq!(figures.stacks_per_metre, 1.0 / 0.6);
    assert_eq!(figures.passing.len(), 2);
    let mut peaks = Vec::new();
    let mut margins = Vec::new();
    for (k, f) in figures.passing.iter().enumerate() {
        let (_, _, alone) = model.run_at(&design, k);
        let level = alone.first_level().expect("physical");
        assert_eq!(f.peak_spl_db, Some(level));
        let r = alone.row.as_ref().expect("row figures");
        assert!(r.worst_stack < 2);
        assert_eq!(f.worst_stack_elongation, r.worst_stack_elongation);
        peaks.push(level);
        margins.push(alone.limits.as_ref().expect("limits").worst_margin);
    }
    let worst = peaks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(judged.objectives[0], worst);
    assert_eq!(outcome.first_level(), Some(worst));
    let tightest = margins.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(
        outcome.limits.as_ref().map(|l| l.worst_margin),
        Some(tightest)
    );
    let mut mean_model = model.clone();
    if let Some(r) = mean_model.actuators[i].row.as_mut() {
        r.statistic = PassingStatistic::Mean;
    }
    let judged = DesignProblem::new(&mean_model).judge(&design);
    let mean = 0.5 * (peaks[0] + peaks[1]);
    assert!((judged.objectives[0] - mean).abs() < 1e-12);
    eprintln!("peaks {peaks:?}, worst {worst}, mean {mean}");
}

/// The per-stack elongation after the run: a sinusoidal rail force F0 sin(w t) at a bin
/// frequency of the window must give at a stack 0.6 m away the steady response
/// F0 Im(H_k,c(f) e^{i w t}) with H_k,c from the FE at exactly f (linear superposition, the
/// definition of the transfer receptance). The record interpolates H on the 400-point log fit
/// grid (a step of 1.4 % in frequency, a few hundredths of a radian of phase at 0.6 m): 1 %.
#[test]
fn stack_elongation_is_the_transfer_response_to_the_contact_force() {
    use dither_opt::actuator::{StackRow, StackSet};
    use dither_opt::problem::actuators::ActuatorInput;
    let loaded = dither_opt::problem::LoadedProblem::case_study().expect("loads");
    let p = &loaded.problem;
    let band = dither_opt::track::fit_band(p);
    let base = dither_opt::track::TrackModel::build(&p.track, None, band, None).expect("track");
    let Some(ActuatorInput::RailStack(input)) = p.actuators.get("rail-stack") else {
        panic!("the case study's stack")
    };
    let mut stack = StackSet::from_input(input).expect("builds");
    stack.distance_from_contact = 0.6;
    let row = StackRow::build(&p.track, &base, &stack)
        .expect("builds")
        .expect("FE track");
    let position = &row.positions[0];
    let (rate, n) = (200e3, 20_000);
    let f = 100.0 * rate / n as f64; // 1 kHz, bin 100
    let w = std::f64::consts::TAU * f;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    let force: Vec<f64> = time.iter().map(|t| 1e3 * (w * t).sin()).collect();
    let drive = position.drive(f);
    let y = position.stack_displacements(&force, rate, &time, &drive, 0.0, &[0.0]);
    let fe = RailFe::from_input(
        &p.track,
        dither_opt::track::Direction::Lateral(p.track.lateral),
        band[1],
    )
    .expect("fe");
    let h = fe
        .transfer_matrix(&[f], &position.transfer.points)
        .expect("solves")
        .at(0, 1, 0);
    let expected: Vec<f64> = time
        .iter()
        .map(|t| 1e3 * (h * nalgebra::Complex::new(0.0, w * t).exp()).im)
        .collect();
    let peak = expected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let error = y[0]
        .iter()
        .zip(&expected)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!(
        "1 kHz at 0.6 m: |H| {:.3e} m/N, worst error {:.2e} of {peak:.3e} m",
        h.norm(),
        error
    );
    assert!(error < 0.01 * peak, "{error} of {peak}");
}
