//! What every plot shares: the [`Figure`] type, rendering one drawing to SVG and PNG, the
//! palette, text sizes, axis ranges and the decimation of long time series.

use std::error::Error;
use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::report::font::{ensure_fonts, FAMILY};
use crate::report::ReportError;

/// A rendered plot, as SVG text (for inlining into HTML) and PNG bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem the figure is written under (`pareto` → `pareto.svg`, `pareto.png`).
    pub name: String,
    /// Title (also the HTML/Markdown caption).
    pub title: String,
    /// The SVG document (`<svg ...> ... </svg>`).
    pub svg: String,
    /// The PNG file (RGB, 8 bit).
    pub png: Vec<u8>,
}

/// Plot size in pixels (SVG user units and PNG pixels alike).
pub const SIZE: (u32, u32) = (1000, 620);
/// Caption (title) font size (px).
pub const CAPTION_PX: u32 = 28;
/// Axis label font size (px).
pub const LABEL_PX: u32 = 22;
/// Tick label and legend font size (px).
pub const TICK_PX: u32 = 18;
/// At most this many points are drawn per line (longer series are decimated by a min/max
/// envelope, which keeps the look of an oscillation).
pub const MAX_LINE_POINTS: usize = 4000;

/// Result of a drawing closure.
pub type DrawResult = Result<(), Box<dyn Error>>;

/// One drawing, drawn on any plotters backend (so the same code makes the SVG and the PNG).
pub trait Draw {
    /// Draw onto `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Render `plot` as SVG and PNG.
pub fn render(
    name: &str,
    title: &str,
    size: (u32, u32),
    plot: &impl Draw,
) -> Result<Figure, ReportError> {
    ensure_fonts()?;
    let plot_error = |e: Box<dyn Error>| ReportError::Plot {
        figure: name.to_string(),
        message: e.to_string(),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(Box::new(e)))?;
        plot.draw(&root).map_err(plot_error)?;
        root.present().map_err(|e| plot_error(Box::new(e)))?;
    }
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(Box::new(e)))?;
        plot.draw(&root).map_err(plot_error)?;
        root.present().map_err(|e| plot_error(Box::new(e)))?;
    }
    let png = encode_png(&rgb, size).map_err(|e| ReportError::Plot {
        figure: name.to_string(),
        message: format!("PNG encoding: {e}"),
    })?;
    Ok(Figure {
        name: name.to_string(),
        title: title.to_string(),
        svg,
        png,
    })
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Font of the given size in the registered family.
pub fn font(px: u32) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), px as f64, FontStyle::Normal)
}

/// Colour number `i` of a ten-colour qualitative palette (matplotlib's tab10).
pub fn palette(i: usize) -> RGBColor {
    const TAB10: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = TAB10[i % TAB10.len()];
    RGBColor(r, g, b)
}

/// Colour of the baseline (no control) in every plot.
pub const BASELINE_COLOUR: RGBColor = RGBColor(0, 0, 0);

/// Colour of series `i` where series 0 may be the baseline.
pub fn series_colour(label: &str, i: usize) -> RGBColor {
    if label == "baseline" {
        BASELINE_COLOUR
    } else {
        palette(i)
    }
}

/// A range covering the finite values with `pad` (fraction of the span) either side; a
/// degenerate or empty set gives a unit range around its value (or 0..1).
pub fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(1.0) {
        let half = 0.5 * lo.abs().max(1.0) * 0.1;
        return (lo - half)..(hi + half);
    }
    (lo - pad * span)..(hi + pad * span)
}

/// A positive range for a log axis covering the positive finite values.
pub fn log_range(values: impl IntoIterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 1.0..10.0;
    }
    if hi / lo < 1.5 {
        return (lo / 1.5)..(hi * 1.5);
    }
    (lo / 1.1)..(hi * 1.1)
}

/// The points of a line, decimated to at most about `max_points` by keeping each bucket's
/// minimum and maximum in their original order (non-finite points dropped).
pub fn envelope(x: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let finite = |i: &usize| x[*i].is_finite() && y[*i].is_finite();
    if n <= max_points.max(2) {
        return (0..n).filter(finite).map(|i| (x[i], y[i])).collect();
    }
    let buckets = (max_points / 2).max(1);
    let per = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for start in (0..n).step_by(per) {
        let mut extremes: Option<(usize, usize)> = None;
        for i in (start..(start + per).min(n)).filter(finite) {
            extremes = Some(match extremes {
                None => (i, i),
                Some((lo, hi)) => (
                    if y[i] < y[lo] { i } else { lo },
                    if y[i] > y[hi] { i } else { hi },
                ),
            });
        }
        let Some((imin, imax)) = extremes else {
            continue;
        };
        let (a, b) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((x[a], y[a]));
        if b != a {
            out.push((x[b], y[b]));
        }
    }
    out
}

/// The band a series fills when drawn at `columns` pixel columns over `range`: each
/// column's minimum and maximum, as (upper edge, lower edge) at the column centres
/// (columns without a finite sample are skipped). An oscillation too fast to draw as a line
/// shows as the band it fills instead of a solid block of strokes.
pub fn column_envelope(
    x: &[f64],
    y: &[f64],
    range: &Range<f64>,
    columns: usize,
) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let columns = columns.max(1);
    let span = range.end - range.start;
    let mut cells = vec![(f64::INFINITY, f64::NEG_INFINITY); columns];
    for (&t, &v) in x.iter().zip(y) {
        if !(t.is_finite() && v.is_finite()) || t < range.start || t > range.end || span <= 0.0 {
            continue;
        }
        let c = (((t - range.start) / span) * columns as f64) as usize;
        let cell = &mut cells[c.min(columns - 1)];
        *cell = (cell.0.min(v), cell.1.max(v));
    }
    let centre = |c: usize| range.start + span * (c as f64 + 0.5) / columns as f64;
    let filled = cells.iter().enumerate().filter(|(_, m)| m.0 <= m.1);
    let upper = filled.clone().map(|(c, m)| (centre(c), m.1)).collect();
    let lower = filled.map(|(c, m)| (centre(c), m.0)).collect();
    (upper, lower)
}

/// Pick a unit prefix for values of this magnitude: (scale to multiply by, prefix).
pub fn si_prefix(max_abs: f64) -> (f64, &'static str) {
    match max_abs {
        m if m >= 1e3 => (1e-3, "k"),
        m if m >= 1.0 || m == 0.0 || !m.is_finite() => (1.0, ""),
        m if m >= 1e-3 => (1e3, "m"),
        m if m >= 1e-6 => (1e6, "µ"),
        _ => (1e9, "n"),
    }
}

/// Largest finite |value|.
pub fn max_abs(values: &[f64]) -> f64 {
    values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// Format a tick value with as many decimals as ticks about a tenth of `span` apart need.
pub fn tick_label(value: f64, span: f64) -> String {
    let step = (span.abs() / 10.0).max(f64::MIN_POSITIVE);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{value:.decimals$}")
}

/// Light grid colour.
pub const GRID_COLOUR: RGBColor = RGBColor(246, 246, 246);
