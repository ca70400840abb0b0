//! A study's recommended designs across its variants: f0, V0, the reduction and the effort
//! of each actuator's recommendation, one panel each, against the variant (its name, or
//! its number in the summary table where the names do not fit side by side).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{font, palette, render, tick_label, Draw, DrawResult, Figure};
use super::common::{GRID_COLOUR, LABEL_PX, TICK_PX};
use crate::report::ReportError;
use crate::study::summary::{StudySummary, SummaryRow, NO_CONTROL};

/// Figure size, px: four panels stacked.
const SIZE: (u32, u32) = (1000, 1400);
/// Width of the plotting area of a panel, px (the figure less margins and the y labels).
const PLOT_WIDTH_PX: f64 = 880.0;
/// Width of a tick label's character, px, at [`TICK_PX`] (an upper estimate).
const TICK_CHAR_PX: f64 = 10.0;
/// Height of the legend strip above the panels, px.
const LEGEND_PX: i32 = 40;
/// Horizontal distance between the dots of two actuators of one variant, in variants.
const ACTUATOR_SHIFT: f64 = 0.12;

/// One panel: a quantity of the recommendations, each actuator's dots at its variants.
struct StudyPanel {
    y_desc: String,
    /// Per actuator: its name and its (variant number from 1, value) points.
    series: Vec<(String, Vec<(usize, f64)>)>,
}

/// The panels, sharing the variant axis.
struct StudyPanels {
    variants: Vec<String>,
    panels: Vec<StudyPanel>,
}

impl StudyPanels {
    /// Whether the names fit side by side under the axis; else the variants are numbered.
    fn names_fit(&self) -> bool {
        let widest = self
            .variants
            .iter()
            .map(|v| v.chars().count())
            .max()
            .unwrap_or(0);
        let room = PLOT_WIDTH_PX / self.variants.len().max(1) as f64;
        (widest as f64 + 2.0) * TICK_CHAR_PX <= room
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &StudyPanel,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let n = self.variants.len().max(1);
        // Every quantity is at least 0: from 0 up, so that a spread of a few parts in ten
        // thousand is not drawn as one across the panel.
        let top = panel
            .series
            .iter()
            .flat_map(|(_, points)| points.iter().map(|p| p.1))
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        let top = if top > 0.0 { top * 1.1 } else { 1.0 };
        let names = self.names_fit();
        let x_desc = if names {
            "variant"
        } else {
            "variant (its number in the table, from 1)"
        };
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(52)
            .y_label_area_size(84)
            .build_cartesian_2d(0.5..n as f64 + 0.5, 0.0..top)?;
        // Ticks fall on whole numbers (every variant, or every second or fifth of many);
        // only those are variants.
        let label = |v: &f64| {
            let i = v.round();
            let variant = (i >= 1.0 && (v - i).abs() < 1e-9)
                .then(|| self.variants.get(i as usize - 1))
                .flatten();
            match (names, variant) {
                (true, Some(name)) => name.clone(),
                (false, Some(_)) => format!("{i}"),
                _ => String::new(),
            }
        };
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(panel.y_desc.as_str())
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .light_line_style(GRID_COLOUR)
            .x_labels(n)
            .disable_x_mesh()
            .x_label_formatter(&label)
            .y_label_formatter(&|v| tick_label(*v, top))
            .draw()?;
        let count = panel.series.len();
        for (a, (_, points)) in panel.series.iter().enumerate() {
            let colour = palette(a);
            let shift = (a as f64 - (count as f64 - 1.0) / 2.0) * ACTUATOR_SHIFT;
            chart.draw_series(
                points
                    .iter()
                    .filter(|p| p.1.is_finite())
                    .map(|&(i, v)| Circle::new((i as f64 + shift, v), 6, colour.filled())),
            )?;
        }
        Ok(())
    }

    /// The actuators' colours in a strip above the panels, where no dot is under them.
    fn draw_legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let names = self.panels.first().map(|p| &p.series[..]).unwrap_or(&[]);
        let mut x = 96;
        for (a, (name, _)) in names.iter().enumerate() {
            area.draw(&Circle::new((x, LEGEND_PX / 2), 6, palette(a).filled()))?;
            area.draw(&Text::new(
                name.clone(),
                (x + 12, LEGEND_PX / 2 - TICK_PX as i32 / 2 - 2),
                font(TICK_PX),
            ))?;
            x += 40 + (name.chars().count() as f64 * TICK_CHAR_PX) as i32;
        }
        Ok(())
    }
}

impl Draw for StudyPanels {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (legend, panels) = root.split_vertically(LEGEND_PX);
        self.draw_legend(&legend)?;
        let areas = panels.split_evenly((self.panels.len().max(1), 1));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            self.draw_panel(panel, area)?;
        }
        Ok(())
    }
}

/// The recommended designs across the variants; no control counts as a reduction of 0 dB
/// and has no f0, V0 or effort.
pub fn study_designs(s: &StudySummary) -> Result<Figure, ReportError> {
    let mut variants: Vec<String> = Vec::new();
    let mut actuators: Vec<&str> = Vec::new();
    for r in &s.rows {
        if !variants.contains(&r.variant) {
            variants.push(r.variant.clone());
        }
        if !actuators.contains(&r.actuator.as_str()) {
            actuators.push(&r.actuator);
        }
    }
    let number = |r: &SummaryRow| variants.iter().position(|v| *v == r.variant).map(|i| i + 1);
    let panel = |y_desc: &str, value: &dyn Fn(&SummaryRow) -> Option<f64>| StudyPanel {
        y_desc: y_desc.to_string(),
        series: actuators
            .iter()
            .map(|a| {
                let points = s
                    .rows
                    .iter()
                    .filter(|r| r.actuator == *a)
                    .filter_map(|r| Some((number(r)?, value(r)?)))
                    .collect();
                (a.to_string(), points)
            })
            .collect(),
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
        SIZE,
        &StudyPanels { variants, panels },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panels(names: &[&str]) -> StudyPanels {
        StudyPanels {
            variants: names.iter().map(|n| n.to_string()).collect(),
            panels: Vec::new(),
        }
    }

    #[test]
    fn the_variants_are_named_where_the_names_fit_and_numbered_otherwise() {
        assert!(panels(&["nominal", "fast", "slow", "hard"]).names_fit());
        // The shipped example: seven names of up to 18 characters in 880 px.
        let example = [
            "r220-45kmh",
            "r150-45kmh",
            "r300-45kmh",
            "r220-30kmh",
            "r220-60kmh",
            "r220-low-friction",
            "r220-high-friction",
        ];
        assert!(!panels(&example).names_fit());
    }
}
