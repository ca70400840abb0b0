//! Voltage and frequency sweeps (peak and total SPL against V0 or f0, as the paper's
//! Figs 15, 16, 21, 22) and the tornado plot of a one-at-a-time sensitivity table.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{
    font, padded_range, palette, render, tick_label, Draw, DrawResult, Figure, CAPTION_PX,
    GRID_COLOUR, LABEL_PX, TICK_PX,
};
use super::panel::{LineKind, Mark, Panel, PanelStack, Series};
use crate::report::data::{headline_axis, Sensitivity, Sweep};
use crate::report::document::fmt_num;
use crate::report::output::safe_file_stem;
use crate::report::ReportError;

/// One sweep: peak and total SPL against the swept parameter, the design it goes through
/// marked by a dashed line. The figure is named `sweep-<index>-<parameter>` so several
/// sweeps of one parameter do not collide.
pub fn sweep(index: usize, sweep: &Sweep, labels: &[String; 2]) -> Result<Figure, ReportError> {
    let line = |label: &str, colour, y: &[f64]| Series {
        label: label.to_string(),
        colour,
        points: sweep
            .values
            .iter()
            .copied()
            .zip(y.iter().copied())
            .collect(),
        kind: LineKind::Markers,
        width: 2,
    };
    let unit = if sweep.unit.is_empty() {
        "-".to_string()
    } else {
        sweep.unit.clone()
    };
    let marks = sweep
        .through
        .iter()
        .map(|t| Mark {
            x: t.value,
            label: format!(
                "design: {} = {} {}",
                sweep.parameter,
                fmt_num(t.value),
                sweep.unit
            ),
            colour: RGBColor(90, 90, 90),
        })
        .collect();
    let panel = Panel {
        caption: Some(sweep.title.clone()),
        x_desc: format!("{} ({unit})", sweep.parameter),
        y_desc: "level (dB re 20 µPa)".to_string(),
        series: vec![
            line(&labels[0], palette(3), &sweep.peak_spl_db),
            line(&labels[1], palette(0), &sweep.total_spl_db),
        ],
        log_x: sweep.log_axis,
        legend: true,
        marks,
        ..Default::default()
    };
    let name = format!("sweep-{index}-{}", safe_file_stem(&sweep.parameter));
    let why = sweep
        .through
        .as_ref()
        .map_or(String::new(), |t| format!(" ({})", t.reason));
    let levels = format!(
        "{}; {}",
        headline_axis(&labels[0]),
        headline_axis(&labels[1])
    );
    render(
        &name,
        &format!(
            "Sweep of {} ({} points): {}{why}. Levels: {levels}.",
            sweep.parameter,
            sweep.values.len(),
            sweep.title
        ),
        (1000, 620),
        &PanelStack(vec![panel]),
    )
}

struct TornadoDraw<'a> {
    table: &'a Sensitivity,
    order: Vec<usize>,
    /// What the panel is of (e.g. `baseline`), shown in its caption.
    subject: Option<&'a str>,
}

/// Tornado plot: one horizontal bar per parameter from the objective at its low value to the
/// objective at its high value, relative to the nominal, largest swing on top.
pub fn tornado(table: &Sensitivity) -> Result<Figure, ReportError> {
    let swing = |i: usize| {
        let r = &table.rows[i];
        (r.objective_at_high - r.objective_at_low).abs()
    };
    let mut order: Vec<usize> = (0..table.rows.len()).collect();
    order.sort_by(|&a, &b| swing(a).total_cmp(&swing(b)));
    let title = format!("Sensitivity of {} (one at a time)", table.objective);
    render(
        "tornado",
        &title,
        (1000, 620),
        &TornadoDraw {
            table,
            order,
            subject: None,
        },
    )
}

/// Largest range on top (the last drawn row is the top of the chart): the range is the
/// extent of the row's bars, from the lowest to the highest of nominal, low and high (a row
/// with a non-physical run, which has no bar, goes on top).
fn range_order(table: &Sensitivity) -> Vec<usize> {
    let swing = |i: usize| {
        let r = &table.rows[i];
        let (dl, dh) = (
            r.objective_at_low - table.nominal,
            r.objective_at_high - table.nominal,
        );
        let d = dl.max(dh).max(0.0) - dl.min(dh).min(0.0);
        if d.is_finite() {
            d
        } else {
            f64::INFINITY
        }
    };
    let mut order: Vec<usize> = (0..table.rows.len()).collect();
    order.sort_by(|&a, &b| swing(a).total_cmp(&swing(b)));
    order
}

struct TornadoStack<'a>(Vec<TornadoDraw<'a>>);

impl Draw for TornadoStack<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let areas = root.split_evenly((self.0.len().max(1), 1));
        for (panel, area) in self.0.iter().zip(&areas) {
            panel.draw(area)?;
        }
        Ok(())
    }
}

/// Tornado plots of several subjects' tables stacked in one figure named `name` (one panel
/// per `(subject, table)`, each with its largest range on top; non-finite values draw no
/// bar).
pub fn tornado_panels(name: &str, tables: &[(String, Sensitivity)]) -> Result<Figure, ReportError> {
    let panels = tables
        .iter()
        .map(|(subject, table)| TornadoDraw {
            table,
            order: range_order(table),
            subject: Some(subject.as_str()),
        })
        .collect();
    let subjects: Vec<&str> = tables.iter().map(|t| t.0.as_str()).collect();
    let objective = tables.first().map_or("", |t| t.1.objective.as_str());
    let title = format!(
        "Sensitivity (one at a time): change of {objective} from nominal, {}",
        subjects.join(" and ")
    );
    let height = 60 + 420 * tables.len().max(1) as u32;
    render(name, &title, (1000, height), &TornadoStack(panels))
}

impl Draw for TornadoDraw<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let t = self.table;
        let rows = &t.rows;
        let deltas = rows
            .iter()
            .flat_map(|r| {
                [
                    r.objective_at_low - t.nominal,
                    r.objective_at_high - t.nominal,
                ]
            })
            .chain(std::iter::once(0.0));
        let x_range = padded_range(deltas, 0.1);
        let x_span = x_range.end - x_range.start;
        let n = rows.len().max(1);
        let labels: Vec<String> = self
            .order
            .iter()
            .map(|&i| {
                let r = &rows[i];
                format!(
                    "{} [{}, {}] {}",
                    r.parameter,
                    fmt_num(r.low_value),
                    fmt_num(r.high_value),
                    r.unit
                )
            })
            .collect();
        // Width of the longest parameter label (DejaVu Sans averages about 0.55 em a glyph).
        let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(10);
        let label_width = ((longest as f64 * 0.55 * TICK_PX as f64) as u32 + 24).clamp(120, 500);
        let mut chart = ChartBuilder::on(root)
            .caption(
                match self.subject {
                    Some(subject) => format!(
                        "{subject}: {} (nominal {:.1} {})",
                        t.objective, t.nominal, t.unit
                    ),
                    None => format!(
                        "sensitivity of {} (nominal {:.1} {})",
                        t.objective, t.nominal, t.unit
                    ),
                },
                font(CAPTION_PX - 4),
            )
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(label_width)
            // An empty band below the rows keeps the legend off the bars.
            .build_cartesian_2d(x_range, -1.9..(n as f64 - 0.5))?;
        chart
            .configure_mesh()
            .x_desc(format!(
                "change of {} from nominal ({})",
                t.objective, t.unit
            ))
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .light_line_style(GRID_COLOUR)
            .disable_y_mesh()
            .y_labels(n + 2)
            .x_label_formatter(&|v| tick_label(*v, x_span))
            .y_label_formatter(&|v| {
                let k = v.round();
                if (v - k).abs() < 1e-6 && k >= 0.0 {
                    labels.get(k as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .draw()?;
        let (low_colour, high_colour) = (palette(0), palette(3));
        for (pos, &i) in self.order.iter().enumerate() {
            let r = &rows[i];
            let y = pos as f64;
            // Low above high, each half the row, so bars of one sign do not hide each other.
            for (value, colour, y0, y1) in [
                (r.objective_at_low, low_colour, y, y + 0.38),
                (r.objective_at_high, high_colour, y - 0.38, y),
            ] {
                let d = value - t.nominal;
                if !d.is_finite() {
                    continue;
                }
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(0.0_f64.min(d), y0), (0.0_f64.max(d), y1)],
                    colour.mix(0.8).filled(),
                )))?;
            }
        }
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, -0.5), (0.0, -0.5)],
                low_colour.filled(),
            )))?
            .label("parameter at low value")
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 18, y + 6)], low_colour.filled())
            });
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, -0.5), (0.0, -0.5)],
                high_colour.filled(),
            )))?
            .label("parameter at high value")
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 18, y + 6)], high_colour.filled())
            });
        chart.draw_series(LineSeries::new(
            vec![(0.0, -0.5), (0.0, n as f64 - 0.5)],
            BLACK.stroke_width(1),
        ))?;
        chart
            .configure_series_labels()
            .label_font(font(TICK_PX))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()?;
        Ok(())
    }
}
