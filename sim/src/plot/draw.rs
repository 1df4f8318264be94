//! Drawing stacked panels of line and marker series.
//!
//! Sizes of text are in pixels per em (see [`font::size`](super::font::size)): figure title
//! 20 (wrapped, never below 16, see `wrap.rs`), panel captions 17, axis descriptions 15, tick
//! labels and legend 14, at the default 900 px width. Every text is shown through
//! [`symbols`] (Greek letters and subscripts).
//!
//! Every length here is in pixels of the final image; the drawing functions take a [`Scale`]
//! and multiply lengths and font sizes by it, so the PNG can be drawn `K` times as large and
//! reduced (anti-aliasing, see `supersample.rs`) while the SVG is drawn at scale 1.

use super::colour::series_colour;
use super::font::{size, FAMILY};
use super::label::symbols;
use super::legend::{
    box_size, choose_place, covered_points, dashes, draw_legend, Corner, Place, REFERENCE,
};
use super::range::axis_range;
use super::ticks::{axis_offset, offset_tick_label, tick_label};
use super::wrap::{band_height, text_width, title_layout, LINE_HEIGHT};
use super::{Panel, Series, SeriesStyle};
use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Image width in pixels (SVG user units alike).
pub(crate) const WIDTH: u32 = 900;
/// Height of one panel.
pub(crate) const PANEL_HEIGHT: u32 = 320;

/// Panel caption size, px per em (reduced to fit the width, not below [`MIN_CAPTION_EM`]).
pub(crate) const CAPTION_EM: f64 = 17.0;
/// Smallest panel caption size, px per em.
const MIN_CAPTION_EM: f64 = 13.0;
/// Axis description size, px per em.
pub(crate) const AXIS_EM: f64 = 15.0;
/// Tick label size, px per em.
pub(crate) const TICK_EM: f64 = 14.0;
/// Height of the tick-label and description band under the axes, in pixels.
pub(crate) const X_LABEL_AREA: u32 = 52;
/// Width of the tick-label and description band left of the axes, in pixels.
pub(crate) const Y_LABEL_AREA: u32 = 84;
/// Margin around a chart, in pixels.
const MARGIN: u32 = 8;

/// Grid line colour.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);

/// Marker radius in pixels.
const MARKER: i32 = 3;

/// Radius of a [`SeriesStyle::Rings`] mark in pixels.
pub(crate) const RING: i32 = 7;

/// How many device pixels one image pixel is drawn with (1 for SVG, `K` for the PNG's buffer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Scale(pub(crate) u32);

impl Scale {
    /// A length in device pixels.
    pub(crate) fn i(self, v: i32) -> i32 {
        v * self.0 as i32
    }
    /// A length in device pixels.
    pub(crate) fn u(self, v: u32) -> u32 {
        v * self.0
    }
    /// A length in device pixels.
    pub(crate) fn f(self, v: f64) -> f64 {
        v * f64::from(self.0)
    }
    /// The `plotters` font size for `em` image pixels per em.
    pub(crate) fn font(self, em: f64) -> f64 {
        self.f(size(em))
    }
    /// A device length back in image pixels.
    pub(crate) fn back(self, v: u32) -> f64 {
        f64::from(v) / f64::from(self.0)
    }
}

/// Height of the title band of a figure `width` pixels wide (0 without a title).
pub(crate) fn title_band(title: &str, width: u32) -> u32 {
    if title.is_empty() {
        return 0;
    }
    let (em, lines) = title_layout(&symbols(title), f64::from(width));
    band_height(em, lines.len())
}

/// Image size for a figure of `n` panels.
pub(crate) fn panels_size(title: &str, n: usize) -> (u32, u32) {
    let n = u32::try_from(n.max(1)).unwrap_or(u32::MAX / PANEL_HEIGHT);
    let band = title_band(title, WIDTH);
    (WIDTH, PANEL_HEIGHT.saturating_mul(n).saturating_add(band))
}

/// Any `plotters` error, as text.
pub(crate) fn txt<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The largest size from `em` down to `min` at which `text` fits `width` pixels.
pub(crate) fn fit_em(text: &str, width: f64, em: f64, min: f64) -> f64 {
    let mut e = em;
    while e > min && text_width(text, e) > width {
        e -= 0.5;
    }
    e.max(min)
}

/// The tick labels, axis descriptions, axis lines and tick marks every chart shares, at scale `k`.
pub(crate) fn axes_style<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    k: Scale,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB> {
    mesh.label_style((FAMILY, k.font(TICK_EM)))
        .axis_desc_style((FAMILY, k.font(AXIS_EM)))
        .axis_style(BLACK.stroke_width(k.u(1)))
        .set_all_tick_mark_size(k.i(5))
}

/// Fills the area white and draws the figure title (wrapped onto lines, see `wrap.rs`),
/// returning the area below it.
pub(crate) fn with_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    k: Scale,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(txt)?;
    if title.is_empty() {
        return Ok(root.clone());
    }
    let width = root.dim_in_pixel().0;
    let (em, lines) = title_layout(&symbols(title), k.back(width));
    let font = (FAMILY, k.font(em))
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (i, line) in lines.iter().enumerate() {
        let y = k.f(0.4 * em + i as f64 * LINE_HEIGHT * em).round() as i32;
        root.draw(&Text::new(
            line.clone(),
            (width as i32 / 2, y),
            font.clone(),
        ))
        .map_err(txt)?;
    }
    let (_, below) = root.split_vertically(k.u(band_height(em, lines.len())));
    Ok(below)
}

/// Draws the panels one below the other under the figure title.
pub(crate) fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    k: Scale,
) -> Result<(), String> {
    let area = with_title(root, title, k)?;
    for (panel, cell) in panels.iter().zip(area.split_evenly((panels.len(), 1))) {
        draw_panel(&cell, panel, k)?;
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

/// Draws one panel: frame, grid, axis labels, series and (for several series) a legend, in a
/// corner free of data or right of the axes (see `legend.rs`).
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    k: Scale,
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
    let (y_low, y_high) = (y_range.start, y_range.end);
    let (x_low, x_high) = (x_range.start, x_range.end);

    let (aw, ah) = area.dim_in_pixel();
    let caption = symbols(&panel.title);
    let caption_em = fit_em(&caption, k.back(aw) - 20.0, CAPTION_EM, MIN_CAPTION_EM);
    let legend = panel.series.len() > 1;
    let (lw, lh) = box_size(&panel.series);
    // Legend box and plot area in image pixels.
    let plot_w = k.back(aw) - f64::from(Y_LABEL_AREA + 2 * MARGIN);
    let plot_h = k.back(ah) - 1.6 * caption_em - f64::from(X_LABEL_AREA + 2 * MARGIN);
    let place = if legend {
        let cover = (
            f64::from(lw + 16) / plot_w.max(1.0),
            f64::from(lh + 16) / plot_h.max(1.0),
        );
        let pts = covered_points(&panel.series);
        choose_place(pts.into_iter(), &x_range, &y_range, cover)
    } else {
        Place::Inside(Corner::UpperRight)
    };
    let strip = k.u(u32::try_from(lw + 16).unwrap_or(0));
    let chart_area = if legend && place == Place::Outside && strip < aw / 2 {
        area.split_horizontally(aw - strip).0
    } else {
        area.clone()
    };

    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&caption, (FAMILY, k.font(caption_em)))
        .margin(k.u(MARGIN))
        .x_label_area_size(k.u(X_LABEL_AREA))
        .y_label_area_size(k.u(Y_LABEL_AREA))
        .build_cartesian_2d(x_range, y_range)
        .map_err(txt)?;
    // An axis whose span is tiny beside its values labels its ticks from an offset, which its
    // description names.
    let (x_off, y_off) = (axis_offset(x_low, x_high), axis_offset(y_low, y_high));
    let described = |label: &str, off: &Option<(f64, String)>| match off {
        Some((_, text)) => symbols(&format!("{label} - {text}")),
        None => symbols(label),
    };
    let (x_desc, y_desc) = (
        described(&panel.x_label, &x_off),
        described(&panel.y_label, &y_off),
    );
    let label = |v: f64, off: &Option<(f64, String)>, span: f64| match off {
        Some((o, _)) => offset_tick_label(v, *o, span),
        None => tick_label(v, span),
    };
    axes_style(
        chart
            .configure_mesh()
            .x_desc(&x_desc)
            .y_desc(&y_desc)
            .x_label_formatter(&|v| label(*v, &x_off, x_span))
            .y_label_formatter(&|v| label(*v, &y_off, y_span)),
        k,
    )
    .bold_line_style(GRID.stroke_width(k.u(1)))
    .light_line_style(TRANSPARENT)
    .draw()
    .map_err(txt)?;

    let base = area.get_base_pixel();
    for (i, s) in panel.series.iter().enumerate() {
        let colour = series_colour(i);
        match s.style {
            SeriesStyle::Line => {
                let style = colour.stroke_width(k.u(2));
                for run in finite_runs(s) {
                    if let [p, rest @ ..] = run.as_slice() {
                        if rest.iter().all(|q| q == p) {
                            // A single point, or several at one place: a line would be invisible.
                            chart
                                .draw_series(std::iter::once(Circle::new(
                                    *p,
                                    k.i(MARKER),
                                    colour.filled(),
                                )))
                                .map_err(txt)?;
                        }
                    }
                    chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(txt)?;
                }
            }
            SeriesStyle::Dashed => {
                for run in finite_runs(s) {
                    let px: Vec<(i32, i32)> = run
                        .iter()
                        .map(|p| {
                            let (x, y) = chart.backend_coord(p);
                            (x - base.0, y - base.1)
                        })
                        .collect();
                    for seg in dashes(&px, k) {
                        area.draw(&PathElement::new(
                            seg.to_vec(),
                            REFERENCE.stroke_width(k.u(2)),
                        ))
                        .map_err(txt)?;
                    }
                }
            }
            SeriesStyle::Rings => {
                let marks =
                    finite_points(s).map(|p| Circle::new(p, k.i(RING), BLACK.stroke_width(k.u(2))));
                chart.draw_series(marks).map_err(txt)?;
            }
            SeriesStyle::Squares => {
                let r = k.i(RING - 1);
                let marks = finite_points(s).map(|p| {
                    EmptyElement::at(p)
                        + Rectangle::new([(-r, -r), (r, r)], BLACK.stroke_width(k.u(2)))
                });
                chart.draw_series(marks).map_err(txt)?;
            }
            SeriesStyle::Shade => {
                let bands =
                    s.x.chunks_exact(2)
                        .filter(|b| b[0].is_finite() && b[1].is_finite());
                let bands = bands.map(|b| {
                    Rectangle::new([(b[0], y_low), (b[1], y_high)], colour.mix(0.15).filled())
                });
                chart.draw_series(bands).map_err(txt)?;
            }
            SeriesStyle::Points | SeriesStyle::HollowPoints => {
                let style = if s.style == SeriesStyle::Points {
                    colour.filled()
                } else {
                    colour.stroke_width(k.u(1))
                };
                let marks = finite_points(s).map(|p| Circle::new(p, k.i(MARKER), style));
                chart.draw_series(marks).map_err(txt)?;
            }
        }
    }
    if legend {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let (left, right) = (xr.start - base.0, xr.end - base.0);
        let (top, bottom) = (yr.start - base.1, yr.end - base.1);
        let (lw, lh, gap) = (k.i(lw), k.i(lh), k.i(8));
        let at = match place {
            Place::Inside(Corner::UpperRight) => (right - lw - gap, top + gap),
            Place::Inside(Corner::UpperLeft) => (left + gap, top + gap),
            Place::Inside(Corner::LowerRight) => (right - lw - gap, bottom - lh - gap),
            Place::Inside(Corner::LowerLeft) => (left + gap, bottom - lh - gap),
            Place::Outside => (right + gap, top),
        };
        draw_legend(area, &panel.series, at, k)?;
    }
    Ok(())
}
