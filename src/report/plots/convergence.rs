//! The optimiser's convergence: hypervolume of the feasible front over evaluations.

use super::common::{palette, render, Figure};
use super::panel::{LineKind, Panel, PanelStack, Series};
use crate::report::data::Convergence;
use crate::report::ReportError;

/// Hypervolume against evaluations done.
pub fn convergence(c: &Convergence) -> Result<Figure, ReportError> {
    let point: Vec<String> = c
        .reference_point
        .iter()
        .map(|v| format!("{v:.3}"))
        .collect();
    let unit = if c.unit.is_empty() { "dB²" } else { &c.unit };
    let panel = Panel {
        caption: Some(format!(
            "hypervolume against the reference point ({})",
            if c.objectives.len() == point.len() {
                c.objectives
                    .iter()
                    .zip(&point)
                    .map(|(o, v)| format!("{o} {v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            } else {
                point.join(", ")
            }
        )),
        x_desc: "evaluations".to_string(),
        y_desc: format!("hypervolume ({unit})"),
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
