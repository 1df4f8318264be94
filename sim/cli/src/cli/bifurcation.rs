//! `walker bifurcation MODEL --param NAME=START:STOP:COUNT [--set NAME=VALUE].. [--transient K]
//! [--keep K] [--block B] [--out DIR] [--json] [--quiet] [--shard I/N] [--rtol R] [--atol A]`: the
//! brute-force bifurcation diagram beside the continued period-1, 2 and 4 branches, their flips
//! and folds located ([`walker_sim::analysis::bifurcation`] computes; this file parses, plots and
//! prints; [`super::bifurcation_shard`] stores, shards and merges).
//!
//! With `--out DIR` the diagram's values go to DIR/MODEL_PARAM.bifurcation.jsonl as they are
//! finished, one JSON line each with the run's key (model and its file's hash, parameter, grid,
//! settings, transient, keep, block, tolerances); a rerun with the same key reuses them. The
//! branches are recomputed each run (seconds). The figure is
//! DIR/MODEL_bifurcation_PARAM.svg/.png/.csv/.json. With `--shard I/N` (or a Slurm array task's
//! environment) only the shard's blocks are computed, into
//! DIR/MODEL_PARAM.bifurcation.shard-I-of-N.jsonl, and `walker merge` draws the figure.

use super::bifurcation_shard::{run_shard, run_whole, BifurcationSpec};
use super::grid_common::{shard_of, GridRunArgs};
use super::simulate::{compiled, params_with};
use super::{CliError, ModelArg, Models};
use std::path::{Path, PathBuf};
use walker_sim::analysis::bifurcation::{self, Bifurcation, BifurcationOptions};
use walker_sim::grid::atlas::Axis;
use walker_sim::model::Walker;
use walker_sim::plot::{write_figure, Chart, Figure, Panel, Series, SeriesStyle};

#[derive(clap::Args, Debug)]
pub struct BifurcationArgs {
    /// The model: a name (e.g. compass_gait; looked up in $WALKER_MODELS if set, else in ./models/
    /// when the current folder has one, then in the models this binary was built from) or a model
    /// file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// The parameter and its grid: NAME=START:STOP:COUNT, e.g. gamma=0.07:0.09:41 (COUNT values,
    /// START and STOP included, in the parameter's unit).
    #[arg(long, value_name = "NAME=START:STOP:COUNT", allow_hyphen_values = true)]
    pub param: String,
    /// Fix another parameter, e.g. --set eta=0.1 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Steps dropped at each value of the diagram before recording.
    #[arg(long, default_value_t = 100)]
    pub transient: usize,
    /// Heel strikes recorded at each value of the diagram after the transient.
    #[arg(long, default_value_t = 32)]
    pub keep: usize,
    /// Values per block of the diagram: each value starts from the previous one's end, except a
    /// block's first, which starts from the stable continued cycle there (the unit of `--shard`).
    #[arg(long, default_value_t = BifurcationOptions::default().block)]
    pub block: usize,
    #[command(flatten)]
    pub run: GridRunArgs,
}

fn unit(w: &dyn Walker, name: &str) -> &'static str {
    w.parameters()
        .iter()
        .find(|i| i.name == name)
        .map_or("", |i| i.unit)
}

/// A series of one branch: every step's descriptor against the parameter, the k curves
/// separated by NaN; `keep` selects the points drawn (with a neighbour kept, so the stable and
/// unstable parts join). `from`, the flip a doubled branch starts at, begins each curve.
fn branch_series(
    b: &bifurcation::BranchResult,
    from: Option<&bifurcation::Located>,
    label: String,
    keep: &dyn Fn(bool) -> bool,
) -> Series {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let pts = &b.points;
    for j in 0..b.period {
        if let (Some(f), Some(p)) = (from, pts.first()) {
            x.push(f.value);
            // Curve j continues the j-th strike of the flip's own cycle.
            let d = f.orbit.get(j % f.orbit.len().max(1)).copied();
            y.push(d.filter(|_| keep(p.stable)).unwrap_or(f64::NAN));
        }
        for (i, p) in pts.iter().enumerate() {
            let near = keep(p.stable) || (i > 0 && keep(pts[i - 1].stable));
            x.push(p.value);
            y.push(if near { p.descriptors[j] } else { f64::NAN });
        }
        x.push(f64::NAN);
        y.push(f64::NAN);
    }
    Series {
        label,
        x,
        y,
        style: SeriesStyle::Line,
    }
}

fn figure(w: &dyn Walker, name: &str, r: &Bifurcation) -> Figure {
    let mut series = Vec::new();
    let (mut dx, mut dy) = (Vec::new(), Vec::new());
    for p in &r.diagram {
        for d in &p.descriptors {
            dx.push(p.value);
            dy.push(*d);
        }
    }
    series.push(Series {
        label: "simulated (after the transient)".into(),
        x: dx,
        y: dy,
        style: SeriesStyle::Points,
    });
    for b in &r.branches {
        // A doubled branch starts at the first flip of the branch of half its period.
        let from = r
            .branches
            .iter()
            .find(|h| 2 * h.period == b.period)
            .and_then(|h| h.flips.first());
        let label = |what: &str| format!("period-{} {what}", b.period);
        series.push(branch_series(b, from, label("stable"), &|s| s));
        series.push(branch_series(b, from, label("unstable"), &|s| !s));
    }
    for (label, pick) in [("flips", true), ("folds", false)] {
        let pts: Vec<(f64, f64)> = r
            .branches
            .iter()
            .flat_map(|b| if pick { &b.flips } else { &b.folds })
            .map(|l| (l.value, l.descriptor))
            .collect();
        series.push(Series {
            label: label.into(),
            x: pts.iter().map(|p| p.0).collect(),
            y: pts.iter().map(|p| p.1).collect(),
            style: if pick {
                SeriesStyle::Rings
            } else {
                SeriesStyle::Squares
            },
        });
    }
    Figure {
        name: format!("{}_bifurcation_{name}", w.name()),
        title: format!("{}: bifurcation diagram in {name}", w.name()),
        chart: Chart::Panels(vec![Panel {
            title: String::new(),
            x_label: format!("{name} [{}]", unit(w, name)),
            y_label: {
                // The descriptor's unit from the model file, when it has one.
                let unit = crate::reproduce::first_descriptor(w)
                    .filter(|(n, u, _)| *n == r.descriptor && !u.is_empty())
                    .map_or(String::new(), |(_, u, _)| format!(" [{u}]"));
                format!("{} at heel strike{unit}", r.descriptor)
            },
            series,
        }]),
    }
}

fn located_json(l: &bifurcation::Located) -> serde_json::Value {
    serde_json::json!({
        "value": l.value,
        "multipliers": l.multipliers,
        "descriptor": l.descriptor,
    })
}

fn summary(name: &str, r: &Bifurcation, reused: usize) -> String {
    let mut s = String::new();
    for f in &r.start_failures {
        s.push_str(&format!(
            "no period-{} branch: {} ({})\n",
            f.period, f.text, f.kind
        ));
    }
    for b in &r.branches {
        s.push_str(&format!(
            "period-{} branch: {} points, {name} {:.6} ({}) to {:.6} ({})\n",
            b.period,
            b.points.len(),
            b.points.first().map_or(f64::NAN, |p| p.value),
            b.ends[0],
            b.points.last().map_or(f64::NAN, |p| p.value),
            b.ends[1]
        ));
        for (what, list) in [("flip", &b.flips), ("fold", &b.folds)] {
            for l in list {
                let m: Vec<String> = l
                    .multipliers
                    .iter()
                    .take(3)
                    .map(|m| format!("{:.5}{:+.5}i", m[0], m[1]))
                    .collect();
                s.push_str(&format!(
                    "  {what} at {name} = {:.9} ({} {:.6}; multipliers {})\n",
                    l.value,
                    r.descriptor,
                    l.descriptor,
                    m.join(", ")
                ));
            }
        }
        for f in &b.location_failures {
            s.push_str(&format!("  not located: {f}\n"));
        }
    }
    let falls = r
        .diagram
        .iter()
        .filter(|p| p.failure_kind.is_some())
        .count();
    s.push_str(&format!(
        "diagram: {} values ({} reused), {} without a walk to the end\n",
        r.diagram.len(),
        reused,
        falls
    ));
    if let Some(p) = r.diagram.iter().find(|p| p.distinct > 8) {
        s.push_str(&format!(
            "  first value with more than 8 distinct {} values (a spread): {name} = {}\n",
            r.descriptor,
            walker_sim::grid::short(p.value)
        ));
    }
    s
}

/// The figure of `r` into `dir` (an unsharded run and a merge both draw through here).
pub(crate) fn render(
    w: &dyn Walker,
    name: &str,
    r: &Bifurcation,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let files = write_figure(&figure(w, name, r), dir)?;
    Ok(files.files)
}

fn run_model(w: &dyn Walker, a: &BifurcationArgs) -> Result<String, CliError> {
    let Axis { name, grid } = Axis::parse(&a.param, "--param")?;
    if a.keep == 0 {
        return Err(CliError::Usage("--keep must be at least 1".into()));
    }
    // Checked as a sum that cannot wrap: the two together are the steps walked at each value.
    let walked = a.transient.saturating_add(a.keep);
    super::limits::at_most(
        "--transient + --keep",
        walked,
        super::limits::MAX_DIAGRAM_STEPS,
        "the steps walked at each value, the kept ones held in memory",
    )?;
    if a.block == 0 {
        return Err(CliError::Usage("--block must be at least 1".into()));
    }
    super::grid_common::not_fixed(&name, "--param", &super::sweep::settings(&a.set))?;
    // Both ends with the settings, each as one change (a quantity may depend on a set parameter
    // and the varied one together).
    for end in [grid.from, grid.to] {
        params_with(w, &a.set, &[(name.as_str(), end)], "--param")?;
    }
    // The model the diagram starts from (the merge of its shards builds the same).
    let (base, _) = super::simulate::grid_base(w, &a.set, &name, grid.from)?;
    let shard = shard_of(a.run.shard.as_deref(), a.run.out.as_deref())?;
    let spec = BifurcationSpec::new(
        w,
        name.clone(),
        grid,
        a.set.clone(),
        a.transient,
        a.keep,
        a.block,
        a.run.tol.options(w),
    );
    if let (Some(sh), Some(dir)) = (shard, &a.run.out) {
        return run_shard(w, &*base, &spec, sh, dir, a.run.quiet, a.run.json);
    }
    let (c, file) = run_whole(w, &*base, &spec, a.run.out.as_deref(), a.run.quiet)?;
    let (r, reused) = (c.result, c.reused);
    let written = match &a.run.out {
        Some(dir) => render(w, &name, &r, dir)?,
        None => Vec::new(),
    };
    if a.run.json {
        let by_period = |k: usize| r.branches.iter().find(|b| b.period == k);
        let flips_of = |k: usize| {
            by_period(k).map_or(Vec::new(), |b| b.flips.iter().map(located_json).collect())
        };
        let out = serde_json::json!({
            "model": w.name(),
            "param": name,
            "grid": grid,
            "block": a.block,
            "descriptor": r.descriptor,
            "flips": flips_of(1),
            "folds": by_period(1).map_or(Vec::new(), |b| b.folds.iter().map(located_json).collect()),
            "branch": by_period(1).map_or(Vec::new(), |b| b.points.iter().map(|p| serde_json::json!({
                "value": p.value,
                "descriptor": p.descriptors[0],
                "max_multiplier": p.max_multiplier,
                "stable": p.stable,
            })).collect()),
            "period2_flips": flips_of(2),
            "period4": flips_of(4),
            "branches": r.branches,
            "start_failures": r.start_failures,
            "diagram": r.diagram.iter().map(|p| serde_json::json!({
                "value": p.value,
                "descriptors": p.descriptors,
                "distinct": p.distinct,
                "failure_kind": p.failure_kind,
            })).collect::<Vec<_>>(),
            "reused": reused,
            "points_file": file.as_ref().map(|p| p.display().to_string()),
            "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        return Ok(serde_json::to_string_pretty(&out).expect("JSON") + "\n");
    }
    let mut s = summary(&name, &r, reused);
    if let Some(f) = &file {
        s.push_str(&format!("points: {}\n", f.display()));
    }
    for f in &written {
        s.push_str(&format!("wrote {}\n", f.display()));
    }
    Ok(s)
}

pub fn run(models: Models, a: &BifurcationArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}
