//! walker-sim: the runtime of walker models. [`model::Walker`] is the object-safe interface every
//! generated model implements; hybrid simulation (stance flow and impacts), limit cycles, sweeps,
//! batches of starts, plots and the `walker` command work through `&dyn Walker`, so this crate
//! knows no model and is compiled once however many models there are and however often they change.

#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod cli;
pub mod grid;
pub mod hybrid;
pub mod integrate;
pub mod model;
pub mod plot;
pub mod progress;
pub mod reproduce;
pub mod sweep;

/// The linear algebra generated code uses (fixed-size LU), re-exported so a crate generating its
/// own models needs no nalgebra dependency of its own.
pub use nalgebra;
