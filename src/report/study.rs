//! The files of a network study (`crate::study`): the variant problem files, the study
//! record, the Slurm script and its list, and the merged summary (`study.csv`,
//! `study.json`, `study.html`); and the readers of a study's output dir and of its
//! variants' results. Every file is written atomically through [`OutputDir`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::data::ReportData;
use super::document::{fmt_db, fmt_num, Block, Document};
use super::output::OutputDir;
use super::plots::study_designs;
use super::{csv, html, read_report_data, ReportError, RUN_RECORD_FILE};
use crate::problem::actuators::{ActuatorInput, DriveInput};
use crate::problem::Problem;
use crate::study::slurm::{SubmittedJobs, JOBS_FILE, LIST_FILE, SCRIPT_FILE};
use crate::study::summary::{FrontDesign, StudySummary, VariantResult, NO_CONTROL};
use crate::study::{Planned, RunOutcome, StudyRecord, PROBLEMS_DIR, SLURM_DIR};

/// The study record's file name in a study's output dir.
pub const STUDY_RECORD_FILE: &str = "variants.json";
/// The merged table as CSV.
pub const SUMMARY_CSV: &str = "study.csv";
/// The merged table as JSON.
pub const SUMMARY_JSON: &str = "study.json";
/// The summary report.
pub const SUMMARY_HTML: &str = "study.html";

/// Writes the variant problem files (`DIR/problems/<variant>.toml`, replacing the previous
/// set whole: a variant no longer in the study loses its file) and the study record
/// (`DIR/variants.json`).
pub fn write_study_files(
    dir: &Path,
    record: &StudyRecord,
    problems: &[(String, String)],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = OutputDir::create_replacing(&dir.join(PROBLEMS_DIR))?;
    for (name, text) in problems {
        out.write(&format!("{name}.toml"), text.as_bytes())?;
    }
    let mut files = out.commit()?;
    let mut out = OutputDir::create(dir)?;
    out.write_json(STUDY_RECORD_FILE, record)?;
    files.extend(out.commit()?);
    Ok(files)
}

/// Writes the job-array script and its list of variants into `DIR/slurm/`.
pub fn write_slurm_files(
    dir: &Path,
    script: &str,
    list: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = OutputDir::create(&dir.join(SLURM_DIR))?;
    out.write(SCRIPT_FILE, script.as_bytes())?;
    out.write(LIST_FILE, list.as_bytes())?;
    out.commit()
}

/// Writes the record of the submitted jobs (`DIR/slurm/jobs.json`).
pub fn write_submitted_jobs(dir: &Path, jobs: &SubmittedJobs) -> Result<(), ReportError> {
    let mut out = OutputDir::create(&dir.join(SLURM_DIR))?;
    out.write_json(JOBS_FILE, jobs)?;
    out.commit().map(drop)
}

/// A JSON file of a study's output dir, read as `T`; a missing or malformed one is
/// [`ReportError::BadReportData`] with `missing` as the reason when absent.
fn read_json<T: for<'de> Deserialize<'de>>(path: &Path, missing: &str) -> Result<T, ReportError> {
    let bad = |reason: String| ReportError::BadReportData {
        path: path.to_path_buf(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => bad(missing.to_string()),
        _ => ReportError::io(path, e),
    })?;
    serde_json::from_str(&text).map_err(|e| bad(format!("not the file dither-opt writes: {e}")))
}

/// The study record of a study's output dir.
pub fn read_study_record(dir: &Path) -> Result<StudyRecord, ReportError> {
    read_json(
        &dir.join(STUDY_RECORD_FILE),
        "no such file: not the output dir of a dither-opt study",
    )
}

/// The jobs submitted for a study (none when it has no record of any).
pub fn read_submitted_jobs(dir: &Path) -> SubmittedJobs {
    read_json(&dir.join(SLURM_DIR).join(JOBS_FILE), "").unwrap_or_default()
}

/// What a variant's `run.json` says; `None` when it has none. A `run.json` that cannot be
/// read as one is a run that did not finish.
pub fn read_run_outcome(variant_dir: &Path) -> Option<RunOutcome> {
    let path = variant_dir.join(RUN_RECORD_FILE);
    if !path.exists() {
        return None;
    }
    let Ok(record) = read_json::<super::RunRecord>(&path, "") else {
        return Some(RunOutcome {
            tool_version: String::new(),
            problem_sha256: String::new(),
            complete: false,
        });
    };
    let complete = !record.interrupted
        && record.phases.iter().all(|p| {
            matches!(
                p.state,
                super::output::PhaseState::Done | super::output::PhaseState::NotRequested
            )
        });
    Some(RunOutcome {
        tool_version: record.tool_version,
        problem_sha256: record.problem_sha256,
        complete,
    })
}

/// `pareto.json` as far as the summary reads it.
#[derive(Deserialize)]
struct StoredFront {
    front: Vec<(serde::de::IgnoredAny, StoredEvaluation)>,
}

#[derive(Deserialize)]
struct StoredEvaluation {
    objectives: Vec<Option<f64>>,
    details: StoredOutcome,
}

#[derive(Deserialize)]
struct StoredOutcome {
    design: crate::model::DesignPoint,
    actuator: String,
    #[serde(default)]
    limits: Option<StoredLimits>,
    #[serde(default)]
    robust: Option<crate::model::RobustFigures>,
}

#[derive(Deserialize)]
struct StoredLimits {
    reactive_power: Option<f64>,
}

/// An actuator's kind and drive as the summary shows it (`rail stack (sine)`).
pub fn actuator_kind(entry: &ActuatorInput) -> String {
    let (kind, drive) = match entry {
        ActuatorInput::WheelPatches(p) => ("wheel patches", &p.drive),
        ActuatorInput::RailStack(s) => ("rail stack", &s.drive),
    };
    let drive = match drive {
        DriveInput::Sine => "sine",
        DriveInput::TrackingSine { .. } => "tracking sine",
        DriveInput::Random { .. } => "random",
    };
    format!("{kind} ({drive})")
}

/// A finished variant's results: its report data, its front (`pareto.json`) and the
/// actuators of its problem.
pub fn read_variant_result(
    variant: &Planned,
    problem: &Problem,
) -> Result<VariantResult, ReportError> {
    let data: ReportData = read_report_data(&variant.out)?;
    let stored: StoredFront = read_json(
        &variant.out.join("pareto.json"),
        "no such file: the run wrote no front",
    )?;
    let baseline_db = match (&data.robust_baseline, &data.baseline) {
        (Some(r), _) => Some([r.peak_spl_db, r.total_spl_db]),
        (None, Some(b)) => Some([b.peak_spl_db, b.total_spl_db]),
        (None, None) => None,
    };
    let front = stored
        .front
        .into_iter()
        .filter_map(|(_, e)| {
            let level = |i: usize| e.objectives.get(i).copied().flatten();
            Some(FrontDesign {
                actuator: e.details.actuator,
                amplitude_v: e.details.design.amplitude,
                frequency_hz: e.details.design.frequency,
                headline_db: [level(0)?, level(1)?],
                effort_va: e.details.limits.and_then(|l| l.reactive_power),
                quenched: e
                    .details
                    .robust
                    .as_ref()
                    .map(|r| (r.quenched_count(), r.condition_count())),
            })
        })
        .collect();
    // No list: the search chose among the whole catalogue.
    let names = if problem.design.actuators.is_empty() {
        problem.actuators.names()
    } else {
        problem.design.actuators.clone()
    };
    let actuators = names
        .iter()
        .map(|name| {
            let kind = problem
                .actuators
                .get(name)
                .map_or_else(|| "-".to_string(), actuator_kind);
            (name.clone(), kind)
        })
        .collect();
    Ok(VariantResult {
        name: variant.name.clone(),
        problem_sha256: variant.problem_sha256.clone(),
        headline_labels: data.headline_labels.clone(),
        baseline_db,
        actuators,
        front,
    })
}

/// A number with full precision, or an empty cell.
fn cell(value: Option<f64>) -> String {
    value
        .filter(|v| v.is_finite())
        .map_or_else(String::new, |v| format!("{v}"))
}

/// The merged table as CSV, one row per variant and actuator (numbers with full precision,
/// an empty cell where a figure does not apply).
pub fn summary_csv(s: &StudySummary) -> String {
    let mut out = String::from(
        "variant,problem_sha256,baseline_peak_db,baseline_total_db,actuator,kind,\
         recommendation,amplitude_v,frequency_hz,peak_db,total_db,reduction_db,effort_va,\
         quenched,conditions\n",
    );
    for r in &s.rows {
        let cells = [
            r.variant.clone(),
            r.problem_sha256.clone(),
            cell(r.baseline_peak_db),
            cell(r.baseline_total_db),
            r.actuator.clone(),
            r.kind.clone(),
            r.recommendation.clone(),
            cell(r.amplitude_v),
            cell(r.frequency_hz),
            cell(r.peak_db),
            cell(r.total_db),
            cell(Some(r.reduction_db)),
            cell(r.effort_va),
            r.quenched.map_or_else(String::new, |q| q.to_string()),
            r.conditions.map_or_else(String::new, |c| c.to_string()),
        ];
        let cells: Vec<String> = cells.iter().map(|c| csv::field(c)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// The summary report's document.
fn document(s: &StudySummary, figure: Option<(&str, &str)>) -> Document {
    let [peak, total] = &s.headline_labels;
    let opt = |v: Option<f64>, f: fn(f64) -> String| v.map_or_else(|| "-".to_string(), f);
    let mut blocks = vec![Block::Paragraph(format!(
        "{} rows: the recommended design of each actuator in each finished variant (its \
         design on the front with the lowest {peak}, where that is below no control's; \
         otherwise no control). Levels: {peak} and {total}.",
        s.rows.len()
    ))];
    if let Some((name, title)) = figure {
        blocks.push(Block::Figure {
            name: name.to_string(),
            title: title.to_string(),
        });
    }
    blocks.push(Block::Heading {
        level: 2,
        text: "Recommended designs".into(),
    });
    let headers = [
        "#",
        "variant",
        "actuator",
        "kind",
        "recommendation",
        "V0",
        "f0",
        "no control",
        "design",
        "reduction",
        "effort",
        "quenched",
        "problem SHA-256",
    ]
    .map(String::from)
    .to_vec();
    // The variant's number: the plot's axis where the names do not fit under it.
    let mut variants: Vec<&str> = Vec::new();
    let rows = s
        .rows
        .iter()
        .map(|r| {
            if !variants.contains(&r.variant.as_str()) {
                variants.push(&r.variant);
            }
            vec![
                variants.len().to_string(),
                r.variant.clone(),
                r.actuator.clone(),
                r.kind.clone(),
                r.recommendation.clone(),
                opt(r.amplitude_v, |v| format!("{} V", fmt_num(v))),
                opt(r.frequency_hz, |v| format!("{} Hz", fmt_num(v))),
                format!(
                    "{} / {}",
                    opt(r.baseline_peak_db, fmt_db),
                    opt(r.baseline_total_db, fmt_db)
                ),
                format!("{} / {}", opt(r.peak_db, fmt_db), opt(r.total_db, fmt_db)),
                fmt_db(r.reduction_db),
                opt(r.effort_va, |v| format!("{} VA", fmt_num(v))),
                match (r.quenched, r.conditions) {
                    (Some(q), Some(n)) => format!("{q} of {n}"),
                    _ => "-".into(),
                },
                r.problem_sha256.chars().take(12).collect(),
            ]
        })
        .collect();
    blocks.push(Block::Table { headers, rows });
    blocks.push(Block::Heading {
        level: 2,
        text: "Variants that failed or did not finish".into(),
    });
    if s.missing.is_empty() {
        blocks.push(Block::Paragraph("None: every variant finished.".into()));
    } else {
        blocks.push(Block::List(
            s.missing
                .iter()
                .map(|m| format!("{}: {}", m.variant, m.state))
                .collect(),
        ));
    }
    Document {
        title: format!("dither-opt study: {}", s.study),
        blocks,
    }
}

/// Writes the merged table (`study.csv`, `study.json`) and the summary report
/// (`study.html`, self-contained, the plot inlined as SVG; the plot also as
/// `study-designs.svg` and `.png`) into the study's output dir.
/// The files depend on the summary alone: the same results give the same files.
pub fn write_summary(dir: &Path, s: &StudySummary) -> Result<Vec<PathBuf>, ReportError> {
    let designs = s.rows.iter().any(|r| r.recommendation != NO_CONTROL);
    let figure = if designs {
        Some(study_designs(s)?)
    } else {
        None
    };
    let doc = document(
        s,
        figure.as_ref().map(|f| (f.name.as_str(), f.title.as_str())),
    );
    let mut out = OutputDir::create(dir)?;
    if let Some(f) = &figure {
        out.write(&format!("{}.svg", f.name), f.svg.as_bytes())?;
        out.write(&format!("{}.png", f.name), &f.png)?;
    }
    out.write(SUMMARY_CSV, summary_csv(s).as_bytes())?;
    out.write_json(SUMMARY_JSON, s)?;
    out.write(
        SUMMARY_HTML,
        html::render(&doc, figure.as_slice()).as_bytes(),
    )?;
    out.commit()
}
