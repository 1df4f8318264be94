//! Drawing stacked panels of line and marker series.

use super::colour::series_colour;
use super::font::FAMILY;
use super::range::axis_range;
use super::ticks::{legend_corner, tick_label};
use super::{Panel, Series, SeriesStyle};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Image width in pixels (SVG user units alike).
pub(crate) const WIDTH: u32 = 900;
/// Height of one panel.
pub(crate) const PANEL_HEIGHT: u32 = 300;
/// Height of the figure title band, when there is a title.
pub(crate) const TITLE_HEIGHT: u32 = 40;

/// Grid line colour.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);

/// Marker radius in pixels.
const MARKER: i32 = 3;

/// Image size for a figure of `n` panels.
pub(crate) fn panels_size(title: &str, n: usize) -> (u32, u32) {
    let n = u32::try_from(n.max(1)).unwrap_or(u32::MAX / PANEL_HEIGHT);
    let band = if title.is_empty() { 0 } else { TITLE_HEIGHT };
    (WIDTH, PANEL_HEIGHT.saturating_mul(n).saturating_add(band))
}

/// Any `plotters` error, as text.
pub(crate) fn txt<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Fills the area white and draws the figure title, returning the area below it.
pub(crate) fn with_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(txt)?;
    if title.is_empty() {
        Ok(root.clone())
    } else {
        // About 0.5 em per character: shrink a long title to fit the width (not below 11 px).
        let chars = title.chars().count().max(1) as f64;
        let size = (f64::from(WIDTH) / (0.52 * chars)).clamp(11.0, 24.0);
        root.titled(title, (FAMILY, size)).map_err(txt)
    }
}

/// Draws the panels one below the other under the figure title.
pub(crate) fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
) -> Result<(), String> {
    let area = with_title(root, title)?;
    for (panel, cell) in panels.iter().zip(area.split_evenly((panels.len(), 1))) {
        draw_panel(&cell, panel)?;
    }
    Ok(())
}

/// The points of a series whose coordinates are both finite.
fn finite_points(s: &Series) -> impl Iterator<Item = (f64, f64)> + '_ {
    s.x.iter()
        .zip(&s.y)
        .map(|(&x, &y)| (x, y))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// Maximal runs of consecutive finite points: a line is broken at each non-finite point.
fn finite_runs(s: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if x.is_finite() && y.is_finite() {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Draws one panel: frame, grid, axis labels, series and (for several series) a legend.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let xs = panel
        .series
        .iter()
        .flat_map(|s| finite_points(s).map(|p| p.0));
    let ys = panel
        .series
        .iter()
        .flat_map(|s| finite_points(s).map(|p| p.1));
    let (x_range, y_range) = (axis_range(xs), axis_range(ys));
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let all_points = panel.series.iter().flat_map(finite_points);
    let corner = legend_corner(all_points, &x_range, &y_range);

    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FAMILY, 18))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range, y_range)
        .map_err(txt)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .x_label_formatter(&|v| tick_label(*v, x_span))
        .y_label_formatter(&|v| tick_label(*v, y_span))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(txt)?;

    let legend = panel.series.len() > 1;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = series_colour(i);
        match s.style {
            SeriesStyle::Line => {
                let style = colour.stroke_width(2);
                let mut runs = finite_runs(s).into_iter();
                let first = runs.next().unwrap_or_default();
                let isolated = |run: &Vec<(f64, f64)>| match run.as_slice() {
                    // A single point, or several at one place: a line would be invisible.
                    [p, rest @ ..] if rest.iter().all(|q| q == p) => {
                        Some(Circle::new(*p, MARKER, colour.filled()))
                    }
                    _ => None,
                };
                chart.draw_series(isolated(&first)).map_err(txt)?;
                let anno = chart
                    .draw_series(LineSeries::new(first, style))
                    .map_err(txt)?;
                if legend {
                    anno.label(&s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
                for run in runs {
                    chart.draw_series(isolated(&run)).map_err(txt)?;
                    chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(txt)?;
                }
            }
            SeriesStyle::Points | SeriesStyle::HollowPoints => {
                let style = if s.style == SeriesStyle::Points {
                    colour.filled()
                } else {
                    colour.stroke_width(1)
                };
                let marks = finite_points(s).map(|p| Circle::new(p, MARKER, style));
                let anno = chart.draw_series(marks).map_err(txt)?;
                if legend {
                    anno.label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), MARKER, style));
                }
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(corner)
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(txt)?;
    }
    Ok(())
}
