//! Exact rationals with a machine-integer fast path: [`Q`].
//!
//! Why: the coefficients of walker dynamics are small (masses times lengths squared, halves from
//! `cos x = (e^{ix} + e^{-ix}) / 2`), yet every operation on `num_rational::BigRational` allocates
//! two big integers; a profile of the N-link chain put 45 % of the derivation there. A `Q` is a
//! reduced fraction of two `i64` while it fits, computed through `i128` so that no product or
//! sum can overflow, and promotes to a big rational only when a result does not fit (and demotes
//! back when it does). The representation is canonical — the small form whenever the value fits
//! it, the fraction always in lowest terms with a positive denominator — so derived equality and
//! hashing are equality and hashing of values.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// An exact rational number (see the module doc).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Q {
    /// `n / d` in lowest terms, `d > 0`.
    Small(i64, i64),
    /// A value that does not fit `Small`.
    Big(Box<BigRational>),
}

/// gcd(a, b) (gcd(0, b) = b). Coefficients mostly fit 64 bits, where this is Stein's binary gcd
/// on machine words: a 128-bit `%` is a library call of several dozen cycles, and the 64-bit
/// loop needs no division at all (measured: `Q`'s gcds were 6 % of a 2-link chain's derivation).
fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if let (Ok(a), Ok(b)) = (u64::try_from(a), u64::try_from(b)) {
        return gcd_u64(a, b) as u128;
    }
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Stein's binary gcd: gcd(a, b) = 2^k gcd(a', b') with the common factors of two taken out,
/// then odd a' and b' replaced by their difference (even, halved until odd) and the smaller.
fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    if a == 0 || b == 0 {
        return a | b;
    }
    let k = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << k;
        }
    }
}

/// `a / b` for `b` dividing `a`, in 64 bits where both fit.
fn div_exact_u128(a: u128, b: u128) -> u128 {
    match (u64::try_from(a), u64::try_from(b)) {
        (Ok(a), Ok(b)) => (a / b) as u128,
        _ => a / b,
    }
}

impl Q {
    /// 0.
    pub const ZERO: Q = Q::Small(0, 1);
    /// 1.
    pub const ONE: Q = Q::Small(1, 1);

    /// Bits of the numerator and the denominator together: the size that sets the cost of
    /// arithmetic on this number.
    pub fn bits(&self) -> u64 {
        match self {
            Q::Small(n, d) => {
                u64::from(64 - n.unsigned_abs().leading_zeros())
                    + u64::from(64 - d.unsigned_abs().leading_zeros())
            }
            Q::Big(r) => r.numer().bits() + r.denom().bits(),
        }
    }

    /// The integer `n`.
    pub fn int(n: i64) -> Q {
        Q::Small(n, 1)
    }

    /// `n / d` for `d != 0`, reduced.
    pub fn ratio(n: i64, d: i64) -> Q {
        assert!(d != 0, "zero denominator");
        Q::from_i128(n as i128, d as i128)
    }

    /// `n / d` (`d != 0`) from 128-bit parts, reduced; big when it does not fit.
    fn from_i128(n: i128, d: i128) -> Q {
        let (n, d) = if d < 0 { (-n, -d) } else { (n, d) };
        if n == 0 {
            return Q::ZERO;
        }
        let (na, da) = (n.unsigned_abs(), d as u128);
        let g = gcd_u128(na, da);
        let (na, da) = if g > 1 {
            (div_exact_u128(na, g), div_exact_u128(da, g))
        } else {
            (na, da)
        };
        // |n| / g <= |n| and d / g <= d, so both fit i128 again (|n| < 2^127: the callers' sums
        // and products of two i64 values, as for `-n` above; d > 0 came from an i128).
        let (n, d) = (if n < 0 { -(na as i128) } else { na as i128 }, da as i128);
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Q::Small(n, d),
            _ => Q::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            ))),
        }
    }

    /// The canonical `Q` of a big rational (small when it fits).
    pub fn from_big(r: BigRational) -> Q {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) => Q::Small(n, d),
            _ => Q::Big(Box::new(r)),
        }
    }

    /// The same number as a big rational.
    pub fn to_big(&self) -> BigRational {
        match self {
            Q::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Q::Big(b) => (**b).clone(),
        }
    }

    /// Whether it is exactly 0.
    pub fn is_zero(&self) -> bool {
        matches!(self, Q::Small(0, _))
    }
    /// Whether it is exactly 1.
    pub fn is_one(&self) -> bool {
        matches!(self, Q::Small(1, 1))
    }
    /// Whether the denominator is 1.
    pub fn is_integer(&self) -> bool {
        match self {
            Q::Small(_, d) => *d == 1,
            Q::Big(b) => b.is_integer(),
        }
    }
    /// -1, 0 or 1.
    pub fn signum(&self) -> i32 {
        match self {
            Q::Small(n, _) => n.signum() as i32,
            Q::Big(b) => {
                if b.is_positive() {
                    1
                } else if b.is_negative() {
                    -1
                } else {
                    0
                }
            }
        }
    }
    /// Whether it is above 0.
    pub fn is_positive(&self) -> bool {
        self.signum() > 0
    }
    /// Whether it is below 0.
    pub fn is_negative(&self) -> bool {
        self.signum() < 0
    }
    /// |self|.
    pub fn abs(&self) -> Q {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }
    /// The numerator (of the reduced fraction).
    pub fn numer(&self) -> BigInt {
        match self {
            Q::Small(n, _) => BigInt::from(*n),
            Q::Big(b) => b.numer().clone(),
        }
    }
    /// The denominator (of the reduced fraction), positive.
    pub fn denom(&self) -> BigInt {
        match self {
            Q::Small(_, d) => BigInt::from(*d),
            Q::Big(b) => b.denom().clone(),
        }
    }
    /// The value as an `i64` if it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        match self {
            Q::Small(n, 1) => Some(*n),
            _ => None,
        }
    }
    /// `1 / self`; `None` for zero.
    pub fn recip(&self) -> Option<Q> {
        match self {
            Q::Small(0, _) => None,
            Q::Small(n, d) => Some(Q::from_i128(*d as i128, *n as i128)),
            Q::Big(b) => Some(Q::from_big(b.recip())),
        }
    }
    /// Nearest `f64` (exact for the small numbers models use).
    pub fn to_f64(&self) -> f64 {
        match self {
            Q::Small(n, d) => *n as f64 / *d as f64,
            Q::Big(b) => b.to_f64().unwrap_or_else(|| {
                let n = b.numer().to_f64().unwrap_or(f64::NAN);
                let d = b.denom().to_f64().unwrap_or(f64::NAN);
                n / d
            }),
        }
    }

    fn big_op(&self, o: &Q, f: impl Fn(&BigRational, &BigRational) -> BigRational) -> Q {
        Q::from_big(f(&self.to_big(), &o.to_big()))
    }
}

impl Default for Q {
    fn default() -> Self {
        Q::ZERO
    }
}

impl From<i64> for Q {
    fn from(n: i64) -> Q {
        Q::int(n)
    }
}

impl Ord for Q {
    fn cmp(&self, o: &Q) -> Ordering {
        match (self, o) {
            (Q::Small(a, b), Q::Small(c, d)) => {
                (*a as i128 * *d as i128).cmp(&(*c as i128 * *b as i128))
            }
            _ => self.to_big().cmp(&o.to_big()),
        }
    }
}
impl PartialOrd for Q {
    fn partial_cmp(&self, o: &Q) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Add for &Q {
    type Output = Q;
    fn add(self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(0, _), _) => o.clone(),
            (_, Q::Small(0, _)) => self.clone(),
            (Q::Small(a, b), Q::Small(c, d)) => {
                if b == d {
                    Q::from_i128(*a as i128 + *c as i128, *b as i128)
                } else {
                    let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
                    // |a d + c b| < 2^127 and b d < 2^126: no overflow.
                    Q::from_i128(a * d + c * b, b * d)
                }
            }
            _ => self.big_op(o, |x, y| x + y),
        }
    }
}
impl Sub for &Q {
    type Output = Q;
    fn sub(self, o: &Q) -> Q {
        self + &(-o)
    }
}
impl Mul for &Q {
    type Output = Q;
    fn mul(self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(0, _), _) | (_, Q::Small(0, _)) => Q::ZERO,
            (Q::Small(1, 1), _) => o.clone(),
            (_, Q::Small(1, 1)) => self.clone(),
            (Q::Small(a, b), Q::Small(c, d)) => {
                Q::from_i128(*a as i128 * *c as i128, *b as i128 * *d as i128)
            }
            _ => self.big_op(o, |x, y| x * y),
        }
    }
}
impl Div for &Q {
    type Output = Q;
    // Division is multiplication by the reciprocal.
    /// Panics on division by zero, as integer division does; callers test for zero first.
    fn div(self, o: &Q) -> Q {
        let inv = o.recip().expect("division by zero");
        Mul::mul(self, &inv)
    }
}
impl Neg for &Q {
    type Output = Q;
    fn neg(self) -> Q {
        match self {
            Q::Small(n, d) => Q::from_i128(-(*n as i128), *d as i128),
            Q::Big(b) => Q::from_big(-(**b).clone()),
        }
    }
}
impl Neg for Q {
    type Output = Q;
    fn neg(self) -> Q {
        -&self
    }
}

/// Greatest common divisor of the numerators and least common multiple of the denominators of
/// nonzero values: the content `gcd / lcm` that makes `x * lcm / gcd` coprime integers.
pub(crate) fn content<'a>(values: impl Iterator<Item = &'a Q>) -> (BigInt, BigInt) {
    let mut small = true;
    // In machine words while the lcm fits i64 (|n| and d of a small value do).
    let (mut g, mut l): (u64, u64) = (0, 1);
    let mut big_g = BigInt::zero();
    let mut big_l = BigInt::one();
    for v in values {
        if v.is_zero() {
            continue;
        }
        if small {
            if let Q::Small(n, d) = v {
                let ng = gcd_u64(g, n.unsigned_abs());
                let d = d.unsigned_abs();
                let dl = (l / gcd_u64(l, d)).checked_mul(d);
                if let Some(dl) = dl.filter(|&dl| dl <= i64::MAX as u64) {
                    g = ng;
                    l = dl;
                    continue;
                }
            }
            small = false;
            big_g = BigInt::from(g);
            big_l = BigInt::from(l);
        }
        big_g = big_g.gcd(&v.numer());
        big_l = big_l.lcm(&v.denom());
    }
    if small {
        (BigInt::from(g), BigInt::from(l))
    } else {
        (big_g, big_l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn big(n: i64, d: i64) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    proptest! {
        /// Every operation agrees with big rationals, across the overflow boundary.
        #[test]
        fn small_path_agrees_with_big_rationals(
            a in any::<i64>(), b in 1i64..i64::MAX, c in any::<i64>(), d in 1i64..i64::MAX,
        ) {
            let (x, y) = (Q::ratio(a, b), Q::ratio(c, d));
            let (bx, by) = (big(a, b), big(c, d));
            prop_assert_eq!(&x + &y, Q::from_big(&bx + &by));
            prop_assert_eq!(&x - &y, Q::from_big(&bx - &by));
            prop_assert_eq!(&x * &y, Q::from_big(&bx * &by));
            prop_assert_eq!(x.cmp(&y), bx.cmp(&by));
            prop_assert_eq!((&x * &y).to_big(), &bx * &by);
            if !y.is_zero() {
                prop_assert_eq!(&x / &y, Q::from_big(&bx / &by));
            }
        }
    }

    proptest! {
        /// The binary gcd is Euclid's, on small and on full-width words (with their common
        /// powers of two drawn large, where its shifts do the work).
        #[test]
        fn the_binary_gcd_is_euclids(a in any::<u64>(), b in any::<u64>(), k in 0u32..40) {
            let euclid = |mut a: u128, mut b: u128| {
                while b != 0 {
                    (a, b) = (b, a % b);
                }
                a
            };
            for (a, b) in [(a, b), (a >> 40, b >> 40), (a.wrapping_shl(k), b.wrapping_shl(k))] {
                prop_assert_eq!(gcd_u64(a, b) as u128, euclid(a as u128, b as u128));
            }
        }
    }

    #[test]
    fn results_that_do_not_fit_promote_and_demote() {
        let m = Q::int(i64::MAX);
        let s = &m + &m;
        assert!(matches!(s, Q::Big(_)));
        assert_eq!(&s - &m, m);
        assert!(matches!(&s - &m, Q::Small(..)));
        assert_eq!(
            -Q::int(i64::MIN),
            Q::from_big(big(i64::MIN, 1) * big(-1, 1))
        );
    }
}
