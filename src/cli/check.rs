//! `dither-opt check`: validate a problem and the data files it names, and print it resolved
//! with its resource estimates.

use std::path::PathBuf;

use super::{load, CliError};

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Print the resolved problem as JSON instead of TOML.
    #[arg(long)]
    pub json: bool,
}

/// Runs `check`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    // Every data file a run would read is read and checked here too.
    let files = loaded.data_files()?;
    let p = &loaded.problem;
    let demands = dither_opt::problem::limits::demands(p);
    if args.json {
        let value = serde_json::json!({
            "problem": p,
            "derived": {
                "speed_m_per_s": p.operating.speed(),
                "slip_velocity_m_per_s": p.operating.slip_velocity(),
                "minimum_sample_rate_hz": p.minimum_sample_rate(),
                "imported_wheel_modes": files.modal.as_ref().map(|t| t.rows.len()),
                "imported_receptance_frequencies": files.receptance.as_ref().map(receptance_points),
            },
            "estimates": demands.iter().map(|d| serde_json::json!({
                "key": d.field,
                "quantity": d.quantity,
                "estimate": d.estimate,
                "limit": d.limit,
                "limit_key": format!("limits.{}", d.limit_key),
            })).collect::<Vec<_>>(),
            "problem_sha256": loaded.hash,
        });
        super::print_json(&value)?;
        return Ok(());
    }
    say!(
        "# {} : ok (sha256 {})",
        loaded.source.name.display(),
        loaded.hash
    );
    say!("# derived: speed V = {:.4} m/s, slip velocity |gamma_2 V| = {:.5} m/s, minimum sample rate {:.0} Hz",
        p.operating.speed(), p.operating.slip_velocity(), p.minimum_sample_rate());
    if let Some(table) = &files.modal {
        say!(
            "# wheel.modal_file: {} modes, face block at {} radii",
            table.rows.len(),
            table.face_radii.len()
        );
    }
    if let Some(r) = &files.receptance {
        say!(
            "# track.receptance_file: {} frequencies",
            receptance_points(r)
        );
    }
    for d in &demands {
        say!("# estimate: {}", d.describe());
    }
    let text = toml::to_string_pretty(p).map_err(super::failure)?;
    say!("{text}");
    Ok(())
}

/// Frequencies of an imported receptance (every direction shares them).
fn receptance_points(r: &dither_opt::problem::receptance_file::ImportedReceptance) -> usize {
    [&r.vertical, &r.lateral]
        .into_iter()
        .flatten()
        .map(|x| x.frequencies.len())
        .next()
        .unwrap_or(0)
}
