//! `walker atlas MODEL --param A=START:STOP:N --param B=START:STOP:M [--param C=START:STOP:L]
//! [--set NAME=VALUE]... [--out DIR] [--json] [--quiet] [--shard I/N]`: the period-1 cycle over
//! a 2-D or 3-D parameter grid (see [`walker_sim::grid::atlas`]).
//!
//! With `--out DIR` it writes DIR/MODEL_atlas_A_B[_C].{svg,png,csv,json} and the resumable points
//! file DIR/MODEL_atlas_A_B[_C].points.jsonl. With `--shard I/N` (or a Slurm array task's
//! environment) it computes only its share of the lines into
//! DIR/MODEL_atlas_A_B[_C].shard-I-of-N.jsonl, draws nothing and prints that path; `walker merge`
//! puts the shards together.

use super::grid_common::{
    axes, owner, run_report, shard_of, shard_points, shard_report, write_points, GridRunArgs,
};
use super::interrupt::Keeping;
use super::progress::Bar;
use super::simulate::compiled;
use super::sweep::settings;
use super::{CliError, ModelArg, Models};
use std::path::{Path, PathBuf};
use walker_sim::grid::atlas::{self, AtlasSpec};
use walker_sim::grid::header::{shard_path, GridError, Header};
use walker_sim::model::Walker;
use walker_sim::sweep::{self, SweepPoint};

#[derive(clap::Args, Debug)]
pub struct AtlasArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// A grid axis NAME=START:STOP:N (two or three times; each line of the grid runs along the
    /// first), e.g. --param r=0.1:0.5:12 --param eta=0:0.4:12.
    #[arg(
        long = "param",
        value_name = "NAME=START:STOP:N",
        allow_hyphen_values = true
    )]
    pub param: Vec<String>,
    /// Fix another parameter, e.g. --set phi=0.2 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    #[command(flatten)]
    pub run: GridRunArgs,
}

impl From<GridError> for CliError {
    fn from(e: GridError) -> Self {
        match e {
            GridError::Usage(m) | GridError::Merge(m) => CliError::Usage(m),
            GridError::Io { path, message } => CliError::Io { path, message },
            GridError::NoResult(m) => CliError::NoResult(m),
        }
    }
}

/// A short account of a complete atlas.
fn summary(w: &dyn Walker, spec: &AtlasSpec, units: &[Vec<SweepPoint>]) -> String {
    let all: Vec<&SweepPoint> = units.iter().flatten().collect();
    // `NAME=VALUE UNIT`, the unit from the model's parameter information.
    let unit = |name: &str| super::unit_suffix(walker_sim::grid::param_unit(w, name));
    let dims: Vec<String> = spec
        .axes
        .iter()
        .map(|a| {
            format!(
                "{} {}..{}{} ({})",
                a.name,
                walker_sim::grid::short(a.grid.from),
                walker_sim::grid::short(a.grid.to),
                unit(&a.name),
                a.grid.points
            )
        })
        .collect();
    let mut s = format!(
        "{} atlas over {}: {} grid points\n",
        w.name(),
        dims.join(" x "),
        all.len()
    );
    let mut kinds: Vec<(String, usize)> = Vec::new();
    for p in &all {
        let k = atlas::point_kind(p);
        match kinds.iter_mut().find(|(n, _)| *n == k) {
            Some((_, c)) => *c += 1,
            None => kinds.push((k, 1)),
        }
    }
    kinds.sort();
    for (k, c) in &kinds {
        s.push_str(&format!("  {k}: {c}\n"));
    }
    let best = units
        .iter()
        .enumerate()
        .flat_map(|(u, l)| l.iter().map(move |p| (u, p)))
        .filter_map(|(u, p)| p.max_multiplier().map(|m| (m, u, p)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((m, u, p)) = best {
        let first = &spec.axes[0].name;
        let mut at = vec![format!(
            "{first}={}{}",
            walker_sim::grid::short(p.value),
            unit(first)
        )];
        at.extend(
            spec.curve(u)
                .settings
                .iter()
                .filter(|(n, _)| spec.axes.iter().any(|a| &a.name == n))
                .map(|(n, v)| format!("{n}={}{}", walker_sim::grid::short(*v), unit(n))),
        );
        s.push_str(&format!(
            "smallest largest |multiplier|: {m:.6} at {}\n",
            at.join(", ")
        ));
    }
    s
}

fn run_model(w: &dyn Walker, a: &AtlasArgs) -> Result<String, CliError> {
    // The grid's corners are checked with the settings, each as one change: a quantity such as
    // a mass may depend on set parameters and varied ones together (every point is checked
    // again when it is computed).
    super::simulate::parse_settings(&a.set)?;
    let set = settings(&a.set);
    let axes = axes(&a.param, "--param", (2, 3), &set)?;
    for corner in 0..1usize << axes.len() {
        let at: Vec<(&str, f64)> = axes
            .iter()
            .enumerate()
            .map(|(k, ax)| {
                let end = if corner >> k & 1 == 0 {
                    ax.grid.from
                } else {
                    ax.grid.to
                };
                (ax.name.as_str(), end)
            })
            .collect();
        super::simulate::params_with(w, &a.set, &at, "--param")?;
    }
    let spec = AtlasSpec::new(axes, set, &a.run.tol.options(w));
    let shard = shard_of(a.run.shard.as_deref(), a.run.out.as_deref())?;
    let name = spec.name(w.name());
    let opts = spec.sweep_options();
    if let (Some(sh), Some(dir)) = (shard, &a.run.out) {
        let path = shard_path(dir, &name, [sh.index, sh.count]);
        let header = Header {
            kind: "atlas".into(),
            model: w.name().into(),
            model_hash: format!("{:016x}", w.model_hash()),
            spec: serde_json::to_value(&spec).expect("JSON of a spec"),
            shard: [sh.index, sh.count],
        };
        header.prepare(&path)?;
        let curves: Vec<_> = sh
            .units(spec.units())
            .into_iter()
            .map(|u| spec.curve(u))
            .collect();
        let rs = sweep::run_curves(
            w,
            &curves,
            &opts,
            Some(&path),
            &Bar::points(a.run.quiet).keeping(Keeping::points(Some(&path))),
            "atlas shard",
        )?;
        let counts = rs
            .iter()
            .fold((0, 0), |(c, r), x| (c + x.computed, r + x.reused));
        return Ok(shard_report(&path, sh, curves.len(), counts, a.run.json));
    }
    let file = a.run.out.as_ref().map(|d| sweep::points_path(d, &name));
    let curves: Vec<_> = (0..spec.units()).map(|u| spec.curve(u)).collect();
    let rs = sweep::run_curves(
        w,
        &curves,
        &opts,
        file.as_deref(),
        &Bar::points(a.run.quiet).keeping(Keeping::points(file.as_deref())),
        "atlas",
    )?;
    let units: Vec<Vec<SweepPoint>> = rs.iter().map(|r| r.points.clone()).collect();
    let counts = rs
        .iter()
        .fold((0, 0), |(c, r), x| (c + x.computed, r + x.reused));
    let files = match &a.run.out {
        Some(d) => atlas::render(w, &spec, &units, d)?,
        None => Vec::new(),
    };
    Ok(run_report(
        atlas::data_json(w, &spec, &units),
        summary(w, &spec, &units),
        counts,
        &files,
        file.as_deref(),
        a.run.json,
    ))
}

pub fn run(models: Models, a: &AtlasArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}

/// Merges the atlas shard files `files` (checked, see [`walker_sim::grid::header::check_shards`])
/// into `out`: the unsharded run's figure, data files and a points file sorted by grid index.
pub(crate) fn merge(
    w: &dyn Walker,
    header: &Header,
    files: &[walker_sim::grid::header::ShardFile],
    out: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let spec: AtlasSpec = serde_json::from_value(header.spec.clone())
        .map_err(|e| CliError::Usage(format!("the shards' atlas spec is unreadable: {e}")))?;
    let ours = format!("{:?}", spec.sweep_options());
    if spec.options != ours {
        return Err(CliError::Usage(format!(
            "the shards were computed with sweep options {} but this walker's are {ours}: merge with the build that computed them",
            spec.options
        )));
    }
    let points = shard_points::<SweepPoint>(files);
    let owner = owner::<SweepPoint>(files, header.shard[1]);
    let units = atlas::collect(w, &spec, points, owner)?;
    let mut written = atlas::render(w, &spec, &units, out)?;
    let merged = sweep::points_path(out, &spec.name(w.name()));
    let all: Vec<SweepPoint> = units.into_iter().flatten().collect();
    write_points(&merged, &all)?;
    written.push(merged);
    Ok(written)
}
