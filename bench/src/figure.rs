//! The growth figure: CPU time and output size against N on log-log axes, ours and SymPy's.
//!
//! The plot module draws linear axes, so the figure plots log10 of each quantity, and says so in
//! its axis labels: a power law N^b is a straight line of slope b.

use crate::chain::Family;
use crate::chains::{Results, Row};
use crate::report::{points, sympy_cpu, sympy_ops};
use walker_sim::plot::{write_figure, Chart, Figure, Panel, Series, SeriesStyle, Written};

fn series(label: &str, pts: &[(usize, f64)]) -> Option<Series> {
    (!pts.is_empty()).then(|| Series {
        label: label.into(),
        x: pts.iter().map(|(n, _)| (*n as f64).log10()).collect(),
        y: pts.iter().map(|(_, v)| v.log10()).collect(),
        style: SeriesStyle::Line,
    })
}

/// Writes `NAME.svg`, `.png`, `.csv` and `.json` into `dir`.
pub fn write(res: &Results, name: &str, dir: &std::path::Path) -> Result<Written, String> {
    let of = |f: Family| -> Vec<&Row> { res.rows.iter().filter(|r| r.family == f).collect() };
    let chains = of(Family::Chain);
    let impacts = of(Family::ImpactChain);
    let cpu = |r: &Row| r.cpu.seconds();
    let time = [
        series("ours, point-mass chain", &points(&chains, cpu)),
        series(
            "SymPy LagrangesMethod, point-mass chain",
            &points(&chains, sympy_cpu),
        ),
        series(
            "ours, chain with inertias and impact",
            &points(&impacts, cpu),
        ),
    ];
    let size = [
        series(
            "ours: ops in M, c, g",
            &points(&chains, |r| r.ops.map(|o| o as f64)),
        ),
        series("SymPy: ops in M, forcing", &points(&chains, sympy_ops)),
        series(
            "ours: bytes of the whole output",
            &points(&chains, |r| r.bytes.map(|b| b as f64)),
        ),
    ];
    let fig = Figure {
        name: name.into(),
        title: "Derivation cost against chain length N".into(),
        chart: Chart::Panels(vec![
            Panel {
                title: "(a) CPU time of the derivation".into(),
                x_label: "log10 N".into(),
                y_label: "log10 CPU time [s]".into(),
                series: time.into_iter().flatten().collect(),
            },
            Panel {
                title: "(b) output size, point-mass chains".into(),
                x_label: "log10 N".into(),
                y_label: "log10 size".into(),
                series: size.into_iter().flatten().collect(),
            },
        ]),
    };
    write_figure(&fig, dir).map_err(|e| e.to_string())
}
