//! DOP853: Dormand & Prince's explicit Runge–Kutta method of order 8 with Hairer's combined
//! 5th/3rd-order error estimate and a 7th-order continuous extension, for tight tolerances.
//!
//! At rtol 1e-10 an eighth-order step is several times longer than a fifth-order one, which more
//! than pays for its twelve stages (see [`super::solve::Method::Auto`] for the measured counts).
//! Coefficients are in `dop853_tableau`.
//!
//! * A trial step evaluates stages 1..=11 (k_0 = f(t, y) is known): 11 evaluations.
//! * Error: Hairer's estimate err = err5² / sqrt(err5² + 0.01 err3²) · |h| / sqrt(n), from the
//!   5th- and 3rd-order differences (each an RMS sum over components weighted by
//!   atol + rtol max(|y_i|, |y_new_i|)). It behaves like the 5th-order error where the two agree
//!   and is more careful than either alone.
//! * Only after a step is accepted is f(t + h, y_new) evaluated (one evaluation; it is the next
//!   step's k_0), through [`Guards::rhs_and_values`] when the guards offer it, so the step end's
//!   guard sample is free, as with DOPRI5's FSAL stage. A rejected step costs 11 evaluations.
//! * The dense output needs three extra stages, computed only when asked (once per accepted step
//!   when there are guards).

use super::dop853_tableau::{A, BHH, C, D, E5};
use super::events::{DenseOutput, Guards, MAX_GUARDS};
use super::solve::Tolerances;
use super::stages::Stages;
use super::state::{all_finite, Ode, OdeState};
use super::stepper::{combine, combine_keeping_sum, StartSample, Stepper};
use super::stepsize::{initial_step, ControlParams};

/// Stage index of f(t + h, y_new).
const END: usize = 12;

/// Hairer's DOP853 defaults: exponent 1/8 - 0.2β with β = 0, safety 0.9, h_new / h in
/// [0.333, 6].
pub(crate) const CONTROL: ControlParams = ControlParams {
    expo: 1.0 / 8.0,
    beta: 0.0,
    safety: 0.9,
    fac_min: 0.333,
    fac_max: 6.0,
};

/// Stage buffers and dense-output coefficients of one DOP853 step. All storage is inline.
#[derive(Clone, Copy, Debug)]
pub struct Dop853<S> {
    /// The stage buffers: k_0..k_15 (12: f(t + h, y_new); 13..=15: the dense output's extra
    /// stages), the 8th-order trial solution, the order-7 dense output's 8 coefficients.
    st: Stages<S, 16, 8>,
}

impl<S: OdeState> Default for Dop853<S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: OdeState> Dop853<S> {
    /// Right-hand-side evaluations since [`Dop853::init`], including its own.
    pub fn evaluations(&self) -> usize {
        self.st.evals
    }

    /// Zeroed buffers.
    pub fn new() -> Self {
        Self { st: Stages::new() }
    }

    /// Evaluate k_0 = f(t, y) (one rhs evaluation). Call before the first step.
    pub fn init(&mut self, ode: &impl Ode<S>, t: f64, y: &S) {
        self.st.init_with(ode, &super::events::NoGuards, t, y);
    }

    /// Solution at the end of the last trial step.
    pub fn y_new(&self) -> &S {
        &self.st.y_new
    }

    /// f(t + h, y_new) of the last accepted step (after [`Dop853::finish`]).
    pub fn f_new(&self) -> &S {
        &self.st.k[END]
    }

    /// One trial step of size `h` from (t, y) with k_0 valid: stages 1..=11 (11 evaluations)
    /// and y_new. Returns Hairer's error norm (see the module docs), or `None` if a stage or
    /// y_new is not finite.
    pub fn attempt(
        &mut self,
        ode: &impl Ode<S>,
        t: f64,
        y: &S,
        h: f64,
        tol: &Tolerances,
    ) -> Option<f64> {
        self.st.g_new.clear();
        // Stage by stage with the stage index a constant, so each combination's weights are
        // constants and its zero weights drop out at compile time (20 of the 78).
        macro_rules! stages {
            ($($s:literal)*) => { $( self.stage::<$s>(ode, t, y, h)?; )* };
        }
        stages!(1 2 3 4 5 6 7 8 9 10 11);
        // y_new = y + h b with b = sum_j A[END][j] k_j, which the 3rd-order error needs again.
        let mut b = y.zeros_like();
        combine_keeping_sum(
            &mut self.st.y_new,
            Some(&mut b),
            y,
            h,
            &self.st.k[..END],
            &A[END][..END],
        );
        if !all_finite(&self.st.y_new) {
            return None;
        }
        let (y, y_new, b) = (y.as_ref(), self.st.y_new.as_ref(), b.as_ref());
        let n = y.len();
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..n {
            let k = |j: usize| self.st.k[j].as_ref()[i];
            let mut e5 = 0.0;
            // Indexed by the constant range (not an iterator over E5) so that the loop unrolls
            // and the zero weights drop out at compile time.
            #[allow(clippy::needless_range_loop)]
            for j in 0..END {
                if E5[j] != 0.0 {
                    e5 += E5[j] * k(j);
                }
            }
            let e3 = b[i] - BHH[0] * k(0) - BHH[1] * k(8) - BHH[2] * k(11);
            let sk = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            err5 += (e5 / sk).powi(2);
            err3 += (e3 / sk).powi(2);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();
        err.is_finite().then_some(err)
    }

    /// Stage `J` of a step from (t, y) of size h: its argument from the stages before it, then
    /// k_J = f there (one evaluation); `None` if k_J is not finite.
    #[inline(always)]
    fn stage<const J: usize>(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h: f64) -> Option<()> {
        combine(&mut self.st.y_stage, y, h, &self.st.k[..J], &A[J][..J]);
        ode.rhs(t + C[J] * h, &self.st.y_stage, &mut self.st.k[J]);
        self.st.evals += 1;
        all_finite(&self.st.k[J]).then_some(())
    }

    /// After accepting the trial step from t of size h: k_12 = f(t + h, y_new) (one
    /// evaluation), with the guard values at y_new when the guards offer them. False if
    /// k_12 is not finite.
    pub fn finish<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        h: f64,
    ) -> bool {
        self.st
            .g_new
            .evaluate(ode, guards, t + h, &self.st.y_new, &mut self.st.k[END]);
        self.st.evals += 1;
        all_finite(&self.st.k[END])
    }

    /// Build the 7th-order continuous extension of the accepted step from (t, y) of size h,
    /// after [`Dop853::finish`]: the three extra stages 13..=15 (three evaluations). False if
    /// one is not finite.
    pub fn prepare_dense(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h: f64) -> bool {
        let extra = (|| {
            self.stage::<13>(ode, t, y, h)?;
            self.stage::<14>(ode, t, y, h)?;
            self.stage::<15>(ode, t, y, h)
        })();
        if extra.is_none() {
            return false;
        }
        for i in 0..y.as_ref().len() {
            let k = |j: usize| self.st.k[j].as_ref()[i];
            let y0 = y.as_ref()[i];
            let ydiff = self.st.y_new.as_ref()[i] - y0;
            let bspl = h * k(0) - ydiff;
            self.st.rcont[0].as_mut()[i] = y0;
            self.st.rcont[1].as_mut()[i] = ydiff;
            self.st.rcont[2].as_mut()[i] = bspl;
            self.st.rcont[3].as_mut()[i] = ydiff - h * k(END) - bspl;
            for (r, d) in D.iter().enumerate() {
                let mut acc = 0.0;
                for (j, &w) in d.iter().enumerate() {
                    if w != 0.0 {
                        acc += w * k(j);
                    }
                }
                self.st.rcont[4 + r].as_mut()[i] = h * acc;
            }
        }
        true
    }

    /// Make f(t + h, y_new) the next step's k_0.
    pub fn accept(&mut self) {
        self.st.k[0] = self.st.k[END];
    }

    /// Dense output at t + θh, θ in [0, 1] (order 7):
    /// r0 + θ(r1 + (1-θ)(r2 + θ(r3 + (1-θ)(r4 + θ(r5 + (1-θ)(r6 + θ r7)))))).
    /// Exact at θ = 0 and reproduces y_new at θ = 1 up to rounding.
    pub fn dense(&self, theta: f64) -> S {
        let mut out = self.st.y_new.zeros_like();
        let th1 = 1.0 - theta;
        for (i, o) in out.as_mut().iter_mut().enumerate() {
            let r = |k: usize| self.st.rcont[k].as_ref()[i];
            let inner = r(4) + theta * (r(5) + th1 * (r(6) + theta * r(7)));
            *o = r(0) + theta * (r(1) + th1 * (r(2) + theta * (r(3) + th1 * inner)));
        }
        out
    }

    /// Hairer's initial step estimate for order 8 (one rhs evaluation).
    pub fn initial_step(
        &mut self,
        ode: &impl Ode<S>,
        t: f64,
        y: &S,
        h_max: f64,
        tol: &Tolerances,
    ) -> f64 {
        let (k0, rest) = self.st.k.split_at_mut(1);
        self.st.evals += 1;
        initial_step(
            ode,
            t,
            y,
            &k0[0],
            8,
            h_max,
            tol,
            &mut self.st.y_stage,
            &mut rest[0],
        )
    }
}

impl<S: OdeState> DenseOutput<S> for Dop853<S> {
    fn state_at(&self, theta: f64) -> S {
        if theta >= 1.0 {
            self.st.y_new
        } else {
            self.dense(theta)
        }
    }

    fn guards_new(&self) -> Option<(&[f64; MAX_GUARDS], &[f64; MAX_GUARDS])> {
        self.st.g_new.get()
    }
}

impl<S: OdeState> Stepper<S> for Dop853<S> {
    const CONTROL: ControlParams = CONTROL;

    fn start<G: Guards<S> + ?Sized>(&mut self, ode: &impl Ode<S>, guards: &G, t: f64, y: &S) {
        self.st.init_with(ode, guards, t, y);
    }
    fn start_from(&mut self, y: &S, first: &StartSample<'_>, m: usize) {
        self.st.init_from(y, first, m);
    }
    fn evaluations(&self) -> usize {
        self.st.evals
    }
    fn first_derivative(&self) -> &S {
        &self.st.k[0]
    }
    fn initial_h(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h_max: f64, tol: &Tolerances) -> f64 {
        self.initial_step(ode, t, y, h_max, tol)
    }
    fn try_step<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        _guards: &G,
        t: f64,
        y: &S,
        h: f64,
        tol: &Tolerances,
    ) -> Option<f64> {
        self.attempt(ode, t, y, h, tol)
    }
    fn end_derivative<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        h: f64,
    ) -> bool {
        self.finish(ode, guards, t, h)
    }
    fn build_dense(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h: f64) -> bool {
        self.prepare_dense(ode, t, y, h)
    }
    fn advance(&mut self) {
        self.accept();
    }
    fn end_state(&self) -> &S {
        &self.st.y_new
    }
}
