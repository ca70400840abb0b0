//! `dither-opt modes`: the wheel's modes up to the band top, as a table, JSON or an
//! import-layout CSV file.

use std::path::PathBuf;

use dither_opt::problem::modal_file;
use dither_opt::wheel::{modal_band_top, WheelError, WheelMode, WheelModel};

use super::{load, CliError};

/// Arguments of `modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Print the modes as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write the modes to this file in the modal import layout (CSV with face block).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Runs `modes`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    let p = &loaded.problem;
    let band_top = modal_band_top(p.radiation.band_hz[1], p.design.frequency_hz[1]);
    let text = modal_file::read_modal_text(&loaded)?;
    // A cached model's wheel is this one where its band top is the same (the model's is
    // the problem's highest frequency, uncapped).
    let cached = (band_top == p.highest_frequency())
        .then(|| super::cached_model(&loaded))
        .flatten();
    let model = match cached {
        Some(model) => model.wheel,
        None => {
            WheelModel::from_input(&p.wheel, text.as_deref(), band_top, &[]).map_err(
                |e| match e {
                    WheelError::File(e) => CliError::Input(e.locate(&loaded)),
                    other => CliError::Failure(other.to_string()),
                },
            )?
        }
    };
    if let Some(path) = &args.csv {
        let text = modal_file::write(&model.to_table());
        dither_opt::report::single_file::write_atomically(path, text.as_bytes())
            .map_err(super::failure)?;
    }
    let source = match &p.wheel.modal_file {
        Some(path) => format!("imported from {}", path.display()),
        None => "built-in axisymmetric solver".to_string(),
    };
    if args.json {
        let modes: Vec<_> = model
            .modes
            .iter()
            .map(|m| {
                serde_json::json!({
                    "mode": m,
                    "modal_mass_lateral_kg": finite(WheelMode::contact_modal_mass(m.contact_lateral)),
                    "modal_mass_vertical_kg": finite(WheelMode::contact_modal_mass(m.contact_vertical)),
                })
            })
            .collect();
        let value = serde_json::json!({
            "source": source,
            "band_top_hz": band_top,
            "rolling_radius_m": model.rolling_radius,
            "face_inner_radius_m": model.face_inner_radius,
            "face_outer_radius_m": model.face_outer_radius,
            "warnings": model.warnings,
            "modes": modes,
        });
        super::print_json(&value)?;
        return Ok(());
    }
    say!(
        "# wheel modes up to {band_top:.0} Hz ({source}; band top = max(radiation.band_hz[1], \
         design.frequency_hz[1]), capped at 20 kHz)"
    );
    say!("# cos(n theta) member of each pair (antinode at the contact); rotation neglected");
    say!(
        "{:>4} {:>10} {:>3} {:>3} {:<16} {:>12} {:>12} {:>9}",
        "#",
        "f (Hz)",
        "n",
        "m",
        "family",
        "m_lat (kg)",
        "m_vert (kg)",
        "zeta"
    );
    for (k, m) in model.modes.iter().enumerate() {
        say!(
            "{:>4} {:>10.1} {:>3} {:>3} {:<16} {:>12} {:>12} {:>9.1e}",
            k + 1,
            m.natural_frequency,
            m.nodal_diameters,
            m.nodal_circles,
            m.family.name(),
            mass(m.contact_lateral),
            mass(m.contact_vertical),
            m.damping_ratio
        );
    }
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// Modal mass at the contact for a table cell: 1/shape^2, "inf" at a node, kg.
fn mass(shape: f64) -> String {
    let m = WheelMode::contact_modal_mass(shape);
    if m.is_finite() && m < 1e9 {
        format!("{m:.3e}")
    } else {
        "inf".to_string()
    }
}

/// JSON has no infinity: a node of the shape gives null.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}
