//! Reproduction of the figures of F. Asano's crossed-frames walker paper (section IV) and a report
//! that checks each of its claims against what the generated model computes.
//!
//! Every figure is written with [`write_figure`] (SVG, PNG, CSV, JSON); each `figN` function returns
//! the Markdown section of the report for its figure. Nothing here tunes the model to the paper:
//! where the model disagrees, the report says so with numbers. Every function takes the
//! crossed-frames model (`models/crossed_frames.toml`, generated) as `cf: &dyn Walker` with its
//! model-file parameters; the `walker` tool finds it in its registry.

use std::fmt::Write as _;
use std::path::Path;
use walker_sim::analysis::{find_cycle, CycleOptions};
use walker_sim::hybrid::{self, Options};
use walker_sim::model::{State, Walker};
use walker_sim::plot::{
    write_figure, Chart, Figure, Heatmap, Panel, PlotError, Series, SeriesStyle,
};
use walker_sim::progress::Progress;
use walker_sim::sweep::{
    self, Curve, CurveResult, Grid, Period2, SweepError, SweepOptions, SweepPoint,
};

mod feasible;
mod verdict;
use verdict::direction;
pub use verdict::{markdown_table, plain_table, Agreement, Verdict};

/// Largest energy change within one stance phase that still counts as none, relative to the
/// walker's energy: the integrator's default relative tolerance (1e-10) allows errors of this
/// order over the thousands of steps of a stance phase. Stated in the verdicts that use it.
const ENERGY_TOL: f64 = 1e-7;

/// Why a reproduction step failed (a failed gait is a finding, not an error).
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// Writing a figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// A sweep was rejected (its grid, a parameter, its points file).
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// Writing the report or another output failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error's text.
        message: String,
    },
    /// The model lacks what a figure needs (a parameter, its `[cycle]` guess, a cycle there) or
    /// rejected a setting; the text says which.
    #[error("{0}")]
    Model(String),
}

/// Settings of a reproduction run.
#[derive(Clone, Copy)]
pub struct ReproduceOptions<'a> {
    /// Coarse grids and short runs (CI and tests).
    pub quick: bool,
    /// Where the sweeps report their progress (one stage per figure).
    pub progress: &'a dyn Progress,
}

/// The three eta values of Figs. 10 and 11 (the paper does not name them; 0.1 is mentioned in its
/// text and 0.2 is Fig. 7's).
pub const ETAS: [f64; 3] = [0.1, 0.2, 0.3];

fn fmt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

/// Trend of `y` against `x` over the finite pairs: "increasing", "decreasing" or a description.
pub fn trend(x: &[f64], y: &[Option<f64>]) -> String {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter_map(|(a, b)| b.filter(|v| v.is_finite()).map(|v| (*a, v)))
        .collect();
    if pts.len() < 2 {
        return "too few points".into();
    }
    let up = pts.windows(2).filter(|w| w[1].1 > w[0].1).count();
    let down = pts.windows(2).filter(|w| w[1].1 < w[0].1).count();
    let (f, l) = (pts[0], pts[pts.len() - 1]);
    let ends = format!("{:.4} at {:.3} -> {:.4} at {:.3}", f.1, f.0, l.1, l.0);
    if down == 0 {
        format!("monotonically increasing ({ends})")
    } else if up == 0 {
        format!("monotonically decreasing ({ends})")
    } else {
        let (imin, min) = pts
            .iter()
            .enumerate()
            .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map(|(i, p)| (i, *p))
            .unwrap_or((0, f));
        let (imax, max) = pts
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map(|(i, p)| (i, *p))
            .unwrap_or((0, f));
        let _ = (imin, imax);
        format!(
            "not monotonic ({up} rises, {down} falls; {ends}; min {:.4} at {:.3}, max {:.4} at {:.3})",
            min.1, min.0, max.1, max.0
        )
    }
}

/// The paper's gait descriptor: crossed_frames' first (eq. 7), the one these figures plot.
const ALPHA: &str = "alpha";

/// The paper's alpha \[rad\] of a sweep point, if found.
fn alpha(p: &SweepPoint) -> Option<f64> {
    p.descriptor(ALPHA)
}

fn split_stable(
    label: &str,
    pts: &[SweepPoint],
    f: impl Fn(&SweepPoint) -> Option<f64>,
) -> Vec<Series> {
    let x: Vec<f64> = pts.iter().map(|p| p.value).collect();
    let pick = |want: bool| -> Vec<f64> {
        pts.iter()
            .map(|p| {
                if p.stable() == Some(want) {
                    f(p).unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    vec![
        Series {
            label: format!("{label} stable"),
            x: x.clone(),
            y: pick(true),
            style: SeriesStyle::Points,
        },
        Series {
            label: format!("{label} unstable"),
            x,
            y: pick(false),
            style: SeriesStyle::HollowPoints,
        },
    ]
}

/// What a descriptor figure shows besides step period, descriptor, speed and the largest
/// multiplier modulus (always there, with its |multiplier| = 1 line).
#[derive(Clone, Copy, Debug)]
pub struct DescriptorPanels<'a> {
    /// Horizontal axis label (the swept quantity with its unit).
    pub x_label: &'a str,
    /// The gait descriptor's name (the model's first descriptor, e.g. `alpha`): the value shown.
    pub descriptor: &'a str,
    /// Vertical axis label of the first descriptor, e.g. `alpha [rad]`.
    pub descriptor_label: &'a str,
    /// Caption of the descriptor panel, e.g. `half inter-leg angle at impact`.
    pub descriptor_title: &'a str,
    /// A step length panel.
    pub length: bool,
    /// A smallest-real-multiplier panel with dashed lines at 1 and -1 (a flip crosses -1).
    pub min_real: bool,
}

/// A figure of sweep curves: step period, first descriptor, speed, (step length), largest
/// |multiplier| with its dashed |multiplier| = 1 line, (smallest real multiplier with lines at
/// -1 and 1); stable points filled, unstable ones hollow.
pub fn descriptor_figure(
    name: &str,
    title: &str,
    curves: &[CurveResult],
    d: &DescriptorPanels,
) -> Figure {
    type Getter<'g> = Box<dyn Fn(&SweepPoint) -> Option<f64> + 'g>;
    /// Caption, vertical axis label, the value shown, reference lines (label, height).
    type PanelSpec<'r> = (String, String, Getter<'r>, Vec<(&'r str, f64)>);
    let mut panels: Vec<PanelSpec> = vec![
        (
            "step period".into(),
            "step period T [s]".into(),
            Box::new(|p: &SweepPoint| p.step_period()),
            vec![],
        ),
        (
            d.descriptor_title.into(),
            d.descriptor_label.into(),
            Box::new(|p: &SweepPoint| p.descriptor(d.descriptor)),
            vec![],
        ),
        (
            "walking speed".into(),
            "speed [m/s]".into(),
            Box::new(|p: &SweepPoint| p.speed()),
            vec![],
        ),
    ];
    if d.length {
        panels.push((
            "step length".into(),
            "step length [m]".into(),
            Box::new(|p: &SweepPoint| p.step_length()),
            vec![],
        ));
    }
    panels.push((
        "largest |multiplier| (stable below the dashed line at 1)".into(),
        "max |multiplier|".into(),
        Box::new(|p: &SweepPoint| p.max_multiplier()),
        vec![("|multiplier| = 1", 1.0)],
    ));
    if d.min_real {
        panels.push((
            "smallest real part of a multiplier (a flip crosses -1)".into(),
            "min Re(multiplier)".into(),
            Box::new(|p: &SweepPoint| p.min_real_multiplier()),
            vec![("Re = -1", -1.0), ("Re = 1", 1.0)],
        ));
    }
    Figure {
        name: name.into(),
        title: title.into(),
        chart: Chart::Panels(
            panels
                .into_iter()
                .enumerate()
                .map(|(i, (t, y, f, refs))| {
                    let mut series: Vec<Series> = curves
                        .iter()
                        .flat_map(|c| split_stable(&c.curve.label, &c.points, &f))
                        // A series with nothing to draw (no stable point anywhere) would take a
                        // colour and a legend entry for nothing.
                        .filter(|s| s.y.iter().any(|v| v.is_finite()))
                        .collect();
                    let xs: Vec<f64> = curves
                        .iter()
                        .flat_map(|c| c.points.iter().map(|p| p.value))
                        .collect();
                    for (label, y) in refs {
                        series.push(Series::reference(label, y, &xs));
                    }
                    let letter = char::from(b'a' + i as u8);
                    Panel {
                        title: format!("({letter}) {t}"),
                        x_label: d.x_label.into(),
                        y_label: y,
                        series,
                    }
                })
                .collect(),
        ),
    }
}

fn curve_report(s: &mut String, c: &CurveResult, param: &str) {
    let x: Vec<f64> = c.points.iter().map(|p| p.value).collect();
    let found = c.points.iter().filter(|p| p.found()).count();
    let stable: Vec<f64> = c
        .points
        .iter()
        .filter(|p| p.stable() == Some(true))
        .map(|p| p.value)
        .collect();
    let _ = writeln!(
        s,
        "\n**{}** ({} points: {} cycles found, {} stable{}; {} computed, {} reused)",
        c.curve.label,
        c.points.len(),
        found,
        stable.len(),
        if stable.is_empty() {
            String::new()
        } else {
            format!(" at {param} = {stable:?}")
        },
        c.computed,
        c.reused
    );
    let col = |f: fn(&SweepPoint) -> Option<f64>| c.points.iter().map(f).collect::<Vec<_>>();
    let _ = writeln!(s, "- step period: {}", trend(&x, &col(|p| p.step_period())));
    let _ = writeln!(s, "- alpha: {}", trend(&x, &col(alpha)));
    let _ = writeln!(s, "- speed: {}", trend(&x, &col(|p| p.speed())));
    let _ = writeln!(s, "- step length: {}", trend(&x, &col(|p| p.step_length())));
    let _ = writeln!(
        s,
        "- max |multiplier|: {}",
        trend(&x, &col(|p| p.max_multiplier()))
    );
    if c.doublings.is_empty() {
        let _ = writeln!(
            s,
            "- no real multiplier crosses -1 between found neighbours"
        );
    }
    for d in &c.doublings {
        let at = if d.located {
            format!("located at {}", crate::cli::significant(d.at, 7))
        } else {
            format!("at about {:.4}", d.at)
        };
        let _ = writeln!(
            s,
            "- period doubling: a multiplier crosses -1 between {param} = {} and {} ({at})",
            d.between[0], d.between[1]
        );
    }
    let p2: Vec<String> = c
        .points
        .iter()
        .filter_map(|p| p.period2().and_then(Period2::cycle).map(|q| (p.value, q)))
        .map(|(v, q)| {
            format!(
                "{param} = {v:.3}: {} 2-cycle, max |mu| {}, alphas {:?}",
                if q.stable { "stable" } else { "unstable" },
                fmt(Some(q.max_multiplier)),
                q.alphas
            )
        })
        .collect();
    let tried = c.points.iter().filter(|p| p.period2().is_some()).count();
    let _ = writeln!(
        s,
        "- period-2 check at {tried} points with a multiplier <= -0.9: {}",
        if p2.is_empty() {
            "no distinct 2-cycle found".to_string()
        } else {
            p2.join("; ")
        }
    );
    for (p, f) in c.points.iter().filter_map(|p| Some((p, p.failure()?))) {
        let _ = writeln!(
            s,
            "- no cycle at {param} = {:.3}: {} ({})",
            p.value, f.text, f.kind
        );
    }
}

fn sweep_table(s: &mut String, c: &CurveResult, param: &str) {
    let _ = writeln!(
        s,
        "\n| {param} | T [s] | alpha [rad] | speed [m/s] | length [m] | max abs mu | min real mu | stable |\n|---|---|---|---|---|---|---|---|"
    );
    for p in &c.points {
        let _ = writeln!(
            s,
            "| {:.3} | {} | {} | {} | {} | {} | {} | {} |",
            p.value,
            fmt(p.step_period()),
            fmt(alpha(p)),
            fmt(p.speed()),
            fmt(p.step_length()),
            fmt(p.max_multiplier()),
            fmt(p.min_real_multiplier()),
            p.stable()
                .map_or_else(|| p.kind().to_string(), |b| b.to_string())
        );
    }
}

fn curves(param: &str, grid: Grid, fixed: (&str, f64)) -> Vec<Curve> {
    ETAS.iter()
        .map(|&e| Curve {
            label: format!("eta={e}"),
            param: param.into(),
            grid,
            settings: vec![("eta".into(), e), (fixed.0.into(), fixed.1)],
        })
        .collect()
}

/// One descriptor figure (Fig. 10 or 11): the sweep of `param` for the three eta with `fixed`
/// held, its figure, and its report section (header, per-curve trends and tables).
struct DescriptorSweep<'a> {
    name: &'a str,
    param: &'a str,
    grid: Grid,
    fixed: (&'a str, f64),
    title: &'a str,
    x_label: &'a str,
    header: &'a str,
    slope_axis: bool,
}

fn descriptor_sweep(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    d: &DescriptorSweep,
) -> Result<(String, Vec<sweep::CurveResult>), ReproduceError> {
    let cs = curves(d.param, d.grid, d.fixed);
    let mut rs = sweep::run_curves(
        cf,
        &cs,
        &SweepOptions::default(),
        Some(&sweep::points_path(out, d.name)),
        o.progress,
        d.name,
    )?;
    for r in &mut rs {
        r.doublings = sweep::locate_doublings(cf, r, &SweepOptions::default());
    }
    let panels = DescriptorPanels {
        x_label: d.x_label,
        descriptor: ALPHA,
        descriptor_label: "alpha [rad]",
        descriptor_title: "half inter-leg angle at impact",
        length: d.slope_axis,
        min_real: false,
    };
    let fig = descriptor_figure(d.name, d.title, &rs, &panels);
    write_figure(&fig, out)?;
    let mut s = String::from(d.header);
    for c in &rs {
        curve_report(&mut s, c, d.param);
    }
    for c in &rs {
        let _ = writeln!(s, "\n{}:", c.curve.label);
        sweep_table(&mut s, c, d.param);
    }
    Ok((s, rs))
}

/// Fig. 10: step period, alpha, speed against r for three eta, slope 0.3 rad.
pub fn fig10(cf: &dyn Walker, out: &Path, o: &ReproduceOptions) -> Result<String, ReproduceError> {
    fig10_judged(cf, out, o, &mut Vec::new())
}

/// [`fig10`], pushing its verdicts onto `v`.
fn fig10_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    v: &mut Vec<Verdict>,
) -> Result<String, ReproduceError> {
    let grid = if o.quick {
        Grid::new(0.2, 1.0, 3)?
    } else {
        Grid::new(0.05, 1.0, 20)?
    };
    let (mut s, rs) = descriptor_sweep(
        cf,
        out,
        o,
        &DescriptorSweep {
            name: "fig10",
            param: "r",
            grid,
            fixed: ("phi", 0.3),
            title: "Fig. 10: gait descriptors vs r, slope 0.30 rad, eta = 0.1, 0.2, 0.3 N m s/rad (the paper does not name its three eta values); filled = stable, hollow = unstable",
                        x_label: "mass radius r [m]",
            header: "## Fig. 10: gait descriptors against r (slope 0.30 rad)\n\nFiles: `fig10.svg`, `fig10.png`, `fig10.csv`, `fig10.json`; points `fig10.points.jsonl`. \
                     The paper's three eta values are not named; eta = 0.1, 0.2, 0.3 are used.\n",
            slope_axis: false,
        },
    )?;
    // Claim: eta = 0.1 has no stable gait for r >= 0.9.
    if let Some(c) = rs.iter().find(|c| c.curve.label == "eta=0.1") {
        let hi: Vec<&SweepPoint> = c.points.iter().filter(|p| p.value >= 0.9 - 1e-9).collect();
        let lo: Vec<&SweepPoint> = c.points.iter().filter(|p| p.value < 0.9 - 1e-9).collect();
        let _ = writeln!(
            s,
            "\nClaim \"eta = 0.10: no stable gait for r >= 0.90\": at r >= 0.9, {} of {} points have a cycle, {} stable; below 0.9, {} of {} stable.",
            hi.iter().filter(|p| p.found()).count(),
            hi.len(),
            hi.iter().filter(|p| p.stable() == Some(true)).count(),
            lo.iter().filter(|p| p.stable() == Some(true)).count(),
            lo.len()
        );
        let hi_stable = hi.iter().filter(|p| p.stable() == Some(true)).count();
        let lo_stable = lo.iter().filter(|p| p.stable() == Some(true)).count();
        v.push(Verdict::new(
            "fig10",
            "eta = 0.10: no stable gait for r >= 0.90, stable otherwise",
            format!(
                "stable at r >= 0.9: {hi_stable} of {}; below 0.9: {lo_stable} of {}",
                hi.len(),
                lo.len()
            ),
            if hi_stable == 0 && lo_stable == lo.len() {
                Agreement::Yes
            } else if hi_stable == 0 || lo_stable == lo.len() {
                Agreement::Partly
            } else {
                Agreement::No
            },
        ));
    }
    let trends: [TrendClaim; 3] = [
        (
            "step period increases monotonically with r",
            |p| p.step_period(),
            "monotonically increasing",
        ),
        ("alpha increases with r", alpha, "monotonically increasing"),
        (
            "speed decreases monotonically with r",
            |p| p.speed(),
            "monotonically decreasing",
        ),
    ];
    for (claim, f, want) in trends {
        v.push(trend_verdict("fig10", claim, &rs, f, want));
    }
    let flips: usize = rs.iter().map(|c| c.doublings.len()).sum();
    v.push(Verdict::new(
        "fig10",
        "period doubling as r -> 0",
        format!(
            "{flips} multiplier crossing(s) of -1 on the grid; smallest real multiplier at the smallest r: {}",
            rs.iter()
                .map(|c| format!(
                    "{} {}",
                    c.curve.label,
                    fmt(c.points.first().and_then(|p| p.min_real_multiplier()))
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Agreement::of(flips > 0),
    ));
    v.push(feasible::sweep_verdict("fig10", cf, &rs));
    Ok(s)
}

/// Fig. 11: the same against the slope at r = 0.3.
pub fn fig11(cf: &dyn Walker, out: &Path, o: &ReproduceOptions) -> Result<String, ReproduceError> {
    fig11_judged(cf, out, o, &mut Vec::new())
}

/// [`fig11`], pushing its verdicts onto `v`.
fn fig11_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    v: &mut Vec<Verdict>,
) -> Result<String, ReproduceError> {
    let grid = if o.quick {
        Grid::new(0.1, 0.5, 3)?
    } else {
        Grid::new(0.05, 0.5, 10)?
    };
    let (s, rs) = descriptor_sweep(
        cf,
        out,
        o,
        &DescriptorSweep {
            name: "fig11",
            param: "phi",
            grid,
            fixed: ("r", 0.3),
            title: "Fig. 11: gait descriptors vs slope, r = 0.30 m, eta = 0.1, 0.2, 0.3 N m s/rad (not named in the paper); filled = stable, hollow = unstable",
            x_label: "slope phi [rad]",
            header: "## Fig. 11: gait descriptors against the slope (r = 0.30 m)\n\nFiles: `fig11.svg`, `fig11.png`, `fig11.csv`, `fig11.json`; points `fig11.points.jsonl`.\n",
            slope_axis: true,
        },
    )?;
    let trends: [TrendClaim; 3] = [
        (
            "step period decreases with the slope",
            |p| p.step_period(),
            "monotonically decreasing",
        ),
        (
            "step length increases with the slope",
            |p| p.step_length(),
            "monotonically increasing",
        ),
        (
            "speed increases with the slope",
            |p| p.speed(),
            "monotonically increasing",
        ),
    ];
    for (claim, f, want) in trends {
        v.push(trend_verdict("fig11", claim, &rs, f, want));
    }
    let flips: usize = rs.iter().map(|c| c.doublings.len()).sum();
    let stable: usize = rs
        .iter()
        .map(|c| c.points.iter().filter(|p| p.stable() == Some(true)).count())
        .sum();
    let points: usize = rs.iter().map(|c| c.points.len()).sum();
    v.push(Verdict::new(
        "fig11",
        "no period doubling along the slope",
        format!(
            "{flips} multiplier crossing(s) of -1 on the grid; {stable} of {points} points stable"
        ),
        Agreement::of(flips == 0),
    ));
    v.push(feasible::sweep_verdict("fig11", cf, &rs));
    Ok(s)
}

/// The default period-1 cycle (eta 0.2, phi 0.3, r 0.3) from the model's guess.
pub fn default_cycle(cf: &dyn Walker) -> Result<walker_sim::analysis::CycleResult, ReproduceError> {
    let g = cf
        .guess()
        .and_then(State::from_slice)
        .ok_or_else(|| ReproduceError::Model("no [cycle] guess".into()))?;
    find_cycle(cf, &g, &CycleOptions::default())
        .map_err(|e| ReproduceError::Model(format!("default cycle: {e}")))
}

/// Fig. 9: eps over I (= m r^2, via r) and nu in [0, 1] at `alpha` (default: the default cycle's).
pub fn fig9(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    alpha: Option<f64>,
) -> Result<String, ReproduceError> {
    fig9_judged(cf, out, o, alpha, &mut Vec::new())
}

/// [`fig9`], pushing its verdicts onto `v`.
fn fig9_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    alpha: Option<f64>,
    v: &mut Vec<Verdict>,
) -> Result<String, ReproduceError> {
    let (alpha, nu_cycle, src) = match alpha {
        Some(a) => (a, None, "given on the command line".to_string()),
        None => {
            let c = default_cycle(cf)?;
            let sim = hybrid::simulate(cf, &c.section, 1, &Options::default(), false);
            let nu = sim.steps.first().map(|r| r.nu);
            (
                c.descriptors[0],
                nu,
                "of the default period-1 cycle (eta 0.2, phi 0.3, r 0.3)".to_string(),
            )
        }
    };
    let n = if o.quick { 11 } else { 51 };
    let m = cf
        .get("m")
        .ok_or_else(|| ReproduceError::Model("no parameter m".into()))?;
    let is: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
    let nus = is.clone();
    // The model must have a settable `r` and an energy-loss coefficient; then every point has one.
    with_params(cf, &[("r", 0.3)])?
        .energy_loss(&[alpha], 0.5)
        .ok_or_else(|| ReproduceError::Model("no energy-loss coefficient".into()))?;
    let eps_at = |i: f64, nu: f64| {
        let mut p = cf.boxed();
        let _ = p.set("r", (i / m).sqrt());
        p.energy_loss(&[alpha], nu).unwrap_or(f64::NAN)
    };
    let z: Vec<Vec<f64>> = nus
        .iter()
        .map(|&nu| is.iter().map(|&i| eps_at(i, nu)).collect())
        .collect();
    let fig = Figure {
        name: "fig9".into(),
        title: format!(
            "Fig. 9: energy-loss coefficient eps (eq. 20) vs I = m r^2 and nu, alpha = {alpha:.5} rad ({src}), m = 1 kg, l = 1 m"
        ),
        chart: Chart::Heatmap(Heatmap {
            title: String::new(),
            x_label: "I = m r^2 [kg m^2]".into(),
            y_label: "nu = theta2'/theta1' before impact".into(),
            z_label: "eps = K+/K-".into(),
            x: is.clone(),
            y: nus.clone(),
            contours: walker_sim::plot::levels_of(&z, 6),
            z,
        }),
    };
    write_figure(&fig, out)?;
    let c2 = (2.0 * alpha).cos().powi(2);
    let range = |i: f64| {
        let v: Vec<f64> = nus.iter().map(|&nu| eps_at(i, nu)).collect();
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let mut s = format!(
        "## Fig. 9: energy-loss coefficient over I and nu\n\nFiles: `fig9.svg`, `fig9.png`, `fig9.csv`, `fig9.json`. \
         alpha = {alpha:.6} rad ({src}); I = m r^2 with m = 1 kg (the paper gives no m), l = 1 m; grid {n} x {n} on [0, 1]^2.\n\n"
    );
    let (l0, h0) = range(0.0);
    let _ = writeln!(
        s,
        "- I = 0: eps ranges over [{l0:.6}, {h0:.6}] for nu in [0, 1]; cos^2(2 alpha) = {c2:.6} (claim: eps(I=0) = cos^2(2 alpha), independent of nu)."
    );
    for i in [0.09, 0.25, 0.5, 1.0] {
        let (l, h) = range(i);
        let _ = writeln!(
            s,
            "- I = {i}: eps over nu in [0, 1] spans [{l:.4}, {h:.4}] (width {:.4}); eps(nu=0) = {:.4}, eps(nu=1) = {:.4}",
            h - l,
            eps_at(i, 0.0),
            eps_at(i, 1.0)
        );
    }
    let at1: Vec<f64> = is.iter().map(|&i| eps_at(i, 1.0)).collect();
    let maxrow: Vec<f64> = is
        .iter()
        .map(|&i| nus.iter().map(|&nu| eps_at(i, nu)).fold(f64::MIN, f64::max))
        .collect();
    let argmax_is_nu1 = is
        .iter()
        .zip(at1.iter().zip(&maxrow))
        .filter(|(_, (a, m))| (**a - **m).abs() <= 1e-12)
        .count();
    let _ = writeln!(
        s,
        "- eps at nu = 1 is the largest over nu for {argmax_is_nu1} of {n} I values (claim: eps almost maximal around nu = 1 regardless of I)."
    );
    if let Some(nu) = nu_cycle {
        let _ = writeln!(
            s,
            "- The default cycle itself has nu = {nu:.4} just before impact (the paper argues 0 < nu < 1) and eps = {:.4} at I = 0.09.",
            eps_at(0.09, nu)
        );
    }
    let off = (l0 - c2).abs().max((h0 - c2).abs());
    v.push(Verdict::new(
        "fig9",
        "eps(I = 0) = cos^2(2 alpha), independent of nu",
        format!(
            "at alpha {alpha:.6}: eps over nu in [{l0:.6}, {h0:.6}], cos^2(2 alpha) = {c2:.6} (tolerance 1e-12)"
        ),
        Agreement::of(off <= 1e-12),
    ));
    v.push(Verdict::new(
        "fig9",
        "eps almost maximal near nu = 1 regardless of I",
        format!("eps(nu = 1) is the largest over nu for {argmax_is_nu1} of {n} I values"),
        Agreement::of(argmax_is_nu1 == n),
    ));
    let is_w = [0.0, 0.09, 0.25, 0.5, 1.0];
    let widths: Vec<f64> = is_w
        .iter()
        .map(|&i| {
            let (l, h) = range(i);
            h - l
        })
        .collect();
    v.push(Verdict::new(
        "fig9",
        "eps strongly affected by nu (SLR) when I is large",
        format!(
            "width of eps over nu in [0, 1]: {}",
            is_w.iter()
                .zip(&widths)
                .map(|(i, w)| format!("{w:.3} at I = {i}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Agreement::of(widths.windows(2).all(|w| w[1] > w[0])),
    ));
    Ok(s)
}

/// The model file of the same name as `w` where [`crate::cli::model_path`] finds it, if it can
/// be read and matches `w` (the compiled model does not carry its descriptors' docs; the file
/// does).
fn model_file(w: &dyn Walker) -> Option<walker_derive::model::Model> {
    let path = crate::cli::model_path(w.name()).ok()?;
    walker_derive::model::load(&path)
        .ok()
        .filter(|m| m.coordinates.len() == w.dof())
}

/// The unit of each generalized coordinate of `w`, as its model file writes it (`rad`, `m`):
/// the compiled model's ([`Walker::coordinate_units`]), else its model file's; empty when
/// neither has them (a model written by hand against the trait, without its file).
pub fn coordinate_units(w: &dyn Walker) -> Vec<String> {
    let compiled = w.coordinate_units();
    if compiled.len() == w.dof() {
        return compiled.iter().map(|u| u.to_string()).collect();
    }
    model_file(w)
        .map(|m| m.coordinates.into_iter().map(|c| c.unit).collect())
        .unwrap_or_default()
}

/// The unit of each state component of `w`: its coordinates' (see [`coordinate_units`]), then
/// theirs per second for the velocities; empty when the model file cannot be read.
pub fn state_units(w: &dyn Walker) -> Vec<String> {
    let q = coordinate_units(w);
    let rates = q.iter().map(|u| format!("{u}/s")).collect::<Vec<_>>();
    q.iter().cloned().chain(rates).collect()
}

/// The first descriptor of `w` as `(name, unit, doc)` from its model file (`alpha`, `rad`, `Half
/// inter-leg angle at impact (eq. 7).`); the name alone, with empty unit and doc, when the file
/// cannot be read; `None` for a model without descriptors.
pub fn first_descriptor(w: &dyn Walker) -> Option<(String, String, String)> {
    let name = w.descriptor_names().first()?.to_string();
    let from_file = model_file(w)
        .and_then(|m| m.descriptors.into_iter().find(|d| d.name == name))
        .map(|d| (d.name, d.unit, d.doc));
    Some(from_file.unwrap_or((name, String::new(), String::new())))
}

/// An axis label for several quantities: `theta1, theta2 [rad]` when they share one unit;
/// without a unit when the units differ or are unknown (each legend entry then names its own).
fn joint_label(names: &[String], units: &[String]) -> String {
    let joined = names.join(", ");
    match units.first() {
        Some(u) if !u.is_empty() && units.iter().all(|v| v == u) => format!("{joined} [{u}]"),
        _ => joined,
    }
}

/// A time-history figure of any model: (a) coordinates, (b) velocities, (c) total energy, against
/// time, from a recorded trajectory `(t [s], state, E [J])`. Axis labels name the coordinates
/// with their units from the model file (see [`coordinate_units`]).
pub fn history_figure(w: &dyn Walker, name: &str, title: &str, tr: &[(f64, State, f64)]) -> Figure {
    let t: Vec<f64> = tr.iter().map(|(t, _, _)| *t).collect();
    let col = |k: usize| tr.iter().map(|(_, x, _)| x[k]).collect::<Vec<_>>();
    let line = |label: &str, y: Vec<f64>| Series {
        label: label.into(),
        x: t.clone(),
        y,
        style: SeriesStyle::Line,
    };
    let names = w.state_names();
    let n = w.dof();
    let units = coordinate_units(w);
    let rates: Vec<String> = units.iter().map(|u| format!("{u}/s")).collect();
    let shared = |u: &[String]| u.first().is_some_and(|f| u.iter().all(|v| v == f));
    // With differing units, each legend entry carries its own.
    let entry = |k: usize, u: &[String]| match u.get(k % n.max(1)) {
        Some(unit) if !shared(u) => format!("{} [{unit}]", names[k]),
        _ => names[k].to_string(),
    };
    let coords: Vec<String> = (0..n).map(|k| names[k].to_string()).collect();
    let vels: Vec<String> = (n..2 * n).map(|k| names[k].to_string()).collect();
    Figure {
        name: name.into(),
        title: title.into(),
        chart: Chart::Panels(vec![
            Panel {
                title: "(a) coordinates".into(),
                x_label: "time t [s]".into(),
                y_label: joint_label(&coords, &units),
                series: (0..n).map(|k| line(&entry(k, &units), col(k))).collect(),
            },
            Panel {
                title: "(b) velocities".into(),
                x_label: "time t [s]".into(),
                y_label: joint_label(&vels, &rates),
                series: (n..2 * n)
                    .map(|k| line(&entry(k, &rates), col(k)))
                    .collect(),
            },
            Panel {
                title: "(c) total mechanical energy (potential from the current stance contact)"
                    .into(),
                x_label: "time t [s]".into(),
                y_label: "energy E [J]".into(),
                series: vec![line("E", tr.iter().map(|(_, _, e)| *e).collect())],
            },
        ]),
    }
}

/// `fig`'s panels with the phases of a run shaded under the curves, one band series per phase
/// (a model with one phase is left as it is). `steps`: the run's steps, each with its phase
/// spans from the step's start; the steps follow one another in time from 0.
pub fn shade_phases(fig: &mut Figure, w: &dyn Walker, steps: &[hybrid::StepRecord]) {
    let names = w.phase_names();
    if names.len() < 2 {
        return;
    }
    let mut bands: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (phase, start, end) in run_phases(steps) {
        bands[phase].extend([start, end]);
    }
    let shades: Vec<Series> = names
        .iter()
        .zip(bands)
        .map(|(n, x)| Series {
            label: format!("phase {n}"),
            y: vec![f64::NAN; x.len()],
            x,
            style: SeriesStyle::Shade,
        })
        .collect();
    if let Chart::Panels(panels) = &mut fig.chart {
        for panel in panels {
            panel.series.splice(0..0, shades.iter().cloned());
        }
    }
}

/// The phases of a run's steps in order, as (phase, start, end) in time from the run's start
/// \[s\]; the steps follow one another in time from 0.
fn run_phases(steps: &[hybrid::StepRecord]) -> Vec<(usize, f64, f64)> {
    let mut out = Vec::new();
    let mut t0 = 0.0;
    for r in steps {
        out.extend(r.phases.iter().map(|p| (p.phase, t0 + p.start, t0 + p.end)));
        t0 += r.step_period;
    }
    out
}

/// A panel of the springs' lengths over a run (`tr`: time \[s\], state, energy), each drawn
/// only while it acts in the phase of the point (a spring leg whose foot is up is left out, as is
/// the part of a step the run did not complete), and for a model with spring legs a panel of the
/// ground's normal force through each leg while it acts; nothing for a model without springs.
pub fn add_spring_lengths(
    fig: &mut Figure,
    w: &dyn Walker,
    tr: &[(f64, State, f64)],
    steps: &[hybrid::StepRecord],
) {
    let names = w.spring_names();
    let mut len = vec![f64::NAN; names.len()];
    add_spring_panel(
        fig,
        w,
        tr,
        steps,
        ["spring lengths while they act", "length L [m]"],
        &mut |phase, x, out| {
            w.spring_lengths(x, &mut len);
            for (k, o) in out.iter_mut().enumerate() {
                *o = if w.spring_acts(phase, k) {
                    len[k]
                } else {
                    f64::NAN
                };
            }
        },
        true,
    );
    // The legs' forces: a panel only where some spring is a leg.
    let mut forces = vec![[f64::NAN; 2]; names.len()];
    add_spring_panel(
        fig,
        w,
        tr,
        steps,
        [
            "ground's normal force through each leg while it acts",
            "normal force F_z [N]",
        ],
        &mut |phase, x, out| {
            w.leg_forces(phase, x, &mut forces);
            for (o, f) in out.iter_mut().zip(&forces) {
                *o = f[1];
            }
        },
        false,
    );
}

/// Per spring, the value drawn at a point of phase `phase` and state `x` into `out` (NaN: none).
type SpringValues<'a> = &'a mut dyn FnMut(usize, &[f64], &mut [f64]);

/// A panel with one line per spring of `value(phase, state, out)` (NaN: not drawn there) over a
/// run, the lines broken where the relabel hands a spring's role to another leg; `[title,
/// y_label]`. Without `always`, a panel with nothing drawn is left out (a model whose springs
/// are no legs has no leg forces).
fn add_spring_panel(
    fig: &mut Figure,
    w: &dyn Walker,
    tr: &[(f64, State, f64)],
    steps: &[hybrid::StepRecord],
    [title, y_label]: [&str; 2],
    value: SpringValues<'_>,
    always: bool,
) {
    let names = w.spring_names();
    let Chart::Panels(panels) = &mut fig.chart else {
        return;
    };
    if names.is_empty() {
        return;
    }
    let spans = run_phases(steps);
    // The phase at time t: at a reset's time, the one it ends (`after`: the one it starts).
    let phase_at = |t: f64, after: bool| {
        let mut has = spans.iter().filter(|(_, a, b)| (*a..=*b).contains(&t));
        let span = if after { has.next_back() } else { has.next() };
        span.map(|(p, _, _)| *p)
    };
    let mut lines = vec![Vec::with_capacity(tr.len()); names.len()];
    let mut t = Vec::with_capacity(tr.len());
    let mut at = vec![f64::NAN; names.len()];
    for (i, (ti, x, _)) in tr.iter().enumerate() {
        // A reset's pre- and post-reset states share their time; where the state jumps (the
        // relabel gives the springs' roles to other legs) the lines are broken.
        let after_reset = i > 0 && tr[i - 1].0 == *ti;
        if after_reset && tr[i - 1].1 != *x {
            t.push(f64::NAN);
            lines.iter_mut().for_each(|l| l.push(f64::NAN));
        }
        at.fill(f64::NAN);
        if let Some(phase) = phase_at(*ti, after_reset) {
            value(phase, x.as_ref(), &mut at);
        }
        t.push(*ti);
        for (l, v) in lines.iter_mut().zip(&at) {
            l.push(*v);
        }
    }
    if !always && !lines.iter().flatten().any(|v| v.is_finite()) {
        return;
    }
    panels.push(Panel {
        title: format!("({}) {title}", (b'a' + panels.len() as u8) as char),
        x_label: "time t [s]".into(),
        y_label: y_label.into(),
        series: names
            .iter()
            .zip(lines)
            .map(|(n, y)| Series {
                label: n.to_string(),
                x: t.clone(),
                y,
                style: SeriesStyle::Line,
            })
            .collect(),
    });
}

/// A time-history figure (theta1, theta2, rates, energy) and the run's report lines.
fn history(
    out: &Path,
    name: &str,
    title: &str,
    p: &dyn Walker,
    x0: &State,
    steps: usize,
) -> Result<(String, hybrid::Simulation, StanceEnergy), ReproduceError> {
    let sim = hybrid::simulate(p, x0, steps, &Options::default(), true);
    let tr = sim.trajectory.clone().unwrap_or_default();
    let fig = history_figure(p, name, title, &tr);
    write_figure(&fig, out)?;
    let mut s = String::new();
    let k = sim.steps.len();
    let _ = writeln!(
        s,
        "- {k} of {steps} steps completed; outcome: {}",
        sim.outcome
    );
    if k > 0 {
        let a: Vec<f64> = sim.steps.iter().map(|r| r.descriptors[0]).collect();
        let show: Vec<String> = a
            .iter()
            .enumerate()
            .filter(|(i, _)| *i < 4 || *i + 3 >= k)
            .map(|(i, v)| format!("{}:{v:.4}", i + 1))
            .collect();
        let _ = writeln!(s, "- alpha at impact by step: {}", show.join(", "));
        let e: Vec<String> = sim
            .steps
            .iter()
            .enumerate()
            .filter(|(i, _)| *i < 3 || *i + 2 >= k)
            .map(|(i, r)| {
                format!(
                    "{}:{:.4}->{:.4} (K lost {:.4})",
                    i + 1,
                    r.energy_before,
                    r.energy_after,
                    r.impact_loss
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "- energy K + P before->after impact by step [J], P from the stance contact (the old one before, the new one after: the datum moves down the slope with each step, so the totals can rise), and the kinetic energy the impact loses: {}",
            e.join(", ")
        );
        let last = &sim.steps[k - 1];
        let _ = writeln!(
            s,
            "- last step: period {:.4} s, length {:.4} m, speed {:.4} m/s, nu {:.4}, eps {:.4}",
            last.step_period, last.step_length, last.speed, last.nu, last.eps
        );
    }
    // Energy during stance phases: largest rise between consecutive samples of one stance.
    let mut max_rise = 0.0_f64;
    let mut max_span = 0.0_f64;
    let mut start_e = f64::NAN;
    for w in tr.windows(2) {
        if w[1].0 == w[0].0 {
            start_e = f64::NAN; // impact: a new stance phase
            continue;
        }
        if start_e.is_nan() {
            start_e = w[0].2;
        }
        max_rise = max_rise.max(w[1].2 - w[0].2);
        max_span = max_span.max((w[1].2 - start_e).abs());
    }
    let _ = writeln!(
        s,
        "- during stance phases: largest energy rise between samples {max_rise:.3e} J; largest change within one stance {max_span:.3e} J"
    );
    let scale = tr.first().map_or(f64::NAN, |t| t.2.abs());
    Ok((
        s,
        sim,
        StanceEnergy {
            max_rise,
            max_span,
            scale,
        },
    ))
}

/// Energy during the stance phases of a run [J].
#[derive(Clone, Copy, Debug)]
struct StanceEnergy {
    /// Largest rise between consecutive samples of one stance phase.
    max_rise: f64,
    /// Largest change from a stance phase's start within it.
    max_span: f64,
    /// The energy at the start of the run (the scale of [`ENERGY_TOL`]).
    scale: f64,
}

/// A trend claim: its text, the value it is about, the trend it states.
type TrendClaim = (&'static str, fn(&SweepPoint) -> Option<f64>, &'static str);

/// A verdict on a trend claim: every curve's trend of `f` against the swept parameter must be
/// `want` ("monotonically increasing" or "monotonically decreasing").
fn trend_verdict(
    figure: &str,
    claim: &str,
    rs: &[CurveResult],
    f: fn(&SweepPoint) -> Option<f64>,
    want: &str,
) -> Verdict {
    let dirs: Vec<(String, String)> = rs
        .iter()
        .map(|c| {
            let x: Vec<f64> = c.points.iter().map(|p| p.value).collect();
            let y: Vec<Option<f64>> = c.points.iter().map(f).collect();
            (c.curve.label.clone(), direction(&trend(&x, &y)).to_string())
        })
        .collect();
    let hits = dirs.iter().filter(|(_, d)| d == want).count();
    let agrees = if hits == dirs.len() && hits > 0 {
        Agreement::Yes
    } else if hits > 0 {
        Agreement::Partly
    } else {
        Agreement::No
    };
    let ours = dirs
        .iter()
        .map(|(l, d)| format!("{l}: {d}"))
        .collect::<Vec<_>>()
        .join("; ");
    Verdict::new(figure, claim, ours, agrees)
}

/// Fig. 6: eta = 0, r = 0.3, at the caption's slope 0.30 and the text's 0.50.
pub fn fig6(cf: &dyn Walker, out: &Path, o: &ReproduceOptions) -> Result<String, ReproduceError> {
    fig6_judged(cf, out, o, &mut Vec::new())
}

/// [`fig6`], pushing its verdicts onto `v`.
fn fig6_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    v: &mut Vec<Verdict>,
) -> Result<String, ReproduceError> {
    let (mut rate_dev, mut span, mut scale) = (0.0_f64, 0.0_f64, f64::INFINITY);
    let mut runs: Vec<(String, bool)> = Vec::new();
    let steps = if o.quick { 6 } else { 40 };
    let g = default_cycle(cf)?.section;
    let mut s = String::from(
        "## Fig. 6: no viscous friction (eta = 0), r = 0.30 m\n\nThe text says slope 0.50 rad, the caption 0.30 rad: both are run. The paper gives no initial condition; \
         the run starts from the post-impact state of the eta = 0.2 period-1 cycle.\n",
    );
    for (phi, name) in [(0.3, "fig6_phi030"), (0.5, "fig6_phi050")] {
        let p = with_params(cf, &[("eta", 0.0), ("phi", phi)])?;
        let (txt, sim, energy) = history(
            out,
            name,
            &format!("Fig. 6: eta = 0, r = 0.30 m, slope {phi:.2} rad, from the eta = 0.2 period-1 cycle (the paper gives no initial condition)"),
            &*p,
            &g,
            steps,
        )?;
        let _ = writeln!(
            s,
            "\n**slope {phi:.2} rad** (`{name}.svg`/`.png`/`.csv`/`.json`)\n"
        );
        s.push_str(&txt);
        // theta2_dot during the stance phases: the free swing frame keeps its rate when eta = 0.
        if let Some(tr) = &sim.trajectory {
            let mut dev = 0.0_f64;
            let mut w0 = f64::NAN;
            for w in tr.windows(2) {
                if w[1].0 == w[0].0 {
                    w0 = f64::NAN;
                    continue;
                }
                if w0.is_nan() {
                    w0 = w[0].1[3];
                }
                dev = dev.max((w[1].1[3] - w0).abs());
            }
            let _ = writeln!(
                s,
                "- theta2_dot changes by at most {dev:.3e} rad/s within a stance phase (the swing frame gets no torque)"
            );
            rate_dev = rate_dev.max(dev);
        }
        span = span.max(energy.max_span);
        scale = scale.min(energy.scale);
        let walked = format!("{} of {steps} steps", sim.steps.len());
        let start = sim.steps.last().map(|r| r.post).unwrap_or(g);
        match walker_sim::analysis::search_cycle(&*p, &start, &CycleOptions::default()) {
            Ok(c) => {
                let _ = writeln!(
                    s,
                    "- period-1 cycle at eta = 0: alpha {:.5}, period {:.4} s, speed {:.4} m/s, multipliers {}; {}",
                    c.descriptors[0],
                    c.step_period,
                    c.speed,
                    multipliers_text(&c.multipliers),
                    if c.stable { "stable" } else { "unstable" }
                );
                let what = if c.stable { "a stable" } else { "an unstable" };
                let converged = c.stable && sim.steps.len() == steps;
                runs.push((
                    format!("slope {phi:.2}: {walked}, {what} period-1 cycle"),
                    converged,
                ));
            }
            Err(e) => {
                let _ = writeln!(s, "- no period-1 cycle found at eta = 0: {e}");
                runs.push((
                    format!("slope {phi:.2}: {walked}, no period-1 cycle"),
                    false,
                ));
            }
        }
    }
    v.push(Verdict::new(
        "fig6",
        "eta = 0: the swing frame keeps its angle rate during stance",
        format!("theta2_dot changes by at most {rate_dev:.1e} rad/s within a stance (tolerance 1e-9 rad/s)"),
        Agreement::of(rate_dev <= 1e-9),
    ));
    v.push(Verdict::new(
        "fig6",
        "eta = 0: energy constant during stance",
        format!(
            "largest change within one stance {span:.1e} J of E = {scale:.1} J (tolerance {ENERGY_TOL:.0e} E)"
        ),
        Agreement::of(span <= ENERGY_TOL * scale),
    ));
    let good = runs.iter().filter(|r| r.1).count();
    v.push(Verdict::new(
        "fig6",
        "eta = 0: converges to a steady gait",
        runs.iter()
            .map(|r| r.0.as_str())
            .collect::<Vec<_>>()
            .join("; "),
        match good {
            0 => Agreement::No,
            g if g == runs.len() => Agreement::Yes,
            _ => Agreement::Partly,
        },
    ));
    Ok(s)
}

/// `cf` with the named parameters set.
fn with_params(cf: &dyn Walker, set: &[(&str, f64)]) -> Result<Box<dyn Walker>, ReproduceError> {
    let mut p = cf.boxed();
    p.set_all(set).map_err(|e| {
        ReproduceError::Model(match e.parameter() {
            Some(n) => format!("{n}: {e}"),
            None => e.to_string(),
        })
    })?;
    Ok(p)
}

/// Multipliers as `re+imi, ...` with four decimals.
fn multipliers_text(m: &[(f64, f64)]) -> String {
    m.iter()
        .map(|(a, b)| format!("{a:.4}{b:+.4}i"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Fig. 7: eta 0.2, phi 0.3, r 0.3 from the default cycle perturbed slightly.
pub fn fig7(cf: &dyn Walker, out: &Path, o: &ReproduceOptions) -> Result<String, ReproduceError> {
    fig7_judged(cf, out, o, &mut Vec::new())
}

/// [`fig7`], pushing its verdicts onto `v`.
fn fig7_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
    v: &mut Vec<Verdict>,
) -> Result<String, ReproduceError> {
    let steps = if o.quick { 8 } else { 40 };
    let c = default_cycle(cf)?;
    let mut x0 = c.section;
    x0[2] *= 1.001;
    x0[3] *= 1.001;
    let (txt, sim, energy) = history(
        out,
        "fig7",
        "Fig. 7: eta = 0.20, r = 0.30 m, slope 0.30 rad, from the period-1 cycle with both rates +0.1 % (the paper gives no initial condition)",
        cf,
        &x0,
        steps,
    )?;
    let mut s = format!(
        "## Fig. 7: eta = 0.20, r = 0.30 m, slope 0.30 rad\n\nFiles: `fig7.svg`, `fig7.png`, `fig7.csv`, `fig7.json`. The paper gives no initial condition: \
         the run starts at the period-1 fixed point (theta1 {:.5}, theta2 {:.5}, theta1_dot {:.5}, theta2_dot {:.5}) with both rates scaled by 1.001.\n\n\
         - period-1 cycle: alpha {:.5} rad, period {:.5} s, speed {:.5} m/s, multipliers {}; {}\n",
        c.section[0],
        c.section[1],
        c.section[2],
        c.section[3],
        c.descriptors[0],
        c.step_period,
        c.speed,
        multipliers_text(&c.multipliers),
        if c.stable { "stable" } else { "unstable" }
    );
    s.push_str(&txt);
    let dev: Vec<String> = sim
        .steps
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 4 == 0 || *i + 1 == sim.steps.len())
        .map(|(i, r)| {
            format!(
                "{}:{:.1e}",
                i + 1,
                (r.descriptors[0] - c.descriptors[0]).abs()
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "- |alpha - alpha*| by step: {} (growth by about |mu| = {:.3} per step if unstable)",
        dev.join(", "),
        c.multipliers[0].0.hypot(c.multipliers[0].1)
    );
    let largest = c
        .multipliers
        .iter()
        .map(|m| m.0.hypot(m.1))
        .fold(0.0, f64::max);
    v.push(Verdict::new(
        "fig7",
        "a stable limit cycle at eta 0.2, phi 0.3, r 0.3",
        format!(
            "period-1 cycle found (alpha {:.5} rad, T {:.5} s), largest |multiplier| {largest:.4}: {}; the run from it walks {} of {steps} steps",
            c.descriptors[0],
            c.step_period,
            if c.stable { "stable" } else { "unstable" },
            sim.steps.len()
        ),
        Agreement::of(c.stable),
    ));
    v.push(Verdict::new(
        "fig7",
        "energy decreases monotonically during stance",
        format!(
            "largest rise between samples of one stance {:.1e} J of E = {:.1} J (tolerance {ENERGY_TOL:.0e} E)",
            energy.max_rise, energy.scale
        ),
        Agreement::of(energy.max_rise <= ENERGY_TOL * energy.scale),
    ));
    v.push(feasible::cycle_verdict("fig7", cf, &c.section));
    Ok(s)
}

/// Writes every figure and `out/report.md`; returns the report.
pub fn reproduce(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
) -> Result<String, ReproduceError> {
    reproduce_judged(cf, out, o).map(|(report, _)| report)
}

/// [`reproduce`], returning the verdicts (also the report's first table) with the report.
pub fn reproduce_judged(
    cf: &dyn Walker,
    out: &Path,
    o: &ReproduceOptions,
) -> Result<(String, Vec<Verdict>), ReproduceError> {
    walker_sim::folder::create(out).map_err(|e| ReproduceError::Io {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    let mut times = Vec::new();
    let mut sections = Vec::new();
    let mut verdicts = Vec::new();
    type Job = fn(
        &dyn Walker,
        &Path,
        &ReproduceOptions,
        &mut Vec<Verdict>,
    ) -> Result<String, ReproduceError>;
    let jobs: [(&str, Job); 5] = [
        ("fig6", fig6_judged),
        ("fig7", fig7_judged),
        ("fig9", |cf, d, o, v| fig9_judged(cf, d, o, None, v)),
        ("fig10", fig10_judged),
        ("fig11", fig11_judged),
    ];
    for (name, f) in jobs {
        let t = std::time::Instant::now();
        sections.push(f(cf, out, o, &mut verdicts)?);
        times.push(format!("{name} {:.1} s", t.elapsed().as_secs_f64()));
    }
    let mut r = format!(
        "# Crossed-frames walker: reproduction report\n\nGenerated by `walker reproduce{}`. Model `models/crossed_frames.toml` \
         (m = 1 kg assumed, l = 1 m, g = 9.81). Wall times: {}.\n\n",
        if o.quick { " --quick" } else { "" },
        times.join(", ")
    );
    let _ = writeln!(
        r,
        "## Verdicts\n\nEach claim of the paper against this run's numbers (judged in code; the sections below give the detail).\n\n{}",
        markdown_table(&verdicts)
    );
    r.push_str(&sections.join("\n"));
    let path = out.join("report.md");
    std::fs::write(&path, &r).map_err(|e| ReproduceError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    Ok((r, verdicts))
}
