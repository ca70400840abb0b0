//! A study's recommended designs across its variants: f0, V0, the reduction and the effort
//! of each actuator's recommendation, one panel each, against the variant's number in the
//! summary table.

use super::common::{palette, render, Figure};
use super::panel::{LineKind, Panel, PanelStack, Series};
use crate::report::ReportError;
use crate::study::summary::{StudySummary, SummaryRow, NO_CONTROL};

/// The recommended designs across the variants; no control counts as a reduction of 0 dB.
pub fn study_designs(s: &StudySummary) -> Result<Figure, ReportError> {
    let mut variants: Vec<&str> = Vec::new();
    let mut actuators: Vec<&str> = Vec::new();
    for r in &s.rows {
        if !variants.contains(&r.variant.as_str()) {
            variants.push(&r.variant);
        }
        if !actuators.contains(&r.actuator.as_str()) {
            actuators.push(&r.actuator);
        }
    }
    let number = |r: &SummaryRow| {
        variants
            .iter()
            .position(|v| *v == r.variant)
            .map_or(0.0, |i| i as f64 + 1.0)
    };
    let panel = |y_desc: &str, value: &dyn Fn(&SummaryRow) -> Option<f64>| Panel {
        caption: None,
        x_desc: "variant (row of the table)".to_string(),
        y_desc: y_desc.to_string(),
        series: actuators
            .iter()
            .enumerate()
            .map(|(i, a)| Series {
                label: a.to_string(),
                colour: palette(i),
                points: s
                    .rows
                    .iter()
                    .filter(|r| r.actuator == *a)
                    .filter_map(|r| value(r).map(|v| (number(r), v)))
                    .collect(),
                kind: LineKind::Dots,
                width: 2,
            })
            .collect(),
        log_x: false,
        y_floor: None,
        legend: true,
    };
    let design = |r: &SummaryRow| r.recommendation != NO_CONTROL;
    let panels = vec![
        panel("f0 (Hz)", &|r| r.frequency_hz.filter(|_| design(r))),
        panel("V0 (V)", &|r| r.amplitude_v.filter(|_| design(r))),
        panel("reduction (dB)", &|r| Some(r.reduction_db)),
        panel("effort (VA)", &|r| r.effort_va.filter(|_| design(r))),
    ];
    render(
        "study-designs",
        "Recommended design per actuator across the variants (no control: 0 dB)",
        (1000, 1400),
        &PanelStack(panels),
    )
}
