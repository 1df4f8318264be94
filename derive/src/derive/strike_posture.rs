//! The impact posture theta(alpha) checked with numbers at the parameters' defaults: it must be
//! at its descriptors, and it must put the striking contact on the ground.
//!
//! Xi(alpha) and eps(alpha) are printed and compiled as functions of the descriptors, evaluated
//! at the posture. A posture written `theta1 = "2*alpha"` for `alpha = (theta1 - theta2)/2` is
//! at alpha' = 2 alpha, so every value printed for alpha is the one of 2 alpha; one written with
//! the legs exchanged (`theta1 = "-alpha"`) is at -alpha. So the posture must be at its
//! descriptors: with d' the descriptors of the posture written for d, the posture written for
//! d' must have the descriptors d' (to 1e-9 (1 + |d'|)). That refuses both, and accepts a
//! descriptor the posture does not take (a step length beside alpha) and one that does not take
//! every value (|alpha|). It is tried at the descriptor values of the states near the cycle
//! guess and its mirror image (`at_defaults.rs`) and, for a model with one descriptor, at -0.3,
//! 0.1 and 0.3 in its unit.
//!
//! The striking contact must be on the ground there (to 1e-9 of the walker's size) and apart
//! from the stance contact at the origin. A posture may strike at one value alone (the rimless
//! wheel's `theta = "alpha"` at alpha = pi/8), and a cycle guess need not be that value to nine
//! digits, so it is enough that the guess's descriptor values or its mirror image's strike, or
//! that some value of one descriptor does, the others held at the guess's (or zero's): each
//! descriptor is scanned at 721 values from -pi/2 to pi/2 (widened to 1 either side of the
//! guess's value), with bisection on each sign change of the contact's height. The ends count:
//! the bench's impact chains (`bench/src/chain.rs`), whose zig-zag posture reaches the ground
//! only lying flat, are derivation workloads, not walkers, and derive; so does any posture that
//! strikes only flat on the ground (not seen). Where a value is missing (a parameter whose limit
//! was taken) or not finite, nothing is checked.

use std::f64::consts::FRAC_PI_2;

use super::at_defaults::{NEAR_GUESS, PER_GROUP};
use super::at_posture::{short, shown, Numbers, Point};
use super::{ContactEq, DeriveError};
use crate::model::{Expression, Model};

/// Agreement asked of descriptors (relative to 1 + |value|) and of heights (a fraction of the
/// walker's size).
const TOL: f64 = 1e-9;

/// Intervals into which a descriptor's scanned range is cut (721 values).
const SCAN: usize = 720;

/// Refuses a posture that is not at its descriptors or does not strike (see the module doc).
pub(super) fn check(
    num: &Numbers,
    model: &Model,
    posture: &[(String, Expression)],
    strike: &ContactEq,
) -> Result<(), DeriveError> {
    let eq = num.eq;
    let (first, entry) = &posture[0];
    let located = |message: String, help: String| DeriveError::Expression {
        file: model.file.clone(),
        position: entry.position,
        message,
        help,
    };
    // At its descriptors: the descriptors of the posture written for d, d' = D(P(d)), are
    // those of the posture written for d' (a model may have descriptors the posture does not
    // take, such as a step length, and a descriptor need not take every value, such as |alpha|).
    let mut tried: Vec<Point> = (0..NEAR_GUESS)
        .filter_map(|s| num.descriptors_at_state(s))
        .collect();
    if let [d] = eq.descriptors.as_slice() {
        tried.extend([-0.3, 0.1, 0.3].map(|a| Point::from([(d.name.clone(), a)])));
    }
    for d in &tried {
        let Some(q) = num.posture_at(d).and_then(|q| num.descriptors_of(&q)) else {
            continue;
        };
        let Some(q2) = num.posture_at(&q) else {
            continue;
        };
        let Some(back) = num.descriptors_of(&q2) else {
            continue;
        };
        let off = eq.descriptors.iter().find(|x| {
            let (a, b) = (q[&x.name], back[&x.name]);
            (a - b).abs() > TOL * (1.0 + a.abs())
        });
        if let Some(x) = off {
            return Err(located(
                format!(
                    "the impact posture is not at its descriptors: written for {}, it is the \
                     state {}, where `{}` (= {}) is {}; Xi and eps would be printed for the one \
                     value and computed at the other",
                    shown(&q, eq.descriptors.iter().map(|x| &x.name)),
                    shown(&q2, &eq.coordinates),
                    x.name,
                    x.expr,
                    short(back[&x.name])
                ),
                format!(
                    "write the posture (`{first}` = ... and the other coordinates) so that each \
                     descriptor evaluated at it is the value it was written for (for `alpha` = \
                     (theta1 - theta2)/2: theta1 = \"alpha\", theta2 = \"-alpha\")"
                ),
            ));
        }
    }
    // On the ground, apart from the stance contact: at the guess's descriptor values or its
    // mirror image's, or at some value of one descriptor scanned with the others at those of
    // the first state tried (the guess's, or zero's).
    let height = |d: &Point| -> Option<(f64, f64)> {
        let q = num.posture_at(d)?;
        let size = num.size(&q);
        let [x, z] = num.contact(strike, &q)?;
        Some((x / size, z / size))
    };
    let strikes = |p: Option<(f64, f64)>| p.is_some_and(|(x, z)| z.abs() <= TOL && x.abs() > TOL);
    let bases: Vec<Point> = [0, PER_GROUP]
        .iter()
        .filter_map(|&s| num.descriptors_at_state(s))
        .collect();
    let Some(base) = bases.first() else {
        return Ok(());
    };
    if bases.iter().any(|d| strikes(height(d))) {
        return Ok(());
    }
    let mut closest: Option<(f64, Point)> = None;
    for x in &eq.descriptors {
        let b = base[&x.name];
        let (lo, hi) = ((-FRAC_PI_2).min(b - 1.0), FRAC_PI_2.max(b + 1.0));
        let at = |v: f64| {
            let mut d = base.clone();
            d.insert(x.name.clone(), v);
            d
        };
        let values: Vec<f64> = (0..=SCAN)
            .map(|k| lo + (hi - lo) * k as f64 / SCAN as f64)
            .collect();
        let heights: Vec<Option<(f64, f64)>> = values.iter().map(|&v| height(&at(v))).collect();
        if heights.iter().all(Option::is_none) {
            return Ok(());
        }
        let found = heights.iter().any(|&p| strikes(p))
            || (1..values.len()).any(|k| {
                bisect(values[k - 1], values[k], heights[k - 1], heights[k], |v| {
                    height(&at(v))
                })
                .is_some_and(|v| strikes(height(&at(v))))
            });
        if found {
            return Ok(());
        }
        // Where it came closest: the scanned value of least height apart from the origin.
        let best = (0..values.len())
            .filter_map(|k| heights[k].map(|(x, z)| (k, x, z)))
            .filter(|&(_, x, _)| x.abs() > TOL)
            .min_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
        if let Some((k, _, z)) = best {
            if closest.as_ref().is_none_or(|(c, _)| z.abs() < *c) {
                closest = Some((z.abs(), at(values[k])));
            }
        }
    }
    let d = closest.map_or_else(|| base.clone(), |(_, d)| d);
    let q = num.posture_at(&d).unwrap_or_default();
    let [x, z] = num.contact(strike, &q).unwrap_or([f64::NAN; 2]);
    let place = shown(&d, eq.descriptors.iter().map(|x| &x.name));
    let (x, z, posture) = (short(x), short(z), shown(&q, &eq.coordinates));
    let message = format!(
        "the impact posture puts the striking contact `{}` on the ground apart from the stance \
         contact at no value of {} tried (each from -pi/2 to pi/2 or 1 either side of the cycle \
         guess's value, the others at the guess's): it comes closest at {place}, at x = {x} m, \
         z = {z} m (posture {posture})",
        strike.name,
        eq.descriptors
            .iter()
            .map(|x| format!("`{}`", x.name))
            .collect::<Vec<_>>()
            .join(" or ")
    );
    Err(located(
        message,
        format!(
            "write the posture (`{first}` = ... and the other coordinates) as the state in which \
             `{}` strikes the ground, in terms of the descriptors",
            strike.name
        ),
    ))
}

/// A value between `lo` and `hi` where the height (the second of `f`'s pair) changes sign,
/// given the heights at both ends; `None` where it does not or a value is missing.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    at_lo: Option<(f64, f64)>,
    at_hi: Option<(f64, f64)>,
    f: impl Fn(f64) -> Option<(f64, f64)>,
) -> Option<f64> {
    let (z_lo, z_hi) = (at_lo?.1, at_hi?.1);
    if z_lo.signum() == z_hi.signum() {
        return None;
    }
    let mut z_lo = z_lo;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let z = f(mid)?.1;
        if z.signum() == z_lo.signum() {
            (lo, z_lo) = (mid, z);
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}
