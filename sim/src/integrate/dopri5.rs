//! Dormand–Prince 5(4): tableau, one trial step with its embedded error
//! estimate, step-size control, and the order-4 continuous extension.
//!
//! Coefficients: Dormand & Prince (1980) as tabulated in Hairer, Nørsett &
//! Wanner, *Solving Ordinary Differential Equations I*, Table II.5.2; the
//! dense-output coefficients are Shampine's (1986), in the form used by
//! Hairer's Fortran DOPRI5 (`contd5`). The method is FSAL: the last stage
//! f(t + h, y_new) is the first stage of the next step, so an accepted step
//! costs six right-hand-side evaluations.

use super::events::{DenseOutput, Guards, MAX_GUARDS};
use super::solve::Tolerances;
use super::stages::Stages;
use super::state::{all_finite, Ode, OdeState};
use super::stepper::{combine, StartSample, Stepper};
use super::stepsize::{initial_step, ControlParams};

/// Nodes c_2..c_7 (c_1 = 0).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Rows a_{s,1..s-1} of the Butcher matrix, padded with zeros. Row 6 (the
/// seventh stage) holds the 5th-order weights b_i, which is what makes the
/// method FSAL: y_new is the argument of the seventh stage.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Error weights e_i = b_i - b̂_i (5th minus embedded 4th order), i = 1..7.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Shampine's dense-output weights d_i (Hairer's `d1..d7`), i = 1..7.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Lund stabilisation exponent (PI control); Hairer's default 0.04.
const BETA: f64 = 0.04;

/// Hairer's DOPRI5 defaults: exponent 1/5 - 0.75β, β = 0.04, safety 0.9, h_new / h in
/// [0.2, 10].
pub(crate) const CONTROL: ControlParams = ControlParams {
    expo: 0.2 - BETA * 0.75,
    beta: BETA,
    safety: 0.9,
    fac_min: 0.2,
    fac_max: 10.0,
};

/// Stage buffers and dense-output coefficients of one DOPRI5 step.
///
/// All storage is inline (`[S; 7]`, `[S; 5]`): no heap.
#[derive(Clone, Copy, Debug)]
pub struct Dopri5<S> {
    /// The stage buffers: k_1..k_7 (k_7: f(t + h, y_new)), the 5th-order trial solution, the
    /// dense output's 5 coefficients.
    st: Stages<S, 7, 5>,
}

impl<S: OdeState> Default for Dopri5<S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: OdeState> Dopri5<S> {
    /// Right-hand-side evaluations since [`Dopri5::init`], including its own.
    pub fn evaluations(&self) -> usize {
        self.st.evals
    }

    /// Zeroed buffers.
    pub fn new() -> Self {
        Self { st: Stages::new() }
    }

    /// Evaluate k_1 = f(t, y) (one rhs evaluation). Call before the first step.
    pub fn init(&mut self, ode: &impl Ode<S>, t: f64, y: &S) {
        self.st.init_with(ode, &super::events::NoGuards, t, y);
    }

    /// k_1 = f(t, y) at the current step start.
    pub fn k1(&self) -> &S {
        &self.st.k[0]
    }

    /// Solution at the end of the last trial step.
    pub fn y_new(&self) -> &S {
        &self.st.y_new
    }

    /// f(t + h, y_new) of the last trial step.
    pub fn f_new(&self) -> &S {
        &self.st.k[6]
    }

    /// Guard values at y_new of the last trial step, if the guards computed them together with
    /// f(t + h, y_new) ([`Guards::rhs_and_values`]).
    pub fn guards_new(&self) -> Option<(&[f64; MAX_GUARDS], &[f64; MAX_GUARDS])> {
        self.st.g_new.get()
    }

    /// One trial step of size `h` from (t, y) with k_1 already valid (six rhs
    /// evaluations; the last, at y_new, together with the guards where they offer it).
    /// Returns the RMS error norm
    /// sqrt(mean((err_i / (atol + rtol * max(|y_i|, |y_new_i|)))^2)),
    /// or `None` if a stage or y_new is not finite.
    pub fn attempt<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        y: &S,
        h: f64,
        tol: &Tolerances,
    ) -> Option<f64> {
        self.st.g_new.clear();
        for s in 1..7 {
            // y_stage = y + h * sum_{j<s} a_{s,j} k_j
            combine(&mut self.st.y_stage, y, h, &self.st.k, &A[s]);
            if s == 6 {
                // The FSAL stage is evaluated at y_new itself: the step end's guard sample.
                self.st.y_new = self.st.y_stage;
                self.st
                    .g_new
                    .evaluate(ode, guards, t + h, &self.st.y_stage, &mut self.st.k[6]);
            } else {
                ode.rhs(t + C[s] * h, &self.st.y_stage, &mut self.st.k[s]);
            }
            self.st.evals += 1;
            if !all_finite(&self.st.k[s]) {
                return None;
            }
        }
        if !all_finite(&self.st.y_new) {
            return None;
        }
        let y = y.as_ref();
        let y_new = self.st.y_new.as_ref();
        let n = y.len();
        let mut sum = 0.0;
        for i in 0..n {
            let mut e = 0.0;
            for (j, &w) in E.iter().enumerate() {
                if w != 0.0 {
                    e += w * self.st.k[j].as_ref()[i];
                }
            }
            let sk = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            let r = h * e / sk;
            sum += r * r;
        }
        let err = (sum / n as f64).sqrt();
        err.is_finite().then_some(err)
    }

    /// After accepting a step: make f(t + h, y_new) the next step's k_1 (FSAL).
    pub fn accept(&mut self) {
        self.st.k[0] = self.st.k[6];
    }

    /// Build the continuous extension of the last trial step taken from `y`
    /// with size `h` (no rhs evaluations). Must be called before `accept`.
    pub fn prepare_dense(&mut self, y: &S, h: f64) {
        let n = y.as_ref().len();
        for i in 0..n {
            let y0 = y.as_ref()[i];
            let y1 = self.st.y_new.as_ref()[i];
            let k1 = self.st.k[0].as_ref()[i];
            let k7 = self.st.k[6].as_ref()[i];
            let ydiff = y1 - y0;
            let bspl = h * k1 - ydiff;
            let mut d = 0.0;
            for (j, &w) in D.iter().enumerate() {
                if w != 0.0 {
                    d += w * self.st.k[j].as_ref()[i];
                }
            }
            self.st.rcont[0].as_mut()[i] = y0;
            self.st.rcont[1].as_mut()[i] = ydiff;
            self.st.rcont[2].as_mut()[i] = bspl;
            self.st.rcont[3].as_mut()[i] = ydiff - h * k7 - bspl;
            self.st.rcont[4].as_mut()[i] = h * d;
        }
    }

    /// Dense output at t + theta * h, theta in [0, 1] (order 4):
    /// r1 + θ(r2 + (1-θ)(r3 + θ(r4 + (1-θ) r5))).
    /// Exact at θ = 0 and reproduces y_new at θ = 1 up to rounding.
    pub fn dense(&self, theta: f64) -> S {
        let mut out = self.st.y_new.zeros_like();
        let th1 = 1.0 - theta;
        for (i, o) in out.as_mut().iter_mut().enumerate() {
            let r = |k: usize| self.st.rcont[k].as_ref()[i];
            *o = r(0) + theta * (r(1) + th1 * (r(2) + theta * (r(3) + th1 * r(4))));
        }
        out
    }

    /// `y_new` exactly at θ = 1, the dense output otherwise.
    pub fn state_at(&self, theta: f64) -> S {
        if theta >= 1.0 {
            self.st.y_new
        } else {
            self.dense(theta)
        }
    }

    /// Hairer's initial step-size estimate (HNW I, II.4; DOPRI5 `hinit`) for
    /// a method of order 5, using k_1 = f(t, y) and one extra rhs evaluation.
    /// Uses the RMS norm; the result is positive, finite and at most `h_max`.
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
            5,
            h_max,
            tol,
            &mut self.st.y_stage,
            &mut rest[0],
        )
    }
}

impl<S: OdeState> DenseOutput<S> for Dopri5<S> {
    fn state_at(&self, theta: f64) -> S {
        Dopri5::state_at(self, theta)
    }

    fn guards_new(&self) -> Option<(&[f64; MAX_GUARDS], &[f64; MAX_GUARDS])> {
        Dopri5::guards_new(self)
    }
}

/// FSAL: the trial step's last stage is f(t + h, y_new), so accepting costs nothing more and
/// the dense output needs no extra stage.
impl<S: OdeState> Stepper<S> for Dopri5<S> {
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
        self.k1()
    }
    fn initial_h(&mut self, ode: &impl Ode<S>, t: f64, y: &S, h_max: f64, tol: &Tolerances) -> f64 {
        self.initial_step(ode, t, y, h_max, tol)
    }
    fn try_step<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        y: &S,
        h: f64,
        tol: &Tolerances,
    ) -> Option<f64> {
        self.attempt(ode, guards, t, y, h, tol)
    }
    fn end_derivative<G: Guards<S> + ?Sized>(
        &mut self,
        _ode: &impl Ode<S>,
        _guards: &G,
        _t: f64,
        _h: f64,
    ) -> bool {
        true
    }
    fn build_dense(&mut self, _ode: &impl Ode<S>, _t: f64, y: &S, h: f64) -> bool {
        self.prepare_dense(y, h);
        true
    }
    fn advance(&mut self) {
        self.accept();
    }
    fn end_state(&self) -> &S {
        self.y_new()
    }
}
