//! `dither-opt sensitivity`: the one-at-a-time study of the no-control squeal and of a few
//! designs (the recommended designs of an earlier run, or the paper's 10 V / 10 kHz designs
//! on every catalogue entry).

use std::path::{Path, PathBuf};

use dither_opt::interrupt::Interrupt;
use dither_opt::model::{DesignPoint, Model};
use dither_opt::report::{read_report_data, sensitivity as table};
use dither_opt::run::sensitivity::{flip_checks, paper_designs, study};
use dither_opt::sensitivity::{Recommended, SensitivityError, SensitivityStudy, Settings, Subject};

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
    let recommended = flip_checks(&subjects, &data.recommended);
    Ok((subjects, recommended))
}

/// The study's settings with the factors of `keys` (all without), `flag` naming the
/// option in the error.
pub fn settings(keys: Option<&str>, flag: &str) -> Result<Settings, CliError> {
    let settings = Settings::default();
    match keys {
        Some(keys) => settings
            .with_factor_keys(keys)
            .map_err(|e| CliError::BadInput(format!("{flag}: {e}"))),
        None => Ok(settings),
    }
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
    let settings = settings(args.factors.as_deref(), "--factors")?;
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
        let bar = super::WorkBar::new(quiet);
        let record = study(
            &model,
            &settings,
            &subjects,
            &recommended,
            &bar,
            &Interrupt::new(),
        )
        .map_err(|e: SensitivityError| failure(e))?;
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
            let provenance = dither_opt::report::with_provenance(
                &loaded,
                serde_json::json!({ "study": study, "wall_time_s": record.wall_time_s }),
            );
            let files = table::write_files(dir, study, &provenance).map_err(failure)?;
            if !quiet {
                eprintln!("{} files in {}", files.len(), dir.display());
            }
        }
        Ok(())
    })
}

/// A list of sensitivity factor keys that [`Settings::with_factor_keys`] accepts (clap exits
/// with code 2 on an error).
fn factor_keys(text: &str) -> Result<String, String> {
    Settings::default()
        .with_factor_keys(text)
        .map(|_| text.to_string())
        .map_err(|e| e.to_string())
}

/// The sensitivity options of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Skip the one-at-a-time sensitivity study of the recommended designs.
    #[arg(long)]
    pub no_sensitivity: bool,
    /// Skip the quench margins along the wheel's frequency shift and the speed (the run's
    /// costliest phase after the search and the sweeps).
    #[arg(long)]
    pub no_margins: bool,
    /// Factors of the sensitivity study, comma-separated keys (default: all; see
    /// `dither-opt sensitivity --help`). Checked when the command line is read, before any
    /// work.
    #[arg(long, value_parser = factor_keys)]
    pub sensitivity_factors: Option<String>,
}
