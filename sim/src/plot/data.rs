//! The figure's data as CSV and JSON text.
//!
//! CSV numbers use Rust's `{:?}` formatting of `f64` (shortest round-trip
//! form, exponent for very large or small values); non-finite values are
//! kept, written `NaN`, `inf` or `-inf`, which `str::parse::<f64>` reads back.
//! JSON is [`Figure`] serialised with `serde_json`; non-finite values are `null`.

use super::{Chart, Figure, PlotError};
use std::fmt::Write as _;

/// Quotes a CSV field when it holds a comma, quote or line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// CSV text: `panel,series,x,y` (one row per point, `panel` being the panel
/// title and `series` the series label) for panels; `x,y,z` (one row per
/// cell, rows of `z` in order) for a heatmap.
pub(crate) fn csv(fig: &Figure) -> String {
    let mut out = String::new();
    match &fig.chart {
        Chart::Panels(panels) => {
            out.push_str("panel,series,x,y\n");
            for p in panels {
                let panel = field(&p.title);
                for s in &p.series {
                    let series = field(&s.label);
                    for (x, y) in s.x.iter().zip(&s.y) {
                        let _ = writeln!(out, "{panel},{series},{x:?},{y:?}");
                    }
                }
            }
        }
        Chart::Heatmap(h) => {
            out.push_str("x,y,z\n");
            for (y, row) in h.y.iter().zip(&h.z) {
                for (x, z) in h.x.iter().zip(row) {
                    let _ = writeln!(out, "{x:?},{y:?},{z:?}");
                }
            }
        }
    }
    out
}

/// Pretty-printed JSON of the whole figure.
pub(crate) fn json(fig: &Figure) -> Result<String, PlotError> {
    serde_json::to_string_pretty(fig).map_err(|source| PlotError::Json {
        figure: fig.name.clone(),
        source,
    })
}
