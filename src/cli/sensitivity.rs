//! `dither-opt sensitivity`: the one-at-a-time study of the no-control squeal and of a few
//! designs (the recommended designs of an earlier run, or the paper's 10 V / 10 kHz designs
//! on every catalogue entry).

use std::path::{Path, PathBuf};
use std::time::Instant;

use dither_opt::interrupt::Interrupt;
use dither_opt::model::{DesignPoint, Model};
use dither_opt::report::data::{Role, SensitivityRecord};
use dither_opt::report::output::OutputDir;
use dither_opt::report::progress::Progress;
use dither_opt::report::{read_report_data, sensitivity as table};
use dither_opt::sensitivity::{self, Objective, Recommended, SensitivityStudy, Settings, Subject};

use super::{failure, load, CliError};

/// Arguments of `sensitivity`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Study the recommended designs of an earlier `dither-opt run` (its output directory);
    /// default: the paper's designs, every catalogue entry at V0 = 10 V, f0 = 10 kHz.
    #[arg(long)]
    pub designs: Option<PathBuf>,
    /// Factors to vary, comma-separated keys (default: all): mu_static,
    /// shear_strength_factor, lateral_creepage, speed_kmh, normal_force,
    /// wheel_damping_factor, receiver_distance, receiver_height, wheel_frequency_shift,
    /// memory_time_factor, tracking_error.
    #[arg(long, value_parser = factor_keys)]
    pub factors: Option<String>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the study as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write sensitivity.json, sensitivity.csv and tornado.svg/png into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The paper's designs (V0 = 10 V, f0 = 10 kHz, within the searched ranges) on every
/// catalogue entry.
pub fn paper_designs(model: &Model) -> Vec<Subject> {
    let d = &model.loaded.problem.design;
    let f0 = 10_000f64.clamp(d.frequency_hz[0], d.frequency_hz[1]);
    model
        .actuators
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let amplitude = d.amplitude_range(a.actuator.name());
            let v0 = 10f64.clamp(amplitude[0], amplitude[1]);
            Subject {
                label: format!("{}-{v0}V-{}kHz", a.actuator.name(), f0 / 1e3),
                design: DesignPoint {
                    actuator: Some(i),
                    amplitude: v0,
                    frequency: f0,
                    relative_bandwidth: None,
                },
            }
        })
        .collect()
}

/// The recommended designs of an earlier run (from its report-data.json), with the designs
/// recommended for lowest peak and lowest total SPL.
fn run_designs(model: &Model, dir: &Path) -> Result<(Vec<Subject>, Vec<Recommended>), CliError> {
    let data = read_report_data(dir).map_err(super::report_error)?;
    let mut subjects = vec![Subject::baseline()];
    for d in &data.designs {
        let var = |name: &str| d.variables.iter().find(|q| q.name == name).map(|q| q.value);
        let (Some((index, _)), Some(v0), Some(f0)) =
            (model.actuator(&d.actuator), var("V0"), var("f0"))
        else {
            return Err(CliError::BadInput(format!(
                "--designs {}: design {} ({}) is not a catalogue entry with V0 and f0 of this problem",
                dir.display(),
                d.name,
                d.actuator
            )));
        };
        subjects.push(Subject {
            label: d.name.clone(),
            design: DesignPoint {
                actuator: Some(index),
                amplitude: v0,
                frequency: f0,
                relative_bandwidth: None,
            },
        });
    }
    let recommended = roles(&subjects, &data.recommended);
    Ok((subjects, recommended))
}

/// The subjects recommended for lowest peak and lowest total SPL (the objectives checked
/// for flips), by design name.
fn roles(
    subjects: &[Subject],
    recommended: &[dither_opt::report::data::Recommendation],
) -> Vec<Recommended> {
    recommended
        .iter()
        .filter_map(|r| {
            let objective = match r.role {
                Role::LowestPeak => Objective::PeakSpl,
                Role::LowestTotal => Objective::TotalSpl,
                _ => return None,
            };
            let subject = subjects.iter().position(|s| s.label == r.design)?;
            Some(Recommended { objective, subject })
        })
        .collect()
}

/// Runs the study with a progress bar (terminal only), returning it with its wall time;
/// [`CliError::Interrupted`] once `interrupt` is requested.
pub fn study_with_progress(
    model: &Model,
    settings: &Settings,
    subjects: &[Subject],
    recommended: &[Recommended],
    quiet: bool,
    interrupt: &Interrupt,
) -> Result<SensitivityRecord, CliError> {
    let total = sensitivity::evaluation_count(settings, subjects);
    let progress = Progress::new(total as u64, quiet);
    let started = Instant::now();
    let study = sensitivity::run_interruptible(
        model,
        settings,
        subjects,
        recommended,
        &|| progress.inc(1),
        interrupt,
    )
    .map_err(|e| match e {
        sensitivity::SensitivityError::Interrupted => CliError::Interrupted("sensitivity".into()),
        other => failure(other),
    })?;
    progress.finish("sensitivity done");
    Ok(SensitivityRecord {
        study,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

fn print_tables(study: &SensitivityStudy) {
    for (i, s) in study.subjects.iter().enumerate() {
        say!("{}:", s.label);
        let (headers, rows) = table::subject_table(study, i);
        print!("{}", table::text_table(&headers, &rows));
        say!();
    }
    let flags = study.flags();
    if flags.is_empty() {
        say!(
            "no recommendation flips (tolerance {} dB)",
            study.flip_tolerance_db
        );
    }
    for f in flags {
        say!("flag: {f}");
    }
}

/// Runs `sensitivity`.
pub fn run(args: &Args, quiet: bool) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    let mut settings = Settings::default();
    if let Some(keys) = &args.factors {
        settings = settings
            .with_factor_keys(keys)
            .map_err(|e| CliError::BadInput(format!("--factors: {e}")))?;
    }
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = args.threads {
            b = b.num_threads(t);
        }
        b.build().map_err(failure)?
    };
    pool.install(|| -> Result<(), CliError> {
        if !quiet {
            eprintln!("building the model...");
        }
        let model = super::build_model(&loaded)?;
        let (subjects, recommended) = match &args.designs {
            Some(dir) => run_designs(&model, dir)?,
            None => (paper_designs(&model), Vec::new()),
        };
        let record = study_with_progress(
            &model,
            &settings,
            &subjects,
            &recommended,
            quiet,
            &Interrupt::new(),
        )?;
        let study = &record.study;
        if args.json {
            super::print_json(&super::with_provenance(
                &loaded,
                serde_json::json!({ "study": study, "wall_time_s": record.wall_time_s }),
            ))?;
        } else {
            print_tables(study);
            say!(
                "{} evaluations in {:.1} s",
                study.evaluations,
                record.wall_time_s
            );
        }
        if let Some(dir) = &args.out {
            let mut out = OutputDir::create(dir).map_err(failure)?;
            out.write_json(
                "sensitivity.json",
                &super::with_provenance(
                    &loaded,
                    serde_json::json!({ "study": study, "wall_time_s": record.wall_time_s }),
                ),
            )
            .map_err(failure)?;
            out.write("sensitivity.csv", table::csv(study).as_bytes())
                .map_err(failure)?;
            let figure = table::tornado(study).map_err(failure)?;
            out.write("tornado.svg", figure.svg.as_bytes())
                .map_err(failure)?;
            out.write("tornado.png", &figure.png).map_err(failure)?;
            let files = out.commit().map_err(failure)?;
            if !quiet {
                eprintln!("{} files in {}", files.len(), dir.display());
            }
        }
        Ok(())
    })
}

/// The sensitivity options of `run`.
/// A list of sensitivity factor keys that [`Settings::with_factor_keys`] accepts (clap exits
/// with code 2 on an error).
fn factor_keys(text: &str) -> Result<String, String> {
    Settings::default()
        .with_factor_keys(text)
        .map(|_| text.to_string())
        .map_err(|e| e.to_string())
}

#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Skip the one-at-a-time sensitivity study of the recommended designs.
    #[arg(long)]
    pub no_sensitivity: bool,
    /// Factors of the sensitivity study, comma-separated keys (default: all; see
    /// `dither-opt sensitivity --help`). Checked when the command line is read, before any
    /// work.
    #[arg(long, value_parser = factor_keys)]
    pub sensitivity_factors: Option<String>,
}

/// The study of a run's recommended designs (`designs`: label and design, in report order;
/// the lowest-peak and lowest-total recommendations are checked for flips), or `None` with
/// `--no-sensitivity`. Logs its cost on stderr unless quiet. [`CliError::Interrupted`]
/// once `interrupt` is requested.
pub fn of_run(
    model: &Model,
    designs: &[(String, DesignPoint)],
    recommended: &[dither_opt::report::data::Recommendation],
    args: &RunArgs,
    quiet: bool,
    interrupt: &Interrupt,
) -> Result<Option<SensitivityRecord>, CliError> {
    let mut settings = Settings::default();
    if let Some(keys) = &args.sensitivity_factors {
        settings = settings
            .with_factor_keys(keys)
            .map_err(|e| CliError::BadInput(format!("--sensitivity-factors: {e}")))?;
    }
    if args.no_sensitivity || !settings.in_run {
        return Ok(None);
    }
    let mut subjects = vec![Subject::baseline()];
    subjects.extend(designs.iter().map(|(label, design)| Subject {
        label: label.clone(),
        design: *design,
    }));
    let roles = roles(&subjects, recommended);
    if !quiet {
        eprintln!(
            "sensitivity of the baseline and {} design(s) to {} factor(s) ({} evaluations)...",
            subjects.len() - 1,
            settings.factors.len(),
            sensitivity::evaluation_count(&settings, &subjects)
        );
    }
    let record = study_with_progress(model, &settings, &subjects, &roles, quiet, interrupt)?;
    if !quiet {
        eprintln!(
            "sensitivity: {} evaluations in {:.1} s, {} flag(s)",
            record.study.evaluations,
            record.wall_time_s,
            record.study.flags().len()
        );
    }
    Ok(Some(record))
}
