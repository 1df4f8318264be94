//! Sine and cosine for the generated equations, inlined where they are called.
//!
//! Why not `f64::sin`: sines and cosines were a fifth of a simulated step's instructions
//! (crossed_frames at rtol 1e-6: 4.5k of 22.1k, libm's `sin` about 57 instructions a call and
//! `sincos` about 114, counted with callgrind). A generated function evaluates a handful of them
//! at angles of a few radians; these inline into it, share the argument reduction between the
//! sine and the cosine of one angle and skip it for |x| <= pi/4. The step then takes 6.9 % fewer
//! instructions at rtol 1e-6 and 9.6 % fewer at 1e-10 (docs/simulation-speed.md).
//!
//! How:
//! - Reduction: `x = k pi/2 + r` with `k` the nearest integer to `x 2/pi` and `|r| <= pi/4`
//!   (Cody and Waite): `r = ((x - k P1) - k P2) - k P3` with `P1 + P2 + P3 = pi/2` to about
//!   1e-37, `P1` and `P2` of 33 significant bits, so `k P1` and `k P2` are exact for
//!   `|k| < 2^20` and `x - k P1` loses nothing.
//! - On `|r| <= pi/4` polynomials in `z = r^2`: `sin r = r + r z P(z)` with P of degree 5 (the
//!   r^3 .. r^13 terms) and `cos r = 1 + z Q(z)` with Q of degree 6 (r^2 .. r^14), minimax for
//!   the relative error on the interval (a Remez exchange, `bench/trig/minimax.py`, which
//!   prints these coefficients and their error): at most 3.8e-18 and 5.7e-20 with the
//!   coefficients rounded to doubles, a thirtieth of an ulp and less. The Taylor series through
//!   `r^17/17!` and `r^16/16!` had errors of 1.2e-19 and 2.8e-18 (also far below an ulp) with
//!   two and one more terms, which cost a step 2.2 % of its instructions at rtol 1e-6 and
//!   2.6 % at 1e-10 (docs/simulation-speed.md). The high-order part is evaluated by Estrin's
//!   scheme (a shorter chain of dependent operations than Horner's rule: see `poly6`).
//! - The quadrant `k mod 4` picks `+-sin r` or `+-cos r`.
//! - `|x| > 64` (and NaN, infinities) goes to `f64::sin`/`f64::cos`: further out the reduced
//!   argument's roundings grow to an ulp of it. A walker's angles stay within a few turns.
//! - `|x| < 2^-26` gives `sin x = x` (the next term is below half an ulp), which keeps the sign
//!   of -0.
//!
//! Accuracy: at most about 1.5 ulp from the true value, so within 2 ulp of `f64::sin` and
//! `f64::cos` (glibc's are correctly rounded for almost all arguments). The reduced argument is
//! one double without its rounding's tail, and its half-ulp error becomes about one ulp of the
//! result where |r| sits just above a power of two; `1 + z p` adds a little to the cosine. A
//! review measured 1.496 ulp at worst over 6e7 random and 1.2e8 targeted arguments, and about
//! 17 % of results one ulp from libm's. That was Horner's rule for the whole series. Estrin's
//! scheme above the two lowest terms was compared with Horner's rule against mpmath on a
//! smaller sample, 2.6e5 arguments (random, and targeted at reduced arguments near pi/4 and
//! just above powers of two): worst 1.485 ulp for both, at the same argument. (Estrin's scheme
//! for the whole series measured 1.59.) The minimax polynomials, against mpmath on 76,000
//! arguments (60,000 random in +-10 rad, 16,000 targeted near the quadrants' ends and just
//! above powers of two): worst 1.457 ulp (sine) and 1.469 (cosine), where the Taylor series
//! measured 1.489 and 1.477 on the same arguments. The tests check 2 ulp against libm over a
//! million arguments and at every multiple of pi/4 up to 64 rad.

/// Largest |x| [rad] reduced here; beyond it, libm. (Further out the reduced argument's two
/// roundings, of `x - k P1 - k P2` and of `- k P3`, reach an ulp of r: measured 2 ulp at 3.8e4.)
const REDUCED_UP_TO: f64 = 64.0;
/// Below this |x| [rad], sin x rounds to x: x^3/6 is under half an ulp of x.
const TINY: f64 = 1.0 / 67_108_864.0;
/// 2/pi.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// pi/2 = P1 + P2 + P3 (to about 1e-37): 33, 33 and 53 significant bits.
const P1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
const P2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
const P3: f64 = f64::from_bits(0x3ba3_198a_2e03_7073);
/// 1.5 * 2^52: adding and subtracting it rounds a value below 2^51 to the nearest integer
/// (ties to even) in the default rounding mode, without a library call.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// The sine's polynomial after `r`, in z = r^2 (the r^3 .. r^13 terms): minimax for the relative
/// error of sin r on |r| <= pi/4, 3.8e-18 at most with these doubles (`bench/trig/minimax.py`).
/// Close to the Taylor coefficients -1/3!, 1/5!, ...: the highest ones absorb the truncation.
const SIN: [f64; 6] = [
    -0.1666666666666663,
    0.00833333333332184,
    -0.00019841269829358528,
    2.755731353851424e-06,
    -2.5050734389260418e-08,
    1.5895433289762055e-10,
];
/// The cosine's polynomial after 1, in z (the r^2 .. r^14 terms): minimax for the relative error
/// of cos r on |r| <= pi/4, 5.7e-20 at most with these doubles (`bench/trig/minimax.py`).
const COS: [f64; 7] = [
    -0.5,
    0.041666666666666595,
    -0.0013888888888873342,
    2.480158728900208e-05,
    -2.7557314217038866e-07,
    2.0875705396031378e-09,
    -1.1358749240148646e-11,
];

/// `(k mod 4, r)` with `x = k pi/2 + r`, `|r| <= pi/4` (for `|x| <= REDUCED_UP_TO`).
#[inline(always)]
fn reduce(x: f64) -> (u32, f64) {
    // Most of a walker's angles: already reduced.
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (0, x);
    }
    let k = (x * TWO_OVER_PI + ROUNDER) - ROUNDER;
    let r = ((x - k * P1) - k * P2) - k * P3;
    // |k| < 2^17: exact as an integer; its two low bits are the quadrant (two's complement).
    ((k as i64 as u32) & 3, r)
}

/// c[0] + c[1] z + ... + c[5] z^5: Horner's rule for the two lowest coefficients around the
/// rest, c[2] + ... + c[5] z^3, by Estrin's scheme (the pairs c[2] + c[3] z and c[4] + c[5] z,
/// combined with z^2). Its longest chain of dependent operations is four multiply-adds deep
/// where Horner's rule alone is five, which matters because a generated flow waits on its
/// sines: a Runge-Kutta stage cannot start before the previous stage's flow is done. The last
/// two steps stay Horner's, so the rounding of the small, high-order part is damped by z^2 (the
/// full Estrin scheme measured 1.59 ulp where this measured Horner's 1.42, with the series).
#[inline(always)]
fn poly6(c: &[f64; 6], z: f64) -> f64 {
    let rest = (c[2] + c[3] * z) + (z * z) * (c[4] + c[5] * z);
    c[0] + z * (c[1] + z * rest)
}

/// c[0] + c[1] z + ... + c[6] z^6, as [`poly6`] with c[6] z^2 added to the last pair.
#[inline(always)]
fn poly7(c: &[f64; 7], z: f64) -> f64 {
    let z2 = z * z;
    let rest = (c[2] + c[3] * z) + z2 * ((c[4] + c[5] * z) + z2 * c[6]);
    c[0] + z * (c[1] + z * rest)
}

/// sin r on |r| <= pi/4: r + r z (S1 + S2 z + ...), z = r^2.
#[inline(always)]
fn sin_series(r: f64) -> f64 {
    let z = r * r;
    r + r * z * poly6(&SIN, z)
}

/// cos r on |r| <= pi/4: 1 + z (C1 + C2 z + ...), z = r^2.
#[inline(always)]
fn cos_series(r: f64) -> f64 {
    let z = r * r;
    1.0 + z * poly7(&COS, z)
}

/// sin x (x in rad).
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    // (NaN fails the comparison and goes to libm too.)
    if x.abs() > REDUCED_UP_TO || x.is_nan() {
        return x.sin();
    }
    if x.abs() < TINY {
        return x;
    }
    let (q, r) = reduce(x);
    // sin(k pi/2 + r) = sin r, cos r, -sin r, -cos r for k mod 4 = 0, 1, 2, 3.
    let v = if q & 1 == 0 {
        sin_series(r)
    } else {
        cos_series(r)
    };
    if q & 2 == 0 {
        v
    } else {
        -v
    }
}

/// cos x (x in rad).
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    if x.abs() > REDUCED_UP_TO || x.is_nan() {
        return x.cos();
    }
    let (q, r) = reduce(x);
    // cos(k pi/2 + r) = cos r, -sin r, -cos r, sin r for k mod 4 = 0, 1, 2, 3.
    let v = if q & 1 == 0 {
        cos_series(r)
    } else {
        sin_series(r)
    };
    if (q + 1) & 2 == 0 {
        v
    } else {
        -v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_4, PI};

    /// Distance in ulps of `a` from `b` (finite), in the smaller of the two ulps around |b|
    /// (below a power of two it is half the one above), so an error is never undercounted.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let x = b.abs().max(f64::MIN_POSITIVE);
        let up = f64::from_bits(x.to_bits() + 1) - x;
        let down = x - f64::from_bits(x.to_bits() - 1);
        (a - b).abs() / up.min(down)
    }

    /// xorshift64*: seeded.
    fn unit(s: &mut u64) -> f64 {
        *s ^= *s >> 12;
        *s ^= *s << 25;
        *s ^= *s >> 27;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn within_two_ulp_of_libm() {
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let (mut worst, mut differ) = (0.0_f64, 0usize);
        // Walker angles (a few rad), the reduction's whole range, and small arguments.
        for (range, count) in [
            (10.0, 400_000),
            (REDUCED_UP_TO, 400_000),
            (1e-3, 200_000),
            (1e-7, 50_000),
        ] {
            for _ in 0..count {
                let x = range * (2.0 * unit(&mut s) - 1.0);
                for (ours, libm) in [(sin(x), x.sin()), (cos(x), x.cos())] {
                    let e = ulps(ours, libm);
                    assert!(
                        e <= 2.0,
                        "x = {x:e}: ours {ours:e}, libm {libm:e} ({e} ulp)"
                    );
                    worst = worst.max(e);
                    differ += usize::from(e > 0.0);
                }
            }
        }
        // Some results differ (libm is not what is being called), and most do not.
        assert!(worst > 0.0 && differ < 2 * 1_050_000 / 3, "{differ} differ");
    }

    #[test]
    fn every_multiple_of_a_quarter_turn_signs_and_special_values() {
        // The quadrant boundaries (sin or cos tiny there: compared in relative ulps), the ends of
        // the series' interval, and their neighbours, within the reduced range.
        for k in -81..=81 {
            let c = k as f64 * FRAC_PI_4;
            for x in [c - 1e-9, c, c + 1e-9, f64::from_bits(c.to_bits() + 1)] {
                if x.abs() > REDUCED_UP_TO {
                    continue;
                }
                assert!(ulps(sin(x), x.sin()) <= 2.0, "sin({x:e}) = {:e}", sin(x));
                assert!(ulps(cos(x), x.cos()) <= 2.0, "cos({x:e}) = {:e}", cos(x));
            }
        }
        // A worst case a review found for the Taylor series: two doubles from libm (1.49 ulp
        // from the true value), still within two of libm with the minimax polynomials.
        let x = 53.154712663749024;
        assert!(ulps(sin(x), x.sin()) <= 2.0, "{:e}", sin(x));
        assert_eq!(sin(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(sin(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(cos(0.0), 1.0);
        assert!(ulps(sin(PI), PI.sin()) <= 2.0 && sin(PI) > 1e-16);
        // Odd and even exactly (the guards of mirrored spokes compare as they should).
        for x in [0.3, 1.1, 2.5, 40.0] {
            assert_eq!(sin(-x), -sin(x));
            assert_eq!(cos(-x), cos(x));
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(sin(x).is_nan() && cos(x).is_nan());
        }
        // Past the reduced range: libm's own values.
        for x in [REDUCED_UP_TO + 1.0, -3e7, 1e300] {
            assert_eq!(sin(x), x.sin());
            assert_eq!(cos(x), x.cos());
        }
    }
}
