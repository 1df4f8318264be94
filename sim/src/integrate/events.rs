//! Guards, arming after a reset, and event location on the dense output.
//!
//! An event is a guard g_i(t, y) crossing zero in its direction. Within an
//! accepted step the guards are sampled at `samples_per_step` equally spaced
//! points of the continuous extension (the step end uses y_new itself), so a
//! guard that dips below zero and comes back inside one step is caught as
//! long as a sub-sample lands in the dip. A bracketed crossing is refined
//! on the same continuous extension ([`locate`]: from the root of the
//! guard's cubic interpolant, by secant steps kept inside the bracket, with
//! bisection as the fallback); the step is never re-integrated.

use super::crossing::Cubic;
use super::state::{max_abs, OdeState};

/// Most guards a `Guards` implementation may declare (the size of `Arming`).
pub const MAX_GUARDS: usize = 32;

/// Default relative clearance used by `Arming::after_reset`.
pub const DEFAULT_CLEARANCE: f64 = 1e-9;

/// Iteration cap of the root refinement (it normally stops far earlier).
const MAX_REFINE_ITERS: usize = 200;

/// Crossing direction that triggers a guard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From positive to zero or negative.
    Falling,
    /// From negative to zero or positive.
    Rising,
    /// Either of the above.
    Either,
}

impl Direction {
    /// Whether going from `prev` to `cur` is a crossing in this direction.
    /// The start value must be strictly off zero: a guard sitting exactly at
    /// zero has not yet "come from" a side.
    pub fn crosses(self, prev: f64, cur: f64) -> bool {
        let falling = prev > 0.0 && cur <= 0.0;
        let rising = prev < 0.0 && cur >= 0.0;
        match self {
            Direction::Falling => falling,
            Direction::Rising => rising,
            Direction::Either => falling || rising,
        }
    }

    /// The sign that turns a guard firing this way into one firing falling: 1 for `Falling`,
    /// -1 for `Rising`, none for `Either`.
    #[inline(always)]
    pub(crate) fn falling_side(self) -> Option<f64> {
        match self {
            Direction::Falling => Some(1.0),
            Direction::Rising => Some(-1.0),
            Direction::Either => None,
        }
    }

    /// The direction with the triggering and the non-triggering sides exchanged.
    pub fn opposite(self) -> Self {
        match self {
            Direction::Falling => Direction::Rising,
            Direction::Rising => Direction::Falling,
            Direction::Either => Direction::Either,
        }
    }

    /// Whether `value` lies on the non-triggering side by more than
    /// `threshold` (for `Either`: away from zero by more than `threshold`).
    pub fn cleared(self, value: f64, threshold: f64) -> bool {
        match self {
            Direction::Falling => value > threshold,
            Direction::Rising => value < -threshold,
            Direction::Either => value.abs() > threshold,
        }
    }
}

/// Scalar guard functions g_i(t, y); an event is g_i crossing zero in its direction.
///
/// All guards are evaluated together, once per sample: the guards of a walker are the heights of
/// its contacts, which share their sines and cosines, so one call for all of them costs about as
/// much as one for a single guard.
pub trait Guards<S: OdeState> {
    /// Number of guards (at most `MAX_GUARDS`).
    fn count(&self) -> usize;
    /// g_i(t, y) for every guard into `out[i]` (`out.len() == count()`). Must not allocate; a
    /// non-finite value stops the solve.
    fn values(&self, t: f64, y: &S, out: &mut [f64]);
    /// Direction in which guard `i` fires.
    fn direction(&self, i: usize) -> Direction;
    /// g_i(t, y) of guard `i` alone: what the root refinement of a crossing of that guard
    /// evaluates. The default takes it from [`Guards::values`]; an implementation whose guards
    /// can be evaluated one at a time for less (one contact's sines) overrides it.
    fn value(&self, i: usize, t: f64, y: &S) -> f64 {
        let m = self.count().min(MAX_GUARDS);
        let mut g = [f64::NAN; MAX_GUARDS];
        self.values(t, y, &mut g[..m]);
        g.get(i).copied().unwrap_or(f64::NAN)
    }
    /// The right-hand side f(t, y) into `dy`, every guard value into `out` and every guard's
    /// time rate dg_i/dt into `rates`, in one call that shares what they have in common (a
    /// walker's flow, contact heights and their rates use the same sines and cosines). The
    /// integrator calls it where it evaluates f at a step's start and end points, so the guard
    /// samples there cost nothing extra, and with the rates it interpolates each guard across the
    /// step (the private `crossing` module) instead of sampling it at fixed points. `dy` must be
    /// exactly what the `Ode` passed with these guards writes. Returns `false` (the default) when
    /// this set of guards does not offer it; the integrator then calls the `Ode` and
    /// [`Guards::values`], and samples each step at `samples_per_step` points.
    fn rhs_and_values(
        &self,
        _t: f64,
        _y: &S,
        _dy: &mut S,
        _out: &mut [f64],
        _rates: &mut [f64],
    ) -> bool {
        false
    }
}

/// No guards: integrate to `t_end`.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGuards;

impl<S: OdeState> Guards<S> for NoGuards {
    fn count(&self) -> usize {
        0
    }
    fn values(&self, _t: f64, _y: &S, _out: &mut [f64]) {}
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }
}

/// Which guards may fire, plus the clearance threshold a disarmed guard must
/// pass (to its non-triggering side) before it is armed. Fixed size, `Copy`.
///
/// Rule: a guard is not re-armed right after a reset until it has cleared.
/// A guard that starts at (or within the threshold of) zero, or on its
/// triggering side, is disarmed; during the solve it becomes armed at the
/// first sample where its value is on the non-triggering side by more than
/// the threshold, and only crossings after that sample count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arming {
    bits: u32,
    threshold: f64,
}

impl Arming {
    /// Every guard armed (a fresh start, not a reset).
    pub fn all() -> Self {
        Self {
            bits: u32::MAX,
            threshold: 0.0,
        }
    }

    /// No guard armed; each arms once strictly on its non-triggering side.
    pub fn none() -> Self {
        Self {
            bits: 0,
            threshold: 0.0,
        }
    }

    /// Arming after a reset at (t, y), with the default relative clearance
    /// `DEFAULT_CLEARANCE`: see `after_reset_with`.
    pub fn after_reset<S: OdeState, G: Guards<S> + ?Sized>(guards: &G, t: f64, y: &S) -> Self {
        Self::after_reset_with(guards, t, y, DEFAULT_CLEARANCE)
    }

    /// [`Arming::after_reset`] at a state `y` with each guard's test left to the solve that
    /// starts there: no guard armed yet, the threshold that of `after_reset`. A solve arms every
    /// guard that is cleared at its start point from the guard values it takes there anyway (with
    /// the flow, [`Guards::rhs_and_values`]), so a solve started with this arms exactly the guards
    /// `after_reset` would, without evaluating the guards a second time.
    pub fn after_reset_in_solve<S: OdeState>(y: &S) -> Self {
        Self {
            bits: 0,
            threshold: DEFAULT_CLEARANCE * max_abs(y).max(1.0),
        }
    }

    /// Arming after a reset at (t, y): the threshold is
    /// `clearance * max(1, max_i |y_i|)` (guards are assumed to be of the
    /// order of the state), and guard i is armed iff g_i(t, y) is already on
    /// its non-triggering side by more than it.
    pub fn after_reset_with<S: OdeState, G: Guards<S> + ?Sized>(
        guards: &G,
        t: f64,
        y: &S,
        clearance: f64,
    ) -> Self {
        let threshold = clearance * max_abs(y).max(1.0);
        let mut a = Self { bits: 0, threshold };
        let m = guards.count().min(MAX_GUARDS);
        let mut g = [0.0; MAX_GUARDS];
        guards.values(t, y, &mut g[..m]);
        for (i, &gi) in g.iter().enumerate().take(m) {
            a.set(i, guards.direction(i).cleared(gi, threshold));
        }
        a
    }

    /// Whether guard `i` is armed (false for `i >= MAX_GUARDS`).
    pub fn is_armed(&self, i: usize) -> bool {
        i < MAX_GUARDS && self.bits & (1 << i) != 0
    }

    /// Arm or disarm guard `i` (ignored for `i >= MAX_GUARDS`).
    pub fn set(&mut self, i: usize, armed: bool) {
        if i < MAX_GUARDS {
            if armed {
                self.bits |= 1 << i;
            } else {
                self.bits &= !(1 << i);
            }
        }
    }

    /// The armed guards (bit i: guard i).
    pub(crate) fn bits(&self) -> u32 {
        self.bits
    }

    /// Clearance a disarmed guard must pass before it is armed.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }
}

/// The continuous extension of an accepted step, as the event scan sees it (DOPRI5's order-4
/// or DOP853's order-7 dense output).
pub trait DenseOutput<S> {
    /// State at fraction `theta` in [0, 1] of the step: the step's y_new itself at θ = 1.
    fn state_at(&self, theta: f64) -> S;
    /// Guard values and rates at y_new (or, before the first step, at its start), when they were
    /// computed together with f there ([`Guards::rhs_and_values`]); the scan then takes them as
    /// the step end's sample and interpolates with the rates.
    fn guards_new(&self) -> Option<(&[f64; MAX_GUARDS], &[f64; MAX_GUARDS])>;
}

/// Time span of an accepted step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepSpan {
    pub t: f64,
    pub h: f64,
    /// Exactly the step end (t_end on a clipped last step).
    pub t_new: f64,
}

impl StepSpan {
    /// Time at fraction `theta` of the step (exactly `t_new` at θ = 1).
    pub fn time(&self, theta: f64) -> f64 {
        if theta >= 1.0 {
            self.t_new
        } else {
            self.t + theta * self.h
        }
    }
}

/// Outcome of scanning one accepted step for events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Scan {
    Quiet,
    Event { guard: usize, theta: f64 },
    NonFinite { t: f64 },
}

/// The guards' values and rates at the start of the step being scanned, updated to its end.
pub(crate) struct GuardTrack<'a> {
    pub values: &'a mut [f64; MAX_GUARDS],
    pub rates: &'a mut [f64; MAX_GUARDS],
    /// Whether `rates` hold the rates at the step start.
    pub rates_ok: &'a mut bool,
}

/// Most sample points in one step of the interpolating scan: the midpoint, the suspects, the end.
const MAX_SAMPLES: usize = 2 * MAX_GUARDS + 2;

/// A suspect is sampled where the guard's Hermite cubic comes within this many times its error
/// at the midpoint (plus [`SUSPECT_FLOOR`]) of zero: the cubic's error is largest near the middle
/// of the step and of that order throughout, so four times it covers it.
pub(crate) const SUSPECT_MARGIN: f64 = 4.0;

/// Absolute part of the suspect margin, in the guards' unit (metres for contact heights).
pub(crate) const SUSPECT_FLOOR: f64 = 1e-12;

/// Half-width, in step fractions, of the window around a suspect in which the true guard's
/// extremum is sought.
const SUSPECT_WINDOW: f64 = 0.1;

/// Golden-section iterations for a suspect's extremum: the window shrinks by 0.618 each, to
/// 1e-4 of the step after 20 (a dip narrower than that and shallower than the interpolation
/// error can still be missed).
const SUSPECT_ITERS: usize = 20;

/// The point of [theta - w, theta + w] (within [0, 1]) where `f` is lowest, by golden-section
/// search (f is taken as unimodal there: it is near an extremum of the guard's cubic).
fn lowest_near(mut f: impl FnMut(f64) -> f64, theta: f64, w: f64) -> f64 {
    const R: f64 = 0.618_033_988_749_894_9;
    let (mut a, mut b) = ((theta - w).max(0.0), (theta + w).min(1.0));
    let (mut c, mut d) = (b - R * (b - a), a + R * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..SUSPECT_ITERS {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - R * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    if fc < fd {
        c
    } else {
        d
    }
}

/// Scan an accepted step (dense output prepared) for the earliest event.
///
/// The sample points: where the stepper has the guards' values and rates at both ends of the
/// step (they come with the flow, [`Guards::rhs_and_values`]), the midpoint, every point where a
/// guard's cubic Hermite interpolant may reach zero ([`super::crossing`]) and the end; otherwise
/// `samples` equally spaced points. Samples are processed in time order; in the first
/// sub-interval where any armed guard crosses, every crossing guard is refined and the earliest
/// root wins (roots within `tol_t` of each other: the lowest index). `track` holds the guard
/// values (and rates) at the step start and is updated to the step end; `arming` is updated as
/// guards clear.
pub(crate) fn scan_step<S: OdeState, G: Guards<S> + ?Sized>(
    stepper: &impl DenseOutput<S>,
    guards: &G,
    span: StepSpan,
    samples: usize,
    track: &mut GuardTrack<'_>,
    arming: &mut Arming,
    tol_t: f64,
) -> Scan {
    let m = guards.count();
    let end = stepper.guards_new();
    let mut thetas = [0.0; MAX_SAMPLES];
    let mut k = 0;
    let mut mid = [0.0; MAX_GUARDS];
    let interpolate = *track.rates_ok && end.is_some();
    // The guards at the step start: `track.values` moves on with the samples, and a crossing's
    // first guess comes from the cubic between the step's ends.
    let start = if interpolate {
        *track.values
    } else {
        [0.0; MAX_GUARDS]
    };
    if let (true, Some((g1, r1))) = (interpolate, end) {
        guards.values(span.time(0.5), &stepper.state_at(0.5), &mut mid[..m]);
        thetas[k] = 0.5;
        k += 1;
        for i in 0..m {
            let (h, g0, s0) = (span.h, track.values[i], track.rates[i]);
            let p = Cubic::hermite(g0, g1[i], h * s0, h * r1[i]);
            let margin = SUSPECT_MARGIN * (mid[i] - p.at(0.5)).abs() + SUSPECT_FLOOR;
            // An armed guard may dip to its triggering side inside the step; a disarmed one (on
            // its triggering side since a reset) may come out of it and go back within the step:
            // sampled at its excursion it arms there, and the crossing after it is bracketed.
            let dir = guards.direction(i);
            let look = if arming.is_armed(i) {
                dir
            } else {
                dir.opposite()
            };
            if p.clear(look, margin + arming.threshold()) {
                continue;
            }
            for th in p
                .suspects(look, margin + arming.threshold())
                .into_iter()
                .flatten()
            {
                if k < MAX_SAMPLES - 1 {
                    // The cubic places the extremum only roughly: the true guard's extremum
                    // near it, found on the dense output, is the sample (a narrow, shallow dip
                    // can lie beside the cubic's).
                    let sign = match look {
                        Direction::Rising => -1.0,
                        _ => 1.0,
                    };
                    let value =
                        |th: f64| sign * guards.value(i, span.time(th), &stepper.state_at(th));
                    thetas[k] = lowest_near(value, th, SUSPECT_WINDOW);
                    k += 1;
                }
            }
        }
        thetas[k] = 1.0;
        k += 1;
        thetas[..k].sort_unstable_by(f64::total_cmp);
    } else {
        let samples = samples.clamp(1, MAX_SAMPLES);
        for (j, th) in thetas.iter_mut().enumerate().take(samples) {
            *th = if j + 1 == samples {
                1.0
            } else {
                (j + 1) as f64 / samples as f64
            };
        }
        k = samples;
    }
    let mut theta_a = 0.0;
    for &theta_b in &thetas[..k] {
        if theta_b <= theta_a {
            continue;
        }
        let t_b = span.time(theta_b);
        let mut cur = [0.0; MAX_GUARDS];
        match end {
            Some((g, _)) if theta_b >= 1.0 => cur[..m].copy_from_slice(&g[..m]),
            _ if interpolate && theta_b == 0.5 => cur[..m].copy_from_slice(&mid[..m]),
            _ => guards.values(t_b, &stepper.state_at(theta_b), &mut cur[..m]),
        }
        // (guard, theta, time) of the earliest root in this sub-interval.
        let mut best: Option<(usize, f64, f64)> = None;
        for (i, (p, &g)) in track.values.iter_mut().zip(&cur).enumerate().take(m) {
            if !g.is_finite() {
                return Scan::NonFinite { t: t_b };
            }
            let dir = guards.direction(i);
            if !arming.is_armed(i) {
                if dir.cleared(g, arming.threshold()) {
                    arming.set(i, true);
                }
            } else if dir.crosses(*p, g) {
                let eval = |th: f64| guards.value(i, span.time(th), &stepper.state_at(th));
                // The guard's cubic between the step's ends places the root to about its
                // interpolation error: the refinement starts there, with the cubic's slope.
                let guess = match end {
                    Some((g1, r1)) if interpolate => {
                        let c = Cubic::hermite(
                            start[i],
                            g1[i],
                            span.h * track.rates[i],
                            span.h * r1[i],
                        );
                        c.root_in(theta_a, theta_b)
                    }
                    _ => None,
                };
                let theta = locate(eval, theta_a, theta_b, *p, g, guess, span.h, tol_t);
                let t = span.time(theta);
                let earlier = match best {
                    None => true,
                    Some((_, _, tb)) => t < tb - tol_t,
                };
                if earlier {
                    best = Some((i, theta, t));
                }
            }
            *p = g;
        }
        if let Some((guard, theta, _)) = best {
            return Scan::Event { guard, theta };
        }
        theta_a = theta_b;
    }
    match end {
        Some((_, r)) => {
            *track.rates = *r;
            *track.rates_ok = true;
        }
        None => *track.rates_ok = false,
    }
    Scan::Quiet
}

/// The crossing of g in θ ∈ [a, b], with g(a) = `ga` strictly on the pre-crossing side and
/// g(b) = `gb` on the triggering side (or 0), a < b. Stops when the bracket is at most `tol_t`
/// wide in time (|h| (b - a)), or cannot shrink further in floating point, and returns the end
/// on the triggering side, so the returned point has crossed and a sign change brackets it. An
/// exact zero is returned as is.
///
/// The points tried: `guess` first when given (the root of the guard's cubic interpolant, with
/// the cubic's slope there per unit θ), then a Newton step from it with that slope, then
/// secants through the last two points (superlinear: the error of each is about the product of
/// the last two), each kept strictly inside the bracket of true values. A secant correction
/// below a thousandth of the tolerance (or at rounding level) means its point p is at least
/// that close to the root: the next point mirrors the last one across p, which closes the
/// bracket around the root far inside the tolerance. (Mirroring at half the tolerance saved
/// one more evaluation but left the located time anywhere within the tolerance, noise that
/// multipliers by finite differences of the Poincare map pick up: a documented multiplier moved
/// in its seventh digit.) Where the steps between successive points have not halved in three
/// points, the next is the bracket's midpoint (so at worst this is bisection). Every point is a
/// true evaluation on the dense output: the guess only saves evaluations.
#[allow(clippy::too_many_arguments)]
pub(crate) fn locate(
    mut g: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    ga: f64,
    gb: f64,
    guess: Option<(f64, f64)>,
    h: f64,
    tol_t: f64,
) -> f64 {
    if gb == 0.0 {
        return b;
    }
    let pre = ga.signum();
    // A secant correction below this [step fractions] counts as converged: a thousandth of the
    // time tolerance, or a few rounding units of theta. Converging further than the tolerance
    // asks costs about one secant step and makes the located time (and so the Poincare map)
    // smooth in the initial state to near rounding, which multipliers by finite differences
    // need (a located time anywhere inside the tolerance would put 1e-14 s of noise into a map
    // differenced at 1e-7).
    let converged =
        (1e-3 * tol_t / h.abs()).max(8.0 * f64::EPSILON * a.abs().max(b.abs()).max(1.0));
    // The last two points evaluated, for the secant: at first the bracket's ends.
    let (mut x0, mut f0, mut x1, mut f1) = (a, ga, b, gb);
    // The step between the last two points three points ago, and points since.
    let (mut step_ref, mut since) = (b - a, 0usize);
    for k in 0..MAX_REFINE_ITERS {
        if (b - a) * h.abs() <= tol_t {
            break;
        }
        let proposal = match (k, guess) {
            (0, Some((t, _))) => Some(t),
            (1, Some((_, slope))) if slope.is_finite() && slope != 0.0 => Some(x1 - f1 / slope),
            // The secant through the last two points.
            _ => (f1 != f0).then(|| x1 - f1 * (x1 - x0) / (f1 - f0)),
        };
        let mut m = match proposal {
            // A converged correction: the root is about at p, much closer to it than x1 is (the
            // secant converges superlinearly). The point as far past p as x1 is before it (at
            // least a few ulps) lies beyond the root and closes the bracket to twice the
            // correction, with the root near its middle.
            Some(p) if k > 0 && (p - x1).abs() < converged => {
                let d = (p - x1).abs().max(4.0 * f64::EPSILON * p.abs().max(1.0));
                if x1 == a {
                    p + d
                } else {
                    p - d
                }
            }
            Some(p) => p,
            None => 0.5 * (a + b),
        };
        if since >= 3 {
            // The steps have not halved in three points: not converging, bisect.
            if (x1 - x0).abs() > 0.5 * step_ref {
                m = 0.5 * (a + b);
            }
            (step_ref, since) = ((x1 - x0).abs(), 0);
        }
        if !(m > a && m < b) {
            m = 0.5 * (a + b);
            if !(m > a && m < b) {
                break;
            }
        }
        let gm = g(m);
        if gm == 0.0 {
            return m;
        }
        if gm.is_nan() {
            // No side to put it on: the bracket so far is the answer (b has a true value).
            break;
        }
        if gm * pre > 0.0 {
            a = m;
        } else {
            b = m;
        }
        (x0, f0, x1, f1) = (x1, f1, m, gm);
        since += 1;
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A falling guard on the step fraction theta: g = cos(2 theta) - 0.3 + 0.05 theta^3,
    /// root near 0.63.
    fn guard(t: f64) -> f64 {
        (2.0 * t).cos() - 0.3 + 0.05 * t * t * t
    }

    /// `locate` on [0.2, 1] with step h and tolerance tol: (theta, evaluations).
    fn run(guess: Option<(f64, f64)>, h: f64, tol: f64) -> (f64, usize) {
        let mut n = 0;
        let th = locate(
            |t| {
                n += 1;
                guard(t)
            },
            0.2,
            1.0,
            guard(0.2),
            guard(1.0),
            guess,
            h,
            tol,
        );
        (th, n)
    }

    #[test]
    fn the_located_point_has_crossed_and_is_within_the_tolerance_with_or_without_a_guess() {
        // The root by bisection to rounding.
        let (mut a, mut b) = (0.2_f64, 1.0_f64);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if guard(m) > 0.0 {
                a = m
            } else {
                b = m
            }
        }
        let root = 0.5 * (a + b);
        let (h, tol) = (0.3, 1e-13);
        let slope = |t: f64| -2.0 * (2.0 * t).sin() + 0.15 * t * t;
        let plain = run(None, h, tol);
        // A guess off by 1e-3 (a loose step's interpolation error) with a slope off by 2 %.
        let guessed = run(Some((root + 1e-3, 1.02 * slope(root + 1e-3))), h, tol);
        // A guess outside the bracket is not used.
        let outside = run(Some((1.5, slope(1.5))), h, tol);
        for (th, n) in [plain, guessed, outside] {
            assert!(guard(th) <= 0.0, "not crossed at {th} after {n}");
            assert!((th - root).abs() * h <= tol, "{th} vs {root}");
        }
        assert!(guessed.1 < plain.1, "{guessed:?} vs {plain:?}");
        assert!(guessed.1 <= 6, "{guessed:?}");
        // The guess outside the bracket is skipped: the same points as without one... except
        // the Newton step from the bracket end, so at most one more.
        assert!(outside.1 <= plain.1 + 1, "{outside:?} vs {plain:?}");
        // A step integrated backwards in time (h < 0) and a NaN guess: still crossed, within
        // the tolerance.
        for guess in [None, Some((f64::NAN, f64::NAN))] {
            let (th, _) = run(guess, -h, tol);
            assert!(guard(th) <= 0.0 && (th - root).abs() * h <= tol, "{th}");
        }
    }
}
