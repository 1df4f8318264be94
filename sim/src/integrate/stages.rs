//! The buffers a Dormand–Prince stepper holds between steps, shared by DOPRI5 and DOP853: its
//! stage derivatives, the stage argument, the trial solution, the dense-output coefficients, the
//! guards' sample at the trial solution, and its count of right-hand-side evaluations. Both
//! steppers start a solve the same way ([`Stages::init_with`], [`Stages::init_from`]); what the
//! entries of `k` and `rcont` mean is each stepper's own.

use super::events::Guards;
use super::state::{Ode, OdeState};
use super::stepper::{GuardSample, StartSample};

/// `K` stage derivatives and `R` dense-output coefficients of states `S`, all inline.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stages<S, const K: usize, const R: usize> {
    /// Stage derivatives; k\[0\] = f(t, y) is valid between steps.
    pub k: [S; K],
    /// Argument of the stage being evaluated.
    pub y_stage: S,
    /// Solution at t + h of the last trial step.
    pub y_new: S,
    /// Coefficients of the continuous extension of the last accepted step.
    pub rcont: [S; R],
    /// The guards' values and rates at y_new (before the first step: at its start), when they
    /// came with f there.
    pub g_new: GuardSample,
    /// Right-hand-side evaluations since the start (including its own), counted where made.
    pub evals: usize,
}

impl<S: OdeState, const K: usize, const R: usize> Stages<S, K, R> {
    /// Zeroed buffers.
    pub fn new() -> Self {
        let z = S::default();
        Self {
            k: [z; K],
            y_stage: z,
            y_new: z,
            rcont: [z; R],
            g_new: GuardSample::NONE,
            evals: 0,
        }
    }

    /// Buffers shaped like `y` and k\[0\] = f(t, y) (one evaluation), with the guards' values and
    /// rates at (t, y) from the same evaluation where the guards offer it.
    pub fn init_with<G: Guards<S> + ?Sized>(
        &mut self,
        ode: &impl Ode<S>,
        guards: &G,
        t: f64,
        y: &S,
    ) {
        self.shape_like(y);
        self.g_new.evaluate(ode, guards, t, y, &mut self.k[0]);
        self.evals = 1;
    }

    /// [`Stages::init_with`] from the caller's sample of `m` guards at (t, y): no evaluation.
    pub fn init_from(&mut self, y: &S, first: &StartSample<'_>, m: usize) {
        self.shape_like(y);
        self.g_new.take(first, m, &mut self.k[0]);
        self.evals = 0;
    }

    /// Every buffer shaped like y; their old values are overwritten before being read.
    fn shape_like(&mut self, y: &S) {
        for b in self.k.iter_mut().chain(&mut self.rcont) {
            b.reshape_like(y);
        }
        self.y_stage.reshape_like(y);
        self.y_new.reshape_like(y);
    }
}
