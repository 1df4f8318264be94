//! What the driver loop needs from a Runge–Kutta pair, so that [`super::solve`] runs DOPRI5 and
//! DOP853 through one generic loop (no `Box`, no dynamic dispatch: the integrator holds the
//! stepper inline).
//!
//! A step goes: [`Stepper::try_step`] (the trial stages and the error estimate), and when
//! accepted [`Stepper::end_derivative`] (f(t + h, y_new), with the guards' values there when
//! they offer them), [`Stepper::build_dense`] when guards need the continuous extension, and
//! [`Stepper::advance`]. The stepper counts its right-hand-side evaluations where it makes
//! them, so the counts in [`super::Stats`] are the evaluations that happened.

use super::events::{DenseOutput, Guards, MAX_GUARDS};
use super::solve::Tolerances;
use super::state::{Ode, OdeState};
use super::stepsize::ControlParams;

pub(crate) trait Stepper<S: OdeState>: DenseOutput<S> {
    /// Step-size controller constants of this method.
    const CONTROL: ControlParams;

    /// Clear the buffers (shaped like `y`) and evaluate k_1 = f(t, y) (one evaluation), with the
    /// guards' values and rates at (t, y) where the guards offer them
    /// ([`DenseOutput::guards_new`] then gives them).
    fn start<G: Guards<S> + ?Sized>(&mut self, ode: &impl Ode<S>, guards: &G, t: f64, y: &S);
    /// [`Stepper::start`] from a sample of `m` guards the caller already took at the start (no
    /// evaluation).
    fn start_from(&mut self, y: &S, first: &StartSample<'_>, m: usize);
    /// Right-hand-side evaluations since `start` (including its own), counted where each is
    /// made: a stage not reached because an earlier one was not finite is not counted.
    fn evaluations(&self) -> usize;
    /// k_1 = f(t, y) at the current step start.
    fn first_derivative(&self) -> &S;
    /// Hairer's initial step estimate for this method's order (one evaluation).
    fn initial_h(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h_max: f64, tol: &Tolerances) -> f64;
    /// One trial step of size `h` from (t, y): the error norm (<= 1: accept), or `None` if
    /// something was not finite.
    fn try_step<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        y: &S,
        h: f64,
        tol: &Tolerances,
    ) -> Option<f64>;
    /// After accepting the trial step: f(t + h, y_new) (the next step's k_1), together with the
    /// guard values at y_new where the guards offer it. False if it is not finite.
    fn end_derivative<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        h: f64,
    ) -> bool;
    /// Continuous extension of the accepted step (after `end_derivative`, before `advance`).
    /// False if an extra stage is not finite.
    fn build_dense(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h: f64) -> bool;
    /// Make the accepted step's end the next step's start.
    fn advance(&mut self);
    /// Solution at the end of the last trial step.
    fn end_state(&self) -> &S;
}

/// out = y + h * sum_j w_j k_j over the stages with a nonzero weight. Components go four at a
/// time with the sums in registers: summing stage by stage into `out` would chain every stage's
/// store to the next stage's load. The stages are those of `k` and `w` both have (an explicit
/// method's stage s passes only its first s, so the zero weights after them are not even
/// tested). No allocation. Always inlined: with the stage and its weights constants, the zero
/// weights drop out at compile time.
///
/// The last stage with a nonzero weight is added after the others are scaled and added to y:
/// out = (y + h sum_{j<l} w_j k_j) + (h w_l) k_l. Its k_l is the derivative just evaluated, the
/// one the next stage waits for, and this way only one multiply and one add stand between it and
/// `out` (two of each as Hairer's codes sum: the same value but for rounding).
#[inline(always)]
pub(crate) fn combine<S: OdeState>(out: &mut S, y: &S, h: f64, k: &[S], w: &[f64]) {
    combine_keeping_sum(out, None, y, h, k, w);
}

/// [`combine`], also writing the weighted sum sum_j w_j k_j itself into `sum` when given (a
/// method whose error estimate needs that sum again takes it from here, computed once and in
/// stage order).
#[inline(always)]
pub(crate) fn combine_keeping_sum<S: OdeState>(
    out: &mut S,
    mut sum: Option<&mut S>,
    y: &S,
    h: f64,
    k: &[S],
    w: &[f64],
) {
    let (o, y) = (out.as_mut(), y.as_ref());
    let n = o.len().min(y.len());
    let stages = k.len().min(w.len());
    // The last stage with a weight (a constant where the weights are).
    let last = w[..stages].iter().rposition(|&x| x != 0.0);
    let h_last = last.map_or(0.0, |l| h * w[l]);
    let mut i = 0;
    while i < n {
        let c = (n - i).min(4);
        let mut acc = [0.0; 4];
        for (j, (kj, &wj)) in k.iter().zip(w).enumerate() {
            if wj != 0.0 && Some(j) != last {
                let kj = &kj.as_ref()[i..i + c];
                for (a, &v) in acc.iter_mut().zip(kj) {
                    *a += wj * v;
                }
            }
        }
        match last {
            Some(l) => {
                let kl = &k[l].as_ref()[i..i + c];
                for (((oi, &yi), &a), &v) in
                    o[i..i + c].iter_mut().zip(&y[i..i + c]).zip(&acc).zip(kl)
                {
                    *oi = (yi + h * a) + h_last * v;
                }
                if let Some(s) = sum.as_deref_mut() {
                    for ((si, &a), &v) in s.as_mut()[i..i + c].iter_mut().zip(&acc).zip(kl) {
                        *si = a + w[l] * v;
                    }
                }
            }
            None => {
                for ((oi, &yi), &a) in o[i..i + c].iter_mut().zip(&y[i..i + c]).zip(&acc) {
                    *oi = yi + h * a;
                }
                if let Some(s) = sum.as_deref_mut() {
                    s.as_mut()[i..i + c].copy_from_slice(&acc[..c]);
                }
            }
        }
        i += c;
    }
}

/// f(t0, y0) and the guards' values and rates there, evaluated by a caller that needed them before
/// the solve (the hybrid simulator checks the contacts at a step's start): the solve starts from
/// them instead of evaluating f at the same point again. They must be what
/// [`Guards::rhs_and_values`] gives at (t0, y0), with `true`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StartSample<'a> {
    /// f(t0, y0), as long as y0.
    pub(crate) dy: &'a [f64],
    /// The guards' values at (t0, y0) (the first `count` are used).
    pub(crate) values: &'a [f64; MAX_GUARDS],
    /// Their time rates there.
    pub(crate) rates: &'a [f64; MAX_GUARDS],
}

/// The guards' values and time rates at one point (a step's start or end), when the guards
/// gave them together with the right-hand side there ([`Guards::rhs_and_values`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GuardSample {
    values: [f64; MAX_GUARDS],
    rates: [f64; MAX_GUARDS],
    valid: bool,
}

impl GuardSample {
    /// No sample.
    pub(crate) const NONE: Self = Self {
        values: [0.0; MAX_GUARDS],
        rates: [0.0; MAX_GUARDS],
        valid: false,
    };

    /// f(t, y) into `dy` (one evaluation), through the guards where they offer it, so this
    /// sample then holds their values and rates at (t, y); otherwise through `ode`.
    pub(crate) fn evaluate<S: OdeState, G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        y: &S,
        dy: &mut S,
    ) {
        let m = guards.count().min(MAX_GUARDS);
        self.valid =
            m > 0 && guards.rhs_and_values(t, y, dy, &mut self.values[..m], &mut self.rates[..m]);
        if !self.valid {
            ode.rhs(t, y, dy);
        }
    }

    /// The caller's sample `first` of `m` guards: f into `dy`, and the guards' values and rates.
    pub(crate) fn take<S: OdeState>(&mut self, first: &StartSample<'_>, m: usize, dy: &mut S) {
        let m = m.min(MAX_GUARDS);
        dy.as_mut().copy_from_slice(first.dy);
        self.values[..m].copy_from_slice(&first.values[..m]);
        self.rates[..m].copy_from_slice(&first.rates[..m]);
        self.valid = m > 0;
    }

    /// Forget the sample (the point it was taken at is no longer current).
    pub(crate) fn clear(&mut self) {
        self.valid = false;
    }

    /// The values and rates, if the last evaluation gave them.
    pub(crate) fn get(&self) -> Option<(&[f64; MAX_GUARDS], &[f64; MAX_GUARDS])> {
        self.valid.then_some((&self.values, &self.rates))
    }
}
