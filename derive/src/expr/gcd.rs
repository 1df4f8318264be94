//! Greatest common divisors of multivariate Laurent polynomials over Q(i), so that a rational
//! function keeps no common factor between its numerator and denominator.
//!
//! Recursive primitive pseudo-remainder sequences (Knuth, TAOCP vol. 2, 4.6.1; Geddes, Czapor &
//! Labahn, Algorithms for Computer Algebra, ch. 7): pick a variable `x` common to both, split
//! off the contents (gcd of the coefficients in `x`, recursively), and run Euclid on the
//! primitive parts with pseudo-remainders, taking the primitive part of every remainder to keep
//! coefficients small. Phases `e^{i theta}` are units of the Laurent ring: both inputs are first
//! shifted to non-negative phase exponents. Over a field the numeric content is 1.

use super::coeff::Coeff;
use super::poly::{Monomial, Poly, Var};
use super::rational::primitive;
use std::collections::BTreeMap;

/// Largest exponent of `x` in `p` (0 if absent).
fn degree(p: &Poly, x: &Var) -> i32 {
    p.0.keys().map(|m| m.exponent(x)).max().unwrap_or(0)
}

/// Coefficients of `p` as a polynomial in `x`: exponent -> coefficient free of `x`.
fn coefficients(p: &Poly, x: &Var) -> BTreeMap<i32, Poly> {
    let mut out: BTreeMap<i32, Poly> = BTreeMap::new();
    for (m, c) in &p.0 {
        let e = m.exponent(x);
        let rest = m.div_laurent(&Monomial::var(x.clone(), e));
        out.entry(e).or_default().add_term(rest, c.clone());
    }
    out
}

fn leading_coefficient(p: &Poly, x: &Var) -> Poly {
    coefficients(p, x)
        .into_iter()
        .next_back()
        .map(|(_, c)| c)
        .unwrap_or_default()
}

/// The gcd of the coefficients of `p` in `x`.
fn content(p: &Poly, x: &Var, budget: &mut usize) -> Option<Poly> {
    let mut g: Option<Poly> = None;
    for (_, c) in coefficients(p, x) {
        g = Some(match g {
            None => c,
            Some(g) => gcd_budget(&g, &c, budget)?,
        });
        if g.as_ref().is_some_and(|g| g.as_constant().is_some()) {
            return Some(Poly::one());
        }
    }
    Some(g.unwrap_or_else(Poly::one))
}

/// Largest coefficient a pseudo-remainder may carry [bits] before the gcd gives up. Pseudo-
/// remainder sequences can swell coefficients exponentially: a compass gait with one point at
/// `b*sin(theta1)` grew them without bound (15 minutes, all in bignum gcds, and no end), though
/// the budget counts terms. A model's own coefficients have a few dozen bits; giving up only
/// leaves a common factor uncancelled, which is still the same rational function.
const MAX_REMAINDER_BITS: u64 = 1024;

/// `a = lc(b)^k a - lc(a) x^(da - db) b` until `deg a < deg b`: the pseudo-remainder. `None`
/// past the budget, or when its coefficients outgrow [`MAX_REMAINDER_BITS`].
fn pseudo_remainder(a: &Poly, b: &Poly, x: &Var, budget: &mut usize) -> Option<Poly> {
    let db = degree(b, x);
    let lb = leading_coefficient(b, x);
    let mut r = a.clone();
    while !r.is_zero() && degree(&r, x) >= db {
        let lr = leading_coefficient(&r, x);
        // The step's term products: what its multiplications cost (with sin(1000 theta) in a
        // model one step multiplied thousands of terms by thousands).
        *budget = budget.checked_sub(1 + r.0.len() * lb.0.len() + b.0.len() * lr.0.len())?;
        let dr = degree(&r, x);
        let shift = Monomial::var(x.clone(), dr - db);
        r = r.mul(&lb).sub(&b.mul(&lr).mul_term(&shift, &Coeff::one()));
        if r.0.values().any(|c| c.bits() > MAX_REMAINDER_BITS) {
            return None;
        }
    }
    Some(r)
}

fn shift_phases(p: &Poly) -> Poly {
    p.div_monomial(&p.min_phase_monomial())
}

/// gcd(a, b), normalised primitive (1 if they share no factor). Gives up (returns `None`)
/// when the work exceeds a budget, so a pathological input cannot stall a derivation.
pub fn gcd(a: &Poly, b: &Poly) -> Option<Poly> {
    let mut budget = 200_000usize;
    gcd_budget(a, b, &mut budget)
}

fn gcd_budget(a: &Poly, b: &Poly, budget: &mut usize) -> Option<Poly> {
    *budget = budget.checked_sub(1)?;
    if a.is_zero() {
        return Some(primitive(&shift_phases(b)).1);
    }
    if b.is_zero() {
        return Some(primitive(&shift_phases(a)).1);
    }
    if a.as_constant().is_some() || b.as_constant().is_some() {
        return Some(Poly::one());
    }
    let (a, b) = (shift_phases(a), shift_phases(b));
    let va = a.vars();
    let vb = b.vars();
    // Main variable: the common one of lowest degree (pseudo-remainders swell with the degree in
    // the main variable, so this keeps the sequence short); ties by variable order.
    let Some(x) = va
        .iter()
        .filter(|v| vb.contains(v))
        .min_by_key(|v| degree(&a, v).max(degree(&b, v)))
        .cloned()
    else {
        return Some(Poly::one());
    };
    let ca = content(&a, &x, budget)?;
    let cb = content(&b, &x, budget)?;
    let gc = gcd_budget(&ca, &cb, budget)?;
    let mut p = a.exact_div(&ca)?;
    let mut q = b.exact_div(&cb)?;
    if degree(&p, &x) < degree(&q, &x) {
        std::mem::swap(&mut p, &mut q);
    }
    // Primitive PRS in x.
    let g = loop {
        if degree(&q, &x) == 0 {
            break if q.is_zero() { p } else { Poly::one() };
        }
        let r = pseudo_remainder(&p, &q, &x, budget)?;
        if r.is_zero() {
            break q;
        }
        let cr = content(&r, &x, budget)?;
        p = q;
        q = r.exact_div(&cr)?;
    };
    let g = if degree(&g, &x) == 0 {
        Poly::one()
    } else {
        let cg = content(&g, &x, budget)?;
        g.exact_div(&cg)?
    };
    Some(primitive(&shift_phases(&gc.mul(&g))).1)
}

/// `p` with every phase exponent range centred on 0; `None` when a range has an odd width
/// (a half-angle factor such as `1 + e^{ia}`, which no real polynomial in whole angles equals).
fn recentre(p: &Poly) -> Option<Poly> {
    let mut shift = Vec::new();
    for v in p.vars() {
        if let Var::Phase(_) = v {
            let lo = p.0.keys().map(|m| m.exponent(&v)).min().unwrap_or(0);
            let hi = p.0.keys().map(|m| m.exponent(&v)).max().unwrap_or(0);
            if (lo + hi) % 2 != 0 {
                return None;
            }
            if lo + hi != 0 {
                shift.push((v, (lo + hi) / 2));
            }
        }
    }
    Some(p.div_monomial(&Monomial::new(shift)))
}

/// The complex conjugate polynomial: conjugate coefficients, negated phase exponents.
fn conjugate(p: &Poly) -> Poly {
    Poly(p.0.iter().map(|(m, c)| (m.conj(), c.conj())).collect())
}

/// A real-valued multiple `lambda e^{ik theta} p` of `p`, if one exists: the form in which a
/// factor of a real expression can be printed with sines and cosines.
///
/// With `c` the leading coefficient and `c'` that of its conjugate monomial, `lambda p` is real
/// when `lambda^2` is a positive multiple of `t = conj(c)/c'`; `lambda = 1 + t` (or `i` when
/// `t = -1`) is one, and stays in Q(i).
pub fn real_multiple(p: &Poly) -> Option<Poly> {
    let p = recentre(p)?;
    let (m, c) = p.leading()?;
    let c2 = p.0.get(&m.conj())?;
    let t = &c.conj() * &c2.inv()?;
    let minus_one = Coeff::int(-1);
    let lambda = if t == minus_one {
        Coeff::i_pow(1)
    } else {
        &Coeff::one() + &t
    };
    let q = p.mul_term(&Monomial::one(), &lambda);
    q.is_real_valued().then(|| primitive(&q).1)
}

/// A real-valued common factor of the real polynomials `a` and `b` (their gcd made real, or
/// the gcd times its conjugate), `None` if there is none beyond constants.
pub fn real_common_factor(a: &Poly, b: &Poly) -> Option<Poly> {
    if super::coprime::certainly_coprime(a, b) {
        return None;
    }
    let g = gcd(a, b)?;
    if g.as_constant().is_some() {
        return None;
    }
    if let Some(r) = real_multiple(&g) {
        return Some(r);
    }
    let gg = g.mul(&conjugate(&g));
    let r = real_multiple(&gg)?;
    (a.exact_div(&r).is_some() && b.exact_div(&r).is_some()).then_some(r)
}

#[cfg(test)]
mod tests {
    use crate::expr::{trig, Expr};

    fn s(n: &str) -> Expr {
        Expr::symbol(n)
    }

    #[test]
    fn gcd_cancels_untracked_common_factors() {
        let (x, y) = (s("x"), s("y"));
        // (x^2 - y^2) / (x^2 + 2xy + y^2) built so that the denominator is one expanded factor.
        let num = x.mul(&x).sub(&y.mul(&y));
        let den = x.add(&y).mul(&x.add(&y));
        let r = num.div(&den).unwrap().reduced();
        assert_eq!(r.to_text(), "(x - y)/(x + y)");
    }

    #[test]
    fn gcd_cancels_trigonometric_common_factors() {
        let a = s("a");
        let c = trig::cos(&a).unwrap();
        let sn = trig::sin(&a).unwrap();
        // (cos^2 - sin^2) / (cos - sin) = cos + sin
        let num = c.mul(&c).sub(&sn.mul(&sn));
        let den = c.sub(&sn).mul(&s("m")).add(&c.sub(&sn).mul(&s("l")));
        let r = num.div(&den).unwrap().reduced();
        let expect = c.add(&sn).div(&s("m").add(&s("l"))).unwrap();
        assert_eq!(r, expect, "{r}");
    }
}
