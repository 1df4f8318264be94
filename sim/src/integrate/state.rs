//! The state bound and the right-hand-side trait.
//!
//! A state is any fixed-size, `Copy` container of `f64`s; `[f64; N]` is the
//! intended one. The integrator keeps a handful of values of this type as
//! stage buffers, so nothing it does while stepping touches the heap.

/// State vector bound: fixed size, no heap. `[f64; N]` satisfies it.
///
/// Every value of the type must have the same length as `S::default()`;
/// `Integrator::solve` checks this for the initial state.
pub trait OdeState: Copy + Default + AsRef<[f64]> + AsMut<[f64]> {}
impl<T: Copy + Default + AsRef<[f64]> + AsMut<[f64]>> OdeState for T {}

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

/// Whether every component is finite.
pub(crate) fn all_finite<S: OdeState>(y: &S) -> bool {
    y.as_ref().iter().all(|v| v.is_finite())
}

/// Largest absolute component (0 for an empty state).
pub(crate) fn max_abs<S: OdeState>(y: &S) -> f64 {
    y.as_ref().iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}
