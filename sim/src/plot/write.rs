//! [`write_figure`]: validation, then SVG, PNG, CSV and JSON files.

use super::draw::{draw_panels, panels_size, txt, Scale};
use super::heatmap::{draw_heatmap, heatmap_size};
use super::supersample::{downsample, K};
use super::{data, font, Chart, Figure, PlotError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};

/// Checks what would otherwise make a drawing meaningless or ambiguous.
fn validate(fig: &Figure) -> Result<(), PlotError> {
    let name = &fig.name;
    if name.is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
        return Err(PlotError::BadName { name: name.clone() });
    }
    let empty = |what| PlotError::Empty {
        figure: name.clone(),
        what,
    };
    match &fig.chart {
        Chart::Panels(panels) => {
            if panels.is_empty() {
                return Err(empty("no panels"));
            }
            for s in panels.iter().flat_map(|p| &p.series) {
                if s.x.len() != s.y.len() {
                    return Err(PlotError::LengthMismatch {
                        figure: name.clone(),
                        series: s.label.clone(),
                        x_len: s.x.len(),
                        y_len: s.y.len(),
                    });
                }
            }
        }
        Chart::Heatmap(h) => {
            if h.x.is_empty() || h.y.is_empty() {
                return Err(empty("heatmap with an empty x or y axis"));
            }
            let shape = |found| PlotError::HeatmapShape {
                figure: name.clone(),
                rows: h.y.len(),
                cols: h.x.len(),
                found,
            };
            if h.z.len() != h.y.len() {
                return Err(shape(format!("found {} rows", h.z.len())));
            }
            if let Some((i, row)) = h.z.iter().enumerate().find(|(_, r)| r.len() != h.x.len()) {
                return Err(shape(format!("row {i} has {} values", row.len())));
            }
        }
    }
    Ok(())
}

/// Image size of the figure.
fn size(fig: &Figure) -> (u32, u32) {
    match &fig.chart {
        Chart::Panels(p) => panels_size(&fig.title, p.len()),
        Chart::Heatmap(_) => heatmap_size(&fig.title),
    }
}

/// Something drawn the same way on the SVG backend (at scale 1) and on the PNG's oversampled
/// buffer (at scale [`K`]): a [`Figure`] or a grid map.
pub(crate) trait Drawing {
    /// Image size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws on any backend, every length multiplied by `k`, and presents it.
    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        k: Scale,
    ) -> Result<(), String>;
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        size(self)
    }
    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        k: Scale,
    ) -> Result<(), String> {
        match &self.chart {
            Chart::Panels(p) => draw_panels(&root, &self.title, p, k)?,
            Chart::Heatmap(h) => draw_heatmap(&root, &self.title, h, k)?,
        }
        root.present().map_err(txt)
    }
}

/// Writes the SVG (vector, scale 1) and the anti-aliased PNG (drawn at [`K`] times the size and
/// box-filtered, see `supersample.rs`) of a drawing.
pub(crate) fn write_images(d: &impl Drawing, svg: &Path, png: &Path) -> Result<(), PlotError> {
    let size = d.size();
    let mut text = String::new();
    d.render(
        SVGBackend::with_string(&mut text, size).into_drawing_area(),
        Scale(1),
    )
    .map_err(|message| PlotError::Draw {
        path: svg.to_owned(),
        message,
    })?;
    write_text(svg, &text)?;

    let png_error = |message: String| PlotError::Draw {
        path: png.to_owned(),
        message,
    };
    let (w, h) = size;
    let mut big = vec![0u8; (w * K) as usize * (h * K) as usize * 3];
    {
        let big_area = BitMapBackend::with_buffer(&mut big, (w * K, h * K)).into_drawing_area();
        d.render(big_area, Scale(K)).map_err(png_error)?;
    }
    let small = downsample(&big, size);
    let mut out = BitMapBackend::new(png, size);
    out.blit_bitmap((0, 0), size, &small)
        .and_then(|()| out.present())
        .map_err(|e| png_error(e.to_string()))
}

/// Writes `text` to `path`, reporting the path on failure.
fn write_text(path: &Path, text: &str) -> Result<(), PlotError> {
    fs::write(path, text).map_err(|source| PlotError::Io {
        path: path.to_owned(),
        source,
    })
}

/// Writes DIR/NAME.svg, DIR/NAME.png, DIR/NAME.csv, DIR/NAME.json. Creates DIR.
///
/// Non-finite values are skipped in the images and kept in the data files
/// (see [`crate::plot`]). Files are written in that order; on error, files
/// already written stay.
pub fn write_figure(fig: &Figure, dir: &Path) -> Result<Written, PlotError> {
    validate(fig)?;
    font::ensure_registered()?;
    crate::folder::create(dir).map_err(|source| PlotError::Io {
        path: dir.to_owned(),
        source,
    })?;
    let file = |ext: &str| -> PathBuf { dir.join(format!("{}.{ext}", fig.name)) };
    let (svg, png, csv, json) = (file("svg"), file("png"), file("csv"), file("json"));
    write_images(fig, &svg, &png)?;
    write_text(&csv, &data::csv(fig))?;
    write_text(&json, &data::json(fig)?)?;
    Ok(Written {
        files: vec![svg, png, csv, json],
    })
}
