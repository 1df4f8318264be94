//! Symbol resolution: model expressions to canonical expressions.

use super::error::DeriveError;
use crate::expr::{ast::Ast, from_ast, Expr};
use crate::model::{Expression, Model};

/// Canonical form of a model expression, with every name kept as a symbol (parameters stay
/// symbolic so the equations read like the paper; derived parameters are evaluated later).
pub(crate) fn canon(model: &Model, e: &Expression) -> Result<Expr, DeriveError> {
    canon_ast(model, e, &e.ast)
}

fn canon_ast(model: &Model, e: &Expression, ast: &Ast) -> Result<Expr, DeriveError> {
    // The model loader has already checked every symbol against its scope.
    from_ast(ast, &|s| Some(Expr::symbol(s))).map_err(|err| DeriveError::Expression {
        file: model.file.clone(),
        position: e.position,
        message: format!("in `{}`: {}", e.source, err.message),
        help: "write trigonometric arguments as integer combinations of angles plus multiples of pi/2, and exponents as constants".into(),
    })
}

/// `NAME_dot`, the velocity symbol of a coordinate.
pub fn velocity(name: &str) -> String {
    format!("{name}_dot")
}
