//! Time histories at the contact (wheel lateral velocity, lateral creepage, lateral force;
//! baseline against designs, as the paper's Figs 17, 19, 20, 23) and the rail stack's
//! stroke against its limit (Fig 25).
//!
//! Every trace is shown over one common window: the last stretch of its run of the length
//! of the shortest trace ([`time_window`]), the steady part the metrics judge. A squeal or
//! a dither is far too fast to draw as a line at this width (thousands of periods), so each
//! trace is drawn as its envelope: the band between its minimum and maximum in each pixel
//! column, translucent, so that a quenched design shows as a thin band inside the
//! baseline's wide one.

use std::ops::Range;

use plotters::prelude::*;

use super::common::{column_envelope, max_abs, render, series_colour, si_prefix, Figure};
use super::panel::{band_outline, LineKind, Panel, PanelStack, Series};
use crate::report::data::{ElongationHistory, TimeHistory};
use crate::report::document::fmt_num;
use crate::report::ReportError;

/// Pixel columns of the plot area (about its width): the envelope's bins are no narrower.
const COLUMNS: usize = 760;

/// Length of each envelope bin, s: longer than a period of any wheel mode that squeals
/// (above 200 Hz), so that each bin holds a whole cycle and the envelope is the amplitude
/// (drawn at the plot's width the waveform itself is a solid block).
const ENVELOPE_BIN_S: f64 = 5e-3;

/// Bins of the envelope over `axis`: [`ENVELOPE_BIN_S`] each, at most [`COLUMNS`].
fn envelope_bins(axis: &Range<f64>) -> usize {
    let bins = ((axis.end - axis.start) / ENVELOPE_BIN_S).round();
    if bins.is_finite() {
        (bins as usize).clamp(1, COLUMNS)
    } else {
        1
    }
}

/// The common window of several traces: the last `length_s` of each.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeWindow {
    /// Length of the window, s (that of the shortest trace).
    pub length_s: f64,
    /// Per trace: the time subtracted from its samples to put them on the plot's axis.
    pub offsets_s: Vec<f64>,
    /// The plot's time axis, s: the absolute times when every trace ends together, else
    /// the time before each trace's end (`-length_s..0`).
    pub axis_s: Range<f64>,
    /// Whether the axis is the absolute time (every trace ends at the same time).
    pub absolute: bool,
}

impl TimeWindow {
    /// The x axis label.
    pub fn x_desc(&self) -> String {
        if self.absolute {
            "time (s)".to_string()
        } else {
            "time before the end of each run (s)".to_string()
        }
    }
}

/// The common window of traces with these time axes (s, increasing): the last stretch of
/// each, of the length of the shortest, on one axis.
pub fn time_window(times: &[&[f64]]) -> TimeWindow {
    let ends: Vec<(f64, f64)> = times
        .iter()
        .map(|t| {
            (
                t.first().copied().unwrap_or(0.0),
                t.last().copied().unwrap_or(0.0),
            )
        })
        .collect();
    let length_s = ends
        .iter()
        .map(|(a, b)| b - a)
        .fold(f64::INFINITY, f64::min);
    let length_s = if length_s.is_finite() && length_s > 0.0 {
        length_s
    } else {
        1.0
    };
    let last = ends.iter().map(|e| e.1).fold(f64::NEG_INFINITY, f64::max);
    let first = ends.iter().map(|e| e.1).fold(f64::INFINITY, f64::min);
    // Ends within a thousandth of the window count as together (sample rounding).
    let absolute = ends.is_empty() || last - first <= 1e-3 * length_s;
    if absolute {
        let end = if last.is_finite() { last } else { length_s };
        TimeWindow {
            length_s,
            offsets_s: vec![0.0; times.len()],
            axis_s: (end - length_s)..end,
            absolute,
        }
    } else {
        TimeWindow {
            length_s,
            offsets_s: ends.iter().map(|e| e.1).collect(),
            axis_s: -length_s..0.0,
            absolute,
        }
    }
}

/// The band of one trace on the window's axis, its values times `scale`.
fn band(
    time_s: &[f64],
    values: &[f64],
    offset: f64,
    scale: f64,
    axis: &Range<f64>,
) -> Vec<(f64, f64)> {
    let t: Vec<f64> = time_s.iter().map(|t| t - offset).collect();
    let y: Vec<f64> = values.iter().map(|v| v * scale).collect();
    let (upper, lower) = column_envelope(&t, &y, axis, envelope_bins(axis));
    band_outline(&upper, &lower)
}

/// The x axis label: the axis and the envelope's bin, e.g. "time (s); min-max per 5 ms".
fn window_desc(w: &TimeWindow) -> String {
    format!(
        "{}; min-max per {} ms",
        w.x_desc(),
        fmt_num(ENVELOPE_BIN_S * 1e3)
    )
}

/// A panel's caption with the window's length, e.g. "lateral creepage, last 200 ms of each
/// run".
fn window_caption(caption: &str, w: &TimeWindow) -> String {
    format!(
        "{caption}, last {} ms of each run",
        fmt_num(w.length_s * 1e3)
    )
}

/// Three stacked panels: lateral velocity, lateral creepage, lateral force against time, one
/// envelope band per history (`baseline` in black) over one common window.
pub fn time_histories(histories: &[TimeHistory]) -> Result<Figure, ReportError> {
    let times: Vec<&[f64]> = histories.iter().map(|h| h.time_s.as_slice()).collect();
    let window = time_window(&times);
    let panel = |caption: &str, quantity: &str, unit: &str, pick: fn(&TimeHistory) -> &[f64]| {
        let peak = histories
            .iter()
            .map(|h| max_abs(pick(h)))
            .fold(0.0, f64::max);
        let (scale, prefix) = if unit.is_empty() {
            (1.0, "")
        } else {
            si_prefix(peak)
        };
        let y_desc = if unit.is_empty() {
            format!("{quantity} (-)")
        } else {
            format!("{quantity} ({prefix}{unit})")
        };
        Panel {
            caption: Some(window_caption(caption, &window)),
            x_desc: window_desc(&window),
            y_desc,
            series: histories
                .iter()
                .zip(&window.offsets_s)
                .enumerate()
                .map(|(i, (h, &offset))| Series {
                    label: h.label.clone(),
                    colour: series_colour(&h.label, i),
                    points: band(&h.time_s, pick(h), offset, scale, &window.axis_s),
                    kind: LineKind::Envelope,
                    width: 2,
                })
                .collect(),
            legend: true,
            x_range: Some(window.axis_s.clone()),
            ..Default::default()
        }
    };
    let panels = vec![
        panel(
            "wheel lateral velocity at the contact",
            "velocity",
            "m/s",
            |h| &h.lateral_velocity_m_per_s,
        ),
        panel("lateral creepage", "creepage", "", |h| &h.lateral_creepage),
        panel("lateral contact force", "force", "N", |h| {
            &h.lateral_force_n
        }),
    ];
    render(
        "time-histories",
        "Contact time histories (envelopes over one common window)",
        (1000, 1300),
        &PanelStack(panels),
    )
}

/// A stack's stroke: its elongation less its mean over the run (the bias's static offset),
/// mm, and that mean, mm.
pub fn stroke_mm(h: &ElongationHistory) -> (Vec<f64>, f64) {
    let finite: Vec<f64> = h
        .elongation_m
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let mean = if finite.is_empty() {
        0.0
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    };
    (
        h.elongation_m.iter().map(|e| (e - mean) * 1e3).collect(),
        mean * 1e3,
    )
}

/// The stroke each design may use: its limit less the magnitude of its mean offset, mm (the
/// elongation limit bounds |offset + stroke|).
pub fn allowed_stroke_mm(h: &ElongationHistory) -> f64 {
    let (_, mean) = stroke_mm(h);
    (h.limit_m.abs() * 1e3 - mean.abs()).max(0.0)
}

/// The stack's stroke (elongation less its mean, the bias offset) against time in mm, one
/// envelope band per design over one common window, with the stroke its limit allows (the
/// limit less the offset) dashed red over the whole axis.
pub fn elongation(histories: &[ElongationHistory]) -> Result<Figure, ReportError> {
    let times: Vec<&[f64]> = histories.iter().map(|h| h.time_s.as_slice()).collect();
    let window = time_window(&times);
    let axis = window.axis_s.clone();
    let mut series: Vec<Series> = histories
        .iter()
        .zip(&window.offsets_s)
        .enumerate()
        .map(|(i, (h, &offset))| {
            let (stroke, _) = stroke_mm(h);
            Series {
                label: h.label.clone(),
                colour: series_colour(&h.label, i),
                points: band(&h.time_s, &stroke, offset, 1.0, &axis),
                kind: LineKind::Envelope,
                width: 2,
            }
        })
        .collect();
    let limit_colour = RGBColor(200, 0, 0);
    let mut drawn: Vec<f64> = Vec::new();
    for h in histories {
        let allowed = allowed_stroke_mm(h);
        // One pair of lines (and one legend entry) per distinct allowance.
        if drawn
            .iter()
            .any(|d| (d - allowed).abs() <= 1e-9 * allowed.max(1e-12))
        {
            continue;
        }
        drawn.push(allowed);
        for (sign, label) in [
            (
                1.0,
                format!(
                    "allowed ±{} mm (limit ±{} mm)",
                    fmt_num(allowed),
                    fmt_num(h.limit_m.abs() * 1e3)
                ),
            ),
            (-1.0, String::new()),
        ] {
            series.push(Series {
                label,
                colour: limit_colour,
                points: vec![(axis.start, sign * allowed), (axis.end, sign * allowed)],
                kind: LineKind::Dashed,
                width: 2,
            });
        }
    }
    let mut offsets: Vec<String> = histories
        .iter()
        .map(|h| format!("{} mm", fmt_num(stroke_mm(h).1)))
        .collect();
    offsets.dedup();
    let panel = Panel {
        caption: Some(format!(
            "rail stack stroke (mean offset removed: {})",
            offsets.join(", ")
        )),
        x_desc: window_desc(&window),
        y_desc: "stroke: elongation less its mean (mm)".to_string(),
        series,
        legend: true,
        x_range: Some(axis),
        ..Default::default()
    };
    render(
        "elongation",
        "Stack stroke against the stroke its elongation limit allows",
        (1000, 620),
        &PanelStack(vec![panel]),
    )
}
