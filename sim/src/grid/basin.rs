//! The basin of attraction of a period-1 cycle on a 2-D slice of the Poincare section.
//!
//! Two named components of the post-impact state vary over a grid (absolute values); the others
//! stay at the cycle's fixed point x*. Each start walks up to K steps ([`crate::batch::walk_until`])
//! and is classified: `reached` (|x_k - x*|_inf below [`BasinSpec::reach`] after k steps, k
//! recorded), a fall or other failure by its [`crate::hybrid::Outcome::kind`], `other` (still
//! walking after K steps but not at the cycle), or no valid start: `below_ground` (a contact
//! below the ground) or `no_start` (an angle more than a half turn from 0, a telescopic spoke's
//! hub off its line, a leg or spoke stretched past its rest length). A row of the
//! grid is a work unit (row j: the second component's j-th value); points are resumed singly.

use super::atlas::{failure_colour, kind_label, Axis};
use super::header::{io_error, GridError};
use crate::batch;
use crate::hybrid::Outcome;
use crate::model::{State, Walker};
use crate::plot::{write_grid_map, GridMap, MapCell, MapPanel};
use crate::progress::Progress;
use crate::sweep::{PointsFile, Record};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Everything that determines a basin's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BasinSpec {
    /// The two varied state components: the first along the horizontal axis, the second along the
    /// vertical (a row, the work unit, is one value of the second).
    pub axes: Vec<Axis>,
    /// Steps each start walks at most.
    pub steps: usize,
    /// Parameters fixed with `--set`.
    pub settings: Vec<(String, f64)>,
    /// Relative integrator tolerance.
    pub rtol: f64,
    /// Absolute integrator tolerance, in each state component's unit.
    pub atol: f64,
    /// Whether the ground only pushes ([`crate::hybrid::Options::unilateral`]). Written only
    /// when true, so a bilateral spec's JSON, key and header are those of runs from before it
    /// was recorded.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unilateral: bool,
    /// A start has reached the cycle when |x_k - x*|_inf is below this (state units).
    pub reach: f64,
    /// The cycle's fixed point x*, as f64 bit patterns (exact through JSON).
    pub fixed_point: Vec<u64>,
}

/// The tolerance of "reached the cycle", |x_k - x*|_inf (state units).
pub const REACH: f64 = 1e-6;

/// One start's class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BasinPoint {
    /// Key of the run ([`BasinSpec::key`]).
    pub key: String,
    /// Flat grid index: row * (points of the first axis) + column.
    pub index: usize,
    /// `reached`, `other`, `below_ground`, `no_start` or the outcome kind of a fall or failure.
    /// A line of a points or shard file with any other class is not read (it is recomputed), so
    /// an edited or foreign line cannot put an unknown class into the map.
    #[serde(deserialize_with = "known_class")]
    pub class: String,
    /// Steps walked (for `reached`: the steps it took to reach the cycle).
    pub steps: usize,
}

/// The classes a cell can have: the four of the basin and the outcome kinds of a walk.
fn is_class(c: &str) -> bool {
    ["reached", "other", "below_ground", "no_start"].contains(&c) || Outcome::KINDS.contains(&c)
}

fn known_class<'de, D: serde::Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    let c = String::deserialize(d)?;
    if is_class(&c) {
        Ok(c)
    } else {
        Err(serde::de::Error::custom(format!(
            "unknown basin class `{c}`"
        )))
    }
}

impl BasinPoint {
    /// Whether the point is a result of `spec` could give: at most its step budget walked,
    /// none by a start that is no start, `other` (walked on without reaching the cycle) only
    /// after the whole budget. A line edited by hand fails this and its start is walked again.
    fn fits(&self, spec: &BasinSpec) -> bool {
        match self.class.as_str() {
            "below_ground" | "no_start" => self.steps == 0,
            "other" => self.steps == spec.steps,
            // A walk to the end is `reached` or `other`, never its outcome's kind.
            "walking" => false,
            _ => self.steps <= spec.steps,
        }
    }
}

impl Record for BasinPoint {
    fn record_key(&self) -> (String, usize) {
        (self.key.clone(), self.index)
    }
}

impl BasinSpec {
    /// File stem: MODEL_basin_X_Y.
    pub fn name(&self, model: &str) -> String {
        format!("{model}_basin_{}_{}", self.axes[0].name, self.axes[1].name)
    }

    /// The fixed point.
    pub fn fixed(&self) -> Option<State> {
        let v: Vec<f64> = self
            .fixed_point
            .iter()
            .map(|b| f64::from_bits(*b))
            .collect();
        State::from_slice(&v)
    }

    /// Number of work units (rows).
    pub fn units(&self) -> usize {
        self.axes[1].grid.points
    }

    /// Identifies this run's points in a points file: the model and its hash, and the spec
    /// (FNV-1a of its JSON, so a line stays short).
    pub fn key(&self, w: &dyn Walker) -> String {
        let text = serde_json::to_string(self).expect("JSON of a spec");
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        // `starts2`: since a start with an angle more than a half turn from 0 is `no_start`;
        // the cells of a file from before were classed otherwise and are computed again.
        format!("{}#{:016x}|{h:016x}|starts2", w.name(), w.model_hash())
    }

    /// The spec as `walker basin` builds it: two distinct axes, at most
    /// [`super::MAX_GRID_POINTS`] starts in all (see [`super::check_axes`]).
    pub fn check(&self) -> Result<usize, GridError> {
        super::check_axes(&self.axes, 2, 2)
    }

    /// Indices of the varied components in the state.
    pub fn components(&self, w: &dyn Walker) -> Result<[usize; 2], GridError> {
        self.check()?;
        let find = |n: &str| {
            w.state_names().iter().position(|s| *s == n).ok_or_else(|| {
                GridError::Usage(format!(
                    "`{n}` is not a state component of {}; its state is {}",
                    w.name(),
                    w.state_names().join(", ")
                ))
            })
        };
        Ok([find(&self.axes[0].name)?, find(&self.axes[1].name)?])
    }

    /// The start at grid index `index`.
    fn start(&self, at: [usize; 2], x: &State, index: usize) -> State {
        let n = self.axes[0].grid.points;
        let mut s = *x;
        s[at[0]] = self.axes[0].grid.values()[index % n];
        s[at[1]] = self.axes[1].grid.values()[index / n];
        s
    }
}

/// Checks that the varied components are state components of `w`.
pub fn check_components(w: &dyn Walker, spec: &BasinSpec) -> Result<(), GridError> {
    spec.components(w).map(|_| ())
}

/// Walks one start and classifies it.
fn classify(
    w: &dyn Walker,
    spec: &BasinSpec,
    x: &State,
    fixed: &State,
    invalid: &(dyn Fn(&State) -> Option<&'static str> + Sync),
) -> (String, usize) {
    if let Some(class) = invalid(x) {
        return (class.into(), 0);
    }
    let opts = crate::hybrid::Options::with_tolerances(spec.rtol, spec.atol, spec.unilateral);
    let near = |y: &State| {
        y.iter()
            .zip(fixed.iter())
            .all(|(a, b)| (a - b).abs() < spec.reach)
    };
    let (r, reached) = batch::walk_until(w, x, spec.steps, &opts, &mut || {}, near);
    match (reached, &r.outcome) {
        (true, _) => ("reached".into(), r.steps),
        (false, Outcome::Walking) => ("other".into(), r.steps),
        (false, o) => (o.kind().to_string(), r.steps),
    }
}

/// Computes (or reuses from `store`) the points of `units` (rows) in parallel, in grid order,
/// reporting them to `progress` as stage "basin".
/// `w` is the model with the settings applied; `invalid` gives the class of a start that is no
/// start: `below_ground` (a contact below the ground, or a pinned one off the origin) or
/// `no_start` (a loaded spoke's hub off its line, a leg or loaded spoke stretched).
pub fn run(
    w: &dyn Walker,
    spec: &BasinSpec,
    units: &[usize],
    store: Option<&PointsFile<BasinPoint>>,
    invalid: &(dyn Fn(&State) -> Option<&'static str> + Sync),
    progress: &dyn Progress,
) -> Result<(Vec<BasinPoint>, usize), GridError> {
    spec.check()?;
    let at = spec.components(w)?;
    let fixed = spec
        .fixed()
        .ok_or_else(|| GridError::Usage("the spec's fixed point is not a state".into()))?;
    let key = spec.key(w);
    let n = spec.axes[0].grid.points;
    let indices: Vec<usize> = units
        .iter()
        .flat_map(|j| (0..n).map(move |i| j * n + i))
        .collect();
    progress.start("basin", indices.len() as u64);
    let computed = std::sync::atomic::AtomicUsize::new(0);
    let points: Result<Vec<BasinPoint>, GridError> = indices
        .par_iter()
        .map(|&index| {
            let found = store
                .and_then(|s| s.lookup(&key, index))
                .filter(|p| p.fits(spec))
                .cloned();
            let p = match found {
                Some(p) => p,
                None => {
                    let x = spec.start(at, &fixed, index);
                    let (class, steps) = classify(w, spec, &x, &fixed, invalid);
                    let p = BasinPoint {
                        key: key.clone(),
                        index,
                        class,
                        steps,
                    };
                    if let Some(s) = store {
                        s.append(&p)?;
                        progress.kept(1);
                    }
                    computed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    p
                }
            };
            progress.advance(1);
            Ok(p)
        })
        .collect();
    progress.finish();
    Ok((points?, computed.into_inner()))
}

/// The complete grid's points from point lines, or an error naming the first incomplete row.
pub fn collect(
    w: &dyn Walker,
    spec: &BasinSpec,
    points: impl IntoIterator<Item = BasinPoint>,
    owner: impl Fn(usize) -> String,
) -> Result<Vec<BasinPoint>, GridError> {
    spec.check()?;
    let key = spec.key(w);
    let mut by_index: std::collections::HashMap<usize, BasinPoint> = Default::default();
    for p in points.into_iter().filter(|p| p.key == key && p.fits(spec)) {
        by_index.insert(p.index, p);
    }
    let n = spec.axes[0].grid.points;
    let mut out = Vec::new();
    for j in 0..spec.units() {
        let row: Vec<BasinPoint> = (0..n)
            .filter_map(|i| by_index.remove(&(j * n + i)))
            .collect();
        if row.len() != n {
            return Err(GridError::Merge(format!(
                "row {j} ({} = {}) has {} of its {n} starts: {} is incomplete (rerun it to finish)",
                spec.axes[1].name,
                spec.axes[1].grid.values()[j],
                row.len(),
                owner(j)
            )));
        }
        out.extend(row);
    }
    Ok(out)
}

/// Counts of each class, sorted by class.
pub fn counts(points: &[BasinPoint]) -> Vec<(String, usize)> {
    let mut v: Vec<(String, usize)> = Vec::new();
    for p in points {
        match v.iter_mut().find(|(k, _)| *k == p.class) {
            Some((_, c)) => *c += 1,
            None => v.push((p.class.clone(), 1)),
        }
    }
    v.sort();
    v
}

/// The data as one JSON object: axes, fixed point, step budget and, per start in grid order,
/// its values, class and steps.
pub fn data_json(w: &dyn Walker, spec: &BasinSpec, points: &[BasinPoint]) -> Value {
    let (xs, ys) = (spec.axes[0].grid.values(), spec.axes[1].grid.values());
    let n = xs.len();
    let fixed: serde_json::Map<String, Value> = spec
        .fixed()
        .map(|x| {
            w.state_names()
                .iter()
                .zip(x.iter())
                .map(|(k, v)| (k.to_string(), json!(v)))
                .collect()
        })
        .unwrap_or_default();
    let pts: Vec<Value> = points
        .iter()
        .map(|p| {
            let (i, j) = (p.index % n, p.index / n);
            json!({
                "index": [i, j],
                "values": {spec.axes[0].name.clone(): xs[i], spec.axes[1].name.clone(): ys[j]},
                "class": p.class,
                "steps": p.steps,
            })
        })
        .collect();
    let counts: serde_json::Map<String, Value> = counts(points)
        .into_iter()
        .map(|(k, c)| (k, json!(c)))
        .collect();
    json!({
        "model": w.name(),
        "axes": spec.axes,
        "max_steps": spec.steps,
        "reach": spec.reach,
        "settings": spec.settings,
        "rtol": spec.rtol,
        "atol": spec.atol,
        "unilateral": spec.unilateral,
        "fixed_point": fixed,
        "counts": counts,
        "points": pts,
    })
}

/// CSV: the two components, class and steps; one row per start in grid order.
pub fn data_csv(spec: &BasinSpec, points: &[BasinPoint]) -> String {
    let (xs, ys) = (spec.axes[0].grid.values(), spec.axes[1].grid.values());
    let n = xs.len();
    let mut s = format!("{},{},class,steps\n", spec.axes[0].name, spec.axes[1].name);
    for p in points {
        let (i, j) = (p.index % n, p.index / n);
        let _ = writeln!(s, "{:?},{:?},{},{}", xs[i], ys[j], p.class, p.steps);
    }
    s
}

/// The figure: one colour per class, the fixed point marked. `coordinate_units` are the units of
/// the generalized coordinates as the model file writes them (`rad`, `m`; the compiled model does
/// not carry them), for the axis labels; empty when unknown (the labels then name no unit).
pub fn figure(
    w: &dyn Walker,
    spec: &BasinSpec,
    points: &[BasinPoint],
    coordinate_units: &[String],
) -> GridMap {
    let (xs, ys) = (spec.axes[0].grid.values(), spec.axes[1].grid.values());
    let n = xs.len();
    let mut classes: Vec<String> = counts(points).into_iter().map(|(k, _)| k).collect();
    // The cycle's basin first in the legend.
    classes.sort_by_key(|k| (k != "reached", k.clone()));
    let mut cells = vec![vec![MapCell::Empty; n]; ys.len()];
    for p in points {
        let k = classes.iter().position(|c| *c == p.class).unwrap_or(0);
        cells[p.index / n][p.index % n] = MapCell::Category { k, outlined: false };
    }
    let label = |k: &str| {
        match k {
        "reached" => format!("reached the cycle (within {} steps)", spec.steps),
        "other" => format!("walking, not at the cycle after {} steps", spec.steps),
        "below_ground" => "no start (a contact below the ground)".into(),
        "no_start" => "no start (a spoke's hub off its line, a joint past its stop, or a leg or spoke stretched)".into(),
        k => kind_label(k),
    }
    };
    let colour = |k: &str| match k {
        "reached" => [44, 160, 44],
        "below_ground" => [235, 235, 235],
        "no_start" => [215, 215, 215],
        k => failure_colour(k),
    };
    let at = spec.components(w).ok();
    let mark = spec
        .fixed()
        .zip(at)
        .map(|(x, at)| (x[at[0]], x[at[1]], "the cycle's fixed point".to_string()));
    GridMap {
        name: spec.name(w.name()),
        title: format!(
            "{}: basin of the period-1 cycle, {} steps at most",
            w.name(),
            spec.steps
        ),
        x_label: state_label(w, coordinate_units, &spec.axes[0].name),
        y_label: state_label(w, coordinate_units, &spec.axes[1].name),
        x: xs,
        y: ys,
        scale: None,
        categories: classes.iter().map(|k| (label(k), colour(k))).collect(),
        outline_label: String::new(),
        mark,
        panels: vec![MapPanel {
            title: String::new(),
            cells,
        }],
    }
}

/// Writes DIR/NAME.{svg,png,csv,json} of the basin; the one render of unsharded and merged runs.
/// `coordinate_units` as for [`figure`].
pub fn render(
    w: &dyn Walker,
    spec: &BasinSpec,
    points: &[BasinPoint],
    coordinate_units: &[String],
    dir: &Path,
) -> Result<Vec<PathBuf>, GridError> {
    let mut files = write_grid_map(&figure(w, spec, points, coordinate_units), dir)?;
    let name = spec.name(w.name());
    let csv = dir.join(format!("{name}.csv"));
    std::fs::write(&csv, data_csv(spec, points)).map_err(io_error(&csv))?;
    let js = dir.join(format!("{name}.json"));
    let text = serde_json::to_string_pretty(&data_json(w, spec, points)).expect("JSON") + "\n";
    std::fs::write(&js, text).map_err(io_error(&js))?;
    files.extend([csv, js]);
    Ok(files)
}

/// `NAME after heel strike [unit]`, the unit of a state component from the coordinates' `units`
/// (a coordinate's, or per second for its rate `NAME_dot`); no unit when there is none.
fn state_label(w: &dyn Walker, units: &[String], name: &str) -> String {
    let (base, rate) = match name.strip_suffix("_dot") {
        Some(b) => (b, true),
        None => (name, false),
    };
    let unit = w
        .state_names()
        .iter()
        .position(|s| *s == base)
        .and_then(|i| units.get(i))
        .filter(|u| !u.is_empty())
        .map(|u| {
            if rate {
                format!(" [{u}/s]")
            } else {
                format!(" [{u}]")
            }
        });
    format!("{name} after heel strike{}", unit.unwrap_or_default())
}
