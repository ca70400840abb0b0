//! SPL spectra of the baseline and selected designs on a log frequency axis: narrow-band
//! lines (top) and one-third-octave bands drawn as steps (bottom), the bands of each
//! design's dither tone (f0 and its harmonics, as the metrics leave them out) shaded in its
//! colour.
//!
//! The spectra are the fixed receiver's pressure, unweighted, with the dither's own tone,
//! while the headline levels may be the pass-by's (A-weighted, over a pass-by) or leave the
//! tone out: a design headlined far quieter can look as loud as the baseline here, its level
//! being the tone's. The figure's title says which receiver and treatment it shows.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{envelope, render, series_colour, Draw, DrawResult, Figure, MAX_LINE_POINTS};
use super::panel::{LineKind, Panel, Series, Shade};
use crate::report::data::SpectrumSeries;
use crate::report::ReportError;

/// Levels more than this far below the highest level are clipped (dB).
pub const DYNAMIC_RANGE_DB: f64 = 80.0;

/// Half-band ratio of a one-third-octave band (base-2 definition, IEC 61260): 2^(1/6).
pub fn third_octave_half_ratio() -> f64 {
    2f64.powf(1.0 / 6.0)
}

struct SpectrumDraw {
    narrow: Panel,
    bands: Option<Panel>,
}

/// The shaded dither-tone bands of every series, each in its series' colour.
fn tone_shades(series: &[SpectrumSeries]) -> Vec<Shade> {
    series
        .iter()
        .enumerate()
        .flat_map(|(i, s)| {
            let colour = series_colour(&s.label, i);
            s.tone_bands_hz
                .iter()
                .filter(|b| b[0] > 0.0 && b[1] > b[0])
                .map(move |b| Shade {
                    from: b[0],
                    to: b[1],
                    colour,
                })
        })
        .collect()
}

/// Legend text of the shaded tone bands.
pub const TONE_BANDS_LABEL: &str = "dither tone f0, k f0 (left out)";

/// The spectra figure. Series labelled `baseline` are drawn black; the others take the
/// palette. `receiver` says what the spectra are (receiver, weighting, tone; empty: not
/// known), `headline` what the report's headline levels are.
pub fn spectra(
    series: &[SpectrumSeries],
    receiver: &str,
    headline: &[String; 2],
) -> Result<Figure, ReportError> {
    let top = series
        .iter()
        .flat_map(|s| {
            s.spl_db
                .iter()
                .chain(s.third_octave.iter().map(|b| &b.spl_db))
        })
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = if top.is_finite() {
        Some(top - DYNAMIC_RANGE_DB)
    } else {
        None
    };
    let shades = tone_shades(series);
    let narrow = Panel {
        caption: Some("narrow band".to_string()),
        x_desc: "frequency (Hz)".to_string(),
        y_desc: "SPL, unweighted (dB re 20 µPa)".to_string(),
        series: series
            .iter()
            .enumerate()
            .map(|(i, s)| Series {
                label: s.label.clone(),
                colour: series_colour(&s.label, i),
                points: envelope(&s.frequency_hz, &s.spl_db, MAX_LINE_POINTS)
                    .into_iter()
                    .filter(|p| p.0 > 0.0)
                    .collect(),
                kind: LineKind::Solid,
                width: 1,
            })
            .collect(),
        log_x: true,
        y_floor: floor,
        legend: true,
        shades: shades.clone(),
        shade_label: TONE_BANDS_LABEL.to_string(),
        ..Default::default()
    };
    let has_bands = series.iter().any(|s| !s.third_octave.is_empty());
    let bands = has_bands.then(|| Panel {
        caption: Some("one-third-octave bands".to_string()),
        x_desc: "frequency (Hz)".to_string(),
        y_desc: "band SPL, unweighted (dB re 20 µPa)".to_string(),
        series: series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.third_octave.is_empty())
            .map(|(i, s)| Series {
                label: s.label.clone(),
                colour: series_colour(&s.label, i),
                points: steps(s),
                kind: LineKind::Solid,
                width: 2,
            })
            .collect(),
        log_x: true,
        y_floor: floor,
        legend: true,
        shades,
        shade_label: TONE_BANDS_LABEL.to_string(),
        ..Default::default()
    });
    let height = if has_bands { 1000 } else { 620 };
    let what = if receiver.is_empty() {
        String::new()
    } else {
        format!(" at the {receiver}")
    };
    let title = format!(
        "SPL spectra{what}; shaded: the dither-tone bands. The headline levels ({}, {}) \
         are read from the tables, not from this plot.",
        headline[0], headline[1]
    );
    render(
        "spectra",
        &title,
        (1000, height),
        &SpectrumDraw { narrow, bands },
    )
}

/// The stepped outline of a series' band levels: each band is flat between its edges.
fn steps(s: &SpectrumSeries) -> Vec<(f64, f64)> {
    let r = third_octave_half_ratio();
    s.third_octave
        .iter()
        .filter(|b| b.centre_hz > 0.0 && b.spl_db.is_finite())
        .flat_map(|b| [(b.centre_hz / r, b.spl_db), (b.centre_hz * r, b.spl_db)])
        .collect()
}

impl Draw for SpectrumDraw {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match &self.bands {
            Some(bands) => {
                let areas = root.split_evenly((2, 1));
                self.narrow.draw_on(&areas[0])?;
                bands.draw_on(&areas[1])?;
            }
            None => self.narrow.draw_on(root)?,
        }
        Ok(())
    }
}
