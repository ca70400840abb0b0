//! A panel of lines: the building block of the spectrum, time-history, sweep and
//! convergence plots (linear or logarithmic x axis, envelope bands, shaded x intervals,
//! vertical marks). The legend is drawn in a strip right of the axes, never over the data.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{
    font, log_range, padded_range, tick_label, Draw, DrawResult, CAPTION_PX, GRID_COLOUR, LABEL_PX,
    TICK_PX,
};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// Solid line.
    Solid,
    /// Dashed line.
    Dashed,
    /// Solid line with a dot at each point (sweeps).
    Markers,
    /// A filled band: the points are its outline (the upper edge left to right, then the
    /// lower edge right to left), as [`band_outline`] makes it.
    Band,
    /// The upper and lower edges of a band (points as for [`LineKind::Band`]) as two lines
    /// without fill: bands of several traces that overlap all stay visible.
    Envelope,
}

/// The outline of the band between `lower` and `upper` (same x values, increasing) for
/// [`LineKind::Band`].
pub fn band_outline(upper: &[(f64, f64)], lower: &[(f64, f64)]) -> Vec<(f64, f64)> {
    upper.iter().chain(lower.iter().rev()).copied().collect()
}

/// An x interval shaded over the whole height of a panel (e.g. the dither-tone bands).
#[derive(Debug, Clone, PartialEq)]
pub struct Shade {
    /// Lower and upper edge in plot units.
    pub from: f64,
    /// Upper edge in plot units.
    pub to: f64,
    /// Colour (drawn translucent).
    pub colour: RGBColor,
}

/// A vertical line across a panel at one x value (e.g. the design a sweep goes through).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// x in plot units.
    pub x: f64,
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
}

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Points (x, y) in plot units.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub kind: LineKind,
    /// Line width (px).
    pub width: u32,
}

/// A panel: axes, lines, legend.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Panel caption (none: no caption).
    pub caption: Option<String>,
    /// x axis label with unit.
    pub x_desc: String,
    /// y axis label with unit.
    pub y_desc: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// y values below this are clipped to it (keeps a deep spectral floor out of the range).
    pub y_floor: Option<f64>,
    /// Show the legend (in a strip right of the axes).
    pub legend: bool,
    /// x intervals shaded over the panel's height; the first carries `shade_label` in the
    /// legend.
    pub shades: Vec<Shade>,
    /// Legend text of the shaded intervals.
    pub shade_label: String,
    /// Vertical lines.
    pub marks: Vec<Mark>,
    /// The x range to show (default: the data's).
    pub x_range: Option<std::ops::Range<f64>>,
}

/// Width of the legend strip for these labels (px): DejaVu Sans averages about 0.55 em a
/// glyph, plus the sample line and margins.
fn legend_width(labels: &[&str]) -> u32 {
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    ((longest as f64 * 0.55 * TICK_PX as f64) as u32 + 64).clamp(120, 420)
}

/// One legend entry: what its sample looks like.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A filled box (a band or a shaded interval).
    Fill(RGBColor),
}

/// Draw legend entries top-down in `area`, starting at pixel row `top`.
pub fn draw_legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Swatch)],
    top: i32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let step = TICK_PX as i32 + 10;
    let x = 8;
    for (i, (text, swatch)) in entries.iter().enumerate() {
        let y = top + step * i as i32;
        match *swatch {
            Swatch::Line(c, w) => area.draw(&PathElement::new(
                vec![(x, y), (x + 28, y)],
                c.stroke_width(w),
            ))?,
            Swatch::Dashed(c, w) => {
                for k in 0..3 {
                    let x0 = x + 11 * k;
                    area.draw(&PathElement::new(
                        vec![(x0, y), (x0 + 7, y)],
                        c.stroke_width(w),
                    ))?;
                }
            }
            Swatch::Fill(c) => area.draw(&Rectangle::new(
                [(x, y - 7), (x + 28, y + 7)],
                c.mix(0.45).filled(),
            ))?,
        }
        area.draw(&Text::new(
            text.clone(),
            (x + 36, y - TICK_PX as i32 / 2 - 1),
            font(TICK_PX),
        ))?;
    }
    Ok(())
}

/// Format a frequency-like tick: 100, 1k, 2.5k, 10k.
pub fn engineering_tick(v: f64) -> String {
    if v.abs() >= 1000.0 {
        let k = v / 1000.0;
        let text = format!("{k:.1}");
        format!("{}k", text.trim_end_matches('0').trim_end_matches('.'))
    } else {
        let text = format!("{v:.2}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Label a log-axis tick only at 1, 2 and 5 times a power of ten (the others stay as grid).
pub fn log_tick(v: f64) -> String {
    if v.is_nan() || v <= 0.0 {
        return String::new();
    }
    let mantissa = v / 10f64.powf(v.log10().floor());
    let nice = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .any(|m| (mantissa - m).abs() < 1e-6 * m);
    if nice {
        engineering_tick(v)
    } else {
        String::new()
    }
}

macro_rules! draw_body {
    ($self:ident, $area:ident, $x_spec:expr, $y_range:ident, $x_fmt:expr) => {{
        let mut builder = ChartBuilder::on($area);
        builder
            .margin(12)
            .x_label_area_size(52)
            .y_label_area_size(84);
        if let Some(caption) = &$self.caption {
            builder.caption(caption, font(CAPTION_PX - 4));
        }
        let y_span = $y_range.end - $y_range.start;
        let mut chart = builder.build_cartesian_2d($x_spec, $y_range.clone())?;
        chart
            .configure_mesh()
            .x_desc($self.x_desc.as_str())
            .y_desc($self.y_desc.as_str())
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .light_line_style(GRID_COLOUR)
            .x_label_formatter($x_fmt)
            .y_label_formatter(&|v| tick_label(*v, y_span))
            .draw()?;
        let floor = $y_range.start;
        let top = $y_range.end;
        for sh in &$self.shades {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(sh.from, floor), (sh.to, top)],
                sh.colour.mix(0.22).filled(),
            )))?;
        }
        for s in &$self.series {
            let pts: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (x, y.max(floor))).collect();
            let style = s.colour.stroke_width(s.width);
            let colour = s.colour;
            match s.kind {
                LineKind::Solid => {
                    chart.draw_series(LineSeries::new(pts, style))?;
                }
                LineKind::Dashed => {
                    chart.draw_series(DashedLineSeries::new(pts, 10, 6, style))?;
                }
                LineKind::Markers => {
                    chart.draw_series(LineSeries::new(pts.clone(), style))?;
                    chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?;
                }
                LineKind::Band => {
                    chart.draw_series(std::iter::once(Polygon::new(
                        pts.clone(),
                        colour.mix(0.45).filled(),
                    )))?;
                    let mut outline = pts;
                    if let Some(&first) = outline.first() {
                        outline.push(first);
                    }
                    chart.draw_series(LineSeries::new(outline, colour.stroke_width(1)))?;
                }
                LineKind::Envelope => {
                    let (upper, lower) = pts.split_at(pts.len() / 2);
                    for edge in [upper, lower] {
                        chart.draw_series(LineSeries::new(edge.to_vec(), style))?;
                    }
                }
            }
        }
        for m in &$self.marks {
            chart.draw_series(DashedLineSeries::new(
                vec![(m.x, floor), (m.x, top)],
                8,
                5,
                m.colour.stroke_width(2),
            ))?;
        }
        Ok(())
    }};
}

impl Panel {
    /// The legend's entries: the labelled series, the shaded intervals, the marks.
    pub fn legend_entries(&self) -> Vec<(String, Swatch)> {
        let mut out: Vec<(String, Swatch)> = self
            .series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| {
                let swatch = match s.kind {
                    LineKind::Band => Swatch::Fill(s.colour),
                    LineKind::Dashed => Swatch::Dashed(s.colour, s.width.max(2)),
                    _ => Swatch::Line(s.colour, s.width.max(2)),
                };
                (s.label.clone(), swatch)
            })
            .collect();
        if let Some(sh) = self.shades.first() {
            out.push((self.shade_label.clone(), Swatch::Fill(sh.colour)));
        }
        out.extend(
            self.marks
                .iter()
                .filter(|m| !m.label.is_empty())
                .map(|m| (m.label.clone(), Swatch::Dashed(m.colour, 2))),
        );
        out
    }

    /// Draw the panel filling `area`: the axes, and the legend (if any) in a strip on the
    /// right.
    pub fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let entries = if self.legend {
            self.legend_entries()
        } else {
            Vec::new()
        };
        if entries.is_empty() {
            return self.draw_axes(area);
        }
        let labels: Vec<&str> = entries.iter().map(|e| e.0.as_str()).collect();
        let width = legend_width(&labels) as i32;
        let (plot, legend) = area.split_horizontally(area.dim_in_pixel().0 as i32 - width);
        self.draw_axes(&plot)?;
        draw_legend_column(&legend, &entries, 60)
    }

    fn draw_axes<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let xs = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
        };
        let mut y_range = padded_range(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
            0.06,
        );
        if let Some(floor) = self.y_floor {
            if y_range.start < floor {
                y_range.start = floor;
            }
            if y_range.end <= y_range.start {
                y_range.end = y_range.start + 1.0;
            }
        }
        if self.log_x {
            let x_range = self.x_range.clone().unwrap_or_else(|| log_range(xs()));
            draw_body!(self, area, x_range.log_scale(), y_range, &|v: &f64| {
                engineering_tick(*v)
            })
        } else {
            // Dots at the ends of a marked line need room; a time series fills the axis.
            let has_markers = self.series.iter().any(|s| s.kind == LineKind::Markers);
            let x_range = self
                .x_range
                .clone()
                .unwrap_or_else(|| padded_range(xs(), if has_markers { 0.03 } else { 0.0 }));
            let x_span = x_range.end - x_range.start;
            draw_body!(self, area, x_range, y_range, &|v: &f64| tick_label(
                *v, x_span
            ))
        }
    }
}

/// Panels stacked vertically, sharing the figure's height evenly.
pub struct PanelStack(pub Vec<Panel>);

impl Draw for PanelStack {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let areas = root.split_evenly((self.0.len().max(1), 1));
        for (panel, area) in self.0.iter().zip(areas.iter()) {
            panel.draw_on(area)?;
        }
        Ok(())
    }
}
