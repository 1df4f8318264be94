//! Differentiation and substitution on the canonical form.

use super::budget;
use super::coeff::Coeff;
use super::poly::{Monomial, Poly, Var};
use super::q::Q;
use super::rational::Expr;
use super::trig::phase_of;
use std::collections::BTreeMap;

impl Expr {
    /// `d self / d name`.
    ///
    /// Rules, per variable of a monomial: `d s^k = k s^(k-1)`; a phase `d e^{ik s} = i k e^{ik s}`;
    /// `d sqrt(u) = u' / (2 sqrt(u))`; the quotient rule over the factored denominator:
    /// `(N / prod f^e)' = N' / D - N / D * sum e f' / f`.
    pub fn diff(&self, name: &str) -> Expr {
        let dn = poly_diff(&self.num, &self.coeff, name);
        if self.den.is_empty() {
            // A polynomial (the common case): N' is the derivative.
            return dn;
        }
        let inv_den = Expr::from_parts(Coeff::one(), Poly::one(), self.den.clone());
        let mut out = dn.mul(&inv_den);
        for (f, e) in &self.den {
            let df = poly_diff(f, &Coeff::one(), name);
            if df.is_zero() {
                continue;
            }
            let f_inv = Expr::from_parts(Coeff::one(), Poly::one(), vec![(f.clone(), 1)]);
            let term = self.mul(&df).mul(&f_inv).scale(*e as i64);
            out = out.sub(&term);
        }
        out
    }

    /// Simultaneous substitution of symbols by expressions. A symbol that enters a phase must be
    /// replaced by a linear angle combination; otherwise the error says which.
    pub fn subst(&self, map: &BTreeMap<String, Expr>) -> Result<Expr, String> {
        let mut out = poly_subst(&self.num, map)?.mul(&Expr::from_coeff(self.coeff.clone()));
        for (f, e) in &self.den {
            let fs = poly_subst(f, map)?;
            let inv = fs
                .pow(*e as i32)
                .and_then(|x| x.recip())
                .ok_or_else(|| "substitution makes a denominator zero".to_string())?;
            out = out.mul(&inv);
        }
        Ok(out)
    }

    /// Substitution of one symbol.
    pub fn subst1(&self, name: &str, value: &Expr) -> Result<Expr, String> {
        let mut m = BTreeMap::new();
        m.insert(name.to_string(), value.clone());
        self.subst(&m)
    }

    /// The order of `self` in `name` as `name -> 0`: the lowest exponent of `name` in the
    /// numerator minus that of the denominator (`beta^2 M / (1 + beta)` has order 2). `None` for
    /// zero. Only `name` as a plain symbol counts (not inside a phase or a square root).
    pub fn order_in(&self, name: &str) -> Option<i32> {
        if self.is_zero() {
            return None;
        }
        let v = Var::sym(name);
        let low = |p: &Poly| p.0.keys().map(|m| m.exponent(&v)).min().unwrap_or(0);
        let den: i32 = self.den.iter().map(|(f, e)| low(f) * *e as i32).sum();
        Some(low(&self.num) - den)
    }

    /// `lim_{name -> 0} self`: the ratio of the lowest-order terms in `name` of the numerator and
    /// denominator. `Err` when the limit is infinite.
    pub fn limit_zero(&self, name: &str) -> Result<Expr, String> {
        let v = Var::sym(name);
        let low = |p: &Poly| -> (i32, Poly) {
            let k = p.0.keys().map(|m| m.exponent(&v)).min().unwrap_or(0);
            let mut q = Poly::zero();
            for (m, c) in &p.0 {
                if m.exponent(&v) == k {
                    q.add_term(m.div_laurent(&Monomial::var(v.clone(), k)), c.clone());
                }
            }
            (k, q)
        };
        let (kn, n) = low(&self.num);
        let mut kd = 0;
        let mut d = Poly::one();
        for (f, e) in &self.den {
            let (k, q) = low(f);
            kd += k * *e as i32;
            d = d.mul(&q.pow(*e));
        }
        use std::cmp::Ordering::*;
        match kn.cmp(&kd) {
            Greater => Ok(Expr::zero()),
            Less => Err(format!("the limit {name} -> 0 is infinite")),
            Equal => Expr::from_parts(self.coeff.clone(), n, Vec::new())
                .div(&Expr::from_poly(d))
                .ok_or_else(|| "zero denominator".into()),
        }
    }
}

/// `d sqrt(u) / d name = u' / (2 sqrt(u))`, with `root` the atom `sqrt(u)`.
fn sqrt_diff(u: &Expr, root: &Var, name: &str) -> Expr {
    let du = u.diff(name);
    if du.is_zero() {
        return Expr::zero();
    }
    let s = Expr::from_poly(Poly::var(root.clone()));
    du.mul(&Expr::ratio(1, 2)).div(&s).unwrap_or_default()
}

/// `d (scale p) / d name`, term by term. The terms in `name` itself or its phase are monomials,
/// added straight into one polynomial (`d s^e = e s^(e-1)`, `d e^{ik s} = i k e^{ik s}`); only
/// those through a square root are rational expressions. Everything is summed and normalised
/// once ([`Expr::sum`]): adding each term to the growing sum would renormalise that sum every
/// time, quadratic in the terms. (`scale` is taken in here rather than multiplied in after, which
/// would normalise the whole derivative once more.)
fn poly_diff(p: &Poly, scale: &Coeff, name: &str) -> Expr {
    // The work is one pass over p's terms (charged as a polynomial operation is).
    if budget::charge(p.0.len() as u64) {
        return Expr::zero();
    }
    let mut monomials = Poly::zero();
    let mut through_roots = Vec::new();
    let mut root_rates: BTreeMap<Var, Expr> = BTreeMap::new();
    for (m, c) in &p.0 {
        for (v, e) in &m.0 {
            // The term's coefficient times the exponent (and the scale).
            let ck = || (c * scale).scale(&Q::int(i64::from(*e)));
            match v {
                Var::Sym(s) if &**s == name => {
                    let rest = m.div_laurent(&Monomial::var(v.clone(), 1));
                    monomials.add_term(rest, ck());
                }
                Var::Phase(s) if &**s == name => {
                    monomials.add_term(m.clone(), &ck() * &Coeff::i_pow(1));
                }
                Var::Sqrt(u) => {
                    // (Each root's derivative once: a root is in many terms.)
                    let dv = root_rates
                        .entry(v.clone())
                        .or_insert_with(|| sqrt_diff(u, v, name));
                    if dv.is_zero() {
                        continue;
                    }
                    // d (v^e * rest) = e v^(e-1) dv * rest
                    let rest = m.div_laurent(&Monomial::var(v.clone(), 1));
                    let t = Expr::from_parts(
                        c * scale,
                        Poly::term(rest, Coeff::int(i64::from(*e))),
                        Vec::new(),
                    );
                    through_roots.push(t.mul(dv));
                }
                Var::Sym(_) | Var::Phase(_) => {}
            }
        }
    }
    through_roots.push(Expr::from_poly(monomials));
    Expr::sum(&through_roots)
}

fn poly_subst(p: &Poly, map: &BTreeMap<String, Expr>) -> Result<Expr, String> {
    let mut cache: BTreeMap<(Var, i32), Expr> = BTreeMap::new();
    let mut terms = Vec::with_capacity(p.0.len());
    // In the lexicographic order (as before the weighted order), so that which failing phase
    // an error names does not depend on the weights.
    for (m, c) in p.terms_lex() {
        let mut t = Expr::from_coeff(c.clone());
        for (v, e) in &m.0 {
            if let Some(x) = cache.get(&(v.clone(), *e)) {
                t = t.mul(x);
                continue;
            }
            // `(base, k)` with `v^e = base^k`. A phase with a negative exponent is the phase of
            // the negated angle to a positive power, never a reciprocal (see `trig::phase_pair`).
            let (base, k) = match v {
                Var::Sym(s) => (
                    map.get(&**s)
                        .cloned()
                        .unwrap_or_else(|| Expr::from_poly(Poly::var(v.clone()))),
                    *e,
                ),
                Var::Phase(s) => match map.get(&**s) {
                    Some(x) => {
                        let x = if *e < 0 { x.neg() } else { x.clone() };
                        let p = phase_of(&x).map_err(|why| format!("substituting `{s}`: {why}"))?;
                        (p, e.abs())
                    }
                    None => (Expr::from_poly(Poly::var(v.clone())), *e),
                },
                Var::Sqrt(u) => (Expr::sqrt(u.subst(map)?), *e),
            };
            let x = base
                .pow(k)
                .ok_or_else(|| "substitution makes a phase zero".to_string())?;
            cache.insert((v.clone(), *e), x.clone());
            t = t.mul(&x);
        }
        terms.push(t);
    }
    Ok(Expr::sum(&terms))
}
