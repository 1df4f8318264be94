//! walker-sim: the runtime of walker models. [`model::Walker`] is the object-safe interface every
//! generated model implements; hybrid simulation (stance flow and impacts), limit cycles, sweeps,
//! batches of starts, grids and plots work through `&dyn Walker`, so this crate knows no model
//! and is compiled once however many models there are and however often they change. It carries
//! no user interface: the `walker` command and the reproduction of the crossed-frames paper are
//! walker-cli (sim/cli), which draws progress bars for what the library reports through
//! [`progress::Progress`].

#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod bounded_read;
pub mod folder;
pub mod grid;
pub mod hybrid;
pub mod integrate;
pub mod model;
pub mod number;
pub mod plot;
pub mod progress;
pub mod sweep;

/// The linear algebra generated code uses (fixed-size LU), re-exported so a crate generating its
/// own models needs no nalgebra dependency of its own.
pub use nalgebra;
