//! The impact posture theta(alpha) checked with numbers at the parameters' defaults: it must be
//! at its descriptors, and it must put the striking contact on the ground.
//!
//! Xi(alpha) and eps(alpha) are printed and compiled as functions of the descriptors, evaluated
//! at the posture. A posture written `theta1 = "2*alpha"` for `alpha = (theta1 - theta2)/2` is
//! at alpha' = 2 alpha, so every value printed for alpha is the one of 2 alpha; one written with
//! the legs exchanged (`theta1 = "-alpha"`) is at -alpha. So the descriptors evaluated at the
//! posture must be the values it was written for, to 1e-9 (1 + |alpha|), at the descriptor values
//! of the states near the cycle guess and its mirror image (`at_defaults.rs`) and, for a model
//! with one angle descriptor, at alpha = -0.3, 0.1 and 0.3 rad.
//!
//! The striking contact must be on the ground there (to 1e-9 of the walker's size) and apart
//! from the stance contact at the origin. A posture may strike at one value alone (the rimless
//! wheel's `theta = "alpha"` at alpha = pi/8), and a cycle guess need not be that value to
//! nine digits, so for a model with one angle descriptor some value of it from -pi/2 to pi/2
//! must strike: a scan of 721 values with bisection on each sign change of the contact's height.
//! The ends count: the bench's impact chains (`bench/src/chain.rs`), whose zig-zag posture
//! reaches the ground only lying flat, are derivation workloads, not walkers, and derive; so
//! does any posture that strikes only flat on the ground (not seen).
//! For a model with several descriptors, the guess's descriptor values or its mirror image's
//! must. Where a value is missing (a parameter whose limit was taken) or not finite, nothing is
//! checked.

use std::f64::consts::FRAC_PI_2;

use super::at_defaults::{NEAR_GUESS, PER_GROUP};
use super::at_posture::{short, shown, Numbers, Point};
use super::{ContactEq, DeriveError};
use crate::model::{Expression, Model};

/// Agreement asked of descriptors (relative to 1 + |value|) and of heights (a fraction of the
/// walker's size).
const TOL: f64 = 1e-9;

/// Values of the one angle descriptor scanned for a strike, from -pi/2 to pi/2.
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
    let one_angle = match eq.descriptors.as_slice() {
        [d] if d.unit == "rad" => Some(d.name.as_str()),
        _ => None,
    };
    // At its descriptors.
    let mut tried: Vec<Point> = (0..NEAR_GUESS)
        .filter_map(|s| num.descriptors_at_state(s))
        .collect();
    if let Some(name) = one_angle {
        tried.extend([-0.3, 0.1, 0.3].map(|a| Point::from([(name.to_string(), a)])));
    }
    for d in &tried {
        let Some(q) = num.posture_at(d) else { continue };
        let Some(back) = num.descriptors_of(&q) else {
            continue;
        };
        let off = eq.descriptors.iter().find(|x| {
            let (a, b) = (d[&x.name], back[&x.name]);
            (a - b).abs() > TOL * (1.0 + a.abs())
        });
        if let Some(x) = off {
            return Err(located(
                format!(
                    "the impact posture is not at its descriptors: written for {}, it is the \
                     state {}, where `{}` (= {}) is {}; Xi and eps would be printed for the one \
                     value and computed at the other",
                    shown(d, eq.descriptors.iter().map(|x| &x.name)),
                    shown(&q, &eq.coordinates),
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
    // On the ground, apart from the stance contact.
    let height = |d: &Point| -> Option<(f64, f64)> {
        let q = num.posture_at(d)?;
        let size = num.size(&q);
        let [x, z] = num.contact(strike, &q)?;
        Some((x / size, z / size))
    };
    let strikes = |p: Option<(f64, f64)>| p.is_some_and(|(x, z)| z.abs() <= TOL && x.abs() > TOL);
    let closest: Option<Point> = match one_angle {
        Some(name) => {
            let at = |a: f64| Point::from([(name.to_string(), a)]);
            let alphas: Vec<f64> = (0..=SCAN)
                .map(|k| -FRAC_PI_2 + 2.0 * FRAC_PI_2 * k as f64 / SCAN as f64)
                .collect();
            let heights: Vec<Option<(f64, f64)>> = alphas.iter().map(|&a| height(&at(a))).collect();
            let missing = heights.iter().all(Option::is_none);
            let found = missing
                || heights.iter().any(|&p| strikes(p))
                || (1..alphas.len()).any(|k| {
                    bisect(alphas[k - 1], alphas[k], heights[k - 1], heights[k], |a| {
                        height(&at(a))
                    })
                    .is_some_and(|a| strikes(height(&at(a))))
                });
            // Where it came closest: the scanned value of least height apart from the origin.
            (!found).then(|| {
                let best = (0..alphas.len())
                    .filter_map(|k| heights[k].map(|(x, z)| (k, x, z)))
                    .filter(|&(_, x, _)| x.abs() > TOL)
                    .min_by(|a, b| a.2.abs().total_cmp(&b.2.abs()))
                    .map_or(0.3, |(k, _, _)| alphas[k]);
                at(best)
            })
        }
        None if eq.guess.is_some() => {
            let bases: Vec<Point> = [0, PER_GROUP]
                .iter()
                .filter_map(|&s| num.descriptors_at_state(s))
                .collect();
            let found = bases.is_empty() || bases.iter().any(|d| strikes(height(d)));
            (!found).then(|| bases[0].clone())
        }
        None => None,
    };
    let Some(d) = closest else { return Ok(()) };
    let q = num.posture_at(&d).unwrap_or_default();
    let [x, z] = num.contact(strike, &q).unwrap_or([f64::NAN; 2]);
    let place = shown(&d, eq.descriptors.iter().map(|x| &x.name));
    let (x, z, posture) = (short(x), short(z), shown(&q, &eq.coordinates));
    let message = match one_angle {
        Some(name) => format!(
            "the impact posture puts the striking contact `{}` on the ground apart from the \
             stance contact at no {name} between -pi/2 and pi/2 rad: it comes closest at {place}, \
             at x = {x} m, z = {z} m (posture {posture})",
            strike.name
        ),
        None => format!(
            "the impact posture does not put the striking contact `{}` on the ground apart from \
             the stance contact at the cycle guess's descriptors or its mirror image's: at \
             {place} it is at x = {x} m, z = {z} m (posture {posture})",
            strike.name
        ),
    };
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
