//! Axis ranges from finite data, with a margin.

use std::ops::Range;

/// Fraction of the data span added on each side.
const MARGIN: f64 = 0.05;

/// Smallest and largest finite value, if any.
pub(crate) fn finite_bounds<I: IntoIterator<Item = f64>>(values: I) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Largest magnitude an axis bound may have: keeps every span finite
/// (`plotters` loops forever on an infinite span). Data beyond it is clipped.
const LIMIT: f64 = f64::MAX / 4.0;

/// A non-degenerate range with a finite span: bounds widened when equal,
/// `0..1` when absent, clamped to `±LIMIT`.
pub(crate) fn widen(bounds: Option<(f64, f64)>) -> (f64, f64) {
    let (lo, hi) = match bounds {
        None => return (0.0, 1.0),
        Some((lo, hi)) => (lo.clamp(-LIMIT, LIMIT), hi.clamp(-LIMIT, LIMIT)),
    };
    if hi > lo {
        (lo, hi)
    } else {
        let half = if lo == 0.0 { 0.5 } else { 0.1 * lo.abs() };
        (lo - half, lo + half)
    }
}

/// Axis range covering the finite values, with a small margin.
pub(crate) fn axis_range<I: IntoIterator<Item = f64>>(values: I) -> Range<f64> {
    let (lo, hi) = widen(finite_bounds(values));
    let pad = MARGIN * (hi - lo);
    (lo - pad)..(hi + pad)
}
