//! From a parsed [`Ast`] to the canonical [`Expr`], resolving symbols through the caller.

use super::ast::{Ast, AstKind, BinOp, Span};
use super::rational::Expr;
use super::trig;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

/// Why an expression could not be put into canonical form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    /// What went wrong, naming the offending piece.
    pub message: String,
    /// Where in the expression source.
    pub span: Span,
}

fn err<T>(span: Span, message: impl Into<String>) -> Result<T, ExprError> {
    Err(ExprError {
        message: message.into(),
        span,
    })
}

/// Converts `ast`; `resolve` maps a symbol name to its expression (`None`: unknown symbol).
/// `pi` is always known.
pub fn from_ast(ast: &Ast, resolve: &dyn Fn(&str) -> Option<Expr>) -> Result<Expr, ExprError> {
    match &ast.kind {
        AstKind::Number(s) => match parse_decimal(s) {
            Some(r) => Ok(Expr::rational(r)),
            None => err(ast.span, format!("`{s}` is not a decimal number")),
        },
        AstKind::Symbol(s) if s == "pi" => Ok(Expr::symbol("pi")),
        AstKind::Symbol(s) => match resolve(s) {
            Some(e) => Ok(e),
            None => err(ast.span, format!("unknown symbol `{s}`")),
        },
        AstKind::Neg(a) => Ok(from_ast(a, resolve)?.neg()),
        AstKind::Binary(op, a, b) => {
            let x = from_ast(a, resolve)?;
            match op {
                BinOp::Add => Ok(x.add(&from_ast(b, resolve)?)),
                BinOp::Sub => Ok(x.sub(&from_ast(b, resolve)?)),
                BinOp::Mul => Ok(x.mul(&from_ast(b, resolve)?)),
                BinOp::Div => match reciprocal(b, resolve)? {
                    Some(r) => Ok(x.mul(&r)),
                    None => err(b.span, "division by zero"),
                },
                BinOp::Pow => {
                    let k = integer_exponent(b, resolve)?;
                    match k {
                        Exponent::Int(k) => match x.pow(k) {
                            Some(v) => Ok(v),
                            None => err(ast.span, "negative power of zero"),
                        },
                        Exponent::Half(k) => {
                            let s = Expr::sqrt(x);
                            s.pow(k)
                                .map_or_else(|| err(ast.span, "negative power of zero"), Ok)
                        }
                    }
                }
            }
        }
        AstKind::Call {
            name,
            name_span,
            args,
        } => {
            if args.len() != 1 {
                return err(
                    *name_span,
                    format!("`{name}` takes one argument, {} given", args.len()),
                );
            }
            let x = from_ast(&args[0], resolve)?;
            match name.as_str() {
                "sin" => trig::sin(&x).map_err(|m| ExprError {
                    message: m,
                    span: args[0].span,
                }),
                "cos" => trig::cos(&x).map_err(|m| ExprError {
                    message: m,
                    span: args[0].span,
                }),
                "sqrt" => Ok(Expr::sqrt(x)),
                _ => err(
                    *name_span,
                    format!("unknown function `{name}` (known: sin, cos, sqrt)"),
                ),
            }
        }
    }
}

/// `1 / ast`, keeping products and powers of the divisor as separate denominator factors
/// (so that a printed `a/((b + c)*(d + e)^2)` reads back to the same canonical form).
fn reciprocal(
    ast: &Ast,
    resolve: &dyn Fn(&str) -> Option<Expr>,
) -> Result<Option<Expr>, ExprError> {
    match &ast.kind {
        AstKind::Binary(BinOp::Mul, a, b) => {
            let (Some(x), Some(y)) = (reciprocal(a, resolve)?, reciprocal(b, resolve)?) else {
                return Ok(None);
            };
            Ok(Some(x.mul(&y)))
        }
        AstKind::Binary(BinOp::Div, a, b) => {
            let Some(x) = reciprocal(a, resolve)? else {
                return Ok(None);
            };
            Ok(Some(x.mul(&from_ast(b, resolve)?)))
        }
        AstKind::Neg(a) => Ok(reciprocal(a, resolve)?.map(|x| x.neg())),
        AstKind::Binary(BinOp::Pow, a, b) => match integer_exponent(b, resolve)? {
            Exponent::Int(k) => {
                let Some(x) = reciprocal(a, resolve)? else {
                    return Ok(None);
                };
                Ok(x.pow(k))
            }
            Exponent::Half(_) => Ok(from_ast(ast, resolve)?.recip()),
        },
        _ => Ok(from_ast(ast, resolve)?.recip()),
    }
}

enum Exponent {
    Int(i32),
    /// `k / 2` with odd `k`.
    Half(i32),
}

fn integer_exponent(
    ast: &Ast,
    resolve: &dyn Fn(&str) -> Option<Expr>,
) -> Result<Exponent, ExprError> {
    let e = from_ast(ast, resolve)?;
    let Some(r) = e.as_rational() else {
        return err(
            ast.span,
            "an exponent must be a constant integer or half-integer",
        );
    };
    let two = BigRational::from_integer(BigInt::from(2));
    let twice = &r * &two;
    if !twice.is_integer() {
        return err(
            ast.span,
            "an exponent must be a constant integer or half-integer",
        );
    }
    let k: i32 = match i32::try_from(twice.to_integer()) {
        Ok(k) if k.abs() <= 64 => k,
        _ => return err(ast.span, "exponent too large (at most 32)"),
    };
    if k % 2 == 0 {
        Ok(Exponent::Int(k / 2))
    } else {
        Ok(Exponent::Half(k))
    }
}

/// Exact value of a decimal literal such as `9.81`, `2`, `1e-3`, `2.5E+2`.
pub fn parse_decimal(s: &str) -> Option<BigRational> {
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().ok()?),
        None => (s, 0),
    };
    let (int, frac) = match mant.find('.') {
        Some(i) => (&mant[..i], &mant[i + 1..]),
        None => (mant, ""),
    };
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    if !int.chars().chain(frac.chars()).all(|c| c.is_ascii_digit()) {
        return None;
    }
    let digits: BigInt = format!("{int}{frac}").parse().ok()?;
    let scale = exp - frac.len() as i32;
    let ten = BigInt::from(10);
    let mut r = BigRational::from_integer(digits);
    let p = num_traits::pow(ten, scale.unsigned_abs() as usize);
    if scale >= 0 {
        r *= BigRational::from_integer(p);
    } else {
        r /= BigRational::from_integer(p);
    }
    if r.is_zero() {
        return Some(BigRational::zero());
    }
    let _ = BigRational::one();
    Some(r)
}
