//! Drawing a heatmap with a colour bar and contour lines.
//!
//! Contour lines (the levels in [`Heatmap::contours`]) are found by marching squares on the
//! cell centres (`contour.rs`), drawn black over the cells, labelled with their level at the
//! segment nearest the middle of the plot, and marked on the colour bar as a line at their value.

use super::colour::viridis;
use super::contour::contour_segments;
use super::draw::{
    axes_style, fit_em, title_band, txt, with_title, Scale, CAPTION_EM, WIDTH, X_LABEL_AREA,
    Y_LABEL_AREA,
};
use super::font::FAMILY;
use super::label::symbols;
use super::range::{finite_bounds, widen};
use super::ticks::tick_label;
use super::Heatmap;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Height of the heatmap itself.
const HEIGHT: u32 = 600;
/// Width of the colour bar area at the right.
const BAR_WIDTH: u32 = 150;
/// Number of colour steps in the bar.
const BAR_STEPS: usize = 128;

/// Image size for a heatmap figure.
pub(crate) fn heatmap_size(title: &str) -> (u32, u32) {
    (WIDTH, HEIGHT + title_band(title, WIDTH))
}

/// Cell edges from cell centres: midpoints inside, half a spacing beyond each end.
/// A non-finite centre makes its neighbouring edges non-finite (those cells are skipped).
pub(crate) fn cell_edges(c: &[f64]) -> Vec<f64> {
    match c {
        [] => Vec::new(),
        [v] => {
            let (lo, hi) = widen(Some((*v, *v)));
            vec![lo, hi]
        }
        _ => {
            let n = c.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - (c[1] - c[0]) / 2.0);
            e.extend(c.windows(2).map(|w| (w[0] + w[1]) / 2.0));
            e.push(c[n - 1] + (c[n - 1] - c[n - 2]) / 2.0);
            e
        }
    }
}

/// Draws the heatmap under the figure title, with a colour bar on the right.
pub(crate) fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    h: &Heatmap,
    k: Scale,
) -> Result<(), String> {
    let area = with_title(root, title, k)?;
    let area = if h.title.is_empty() {
        area
    } else {
        let caption = symbols(&h.title);
        let em = fit_em(&caption, f64::from(WIDTH) - 20.0, CAPTION_EM, 13.0);
        area.titled(&caption, (FAMILY, k.font(em))).map_err(txt)?
    };
    let (x_desc, y_desc, z_desc) = (
        symbols(&h.x_label),
        symbols(&h.y_label),
        symbols(&h.z_label),
    );
    let (main, bar) = area.split_horizontally(k.u(WIDTH - BAR_WIDTH));

    let (xe, ye) = (cell_edges(&h.x), cell_edges(&h.y));
    let (x0, x1) = widen(finite_bounds(xe.iter().copied()));
    let (y0, y1) = widen(finite_bounds(ye.iter().copied()));
    let (z0, z1) = widen(finite_bounds(h.z.iter().flatten().copied()));

    let mut chart = ChartBuilder::on(&main)
        .margin(k.u(10))
        .x_label_area_size(k.u(X_LABEL_AREA))
        .y_label_area_size(k.u(Y_LABEL_AREA))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(txt)?;
    axes_style(
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&x_desc)
            .y_desc(&y_desc)
            .x_label_formatter(&|v| tick_label(*v, x1 - x0))
            .y_label_formatter(&|v| tick_label(*v, y1 - y0)),
        k,
    )
    .draw()
    .map_err(txt)?;
    let cells = h.z.iter().enumerate().flat_map(|(iy, row)| {
        let (xe, ye) = (&xe, &ye);
        row.iter().enumerate().filter_map(move |(ix, &z)| {
            let corners = [xe.get(ix)?, xe.get(ix + 1)?, ye.get(iy)?, ye.get(iy + 1)?];
            if !z.is_finite() || corners.iter().any(|v| !v.is_finite()) {
                return None;
            }
            let colour = viridis((z - z0) / (z1 - z0));
            let [a, b, c, d] = corners.map(|v| *v);
            Some(Rectangle::new([(a, c), (b, d)], colour.filled()))
        })
    });
    chart.draw_series(cells).map_err(txt)?;
    let label_font = (FAMILY, k.font(13.0))
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    for &level in &h.contours {
        let segs = contour_segments(&h.x, &h.y, &h.z, level);
        let lines = segs
            .iter()
            .map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(k.u(2))));
        chart.draw_series(lines).map_err(txt)?;
        let (xm, ym) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let near_middle = segs
            .iter()
            .map(|[p, q]| ((p.0 + q.0) / 2.0, (p.1 + q.1) / 2.0))
            .min_by(|a, b| {
                let d = |p: &(f64, f64)| ((p.0 - xm) / (x1 - x0)).hypot((p.1 - ym) / (y1 - y0));
                d(a).total_cmp(&d(b))
            });
        if let Some(p) = near_middle {
            let text = tick_label(level, z1 - z0);
            // A white halo (the label drawn white, shifted a pixel each way) keeps it readable
            // over the black line and any cell colour.
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            let per_px = (
                (x1 - x0) / f64::from((xr.end - xr.start).max(1)),
                (y1 - y0) / f64::from((yr.end - yr.start).max(1)),
            );
            let halo = label_font.clone().color(&WHITE);
            let r = k.f(1.5);
            let around = [
                (-1.0, -1.0),
                (-1.0, 1.0),
                (1.0, -1.0),
                (1.0, 1.0),
                (0.0, 1.5),
                (0.0, -1.5),
                (1.5, 0.0),
                (-1.5, 0.0),
            ]
            .map(|(dx, dy)| {
                let at = (p.0 + dx * r * per_px.0, p.1 + dy * r * per_px.1);
                Text::new(text.clone(), at, halo.clone())
            });
            chart.draw_series(around).map_err(txt)?;
            chart
                .draw_series(std::iter::once(Text::new(text, p, label_font.clone())))
                .map_err(txt)?;
        }
    }

    let mut scale = ChartBuilder::on(&bar)
        .margin_top(k.u(10))
        .margin_bottom(k.u(10))
        .margin_left(k.u(8))
        .margin_right(k.u(4))
        .x_label_area_size(k.u(X_LABEL_AREA))
        .set_label_area_size(LabelAreaPosition::Right, k.u(72))
        .build_cartesian_2d(0.0..1.0, z0..z1)
        .map_err(txt)?;
    axes_style(
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&z_desc)
            .y_label_formatter(&|v| tick_label(*v, z1 - z0)),
        k,
    )
    .draw()
    .map_err(txt)?;
    let step = (z1 - z0) / BAR_STEPS as f64;
    let bands = (0..BAR_STEPS).map(|b| {
        let lo = z0 + step * b as f64;
        let colour = viridis((b as f64 + 0.5) / BAR_STEPS as f64);
        Rectangle::new([(0.0, lo), (1.0, lo + step)], colour.filled())
    });
    scale.draw_series(bands).map_err(txt)?;
    let marks = h
        .contours
        .iter()
        .filter(|v| v.is_finite() && (z0..=z1).contains(*v))
        .map(|&v| PathElement::new(vec![(0.0, v), (1.0, v)], BLACK.stroke_width(k.u(2))));
    scale.draw_series(marks).map_err(txt)?;
    Ok(())
}
