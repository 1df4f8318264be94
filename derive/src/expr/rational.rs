//! [`Expr`]: the canonical form of every derived quantity, a rational function
//! `coeff * num / (f1^e1 * f2^e2 * ...)` whose numerator and denominator factors are Laurent
//! polynomials in symbols and angle phases.
//!
//! After every operation the form is normalised: factors are made primitive (integer, coprime
//! coefficients, positive leading term) with their phase shifts and monomial content moved out,
//! equal factors are merged, a factor that divides the numerator is cancelled, and a factor that
//! divides another splits it. Equal expressions built the same way print identically; the
//! denominator stays factored, which is how a person reads it (`(I + 2*l^2*m)`).

use super::coeff::Coeff;
use super::poly::{cmp_seq, Monomial, Poly, Var};
use super::q::Q;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use std::sync::Arc;

/// A canonical real expression (see the module doc).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Expr {
    pub(crate) coeff: Coeff,
    pub(crate) num: Poly,
    /// Primitive, pairwise distinct denominator factors with their multiplicities, by number
    /// of terms and then the lexicographic order (`Expr::den_lex` gives them in the printed
    /// order: iterate that for anything printed or reported).
    pub(crate) den: Vec<(Poly, u32)>,
}

/// Denominator factors (polynomial, multiplicity) in the lexicographic order.
fn factor_cmp_lex(x: &(Poly, u32), y: &(Poly, u32)) -> std::cmp::Ordering {
    x.0.cmp_lex(&y.0).then_with(|| x.1.cmp(&y.1))
}

impl Default for Expr {
    fn default() -> Self {
        Expr::zero()
    }
}

impl Expr {
    /// Coefficient, numerator and denominator factors compared in the lexicographic monomial
    /// order ([`Poly::cmp_lex`]), the factors in that order: the order the printers sort
    /// expressions by (`sqrt` arguments), independent of the monomial weights.
    pub(crate) fn cmp_lex(&self, o: &Expr) -> std::cmp::Ordering {
        self.coeff
            .cmp(&o.coeff)
            .then_with(|| self.num.cmp_lex(&o.num))
            .then_with(|| cmp_seq(&self.den_lex(), &o.den_lex(), |x, y| factor_cmp_lex(x, y)))
    }

    /// The denominator factors in the lexicographic order (the printed order).
    pub(crate) fn den_lex(&self) -> Vec<&(Poly, u32)> {
        let mut v: Vec<&(Poly, u32)> = self.den.iter().collect();
        v.sort_by(|x, y| factor_cmp_lex(x, y));
        v
    }

    /// The constant 0.
    pub fn zero() -> Self {
        Expr {
            coeff: Coeff::zero(),
            num: Poly::zero(),
            den: Vec::new(),
        }
    }
    /// The constant 1.
    pub fn one() -> Self {
        Expr::int(1)
    }
    /// The integer constant `n`.
    pub fn int(n: i64) -> Self {
        Expr::from_coeff(Coeff::int(n))
    }
    /// The rational constant `r`.
    pub fn rational(r: BigRational) -> Self {
        Expr::from_coeff(Coeff::real(r))
    }
    /// The rational constant `p / q` (`q != 0`).
    pub fn ratio(p: i64, q: i64) -> Self {
        Expr::from_coeff(Coeff::ratio(p, q))
    }
    pub(crate) fn from_coeff(c: Coeff) -> Self {
        Expr::from_poly(Poly::constant(c))
    }
    /// A symbol as a plain variable.
    pub fn symbol(name: &str) -> Self {
        Expr::from_poly(Poly::var(Var::sym(name)))
    }
    pub(crate) fn from_poly(p: Poly) -> Self {
        Expr {
            coeff: Coeff::one(),
            num: p,
            den: Vec::new(),
        }
        .normalized()
    }
    pub(crate) fn from_parts(coeff: Coeff, num: Poly, den: Vec<(Poly, u32)>) -> Self {
        Expr { coeff, num, den }.normalized()
    }
    /// `sqrt(u)` as an atom.
    pub fn sqrt(u: Expr) -> Self {
        if let Some(c) = u.as_rational() {
            if c.is_zero() {
                return Expr::zero();
            }
            if let (Some(p), Some(q)) = (int_sqrt(c.numer()), int_sqrt(c.denom())) {
                return Expr::rational(BigRational::new(p, q));
            }
        }
        Expr::from_poly(Poly::var(Var::Sqrt(intern(u))))
    }

    /// Whether it is identically zero (its canonical numerator has no terms).
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    /// The numeric value if constant and real.
    pub fn as_rational(&self) -> Option<BigRational> {
        if !self.den.is_empty() {
            return None;
        }
        let c = self.num.as_constant()?;
        let v = &self.coeff * &c;
        v.is_real().then(|| v.re.to_big())
    }
    /// Numerator and denominator as separate expressions, each with integer content;
    /// `numerator / denominator == self`. Their signs follow the monomial order's leading terms
    /// (a printer normalises them again).
    pub fn numer_denom(&self) -> (Expr, Expr) {
        let c = self.coeff.re.to_big();
        let mut num = Expr {
            coeff: Coeff::real(BigRational::from_integer(c.numer().clone())),
            num: self.num.clone(),
            den: Vec::new(),
        };
        if !self.coeff.is_real() {
            num.coeff = self.coeff.clone();
        }
        let mut den = Expr::rational(BigRational::from_integer(c.denom().clone()));
        for (f, e) in &self.den {
            den = den.mul(
                &Expr::from_poly(f.clone())
                    .pow(*e as i32)
                    .unwrap_or_default(),
            );
        }
        (num, den)
    }
    /// The denominator's factors with multiplicities (primitive polynomials as expressions, each
    /// signed by its leading term in the monomial order), in the lexicographic order.
    pub fn denominator_factors(&self) -> Vec<(Expr, u32)> {
        self.den_lex()
            .into_iter()
            .map(|(f, e)| {
                (
                    Expr {
                        coeff: Coeff::one(),
                        num: f.clone(),
                        den: Vec::new(),
                    },
                    *e,
                )
            })
            .collect()
    }

    /// `self + o`, in canonical form.
    pub fn add(&self, o: &Expr) -> Expr {
        if self.is_zero() {
            return o.clone();
        }
        if o.is_zero() {
            return self.clone();
        }
        // Common denominator: the union of the factors with the larger multiplicity.
        let mut den: Vec<(Poly, u32)> = self.den.clone();
        for (f, e) in &o.den {
            match den.iter_mut().find(|(g, _)| g == f) {
                Some(x) => x.1 = x.1.max(*e),
                None => den.push((f.clone(), *e)),
            }
        }
        // The numerator of x over the common denominator, without the coefficient.
        let lift = |x: &Expr| -> Option<Poly> {
            let mut p: Option<Poly> = None;
            for (f, e) in &den {
                let have = x.den.iter().find(|(g, _)| g == f).map(|g| g.1).unwrap_or(0);
                if *e > have {
                    let q = f.pow(e - have);
                    p = Some(p.as_ref().unwrap_or(&x.num).mul(&q));
                }
            }
            p
        };
        let (ls, lo) = (lift(self), lift(o));
        let mut num = ls
            .as_ref()
            .unwrap_or(&self.num)
            .mul_term(&Monomial::one(), &self.coeff);
        num.add_scaled(lo.as_ref().unwrap_or(&o.num), &Monomial::one(), &o.coeff);
        Expr::from_parts(Coeff::one(), num, den)
    }
    /// The sum of many expressions, normalised once: terms over the same denominator add their
    /// numerators in place (polynomials, the common case, all share the empty one), and the
    /// groups are then added as fractions. Repeated [`Expr::add`] would normalise the growing
    /// partial sum at every step.
    pub fn sum<'a>(terms: impl IntoIterator<Item = &'a Expr>) -> Expr {
        let mut groups: Vec<(&[(Poly, u32)], Poly)> = Vec::new();
        for t in terms {
            if t.is_zero() {
                continue;
            }
            let den = t.den.as_slice();
            match groups.iter_mut().find(|(d, _)| *d == den) {
                Some((_, acc)) => acc.add_scaled(&t.num, &Monomial::one(), &t.coeff),
                None => groups.push((den, t.num.mul_term(&Monomial::one(), &t.coeff))),
            }
        }
        let mut out = Expr::zero();
        for (den, num) in groups {
            out = out.add(&Expr::from_parts(Coeff::one(), num, den.to_vec()));
        }
        out
    }
    /// `-self`.
    pub fn neg(&self) -> Expr {
        Expr {
            coeff: -&self.coeff,
            num: self.num.clone(),
            den: self.den.clone(),
        }
    }
    /// `self - o`, in canonical form.
    pub fn sub(&self, o: &Expr) -> Expr {
        self.add(&o.neg())
    }
    /// `self * o`, in canonical form.
    pub fn mul(&self, o: &Expr) -> Expr {
        if self.is_zero() || o.is_zero() {
            return Expr::zero();
        }
        let mut den = self.den.clone();
        for (f, e) in &o.den {
            match den.iter_mut().find(|(g, _)| g == f) {
                Some(x) => x.1 += e,
                None => den.push((f.clone(), *e)),
            }
        }
        Expr::from_parts(&self.coeff * &o.coeff, self.num.mul(&o.num), den)
    }
    /// `1 / self`; `None` for zero.
    pub fn recip(&self) -> Option<Expr> {
        if self.is_zero() {
            return None;
        }
        let coeff = self.coeff.inv()?;
        let mut num = Poly::one();
        for (f, e) in &self.den {
            num = num.mul(&f.pow(*e));
        }
        Some(Expr::from_parts(coeff, num, vec![(self.num.clone(), 1)]))
    }
    /// `self / o`; `None` when `o` is zero.
    pub fn div(&self, o: &Expr) -> Option<Expr> {
        Some(self.mul(&o.recip()?))
    }
    /// Integer power; `None` for a negative power of zero.
    pub fn pow(&self, k: i32) -> Option<Expr> {
        let base = if k < 0 { self.recip()? } else { self.clone() };
        let mut r = Expr::one();
        for _ in 0..k.unsigned_abs() {
            r = r.mul(&base);
        }
        Some(r)
    }
    /// `k * self`.
    pub fn scale(&self, k: i64) -> Expr {
        self.mul(&Expr::int(k))
    }

    fn normalized(mut self) -> Expr {
        if self.num.is_zero() || self.coeff.is_zero() {
            return Expr::zero();
        }
        if self.den.is_empty() && self.coeff.is_real() {
            // A polynomial: only the content moves into the coefficient. For a real nonzero
            // coefficient, primitive(c * num) = primitive(num) (the sign is normalised).
            let num = reduce_sqrt_owned(std::mem::take(&mut self.num));
            let (c, num) = primitive_owned(num);
            return Expr {
                coeff: &self.coeff * &c,
                num,
                den: Vec::new(),
            };
        }
        // 1. Primitive factors; phase shifts and monomial content out of every factor.
        let mut factors: Vec<(Poly, u32)> = Vec::new();
        let mut num = reduce_sqrt(&self.num.mul_term(&Monomial::one(), &self.coeff));
        for (f, e) in std::mem::take(&mut self.den) {
            if e == 0 {
                continue;
            }
            let f = reduce_sqrt(&f);
            let (c, f) = primitive(&f);
            let c_inv = c.inv().expect("primitive content is nonzero").pow_i(e);
            num = num.mul_term(&Monomial::one(), &c_inv);
            // Symbol content becomes factors of its own; phases are units and stay in the
            // factor, centred (exponent ranges symmetric about 0) so that a real factor stays a
            // real trigonometric polynomial.
            let content = Monomial::new(
                f.min_monomial()
                    .0
                    .into_iter()
                    .filter(|(v, _)| !matches!(v, Var::Phase(_)))
                    .collect(),
            );
            let f = f.div_monomial(&content);
            let (f, unit) = centred(&f);
            num = num.mul_term(&unit.pow_laurent(-(e as i32)), &Coeff::one());
            for (v, k) in content.0 {
                push_factor(&mut factors, Poly::var(v), k as u32 * e);
            }
            match f.as_constant() {
                // A factor that is a unit of Q(i) (such as `i`, left of `i e^{ia}` once its
                // phase is moved out) divides the numerator instead of vanishing.
                Some(u) => num = num.mul_term(&Monomial::one(), &unit_inverse(&u).pow_i(e)),
                None => push_factor(&mut factors, f, e),
            }
        }
        // 2. A factor that divides another splits it (a crude but exact refinement).
        let mut changed = true;
        let mut rounds = 0;
        while changed && rounds < 8 {
            changed = false;
            rounds += 1;
            'outer: for i in 0..factors.len() {
                for j in 0..factors.len() {
                    if i == j || factors[i].0 .0.len() >= factors[j].0 .0.len() {
                        continue;
                    }
                    if let Some(h) = factors[j].0.exact_div(&factors[i].0) {
                        let fi = factors[i].0.clone();
                        let (_, ej) = factors.remove(j);
                        let (c, h) = primitive(&h);
                        num = num.mul_term(&Monomial::one(), &c.inv().expect("nonzero").pow_i(ej));
                        push_factor(&mut factors, fi, ej);
                        match h.as_constant() {
                            Some(u) => {
                                num = num.mul_term(&Monomial::one(), &unit_inverse(&u).pow_i(ej))
                            }
                            None => push_factor(&mut factors, h, ej),
                        }
                        changed = true;
                        break 'outer;
                    }
                }
            }
        }
        // 3. Cancel factors that divide the numerator.
        for (f, e) in factors.iter_mut() {
            while *e > 0 {
                match num.exact_div(f) {
                    Some(q) => {
                        num = q;
                        *e -= 1;
                    }
                    None => break,
                }
            }
        }
        factors.retain(|(_, e)| *e > 0);
        // By size (terms), then the lexicographic order: the order the next normalisation and
        // `reduced` meet the factors in, and which of two forms they keep of a factor shared by
        // two others follows it. By name alone (the lexicographic order first), a renamed
        // impact chain took 1.56x the instructions of its original; by size first, the same
        // (docs/performance.md). Ties by name rather than by the weighted order keep the forms
        // independent of the weights. The printers and evaluation take the lexicographic
        // order (`den_lex`).
        factors.sort_by(|x, y| {
            x.0 .0
                .len()
                .cmp(&y.0 .0.len())
                .then_with(|| factor_cmp_lex(x, y))
        });
        // 4. Numerator content into the coefficient.
        let (c, num) = primitive(&num);
        Expr {
            coeff: c,
            num,
            den: factors,
        }
    }

    /// The fully reduced form: every common factor of the numerator and each denominator factor,
    /// found by polynomial gcd (not only the tracked factors), is cancelled. Costlier than the
    /// normalisation after each operation, so derivations apply it to their results.
    pub fn reduced(&self) -> Expr {
        let mut num = self.num.mul_term(&Monomial::one(), &self.coeff);
        let mut factors = self.den.clone();
        let mut i = 0;
        while i < factors.len() {
            let f = factors[i].0.clone();
            if num.as_constant().is_some() || f.0.len() < 2 {
                i += 1;
                continue;
            }
            let g = match super::gcd::real_common_factor(&num, &f) {
                Some(g) => g,
                None => {
                    i += 1;
                    continue;
                }
            };
            let (Some(nq), Some(fq)) = (num.exact_div(&g), f.exact_div(&g)) else {
                i += 1;
                continue;
            };
            num = nq;
            factors[i].1 -= 1;
            if let Some(unit) = fq.as_constant() {
                num = num.mul_term(&Monomial::one(), &unit_inverse(&unit));
            } else {
                push_factor(&mut factors, fq, 1);
            }
            if factors[i].1 == 0 {
                factors.remove(i);
            }
        }
        Expr::from_parts(Coeff::one(), num, factors)
    }

    /// Every symbol the expression depends on (through symbols, phases or atoms).
    pub fn symbols(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut polys: Vec<&Poly> = vec![&self.num];
        polys.extend(self.den.iter().map(|(f, _)| f));
        for p in polys {
            for v in p.vars() {
                match v {
                    Var::Sym(s) | Var::Phase(s) => out.push(s.to_string()),
                    Var::Sqrt(u) => out.extend(u.symbols()),
                }
            }
        }
        out.sort();
        out.dedup();
        out
    }
}

/// [`reduce_sqrt`] without a copy when nothing reduces.
fn reduce_sqrt_owned(p: Poly) -> Poly {
    if needs_sqrt_reduction(&p) {
        reduce_sqrt(&p)
    } else {
        p
    }
}

fn needs_sqrt_reduction(p: &Poly) -> bool {
    p.0.keys().any(|m| {
        m.0.iter()
            .any(|(v, e)| *e >= 2 && matches!(v, Var::Sqrt(u) if u.den.is_empty()))
    })
}

/// `sqrt(u)^k = u^(k div 2) sqrt(u)^(k mod 2)` for a polynomial `u`.
fn reduce_sqrt(p: &Poly) -> Poly {
    if !needs_sqrt_reduction(p) {
        return p.clone();
    }
    let mut out = Poly::zero();
    for (m, c) in &p.0 {
        let mut rest = Vec::new();
        let mut extra = Poly::one();
        for (v, e) in &m.0 {
            match v {
                Var::Sqrt(u) if *e >= 2 && u.den.is_empty() => {
                    let inner = u.num.mul_term(&Monomial::one(), &u.coeff);
                    extra = extra.mul(&inner.pow((*e / 2) as u32));
                    if e % 2 == 1 {
                        rest.push((v.clone(), 1));
                    }
                }
                _ => rest.push((v.clone(), *e)),
            }
        }
        // In place: `out = out.add(..)` would copy the growing sum for every term.
        out.add_assign(&extra.mul_term(&Monomial::new(rest), c));
    }
    out
}

/// `p = unit * q` with `q`'s phase exponent ranges centred on 0 where their width is even.
fn centred(p: &Poly) -> (Poly, Monomial) {
    let mut shift = Vec::new();
    for v in p.vars() {
        if let Var::Phase(_) = v {
            let lo = p.0.keys().map(|m| m.exponent(&v)).min().unwrap_or(0);
            let hi = p.0.keys().map(|m| m.exponent(&v)).max().unwrap_or(0);
            if (lo + hi) % 2 == 0 && lo + hi != 0 {
                shift.push((v, (lo + hi) / 2));
            }
        }
    }
    let unit = Monomial::new(shift);
    (p.div_monomial(&unit), unit)
}

impl Monomial {
    /// Every exponent times `k`.
    fn pow_laurent(&self, k: i32) -> Monomial {
        Monomial::new(
            self.0
                .iter()
                .map(|(v, e)| (v.clone(), e * k))
                .filter(|(_, e)| *e != 0)
                .collect(),
        )
    }
}

/// `1 / u` for a nonzero constant left of a primitive factor. It is zero only after the work
/// budget is spent (every polynomial operation then returns zero: a division's partial quotient,
/// `budget.rs`), when the computation's value is discarded: 1 then keeps it going, where an
/// `expect` ended a derivation from a model file in a panic.
fn unit_inverse(u: &Coeff) -> Coeff {
    u.inv().unwrap_or_else(|| {
        debug_assert!(super::budget::spent(), "a zero unit with budget left");
        Coeff::one()
    })
}

fn push_factor(factors: &mut Vec<(Poly, u32)>, f: Poly, e: u32) {
    match factors.iter_mut().find(|(g, _)| *g == f) {
        Some(x) => x.1 += e,
        None => factors.push((f, e)),
    }
}

impl Coeff {
    fn pow_i(&self, e: u32) -> Coeff {
        let mut r = Coeff::one();
        for _ in 0..e {
            r = &r * self;
        }
        r
    }
}

/// Splits `p = c * q` with `q` having integer coprime coefficient parts and a leading
/// coefficient whose first nonzero part is positive; `c` is real.
pub(crate) fn primitive(p: &Poly) -> (Coeff, Poly) {
    primitive_owned(p.clone())
}

/// [`primitive`] of an owned polynomial, scaled in place.
pub(crate) fn primitive_owned(mut p: Poly) -> (Coeff, Poly) {
    if p.is_zero() {
        return (Coeff::one(), p);
    }
    let (gcd, lcm) = super::q::content(p.0.values().flat_map(|c| [&c.re, &c.im]));
    let sign = p.leading().map(|(_, c)| c.leading_sign()).unwrap_or(1);
    let mut s = Q::from_big(BigRational::new(lcm, gcd));
    if sign < 0 {
        s = -s;
    }
    if s.is_one() {
        return (Coeff::one(), p);
    }
    p.scale_in_place(&Coeff::real_q(s.clone()));
    (Coeff::real_q(s.recip().expect("content is nonzero")), p)
}

/// Hash-consing of atom arguments: equal arguments share one allocation, so an atom that appears
/// in many terms (a leg length `sqrt(u)` in every entry of a spring walker's matrices) is stored
/// once and compared by pointer first.
fn intern(u: Expr) -> Arc<Expr> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    static TABLE: OnceLock<Mutex<HashMap<Expr, Arc<Expr>>>> = OnceLock::new();
    let table = TABLE.get_or_init(|| Mutex::new(HashMap::new()));
    let mut t = match table.lock() {
        Ok(t) => t,
        // A panic elsewhere while holding the lock leaves the table intact: keep using it.
        Err(poisoned) => poisoned.into_inner(),
    };
    t.entry(u.clone()).or_insert_with(|| Arc::new(u)).clone()
}

fn int_sqrt(n: &BigInt) -> Option<BigInt> {
    if n.is_negative() {
        return None;
    }
    let r = n.sqrt();
    (&r * &r == *n).then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `1 / (i x)` is `-i / x`: the unit `i` of a one-term denominator is not dropped (it was,
    /// which made `cos(a - pi/2)` non-real and slip_cart's impact map wrong).
    #[test]
    fn imaginary_units_in_denominators_are_kept() {
        let i_x = Expr::from_parts(
            Coeff::imag_q(super::Q::ONE),
            Poly::var(Var::sym("x")),
            vec![],
        );
        let r = i_x.recip().expect("nonzero");
        assert_eq!(r.mul(&i_x), Expr::one());
        let v = |_: &str| Some(2.0);
        let (re, im) = r.mul(&i_x).eval_complex(&v).unwrap_or((f64::NAN, f64::NAN));
        assert_eq!((re, im), (1.0, 0.0));
    }

    #[test]
    fn equal_atom_arguments_share_one_allocation() {
        let u = Expr::symbol("x")
            .mul(&Expr::symbol("x"))
            .add(&Expr::symbol("y"));
        let a = Expr::sqrt(u.clone());
        let b = Expr::sqrt(Expr::symbol("y").add(&Expr::symbol("x").pow(2).unwrap()));
        let arg = |e: &Expr| match e.num.0.keys().next().map(|m| &m.0[0].0) {
            Some(Var::Sqrt(a)) => a.clone(),
            _ => panic!("not a sqrt atom"),
        };
        assert!(Arc::ptr_eq(&arg(&a), &arg(&b)));
    }
}
