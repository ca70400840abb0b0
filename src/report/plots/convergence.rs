//! The optimiser's convergence: hypervolume of the feasible front over evaluations.

use super::common::{palette, render, Figure};
use super::panel::{LineKind, Panel, PanelStack, Series};
use crate::report::data::Convergence;
use crate::report::ReportError;

/// Hypervolume against evaluations done.
pub fn convergence(c: &Convergence) -> Result<Figure, ReportError> {
    let (rp, rt) = c.reference_point;
    let panel = Panel {
        caption: Some(format!(
            "hypervolume against reference point ({rp:.1} dB, {rt:.1} dB)"
        )),
        x_desc: "evaluations".to_string(),
        y_desc: "hypervolume (dB²)".to_string(),
        series: vec![Series {
            label: String::new(),
            colour: palette(0),
            points: c
                .evaluations
                .iter()
                .map(|&e| e as f64)
                .zip(c.hypervolume.iter().copied())
                .collect(),
            kind: LineKind::Markers,
            width: 2,
        }],
        log_x: false,
        y_floor: None,
        legend: false,
        ..Default::default()
    };
    render(
        "convergence",
        "Optimiser convergence",
        (1000, 620),
        &PanelStack(vec![panel]),
    )
}
