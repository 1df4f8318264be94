//! Our own explicit Runge–Kutta integrators for hybrid (smooth flow + impact)
//! simulation: Dormand–Prince 5(4) for loose tolerances and DOP853
//! (Dormand–Prince 8(5,3)) for tight ones, chosen by tolerance
//! ([`Method::Auto`]), with adaptive steps, dense output (order 4 and 7)
//! and event location on that dense output.
//!
//! # Why not a crate
//!
//! The crates we tried mishandle exactly what a walker needs. With diffsol,
//! resetting the state after an event missed the next bounce; the root
//! finder of the `differential-equations` crate returned a point that is not
//! a root. A walker lives on these two operations: stop precisely at
//! heel-strike, apply the impact map, and restart from a state where the
//! new swing foot is *on* the ground without firing again at once. We also
//! want a fixed-size state and no allocation per step, since a limit-cycle
//! search or parameter sweep runs millions of steps.
//!
//! # Pieces
//!
//! * [`state`]: the state bound [`OdeState`] (`[f64; N]`, or the simulator's run-time-length
//!   [`crate::model::State`]) and [`Ode`].
//! * [`dopri5`]: tableau, trial step with embedded error estimate,
//!   controller constants (safety 0.9, factor limits [0.2, 10],
//!   Lund stabilisation β = 0.04), and Shampine's continuous extension
//!   (Hairer's `contd5`).
//! * [`dop853`] (coefficients in `dop853_tableau`): twelve stages, Hairer's
//!   5th/3rd-order error estimate, f(t + h, y_new) only after acceptance,
//!   the order-7 continuous extension with three extra stages built only when
//!   guards need it (Hairer's `contd8`), controller constants (exponent 1/8,
//!   safety 0.9, factor limits [0.333, 6], β = 0).
//! * `stepsize`: Hairer's controller and initial step estimate, shared;
//!   `stepper`: what the driver needs from either method.
//! * [`events`]: [`Guards`], [`Direction`], the no-re-arm rule
//!   ([`Arming`]), sub-sampling of each step and the refinement of a crossing.
//! * [`solve`]: [`Options`], [`Stop`], [`Stats`] and [`Integrator::solve`].
//!
//! # Events and resets
//!
//! Guards are sampled at `samples_per_step` points of each accepted step's
//! continuous extension, so a guard that dips below zero and comes back
//! within one step is found when a sub-sample lands in the dip (a dip
//! narrower than `h / samples_per_step` can still be missed; bound `h_max`
//! if that matters: DOP853's steps are several times longer than DOPRI5's at
//! the same tolerance, so the same `samples_per_step` samples more coarsely). The earliest crossing in the step wins (ties: lowest
//! guard index); its time is refined to `event_tol` on the dense output and
//! the returned state is the dense-output state there, on the triggering
//! side of the guard. After applying a reset, pass
//! [`Arming::after_reset`] to the next solve: a guard at (or within a small
//! clearance of) zero, or on its triggering side, stays disarmed until it
//! has moved to its non-triggering side by more than the clearance.
//!
//! # Units
//!
//! The integrator is unit-agnostic: t is in whatever unit the right-hand
//! side uses (seconds in the walker models), tolerances are in the units of
//! the state components, and `event_tol` is relative to the time scale.
//!
//! # No allocation
//!
//! All buffers are inline `S` values (DOPRI5: `[S; 7]` stages, `[S; 5]` dense
//! coefficients; DOP853: `[S; 16]` and `[S; 8]`; `[f64; MAX_GUARDS]` guard
//! values), the integrator holds the stepper of its method inline (an enum,
//! no `Box`); the stepping types are
//! `Copy`, hence contain no `Vec` or `Box` (checked structurally in the
//! tests). The tests additionally count heap allocations made on the test
//! thread during whole solves with a counting global allocator and require
//! zero.

mod crossing;
pub mod dop853;
mod dop853_tableau;
pub mod dopri5;
pub mod events;
mod settle;
pub mod solve;
mod stages;
pub mod state;
mod stepper;
mod stepsize;

#[cfg(test)]
mod tests;

pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use events::{Arming, DenseOutput, Direction, Guards, NoGuards, DEFAULT_CLEARANCE, MAX_GUARDS};
pub use solve::{Integrator, Method, Options, Stats, Stop, Tolerances, AUTO_DOP853_BELOW};
pub use state::{Ode, OdeState};
pub(crate) use stepper::StartSample;
#[cfg(test)]
mod tests_dop853;
