//! The Pareto front: the two headline levels on the axes and the third objective, the
//! effort (reactive power, VA), as each point's colour on a log colour bar, one marker
//! shape per actuator; the knee and the no-control baseline marked, infeasible designs
//! faint, front designs outlined. Without the colour a front point of low effort looks
//! dominated in the level plane. When two runs are compared each run takes a colour and
//! its front is joined by a thin line.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{
    font, padded_range, palette, render, tick_label, Draw, DrawResult, Figure, CAPTION_PX,
    GRID_COLOUR, LABEL_PX, SIZE, TICK_PX,
};
use crate::report::data::{headline_axis, ParetoPoint, SquealPrediction};
use crate::report::document::fmt_num;
use crate::report::ReportError;

/// One point as drawn.
struct Dot {
    peak: f64,
    total: f64,
    effort: Option<f64>,
    group: usize,
    feasible: bool,
    on_front: bool,
}

/// A labelled marker (baseline, knee).
struct Mark {
    peak: f64,
    total: f64,
    text: String,
    colour: RGBColor,
}

struct ParetoDraw {
    title: String,
    /// Axis names of the two levels (x, y).
    labels: [String; 2],
    groups: Vec<String>,
    dots: Vec<Dot>,
    baselines: Vec<Mark>,
    knees: Vec<Mark>,
    /// Colour by effort and shape by group (one run); else colour by group (runs compared).
    by_effort: bool,
}

/// Colour at `u` in 0..=1 of a perceptually ordered map (viridis, five anchors).
pub fn effort_colour(u: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = u * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The log10 range of the positive finite efforts (a decade around a single value).
fn effort_range(dots: &[Dot]) -> Option<(f64, f64)> {
    let (lo, hi) = dots
        .iter()
        .filter_map(|d| d.effort)
        .filter(|e| e.is_finite() && *e > 0.0)
        .map(f64::log10)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return None;
    }
    if hi - lo < 1e-9 {
        return Some((lo - 0.5, hi + 0.5));
    }
    Some((lo, hi))
}

/// Whether a figure of this run's points encodes the effort (some point has a positive
/// effort): then every point takes its colour from the effort.
pub fn encodes_effort(points: &[ParetoPoint]) -> bool {
    points
        .iter()
        .any(|p| p.effort.is_some_and(|e| e.is_finite() && e > 0.0))
}

/// The Pareto front of one run, coloured by actuator. `knee` names the knee design (marked
/// with a ring); `baseline` gives the no-control point (marked with a cross); `labels` name
/// the two headline levels (x, y).
pub fn pareto_front(
    points: &[ParetoPoint],
    baseline: Option<&SquealPrediction>,
    knee: Option<&str>,
    labels: &[String; 2],
) -> Result<Figure, ReportError> {
    let mut groups: Vec<String> = points.iter().map(|p| p.actuator.clone()).collect();
    groups.sort();
    groups.dedup();
    let dots = points
        .iter()
        .map(|p| Dot {
            peak: p.peak_spl_db,
            total: p.total_spl_db,
            effort: p.effort,
            group: groups.iter().position(|g| *g == p.actuator).unwrap_or(0),
            feasible: p.feasible,
            on_front: p.on_front,
        })
        .collect();
    let knees = knee
        .and_then(|k| points.iter().find(|p| p.design == k))
        .map(|p| Mark {
            peak: p.peak_spl_db,
            total: p.total_spl_db,
            text: format!("knee ({})", p.design),
            colour: BLACK,
        })
        .into_iter()
        .collect();
    let baselines = baseline
        .map(|b| Mark {
            peak: b.peak_spl_db,
            total: b.total_spl_db,
            text: "no control".to_string(),
            colour: BLACK,
        })
        .into_iter()
        .collect();
    let plot = ParetoDraw {
        title: format!(
            "Pareto front: {} vs {}, effort as colour",
            labels[0], labels[1]
        ),
        labels: [headline_axis(&labels[0]), headline_axis(&labels[1])],
        groups,
        dots,
        baselines,
        knees,
        by_effort: encodes_effort(points),
    };
    render("pareto", &plot.title.clone(), (SIZE.0, 680), &plot)
}

/// One run for [`pareto_compare`].
pub struct FrontRun<'a> {
    /// Label of the run (legend).
    pub label: &'a str,
    /// Its evaluated points.
    pub points: &'a [ParetoPoint],
    /// Its baseline.
    pub baseline: Option<&'a SquealPrediction>,
    /// Its knee design.
    pub knee: Option<&'a str>,
}

/// Several runs' fronts on one plot, one colour per run.
pub fn pareto_compare(runs: &[FrontRun<'_>]) -> Result<Figure, ReportError> {
    let groups: Vec<String> = runs.iter().map(|r| r.label.to_string()).collect();
    let mut dots = Vec::new();
    let mut baselines = Vec::new();
    let mut knees = Vec::new();
    for (g, run) in runs.iter().enumerate() {
        dots.extend(run.points.iter().map(|p| Dot {
            peak: p.peak_spl_db,
            total: p.total_spl_db,
            effort: p.effort,
            group: g,
            feasible: p.feasible,
            on_front: p.on_front,
        }));
        if let Some(b) = run.baseline {
            baselines.push(Mark {
                peak: b.peak_spl_db,
                total: b.total_spl_db,
                text: format!("no control ({})", run.label),
                colour: BLACK,
            });
        }
        if let Some(p) = run
            .knee
            .and_then(|k| run.points.iter().find(|p| p.design == k))
        {
            knees.push(Mark {
                peak: p.peak_spl_db,
                total: p.total_spl_db,
                // Several knees: each ring takes its run's colour, no text (it would overprint).
                text: String::new(),
                colour: palette(g),
            });
        }
    }
    let plot = ParetoDraw {
        title: "Pareto fronts compared".to_string(),
        labels: [
            "first headline level (dB re 20 µPa)".to_string(),
            "second headline level (dB re 20 µPa)".to_string(),
        ],
        groups,
        dots,
        baselines,
        knees,
        by_effort: false,
    };
    render("compare-pareto", &plot.title.clone(), SIZE, &plot)
}

impl Draw for ParetoDraw {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let all_peak = self
            .dots
            .iter()
            .map(|d| d.peak)
            .chain(self.baselines.iter().map(|b| b.peak));
        let all_total = self
            .dots
            .iter()
            .map(|d| d.total)
            .chain(self.baselines.iter().map(|b| b.total));
        let mut x_range = padded_range(all_peak, 0.08);
        // Room on the right for the marker labels.
        x_range.end += 0.12 * (x_range.end - x_range.start);
        let y_range = padded_range(all_total, 0.08);
        let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
        let (plot_area, legend_area) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 210);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(&self.title, font(CAPTION_PX))
            .margin(16)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(x_range, y_range)?;
        chart
            .configure_mesh()
            .x_desc(self.labels[0].as_str())
            .y_desc(self.labels[1].as_str())
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .light_line_style(GRID_COLOUR)
            .x_label_formatter(&|v| tick_label(*v, x_span))
            .y_label_formatter(&|v| tick_label(*v, y_span))
            .draw()?;

        if self.by_effort {
            self.draw_by_effort(&mut chart)?;
        }
        for g in (0..self.groups.len()).filter(|_| !self.by_effort) {
            let colour = palette(g);
            // The front of this group, joined in order of peak SPL.
            let mut front: Vec<(f64, f64)> = self
                .dots
                .iter()
                .filter(|d| d.group == g && d.feasible && d.on_front)
                .map(|d| (d.peak, d.total))
                .collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Join only the group's own non-dominated points (a monotone staircase), even if
            // the caller's `on_front` refers to a larger set.
            let mut best_total = f64::INFINITY;
            front.retain(|p| {
                let keep = p.1 < best_total;
                best_total = best_total.min(p.1);
                keep
            });
            chart.draw_series(LineSeries::new(front, colour.stroke_width(1)))?;
            chart.draw_series(
                self.dots
                    .iter()
                    .filter(|d| d.group == g && !d.feasible)
                    .map(|d| Circle::new((d.peak, d.total), 4, colour.mix(0.18).filled())),
            )?;
            chart.draw_series(
                self.dots
                    .iter()
                    .filter(|d| d.group == g && d.feasible && !d.on_front)
                    .map(|d| Circle::new((d.peak, d.total), 4, colour.stroke_width(1))),
            )?;
            chart.draw_series(
                self.dots
                    .iter()
                    .filter(|d| d.group == g && d.feasible && d.on_front)
                    .map(|d| Circle::new((d.peak, d.total), 6, colour.filled())),
            )?;
        }
        // Labels of several runs' markers are stacked so they do not overprint.
        for (i, b) in self.baselines.iter().enumerate() {
            chart.draw_series(std::iter::once(
                EmptyElement::at((b.peak, b.total))
                    + Cross::new((0, 0), 9, b.colour.stroke_width(3))
                    + Text::new(b.text.clone(), (-10, 12 + 22 * i as i32), font(TICK_PX)),
            ))?;
        }
        for k in &self.knees {
            chart.draw_series(std::iter::once(
                EmptyElement::at((k.peak, k.total))
                    + Circle::new((0, 0), 13, k.colour.stroke_width(3))
                    + Text::new(k.text.clone(), (14, -26), font(TICK_PX)),
            ))?;
        }
        if self.by_effort {
            let y = draw_shape_legend(&legend_area, &self.groups)?;
            if let Some(range) = effort_range(&self.dots) {
                draw_colour_bar(&legend_area, range, y + 20)?;
            }
        } else {
            draw_legend(&legend_area, &self.groups)?;
        }
        Ok(())
    }
}

/// A marker of shape `shape` (circle, triangle, square, diamond, cycling) of radius `r` px.
fn draw_marker<DB: DrawingBackend, C: Clone + 'static, CT: CoordTranslate<From = C>>(
    area: &DrawingArea<DB, CT>,
    at: C,
    shape: usize,
    r: i32,
    style: ShapeStyle,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let base = EmptyElement::at(at);
    match shape % 4 {
        0 => area.draw(&(base + Circle::new((0, 0), r, style)))?,
        1 => area.draw(&(base + TriangleMarker::new((0, 0), r + 1, style)))?,
        2 => area.draw(&(base + Rectangle::new([(-r + 1, -r + 1), (r - 1, r - 1)], style)))?,
        _ => area.draw(
            &(base
                + Polygon::new(
                    vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
                    style,
                )),
        )?,
    }
    Ok(())
}

impl ParetoDraw {
    /// The points coloured by effort: infeasible faint grey, dominated small, front large
    /// and outlined (drawn last, on top).
    fn draw_by_effort<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let range = effort_range(&self.dots);
        let colour = |d: &Dot| match (d.effort, range) {
            (Some(e), Some((lo, hi))) if e > 0.0 && e.is_finite() => {
                effort_colour((e.log10() - lo) / (hi - lo))
            }
            _ => RGBColor(150, 150, 150),
        };
        let area = chart.plotting_area();
        let faint = RGBColor(170, 170, 170).mix(0.5);
        for d in self.dots.iter().filter(|d| !d.feasible) {
            draw_marker(area, (d.peak, d.total), d.group, 3, faint.stroke_width(1))?;
        }
        for d in self.dots.iter().filter(|d| d.feasible && !d.on_front) {
            draw_marker(area, (d.peak, d.total), d.group, 4, colour(d).filled())?;
        }
        for d in self.dots.iter().filter(|d| d.feasible && d.on_front) {
            draw_marker(area, (d.peak, d.total), d.group, 7, colour(d).filled())?;
            draw_marker(area, (d.peak, d.total), d.group, 7, BLACK.stroke_width(2))?;
        }
        Ok(())
    }
}

/// The legend of [`ParetoDraw::draw_by_effort`]: one shape per group, then the marker
/// meanings; returns the pixel row below it.
fn draw_shape_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    groups: &[String],
) -> Result<i32, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let step = 28;
    let x = 16;
    let mut y = 70;
    let text = |s: &str, y: i32| {
        Text::new(
            s.to_string(),
            (x + 22, y - TICK_PX as i32 / 2 - 2),
            font(TICK_PX),
        )
    };
    let grey = RGBColor(90, 90, 90);
    for (g, name) in groups.iter().enumerate() {
        draw_marker(area, (x + 6, y), g, 6, grey.filled())?;
        area.draw(&text(name, y))?;
        y += step;
    }
    y += step / 3;
    area.draw(&Circle::new((x + 6, y), 7, BLACK.stroke_width(2)))?;
    area.draw(&text("front", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 4, grey.filled()))?;
    area.draw(&text("dominated", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 3, grey.mix(0.5).stroke_width(1)))?;
    area.draw(&text("infeasible", y))?;
    y += step;
    area.draw(&Cross::new((x + 6, y), 7, BLACK.stroke_width(3)))?;
    area.draw(&text("no control", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 10, BLACK.stroke_width(2)))?;
    area.draw(&text("knee", y))?;
    Ok(y + step / 2)
}

/// The effort colour bar from pixel row `top` to the area's bottom: log10 range `range` of
/// the reactive power (VA), a tick at each decade (or at the ends).
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    top: i32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let x = 16;
    area.draw(&Text::new(
        "effort: reactive".to_string(),
        (x, top),
        font(TICK_PX),
    ))?;
    area.draw(&Text::new(
        "power (VA), log".to_string(),
        (x, top + TICK_PX as i32 + 2),
        font(TICK_PX),
    ))?;
    let y0 = top + 2 * TICK_PX as i32 + 14;
    let y1 = (area.dim_in_pixel().1 as i32 - 24).max(y0 + 40);
    let height = (y1 - y0) as f64;
    // Top of the bar is the highest effort.
    let row = |v: f64| y1 - ((v - lo) / (hi - lo) * height).round() as i32;
    for py in y0..y1 {
        let u = (y1 - py) as f64 / height;
        area.draw(&Rectangle::new(
            [(x, py), (x + 22, py + 1)],
            effort_colour(u).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x, y0), (x + 22, y1)],
        BLACK.stroke_width(1),
    ))?;
    let mut ticks: Vec<f64> = ((lo.ceil() as i32)..=(hi.floor() as i32))
        .map(f64::from)
        .collect();
    if ticks.len() < 2 {
        ticks = vec![lo, hi];
    }
    for t in ticks {
        let py = row(t);
        area.draw(&PathElement::new(
            vec![(x + 22, py), (x + 28, py)],
            BLACK.stroke_width(1),
        ))?;
        area.draw(&Text::new(
            fmt_num(10f64.powf(t)),
            (x + 32, py - TICK_PX as i32 / 2),
            font(TICK_PX),
        ))?;
    }
    Ok(())
}

/// The legend, drawn beside the plot (never over a point): one entry per group, then the
/// marker meanings.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, groups: &[String]) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let step = 30;
    let x = 16;
    let mut y = 80;
    let text = |s: &str, y: i32| {
        Text::new(
            s.to_string(),
            (x + 22, y - TICK_PX as i32 / 2 - 2),
            font(TICK_PX),
        )
    };
    for (g, name) in groups.iter().enumerate() {
        let c = palette(g);
        area.draw(&Circle::new((x + 6, y), 6, c.filled()))?;
        area.draw(&text(name, y))?;
        y += step;
    }
    y += step / 2;
    let grey = RGBColor(90, 90, 90);
    area.draw(&Circle::new((x + 6, y), 6, grey.filled()))?;
    area.draw(&text("front", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 4, grey.stroke_width(1)))?;
    area.draw(&text("dominated", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 4, grey.mix(0.18).filled()))?;
    area.draw(&text("infeasible", y))?;
    y += step;
    area.draw(&Cross::new((x + 6, y), 7, BLACK.stroke_width(3)))?;
    area.draw(&text("no control", y))?;
    y += step;
    area.draw(&Circle::new((x + 6, y), 10, BLACK.stroke_width(2)))?;
    area.draw(&text("knee", y))?;
    Ok(())
}
