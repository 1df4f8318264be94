//! `walker sweep MODEL --param NAME --from A --to B --steps N [--set NAME=VALUE]... [--out DIR]
//! [--json] [--quiet]`: period-1 cycles along one parameter by continuation; with `--out`, the
//! points file and the sweep's figure.

use super::interrupt::Keeping;
use super::progress::Bar;
use super::simulate::compiled;
use super::tolerance::ToleranceArgs;
use super::{CliError, ModelArg, Models};
use crate::reproduce::{self, DescriptorPanels};
use walker_sim::analysis::CycleOptions;
use walker_sim::model::{GaitDescriptor, SetError, Walker};
use walker_sim::plot::{axis_label, described_label, write_figure};
use walker_sim::sweep::{self, Curve, CurveResult, Grid, Period2, SweepError, SweepOptions};

#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// Parameter to sweep (any base parameter `--set` accepts, e.g. r).
    #[arg(long)]
    pub param: String,
    /// First grid value.
    #[arg(long, allow_hyphen_values = true, value_parser = walker_sim::number::finite)]
    pub from: f64,
    /// Last grid value (must be above --from).
    #[arg(long, allow_hyphen_values = true, value_parser = walker_sim::number::finite)]
    pub to: f64,
    /// Number of grid points, --from and --to included.
    #[arg(long)]
    pub steps: usize,
    /// Fix another parameter, e.g. --set eta=0.1 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Write DIR/MODEL_PARAM.points.jsonl (resumable: a rerun reuses the points in it) and the
    /// sweep's figure DIR/MODEL_PARAM.svg/.png/.csv/.json (step period, first descriptor,
    /// speed, largest |multiplier| with the |multiplier| = 1 line, smallest real multiplier with
    /// lines at -1 and 1; stable points filled, unstable hollow).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Print one JSON object: the points, and `period_doubling`, the grid intervals where the
    /// most negative real multiplier crosses -1 (`between`), each with the crossing `at`,
    /// located by bisection between them to the multipliers' accuracy (`located`; false: a
    /// cycle with a real multiplier between them was not found, and `at` interpolates).
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

impl From<SweepError> for CliError {
    fn from(e: SweepError) -> Self {
        match e {
            SweepError::Io { path, message } => CliError::Io { path, message },
            e => CliError::Usage(e.to_string()),
        }
    }
}

/// A rejected grid in the terms of `walker sweep`'s flags.
fn grid_flags(e: SweepError) -> CliError {
    CliError::Usage(match e {
        SweepError::EmptyRange { from, to } => format!("--from {from} must be below --to {to}"),
        SweepError::NoPoints => "--steps must be at least 1 (the number of grid points)".into(),
        SweepError::OnePoint { from, to } => format!(
            "--steps 1 is the one value --from {from}, so --to must be the same, not {to}: give --steps 2 or more for a range"
        ),
        SweepError::TooManyPoints(n) => format!(
            "--steps {n} is more grid points than a sweep takes (at most {})",
            sweep::MAX_POINTS
        ),
        e => return e.into(),
    })
}

/// Human-readable table of one curve of `w`; the descriptor column is the model's gait
/// descriptor (its first, named as its model file names it), `-` for a model without one; every
/// column head names its unit.
pub(crate) fn curve_table(r: &CurveResult, w: &dyn Walker) -> String {
    let gait = GaitDescriptor::of(w);
    let param = walker_sim::model::column(
        &r.curve.param,
        walker_sim::grid::param_unit(w, &r.curve.param),
    );
    let mut s = format!(
        "{}: {} from {} to {} ({} points; {} computed, {} reused from the points file)\n",
        r.curve.label,
        r.curve.param,
        walker_sim::model::exact(r.curve.grid.from),
        walker_sim::model::exact(r.curve.grid.to),
        r.curve.grid.points,
        r.computed,
        r.reused
    );
    if r.unreadable_lines > 0 {
        s.push_str(&format!(
            "{} unreadable line(s) of the points file skipped (damaged or cut short; their points were recomputed)\n",
            r.unreadable_lines
        ));
    }
    // The swept value: five decimals, or in exponent form (five decimals of the mantissa)
    // where the decimals would show no digit (a damping of 1e-7 N s/m is not 0.00000) or
    // would be a column of digits (a mass of 1e29 kg is not 99999999999999991433150857216).
    let value = |v: f64| {
        if v != 0.0 && !(1e-3..1e7).contains(&v.abs()) {
            format!("{v:.5e}")
        } else {
            super::unsigned_zero(format!("{v:.5}"))
        }
    };
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| super::unsigned_zero(format!("{x:.6}")));
    let head: [String; 9] = [
        param,
        "found".into(),
        "period[s]".into(),
        gait.map_or("descriptor".into(), |g| g.column()),
        "speed[m/s]".into(),
        "length[m]".into(),
        "max|mu|".into(),
        "min real mu".into(),
        "stable".into(),
    ];
    let rows: Vec<([String; 9], String)> = r
        .points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let mut extra = match (p.period2(), p.failure()) {
                (Some(Period2::Found(c2)), _) => format!(
                    "2-cycle {} (max|mu| {})",
                    if c2.stable { "stable" } else { "unstable" },
                    f(Some(c2.max_multiplier))
                ),
                (Some(Period2::NotFound { failure }), _) => format!("no 2-cycle: {failure}"),
                (None, Some(e)) => e.text.clone(),
                (None, None) => String::new(),
            };
            // A cycle not reached in one continuation step from the point before it.
            let method = p.cycle().map(|c| c.method);
            if let Some(m) =
                method.filter(|&m| k > 0 && m != walker_sim::sweep::Method::Continuation)
            {
                let via = format!("[{}]", m.as_str());
                extra = if extra.is_empty() {
                    via
                } else {
                    format!("{via} {extra}")
                };
            }
            let cells = [
                value(p.value),
                p.found().to_string(),
                f(p.step_period()),
                f(gait.and_then(|g| p.descriptor(g.name))),
                f(p.speed()),
                f(p.step_length()),
                f(p.max_multiplier()),
                f(p.min_real_multiplier()),
                p.stable().map_or("-".into(), |b| b.to_string()),
            ];
            (cells, extra)
        })
        .collect();
    // Each column as wide as its widest entry (at least its usual width), so a stiffness of
    // 20000.00000 N/m, a head like half_angle[rad] or a multiplier of -123.456789 keeps the
    // table aligned.
    let mut widths = [10, 6, 11, 11, 11, 11, 10, 11, 7];
    for cells in std::iter::once(&head).chain(rows.iter().map(|(c, _)| c)) {
        for (w, c) in widths.iter_mut().zip(cells) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String; 9], extra: &str| {
        let cols: Vec<String> = cells
            .iter()
            .zip(widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect();
        format!("{}  {extra}\n", cols.join(" "))
    };
    s.push_str(&line(&head, "period-2 / failure"));
    for (cells, extra) in &rows {
        s.push_str(&line(cells, extra));
    }
    s.push_str(
        "(max|mu|: the largest multiplier modulus; min real mu: the most negative real \
         multiplier, the one a flip takes through -1: a complex pair is left out, so a \
         structurally zero multiplier of the section can be the one shown; [bisection], \
         [search] and the like: a cycle not reached in one continuation step from the point \
         before it, which on a coarse grid may belong to another family of gaits: a finer \
         grid follows one)\n",
    );
    if r.doublings.is_empty() {
        s.push_str("no multiplier crosses -1 between found neighbours\n");
    }
    for d in &r.doublings {
        // A located crossing to 7 digits (the multipliers that decide it are good to 1e-9 to
        // 1e-8).
        let at = if d.located {
            format!("located at {}", super::significant(d.at, 7))
        } else {
            format!(
                "interpolated {}: not located, a cycle with a real multiplier between them was not found",
                value(d.at)
            )
        };
        s.push_str(&format!(
            "period doubling: a multiplier crosses -1 between {} = {} and {} ({at})\n",
            r.curve.param,
            walker_sim::grid::short(d.between[0]),
            walker_sim::grid::short(d.between[1]),
        ));
    }
    s
}

/// `--set NAME=VALUE` arguments (already checked by `params`) as (name, value) pairs.
pub(crate) fn settings(set: &[String]) -> Vec<(String, f64)> {
    set.iter()
        .filter_map(|s| s.split_once('='))
        .map(|(n, v)| {
            (
                n.trim().to_string(),
                v.trim().parse::<f64>().unwrap_or(f64::NAN),
            )
        })
        .collect()
}

fn run_model(w: &dyn Walker, a: &SweepArgs) -> Result<String, CliError> {
    let grid = Grid::new(a.from, a.to, a.steps).map_err(grid_flags)?;
    // Check the settings and the swept parameter the way --set does.
    let given = super::simulate::parse_settings(&a.set)?;
    super::grid_common::not_fixed(&a.param, "--param", &settings(&a.set))?;
    // Both ends of the grid, each with the settings as one change (a quantity may depend on a
    // set parameter and the swept one together): a range is an interval, so every point
    // between is in it too.
    for (flag, end) in [("--from", a.from), ("--to", a.to)] {
        let mut all = given.clone();
        all.push((a.param.as_str(), end));
        w.boxed().set_all(&all).map_err(|e| match e.parameter() {
            Some(n) if n == a.param && matches!(e, SetError::Unknown(_)) => {
                CliError::Usage(format!(
                    "--param {}: {e}; parameters of {}: {}",
                    a.param,
                    w.name(),
                    super::simulate::parameter_list(w)
                ))
            }
            Some(n) if n == a.param => {
                CliError::Usage(format!("{flag} {}: {e}", walker_sim::model::exact(end)))
            }
            Some(n) => super::simulate::set_error(w, "--set", n, &e),
            None => CliError::Usage(format!(
                "--set with {flag} {}: {e}",
                walker_sim::model::exact(end)
            )),
        })?;
    }
    let settings = settings(&a.set);
    let curve = Curve {
        label: if a.set.is_empty() {
            "defaults".into()
        } else {
            a.set.join(",")
        },
        param: a.param.clone(),
        grid,
        settings,
    };
    let opts = SweepOptions {
        cycle: CycleOptions {
            sim: a.tol.options(w),
            ..CycleOptions::default()
        },
        ..SweepOptions::default()
    };
    // Points computed at other tolerances are not reused: the curve key holds rtol, atol and
    // the integration method.
    let file = a
        .out
        .as_ref()
        .map(|d| sweep::points_path(d, &format!("{}_{}", w.name(), a.param)));
    let mut rs = sweep::run_curves(
        w,
        std::slice::from_ref(&curve),
        &opts,
        file.as_deref(),
        &Bar::points(a.quiet).keeping(Keeping::points(file.as_deref())),
        "sweep",
    )?;
    for r in &mut rs {
        r.doublings = sweep::locate_doublings(w, r, &opts);
    }
    let r = &rs[0];
    let figure_files = match &a.out {
        Some(dir) => write_sweep_figure(w, a, &rs, dir)?,
        None => Vec::new(),
    };
    if a.json {
        let out = serde_json::json!({
            "model": w.name(),
            "param": a.param,
            "grid": r.curve.grid,
            "points": r.points,
            "period_doubling": r.doublings,
            "computed": r.computed,
            "reused": r.reused,
            "points_file": file.as_ref().map(|p| p.display().to_string()),
            "figure_files": figure_files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        return Ok(serde_json::to_string_pretty(&out).expect("JSON") + "\n");
    }
    let mut s = curve_table(r, w);
    if let Some(f) = &file {
        s.push_str(&format!("points: {}\n", f.display()));
    }
    for f in &figure_files {
        s.push_str(&format!("wrote {}\n", f.display()));
    }
    Ok(s)
}

/// Writes the sweep's figure into `dir` as MODEL_PARAM.svg/.png/.csv/.json; returns the files.
fn write_sweep_figure(
    w: &dyn Walker,
    a: &SweepArgs,
    rs: &[CurveResult],
    dir: &std::path::Path,
) -> Result<Vec<std::path::PathBuf>, CliError> {
    let info = w.parameters().iter().find(|i| i.name == a.param);
    let x_label = described_label(
        &a.param,
        info.map_or("", |i| i.doc),
        info.map_or("", |i| i.unit),
    );
    let (d_name, d_unit, d_doc) = reproduce::first_descriptor(w).unwrap_or_default();
    let gait = GaitDescriptor::of(w);
    let d_label = axis_label(&d_name, &d_unit);
    let d_title = if d_doc.is_empty() {
        format!("descriptor {d_name}")
    } else {
        let doc = d_doc.trim().trim_end_matches('.');
        let mut c = doc.chars();
        match c.next() {
            Some(f) => f.to_lowercase().chain(c).collect(),
            None => String::new(),
        }
    };
    let settings = if a.set.is_empty() {
        "model file values".to_string()
    } else {
        a.set.join(", ")
    };
    let title = format!(
        "{}: period-1 cycles against {} ({settings}); filled = stable, hollow = unstable",
        w.name(),
        a.param
    );
    let panels = DescriptorPanels {
        x_label: &x_label,
        descriptor: gait.map_or("", |g| g.name),
        descriptor_label: &d_label,
        descriptor_title: &d_title,
        length: true,
        min_real: true,
    };
    let fig =
        reproduce::descriptor_figure(&format!("{}_{}", w.name(), a.param), &title, rs, &panels);
    let written = write_figure(&fig, dir)?;
    Ok(written.files)
}

pub fn run(models: Models, a: &SweepArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}
