//! `dither-opt stability`: eigenvalues of the coupled system linearised about the steady
//! curving state.

use std::path::PathBuf;

use super::{load, CliError};

/// Arguments of `stability`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Print every eigenvalue, not only the unstable ones and the least stable few.
    #[arg(long)]
    pub all: bool,
    /// Print as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `stability`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    let model = super::build_model(&loaded)?;
    let report = model.stability();
    if args.json {
        super::print_json(&report)?;
        return Ok(());
    }
    say!(
        "friction mu = {:.4}, slope d mu/d gamma_2 = {:.4} at the operating point",
        report.friction_coefficient,
        report.friction_slope
    );
    say!(
        "{:>12} {:>14} {:>12} {:>8}  mode (largest wheel share)",
        "f (Hz)",
        "sigma (1/s)",
        "zeta",
        "wheel %"
    );
    let shown = if args.all {
        report.eigenvalues.len()
    } else {
        12
    };
    for e in report.eigenvalues.iter().take(shown) {
        let mode = e
            .wheel_mode
            .and_then(|i| model.wheel.modes.get(i))
            .map(|m| {
                format!(
                    "({},{}) {:.0} Hz",
                    m.nodal_diameters, m.nodal_circles, m.natural_frequency
                )
            })
            .unwrap_or_default();
        say!(
            "{:>12.2} {:>14.4} {:>12.2e} {:>8.1}  {}",
            e.frequency,
            e.growth_rate,
            e.damping_ratio,
            100.0 * e.wheel_share,
            if e.wheel_share < 0.5 {
                format!("track (its wheel part: {mode})")
            } else {
                mode
            }
        );
    }
    let unstable = report.unstable().count();
    say!(
        "{unstable} unstable eigenvalue(s): squeal {}",
        if unstable > 0 {
            "predicted"
        } else {
            "not predicted"
        }
    );
    Ok(())
}
