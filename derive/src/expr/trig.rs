//! Sine and cosine of linear angle combinations, as phases `e^{i x}`.
//!
//! `cos x = (e^{ix} + e^{-ix}) / 2` and `sin x = (e^{ix} - e^{-ix}) / 2i`, with
//! `x = k1 theta1 + k2 theta2 + ... + c pi`: integer `k`, and `c` a multiple of 1/2 so that
//! `e^{i c pi}` is one of `1, i, -1, -i` and stays exact.

use super::coeff::Coeff;
use super::poly::{Monomial, Poly, Var};
use super::rational::Expr;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

/// `e^{i x}` for a linear angle combination `x`; an error text says why `x` is not one.
pub fn phase_of(x: &Expr) -> Result<Expr, String> {
    if !x.den.is_empty() {
        return Err("a trigonometric argument must be a linear combination of angles (no division by symbols)".into());
    }
    let mut out = Poly::constant(Coeff::one());
    // In the lexicographic order (as before the weighted order), so that which term an error
    // names does not depend on the weights.
    for (m, c) in x.num.terms_lex() {
        let c = &x.coeff * c;
        if !c.is_real() {
            return Err("a trigonometric argument must be real".into());
        }
        let k = c.re.to_big();
        if m.is_one() {
            if !k.is_zero() {
                return Err(format!(
                    "a constant phase must be a multiple of pi/2, found {k}"
                ));
            }
            continue;
        }
        match m.0.as_slice() {
            [(Var::Sym(s), 1)] if &**s == "pi" => {
                let two = BigRational::from_integer(BigInt::from(2));
                let q = &k * &two;
                if !q.is_integer() {
                    return Err(format!("a phase of pi must be a multiple of pi/2, found {k}*pi"));
                }
                let q = q.to_integer().to_i64().ok_or("phase too large")?;
                out = out.mul_term(&Monomial::one(), &Coeff::i_pow(q));
            }
            [(Var::Sym(s), 1)] => {
                if !k.is_integer() {
                    return Err(format!(
                        "angle `{s}` must enter a trigonometric function with an integer factor, found {k}"
                    ));
                }
                let k = k.to_integer().to_i32().ok_or("angle factor too large")?;
                out = out.mul_term(&Monomial::var(Var::Phase(*s), k), &Coeff::one());
            }
            _ => {
                return Err(
                    "a trigonometric argument must be linear in the angles (like `theta1 + phi` or `2*alpha`)".into(),
                )
            }
        }
    }
    Ok(Expr::from_parts(Coeff::one(), out, Vec::new()))
}

/// `e^{ix}` and `e^{-ix}`, both built as phases.
///
/// `e^{-ix}` is `phase_of(-x)`, not `1 / e^{ix}`: for an odd multiple of pi/2 in `x` the phase
/// carries a factor `+-i` (`e^{i(a - pi/2)} = -i e^{ia}`), and the reciprocal of a one-term
/// expression with an imaginary coefficient loses that factor in the canonical form's
/// normalisation (`1/i` came out as `1`), which made `cos(a - pi/2)` a non-real expression that
/// printed as `sin(a)` but evaluated to something else (the slip_cart impact map).
fn phase_pair(x: &Expr) -> Result<(Expr, Expr), String> {
    Ok((phase_of(x)?, phase_of(&x.neg())?))
}

/// `cos x`.
pub fn cos(x: &Expr) -> Result<Expr, String> {
    let (e, inv) = phase_pair(x)?;
    Ok(e.add(&inv).mul(&Expr::ratio(1, 2)))
}

/// `sin x`.
pub fn sin(x: &Expr) -> Result<Expr, String> {
    let (e, inv) = phase_pair(x)?;
    // 1 / 2i = -i / 2
    let half_minus_i = Expr::from_coeff(Coeff::imag(BigRational::new((-1).into(), 2.into())));
    Ok(e.sub(&inv).mul(&half_minus_i))
}
