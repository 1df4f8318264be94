//! Where inside one step a guard may cross: the cubic Hermite interpolant of each guard.
//!
//! At both ends of an accepted step the integrator has every guard's value g and time rate g'
//! for free when the guards come with the flow ([`super::Guards::rhs_and_values`]): a walker's
//! contact heights and their rates share the flow's sines and cosines. Between the ends, in the
//! step fraction theta in [0, 1] with step h,
//!
//!   g(theta) ~ p(theta) = g0 H00 + h g0' H10 + g1 H01 + h g1' H11,
//!
//! the cubic with those end values and slopes. Its error is O(h^4 g''''), and the scan measures
//! it once per step: one true sample of all guards at theta = 1/2 on the dense output gives
//! e = |g(1/2) - p(1/2)| per guard. A falling guard can then only dip to zero inside the step near
//! a local minimum of p whose value is within a margin of the order of e: those minima are the
//! only places where the guards are sampled besides 1/2 and the step end. A guard far from zero
//! costs nothing more; a crossing is then bracketed between true samples and refined on the dense
//! output as before, so the located time does not depend on the interpolant.

use super::events::Direction;

/// p(theta) = ((a theta + b) theta + c) theta + d on theta in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cubic {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

/// Whether all four Bernstein coefficients `b` of a cubic are above `margin` (falling guards),
/// below `-margin` (rising), or either, so that the cubic is too. Four comparisons rather than a
/// chain of `min`s (each of which must look for NaN): the same answer for numbers, and a NaN
/// coefficient is never clear.
#[inline(always)]
fn hull_clear(b: [f64; 4], dir: Direction, margin: f64) -> bool {
    let above = || b.iter().all(|&v| v > margin);
    let below = || b.iter().all(|&v| v < -margin);
    match dir {
        Direction::Falling => above(),
        Direction::Rising => below(),
        Direction::Either => above() || below(),
    }
}

impl Cubic {
    /// The Hermite cubic with p(0) = `g0`, p(1) = `g1`, p'(0) = `s0`, p'(1) = `s1` (slopes per
    /// unit theta: h times the time rates).
    #[inline(always)]
    pub(crate) fn hermite(g0: f64, g1: f64, s0: f64, s1: f64) -> Self {
        Self {
            a: 2.0 * (g0 - g1) + s0 + s1,
            b: 3.0 * (g1 - g0) - 2.0 * s0 - s1,
            c: s0,
            d: g0,
        }
    }

    /// p(theta).
    #[inline]
    pub(crate) fn at(&self, theta: f64) -> f64 {
        ((self.a * theta + self.b) * theta + self.c) * theta + self.d
    }

    /// p'(theta), per unit theta.
    #[inline]
    pub(crate) fn slope(&self, theta: f64) -> f64 {
        (3.0 * self.a * theta + 2.0 * self.b) * theta + self.c
    }

    /// A zero of p strictly inside (`lo`, `hi`) and p's slope there, when p changes sign
    /// between them: Newton's method on the cubic, kept inside the shrinking bracket by
    /// bisection (no guard is evaluated). `None` when p does not change sign there. The result
    /// is only as good as the cubic: the first guess of [`super::events::locate`]. So it stops
    /// at a Newton correction below `ROOT_STEP (1 + |t|)`: the point after it is about
    /// C (1 + |t|)^2 ROOT_STEP^2 from the cubic's zero (C = |p''/2p'|, of order one over a step),
    /// a few 1e-12, far inside the cubic's own distance from the guard's crossing (1e-3 to 1e-8
    /// of the step at the tolerances measured, and corrected by the evaluations that follow);
    /// one more correction would only reach rounding. (Near a double zero, where Newton's method
    /// converges linearly, the stop may leave it some 1e-6 off: still only a guess.)
    pub(crate) fn root_in(&self, lo: f64, hi: f64) -> Option<(f64, f64)> {
        /// Newton's correction [step fractions] after which the cubic's zero counts as found.
        const ROOT_STEP: f64 = 1e-6;
        let (mut a, mut b) = (lo, hi);
        let (pa, pb) = (self.at(a), self.at(b));
        // (NaN ends fail this too.)
        let changes_sign = pa * pb < 0.0;
        if !changes_sign {
            return None;
        }
        let rising = pb > 0.0;
        let mut t = a + (b - a) * (pa / (pa - pb));
        for _ in 0..16 {
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            let v = self.at(t);
            if (v > 0.0) == rising {
                b = t;
            } else {
                a = t;
            }
            let s = self.slope(t);
            let next = t - v / s;
            if (next - t).abs() <= ROOT_STEP * (1.0 + t.abs()) || b - a <= 1e-15 {
                t = next;
                break;
            }
            t = next;
        }
        (t > lo && t < hi).then(|| (t, self.slope(t)))
    }

    /// Zeros of p'(theta) = 3a theta^2 + 2b theta + c strictly inside (0, 1), in increasing order.
    #[inline]
    pub(crate) fn critical_points(&self) -> [Option<f64>; 2] {
        let (qa, qb, qc) = (3.0 * self.a, 2.0 * self.b, self.c);
        let inside = |t: f64| (t > 0.0 && t < 1.0).then_some(t);
        let scale = qa.abs().max(qb.abs()).max(qc.abs());
        if scale == 0.0 || !scale.is_finite() {
            return [None, None];
        }
        if qa.abs() <= 1e-14 * scale {
            // Linear derivative.
            return if qb == 0.0 {
                [None, None]
            } else {
                [inside(-qc / qb), None]
            };
        }
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return [None, None];
        }
        // The root without cancellation, then the other from the product of the roots.
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        let (r1, r2) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            (q / qa, qc / q)
        };
        let (lo, hi) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
        match (inside(lo), inside(hi)) {
            (None, x) => [x, None],
            (x, y) => [x, y],
        }
    }

    /// Whether the cubic stays off its triggering side by more than `margin` on all of [0, 1]
    /// for a guard firing in `dir`, by a bound alone: it lies in the hull of its Bernstein
    /// coefficients, so when all of them are above `margin` (falling) or below `-margin`
    /// (rising) there is nothing to find. This settles almost every guard of almost every step
    /// with a few additions and no square root; [`Cubic::suspects`] is then empty.
    #[inline(always)]
    pub(crate) fn clear(&self, dir: Direction, margin: f64) -> bool {
        const THIRD: f64 = 1.0 / 3.0;
        let p1 = self.d + self.c * THIRD;
        let p2 = p1 + (self.c + self.b) * THIRD;
        let p3 = self.a + self.b + self.c + self.d;
        hull_clear([self.d, p1, p2, p3], dir, margin)
    }

    /// [`Cubic::clear`] of the Hermite cubic with end values `g0`, `g1` and end slopes `s0`, `s1`
    /// (per unit theta), without building it: its Bernstein coefficients are g0, g0 + s0/3,
    /// g1 - s1/3 and g1 (the control points of a cubic Hermite segment), so the hull test needs
    /// two multiply-adds. The quick test of every guard at every step's end.
    #[inline(always)]
    pub(crate) fn hermite_clear(
        g0: f64,
        g1: f64,
        s0: f64,
        s1: f64,
        dir: Direction,
        margin: f64,
    ) -> bool {
        const THIRD: f64 = 1.0 / 3.0;
        hull_clear([g0, g0 + s0 * THIRD, g1 - s1 * THIRD, g1], dir, margin)
    }

    /// [`Cubic::hermite_clear`] for a falling guard: the four Bernstein coefficients above
    /// `margin`. (A rising guard negated is a falling one: the caller negates its values.)
    #[inline(always)]
    pub(crate) fn hermite_clear_falling(g0: f64, g1: f64, s0: f64, s1: f64, margin: f64) -> bool {
        const THIRD: f64 = 1.0 / 3.0;
        // `&`, not `&&`: four comparisons and no branch (the values are at hand).
        (g0 > margin) & (g0 + s0 * THIRD > margin) & (g1 - s1 * THIRD > margin) & (g1 > margin)
    }

    /// Whether the Hermite cubic with end slopes `s0`, `s1` (per unit theta) certainly has no
    /// interior point for [`Cubic::suspects`] in `dir`, from the slopes' signs alone: p' is a
    /// quadratic with p'(0) = s0 and p'(1) = s1, so s0 > 0 > s1 gives it exactly one zero
    /// inside (0, 1), where p turns from rising to falling: a maximum and no minimum, so a
    /// falling guard has no dip to look for. Likewise s0 < 0 < s1 (a single minimum) for a
    /// rising guard. `Either` is never settled here. This spares the square root of the
    /// critical points for a guard far from zero whose bend keeps the hull test from settling it.
    #[inline(always)]
    pub(crate) fn hermite_turns_away(s0: f64, s1: f64, dir: Direction) -> bool {
        match dir {
            Direction::Falling => s0 > 0.0 && s1 < 0.0,
            Direction::Rising => s0 < 0.0 && s1 > 0.0,
            Direction::Either => false,
        }
    }

    /// Whether p is monotone on [0, 1]: p' has no zero inside, so p has no interior minimum or
    /// maximum and [`Cubic::suspects`] is empty in every direction. p' is the quadratic
    /// 3a t^2 + 2b t + c; with p'(0) and p'(1) of one strict sign it keeps that sign on [0, 1]
    /// unless its vertex lies inside and is of the other sign (or too close to zero to tell
    /// from rounding). A guard far from zero whose cubic is monotone across a long step (a
    /// spoke swinging down, or up) is settled here without the square root of its critical
    /// points.
    #[inline]
    pub(crate) fn monotone(&self) -> bool {
        let (qa, qb, c) = (3.0 * self.a, 2.0 * self.b, self.c);
        let d1 = qa + qb + c;
        if !((c > 0.0 && d1 > 0.0) || (c < 0.0 && d1 < 0.0)) {
            return false;
        }
        let vertex = -qb / (2.0 * qa);
        if !(qa != 0.0 && vertex > 0.0 && vertex < 1.0) {
            return true;
        }
        // p' at its vertex, of the ends' sign by more than rounding.
        let pv = c - qb * qb / (4.0 * qa);
        pv * c.signum() > 1e-12 * c.abs().max(d1.abs()).max(qb.abs())
    }

    /// Interior points of (0, 1) where the guard may reach its triggering side although it is
    /// not there at either end: the local minima of p at or below `margin` (falling guards), the
    /// local maxima at or above `-margin` (rising guards), both for `Either`. At most two.
    #[inline]
    pub(crate) fn suspects(&self, dir: Direction, margin: f64) -> [Option<f64>; 2] {
        if self.clear(dir, margin) {
            return [None, None];
        }
        let mut out = [None, None];
        let mut k = 0;
        for t in self.critical_points().into_iter().flatten() {
            // Second derivative 6a t + 2b: > 0 at a minimum, < 0 at a maximum.
            let curv = 6.0 * self.a * t + 2.0 * self.b;
            let v = self.at(t);
            let falls = matches!(dir, Direction::Falling | Direction::Either);
            let rises = matches!(dir, Direction::Rising | Direction::Either);
            if (falls && curv > 0.0 && v <= margin) || (rises && curv < 0.0 && v >= -margin) {
                out[k] = Some(t);
                k += 1;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_monotone_cubic_has_no_critical_points_or_suspects() {
        // Random Hermite cubics: wherever `monotone` says so, there is no critical point inside
        // and no suspect at any margin in any direction; and it says so for many of them, also
        // with end slopes of one sign whose p' vertex lies inside (0, 1).
        let mut s = 0x2545_F491_4F6C_DD1Du64;
        let mut unit = || {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let (mut monotone, mut vertex_inside) = (0, 0);
        for _ in 0..200_000 {
            let p = Cubic::hermite(unit(), unit(), unit(), unit());
            if !p.monotone() {
                continue;
            }
            monotone += 1;
            let v = -p.b / (3.0 * p.a);
            vertex_inside += usize::from(v > 0.0 && v < 1.0);
            assert_eq!(p.critical_points(), [None, None], "{p:?}");
            for dir in [Direction::Falling, Direction::Rising, Direction::Either] {
                for margin in [0.0, 0.1, 1.0, 10.0] {
                    assert_eq!(p.suspects(dir, margin), [None, None], "{p:?}");
                }
            }
        }
        assert!(
            monotone > 20_000 && vertex_inside > 1_000,
            "{monotone} {vertex_inside}"
        );
        // Not monotone: a turn inside, a slope of zero or of two signs at the ends, NaN.
        assert!(!Cubic::hermite(0.0, 0.0, 1.0, 1.0).monotone());
        assert!(!Cubic::hermite(1.0, 0.0, 0.0, -1.0).monotone());
        assert!(!Cubic::hermite(1.0, 0.0, 1.0, -1.0).monotone());
        assert!(!Cubic::hermite(f64::NAN, 0.0, -1.0, -1.0).monotone());
    }

    #[test]
    fn a_single_turn_away_from_the_trigger_has_no_suspects() {
        // Over a grid of end values and slopes of both signs, wherever the slopes' signs say the
        // cubic turns only away from the triggering side, suspects (at any margin) finds nothing;
        // and the test does fire on some cubics (it is not vacuous).
        let vals = [-1.0, -0.1, 0.0, 0.05, 0.3, 2.0];
        let slopes = [-3.0, -0.7, -1e-3, 1e-3, 0.4, 2.5];
        let mut settled = 0;
        for &g0 in &vals {
            for &g1 in &vals {
                for &s0 in &slopes {
                    for &s1 in &slopes {
                        let p = Cubic::hermite(g0, g1, s0, s1);
                        for dir in [Direction::Falling, Direction::Rising] {
                            if Cubic::hermite_turns_away(s0, s1, dir) {
                                settled += 1;
                                for margin in [0.0, 0.01, 1.0, 10.0] {
                                    assert_eq!(p.suspects(dir, margin), [None, None]);
                                }
                            }
                        }
                        assert!(!Cubic::hermite_turns_away(s0, s1, Direction::Either));
                    }
                }
            }
        }
        assert_eq!(settled, 2 * 6 * 6 * 3 * 3);
    }

    #[test]
    fn hermite_matches_end_values_and_slopes_and_reproduces_cubics() {
        // g(theta) = 2 theta^3 - 3 theta^2 + 0.5 theta + 1: its Hermite cubic is itself.
        let g = |t: f64| ((2.0 * t - 3.0) * t + 0.5) * t + 1.0;
        let dg = |t: f64| (6.0 * t - 6.0) * t + 0.5;
        let p = Cubic::hermite(g(0.0), g(1.0), dg(0.0), dg(1.0));
        for t in [0.0, 0.1, 0.37, 0.5, 0.9, 1.0] {
            assert!((p.at(t) - g(t)).abs() < 1e-14, "{t}");
        }
        // Its critical points: 6t^2 - 6t + 0.5 = 0.
        let r = (36.0_f64 - 12.0).sqrt();
        let want = [(6.0 - r) / 12.0, (6.0 + r) / 12.0];
        let got = p.critical_points();
        for (w, g) in want.iter().zip(got) {
            assert!((g.unwrap() - w).abs() < 1e-14);
        }
    }

    #[test]
    fn the_hermite_hull_test_agrees_with_the_cubics_own() {
        // Random end values and slopes, margins around the hull's extremes: the two tests give
        // the same answer except within rounding of the margin.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut agree, mut clear) = (0, 0);
        for _ in 0..20000 {
            let (g0, g1, s0, s1, margin) =
                (next(), next(), 3.0 * next(), 3.0 * next(), 0.2 * next());
            for dir in [Direction::Falling, Direction::Rising, Direction::Either] {
                let quick = Cubic::hermite_clear(g0, g1, s0, s1, dir, margin);
                let full = Cubic::hermite(g0, g1, s0, s1).clear(dir, margin);
                agree += usize::from(quick == full);
                clear += usize::from(quick);
            }
        }
        assert_eq!(agree, 60000);
        // Both answers occur (the test is not vacuous).
        assert!(clear > 5000 && clear < 55000, "{clear}");
    }

    #[test]
    fn a_dip_below_zero_inside_the_step_is_a_suspect_and_a_clear_one_is_not() {
        // A guard positive at both ends that dips to about -0.05 near theta = 0.5.
        let g = |t: f64| 0.2 - t * (1.0 - t);
        let dg = |t: f64| 2.0 * t - 1.0;
        let p = Cubic::hermite(g(0.0), g(1.0), dg(0.0), dg(1.0));
        // The minimum of 0.2 - t(1 - t) is 0.2 - 0.25 = -0.05 at 0.5.
        let s = p.suspects(Direction::Falling, 0.0);
        assert!((s[0].unwrap() - 0.5).abs() < 1e-12, "{s:?}");
        assert_eq!(s[1], None);
        // Lifted by 0.1, the minimum is +0.05: a suspect only with a margin of at least 0.05.
        let q = Cubic::hermite(g(0.0) + 0.1, g(1.0) + 0.1, dg(0.0), dg(1.0));
        assert_eq!(q.suspects(Direction::Falling, 0.01), [None, None]);
        assert!(q.suspects(Direction::Falling, 0.06)[0].is_some());
        // A rising guard ignores minima; its maxima count.
        assert_eq!(p.suspects(Direction::Rising, 0.0), [None, None]);
        let r = Cubic::hermite(-g(0.0), -g(1.0), -dg(0.0), -dg(1.0));
        assert!(r.suspects(Direction::Rising, 0.0)[0].is_some());
        assert!(r.suspects(Direction::Either, 0.0)[0].is_some());
    }

    #[test]
    fn root_in_finds_the_cubic_s_zero_and_its_slope_only_where_it_changes_sign() {
        // p = (theta - 0.3)(theta - 0.8)(theta + 1): zeros at 0.3 and 0.8 in [0, 1].
        let p = |t: f64| (t - 0.3) * (t - 0.8) * (t + 1.0);
        let dp = |t: f64| (t - 0.8) * (t + 1.0) + (t - 0.3) * (t + 1.0) + (t - 0.3) * (t - 0.8);
        let c = Cubic::hermite(p(0.0), p(1.0), dp(0.0), dp(1.0));
        // Within what the stop allows, C (1 + t)^2 ROOT_STEP^2 with C = |p''/2p'| (1.23 and
        // 2.56 at the two zeros), and twice that for the higher-order terms.
        let d2p = |t: f64| 6.0 * t - 0.2;
        let allowed = |t: f64| 2.0 * (d2p(t) / (2.0 * dp(t))).abs() * (1.0 + t).powi(2) * 1e-12;
        let (t, s) = c.root_in(0.0, 0.5).unwrap();
        assert!(
            (t - 0.3).abs() < allowed(0.3) && (s - dp(0.3)).abs() < 1e-10,
            "{t} {s}"
        );
        let (t, _) = c.root_in(0.5, 1.0).unwrap();
        assert!((t - 0.8).abs() < allowed(0.8), "{t}");
        // No sign change: no root claimed.
        assert_eq!(c.root_in(0.35, 0.75), None);
        assert_eq!(c.root_in(0.0, 1.0), None);
    }

    #[test]
    fn monotone_and_degenerate_cubics_have_no_interior_suspects() {
        assert_eq!(
            Cubic::hermite(1.0, -1.0, -2.0, -2.0).suspects(Direction::Falling, 0.1),
            [None, None]
        );
        assert_eq!(
            Cubic::hermite(1.0, 1.0, 0.0, 0.0).critical_points(),
            [None, None]
        );
        assert_eq!(
            Cubic::hermite(f64::NAN, 1.0, 0.0, 0.0).critical_points(),
            [None, None]
        );
        // A parabola (a = 0): one interior minimum.
        let p = Cubic::hermite(1.0, 1.0, -1.0, 1.0);
        assert_eq!(p.critical_points(), [Some(0.5), None]);
    }
}
