//! Exact coefficients of the Laurent-polynomial form: Gaussian rationals `re + i im`.
//!
//! A real trigonometric polynomial written in `e^{i theta}` has complex coefficients
//! (`sin t = (e^{it} - e^{-it}) / 2i`), so the ring works over Q(i); every real expression keeps
//! conjugate coefficients on `e^{ik theta}` and `e^{-ik theta}`.

use super::q::Q;
use num_rational::BigRational;
use std::ops::{Add, Mul, Neg, Sub};

/// A Gaussian rational number `re + i im`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Coeff {
    /// Real part.
    pub re: Q,
    /// Imaginary part.
    pub im: Q,
}

impl Coeff {
    /// 0.
    pub fn zero() -> Self {
        Coeff::real_q(Q::ZERO)
    }
    /// 1.
    pub fn one() -> Self {
        Coeff::real_q(Q::ONE)
    }
    /// The real number `re`.
    pub fn real(re: BigRational) -> Self {
        Coeff::real_q(Q::from_big(re))
    }
    /// The real number `re`.
    pub fn real_q(re: Q) -> Self {
        Coeff { re, im: Q::ZERO }
    }
    /// The real integer `n`.
    pub fn int(n: i64) -> Self {
        Coeff::real_q(Q::int(n))
    }
    /// The real rational `p / q` (`q != 0`).
    pub fn ratio(p: i64, q: i64) -> Self {
        Coeff::real_q(Q::ratio(p, q))
    }
    /// The imaginary unit times `k`.
    pub fn imag(k: BigRational) -> Self {
        Coeff::imag_q(Q::from_big(k))
    }
    /// The imaginary unit times `k`.
    pub fn imag_q(k: Q) -> Self {
        Coeff { re: Q::ZERO, im: k }
    }
    /// Bits of both parts' numerators and denominators (see [`Q::bits`]).
    pub fn bits(&self) -> u64 {
        self.re.bits() + self.im.bits()
    }

    /// Whether it is exactly 0.
    pub fn is_zero(&self) -> bool {
        self.re.is_zero() && self.im.is_zero()
    }
    /// Whether it is exactly 1.
    pub fn is_one(&self) -> bool {
        self.re.is_one() && self.im.is_zero()
    }
    /// Whether the imaginary part is zero.
    pub fn is_real(&self) -> bool {
        self.im.is_zero()
    }
    /// The complex conjugate `re - i im`.
    pub fn conj(&self) -> Self {
        Coeff {
            re: self.re.clone(),
            im: -&self.im,
        }
    }
    /// Multiplicative inverse; `None` for zero.
    pub fn inv(&self) -> Option<Self> {
        if self.im.is_zero() {
            return Some(Coeff::real_q(self.re.recip()?));
        }
        let n = &(&self.re * &self.re) + &(&self.im * &self.im);
        let n_inv = n.recip()?;
        Some(Coeff {
            re: &self.re * &n_inv,
            im: -(&self.im * &n_inv),
        })
    }
    /// `k` times this.
    pub fn scale(&self, k: &Q) -> Self {
        Coeff {
            re: &self.re * k,
            im: &self.im * k,
        }
    }
    /// `i^k` for any integer `k`.
    pub fn i_pow(k: i64) -> Self {
        match k.rem_euclid(4) {
            0 => Coeff::int(1),
            1 => Coeff::imag_q(Q::ONE),
            2 => Coeff::int(-1),
            _ => Coeff::imag_q(Q::int(-1)),
        }
    }
    /// Sign of the first nonzero part (real part first); 0 for zero.
    pub fn leading_sign(&self) -> i32 {
        if !self.re.is_zero() {
            self.re.signum()
        } else {
            self.im.signum()
        }
    }
    /// `(re, im)` as the nearest f64 values.
    pub fn to_f64_pair(&self) -> (f64, f64) {
        (self.re.to_f64(), self.im.to_f64())
    }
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
        if self.im.is_zero() && o.im.is_zero() {
            return Coeff::real_q(&self.re * &o.re);
        }
        Coeff {
            re: &(&self.re * &o.re) - &(&self.im * &o.im),
            im: &(&self.re * &o.im) + &(&self.im * &o.re),
        }
    }
}
impl Neg for &Coeff {
    type Output = Coeff;
    fn neg(self) -> Coeff {
        Coeff {
            re: -&self.re,
            im: -&self.im,
        }
    }
}
