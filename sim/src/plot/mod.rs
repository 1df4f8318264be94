//! Figures as SVG and PNG (drawn with `plotters`), each with its data as CSV and JSON.
//!
//! Text is rendered with a font compiled into the binary (see `font.rs`), so
//! no system font or font library is needed. Model names in any text (titles, axis
//! labels, legends) are shown with the paper's symbols, `theta1_dot` as θ₁' (see
//! [`display_name`] and [`symbols`]); the data files keep the text as given.
//!
//! PNGs are drawn at three times their size and reduced by a box filter, so lines and
//! markers are anti-aliased (see `supersample.rs`); SVGs are vector graphics. Legends sit
//! where they cover no data, outside the axes if need be (`legend.rs`); heatmaps can carry
//! contour lines at given levels ([`Heatmap::contours`]); [`Series::reference`] makes a
//! dashed reference line such as |multiplier| = 1.
//!
//! Non-finite values (a failed gait is `NaN`) are not errors: they are
//! skipped in the images (a line is broken there), and kept in the data
//! files, as `NaN`/`inf`/`-inf` in CSV and as `null` in JSON. Axis ranges
//! cover the finite data with a small margin; a panel without finite data
//! draws an empty, labelled frame.
//!
//! ```no_run
//! use walker_sim::plot::*;
//! let fig = Figure {
//!     name: "step".into(),
//!     title: "Step period".into(),
//!     chart: Chart::Panels(vec![Panel {
//!         title: "(a) period".into(),
//!         x_label: "slope".into(),
//!         y_label: "T".into(),
//!         series: vec![Series {
//!             label: "stable".into(),
//!             x: vec![0.0, 0.01],
//!             y: vec![1.0, f64::NAN],
//!             style: SeriesStyle::Points,
//!         }],
//!     }]),
//! };
//! let written = write_figure(&fig, std::path::Path::new("out")).unwrap();
//! assert_eq!(written.files.len(), 4);
//! ```

mod colour;
mod contour;
mod data;
mod draw;
mod error;
mod figure;
mod font;
mod grid_map;
mod heatmap;
mod label;
mod legend;
mod nan_json;
mod range;
mod supersample;
#[cfg(test)]
mod tests;
mod ticks;
mod wrap;
mod write;

pub use contour::{levels_of, nice_levels};
pub use error::PlotError;
pub use figure::{Chart, Figure, Heatmap, Panel, Series, SeriesStyle, Written};
pub use grid_map::{write_grid_map, GridMap, MapCell, MapPanel, MapScale};
pub use label::{axis_label, described_label, display_name, symbols};
pub use write::write_figure;
