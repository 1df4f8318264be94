//! Limit cycles: fixed points of the Poincaré map on the post-impact section and their multipliers.
//!
//! P(x+) is the post-impact state after one step ([`crate::hybrid::step`]); a period-k cycle is a
//! fixed point of P^k. On the section the post-impact coordinates are tied together by the impact
//! posture, so DP has a structurally zero direction; Newton therefore runs on F(x) = P^k(x) - x over
//! all 2n components with a least-squares (SVD pseudo-inverse) step, and the Jacobian is taken by
//! central differences. Multipliers are the eigenvalues of DP^k at the fixed point, all reported; the
//! structural ones are ~0 and do not affect `stable = max |lambda| < 1`.

pub mod arclength;
pub mod bifurcation;
mod continuation;
mod let_through;
mod normal_force;
mod sampled;
mod spokes;
mod springs;

pub use continuation::{
    continue_cycle, cycle_at_model_values, cycle_by_continuation, cycle_by_continuation_reporting,
    ContinuationOptions,
};
pub use let_through::{let_through_ahead, LetThrough};
pub use normal_force::{min_normal_force, NormalForceMin, SAMPLE as NORMAL_FORCE_SAMPLE, TOTAL};
pub use spokes::{ground_forces, leg_forces, spoke_forces, AtTime, GroundForces, SpokeForces};
pub use springs::{spring_compressions, SpringCompression};

use crate::hybrid::{self, Options, Outcome, StepOutcome};
use crate::model::{State, Walker};
use nalgebra::{DMatrix, DVector};

/// Settings of the fixed-point search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleOptions {
    /// Simulation settings of every map evaluation.
    pub sim: Options,
    /// Period k (P^k).
    pub period: usize,
    /// Converged when |P^k(x) - x|_inf is below this.
    pub tol: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Relative central-difference step: h_i = fd_step * max(1, |x_i|).
    pub fd_step: f64,
}

impl Default for CycleOptions {
    fn default() -> Self {
        Self {
            sim: Options::default(),
            period: 1,
            tol: 1e-10,
            max_iterations: 40,
            fd_step: 1e-6,
        }
    }
}

/// A converged cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleResult {
    /// Period k: the number of steps in the cycle.
    pub period: usize,
    /// Post-impact state `[q; q']` on the section (the fixed point).
    pub section: State,
    /// Sum of the k steps' periods \[s\].
    pub step_period: f64,
    /// Sum of the k steps' lengths along the slope \[m\].
    pub step_length: f64,
    /// step_length / step_period [m/s].
    pub speed: f64,
    /// Descriptors at the first heel strike of the cycle (e.g. alpha \[rad\]).
    pub descriptors: Vec<f64>,
    /// Eigenvalues of DP^k at the fixed point, (re, im), largest modulus first; for a
    /// conservative model ([`Walker::cycle_energy`]) without the energy's own multiplier.
    pub multipliers: Vec<(f64, f64)>,
    /// A conservative model's multiplier along the energy (1 up to the differences' error:
    /// `H(P(x)) = H(x)` makes grad H a left eigenvector of DP with eigenvalue 1), kept apart
    /// from the others, which decide stability on the energy level. `None` otherwise.
    pub energy_multiplier: Option<(f64, f64)>,
    /// DP^k at the fixed point (central differences, [`jacobian`], on the map integrated more
    /// tightly than the cycle: `multiplier_options`), whose eigenvalues are the multipliers.
    pub jacobian: DMatrix<f64>,
    /// Whether every multiplier lies inside the unit circle (max |lambda| < 1).
    pub stable: bool,
    /// |P^k(x*) - x*|_inf, in state units (rad or m, then per s); for a conservative model the
    /// larger of it and the relative energy error |H(x*) - E| / max(|E|, 1 J).
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Why no cycle was found.
#[derive(Clone, Debug, PartialEq)]
pub enum CycleError {
    /// Newton stopped without reaching the tolerance.
    NotConverged {
        /// |P^k(x) - x|_inf at the last accepted iterate, in state units (rad or m, then per s).
        residual: f64,
        /// Newton iterations taken.
        iterations: usize,
    },
    /// The map could not be evaluated: the walker did not complete the step(s).
    Fell(Outcome),
    /// The multi-start search found no walking run.
    NoWalkingStart {
        /// Number of starting states run.
        tried: usize,
        /// How most of the runs ended (kind and one example), when any was run.
        commonest: Option<(usize, Outcome)>,
    },
    /// The Poincare map or its Jacobian has a NaN or infinite entry (parameters far outside
    /// the model's scale, such as a length of 1e155 m): no linear algebra is attempted on it.
    NotFinite {
        /// Newton iterations taken before it.
        iterations: usize,
    },
    /// Continuation from the model's own parameter values stopped at `fraction` of the way (0 to
    /// 1) to the requested values.
    Continuation {
        /// Share of the way reached, 0 to 1.
        fraction: f64,
        /// Why the continuation stopped.
        reason: String,
    },
}

impl std::fmt::Display for CycleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CycleError::NotConverged {
                residual,
                iterations,
            } => write!(
                f,
                "the fixed-point search did not converge: residual {residual:.3e} after {iterations} iterations"
            ),
            CycleError::Fell(o) => write!(f, "the walker does not complete the cycle: {o}"),
            CycleError::NoWalkingStart { tried: 0, .. } => write!(
                f,
                "no starting state could be made: none of the impact-posture states reached the model's section"
            ),
            CycleError::NoWalkingStart { tried, commonest } => {
                write!(f, "none of {tried} starting states gave a walking run")?;
                match commonest {
                    Some((n, o)) => write!(f, " ({n} of them ended so: {o})"),
                    None => Ok(()),
                }
            }
            CycleError::Continuation { fraction, reason } => write!(
                f,
                "continuation from the model's own parameter values stopped {:.1}% of the way to the requested ones: {reason}",
                100.0 * fraction
            ),
            CycleError::NotFinite { iterations } => write!(
                f,
                "the Poincare map or its Jacobian is not finite (NaN or infinite) after {iterations} iterations: check the parameters' values"
            ),
        }
    }
}

impl std::error::Error for CycleError {}

/// P^k(x) with the total time and length, or the outcome that stopped it.
pub fn poincare(
    w: &dyn Walker,
    x: &State,
    period: usize,
    opts: &Options,
) -> Result<(State, f64, f64), Outcome> {
    poincare_first(w, x, period, opts).map(|(y, t, len, _)| (y, t, len))
}

/// [`poincare`], also giving the pre-impact state of the first step (its descriptors are the
/// cycle's).
fn poincare_first(
    w: &dyn Walker,
    x: &State,
    period: usize,
    opts: &Options,
) -> Result<(State, f64, f64, State), Outcome> {
    let (mut y, mut t, mut len, mut first) = (*x, 0.0, 0.0, *x);
    for k in 0..period {
        match hybrid::step(w, &y, opts) {
            StepOutcome::Strike {
                t: dt,
                pre,
                post,
                step_length,
                ..
            } => {
                if k == 0 {
                    first = pre;
                }
                y = post;
                t += dt;
                len += step_length;
            }
            o => return Err(Outcome::of_step(w, k, &o).unwrap_or(Outcome::Walking)),
        }
    }
    Ok((y, t, len, first))
}

fn residual(a: &State, b: &State) -> f64 {
    a.iter()
        .zip(b.iter())
        .fold(0.0_f64, |m, (u, v)| m.max((u - v).abs()))
}

fn with(x: &State, i: usize, v: f64) -> State {
    let mut y = *x;
    y[i] = v;
    y
}

/// Central-difference Jacobian of P^k at x.
pub fn jacobian(
    w: &dyn Walker,
    x: &State,
    period: usize,
    opts: &Options,
    fd_step: f64,
) -> Result<DMatrix<f64>, Outcome> {
    let n = x.len();
    let mut j = DMatrix::zeros(n, n);
    for i in 0..n {
        let xi = x[i];
        let h = fd_step * xi.abs().max(1.0);
        let (yp, _, _) = poincare(w, &with(x, i, xi + h), period, opts)?;
        let (ym, _, _) = poincare(w, &with(x, i, xi - h), period, opts)?;
        for r in 0..n {
            j[(r, i)] = (yp[r] - ym[r]) / (2.0 * h);
        }
    }
    Ok(j)
}

/// Eigenvalues of a square matrix, largest modulus first.
pub fn eigenvalues(j: &DMatrix<f64>) -> Vec<(f64, f64)> {
    let mut ev: Vec<(f64, f64)> = j
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    ev.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
    ev
}

/// Newton with a pseudo-inverse step on F(x) = P^k(x) - x from `guess`.
pub fn find_cycle(
    w: &dyn Walker,
    guess: &State,
    opts: &CycleOptions,
) -> Result<CycleResult, CycleError> {
    let fp = fixed_point(w, guess, opts)?;
    describe_cycle(w, &fp, opts)
}

/// A converged fixed point of P^k: the section state, |P^k(x) - x|_inf and Newton's iterations,
/// with what the map's evaluation there gave: the k steps' total time \[s\] and length \[m\]
/// and the first step's pre-impact state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedPoint {
    /// Post-impact state `[q; q']` on the section (the fixed point).
    pub section: State,
    /// |P^k(x) - x|_inf at the fixed point, in state units (rad or m, then per s); for a
    /// conservative model the larger of it and the relative energy error.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Total time of the k steps \[s\].
    pub step_period: f64,
    /// Total length of the k steps along the slope \[m\].
    pub step_length: f64,
    /// Pre-impact state `[q; q']` of the first step (rad or m, then per s).
    pub first_pre: State,
    /// P^k(section), the map's value there, whose difference from `section` is the residual.
    pub image: State,
}

/// Newton's iteration of [`find_cycle`] alone: the fixed point, without its multipliers (for a
/// caller that may discard it, such as a period-2 search that returned the period-1 cycle).
pub fn fixed_point(
    w: &dyn Walker,
    guess: &State,
    opts: &CycleOptions,
) -> Result<FixedPoint, CycleError> {
    fixed_point_away_from(w, guess, opts, None).map(|fp| fp.expect("no point to avoid"))
}

/// [`fixed_point`], stopping with `Ok(None)` as soon as Newton's iterate is within `avoid.1` of
/// the state `avoid.0` with a residual below the same distance: it is then converging to that
/// known fixed point (a period-2 search returning the period-1 cycle), whose multipliers would
/// be wasted work.
pub fn fixed_point_away_from(
    w: &dyn Walker,
    guess: &State,
    opts: &CycleOptions,
    avoid: Option<(&State, f64)>,
) -> Result<Option<FixedPoint>, CycleError> {
    let near = |x: &State, res: f64| avoid.is_some_and(|(a, r)| res < r && residual(x, a) < r);
    let k = opts.period.max(1);
    let n = guess.len();
    let mut x = *guess;
    let (mut px, mut t, mut len, mut pre) =
        poincare_first(w, &x, k, &opts.sim).map_err(CycleError::Fell)?;
    let mut res = total_residual(w, &px, &x);
    let mut it = 0;
    while res >= opts.tol && it < opts.max_iterations {
        it += 1;
        let dp = jacobian(w, &x, k, &opts.sim, opts.fd_step).map_err(CycleError::Fell)?;
        let Some(dx) = newton_step(w, &x, &px, &dp, opts.fd_step, it)? else {
            break;
        };
        // Damped step: halve until the residual decreases (or the map can be evaluated).
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..12 {
            let mut xn = x;
            for i in 0..n {
                xn[i] -= lambda * dx[i];
            }
            if let Ok((pn, tn, ln, fpre)) = poincare_first(w, &xn, k, &opts.sim) {
                let rn = total_residual(w, &pn, &xn);
                if rn < res {
                    x = xn;
                    (px, t, len, pre) = (pn, tn, ln, fpre);
                    res = rn;
                    accepted = true;
                    if near(&x, res) {
                        return Ok(None);
                    }
                    break;
                }
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if res >= opts.tol {
        return Err(CycleError::NotConverged {
            residual: res,
            iterations: it,
        });
    }
    Ok(Some(FixedPoint {
        section: x,
        residual: res,
        iterations: it,
        step_period: t,
        step_length: len,
        first_pre: pre,
        image: px,
    }))
}

/// The energy a conservative model's cycle holds, and the scale its error is taken relative to
/// (so that it weighs like the state's residual): its file names it, one more equation
/// H(x) = E, as its cycles form a family by energy. `None` for other models.
fn energy_pin(w: &dyn Walker) -> Option<(f64, f64)> {
    w.cycle_energy().map(|e| (e, e.abs().max(1.0)))
}

/// (H(x) - E) / scale for a conservative model ([`energy_pin`]), 0 otherwise.
fn energy_error(w: &dyn Walker, x: &State) -> f64 {
    match energy_pin(w) {
        Some((e, scale)) => {
            let [kin, pot] = w.phase_energy(w.section_phase(), x.as_ref());
            (kin + pot - e) / scale
        }
        None => 0.0,
    }
}

/// Newton's residual at x with P^k(x) = px: |P^k(x) - x|_inf, and for a conservative model the
/// larger of it and the relative energy error.
fn total_residual(w: &dyn Walker, px: &State, x: &State) -> f64 {
    residual(px, x).max(energy_error(w, x).abs())
}

/// The least-squares Newton step dx on F(x) = P^k(x) - x (and H(x) - E for a conservative
/// model) from the Jacobian `dp` of P^k at x: x - dx is the next iterate. `None` where the
/// pseudo-inverse cannot be formed; `iterations` is what a non-finite error reports.
fn newton_step(
    w: &dyn Walker,
    x: &State,
    px: &State,
    dp: &DMatrix<f64>,
    fd_step: f64,
    iterations: usize,
) -> Result<Option<DVector<f64>>, CycleError> {
    let n = x.len();
    let pinned = energy_pin(w).is_some();
    let rows = n + usize::from(pinned);
    let mut df = DMatrix::<f64>::zeros(rows, n);
    df.view_mut((0, 0), (n, n))
        .copy_from(&(dp - DMatrix::<f64>::identity(n, n)));
    let mut f = DVector::from_iterator(rows, (0..n).map(|i| px[i] - x[i]).chain([0.0]).take(rows));
    if pinned {
        // The energy's gradient by central differences (no map evaluation).
        for i in 0..n {
            let h = fd_step * x[i].abs().max(1.0);
            let (ep, em) = (
                energy_error(w, &with(x, i, x[i] + h)),
                energy_error(w, &with(x, i, x[i] - h)),
            );
            df[(n, i)] = (ep - em) / (2.0 * h);
        }
        f[n] = energy_error(w, x);
    }
    // An SVD of a matrix with NaN entries does not terminate.
    if !df.iter().chain(f.iter()).all(|v| v.is_finite()) {
        return Err(CycleError::NotFinite { iterations });
    }
    let svd = df.svd(true, true);
    let smax = svd.singular_values.max();
    Ok(svd.solve(&f, 1e-9 * smax.max(1e-300)).ok())
}

/// The cycle through a converged fixed point: its period and length, multipliers (eigenvalues
/// of the central-difference Jacobian of P^k there, on the map integrated 100 times more
/// tightly: `multiplier_options`) and descriptors at the first strike; one more Newton step
/// with that Jacobian first (`polished`).
pub fn describe_cycle(
    w: &dyn Walker,
    fp: &FixedPoint,
    opts: &CycleOptions,
) -> Result<CycleResult, CycleError> {
    let k = opts.period.max(1);
    // The multipliers' Jacobian on the map integrated more tightly (where that map can be
    // evaluated): their error is the integration's, not the differences'.
    let finite = |j: &DMatrix<f64>| j.iter().all(|v| v.is_finite());
    let dp = match jacobian(
        w,
        &fp.section,
        k,
        &multiplier_options(&opts.sim),
        opts.fd_step,
    ) {
        Ok(dp) if finite(&dp) => dp,
        _ => jacobian(w, &fp.section, k, &opts.sim, opts.fd_step).map_err(CycleError::Fell)?,
    };
    if !finite(&dp) {
        return Err(CycleError::NotFinite {
            iterations: fp.iterations,
        });
    }
    let fp = polished(w, fp, &dp, k, opts).unwrap_or(*fp);
    let (x, res, it) = (fp.section, fp.residual, fp.iterations);
    let (step_period, step_length) = (fp.step_period, fp.step_length);
    let mut multipliers = eigenvalues(&dp);
    // A conservative map has the multiplier 1 along the energy: it neither grows nor decays
    // there, and says nothing about stability on the energy level.
    let energy_multiplier = match w.cycle_energy() {
        Some(_) if !multipliers.is_empty() => {
            let near_one = |m: &(f64, f64)| (m.0 - 1.0).hypot(m.1);
            let i = (0..multipliers.len())
                .min_by(|&a, &b| near_one(&multipliers[a]).total_cmp(&near_one(&multipliers[b])))
                .expect("not empty");
            Some(multipliers.remove(i))
        }
        _ => None,
    };
    let jacobian = dp;
    let stable = multipliers.iter().all(|(re, im)| re.hypot(*im) < 1.0);
    let mut descriptors = vec![0.0; w.descriptor_names().len()];
    w.descriptors(&fp.first_pre, &mut descriptors);
    Ok(CycleResult {
        period: k,
        section: x,
        step_period,
        step_length,
        speed: step_length / step_period,
        descriptors,
        multipliers,
        energy_multiplier,
        jacobian,
        stable,
        residual: res,
        iterations: it,
    })
}

/// How much tighter than the cycle's own the map is integrated for the multipliers' Jacobian.
const MULTIPLIER_TIGHTER: f64 = 100.0;
/// The tightest relative tolerance it is taken at (a tolerance the caller asks for below it is
/// kept): below it DOP853's steps gain little over their rounding.
const MULTIPLIER_RTOL_FLOOR: f64 = 1e-13;

/// The simulation settings of the multipliers' Jacobian: `sim` with both tolerances divided by
/// [`MULTIPLIER_TIGHTER`], the relative one no lower than [`MULTIPLIER_RTOL_FLOOR`] (or `sim`'s
/// own, if lower).
///
/// Why: the central differences of the map are as accurate as the map's derivative, which is
/// the integration's: the compass gait's multipliers at rtol 1e-10 were 1.5e-8 from an
/// independent variational computation, and 1e-9 at 1e-12, where the differences' own error
/// (a step of 1e-6) is about 1e-9. Newton's Jacobians keep the cycle's tolerance, so this costs
/// the 2n map evaluations of one Jacobian, each about 1.5 times as many steps.
fn multiplier_options(sim: &Options) -> Options {
    let rtol = (sim.rtol / MULTIPLIER_TIGHTER).max(MULTIPLIER_RTOL_FLOOR.min(sim.rtol));
    let scale = if sim.rtol > 0.0 { rtol / sim.rtol } else { 1.0 };
    Options {
        rtol,
        atol: sim.atol * scale,
        ..*sim
    }
}

/// One more Newton step from the fixed point `fp` with the Jacobian `dp` just taken there for
/// its multipliers (one map evaluation, no new differences), where it lowers the residual; `None`
/// where it does not.
///
/// Newton stops as soon as the residual is below `tol` (1e-10 by default), which can leave the
/// point about that far from the map's own fixed point whatever the integrator's tolerance: with
/// no iteration at all where the guess was already that close (the rimless wheel's, 5.7e-11 from
/// the exact cycle at any `--rtol`; an independent check found the simplest walker's likewise
/// held at 10.5 digits). After this step the point is the map's fixed point to about rounding, so
/// its error is the integration's and follows `--rtol`.
fn polished(
    w: &dyn Walker,
    fp: &FixedPoint,
    dp: &DMatrix<f64>,
    k: usize,
    opts: &CycleOptions,
) -> Option<FixedPoint> {
    let x = fp.section;
    let dx = newton_step(w, &x, &fp.image, dp, opts.fd_step, fp.iterations).ok()??;
    let mut xn = x;
    for (i, d) in dx.iter().enumerate() {
        xn[i] -= d;
    }
    let (image, step_period, step_length, first_pre) = poincare_first(w, &xn, k, &opts.sim).ok()?;
    let residual = total_residual(w, &image, &xn);
    (residual < fp.residual).then_some(FixedPoint {
        section: xn,
        residual,
        iterations: fp.iterations,
        step_period,
        step_length,
        first_pre,
        image,
    })
}

/// Multi-start: simulate `steps` steps from each start and return the last post-impact state of the
/// first walking run.
pub fn walking_start(
    w: &dyn Walker,
    starts: &[State],
    steps: usize,
    opts: &Options,
) -> Result<State, CycleError> {
    // How the failed runs ended, by kind: (count, first example).
    let mut ends: Vec<(&'static str, usize, Outcome)> = Vec::new();
    for s in starts {
        let sim = hybrid::simulate(w, s, steps, opts, false);
        if sim.outcome.is_walking() {
            if let Some(r) = sim.steps.last() {
                return Ok(r.post);
            }
        }
        let kind = sim.outcome.kind();
        match ends.iter_mut().find(|e| e.0 == kind) {
            Some(e) => e.1 += 1,
            None => ends.push((kind, 1, sim.outcome)),
        }
    }
    let commonest = ends.into_iter().max_by_key(|e| e.1).map(|(_, n, o)| (n, o));
    Err(CycleError::NoWalkingStart {
        tried: starts.len(),
        commonest,
    })
}

/// Starting states for the multi-start search: `base` and perturbations of its velocities by
/// factors 0.5 .. 2.
/// A walking post-impact state found without any guess: pre-impact states at the impact posture
/// for a grid of descriptor values (0.05 to 0.7) and velocities (stance rate 0.5 to 3 per s, the
/// others -2 to 1 times the stance rate), through the impact map, then a few steps of simulation; the
/// first that keeps walking for 30 steps wins.
pub fn posture_start(w: &dyn Walker, opts: &Options) -> Result<State, CycleError> {
    let nd = w.descriptor_names().len();
    let dof = w.dof();
    let Some(mut x) = State::zeros(dof) else {
        return Err(CycleError::NoWalkingStart {
            tried: 0,
            commonest: None,
        });
    };
    let mut starts = Vec::new();
    for d in [0.3, 0.2, 0.4, 0.1, 0.5, 0.05, 0.6, 0.7] {
        w.posture(&vec![d; nd], &mut x[..dof]);
        for rate in [1.0, 2.0, 0.5, 3.0] {
            for ratio in [0.5, 1.0, 0.0, -0.5, -1.0, -2.0] {
                let mut s = x;
                for j in dof..2 * dof {
                    s[j] = if j == dof { rate } else { rate * ratio };
                }
                let mut post = s;
                w.impact(&s, &mut post);
                // On to the model's section when it lies inside the step.
                if let Ok(x) = hybrid::to_section(w, &post, opts) {
                    starts.push(x);
                }
            }
        }
    }
    walking_start(w, &starts, 30, opts)
}

/// Starts around `base`: itself, then for each factor 0.8, 1.25, 0.5, 1.5 and 2 each velocity
/// component scaled by it alone and all velocities scaled by it together (the configuration kept).
pub fn perturbed_starts(base: &State) -> Vec<State> {
    let dof = base.dof();
    let mut v = vec![*base];
    for f in [0.8, 1.25, 0.5, 1.5, 2.0] {
        for j in dof..2 * dof {
            let mut s = *base;
            s[j] *= f;
            v.push(s);
        }
        let mut s = *base;
        for j in dof..2 * dof {
            s[j] *= f;
        }
        v.push(s);
    }
    v
}

/// Search from `guess` directly, and if that fails, from the end of a multi-start walking run.
pub fn search_cycle(
    w: &dyn Walker,
    guess: &State,
    opts: &CycleOptions,
) -> Result<CycleResult, CycleError> {
    match find_cycle(w, guess, opts) {
        Ok(c) => Ok(c),
        Err(first) => {
            let starts = perturbed_starts(guess);
            match walking_start(w, &starts, 30, &opts.sim) {
                Ok(s) => find_cycle(w, &s, opts),
                Err(_) => Err(first),
            }
        }
    }
}
