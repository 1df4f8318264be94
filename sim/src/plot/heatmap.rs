//! Drawing a heatmap with a colour bar.

use super::colour::viridis;
use super::draw::{txt, with_title, TITLE_HEIGHT, WIDTH};
use super::font::FAMILY;
use super::range::{finite_bounds, widen};
use super::ticks::tick_label;
use super::Heatmap;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Height of the heatmap itself.
const HEIGHT: u32 = 600;
/// Width of the colour bar area at the right.
const BAR_WIDTH: u32 = 130;
/// Number of colour steps in the bar.
const BAR_STEPS: usize = 128;

/// Image size for a heatmap figure.
pub(crate) fn heatmap_size(title: &str) -> (u32, u32) {
    let band = if title.is_empty() { 0 } else { TITLE_HEIGHT };
    (WIDTH, HEIGHT + band)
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
) -> Result<(), String> {
    let area = with_title(root, title)?;
    let area = if h.title.is_empty() {
        area
    } else {
        area.titled(&h.title, (FAMILY, 18)).map_err(txt)?
    };
    let (main, bar) = area.split_horizontally(WIDTH - BAR_WIDTH);

    let (xe, ye) = (cell_edges(&h.x), cell_edges(&h.y));
    let (x0, x1) = widen(finite_bounds(xe.iter().copied()));
    let (y0, y1) = widen(finite_bounds(ye.iter().copied()));
    let (z0, z1) = widen(finite_bounds(h.z.iter().flatten().copied()));

    let mut chart = ChartBuilder::on(&main)
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(txt)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&h.x_label)
        .y_desc(&h.y_label)
        .x_label_formatter(&|v| tick_label(*v, x1 - x0))
        .y_label_formatter(&|v| tick_label(*v, y1 - y0))
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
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

    let mut scale = ChartBuilder::on(&bar)
        .margin_top(10)
        .margin_bottom(10)
        .margin_left(8)
        .margin_right(4)
        .x_label_area_size(42)
        .set_label_area_size(LabelAreaPosition::Right, 60)
        .build_cartesian_2d(0.0..1.0, z0..z1)
        .map_err(txt)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&h.z_label)
        .y_label_formatter(&|v| tick_label(*v, z1 - z0))
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .draw()
        .map_err(txt)?;
    let step = (z1 - z0) / BAR_STEPS as f64;
    let bands = (0..BAR_STEPS).map(|k| {
        let lo = z0 + step * k as f64;
        let colour = viridis((k as f64 + 0.5) / BAR_STEPS as f64);
        Rectangle::new([(0.0, lo), (1.0, lo + step)], colour.filled())
    });
    scale.draw_series(bands).map_err(txt)?;
    Ok(())
}
