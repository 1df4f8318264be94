//! Options, results and the driver loop: adaptive DOPRI5 or DOP853 steps until
//! `t_end` or the first event, the method chosen by tolerance unless given.

use super::dop853::Dop853;
use super::dopri5::Dopri5;
use super::events::{
    scan_step, Arming, DenseOutput, GuardTrack, Guards, Scan, StepSpan, MAX_GUARDS,
};
use super::settle::{refine_crossings, settle_without_dense, Settled};
use super::state::{all_finite, Ode, OdeState};
use super::stepper::{StartSample, Stepper};
use super::stepsize::Controller;

/// Mixed error tolerance per component: atol + rtol * |y_i|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance (>= 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the units of the state.
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
        }
    }
}

/// Which Runge–Kutta pair steps the solution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// DOP853 when `rtol < AUTO_DOP853_BELOW` (1e-5), DOPRI5 otherwise.
    #[default]
    Auto,
    /// Dormand–Prince 5(4) with Shampine's order-4 dense output (FSAL, 6 evaluations a step).
    Dopri5,
    /// Dormand–Prince 8(5,3) with Hairer's order-7 dense output (12 evaluations an accepted
    /// step, 11 a rejected one, 3 more for the dense output when there are guards).
    Dop853,
}

/// `Method::Auto` takes DOP853 below this relative tolerance.
///
/// Chosen from right-hand-side evaluations counted, not timed: one step of each walker from its
/// limit cycle with every contact watched (`walker-bench step` prints the table; atol =
/// rtol / 100, no step bound, the dense output built only near contact events), DOPRI5 / DOP853:
///
/// | rtol  | crossed_frames | compass_gait |
/// |-------|----------------|--------------|
/// | 1e-4  | 26 / 29        | 70 / 81      |
/// | 1e-5  | 32 / 29        | 94 / 96      |
/// | 1e-6  | 44 / 29        | 142 / 105    |
/// | 1e-7  | 56 / 52        | 196 / 140    |
/// | 1e-8  | 92 / 41        | 298 / 152    |
/// | 1e-10 | 188 / 64       | 706 / 269    |
/// | 1e-12 | 458 / 100      | 1744 / 368   |
///
/// The two are even at 1e-5 and DOP853 is cheaper for both walkers below it; on the harmonic
/// oscillator over one period (the test `cost_table_for_the_auto_threshold`) DOP853 is cheaper
/// from 1e-4 down. Hence DOP853 below 1e-5, DOPRI5 at 1e-5 and above. (With the hybrid
/// simulation's former 0.05 s step bound the crossover was near 1e-8.)
pub const AUTO_DOP853_BELOW: f64 = 1e-5;

impl Method {
    /// The method used for tolerances `tol`: `Auto` resolved, the others as they are.
    pub fn pick(self, tol: &Tolerances) -> Method {
        match self {
            Method::Auto if tol.rtol < AUTO_DOP853_BELOW => Method::Dop853,
            Method::Auto => Method::Dopri5,
            m => m,
        }
    }
}

/// Integrator settings. Times are in the caller's unit (seconds for the
/// walkers); the integrator itself is unit-agnostic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Local error tolerances.
    pub tol: Tolerances,
    /// First step size; `None`: Hairer's estimate (one extra rhs evaluation).
    pub h_init: Option<f64>,
    /// Largest step size (default: unbounded). Also bounds how coarsely the
    /// guards are sampled: a dip shorter than `h_max / samples_per_step` may
    /// be missed.
    pub h_max: f64,
    /// Most trial steps (accepted + rejected) per solve.
    pub max_steps: usize,
    /// Relative time tolerance of a located event: the bracket around the
    /// root is refined to `event_tol * max(|t|, |h|)` (t the step end, h the
    /// step size) or until it cannot shrink in floating point.
    pub event_tol: f64,
    /// Guard sub-samples on the dense output per accepted step (>= 1; the
    /// step end is always one of them), for guards that do not give their
    /// rates with the flow; guards that do are interpolated instead
    /// ([`super::Guards::rhs_and_values`]).
    pub samples_per_step: usize,
    /// Besides every accepted step, the observer also sees the dense output
    /// every `observe_every` time units (0: only the accepted steps), for
    /// smooth recorded trajectories when the steps are long.
    pub observe_every: f64,
    /// Runge–Kutta pair (default: chosen by `tol.rtol`, see [`Method::Auto`]).
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            tol: Tolerances::default(),
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            event_tol: 1e-13,
            samples_per_step: 4,
            observe_every: 0.0,
            method: Method::Auto,
        }
    }
}

/// How a solve ended. Failures are values, never panics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop<S> {
    /// Guard `guard` fired at time t with state y (earliest guard in the
    /// step wins; ties: lowest index). y is the dense-output state at t,
    /// which lies on the triggering side of the guard (or on it).
    Event {
        /// Index of the guard that fired.
        guard: usize,
        /// Time of the event (the ODE's time unit; \[s\] for a walker).
        t: f64,
        /// State at the event.
        y: S,
    },
    /// Reached t_end without an event.
    End {
        /// The end time reached.
        t: f64,
        /// State at `t`.
        y: S,
    },
    /// `max_steps` trial steps were taken; (t, y) is the last accepted point.
    StepLimit {
        /// Time of the last accepted point.
        t: f64,
        /// State at `t`.
        y: S,
    },
    /// The step size fell below the resolution of t at (t, y).
    StepSizeUnderflow {
        /// Time where the step size underflowed.
        t: f64,
        /// State at `t`.
        y: S,
    },
    /// The rhs, a guard or the initial state was not finite in the step
    /// starting at t (the last point where the solution was finite).
    NonFinite {
        /// Start of the step where a value was not finite.
        t: f64,
    },
    /// Bad arguments or options (e.g. t_end < t0, too many guards).
    InvalidInput {
        /// Which argument or option is bad.
        reason: &'static str,
    },
}

impl<S> Stop<S> {
    /// The final time, if the variant has one.
    pub fn time(&self) -> Option<f64> {
        match self {
            Stop::Event { t, .. }
            | Stop::End { t, .. }
            | Stop::StepLimit { t, .. }
            | Stop::StepSizeUnderflow { t, .. }
            | Stop::NonFinite { t } => Some(*t),
            Stop::InvalidInput { .. } => None,
        }
    }

    /// The final state, if the variant has one.
    pub fn state(&self) -> Option<&S> {
        match self {
            Stop::Event { y, .. }
            | Stop::End { y, .. }
            | Stop::StepLimit { y, .. }
            | Stop::StepSizeUnderflow { y, .. } => Some(y),
            Stop::NonFinite { .. } | Stop::InvalidInput { .. } => None,
        }
    }
}

/// Work counters of the last solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (including the one cut short by an event).
    pub accepted: usize,
    /// Rejected trial steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Accepted steps whose continuous extension was built (for guards near zero, event
    /// location or observation; DOP853 spends three evaluations on each).
    pub dense_steps: usize,
}

/// The stepper of the method in use, held inline (no heap): the integrator stays `Copy` for
/// array states.
#[derive(Clone, Copy, Debug)]
enum Steppers<S> {
    Dopri5(Dopri5<S>),
    Dop853(Dop853<S>),
}

impl<S: OdeState> Steppers<S> {
    #[inline]
    fn for_method(method: Method) -> Self {
        match method {
            Method::Dop853 => Steppers::Dop853(Dop853::new()),
            _ => Steppers::Dopri5(Dopri5::new()),
        }
    }

    fn method(&self) -> Method {
        match self {
            Steppers::Dopri5(_) => Method::Dopri5,
            Steppers::Dop853(_) => Method::Dop853,
        }
    }
}

/// Explicit Dormand–Prince integrator (5(4) or 8(5,3), see [`Method`]) with dense output and
/// event location. Owns fixed-size stage buffers; it is `Copy` for array states,
/// which shows structurally that it holds no heap data.
#[derive(Clone, Copy, Debug)]
pub struct Integrator<S> {
    options: Options,
    stepper: Steppers<S>,
    stats: Stats,
}

impl<S: OdeState> Integrator<S> {
    /// An integrator with the given options.
    #[inline]
    pub fn new(options: Options) -> Self {
        // Each method's stepper built where the integrator is (its buffers are about a kilobyte,
        // and a stepper built apart and moved in is copied).
        let stats = Stats::default();
        match options.method.pick(&options.tol) {
            Method::Dop853 => Self {
                options,
                stepper: Steppers::Dop853(Dop853::new()),
                stats,
            },
            _ => Self {
                options,
                stepper: Steppers::Dopri5(Dopri5::new()),
                stats,
            },
        }
    }

    /// Current options.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Replace the options.
    pub fn set_options(&mut self, options: Options) {
        self.options = options;
    }

    /// Accepted steps, rejected steps, rhs evaluations of the last solve.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The method the current options select ([`Method::Auto`] resolved).
    pub fn method(&self) -> Method {
        self.options.method.pick(&self.options.tol)
    }

    /// The rule used after a reset: see `Arming::after_reset`.
    pub fn arming(guards: &impl Guards<S>, t: f64, y: &S) -> Arming {
        Arming::after_reset(guards, t, y)
    }

    /// Integrate from (t0, y0) to t_end or the first event. `armed` says, per
    /// guard, whether it may fire from the start: pass the result of
    /// `Integrator::arming` after a reset, `Arming::all()` otherwise.
    ///
    /// `observer` is called at (t0, y0), after every accepted step, and at
    /// the event point (instead of the end of the step containing it).
    /// Integration is forward in time only (t_end >= t0; t_end may be +inf).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        ode: &impl Ode<S>,
        guards: &impl Guards<S>,
        t0: f64,
        y0: S,
        t_end: f64,
        armed: Arming,
        observer: &mut impl FnMut(f64, &S),
    ) -> Stop<S> {
        self.solve_from(ode, guards, t0, y0, None, t_end, armed, observer)
    }

    /// [`Integrator::solve`], starting from the caller's f(t0, y0) and guard sample `first` where
    /// given (see [`StartSample`]): one evaluation fewer, the same solution. A sample of another
    /// length than y0 is not used.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve_from(
        &mut self,
        ode: &impl Ode<S>,
        guards: &impl Guards<S>,
        t0: f64,
        y0: S,
        first: Option<&StartSample<'_>>,
        t_end: f64,
        armed: Arming,
        observer: &mut impl FnMut(f64, &S),
    ) -> Stop<S> {
        self.stats = Stats::default();
        if let Err(reason) = self.validate(guards.count(), t0, &y0, t_end) {
            return Stop::InvalidInput { reason };
        }
        let first = first.filter(|f| f.dy.len() == y0.as_ref().len());
        let method = self.method();
        if self.stepper.method() != method {
            self.stepper = Steppers::for_method(method);
        }
        let opts = self.options;
        let stats = &mut self.stats;
        match &mut self.stepper {
            Steppers::Dopri5(st) => drive(
                st, stats, &opts, ode, guards, t0, y0, first, t_end, armed, observer,
            ),
            Steppers::Dop853(st) => drive(
                st, stats, &opts, ode, guards, t0, y0, first, t_end, armed, observer,
            ),
        }
    }

    /// Check arguments and options; the error says what is wrong.
    fn validate(&self, guards: usize, t0: f64, y0: &S, t_end: f64) -> Result<(), &'static str> {
        let o = &self.options;
        if guards > MAX_GUARDS {
            return Err("more guards than MAX_GUARDS");
        }
        if y0.as_ref().is_empty() {
            return Err("state length is zero");
        }
        if !t0.is_finite() || t_end.is_nan() || t_end < t0 {
            return Err("need finite t0 and t_end >= t0 (forward integration only)");
        }
        if !(o.tol.atol > 0.0
            && o.tol.rtol >= 0.0
            && o.tol.atol.is_finite()
            && o.tol.rtol.is_finite())
        {
            return Err("need atol > 0 and rtol >= 0, both finite");
        }
        if o.h_max.is_nan() || o.h_max <= 0.0 {
            return Err("need h_max > 0");
        }
        if let Some(h) = o.h_init {
            if !(h > 0.0 && h.is_finite()) {
                return Err("need a finite h_init > 0");
            }
        }
        if !(o.event_tol >= 0.0 && o.event_tol.is_finite()) {
            return Err("need a finite event_tol >= 0");
        }
        if !(o.observe_every >= 0.0 && o.observe_every.is_finite()) {
            return Err("need a finite observe_every >= 0");
        }
        Ok(())
    }
}

/// The driver loop for one stepper: adaptive steps from (t0, y0) until t_end, the first event or
/// a failure, counting in `stats` the rhs evaluations that happened.
#[allow(clippy::too_many_arguments)]
fn drive<S: OdeState, St: Stepper<S>>(
    stepper: &mut St,
    stats: &mut Stats,
    opts: &Options,
    ode: &impl Ode<S>,
    guards: &impl Guards<S>,
    t0: f64,
    y0: S,
    first: Option<&StartSample<'_>>,
    t_end: f64,
    armed: Arming,
    observer: &mut impl FnMut(f64, &S),
) -> Stop<S> {
    if !all_finite(&y0) {
        return Stop::NonFinite { t: t0 };
    }
    let (mut t, mut y) = (t0, y0);
    observer(t, &y);
    if t_end == t0 {
        return Stop::End { t, y };
    }

    let m = guards.count();
    match first {
        Some(first) => stepper.start_from(&y, first, m),
        None => stepper.start(ode, guards, t, &y),
    }
    stats.rhs_evals = stepper.evaluations();
    if !all_finite(stepper.first_derivative()) {
        return Stop::NonFinite { t };
    }

    let mut arming = armed;
    // Guard values (and rates, when the guards give them with the flow) at the step start.
    let mut prev = [0.0; MAX_GUARDS];
    let mut prev_rates = [0.0; MAX_GUARDS];
    let mut rates_ok = match stepper.guards_new() {
        Some((g, r)) => {
            // Only the guards in use (a full copy moves 2 x 32 values).
            prev[..m].copy_from_slice(&g[..m]);
            prev_rates[..m].copy_from_slice(&r[..m]);
            true
        }
        None => {
            guards.values(t, &y, &mut prev[..m]);
            false
        }
    };
    for (i, &g) in prev.iter().enumerate().take(m) {
        if !g.is_finite() {
            return Stop::NonFinite { t };
        }
        if !arming.is_armed(i) && guards.direction(i).cleared(g, arming.threshold()) {
            arming.set(i, true);
        }
    }

    let mut h = match opts.h_init {
        Some(h) => h,
        None => {
            let h = stepper.initial_h(ode, t, &y, opts.h_max, &opts.tol);
            stats.rhs_evals = stepper.evaluations();
            h
        }
    }
    .min(opts.h_max);

    let mut next_obs = t0 + opts.observe_every;
    let mut control = Controller::new(St::CONTROL);
    let mut last_rejected = false;
    let mut trials = 0usize;
    loop {
        if trials >= opts.max_steps {
            return Stop::StepLimit { t, y };
        }
        if !(0.1 * h > t.abs() * f64::EPSILON && h >= f64::MIN_POSITIVE) {
            return Stop::StepSizeUnderflow { t, y };
        }
        let last = t + 1.01 * h >= t_end && t_end - t <= opts.h_max;
        if last {
            h = t_end - t;
        }
        trials += 1;
        let err = stepper.try_step(ode, guards, t, &y, h, &opts.tol);
        stats.rhs_evals = stepper.evaluations();
        let Some(err) = err else {
            return Stop::NonFinite { t };
        };
        if err > 1.0 {
            stats.rejected += 1;
            h = control.after_reject(err, h);
            last_rejected = true;
            continue;
        }

        stats.accepted += 1;
        let end_finite = stepper.end_derivative(ode, guards, t, h);
        stats.rhs_evals = stepper.evaluations();
        if !end_finite {
            return Stop::NonFinite { t };
        }
        let t_new = if last { t_end } else { t + h };
        let observe = opts.observe_every > 0.0;
        let span = StepSpan { t, h, t_new };
        // Guards that the step's end points show to be far from zero need no dense output.
        let settled = if m > 0 && !observe {
            let mut track = GuardTrack {
                values: &mut prev,
                rates: &mut prev_rates,
                rates_ok: &mut rates_ok,
            };
            settle_without_dense(stepper, guards, span, &mut track, &mut arming)
        } else {
            Settled::Scan
        };
        if (m > 0 && !matches!(settled, Settled::Done(_))) || observe {
            stats.dense_steps += 1;
            let dense_finite = stepper.build_dense(ode, t, &y, h);
            stats.rhs_evals = stepper.evaluations();
            if !dense_finite {
                return Stop::NonFinite { t };
            }
        }
        if m > 0 {
            let tol_t = opts.event_tol * t_new.abs().max(h.abs());
            let mut track = GuardTrack {
                values: &mut prev,
                rates: &mut prev_rates,
                rates_ok: &mut rates_ok,
            };
            let scan = match settled {
                Settled::Done(scan) => scan,
                Settled::Crossings(crossing) => {
                    refine_crossings(stepper, guards, span, &track, crossing, tol_t)
                }
                Settled::Scan => scan_step(
                    stepper,
                    guards,
                    span,
                    opts.samples_per_step,
                    &mut track,
                    &mut arming,
                    tol_t,
                ),
            };
            match scan {
                Scan::Quiet => {}
                Scan::NonFinite { .. } => return Stop::NonFinite { t },
                Scan::Event { guard, theta } => {
                    let te = span.time(theta);
                    let ye = stepper.state_at(theta);
                    if observe {
                        observe_dense(
                            stepper,
                            span,
                            te,
                            opts.observe_every,
                            &mut next_obs,
                            observer,
                        );
                    }
                    observer(te, &ye);
                    return Stop::Event {
                        guard,
                        t: te,
                        y: ye,
                    };
                }
            }
        }
        if observe {
            observe_dense(
                stepper,
                span,
                t_new,
                opts.observe_every,
                &mut next_obs,
                observer,
            );
        }
        stepper.advance();
        y = *stepper.end_state();
        t = t_new;
        observer(t, &y);
        if last {
            return Stop::End { t, y };
        }
        h = control.after_accept(err, h, last_rejected).min(opts.h_max);
        last_rejected = false;
    }
}

/// The observer at every multiple of `every` after t0 (`next` is the next one due) strictly
/// before `until`, inside the accepted step `span`, on its dense output.
fn observe_dense<S: OdeState>(
    stepper: &impl DenseOutput<S>,
    span: StepSpan,
    until: f64,
    every: f64,
    next: &mut f64,
    observer: &mut impl FnMut(f64, &S),
) {
    while *next < until {
        let theta = ((*next - span.t) / span.h).clamp(0.0, 1.0);
        observer(*next, &stepper.state_at(theta));
        *next += every;
    }
}
