//! A fast certificate that two polynomials share no factor, by univariate images modulo a prime.
//!
//! Why: most gcds a derivation asks for are 1 (a numerator against an irreducible determinant),
//! and proving that with a pseudo-remainder sequence ([`super::gcd`]) over the rationals swells the
//! coefficients into big integers: a profile of a two-link chain with inertias spent 90 % of the
//! derivation shifting big integers inside such gcds. Instead: if `g = gcd(a, b)` has positive
//! degree in a variable `x`, then substituting values for every other variable keeps `g`'s image a
//! common factor of degree `deg_x g > 0` of the images of `a` and `b` — provided the leading
//! coefficients of `a` and `b` in `x` do not vanish at the chosen values. So when, for every
//! variable the two have in common, the images modulo a prime are coprime univariate
//! polynomials of full degree, `g` is a constant: certain, not probable. When an image gcd is not
//! constant (a real common factor, or an unlucky point), the caller runs the exact gcd.
//!
//! Coefficients are Gaussian rationals: the prime is `p = 1 (mod 4)`, where `-1` has a square
//! root that stands for `i`. Phases `e^{i theta}` and atoms are variables like the others (both
//! polynomials are first shifted to non-negative exponents, which changes no factor but units).

use super::coeff::Coeff;
use super::poly::{Poly, Var};
use super::q::Q;
use std::sync::OnceLock;

/// The field: a prime `p = 1 (mod 4)` below 2^62 and a square root of -1 modulo `p`.
struct Field {
    p: u64,
    i: u64,
}

fn mul(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 * b as u128) % p as u128) as u64
}

fn pow(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, a, p);
        }
        a = mul(a, a, p);
        e >>= 1;
    }
    r
}

/// Deterministic Miller-Rabin for 64-bit integers (these bases suffice below 3.3e24).
fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    let bases = [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    for b in bases {
        if n.is_multiple_of(b) {
            return n == b;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    'bases: for a in bases {
        let mut x = pow(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

fn field() -> &'static Field {
    static F: OnceLock<Field> = OnceLock::new();
    F.get_or_init(|| {
        let mut p = (1u64 << 61) + 1;
        while !is_prime(p) {
            p += 4;
        }
        // A quadratic non-residue c gives i = c^((p-1)/4), since i^2 = c^((p-1)/2) = -1.
        let c = (2..)
            .find(|&c| pow(c, (p - 1) / 2, p) == p - 1)
            .expect("a non-residue exists");
        Field {
            p,
            i: pow(c, (p - 1) / 4, p),
        }
    })
}

fn inv(a: u64, p: u64) -> u64 {
    pow(a, p - 2, p)
}

/// `q mod p`; `None` if its denominator is a multiple of `p`.
fn q_mod(q: &Q, p: u64) -> Option<u64> {
    let (n, d) = match q {
        Q::Small(n, d) => (
            (n.rem_euclid(p as i64)) as u64,
            (d.rem_euclid(p as i64)) as u64,
        ),
        Q::Big(_) => {
            use num_traits::ToPrimitive;
            let pb = num_bigint::BigInt::from(p);
            let md = |x: num_bigint::BigInt| -> u64 {
                let r = x % &pb;
                let r = if r < num_bigint::BigInt::from(0) {
                    r + &pb
                } else {
                    r
                };
                r.to_u64().expect("reduced below p")
            };
            (md(q.numer()), md(q.denom()))
        }
    };
    (d != 0).then(|| mul(n, inv(d, p), p))
}

fn coeff_mod(c: &Coeff, f: &Field) -> Option<u64> {
    let re = q_mod(&c.re, f.p)?;
    let im = q_mod(&c.im, f.p)?;
    Some((re + mul(im, f.i, f.p)) % f.p)
}

/// A small deterministic generator of evaluation points (splitmix64).
struct Points(u64);
impl Points {
    fn next(&mut self, p: u64) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) % p
    }
}

/// The image of `a` in `F_p[x]` with every other variable at its point: coefficients by degree
/// (after shifting `x`'s exponents to start at 0). `None` if a coefficient has no image.
fn image(a: &Poly, x: &Var, at: &[(Var, u64)], f: &Field) -> Option<Vec<u64>> {
    let lo = a.0.keys().map(|m| m.exponent(x)).min().unwrap_or(0);
    let hi = a.0.keys().map(|m| m.exponent(x)).max().unwrap_or(0);
    let mut out = vec![0u64; (hi - lo) as usize + 1];
    for (m, c) in &a.0 {
        let mut t = coeff_mod(c, f)?;
        let mut k = 0;
        for (v, e) in &m.0 {
            if v == x {
                k = e - lo;
                continue;
            }
            let val = at.iter().find(|(w, _)| w == v).map(|(_, val)| *val)?;
            // Negative (phase) exponents: the value is a unit, use its inverse.
            let base = if *e < 0 { inv(val, f.p) } else { val };
            t = mul(t, pow(base, e.unsigned_abs() as u64, f.p), f.p);
        }
        let slot = &mut out[k as usize];
        *slot = (*slot + t) % f.p;
    }
    Some(out)
}

fn trim(mut a: Vec<u64>) -> Vec<u64> {
    while a.len() > 1 && *a.last().unwrap_or(&1) == 0 {
        a.pop();
    }
    a
}

/// Degree of the gcd of two univariate polynomials over `F_p` (Euclid).
fn gcd_degree(a: Vec<u64>, b: Vec<u64>, p: u64) -> usize {
    let (mut a, mut b) = (trim(a), trim(b));
    while !(b.len() == 1 && b[0] == 0) {
        // a mod b
        let lb = inv(*b.last().expect("nonempty"), p);
        while a.len() >= b.len() && !(a.len() == 1 && a[0] == 0) {
            let q = mul(*a.last().expect("nonempty"), lb, p);
            let shift = a.len() - b.len();
            for (j, &bj) in b.iter().enumerate() {
                a[shift + j] = (a[shift + j] + p - mul(q, bj, p)) % p;
            }
            a.pop();
            if a.is_empty() {
                a.push(0);
            }
            a = trim(a);
        }
        std::mem::swap(&mut a, &mut b);
    }
    a.len() - 1
}

/// Whether `a` and `b` certainly share no non-constant factor (see the module doc); `false`
/// means "not certified", not "they share one".
pub fn certainly_coprime(a: &Poly, b: &Poly) -> bool {
    let f = field();
    let va = a.vars();
    let vb = b.vars();
    let common: Vec<&Var> = va.iter().filter(|v| vb.contains(v)).collect();
    let all: Vec<Var> = {
        let mut v = va.clone();
        v.extend(vb.iter().cloned());
        v.sort();
        v.dedup();
        v
    };
    let mut pts = Points(0x5eed);
    'vars: for x in common {
        for _attempt in 0..3 {
            let at: Vec<(Var, u64)> = all
                .iter()
                .filter(|v| *v != x)
                .map(|v| (v.clone(), 1 + pts.next(f.p - 1)))
                .collect();
            let (Some(ia), Some(ib)) = (image(a, x, &at, f), image(b, x, &at, f)) else {
                return false;
            };
            let full = |img: &Vec<u64>, p: &Poly| {
                let lo = p.0.keys().map(|m| m.exponent(x)).min().unwrap_or(0);
                let hi = p.0.keys().map(|m| m.exponent(x)).max().unwrap_or(0);
                img.len() == (hi - lo) as usize + 1 && img.last() != Some(&0)
            };
            if !full(&ia, a) || !full(&ib, b) {
                continue; // a leading coefficient vanished: another point
            }
            if gcd_degree(ia, ib, f.p) == 0 {
                continue 'vars;
            }
            return false;
        }
        return false;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Expr;

    fn poly(e: &Expr) -> Poly {
        e.num.clone()
    }

    #[test]
    fn the_field_has_a_square_root_of_minus_one() {
        let f = field();
        assert!(is_prime(f.p) && f.p % 4 == 1);
        assert_eq!(mul(f.i, f.i, f.p), f.p - 1);
    }

    #[test]
    fn shared_factors_are_never_certified_coprime() {
        let (x, y, z) = (Expr::symbol("x"), Expr::symbol("y"), Expr::symbol("z"));
        let g = x.mul(&y).add(&z).add(&Expr::int(3));
        let a = g.mul(&x.add(&y));
        let b = g.mul(&z.sub(&x));
        assert!(!certainly_coprime(&poly(&a), &poly(&b)));
        assert!(certainly_coprime(&poly(&x.add(&y)), &poly(&z.sub(&x))));
        // A factor in one variable only, invisible from the others.
        let c = y.mul(&y).add(&Expr::int(1));
        let a2 = c.mul(&x.add(&z));
        let b2 = c.mul(&x.sub(&z));
        assert!(!certainly_coprime(&poly(&a2), &poly(&b2)));
    }
}
