//! The runtime interface between generated models and the simulator.
//!
//! A model is a value implementing the object-safe [`Walker`] trait (its parameters inside it),
//! and the simulator works through `&dyn Walker`: its code is compiled once, here, whatever the
//! models, so editing a model file recompiles only that model's generated code and what links it.
//! States cross the interface as slices `[q; q']` of length 2n; inside the simulator they live in
//! the fixed-capacity [`State`] (at most [`MAX_DOF`] coordinates), so the numeric core allocates
//! nothing.

pub mod constrained;
mod gait;
mod info;
mod phase;
mod state;
pub mod trig;
mod walker;

pub use gait::{column, GaitDescriptor, VelocityRatio};
pub use info::{
    exact, unphysical, within_magnitudes, ParamInfo, ParamRange, Physical, SetError, MAGNITUDES,
};
pub use phase::{FallInfo, JointInfo, TransitionInfo, MAX_EXITS, ONE_PHASE};
pub use state::{State, MAX_DOF, MAX_STATE};
pub use walker::Walker;

/// Most contact points a model may have: the event locator watches 32 guards, two of which are
/// the fall guards (the model-file parser enforces the same limit).
pub const MAX_CONTACTS: usize = 30;
