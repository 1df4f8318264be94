//! A bifurcation diagram of a walker along one parameter: the brute-force diagram beside the
//! continued period-1, period-2 and period-4 branches with their flips and folds.
//!
//! The *brute-force diagram* is what a simulation shows: at each parameter value of the grid the
//! walker starts from where it ended at the previous value, `transient` steps are dropped and the
//! descriptor (the model's first, e.g. alpha) of the next `keep` heel strikes recorded. One value
//! means a period-1 gait, two a period-2 one, a spread chaos. A fall ends that value, with its
//! typed kind; the next value restarts from the continued period-1 cycle nearest it (or the guess).
//!
//! The grid is cut into blocks of `block` consecutive values, and the first value of each block
//! does not continue the previous block: it starts from a continued cycle at that value (Newton
//! at that value from the nearest branch point): the stable one of the period-1, 2 and 4
//! branches when one is stable there, else the highest period's (an unstable cycle, left within
//! the transient; started exactly on an unstable period-1 cycle whose multiplier is near -1 the
//! walk would stay on it for the whole transient and hide the period-2 gait), else as after a
//! fall. So a block depends only on the branches, never on an earlier block, and the blocks can
//! be computed apart (`--shard`) with the same result as in one run: the block size does not
//! depend on how the work is split.
//!
//! The *branches* are what a simulation cannot show: the unstable cycles too. The period-1 cycle
//! at the grid value nearest the model's own value comes from the model's own values by
//! [`cycle_by_continuation`]; it is then continued both ways in (fixed point, parameter) by pseudo-arclength continuation
//! ([`super::arclength`]) on the walker's Poincare map, so folds are passed, and its flips (a
//! real multiplier through -1) and folds (through +1) are located by bisection. At the first
//! flip the period-2 branch is found by Newton on P^2 from the flip point displaced along the
//! flip eigenvector and continued in turn; its first flip gives the period-4 branch. A branch
//! that cannot be continued ends with a typed reason (the walker falls, Newton does not
//! converge), never a panic.
//!
//! This module computes only: no files, no progress bar (progress goes to a callback).

use super::arclength::{self, ArclengthOptions, BranchPoint, MapFailure, SpecialKind, Switch};
use super::{cycle_by_continuation, posture_start, CycleOptions};
use crate::hybrid::{self, Outcome, StepOutcome};
use crate::model::{State, Walker};
use crate::progress::Progress;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Settings of a bifurcation run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BifurcationOptions {
    /// Simulation, Newton tolerance and difference step of every map evaluation.
    pub cycle: CycleOptions,
    /// Steps dropped at each value of the brute-force diagram before recording.
    pub transient: usize,
    /// Heel strikes recorded at each value after the transient.
    pub keep: usize,
    /// Periods continued: 1, 2, 4, ... up to this (1 gives the period-1 branch alone).
    pub max_period: usize,
    /// Descriptor values closer than this count as one (for `distinct`), in its unit.
    pub distinct_tol: f64,
    /// The located points' bracket (a chord in (state, parameter)) is below this.
    pub locate_tol: f64,
    /// Consecutive values of the diagram that continue each other (at least 1); each block's
    /// first value starts from a continued cycle there (the module doc says which).
    pub block: usize,
}

impl Default for BifurcationOptions {
    fn default() -> Self {
        Self {
            cycle: CycleOptions::default(),
            transient: 100,
            keep: 32,
            max_period: 4,
            distinct_tol: 1e-4,
            locate_tol: 1e-9,
            block: 16,
        }
    }
}

/// One value of the brute-force diagram.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagramPoint {
    /// Position in the grid, from 0.
    pub index: usize,
    /// Parameter value.
    pub value: f64,
    /// The descriptor at each recorded heel strike (none when the walker fell).
    pub descriptors: Vec<f64>,
    /// Number of distinct descriptor values (1: period 1, 2: period 2, many: chaos).
    pub distinct: usize,
    /// How the walk ended when it did not complete (`fell_backward`, ...).
    pub failure_kind: Option<String>,
    /// The failure in words.
    pub failure: Option<String>,
    /// The last post-impact state, as f64 bit patterns (the next value starts there).
    pub end_bits: Option<Vec<u64>>,
}

/// One point of a continued branch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BranchSample {
    /// Parameter value.
    pub value: f64,
    /// The descriptor at each of the cycle's k heel strikes.
    pub descriptors: Vec<f64>,
    /// Largest multiplier modulus.
    pub max_multiplier: f64,
    /// Every multiplier inside the unit circle.
    pub stable: bool,
}

/// A located flip or fold.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Located {
    /// Parameter value there.
    pub value: f64,
    /// Multipliers there (re, im), largest modulus first.
    pub multipliers: Vec<[f64; 2]>,
    /// The descriptor at the cycle's first heel strike there.
    pub descriptor: f64,
    /// The descriptor at each of the period-k cycle's k heel strikes there.
    pub orbit: Vec<f64>,
    /// The fixed point there (post-impact state).
    pub section: Vec<f64>,
}

/// A continued period-k branch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BranchResult {
    /// k.
    pub period: usize,
    /// Points along the branch.
    pub points: Vec<BranchSample>,
    /// Why the branch ended at its low-parameter end and at its high one: `left_range`,
    /// `max_points` or `step_too_small` (or `flip` for a doubled branch's start).
    pub end_kinds: [String; 2],
    /// The same in words, with the last failure.
    pub ends: [String; 2],
    /// Flips located on it.
    pub flips: Vec<Located>,
    /// Folds located on it.
    pub folds: Vec<Located>,
    /// Sign changes that could not be located, in words.
    pub location_failures: Vec<String>,
}

/// Why a branch could not be started: the period it was for, a kind and a text.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StartFailure {
    /// The branch's period.
    pub period: usize,
    /// Short kind (`fell_forward`, `not_converged`, ...).
    pub kind: String,
    /// In words.
    pub text: String,
}

/// Everything a bifurcation run found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bifurcation {
    /// Name of the descriptor recorded.
    pub descriptor: String,
    /// The continued branches, period 1 first.
    pub branches: Vec<BranchResult>,
    /// Branches that could not be started.
    pub start_failures: Vec<StartFailure>,
    /// The brute-force diagram, in grid order.
    pub diagram: Vec<DiagramPoint>,
}

/// The parameter and its grid of a run on `w` (the model with any fixed settings applied).
pub struct Setup<'a> {
    /// The model, other parameters fixed.
    pub walker: &'a dyn Walker,
    /// The varied parameter's name.
    pub param: &'a str,
    /// Its grid values, increasing.
    pub values: &'a [f64],
}

/// The descriptor recorded: the model's first, else the first state component (its name).
pub fn descriptor_name(w: &dyn Walker) -> &'static str {
    w.descriptor_names()
        .first()
        .or(w.state_names().first())
        .copied()
        .unwrap_or("x")
}

fn descriptor_of(w: &dyn Walker, pre: &State) -> f64 {
    let n = w.descriptor_names().len();
    if n == 0 {
        return pre[0];
    }
    let mut d = vec![0.0; n];
    w.descriptors(pre, &mut d);
    d[0]
}

fn at(w: &dyn Walker, param: &str, p: f64) -> Result<Box<dyn Walker>, MapFailure> {
    let mut m = w.boxed();
    m.set(param, p).map_err(|e| MapFailure {
        kind: BAD_PARAMETER.into(),
        text: format!("{param} = {p}: {e}"),
    })?;
    Ok(m)
}

/// P^k of the walker as a map of (state, parameter).
fn walker_map<'a>(
    s: &'a Setup<'a>,
    period: usize,
    opts: &'a BifurcationOptions,
) -> impl Fn(&DVector<f64>, f64) -> Result<DVector<f64>, MapFailure> + 'a {
    let cell = RefCell::new(s.walker.boxed());
    move |x, p| {
        let mut m = cell.borrow_mut();
        if m.get(s.param) != Some(p) {
            *m = at(s.walker, s.param, p)?;
        }
        let st = State::from_slice(x.as_slice()).ok_or_else(|| MapFailure {
            kind: "bad_state".into(),
            text: "the state has more components than the simulator supports".into(),
        })?;
        let (y, _, _) =
            super::poincare(&**m, &st, period, &opts.cycle.sim).map_err(|o| MapFailure {
                kind: o.kind().into(),
                text: o.to_string(),
            })?;
        Ok(DVector::from_column_slice(&y))
    }
}

/// The descriptor at each of the k heel strikes of the cycle through `x` at `p` (NaN where a
/// step fails).
fn cycle_descriptors(
    s: &Setup,
    x: &DVector<f64>,
    p: f64,
    k: usize,
    o: &BifurcationOptions,
) -> Vec<f64> {
    let (Ok(w), Some(mut st)) = (at(s.walker, s.param, p), State::from_slice(x.as_slice())) else {
        return vec![f64::NAN; k];
    };
    let mut out = Vec::with_capacity(k);
    for _ in 0..k {
        match hybrid::step(&*w, &st, &o.cycle.sim) {
            StepOutcome::Strike { pre, post, .. } => {
                out.push(descriptor_of(&*w, &pre));
                st = post;
            }
            _ => out.push(f64::NAN),
        }
    }
    out
}

fn located(s: &Setup, pt: &BranchPoint, k: usize, o: &BifurcationOptions) -> Located {
    let orbit = cycle_descriptors(s, &pt.x, pt.p, k, o);
    Located {
        value: pt.p,
        multipliers: pt.multipliers.iter().map(|(a, b)| [*a, *b]).collect(),
        descriptor: orbit[0],
        orbit,
        section: pt.x.iter().copied().collect(),
    }
}

fn arclength_options(s: &Setup, o: &BifurcationOptions) -> ArclengthOptions {
    let (first, last) = (s.values[0], s.values[s.values.len() - 1]);
    let h = if s.values.len() > 1 {
        (last - first) / (s.values.len() - 1) as f64
    } else {
        1e-3 * first.abs().max(1.0)
    };
    ArclengthOptions {
        fd_step: o.cycle.fd_step,
        tol: o.cycle.tol,
        max_corrector: 10,
        first_dp: h,
        max_step_factor: 1.0,
        min_step_factor: 1e-4,
        range: (first, last),
        max_points: 20 * s.values.len().max(10),
        locate_tol: o.locate_tol,
    }
}

/// The branch of P^k from `start`, continued towards higher parameter values and, when `both`,
/// also towards lower ones (the two halves joined in order of the parameter); with its flips and
/// folds located; also its points and the located flips' points (for the next doubling).
fn follow(
    s: &Setup,
    k: usize,
    start: BranchPoint,
    both: bool,
    ao: &ArclengthOptions,
    o: &BifurcationOptions,
    progress: &dyn Progress,
) -> (BranchResult, Vec<BranchPoint>, Vec<BranchPoint>) {
    let map = walker_map(s, k, o);
    let (lo, hi) = (s.values[0], s.values[s.values.len() - 1]);
    let n = s.values.len();
    let stage = format!("period-{k} branch");
    let tick = |p: f64| {
        let f = if hi > lo { (p - lo) / (hi - lo) } else { 1.0 };
        progress.at(&stage, (f.clamp(0.0, 1.0) * n as f64) as u64, n as u64);
    };
    let (mut points, low_end) = if both {
        let mut down = start.clone();
        down.tangent = -down.tangent;
        let b = arclength::continue_branch(&map, down, ao, &tick);
        let pts: Vec<BranchPoint> = b
            .points
            .into_iter()
            .skip(1)
            .rev()
            .map(|mut p| {
                (p.tangent, p.s) = (-p.tangent, -p.s);
                p
            })
            .collect();
        (pts, (b.end.kind().to_string(), b.end.to_string()))
    } else {
        let at = format!("starts at the period-{} flip", k / 2);
        (Vec::new(), ("flip".to_string(), at))
    };
    let up = arclength::continue_branch(&map, start, ao, &tick);
    points.extend(up.points);
    let branch = arclength::Branch {
        points,
        end: up.end,
    };
    progress.at(&format!("period-{k} flips and folds"), n as u64, n as u64);
    let (mut sp, failed) = arclength::specials(&map, &branch, ao);
    // The branch ends one step past the range's end (that is how it leaves it); a flip or fold
    // located on that last step is outside the range asked for, and no doubling starts there.
    // (A point located at an end to rounding is at the end.)
    let (a, b) = (lo.min(hi), lo.max(hi));
    let margin = 1e-9 * (b - a).max(b.abs().max(a.abs()) * 1e-6);
    sp.retain(|x| (a - margin..=b + margin).contains(&x.point.p));
    let pick = |kind| {
        sp.iter()
            .filter(|x| x.kind == kind)
            .map(|x| located(s, &x.point, k, o))
            .collect()
    };
    let r = BranchResult {
        period: k,
        points: branch
            .points
            .iter()
            .map(|p| BranchSample {
                value: p.p,
                descriptors: cycle_descriptors(s, &p.x, p.p, k, o),
                max_multiplier: p.max_modulus(),
                stable: p.stable(),
            })
            .collect(),
        end_kinds: [low_end.0, branch.end.kind().into()],
        ends: [low_end.1, branch.end.to_string()],
        flips: pick(SpecialKind::Flip),
        folds: pick(SpecialKind::Fold),
        location_failures: failed
            .iter()
            .map(|f| format!("{}: {}", f.kind, f.text))
            .collect(),
    };
    let flips = sp
        .into_iter()
        .filter(|x| x.kind == SpecialKind::Flip)
        .map(|x| x.point)
        .collect();
    (r, branch.points, flips)
}

fn start_failure(period: usize, e: MapFailure) -> StartFailure {
    StartFailure {
        period,
        kind: e.kind,
        text: e.text,
    }
}

/// The (parameter, fixed point) pairs of one continued period-k branch.
#[derive(Clone, Debug, Default)]
pub struct BranchStates {
    /// k.
    pub period: usize,
    /// The branch's points in order.
    pub points: Vec<(f64, State)>,
}

fn states(period: usize, points: &[BranchPoint]) -> BranchStates {
    BranchStates {
        period,
        points: points
            .iter()
            .filter_map(|p| Some((p.p, State::from_slice(p.x.as_slice())?)))
            .collect(),
    }
}

/// The continued branches: period 1 from the grid value nearest the model's own value of the
/// parameter (where its cycle is known) both ways, then one per doubling (at the first flip of
/// the last, towards higher values), with the failures that stopped the doublings; also every
/// branch's (parameter, fixed point) pairs, period 1 first, where the diagram's blocks start and
/// (period 1) where it restarts after a fall.
pub fn branches(
    s: &Setup,
    o: &BifurcationOptions,
    progress: &dyn Progress,
) -> (Vec<BranchResult>, Vec<StartFailure>, Vec<BranchStates>) {
    let Some(&first_value) = s.values.first() else {
        return (Vec::new(), Vec::new(), Vec::new());
    };
    let own = s.walker.get(s.param).unwrap_or(first_value);
    let p0 = s
        .values
        .iter()
        .copied()
        .min_by(|a, b| (a - own).abs().total_cmp(&(b - own).abs()))
        .unwrap_or(first_value);
    progress.at("period-1 cycle", 0, 1);
    let start = at(s.walker, s.param, p0).and_then(|to| {
        cycle_by_continuation(s.walker, &*to, &o.cycle).map_err(|e| {
            let (kind, text) = crate::sweep::failure_of(&e);
            MapFailure { kind, text }
        })
    });
    let ao = arclength_options(s, o);
    let map1 = walker_map(s, 1, o);
    let first = start.and_then(|c| {
        let x0 = DVector::from_column_slice(&c.section);
        arclength::fixed_point(&map1, &x0, p0, 1.0, &ao)
    });
    let first = match first {
        Ok(p) => p,
        Err(e) => return (Vec::new(), vec![start_failure(1, e)], Vec::new()),
    };
    let (r, points, mut flips) = follow(s, 1, first, true, &ao, o, progress);
    let mut restarts = vec![states(1, &points)];
    let mut out = vec![r];
    let mut fails = Vec::new();
    let mut k = 1;
    while 2 * k <= o.max_period {
        let Some(flip) = flips.first() else { break };
        let (mk, m2k) = (walker_map(s, k, o), walker_map(s, 2 * k, o));
        let sw = Switch {
            dp: 0.5 * ao.first_dp,
            dir: 1.0,
            deltas: &[0.01, 0.03, 0.003, 0.1],
            distinct: 1e-6,
        };
        match arclength::switch_at_flip(&mk, &m2k, flip, &sw, &ao) {
            Ok(st) => {
                let (r, pts, f) = follow(s, 2 * k, st, false, &ao, o, progress);
                restarts.push(states(2 * k, &pts));
                out.push(r);
                flips = f;
                k *= 2;
            }
            Err(e) => {
                fails.push(start_failure(2 * k, e));
                break;
            }
        }
    }
    (out, fails, restarts)
}

/// The failure kind of a diagram value the parameter cannot take.
const BAD_PARAMETER: &str = "bad_parameter";
/// The failure kind of a diagram value with no start to walk from (no cycle, guess or walking
/// posture).
const NO_WALKING_START: &str = "no_walking_start";

impl DiagramPoint {
    /// Whether the point is one a walk with options `o` gives: a walk to the end keeps `keep`
    /// finite values, their distinct count and an end state; a failed one none of them and a
    /// known kind with its words. A points file's line edited by hand so that JSON still reads
    /// it fails this, and its value is walked again.
    pub fn plausible(&self, o: &BifurcationOptions) -> bool {
        match (&self.failure_kind, &self.failure) {
            (None, None) => {
                self.descriptors.len() == o.keep
                    && self.descriptors.iter().all(|v| v.is_finite())
                    && self.distinct == distinct(&self.descriptors, o.distinct_tol)
                    && self.end_bits.as_ref().is_some_and(|b| {
                        !b.is_empty() && b.iter().all(|u| f64::from_bits(*u).is_finite())
                    })
            }
            (Some(kind), Some(_)) => {
                self.descriptors.is_empty()
                    && self.distinct == 0
                    && self.end_bits.is_none()
                    && (Outcome::KINDS.contains(&kind.as_str())
                        || [BAD_PARAMETER, NO_WALKING_START].contains(&kind.as_str()))
            }
            _ => false,
        }
    }
}

fn distinct(values: &[f64], tol: f64) -> usize {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let mut n = 0;
    let mut last = f64::NEG_INFINITY;
    for x in v {
        if x - last > tol {
            n += 1;
            last = x;
        }
    }
    n
}

/// The walk at one value of the diagram from `start`.
fn diagram_point(
    s: &Setup,
    index: usize,
    value: f64,
    start: &State,
    o: &BifurcationOptions,
) -> DiagramPoint {
    let mut p = DiagramPoint {
        index,
        value,
        descriptors: Vec::new(),
        distinct: 0,
        failure_kind: None,
        failure: None,
        end_bits: None,
    };
    let w = match at(s.walker, s.param, value) {
        Ok(w) => w,
        Err(e) => {
            (p.failure_kind, p.failure) = (Some(e.kind), Some(e.text));
            return p;
        }
    };
    let sim = hybrid::simulate(
        &*w,
        start,
        o.transient.saturating_add(o.keep),
        &o.cycle.sim,
        false,
    );
    if !sim.outcome.is_walking() {
        p.failure_kind = Some(sim.outcome.kind().into());
        p.failure = Some(sim.outcome.to_string());
        return p;
    }
    let d0 = usize::from(!w.descriptor_names().is_empty());
    p.descriptors = sim.steps[o.transient.min(sim.steps.len())..]
        .iter()
        .map(|r| if d0 == 1 { r.descriptors[0] } else { r.pre[0] })
        .collect();
    p.distinct = distinct(&p.descriptors, o.distinct_tol);
    p.end_bits = sim
        .steps
        .last()
        .map(|r| r.post.iter().map(|v| v.to_bits()).collect());
    p
}

/// The diagram value `value` (index `index`) that has no start to walk from.
fn no_start_point(index: usize, value: f64) -> DiagramPoint {
    DiagramPoint {
        index,
        value,
        descriptors: Vec::new(),
        distinct: 0,
        failure_kind: Some(NO_WALKING_START.into()),
        failure: Some("no start: no cycle, guess or walking posture".into()),
        end_bits: None,
    }
}

fn end_state(p: &DiagramPoint) -> Option<State> {
    let v: Vec<f64> = p
        .end_bits
        .as_ref()?
        .iter()
        .map(|b| f64::from_bits(*b))
        .collect();
    State::from_slice(&v)
}

/// Where the walk at `value` starts after a fall (or at the first value): the period-1 cycle of
/// `restarts` nearest in the parameter, else the model's guess, else the posture search.
fn restart(
    s: &Setup,
    value: f64,
    restarts: &[(f64, State)],
    o: &BifurcationOptions,
    first: bool,
) -> Option<State> {
    let near = restarts
        .iter()
        .min_by(|a, b| (a.0 - value).abs().total_cmp(&(b.0 - value).abs()))
        .map(|r| r.1);
    let guess = || {
        s.walker.guess().and_then(State::from_slice).or_else(|| {
            at(s.walker, s.param, value)
                .ok()
                .and_then(|w| posture_start(&*w, &o.cycle.sim).ok())
        })
    };
    if first {
        guess().or(near)
    } else {
        near.or_else(guess)
    }
}

/// Where the first value of a block starts: the continued cycle at `value` (Newton on P^k at
/// `value` from the branch's point nearest in the parameter) of the first branch, period 1
/// first, that reaches `value` with a stable cycle there; without a stable one the cycle of the
/// highest period found (unstable, it is left within the transient); without any, as after a
/// fall ([`restart`]).
fn block_start(
    s: &Setup,
    value: f64,
    branches: &[BranchStates],
    o: &BifurcationOptions,
    first: bool,
) -> Option<State> {
    let ao = arclength_options(s, o);
    let mut found = None;
    for b in branches {
        let (lo, hi) = b
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), r| {
                (a.min(r.0), c.max(r.0))
            });
        let near = b
            .points
            .iter()
            .min_by(|x, y| (x.0 - value).abs().total_cmp(&(y.0 - value).abs()))
            .filter(|_| lo <= value && value <= hi);
        let Some(near) = near else { continue };
        let map = walker_map(s, b.period, o);
        let x0 = DVector::from_column_slice(&near.1);
        let Ok(fp) = arclength::fixed_point(&map, &x0, value, 1.0, &ao) else {
            continue;
        };
        let Some(x) = State::from_slice(fp.x.as_slice()) else {
            continue;
        };
        if fp.stable() {
            return Some(x);
        }
        found = Some(x);
    }
    let period1 = branches.first().map_or(&[][..], |b| &b.points[..]);
    found.or_else(|| restart(s, value, period1, o, first))
}

/// The value indices of block `block` of an `n`-value grid (a work unit of a sharded run).
pub fn block_range(o: &BifurcationOptions, n: usize, block: usize) -> std::ops::Range<usize> {
    let b = o.block.max(1);
    (block * b).min(n)..((block + 1) * b).min(n)
}

/// Number of blocks of an `n`-value grid.
pub fn blocks(o: &BifurcationOptions, n: usize) -> usize {
    n.div_ceil(o.block.max(1))
}

/// The brute-force diagram over the blocks `owned` accepts (by block index), in grid order.
/// `known(index, value)` gives a point finished by an earlier run (it is reused, not
/// recomputed); `done(point, computed)` receives every point in grid order.
pub fn diagram(
    s: &Setup,
    branches: &[BranchStates],
    o: &BifurcationOptions,
    owned: &dyn Fn(usize) -> bool,
    known: &dyn Fn(usize, f64) -> Option<DiagramPoint>,
    done: &mut dyn FnMut(&DiagramPoint, bool),
    progress: &dyn Progress,
) -> Vec<DiagramPoint> {
    let n = s.values.len();
    let restarts = branches.first().map_or(&[][..], |b| &b.points[..]);
    let units: Vec<usize> = (0..blocks(o, n)).filter(|b| owned(*b)).collect();
    let total: usize = units.iter().map(|b| block_range(o, n, *b).len()).sum();
    let mut out: Vec<DiagramPoint> = Vec::with_capacity(total);
    for b in units {
        let range = block_range(o, n, b);
        let first = range.start;
        for i in range {
            progress.at("brute-force diagram", out.len() as u64, total as u64);
            let v = s.values[i];
            if let Some(p) = known(i, v) {
                done(&p, false);
                out.push(p);
                continue;
            }
            let start = if i == first {
                block_start(s, v, branches, o, i == 0)
            } else {
                out.last()
                    .and_then(end_state)
                    .or_else(|| restart(s, v, restarts, o, false))
            };
            let p = match start {
                Some(x) => diagram_point(s, i, v, &x, o),
                None => no_start_point(i, v),
            };
            done(&p, true);
            out.push(p);
        }
    }
    progress.at("brute-force diagram", total as u64, total as u64);
    out
}

/// The branches, then the brute-force diagram over the blocks `owned` accepts (nothing for an
/// empty grid); `known` and `done` as for [`diagram`].
pub fn run(
    s: &Setup,
    o: &BifurcationOptions,
    owned: &dyn Fn(usize) -> bool,
    known: &dyn Fn(usize, f64) -> Option<DiagramPoint>,
    done: &mut dyn FnMut(&DiagramPoint, bool),
    progress: &dyn Progress,
) -> Bifurcation {
    if s.values.is_empty() {
        return Bifurcation {
            descriptor: descriptor_name(s.walker).into(),
            branches: Vec::new(),
            start_failures: Vec::new(),
            diagram: Vec::new(),
        };
    }
    let (branches, start_failures, restarts) = branches(s, o, progress);
    let diagram = diagram(s, &restarts, o, owned, known, done, progress);
    Bifurcation {
        descriptor: descriptor_name(s.walker).into(),
        branches,
        start_failures,
        diagram,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every failed value the diagram writes is one it reads back (a point refused as
    /// implausible is walked again, and a shard's merge would never complete).
    #[test]
    fn a_value_without_a_start_or_with_a_bad_parameter_is_plausible_as_written() {
        let o = BifurcationOptions::default();
        assert!(no_start_point(3, 0.1).plausible(&o));
        // As `diagram_point` writes a value `at` refuses (its kind is `at`'s).
        let p = DiagramPoint {
            failure_kind: Some(BAD_PARAMETER.into()),
            failure: Some("gamma = 2: outside its range".into()),
            ..no_start_point(3, 0.1)
        };
        assert!(p.plausible(&o));
        // A kind no run writes is not.
        let p = DiagramPoint {
            failure_kind: Some("flew_away".into()),
            ..no_start_point(3, 0.1)
        };
        assert!(!p.plausible(&o));
    }

    #[test]
    fn blocks_cover_the_grid_once_in_order() {
        let o = |block| BifurcationOptions {
            block,
            ..BifurcationOptions::default()
        };
        assert_eq!(blocks(&o(16), 0), 0);
        assert_eq!(blocks(&o(16), 16), 1);
        assert_eq!(blocks(&o(16), 33), 3);
        assert_eq!(block_range(&o(16), 33, 2), 32..33);
        // A block size of 0 is read as 1 (the command line refuses it).
        assert_eq!(blocks(&o(0), 3), 3);
        for (b, n) in [(1, 5), (4, 15), (16, 63), (100, 7)] {
            let all: Vec<usize> = (0..blocks(&o(b), n))
                .flat_map(|k| block_range(&o(b), n, k))
                .collect();
            assert_eq!(all, (0..n).collect::<Vec<_>>(), "block {b}, {n} values");
        }
    }
}
