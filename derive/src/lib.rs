//! walker-derive: reads a walker model file and derives its dynamics symbolically, then emits Rust.
//!
//! Pure stages, I/O only in [`Builder`] (and [`generate_dir`]):
//! `model::parse_model(&str) -> Model`, `derive::derive(&Model) -> Equations`,
//! `emit::emit(&Equations) -> String`.

#![warn(missing_docs)]

pub mod derive;
pub mod emit;
pub mod expr;
mod generate;
pub mod model;

pub use derive::{derive as derive_equations, DeriveError, Equations};
pub use generate::{generate_dir, generate_model, model_files, Builder, GenerateError, Generated};
