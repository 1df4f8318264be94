//! Tick label text.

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
