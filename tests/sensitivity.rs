//! The one-at-a-time sensitivity study on the case study (built once for the file): the
//! friction factor against the closed-form growth rate of a one-mode wheel on a rigid rail,
//! the table's structure and nominal row, thread-count independence, and the flip rule.

use dither_opt::model::{DesignPoint, Model};
use dither_opt::sensitivity::{
    self, evaluation_count, Factor, FactorKind, FactorRow, Objective, Outcome, Recommended,
    Settings, Side, Subject,
};
use dither_opt::sim::{stability, CoupledSystem};

use crate::shared::CASE_STUDY as MODEL;

/// The squealing wheel mode of the case study alone, on a rigid rail and without the normal
/// coupling: the one-mode wheel of `sim::reference` with the case study's contact, and its
/// friction without memory (the closed form below is the instantaneous law's).
fn one_mode(model: &Model, mode: usize) -> CoupledSystem {
    let mut system = model.baseline_system();
    system.contact.friction_memory = None;
    let mut wheel = system.wheel[mode];
    wheel.vertical = 0.0;
    system.wheel = vec![wheel];
    system.track = Vec::new();
    system
}

/// Linearised, the friction adds the damping (N/V) mu'(gamma_0) phi^2 to the one-mode wheel
/// on a rigid rail (sim::reference; e.g. Thompson, Railway Noise and Vibration, 2009,
/// Sec 13.4), so its eigenvalue's real part is sigma = -zeta omega - (N / 2V) mu' phi^2. In
/// the saturated part of the Vermeulen-Johnson curve (Eq 10, |Gamma| >= 3) mu = mu_0(s), which
/// is proportional to mu_stat (Eq 11), so sigma + zeta omega scales with mu_stat: the
/// friction factor of the study must move the growth rate by exactly that ratio. Tolerance
/// 1e-6 relative: the eigen-solver's rounding on a 2x2 system.
#[test]
fn friction_factor_scales_the_one_mode_growth_rate_as_the_friction_slope() {
    let model = &*MODEL;
    let nominal = Factor::with_default_range(FactorKind::MuStatic, model);
    // The mode that squeals in the time domain at nominal: the (2, 0) mode near 360 Hz.
    let mode = model
        .wheel
        .modes
        .iter()
        .position(|m| (m.nodal_diameters, m.nodal_circles) == (2, 0))
        .expect("a (2, 0) mode");
    let oscillator = &model.baseline_system().wheel[mode];
    let omega = std::f64::consts::TAU * oscillator.natural_frequency;
    let structural = -oscillator.damping_ratio * omega;
    let op = &model.loaded.problem.operating;
    let mut friction_part = Vec::new();
    for mu in [nominal.low, nominal.nominal, nominal.high] {
        let varied = model
            .varied(&FactorKind::MuStatic.variation(model, mu))
            .expect("varied model");
        assert!(
            (varied.contact.mu_static - mu).abs() < 1e-12 * mu,
            "mu_stat {} reached instead of {mu}",
            varied.contact.mu_static
        );
        let system = one_mode(&varied, mode);
        let report = stability::analyse(&system, &varied.contact.friction);
        let sigma = report
            .eigenvalues
            .iter()
            .filter(|e| e.frequency > 0.0)
            .map(|e| e.growth_rate)
            .next()
            .expect("an oscillatory eigenvalue");
        let phi = system.wheel[0].lateral;
        let closed_form =
            structural - 0.5 * op.normal_force / op.speed() * report.friction_slope * phi * phi;
        assert!(
            (sigma - closed_form).abs() < 1e-6 * closed_form.abs(),
            "mu {mu}: eigenvalue {sigma} 1/s vs closed form {closed_form} 1/s"
        );
        friction_part.push((mu, sigma - structural));
    }
    let (mu0, s0) = friction_part[1];
    for &(mu, s) in &friction_part {
        let expected = s0 * mu / mu0;
        assert!(
            (s - expected).abs() < 1e-6 * expected.abs(),
            "mu {mu}: friction growth {s} 1/s, mu scaling gives {expected} 1/s"
        );
    }
    assert!(s0 > 0.0, "the falling friction destabilises the mode");
}

fn paper_design(model: &Model, name: &str) -> Subject {
    let (index, _) = model.actuator(name).expect("catalogue entry");
    Subject {
        label: format!("{name}-10V-10kHz"),
        design: DesignPoint {
            actuator: Some(index),
            amplitude: 10.0,
            frequency: 10_000.0,
            relative_bandwidth: None,
        },
    }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(f)
}

/// One factor, the baseline and one design: the table has a row per factor with an outcome
/// per subject on each side, the baseline added first, the cost as announced, and the
/// nominal row bit for bit the plain evaluation.
#[test]
fn table_structure_and_nominal_row_is_the_plain_evaluation() {
    let model = &*MODEL;
    let settings = Settings {
        factors: vec![FactorKind::ReceiverDistance],
        ..Settings::default()
    };
    let design = paper_design(model, "wheel-patches");
    let subjects = [design.clone()];
    let study = sensitivity::run(model, &settings, &subjects, &[], &|| {}).expect("study");
    assert_eq!(study.subjects.len(), 2);
    assert_eq!(study.subjects[0], Subject::baseline());
    assert_eq!(study.subjects[1], design);
    assert_eq!(study.evaluations, evaluation_count(&settings, &subjects));
    assert_eq!(study.evaluations, 2 * 3);
    assert_eq!(study.rows.len(), 1);
    let row = &study.rows[0];
    assert_eq!(row.factor.kind, FactorKind::ReceiverDistance);
    assert_eq!((row.factor.low, row.factor.high), (5.0, 10.0));
    assert_eq!(
        row.factor.nominal,
        model.loaded.problem.radiation.lateral_distance
    );
    assert_eq!((row.low.len(), row.high.len()), (2, 2));
    for (i, s) in study.subjects.iter().enumerate() {
        let plain = Outcome::of(model, &model.evaluate(&s.design));
        assert_eq!(study.nominal[i], plain, "{}", s.label);
        assert!(plain.peak_spl_db.is_some(), "{} is physical", s.label);
        // The receiver does not change the vibration, only the path: the level falls with
        // distance (the peak may move to another mode, whose directivity differs).
        let (near, far) = (&row.low[i], &row.high[i]);
        assert!(near.peak_spl_db > plain.peak_spl_db && far.peak_spl_db < plain.peak_spl_db);
    }
    // One design: it is the recommendation for both objectives, and nothing can beat it.
    assert_eq!(
        study.recommended,
        vec![
            Recommended {
                objective: Objective::PeakSpl,
                subject: 1
            },
            Recommended {
                objective: Objective::TotalSpl,
                subject: 1
            }
        ]
    );
    assert!(study.flips.iter().all(|f| f.no_control_wins));
}

/// Evaluations run in parallel and are collected in job order: one thread and two give the
/// same study, bit for bit.
#[test]
fn study_does_not_depend_on_the_thread_count() {
    let model = &*MODEL;
    let settings = Settings {
        factors: vec![FactorKind::WheelDampingFactor],
        ..Settings::default()
    };
    let subjects = [Subject::baseline()];
    let one = in_pool(1, || {
        sensitivity::run(model, &settings, &subjects, &[], &|| {})
    })
    .expect("1 thread");
    let two = in_pool(2, || {
        sensitivity::run(model, &settings, &subjects, &[], &|| {})
    })
    .expect("2 threads");
    assert_eq!(one, two);
    assert_eq!(one.evaluations, 3);
}

fn outcome(peak: f64, feasible: bool) -> Outcome {
    Outcome {
        peak_spl_db: Some(peak),
        total_spl_db: Some(peak),
        frequency_hz: Some(1000.0),
        squeal: Some(true),
        feasible,
        state: "completed".into(),
    }
}

/// The flip rule on hand-made outcomes: beaten by more than the tolerance flips, by less
/// does not; infeasible flips; louder than no control flips.
#[test]
fn flip_rule() {
    let design = |label: &str| Subject {
        label: label.into(),
        design: DesignPoint {
            actuator: Some(0),
            amplitude: 1.0,
            frequency: 1.0,
            relative_bandwidth: None,
        },
    };
    let subjects = vec![Subject::baseline(), design("a"), design("b")];
    let nominal = vec![
        outcome(90.0, true),
        outcome(70.0, true),
        outcome(72.0, true),
    ];
    let row = |low: Vec<Outcome>, high: Vec<Outcome>| FactorRow {
        factor: Factor::new(FactorKind::SpeedKmh, 45.0, 30.0, 60.0),
        low,
        high,
    };
    let rows = vec![
        // low: b better by 0.5 dB (within 1 dB); high: b better by 3 dB.
        row(
            vec![
                outcome(90.0, true),
                outcome(72.0, true),
                outcome(71.5, true),
            ],
            vec![
                outcome(90.0, true),
                outcome(75.0, true),
                outcome(72.0, true),
            ],
        ),
        // low: a infeasible; high: a louder than no control (b too).
        row(
            vec![
                outcome(90.0, true),
                outcome(60.0, false),
                outcome(72.0, true),
            ],
            vec![
                outcome(80.0, true),
                outcome(85.0, true),
                outcome(86.0, true),
            ],
        ),
    ];
    let recommended = [Recommended {
        objective: Objective::PeakSpl,
        subject: 1,
    }];
    let flips = sensitivity::flips(&subjects, &nominal, &rows, &recommended, 1.0);
    let summary: Vec<(Side, &str, Option<f64>, bool)> = flips
        .iter()
        .map(|f| (f.side, f.winner.as_str(), f.margin_db, f.no_control_wins))
        .collect();
    assert_eq!(
        summary,
        vec![
            (Side::High, "b", Some(3.0), false),
            (Side::Low, "b", None, false),
            (Side::High, "baseline", Some(5.0), true),
        ]
    );
    let settings = Settings::default()
        .with_factor_keys("mu_static, speed_kmh")
        .expect("keys");
    assert_eq!(
        settings.factors,
        vec![FactorKind::MuStatic, FactorKind::SpeedKmh]
    );
    assert!(Settings::default()
        .with_factor_keys("mu_static,mu")
        .is_err());
    assert!(Settings::default()
        .with_factor_keys("speed_kmh,speed_kmh")
        .is_err());
}
