//! Failures of a derivation: data, never panics.

use crate::model::Position;

/// Why a model's equations could not be derived.
#[derive(Debug, Clone, thiserror::Error)]
pub enum DeriveError {
    /// An expression of the model could not be put into canonical form (a trigonometric argument
    /// that is not linear in the angles, an exponent that is not a constant, ...).
    #[error("{file}:{}:{}: {message}\n  help: {help}", position.line, position.column)]
    Expression {
        file: String,
        position: Position,
        message: String,
        help: String,
    },
    /// The stance mass matrix or the impact system is singular.
    #[error("{file}: {what} is singular: {help}")]
    Singular {
        file: String,
        what: String,
        help: String,
    },
    /// A substitution needed by the derivation failed.
    #[error("{file}: {message}")]
    Substitution { file: String, message: String },
}
