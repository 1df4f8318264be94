//! The real, readable form of a canonical expression: sums of `coeff * symbols * cos/sin(...)`.
//!
//! Conjugate phase pairs become `2 Re(c) cos(k.theta) - 2 Im(c) sin(k.theta)`. When every angle
//! combination in an expression is a multiple of one combination `x` (as `2*alpha` and `4*alpha`),
//! the terms are rewritten as a polynomial in `cos(x)` and `sin(x)` (Chebyshev:
//! `cos(n x) = T_n(cos x)`, `sin(n x) = sin(x) U_{n-1}(cos x)`), which is how papers print them.

use super::name::Name;
use super::poly::{Monomial, Poly, Var};
use super::rational::Expr;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::collections::BTreeMap;
use std::sync::Arc;

/// An integer combination of angles, `sum k_i * name_i`, first factor positive.
pub type Angle = Vec<(Name, i32)>;

/// One factor of a display term.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Factor {
    /// A symbol to the integer power `k`.
    Sym(Name, i32),
    /// `sqrt(expr)^k`.
    Sqrt(Arc<Expr>, i32),
    /// `cos(angle)^k`.
    Cos(Angle, i32),
    /// `sin(angle)^k`.
    Sin(Angle, i32),
}

impl Factor {
    fn rank(&self) -> u8 {
        match self {
            Factor::Sym(..) => 0,
            Factor::Sqrt(..) => 1,
            Factor::Cos(..) => 2,
            Factor::Sin(..) => 3,
        }
    }
}

/// Symbols before `sqrt` atoms before cosines before sines, each kind by name (texts), argument
/// (`Expr::cmp_lex`) or angle, then by power: a printed order that depends on the names and
/// expressions alone, not on the monomial weights.
impl Ord for Factor {
    fn cmp(&self, o: &Factor) -> std::cmp::Ordering {
        match (self, o) {
            (Factor::Sym(a, i), Factor::Sym(b, j)) => a.cmp(b).then(i.cmp(j)),
            (Factor::Sqrt(a, i), Factor::Sqrt(b, j)) if std::sync::Arc::ptr_eq(a, b) => i.cmp(j),
            (Factor::Sqrt(a, i), Factor::Sqrt(b, j)) => a.cmp_lex(b).then(i.cmp(j)),
            (Factor::Cos(a, i), Factor::Cos(b, j)) | (Factor::Sin(a, i), Factor::Sin(b, j)) => {
                a.cmp(b).then(i.cmp(j))
            }
            _ => self.rank().cmp(&o.rank()),
        }
    }
}
impl PartialOrd for Factor {
    fn partial_cmp(&self, o: &Factor) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

/// `coeff * product of factors`.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The rational coefficient.
    pub coeff: BigRational,
    /// The factors, multiplied.
    pub factors: Vec<Factor>,
}

/// A real Fourier term: coefficient, symbol monomial, and `Some((is_cos, angle))` for a trig factor.
type FourierTerm = (BigRational, Monomial, Option<(bool, Angle)>);

/// Real terms of `scale * p`, in Fourier form.
fn fourier_terms(p: &Poly, scale: &super::coeff::Coeff) -> Vec<FourierTerm> {
    let two = BigRational::from_integer(BigInt::from(2));
    let mut out = Vec::new();
    for (m, c) in &p.0 {
        let c = scale * c;
        let (rest, phase) = m.split_phase();
        if phase.is_empty() {
            out.push((c.re.to_big(), rest, None));
            continue;
        }
        if phase[0].1 < 0 {
            continue; // its conjugate partner carries it
        }
        let re = c.re.to_big() * &two;
        let im = -(c.im.to_big() * &two);
        if !re.is_zero() {
            out.push((re, rest.clone(), Some((true, phase.clone()))));
        }
        if !im.is_zero() {
            out.push((im, rest, Some((false, phase))));
        }
    }
    out
}

/// Largest multiple of a base angle written as a power of its cosine and sine (cos(2 alpha) as
/// 2 cos(alpha)^2 - 1): the Chebyshev polynomial of a multiple n has n/2 terms with coefficients
/// of n bits, so a model with sin(1000 theta) spent its time (and 2.8 MB of text) printing
/// cos(theta)^1000 expansions. Past it an expression prints with its multiple angles.
const MAX_BASE_MULTIPLE: i32 = 16;

/// The base combination `x` if every angle in `angles` is an integer multiple of it, at most
/// [`MAX_BASE_MULTIPLE`] (the largest such `x`).
pub fn common_base(angles: &[Angle]) -> Option<Angle> {
    let first = angles.first()?;
    let g0 = first.iter().fold(0i32, |g, (_, k)| g.gcd(k));
    if g0 == 0 {
        return None; // an empty (or zero) combination is no angle
    }
    let dir: Angle = first.iter().map(|(s, k)| (*s, k / g0)).collect();
    let mut multiples = Vec::with_capacity(angles.len());
    for a in angles {
        if a.len() != dir.len() || a.iter().zip(&dir).any(|(x, y)| x.0 != y.0) {
            return None;
        }
        let n = a[0].1 / dir[0].1;
        if a.iter().zip(&dir).any(|(x, y)| x.1 != n * y.1) {
            return None;
        }
        multiples.push(n);
    }
    // The base is the direction times the multiples' gcd; the cap is on the multiples of the
    // base (20 theta and 40 theta print as cos(20 theta) and its double, not as degree-40
    // polynomials in cos(theta), nor refused for 40 > 16).
    let g = multiples.iter().fold(0i32, |g, n| g.gcd(n));
    if g == 0 || multiples.iter().any(|n| (n / g).abs() > MAX_BASE_MULTIPLE) {
        return None;
    }
    Some(dir.into_iter().map(|(s, k)| (s, k * g)).collect())
}

/// Chebyshev coefficients: `T_n` and `U_{n-1}` as coefficient lists of powers of `c`.
fn chebyshev(n: usize) -> (Vec<BigInt>, Vec<BigInt>) {
    let shift = |p: &Vec<BigInt>| {
        let mut v = vec![BigInt::zero()];
        v.extend(p.iter().map(|x| x * 2));
        v
    };
    let sub = |a: Vec<BigInt>, b: &Vec<BigInt>| {
        let mut a = a;
        if a.len() < b.len() {
            a.resize(b.len(), BigInt::zero());
        }
        for (i, x) in b.iter().enumerate() {
            a[i] -= x;
        }
        a
    };
    // T_0 = 1, T_1 = c; U_0 = 1, U_1 = 2c.
    let (mut t0, mut t1) = (vec![BigInt::one()], vec![BigInt::zero(), BigInt::one()]);
    let (mut u0, mut u1) = (vec![BigInt::one()], vec![BigInt::zero(), BigInt::from(2)]);
    if n == 0 {
        return (t0, vec![]);
    }
    for _ in 1..n {
        let t2 = sub(shift(&t1), &t0);
        t0 = std::mem::replace(&mut t1, t2);
        let u2 = sub(shift(&u1), &u0);
        u0 = std::mem::replace(&mut u1, u2);
    }
    (t1, u0)
}

/// Display terms of `scale * p`; `base`: print in powers of cos/sin of this combination.
pub(crate) fn terms(p: &Poly, scale: &super::coeff::Coeff, base: Option<&Angle>) -> Vec<Term> {
    let mut acc: BTreeMap<(Vec<Factor>, i32, i32), BigRational> = BTreeMap::new();
    for (c, rest, trig) in fourier_terms(p, scale) {
        let mut fs: Vec<Factor> = rest
            .0
            .iter()
            .map(|(v, e)| match v {
                Var::Sym(s) => Factor::Sym(*s, *e),
                Var::Sqrt(u) => Factor::Sqrt(u.clone(), *e),
                Var::Phase(_) => unreachable!("split off"),
            })
            .collect();
        match (trig, base) {
            (None, _) => *acc.entry((fs, 0, 0)).or_insert_with(BigRational::zero) += c,
            (Some((is_cos, a)), Some(b)) => {
                let n = (a[0].1 / b[0].1) as usize;
                let (t, u) = chebyshev(n);
                let (coeffs, spow) = if is_cos { (t, 0) } else { (u, 1) };
                for (j, k) in coeffs.iter().enumerate() {
                    if k.is_zero() {
                        continue;
                    }
                    let v = &c * BigRational::from_integer(k.clone());
                    *acc.entry((fs.clone(), j as i32, spow))
                        .or_insert_with(BigRational::zero) += v;
                }
            }
            (Some((is_cos, a)), None) => {
                fs.push(if is_cos {
                    Factor::Cos(a, 1)
                } else {
                    Factor::Sin(a, 1)
                });
                *acc.entry((fs, 0, 0)).or_insert_with(BigRational::zero) += c;
            }
        }
    }
    let mut out: Vec<Term> = acc
        .into_iter()
        .filter(|(_, c)| !c.is_zero())
        .map(|((mut fs, cp, sp), coeff)| {
            if let Some(b) = base {
                if cp > 0 {
                    fs.push(Factor::Cos(b.clone(), cp));
                }
                if sp > 0 {
                    fs.push(Factor::Sin(b.clone(), sp));
                }
            }
            Term { coeff, factors: fs }
        })
        .collect();
    // Lowest total degree first, then by factors: a stable, readable order.
    out.sort_by(|a, b| {
        degree(a)
            .cmp(&degree(b))
            .then_with(|| a.factors.cmp(&b.factors))
    });
    out
}

fn degree(t: &Term) -> i32 {
    t.factors
        .iter()
        .map(|f| match f {
            Factor::Sym(_, e) | Factor::Sqrt(_, e) => *e,
            Factor::Cos(_, e) | Factor::Sin(_, e) => *e,
        })
        .sum()
}

/// The display form of a whole expression: numerator terms, integer denominator, factors.
pub struct Display {
    /// The numerator, a sum of terms.
    pub numerator: Vec<Term>,
    /// Positive integer part of the denominator.
    pub den_int: BigInt,
    /// The rest of the denominator: each factor a sum of terms, with its power.
    pub den_factors: Vec<(Vec<Term>, u32)>,
}

impl Expr {
    /// Every angle combination inside a trigonometric function of this expression.
    pub fn angles(&self) -> Vec<Angle> {
        let mut out = Vec::new();
        let mut polys = vec![&self.num];
        polys.extend(self.den.iter().map(|(f, _)| f));
        for p in polys {
            for m in p.0.keys() {
                let (_, ph) = m.split_phase();
                if !ph.is_empty() {
                    let ph = if ph[0].1 < 0 {
                        ph.iter().map(|(s, k)| (*s, -k)).collect()
                    } else {
                        ph
                    };
                    out.push(ph);
                }
            }
        }
        out
    }

    /// Display terms (see the module doc), with integer coprime coefficients in every sum and
    /// the rational content gathered into the numerator and `den_int`.
    pub fn display(&self) -> Display {
        self.display_in(common_base(&self.angles()).as_ref())
    }

    /// The display form in powers of cos/sin of `base` (which must divide every angle of the
    /// expression, as [`Expr::print_base`] of a set of expressions does), or in Fourier form.
    pub fn display_in(&self, base: Option<&Angle>) -> Display {
        let base = base.cloned();
        let one = super::coeff::Coeff::one();
        let (cn, numerator) = primitive_terms(terms(&self.num, &one, base.as_ref()));
        let mut r = self.coeff.re.to_big() * cn;
        let mut den_factors = Vec::new();
        for (f, e) in self.den_lex() {
            let (cd, t) = primitive_terms(terms(f, &one, base.as_ref()));
            for _ in 0..*e {
                r /= &cd;
            }
            den_factors.push((t, *e));
        }
        let numerator = numerator
            .into_iter()
            .map(|t| Term {
                coeff: t.coeff * BigRational::from_integer(r.numer().clone()),
                factors: t.factors,
            })
            .collect();
        Display {
            numerator,
            den_int: r.denom().clone(),
            den_factors,
        }
    }
}

/// `terms = c * primitive` with integer coprime coefficients and a positive first term.
fn primitive_terms(terms: Vec<Term>) -> (BigRational, Vec<Term>) {
    if terms.is_empty() {
        return (BigRational::one(), terms);
    }
    let mut lcm = BigInt::one();
    for t in &terms {
        lcm = lcm.lcm(t.coeff.denom());
    }
    let mut gcd = BigInt::zero();
    for t in &terms {
        gcd = gcd.gcd(&(&t.coeff * BigRational::from_integer(lcm.clone())).to_integer());
    }
    let mut c = BigRational::new(gcd, lcm);
    if terms[0].coeff < BigRational::zero() {
        c = -c;
    }
    let out = terms
        .into_iter()
        .map(|t| Term {
            coeff: t.coeff / &c,
            factors: t.factors,
        })
        .collect();
    (c, out)
}

impl Expr {
    /// One base angle for printing several expressions alike (the entries of a matrix), so that
    /// equal polynomials print identically in every entry; `None` if they share none.
    pub fn print_base(exprs: &[&Expr]) -> Option<Angle> {
        let all: Vec<Angle> = exprs.iter().flat_map(|e| e.angles()).collect();
        common_base(&all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_base_is_the_multiples_gcd_and_the_cap_counts_multiples_of_it() {
        let th = Name::new("theta");
        let ph = Name::new("phi");
        let a = |k: i32| -> Angle { vec![(th, k)] };
        let pair = |k: i32, j: i32| -> Angle { vec![(th, k), (ph, j)] };
        assert_eq!(common_base(&[a(2), a(4)]), Some(a(2)));
        assert_eq!(common_base(&[a(20), a(40)]), Some(a(20)));
        assert_eq!(common_base(&[a(3), a(48)]), Some(a(3)));
        assert_eq!(common_base(&[a(1), a(17)]), None);
        assert_eq!(common_base(&[a(3), a(51)]), None);
        assert_eq!(common_base(&[pair(1, 1), pair(2, 2)]), Some(pair(1, 1)));
        assert_eq!(common_base(&[pair(1, 1), pair(1, 2)]), None);
        assert_eq!(common_base(&[]), None);
        assert_eq!(common_base(&[vec![]]), None);
    }
}
