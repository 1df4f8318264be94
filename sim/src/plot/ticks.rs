//! Tick label text and legend placement.

use plotters::chart::SeriesLabelPosition;
use std::ops::Range;

/// Tick label: rounded to 10 significant digits (so `0.30000000000000004`
/// reads `0.3`), zero when negligible against the axis span (no `-0.0`),
/// exponent notation for very large or small magnitudes.
pub(crate) fn tick_label(v: f64, span: f64) -> String {
    if v.abs() <= span.abs() * 1e-9 {
        return "0".to_owned();
    }
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    if r.abs() >= 1e6 || r.abs() < 1e-4 {
        format!("{r:e}")
    } else {
        format!("{r}")
    }
}

/// Corner for the legend with the fewest data points under it (upper right on ties).
pub(crate) fn legend_corner(
    points: impl Iterator<Item = (f64, f64)>,
    x: &Range<f64>,
    y: &Range<f64>,
) -> SeriesLabelPosition {
    // Fraction of each axis a legend box is assumed to cover.
    const COVER: f64 = 0.35;
    let frac = |v: f64, r: &Range<f64>| (v - r.start) / (r.end - r.start);
    let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
    for (px, py) in points {
        let (fx, fy) = (frac(px, x), frac(py, y));
        let (right, left) = (fx >= 1.0 - COVER, fx <= COVER);
        let (upper, lower) = (fy >= 1.0 - COVER, fy <= COVER);
        counts[0] += usize::from(upper && right);
        counts[1] += usize::from(upper && left);
        counts[2] += usize::from(lower && right);
        counts[3] += usize::from(lower && left);
    }
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ][best]
        .clone()
}
