//! Synthetic report data for tests/report.rs (fabricated numbers: rendering tests only).

use std::f64::consts::PI;

use dither_opt::optimise::StopReason;
use dither_opt::report::data::*;
use dither_opt::report::output::sha256_hex;
use dither_opt::report::RunRecord;

pub fn sine(n: usize, rate: f64, freq: f64, amplitude: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amplitude * (2.0 * PI * freq * i as f64 / rate).sin())
        .collect()
}

pub fn design(
    name: &str,
    actuator: &str,
    v0: f64,
    f0: f64,
    peak: f64,
    total: f64,
) -> DesignSummary {
    DesignSummary {
        name: name.to_string(),
        actuator: actuator.to_string(),
        variables: vec![
            Quantity {
                name: "V0".into(),
                value: v0,
                unit: "V".into(),
            },
            Quantity {
                name: "f0".into(),
                value: f0,
                unit: "Hz".into(),
            },
        ],
        peak_spl_db: peak,
        total_spl_db: total,
        listener: None,
        effort: Some(Quantity {
            name: "RMS voltage".into(),
            value: v0 / 2f64.sqrt(),
            unit: "V".into(),
        }),
        margins: vec![
            LimitMargin {
                limit: "stack elongation".into(),
                unit: "µm".into(),
                value: 7.6,
                limit_value: 8.0,
                kind: LimitKind::Upper,
            },
            LimitMargin {
                limit: "voltage minimum".into(),
                unit: "V".into(),
                value: 40.0,
                limit_value: 0.0,
                kind: LimitKind::Lower,
            },
        ],
        feasible: true,
        robust: None,
        dither_tone: None,
        row: None,
        hardware: None,
    }
}

pub fn pareto_points() -> Vec<ParetoPoint> {
    let mut v = Vec::new();
    for i in 0..24 {
        let t = i as f64 / 23.0;
        for (a, act) in ["rail stacks", "wheel patches"].iter().enumerate() {
            v.push(ParetoPoint {
                design: format!("{act}-{i}"),
                actuator: act.to_string(),
                variables: vec![Quantity {
                    name: "V0".into(),
                    value: 1.0 + 9.0 * t,
                    unit: "V".into(),
                }],
                peak_spl_db: 80.0 + 30.0 * t + 3.0 * a as f64,
                total_spl_db: 100.0 - 12.0 * t.sqrt() + 2.0 * a as f64,
                effort: Some(t),
                dither_tone_spl_db: None,
                peak_spl_without_tone_db: None,
                feasible: i % 7 != 3,
                on_front: i % 2 == 0,
                lower_bound: false,
            });
        }
    }
    v
}

pub fn spectrum(label: &str, peak: f64) -> SpectrumSeries {
    let f: Vec<f64> = (1..8000).map(|i| i as f64 * 2.5).collect();
    let spl = f
        .iter()
        .map(|&x| 40.0 + peak * (-((x - 365.0) / 30.0).powi(2)).exp())
        .collect();
    let third_octave = (14..44)
        .map(|k| {
            let fc = 1000.0 * 2f64.powf((k as f64 - 30.0) / 3.0);
            BandLevel {
                centre_hz: fc,
                spl_db: 50.0 + peak * (-((fc - 365.0) / 200.0).powi(2)).exp(),
            }
        })
        .collect();
    // A design's dither tone at 10 kHz and its harmonic at 20 kHz.
    let tone_bands_hz = if label == "baseline" {
        Vec::new()
    } else {
        vec![[9_710.0, 10_290.0], [19_420.0, 20_000.0]]
    };
    SpectrumSeries {
        label: label.into(),
        frequency_hz: f,
        spl_db: spl,
        third_octave,
        tone_bands_hz,
    }
}

pub fn history(label: &str, a: f64) -> TimeHistory {
    let t: Vec<f64> = (0..5000).map(|i| i as f64 * 2e-5).collect();
    let w = |x: &f64| (2.0 * PI * 365.0 * x).sin();
    TimeHistory {
        label: label.into(),
        lateral_velocity_m_per_s: t.iter().map(|x| a * 0.01 * w(x)).collect(),
        lateral_creepage: t.iter().map(|x| 0.005 + a * 0.001 * w(x)).collect(),
        lateral_force_n: t.iter().map(|x| 2e4 + a * 3e3 * w(x)).collect(),
        time_s: t,
    }
}

pub const KNEE: &str = "rail stacks-10";

pub fn full_data() -> ReportData {
    let rate = 100_000.0;
    let (run, started) = RunRecord::start(&sha256_hex(b"problem"), 42);
    let mut run = run;
    run.finish(started);
    let t: Vec<f64> = (0..5000).map(|i| i as f64 * 2e-5).collect();
    ReportData {
        problem_name: "synthetic <test> & co".into(),
        headline_labels: ["peak SPL".into(), "total SPL".into()],
        inputs: vec![
            InputRow {
                key: "operating.speed_kmh".into(),
                value: "20".into(),
                unit: "km/h".into(),
                source: "paper Table 2".into(),
            },
            InputRow {
                key: "contact.friction_coefficient".into(),
                value: "0.4".into(),
                unit: "".into(),
                source: "calibrated".into(),
            },
        ],
        baseline: Some(SquealPrediction {
            frequency_hz: 365.0,
            mode: Some(ModeId { n: 2, m: 0 }),
            peak_spl_db: 118.0,
            total_spl_db: 120.0,
            listener: None,
            unstable_eigenvalues: vec![Eigenvalue {
                mode: Some(ModeId { n: 2, m: 0 }),
                real_per_s: 3.2,
                frequency_hz: 365.1,
                wheel_share: 0.98,
            }],
        }),
        designs: vec![
            design(KNEE, "rail stacks", 10.0, 10_000.0, 85.0, 95.5),
            design(
                "wheel patches-0",
                "wheel patches",
                5.0,
                5_000.0,
                83.0,
                102.0,
            ),
            design("rail stacks-22", "rail stacks", 2.0, 20_000.0, 108.7, 88.2),
        ],
        recommended: vec![
            Recommendation {
                role: Role::Knee,
                design: KNEE.into(),
            },
            Recommendation {
                role: Role::LowestPeak,
                design: "wheel patches-0".into(),
            },
            Recommendation {
                role: Role::LowestTotal,
                design: "rail stacks-22".into(),
            },
            Recommendation {
                role: Role::LowestEffort,
                design: "rail stacks-22".into(),
            },
        ],
        pareto: pareto_points(),
        spectra: vec![spectrum("baseline", 70.0), spectrum(KNEE, 40.0)],
        spectrum_receiver: "fixed receiver 7.5 m from the track centre line".into(),
        time_histories: vec![history("baseline", 1.0), history(KNEE, 0.1)],
        elongation: vec![ElongationHistory {
            label: KNEE.into(),
            elongation_m: t
                .iter()
                .map(|x| 7.6e-6 * (2.0 * PI * 1e4 * x).sin())
                .collect(),
            time_s: t,
            limit_m: 8e-6,
        }],
        sweeps: vec![
            Sweep {
                title: "rail stacks, f0 = 10 kHz".into(),
                parameter: "V0".into(),
                unit: "V".into(),
                values: vec![1.0, 2.0, 5.0, 10.0],
                peak_spl_db: vec![110.0, 100.0, 90.0, 85.0],
                total_spl_db: vec![115.0, 108.0, 100.0, 98.0],
                log_axis: false,
                through: None,
            },
            Sweep {
                title: "rail stacks, V0 = 10 V".into(),
                parameter: "f0".into(),
                unit: "Hz".into(),
                values: vec![1e3, 2e3, 5e3, 1e4, 2e4],
                peak_spl_db: vec![110.0, 100.0, 90.0, 85.0, 88.0],
                total_spl_db: vec![115.0, 108.0, 100.0, 98.0, 99.0],
                log_axis: true,
                through: None,
            },
        ],
        convergence: Some(Convergence {
            evaluations: vec![10, 20, 40, 80],
            hypervolume: vec![10.0, 50.0, 70.0, 72.0],
            reference_point: vec![120.0, 122.0],
            objectives: Vec::new(),
            unit: String::new(),
        }),
        sensitivity: Some(Sensitivity {
            objective: "peak SPL".into(),
            unit: "dB".into(),
            nominal: 85.0,
            rows: vec![
                SensitivityRow {
                    parameter: "friction coefficient".into(),
                    unit: "".into(),
                    low_value: 0.3,
                    high_value: 0.5,
                    objective_at_low: 80.0,
                    objective_at_high: 95.0,
                },
                SensitivityRow {
                    parameter: "speed".into(),
                    unit: "km/h".into(),
                    low_value: 10.0,
                    high_value: 30.0,
                    objective_at_low: 84.0,
                    objective_at_high: 87.0,
                },
            ],
        }),
        robust_baseline: None,
        audio: vec![
            PressureSignal {
                label: "baseline".into(),
                sample_rate_hz: rate,
                pressure_pa: sine(20_000, rate, 365.0, 2.0),
                passby_time_s: Some(3.5),
            },
            PressureSignal {
                label: KNEE.into(),
                sample_rate_hz: rate,
                pressure_pa: sine(20_000, rate, 365.0, 0.2),
                passby_time_s: Some(3.5),
            },
        ],
        sensitivity_study: None,
        quench_margins: Vec::new(),
        quench_ranking: Vec::new(),
        decision: None,
        limitations: Vec::new(),
        audio_summary: None,
        provenance: Some(Provenance {
            run,
            evaluation_budget: Some(100),
            evaluations: Some(80),
            stop_reason: Some(StopReason::Converged.describe().to_string()),
        }),
        warnings: vec![Warning {
            kind: WarningKind::Calibrated,
            message: "friction coefficient calibrated to the measured squeal".into(),
        }],
    }
}
