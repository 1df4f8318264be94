//! The period-1 cycle over a 2-D or 3-D parameter grid.
//!
//! Each line of the grid along its first axis (the other axes fixed) is a sweep curve
//! ([`crate::sweep::Curve`]): its points are found by continuation from their grid neighbour
//! along the line, by bisection of the step, then by search ([`crate::sweep::run_curve`]). A line
//! is the atlas's work unit: lines are independent (so they run in parallel, and a shard owns
//! whole lines), and resuming one reuses the sweep's points file. Unit `u` is the line at index
//! `(u % M, u / M)` of the second and third axes (M points on the second).
//!
//! The data files are a function of the grid and the points alone (sorted by grid index, floats
//! in Rust's shortest round-trip form), so a merged sharded run writes them byte for byte as the
//! unsharded run does.

use super::header::{io_error, GridError};
use crate::analysis::CycleOptions;
use crate::model::Walker;
use crate::plot::{write_grid_map, GridMap, MapCell, MapPanel, MapScale};
use crate::sweep::{Curve, Grid, SweepError, SweepOptions, SweepPoint, MAX_POINTS};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One axis of a grid: a name (a parameter, or a state component for a basin) over a range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The parameter (or state component) name.
    pub name: String,
    /// Its grid.
    pub grid: Grid,
}

impl Axis {
    /// `NAME=START:STOP:N`, as `--param` and `--vary` take it.
    pub fn parse(s: &str, flag: &str) -> Result<Self, GridError> {
        let bad = |why: &str| {
            GridError::Usage(format!(
                "{flag} `{s}`: {why} (expected NAME=START:STOP:N, e.g. {flag} r=0.1:0.5:12)"
            ))
        };
        let too_many = |n: &str| {
            format!("N {n} is more grid points than a sweep takes (at most {MAX_POINTS})")
        };
        let (name, range) = s.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, n] = parts.as_slice() else {
            return Err(bad("the range is not START:STOP:N"));
        };
        let num = |t: &str| {
            crate::number::finite(t).map_err(|why| bad(&format!("START and STOP: {why}")))
        };
        let n: usize = n.trim().parse().map_err(|_| {
            bad(&match n.trim().parse::<f64>() {
                Ok(v) if v < 1.0 && v.fract() == 0.0 => format!(
                    "N = {} must be at least 1 (the number of grid points)",
                    n.trim()
                ),
                // Whole, but past what a count holds.
                Ok(v) if v.fract() == 0.0 && v > MAX_POINTS as f64 => too_many(n.trim()),
                _ => format!("N = `{}` must be a whole number of grid points", n.trim()),
            })
        })?;
        let grid = Grid::new(num(from)?, num(to)?, n).map_err(|e| {
            bad(&match e {
                SweepError::EmptyRange { from, to } => {
                    format!("START {from} must be below STOP {to}")
                }
                SweepError::NoPoints => "N must be at least 1 (the number of grid points)".into(),
                SweepError::TooManyPoints(n) => too_many(&n.to_string()),
                e => e.to_string(),
            })
        })?;
        let name = name.trim();
        if name.is_empty() {
            return Err(bad("no name before `=`"));
        }
        Ok(Self {
            name: name.to_string(),
            grid,
        })
    }
}

/// Everything that determines an atlas's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AtlasSpec {
    /// Two or three axes; the first is the one each line (work unit) runs along.
    pub axes: Vec<Axis>,
    /// Other parameters fixed with `--set`.
    pub settings: Vec<(String, f64)>,
    /// Relative integrator tolerance.
    pub rtol: f64,
    /// Absolute integrator tolerance, in each state component's unit.
    pub atol: f64,
    /// Whether the ground only pushes ([`crate::hybrid::Options::unilateral`]). Written only
    /// when true, so a bilateral spec's header is that of shards from before it was recorded
    /// (which ran bilateral), and they resume and merge with it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unilateral: bool,
    /// The sweep options in full (their Debug text): another build's defaults are another spec.
    pub options: String,
}

impl AtlasSpec {
    /// A spec from the axes, settings, integrator tolerances and ground contact of `sim` (its
    /// other options are not used: they default).
    pub fn new(
        axes: Vec<Axis>,
        settings: Vec<(String, f64)>,
        sim: &crate::hybrid::Options,
    ) -> Self {
        let mut s = Self {
            axes,
            settings,
            rtol: sim.rtol,
            atol: sim.atol,
            unilateral: sim.unilateral,
            options: String::new(),
        };
        s.options = format!("{:?}", s.sweep_options());
        s
    }

    /// The spec as `walker atlas` builds it: two or three distinct axes, at most
    /// [`super::MAX_GRID_POINTS`] points in all (see [`super::check_axes`]).
    pub fn check(&self) -> Result<usize, GridError> {
        super::check_axes(&self.axes, 2, 3)
    }

    /// The sweep options of every line.
    pub fn sweep_options(&self) -> SweepOptions {
        let base = CycleOptions::default();
        SweepOptions {
            cycle: CycleOptions {
                sim: crate::hybrid::Options::with_tolerances(self.rtol, self.atol, self.unilateral),
                ..base
            },
            ..SweepOptions::default()
        }
    }

    /// File stem: MODEL_atlas_A_B[_C].
    pub fn name(&self, model: &str) -> String {
        let axes: Vec<&str> = self.axes.iter().map(|a| a.name.as_str()).collect();
        format!("{model}_atlas_{}", axes.join("_"))
    }

    /// Points of axis `k` (1 for an axis the grid does not have).
    fn points(&self, k: usize) -> usize {
        self.axes.get(k).map_or(1, |a| a.grid.points)
    }

    /// Number of work units (lines along the first axis).
    pub fn units(&self) -> usize {
        self.points(1) * self.points(2)
    }

    /// Indices on the second and third axes of unit `u`.
    pub fn unit_index(&self, u: usize) -> (usize, usize) {
        (u % self.points(1), u / self.points(1))
    }

    /// The line of unit `u`.
    pub fn curve(&self, u: usize) -> Curve {
        let (j, k) = self.unit_index(u);
        let mut settings = self.settings.clone();
        let mut label = Vec::new();
        for (axis, i) in self.axes.iter().skip(1).zip([j, k]) {
            let v = axis.grid.values()[i];
            settings.push((axis.name.clone(), v));
            label.push(format!("{}={}", axis.name, super::short(v)));
        }
        Curve {
            label: label.join(", "),
            param: self.axes[0].name.clone(),
            grid: self.axes[0].grid,
            settings,
        }
    }

    /// The key of unit `u`'s points in a points file.
    pub fn curve_key(&self, w: &dyn Walker, u: usize) -> String {
        self.curve(u).key(
            &format!("{}#{:016x}", w.name(), w.model_hash()),
            &self.sweep_options(),
        )
    }
}

/// What a grid point is: `stable`, `unstable`, or its failure kind (see [`SweepPoint::kind`]).
pub fn point_kind(p: &SweepPoint) -> String {
    p.kind().to_string()
}

/// The points of every unit (`units[u]` in grid order along the first axis), as one JSON object:
/// the axes and, per grid point (sorted by grid index, last axis slowest), its values, kind,
/// multipliers' largest modulus, stability and fixed point.
pub fn data_json(w: &dyn Walker, spec: &AtlasSpec, units: &[Vec<SweepPoint>]) -> Value {
    let mut points = Vec::new();
    for (u, line) in units.iter().enumerate() {
        let (j, k) = spec.unit_index(u);
        let c = spec.curve(u);
        for p in line {
            let mut values = serde_json::Map::new();
            values.insert(spec.axes[0].name.clone(), json!(p.value));
            for (n, v) in c.settings.iter().skip(spec.settings.len()) {
                values.insert(n.clone(), json!(v));
            }
            let index: Vec<usize> = [p.index, j, k].into_iter().take(spec.axes.len()).collect();
            let fixed = p.section().map(|s| {
                w.state_names()
                    .iter()
                    .zip(s)
                    .map(|(n, v)| (n.to_string(), json!(v)))
                    .collect::<serde_json::Map<_, _>>()
            });
            points.push(json!({
                "index": index,
                "values": values,
                "found": p.found(),
                "kind": point_kind(p),
                "method": p.cycle().map(|c| c.method.as_str()),
                "failure": p.failure().map(|f| &f.text),
                "max_multiplier": p.max_multiplier(),
                "stable": p.stable(),
                "fixed_point": fixed,
            }));
        }
    }
    json!({
        "model": w.name(),
        "axes": spec.axes,
        "settings": spec.settings,
        "rtol": spec.rtol,
        "atol": spec.atol,
        "unilateral": spec.unilateral,
        "points": points,
    })
}

/// CSV of the points: the axis values, kind, method, largest multiplier modulus, stability and
/// the fixed point's components; one row per grid point in grid order (empty field: none).
pub fn data_csv(w: &dyn Walker, spec: &AtlasSpec, units: &[Vec<SweepPoint>]) -> String {
    let mut s = String::new();
    let names: Vec<&str> = spec.axes.iter().map(|a| a.name.as_str()).collect();
    let _ = writeln!(
        s,
        "{},kind,method,max_multiplier,stable,{}",
        names.join(","),
        w.state_names().join(",")
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:?}"));
    for (u, line) in units.iter().enumerate() {
        let c = spec.curve(u);
        let fixed: Vec<String> = c
            .settings
            .iter()
            .skip(spec.settings.len())
            .map(|(_, v)| format!("{v:?}"))
            .collect();
        for p in line {
            let mut row = vec![format!("{:?}", p.value)];
            row.extend(fixed.iter().cloned());
            row.push(point_kind(p));
            let method = p.cycle().map_or("", |c| c.method.as_str());
            row.push(method.replace(',', ";"));
            row.push(opt(p.max_multiplier()));
            row.push(p.stable().map_or(String::new(), |b| b.to_string()));
            match p.section() {
                Some(x) => row.extend(x.iter().map(|v| format!("{v:?}"))),
                None => row.extend(w.state_names().iter().map(|_| String::new())),
            }
            let _ = writeln!(s, "{}", row.join(","));
        }
    }
    s
}

/// Colour of a failure kind (the same kind has the same colour in every figure).
pub fn failure_colour(kind: &str) -> [u8; 3] {
    match kind {
        "fell_forward" => [214, 39, 40],
        "fell_backward" => [255, 127, 14],
        "contact_violation" => [227, 119, 194],
        "not_converged" => [127, 127, 127],
        "no_walking_start" => [190, 190, 190],
        "impulse_pulls" => [140, 86, 75],
        "integrator_failure" => [23, 190, 207],
        "step_limit" => [188, 189, 34],
        "walking" | "other" => [31, 119, 180],
        _ => [80, 80, 80],
    }
}

/// Legend text of a kind.
pub fn kind_label(kind: &str) -> String {
    match kind {
        "contact_violation" => "contact violation (scuffing)".into(),
        k => k.replace('_', " "),
    }
}

/// log10 of the largest multiplier modulus is clipped to this range on the colour scale.
const LOG_RANGE: (f64, f64) = (-1.0, 2.0);

/// The colour scale's range of log10 |multiplier|: the data's, within [`LOG_RANGE`], and always
/// reaching a little past 0 on both sides so |multiplier| = 1 is on the bar.
fn log_scale(units: &[Vec<SweepPoint>]) -> (f64, f64) {
    let logs = units
        .iter()
        .flatten()
        .filter_map(SweepPoint::max_multiplier)
        .map(f64::log10)
        .filter(|v| v.is_finite());
    let (lo, hi) = logs.fold((-0.05_f64, 0.05_f64), |(a, b), v| (a.min(v), b.max(v)));
    (lo.max(LOG_RANGE.0), hi.min(LOG_RANGE.1))
}

/// The figure: colour = log10 of the largest multiplier modulus, the stable cells outlined,
/// failures in their kind's colour; one panel per value of a third axis.
pub fn figure(w: &dyn Walker, spec: &AtlasSpec, units: &[Vec<SweepPoint>]) -> GridMap {
    let (a, b) = (&spec.axes[0], &spec.axes[1]);
    let (nb, nc) = (spec.points(1), spec.points(2));
    let mut kinds: Vec<String> = Vec::new();
    for p in units.iter().flatten().filter(|p| !p.found()) {
        let k = point_kind(p);
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }
    kinds.sort();
    let (lo, hi) = log_scale(units);
    let mut panels = Vec::new();
    for k in 0..nc {
        let mut cells = vec![vec![MapCell::Empty; a.grid.points]; nb];
        for (j, row) in cells.iter_mut().enumerate() {
            for p in &units[j + nb * k] {
                row[p.index] = match p.cycle() {
                    Some(c) => MapCell::Value {
                        value: c.max_multiplier.log10().clamp(lo, hi),
                        outlined: c.stable,
                    },
                    _ => MapCell::Category {
                        k: kinds.iter().position(|x| *x == point_kind(p)).unwrap_or(0),
                        outlined: false,
                    },
                };
            }
        }
        let title = match spec.axes.get(2) {
            Some(c) => format!("{} = {}", c.name, super::short(c.grid.values()[k])),
            None => String::new(),
        };
        panels.push(MapPanel { title, cells });
    }
    GridMap {
        name: spec.name(w.name()),
        title: format!(
            "{}: period-1 cycle over {} and {}",
            w.name(),
            a.name,
            b.name
        ),
        x_label: super::axis_label(w, &a.name),
        y_label: super::axis_label(w, &b.name),
        x: a.grid.values(),
        y: b.grid.values(),
        scale: Some(MapScale {
            label: "log10 of the largest |multiplier|".into(),
            lo,
            hi,
            reference: Some((0.0, "|multiplier| = 1".into())),
        }),
        categories: kinds
            .iter()
            .map(|k| (kind_label(k), failure_colour(k)))
            .collect(),
        outline_label: "stable (all |multiplier| < 1)".into(),
        mark: None,
        panels,
    }
}

/// Writes DIR/NAME.{svg,png,csv,json} of the atlas; the one render of unsharded and merged runs.
pub fn render(
    w: &dyn Walker,
    spec: &AtlasSpec,
    units: &[Vec<SweepPoint>],
    dir: &Path,
) -> Result<Vec<PathBuf>, GridError> {
    let mut files = write_grid_map(&figure(w, spec, units), dir)?;
    let name = spec.name(w.name());
    let csv = dir.join(format!("{name}.csv"));
    std::fs::write(&csv, data_csv(w, spec, units)).map_err(io_error(&csv))?;
    let js = dir.join(format!("{name}.json"));
    let text = serde_json::to_string_pretty(&data_json(w, spec, units)).expect("JSON") + "\n";
    std::fs::write(&js, text).map_err(io_error(&js))?;
    files.extend([csv, js]);
    Ok(files)
}

/// The points of a complete atlas from point lines (of shard files or a points file): every
/// unit's every grid point, or an error naming the first unit that is incomplete.
pub fn collect(
    w: &dyn Walker,
    spec: &AtlasSpec,
    points: impl IntoIterator<Item = SweepPoint>,
    owner: impl Fn(usize) -> String,
) -> Result<Vec<Vec<SweepPoint>>, GridError> {
    spec.check()?;
    let mut by_key: std::collections::HashMap<(String, usize), SweepPoint> = Default::default();
    for p in points {
        by_key.insert((p.curve.clone(), p.index), p);
    }
    let values = spec.axes[0].grid.values();
    let mut units = Vec::with_capacity(spec.units());
    for u in 0..spec.units() {
        let key = spec.curve_key(w, u);
        let line: Vec<SweepPoint> = values
            .iter()
            .enumerate()
            .filter_map(|(i, v)| {
                by_key
                    .remove(&(key.clone(), i))
                    .filter(|p| p.value == *v && p.plausible())
            })
            .collect();
        if line.len() != values.len() {
            return Err(GridError::Merge(format!(
                "line {} ({}) has {} of its {} points: {} is incomplete (rerun it to finish)",
                u,
                spec.curve(u).label,
                line.len(),
                values.len(),
                owner(u)
            )));
        }
        units.push(line);
    }
    Ok(units)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_or_say_why_not() {
        let a = Axis::parse("r=0.1:0.5:5", "--param").unwrap();
        assert_eq!((a.name.as_str(), a.grid.points), ("r", 5));
        assert_eq!(a.grid.values()[4], 0.5);
        for bad in [
            "r",
            "r=0.1:0.5",
            "r=a:0.5:3",
            "r=0.1:0.5:x",
            "=0:1:2",
            "r=1:0:3",
            "r=0:1:0",
        ] {
            let e = Axis::parse(bad, "--param").unwrap_err().to_string();
            assert!(
                e.contains("--param") && e.contains("NAME=START:STOP:N"),
                "{e}"
            );
        }
    }

    #[test]
    fn a_bilateral_spec_reads_and_writes_as_before_the_contact_was_recorded() {
        let ax = |s| Axis::parse(s, "--param").unwrap();
        let sim = crate::hybrid::Options::default();
        let spec = AtlasSpec::new(vec![ax("a=0:1:4"), ax("b=0:1:3")], vec![], &sim);
        let text = serde_json::to_string(&spec).unwrap();
        assert!(!text.contains("unilateral\""), "{text}");
        // An old header (no key) reads as bilateral, the same spec.
        let back: AtlasSpec = serde_json::from_str(&text).unwrap();
        assert_eq!(back, spec);
        let pushing = crate::hybrid::Options {
            unilateral: true,
            ..sim
        };
        let u = AtlasSpec::new(spec.axes.clone(), vec![], &pushing);
        assert!(serde_json::to_string(&u)
            .unwrap()
            .contains("\"unilateral\":true"));
        assert_ne!(u, spec);
        assert!(u.sweep_options().cycle.sim.unilateral);
    }

    #[test]
    fn units_are_lines_along_the_first_axis() {
        let ax = |s| Axis::parse(s, "--param").unwrap();
        let spec = AtlasSpec::new(
            vec![ax("a=0:1:4"), ax("b=0:1:3"), ax("c=0:1:2")],
            vec![("d".into(), 1.0)],
            &crate::hybrid::Options::default(),
        );
        assert_eq!(spec.units(), 6);
        assert_eq!(spec.unit_index(4), (1, 1));
        let c = spec.curve(4);
        assert_eq!(c.param, "a");
        assert_eq!(
            c.settings,
            vec![("d".into(), 1.0), ("b".into(), 0.5), ("c".into(), 1.0)]
        );
        assert_eq!(spec.name("m"), "m_atlas_a_b_c");
    }
}
