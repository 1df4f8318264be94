//! walker-sim: hybrid simulation of generated walker models (stance flow and impacts), limit
//! cycles, sweeps and plots, and the `walker` command-line tool.

pub mod analysis;
pub mod cli;
pub mod hybrid;
pub mod integrate;
pub mod model;
pub mod plot;
pub mod reproduce;
pub mod sweep;

/// The linear algebra generated code uses (fixed-size LU), re-exported so a crate generating its
/// own models needs no nalgebra dependency of its own.
pub use nalgebra;
