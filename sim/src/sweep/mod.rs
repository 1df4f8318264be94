//! Parameter sweeps of period-1 limit cycles by natural continuation.
//!
//! A *curve* is one parameter varied on a grid with every other parameter fixed. Along a curve the
//! period-1 cycle of each grid point is found by Newton ([`find_cycle`]) from the previous point's
//! fixed point (halving the parameter step up to [`SweepOptions::bisections`] times when that
//! fails), falling back to [`search_cycle`] from the previous fixed point and then from the model's
//! `[cycle]` guess. The walk starts at the grid point nearest the parameter's model-file value (where
//! the guess is meant to be good) and goes up, then down, from there.
//!
//! When a period-1 cycle is unstable with a real multiplier at or below [`SweepOptions::flip_near`]
//! (near -1 or beyond), a period-2 cycle is sought from the end of a perturbed run and from starts
//! displaced along the flip eigenvector: that is how period doubling shows. [`period_doubling`]
//! locates the grid intervals where the most negative real multiplier crosses -1.
//!
//! Curves are independent and run in parallel (rayon), each sequentially. Every finished point is
//! appended (and flushed) as one JSON line to a points file; a rerun with the same curve key (model,
//! parameter, grid, fixed settings, options) reuses the points already there, so an interrupted
//! sweep keeps its work.

use crate::analysis::{self, find_cycle, search_cycle, CycleError, CycleOptions, CycleResult};
use crate::hybrid;
use crate::model::{State, Walker};
use crate::progress::Progress;
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

mod flip;
mod point;
pub use point::{
    Cycle2, FailureKind, FoundCycle, Method, Period2, PointFailure, PointOutcome, SweepPoint,
};

/// A grid of parameter values, `from` to `to` inclusive in `points` equal steps. Read back (from
/// a shard header's spec) through [`Grid::new`]'s checks, as it is built from the command line.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "UncheckedGrid")]
pub struct Grid {
    /// First grid value (in the swept parameter's unit).
    pub from: f64,
    /// Last grid value (in the swept parameter's unit).
    pub to: f64,
    /// Number of grid points (1 gives `from` alone).
    pub points: usize,
}

/// Why a grid or curve specification is rejected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The grid's first value is not below its last (and it has more than one point).
    #[error("the grid's first value {from} must be below its last {to}")]
    EmptyRange {
        /// First grid value.
        from: f64,
        /// Last grid value.
        to: f64,
    },
    /// A grid of no points.
    #[error("a grid needs at least 1 point")]
    NoPoints,
    /// A grid of one point between two different values (the last would be dropped).
    #[error("a grid of 1 point is the one value {from}, so its last value must be the same, not {to}: give 2 or more points for a range")]
    OnePoint {
        /// First grid value.
        from: f64,
        /// Last grid value.
        to: f64,
    },
    /// More grid points than a sweep can hold (each is a limit-cycle solve).
    #[error("{0} grid points are more than a sweep takes (at most {MAX_POINTS})")]
    TooManyPoints(usize),
    /// A grid bound, or the grid's width, is NaN or infinite.
    #[error("grid bounds and their difference must be finite numbers")]
    NotFinite,
    /// A parameter name or `NAME=VALUE` setting the model rejects; the text says why.
    #[error("{0}")]
    Parameter(String),
    /// The points file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The points file.
        path: String,
        /// The I/O error's text.
        message: String,
    },
}

/// The largest grid a sweep or surface accepts.
pub const MAX_POINTS: usize = 100_000;

/// A grid as written, before [`Grid::new`] checks it.
#[derive(Deserialize)]
struct UncheckedGrid {
    from: f64,
    to: f64,
    points: usize,
}

impl TryFrom<UncheckedGrid> for Grid {
    type Error = SweepError;
    fn try_from(g: UncheckedGrid) -> Result<Self, SweepError> {
        match Grid::new(g.from, g.to, g.points) {
            // Shards written before a one-point grid between two values was refused (it is the
            // value `from` alone) still merge, with `to` as written: it is part of their key.
            Err(SweepError::OnePoint { from, to }) => Ok(Self {
                from,
                to,
                points: 1,
            }),
            checked => checked,
        }
    }
}

impl Grid {
    /// A checked grid: finite bounds and width, `from < to` (unless one point), `points >= 1`.
    pub fn new(from: f64, to: f64, points: usize) -> Result<Self, SweepError> {
        // (-1e308 to 1e308: finite ends, but the width overflows and every value is NaN.)
        if !from.is_finite() || !to.is_finite() || !(to - from).is_finite() {
            return Err(SweepError::NotFinite);
        }
        if points == 0 {
            return Err(SweepError::NoPoints);
        }
        if points > MAX_POINTS {
            return Err(SweepError::TooManyPoints(points));
        }
        if points == 1 && from != to {
            return Err(SweepError::OnePoint { from, to });
        }
        if from >= to && !(points == 1 && from == to) {
            return Err(SweepError::EmptyRange { from, to });
        }
        Ok(Self { from, to, points })
    }

    /// The grid values.
    pub fn values(&self) -> Vec<f64> {
        if self.points == 1 {
            return vec![self.from];
        }
        let h = (self.to - self.from) / (self.points - 1) as f64;
        (0..self.points)
            .map(|i| {
                if i + 1 == self.points {
                    self.to
                } else {
                    self.from + h * i as f64
                }
            })
            .collect()
    }
}

/// Settings of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepOptions {
    /// Newton, search and simulation settings of each cycle solve.
    pub cycle: CycleOptions,
    /// Times the parameter step is halved when continuation to a grid point fails.
    pub bisections: usize,
    /// A period-2 cycle is sought when the most negative real multiplier is at or below this.
    pub flip_near: f64,
    /// Steps of the perturbed run that seeds the period-2 search.
    pub period2_run: usize,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            cycle: CycleOptions::default(),
            bisections: 3,
            flip_near: -0.9,
            period2_run: 60,
        }
    }
}

/// One curve: a parameter over a grid with fixed settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Display label, e.g. `eta=0.1`.
    pub label: String,
    /// Name of the swept parameter, as in the model file.
    pub param: String,
    /// Grid of the swept parameter's values (in the parameter's own unit).
    pub grid: Grid,
    /// Fixed `NAME=VALUE` settings applied before the swept parameter.
    pub settings: Vec<(String, f64)>,
}

impl Curve {
    /// Identifies the curve in a points file: model, parameter, grid, settings, and every option
    /// a point's result depends on (a point computed with the ground holding is not reused for a
    /// run where it only pushes, nor one of another step budget). Left out:
    /// [`crate::hybrid::Options::record_every`], the spacing of an observed run's recorded
    /// trajectory, since a sweep's runs observe nothing (a test checks the points agree).
    pub fn key(&self, model: &str, opts: &SweepOptions) -> String {
        let mut s: Vec<String> = self
            .settings
            .iter()
            .map(|(n, v)| format!("{n}={v:e}"))
            .collect();
        s.sort();
        let (c, sim) = (&opts.cycle, &opts.cycle.sim);
        format!(
            "{model}|{}|{:e}..{:e}/{}|{}|tol={:e},fd={:e},iter={},k={},rtol={:e},atol={:e},method={:?},ground={},t_max={:e},budget={},h_max={:e},bis={},flip={:e},p2run={}",
            self.param,
            self.grid.from,
            self.grid.to,
            self.grid.points,
            s.join(","),
            c.tol,
            c.fd_step,
            c.max_iterations,
            c.period,
            sim.rtol,
            sim.atol,
            sim.method,
            if sim.unilateral { "unilateral" } else { "bilateral" },
            sim.max_step_time,
            sim.max_integrator_steps,
            sim.h_max,
            opts.bisections,
            opts.flip_near,
            opts.period2_run
        )
    }
}

/// The points of one curve in grid order, and how many were computed (not reused from the file).
#[derive(Clone, Debug, PartialEq)]
pub struct CurveResult {
    /// The curve these points belong to.
    pub curve: Curve,
    /// One point per grid value, in grid order.
    pub points: Vec<SweepPoint>,
    /// Points computed in this run.
    pub computed: usize,
    /// Points reused from the points file.
    pub reused: usize,
    /// Lines of the points file that were not readable points and were skipped.
    pub unreadable_lines: usize,
    /// Grid intervals where the most negative real multiplier crosses -1 (see [`period_doubling`]),
    /// interpolated; [`locate_doublings`] locates them.
    pub doublings: Vec<Crossing>,
}

/// A grid interval where a multiplier crosses a level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// The two neighbouring parameter values.
    pub between: [f64; 2],
    /// The crossing: located by bisection between them where `located`
    /// (`flip::locate`), else the linear interpolation of the multiplier between the last
    /// two values reached.
    pub at: f64,
    /// Whether `at` was located by bisection (false: interpolated).
    #[serde(default)]
    pub located: bool,
}

/// Intervals where the most negative real multiplier crosses -1 between found neighbours
/// (`None` = no cycle or no real multiplier there; such gaps break the comparison).
pub fn period_doubling(values: &[f64], min_real: &[Option<f64>]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for i in 1..values.len().min(min_real.len()) {
        if let (Some(a), Some(b)) = (min_real[i - 1], min_real[i]) {
            let (fa, fb) = (a + 1.0, b + 1.0);
            if fa == 0.0 || fa * fb < 0.0 {
                let s = if fa == fb { 0.0 } else { fa / (fa - fb) };
                let (x0, x1) = (values[i - 1], values[i]);
                out.push(Crossing {
                    between: [x0, x1],
                    at: x0 + s * (x1 - x0),
                    located: false,
                });
            }
        }
    }
    out
}

/// `r`'s period doublings located by bisection between their grid points ([`flip`]), from the
/// cycle at each one's first point; one whose ends are not both found stays interpolated. A
/// stage of its own, for the callers that report the crossings (`walker sweep`, the
/// reproduction's report), so that an atlas's lines do not pay for it. `w` is the model at its
/// file's values, as for [`run_curve`].
pub fn locate_doublings(w: &dyn Walker, r: &CurveResult, opts: &SweepOptions) -> Vec<Crossing> {
    let at = |v: f64| r.points.iter().position(|p| p.value == v);
    r.doublings
        .iter()
        .map(|&d| {
            let ends = (|| {
                let (i, j) = (at(d.between[0])?, at(d.between[1])?);
                let (l, h) = (
                    r.points[i].min_real_multiplier()?,
                    r.points[j].min_real_multiplier()?,
                );
                let x = State::from_slice(&r.points[i].cycle()?.section())?;
                Some((x, [l + 1.0, h + 1.0]))
            })();
            match ends {
                Some((x, ends)) => flip::locate(w, &r.curve, d, &x, ends, &opts.cycle),
                None => d,
            }
        })
        .collect()
}

/// Failure kind (its name) and text of a cycle error (see [`PointFailure::of`]).
pub fn failure_of(e: &CycleError) -> (String, String) {
    let f = PointFailure::of(e);
    (f.kind.as_str().to_string(), f.text)
}

fn min_real(m: &[(f64, f64)]) -> Option<f64> {
    m.iter()
        .filter(|(re, im)| im.abs() <= 1e-8 * re.abs().max(1.0))
        .map(|(re, _)| *re)
        .min_by(f64::total_cmp)
}

/// The largest modulus of multipliers (re, im) (0 for none: a modulus is never negative).
pub fn max_mod(m: &[(f64, f64)]) -> f64 {
    m.iter().map(|(re, im)| re.hypot(*im)).fold(0.0, f64::max)
}

/// Parameters of a curve at `value` of its parameter.
/// The model `w` with the curve's fixed settings and its parameter at `value`.
pub fn curve_params(
    w: &dyn Walker,
    curve: &Curve,
    value: f64,
) -> Result<Box<dyn Walker>, SweepError> {
    let mut p = w.boxed();
    // All at once (the sign checks see every value: their order does not matter).
    let settings: Vec<(&str, f64)> = curve
        .settings
        .iter()
        .map(|(n, v)| (n.as_str(), *v))
        .chain(std::iter::once((curve.param.as_str(), value)))
        .collect();
    p.set_all(&settings).map_err(|e| {
        SweepError::Parameter(match e.parameter() {
            Some(n) => format!("{n}: {e}"),
            None => e.to_string(),
        })
    })?;
    Ok(p)
}

/// Period-2 check around an unstable period-1 fixed point `c`.
pub fn period2_check(w: &dyn Walker, c: &CycleResult, opts: &SweepOptions) -> Period2 {
    let copts = CycleOptions {
        period: 2,
        ..opts.cycle
    };
    let n = c.section.len();
    let mut starts: Vec<State> = Vec::new();
    // (1) the end of a run from a slightly perturbed start (a stable 2-cycle attracts it).
    let mut x = c.section;
    for j in w.dof()..n {
        x[j] *= 1.0 + 1e-3;
    }
    let sim = hybrid::simulate(w, &x, opts.period2_run, &opts.cycle.sim, false);
    if sim.outcome.is_walking() {
        if let Some(r) = sim.steps.last() {
            starts.push(r.post);
        }
    }
    // (2) displaced along the eigenvector of the most negative real multiplier.
    // DP at the cycle is the one its multipliers came from (a period-1 cycle's, P = P^1).
    let j = if c.period == 1 {
        Ok(c.jacobian.clone())
    } else {
        analysis::jacobian(w, &c.section, 1, &opts.cycle.sim, opts.cycle.fd_step)
    };
    if let (Some(lam), Ok(j)) = (min_real(&c.multipliers), j) {
        let a = j - DMatrix::<f64>::identity(n, n) * lam;
        // An SVD of a matrix with NaN entries does not terminate: only a finite one is used.
        let svd = a.iter().all(|v| v.is_finite()).then(|| a.svd(false, true));
        if let Some((vt, svd)) = svd.and_then(|svd| Some((svd.v_t.clone()?, svd))) {
            let k = svd
                .singular_values
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| i)
                .unwrap_or(0);
            let v: Vec<f64> = (0..n).map(|i| vt[(k, i)]).collect();
            for s in [0.01, -0.01, 0.03, -0.03, 0.1, -0.1] {
                let mut y = c.section;
                for (yi, vi) in y.iter_mut().zip(&v) {
                    *yi += s * vi;
                }
                starts.push(y);
            }
        }
    }
    let mut last_fail = String::from("no starting state could be formed");
    for s in &starts {
        // Newton first; the multipliers only for a fixed point distinct from the period-1 cycle.
        let found = analysis::fixed_point_away_from(w, s, &copts, Some((&c.section, 1e-6)))
            .and_then(|fp| {
                let Some(fp) = fp else { return Ok(None) };
                let d = fp
                    .section
                    .as_ref()
                    .iter()
                    .zip(c.section.iter())
                    .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
                if d < 1e-6 {
                    Ok(None)
                } else {
                    analysis::describe_cycle(w, &fp, &copts).map(Some)
                }
            });
        match found {
            Ok(None) => {
                last_fail = "Newton on P^2 returned the period-1 cycle".into();
                continue;
            }
            Ok(Some(c2)) => {
                let ai = crate::model::GaitDescriptor::of(w).map(|g| g.index);
                let a0 = ai.map(|i| c2.descriptors[i]);
                let a1 = match hybrid::step(w, &c2.section, &opts.cycle.sim) {
                    hybrid::StepOutcome::Strike { post, .. } => {
                        match hybrid::step(w, &post, &opts.cycle.sim) {
                            hybrid::StepOutcome::Strike { pre, .. } => ai.map(|i| {
                                let mut d = vec![0.0; w.descriptor_names().len()];
                                w.descriptors(&pre, &mut d);
                                d[i]
                            }),
                            _ => None,
                        }
                    }
                    _ => None,
                };
                return Period2::Found(Cycle2 {
                    stable: c2.stable,
                    max_multiplier: max_mod(&c2.multipliers),
                    period: c2.step_period,
                    length: c2.step_length,
                    alphas: a0.zip(a1).map(|(a, b)| [a, b]),
                    residual: c2.residual,
                });
            }
            Err(e) => last_fail = e.to_string(),
        }
    }
    Period2::NotFound { failure: last_fail }
}

/// A point record from a found cycle.
fn found_point(
    w: &dyn Walker,
    key: &str,
    index: usize,
    value: f64,
    method: Method,
    c: &CycleResult,
    opts: &SweepOptions,
) -> SweepPoint {
    let mr = min_real(&c.multipliers);
    let period2 = if !c.stable && mr.is_some_and(|m| m <= opts.flip_near) {
        Some(period2_check(w, c, opts))
    } else {
        None
    };
    let descriptors = w
        .descriptor_names()
        .iter()
        .zip(&c.descriptors)
        .map(|(n, v)| (n.to_string(), *v))
        .collect();
    SweepPoint {
        curve: key.to_string(),
        index,
        value,
        outcome: PointOutcome::Found(FoundCycle {
            method,
            section_bits: c.section.iter().map(|v| v.to_bits()).collect(),
            step_period: c.step_period,
            step_length: c.step_length,
            speed: c.speed,
            descriptors,
            multipliers: c.multipliers.iter().map(|(a, b)| [*a, *b]).collect(),
            max_multiplier: max_mod(&c.multipliers),
            min_real_multiplier: mr,
            stable: c.stable,
            residual: c.residual,
            period2,
        }),
    }
}

/// Continuation from a fixed point `x` at `v0` to `v1`, halving the step up to `depth` times.
fn continue_to(
    w: &dyn Walker,
    curve: &Curve,
    x: &State,
    v0: f64,
    v1: f64,
    depth: usize,
    opts: &CycleOptions,
) -> Result<(CycleResult, bool), CycleError> {
    let p1 = curve_params(w, curve, v1).map_err(|_| CycleError::NoWalkingStart {
        tried: 0,
        commonest: None,
    })?;
    match find_cycle(&*p1, x, opts) {
        Ok(c) => Ok((c, false)),
        Err(e) if depth == 0 => Err(e),
        Err(_) => {
            let vm = 0.5 * (v0 + v1);
            let (cm, _) = continue_to(w, curve, x, v0, vm, depth - 1, opts)?;
            let (c, _) = continue_to(w, curve, &cm.section, vm, v1, depth - 1, opts)?;
            Ok((c, true))
        }
    }
}

/// Solves one grid point from the previous fixed point (if any).
fn solve_point(
    w: &dyn Walker,
    curve: &Curve,
    key: &str,
    index: usize,
    value: f64,
    prev: Option<(f64, State)>,
    opts: &SweepOptions,
) -> SweepPoint {
    let p = match curve_params(w, curve, value) {
        Ok(p) => p,
        Err(e) => {
            let f = PointFailure {
                kind: FailureKind::BadParameter,
                text: e.to_string(),
            };
            return failed_point(key, index, value, f);
        }
    };
    let mut first_err: Option<CycleError> = None;
    if let Some((v0, x)) = prev {
        match continue_to(w, curve, &x, v0, value, opts.bisections, &opts.cycle) {
            Ok((c, bis)) => {
                let m = if bis {
                    Method::Bisection
                } else {
                    Method::Continuation
                };
                return found_point(&*p, key, index, value, m, &c, opts);
            }
            Err(e) => first_err = Some(e),
        }
        match search_cycle(&*p, &x, &opts.cycle) {
            Ok(c) => return found_point(&*p, key, index, value, Method::Search, &c, opts),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    if let Some(g) = p.guess().and_then(State::from_slice) {
        match search_cycle(&*p, &g, &opts.cycle) {
            Ok(c) => return found_point(&*p, key, index, value, Method::Guess, &c, opts),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    // No guess, or none that walks: a multi-start search from the impact posture.
    match crate::analysis::posture_start(&*p, &opts.cycle.sim)
        .and_then(|x| search_cycle(&*p, &x, &opts.cycle))
    {
        Ok(c) => return found_point(&*p, key, index, value, Method::PostureSearch, &c, opts),
        Err(e) => {
            first_err.get_or_insert(e);
        }
    }
    // Past a period doubling no run settles, but the unstable cycle is there: follow it from
    // where the model walks (its own parameter values) to this point.
    match crate::analysis::cycle_by_continuation(w, &*p, &opts.cycle) {
        Ok(c) => return found_point(&*p, key, index, value, Method::FromModelValues, &c, opts),
        Err(e) => {
            first_err = Some(match first_err {
                Some(CycleError::NoWalkingStart { .. }) | None => e,
                Some(f) => f,
            });
        }
    }
    let e = first_err.unwrap_or(CycleError::NoWalkingStart {
        tried: 0,
        commonest: None,
    });
    failed_point(key, index, value, PointFailure::of(&e))
}

fn failed_point(key: &str, index: usize, value: f64, f: PointFailure) -> SweepPoint {
    SweepPoint {
        curve: key.to_string(),
        index,
        value,
        outcome: PointOutcome::Failed(f),
    }
}

/// A record of a points file: found again by a key string and an index.
pub trait Record: Serialize + serde::de::DeserializeOwned + Clone {
    /// The key (the run the record belongs to) and the index of the record in it.
    fn record_key(&self) -> (String, usize);
}

impl Record for SweepPoint {
    fn record_key(&self) -> (String, usize) {
        (self.curve.clone(), self.index)
    }
}

/// An append-only points file shared by the curves of one sweep (or the work units of another
/// grid command: any [`Record`]).
pub struct PointsFile<T: Record = SweepPoint> {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    /// Points already in the file, by key and index.
    existing: HashMap<(String, usize), T>,
    /// Lines of the file that were not a readable point (damaged, cut short, not UTF-8).
    unreadable: usize,
}

impl<T: Record> PointsFile<T> {
    /// Opens (creating) `path` and reads the points already in it; unreadable lines are skipped.
    pub fn open(path: &Path) -> Result<Self, SweepError> {
        let io = |e: std::io::Error| SweepError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        if let Some(d) = path.parent() {
            if !d.as_os_str().is_empty() {
                crate::folder::create(d).map_err(|e| SweepError::Io {
                    path: d.display().to_string(),
                    message: e.to_string(),
                })?;
            }
        }
        let mut existing = HashMap::new();
        let mut unreadable = 0;
        let mut cut_short = false;
        if path.exists() {
            // Line by line as bytes: one damaged line (a non-UTF-8 byte, a point cut short by a
            // kill) is skipped and counted, and the valid points around it stay usable.
            let bytes = crate::bounded_read::read_kept(path).map_err(io)?;
            cut_short = !bytes.is_empty() && !bytes.ends_with(b"\n");
            for line in bytes.split(|b| *b == b'\n') {
                if line.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                match std::str::from_utf8(line)
                    .ok()
                    .and_then(|l| serde_json::from_str::<T>(l).ok())
                {
                    Some(pt) => {
                        existing.insert(pt.record_key(), pt);
                    }
                    None => unreadable += 1,
                }
            }
        }
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io)?;
        if cut_short {
            // End the cut-short line, so the next point starts a line of its own.
            writeln!(file).map_err(io)?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            existing,
            unreadable,
        })
    }

    /// Lines of the file that were not a readable point when it was opened.
    pub fn unreadable_lines(&self) -> usize {
        self.unreadable
    }

    /// Where the points file is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The record of `key` and `index` read when the file was opened.
    pub fn lookup(&self, key: &str, index: usize) -> Option<&T> {
        self.existing.get(&(key.to_string(), index))
    }

    /// Appends a record as one line and flushes it.
    pub fn append(&self, p: &T) -> Result<(), SweepError> {
        let line = serde_json::to_string(p).expect("JSON of a point");
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        writeln!(f, "{line}")
            .and_then(|_| f.flush())
            .map_err(|e| SweepError::Io {
                path: self.path.display().to_string(),
                message: e.to_string(),
            })
    }
}

impl PointsFile<SweepPoint> {
    fn get(&self, key: &str, index: usize, value: f64) -> Option<SweepPoint> {
        self.lookup(key, index)
            .filter(|p| p.value == value && p.plausible())
            .cloned()
    }
}

/// The order in which a curve's grid is walked: from the point nearest `start` up, then down.
fn walk_order(values: &[f64], start: f64) -> Vec<(usize, Option<usize>)> {
    let s = values
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - start).abs().total_cmp(&(b.1 - start).abs()))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let mut o = vec![(s, None)];
    for i in s + 1..values.len() {
        o.push((i, Some(i - 1)));
    }
    for i in (0..s).rev() {
        o.push((i, Some(i + 1)));
    }
    o
}

/// Runs one curve sequentially, advancing `progress` by one per grid point.
pub fn run_curve(
    w: &dyn Walker,
    curve: &Curve,
    opts: &SweepOptions,
    store: Option<&PointsFile>,
    progress: &dyn Progress,
) -> Result<CurveResult, SweepError> {
    curve_params(w, curve, curve.grid.from)?;
    // The model's identity: its name and the content of its file (a changed file invalidates).
    let key = curve.key(&format!("{}#{:016x}", w.name(), w.model_hash()), opts);
    let values = curve.grid.values();
    let start = w.get(&curve.param).unwrap_or(curve.grid.from);
    let mut points: Vec<Option<SweepPoint>> = vec![None; values.len()];
    let (mut computed, mut reused) = (0, 0);
    for (i, from) in walk_order(&values, start) {
        let prev = from.and_then(|j| {
            points[j].as_ref().and_then(|p| {
                p.section()
                    .and_then(|s| Some((p.value, State::from_slice(&s)?)))
            })
        });
        let pt = match store.and_then(|s| s.get(&key, i, values[i])) {
            Some(pt) => {
                reused += 1;
                pt
            }
            None => {
                let pt = solve_point(w, curve, &key, i, values[i], prev, opts);
                computed += 1;
                if let Some(s) = store {
                    s.append(&pt)?;
                    progress.kept(1);
                }
                pt
            }
        };
        progress.advance(1);
        points[i] = Some(pt);
    }
    let points: Vec<SweepPoint> = points.into_iter().flatten().collect();
    let mr: Vec<Option<f64>> = points.iter().map(SweepPoint::min_real_multiplier).collect();
    let doublings = period_doubling(&values, &mr);
    Ok(CurveResult {
        curve: curve.clone(),
        points,
        computed,
        reused,
        unreadable_lines: store.map_or(0, PointsFile::unreadable_lines),
        doublings,
    })
}

/// Runs independent curves in parallel, reporting them to `progress` as stage `what` of every
/// curve's grid points; the points file (if any) is `dir/name.points.jsonl`.
pub fn run_curves(
    w: &dyn Walker,
    curves: &[Curve],
    opts: &SweepOptions,
    points_file: Option<&Path>,
    progress: &dyn Progress,
    what: &str,
) -> Result<Vec<CurveResult>, SweepError> {
    let store = points_file.map(PointsFile::open).transpose()?;
    let total: usize = curves.iter().map(|c| c.grid.points).sum();
    progress.start(what, total as u64);
    let r: Result<Vec<CurveResult>, SweepError> = curves
        .par_iter()
        .map(|c| run_curve(w, c, opts, store.as_ref(), progress))
        .collect();
    progress.finish();
    r
}

/// The points file of sweep `name` in `dir`.
pub fn points_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("{name}.points.jsonl"))
}
