//! `dither-opt report DIR` and `dither-opt compare DIR1 DIR2`: rebuild a report from the
//! files of an earlier run, or put two runs side by side, without re-simulating.

use std::path::PathBuf;

use dither_opt::report::{compare, read_report_data, write_comparison, write_report, OutputLock};

use super::{failure, report_error, CliError};

/// Arguments of `report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Directory of an earlier `dither-opt run` (holds report-data.json).
    pub dir: PathBuf,
}

/// Arguments of `compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// First run's directory.
    pub first: PathBuf,
    /// Second run's directory.
    pub second: PathBuf,
    /// Where to write the comparison (default: the first run's directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `report`: the data are read and checked before anything is written, and the dir
/// is locked against a run writing into it meanwhile.
pub fn run_report(args: &ReportArgs) -> Result<(), CliError> {
    let data = read_report_data(&args.dir).map_err(report_error)?;
    let _lock = OutputLock::acquire(&args.dir).map_err(report_error)?;
    let files = write_report(&args.dir, &data).map_err(report_error)?;
    say!("rebuilt {} files in {}", files.len(), args.dir.display());
    Ok(())
}

/// Runs `compare`.
pub fn run_compare(args: &CompareArgs) -> Result<(), CliError> {
    let a = read_report_data(&args.first).map_err(report_error)?;
    let b = read_report_data(&args.second).map_err(report_error)?;
    let label = |p: &PathBuf| {
        p.file_name().map_or_else(
            || p.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    let comparison = compare(&a, &label(&args.first), &b, &label(&args.second)).map_err(failure)?;
    let dir = args.out.clone().unwrap_or_else(|| args.first.clone());
    let files = write_comparison(&dir, &comparison).map_err(failure)?;
    say!("{} files in {}", files.len(), dir.display());
    Ok(())
}
