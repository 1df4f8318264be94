//! `walker basin MODEL --vary NAME=START:STOP:N --vary NAME=START:STOP:M [--steps K]
//! [--set NAME=VALUE]... [--out DIR] [--json] [--quiet] [--shard I/N]`: which starts on a 2-D
//! slice of the Poincare section through the period-1 cycle reach it (see
//! [`walker_sim::grid::basin`]).
//!
//! The cycle is found as `walker cycle` finds it. Files, resuming and sharding are as for
//! `walker atlas`: DIR/MODEL_basin_X_Y.{svg,png,csv,json} and .points.jsonl, or with a shard
//! DIR/MODEL_basin_X_Y.shard-I-of-N.jsonl, merged by `walker merge`.

use super::grid_common::{
    axes, owner, run_report, shard_of, shard_points, shard_report, write_points, GridRunArgs,
};
use super::interrupt::Keeping;
use super::progress::Bar;
use super::simulate::{compiled, params};
use super::sweep::settings;
use super::{CliError, ModelArg, Models};
use crate::reproduce::coordinate_units;
use std::path::{Path, PathBuf};
use walker_sim::analysis::CycleOptions;
use walker_sim::grid::basin::{self, BasinPoint, BasinSpec, REACH};
use walker_sim::grid::header::{shard_path, Header, ShardFile};
use walker_sim::model::{State, Walker};
use walker_sim::sweep::{self, PointsFile};

#[derive(clap::Args, Debug)]
pub struct BasinArgs {
    /// The model: a name (e.g. compass_gait; looked up in $WALKER_MODELS if set, else in ./models/
    /// when the current folder has one, then in the models this binary was built from) or a model
    /// file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// A varied state component NAME=START:STOP:N in absolute post-impact values (twice: the
    /// horizontal, then the vertical axis), e.g. --vary theta1=-0.4:-0.1:20.
    #[arg(
        long = "vary",
        value_name = "NAME=START:STOP:N",
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,
    /// Steps each start may take to reach the cycle.
    #[arg(long, value_name = "K", default_value_t = 50)]
    pub steps: usize,
    /// Set a parameter, e.g. --set gamma=0.06 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    #[command(flatten)]
    pub run: GridRunArgs,
}

fn header(w: &dyn Walker, spec: &BasinSpec, shard: [usize; 2]) -> Header {
    Header {
        kind: "basin".into(),
        model: w.name().into(),
        model_hash: format!("{:016x}", w.model_hash()),
        spec: serde_json::to_value(spec).expect("JSON of a spec"),
        shard,
    }
}

fn summary(w: &dyn Walker, spec: &BasinSpec, points: &[BasinPoint]) -> String {
    let mut s = format!(
        "{} basin over {} x {} ({} starts, {} steps at most)\n",
        w.name(),
        spec.axes[0].name,
        spec.axes[1].name,
        points.len(),
        spec.steps
    );
    if let Some(x) = spec.fixed() {
        let units = crate::reproduce::state_units(w);
        let fp: Vec<String> = w
            .state_names()
            .iter()
            .zip(x.iter())
            .enumerate()
            .map(|(k, (n, v))| {
                let unit = units.get(k).map_or("", String::as_str);
                format!("{n} = {v:.9}{}", super::unit_suffix(unit))
            })
            .collect();
        s.push_str(&format!("fixed point: {}\n", fp.join(", ")));
    }
    for (k, c) in basin::counts(points) {
        s.push_str(&format!("  {k}: {c}\n"));
    }
    s
}

fn run_model(w: &dyn Walker, a: &BasinArgs) -> Result<String, CliError> {
    super::limits::steps_per_start(
        a.steps,
        super::limits::MAX_BASIN_STEPS,
        "a start not at the cycle after that many steps is classed `other`",
    )?;
    let p = params(w, &a.set)?;
    let set = settings(&a.set);
    let axes = axes(&a.vary, "--vary", (2, 2), &[])?;
    let shard = shard_of(a.run.shard.as_deref(), a.run.out.as_deref())?;
    let opts = a.run.tol.options(w);
    let copts = CycleOptions {
        sim: opts,
        ..CycleOptions::default()
    };
    let mut spec = BasinSpec {
        axes,
        steps: a.steps,
        settings: set,
        rtol: opts.rtol,
        atol: opts.atol,
        unilateral: opts.unilateral,
        reach: REACH,
        fixed_point: Vec::new(),
    };
    // The state names are checked before the cycle search (which may take a while).
    basin::check_components(w, &spec)?;
    let (c, _) = super::cycle::find(
        w,
        &*p,
        None,
        !a.set.is_empty(),
        &copts,
        &Bar::fraction(a.run.quiet),
    )?;
    spec.fixed_point = c.section.iter().map(|v| v.to_bits()).collect();
    let name = spec.name(w.name());
    // A cell that is no start: below the ground, or a pinned contact off the origin (the
    // simulator would move it onto the pin: not the state the cell is labelled with), or a
    // telescopic spoke's hub off its line, a joint past its stop, a leg or spoke stretched
    // (drift control would make up a trajectory from it).
    let invalid = |x: &State| super::start::class(&*p, x);
    let (units, file) = match (shard, &a.run.out) {
        (Some(sh), Some(dir)) => {
            let path = shard_path(dir, &name, [sh.index, sh.count]);
            header(w, &spec, [sh.index, sh.count]).prepare(&path)?;
            (sh.units(spec.units()), Some(path))
        }
        _ => (
            (0..spec.units()).collect(),
            a.run.out.as_ref().map(|d| sweep::points_path(d, &name)),
        ),
    };
    let store = file
        .as_deref()
        .map(PointsFile::<BasinPoint>::open)
        .transpose()?;
    let bar = Bar::points(a.run.quiet).keeping(Keeping::points(file.as_deref()));
    let (points, computed) = basin::run(&*p, &spec, &units, store.as_ref(), &invalid, &bar)?;
    // (An interrupt while the figure is written ends the run without a report.)
    drop(bar);
    let counts = (computed, points.len() - computed);
    if let (Some(sh), Some(path)) = (shard, &file) {
        return Ok(shard_report(path, sh, units.len(), counts, a.run.json));
    }
    let files = match &a.run.out {
        Some(d) => basin::render(w, &spec, &points, &coordinate_units(w), d)?,
        None => Vec::new(),
    };
    // An unstable cycle has no basin: every start ends elsewhere, and the map shows where.
    let (mut data, mut text) = (
        basin::data_json(w, &spec, &points),
        summary(w, &spec, &points),
    );
    let largest = sweep::max_mod(&c.multipliers);
    data["fixed_point_stable"] = serde_json::json!(c.stable);
    data["fixed_point_max_multiplier"] = serde_json::json!(largest);
    if !c.stable {
        text.push_str(&format!(
            "the fixed point is unstable (largest |multiplier| {largest:.4}): no start converges \
             to it, and each start's outcome says where it went instead\n"
        ));
    }
    Ok(run_report(
        data,
        text,
        counts,
        &files,
        file.as_deref(),
        a.run.json,
    ))
}

pub fn run(models: Models, a: &BasinArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}

/// Merges basin shard files (already checked) into `out`, as [`super::atlas::merge`] does.
pub(crate) fn merge(
    w: &dyn Walker,
    header: &Header,
    files: &[ShardFile],
    out: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let spec: BasinSpec = serde_json::from_value(header.spec.clone())
        .map_err(|e| CliError::Usage(format!("the shards' basin spec is unreadable: {e}")))?;
    basin::check_components(w, &spec)?;
    let points = shard_points::<BasinPoint>(files);
    let owner = owner::<BasinPoint>(files, header.shard[1]);
    let points = basin::collect(w, &spec, points, owner)?;
    let mut written = basin::render(w, &spec, &points, &coordinate_units(w), out)?;
    let merged = sweep::points_path(out, &spec.name(w.name()));
    write_points(&merged, &points)?;
    written.push(merged);
    Ok(written)
}
