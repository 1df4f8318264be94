//! The state bound and the right-hand-side trait.
//!
//! A state is any `Copy` container of `f64`s with inline storage: `[f64; N]`,
//! or the simulator's [`crate::model::State`] whose length is set at run time
//! within a fixed capacity. The integrator keeps a handful of values of this
//! type as stage buffers, so nothing it does while stepping touches the heap.

/// State vector bound: inline storage, no heap. `[f64; N]` satisfies it.
///
/// `Default` may be an empty placeholder: the integrator shapes its buffers
/// after the initial state with [`OdeState::zeros_like`].
pub trait OdeState: Copy + Default + AsRef<[f64]> + AsMut<[f64]> {
    /// A zero state of the same length as `self`.
    fn zeros_like(&self) -> Self;
    /// Give `self` the length of `like`; its values are then unspecified (a stage buffer is
    /// written before it is read). The default zeroes it; a state whose length is already right
    /// may skip that.
    fn reshape_like(&mut self, like: &Self) {
        *self = like.zeros_like();
    }
}

impl<const N: usize> OdeState for [f64; N]
where
    [f64; N]: Default,
{
    fn zeros_like(&self) -> Self {
        [0.0; N]
    }
    /// An array has its length already: nothing to do.
    fn reshape_like(&mut self, _like: &Self) {}
}

/// A right-hand side dy/dt = f(t, y). Must not fail and must not allocate.
///
/// A value that cannot be computed should be written as NaN; the integrator
/// then stops with `Stop::NonFinite`.
pub trait Ode<S: OdeState> {
    /// Write f(t, y) into `dy`.
    fn rhs(&self, t: f64, y: &S, dy: &mut S);
}

/// Closures `|t, y, dy| ...` are right-hand sides.
impl<S: OdeState, F: Fn(f64, &S, &mut S)> Ode<S> for F {
    fn rhs(&self, t: f64, y: &S, dy: &mut S) {
        self(t, y, dy)
    }
}

/// Whether every component is finite (inlined: it runs after every stage).
#[inline(always)]
pub(crate) fn all_finite<S: OdeState>(y: &S) -> bool {
    y.as_ref().iter().all(|v| v.is_finite())
}

/// Largest absolute component (0 for an empty state).
pub(crate) fn max_abs<S: OdeState>(y: &S) -> f64 {
    y.as_ref().iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}
