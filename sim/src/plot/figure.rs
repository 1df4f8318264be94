//! The data types of a figure: what is drawn, independent of how.
//!
//! Everything here derives `Serialize`/`Deserialize`; the JSON written
//! beside each image is exactly this data. Non-finite numbers (a failed
//! gait is `NaN`) are written to JSON as `null` and read back as `NaN`.

use serde::{Deserialize, Serialize};

/// How one series is marked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SeriesStyle {
    /// A polyline through the finite points, broken where a point is not finite.
    Line,
    /// Filled circular markers (e.g. stable gaits).
    Points,
    /// Hollow circular markers (e.g. unstable gaits).
    HollowPoints,
    /// Large black rings drawn over the series before them: special points such as a
    /// bifurcation diagram's flips.
    Rings,
    /// Large black hollow squares, likewise (a bifurcation diagram's folds).
    Squares,
    /// A dashed grey line through the finite points: a reference such as |multiplier| = 1
    /// (see [`Series::reference`]).
    Dashed,
    /// Light bands over the panel's whole height from `x[2i]` to `x[2i + 1]` (`y` ignored),
    /// drawn under the other series: the time spans of a phase.
    Shade,
}

/// One data series: `y[i]` against `x[i]`. Both vectors must have the same length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae; non-finite entries are skipped when drawing.
    #[serde(with = "crate::plot::nan_json::vec")]
    pub x: Vec<f64>,
    /// Ordinates; non-finite entries are skipped when drawing.
    #[serde(with = "crate::plot::nan_json::vec")]
    pub y: Vec<f64>,
    /// Marker or line.
    pub style: SeriesStyle,
}

impl Series {
    /// A horizontal dashed reference line at `y` across the finite range of `x` (e.g. the
    /// |multiplier| = 1 line of a stability panel). With no finite `x`, it spans `0..1`.
    pub fn reference(label: &str, y: f64, x: &[f64]) -> Series {
        let finite = x.iter().copied().filter(|v| v.is_finite());
        let lo = finite.clone().fold(f64::INFINITY, f64::min);
        let hi = finite.fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
        Series {
            label: label.into(),
            x: vec![lo, hi],
            y: vec![y, y],
            style: SeriesStyle::Dashed,
        }
    }
}

/// One set of axes with any number of series (a paper's "(a)", "(b)", ...).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Caption above the axes.
    pub title: String,
    /// Horizontal axis description.
    pub x_label: String,
    /// Vertical axis description.
    pub y_label: String,
    /// The series; a panel with none draws an empty, labelled frame.
    pub series: Vec<Series>,
}

/// A scalar field on a rectangular grid, drawn as coloured cells with a colour bar.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Heatmap {
    /// Caption above the axes.
    pub title: String,
    /// Horizontal axis description.
    pub x_label: String,
    /// Vertical axis description.
    pub y_label: String,
    /// Colour bar description.
    pub z_label: String,
    /// Cell centres along the horizontal axis (ascending).
    #[serde(with = "crate::plot::nan_json::vec")]
    pub x: Vec<f64>,
    /// Cell centres along the vertical axis (ascending).
    #[serde(with = "crate::plot::nan_json::vec")]
    pub y: Vec<f64>,
    /// Values, `z[iy][ix]`: `y.len()` rows of `x.len()` values each.
    /// Non-finite values leave their cell blank.
    #[serde(with = "crate::plot::nan_json::grid")]
    pub z: Vec<Vec<f64>>,
    /// Levels of `z` at which contour lines are drawn over the cells (marching squares on the
    /// cell centres, each level labelled with its value at the colour bar); empty for none.
    /// For a stability map, `vec![1.0]` outlines the |multiplier| = 1 boundary.
    #[serde(default)]
    pub contours: Vec<f64>,
}

/// What a figure shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Chart {
    /// Panels stacked vertically, top to bottom.
    Panels(Vec<Panel>),
    /// A single heatmap.
    Heatmap(Heatmap),
}

/// A figure: file stem, overall title and content.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// File stem: files are written as `NAME.svg`, `NAME.png`, `NAME.csv`, `NAME.json`.
    pub name: String,
    /// Title drawn above everything (omitted when empty).
    pub title: String,
    /// The content.
    pub chart: Chart,
}

/// The files written by [`crate::plot::write_figure`], in the order svg, png, csv, json.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    /// Paths of the files written.
    pub files: Vec<std::path::PathBuf>,
}
