//! Exact coefficients of the Laurent-polynomial form: Gaussian rationals `re + i im`.
//!
//! A real trigonometric polynomial written in `e^{i theta}` has complex coefficients
//! (`sin t = (e^{it} - e^{-it}) / 2i`), so the ring works over Q(i); every real expression keeps
//! conjugate coefficients on `e^{ik theta}` and `e^{-ik theta}`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::ops::{Add, Mul, Neg, Sub};

/// A Gaussian rational number `re + i im`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Coeff {
    pub re: BigRational,
    pub im: BigRational,
}

impl Coeff {
    pub fn zero() -> Self {
        Coeff {
            re: BigRational::zero(),
            im: BigRational::zero(),
        }
    }
    pub fn one() -> Self {
        Coeff::real(BigRational::one())
    }
    pub fn real(re: BigRational) -> Self {
        Coeff {
            re,
            im: BigRational::zero(),
        }
    }
    pub fn int(n: i64) -> Self {
        Coeff::real(BigRational::from_integer(BigInt::from(n)))
    }
    pub fn ratio(p: i64, q: i64) -> Self {
        Coeff::real(BigRational::new(BigInt::from(p), BigInt::from(q)))
    }
    /// The imaginary unit times `k`.
    pub fn imag(k: BigRational) -> Self {
        Coeff {
            re: BigRational::zero(),
            im: k,
        }
    }
    pub fn is_zero(&self) -> bool {
        self.re.is_zero() && self.im.is_zero()
    }
    pub fn is_real(&self) -> bool {
        self.im.is_zero()
    }
    pub fn conj(&self) -> Self {
        Coeff {
            re: self.re.clone(),
            im: -self.im.clone(),
        }
    }
    /// Multiplicative inverse; `None` for zero.
    pub fn inv(&self) -> Option<Self> {
        let n = &self.re * &self.re + &self.im * &self.im;
        if n.is_zero() {
            return None;
        }
        Some(Coeff {
            re: &self.re / &n,
            im: -(&self.im / &n),
        })
    }
    pub fn scale(&self, k: &BigRational) -> Self {
        Coeff {
            re: &self.re * k,
            im: &self.im * k,
        }
    }
    /// `i^k` for any integer `k`.
    pub fn i_pow(k: i64) -> Self {
        match k.rem_euclid(4) {
            0 => Coeff::int(1),
            1 => Coeff::imag(BigRational::one()),
            2 => Coeff::int(-1),
            _ => Coeff::imag(-BigRational::one()),
        }
    }
    /// Sign of the first nonzero part (real part first); 0 for zero.
    pub fn leading_sign(&self) -> i32 {
        if !self.re.is_zero() {
            if self.re.is_positive() {
                1
            } else {
                -1
            }
        } else if !self.im.is_zero() {
            if self.im.is_positive() {
                1
            } else {
                -1
            }
        } else {
            0
        }
    }
    pub fn to_f64_pair(&self) -> (f64, f64) {
        (ratio_to_f64(&self.re), ratio_to_f64(&self.im))
    }
}

/// Nearest f64 of a big rational (exact for the small numbers models use).
pub fn ratio_to_f64(r: &BigRational) -> f64 {
    use num_traits::ToPrimitive;
    r.to_f64().unwrap_or_else(|| {
        let n = r.numer().to_f64().unwrap_or(f64::NAN);
        let d = r.denom().to_f64().unwrap_or(f64::NAN);
        n / d
    })
}

impl Add for &Coeff {
    type Output = Coeff;
    fn add(self, o: &Coeff) -> Coeff {
        Coeff {
            re: &self.re + &o.re,
            im: &self.im + &o.im,
        }
    }
}
impl Sub for &Coeff {
    type Output = Coeff;
    fn sub(self, o: &Coeff) -> Coeff {
        Coeff {
            re: &self.re - &o.re,
            im: &self.im - &o.im,
        }
    }
}
impl Mul for &Coeff {
    type Output = Coeff;
    fn mul(self, o: &Coeff) -> Coeff {
        Coeff {
            re: &self.re * &o.re - &self.im * &o.im,
            im: &self.re * &o.im + &self.im * &o.re,
        }
    }
}
impl Neg for &Coeff {
    type Output = Coeff;
    fn neg(self) -> Coeff {
        Coeff {
            re: -self.re.clone(),
            im: -self.im.clone(),
        }
    }
}
