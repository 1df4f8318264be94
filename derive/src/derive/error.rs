//! Failures of a derivation: data, never panics.

use crate::model::Position;

/// Why a model's equations could not be derived.
#[derive(Debug, Clone, thiserror::Error)]
pub enum DeriveError {
    /// An expression of the model could not be put into canonical form (a trigonometric argument
    /// that is not linear in the angles, an exponent that is not a constant, ...).
    #[error("{file}:{}:{}: {message}\n  help: {help}", position.line, position.column)]
    Expression {
        /// The model file.
        file: String,
        /// Where in the file the expression is.
        position: Position,
        /// What is wrong.
        message: String,
        /// What to do about it.
        help: String,
    },
    /// The stance mass matrix or the impact system is singular.
    #[error("{file}: {what} is singular: {help}")]
    Singular {
        /// The model file.
        file: String,
        /// Which matrix or system (e.g. `the stance mass matrix`).
        what: String,
        /// What to do about it.
        help: String,
    },
    /// The limit of a parameter declared `limit = 0` could not be taken (an infinite limit, a
    /// singular leading-order mass matrix, the parameter inside a sine or a square root).
    #[error("{file}:{}:{}: {message}\n  help: {help}", position.line, position.column)]
    Limit {
        /// The model file.
        file: String,
        /// Where the limit parameter is declared.
        position: Position,
        /// What is wrong.
        message: String,
        /// What to do about it.
        help: String,
    },
    /// The phase graph cannot be derived: a lock that is not linear in the coordinates, a joint
    /// between bodies without an angle, a relabel that does not close the step.
    #[error("{file}: {message}\n  help: {help}")]
    Graph {
        /// The model file.
        file: String,
        /// What is wrong.
        message: String,
        /// What to do about it.
        help: String,
    },
    /// A derived equation is no number at the parameters' defaults (see `at_defaults.rs`).
    #[error("{file}: {message}\n  help: {help}")]
    AtDefaults {
        /// The model file.
        file: String,
        /// Which equation, and where it was evaluated.
        message: String,
        /// What to do about it.
        help: String,
    },
    /// The derivation as a whole needed more work than its budget (see [`super::stance::derive`]).
    #[error("{file}: {message}\n  help: {help}")]
    Budget {
        /// The model file.
        file: String,
        /// What ran out.
        message: String,
        /// What to do about it.
        help: String,
    },
    /// A substitution needed by the derivation failed.
    #[error("{file}: {message}")]
    Substitution {
        /// The model file.
        file: String,
        /// What is wrong.
        message: String,
    },
}
