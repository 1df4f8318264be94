//! A map over a 2-D grid whose cells are either a value (continuous colour) or a category
//! (a typed failure, a basin's outcome), one panel per value of a third axis.
//!
//! Grid commands need more than [`super::Heatmap`]: a failed cell is not a missing value but a
//! kind of failure with its own colour in a legend, a region (the stable cycles) is outlined, and
//! a point (a cycle's fixed point) is marked. The data files of a grid command are its own (a
//! deterministic table of its grid points); this draws the SVG and PNG only.

use super::colour::viridis;
use super::draw::{
    axes_style, title_band, txt, with_title, Scale, CAPTION_EM, TICK_EM, WIDTH, X_LABEL_AREA,
    Y_LABEL_AREA,
};
use super::font::{ensure_registered, FAMILY};
use super::heatmap::cell_edges;
use super::label::symbols;
use super::range::{finite_bounds, widen};
use super::ticks::tick_label;
use super::wrap::text_width;
use super::write::{write_images, Drawing};
use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One cell of a map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MapCell {
    /// A value on the map's colour scale (clipped to it); `outlined` cells are enclosed by a line.
    Value {
        /// The value, in the scale's unit.
        value: f64,
        /// Whether the cell belongs to the outlined region.
        outlined: bool,
    },
    /// Category `k` of [`GridMap::categories`]; `outlined` as for a value.
    Category {
        /// Index into the categories.
        k: usize,
        /// Whether the cell belongs to the outlined region.
        outlined: bool,
    },
    /// Nothing to draw.
    Empty,
}

/// The continuous colour scale of value cells.
#[derive(Clone, Debug, PartialEq)]
pub struct MapScale {
    /// Colour bar description.
    pub label: String,
    /// Lowest value of the scale (values below are drawn in its colour).
    pub lo: f64,
    /// Highest value of the scale (values above are drawn in its colour).
    pub hi: f64,
    /// A level marked on the colour bar with its text (e.g. |multiplier| = 1).
    pub reference: Option<(f64, String)>,
}

/// One panel: `cells[iy][ix]` over the map's `x` and `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct MapPanel {
    /// Caption above the panel.
    pub title: String,
    /// `y.len()` rows of `x.len()` cells.
    pub cells: Vec<Vec<MapCell>>,
}

/// A figure of one or more map panels sharing axes, scale and legend.
#[derive(Clone, Debug, PartialEq)]
pub struct GridMap {
    /// File stem: NAME.svg and NAME.png.
    pub name: String,
    /// Title above everything.
    pub title: String,
    /// Horizontal axis description.
    pub x_label: String,
    /// Vertical axis description.
    pub y_label: String,
    /// Cell centres along the horizontal axis (ascending).
    pub x: Vec<f64>,
    /// Cell centres along the vertical axis (ascending).
    pub y: Vec<f64>,
    /// Colour scale of value cells, if any.
    pub scale: Option<MapScale>,
    /// Legend text and colour (RGB) of each category.
    pub categories: Vec<(String, [u8; 3])>,
    /// Legend text of the outline, when any cell is outlined.
    pub outline_label: String,
    /// A marked point (x, y) and its legend text.
    pub mark: Option<(f64, f64, String)>,
    /// The panels, top to bottom.
    pub panels: Vec<MapPanel>,
}

/// Height of one panel.
const PANEL_HEIGHT: u32 = 560;
/// Width of the column with the colour bar and the legend.
const SIDE: u32 = 230;
/// Height of the colour bar's area (the legend is below it).
const BAR_HEIGHT: u32 = 380;
/// Width of the colour bar with its tick labels and description.
const BAR_COLUMN: u32 = 130;
/// Colour steps in the bar.
const BAR_STEPS: usize = 96;

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

fn size(m: &GridMap) -> (u32, u32) {
    let n = u32::try_from(m.panels.len().max(1)).unwrap_or(64).min(64);
    let width = WIDTH + side_width(m) - 130;
    (width, PANEL_HEIGHT * n + title_band(&m.title, width))
}

/// Width of the side column: [`SIDE`], or wider for the longest legend entry (its text starts
/// 42 px in, at the legend's font size).
fn side_width(m: &GridMap) -> u32 {
    let texts = m
        .categories
        .iter()
        .map(|(t, _)| t.as_str())
        .chain(std::iter::once(m.outline_label.as_str()))
        .chain(m.mark.iter().map(|(_, _, t)| t.as_str()))
        .chain(
            m.scale
                .iter()
                .filter_map(|s| s.reference.as_ref().map(|r| r.1.as_str())),
        );
    let widest = texts
        .map(|t| text_width(&symbols(t), TICK_EM))
        .fold(0.0, f64::max);
    SIDE.max((42.0 + widest + 12.0).ceil() as u32)
}

/// Whether cell (ix, iy) exists and is outlined.
fn outlined(cells: &[Vec<MapCell>], ix: isize, iy: isize) -> bool {
    if ix < 0 || iy < 0 {
        return false;
    }
    match cells.get(iy as usize).and_then(|r| r.get(ix as usize)) {
        Some(MapCell::Value { outlined, .. }) | Some(MapCell::Category { outlined, .. }) => {
            *outlined
        }
        _ => false,
    }
}

/// Segments of the outlined region's boundary: every cell edge between an outlined cell and one
/// that is not (or the grid's edge).
fn outline_segments(cells: &[Vec<MapCell>], xe: &[f64], ye: &[f64]) -> Vec<[(f64, f64); 2]> {
    let mut s = Vec::new();
    for (iy, row) in cells.iter().enumerate() {
        for ix in 0..row.len() {
            let (i, j) = (ix as isize, iy as isize);
            if !outlined(cells, i, j) {
                continue;
            }
            let (x0, x1, y0, y1) = (xe[ix], xe[ix + 1], ye[iy], ye[iy + 1]);
            if !outlined(cells, i - 1, j) {
                s.push([(x0, y0), (x0, y1)]);
            }
            if !outlined(cells, i + 1, j) {
                s.push([(x1, y0), (x1, y1)]);
            }
            if !outlined(cells, i, j - 1) {
                s.push([(x0, y0), (x1, y0)]);
            }
            if !outlined(cells, i, j + 1) {
                s.push([(x0, y1), (x1, y1)]);
            }
        }
    }
    s
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &GridMap,
    p: &MapPanel,
    k: Scale,
) -> Result<(), String> {
    let (xe, ye) = (cell_edges(&m.x), cell_edges(&m.y));
    let (x0, x1) = widen(finite_bounds(xe.iter().copied()));
    let (y0, y1) = widen(finite_bounds(ye.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(symbols(&p.title), (FAMILY, k.font(CAPTION_EM)))
        .margin(k.u(10))
        .x_label_area_size(k.u(X_LABEL_AREA))
        .y_label_area_size(k.u(Y_LABEL_AREA))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(txt)?;
    axes_style(
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(symbols(&m.x_label))
            .y_desc(symbols(&m.y_label))
            .x_label_formatter(&|v| tick_label(*v, x1 - x0))
            .y_label_formatter(&|v| tick_label(*v, y1 - y0)),
        k,
    )
    .draw()
    .map_err(txt)?;
    let colour = |c: &MapCell| -> Option<RGBColor> {
        match *c {
            MapCell::Value { value, .. } => {
                let s = m.scale.as_ref()?;
                value
                    .is_finite()
                    .then(|| viridis((value - s.lo) / (s.hi - s.lo)))
            }
            MapCell::Category { k, .. } => m.categories.get(k).map(|c| rgb(c.1)),
            MapCell::Empty => None,
        }
    };
    let cells = p.cells.iter().enumerate().flat_map(|(iy, row)| {
        let (xe, ye) = (&xe, &ye);
        row.iter().enumerate().filter_map(move |(ix, c)| {
            let (a, b) = (*xe.get(ix)?, *xe.get(ix + 1)?);
            let (lo, hi) = (*ye.get(iy)?, *ye.get(iy + 1)?);
            Some(Rectangle::new([(a, lo), (b, hi)], colour(c)?.filled()))
        })
    });
    chart.draw_series(cells).map_err(txt)?;
    // A cased line (white on black) shows on the dark and the light end of the colour map.
    let edges = outline_segments(&p.cells, &xe, &ye);
    for style in [BLACK.stroke_width(k.u(5)), WHITE.stroke_width(k.u(2))] {
        chart
            .draw_series(edges.iter().map(|s| PathElement::new(s.to_vec(), style)))
            .map_err(txt)?;
    }
    if let Some((x, y, _)) = &m.mark {
        chart
            .draw_series([
                Cross::new((*x, *y), k.i(9), BLACK.stroke_width(k.u(4))),
                Cross::new((*x, *y), k.i(8), WHITE.stroke_width(k.u(2))),
            ])
            .map_err(txt)?;
    }
    Ok(())
}

fn draw_side<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &GridMap,
    k: Scale,
) -> Result<(), String> {
    let legend_top = if let Some(s) = &m.scale {
        let (top, _) = area.split_vertically(k.u(BAR_HEIGHT));
        let (bar, _) = top.split_horizontally(k.u(BAR_COLUMN));
        let (lo, hi) = widen(Some((s.lo, s.hi)));
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(k.u(40))
            .margin_bottom(k.u(10))
            .margin_left(k.u(8))
            .margin_right(k.u(6))
            .set_label_area_size(LabelAreaPosition::Right, k.u(70))
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(txt)?;
        axes_style(
            scale
                .configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_desc(symbols(&s.label))
                .y_label_formatter(&|v| tick_label(*v, hi - lo)),
            k,
        )
        .draw()
        .map_err(txt)?;
        let step = (hi - lo) / BAR_STEPS as f64;
        scale
            .draw_series((0..BAR_STEPS).map(|k| {
                let v = lo + step * k as f64;
                let c = viridis((k as f64 + 0.5) / BAR_STEPS as f64);
                Rectangle::new([(0.0, v), (1.0, v + step)], c.filled())
            }))
            .map_err(txt)?;
        if let Some((r, _)) = &s.reference {
            scale
                .draw_series([PathElement::new(
                    vec![(0.0, *r), (1.0, *r)],
                    RED.stroke_width(k.u(3)),
                )])
                .map_err(txt)?;
        }
        k.i(BAR_HEIGHT as i32 + 10)
    } else {
        k.i(40)
    };
    let mut entries: Vec<(String, ShapeStyle, bool)> = Vec::new();
    if let Some((_, t)) = m.scale.as_ref().and_then(|s| s.reference.as_ref()) {
        entries.push((symbols(t), RED.stroke_width(k.u(3)), true));
    }
    let any_outline = m.panels.iter().any(|p| {
        p.cells.iter().flatten().any(|c| {
            matches!(
                c,
                MapCell::Value { outlined: true, .. } | MapCell::Category { outlined: true, .. }
            )
        })
    });
    if any_outline && !m.outline_label.is_empty() {
        entries.push((symbols(&m.outline_label), BLACK.stroke_width(k.u(5)), true));
    }
    for (t, c) in &m.categories {
        entries.push((symbols(t), rgb(*c).filled(), false));
    }
    let font = (FAMILY, k.font(TICK_EM)).into_font();
    for (i, (t, style, line)) in entries.iter().enumerate() {
        let y = legend_top + k.i(24) * i as i32;
        let stroke = [(k.i(10), y + k.i(8)), (k.i(34), y + k.i(8))];
        if *line {
            area.draw(&PathElement::new(stroke.to_vec(), *style))
                .map_err(txt)?;
            if style.stroke_width == k.u(5) {
                area.draw(&PathElement::new(
                    stroke.to_vec(),
                    WHITE.stroke_width(k.u(2)),
                ))
                .map_err(txt)?;
            }
        } else {
            let square = [(k.i(12), y), (k.i(32), y + k.i(16))];
            area.draw(&Rectangle::new(square, *style)).map_err(txt)?;
            area.draw(&Rectangle::new(square, BLACK.stroke_width(k.u(1))))
                .map_err(txt)?;
        }
        area.draw(&Text::new(t.clone(), (k.i(42), y), font.clone()))
            .map_err(txt)?;
    }
    if let Some((_, _, t)) = &m.mark {
        let y = legend_top + k.i(24) * entries.len() as i32;
        area.draw(&Cross::new(
            (k.i(22), y + k.i(8)),
            k.i(8),
            BLACK.stroke_width(k.u(3)),
        ))
        .map_err(txt)?;
        area.draw(&Text::new(symbols(t), (k.i(42), y), font.clone()))
            .map_err(txt)?;
    }
    Ok(())
}

impl Drawing for GridMap {
    fn size(&self) -> (u32, u32) {
        size(self)
    }
    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        k: Scale,
    ) -> Result<(), String> {
        let area = with_title(&root, &self.title, k)?;
        let (w, _) = area.dim_in_pixel();
        let (main, side) = area.split_horizontally(w.saturating_sub(k.u(side_width(self))));
        let n = self.panels.len().max(1);
        for (p, cell) in self.panels.iter().zip(main.split_evenly((n, 1))) {
            draw_panel(&cell, self, p, k)?;
        }
        draw_side(&side, self, k)?;
        root.present().map_err(txt)
    }
}

/// Writes DIR/NAME.svg and DIR/NAME.png (creating DIR) and returns their paths.
pub fn write_grid_map(m: &GridMap, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let bad = m.name.is_empty() || m.name.contains(['/', '\\']) || m.name.starts_with('.');
    let shape_ok = m
        .panels
        .iter()
        .all(|p| p.cells.len() == m.y.len() && p.cells.iter().all(|r| r.len() == m.x.len()));
    if bad {
        return Err(PlotError::BadName {
            name: m.name.clone(),
        });
    }
    if m.x.is_empty() || m.y.is_empty() || m.panels.is_empty() || !shape_ok {
        return Err(PlotError::Empty {
            figure: m.name.clone(),
            what: "a grid map needs panels of y.len() rows of x.len() cells",
        });
    }
    ensure_registered()?;
    crate::folder::create(dir).map_err(|source| PlotError::Io {
        path: dir.to_owned(),
        source,
    })?;
    let (svg, png) = (
        dir.join(format!("{}.svg", m.name)),
        dir.join(format!("{}.png", m.name)),
    );
    write_images(m, &svg, &png)?;
    Ok(vec![svg, png])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_outline_encloses_the_outlined_cells() {
        let v = |outlined| MapCell::Value {
            value: 0.0,
            outlined,
        };
        let edges = [0.0, 1.0, 2.0];
        // One outlined cell: its four sides.
        let one = vec![vec![v(true), v(false)], vec![v(false), MapCell::Empty]];
        assert_eq!(outline_segments(&one, &edges, &edges).len(), 4);
        // Two side by side: six outer sides, not the one between them.
        let two = vec![vec![v(true), v(true)], vec![v(false), v(false)]];
        let s = outline_segments(&two, &edges, &edges);
        assert_eq!(s.len(), 6);
        assert!(!s.contains(&[(1.0, 0.0), (1.0, 1.0)]));
    }
}
