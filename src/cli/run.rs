//! `dither-opt run`: the main job. Baseline, linear stability, the optimiser's search over
//! voltage amplitude, dither frequency and actuator, the sweeps of the paper's Figs 15, 16,
//! 21 and 22, and the design report.

use std::path::PathBuf;
use std::sync::Arc;

use rayon::prelude::*;

use dither_opt::model::{DesignOutcome, DesignPoint, DesignProblem, Model};
use dither_opt::optimise::{self, Evaluator, RunOptions, Settings};
use dither_opt::report::data::{
    ElongationHistory, InputRow, Provenance, Recommendation, ReportData, Role, Sweep, Warning,
    WarningKind,
};
use dither_opt::report::from_run::{self, Simulated};
use dither_opt::report::output::{default_output_dir, OutputDir, RunRecord};
use dither_opt::report::progress::Progress;

use super::{failure, load, CliError};

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Output directory (default: results/<problem name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Evaluation budget of the optimiser (designs simulated; cache hits are free); default
    /// `[design.optimiser] max_evaluations`.
    #[arg(long)]
    pub budget: Option<usize>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Skip the one-parameter sweeps (Figs 15, 16, 21, 22).
    #[arg(long)]
    pub no_sweeps: bool,
    /// Continue from the checkpoint of an earlier, interrupted run of the same problem and
    /// search settings (kept in `<out>/.checkpoint/`; a changed problem never resumes).
    #[arg(long)]
    pub resume: bool,
    /// The sensitivity study of the recommended designs.
    #[command(flatten)]
    pub sensitivity: super::sensitivity::RunArgs,
}

/// One point of a sweep: catalogue index, kind (0: V0, 1: f0), V0 (V), f0 (Hz).
type SweepJob = (usize, usize, f64, f64);

/// The V0 and f0 sweeps of each catalogue entry around the paper's design (10 V, 10 kHz).
fn sweeps(model: &Model) -> Vec<Sweep> {
    let d = &model.loaded.problem.design;
    let lerp = |r: [f64; 2], i: usize| r[0] + (r[1] - r[0]) * i as f64 / 4.0;
    // (catalogue index, sweep kind 0 = V0 / 1 = f0, V0, f0)
    let mut jobs: Vec<SweepJob> = Vec::new();
    for (a, entry) in model.actuators.iter().enumerate() {
        let amplitude = d.amplitude_range(entry.actuator.name());
        let vmax = amplitude[1].min(dither_opt::actuator::limits::max_amplitude(
            &entry.actuator,
            entry.actuator.bias(),
        ));
        for i in 0..5 {
            jobs.push((
                a,
                0,
                lerp([amplitude[0], vmax], i),
                10_000f64.clamp(d.frequency_hz[0], d.frequency_hz[1]),
            ));
            jobs.push((
                a,
                1,
                10f64.clamp(amplitude[0], vmax),
                lerp(d.frequency_hz, i),
            ));
        }
    }
    let outcomes: Vec<DesignOutcome> = jobs
        .par_iter()
        .map(|&(a, _, v, f)| {
            model.evaluate(&DesignPoint {
                actuator: Some(a),
                amplitude: v,
                frequency: f,
                relative_bandwidth: None,
            })
        })
        .collect();
    let mut out = Vec::new();
    for (a, entry) in model.actuators.iter().enumerate() {
        for kind in 0..2 {
            let picked: Vec<(&SweepJob, &DesignOutcome)> = jobs
                .iter()
                .zip(&outcomes)
                .filter(|(j, _)| j.0 == a && j.1 == kind)
                .collect();
            let level = |o: &DesignOutcome, total: bool| {
                let level = if total {
                    o.second_level()
                } else {
                    o.first_level()
                };
                level.unwrap_or(f64::NAN)
            };
            out.push(Sweep {
                title: format!(
                    "{}: {}",
                    entry.actuator.name(),
                    if kind == 0 {
                        "voltage amplitude at f0 = 10 kHz"
                    } else {
                        "dither frequency at V0 = 10 V"
                    }
                ),
                parameter: if kind == 0 { "V0".into() } else { "f0".into() },
                unit: if kind == 0 { "V".into() } else { "Hz".into() },
                values: picked
                    .iter()
                    .map(|(j, _)| if kind == 0 { j.2 } else { j.3 })
                    .collect(),
                peak_spl_db: picked.iter().map(|(_, o)| level(o, false)).collect(),
                total_spl_db: picked.iter().map(|(_, o)| level(o, true)).collect(),
                log_axis: false,
            });
        }
    }
    out
}

fn inputs(model: &Model) -> Vec<InputRow> {
    let p = &model.loaded.problem;
    let c = &model.contact;
    let row = |key: &str, value: String, unit: &str, source: &str| InputRow {
        key: key.into(),
        value,
        unit: unit.into(),
        source: source.into(),
    };
    vec![
        row(
            "operating.speed_kmh",
            format!("{}", p.operating.speed_kmh),
            "km/h",
            "problem file",
        ),
        row(
            "operating.normal_force",
            format!("{}", p.operating.normal_force),
            "N",
            "problem file",
        ),
        row(
            "operating.lateral_creepage",
            format!("{}", p.operating.lateral_creepage),
            "-",
            "problem file",
        ),
        row(
            "contact a x b",
            format!("{:.2} x {:.2}", c.patch.a * 1e3, c.patch.b * 1e3),
            "mm",
            "Hertz (built)",
        ),
        row(
            "contact k_H",
            format!("{:.3e}", c.normal.stiffness),
            "N/m",
            "Hertz (built)",
        ),
        row(
            "contact mu_stat",
            format!("{:.3}", c.mu_static),
            "-",
            "Eq 13 (built)",
        ),
        row(
            "wheel modes",
            format!("{}", model.wheel.modes.len()),
            "-",
            "built-in FE or import",
        ),
        row(
            "track terms (lateral, vertical)",
            format!(
                "{}, {}",
                model.track.lateral.terms.len(),
                model.track.vertical.terms.len()
            ),
            "-",
            "passive fit",
        ),
        row(
            "simulation.sample_rate_hz",
            format!("{}", p.simulation.sample_rate_hz),
            "Hz",
            "problem file",
        ),
        row(
            "radiation.band_hz",
            format!("{:?}", p.radiation.band_hz),
            "Hz",
            "problem file",
        ),
    ]
}

/// Runs `run`.
pub fn run(args: &Args, quiet: bool, verbose: u8) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    let (mut record, started) = RunRecord::start(&loaded.hash, loaded.problem.seed);
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = args.threads {
            b = b.num_threads(t);
        }
        b.build().map_err(failure)?
    };
    pool.install(|| -> Result<(), CliError> {
        let say = |m: &str| {
            if !quiet {
                eprintln!("{m}");
            }
        };
        say("building the model (wheel modes, track fits, contact, radiator)...");
        let model = super::build_model(&loaded)?;
        say("baseline and linear stability...");
        let baseline = Simulated::of(&model, "baseline", &DesignPoint::BASELINE);
        let stability = model.stability();
        let problem = DesignProblem::robust(&model).map_err(|e| match e {
            dither_opt::model::ModelError::Problem(p) => CliError::Input(p),
            other => CliError::Failure(other.to_string()),
        })?;
        if loaded.problem.robust.is_active() {
            say(&format!(
                "robust design: every design at {} conditions ({})",
                problem.condition_names().len(),
                loaded.problem.robust.describe()
            ));
        }
        let mut settings: Settings = loaded
            .problem
            .design
            .optimiser
            .settings(loaded.problem.seed);
        if let Some(budget) = args.budget {
            settings.limits.max_evaluations = budget;
        }
        let budget = settings.limits.max_evaluations;
        let progress = Progress::new(budget as u64, quiet);
        let bar = progress.bar().clone();
        // Ctrl-C stops the search cleanly after the running batch; what was found is written.
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        {
            let stop = Arc::clone(&stop);
            // A second handler cannot be installed in the same process (tests); then Ctrl-C
            // simply ends the process as usual.
            let _ =
                ctrlc::set_handler(move || stop.store(true, std::sync::atomic::Ordering::SeqCst));
        }
        let dir = args
            .out
            .clone()
            .unwrap_or_else(|| default_output_dir(&loaded.problem.name));
        let checkpoint_dir = dir.join(".checkpoint");
        if !args.resume {
            // A fresh run starts fresh: an old checkpoint of this problem is removed.
            let _ = std::fs::remove_dir_all(&checkpoint_dir);
        }
        let options = RunOptions {
            settings,
            stop: Some(Arc::clone(&stop)),
            checkpoint: Some(optimise::CheckpointOptions {
                directory: checkpoint_dir.clone(),
                problem_hash: loaded.hash.clone(),
            }),
            progress: Some(Box::new(move |p: &optimise::Progress| {
                bar.set_position(p.evaluations);
                if verbose > 0 {
                    bar.suspend(|| {
                        eprintln!(
                            "batch {}: {} evaluations, {} on the front, hypervolume {:.4e}",
                            p.batch, p.evaluations, p.front_size, p.hypervolume
                        )
                    });
                }
            })),
        };
        let mut result = optimise::optimise(&problem, options).map_err(failure)?;
        progress.finish("search done");
        // No control is always a choice, at zero effort: what it is as good as leaves the
        // front (judged as the search judged every design, over the conditions of a robust
        // design).
        let no_control = problem.judge(&DesignPoint::BASELINE);
        let dropped = result
            .drop_dominated_by_reference(&no_control.objectives, &problem.objective_resolutions());
        if dropped > 0 {
            say(&format!(
                "{dropped} front designs left out: no control is as good in every objective"
            ));
        }
        // Recommended designs: knee, lowest peak, lowest total, lowest effort (on the front).
        let front = &result.front;
        let pick = |key: &dyn Fn(usize) -> f64| -> Option<usize> {
            front
                .iter()
                .copied()
                .min_by(|a, b| key(*a).total_cmp(&key(*b)))
        };
        let eval = |i: usize| &result.evaluations[i].1;
        let mut roles: Vec<(Role, usize)> = Vec::new();
        if let Some(k) = result.knee {
            roles.push((Role::Knee, k));
        }
        for (role, idx) in [
            (Role::LowestPeak, pick(&|i| eval(i).objectives[0])),
            (Role::LowestTotal, pick(&|i| eval(i).objectives[1])),
            (
                Role::LowestEffort,
                pick(&|i| {
                    eval(i)
                        .details
                        .limits
                        .as_ref()
                        .map_or(f64::INFINITY, |l| l.reactive_power)
                }),
            ),
        ] {
            if let Some(i) = idx {
                roles.push((role, i));
            }
        }
        say("re-simulating the recommended designs and the sweeps...");
        let mut chosen: Vec<usize> = roles.iter().map(|r| r.1).collect();
        chosen.sort_unstable();
        chosen.dedup();
        let selected: Vec<(usize, Simulated)> = chosen
            .par_iter()
            .map(|&i| {
                let name = from_run::design_name(i, eval(i));
                (i, Simulated::of(&model, &name, &eval(i).details.design))
            })
            .collect();
        let sweeps = if args.no_sweeps {
            Vec::new()
        } else {
            sweeps(&model)
        };

        let mut data = ReportData {
            problem_name: loaded.problem.name.clone(),
            headline_labels: dither_opt::report::data::headline_labels(&loaded.problem),
            inputs: inputs(&model),
            baseline: from_run::squeal_prediction(&model, &baseline, &stability),
            pareto: from_run::pareto_points(&result),
            convergence: from_run::convergence(&result),
            sweeps,
            // Present only for a robust design (the plain judgement attaches none).
            robust_baseline: no_control.details.robust.clone(),
            ..Default::default()
        };
        for sim in std::iter::once(&baseline).chain(selected.iter().map(|(_, s)| s)) {
            if let Some(s) = from_run::spectrum_series(&model, sim) {
                data.spectra.push(s);
            }
            data.time_histories.push(from_run::time_history(sim));
            data.audio.push(from_run::pressure_signal(sim));
        }
        for (_, sim) in &selected {
            let limit = sim.outcome.limits.as_ref().and_then(|l| l.elongation_limit);
            if let Some(limit_m) = limit {
                // The bias's static offset, as in the limit check.
                let offset = sim
                    .outcome
                    .design
                    .actuator
                    .and_then(|i| model.actuators.get(i))
                    .map_or(0.0, |a| a.static_rail_offset());
                let w = &sim.output.window;
                let step = w.len().div_ceil(4000).max(1);
                data.elongation.push(ElongationHistory {
                    label: sim.label.clone(),
                    time_s: w.time.iter().step_by(step).copied().collect(),
                    elongation_m: w
                        .rail_lateral_displacement
                        .iter()
                        .step_by(step)
                        .map(|y| y + offset)
                        .collect(),
                    limit_m,
                });
            }
        }
        for (i, sim) in &selected {
            data.designs.push(from_run::judged_summary(
                &model,
                &sim.label,
                &sim.outcome,
                &eval(*i).details,
            ));
            for (role, j) in &roles {
                if j == i {
                    data.recommended.push(Recommendation {
                        role: *role,
                        design: sim.label.clone(),
                    });
                }
            }
        }
        let studied: Vec<_> = selected
            .iter()
            .map(|(_, s)| (s.label.clone(), s.outcome.design))
            .collect();
        data.sensitivity_study = super::sensitivity::of_run(
            &model,
            &studied,
            &data.recommended,
            &args.sensitivity,
            quiet,
        )?;
        data.quench_ranking = from_run::quench_ranking(&result);
        if !args.sensitivity.no_sensitivity {
            // The recommended designs; without any, the designs that quench in the most
            // conditions.
            let mut margin_designs: Vec<(String, DesignPoint)> = Vec::new();
            for r in &data.recommended {
                if let Some((label, design)) = studied.iter().find(|(l, _)| *l == r.design) {
                    if !margin_designs.iter().any(|(_, d)| d == design) {
                        margin_designs.push((label.clone(), *design));
                    }
                }
            }
            if margin_designs.is_empty() {
                for q in data.quench_ranking.iter().take(MARGIN_RANKED) {
                    let design = result.evaluations[q.index].1.details.design;
                    margin_designs.push((q.design.clone(), design));
                }
            }
            data.quench_margins = quench_margins(&model, &margin_designs, quiet)?;
        }
        data.warnings.extend(louder_than_no_control(&data));
        for w in &model.wheel.warnings {
            data.warnings.push(Warning {
                kind: WarningKind::Other,
                message: format!("wheel: {w}"),
            });
        }
        for w in &model.contact.warnings {
            data.warnings.push(Warning {
                kind: WarningKind::Extrapolated,
                message: format!("contact: {w:?}"),
            });
        }
        // A stack whose data contradict each other, located at its catalogue entry.
        for (i, a) in model.actuators.iter().enumerate() {
            if let dither_opt::actuator::Actuator::RailStack(stack) = &a.actuator {
                for finding in &stack.findings {
                    data.warnings.push(Warning {
                        kind: WarningKind::Other,
                        message: format!(
                            "{}: actuators.entry[{i}] \"{}\": {finding}",
                            loaded.source.name.display(),
                            stack.name
                        ),
                    });
                }
            }
        }
        record.finish(started);
        data.provenance = Some(Provenance {
            run: record.clone(),
            evaluation_budget: Some(budget as u64),
            evaluations: Some(result.evaluations.len() as u64),
            stop_reason: Some(result.stop_reason.describe().to_string()),
        });

        let dir = args
            .out
            .clone()
            .unwrap_or_else(|| default_output_dir(&loaded.problem.name));
        let mut out = OutputDir::create(&dir).map_err(failure)?;
        out.write("evaluations.csv", evaluations_csv(&result).as_bytes())
            .map_err(failure)?;
        let front_json: Vec<_> = result
            .front
            .iter()
            .map(|&i| &result.evaluations[i])
            .collect();
        out.write_json(
            "pareto.json",
            &super::with_provenance(&loaded, serde_json::json!({ "front": front_json })),
        )
        .map_err(failure)?;
        out.write_json("run.json", &record).map_err(failure)?;
        dither_opt::report::write_report_into(&mut out, &data).map_err(failure)?;
        let files = out.commit().map_err(failure)?;
        if !stop.load(std::sync::atomic::Ordering::SeqCst) {
            // A finished search needs no checkpoint; an interrupted one keeps it for --resume.
            let _ = std::fs::remove_dir_all(&checkpoint_dir);
        }
        if !quiet {
            if let Some(b) = &data.baseline {
                println!(
                    "baseline: peak {:.1} dB at {:.0} Hz, total {:.1} dB",
                    b.peak_spl_db, b.frequency_hz, b.total_spl_db
                );
            }
            for d in &data.designs {
                println!(
                    "{}: peak {:.1} dB, total {:.1} dB, feasible {}",
                    d.name, d.peak_spl_db, d.total_spl_db, d.feasible
                );
            }
            println!(
                "{} evaluations, {} on the front; {} files in {}",
                result.evaluations.len(),
                result.front.len(),
                files.len(),
                dir.display()
            );
        }
        Ok(())
    })
}

fn evaluations_csv(result: &optimise::RunResult<DesignOutcome>) -> String {
    let mut s = String::from(
        "index,actuator,amplitude_v,frequency_hz,relative_bandwidth,state,peak_spl_db,total_spl_db,feasible,label,quenched_conditions\n",
    );
    for (i, ((_, e), label)) in result.evaluations.iter().zip(&result.labels).enumerate() {
        let d = &e.details;
        // "k/n" of a robust design: the conditions in which it quenches the squeal.
        let quenched = d.robust.as_ref().map_or(String::new(), |r| {
            format!("{}/{}", r.quenched_count(), r.conditions.len())
        });
        s += &format!(
            "{i},{},{},{},{},{},{},{},{},{:?},{quenched}\n",
            d.actuator,
            d.design.amplitude,
            d.design.frequency,
            d.design
                .relative_bandwidth
                .map_or(String::new(), |w| w.to_string()),
            d.state.describe(),
            e.objectives[0],
            e.objectives[1],
            e.is_feasible(),
            label
        );
    }
    s
}

/// A warning for every recommended design that is not quieter than no control in the
/// objective it is recommended for: the search found nothing better there, and the report
/// must not read as if it had.
fn louder_than_no_control(data: &ReportData) -> Vec<Warning> {
    // A robust design is compared with no control judged the same way.
    let base = match (&data.robust_baseline, &data.baseline) {
        (Some(r), _) => (r.peak_spl_db, r.total_spl_db),
        (None, Some(b)) => (b.peak_spl_db, b.total_spl_db),
        (None, None) => return Vec::new(),
    };
    data.recommended_designs()
        .into_iter()
        .filter_map(|(role, d)| {
            let (level, reference, what) = match role {
                Role::LowestTotal => (d.total_spl_db, base.1, "total"),
                _ => (d.peak_spl_db, base.0, "peak"),
            };
            (level >= reference).then(|| Warning {
                kind: WarningKind::Other,
                message: format!(
                    "{} ({}) is not quieter than no control: {what} SPL {level:.1} dB against \
                     {reference:.1} dB without control",
                    d.name,
                    role.title()
                ),
            })
        })
        .collect()
}

/// Points of the quench-margin scan of each input.
const MARGIN_POINTS: usize = 9;

/// Designs of the quench ranking whose margins are scanned when nothing is recommended.
const MARGIN_RANKED: usize = 3;

/// The quench margins of `designs` along the wheel's frequency shift and the speed: over the problem's `[robust.uncertain]` ranges where it gives them, else over the
/// sensitivity study's default ranges.
fn quench_margins(
    model: &Model,
    designs: &[(String, DesignPoint)],
    quiet: bool,
) -> Result<Vec<dither_opt::sensitivity::QuenchMargin>, CliError> {
    use dither_opt::sensitivity::{Factor, FactorKind};
    let uncertain = model.loaded.problem.robust.uncertain.as_ref();
    let factors: Vec<(FactorKind, f64, f64)> =
        [FactorKind::WheelFrequencyShift, FactorKind::SpeedKmh]
            .into_iter()
            .map(|kind| {
                let given = uncertain
                    .and_then(|u| u.ranges().into_iter().find(|r| r.key == kind.key()))
                    .map(|r| (r.min, r.max));
                let (low, high) = given.unwrap_or_else(|| {
                    let f = Factor::with_default_range(kind, model);
                    (f.low, f.high)
                });
                (kind, low, high)
            })
            .collect();
    if !quiet {
        eprintln!(
            "quench margins of {} design(s) along {} input(s)...",
            designs.len(),
            factors.len()
        );
    }
    dither_opt::sensitivity::quench_margins(model, designs, &factors, MARGIN_POINTS)
        .map_err(failure)
}
