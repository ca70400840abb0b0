//! A panel of lines: the building block of the spectrum, time-history, sweep and
//! convergence plots (linear or logarithmic x axis, optional horizontal reference lines).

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
    /// Show the legend.
    pub legend: bool,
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
        for s in &$self.series {
            let pts: Vec<(f64, f64)> = s.points.iter().map(|&(x, y)| (x, y.max(floor))).collect();
            let style = s.colour.stroke_width(s.width);
            let colour = s.colour;
            let width = s.width;
            let drawn = match s.kind {
                LineKind::Solid => chart.draw_series(LineSeries::new(pts, style))?,
                LineKind::Dashed => chart.draw_series(DashedLineSeries::new(pts, 10, 6, style))?,
                LineKind::Markers => {
                    chart.draw_series(LineSeries::new(pts.clone(), style))?;
                    chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?
                }
            };
            if !s.label.is_empty() {
                drawn.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(width.max(2)))
                });
            }
        }
        if $self.legend && $self.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .label_font(font(TICK_PX))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()?;
        }
        Ok(())
    }};
}

impl Panel {
    /// Draw the panel filling `area`.
    pub fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult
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
            let x_range = log_range(xs());
            draw_body!(self, area, x_range.log_scale(), y_range, &|v: &f64| {
                engineering_tick(*v)
            })
        } else {
            // Dots at the ends of a marked line need room; a time series fills the axis.
            let has_markers = self.series.iter().any(|s| s.kind == LineKind::Markers);
            let x_range = padded_range(xs(), if has_markers { 0.03 } else { 0.0 });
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
