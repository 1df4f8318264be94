//! Errors of figure writing.
//!
//! Non-finite data values are *not* errors: they are skipped when drawing,
//! written as `NaN`/`inf`/`-inf` in CSV and as `null` in JSON.

use std::path::PathBuf;

/// Why a figure could not be written.
#[derive(thiserror::Error, Debug)]
pub enum PlotError {
    /// Creating the output directory or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The directory or file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// `plotters` reported an error while drawing or encoding an image.
    #[error("drawing {}: {message}", path.display())]
    Draw {
        /// The image file being produced.
        path: PathBuf,
        /// The `plotters` error, as text (its error types are generic over the backend).
        message: String,
    },
    /// The embedded font could not be registered with `plotters` (a build defect).
    #[error("embedded font rejected by plotters")]
    Font,
    /// The figure name is empty or is not a plain file stem (contains a path separator).
    #[error("figure name {name:?} is not a plain file stem")]
    BadName {
        /// The offending name.
        name: String,
    },
    /// There is nothing to draw: no panels, or a heatmap with an empty axis.
    #[error("figure {figure:?} has no data: {what}")]
    Empty {
        /// Figure name.
        figure: String,
        /// What is missing.
        what: &'static str,
    },
    /// A series has different numbers of `x` and `y` values.
    #[error("figure {figure:?}, series {series:?}: {x_len} x values but {y_len} y values")]
    LengthMismatch {
        /// Figure name.
        figure: String,
        /// Series label.
        series: String,
        /// `x.len()`.
        x_len: usize,
        /// `y.len()`.
        y_len: usize,
    },
    /// A heatmap's `z` is not `y.len()` rows of `x.len()` values.
    #[error("figure {figure:?}: heatmap z must be {rows} rows of {cols} values; {found}")]
    HeatmapShape {
        /// Figure name.
        figure: String,
        /// Expected rows, `y.len()`.
        rows: usize,
        /// Expected values per row, `x.len()`.
        cols: usize,
        /// What was found instead.
        found: String,
    },
    /// Serialising the figure to JSON failed.
    #[error("figure {figure:?}: JSON: {source}")]
    Json {
        /// Figure name.
        figure: String,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
}
