//! From a parsed [`Ast`] to the canonical [`Expr`], resolving symbols through the caller.
//!
//! Bounded when asked ([`from_ast_limited`]): before each product, sum, reciprocal and power it
//! estimates an upper bound of the result's terms, largest exponent and coefficient digits from
//! the operands (a product of `t1` and `t2` terms has at most `t1*t2`; `sqrt(u)^2` becomes `u`),
//! and refuses an operation that could exceed [`Limits`]; so no expansion starts that could run
//! for minutes. The recursion follows the parse tree, whose depth the parser has bounded.

use super::ast::{Ast, AstKind, BinOp, Span};
use super::coeff::Coeff;
use super::poly::{Poly, Var};
use super::rational::Expr;
use super::trig;
use crate::model::Limits;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Zero;
use std::sync::Arc;

/// Why an expression could not be put into canonical form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    /// What went wrong, naming the offending piece.
    pub message: String,
    /// Where in the expression source.
    pub span: Span,
    /// What to write instead.
    pub help: String,
}

const TRIG_HELP: &str = "write trigonometric arguments as integer combinations of angles plus \
                         multiples of pi/2, e.g. `theta1 - theta2` or `2*alpha + pi/2`";
const EXPONENT_HELP: &str = "write the exponent as a constant integer or half-integer, e.g. \
                             `x^2`, `x^-1` or `x^(3/2)`; for other powers there is no rule";
const ZERO_HELP: &str = "the divisor is zero for every value of the parameters (e.g. `1/0` or \
                         `x/(a - a)`): fix the divisor";

fn err<T>(span: Span, message: impl Into<String>, help: &str) -> Result<T, ExprError> {
    Err(ExprError {
        message: message.into(),
        span,
        help: help.into(),
    })
}

/// Converts `ast`; `resolve` maps a symbol name to its expression (`None`: unknown symbol).
/// `pi` is always known. No size limits: for expressions already checked by
/// [`from_ast_limited`] (as every model expression is at validation) or built by the program.
pub fn from_ast(ast: &Ast, resolve: &dyn Fn(&str) -> Option<Expr>) -> Result<Expr, ExprError> {
    Convert {
        resolve,
        limits: None,
    }
    .expr(ast)
}

/// Converts `ast` like [`from_ast`], refusing any operation whose result could exceed `limits`
/// (terms, degree, coefficient digits, sqrt nesting, power) with an error at the operation.
pub fn from_ast_limited(
    ast: &Ast,
    resolve: &dyn Fn(&str) -> Option<Expr>,
    limits: &Limits,
) -> Result<Expr, ExprError> {
    Convert {
        resolve,
        limits: Some(limits),
    }
    .expr(ast)
}

/// An upper bound of an expression's size (as `f64`, so products of bounds cannot overflow).
#[derive(Clone, Copy, Debug)]
struct Size {
    /// Terms of the numerator.
    terms: f64,
    /// Largest exponent of any variable, and largest denominator multiplicity.
    degree: f64,
    /// Decimal digits of the largest coefficient.
    digits: f64,
}

impl Size {
    const ONE: Size = Size {
        terms: 1.0,
        degree: 0.0,
        digits: 1.0,
    };

    /// The bound of a product of two expressions of these sizes, whose numerators share the
    /// square-root atoms of size `shared` (`sqrt(u)*sqrt(u)` becomes `u`).
    fn mul(self, o: Size, shared: Size) -> Size {
        Size {
            terms: self.terms * o.terms * shared.terms,
            degree: self.degree + o.degree + shared.degree,
            digits: self.digits
                + o.digits
                + shared.digits
                + self.terms.min(o.terms).max(1.0).log10()
                + 1.0,
        }
    }

    /// The bound of the `k`-th power, through `k` products.
    fn pow(self, k: u32, shared: Size) -> Size {
        let mut r = self;
        for _ in 1..k {
            r = r.mul(self, shared);
        }
        if shared.terms <= 1.0 {
            // A sum of t terms to the k has at most C(t + k - 1, k) terms.
            r.terms = r.terms.min(binomial(self.terms + f64::from(k) - 1.0, k));
        }
        r
    }
}

/// `C(n, k)` as a float.
fn binomial(n: f64, k: u32) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - f64::from(i)) / f64::from(i + 1))
}

fn digits(r: &BigRational) -> f64 {
    (r.numer().bits() + r.denom().bits()) as f64 * std::f64::consts::LOG10_2 + 1.0
}

fn coeff_digits(c: &Coeff) -> f64 {
    digits(&c.re.to_big()) + digits(&c.im.to_big())
}

fn poly_size(p: &Poly) -> Size {
    let mut s = Size {
        terms: p.0.len() as f64,
        degree: 0.0,
        digits: 0.0,
    };
    for (m, c) in &p.0 {
        for (_, e) in &m.0 {
            s.degree = s.degree.max(f64::from(e.unsigned_abs()));
        }
        s.digits = s.digits.max(coeff_digits(c));
    }
    s
}

fn size(e: &Expr) -> Size {
    let mut s = poly_size(&e.num);
    s.digits += coeff_digits(&e.coeff);
    for (f, k) in &e.den {
        let fs = poly_size(f);
        s.degree = s.degree.max(fs.degree).max(f64::from(*k));
        s.digits = s.digits.max(fs.digits);
    }
    s
}

/// The square-root atoms (with a polynomial argument) in an expression's numerator.
fn sqrt_atoms(e: &Expr) -> Vec<&Arc<Expr>> {
    let mut out: Vec<&Arc<Expr>> = Vec::new();
    for m in e.num.0.keys() {
        for (v, _) in &m.0 {
            if let Var::Sqrt(u) = v {
                if u.den.is_empty() && !out.iter().any(|x| Arc::ptr_eq(x, u) || x == &u) {
                    out.push(u);
                }
            }
        }
    }
    out
}

/// What multiplying `a` by `b` adds through their shared square-root atoms.
fn shared(a: &Expr, b: &Expr) -> Size {
    let bs = sqrt_atoms(b);
    let mut s = Size {
        terms: 1.0,
        degree: 0.0,
        digits: 0.0,
    };
    for u in sqrt_atoms(a) {
        if bs.iter().any(|v| v == &u) {
            let us = size(u);
            s.terms *= us.terms;
            s.degree += us.degree;
            s.digits += us.digits;
        }
    }
    s
}

/// How deeply square roots nest in `e` (`sqrt(1 + sqrt(x))`: 2).
fn sqrt_nesting(e: &Expr) -> usize {
    let mut polys: Vec<&Poly> = vec![&e.num];
    polys.extend(e.den.iter().map(|(f, _)| f));
    polys
        .into_iter()
        .flat_map(|p| p.0.keys())
        .flat_map(|m| m.0.iter())
        .map(|(v, _)| match v {
            Var::Sqrt(u) => 1 + sqrt_nesting(u),
            _ => 0,
        })
        .max()
        .unwrap_or(0)
}

struct Convert<'a> {
    resolve: &'a dyn Fn(&str) -> Option<Expr>,
    limits: Option<&'a Limits>,
}

impl Convert<'_> {
    /// Checks an estimated size against the limits before an operation at `span`.
    fn check(&self, s: Size, span: Span, what: &str) -> Result<(), ExprError> {
        let Some(l) = self.limits else {
            return Ok(());
        };
        if s.terms > l.terms as f64 {
            return err(
                span,
                format!(
                    "{what} could expand to {:.0} terms, more than the limit of {} (terms)",
                    s.terms.min(1e30),
                    l.terms
                ),
                &l.raise_help(
                    "terms",
                    "keep sums unexpanded: move a large factor into a derived parameter, ",
                ),
            );
        }
        if s.degree > l.degree as f64 {
            return err(
                span,
                format!(
                    "{what} could give an exponent of {:.0}, more than the limit of {} (degree)",
                    s.degree.min(1e30),
                    l.degree
                ),
                &l.raise_help("degree", "use smaller powers and angle multiples; "),
            );
        }
        if s.digits > l.coefficient_digits as f64 {
            return err(
                span,
                format!(
                    "{what} could give a number of {:.0} digits, more than the limit of {} \
                     (coefficient_digits)",
                    s.digits.min(1e30),
                    l.coefficient_digits
                ),
                &l.raise_help(
                    "coefficient_digits",
                    "use numbers of moderate size (or a parameter for a large one); ",
                ),
            );
        }
        Ok(())
    }

    fn mul(&self, x: &Expr, y: &Expr, span: Span) -> Result<Expr, ExprError> {
        if self.limits.is_some() {
            self.check(size(x).mul(size(y), shared(x, y)), span, "this product")?;
        }
        Ok(x.mul(y))
    }

    /// The bound of the numerator of `x` brought onto the common denominator of `x` and `y`.
    fn lifted(x: &Expr, y: &Expr) -> Size {
        let mut s = size(x);
        // In the lexicographic order: the bound depends on the order of the factors, and a
        // refusal's text must not depend on the monomial weights.
        for (f, e) in y.den_lex() {
            let have = x.den.iter().find(|(g, _)| g == f).map_or(0, |g| g.1);
            if *e > have {
                let fs = poly_size(f).pow(e - have, Size::ONE);
                s = s.mul(fs, Size::ONE);
            }
        }
        s
    }

    fn add(&self, x: &Expr, y: &Expr, span: Span) -> Result<Expr, ExprError> {
        if self.limits.is_some() {
            let (a, b) = (Self::lifted(x, y), Self::lifted(y, x));
            let s = Size {
                terms: a.terms + b.terms,
                degree: a.degree.max(b.degree),
                digits: a.digits.max(b.digits) + 1.0,
            };
            self.check(s, span, "this sum")?;
        }
        Ok(x.add(y))
    }

    fn recip(&self, x: &Expr, span: Span) -> Result<Option<Expr>, ExprError> {
        if self.limits.is_some() {
            let mut s = Size::ONE;
            s.digits = size(x).digits;
            for (f, e) in x.den_lex() {
                s = s.mul(poly_size(f).pow(*e, Size::ONE), Size::ONE);
            }
            self.check(s, span, "this quotient")?;
        }
        Ok(x.recip())
    }

    fn pow(&self, x: &Expr, k: i32, span: Span) -> Result<Option<Expr>, ExprError> {
        if self.limits.is_some() && k != 0 {
            let base = if k < 0 {
                match self.recip(x, span)? {
                    Some(r) => r,
                    None => return Ok(None),
                }
            } else {
                x.clone()
            };
            let s = size(&base).pow(k.unsigned_abs(), shared(&base, &base));
            self.check(s, span, "this power")?;
        }
        Ok(x.pow(k))
    }

    fn sqrt(&self, x: Expr, span: Span) -> Result<Expr, ExprError> {
        let r = Expr::sqrt(x);
        if let Some(l) = self.limits {
            let n = sqrt_nesting(&r);
            if n > l.sqrt_nesting {
                return err(
                    span,
                    format!(
                        "square roots nest {n} deep here, more than the limit of {} \
                         (sqrt_nesting)",
                        l.sqrt_nesting
                    ),
                    &l.raise_help(
                        "sqrt_nesting",
                        "move an inner root into a derived parameter, ",
                    ),
                );
            }
        }
        Ok(r)
    }

    /// Checks the size of a result that was not estimated beforehand.
    fn after(&self, e: Expr, span: Span, what: &str) -> Result<Expr, ExprError> {
        self.check(size(&e), span, what)?;
        Ok(e)
    }

    fn expr(&self, ast: &Ast) -> Result<Expr, ExprError> {
        match &ast.kind {
            AstKind::Number(s) => match parse_decimal(s) {
                Some(r) => Ok(Expr::rational(r)),
                None => err(
                    ast.span,
                    format!("`{s}` is not a decimal number (or too large)"),
                    "write a decimal number such as `9.81` or `1e-3`",
                ),
            },
            AstKind::Symbol(s) if s == "pi" => Ok(Expr::symbol("pi")),
            AstKind::Symbol(s) => match (self.resolve)(s) {
                Some(e) => Ok(e),
                None => err(
                    ast.span,
                    format!("unknown symbol `{s}`"),
                    "use a name declared in the model",
                ),
            },
            AstKind::Neg(a) => Ok(self.expr(a)?.neg()),
            AstKind::Binary(op, a, b) => {
                let x = self.expr(a)?;
                match op {
                    BinOp::Add => self.add(&x, &self.expr(b)?, ast.span),
                    BinOp::Sub => self.add(&x, &self.expr(b)?.neg(), ast.span),
                    BinOp::Mul => self.mul(&x, &self.expr(b)?, ast.span),
                    BinOp::Div => match self.reciprocal(b)? {
                        Some(r) => self.mul(&x, &r, ast.span),
                        None => err(b.span, "division by zero", ZERO_HELP),
                    },
                    BinOp::Pow => match self.exponent(b)? {
                        Exponent::Int(k) => match self.pow(&x, k, ast.span)? {
                            Some(v) => Ok(v),
                            None => err(ast.span, "negative power of zero", ZERO_HELP),
                        },
                        Exponent::Half(k) => {
                            let s = self.sqrt(x, ast.span)?;
                            self.pow(&s, k, ast.span)?.map_or_else(
                                || err(ast.span, "negative power of zero", ZERO_HELP),
                                Ok,
                            )
                        }
                    },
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
                        "call it with exactly one argument, e.g. `sin(x)`",
                    );
                }
                let x = self.expr(&args[0])?;
                let trig_error = |m: String| ExprError {
                    message: m,
                    span: args[0].span,
                    help: TRIG_HELP.into(),
                };
                match name.as_str() {
                    "sin" => self.after(trig::sin(&x).map_err(trig_error)?, ast.span, "this sine"),
                    "cos" => {
                        self.after(trig::cos(&x).map_err(trig_error)?, ast.span, "this cosine")
                    }
                    "sqrt" => self.sqrt(x, ast.span),
                    _ => err(
                        *name_span,
                        format!("unknown function `{name}` (known: sin, cos, sqrt)"),
                        "the functions are sin, cos and sqrt; write powers with `^`",
                    ),
                }
            }
        }
    }

    /// `1 / ast`, keeping products and powers of the divisor as separate denominator factors
    /// (so that a printed `a/((b + c)*(d + e)^2)` reads back to the same canonical form).
    fn reciprocal(&self, ast: &Ast) -> Result<Option<Expr>, ExprError> {
        match &ast.kind {
            AstKind::Binary(BinOp::Mul, a, b) => {
                let (Some(x), Some(y)) = (self.reciprocal(a)?, self.reciprocal(b)?) else {
                    return Ok(None);
                };
                Ok(Some(self.mul(&x, &y, ast.span)?))
            }
            AstKind::Binary(BinOp::Div, a, b) => {
                let Some(x) = self.reciprocal(a)? else {
                    return Ok(None);
                };
                Ok(Some(self.mul(&x, &self.expr(b)?, ast.span)?))
            }
            AstKind::Neg(a) => Ok(self.reciprocal(a)?.map(|x| x.neg())),
            AstKind::Binary(BinOp::Pow, a, b) => match self.exponent(b)? {
                Exponent::Int(k) => {
                    let Some(x) = self.reciprocal(a)? else {
                        return Ok(None);
                    };
                    self.pow(&x, k, ast.span)
                }
                Exponent::Half(_) => {
                    let x = self.expr(ast)?;
                    self.recip(&x, ast.span)
                }
            },
            _ => {
                let x = self.expr(ast)?;
                self.recip(&x, ast.span)
            }
        }
    }

    fn exponent(&self, ast: &Ast) -> Result<Exponent, ExprError> {
        let e = self.expr(ast)?;
        let Some(r) = e.as_rational() else {
            return err(
                ast.span,
                "an exponent must be a constant integer or half-integer",
                EXPONENT_HELP,
            );
        };
        let two = BigRational::from_integer(BigInt::from(2));
        let twice = &r * &two;
        if !twice.is_integer() {
            return err(
                ast.span,
                format!("the exponent {r} is not an integer or half-integer"),
                EXPONENT_HELP,
            );
        }
        let max = self.limits.map_or(32, |l| l.power) as i32;
        let k: i32 =
            match i32::try_from(twice.to_integer()) {
                Ok(k) if k.abs() <= 2 * max => k,
                _ => return err(
                    ast.span,
                    format!("exponent {r} too large (at most {max}, the limit `power`)"),
                    "write smaller powers, or a parameter for a large value; this limit is fixed",
                ),
            };
        if k % 2 == 0 {
            Ok(Exponent::Int(k / 2))
        } else {
            Ok(Exponent::Half(k))
        }
    }
}

enum Exponent {
    Int(i32),
    /// `k / 2` with odd `k`.
    Half(i32),
}

/// Exact value of a decimal literal such as `9.81`, `2`, `1e-3`, `2.5E+2`. `None` for anything
/// else, and for a literal beyond the fixed limits (digits, exponent) of [`Limits::default`].
pub fn parse_decimal(s: &str) -> Option<BigRational> {
    let limits = Limits::default();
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
    if int.len() + frac.len() > limits.number_digits || exp.unsigned_abs() > limits.number_exponent
    {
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
    Some(r)
}
